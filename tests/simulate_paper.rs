//! The paper's cases on `correa2012-table1` (W = 100 kN, m_w = 600 kg,
//! C_H = 93.7 GN/m^1.5), each run on all three track paths (paper canonical
//! form; common poles with input- and output-side residues). Figures are
//! printed (`cargo test --test native simulate_paper:: -- --nocapture`); the
//! assertions are the qualitative facts of the paper plus the agreement of
//! the paths.

use crate::simulate_common;
use simulate_common::*;
use wheelrail::fixtures::table1_weld;
use wheelrail::irregularity::Irregularity;
use wheelrail::simulate::moving::{SimResult, kmh_to_m_per_s, n_to_kn};

/// Largest relative spread of a figure over the paths.
fn spread(v: &[f64]) -> f64 {
    let hi = v.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let lo = v.iter().cloned().fold(f64::INFINITY, f64::min);
    (hi - lo) / lo.abs()
}

#[test]
fn smooth_rail_at_36_m_per_s_oscillates_at_the_sleeper_passing_frequency() {
    let speed = 36.0;
    // 2 bays of run-in, then 6 bays analysed (Fig. 5 shows six spans).
    let run = paper_run(speed, 8.0 * BAY_M, Irregularity::None);
    let results = run_all_forms(table1_fit(), &run);
    let mut max_f = Vec::new();
    let mut ranges = Vec::new();
    for (name, res) in &results {
        let s = &res.series;
        let steady: Vec<usize> = (0..s.len()).filter(|&k| s.x_m[k] >= 2.0 * BAY_M).collect();
        let dt = s.t_s[1] - s.t_s[0];
        let rail: Vec<f64> = steady.iter().map(|&k| s.rail_m[k]).collect();
        let wheel: Vec<f64> = steady.iter().map(|&k| s.wheel_m[k]).collect();
        // DFT scan 5–500 Hz in 0.25 Hz steps (resolution of a 0.1 s record
        // is 10 Hz; the Hann-windowed peak is located far better).
        let f_rail = dominant_frequency_hz(&rail, dt, 5.0, 500.0, 0.25);
        let f_wheel = dominant_frequency_hz(&wheel, dt, 5.0, 500.0, 0.25);
        // Where the rail dips most in each analysed bay.
        let mut dips = Vec::new();
        for b in 2..8 {
            let (a, e) = (b as f64 * BAY_M, (b + 1) as f64 * BAY_M);
            let k = steady
                .iter()
                .cloned()
                .filter(|&k| s.x_m[k] >= a && s.x_m[k] < e)
                .max_by(|&i, &j| s.rail_m[i].total_cmp(&s.rail_m[j]))
                .unwrap();
            dips.push(s.x_m[k] - a);
        }
        let f_steady: Vec<f64> = steady.iter().map(|&k| s.force_n[k]).collect();
        let (f_lo, f_hi) = f_steady
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(lo, hi), &f| {
                (lo.min(f), hi.max(f))
            });
        let (y_lo, y_hi) = rail.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &y| {
            (lo.min(y), hi.max(y))
        });
        println!(
            "{name}: dominant rail {f_rail} Hz, wheel {f_wheel} Hz (V/L = 60 Hz); \
             max dip at {:?} mm into the bay (midspan 300 mm); force {:.2}–{:.2} kN; \
             rail {:.4}–{:.4} mm; {} steps, {} rhs",
            dips.iter().map(|d| (d * 1e3).round()).collect::<Vec<_>>(),
            n_to_kn(f_lo),
            n_to_kn(f_hi),
            y_lo * 1e3,
            y_hi * 1e3,
            res.summary.steps,
            res.summary.rhs_evals
        );
        // Sleeper passing V/L = 60 Hz dominates both displacements (to the
        // scan step and the window's peak bias: ±1 Hz).
        assert!((f_rail - 60.0).abs() <= 1.0, "{name}: rail {f_rail} Hz");
        assert!((f_wheel - 60.0).abs() <= 1.0, "{name}: wheel {f_wheel} Hz");
        // The deepest point is not at midspan but after it (paper: "displaced
        // slightly to the right"): 10–150 mm past midspan, in every bay.
        for d in &dips {
            let past = d - 0.5 * BAY_M;
            assert!(past > 0.01 && past < 0.15, "{name}: dip at {d} m");
        }
        assert!(res.summary.contact_losses.is_empty());
        max_f.push(res.summary.max_force_n);
        ranges.push(f_hi - f_lo);
    }
    println!(
        "paths: max force spread {:.2} %, force fluctuation (max − min) spread {:.1} %",
        100.0 * spread(&max_f),
        100.0 * spread(&ranges)
    );
    // The paths agree on the peak force to 3 % (measured 0.6 %); the
    // fluctuation itself (max − min after the run-in) differs much more
    // between the paths (measured 24 % with the order-14 fit: 6.1–7.5 kN;
    // it depends on the fit), which the FE reference must settle.
    assert!(spread(&max_f) < 0.03);
}

fn flat_run(first_contact_m: f64) -> wheelrail::simulate::moving::Run {
    paper_run(24.0, 5.0 * BAY_M, paper_flat(first_contact_m))
}

#[test]
fn wheel_flat_2mm_150mm_at_24_m_per_s_loses_contact_and_impacts() {
    // The flat (Eq. 8) meets the rail over the sleeper at 1.8 m, after the
    // 2-bay run-in.
    let run = flat_run(3.0 * BAY_M);
    let results = run_all_forms(table1_fit(), &run);
    let mut first = Vec::new();
    for (name, res) in &results {
        let peaks = peaks_after_losses(res);
        let losses = &res.summary.contact_losses;
        println!(
            "{name}: {} losses at {:?} m; peaks after them {:?} kN (paper: > 500, ~200); \
             max {:.1} kN at {:.3} m; {} steps",
            losses.len(),
            losses
                .iter()
                .map(|l| (
                    (l.start_x_m * 1e4).round() / 1e4,
                    l.end_x_m.map(|e| (e * 1e4).round() / 1e4)
                ))
                .collect::<Vec<_>>(),
            peaks
                .iter()
                .map(|p| (n_to_kn(*p) * 10.0).round() / 10.0)
                .collect::<Vec<_>>(),
            n_to_kn(res.summary.max_force_n),
            res.summary.max_force_x_m,
            res.summary.steps
        );
        assert!(
            losses.len() >= 2,
            "{name}: contact must be lost at least twice"
        );
        assert!(
            losses.iter().all(|l| l.end_x_m.is_some()),
            "{name}: re-contact"
        );
        // First impact well above 300 kN (paper: > 500 kN); the second
        // lower than the first (paper: ~200 kN).
        assert!(peaks[0] > 300e3, "{name}: first peak {}", peaks[0]);
        assert!(peaks[1] < peaks[0], "{name}: second peak {}", peaks[1]);
        assert_eq!(res.summary.min_force_n, 0.0);
        first.push(peaks[0]);
    }
    println!(
        "paths: first-impact peak spread {:.2} %",
        100.0 * spread(&first)
    );
    // The paths agree on the impact to 3 % (measured 0.4 %).
    assert!(spread(&first) < 0.03);
}

#[test]
fn wheel_flat_peak_depends_on_its_position_in_the_bay() {
    // Not asserted against the paper (its Fig. 6 does not say where the flat
    // meets the rail); printed for the report.
    let fit = table1_fit();
    for frac in [0.0, 0.25, 0.5, 0.75] {
        let run = flat_run((3.0 + frac) * BAY_M);
        let peaks: Vec<Vec<f64>> = run_all_forms(fit, &run)
            .iter()
            .map(|(_, r)| peaks_after_losses(r))
            .collect();
        println!(
            "flat at {frac} L: peaks (kN) canonical {:?} input {:?} output {:?} split {:?}",
            kn1(&peaks[0]),
            kn1(&peaks[1]),
            kn1(&peaks[2]),
            kn1(&peaks[3])
        );
        for p in &peaks {
            assert!(p[0] > 300e3 && p[1] < p[0]);
        }
    }
}

fn kn1(v: &[f64]) -> Vec<f64> {
    v.iter()
        .map(|p| (n_to_kn(*p) * 10.0).round() / 10.0)
        .collect()
}

fn weld_run(kmh: f64) -> wheelrail::simulate::moving::Run {
    // The synthetic 0.15 mm weld, its deepest point 10 cm before the
    // sleeper at 2.4 m.
    paper_run(
        kmh_to_m_per_s(kmh),
        6.0 * BAY_M,
        Irregularity::Weld(table1_weld()),
    )
}

#[test]
fn weld_peak_force_grows_with_speed() {
    let fit = table1_fit();
    let paper_kn = [120.0, 134.0, 144.0];
    let mut by_form: Vec<Vec<f64>> = vec![Vec::new(); FORMS.len()];
    for (i, kmh) in [40.0, 60.0, 80.0].into_iter().enumerate() {
        let results: Vec<(&str, SimResult)> = run_all_forms(fit, &weld_run(kmh));
        for (j, (name, res)) in results.iter().enumerate() {
            let peak = res.summary.max_force_n;
            println!(
                "{name} {kmh} km/h: peak {:.1} kN at {:.3} m (paper {} kN for its measured weld: \
                 {:+.1} %), min {:.1} kN, {} steps",
                n_to_kn(peak),
                res.summary.max_force_x_m,
                paper_kn[i],
                100.0 * (n_to_kn(peak) / paper_kn[i] - 1.0),
                n_to_kn(res.summary.min_force_n),
                res.summary.steps
            );
            // The peak is at the weld (deepest point 2.3 m, ramp after it).
            assert!(
                res.summary.max_force_x_m > 2.2 && res.summary.max_force_x_m < 2.5,
                "{name}: peak at {}",
                res.summary.max_force_x_m
            );
            assert!(res.summary.contact_losses.is_empty());
            by_form[j].push(peak);
        }
    }
    for (j, peaks) in by_form.iter().enumerate() {
        assert!(
            peaks[0] < peaks[1] && peaks[1] < peaks[2],
            "{}: peaks {peaks:?} must grow with speed",
            FORMS[j].0
        );
    }
    for i in 0..3 {
        let v: Vec<f64> = by_form.iter().map(|p| p[i]).collect();
        println!(
            "paths at speed {i}: peak spread {:.2} %",
            100.0 * spread(&v)
        );
        // The paths agree on the weld peak to 2 % (measured ≤ 0.6 %).
        assert!(spread(&v) < 0.02);
    }
}

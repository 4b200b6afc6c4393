//! The causal equivalent of the hysteretic `correa2012-table1` track
//! (pads and ballast k(1 + iη), η = 0.29 and 1.0, rail η = 0.02, each
//! replaced by a generalized Maxwell model: `Track::causal_equivalent`,
//! `src/track/viscoelastic.rs`) and what it says about the fits of the
//! hysteretic track: the FE moving-wheel reference cannot run a loss factor,
//! but it runs the equivalent exactly.
//!
//! * frequency domain: the equivalent's point receptance against the
//!   hysteretic one (sleeper and midspan), the FE track's receptance of the
//!   equivalent against the analytic one, and the time-domain FE (Newmark
//!   with the branch recursion) against the frequency domain;
//! * the paper's wheel flat (2 mm × 150 mm, 86.4 km/h, first contact over a
//!   sleeper) and weld (80 km/h): the FE reference on the equivalent
//!   against the fast model with the shipped set, with the tests' fit
//!   (`wheelrail::fixtures::table1_fit`: 5 sections, 250 log-spaced lines
//!   from 5 Hz, order 14), and with a fit of the equivalent itself
//!   (`coefficients::generate`, the `wheelrail fit` recipe).
//!
//! Figures are printed (`cargo test --test native hysteretic_equivalent:: --
//! --nocapture`). Runtime ~25 s in the test profile.
#![cfg(not(target_arch = "wasm32"))]

use crate::simulate_common::table1_fit;
use std::f64::consts::PI;
use std::sync::OnceLock;
use wheelrail::C64;
use wheelrail::coefficients::{GenerateOptions, generate};
use wheelrail::fixtures::{BAY_M, paper_flat, paper_run, shipped_set, table1_track, table1_weld};
use wheelrail::irregularity::Irregularity;
use wheelrail::reference::{ReferenceOptions, harmonic_receptance, simulate_reference};
use wheelrail::simulate::moving::{MovingTrack, Run, SimResult, TrackFit, TrackForm};
use wheelrail::track::fe::{FeOptions, fe_receptance};
use wheelrail::track::receptance::{ReceptanceProblem, logspace, periodic};
use wheelrail::track::{CausalEquivalent, CausalOptions, RailDamping, SpringDamping, Track};

/// The default causal equivalent of `correa2012-table1`, computed once.
fn equivalent() -> &'static CausalEquivalent {
    static EQ: OnceLock<CausalEquivalent> = OnceLock::new();
    EQ.get_or_init(|| {
        table1_track()
            .causal_equivalent(&CausalOptions::default())
            .expect("causal equivalent")
    })
}

fn receptance(track: &Track, x_m: &[f64], f_hz: &[f64]) -> Vec<Vec<C64>> {
    periodic(&ReceptanceProblem {
        track: track.clone(),
        positions_m: x_m.to_vec(),
        freq_hz: f_hz.to_vec(),
    })
    .expect("periodic receptance")
    .alpha
}

/// The equivalent is causal, round-trips through JSON (the new damping
/// form is plain serde data), and states how well each loss factor and the
/// support stiffness are matched. The spring-level errors are large by
/// necessity (Kramers–Kronig: a constant η = 1 over 5 Hz – 2.5 kHz would
/// need Re k to rise fourfold), which is why the fit matches what the rail
/// sees instead.
#[test]
fn equivalent_is_causal_and_states_its_match() {
    let hyst = table1_track();
    assert!(!hyst.is_causal());
    let eq = equivalent();
    let t = &eq.track;
    assert!(t.is_causal());
    assert_eq!(t.id, "correa2012-table1-causal");
    assert!(matches!(t.rail.damping, RailDamping::GeneralizedMaxwell(_)));
    assert!(matches!(
        t.pad.damping,
        SpringDamping::GeneralizedMaxwell(_)
    ));
    assert!(matches!(
        t.ballast.damping,
        SpringDamping::GeneralizedMaxwell(_)
    ));
    // Saved and reloaded: the same model (serde_json's float parsing is
    // best effort, within an ulp or so, which moves the receptance by about
    // 1e-12 relative (measured 1.1e-12): compared to 1e-10).
    let text = serde_json::to_string_pretty(t).expect("json");
    let back = Track::from_json(&text).expect("reload");
    assert!(back.is_causal());
    let (f, x) = ([5.0, 100.0, 2500.0], [0.0, 0.3]);
    let (a, b) = (receptance(&back, &x, &f), receptance(t, &x, &f));
    for (ra, rb) in a.iter().flatten().zip(b.iter().flatten()) {
        assert!((ra - rb).norm() <= 1e-10 * rb.norm(), "{ra} vs {rb}");
    }
    for (name, r) in [("rail", eq.rail), ("pad", eq.pad), ("ballast", eq.ballast)] {
        let r = r.expect("fitted");
        println!(
            "{name} (eta {}): max | |k|/|k(1+i eta)| - 1 | {:.3} at {:.0} Hz, max |eta - eta_target| \
             {:.3} at {:.0} Hz, RMS complex {:.3}; static {:.3} k, instantaneous {:.2} k",
            r.loss_factor,
            r.max_magnitude_error,
            r.max_magnitude_error_hz,
            r.max_loss_factor_error,
            r.max_loss_factor_error_hz,
            r.rms_error,
            r.static_ratio,
            r.instantaneous_ratio
        );
    }
    let s = eq.support;
    println!(
        "support stiffness K_s: max {:.2} dB at {:.1} Hz, max {:.1} deg at {:.1} Hz, RMS {:.3}",
        s.max_magnitude_db, s.max_magnitude_db_hz, s.max_phase_deg, s.max_phase_deg_hz, s.rms_error
    );
    // The rail's small loss factor is matched closely (measured 1.8 % and
    // 0.013): 2 % and 0.015.
    let rail = eq.rail.expect("rail");
    assert!(rail.max_magnitude_error < 0.02 && rail.max_loss_factor_error < 0.015);
    // A causal model has no loss at 0 Hz and its static stiffness is its
    // relaxed one.
    for s in [&t.pad, &t.ballast] {
        let k0 = wheelrail::track::spring_complex(s, 0.0);
        assert_eq!(k0.im, 0.0);
        assert!(k0.re > 0.0 && k0.re < s.stiffness_n_per_m);
    }
}

/// The equivalent's point receptance against the hysteretic track's, over
/// a sleeper and at midspan, 5 Hz – 2.5 kHz (periodic model, both).
/// Where they differ is the low band: below ~20 Hz the causal supports lose
/// their damping and soften towards the static stiffness (and the
/// hysteretic α keeps a constant −30° phase down to 0 Hz, which no causal
/// system can). Measured worst: 50 Hz – 2.5 kHz, 2.79 dB (1258 Hz, near
/// the over-sleeper anti-resonance) and 23.3° (1110 Hz), within 0.7 dB and
/// 13° below 1 kHz apart from midspan's 212 Hz anti-resonance (1.3 dB);
/// 5–50 Hz, 4.43 dB (at 5 Hz, the causal track softer) and 13.5°.
/// Tolerances: 3 dB and 25° above 50 Hz, 6 dB and 30° below. The complex
/// RMS of |α/α_h − 1| over 50 Hz – 2.5 kHz, 0.165, is smaller than that of
/// either fit of the hysteretic track (shipped set 0.191, tests' fit 0.184:
/// those fits are causal too, and no closer).
#[test]
fn receptance_of_the_equivalent_against_the_hysteretic_track() {
    let hyst = table1_track();
    let eq = &equivalent().track;
    let x = [0.0, 0.5 * BAY_M];
    let f = logspace(5.0, 2500.0, 200);
    let (h, c) = (receptance(&hyst, &x, &f), receptance(eq, &x, &f));
    let shipped = MovingTrack::new(
        &shipped_set("correa2012-table1").track_fit(),
        TrackForm::default(),
    )
    .expect("shipped");
    let tests = MovingTrack::new(table1_fit(), TrackForm::default()).expect("tests");
    let mut worst = [(0.0f64, 0.0, 0.0f64, 0.0); 2]; // (dB, at, deg, at) low, high
    let mut rms = [0.0f64; 3]; // equivalent, shipped, tests; 50 Hz – 2.5 kHz
    let mut n = 0.0;
    for p in 0..2 {
        println!("x = {} m:", x[p]);
        for (k, &fk) in f.iter().enumerate() {
            let r = c[p][k] / h[p][k];
            let db = 20.0 * r.norm().log10();
            let deg = r.arg().to_degrees();
            let band = usize::from(fk >= 50.0);
            let w = &mut worst[band];
            if db.abs() > w.0 {
                (w.0, w.1) = (db.abs(), fk);
            }
            if deg.abs() > w.2 {
                (w.2, w.3) = (deg.abs(), fk);
            }
            if band == 1 {
                let om = 2.0 * PI * fk;
                rms[0] += (r - 1.0).norm_sqr();
                rms[1] += (shipped.receptance(x[p], om).expect("eval") / h[p][k] - 1.0).norm_sqr();
                rms[2] += (tests.receptance(x[p], om).expect("eval") / h[p][k] - 1.0).norm_sqr();
                n += 1.0;
            }
            if k % 20 == 0 {
                println!(
                    "  {fk:7.1} Hz: hysteretic {:.3e} m/N {:6.1}°, causal {:.3e} m/N {:6.1}° \
                     ({db:+.2} dB, {deg:+.1}°)",
                    h[p][k].norm(),
                    h[p][k].arg().to_degrees(),
                    c[p][k].norm(),
                    c[p][k].arg().to_degrees()
                );
            }
        }
    }
    let rms = rms.map(|v| (v / n).sqrt());
    println!(
        "5–50 Hz: worst {:.2} dB at {:.1} Hz, {:.1}° at {:.1} Hz; 50–2500 Hz: worst {:.2} dB at \
         {:.0} Hz, {:.1}° at {:.0} Hz",
        worst[0].0,
        worst[0].1,
        worst[0].2,
        worst[0].3,
        worst[1].0,
        worst[1].1,
        worst[1].2,
        worst[1].3
    );
    println!(
        "complex RMS |α/α_hyst − 1|, 50–2500 Hz: causal equivalent {:.3}, shipped set {:.3}, \
         tests' fit {:.3}",
        rms[0], rms[1], rms[2]
    );
    assert!(worst[1].0 < 3.0 && worst[1].2 < 25.0, "{:?}", worst[1]);
    assert!(worst[0].0 < 6.0 && worst[0].2 < 30.0, "{:?}", worst[0]);
    assert!(rms[0] < rms[1] && rms[0] < rms[2], "{rms:?}");
}

/// The FE track computes the receptance of the new damping form too, and
/// agrees with the analytic model as for the other forms
/// (tests/track_receptance.rs: ≤ 1 % below 600 Hz, ≤ 4 % to 3 kHz).
#[test]
fn fe_track_receptance_of_the_equivalent_agrees_with_the_analytic_model() {
    let eq = &equivalent().track;
    let p = ReceptanceProblem {
        track: eq.clone(),
        positions_m: vec![0.0, 0.5 * BAY_M],
        freq_hz: vec![2.0, 20.0, 100.0, 300.0, 1000.0, 2500.0],
    };
    let a = periodic(&p).expect("analytic");
    let fe = fe_receptance(&p, FeOptions::default()).expect("fe");
    for i in 0..2 {
        for (j, &f) in p.freq_hz.iter().enumerate() {
            let e = (fe.alpha[i][j] / a.alpha[i][j] - 1.0).norm();
            println!("x={} f={f}: FE vs analytic {e:.2e}", p.positions_m[i]);
            assert!(
                e < if f < 600.0 { 0.01 } else { 0.04 },
                "x={} f={f}: {e}",
                p.positions_m[i]
            );
        }
    }
}

/// Time domain against frequency domain: a harmonic force on the FE track
/// of the equivalent, integrated with Newmark and the branch recursion,
/// gives the receptance (as tests/reference.rs for a viscous track).
/// Measured 5e-4 (50 Hz, 6 cycles of measurement) and 7e-5 (400 Hz); 1 %
/// as there (period error, mesh, transient).
#[test]
fn maxwell_branches_in_time_give_the_frequency_domain_receptance() {
    let eq = &equivalent().track;
    let opts = ReferenceOptions {
        margin_bays: 15,
        ..ReferenceOptions::default()
    };
    for (x, f) in [(0.0, 50.0), (0.3, 400.0)] {
        let cycles = (0.12 * f) as usize;
        let got =
            harmonic_receptance(eq, x, f, cycles / 4, cycles, cycles / 4, &opts).expect("harmonic");
        let want = receptance(eq, &[x], &[f])[0][0];
        let rel = (got / want - 1.0).norm();
        println!("x={x} f={f}: time domain {got:.4e}, frequency domain {want:.4e} ({rel:.1e})");
        assert!(rel < 0.01, "x={x} f={f}: {got} vs {want}");
    }
}

/// The paper's flat, first met over the sleeper at 3L = 1.8 m, 24 m/s;
/// run from x₀ to x₀ + length.
fn flat_run(x0: f64, length_m: f64) -> Run {
    Run {
        x_start_m: x0,
        length_m,
        ..paper_run(24.0, 5.0 * BAY_M, paper_flat(3.0 * BAY_M))
    }
}

/// Peak and lowest force (kN), number and total length (mm) of contact
/// losses.
fn figures(r: &SimResult) -> (f64, f64, usize, f64) {
    let s = &r.summary;
    let lost: f64 = s
        .contact_losses
        .iter()
        .map(|l| l.end_x_m.unwrap_or(f64::NAN) - l.start_x_m)
        .sum();
    (
        s.max_force_n * 1e-3,
        s.min_force_n * 1e-3,
        s.contact_losses.len(),
        lost * 1e3,
    )
}

fn fast(fit: &TrackFit, run: &Run) -> SimResult {
    MovingTrack::new(fit, TrackForm::default())
        .expect("track")
        .simulate(run)
        .expect("run")
}

/// The FE reference's run of the flat: from x₀ = L (the fast model wants
/// two bays of run-in before the flat) over 3 bays to 2.4 m, 10 bays of
/// margin. Against the full run (x₀ = 0, 5 bays, 40 bays of margin) this
/// moves the peak by 5e-6 and the contact loss by 0.01 mm
/// (`short_run_and_margin_do_not_move_the_flat_peak`); the mesh and step
/// (24 elements per bay, 10 µs) are converged: 48 and 5 µs move the peak by
/// 0.02 % (measured once, ~30 s).
const FE_RUN: (f64, f64) = (BAY_M, 3.0 * BAY_M);

fn fe_options() -> ReferenceOptions {
    ReferenceOptions {
        margin_bays: 10,
        ..ReferenceOptions::default()
    }
}

/// The paper's flat: the FE reference on the causal equivalent against the
/// fast model on the shipped set, the tests' fit and a fit of the
/// equivalent. Measured (peak, lowest force, contact losses):
///
/// | model                                        | peak kN | min kN | losses, total |
/// |----------------------------------------------|---------|--------|---------------|
/// | FE, causal equivalent                        | 490.8   | 0      | 2, 103.6 mm   |
/// | fast, shipped set (hysteretic)               | 499.8   | 0      | 3, 115.7 mm   |
/// | fast, tests' fit (hysteretic)                | 548.1   | 0      | 2, 119.7 mm   |
/// | fast, `generate` fit of the equivalent (n=14)| 487.4   | 0      | 2, 103.0 mm   |
///
/// The shipped set is within 1.8 % of the causal equivalent's FE peak;
/// the tests' fit is 11.7 % above it. Equivalents fitted over 10, 20, 35
/// or 50 Hz – 2.5 kHz instead of 5 Hz (closer above 50 Hz, further below)
/// give 489.3, 485.5, 480.7 and 477.8 kN: the causal truth of a hysteretic
/// track is itself uncertain by ~3 %, the shipped set is +1.8 … +4.6 %
/// above it and the tests' fit +11.7 … +14.7 %.
#[test]
fn paper_flat_fe_of_the_equivalent_against_the_fits() {
    let eq = &equivalent().track;
    let run = flat_run(FE_RUN.0, FE_RUN.1);
    let t0 = std::time::Instant::now();
    let fe = simulate_reference(eq, &run, &fe_options()).expect("reference");
    let fe_s = t0.elapsed().as_secs_f64();
    let shipped = fast(&shipped_set("correa2012-table1").track_fit(), &run);
    let tests = fast(table1_fit(), &run);
    let set = generate(eq, &GenerateOptions::default()).expect("fit of the equivalent");
    let own = fast(&set.track_fit(), &run);
    let f_fe = figures(&fe);
    println!("FE, causal equivalent ({fe_s:.1} s): {f_fe:?}");
    for (name, r) in [
        ("fast, shipped set", &shipped),
        ("fast, tests' fit", &tests),
        (
            &*format!("fast, fit of the equivalent (order {})", set.order),
            &own,
        ),
    ] {
        let f = figures(r);
        println!(
            "{name}: {f:?}, peak {:+.2} % against the FE",
            100.0 * (f.0 / f_fe.0 - 1.0)
        );
    }
    let rel = |r: &SimResult| figures(r).0 / f_fe.0 - 1.0;
    // Every model loses contact and hits the rail: the lowest force is 0.
    for r in [&fe, &shipped, &tests, &own] {
        assert_eq!(r.summary.min_force_n, 0.0);
        assert!(!r.summary.contact_losses.is_empty());
    }
    // The fast model reproduces the FE on the same causal track: within
    // 1.5 % (measured −0.7 %), contact loss within 3 mm (measured 0.6 mm).
    assert!(rel(&own).abs() < 0.015, "own fit {}", rel(&own));
    assert!((figures(&own).3 - f_fe.3).abs() < 3.0);
    // The shipped set is within 3 % of the causal equivalent's FE peak
    // (measured +1.8 %): the spread of reasonable equivalents is itself
    // ~3 % (above), so 3 % is what can be claimed.
    assert!(rel(&shipped).abs() < 0.03, "shipped {}", rel(&shipped));
    // The tests' fit overestimates it by more than 8 % (measured +11.7 %):
    // the shipped set is the closer one by far.
    assert!(rel(&tests) > 0.08, "tests' fit {}", rel(&tests));
    assert!(rel(&shipped).abs() < 0.25 * rel(&tests).abs());
}

/// The paper's weld at 80 km/h (deepest point 10 cm before the sleeper at
/// 2.4 m), peak and lowest force after the run-in. Measured: FE 119.6 /
/// 91.6 kN; shipped set 123.1 / 88.7 (+3.0 % / −3.2 %); tests' fit 121.7 /
/// 90.1 (+1.8 % / −1.6 %). Here, lower in frequency than the flat, the
/// tests' fit is the closer by ~1.3 points; both are within 5 % (and the
/// 20 Hz and 50 Hz equivalents give 118.6 / 92.3 and 117.5 / 93.5 kN).
#[test]
fn paper_weld_fe_of_the_equivalent_against_the_fits() {
    let eq = &equivalent().track;
    let run = paper_run(80.0 / 3.6, 6.0 * BAY_M, Irregularity::Weld(table1_weld()));
    let fe = simulate_reference(eq, &run, &fe_options()).expect("reference");
    let shipped = fast(&shipped_set("correa2012-table1").track_fit(), &run);
    let tests = fast(table1_fit(), &run);
    let after = |r: &SimResult| {
        let s = &r.series;
        let lo = (0..s.len())
            .filter(|&k| s.x_m[k] >= 2.0 * BAY_M)
            .map(|k| s.force_n[k])
            .fold(f64::INFINITY, f64::min);
        (r.summary.max_force_n * 1e-3, lo * 1e-3)
    };
    let fe_f = after(&fe);
    println!("FE, causal equivalent: peak, lowest {fe_f:?} kN");
    for (name, r) in [("shipped set", &shipped), ("tests' fit", &tests)] {
        let f = after(r);
        println!(
            "{name}: {f:?} kN ({:+.2} %, {:+.2} %)",
            100.0 * (f.0 / fe_f.0 - 1.0),
            100.0 * (f.1 / fe_f.1 - 1.0)
        );
        // Both within 5 % on the peak and the lowest force (measured ≤ 3.2 %).
        assert!((f.0 / fe_f.0 - 1.0).abs() < 0.05, "{name} peak");
        assert!((f.1 / fe_f.1 - 1.0).abs() < 0.05, "{name} lowest");
    }
}

/// The shortened FE run of the flat tests against the full one (x₀ = 0,
/// 5 bays, 40 bays of margin, ~8 s): the peak within 0.5 % (measured
/// 5e-6), the contact loss within 2 mm (measured 0.01 mm). Ignored in CI
/// (it runs the full reference); run with `-- --ignored`.
#[test]
#[ignore]
fn short_run_and_margin_do_not_move_the_flat_peak() {
    let eq = &equivalent().track;
    let short =
        simulate_reference(eq, &flat_run(FE_RUN.0, FE_RUN.1), &fe_options()).expect("short");
    let full = simulate_reference(
        eq,
        &flat_run(0.0, 5.0 * BAY_M),
        &ReferenceOptions::default(),
    )
    .expect("full");
    let (s, f) = (figures(&short), figures(&full));
    println!("short {s:?}, full {f:?}");
    assert!((s.0 / f.0 - 1.0).abs() < 0.005);
    assert!((s.3 - f.3).abs() < 2.0);
}

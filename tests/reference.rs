#![cfg(not(target_arch = "wasm32"))]
//! The FE moving-wheel reference against itself (mesh and time-step
//! convergence, track length) and against the frequency-domain receptance.

use wheelrail::fixtures::{pieringer_flat, pieringer_run};
use wheelrail::irregularity::Irregularity;
use wheelrail::reference::{
    ReferenceError, ReferenceOptions, harmonic_receptance, simulate_reference,
};
use wheelrail::simulate::moving::Run;
use wheelrail::track::Track;
use wheelrail::track::receptance::{ReceptanceProblem, periodic};

fn pieringer() -> Track {
    Track::standard("pieringer2008").expect("track")
}

/// A run at `kmh` over `bays` bays of `pieringer2008` (0.65 m).
fn run(kmh: f64, irregularity: Irregularity, bays: f64) -> Run {
    pieringer_run(kmh / 3.6, bays * 0.65, irregularity)
}

/// Max − min of the force over the last bay of the run (after run-in).
fn last_bay_fluctuation(r: &wheelrail::simulate::moving::SimResult) -> f64 {
    let n = r.series.len();
    let k = n - (0.65 / 0.0025) as usize;
    let s = &r.series.force_n[k..];
    s.iter().cloned().fold(f64::MIN, f64::max) - s.iter().cloned().fold(f64::MAX, f64::min)
}

/// Halving the element length and the time step together changes the
/// flat's peak force by < 1 % and the smooth-rail sleeper-passing
/// fluctuation by < 2 % (the convergence goal). Measured at
/// 100 km/h: peak 197.1 → 197.2 kN, fluctuation 4.83 → 4.88 kN.
#[test]
fn mesh_and_time_step_convergence() {
    let coarse = ReferenceOptions::default();
    let fine = ReferenceOptions {
        elements_per_bay: 2 * coarse.elements_per_bay,
        dt_s: coarse.dt_s / 2.0,
        ..coarse
    };
    let flat = pieringer_flat(2.0 * 0.65);
    let t = pieringer();
    let (a, b) = (
        simulate_reference(&t, &run(100.0, flat.clone(), 3.0), &coarse).expect("coarse"),
        simulate_reference(&t, &run(100.0, flat, 3.0), &fine).expect("fine"),
    );
    let dp = (a.summary.max_force_n / b.summary.max_force_n - 1.0).abs();
    println!(
        "flat peak {:.2} / {:.2} kN",
        a.summary.max_force_n / 1e3,
        b.summary.max_force_n / 1e3
    );
    assert!(dp < 0.01, "flat peak changes by {dp:e}");
    let (a, b) = (
        simulate_reference(&t, &run(100.0, Irregularity::None, 3.0), &coarse).expect("coarse"),
        simulate_reference(&t, &run(100.0, Irregularity::None, 3.0), &fine).expect("fine"),
    );
    let (fa, fb) = (last_bay_fluctuation(&a), last_bay_fluctuation(&b));
    println!("smooth fluctuation {:.3} / {:.3} kN", fa / 1e3, fb / 1e3);
    assert!((fa / fb - 1.0).abs() < 0.02, "fluctuation {fa} vs {fb}");
    // The sleeper-passing fluctuation is real, not mesh noise: several kN.
    assert!(fb > 2e3 && fb < 20e3, "{fb} N");
}

/// The rail ends are far enough: doubling the margin changes nothing that
/// matters (< 0.1 % on the smooth-rail force).
#[test]
fn rail_end_reflections_do_not_reach_the_run() {
    let t = pieringer();
    let base = ReferenceOptions::default();
    let long = ReferenceOptions {
        margin_bays: 2 * base.margin_bays,
        ..base
    };
    let r = run(180.0, Irregularity::None, 3.0);
    let (a, b) = (
        simulate_reference(&t, &r, &base).expect("base"),
        simulate_reference(&t, &r, &long).expect("long"),
    );
    let worst = a
        .series
        .force_n
        .iter()
        .zip(&b.series.force_n)
        .map(|(p, q)| (p - q).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-3 * 117.7e3, "max force difference {worst} N");
}

/// A small harmonic force at a fixed point, integrated in time on the FE
/// track, gives the steady amplitude of the frequency-domain receptance.
/// Newmark's period error (ωΔt)²/12 is ≤ 3e-4 here and the FE mesh error
/// ≤ 1e-3 (tests/track_receptance.rs); 1 % covers both and the residual
/// transient.
#[test]
fn harmonic_force_gives_the_receptance() {
    let t = pieringer();
    let opts = ReferenceOptions {
        margin_bays: 30,
        ..ReferenceOptions::default()
    };
    for (x, f) in [(0.0, 100.0), (0.325, 400.0), (0.1, 900.0)] {
        let cycles = (0.25 * f) as usize; // 0.25 s of forcing
        let got =
            harmonic_receptance(&t, x, f, cycles / 5, cycles, cycles / 5, &opts).expect("harmonic");
        let want = periodic(&ReceptanceProblem {
            track: t.clone(),
            positions_m: vec![x],
            freq_hz: vec![f],
        })
        .expect("receptance")
        .alpha[0][0];
        let rel = (got.norm() / want.norm() - 1.0).abs();
        println!(
            "x={x} f={f}: |α| time domain {:.4e}, frequency domain {:.4e} ({rel:.2e})",
            got.norm(),
            want.norm()
        );
        assert!(rel < 0.01, "x={x} f={f}: {got} vs {want}");
        assert!(
            (got.arg() - want.arg()).abs() < 0.02,
            "phase {} vs {}",
            got.arg(),
            want.arg()
        );
    }
}

/// Hysteretic tracks have no exact time-domain model: refused, naming the
/// field.
#[test]
fn hysteretic_track_is_refused() {
    let t = Track::standard("correa2012-table1").expect("track");
    let e = simulate_reference(
        &t,
        &run(80.0, Irregularity::None, 3.0),
        &ReferenceOptions::default(),
    )
    .unwrap_err();
    assert!(
        matches!(
            e,
            ReferenceError::NotCausal {
                field: "rail.damping"
            }
        ),
        "{e}"
    );
    assert!(e.to_string().contains("causal"));
    let mut bad = run(80.0, Irregularity::None, 3.0);
    bad.speed_m_per_s = -1.0;
    assert!(simulate_reference(&pieringer(), &bad, &ReferenceOptions::default()).is_err());
}

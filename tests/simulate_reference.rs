//! The fast model on every track path against the FE moving-wheel reference
//! (`wheelrail::reference`) on `pieringer2008` (causal damping, so the FE
//! model is exact in time), 100 km/h, W = 117.7 kN, m_w = 592.5 kg: the
//! smooth rail (sleeper-passing fluctuation) and a 0.9 mm × 100 mm flat.
//! This is the measurement that picks the default residue placement.
//! Takes ~10 s (two FE runs).
#![cfg(not(target_arch = "wasm32"))]

use crate::simulate_common;
use simulate_common::*;
use wheelrail::fixtures::{pieringer_flat, pieringer_run, vector_fit};
use wheelrail::irregularity::Irregularity;
use wheelrail::reference::{ReferenceOptions, simulate_reference};
use wheelrail::simulate::moving::{MovingTrack, Run, SimResult, TrackForm};
use wheelrail::track::Track;

const OUT_M: f64 = 0.0025;

/// 100 km/h over `bays` bays, 2.5 mm output.
fn run(l: f64, irregularity: Irregularity, bays: f64) -> Run {
    Run {
        output_step_m: OUT_M,
        ..pieringer_run(100.0 / 3.6, bays * l, irregularity)
    }
}

/// Figures after the 2-bay run-in: (max − min force, RMS force difference,
/// RMS rail difference) against the reference.
fn compare(res: &SimResult, reference: &SimResult, l: f64) -> (f64, f64, f64) {
    let k0 = (2.0 * l / OUT_M).round() as usize;
    let n = res.series.len().min(reference.series.len());
    let f = &res.series.force_n[k0..n];
    let fluct =
        f.iter().cloned().fold(f64::MIN, f64::max) - f.iter().cloned().fold(f64::MAX, f64::min);
    let rms = |a: &[f64], b: &[f64]| {
        (a[k0..n]
            .iter()
            .zip(&b[k0..n])
            .map(|(x, y)| (x - y).powi(2))
            .sum::<f64>()
            / (n - k0) as f64)
            .sqrt()
    };
    (
        fluct,
        rms(&res.series.force_n, &reference.series.force_n),
        rms(&res.series.rail_m, &reference.series.rail_m),
    )
}

#[test]
fn every_path_against_the_fe_reference_and_the_split_is_the_closest() {
    let track = Track::standard("pieringer2008").expect("track");
    let l = track.sleeper_spacing_m;
    // 9 sections over the half bay (with 5 the residue interpolation
    // error, ~10 % on the fluctuation, hides the placement), order 14.
    let fit = vector_fit(&track, 9);
    let flat = pieringer_flat(2.0 * l);
    for (case, irr, bays) in [("smooth", Irregularity::None, 6.0), ("flat", flat, 4.0)] {
        let r = run(l, irr, bays);
        let reference =
            simulate_reference(&track, &r, &ReferenceOptions::default()).expect("reference");
        let (fl_ref, _, _) = compare(&reference, &reference, l);
        println!(
            "{case} FE: peak {:.2} kN, fluctuation {:.3} kN",
            reference.summary.max_force_n * 1e-3,
            fl_ref * 1e-3
        );
        let mut figures = Vec::new();
        for (name, form) in FORMS {
            let res = MovingTrack::new(&fit, form)
                .expect("track")
                .simulate(&r)
                .expect("run");
            let (fl, rms_f, rms_y) = compare(&res, &reference, l);
            let dpeak = res.summary.max_force_n / reference.summary.max_force_n - 1.0;
            println!(
                "  {name}: peak {:+.2} %, fluctuation {:+.1} %, RMS Δf {:.3} kN, RMS Δy {:.2} µm",
                100.0 * dpeak,
                100.0 * (fl / fl_ref - 1.0),
                rms_f * 1e-3,
                rms_y * 1e6
            );
            // Every path: peak within 1 % (measured ≤ 0.5 %).
            assert!(dpeak.abs() < 0.01, "{case} {name}: peak {dpeak}");
            figures.push((form, fl / fl_ref - 1.0, rms_f, rms_y));
        }
        let split = figures
            .iter()
            .find(|f| f.0 == TrackForm::default())
            .expect("default form among FORMS");
        let input = figures[1];
        if case == "smooth" {
            // Sleeper-passing fluctuation: every path within 15 % (measured
            // −3 … +7 %), the default split within 3 % (measured +0.6 %).
            for f in &figures {
                assert!(f.1.abs() < 0.15, "{case} {:?}: {}", f.0, f.1);
            }
            assert!(split.1.abs() < 0.03, "split fluctuation {}", split.1);
        }
        // The split's rail displacement is closer to the FE than the input
        // side's, and its force no further (measured 0.66 vs 1.47 µm and
        // 0.13 vs 0.20 kN on the smooth rail).
        assert!(
            split.3 < input.3,
            "{case}: RMS Δy split {} input {}",
            split.3,
            input.3
        );
        assert!(
            split.2 <= input.2,
            "{case}: RMS Δf split {} input {}",
            split.2,
            input.2
        );
    }
}

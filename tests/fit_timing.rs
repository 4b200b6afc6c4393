#![cfg(not(target_arch = "wasm32"))]
//! Timings of full-bay fits (run in release: `cargo test --release --test
//! native fit_timing:: -- --ignored --nocapture`). Ignored by default: timings are
//! only meaningful in release builds on an idle machine.

use crate::fit_common;

use fit_common::{LumpedTrack, log_lines, worst_mag_db};
use std::time::Instant;
use wheelrail::fit::{FitOptions, Method, OrderSelection, RfpGaOptions, VectorFitOptions, fit};

#[test]
#[ignore]
fn vector_fitting_full_bay() {
    let problem = LumpedTrack::hysteretic().problem(&log_lines(400, 2.0, 3000.0), 9);
    for order in [
        OrderSelection::Fixed { order: 12 },
        OrderSelection::Fixed { order: 16 },
        OrderSelection::Fixed { order: 20 },
        OrderSelection::default(),
    ] {
        let opts = FitOptions {
            method: Method::VectorFitting(VectorFitOptions::default()),
            order: order.clone(),
            ..FitOptions::default()
        };
        let t = Instant::now();
        let r = fit(&problem, &opts).unwrap();
        let dt = t.elapsed();
        let db = r.sections.iter().map(worst_mag_db).fold(0.0, f64::max);
        println!(
            "VF 9 sections × 400 lines, {order:?}: order {}, {} iterations ({:?}), {dt:?}, worst |mag err| {db:.3} dB",
            r.order, r.iterations, r.status
        );
    }
}

#[test]
#[ignore]
fn rfp_ga_full_bay() {
    let problem = LumpedTrack::hysteretic().problem(&log_lines(300, 2.0, 3000.0), 9);
    let opts = FitOptions {
        method: Method::RfpGa(RfpGaOptions::default()),
        ..FitOptions::default()
    };
    let t = Instant::now();
    let r = fit(&problem, &opts).unwrap();
    let dt = t.elapsed();
    let db = r.sections.iter().map(worst_mag_db).fold(0.0, f64::max);
    let evals: usize = r.ga.iter().map(|g| g.evaluations).sum();
    println!(
        "RFP-GA 9 sections × 300 lines (defaults): order {}, {evals} GA fits, {dt:?}, worst |mag err| {db:.3} dB",
        r.order
    );
}

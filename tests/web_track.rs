#![cfg(target_arch = "wasm32")]
//! The track core in the browser: the same receptance checks as natively, run
//! in Chromium by `wasm-pack test`, so the numbers a page shows are the ones
//! the native tests vouch for. Compared with tolerances, never bit for bit.

use wasm_bindgen_test::wasm_bindgen_test;
use wheelrail::C64;
use wheelrail::track::Track;
use wheelrail::track::receptance::{
    ReceptanceProblem, SupportTruncation, logspace, periodic, static_compliance, truncated,
};

fn rel(a: C64, b: C64) -> f64 {
    (a - b).norm() / b.norm()
}

/// The infinite support sum equals the explicit auto-N sum in wasm too.
#[wasm_bindgen_test]
fn infinite_and_truncated_sums_agree_in_the_browser() {
    let t = Track::standard("correa2012-table1").expect("track");
    let l = t.sleeper_spacing_m;
    let p = ReceptanceProblem {
        track: t,
        positions_m: vec![0.0, 0.5 * l],
        freq_hz: logspace(10.0, 2500.0, 8),
    };
    let a = periodic(&p).expect("periodic");
    let b = truncated(&p, SupportTruncation::default()).expect("truncated");
    for i in 0..2 {
        for j in 0..8 {
            // Same tolerance as natively: neglected reactions are 1e-6 of the
            // largest and act through a decaying Green's function.
            assert!(rel(a.alpha[i][j], b.alpha[i][j]) < 1e-9);
        }
    }
}

/// The low-frequency limit in wasm: α(1 mHz) → static compliance.
#[wasm_bindgen_test]
fn static_limit_in_the_browser() {
    let t = Track::standard("pieringer2008").expect("track");
    let s = static_compliance(&t, 0.0, 40).expect("static");
    let p = ReceptanceProblem {
        track: t,
        positions_m: vec![0.0],
        freq_hz: vec![0.001],
    };
    let a = periodic(&p).expect("periodic");
    // Viscous damping closes the gap linearly in f: 7e-6 at 1 mHz.
    assert!(rel(a.alpha[0][0], s) < 1e-5);
    // Static compliance of this track, from the native run (7.4008e-9 m/N),
    // to 1e-6: the platforms' libm may differ in the last bits.
    assert!((s.re - 7.400_818_537e-9).abs() < 1e-6 * 7.4e-9);
}

//! Shared helpers of the `track_*` integration tests: the analytic-vs-FE
//! comparison and its tolerances.
#![allow(dead_code)]

use wheelrail::C64;
use wheelrail::track::Track;
use wheelrail::track::receptance::{Receptance, ReceptanceProblem};

/// The analytic model against the FE track: the band split (Hz) and the
/// largest relative magnitude error below it and above it (to 3 kHz). The
/// FE's shear-dominated elements converge as h², so the error grows with
/// frequency: ≤ 4e-4 below 600 Hz and ≤ 3 % to 3 kHz measured on the
/// periodic tracks with the default mesh.
pub const FE_SPLIT_HZ: f64 = 600.0;
/// See [`FE_SPLIT_HZ`].
pub const FE_LOW_TOL: f64 = 0.01;
/// See [`FE_SPLIT_HZ`].
pub const FE_HIGH_TOL: f64 = 0.04;

/// The largest |(|α_a| / |α_fe| − 1)| over every position, below and above
/// [`FE_SPLIT_HZ`].
pub fn fe_band_errors(a: &Receptance, fe: &Receptance) -> (f64, f64) {
    let (mut low, mut high) = (0.0f64, 0.0f64);
    for (ra, rf) in a.alpha.iter().zip(&fe.alpha) {
        for ((x, y), &f) in ra.iter().zip(rf).zip(&a.freq_hz) {
            let e = (x.norm() / y.norm() - 1.0).abs();
            if f < FE_SPLIT_HZ {
                low = low.max(e);
            } else {
                high = high.max(e);
            }
        }
    }
    (low, high)
}

/// A receptance problem.
pub fn problem(track: &Track, positions_m: Vec<f64>, freq_hz: Vec<f64>) -> ReceptanceProblem {
    ReceptanceProblem {
        track: track.clone(),
        positions_m,
        freq_hz,
    }
}

/// |a − b| / |b|.
pub fn rel(a: C64, b: C64) -> f64 {
    (a - b).norm() / b.norm()
}

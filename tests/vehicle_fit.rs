//! The fit of the receptance matrix between two contacts 2.5 m apart on
//! `pieringer2008`: common poles over the three entries and the sections of
//! a bay; stable, reciprocal by construction, exact statics; its error per
//! entry in magnitude and phase against the closed form at lines between
//! the fitted ones.
#![cfg(not(target_arch = "wasm32"))]

use wheelrail::fit::matrix::{bay_problem, entry_errors, fit_matrix};
use wheelrail::track::Track;
use wheelrail::track::receptance::logspace;

#[test]
fn matrix_fit_is_stable_static_exact_and_measured_per_entry() {
    let track = Track::standard("pieringer2008").expect("track");
    let problem = bay_problem(&track, &[0.0, 2.5], 0.0, 5, 160);
    let check = wheelrail::track::matrix::MatrixProblem {
        freq_hz: logspace(5.3, 2450.0, 97),
        ..problem.clone()
    };
    // Measured (5 sections, 160 lines 5–2500 Hz; checked at 97 other
    // lines): order 16 leaves 0.4 dB / 4.4° on α12, order 24 0.04 dB /
    // 0.4°, order 32 < 0.01 dB / 0.05°. The transfer entry's delay (several
    // turns of phase at 1–2.5 kHz over 2.5 m) needs no separate term: the
    // common poles already carry the waves' phase.
    for (order, max_db, max_deg) in [(16, 1.0, 6.0), (24, 0.1, 1.0), (32, 0.02, 0.1)] {
        let fit = fit_matrix(&problem, order).expect("fit");
        assert!(fit.model.max_real_part() < 0.0, "unstable poles");
        let errors = entry_errors(&fit, &check).expect("errors");
        for e in &errors {
            let bands: Vec<String> = e
                .bands
                .iter()
                .map(|b| match b.worst {
                    Some((db, ph)) => {
                        format!("{}-{} Hz {db:.3} dB {ph:.2}°", b.band_hz.0, b.band_hz.1)
                    }
                    None => String::new(),
                })
                .collect();
            println!(
                "order {order}, α{}{}: static {:.1e}; {}",
                e.entry.0 + 1,
                e.entry.1 + 1,
                e.static_error,
                bands.join(", ")
            );
            // The static line is an equality constraint of the fit.
            assert!(e.static_error < 1e-9, "static {:.2e}", e.static_error);
            for b in &e.bands {
                let (db, deg) = b.worst.expect("lines in every band");
                assert!(db < max_db && deg < max_deg, "order {order}, {e:?}");
            }
        }
    }
}

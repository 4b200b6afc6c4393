//! Property tests: fitted poles are always strictly stable, and no input,
//! however malformed, makes the fitting panic.
#![cfg(not(target_arch = "wasm32"))]

use crate::fit_common;

use proptest::prelude::*;
use rand::{RngExt, SeedableRng};
use std::f64::consts::PI;
use wheelrail::C64;
use wheelrail::fit::{
    FitOptions, FitProblem, Method, OrderSelection, ParetoPick, PoleResidueModel, RfpGaOptions,
    SectionResidues, VectorFitOptions, fit,
};

/// A random stable model: `pairs` (f Hz, ζ), real poles (Hz), residues
/// from a seed; data = model × (1 + noise·N(0,1)-ish) on `lines` lines.
fn random_problem(
    pairs: &[(f64, f64)],
    reals: &[f64],
    sections: usize,
    lines: usize,
    noise: f64,
    seed: u64,
) -> FitProblem {
    let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
    let pair_poles: Vec<[f64; 2]> = pairs
        .iter()
        .map(|&(f, z)| {
            let w = 2.0 * PI * f;
            [-z * w, w * (1.0 - z * z).sqrt()]
        })
        .collect();
    let real_poles: Vec<f64> = reals.iter().map(|f| -2.0 * PI * f).collect();
    let model = PoleResidueModel {
        sections: (0..sections)
            .map(|_| SectionResidues {
                real: real_poles
                    .iter()
                    .map(|p| -p * 1e-9 * rng.random_range(-1.0..1.0))
                    .collect(),
                pairs: pair_poles
                    .iter()
                    .map(|p| {
                        let m = 1e-9 * p[1] * rng.random_range(0.01..1.0);
                        let ph: f64 = rng.random_range(-PI..PI);
                        [m * ph.cos(), m * ph.sin()]
                    })
                    .collect(),
                direct: 0.0,
            })
            .collect(),
        real_poles,
        pair_poles,
    };
    let freqs = fit_common::lines(lines, 4000.0);
    let responses = (0..sections)
        .map(|j| {
            freqs
                .iter()
                .map(|f| {
                    let g = model.eval(j, 2.0 * PI * f).unwrap();
                    let n = C64::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
                    g * (C64::new(1.0, 0.0) + n * noise)
                })
                .collect()
        })
        .collect();
    FitProblem {
        freqs_hz: freqs,
        responses,
        weights: None,
    }
}

fn tiny_ga() -> RfpGaOptions {
    RfpGaOptions {
        population: 4,
        generations: 2,
        ..RfpGaOptions::default()
    }
}

proptest! {
    // Each case runs two full fits; 32 cases keep this to seconds.
    #![proptest_config(ProptestConfig::with_cases(32))]

    #[test]
    fn fitted_poles_are_strictly_stable(
        pairs in prop::collection::vec((20.0..3000.0f64, 0.005..0.5f64), 1..5),
        reals in prop::collection::vec(20.0..3000.0f64, 0..3),
        sections in 1usize..4,
        lines in 40usize..120,
        noise in prop_oneof![Just(0.0), 1e-4..0.05f64],
        order in 1usize..14,
        seed in any::<u64>(),
    ) {
        let problem = random_problem(&pairs, &reals, sections, lines, noise, seed);
        for method in [
            Method::VectorFitting(VectorFitOptions { max_iterations: 10, ..VectorFitOptions::default() }),
            Method::RfpGa(tiny_ga()),
        ] {
            let opts = FitOptions {
                method,
                order: OrderSelection::Fixed { order },
                ..FitOptions::default()
            };
            let r = fit(&problem, &opts);
            prop_assert!(r.is_ok(), "valid data must fit: {:?}", r.err());
            let r = r.unwrap();
            prop_assert!(r.model.max_real_part() < 0.0, "max Re p = {}", r.model.max_real_part());
            for s in &r.sections {
                let st = s.static_fit.as_ref().unwrap();
                prop_assert!(st.error_pct.abs() < 0.5, "static error {} %", st.error_pct);
            }
        }
    }

    #[test]
    fn malformed_input_never_panics(
        freqs in prop::collection::vec(
            prop_oneof![
                Just(f64::NAN), Just(f64::INFINITY), Just(-1.0), Just(0.0),
                0.0..5000.0f64,
            ],
            0..10,
        ),
        responses in prop::collection::vec(
            prop::collection::vec(
                prop_oneof![
                    Just(C64::new(f64::NAN, 0.0)),
                    Just(C64::new(0.0, 0.0)),
                    (-1e-8..1e-8f64, -1e-8..1e-8f64).prop_map(|(a, b)| C64::new(a, b)),
                ],
                0..10,
            ),
            0..3,
        ),
        weights in prop::option::of(prop::collection::vec(
            prop::collection::vec(prop_oneof![Just(-1.0), Just(0.0), Just(f64::NAN), 0.0..10.0f64], 0..10),
            0..3,
        )),
        order in prop_oneof![
            (0usize..12).prop_map(|order| OrderSelection::Fixed { order }),
            (
                0usize..8,
                0usize..8,
                prop_oneof![Just(f64::NAN), Just(-1.0), 0.0..2.0f64],
                prop_oneof![Just(f64::NAN), Just(-1.0), Just(0.0), 0.0..5000.0f64],
            )
                .prop_map(|(a, b, t, f)| OrderSelection::Auto {
                    min_order: a,
                    max_order: b,
                    target_max_db: t,
                    from_hz: f,
                }),
        ],
        band in prop::option::of((prop_oneof![Just(f64::NAN), -10.0..5000.0f64], -10.0..5000.0f64)),
        rfp in any::<bool>(),
        factor in prop_oneof![Just(f64::NAN), Just(0.5), 1.0..2.0f64],
        population in 0usize..5,
        direct in any::<bool>(),
        min_decay in prop::option::of(prop_oneof![Just(f64::NAN), Just(-1.0), 0.0..100.0f64]),
    ) {
        let problem = FitProblem { freqs_hz: freqs, responses, weights };
        let method = if rfp {
            Method::RfpGa(RfpGaOptions {
                population,
                generations: 1,
                pick: ParetoPick::MinNormWithinError { factor },
                ..RfpGaOptions::default()
            })
        } else {
            Method::VectorFitting(VectorFitOptions { max_iterations: 3, ..VectorFitOptions::default() })
        };
        let opts = FitOptions {
            method,
            order,
            direct_term: direct,
            band_hz: band.map(|(a, b)| [a, b]),
            min_decay_rad_s: min_decay,
        };
        // Ok or Err are both fine; a panic fails the property.
        let _ = fit(&problem, &opts);
    }
}

//! Input validation (structured errors), options (user weights, band,
//! direct term, margin) and JSON round trips of the fitting API.

use crate::fit_common;

use fit_common::{LumpedTrack, known_model, lines, log_lines, sample, worst_mag_db};
use wheelrail::C64;
use wheelrail::fit::{
    BayModel, FitError, FitOptions, FitProblem, FitReport, Method, OrderSelection,
    PoleResidueModel, ResidueSide, VectorFitOptions, fit,
};

fn ok_problem() -> FitProblem {
    sample(&known_model(2), &lines(101, 4000.0))
}

fn fixed(order: usize) -> FitOptions {
    FitOptions {
        order: OrderSelection::Fixed { order },
        ..FitOptions::default()
    }
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test::wasm_bindgen_test)]
fn invalid_inputs_give_structured_errors() {
    let opts = fixed(4);
    let mut p = ok_problem();
    p.freqs_hz.clear();
    assert_eq!(fit(&p, &opts), Err(FitError::Empty { field: "freqs_hz" }));

    let mut p = ok_problem();
    p.responses.clear();
    assert_eq!(fit(&p, &opts), Err(FitError::Empty { field: "responses" }));

    let mut p = ok_problem();
    p.responses[1].pop();
    assert_eq!(
        fit(&p, &opts),
        Err(FitError::LengthMismatch {
            field: "responses",
            section: 1,
            expected: 101,
            found: 100
        })
    );

    let mut p = ok_problem();
    p.responses[0][7] = C64::new(f64::NAN, 0.0);
    assert_eq!(
        fit(&p, &opts),
        Err(FitError::NonFinite {
            field: "responses",
            section: 0,
            index: 7
        })
    );

    let mut p = ok_problem();
    p.freqs_hz[3] = f64::INFINITY;
    assert!(matches!(
        fit(&p, &opts),
        Err(FitError::NonFinite {
            field: "freqs_hz",
            index: 3,
            ..
        })
    ));

    let mut p = ok_problem();
    p.freqs_hz[0] = -1.0;
    assert!(matches!(
        fit(&p, &opts),
        Err(FitError::NonPositiveFrequency { index: 0, .. })
    ));

    let mut p = ok_problem();
    p.freqs_hz[5] = p.freqs_hz[4];
    assert!(matches!(
        fit(&p, &opts),
        Err(FitError::UnsortedFrequency { index: 5, .. })
    ));

    let mut p = ok_problem();
    p.weights = Some(vec![vec![1.0; 101], vec![1.0; 101]]);
    p.weights.as_mut().unwrap()[1][9] = -2.0;
    assert_eq!(
        fit(&p, &opts),
        Err(FitError::InvalidWeight {
            section: 1,
            index: 9,
            value: -2.0
        })
    );

    let p = ok_problem();
    let band = FitOptions {
        band_hz: Some([4100.0, 5000.0]),
        ..fixed(4)
    };
    assert_eq!(
        fit(&p, &band),
        Err(FitError::EmptyBand {
            f_lo_hz: 4100.0,
            f_hi_hz: 5000.0
        })
    );

    // 101 lines incl. 0 Hz: 201 real equations, at most (201 − 1)/2 = 100 poles.
    assert_eq!(
        fit(&p, &fixed(101)),
        Err(FitError::OrderTooHigh {
            order: 101,
            max: 100,
            lines: 101
        })
    );
    assert!(matches!(
        fit(&p, &fixed(0)),
        Err(FitError::InvalidOption { field: "order", .. })
    ));

    let bad_margin = FitOptions {
        min_decay_rad_s: Some(-1.0),
        ..fixed(4)
    };
    assert!(matches!(
        fit(&p, &bad_margin),
        Err(FitError::InvalidOption {
            field: "min_decay_rad_s",
            ..
        })
    ));

    // The automatic order's band start: finite, >= 0, not above the lines.
    for from_hz in [f64::NAN, -1.0, 4001.0] {
        let auto = FitOptions {
            order: OrderSelection::Auto {
                min_order: 2,
                max_order: 8,
                target_max_db: 0.5,
                from_hz,
            },
            ..FitOptions::default()
        };
        assert!(
            matches!(
                fit(&p, &auto),
                Err(FitError::InvalidOption {
                    field: "order.from_hz",
                    ..
                })
            ),
            "from_hz = {from_hz}"
        );
    }

    let model = known_model(2);
    assert_eq!(
        model.eval(5, 1.0),
        Err(FitError::SectionOutOfRange {
            section: 5,
            sections: 2
        })
    );
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test::wasm_bindgen_test)]
fn report_and_problem_round_trip_through_json() {
    /// serde_json without its `float_roundtrip` feature may parse a float
    /// 1 ulp off; values are compared to a few ulps.
    const ULPS: f64 = 4.0 * f64::EPSILON;
    let track = LumpedTrack::hysteretic();
    let problem = track.problem(&log_lines(80, 2.0, 3000.0), 2);
    let text = serde_json::to_string(&problem).unwrap();
    let back: FitProblem = serde_json::from_str(&text).unwrap();
    assert_eq!(back.freqs_hz.len(), problem.freqs_hz.len());
    for (a, b) in back
        .responses
        .iter()
        .flatten()
        .zip(problem.responses.iter().flatten())
    {
        assert!((a - b).norm() <= ULPS * b.norm());
    }

    let report = fit(&problem, &FitOptions::default()).unwrap();
    let text = serde_json::to_string(&report).unwrap();
    let back: FitReport = serde_json::from_str(&text).unwrap();
    assert_eq!(back.order, report.order);
    assert_eq!(back.status, report.status);
    assert_eq!(back.sections.len(), report.sections.len());
    for j in 0..2 {
        for f in [0.0, 10.0, 300.0, 1100.0] {
            let w = 2.0 * std::f64::consts::PI * f;
            let (a, b) = (
                back.model.eval(j, w).unwrap(),
                report.model.eval(j, w).unwrap(),
            );
            // Partial fractions of ~1-ulp-perturbed poles/residues.
            assert!((a - b).norm() <= 1e-12 * b.norm());
        }
    }

    let opts = FitOptions::default();
    let text = serde_json::to_string(&opts).unwrap();
    assert_eq!(serde_json::from_str::<FitOptions>(&text).unwrap(), opts);
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test::wasm_bindgen_test)]
fn direct_term_is_recovered() {
    /// Exact rational data with a direct term: recovered to rounding level.
    const TOL: f64 = 1e-8;
    let mut truth = known_model(2);
    truth.sections[0].direct = 4e-11;
    truth.sections[1].direct = -1e-11;
    let problem = sample(&truth, &lines(201, 4000.0));
    let opts = FitOptions {
        direct_term: true,
        ..fixed(14)
    };
    let r = fit(&problem, &opts).unwrap();
    let BayModel::SharedPoles(m) = &r.model else {
        panic!()
    };
    for j in 0..2 {
        let (d, t) = (m.sections[j].direct, truth.sections[j].direct);
        println!("section {j}: D = {d:.6e} (true {t:.6e})");
        assert!(((d - t) / t).abs() < TOL);
    }
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test::wasm_bindgen_test)]
fn band_and_user_weights_are_honoured() {
    let track = LumpedTrack::viscous();
    let freqs = log_lines(120, 2.0, 3000.0);
    let mut problem = track.problem(&freqs, 2);
    // Band: only lines in [0, 1500] Hz are fitted and reported.
    let opts = FitOptions {
        band_hz: Some([0.0, 1500.0]),
        ..FitOptions::default()
    };
    let r = fit(&problem, &opts).unwrap();
    assert!(r.freqs_hz.iter().all(|&f| f <= 1500.0));
    assert_eq!(r.freqs_hz[0], 0.0);
    approx::assert_relative_eq!(
        r.omega_ref_rad_s,
        2.0 * std::f64::consts::PI * r.freqs_hz.last().unwrap()
    );
    // User weights: uniform absolute weights (not relative) still fit exact
    // rational data.
    problem.weights = Some(vec![vec![1.0; freqs.len()]; 2]);
    let r = fit(&problem, &FitOptions::default()).unwrap();
    for s in &r.sections {
        // Exact data (viscous lumped track is rational of order 6).
        assert!(worst_mag_db(s) < 1e-6, "{}", worst_mag_db(s));
    }
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test::wasm_bindgen_test)]
fn stability_margin_is_respected() {
    // A generous margin of 60 rad/s: every pole of the fit decays at least
    // half as fast (the tolerance of the round trip, see `min_decay_rad_s`).
    let track = LumpedTrack::hysteretic();
    let problem = track.problem(&log_lines(150, 2.0, 3000.0), 2);
    for method in [
        Method::VectorFitting(VectorFitOptions::default()),
        Method::RfpGa(wheelrail::fit::RfpGaOptions {
            population: 6,
            generations: 2,
            ..Default::default()
        }),
    ] {
        let opts = FitOptions {
            method,
            min_decay_rad_s: Some(60.0),
            ..FitOptions::default()
        };
        let r = fit(&problem, &opts).unwrap();
        println!("max Re p = {:.2} rad/s", r.model.max_real_part());
        assert!(r.model.max_real_part() <= -30.0);
    }
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test::wasm_bindgen_test)]
fn per_section_models_convert_like_shared_ones() {
    // Each RFP section model converts to the same state-space layout as a
    // shared-pole model, and the output-side form keeps b fixed.
    let track = LumpedTrack::viscous();
    let problem = track.problem(&log_lines(100, 2.0, 3000.0), 2);
    let opts = FitOptions {
        method: Method::RfpGa(wheelrail::fit::RfpGaOptions {
            population: 4,
            generations: 1,
            ..Default::default()
        }),
        ..FitOptions::default()
    };
    let r = fit(&problem, &opts).unwrap();
    for j in 0..2 {
        let m: PoleResidueModel = r.model.section_model(j).unwrap();
        let ss = m.to_state_space(ResidueSide::Output).unwrap();
        for f in [0.0, 50.0, 1000.0] {
            let w = 2.0 * std::f64::consts::PI * f;
            let a = ss.eval(0, w).unwrap();
            let b = r.model.eval(j, w).unwrap();
            // Dense solve vs partial fractions, O(1) numbers: rounding only.
            assert!((a - b).norm() <= 1e-9 * b.norm());
        }
    }
}

/// The automatic order rule (`OrderSelection::Auto`): the search stops at the
/// first order whose worst-section max magnitude error from `from_hz` is
/// within the target, that order is chosen, and each trial's figure is the
/// error of the model returned at that order (for both methods the trial is
/// the full fit).
#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test::wasm_bindgen_test)]
fn automatic_order_is_the_first_meeting_the_target() {
    /// The report's per-band maxima and the trial's figure are computed from
    /// the same model on the same lines (the report from the pole–residue
    /// form, which agrees with the fit's own form to ~1e-8 relative).
    const SAME_DB: f64 = 1e-6;
    let problem = LumpedTrack::hysteretic().problem(&log_lines(150, 2.0, 3000.0), 2);
    let rfp = Method::RfpGa(wheelrail::fit::RfpGaOptions {
        population: 8,
        generations: 3,
        ..Default::default()
    });
    for method in [Method::VectorFitting(VectorFitOptions::default()), rfp] {
        let (target, from_hz) = (0.5, 100.0);
        let opts = FitOptions {
            method,
            order: OrderSelection::Auto {
                min_order: 2,
                max_order: 16,
                target_max_db: target,
                from_hz,
            },
            ..FitOptions::default()
        };
        let r = fit(&problem, &opts).unwrap();
        let trials: Vec<(usize, f64)> = r
            .order_trials
            .iter()
            .map(|t| (t.order, t.max_db.unwrap()))
            .collect();
        println!("{:?}: trials {trials:?}, chosen {}", r.method, r.order);
        let (last_n, last_e) = *trials.last().unwrap();
        assert!(last_e <= target, "target {target} dB not reached");
        assert!(trials[..trials.len() - 1].iter().all(|&(_, e)| e > target));
        assert_eq!(r.order, last_n);
        // The chosen model's worst error from 100 Hz (report bands 1..) is
        // the trial's figure.
        let worst = r
            .sections
            .iter()
            .flat_map(|s| s.bands.iter().filter(|b| b.f_lo_hz >= from_hz))
            .filter_map(|b| b.stats.as_ref().map(|st| st.mag_max_db))
            .fold(0.0, f64::max);
        approx::assert_abs_diff_eq!(worst, last_e, epsilon = SAME_DB);
    }
}

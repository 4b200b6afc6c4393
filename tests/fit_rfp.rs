//! The paper's method (RFP + damped Gauss–Newton + binary NSGA-II weights)
//! on an independent closed-form lumped track.

use crate::fit_common;

use fit_common::{LumpedTrack, log_lines, worst_mag_db};
use wheelrail::fit::{
    BayModel, FitError, FitOptions, GaErrorObjective, Method, MethodKind, OrderSelection,
    ParetoPick, RfpGaOptions, fit,
};

/// Static value tolerance required by the issue: 0.5 %.
const STATIC_TOL_PCT: f64 = 0.5;
/// Magnitude tolerance required by the issue: 1 dB over the whole band.
const MAG_TOL_DB: f64 = 1.0;

/// Smaller GA than the defaults so the test stays quick in debug builds;
/// the method is the same.
fn small_ga(seed: u64) -> RfpGaOptions {
    RfpGaOptions {
        population: 12,
        generations: 6,
        seed,
        ..RfpGaOptions::default()
    }
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test::wasm_bindgen_test)]
fn fits_a_hysteretic_lumped_track() {
    let track = LumpedTrack::hysteretic();
    let freqs = log_lines(300, 2.0, 3000.0);
    let problem = track.problem(&freqs, 3);
    // The default GA (population 20 × 12 generations), as shipped.
    let opts = FitOptions {
        method: Method::RfpGa(RfpGaOptions::default()),
        ..FitOptions::default()
    };
    let report = fit(&problem, &opts).unwrap();
    assert_eq!(report.method, MethodKind::RfpGa);
    let BayModel::PerSection(models) = &report.model else {
        panic!("RFP fits each section on its own");
    };
    assert_eq!(models.len(), 3);
    println!(
        "order {} (trials {:?}), status {:?}, max Re p = {:.3e} rad/s",
        report.order,
        report
            .order_trials
            .iter()
            .map(|t| (t.order, t.max_db))
            .collect::<Vec<_>>(),
        report.status,
        report.model.max_real_part()
    );
    assert!(report.model.max_real_part() < 0.0);
    for (j, s) in report.sections.iter().enumerate() {
        let st = s.static_fit.as_ref().unwrap();
        let db = worst_mag_db(s);
        let ph = s.overall.as_ref().unwrap().phase_max_deg;
        println!(
            "section {j}: static error {:.2e} %, data phase at 0 Hz {:.2}°, max |mag err| {db:.3} dB, max |phase err| {ph:.2}°, rms rel {:.3}",
            st.error_pct, st.data_phase_deg, s.rms_relative
        );
        assert!(st.error_pct.abs() < STATIC_TOL_PCT);
        assert!(st.phase_forced_zero, "hysteretic data has a complex α(0)");
        assert!(db < MAG_TOL_DB, "section {j}: {db} dB");
        let ga = &report.ga[j];
        assert!(!ga.front.is_empty() && ga.chosen < ga.front.len());
        assert_eq!(ga.weights.len(), freqs.len());
    }
    assert!(report.notes.iter().any(|n| n.contains("phase 0")));
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test::wasm_bindgen_test)]
fn ga_is_reproducible_for_a_seed() {
    let track = LumpedTrack::hysteretic();
    let freqs = log_lines(120, 2.0, 3000.0);
    let problem = track.problem(&freqs, 2);
    let run = |seed| {
        let opts = FitOptions {
            method: Method::RfpGa(small_ga(seed)),
            order: OrderSelection::Fixed { order: 6 },
            ..FitOptions::default()
        };
        fit(&problem, &opts).unwrap()
    };
    let a = run(5);
    let b = run(5);
    // Same seed, same machine: bit-for-bit identical.
    assert_eq!(a, b);
    let c = run(6);
    // A different seed explores different weights.
    assert_ne!(a.ga, c.ga);
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test::wasm_bindgen_test)]
fn recovers_exact_rational_data() {
    /// The viscous lumped track is exactly rational of order 6 (2 DOF + one
    /// mode); the fit reaches rounding level, observed ~1e-13 dB.
    const EXACT_DB: f64 = 1e-8;
    let track = LumpedTrack::viscous();
    let freqs = log_lines(150, 2.0, 3000.0);
    let problem = track.problem(&freqs, 2);
    let opts = FitOptions {
        method: Method::RfpGa(small_ga(1)),
        ..FitOptions::default()
    };
    let report = fit(&problem, &opts).unwrap();
    assert_eq!(report.order, 6);
    for s in &report.sections {
        println!("exact data: max |mag err| {:.2e} dB", worst_mag_db(s));
        assert!(worst_mag_db(s) < EXACT_DB);
        assert!(!s.static_fit.as_ref().unwrap().phase_forced_zero);
    }
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test::wasm_bindgen_test)]
fn pareto_picks_are_consistent() {
    let track = LumpedTrack::hysteretic();
    let freqs = log_lines(100, 2.0, 3000.0);
    let problem = track.problem(&freqs, 1);
    for objective in [
        GaErrorObjective::RelativeRms,
        GaErrorObjective::MaxMagnitudeDb { from_hz: 0.0 },
    ] {
        for pick in [
            ParetoPick::MinError,
            ParetoPick::MinNormWithinError { factor: 1.5 },
            ParetoPick::Knee,
        ] {
            let opts = FitOptions {
                method: Method::RfpGa(RfpGaOptions {
                    pick: pick.clone(),
                    error_objective: objective.clone(),
                    ..small_ga(3)
                }),
                order: OrderSelection::Fixed { order: 6 },
                ..FitOptions::default()
            };
            let r = fit(&problem, &opts).unwrap();
            let ga = &r.ga[0];
            let chosen = &ga.front[ga.chosen];
            let emin = ga
                .front
                .iter()
                .map(|p| p.error)
                .fold(f64::INFINITY, f64::min);
            println!(
                "{objective:?} {pick:?}: front of {}, chosen error {:.4} norm {:.4}",
                ga.front.len(),
                chosen.error,
                chosen.coefficient_norm
            );
            match pick {
                ParetoPick::MinError => assert_eq!(chosen.error, emin),
                ParetoPick::MinNormWithinError { factor } => {
                    assert!(chosen.error <= factor * emin);
                    for p in &ga.front {
                        if p.error <= factor * emin {
                            assert!(chosen.coefficient_norm <= p.coefficient_norm);
                        }
                    }
                }
                ParetoPick::Knee => {}
            }
            // The reported error is the chosen member's: the final refit is
            // the same deterministic fit. The report evaluates the
            // pole–residue model, which agrees with B/A to 1e-8 relative
            // (the partial-fraction check), hence 1e-6 on the error.
            let reported = match objective {
                GaErrorObjective::RelativeRms => r.sections[0].rms_relative,
                GaErrorObjective::MaxMagnitudeDb { .. } => worst_mag_db(&r.sections[0]),
            };
            approx::assert_relative_eq!(reported, chosen.error, max_relative = 1e-6);
        }
    }
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test::wasm_bindgen_test)]
fn invalid_ga_options_are_errors() {
    let track = LumpedTrack::viscous();
    let freqs = log_lines(50, 2.0, 3000.0);
    let problem = track.problem(&freqs, 1);
    let opts = FitOptions {
        method: Method::RfpGa(RfpGaOptions {
            population: 1,
            ..RfpGaOptions::default()
        }),
        ..FitOptions::default()
    };
    assert!(matches!(
        fit(&problem, &opts),
        Err(FitError::InvalidOption {
            field: "population",
            ..
        })
    ));
}

/// The paper's plain method stays reachable: Levy straight into
/// Gauss–Newton (no Sanathanan–Koerner start), the GA scoring the complex
/// Eq. (2) error, no rejection of unresolved poles. On exactly rational data
/// it recovers the model to rounding level, like the defaults.
#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test::wasm_bindgen_test)]
fn the_papers_plain_method_is_reachable() {
    /// As in `recovers_exact_rational_data`.
    const EXACT_DB: f64 = 1e-8;
    let track = LumpedTrack::viscous();
    let problem = track.problem(&log_lines(150, 2.0, 3000.0), 2);
    let opts = FitOptions {
        method: Method::RfpGa(RfpGaOptions {
            sk_iterations: 0,
            error_objective: GaErrorObjective::RelativeRms,
            reject_unresolved_poles: false,
            ..small_ga(1)
        }),
        order: OrderSelection::Fixed { order: 6 },
        ..FitOptions::default()
    };
    let report = fit(&problem, &opts).unwrap();
    for s in &report.sections {
        println!(
            "paper's plain method: max |mag err| {:.2e} dB",
            worst_mag_db(s)
        );
        assert!(worst_mag_db(s) < EXACT_DB);
    }
}

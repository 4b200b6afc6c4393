//! Bad input gives a typed error naming the field; nothing panics.

use crate::simulate_common;
use simulate_common::*;
use wheelrail::contact::Contact;
use wheelrail::fit::{BayModel, PoleResidueModel, SectionResidues};
use wheelrail::irregularity::{Irregularity, WheelFlat};
use wheelrail::simulate::integrate::{IntegrateError, Method};
use wheelrail::simulate::moving::{
    MovingTrack, Run, SimError, Simulation, TrackFit, TrackForm, Vehicle, simulate,
};

fn track() -> MovingTrack {
    MovingTrack::new(table1_fit(), TrackForm::default()).expect("track")
}

fn good_run() -> Run {
    paper_run(20.0, 2.0 * BAY_M, Irregularity::None)
}

fn field_of(e: &SimError) -> &'static str {
    match e {
        SimError::InvalidParameter { field, .. } => field,
        other => panic!("expected InvalidParameter, got {other:?}"),
    }
}

#[test]
fn bad_run_fields_are_named() {
    let t = track();
    type Edit = fn(&mut Run);
    let cases: [(&str, Edit); 12] = [
        ("speed_m_per_s", |r| r.speed_m_per_s = -10.0),
        ("speed_m_per_s", |r| r.speed_m_per_s = 0.0),
        ("speed_m_per_s", |r| r.speed_m_per_s = f64::NAN),
        ("vehicle.unsprung_mass_kg", |r| {
            r.vehicle.unsprung_mass_kg = 0.0
        }),
        ("vehicle.unsprung_mass_kg", |r| {
            r.vehicle.unsprung_mass_kg = f64::INFINITY
        }),
        ("vehicle.wheel_load_n", |r| {
            r.vehicle.wheel_load_n = f64::NAN
        }),
        ("vehicle.wheel_load_n", |r| r.vehicle.wheel_load_n = -1.0),
        ("length_m", |r| r.length_m = 0.0),
        ("length_m", |r| r.length_m = f64::NAN),
        ("output_step_m", |r| r.output_step_m = -1e-3),
        ("output_step_m", |r| r.output_step_m = f64::NAN),
        ("x_start_m", |r| r.x_start_m = f64::NAN),
    ];
    for (field, edit) in cases {
        let mut run = good_run();
        edit(&mut run);
        let e = t.simulate(&run).expect_err(field);
        assert_eq!(field_of(&e), field, "{e}");
        // The message names the field too.
        assert!(e.to_string().contains(field), "{e}");
    }
}

#[test]
fn bad_methods_and_output_counts_are_rejected() {
    let t = track();
    let mut run = good_run();
    run.method = Method::Rk4 { dt: 0.0 };
    match t.simulate(&run) {
        Err(SimError::Integrate(IntegrateError::InvalidOption { field: "dt", .. })) => {}
        other => panic!("{other:?}"),
    }
    run.method = Method::Dopri5 {
        rtol: f64::NAN,
        atol: 1e-9,
        h_max: None,
    };
    match t.simulate(&run) {
        Err(SimError::Integrate(IntegrateError::InvalidOption { field: "rtol", .. })) => {}
        other => panic!("{other:?}"),
    }
    let mut run = good_run();
    run.output_step_m = 1e-12;
    assert!(matches!(
        t.simulate(&run),
        Err(SimError::TooManyOutputPoints { .. })
    ));
}

#[test]
fn contact_is_validated_on_deserialisation() {
    let bad = r#"{"wheel_load_n": 1e5, "unsprung_mass_kg": 600, "contact": {"c_h_n_per_m15": -1}}"#;
    assert!(serde_json::from_str::<Vehicle>(bad).is_err());
    assert!(Contact::new(0.0).is_err());
}

#[test]
fn irregularity_inside_the_run_in_is_rejected() {
    let t = track();
    let flat = |first_contact_m| {
        Irregularity::Flat(WheelFlat {
            depth_mm: 1.0,
            length_mm: 100.0,
            first_contact_m,
            wheel_radius_m: None,
        })
    };
    // Starts at 1.0 m < 0 + 2 × 0.6 m.
    let run = paper_run(20.0, 3.0, flat(1.0));
    match t.simulate(&run) {
        Err(SimError::IrregularityInRunIn {
            starts_m,
            run_in_end_m,
        }) => {
            assert_eq!(starts_m, 1.0);
            assert!((run_in_end_m - 1.2).abs() < 1e-12);
        }
        other => panic!("{other:?}"),
    }
    // Starting later is fine, also from another x_start.
    let mut ok = paper_run(20.0, 3.0, flat(1.0));
    ok.x_start_m = -0.3;
    assert!(t.simulate(&ok).is_ok());
    // A run shorter than the run-in never reaches the irregularity.
    let short = paper_run(20.0, 1.0, flat(1.5));
    assert!(matches!(
        t.simulate(&short),
        Err(SimError::LengthShorterThanRunIn { .. })
    ));
    // A bad irregularity is the irregularity's typed error.
    let bad = paper_run(20.0, 3.0, flat(f64::NAN));
    assert!(matches!(t.simulate(&bad), Err(SimError::Irregularity(_))));
}

/// A one-section model with the given pairs (rad/s) and small residues.
fn pairs_model(pairs: &[[f64; 2]]) -> PoleResidueModel {
    PoleResidueModel {
        real_poles: vec![],
        pair_poles: pairs.to_vec(),
        sections: vec![SectionResidues {
            real: vec![],
            pairs: vec![[1e-9, -1e-8]; pairs.len()],
            direct: 0.0,
        }],
    }
}

fn fit_with(sections_m: Vec<f64>) -> TrackFit {
    TrackFit {
        sections_m,
        ..table1_fit().clone()
    }
}

#[test]
fn bad_fits_are_named() {
    let forms = FORMS.map(|(_, f)| f);
    for form in forms {
        // Unsorted sections.
        match MovingTrack::new(&fit_with(vec![0.0, 0.15, 0.075, 0.225, 0.3]), form) {
            Err(SimError::UnsortedSections { index: 2, .. }) => {}
            other => panic!("{other:?}"),
        }
        // Duplicate sections count as unsorted.
        match MovingTrack::new(&fit_with(vec![0.0, 0.075, 0.075, 0.225, 0.3]), form) {
            Err(SimError::UnsortedSections { index: 2, .. }) => {}
            other => panic!("{other:?}"),
        }
        // Outside the half bay.
        match MovingTrack::new(&fit_with(vec![0.0, 0.075, 0.15, 0.225, 0.45]), form) {
            Err(SimError::SectionOutsideHalfBay {
                index: 4,
                half_bay_m,
                ..
            }) => assert_eq!(half_bay_m, 0.3),
            other => panic!("{other:?}"),
        }
        // NaN position.
        let e = MovingTrack::new(&fit_with(vec![0.0, f64::NAN, 0.15, 0.225, 0.3]), form)
            .expect_err("nan");
        assert_eq!(field_of(&e), "track.sections_m");
        // Count mismatch.
        assert!(matches!(
            MovingTrack::new(&fit_with(vec![0.0, 0.3]), form),
            Err(SimError::SectionCountMismatch {
                positions: 2,
                model_sections: 5
            })
        ));
        // Bay length.
        let mut f = table1_fit().clone();
        f.bay_m = 0.0;
        let e = MovingTrack::new(&f, form).expect_err("bay");
        assert_eq!(field_of(&e), "track.bay_m");
        // An unstable pole.
        let mut f = table1_fit().clone();
        if let BayModel::SharedPoles(m) = &mut f.model {
            m.pair_poles[0][0] = 5.0;
        }
        assert!(matches!(
            MovingTrack::new(&f, form),
            Err(SimError::UnstablePole { re_rad_s: 5.0, .. })
        ));
        // A direct term.
        let mut f = table1_fit().clone();
        if let BayModel::SharedPoles(m) = &mut f.model {
            m.sections[3].direct = 1e-10;
        }
        assert!(matches!(
            MovingTrack::new(&f, form),
            Err(SimError::DirectTerm { section: 3, .. })
        ));
        // Mismatched residue lists are the fit module's typed error.
        let mut f = table1_fit().clone();
        if let BayModel::SharedPoles(m) = &mut f.model {
            m.sections[1].pairs.pop();
        }
        assert!(matches!(MovingTrack::new(&f, form), Err(SimError::Fit(_))));
    }
}

#[test]
fn per_section_fits_need_equal_orders_for_the_paper_path_and_one_pole_set_for_common_poles() {
    let p = |w: f64| [-0.05 * w, w];
    let unequal = TrackFit {
        bay_m: BAY_M,
        sections_m: vec![0.0, 0.3],
        model: BayModel::PerSection(vec![
            pairs_model(&[p(500.0), p(3000.0)]),
            pairs_model(&[p(600.0)]),
        ]),
    };
    match MovingTrack::new(&unequal, TrackForm::PAPER) {
        Err(SimError::UnequalOrder {
            section: 1,
            expected: 4,
            found: 2,
        }) => {}
        other => panic!("{other:?}"),
    }
    let equal = TrackFit {
        bay_m: BAY_M,
        sections_m: vec![0.0, 0.3],
        model: BayModel::PerSection(vec![
            pairs_model(&[p(500.0), p(3000.0)]),
            pairs_model(&[p(600.0), p(2800.0)]),
        ]),
    };
    assert!(MovingTrack::new(&equal, TrackForm::PAPER).is_ok());
    assert!(matches!(
        MovingTrack::new(&equal, TrackForm::default()),
        Err(SimError::NotCommonPoles)
    ));
}

#[test]
fn an_unstable_interpolated_canonical_system_is_detected() {
    // Two stable, lightly damped 4th-order sections whose linearly
    // interpolated denominator coefficients are unstable between them
    // (stable polynomials of degree ≥ 3 do not form a convex set).
    let p = |w: f64| [-0.005 * w, w];
    let fit = TrackFit {
        bay_m: BAY_M,
        sections_m: vec![0.0, 0.3],
        model: BayModel::PerSection(vec![
            pairs_model(&[p(100.0), p(110.0)]),
            pairs_model(&[p(1000.0), p(1100.0)]),
        ]),
    };
    match MovingTrack::new(&fit, TrackForm::PAPER) {
        Err(SimError::UnstableInterpolation { x_m, re_rad_s }) => {
            assert!(x_m > 0.0 && x_m < BAY_M && re_rad_s >= 0.0);
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn simulation_round_trips_through_json() {
    for (name, form) in FORMS {
        let sim = Simulation {
            track: table1_fit().clone(),
            form,
            run: good_run(),
        };
        let text = serde_json::to_string(&sim).expect("serialise");
        let back: Simulation = serde_json::from_str(&text).expect("deserialise");
        let a = simulate(&sim).expect("run");
        let b = simulate(&back).expect("run");
        // serde_json's float parsing may differ from the original in the
        // last ulp; the runs then agree to the form's round-off amplified
        // by the dynamics (×10), well below any physical tolerance.
        assert_eq!(a.series.len(), b.series.len());
        let d = rel(a.summary.max_force_n, b.summary.max_force_n);
        assert!(d < 10.0 * round_off(&form), "{name}: {d:.1e}");
        let json = serde_json::to_string(&a).expect("result to json");
        assert!(json.contains("\"force_n\""));
    }
}

#[test]
fn a_canonical_form_beyond_double_precision_is_refused() {
    // Six lightly damped pairs 50 Hz … 1.6 kHz plus real poles at −50 and
    // −10⁶ rad/s (a "high-frequency correction" pole, 500× the pole scale):
    // the c coefficients of Eq. (4b) then grow like (|p|/s)^k and the
    // companion form loses all digits. The modal form is unaffected.
    let pairs: Vec<[f64; 2]> = [50.0, 120.0, 300.0, 600.0, 1100.0, 1600.0]
        .iter()
        .map(|&f: &f64| {
            let w = 2.0 * std::f64::consts::PI * f;
            [-0.05 * w, w]
        })
        .collect();
    let model = PoleResidueModel {
        real_poles: vec![-50.0, -1e6],
        pair_poles: pairs.clone(),
        sections: vec![SectionResidues {
            real: vec![2e-7, 5e-4],
            pairs: pairs.iter().map(|p| [1e-9 * p[1], -2e-9 * p[1]]).collect(),
            direct: 0.0,
        }],
    };
    let fit = TrackFit {
        bay_m: BAY_M,
        sections_m: vec![0.0],
        model: BayModel::SharedPoles(model),
    };
    match MovingTrack::new(&fit, TrackForm::PAPER) {
        Err(SimError::IllConditioned {
            section: 0,
            rel_error,
        }) => assert!(rel_error > 1e-4),
        other => panic!("{other:?}"),
    }
    for form in [FORMS[1].1, FORMS[2].1, FORMS[3].1] {
        assert!(MovingTrack::new(&fit, form).is_ok(), "{form:?}");
    }
}

#[test]
fn interpolated_coefficients_that_leave_the_track_are_refused() {
    // Two one-pole sections: G = 1e-8/(s/1 + 1)… i.e. p = −1 rad/s with
    // G(0) = 1e-8 m/N, and p = −1000 rad/s with G(0) = 2e-8 m/N. Linear
    // interpolation of a₁ and c₁ gives G(0) = c/a ≈ 2.0e-8 at midspan of the
    // pair instead of ≈ 1.5e-8: a 33 % departure (> MAX_STATIC_DEVIATION).
    let one_pole = |p: f64, g0: f64| PoleResidueModel {
        real_poles: vec![p],
        pair_poles: vec![],
        sections: vec![SectionResidues {
            real: vec![-p * g0],
            pairs: vec![],
            direct: 0.0,
        }],
    };
    let fit = TrackFit {
        bay_m: BAY_M,
        sections_m: vec![0.0, 0.3],
        model: BayModel::PerSection(vec![one_pole(-1.0, 1e-8), one_pole(-1000.0, 2e-8)]),
    };
    match MovingTrack::new(&fit, TrackForm::PAPER) {
        Err(SimError::InterpolationDeviates {
            x_m,
            static_m_per_n,
            expected_m_per_n,
        }) => {
            assert!(x_m > 0.0 && x_m < 0.3);
            assert!((static_m_per_n / expected_m_per_n - 1.0).abs() > 0.05);
        }
        other => panic!("{other:?}"),
    }
}

#![cfg(not(target_arch = "wasm32"))]
//! Every field of the page (and of a scenario file) refused in its own
//! interface unit, named by its scenario path: the text a user reads next
//! to the field.

use wheelrail::assess::{Criteria, CriteriaDocument};
use wheelrail::irregularity::{ContactFilter, MeasuredProfile};
use wheelrail::scenario::{Calculator, FlatInput, Scenario, WeldInput};
use wheelrail::track::custom::{CustomTrack, SpringDampingInput};

fn calc() -> Calculator {
    Calculator::new(wheelrail::fixtures::shipped_set("correa2012-table1"))
}

fn weld() -> WeldInput {
    WeldInput::inline(&wheelrail::fixtures::weld_profile(
        "synthetic-dip-0.15mm-5mm.csv",
    ))
}

fn flat() -> FlatInput {
    FlatInput {
        depth_mm: 0.9,
        length_mm: 100.0,
        ..FlatInput::default()
    }
}

/// (what is edited, the scenario, the field, the message)
fn cases() -> Vec<(&'static str, Scenario, &'static str, &'static str)> {
    let base = Scenario {
        weld: Some(weld()),
        ..Scenario::default()
    };
    let with = |f: &dyn Fn(&mut Scenario)| {
        let mut s = base.clone();
        f(&mut s);
        s
    };
    vec![
        (
            "speed 0",
            with(&|s| s.speed_kmh = 0.0),
            "speed_kmh",
            "speed 0 km/h: must be > 0",
        ),
        (
            "speed empty",
            with(&|s| s.speed_kmh = f64::NAN),
            "speed_kmh",
            "speed (km/h): enter a number",
        ),
        (
            "speed negative",
            with(&|s| s.speed_kmh = -5.0),
            "speed_kmh",
            "speed -5 km/h: must be > 0",
        ),
        (
            "wheel load",
            with(&|s| s.vehicle.wheel_load_kn = -1.0),
            "vehicle.wheel_load_kn",
            "wheel load W -1 kN: must be > 0",
        ),
        (
            "unsprung mass",
            with(&|s| s.vehicle.unsprung_mass_kg = 0.0),
            "vehicle.unsprung_mass_kg",
            "unsprung mass m_w 0 kg: must be > 0",
        ),
        (
            "Hertz constant",
            with(&|s| s.vehicle.hertz_gn_per_m15 = f64::INFINITY),
            "vehicle.hertz_gn_per_m15",
            "Hertz constant C_H (GN/m^1.5): enter a number",
        ),
        (
            "weld position",
            with(&|s| s.weld.as_mut().unwrap().position_fraction_of_bay = Some(1.0)),
            "weld.position_fraction_of_bay",
            "weld position 1 of the bay: must be in [0, 1) (0 = over a sleeper)",
        ),
        (
            "moving-average length",
            with(&|s| s.contact_filter = ContactFilter::MovingAverage { length_mm: -25.0 }),
            "contact_filter.length_mm",
            "moving-average length -25 mm: must be ≥ 0 (0 = no filter)",
        ),
        (
            "rolling-circle radius",
            with(&|s| s.contact_filter = ContactFilter::RollingCircle { radius_mm: 0.0 }),
            "contact_filter.radius_mm",
            "rolling-circle wheel radius R 0 mm: must be > 0",
        ),
        (
            "flat depth",
            with(&|s| {
                s.flat = Some(FlatInput {
                    depth_mm: -0.5,
                    ..flat()
                })
            }),
            "flat.depth_mm",
            "flat depth d -0.5 mm: must be ≥ 0",
        ),
        (
            "flat length",
            with(&|s| {
                s.flat = Some(FlatInput {
                    length_mm: f64::NAN,
                    ..flat()
                })
            }),
            "flat.length_mm",
            "flat length l (mm): enter a number",
        ),
        (
            "flat position",
            with(&|s| {
                s.flat = Some(FlatInput {
                    position_fraction_of_bay: -0.1,
                    ..flat()
                })
            }),
            "flat.position_fraction_of_bay",
            "flat position -0.1 of the bay: must be in [0, 1) (0 = over a sleeper)",
        ),
        (
            "flat wheel radius",
            with(&|s| {
                s.flat = Some(FlatInput {
                    wheel_radius_mm: Some(10.0),
                    ..flat()
                })
            }),
            "flat.wheel_radius_mm",
            "wheel radius R 10 mm: the circumference 2πR must exceed the flat's length",
        ),
        (
            "distance rolled",
            with(&|s| s.run.length_m = Some(0.0)),
            "run.length_m",
            "distance rolled 0 m: must be > 0",
        ),
        (
            "output step",
            with(&|s| s.run.output_step_mm = 1e-4),
            "run.output_step_mm",
            "output step 0.0001 mm: gives 60000001 output samples over 6 m, at most 20000000: take a longer step",
        ),
        (
            "custom pad",
            with(&|s| {
                s.track = "custom".into();
                s.custom_track = Some(CustomTrack {
                    pad_stiffness_kn_per_mm: -120.0,
                    ..CustomTrack::standard("correa2012-table1").unwrap()
                });
            }),
            "custom_track.pad_stiffness_kn_per_mm",
            "pad stiffness -120 kN/mm: must be > 0",
        ),
        (
            "custom ballast damping",
            with(&|s| {
                s.track = "custom".into();
                s.custom_track = Some(CustomTrack {
                    ballast_damping: SpringDampingInput::ViscousKnSPerM(-3.0),
                    ..CustomTrack::standard("pieringer2008").unwrap()
                });
            }),
            "custom_track.ballast_damping",
            "ballast viscous damping c -3 kN·s/m: must be ≥ 0",
        ),
    ]
}

#[test]
fn every_field_is_refused_in_its_own_unit() {
    let mut calc = calc();
    for (what, s, field, message) in cases() {
        let e = calc.run(&s).expect_err(what);
        assert_eq!(
            (e.field().as_str(), e.to_string().as_str()),
            (field, message),
            "{what}"
        );
        // The same text from a check alone (the page checks before a run).
        assert_eq!(s.check().unwrap_err().to_string(), message, "{what}");
    }
}

#[test]
fn a_bad_profile_names_the_sample() {
    let mut s = Scenario {
        weld: Some(WeldInput {
            x_mm: vec![0.0, 10.0, 5.0],
            r_mm: vec![0.0, 0.1, 0.0],
            ..WeldInput::default()
        }),
        ..Scenario::default()
    };
    let e = calc().run(&s).unwrap_err();
    assert_eq!(e.field(), "weld");
    assert_eq!(
        e.to_string(),
        "weld profile: profile: x_mm must increase: x_mm[2] = 5 after 10"
    );
    // No samples at all.
    s.weld = Some(WeldInput::default());
    let e = calc().run(&s).unwrap_err();
    assert_eq!(e.field(), "weld");
    assert!(e.to_string().starts_with("weld: no samples"), "{e}");
}

#[test]
fn bad_criteria_stop_the_assessment_not_the_run() {
    // An edited band with a gap: the run goes on; its assessment says what
    // is wrong, naming the field inside the criteria.
    let mut doc = CriteriaDocument::from(&Criteria::shipped().unwrap());
    doc.bands.bands[1].from_kmh = 150.0;
    let s = Scenario {
        weld: Some(weld()),
        assessment: wheelrail::scenario::AssessmentInput {
            criteria: Some(doc),
            ..Default::default()
        },
        ..Scenario::default()
    };
    let out = calc().run(&s).unwrap();
    match out.assessment.unwrap() {
        wheelrail::scenario::AssessmentOutcome::NotAssessed { field, reason } => {
            assert_eq!(field, "assessment.criteria.bands.bands[1].from_kmh");
            assert!(
                reason.starts_with(
                    "acceptance criteria: bands[1].from_kmh = 150 km/h: speed ranges must join"
                ),
                "{reason}"
            );
        }
        a => panic!("assessed despite the gap: {a:?}"),
    }
    // A weld shorter than the straightedge: not assessed, the run goes on.
    let short = MeasuredProfile::new(vec![0.0, 300.0, 600.0], vec![0.0, 0.1, 0.0]).unwrap();
    let s = Scenario {
        weld: Some(WeldInput::inline(&short)),
        ..Scenario::default()
    };
    match calc().run(&s).unwrap().assessment.unwrap() {
        wheelrail::scenario::AssessmentOutcome::NotAssessed { field, reason } => {
            assert_eq!(field, "weld");
            assert!(
                reason.contains("shorter than the 1000 mm straightedge"),
                "{reason}"
            );
        }
        a => panic!("{a:?}"),
    }
}

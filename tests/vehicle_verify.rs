#![cfg(not(target_arch = "wasm32"))]
//! The FE reference and the verification of a scenario with a vehicle: a
//! bogie's FE run through the scenario is the FE vehicle reference called
//! directly with the same inputs, bit for bit; the fast and FE peaks agree
//! per wheel within the accuracy table's tolerances; a one-wheel vehicle's
//! FE run is the plain single-wheel FE run; `simulate --vehicle V --verify
//! --json` compares every wheel. Short runs: five bays at 100 km/h, the
//! command line's 3.25 m at 180 km/h.

use crate::cli_common;
use crate::vehicle_cli::CASE;
use crate::vehicle_common;
use crate::vehicle_scenario::{flat_case, two_wheel_doc};

use wheelrail::fixtures::{pieringer_flat, shipped_set};
use wheelrail::reference::ReferenceOptions;
use wheelrail::reference::vehicle::{VehicleRun, simulate_reference_vehicle};
use wheelrail::scenario::verify::compare;
use wheelrail::scenario::{Calculator, Scenario, run_reference};
use wheelrail::track::SupportOverrides;
use wheelrail::vehicle::VehicleDoc;

/// The accuracy table's tolerances for a vehicle (docs/accuracy.md, "Two
/// wheels and a bogie"): the peak of the wheel with the defect within 1 %,
/// the other wheel's within 3 %.
const FLAT_WHEEL_TOLERANCE: f64 = 0.01;
const OTHER_WHEEL_TOLERANCE: f64 = 0.03;

/// The FE-reference case (`pieringer2008`, W = 117.72 kN, m_w = 592.5 kg,
/// the paper's flat on the leading wheel) at 100 km/h with the bogie, over
/// five bays (the flat met over the sleeper at 3L).
fn bogie_case() -> (Scenario, f64) {
    let l = shipped_set("pieringer2008").track.sleeper_spacing_m;
    let mut s = flat_case(100.0);
    s.set_vehicle(&two_wheel_doc(true));
    s.run.length_m = Some(5.0 * l);
    (s, l)
}

/// The bogie's FE run through the scenario: every wheel's figures and every
/// force and rail sample are those of `simulate_reference_vehicle` on the
/// same run (`==`); the summary is the most loaded wheel's (the flat's);
/// the fast run agrees per wheel within the accuracy table's tolerances,
/// and the verification's per-wheel differences are those of the two runs.
#[test]
fn a_bogies_fe_run_is_the_fe_vehicle_reference_and_agrees_with_the_fast_run() {
    let set = shipped_set("pieringer2008");
    let (s, l) = bogie_case();
    let fe = run_reference(&set, &s, &ReferenceOptions::default()).expect("FE vehicle");
    let model = two_wheel_doc(true)
        .model(&vehicle_common::wheel())
        .expect("model");
    let run = VehicleRun {
        output_step_m: 1e-3,
        ..vehicle_common::vehicle_run(model, 100.0, 5.0 * l)
    }
    .with_flat_on(0, pieringer_flat(3.0 * l));
    let direct = simulate_reference_vehicle(
        &set.track,
        &SupportOverrides::none(),
        &run,
        &ReferenceOptions::default(),
        &mut |_| {},
    )
    .expect("direct");
    assert_eq!(fe.summary.model, "fe");
    assert_eq!(fe.wheels.len(), 2);
    assert!(fe.wheels[0].flat && !fe.wheels[1].flat);
    assert_eq!(fe.summary.max_force_wheel, Some(0));
    for (i, (w, d)) in fe.wheels.iter().zip(&direct.wheels).enumerate() {
        assert_eq!(w.max_force_kn, d.max_force_n * 1e-3, "wheels[{i}]");
        assert_eq!(w.min_force_kn, d.min_force_n * 1e-3, "wheels[{i}]");
        assert_eq!(
            w.max_rail_displacement_mm,
            d.max_rail_displacement_m * 1e3,
            "wheels[{i}]"
        );
        assert_eq!(w.contact_losses.len(), d.contact_losses.len());
        let kn: Vec<f64> = direct.force_n[i].iter().map(|f| f * 1e-3).collect();
        assert_eq!(fe.series.wheel_force_kn[i], kn, "wheels[{i}] force series");
        let mm: Vec<f64> = direct.rail_m[i].iter().map(|y| y * 1e3).collect();
        assert_eq!(fe.series.wheel_rail_mm[i], mm, "wheels[{i}] rail series");
    }
    assert_eq!(fe.summary.max_force_kn, direct.wheels[0].max_force_n * 1e-3);
    assert_eq!(fe.series.force_kn, fe.series.wheel_force_kn[0]);

    let fast = Calculator::new(set).run(&s).expect("fast vehicle");
    let v = compare(&fast, &fe, 0.0, 0.0);
    assert_eq!(v.wheel, Some(0));
    assert_eq!(v.wheels.len(), 2);
    for (i, tol) in [(0, FLAT_WHEEL_TOLERANCE), (1, OTHER_WHEEL_TOLERANCE)] {
        let (a, b) = (fast.wheels[i].max_force_kn, fe.wheels[i].max_force_kn);
        println!(
            "wheels[{i}]: fast {a:.3} kN, FE {b:.3} kN ({:+.3} %)",
            100.0 * (a / b - 1.0)
        );
        assert!((a / b - 1.0).abs() < tol, "wheels[{i}]: {a} against {b}");
        let peak = &v.wheels[i].differences[0];
        assert_eq!(peak.figure, "peak contact force");
        assert_eq!((peak.fast, peak.fe), (a, b));
        assert_eq!(v.wheels[i].flat, i == 0);
    }
    // The trailing wheel, loaded through the rail alone, well above its
    // static load at the leading wheel's impact (the FE run's own figure).
    assert!(fe.wheels[1].max_force_kn > 1.1 * fe.wheels[1].static_force_kn);
    assert_eq!(v.differences, v.wheels[0].differences);
}

/// A one-wheel vehicle file whose wheel sets its own load: its FE run is the
/// plain single-wheel FE run with that load, every figure and sample `==`.
#[test]
fn a_one_wheel_vehicles_fe_run_is_the_plain_fe_run() {
    let set = shipped_set("pieringer2008");
    let (mut plain, l) = bogie_case();
    plain.vehicle.wheels.clear();
    plain.vehicle.bogie = None;
    plain.vehicle.name = None;
    plain.run.length_m = Some(4.0 * l);
    let mut one = plain.clone();
    one.set_vehicle(
        &VehicleDoc::from_json(
            r#"{"schema_version": 1, "name": "one wheel", "wheels": [{"offset_m": 0, "wheel_load_kn": 90}]}"#,
        )
        .expect("doc"),
    );
    assert!(!one.has_vehicle());
    plain.vehicle.wheel_load_kn = 90.0;
    let options = ReferenceOptions::default();
    let a = run_reference(&set, &plain, &options).expect("plain FE");
    let b = run_reference(&set, &one, &options).expect("one-wheel FE");
    assert_eq!(a, b);
    assert!(b.wheels.is_empty() && b.summary.max_force_wheel.is_none());
    assert_eq!(b.summary.static_force_kn, 90.0);
}

/// `simulate --vehicle V --verify --json` on the issue's case (the bogie,
/// 180 km/h, 3.25 m): a comparison per wheel in the file's order (which
/// wheel, its offset, whether it has the flat), the main comparison that of
/// the most loaded wheel on the FE model, the peaks within the accuracy
/// table's tolerances, the trailing wheel's about twice its static load.
#[test]
fn verify_with_a_vehicle_compares_every_wheel() {
    let p = std::env::temp_dir().join(format!(
        "wheelrail-verify-bogie-{}.json",
        std::process::id()
    ));
    let doc = r#"{"schema_version": 1, "name": "bogie, wheelbase 2.5 m",
        "wheels": [{"offset_m": 0.0}, {"offset_m": 2.5}],
        "bogie": {"frame_mass_kg": 2600, "frame_pitch_inertia_kg_m2": 1500,
                  "primary_stiffness_mn_per_m": 1.2, "primary_damping_kn_s_per_m": 12}}"#;
    std::fs::write(&p, doc).expect("vehicle file");
    let mut args = CASE.to_vec();
    args.extend(["--vehicle", p.to_str().expect("path"), "--verify", "--json"]);
    let (code, out, err) = cli_common::run(&args);
    let _ = std::fs::remove_file(&p);
    assert_eq!(code, Some(0), "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("JSON");
    assert_eq!(v["fe"]["model"], "fe");
    assert_eq!(v["wheel"], 0);
    assert_eq!(v["fe"]["max_force_wheel"], 0);
    assert_eq!(v["differences"][0]["figure"], "peak contact force");
    let wheels = v["wheels"].as_array().expect("wheels");
    assert_eq!(wheels.len(), 2);
    assert_eq!(v["differences"], wheels[0]["differences"]);
    for (i, tol) in [(0, FLAT_WHEEL_TOLERANCE), (1, OTHER_WHEEL_TOLERANCE)] {
        let w = &wheels[i];
        assert_eq!(w["wheel"], i);
        assert_eq!(w["offset_m"].as_f64(), Some(2.5 * i as f64));
        assert_eq!(w["flat"], i == 0);
        let figures = |d: &serde_json::Value| -> Vec<serde_json::Value> {
            d.as_array()
                .expect("differences")
                .iter()
                .map(|d| d["figure"].clone())
                .collect()
        };
        assert_eq!(figures(&w["differences"]), figures(&v["differences"]));
        let peak = &w["differences"][0];
        let rel = peak["relative"].as_f64().expect("relative");
        println!(
            "wheels[{i}]: fast {} kN, FE {} kN",
            peak["fast"], peak["fe"]
        );
        assert!(rel.abs() < tol, "wheels[{i}]: {rel}");
    }
    // The trailing wheel, with a perfect tread, at about twice its static
    // load on the FE model (the issue's finding: 238 kN of 117.72 kN).
    let trailing = wheels[1]["differences"][0]["fe"].as_f64().expect("FE peak");
    assert!((1.9..2.15).contains(&(trailing / 117.72)), "{trailing}");
}

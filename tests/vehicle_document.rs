//! The vehicle document: parsing, the checks in interface units with the
//! field named, the SI model with the run's defaults, and the bogie's
//! statics (each wheel's static contact force is its W).

use wheelrail::simulate::moving::Vehicle;
use wheelrail::vehicle::{GRAVITY_M_PER_S2, VehicleDoc, VehicleError};

const BOGIE: &str = r#"{"schema_version": 1, "name": "bogie, wheelbase 2.5 m",
 "wheels": [{"offset_m": 0.0}, {"offset_m": 2.5}],
 "bogie": {"frame_mass_kg": 2600, "frame_pitch_inertia_kg_m2": 1500,
           "primary_stiffness_mn_per_m": 1.2, "primary_damping_kn_s_per_m": 12}}"#;

fn default_wheel() -> Vehicle {
    Vehicle {
        wheel_load_n: 117.72e3,
        unsprung_mass_kg: 592.5,
        ..Vehicle::paper()
    }
}

fn refused(text: &str) -> VehicleError {
    VehicleDoc::from_json(text).expect_err("refused")
}

#[test]
fn the_issue_example_reads_and_takes_the_run_defaults() {
    let doc = VehicleDoc::from_json(BOGIE).expect("bogie");
    let m = doc.model(&default_wheel()).expect("model");
    assert_eq!(m.len(), 2);
    assert_eq!(m.wheels[1].offset_m, 2.5);
    assert_eq!(m.wheels[1].unsprung_mass_kg, 592.5);
    assert_eq!(m.wheels[0].wheel_load_n, 117.72e3);
    let b = m.bogie.expect("bogie");
    assert_eq!(b.primary_stiffness_n_per_m, 1.2e6);
    assert_eq!(b.primary_damping_n_s_per_m, 12e3);
    assert_eq!(b.frame_mass_kg, 2600.0);
    // A wheel's own values win over the run's.
    let own = BOGIE.replace(
        r#"{"offset_m": 2.5}"#,
        r#"{"offset_m": 2.5, "unsprung_kg": 700, "wheel_load_kn": 90}"#,
    );
    let m = VehicleDoc::from_json(&own)
        .expect("doc")
        .model(&default_wheel())
        .expect("model");
    assert_eq!(m.wheels[1].unsprung_mass_kg, 700.0);
    assert_eq!(m.wheels[1].wheel_load_n, 90e3);
    assert_eq!(m.wheels[0].unsprung_mass_kg, 592.5);
}

#[test]
fn bad_values_are_refused_with_their_field_and_unit() {
    let cases = [
        (
            BOGIE.replace(r#""offset_m": 2.5"#, r#""offset_m": 0.0"#),
            "wheels[1].offset_m",
            "wheel offset 0 m: must be larger than the wheel before's, 0 m",
        ),
        (
            BOGIE.replace(r#""offset_m": 0.0"#, r#""offset_m": 0.3"#),
            "wheels[0].offset_m",
            "wheel offset 0.3 m: the leading wheel's offset must be 0",
        ),
        (
            BOGIE.replace(r#""offset_m": 2.5"#, r#""offset_m": null"#),
            "wheels[1].offset_m",
            "wheel offset (m): enter a number",
        ),
        (
            BOGIE.replace(
                r#"{"offset_m": 2.5}"#,
                r#"{"offset_m": 2.5, "unsprung_kg": -3}"#,
            ),
            "wheels[1].unsprung_kg",
            "unsprung mass -3 kg: must be > 0",
        ),
        (
            BOGIE.replace(
                r#"{"offset_m": 2.5}"#,
                r#"{"offset_m": 2.5, "wheel_load_kn": 0}"#,
            ),
            "wheels[1].wheel_load_kn",
            "wheel load 0 kN: must be > 0",
        ),
        (
            BOGIE.replace("1.2", "-1.2"),
            "bogie.primary_stiffness_mn_per_m",
            "primary stiffness -1.2 MN/m: must be ≥ 0",
        ),
        (
            BOGIE.replace(": 12}", ": null}"),
            "bogie.primary_damping_kn_s_per_m",
            "primary damping (kN s/m): enter a number",
        ),
        (
            BOGIE.replace("2600", "0"),
            "bogie.frame_mass_kg",
            "frame mass 0 kg: must be > 0",
        ),
    ];
    for (text, field, message) in cases {
        let e = refused(&text);
        assert_eq!(e.field(), field, "{e}");
        assert!(e.to_string().contains(message), "{e} (want {message})");
    }
    // Unknown fields, at any level, are named by their path.
    let e = refused(&BOGIE.replace(r#""offset_m": 2.5"#, r#""offset_m": 2.5, "radius_m": 0.46"#));
    assert_eq!(e.field(), "wheels[1].radius_m", "{e}");
    let e = refused(&BOGIE.replace(
        "\"frame_mass_kg\"",
        "\"secondary_kg\": 1, \"frame_mass_kg\"",
    ));
    assert!(e.field().starts_with("bogie"), "{e}");
    let e = refused(&BOGIE.replace("\"name\"", "\"speed_kmh\": 3, \"name\""));
    assert!(e.to_string().contains("speed_kmh"), "{e}");
    // Another version, and no wheel.
    let e = refused(&BOGIE.replace("\"schema_version\": 1", "\"schema_version\": 2"));
    assert_eq!(e.field(), "schema_version");
    let e = refused(r#"{"schema_version": 1, "name": "none", "wheels": []}"#);
    assert_eq!(e.field(), "wheels");
    // With a bogie, a load below the wheel's own weight cannot be carried.
    let light = BOGIE.replace(
        r#"{"offset_m": 2.5}"#,
        r#"{"offset_m": 2.5, "wheel_load_kn": 5}"#,
    );
    let e = VehicleDoc::from_json(&light)
        .expect("doc")
        .model(&default_wheel())
        .expect_err("below weight");
    assert_eq!(e.field(), "wheels[1].wheel_load_kn");
    assert!(e.to_string().contains("5.812 kN"), "{e}");
}

/// The frame's static load is what makes each wheel's static contact force
/// its W_i: W_i = m_i g + P_i, with the frame's force and moment balanced by
/// the springs' P_i (unequal loads: the load sits off the centre).
#[test]
fn the_frame_load_balances_the_wheel_loads() {
    let doc = VehicleDoc::from_json(&BOGIE.replace(
        r#"{"offset_m": 2.5}"#,
        r#"{"offset_m": 2.5, "wheel_load_kn": 90, "unsprung_kg": 700}"#,
    ))
    .expect("doc");
    let m = doc.model(&default_wheel()).expect("model");
    let frame = m.frame_load().expect("bogie");
    assert_eq!(frame.centre_m, 1.25);
    let g = GRAVITY_M_PER_S2;
    let (p0, p1) = (117.72e3 - 592.5 * g, 90e3 - 700.0 * g);
    // Force and moment balance of the frame, to round-off.
    assert!((frame.force_n - (p0 + p1)).abs() < 1e-9 * frame.force_n);
    assert!((frame.moment_n_m - (p1 - p0) * 1.25).abs() < 1e-9 * frame.force_n);
    // Two springs: the frame's (F, M) determines them, P = (F/2 ∓ M/2.5).
    let p_from_frame = [
        frame.force_n / 2.0 - frame.moment_n_m / 2.5,
        frame.force_n / 2.0 + frame.moment_n_m / 2.5,
    ];
    for (i, w) in m.wheels.iter().enumerate() {
        let contact = w.unsprung_mass_kg * g + p_from_frame[i];
        assert!((contact - w.wheel_load_n).abs() < 1e-9 * w.wheel_load_n);
        assert!((frame.spring_n[i] - p_from_frame[i]).abs() < 1e-9 * w.wheel_load_n);
    }
    // Without a bogie there is no frame load.
    let no_bogie = VehicleDoc { bogie: None, ..doc };
    assert!(
        no_bogie
            .model(&default_wheel())
            .expect("model")
            .frame_load()
            .is_none()
    );
}

#[test]
fn a_document_round_trips() {
    let doc = VehicleDoc::from_json(BOGIE).expect("bogie");
    let text = serde_json::to_string(&doc).expect("json");
    assert_eq!(VehicleDoc::from_json(&text).expect("again"), doc);
    let single = VehicleDoc::single("one wheel");
    let m = single.model(&default_wheel()).expect("model");
    assert_eq!(
        m,
        wheelrail::vehicle::VehicleModel::single(&default_wheel())
    );
}

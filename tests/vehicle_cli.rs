#![cfg(not(target_arch = "wasm32"))]
//! `wheelrail simulate --vehicle FILE --flat-wheel N`: the issue's case
//! (the paper's flat on the leading wheel of two wheels 2.5 m apart on
//! `pieringer2008`, W = 117.72 kN, m_w = 592.5 kg, 180 km/h) gives a
//! `wheels` list whose trailing wheel peaks at about twice its static load,
//! as the FE reference with the same vehicle does; the text names the most
//! loaded wheel; the series CSV has a force column per wheel; a bad file is
//! refused naming the field.

use crate::cli_common;
use cli_common::run;

/// The two files of the issue: two wheels 2.5 m apart, with and without
/// the bogie.
fn vehicle_file(bogie: bool) -> std::path::PathBuf {
    let p = std::env::temp_dir().join(format!(
        "wheelrail-vehicle-{}-{}.json",
        if bogie { "bogie" } else { "two" },
        std::process::id()
    ));
    let text = if bogie {
        r#"{"schema_version": 1, "name": "bogie, wheelbase 2.5 m",
            "wheels": [{"offset_m": 0.0}, {"offset_m": 2.5}],
            "bogie": {"frame_mass_kg": 2600, "frame_pitch_inertia_kg_m2": 1500,
                      "primary_stiffness_mn_per_m": 1.2, "primary_damping_kn_s_per_m": 12}}"#
    } else {
        r#"{"schema_version": 1, "name": "two wheels 2.5 m apart",
            "wheels": [{"offset_m": 0.0}, {"offset_m": 2.5}]}"#
    };
    std::fs::write(&p, text).expect("vehicle file written");
    p
}

pub const CASE: [&str; 17] = [
    "simulate",
    "--track",
    "pieringer2008",
    "--wheel-load-kn",
    "117.72",
    "--unsprung-kg",
    "592.5",
    "--flat-depth-mm",
    "0.9",
    "--flat-length-mm",
    "100",
    "--flat-at",
    "0",
    "--speed-kmh",
    "180",
    "--length-m",
    "3.25",
];

/// The issue's command for both files: the trailing wheel's peak against
/// the FE reference with the same vehicle (238.2 kN without, 239.2 kN with
/// the bogie: `tests/vehicle_moving.rs`, README "Several wheels on the
/// rail"), within 1 % (the fast model's is within 0.3 %).
#[test]
fn the_issues_command_gives_the_wheels_and_the_trailing_wheels_peak() {
    for (bogie, fe_kn) in [(false, 238.2), (true, 239.2)] {
        let file = vehicle_file(bogie);
        let f = file.to_str().expect("utf8");
        let mut args = CASE.to_vec();
        args.extend(["--vehicle", f, "--json"]);
        let (code, out, err) = run(&args);
        assert_eq!(code, Some(0), "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).expect("JSON");
        let wheels = v["wheels"].as_array().expect("wheels");
        assert_eq!(wheels.len(), 2);
        assert_eq!(wheels[0]["offset_m"], 0.0);
        assert_eq!(wheels[1]["offset_m"], 2.5);
        assert_eq!(wheels[0]["flat"], true);
        let trailing = wheels[1]["max_force_kn"].as_f64().expect("max");
        let stat = wheels[1]["static_force_kn"].as_f64().expect("static");
        assert!((stat - 117.72).abs() < 1e-9, "{stat}");
        assert!(
            (trailing / fe_kn - 1.0).abs() < 0.01,
            "trailing wheel {trailing} kN against the FE reference's {fe_kn} kN"
        );
        assert!(trailing / stat > 1.95, "{}", trailing / stat);
        for key in ["min_force_kn", "max_rail_displacement_mm", "contact_losses"] {
            assert!(!wheels[1][key].is_null(), "{key}");
        }
        // The summary is the most loaded wheel, and says which.
        assert_eq!(v["summary"]["max_force_wheel"], 0);
        assert_eq!(v["summary"]["max_force_kn"], wheels[0]["max_force_kn"]);
        let _ = std::fs::remove_file(&file);
    }
}

/// The text names the most loaded wheel; the series CSV carries a force
/// column per wheel; the flat on the trailing wheel makes it the summary's.
#[test]
fn text_and_series_name_each_wheel() {
    let file = vehicle_file(true);
    let csv = std::env::temp_dir().join(format!("wheelrail-vehicle-{}.csv", std::process::id()));
    // The default length: 6 m and on by the wheelbase, 8.5 m.
    let mut args = CASE[..15].to_vec();
    args[14] = "100";
    args.extend([
        "--vehicle",
        file.to_str().expect("utf8"),
        "--flat-wheel",
        "1",
        "--out",
        csv.to_str().expect("utf8"),
    ]);
    let (code, out, err) = run(&args);
    assert_eq!(code, Some(0), "{err}");
    assert!(
        out.contains("most loaded wheel, wheels[1] (2.5 m behind the leading wheel)"),
        "{out}"
    );
    assert!(out.contains("wheels[1] at 2.5 m (flat)"), "{out}");
    let text = std::fs::read_to_string(&csv).expect("series");
    let header = text.lines().find(|l| !l.starts_with('#')).expect("header");
    assert_eq!(
        header,
        "x_m,t_s,force_kn,wheel_mm,rail_mm,irregularity_mm,irregularity_raw_mm,force_wheel0_kn,force_wheel1_kn"
    );
    let rows: Vec<Vec<f64>> = text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|l| l.split(',').map(|c| c.parse().expect("number")).collect())
        .collect();
    // 8.5 m at 1 mm, both ends; the leading wheel's force is its column.
    assert_eq!(rows.len(), 8501);
    assert!(rows.iter().all(|r| r.len() == 9 && r[2] == r[7]));
    // The trailing wheel's flat: its column peaks well above the leading's.
    let peak = |k: usize| rows.iter().map(|r| r[k]).fold(f64::MIN, f64::max);
    assert!(peak(8) > 1.3 * peak(7), "{} vs {}", peak(8), peak(7));
    let _ = std::fs::remove_file(&csv);
    let _ = std::fs::remove_file(&file);
}

/// A bad vehicle file: exit 2, the file and the field named.
#[test]
fn a_bad_vehicle_file_is_refused_naming_the_field() {
    let p = std::env::temp_dir().join(format!("wheelrail-vehicle-bad-{}.json", std::process::id()));
    std::fs::write(
        &p,
        r#"{"schema_version": 1, "name": "x", "wheels": [{"offset_m": 0}, {"offset_m": 0}]}"#,
    )
    .expect("written");
    let mut args = CASE.to_vec();
    args.extend(["--vehicle", p.to_str().expect("utf8")]);
    let (code, _, err) = run(&args);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("wheels[1].offset_m"), "{err}");
    let mut args = CASE.to_vec();
    let two = vehicle_file(false);
    args.extend([
        "--vehicle",
        two.to_str().expect("utf8"),
        "--flat-wheel",
        "2",
    ]);
    let (code, _, err) = run(&args);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("flat_wheel"), "{err}");
    let _ = std::fs::remove_file(&p);
    let _ = std::fs::remove_file(&two);
}

#![cfg(not(target_arch = "wasm32"))]
//! The bay sweep of a vehicle (`Calculator::sweep_bay`, `wheelrail assess
//! --vehicle`): every wheel passes the weld at each place in the bay, the
//! worst force is that of any wheel and says which; checked against full
//! runs of the same vehicle laid out by the scenario (`sweep_positions`, a
//! second path through the scenario); a one-wheel vehicle is the plain
//! sweep bit for bit; the report names the vehicle and the wheel, and a bad
//! vehicle file is refused naming the field.

use crate::cli_common;
use crate::vehicle_scenario::two_wheel_doc;
use wheelrail::fixtures::{shipped_set, weld_profile};
use wheelrail::scenario::{BaySweepOptions, Calculator, Scenario, WeldInput};
use wheelrail::vehicle::VehicleDoc;

/// The shipped weld (0.15 mm dip, 1 mm samples) on `pieringer2008` at
/// 100 km/h, W = 117.72 kN, m_w = 592.5 kg.
fn weld_case() -> Scenario {
    let mut s = Scenario {
        track: "pieringer2008".into(),
        speed_kmh: 100.0,
        weld: Some(WeldInput::inline(&weld_profile(
            "synthetic-dip-0.15mm-1mm.csv",
        ))),
        ..Scenario::default()
    };
    s.vehicle.wheel_load_kn = 117.72;
    s.vehicle.unsprung_mass_kg = 592.5;
    s
}

/// The sweep's short runs start 2 bays before the weld from static
/// equilibrium and stop 0.3 m past it (past the last wheel), the
/// scenario's full runs 3 bays before and 6 m long (plus the wheelbase):
/// the start-up transient left after 2 bays moves a peak by well under
/// 0.2 % (measured: up to 0.032 %, 0.044 kN, on 137–140 kN peaks).
const LAYOUT_REL_TOL: f64 = 2e-3;

/// The bogie of two wheels 2.5 m apart over the shipped weld: at each of 9
/// places the sweep's force is the full run's largest over both wheels
/// (`sweep_positions`), the worst place's wheel the full run's most loaded
/// one, its static load W and the smallest force below it.
#[test]
fn a_bogies_sweep_is_the_largest_of_its_full_runs() {
    let calc = Calculator::new(shipped_set("pieringer2008"));
    let mut s = weld_case();
    s.set_vehicle(&two_wheel_doc(true));
    let b = calc
        .sweep_bay(&s, &BaySweepOptions::default())
        .expect("vehicle sweep");
    assert_eq!(b.fractions.len(), 9);
    let mut calc = calc;
    let full = calc.sweep_positions(&s, &b.fractions).expect("full runs");
    for (k, (&f, (&sweep, &run))) in b
        .fractions
        .iter()
        .zip(b.max_force_kn.iter().zip(&full))
        .enumerate()
    {
        assert!(
            (sweep / run - 1.0).abs() < LAYOUT_REL_TOL,
            "place {k} ({f:.3} of the bay): sweep {sweep} kN, full run {run} kN"
        );
    }
    let largest = full.iter().fold(f64::NEG_INFINITY, |a, &b| a.max(b));
    assert!(
        (b.worst_max_force_kn / largest - 1.0).abs() < LAYOUT_REL_TOL,
        "worst {} kN, full runs' largest {largest} kN",
        b.worst_max_force_kn
    );
    // The wheel: the full run's most loaded at the worst place.
    let mut at = s.clone();
    at.weld.as_mut().expect("weld").position_fraction_of_bay = Some(b.worst_fraction);
    let run = calc.run(&at).expect("full run");
    assert_eq!(b.worst_wheel, run.summary.max_force_wheel, "{b:?}");
    // A weld's impact on its wheel's own load, W = 117.72 kN each.
    assert_eq!(b.static_force_kn, 117.72);
    assert!(b.worst_max_force_kn > b.static_force_kn);
    assert!(
        b.min_force_kn < b.static_force_kn && !b.contact_loss,
        "{b:?}"
    );
    let json = serde_json::to_string(&b).expect("json");
    assert!(json.contains("\"worst_wheel\":"), "{json}");
}

/// The paper's flat (0.9 × 100 mm) on the trailing wheel of two wheels
/// 2.5 m apart, at 100 km/h: the flat's wheel gives the worst force, at
/// each place the full run's (`sweep_positions`) within the layout's
/// tolerance: the sweep's runs roll on past the flat under the last wheel.
#[test]
fn a_flat_on_the_trailing_wheel_is_swept_on_its_wheel() {
    let mut calc = Calculator::new(shipped_set("pieringer2008"));
    let mut s = weld_case();
    s.weld = None;
    s.flat = Some(wheelrail::scenario::FlatInput {
        depth_mm: 0.9,
        length_mm: 100.0,
        ..Default::default()
    });
    s.set_vehicle(&two_wheel_doc(false));
    s.flat_wheel = 1;
    let b = calc
        .sweep_bay(&s, &BaySweepOptions::default())
        .expect("vehicle sweep");
    assert_eq!(b.worst_wheel, Some(1), "{b:?}");
    let full = calc.sweep_positions(&s, &b.fractions).expect("full runs");
    for (k, (&sweep, &run)) in b.max_force_kn.iter().zip(&full).enumerate() {
        assert!(
            (sweep / run - 1.0).abs() < LAYOUT_REL_TOL,
            "place {k}: sweep {sweep} kN, full run {run} kN"
        );
    }
    // The flat's impact, far above the static load.
    assert!(b.worst_max_force_kn > 1.5 * b.static_force_kn, "{b:?}");
}

/// A one-wheel vehicle file (its own load and mass) is the plain sweep
/// with that load and mass: the same `BaySweep`, compared with `==`, and
/// the same JSON (no `worst_wheel`).
#[test]
fn a_one_wheel_vehicle_is_the_plain_sweep_bit_for_bit() {
    let calc = Calculator::new(shipped_set("pieringer2008"));
    let mut plain = weld_case();
    plain.vehicle.wheel_load_kn = 90.0;
    plain.vehicle.unsprung_mass_kg = 500.0;
    let a = calc
        .sweep_bay(&plain, &BaySweepOptions::default())
        .expect("plain");
    let mut one = weld_case();
    one.set_vehicle(
        &VehicleDoc::from_json(
            r#"{"schema_version": 1, "name": "one wheel",
                "wheels": [{"offset_m": 0, "wheel_load_kn": 90, "unsprung_kg": 500}]}"#,
        )
        .expect("vehicle"),
    );
    let b = calc
        .sweep_bay(&one, &BaySweepOptions::default())
        .expect("one wheel");
    assert_eq!(a, b);
    let (ja, jb) = (
        serde_json::to_string(&a).expect("json"),
        serde_json::to_string(&b).expect("json"),
    );
    assert_eq!(ja, jb);
    assert!(!ja.contains("worst_wheel"), "{ja}");
}

/// `wheelrail assess --vehicle` over a folder of one weld: the CSV and the
/// HTML name the vehicle and the wheel of the worst force; a file whose
/// wheels are not in increasing order is refused (exit 2) naming the field.
#[test]
fn assess_takes_a_vehicle_and_names_the_worst_wheel() {
    let tmp = tempfile::tempdir().expect("tmp");
    let input = tmp.path().join("in");
    std::fs::create_dir(&input).expect("dir");
    std::fs::copy(
        format!(
            "{}/data/welds/synthetic-dip-0.15mm-5mm.csv",
            env!("CARGO_MANIFEST_DIR")
        ),
        input.join("weld.csv"),
    )
    .expect("profile");
    let vehicle = tmp.path().join("bogie.json");
    std::fs::write(
        &vehicle,
        serde_json::to_string(&two_wheel_doc(true)).expect("json"),
    )
    .expect("vehicle");
    let (csv, html) = (tmp.path().join("r.csv"), tmp.path().join("r.html"));
    let arg = |p: &std::path::Path| p.to_str().expect("utf8").to_string();
    let (input_s, vehicle_s, csv_s, html_s) = (arg(&input), arg(&vehicle), arg(&csv), arg(&html));
    let args = [
        "assess",
        &input_s,
        "--track",
        "pieringer2008",
        "--speed-kmh",
        "100",
        "--out",
        &csv_s,
        "--html",
        &html_s,
        "--vehicle",
        &vehicle_s,
    ];
    let (code, out, err) = cli_common::run(&args);
    assert_eq!(code, Some(0), "{out}\n{err}");
    let mut rd = csv::Reader::from_path(&csv).expect("csv");
    let head = rd.headers().expect("head").clone();
    let col = |name: &str| head.iter().position(|h| h == name).expect(name);
    let rows: Vec<csv::StringRecord> = rd.records().map(|r| r.expect("row")).collect();
    assert_eq!(rows.len(), 1);
    let r = &rows[0];
    assert_eq!(&r[col("error")], "");
    assert_eq!(&r[col("vehicle")], "bogie, wheelbase 2.5 m");
    let wheel: usize = r[col("worst_wheel")].parse().expect("wheel index");
    let offset: f64 = r[col("worst_wheel_offset_m")].parse().expect("offset");
    assert_eq!(offset, [0.0, 2.5][wheel]);
    let page = std::fs::read_to_string(&html).expect("html");
    assert!(page.contains("bogie, wheelbase 2.5 m"), "{page}");
    assert!(page.contains(&format!("on wheels[{wheel}]")), "{page}");
    // Wheels not in increasing order: refused before any file, the field
    // named.
    std::fs::write(
        &vehicle,
        r#"{"schema_version": 1, "name": "x", "wheels": [{"offset_m": 0}, {"offset_m": 0}]}"#,
    )
    .expect("bad vehicle");
    let (code, _, err) = cli_common::run(&args);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("wheels[1].offset_m"), "{err}");
}

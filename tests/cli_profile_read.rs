#![cfg(not(target_arch = "wasm32"))]
//! The weld file options of `simulate`, `p2` and `assess` (--x-col, --r-col,
//! --x-unit, --r-unit, --sign, --decimal, --delimiter): a profile exported
//! in another layout gives the same run as the shipped file, the read
//! report is printed (text) and included (`profile_read` in JSON), the
//! unit warnings reach the user, and layouts the reader will not guess are
//! refused naming the flags.

use crate::cli_common;
use cli_common::run;
use std::path::{Path, PathBuf};
use wheelrail::irregularity::{CsvOptions, MeasuredProfile, parse_profile_csv};

fn shipped() -> String {
    format!(
        "{}/data/welds/synthetic-dip-0.15mm-5mm.csv",
        env!("CARGO_MANIFEST_DIR")
    )
}

fn shipped_profile() -> MeasuredProfile {
    let text = std::fs::read_to_string(shipped()).expect("shipped weld");
    parse_profile_csv(&text, &CsvOptions::default()).expect("shipped weld reads")
}

/// A fresh folder for this test's files.
fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("wheelrail-read-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

/// Writes the shipped profile as a European spreadsheet export: index, x in
/// m, the surface height (up positive) in mm, semicolons, decimal commas.
fn write_european(path: &Path, header: bool) {
    let p = shipped_profile();
    let mut t = String::from("Weld survey (synthetic)\n");
    if header {
        t.push_str("Nr;Position [m];Height [mm]\n");
    }
    for (i, (x, r)) in p.x_mm().iter().zip(p.r_mm()).enumerate() {
        let row = format!("{i};{:?};{:?}\n", x / 1e3, -r);
        t.push_str(&row.replace('.', ","));
    }
    std::fs::write(path, t).expect("write");
}

/// `wheelrail simulate` at 80 km/h on correa2012-table1 over `weld`, with `extra` options.
fn simulate(weld: &str, extra: &[&str]) -> (Option<i32>, String, String) {
    let mut args = vec![
        "simulate",
        "--track",
        "correa2012-table1",
        "--speed-kmh",
        "80",
        "--weld",
        weld,
    ];
    args.extend_from_slice(extra);
    run(&args)
}

fn simulate_json(weld: &str, extra: &[&str]) -> serde_json::Value {
    let mut extra = extra.to_vec();
    extra.push("--json");
    let (code, out, err) = simulate(weld, &extra);
    assert_eq!(code, Some(0), "{err}");
    serde_json::from_str(&out).expect("JSON")
}

#[test]
fn a_european_export_runs_like_the_shipped_file_and_is_reported() {
    let d = dir("eu");
    let f = d.join("weld-eu.csv");
    write_european(&f, true);
    let base = simulate_json(&shipped(), &[]);
    let eu = simulate_json(f.to_str().expect("utf8"), &[]);
    let (a, b) = (
        base["summary"]["max_force_kn"].as_f64().expect("max"),
        eu["summary"]["max_force_kn"].as_f64().expect("max"),
    );
    // x went through m and back (x/1e3·1e3): last-bit differences only.
    const REL_TOL: f64 = 1e-9;
    assert!((a - b).abs() <= REL_TOL * a, "{a} vs {b}");
    let r = &eu["profile_read"];
    assert_eq!(r["x_column"]["index"], 2);
    assert_eq!(r["x_column"]["name"], "Position [m]");
    assert_eq!(r["x_unit"], "metres");
    assert_eq!(r["x_unit_source"], "header");
    assert_eq!(r["sign"], "height_up");
    assert_eq!(r["sign_source"], "header");
    assert_eq!(r["decimal"], "comma");
    assert_eq!(r["delimiter"], "semicolon");
    assert_eq!(r["ignored_columns"], serde_json::json!([1]));
    assert_eq!(r["warnings"], serde_json::json!([]));
    // The shipped file's report: the old fields of the JSON are all there.
    assert_eq!(base["profile_read"]["x_column"]["name"], "x_mm");
    for key in ["summary", "assessment", "p2", "warnings", "wall_time_ms"] {
        assert!(base.get(key).is_some(), "{key}");
    }
    // Text mode: the one-line read report.
    let (code, out, err) = simulate(f.to_str().expect("utf8"), &[]);
    assert_eq!(code, Some(0), "{err}");
    let line = out
        .lines()
        .find(|l| l.starts_with("read: "))
        .unwrap_or_else(|| panic!("no read line in\n{out}"));
    assert!(
        line.contains("x = 2 (\"Position [m]\") (header)")
            && line.contains("units x m (header)")
            && line.contains("sign height up, negated (header \"Height [mm]\": height)"),
        "{line}"
    );
    let _ = std::fs::remove_dir_all(d);
}

#[test]
fn headerless_columns_and_units_from_the_flags() {
    let d = dir("flags");
    let f = d.join("weld-noheader.txt");
    write_european(&f, false);
    let w = f.to_str().expect("utf8");
    // Three columns, no header: refused, naming the flags.
    let (code, _, err) = simulate(w, &[]);
    assert_eq!(code, Some(2));
    assert!(
        err.contains("3 columns and no header") && err.contains("--x-col"),
        "{err}"
    );
    // Columns given; x in m unannounced: read as mm, warned (0.995 mm long).
    let (code, out, err) = simulate(w, &["--x-col", "2", "--r-col", "3", "--sign", "height-up"]);
    // A 1 mm "weld" is still a valid run; the warning says why it is odd.
    assert_eq!(code, Some(0), "{err}");
    assert!(
        out.contains("warning (x_span_short)") && out.contains("x_unit m"),
        "{out}"
    );
    // With the unit: the shipped run again, no warning.
    let base = simulate_json(&shipped(), &[]);
    let v = simulate_json(
        w,
        &[
            "--x-col",
            "2",
            "--r-col",
            "3",
            "--x-unit",
            "m",
            "--sign",
            "height-up",
            "--decimal",
            "comma",
            "--delimiter",
            "semicolon",
        ],
    );
    let (a, b) = (
        base["summary"]["max_force_kn"].as_f64().expect("max"),
        v["summary"]["max_force_kn"].as_f64().expect("max"),
    );
    const REL_TOL: f64 = 1e-9; // x through m and back: last bits only
    assert!((a - b).abs() <= REL_TOL * a, "{a} vs {b}");
    assert_eq!(v["profile_read"]["x_unit_source"], "option");
    assert_eq!(v["profile_read"]["decimal_source"], "option");
    assert_eq!(v["profile_read"]["warnings"], serde_json::json!([]));
    // The flags need a weld file.
    let (code, _, err) = run(&["simulate", "--speed-kmh", "80", "--x-col", "2"]);
    assert_eq!(code, Some(2));
    assert!(err.contains("apply to a weld file"), "{err}");
    // A bad column number names the range.
    let (code, _, err) = simulate(w, &["--x-col", "9", "--r-col", "3"]);
    assert_eq!(code, Some(2));
    assert!(err.contains("x_column 9: the table has 3 columns"), "{err}");
    let _ = std::fs::remove_dir_all(d);
}

/// Inches, from a header or from the flags: the millimetre original's run,
/// to the last bits of the conversion (25.4 mm exactly per inch).
#[test]
fn inches_from_the_header_or_the_flags_give_the_millimetre_run() {
    let d = dir("inches");
    let p = shipped_profile();
    let rows: String = p
        .x_mm()
        .iter()
        .zip(p.r_mm())
        .map(|(x, r)| format!("{:?},{:?}\n", x / 25.4, r / 25.4))
        .collect();
    let headed = d.join("weld-in.csv");
    std::fs::write(&headed, format!("x_in,r_in\n{rows}")).expect("write");
    let bare = d.join("weld-in-bare.csv");
    std::fs::write(&bare, &rows).expect("write");
    let base = simulate_json(&shipped(), &[]);
    let max = |v: &serde_json::Value| v["summary"]["max_force_kn"].as_f64().expect("max");
    const REL_TOL: f64 = 1e-9; // mm through inches and back: last bits only
    for (file, flags) in [
        (&headed, &[][..]),
        (&bare, &["--x-unit", "in", "--r-unit", "inch"][..]),
    ] {
        let v = simulate_json(file.to_str().expect("utf8"), flags);
        assert!(
            (max(&v) - max(&base)).abs() <= REL_TOL * max(&base),
            "{file:?}: {} vs {} kN",
            max(&v),
            max(&base)
        );
        assert_eq!(v["profile_read"]["x_unit"], "inches", "{file:?}");
        assert_eq!(v["profile_read"]["r_unit"], "inches", "{file:?}");
    }
    // Thou (mil) from the flag: the same profile in thousandths of an inch.
    let thou: String = p
        .x_mm()
        .iter()
        .zip(p.r_mm())
        .map(|(x, r)| format!("{:?},{:?}\n", x / 25.4, r / 0.0254))
        .collect();
    let f = d.join("weld-thou.csv");
    std::fs::write(&f, thou).expect("write");
    let v = simulate_json(
        f.to_str().expect("utf8"),
        &["--x-unit", "in", "--r-unit", "mil"],
    );
    assert!((max(&v) - max(&base)).abs() <= REL_TOL * max(&base));
    let _ = std::fs::remove_dir_all(d);
}

#[test]
fn p2_and_scenario_files_read_the_same_layouts() {
    let d = dir("p2");
    let f = d.join("weld-eu.csv");
    write_european(&f, true);
    let w = f.to_str().expect("utf8");
    let p2 = |weld: &str| {
        let (code, out, err) = run(&["p2", "--speed-kmh", "120", "--weld", weld, "--json"]);
        assert_eq!(code, Some(0), "{err}");
        serde_json::from_str::<serde_json::Value>(&out).expect("JSON")
    };
    let (a, b) = (p2(&shipped()), p2(w));
    let (fa, fb) = (
        a["p2_kn"].as_f64().expect("p2"),
        b["p2_kn"].as_f64().expect("p2"),
    );
    const REL_TOL: f64 = 1e-9; // x through m and back: last bits only
    assert!((fa - fb).abs() <= REL_TOL * fa, "{fa} vs {fb}");
    assert_eq!(b["profile_read"]["sign"], "height_up");
    let (code, _, err) = run(&[
        "p2",
        "--speed-kmh",
        "120",
        "--dip-angle-mrad",
        "10",
        "--sign",
        "height-up",
    ]);
    assert_eq!(code, Some(2));
    assert!(err.contains("apply to the --weld file"), "{err}");
    // A scenario file naming the CSV with the new options.
    let s = d.join("case.json");
    std::fs::write(
        &s,
        r#"{"schema_version": 1, "track": "correa2012-table1", "speed_kmh": 80,
            "weld": {"file": "weld-eu.csv", "csv": {"x_column": "position", "r_column": 3, "decimal": "comma"}}}"#,
    )
    .expect("write");
    let (code, out, err) = run(&[
        "simulate",
        "--scenario",
        s.to_str().expect("utf8"),
        "--json",
    ]);
    assert_eq!(code, Some(0), "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("JSON");
    assert_eq!(v["profile_read"]["x_column"]["source"], "option");
    assert_eq!(v["profile_read"]["r_column"]["index"], 3);
    assert_eq!(v["profile_read"]["x_unit"], "metres");
    // A misspelt option is refused, not ignored.
    std::fs::write(
        &s,
        r#"{"schema_version": 1, "weld": {"file": "weld-eu.csv", "csv": {"x_col": 2}}}"#,
    )
    .expect("write");
    let (code, _, err) = run(&[
        "simulate",
        "--scenario",
        s.to_str().expect("utf8"),
        "--json",
    ]);
    assert_eq!(code, Some(2));
    assert!(err.contains("x_col"), "{err}");
    // assess takes the same flags.
    let (code, out, _) = run(&["assess", "--help"]);
    assert_eq!(code, Some(0));
    for flag in [
        "--x-col",
        "--r-col",
        "--x-unit",
        "--r-unit",
        "--sign",
        "--decimal",
        "--delimiter",
        "--height-up",
    ] {
        assert!(out.contains(flag), "{flag}");
    }
    let _ = std::fs::remove_dir_all(d);
}

/// `wheelrail assess` over a folder holding the shipped weld and its
/// European export: the two rows carry the same figures; a sign option
/// against the export's "Height" header is warned about in its row.
#[test]
fn assess_reads_the_same_layouts_and_reports_reader_warnings() {
    let d = dir("assess");
    let input = d.join("in");
    std::fs::create_dir_all(&input).expect("dir");
    std::fs::copy(shipped(), input.join("a-shipped.csv")).expect("copy");
    write_european(&input.join("b-export.csv"), true);
    let report = d.join("report.csv");
    let rows = |extra: &[&str]| {
        let mut args = vec![
            "assess",
            input.to_str().expect("utf8"),
            "--track",
            "correa2012-table1",
            "--speed-kmh",
            "120",
            "--positions",
            "9",
            "--out",
            report.to_str().expect("utf8"),
        ];
        args.extend_from_slice(extra);
        let (code, out, err) = run(&args);
        assert_eq!(code, Some(0), "{out}\n{err}");
        let mut rd = csv::Reader::from_path(&report).expect("report");
        let head = rd.headers().expect("header").clone();
        let rows: Vec<csv::StringRecord> = rd.records().map(|r| r.expect("row")).collect();
        (head, rows)
    };
    let (head, r) = rows(&[]);
    let col = |name: &str| head.iter().position(|h| h == name).expect(name);
    assert_eq!(r.len(), 2);
    for name in ["straightedge_dip_low_mm", "gradient_index_mrad"] {
        let (a, b): (f64, f64) = (
            r[0][col(name)].parse().expect(name),
            r[1][col(name)].parse().expect(name),
        );
        // x through m and back (last bits), printed with few digits.
        assert!(
            (a - b).abs() <= 1e-9 * a.abs().max(1.0),
            "{name}: {a} vs {b}"
        );
    }
    assert!(!r[1][col("warnings")].contains("option_overrides_header"));
    // The sign forced against the header: read as told, and said.
    let (head, r) = rows(&["--sign", "dip-positive"]);
    let w = &r[1][head.iter().position(|h| h == "warnings").expect("warnings")];
    assert!(
        w.contains("option_overrides_header") && w.contains("Height [mm]"),
        "{w}"
    );
    let _ = std::fs::remove_dir_all(d);
}

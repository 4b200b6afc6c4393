#![cfg(not(target_arch = "wasm32"))]
//! `wheelrail simulate`: summary JSON in interface units, series CSV, and
//! clear refusals of bad input (exit status 2, nothing half-done).

use crate::cli_common;
use cli_common::run;

fn weld() -> String {
    format!(
        "{}/data/welds/synthetic-dip-0.15mm-1mm.csv",
        env!("CARGO_MANIFEST_DIR")
    )
}

#[test]
fn weld_summary_json_and_series_csv() {
    let csv = std::env::temp_dir().join(format!("wheelrail-series-{}.csv", std::process::id()));
    let w = weld();
    let (code, out, err) = run(&[
        "simulate",
        "--track",
        "correa2012-table1",
        "--speed-kmh",
        "80",
        "--weld",
        &w,
        "--weld-at",
        "0.8333",
        "--json",
        "--out",
        csv.to_str().expect("utf8"),
    ]);
    assert_eq!(code, Some(0), "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("JSON");
    let v = &v["summary"];
    let max = v["max_force_kn"].as_f64().expect("max_force_kn");
    let stat = v["static_force_kn"].as_f64().expect("static_force_kn");
    assert_eq!(stat, 100.0);
    // A 0.15 mm weld dip at 80 km/h: a dynamic increment of some per cent,
    // no loss of contact.
    assert!(max > 105.0 && max < 200.0, "{max}");
    assert!(
        (v["dynamic_increment_percent"].as_f64().expect("di") - 100.0 * (max / stat - 1.0)).abs()
            < 1e-10
    );
    assert_eq!(v["contact_losses"].as_array().map(Vec::len), Some(0));
    let text = std::fs::read_to_string(&csv).expect("series written");
    // Comment lines first (program, set, units, the scenario), then the
    // core's one column order.
    assert!(text.starts_with("# wheelrail "), "{}", &text[..80]);
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    assert_eq!(
        lines.next(),
        Some("x_m,t_s,force_kn,wheel_mm,rail_mm,irregularity_mm,irregularity_raw_mm")
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|c| c.parse().expect("number")).collect())
        .collect();
    // 6 m at 1 mm spacing, both ends included.
    assert_eq!(rows.len(), 6001);
    let fmax = rows.iter().map(|r| r[2]).fold(f64::MIN, f64::max);
    // The summary's max is taken at every step, the series at 1 mm: close.
    assert!(fmax <= max + 1e-9 && fmax > max - 1.0, "{fmax} vs {max}");
}

#[test]
fn flat_loses_contact() {
    let (code, out, err) = run(&[
        "simulate",
        "--track",
        "correa2012-table1",
        "--speed-kmh",
        "86.4",
        "--flat-depth-mm",
        "2",
        "--flat-length-mm",
        "150",
        "--json",
    ]);
    assert_eq!(code, Some(0), "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("JSON");
    let losses = v["summary"]["contact_losses"].as_array().expect("losses");
    assert!(!losses.is_empty(), "{out}");
    assert!(losses[0]["length_mm"].as_f64().expect("length") > 0.0);
}

/// `--path paper` (canonical form, linear a_i/c_i) runs the shipped sets of
/// both standard tracks and agrees with the default common-pole path on the
/// paper's flat (2 mm × 150 mm, 86.4 km/h): the impact peak within 3 % (the
/// paths differ by < 1 % on the order-14 test fit, tests/simulate_paper.rs;
/// the paper path's set is of order 12 on correa2012-table1, the default's
/// 18, which moves the peak by up to 2 %).
#[test]
fn paper_path_runs_on_both_standard_tracks() {
    /// Relative agreement of the two paths' peak forces.
    const PEAK_TOL: f64 = 0.03;
    for track in ["correa2012-table1", "pieringer2008"] {
        let peak = |path: &str| {
            let (code, out, err) = run(&[
                "simulate",
                "--track",
                track,
                "--speed-kmh",
                "86.4",
                "--flat-depth-mm",
                "2",
                "--flat-length-mm",
                "150",
                "--path",
                path,
                "--json",
            ]);
            assert_eq!(code, Some(0), "{track} --path {path}: {err}");
            let v: serde_json::Value = serde_json::from_str(&out).expect("JSON");
            let v = &v["summary"];
            assert_eq!(v["track_path"], path);
            v["max_force_kn"].as_f64().expect("max_force_kn")
        };
        let (paper, common) = (peak("paper"), peak("common-pole"));
        println!("{track}: peak {paper:.1} kN (paper path) vs {common:.1} kN (common-pole)");
        assert!(paper > 200.0, "{track}: {paper} kN");
        assert!(
            (paper - common).abs() / common < PEAK_TOL,
            "{track}: {paper} vs {common} kN"
        );
    }
}

#[test]
fn bad_input_exits_2() {
    let dir = std::env::temp_dir().join(format!("wheelrail-sim-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("tmp");
    let unsorted = dir.join("unsorted.csv");
    std::fs::write(&unsorted, "x_mm,r_mm\n0,0\n10,0.1\n5,0.05\n20,0\n").expect("write");
    let u = unsorted.to_str().expect("utf8").to_string();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["--speed-kmh", "-80"], "speed -80 km/h: must be > 0"),
        (
            vec!["--speed-kmh", "80", "--unsprung-kg", "0"],
            "unsprung mass m_w 0 kg: must be > 0",
        ),
        (
            vec!["--speed-kmh", "80", "--wheel-load-kn", "NaN"],
            "wheel load w (kn): enter a number",
        ),
        (vec!["--speed-kmh", "80", "--weld", &u], "line 4"),
        (
            vec![
                "--speed-kmh",
                "80",
                "--filter",
                "rolling-circle",
                "--wheel-radius-mm",
                "0",
            ],
            "rolling-circle wheel radius r 0 mm: must be > 0",
        ),
        (
            vec!["--speed-kmh", "80", "--flat-depth-mm", "1"],
            "go together",
        ),
    ];
    for (extra, needle) in cases {
        let mut args = vec!["simulate", "--track", "pieringer2008"];
        args.extend(extra);
        let (code, out, err) = run(&args);
        assert_eq!(code, Some(2), "{args:?}: {out} {err}");
        assert!(err.to_lowercase().contains(needle), "{args:?}: {err}");
    }
    let (code, _, err) = run(&[
        "simulate",
        "--track",
        "correa2012-table1",
        "--speed-kmh",
        "80",
        "--model",
        "fe",
    ]);
    assert_eq!(code, Some(2));
    assert!(err.contains("causal"), "{err}");
}

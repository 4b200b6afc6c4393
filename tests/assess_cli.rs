//! `wheelrail assess` over a folder of 50 generated weld profiles and two
//! malformed files: CSV and HTML reports, reasons for the bad files, and the
//! documented exit status.
#![cfg(not(target_arch = "wasm32"))]

use std::f64::consts::PI;
use std::path::Path;
use std::process::Command;

/// A weld on 1 m (dip positive): a cosine dip of depth d and length λ centred
/// at 500 mm, and a cosine crown of d/5 over 150 mm centred at 250 mm.
fn weld_r(x: f64, d: f64, lambda: f64) -> f64 {
    let cosine = |depth: f64, len: f64, centre: f64| {
        let u = x - centre + 0.5 * len;
        if (0.0..=len).contains(&u) {
            0.5 * depth * (1.0 - (2.0 * PI * u / len).cos())
        } else {
            0.0
        }
    };
    cosine(d, lambda, 500.0) + cosine(-d / 5.0, 150.0, 250.0)
}

/// 25 depths 0.05 … 0.41 mm (dip lengths 100 … 340 mm) × spacings 1 and
/// 5 mm; returns (name, d).
fn write_profiles(dir: &Path) -> Vec<(String, f64)> {
    let mut out = Vec::new();
    for k in 0..25 {
        let d = 0.05 + 0.015 * k as f64;
        let lambda = 100.0 + 10.0 * k as f64;
        for step in [1usize, 5] {
            let name = format!("weld-{k:02}-{step}mm.csv");
            let mut text = format!("# generated weld, d = {d} mm, length {lambda} mm\nx_mm,r_mm\n");
            for i in (0..=1000).step_by(step) {
                let x = i as f64;
                text.push_str(&format!("{x},{:.6}\n", weld_r(x, d, lambda)));
            }
            std::fs::write(dir.join(&name), text).unwrap();
            out.push((name, d));
        }
    }
    out
}

fn assess(dir: &Path, extra: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_wheelrail"))
        .arg("assess")
        .arg(dir.join("in"))
        .args(["--track", "correa2012-table1", "--speed-kmh", "120"])
        .arg("--out")
        .arg(dir.join("report.csv"))
        .arg("--html")
        .arg(dir.join("report.html"))
        .args(extra)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

#[test]
fn folder_of_52_files_reports_and_exits_as_documented() {
    let tmp = tempfile::tempdir().unwrap();
    let input = tmp.path().join("in");
    std::fs::create_dir(&input).unwrap();
    let welds = write_profiles(&input);
    assert_eq!(welds.len(), 50);
    // Two malformed files: text in a number column, and a 0.5 m profile
    // (shorter than the 1 m straightedge).
    std::fs::write(input.join("bad-text.csv"), "x_mm,r_mm\n0,0\n1,zero\n2,0\n").unwrap();
    let short: String = (0..=500).map(|i| format!("{i},0\n")).collect();
    std::fs::write(input.join("bad-short.csv"), short).unwrap();
    // Not a profile extension: ignored.
    std::fs::write(input.join("notes.md"), "not a profile").unwrap();

    let (status, stdout, stderr) = assess(tmp.path(), &[]);
    // Exit status: the number of files that could not be assessed.
    assert_eq!(status, 2, "stdout {stdout}\nstderr {stderr}");
    assert!(stdout.contains("52 files: 50 assessed"), "{stdout}");
    assert!(!stderr.contains("error:"), "{stderr}");

    let mut rd = csv::Reader::from_path(tmp.path().join("report.csv")).unwrap();
    let head = rd.headers().unwrap().clone();
    let col = |name: &str| head.iter().position(|h| h == name).unwrap();
    let rows: Vec<csv::StringRecord> = rd.records().map(|r| r.unwrap()).collect();
    assert_eq!(rows.len(), 52);
    for name in [
        "worst_max_force_kn",
        "gradient_index_mrad",
        "straightedge_dip_low_mm",
    ] {
        col(name);
    }
    let by_file = |f: &str| {
        rows.iter()
            .find(|r| r[col("file")].ends_with(f))
            .unwrap_or_else(|| panic!("{f} missing"))
    };
    let e = &by_file("bad-text.csv")[col("error")];
    assert!(
        e.contains("line 3") && e.contains("'zero' is not a number"),
        "{e}"
    );
    let e = &by_file("bad-short.csv")[col("error")];
    assert!(e.contains("shorter than the 1000 mm straightedge"), "{e}");
    let mut out_of_tolerance = 0;
    for (name, d) in &welds {
        let r = by_file(name);
        assert_eq!(&r[col("error")], "");
        // The straightedge reads the dip d (rail low, negative); values are
        // written to 1e-6 mm, the profile to 1e-6 mm.
        let dip: f64 = r[col("straightedge_dip_low_mm")].parse().unwrap();
        assert!((dip + d).abs() < 3e-6, "{name}: {dip} vs −{d}");
        // Band below 160 km/h: −0.2 / +0.3 mm.
        let expect = if *d <= 0.2 { "pass" } else { "fail" };
        assert_eq!(&r[col("straightedge_pass")], expect, "{name}");
        if &r[col("pass")] == "fail" {
            out_of_tolerance += 1;
        }
        let f: f64 = r[col("worst_max_force_kn")].parse().unwrap();
        assert!(f > 100.0 && f < 400.0, "{name}: {f} kN");
    }
    assert!(out_of_tolerance >= 20);

    let html = std::fs::read_to_string(tmp.path().join("report.html")).unwrap();
    assert_eq!(html.matches("<svg").count(), 50);
    for banned in [
        "<script",
        "<link",
        "src=\"http",
        "href=\"http",
        "url(http",
        "@import",
    ] {
        assert!(!html.contains(banned), "HTML not self-contained: {banned}");
    }
    assert!(html.contains(&format!("wheelrail {}", env!("CARGO_PKG_VERSION"))));
    assert!(html.contains("to be replaced by your administration"));
    assert!(html.contains("Steenbergen and C. Esveld"));
    // P2 of each weld, with the formula and its source.
    assert!(html.contains("P2 (Jenkins et al. 1974): <b>"));
    assert!(html.contains("Railway Engineering Journal 3 (1974)"));
    assert!(html.contains("bad-text.csv") && html.contains("bad-short.csv"));
    // Most severe first: the first weld section is out of tolerance and the
    // deepest weld (k = 24) comes before the shallowest (k = 00).
    let first = html.find("<div class=\"weld\">").unwrap();
    assert!(
        html[first..].starts_with("<div class=\"weld\"><h3>")
            && html[first..first + 300].contains("fail")
    );
    let pos = |s: &str| html[first..].find(s).unwrap();
    assert!(pos("weld-24-1mm.csv") < pos("weld-00-1mm.csv"));

    // --strict also counts the out-of-tolerance welds.
    let (status, _, _) = assess(tmp.path(), &["--strict"]);
    assert_eq!(status, 2 + out_of_tolerance);
}

#[test]
fn setup_errors_exit_2_before_any_file() {
    let tmp = tempfile::tempdir().unwrap();
    std::fs::create_dir(tmp.path().join("in")).unwrap();
    let band = tmp.path().join("band.json");
    std::fs::write(
        &band,
        r#"{"schema_version": 1, "source": "x", "base_mm": 1000, "bands": [{"from_kmh": 0, "to_kmh": 100, "dip_low_min_mm": -0.2, "peak_high_max_mm": 0.3}, {"from_kmh": 120, "to_kmh": null, "dip_low_min_mm": -0.1, "peak_high_max_mm": 0.3}]}"#,
    )
    .unwrap();
    let (status, _, stderr) = assess(tmp.path(), &["--band", band.to_str().unwrap()]);
    assert_eq!(status, 2);
    assert!(
        stderr.contains("error: --band") && stderr.contains("bands[1].from_kmh"),
        "{stderr}"
    );
    assert!(!tmp.path().join("report.csv").exists());
    // An empty folder: nothing to assess, nothing failed.
    let (status, stdout, _) = assess(tmp.path(), &[]);
    assert_eq!(status, 0, "{stdout}");
    assert!(stdout.contains("0 files"));
}

#![cfg(not(target_arch = "wasm32"))]
//! `wheelrail receptance` prints the core's receptance as JSON or a table, and
//! refuses bad input with a clear message and exit status 2.

use crate::cli_common;
use cli_common::run;
use wheelrail::track::Track;
use wheelrail::track::receptance::{ReceptanceProblem, periodic};

#[test]
fn json_matches_the_library() {
    let (code, out, err) = run(&[
        "receptance",
        "--track",
        "pieringer2008",
        "--x",
        "0.325",
        "--freq",
        "50:1500:4",
        "--json",
    ]);
    assert_eq!(code, Some(0), "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("JSON output");
    assert_eq!(v["track"], "pieringer2008");
    assert_eq!(v["x_m"], 0.325);
    let f: Vec<f64> = serde_json::from_value(v["freq_hz"].clone()).expect("freq");
    assert_eq!(f.len(), 4);
    // lo:hi:n is linear and inclusive.
    for (got, want) in f
        .iter()
        .zip([50.0, 1450.0 / 3.0 + 50.0, 2900.0 / 3.0 + 50.0, 1500.0])
    {
        assert!((got - want).abs() < 1e-9, "{f:?}");
    }
    let re: Vec<f64> = serde_json::from_value(v["re_m_per_n"].clone()).expect("re");
    let im: Vec<f64> = serde_json::from_value(v["im_m_per_n"].clone()).expect("im");
    let lib = periodic(&ReceptanceProblem {
        track: Track::standard("pieringer2008").expect("track"),
        positions_m: vec![0.325],
        freq_hz: f,
    })
    .expect("receptance");
    for j in 0..4 {
        // Printed as shortest round-trip floats; serde_json's default parser
        // may be off by an ulp or so, hence 1e-14 relative.
        let want = lib.alpha[0][j];
        assert!(
            (re[j] - want.re).abs() <= 1e-14 * want.norm(),
            "{} vs {}",
            re[j],
            want.re
        );
        assert!(
            (im[j] - want.im).abs() <= 1e-14 * want.norm(),
            "{} vs {}",
            im[j],
            want.im
        );
    }
}

#[test]
fn fe_model_and_table_output() {
    let (code, out, err) = run(&[
        "receptance",
        "--track",
        "correa2012-table1",
        "--x",
        "0",
        "--freq",
        "100,200",
        "--model",
        "fe",
    ]);
    assert_eq!(code, Some(0), "{err}");
    assert!(out.contains("freq_hz") && out.contains("|α| m/N"), "{out}");
    assert_eq!(
        out.lines()
            .filter(
                |l| l.trim_start().starts_with("100.000") || l.trim_start().starts_with("200.000")
            )
            .count(),
        2,
        "{out}"
    );
}

#[test]
fn bad_input_exits_2_with_a_message() {
    let dir = std::env::temp_dir().join(format!("wheelrail-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("tmp dir");
    let mut t = Track::standard("correa2012-table1").expect("track");
    t.ballast.stiffness_n_per_m = -5.0e7;
    let bad = dir.join("bad-track.json");
    std::fs::write(&bad, serde_json::to_string(&t).expect("json")).expect("write");
    let cases: [(Vec<&str>, &str); 4] = [
        (
            vec![
                "--track",
                bad.to_str().expect("utf8"),
                "--x",
                "0",
                "--freq",
                "100",
            ],
            "ballast.stiffness_n_per_m",
        ),
        (
            vec!["--track", "nope", "--x", "0", "--freq", "100"],
            "neither a standard track",
        ),
        (
            vec!["--track", "pieringer2008", "--x", "0", "--freq", "0,100"],
            "freq_hz[0]",
        ),
        (
            vec!["--track", "pieringer2008", "--x", "0", "--freq", "10:1"],
            "lo:hi:n",
        ),
    ];
    for (args, needle) in cases {
        let mut full = vec!["receptance"];
        full.extend(args);
        let (code, out, err) = run(&full);
        assert_eq!(code, Some(2), "{full:?}: {out} {err}");
        assert!(err.contains(needle), "{full:?}: {err}");
        assert!(out.is_empty(), "nothing on stdout: {out}");
    }
}

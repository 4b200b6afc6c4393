#![cfg(not(target_arch = "wasm32"))]
//! `wheelrail simulate … --verify`: the user's case on the fast model and on
//! the full finite-element reference, side by side.

use std::process::Command;

fn wheelrail(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_wheelrail"))
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn verify_prints_both_summaries_and_their_differences() {
    // The paper's flat of Fig. 8 (0.9 × 100 mm) at 100 km/h on pieringer2008,
    // over 4 m.
    let out = wheelrail(&[
        "simulate",
        "--track",
        "pieringer2008",
        "--speed-kmh",
        "100",
        "--flat-depth-mm",
        "0.9",
        "--flat-length-mm",
        "100",
        "--length-m",
        "4",
        "--verify",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["fast"]["model"], "fast");
    assert_eq!(v["fe"]["model"], "fe");
    let diffs = v["differences"].as_array().unwrap();
    let names: Vec<&str> = diffs
        .iter()
        .map(|d| d["figure"].as_str().unwrap())
        .collect();
    assert_eq!(
        names,
        [
            "peak contact force",
            "lowest contact force",
            "contact loss (total length)",
            "rail displacement range"
        ]
    );
    // Each difference is fast − FE of the two summaries' own figures.
    let peak = &diffs[0];
    let (fast, fe) = (
        v["fast"]["max_force_kn"].as_f64().unwrap(),
        v["fe"]["max_force_kn"].as_f64().unwrap(),
    );
    assert_eq!(peak["fast"].as_f64().unwrap(), fast);
    assert_eq!(peak["fe"].as_f64().unwrap(), fe);
    assert!((peak["relative"].as_f64().unwrap() - (fast - fe) / fe).abs() < 1e-12);
    // The fast model's accuracy on this case (docs/accuracy.md: 0.03 % on
    // the flat's peak): within 2 %.
    assert!(peak["relative"].as_f64().unwrap().abs() < 0.02, "{peak}");
    // The flat lifts the wheel in both: the lowest force is 0, no relative
    // difference of a zero reference.
    assert_eq!(diffs[1]["fe"].as_f64().unwrap(), 0.0);
    assert!(diffs[1]["relative"].is_null());
    assert!(diffs[2]["fe"].as_f64().unwrap() > 0.0);
    assert!(v["fe_ms"].as_f64().unwrap() > v["fast_ms"].as_f64().unwrap());
}

#[test]
fn verify_refuses_a_hysteretic_track_with_the_reason() {
    let out = wheelrail(&["simulate", "--track", "correa2012-table1", "--verify"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.starts_with(
            "error: verification: correa2012-table1 has hysteretic damping (loss factors)"
        ),
        "{err}"
    );
    let out = wheelrail(&[
        "simulate",
        "--track",
        "pieringer2008",
        "--verify",
        "--model",
        "fe",
    ]);
    assert!(
        String::from_utf8(out.stderr)
            .unwrap()
            .contains("leave out --model fe")
    );
}

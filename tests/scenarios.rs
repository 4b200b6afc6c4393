#![cfg(not(target_arch = "wasm32"))]
//! The scenario files of `tests/scenarios/` through `wheelrail simulate
//! --scenario F --json`: each gives the committed summary
//! (`tests/scenarios/expected/`), which the browser test
//! (`tests/web_scenarios.rs`) checks the wasm API against, so the CLI and
//! the page give the same numbers. Also: the CLI's defaults are the page's,
//! `--print-scenario` round-trips, and the library call gives the same.
//!
//! `WHEELRAIL_BLESS_SCENARIOS=1 cargo test --test native scenarios::` rewrites the
//! expected summaries (after a deliberate change of the model).

use crate::scenario_common;

use scenario_common::{SCENARIOS, compare, fit_json, weld_file};
use std::path::{Path, PathBuf};
use std::process::Command;
use wheelrail::scenario::{Calculator, Scenario};

fn dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenarios")
}

fn cli(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_wheelrail"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("the wheelrail binary runs");
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("utf8")
}

/// The `summary` of `wheelrail simulate <args> --json`.
fn summary(args: &[&str]) -> serde_json::Value {
    let mut a = vec!["simulate"];
    a.extend(args);
    a.push("--json");
    let v: serde_json::Value = serde_json::from_str(&cli(&a)).expect("JSON");
    v["summary"].clone()
}

#[test]
fn every_scenario_file_gives_its_committed_summary() {
    let bless = std::env::var_os("WHEELRAIL_BLESS_SCENARIOS").is_some();
    assert!(SCENARIOS.len() >= 10);
    let mut failures = Vec::new();
    for (name, _, expected) in SCENARIOS {
        let file = dir().join(format!("{name}.json"));
        let got = summary(&["--scenario", file.to_str().expect("utf8")]);
        if bless {
            let text = serde_json::to_string_pretty(&got).expect("json") + "\n";
            std::fs::write(dir().join(format!("expected/{name}.json")), text).expect("write");
            continue;
        }
        let want: serde_json::Value = serde_json::from_str(expected).expect("expected JSON");
        if let Err(e) = compare(&got, &want, name) {
            failures.push(e);
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
fn the_library_gives_what_the_cli_gives() {
    // The second native front end: the core called directly.
    for (name, text, expected) in SCENARIOS {
        let mut s = Scenario::from_json(text).expect("scenario");
        s.read_files(weld_file).expect("weld file");
        let set = s.coefficient_set_name().expect("set").expect("shipped");
        let out = Calculator::from_json(fit_json(&set))
            .expect("set")
            .run(&s)
            .expect("run");
        let got = serde_json::to_value(&out.summary).expect("json");
        let want: serde_json::Value = serde_json::from_str(expected).expect("expected JSON");
        compare(&got, &want, name).unwrap();
    }
}

#[test]
fn the_cli_defaults_are_the_pages() {
    // The command of the README, with nothing but the track, the speed and
    // the example weld, is the page's first result (`page-default`, which
    // the e2e test checks the page against): the weld 10 cm before a
    // sleeper, the paper's vehicle and 25 mm filter.
    let got = summary(&[
        "--track",
        "correa2012-table1",
        "--speed-kmh",
        "80",
        "--weld",
        "data/welds/synthetic-dip-0.15mm-5mm.csv",
    ]);
    let want: serde_json::Value = serde_json::from_str(
        SCENARIOS
            .iter()
            .find(|(n, ..)| *n == "page-default")
            .expect("page-default")
            .2,
    )
    .expect("JSON");
    compare(&got, &want, "defaults").unwrap();
    // 123.0 kN, as the page has always shown for its default case.
    assert!((got["max_force_kn"].as_f64().expect("max") - 123.0).abs() < 0.05);
}

#[test]
fn printed_scenarios_round_trip_exactly() {
    let tmp = tempfile::tempdir().expect("tmp");
    for (name, ..) in SCENARIOS {
        let file = dir().join(format!("{name}.json"));
        let f = file.to_str().expect("utf8");
        let printed = cli(&["simulate", "--scenario", f, "--print-scenario"]);
        // Every default is filled in: the printed document names them all.
        let v: serde_json::Value = serde_json::from_str(&printed).expect("JSON");
        for key in [
            "track",
            "track_path",
            "speed_kmh",
            "vehicle",
            "contact_filter",
            "run",
        ] {
            assert!(v.get(key).is_some(), "{name}: {key} missing");
        }
        if let Some(w) = v.get("weld").filter(|w| !w.is_null()) {
            assert!(w["position_fraction_of_bay"].is_number(), "{name}");
            assert!(w.get("file").is_none(), "{name}: the samples are inline");
        }
        let copy = tmp.path().join(format!("{name}.json"));
        std::fs::write(&copy, &printed).expect("write");
        let c = copy.to_str().expect("utf8");
        // Printing the printed scenario changes nothing, and it runs to the
        // very same summary (byte for byte: same inputs, same binary).
        assert_eq!(
            cli(&["simulate", "--scenario", c, "--print-scenario"]),
            printed
        );
        assert_eq!(
            summary(&["--scenario", c]).to_string(),
            summary(&["--scenario", f]).to_string(),
            "{name}"
        );
    }
}

#[test]
fn options_override_the_scenario_file() {
    let file = dir().join("pieringer-flat-over-sleeper.json");
    let f = file.to_str().expect("utf8");
    let base = summary(&["--scenario", f]);
    let faster = summary(&["--scenario", f, "--speed-kmh", "140"]);
    assert_eq!(faster["speed_kmh"].as_f64(), Some(140.0));
    assert_ne!(base["max_force_kn"], faster["max_force_kn"]);
    // The same case given by options only.
    let by_options = summary(&[
        "--track",
        "pieringer2008",
        "--speed-kmh",
        "100",
        "--flat-depth-mm",
        "0.9",
        "--flat-length-mm",
        "100",
        "--length-m",
        "3.5",
    ]);
    compare(&by_options, &base, "options").unwrap();
}

#[test]
fn simulate_takes_the_rolling_circle_by_options() {
    let want: serde_json::Value = serde_json::from_str(
        SCENARIOS
            .iter()
            .find(|(n, ..)| *n == "correa-rolling-circle")
            .expect("scenario")
            .2,
    )
    .expect("JSON");
    let got = summary(&[
        "--track",
        "correa2012-table1",
        "--speed-kmh",
        "120",
        "--weld",
        "data/welds/synthetic-dip-0.35mm-fails-1mm.csv",
        "--filter",
        "rolling-circle",
        "--wheel-radius-mm",
        "460",
    ]);
    compare(&got, &want, "rolling circle").unwrap();
    // It is not the moving average's result.
    let ma = summary(&[
        "--track",
        "correa2012-table1",
        "--speed-kmh",
        "120",
        "--weld",
        "data/welds/synthetic-dip-0.35mm-fails-1mm.csv",
    ]);
    assert!(compare(&ma, &want, "moving average").is_err());
}

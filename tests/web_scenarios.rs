#![cfg(target_arch = "wasm32")]
//! The scenario files of `tests/scenarios/` through the wasm API in
//! Chromium: each gives the summary that `wheelrail simulate --scenario F
//! --json` gives (committed in `tests/scenarios/expected/`, checked against
//! the CLI by `tests/scenarios.rs`), to 1e-9 relative.

use crate::scenario_common;

use scenario_common::{SCENARIOS, compare, fit_json, weld_file};
use wasm_bindgen::JsValue;
use wasm_bindgen_test::wasm_bindgen_test;
use wheelrail::scenario::Scenario;
use wheelrail::wasm;

#[wasm_bindgen_test]
fn every_scenario_file_gives_the_clis_summary_in_the_browser() {
    assert!(SCENARIOS.len() >= 10);
    let mut failures = Vec::new();
    for (name, text, expected) in SCENARIOS {
        // The page hands the wasm API the samples inline: the scenario's
        // weld file is read first, as the page reads a pasted or opened
        // file.
        let mut s = Scenario::from_json(text).expect("scenario");
        s.read_files(weld_file).expect("weld file");
        let js: JsValue = js_sys::JSON::parse(&s.to_json()).expect("JS object");
        let set = wasm::coefficient_set_name(js.clone())
            .expect("set name")
            .expect("a shipped set");
        let mut calc = wasm::Calculator::new(fit_json(&set)).expect("calculator");
        let out = calc.run(js).expect("run");
        let summary: String = js_sys::JSON::stringify(&out.summary().expect("summary"))
            .expect("JSON")
            .into();
        let got: serde_json::Value = serde_json::from_str(&summary).expect("summary JSON");
        let want: serde_json::Value = serde_json::from_str(expected).expect("expected JSON");
        if let Err(e) = compare(&got, &want, name) {
            failures.push(e);
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

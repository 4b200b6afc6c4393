#![cfg(target_arch = "wasm32")]
//! The browser tests, one wasm test binary: `wasm-pack test --headless
//! --chrome` runs it in headless Chromium (`scripts/test.sh`, the browser
//! lane). Each `tests/NAME.rs` below is a module of it: the `web*` files are
//! the wasm binding's tests, and the `fit_*` files the fitting core's, which
//! also run natively as modules of `tests/native.rs`. One binary instead of
//! eight is one link, one wasm-bindgen pass and one browser session.
//! `every_test_file_is_run` (`tests/native.rs`) checks that no file with
//! browser tests is left out.

wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

// Helpers shared by several test files.
mod fit_common;
mod scenario_common;

#[path = "fit_api.rs"]
mod fit_api;
#[path = "fit_forms.rs"]
mod fit_forms;
#[path = "fit_rfp.rs"]
mod fit_rfp;
#[path = "fit_vector_fit.rs"]
mod fit_vector_fit;
#[path = "web.rs"]
mod web;
#[path = "web_custom.rs"]
mod web_custom;
#[path = "web_scenarios.rs"]
mod web_scenarios;
#[path = "web_track.rs"]
mod web_track;

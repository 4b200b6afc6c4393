#![cfg(target_arch = "wasm32")]
//! Browser tests of the wasm API (`src/wasm.rs`), run by
//! `wasm-pack test --headless --chrome` in a real Chromium.

use wasm_bindgen::{JsCast, JsError, JsValue};
use wasm_bindgen_test::{wasm_bindgen_test, wasm_bindgen_test_configure};
use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement};
use wheelrail::wasm;

wasm_bindgen_test_configure!(run_in_browser);

/// A canvas of `css_w`×`css_h` CSS px with a backing store scaled by `ratio`,
/// attached to the document (plotters measures text through the DOM).
fn canvas(css_w: u32, css_h: u32, ratio: f64) -> HtmlCanvasElement {
    let document = web_sys::window().unwrap().document().unwrap();
    let canvas: HtmlCanvasElement = document
        .create_element("canvas")
        .unwrap()
        .dyn_into()
        .unwrap();
    canvas.set_width((f64::from(css_w) * ratio).round() as u32);
    canvas.set_height((f64::from(css_h) * ratio).round() as u32);
    canvas
        .set_attribute("style", &format!("width:{css_w}px;height:{css_h}px"))
        .unwrap();
    document.body().unwrap().append_child(&canvas).unwrap();
    canvas
}

/// RGBA pixels of the canvas, row-major.
fn pixels(canvas: &HtmlCanvasElement) -> Vec<u8> {
    let ctx: CanvasRenderingContext2d = canvas
        .get_context("2d")
        .unwrap()
        .unwrap()
        .dyn_into()
        .unwrap();
    let (w, h) = (canvas.width(), canvas.height());
    ctx.get_image_data(0.0, 0.0, f64::from(w), f64::from(h))
        .unwrap()
        .data()
        .0
}

/// Counts pixels inside the rectangle [x0, x1)×[y0, y1) that satisfy `pred`.
fn count(
    px: &[u8],
    width: u32,
    (x0, x1): (u32, u32),
    (y0, y1): (u32, u32),
    pred: impl Fn(&[u8]) -> bool,
) -> usize {
    (y0..y1)
        .flat_map(|y| (x0..x1).map(move |x| ((y * width + x) * 4) as usize))
        .filter(|&i| pred(&px[i..i + 4]))
        .count()
}

fn dark(p: &[u8]) -> bool {
    p[3] > 0 && p[0] < 110 && p[1] < 110 && p[2] < 110
}

/// The curve's colour, (31, 119, 180), up to anti-aliasing.
fn curve_blue(p: &[u8]) -> bool {
    p[2] > 140 && p[0] < 90 && (p[1] as i32 - 119).abs() < 40
}

fn message(err: JsError) -> String {
    let value: JsValue = err.into();
    let err: js_sys::Error = value.dyn_into().expect("a JsError is a JS Error");
    err.message().into()
}

#[wasm_bindgen_test]
fn version_is_the_crate_version() {
    assert_eq!(wasm::version(), env!("CARGO_PKG_VERSION"));
}

#[wasm_bindgen_test]
fn hertz_curve_crosses_the_wasm_boundary_in_interface_units() {
    let curve = wasm::hertz_curve(93.7, 0.1, 11).unwrap();
    let (d, f) = (curve.delta_mm().to_vec(), curve.force_kn().to_vec());
    assert_eq!((d.len(), f.len()), (11, 11));
    // δ = 0.1 mm with C_H = 93.7 GN/m^1.5 gives exactly 93.7 kN, up to rounding.
    assert!((f[10] - 93.7).abs() < 1e-9, "f(0.1 mm) = {} kN", f[10]);
    assert!((curve.max_force_kn() - 93.7).abs() < 1e-9);
    assert_eq!(wasm::paper_hertz_constant(), 93.7);
}

#[wasm_bindgen_test]
fn draws_a_sharp_chart_with_axes_labels_and_curve() {
    let ratio = 2.0;
    let c = canvas(800, 500, ratio);
    let curve = wasm::draw_hertz_chart(&c, 0.2, ratio).unwrap();
    // 93.7e9 · (2e-4)^1.5 N = 265.02 kN.
    assert!((curve.max_force_kn() - 265.02).abs() < 0.01);

    let (w, h) = (c.width(), c.height());
    assert_eq!((w, h), (1600, 1000));
    let px = pixels(&c);
    let total = (w * h) as usize;
    let white = count(&px, w, (0, w), (0, h), |p| {
        p[0] > 250 && p[1] > 250 && p[2] > 250
    });
    assert!(
        white > total / 2,
        "background should be mostly white: {white}/{total}"
    );
    let blue = count(&px, w, (0, w), (0, h), curve_blue);
    // The curve spans the plot's width at 2.5 CSS px ≈ 5 device px thick.
    assert!(blue > 3000, "curve pixels: {blue}");
    // Text in the label areas: the y-axis title in the leftmost 40 CSS px and the
    // x-axis title in the bottom 30 CSS px. Blank here means no font rendered.
    let y_title = count(&px, w, (0, 80), (0, h), dark);
    let x_title = count(&px, w, (0, w), (h - 60, h), dark);
    assert!(y_title > 200, "y-axis title pixels: {y_title}");
    assert!(x_title > 200, "x-axis title pixels: {x_title}");
    c.remove();
}

#[wasm_bindgen_test]
fn bad_inputs_return_errors_with_the_core_message() {
    let c = canvas(400, 300, 1.0);
    let err = wasm::draw_hertz_chart(&c, -1.0, 1.0)
        .err()
        .expect("δ_max < 0 must fail");
    assert_eq!(
        message(err),
        "maximum compression must be finite and > 0 mm, got -1"
    );
    let err = wasm::draw_hertz_chart(&c, f64::NAN, 1.0)
        .err()
        .expect("NaN must fail");
    assert!(message(err).starts_with("maximum compression"));
    let err = wasm::draw_hertz_chart(&c, 0.2, 0.0)
        .err()
        .expect("ratio 0 must fail");
    assert!(message(err).starts_with("pixel ratio"));
    let err = wasm::hertz_curve(93.7, 0.2, 1)
        .err()
        .expect("1 sample must fail");
    assert!(message(err).starts_with("number of samples"));
    let err = wasm::hertz_curve(-93.7, 0.2, 10)
        .err()
        .expect("C_H < 0 must fail");
    assert!(message(err).contains("-93.7"));
    c.remove();

    let tiny = canvas(50, 50, 1.0);
    let err = wasm::draw_hertz_chart(&tiny, 0.2, 1.0)
        .err()
        .expect("tiny canvas must fail");
    assert!(message(err).contains("too small"));
    tiny.remove();
}

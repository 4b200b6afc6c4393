//! The JavaScript surface of wheelrail, and the only module with wasm-bindgen
//! types. It converts between JS values and the core's plain data and holds no
//! physics: every function here forwards to the core and turns its errors into
//! `JsError`s, whose message is the core error's text.
//!
//! Units at this interface: mm, kN, GN/m^1.5 (SI inside the core).

use js_sys::Float64Array;
use plotters_canvas::CanvasBackend;
use wasm_bindgen::prelude::*;
use web_sys::HtmlCanvasElement;

use crate::contact::{Contact, PAPER_C_H_GN_PER_M15};
use crate::plot::{self, HertzCurve};

/// Samples drawn for a chart's curve: smooth at any canvas width.
const CHART_SAMPLES: usize = 400;

/// The crate version, e.g. "0.1.0".
#[wasm_bindgen]
pub fn version() -> String {
    crate::VERSION.to_string()
}

/// The Hertz constant C_H of the paper's examples, in GN/m^1.5.
#[wasm_bindgen(js_name = paperHertzConstant)]
pub fn paper_hertz_constant() -> f64 {
    PAPER_C_H_GN_PER_M15
}

/// Sampled curve f(δ), copied out of wasm memory into `Float64Array`s.
#[wasm_bindgen]
pub struct Curve {
    x: Vec<f64>,
    y: Vec<f64>,
}

#[wasm_bindgen]
impl Curve {
    /// Compression δ in mm.
    #[wasm_bindgen(getter, js_name = deltaMm)]
    pub fn delta_mm(&self) -> Float64Array {
        Float64Array::from(self.x.as_slice())
    }

    /// Contact force f in kN.
    #[wasm_bindgen(getter, js_name = forceKn)]
    pub fn force_kn(&self) -> Float64Array {
        Float64Array::from(self.y.as_slice())
    }

    /// Contact force at the largest compression, in kN.
    #[wasm_bindgen(getter, js_name = maxForceKn)]
    pub fn max_force_kn(&self) -> f64 {
        self.y.last().copied().unwrap_or(0.0)
    }
}

impl From<HertzCurve> for Curve {
    fn from(c: HertzCurve) -> Self {
        Self {
            x: c.delta_mm,
            y: c.force_kn,
        }
    }
}

/// Samples the Hertzian law f = C_H·δ^{3/2} (paper, Eq. 7) with C_H in GN/m^1.5
/// at `samples` compressions from 0 to `deltaMaxMm` (mm); forces in kN.
#[wasm_bindgen(js_name = hertzCurve)]
pub fn hertz_curve(c_h_gn: f64, delta_max_mm: f64, samples: u32) -> Result<Curve, JsError> {
    let contact = Contact::from_gn_per_m15(c_h_gn)?;
    Ok(HertzCurve::new(&contact, delta_max_mm, samples as usize)?.into())
}

/// Draws the Hertzian contact law with the paper's C_H for δ from 0 to
/// `deltaMaxMm` (mm) on `canvas`, whose backing store (`canvas.width`,
/// `canvas.height`) is in device pixels; `pixelRatio` is `devicePixelRatio`, so
/// fonts and strokes keep their CSS size. Returns the curve drawn.
#[wasm_bindgen(js_name = drawHertzChart)]
pub fn draw_hertz_chart(
    canvas: &HtmlCanvasElement,
    delta_max_mm: f64,
    pixel_ratio: f64,
) -> Result<Curve, JsError> {
    let curve = HertzCurve::new(&Contact::paper(), delta_max_mm, CHART_SAMPLES)?;
    let backend = CanvasBackend::with_canvas_object(canvas.clone())
        .ok_or_else(|| JsError::new("canvas has no 2D rendering context"))?;
    plot::draw_hertz_chart(backend, &curve, pixel_ratio)?;
    Ok(curve.into())
}

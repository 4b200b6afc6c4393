//! The JavaScript surface of wheelrail, and the only module with wasm-bindgen
//! types. Each exported function converts JS values to core types, makes
//! one core call and converts back: the cases, defaults, placement, filters,
//! checks and error messages all live in [`crate::scenario`].
//!
//! Units at this interface: mm, kN, km/h, GN/m^1.5 (SI inside the core), and
//! every field name carries its unit.
//!
//! ```js
//! const calc = new Calculator(await (await fetch('../data/fits/correa2012-table1.json')).text());
//! const scenario = { ...defaultScenario(), speed_kmh: 80, weld: { x_mm: [...], r_mm: [...] } };
//! const out = calc.run(scenario);      // r positive = dip
//! out.summary.max_force_kn; out.drawForce(canvas, devicePixelRatio);
//! ```
//!
//! Errors are thrown as JS `Error`s whose message is the core's (in the
//! interface's units, e.g. `speed 0 km/h: must be > 0`) and whose `field`
//! property is the scenario field it concerns (`"speed_kmh"`,
//! `"vehicle.wheel_load_kn"`, `"weld"`, …), so that a page can show it next
//! to that field.
//!
//! Built twice: the page's module, and the browser worker's with the cargo
//! feature `worker`, which adds what the page need not carry: the
//! custom-track fit (`fitCustomTrack`), the exact receptance of the fit view
//! (`fitView`), the profile table reader (`parseProfileCsv`,
//! `readProfileTable`, `previewProfileTable`), the standard tracks'
//! parameters (`customTrackParameters`) and the reader of earlier links
//! (`scenarioFromLegacy`). (Charts stay in the page: plotters measures its
//! text through the page's DOM, which a worker has not.)

use js_sys::Float64Array;
use plotters_canvas::CanvasBackend;
use serde::Serialize;
use serde::de::DeserializeOwned;
use wasm_bindgen::prelude::*;
use web_sys::HtmlCanvasElement;

use crate::assess::Criteria;
#[cfg(feature = "worker")]
use crate::contact::Contact;
use crate::contact::PAPER_C_H_GN_PER_M15;
use crate::irregularity::{ContactFilter, MeasuredProfile};
#[cfg(feature = "worker")]
use crate::irregularity::{CsvOptions, parse_profile_csv, preview_profile_table, read_profile};
#[cfg(feature = "worker")]
use crate::plot::HertzCurve;
use crate::plot::{self, ChartMapping};
use crate::scenario::view::{FitView, OutcomeView, ProfileView as CoreProfileView, SweepKind};
use crate::scenario::{self, Scenario, ScenarioError};
#[cfg(feature = "worker")]
use crate::track::custom::CustomTrack;
use crate::track::deviations::Deviations;

/// Samples drawn for a chart's curve: smooth at any canvas width.
#[cfg(feature = "worker")]
const CHART_SAMPLES: usize = 400;

/// Largest SVG export side, CSS px.
pub const MAX_SVG_PX: u32 = 4000;

/// A thrown error: the message, and the interface field as `field`.
fn error(field: &str, message: &str) -> JsValue {
    let err = js_sys::Error::new(message);
    // Setting a property on a fresh Error cannot fail.
    let _ = js_sys::Reflect::set(&err, &"field".into(), &field.into());
    err.into()
}

fn scenario_error(e: ScenarioError) -> JsValue {
    error(&e.field(), &e.to_string())
}

/// Reads a JS value as `T` through its JSON text (`JSON.stringify`: NaN and
/// empty fields become `null`, which the core reports as "enter a number"),
/// the same reader as for files, so unknown fields are refused; an error
/// gives the JSON path under `root`.
fn from_js<T: DeserializeOwned>(value: JsValue, root: &str) -> Result<T, JsValue> {
    let text: String = js_sys::JSON::stringify(&value)
        .ok()
        .and_then(|t| t.as_string())
        .ok_or_else(|| error(root, &format!("{root}: expected an object")))?;
    crate::json::tracked(&text).map_err(|e| {
        let path = e.path;
        let field = if path == "." || path.is_empty() {
            root.to_string()
        } else if root.is_empty() {
            path
        } else {
            format!("{root}.{path}")
        };
        // serde_json ends its message with a position in the text, which
        // means nothing to the page: the field path says where.
        let message = e.message;
        let message = message
            .rfind(" at line ")
            .map_or(message.as_str(), |i| &message[..i]);
        error(&field, &format!("{field}: {message}"))
    })
}

/// Reads a scenario's `deviations` document, through the scenario's own
/// reader (one JSON reader for both in the page's module; errors name
/// `deviations.…`).
fn deviations_from_js(deviations: JsValue) -> Result<Deviations, JsValue> {
    let wrapper = js_sys::Object::new();
    js_sys::Reflect::set(&wrapper, &"deviations".into(), &deviations)
        .map_err(|_| error("deviations", "deviations: expected an object"))?;
    Ok(scenario_from_js(wrapper.into())?
        .deviations
        .unwrap_or_default())
}

/// Reads a scenario object (see [`Scenario::from_json`]: its schema version
/// is checked too).
fn scenario_from_js(value: JsValue) -> Result<Scenario, JsValue> {
    let s: Scenario = from_js(value, "")?;
    if s.schema_version != scenario::SCENARIO_SCHEMA_VERSION {
        return Err(scenario_error(ScenarioError::SchemaVersion {
            found: s.schema_version,
            expected: scenario::SCENARIO_SCHEMA_VERSION,
        }));
    }
    Ok(s)
}

/// A core value as a plain JS object, through its JSON text (one
/// serializer for the CLI's JSON and the page: the same field names, and
/// less code in the module).
fn to_js<T: Serialize>(value: &T) -> Result<JsValue, JsValue> {
    let text = serde_json::to_string(value).map_err(|e| error("general", &e.to_string()))?;
    js_sys::JSON::parse(&text).map_err(|_| error("general", "the result is not JSON"))
}

/// The canvas as the one backend type every chart is drawn on
/// ([`plot::AnyBackend`]: plotters' code compiled once for canvas and SVG).
fn backend(canvas: &HtmlCanvasElement) -> Result<plot::AnyBackend<'static>, JsValue> {
    CanvasBackend::with_canvas_object(canvas.clone())
        .map(plot::AnyBackend::Canvas)
        .ok_or_else(|| error("chart", "canvas has no 2D rendering context"))
}

fn plot_err(e: plot::PlotError) -> JsValue {
    error("chart", &format!("chart: {e}"))
}

/// A chart's pixel ↔ data mapping as a plain JS object
/// `{left_px, right_px, top_px, bottom_px, x_left, x_right, y_top, y_bottom}`
/// (device pixels; data in the chart's units).
fn mapping_js(m: &ChartMapping) -> Result<JsValue, JsValue> {
    #[derive(Serialize)]
    struct M {
        left_px: f64,
        right_px: f64,
        top_px: f64,
        bottom_px: f64,
        x_left: f64,
        x_right: f64,
        y_top: f64,
        y_bottom: f64,
    }
    // Drawn every frame of a drag: straight into a JS object
    // (serde-wasm-bindgen), no JSON text.
    M {
        left_px: m.left_px,
        right_px: m.right_px,
        top_px: m.top_px,
        bottom_px: m.bottom_px,
        x_left: m.x_left,
        x_right: m.x_right,
        y_top: m.y_top,
        y_bottom: m.y_bottom,
    }
    .serialize(&serde_wasm_bindgen::Serializer::json_compatible())
    .map_err(|e| error("chart", &e.to_string()))
}

/// Renders `draw` onto an SVG document of `width`×`height` px (CSS px,
/// pixel ratio 1) and returns its text. Sizes outside
/// [[`plot::MIN_CHART_PX`], [`MAX_SVG_PX`]] are refused (field `"chart"`).
fn svg_string(
    width: u32,
    height: u32,
    draw: impl FnOnce(plot::AnyBackend<'_>) -> Result<(), plot::PlotError>,
) -> Result<String, JsValue> {
    let ok = plot::MIN_CHART_PX..=MAX_SVG_PX;
    if !(ok.contains(&width) && ok.contains(&height)) {
        return Err(error(
            "chart",
            &format!(
                "SVG size {width}×{height} px is out of range: each side must be in [{}, {MAX_SVG_PX}] px",
                plot::MIN_CHART_PX
            ),
        ));
    }
    let mut text = String::new();
    draw(plot::AnyBackend::Svg(
        plotters::prelude::SVGBackend::with_string(&mut text, (width, height)),
    ))
    .map_err(plot_err)?;
    Ok(text)
}

fn line_chart_svg(chart: &plot::LineChart, width: u32, height: u32) -> Result<String, JsValue> {
    svg_string(width, height, |b| {
        plot::draw_line_chart(b, chart, 1.0).map(|_| ())
    })
}

fn line_chart_canvas(
    chart: &plot::LineChart,
    canvas: &HtmlCanvasElement,
    pixel_ratio: f64,
) -> Result<JsValue, JsValue> {
    let m = plot::draw_line_chart(backend(canvas)?, chart, pixel_ratio).map_err(plot_err)?;
    mapping_js(&m)
}

/// Pinned runs from JS: an array of `{ label, x, y }` (arrays of numbers).
fn overlays_from_js(pins: &js_sys::Array) -> Result<Vec<plot::Overlay>, JsValue> {
    let get = |o: &JsValue, k: &str| js_sys::Reflect::get(o, &JsValue::from_str(k));
    pins.iter()
        .map(|p| {
            Ok(plot::Overlay {
                label: get(&p, "label")?.as_string().unwrap_or_default(),
                x: Float64Array::new(&get(&p, "x")?).to_vec(),
                y: Float64Array::new(&get(&p, "y")?).to_vec(),
            })
        })
        .collect()
}

/// Copies a slice into a new `Float64Array`.
fn f64_array(v: &[f64]) -> Float64Array {
    Float64Array::from(v)
}

// ---------------------------------------------------------------------------
// Small helpers
// ---------------------------------------------------------------------------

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
#[cfg(feature = "worker")]
#[wasm_bindgen]
pub struct Curve {
    x: Vec<f64>,
    y: Vec<f64>,
}

#[cfg(feature = "worker")]
#[wasm_bindgen]
impl Curve {
    /// Compression δ in mm.
    #[wasm_bindgen(getter, js_name = deltaMm)]
    pub fn delta_mm(&self) -> Float64Array {
        f64_array(&self.x)
    }

    /// Contact force f in kN.
    #[wasm_bindgen(getter, js_name = forceKn)]
    pub fn force_kn(&self) -> Float64Array {
        f64_array(&self.y)
    }

    /// Contact force at the largest compression, in kN.
    #[wasm_bindgen(getter, js_name = maxForceKn)]
    pub fn max_force_kn(&self) -> f64 {
        self.y.last().copied().unwrap_or(0.0)
    }
}

#[cfg(feature = "worker")]
impl From<HertzCurve> for Curve {
    fn from(c: HertzCurve) -> Self {
        Self {
            x: c.delta_mm,
            y: c.force_kn,
        }
    }
}

#[cfg(feature = "worker")]
/// Samples the Hertzian law f = C_H·δ^{3/2} (paper, Eq. 7) with C_H in GN/m^1.5
/// at `samples` compressions from 0 to `deltaMaxMm` (mm); forces in kN.
#[wasm_bindgen(js_name = hertzCurve)]
pub fn hertz_curve(c_h_gn: f64, delta_max_mm: f64, samples: u32) -> Result<Curve, JsError> {
    let contact = Contact::from_gn_per_m15(c_h_gn)?;
    Ok(HertzCurve::new(&contact, delta_max_mm, samples as usize)?.into())
}

#[cfg(feature = "worker")]
/// Draws the Hertzian contact law with the paper's C_H for δ from 0 to
/// `deltaMaxMm` (mm) on `canvas` (backing store in device px; `pixelRatio`
/// = devicePixelRatio). Returns the curve drawn.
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

// ---------------------------------------------------------------------------
// Scenarios
// ---------------------------------------------------------------------------

/// The documented default scenario (the paper's weld case without a weld),
/// as a plain object to edit.
#[wasm_bindgen(js_name = defaultScenario)]
pub fn default_scenario() -> Result<JsValue, JsValue> {
    to_js(&Scenario::default())
}

/// Reads a scenario document (JSON text: a saved file, a link, storage),
/// refusing another schema version; returns it as a plain object.
#[wasm_bindgen(js_name = parseScenario)]
pub fn parse_scenario(json: &str) -> Result<JsValue, JsValue> {
    to_js(&Scenario::from_json(json).map_err(scenario_error)?)
}

/// Checks every field of a scenario in its interface unit; throws the first
/// problem, naming its field.
#[wasm_bindgen(js_name = checkScenario)]
pub fn check_scenario(scenario: JsValue) -> Result<(), JsValue> {
    scenario_from_js(scenario)?.check().map_err(scenario_error)
}

/// The scenario of the page's earlier saved state: `{ fields, profile,
/// profile_text, criteria }` (form ids as in the old links and
/// localStorage records). In the worker's module: the page asks for it only
/// when it meets such a link or record.
#[cfg(feature = "worker")]
#[wasm_bindgen(js_name = scenarioFromLegacy)]
pub fn scenario_from_legacy(state: JsValue) -> Result<JsValue, JsValue> {
    let state: scenario::legacy::LegacyState = from_js(state, "legacy")?;
    to_js(&scenario::legacy::from_legacy(&state).map_err(scenario_error)?)
}

/// What each support of `deviations` (the scenario's `deviations`
/// document) changes, in words and interface units ("voided (ballast
/// stiffness and damping × 0.1)", "pad stiffness × 0.5"), in its order.
#[wasm_bindgen(js_name = describeSupports)]
pub fn describe_supports(deviations: JsValue) -> Result<Vec<String>, JsValue> {
    let d = deviations_from_js(deviations)?;
    Ok(d.supports.iter().map(|s| s.describe()).collect())
}

/// The coefficient set a scenario runs on (`"correa2012-table1-canonical"`
/// for the paper's path on the Table 1 track), or `null` for a custom track.
#[wasm_bindgen(js_name = coefficientSetName)]
pub fn coefficient_set_name(scenario: JsValue) -> Result<Option<String>, JsValue> {
    scenario_from_js(scenario)?
        .coefficient_set_name()
        .map_err(scenario_error)
}

// ---------------------------------------------------------------------------
// The calculator
// ---------------------------------------------------------------------------

/// The wheel-over-weld calculator for one coefficient set (a fitted track).
#[wasm_bindgen]
pub struct Calculator {
    core: scenario::Calculator,
}

#[wasm_bindgen]
impl Calculator {
    /// Parses a coefficient-set JSON text (`data/fits/*.json`); throws the
    /// core's message (field `"track"`) if it is not a valid set.
    #[wasm_bindgen(constructor)]
    pub fn new(coefficient_set_json: &str) -> Result<Calculator, JsValue> {
        Ok(Self {
            core: scenario::Calculator::from_json(coefficient_set_json).map_err(scenario_error)?,
        })
    }

    /// The track's id, e.g. `"correa2012-table1"`.
    #[wasm_bindgen(getter, js_name = trackId)]
    pub fn track_id(&self) -> String {
        self.core.set().track.id.clone()
    }

    /// The track's descriptive name.
    #[wasm_bindgen(getter, js_name = trackName)]
    pub fn track_name(&self) -> String {
        self.core.set().track.name.clone()
    }

    /// Sleeper spacing L, m.
    #[wasm_bindgen(getter, js_name = bayM)]
    pub fn bay_m(&self) -> f64 {
        self.core.bay_m()
    }

    /// Whether the `"common-pole"` path applies (one pole set for the bay).
    #[wasm_bindgen(getter, js_name = supportsCommonPole)]
    pub fn supports_common_pole(&self) -> bool {
        self.core.supports_common_pole()
    }

    /// The key of a fit of `deviations` (the scenario's `deviations`
    /// document) on this set's track
    /// ([`crate::coefficients::stretch_key`]): the page caches its fits
    /// under it. The worker's build checks every value first in its
    /// interface unit (an error names its field,
    /// `"deviations.supports[0].pad_stiffness_factor"`); the page's module
    /// leaves the values to it (the page asks the worker before it takes an
    /// edit) and reads only their structure.
    #[wasm_bindgen(js_name = stretchHash)]
    pub fn stretch_hash(&self, deviations: JsValue) -> Result<String, JsValue> {
        let d = deviations_from_js(deviations)?;
        #[cfg(feature = "worker")]
        {
            use crate::coefficients::stretch::MAX_RELATIVE_SLEEPER;
            d.supports_at(
                &self.core.set().track,
                0,
                -MAX_RELATIVE_SLEEPER..=MAX_RELATIVE_SLEEPER,
            )
            .map_err(|e| scenario_error(ScenarioError::deviations(e)))?;
        }
        Ok(crate::coefficients::stretch_key(
            &self.core.set().track_hash,
            &d,
        ))
    }

    /// The set's fitted stretch, `{ hash, bays_each_side, end_change,
    /// sections }` (N bays each side of the deviating sleepers, the largest
    /// relative change of the receptance at its ends, the number of
    /// sections), or `null` for a periodic set.
    #[wasm_bindgen(getter)]
    pub fn stretch(&self) -> Result<JsValue, JsValue> {
        #[derive(Serialize)]
        struct S<'a> {
            hash: &'a str,
            bays_each_side: usize,
            end_change: f64,
            sections: usize,
        }
        match &self.core.set().stretch {
            None => Ok(JsValue::NULL),
            Some(st) => to_js(&S {
                hash: &st.hash,
                bays_each_side: st.bays_each_side,
                end_change: st.end_change,
                sections: st.sections_x_m.len(),
            }),
        }
    }

    /// The scenario with every default filled in for this set.
    pub fn resolved(&self, scenario: JsValue) -> Result<JsValue, JsValue> {
        to_js(
            &self
                .core
                .resolved(&scenario_from_js(scenario)?)
                .map_err(scenario_error)?,
        )
    }

    /// Runs a scenario (see [`crate::scenario::Scenario`]) on the fast model.
    pub fn run(&mut self, scenario: JsValue) -> Result<Outcome, JsValue> {
        let s = scenario_from_js(scenario)?;
        let out = self.core.run(&s).map_err(scenario_error)?;
        Ok(Outcome {
            view: OutcomeView::new(out),
        })
    }

    /// Largest contact force (kN) at each speed of `speeds_kmh`, the rest of
    /// the scenario as given.
    #[wasm_bindgen(js_name = sweepSpeeds)]
    pub fn sweep_speeds(
        &mut self,
        scenario: JsValue,
        speeds_kmh: Vec<f64>,
    ) -> Result<Float64Array, JsValue> {
        let s = scenario_from_js(scenario)?;
        let f = self
            .core
            .sweep_speeds(&s, &speeds_kmh)
            .map_err(scenario_error)?;
        Ok(f64_array(&f))
    }

    /// Largest contact force (kN) with the weld's deepest point at each
    /// fraction of the bay in `fractions`.
    #[wasm_bindgen(js_name = sweepPositions)]
    pub fn sweep_positions(
        &mut self,
        scenario: JsValue,
        fractions: Vec<f64>,
    ) -> Result<Float64Array, JsValue> {
        let s = scenario_from_js(scenario)?;
        let f = self
            .core
            .sweep_positions(&s, &fractions)
            .map_err(scenario_error)?;
        Ok(f64_array(&f))
    }

    /// The worst case over the bay ([`crate::scenario::bay_sweep`]) with
    /// `positions` (≥ 9) places; the core's `BaySweep` as a plain object
    /// (forces in kN). In the worker's module (the page asks its worker).
    #[cfg(feature = "worker")]
    #[wasm_bindgen(js_name = baySweep)]
    pub fn bay_sweep(&mut self, scenario: JsValue, positions: u32) -> Result<JsValue, JsValue> {
        let s = scenario_from_js(scenario)?;
        to_js(
            &self
                .core
                .bay_sweep(&s, positions as usize)
                .map_err(scenario_error)?,
        )
    }
}

/// The result of one run: the series as `Float64Array`s, the summary and
/// the assessment as plain objects, and the charts.
#[wasm_bindgen]
pub struct Outcome {
    view: OutcomeView,
}

impl Outcome {
    /// The core's outcome (plain Rust, for tests).
    pub fn outcome(&self) -> &scenario::Outcome {
        &self.view.outcome
    }
}

#[wasm_bindgen]
impl Outcome {
    /// Number of output samples.
    #[wasm_bindgen(getter)]
    pub fn len(&self) -> usize {
        self.view.outcome.series.len()
    }

    /// True when there are no samples.
    #[wasm_bindgen(getter, js_name = isEmpty)]
    pub fn is_empty(&self) -> bool {
        self.view.outcome.series.is_empty()
    }

    /// Contact position along the track, m (sleepers at k·L).
    #[wasm_bindgen(getter, js_name = xM)]
    pub fn x_m(&self) -> Float64Array {
        f64_array(&self.view.outcome.series.x_m)
    }

    /// Time, s.
    #[wasm_bindgen(getter, js_name = tS)]
    pub fn t_s(&self) -> Float64Array {
        f64_array(&self.view.outcome.series.t_s)
    }

    /// Contact force, kN.
    #[wasm_bindgen(getter, js_name = forceKn)]
    pub fn force_kn(&self) -> Float64Array {
        f64_array(&self.view.outcome.series.force_kn)
    }

    /// Wheel displacement, mm, positive down.
    #[wasm_bindgen(getter, js_name = wheelMm)]
    pub fn wheel_mm(&self) -> Float64Array {
        f64_array(&self.view.outcome.series.wheel_mm)
    }

    /// Rail displacement at the contact, mm, positive down.
    #[wasm_bindgen(getter, js_name = railMm)]
    pub fn rail_mm(&self) -> Float64Array {
        f64_array(&self.view.outcome.series.rail_mm)
    }

    /// Irregularity the wheel sees (detrended, filtered, plus any flat), mm,
    /// positive = dip.
    #[wasm_bindgen(getter, js_name = irregularityMm)]
    pub fn irregularity_mm(&self) -> Float64Array {
        f64_array(&self.view.outcome.series.irregularity_mm)
    }

    /// The weld's samples as entered, placed on the track, mm, positive = dip.
    #[wasm_bindgen(getter, js_name = irregularityRawMm)]
    pub fn irregularity_raw_mm(&self) -> Float64Array {
        f64_array(&self.view.outcome.series.irregularity_raw_mm)
    }

    /// The figures, as a plain object (see [`crate::scenario::Summary`]).
    #[wasm_bindgen(getter)]
    pub fn summary(&self) -> Result<JsValue, JsValue> {
        to_js(&self.view.outcome.summary)
    }

    /// The weld's geometry assessment (`{ status: "assessed", … }` or
    /// `{ status: "not_assessed", field, reason }`), or `null` without a weld.
    #[wasm_bindgen(getter)]
    pub fn assessment(&self) -> Result<JsValue, JsValue> {
        to_js(&self.view.outcome.assessment)
    }

    /// The P2 force of Jenkins et al. (1974) beside the run's force split
    /// (`{ status: "computed", p2_kn, …, inputs_text, split_text }` or
    /// `{ status: "not_computed", field, reason }`), or `null` with no weld
    /// and no dip angle given.
    #[wasm_bindgen(getter)]
    pub fn p2(&self) -> Result<JsValue, JsValue> {
        to_js(&self.view.outcome.p2)
    }

    /// Where the answer may not hold: `[{ code, message }]` (see
    /// [`crate::scenario::Warning`]); empty for the documented default.
    #[wasm_bindgen(getter)]
    pub fn warnings(&self) -> Result<JsValue, JsValue> {
        to_js(&self.view.outcome.warnings)
    }

    /// The largest force events, largest first: `[{ x_m, force_kn,
    /// dynamic_increment_percent, sleeper_x_m }]`.
    #[wasm_bindgen(getter)]
    pub fn events(&self) -> Result<JsValue, JsValue> {
        to_js(&self.view.outcome.events)
    }

    /// The run's layout: `{ coordinates: "run" | "profile", start_x_m,
    /// length_m, sleeper_x_m, output_samples, series_samples,
    /// series_decimated }`.
    #[wasm_bindgen(getter)]
    pub fn layout(&self) -> Result<JsValue, JsValue> {
        to_js(&self.view.outcome.layout)
    }

    /// The sleepers whose support differs from the track's, where the run
    /// put them: `[{ relative_sleeper, x_m, description }]` (empty without
    /// deviations).
    #[wasm_bindgen(getter, js_name = deviatingSleepers)]
    pub fn deviating_sleepers(&self) -> Result<JsValue, JsValue> {
        to_js(&self.view.outcome.deviating_sleepers)
    }

    /// The welds of a long profile, each assessed on its stretch: `[{ x_mm,
    /// x_m, marked, local_dip_mm, peak_force_kn, peak_force_x_m, assessment,
    /// p2 }]` (empty for a single weld).
    #[wasm_bindgen(getter, js_name = weldSites)]
    pub fn weld_sites(&self) -> Result<JsValue, JsValue> {
        to_js(&self.view.outcome.weld_sites)
    }

    /// The events as the CSV every front end writes.
    #[wasm_bindgen(js_name = eventsCsv)]
    pub fn events_csv(&self) -> String {
        self.view.outcome.events_csv()
    }

    /// The series as the CSV every front end writes (the scenario in its
    /// comment lines).
    #[wasm_bindgen(js_name = seriesCsv)]
    pub fn series_csv(&self, scenario: JsValue) -> Result<String, JsValue> {
        Ok(self.view.outcome.series_csv(&scenario_from_js(scenario)?))
    }

    /// Pinned runs to draw over the charts: their forces (kN) and wheel
    /// displacements (mm), each an array of `{ label, x, y }` (x in m).
    #[wasm_bindgen(js_name = setOverlays)]
    pub fn set_overlays(
        &mut self,
        force: js_sys::Array,
        wheel: js_sys::Array,
    ) -> Result<(), JsValue> {
        self.view.force_overlays = overlays_from_js(&force)?;
        self.view.wheel_overlays = overlays_from_js(&wheel)?;
        Ok(())
    }

    /// Draws the contact force chart; returns the pixel ↔ data mapping.
    #[wasm_bindgen(js_name = drawForce)]
    pub fn draw_force(
        &self,
        canvas: &HtmlCanvasElement,
        pixel_ratio: f64,
    ) -> Result<JsValue, JsValue> {
        line_chart_canvas(&self.view.force_chart(), canvas, pixel_ratio)
    }

    /// Draws wheel and rail displacements (mm, positive down, drawn
    /// downward as in the paper) and the rail surface y + r.
    #[wasm_bindgen(js_name = drawDisplacements)]
    pub fn draw_displacements(
        &self,
        canvas: &HtmlCanvasElement,
        pixel_ratio: f64,
    ) -> Result<JsValue, JsValue> {
        line_chart_canvas(&self.view.displacement_chart(), canvas, pixel_ratio)
    }
}

// ---------------------------------------------------------------------------
// The weld profile
// ---------------------------------------------------------------------------

/// A weld profile ready to draw: the samples and the profile the wheel sees.
#[wasm_bindgen]
pub struct ProfileView {
    view: CoreProfileView,
}

impl ProfileView {
    /// The core's view (plain Rust, for tests).
    pub fn core(&self) -> &CoreProfileView {
        &self.view
    }
}

#[wasm_bindgen]
impl ProfileView {
    /// Validates and filters a profile (`xMm`, `rMm`: arrays of mm, x
    /// increasing, r dip positive; copied as numbers, not as JSON, so that a
    /// 100 000-sample profile redraws within a frame) with a scenario's
    /// `contact_filter` (`{ kind: "moving_average", length_mm }`, `{ kind:
    /// "rolling_circle", radius_mm }` or `{ kind: "none" }`); throws naming
    /// the field.
    #[wasm_bindgen(constructor)]
    pub fn new(
        x_mm: Vec<f64>,
        r_mm: Vec<f64>,
        contact_filter: JsValue,
    ) -> Result<ProfileView, JsValue> {
        let filter: ContactFilter = from_js(contact_filter, "contact_filter")?;
        let samples = scenario::WeldInput {
            x_mm,
            r_mm,
            ..Default::default()
        };
        let profile = samples.profile().map_err(scenario_error)?;
        Ok(Self {
            view: CoreProfileView::new(&profile, filter).map_err(scenario_error)?,
        })
    }

    /// The samples' x, mm.
    #[wasm_bindgen(getter, js_name = xMm)]
    pub fn x_mm(&self) -> Float64Array {
        f64_array(&self.view.x_mm)
    }

    /// The samples' r, mm, dip positive.
    #[wasm_bindgen(getter, js_name = rMm)]
    pub fn r_mm(&self) -> Float64Array {
        f64_array(&self.view.r_mm)
    }

    /// x of the filtered curve, mm.
    #[wasm_bindgen(getter, js_name = filteredXMm)]
    pub fn filtered_x_mm(&self) -> Float64Array {
        f64_array(&self.view.filtered_x_mm)
    }

    /// The filtered, detrended r the wheel sees, mm, dip positive.
    #[wasm_bindgen(getter, js_name = filteredRMm)]
    pub fn filtered_r_mm(&self) -> Float64Array {
        f64_array(&self.view.filtered_r_mm)
    }

    /// Profile x of the deepest filtered point (what the weld position
    /// places), mm.
    #[wasm_bindgen(getter, js_name = deepestXMm)]
    pub fn deepest_x_mm(&self) -> f64 {
        self.view.deepest_x_mm
    }

    /// Assesses the samples' geometry as a run of `scenario` would (its
    /// speed, criteria and straightedge centre) and returns the core's
    /// assessment as a plain object; later draws mark the straightedge, its
    /// reading and the largest gradient.
    pub fn assess(&mut self, scenario: JsValue) -> Result<JsValue, JsValue> {
        let s = scenario_from_js(scenario)?;
        let profile = MeasuredProfile::new(self.view.x_mm.clone(), self.view.r_mm.clone())
            .map_err(|e| error("weld", &e.to_string()))?;
        let a = s.assess_profile(&profile).map_err(scenario_error)?;
        self.view.mark(&a).map_err(scenario_error)?;
        to_js(&a)
    }

    /// Pinned runs' profiles as the wheel saw them (an array of `{ label,
    /// x, y }`, mm), drawn over the chart.
    #[wasm_bindgen(js_name = setOverlays)]
    pub fn set_overlays(&mut self, pins: js_sys::Array) -> Result<(), JsValue> {
        self.view.overlays = overlays_from_js(&pins)?;
        Ok(())
    }

    /// Draws the profile chart; `highlight` rings a sample (the one being
    /// dragged); `rMinMm`/`rMaxMm`, if both given, fix the r axis. Returns
    /// the pixel ↔ data mapping (x in mm, y = r in mm).
    pub fn draw(
        &self,
        canvas: &HtmlCanvasElement,
        pixel_ratio: f64,
        highlight: Option<u32>,
        r_min_mm: Option<f64>,
        r_max_mm: Option<f64>,
    ) -> Result<JsValue, JsValue> {
        let chart = self
            .view
            .chart(highlight.map(|i| i as usize), r_min_mm.zip(r_max_mm));
        line_chart_canvas(&chart, canvas, pixel_ratio)
    }
}

/// The reader's options from JS (`undefined`/`null`: all detected).
#[cfg(feature = "worker")]
fn csv_options_from_js(options: JsValue) -> Result<CsvOptions, JsValue> {
    if options.is_undefined() || options.is_null() {
        Ok(CsvOptions::default())
    } else {
        from_js(options, "csv_options")
    }
}

/// `{ x_mm: Float64Array, r_mm: Float64Array }` of a profile.
#[cfg(feature = "worker")]
fn profile_object(p: &MeasuredProfile) -> Result<js_sys::Object, JsValue> {
    let obj = js_sys::Object::new();
    js_sys::Reflect::set(&obj, &"x_mm".into(), &f64_array(p.x_mm()))?;
    js_sys::Reflect::set(&obj, &"r_mm".into(), &f64_array(p.r_mm()))?;
    Ok(obj)
}

#[cfg(feature = "worker")]
/// Parses pasted profile text (any layout [`read_profile`] reads) with
/// `options` (see [`readProfileTable`](read_profile_table_js)) into
/// `{ x_mm, r_mm }` (mm, dip positive); throws the core's message naming
/// the line (field `"csv"`).
#[wasm_bindgen(js_name = parseProfileCsv)]
pub fn parse_profile_csv_js(text: &str, options: JsValue) -> Result<JsValue, JsValue> {
    let opts = csv_options_from_js(options)?;
    let profile = parse_profile_csv(text, &opts).map_err(|e| error("csv", &e.to_string()))?;
    Ok(profile_object(&profile)?.into())
}

#[cfg(feature = "worker")]
/// `readProfileTable(text, options?)`: reads a profile table (CSV, a
/// spreadsheet's export, text; see the README's "Profile files") with
/// `options` (`{ x_column?: 2 | "height_mm", r_column?, x_unit?:
/// "millimetres" | "metres" | "micrometres", r_unit?, sign?: "dip_positive" |
/// "height_up", delimiter?: "comma" | "semicolon" | "tab" | "whitespace",
/// decimal?: "point" | "comma" }`, all optional) into `{ x_mm: Float64Array,
/// r_mm: Float64Array, report }` (mm, r positive = dip; `report` as the
/// CLI's `profile_read`: columns, units, sign, each with its source, and
/// `warnings: [{ code, message }]`; `summary`, its one line). Throws the core's message naming the
/// line and column (field `"csv"`; a bad option: `"csv_options…"`).
#[wasm_bindgen(js_name = readProfileTable)]
pub fn read_profile_table_js(text: &str, options: JsValue) -> Result<JsValue, JsValue> {
    let opts = csv_options_from_js(options)?;
    let read = read_profile(text, &opts).map_err(|e| error("csv", &e.to_string()))?;
    let obj = profile_object(&read.profile)?;
    js_sys::Reflect::set(&obj, &"report".into(), &to_js(&read.report)?)?;
    js_sys::Reflect::set(&obj, &"summary".into(), &read.report.summary().into())?;
    Ok(obj.into())
}

#[cfg(feature = "worker")]
/// `previewProfileTable(text, maxLines, options?)`: the start of a table for
/// a column picker: `{ delimiter, decimal, header_line, header: [names] |
/// null, first_rows: [[fields]], columns, data_lines, x_column: { index
/// (1-based), name, source } | null, r_column, columns_note: string | null,
/// x_unit, x_unit_source, r_unit, r_unit_source, sign, sign_source }` (what
/// `readProfileTable` would use with `options`; when it would refuse the
/// columns, `columns_note` says what to choose and `x_column`/`r_column` are
/// what it could tell, or null). Throws for a layout it cannot read (field
/// `"csv"`).
#[wasm_bindgen(js_name = previewProfileTable)]
pub fn preview_profile_table_js(
    text: &str,
    max_lines: u32,
    options: JsValue,
) -> Result<JsValue, JsValue> {
    let opts = csv_options_from_js(options)?;
    let p = preview_profile_table(text, &opts, max_lines as usize)
        .map_err(|e| error("csv", &e.to_string()))?;
    to_js(&p)
}

// ---------------------------------------------------------------------------
// Sweeps
// ---------------------------------------------------------------------------

/// Draws a sweep (from [`Calculator::sweep_speeds`] or
/// [`Calculator::sweep_positions`]): `maxForceKn` against `x` (`kind`
/// "speed": km/h; "position": fraction of the bay), the static load
/// `staticKn` marked. Returns the pixel ↔ data mapping.
#[wasm_bindgen(js_name = drawSweep)]
pub fn draw_sweep(
    canvas: &HtmlCanvasElement,
    pixel_ratio: f64,
    kind: JsValue,
    x: Vec<f64>,
    max_force_kn: Vec<f64>,
    static_kn: f64,
) -> Result<JsValue, JsValue> {
    let kind: SweepKind = from_js(kind, "kind")?;
    line_chart_canvas(
        &scenario::view::sweep_chart(kind, &x, &max_force_kn, static_kn),
        canvas,
        pixel_ratio,
    )
}

// ---------------------------------------------------------------------------
// Criteria and custom tracks
// ---------------------------------------------------------------------------

/// The shipped acceptance criteria `{ bands, gradient_limits }`, each with
/// its named `source`, as a plain object to edit.
#[wasm_bindgen(js_name = shippedCriteria)]
pub fn shipped_criteria() -> Result<JsValue, JsValue> {
    let c = Criteria::shipped().map_err(|e| error("assessment.criteria", &e.to_string()))?;
    to_js(&c)
}

#[cfg(feature = "worker")]
/// The parameters of the standard track `id` in interface units (see
/// [`CustomTrack`]), to start editing from.
#[wasm_bindgen(js_name = customTrackParameters)]
pub fn custom_track_parameters(id: &str) -> Result<JsValue, JsValue> {
    to_js(&CustomTrack::standard(id).map_err(|e| scenario_error(e.into()))?)
}

/// Fits a custom track (`parameters` as [`CustomTrack`], `options` `{
/// sections, fmax_hz }` or undefined) and returns `{ coefficient_set_json,
/// summary }`: the set's JSON text (for `new Calculator(...)`) and its worst
/// fit errors. Throws naming the field (e.g.
/// `"custom_track.pad_stiffness_kn_per_mm"`). Takes seconds: call it from a
/// Web Worker.
#[cfg(feature = "worker")]
#[wasm_bindgen(js_name = fitCustomTrack)]
pub fn fit_custom_track(parameters: JsValue, options: JsValue) -> Result<JsValue, JsValue> {
    #[derive(Default, serde::Deserialize)]
    #[serde(default, deny_unknown_fields)]
    struct Options {
        sections: Option<usize>,
        fmax_hz: Option<f64>,
    }
    let track: CustomTrack = from_js(parameters, "custom_track")?;
    let options: Options = if options.is_undefined() || options.is_null() {
        Options::default()
    } else {
        from_js(options, "fit_options")?
    };
    let set = scenario::fit_custom_track(&track, options.sections, options.fmax_hz)
        .map_err(scenario_error)?;
    #[derive(Serialize)]
    struct Out {
        coefficient_set_json: String,
        summary: crate::coefficients::FitSummary,
    }
    to_js(&Out {
        summary: set.summary(),
        coefficient_set_json: set.to_json(),
    })
}

// ---------------------------------------------------------------------------
// Charts of the worker's data: the fit view (the worker computes the exact
// receptance; drawing needs the page, where plotters measures its text).
// ---------------------------------------------------------------------------

/// The fit view's data of the coefficient set `coefficientSetJson`: `{
/// caption, freq_hz, lines: [{ label, magnitude_m_per_n, dashed, section }],
/// sections: [{ x_m, rms_relative_percent, magnitude_rms_db, phase_rms_deg
/// }] }`, the exact periodic receptance at the sleeper and at midspan
/// against the fit, for [`draw_fit_view`] and a table. In the worker's
/// module.
#[cfg(feature = "worker")]
#[wasm_bindgen(js_name = fitView)]
pub fn fit_view(coefficient_set_json: &str) -> Result<JsValue, JsValue> {
    let set = crate::coefficients::CoefficientSet::from_json(coefficient_set_json)
        .map_err(|e| scenario_error(ScenarioError::coefficients(e)))?;
    to_js(&FitView::of(&set).map_err(scenario_error)?)
}

/// Fits the coefficient set `coefficientSetJson` (its track and fit
/// options) over the stretch disturbed by `deviations` (the scenario's
/// `deviations` document; see [`crate::coefficients::generate_stretch`]) and
/// returns `{ coefficient_set_json, hash, bays_each_side, end_change }`.
/// `progress(fraction, stage)` is called on the way. Seconds: call it from
/// a Web Worker (cancel by terminating it). Throws naming the field.
#[cfg(feature = "worker")]
#[wasm_bindgen(js_name = fitStretch)]
pub fn fit_stretch(
    coefficient_set_json: &str,
    deviations: JsValue,
    progress: &js_sys::Function,
) -> Result<JsValue, JsValue> {
    use crate::coefficients::{CoefficientSet, StretchOptions, generate_stretch};
    let set = CoefficientSet::from_json(coefficient_set_json)
        .map_err(|e| scenario_error(ScenarioError::coefficients(e)))?;
    let d: Deviations = from_js(deviations, "deviations")?;
    let options = StretchOptions {
        base: set.options.clone(),
        ..StretchOptions::default()
    };
    let fitted = generate_stretch(&set.track, &d, &options, &mut |f, stage| {
        // A failing progress callback must not stop the fit.
        let _ = progress.call2(&JsValue::NULL, &JsValue::from_f64(f), &stage.into());
        true
    })
    .map_err(|e| scenario_error(ScenarioError::coefficients(e)))?;
    #[derive(Serialize)]
    struct Out<'a> {
        coefficient_set_json: String,
        hash: &'a str,
        bays_each_side: usize,
        end_change: f64,
    }
    let st = fitted.stretch.as_ref();
    to_js(&Out {
        coefficient_set_json: fitted.to_json(),
        hash: st.map_or("", |s| &s.hash),
        bays_each_side: st.map_or(0, |s| s.bays_each_side),
        end_change: st.map_or(0.0, |s| s.end_change),
    })
}

/// Verifies a scenario with the full FE model (see
/// [`crate::scenario::verify::verify`]): the fast and the FE summaries, the
/// differences of peak, lowest force, contact loss and rail displacement
/// range, and each model's time (ms), as a plain object. `progress` is
/// called with the FE run's fraction done. Tens of seconds: call it from a
/// Web Worker. A hysteretic track is refused with the reason.
#[cfg(feature = "worker")]
#[wasm_bindgen(js_name = verifyScenario)]
pub fn verify_scenario(
    coefficient_set_json: &str,
    scenario: JsValue,
    progress: &js_sys::Function,
) -> Result<JsValue, JsValue> {
    let set = crate::coefficients::CoefficientSet::from_json(coefficient_set_json)
        .map_err(|e| scenario_error(ScenarioError::coefficients(e)))?;
    let s = scenario_from_js(scenario)?;
    let v = crate::scenario::verify::verify(
        &set,
        &s,
        &crate::reference::ReferenceOptions::default(),
        &js_sys::Date::now,
        &mut |f| {
            // A failing progress callback must not stop the run.
            let _ = progress.call1(&JsValue::NULL, &JsValue::from_f64(f));
        },
    )
    .map_err(scenario_error)?;
    to_js(&v)
}

/// Draws the fit view from the data of the worker's [`fit_view`]: the
/// fitted receptance magnitude (dashed) against the exact periodic one
/// (solid) at the sleeper and at midspan, log–log.
#[wasm_bindgen(js_name = drawFitView)]
pub fn draw_fit_view(
    canvas: &HtmlCanvasElement,
    pixel_ratio: f64,
    view: JsValue,
) -> Result<(), JsValue> {
    let view: FitView = from_js(view, "fit_view")?;
    plot::draw_receptance_chart(backend(canvas)?, &view.chart(), pixel_ratio)
        .map(|_| ())
        .map_err(plot_err)
}

/// The fit view (data of [`fit_view`]) as an SVG document of
/// `widthCss`×`heightCss` px.
#[wasm_bindgen(js_name = fitViewSvg)]
pub fn fit_view_svg(view: JsValue, width_css: u32, height_css: u32) -> Result<String, JsValue> {
    let view: FitView = from_js(view, "fit_view")?;
    svg_string(width_css, height_css, |b| {
        plot::draw_receptance_chart(b, &view.chart(), 1.0)
    })
}

#[wasm_bindgen]
impl Outcome {
    /// The contact force chart as an SVG document of `widthCss`×`heightCss` px.
    #[wasm_bindgen(js_name = forceSvg)]
    pub fn force_svg(&self, width_css: u32, height_css: u32) -> Result<String, JsValue> {
        line_chart_svg(&self.view.force_chart(), width_css, height_css)
    }

    /// The displacement chart as an SVG document of `widthCss`×`heightCss` px.
    #[wasm_bindgen(js_name = displacementsSvg)]
    pub fn displacements_svg(&self, width_css: u32, height_css: u32) -> Result<String, JsValue> {
        line_chart_svg(&self.view.displacement_chart(), width_css, height_css)
    }
}

#[wasm_bindgen]
impl ProfileView {
    /// The profile chart as an SVG document of `widthCss`×`heightCss` px.
    pub fn svg(&self, width_css: u32, height_css: u32) -> Result<String, JsValue> {
        line_chart_svg(&self.view.chart(None, None), width_css, height_css)
    }
}

/// A sweep chart (see [`draw_sweep`]) as an SVG document.
#[wasm_bindgen(js_name = sweepSvg)]
pub fn sweep_svg(
    width_css: u32,
    height_css: u32,
    kind: JsValue,
    x: Vec<f64>,
    max_force_kn: Vec<f64>,
    static_kn: f64,
) -> Result<String, JsValue> {
    let kind: SweepKind = from_js(kind, "kind")?;
    line_chart_svg(
        &scenario::view::sweep_chart(kind, &x, &max_force_kn, static_kn),
        width_css,
        height_css,
    )
}

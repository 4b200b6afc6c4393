//! The JavaScript surface of wheelrail, and the only module with wasm-bindgen
//! types. It converts between JS values and the core's plain data and holds no
//! physics: every function here forwards to the core and turns its errors into
//! `JsError`s, whose message is the core error's text.
//!
//! Units at this interface: mm, kN, km/h, GN/m^1.5 (SI inside the core), and
//! every field name carries its unit.
//!
//! # The calculator (issue #7)
//!
//! ```js
//! const calc = new Calculator(await (await fetch('../data/fits/correa2012-table1.json')).text());
//! const out = calc.simulate({
//!   speed_kmh: 80, wheel_load_kn: 100, unsprung_mass_kg: 600, hertz_gn_per_m15: 93.7,
//!   weld: { x_mm: [...], r_mm: [...] },        // r positive = dip; null = smooth rail
//!   weld_position_fraction_of_bay: 5 / 6,      // deepest point 10 cm before a sleeper
//!   filter_mm: 25,                             // 0 = unfiltered
//!   flat: null,                                // or { depth_mm, length_mm }
//!   track_path: 'common-pole',                 // or 'paper'
//! });
//! out.forceKn; out.summary.max_force_kn; out.drawForce(canvas, devicePixelRatio);
//! ```
//!
//! Errors are thrown as JS `Error`s whose message is the core's, prefixed by
//! the input field it concerns, which is also given as the error's `field`
//! property (e.g. `"speed_kmh"`), so a page can show it next to that field.
//! (Hence `Result<_, JsValue>` here rather than `JsError`, which cannot carry
//! a property.)

use js_sys::Float64Array;
use plotters_canvas::CanvasBackend;
use serde::{Deserialize, Serialize};
use wasm_bindgen::prelude::*;
use web_sys::HtmlCanvasElement;

use crate::assess;
use crate::coefficients::{CoefficientError, CoefficientSet, GenerateOptions, generate};
use crate::contact::{Contact, PAPER_C_H_GN_PER_M15};
use crate::fit::{BayModel, OrderSelection};
use crate::irregularity::{
    ContactFilter, CsvOptions, Irregularity, IrregularityError, LengthUnit, MeasuredProfile,
    Placement, SignConvention, Weld, WeldAnchor, WheelFlat, parse_profile_csv,
};
use crate::plot::{self, ChartMapping, HertzCurve};
use crate::simulate::moving::{
    MovingTrack, Run, SimError, SimResult, TrackForm, Vehicle, default_method, kmh_to_m_per_s,
    kn_to_n, m_to_mm, mm_to_m, n_to_kn,
};
use crate::track::{RailDamping, SpringDamping, Track};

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

// ---------------------------------------------------------------------------
// The calculator: plain Rust first (conversions, testable from tests/web.rs),
// then the exported JS surface.
// ---------------------------------------------------------------------------

/// Bay index of the weld: its anchor (the deepest point of the filtered
/// profile) sits at x = (3 + fraction)·L, after the core's run-in of 2 bays
/// from x = 0 (the paper's weld case, `tests/simulate_paper.rs`).
pub const WELD_BAY: u32 = 3;

/// Default distance rolled, m (10 bays of 0.6 m).
pub const DEFAULT_LENGTH_M: f64 = 6.0;

/// Default output step, mm.
pub const DEFAULT_OUTPUT_STEP_MM: f64 = 1.0;

/// Most points of the filtered-profile curve drawn on the profile chart.
const PROFILE_VIEW_POINTS: usize = 2000;

/// An input error: the interface field it concerns and the core's message.
#[derive(Debug, Clone, PartialEq)]
pub struct InputError {
    /// Interface field, e.g. `"speed_kmh"`, `"weld"`, `"track_path"`.
    pub field: String,
    /// The message (the core error's text).
    pub message: String,
}

impl InputError {
    fn new(field: &str, e: impl std::fmt::Display) -> Self {
        Self {
            field: field.to_string(),
            message: e.to_string(),
        }
    }

    /// `"field: message"`.
    pub fn text(&self) -> String {
        format!("{}: {}", self.field, self.message)
    }
}

impl From<InputError> for JsValue {
    fn from(e: InputError) -> JsValue {
        let err = js_sys::Error::new(&e.text());
        // Setting a property on a fresh Error cannot fail.
        let _ = js_sys::Reflect::set(&err, &"field".into(), &e.field.as_str().into());
        err.into()
    }
}

/// A weld profile as entered: x (mm) and r (mm, positive = dip).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ProfileInput {
    /// Sample positions, mm, strictly increasing.
    pub x_mm: Vec<f64>,
    /// Sample values, mm, positive = dip.
    pub r_mm: Vec<f64>,
}

/// A wheel flat (Eq. 8), met once with its leading edge at the weld's
/// position x = (3 + fraction)·L.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FlatInput {
    /// Depth d, mm.
    pub depth_mm: f64,
    /// Length l, mm.
    pub length_mm: f64,
}

/// Which track ODE form: the common-pole modal form (the core's default) or
/// the paper's per-section canonical form (Eqs. 4a–4b, linear interpolation).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TrackPath {
    /// `"common-pole"`: [`TrackForm::default`].
    CommonPole,
    /// `"paper"`: [`TrackForm::PAPER`].
    Paper,
}

impl TrackPath {
    fn form(self) -> TrackForm {
        match self {
            TrackPath::CommonPole => TrackForm::default(),
            TrackPath::Paper => TrackForm::PAPER,
        }
    }

    fn index(self) -> usize {
        match self {
            TrackPath::CommonPole => 0,
            TrackPath::Paper => 1,
        }
    }
}

fn default_wheel_radius_mm() -> f64 {
    assess::DEFAULT_WHEEL_RADIUS_MM
}

/// The contact filter applied to the weld profile before a run.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ContactFilterKind {
    /// The paper's moving average over `filter_mm` (0 = none).
    #[default]
    MovingAverage,
    /// The path of a wheel of radius `wheel_radius_mm` rolling over the
    /// profile ([`assess::rolling_circle`]), then no further filter.
    RollingCircle,
}

/// A contact filter with its parameter, validated by [`prefilter`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WheelFilter {
    /// Moving average over `length_mm` (0 = none).
    MovingAverage {
        /// Window, mm.
        length_mm: f64,
    },
    /// Rolling circle of radius `radius_mm`.
    RollingCircle {
        /// Wheel radius, mm.
        radius_mm: f64,
    },
}

impl WheelFilter {
    fn label(self) -> String {
        match self {
            WheelFilter::MovingAverage { length_mm } if length_mm > 0.0 => {
                format!("as the wheel sees it ({} mm filter)", short_num(length_mm))
            }
            WheelFilter::MovingAverage { .. } => {
                "as the wheel sees it (chord removed, no filter)".into()
            }
            WheelFilter::RollingCircle { radius_mm } => format!(
                "as the wheel sees it (rolling circle, R = {} mm)",
                short_num(radius_mm)
            ),
        }
    }
}

/// The profile the core's weld is built from and its contact filter: the
/// samples with the moving average, or the rolling-circle path (computed by
/// [`assess::rolling_circle`] on the chord-removed samples) with no filter.
fn prefilter(
    profile: &MeasuredProfile,
    filter: WheelFilter,
) -> Result<(MeasuredProfile, ContactFilter), InputError> {
    match filter {
        WheelFilter::MovingAverage { length_mm } => {
            if !(length_mm.is_finite() && length_mm >= 0.0) {
                return Err(InputError::new(
                    "filter_mm",
                    format!(
                        "filter_mm = {length_mm} is invalid: must be finite and ≥ 0 (0 = no filter)"
                    ),
                ));
            }
            Ok((profile.clone(), contact_filter(length_mm)))
        }
        WheelFilter::RollingCircle { radius_mm } => {
            let path =
                assess::rolling_circle(&profile.chord_removed(), radius_mm).map_err(|e| {
                    InputError {
                        field: "wheel_radius_mm".into(),
                        ..assess_error(&e)
                    }
                })?;
            Ok((path, ContactFilter::None))
        }
    }
}

fn default_length_m() -> f64 {
    DEFAULT_LENGTH_M
}

fn default_output_step_mm() -> f64 {
    DEFAULT_OUTPUT_STEP_MM
}

/// The calculator's inputs, in interface units (a plain JS object).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CalculatorInputs {
    /// Speed V, km/h.
    pub speed_kmh: f64,
    /// Static wheel load W, kN.
    pub wheel_load_kn: f64,
    /// Unsprung mass m_w, kg.
    pub unsprung_mass_kg: f64,
    /// Hertz constant C_H, GN/m^1.5.
    pub hertz_gn_per_m15: f64,
    /// The weld profile; `null` for a smooth rail.
    #[serde(default)]
    pub weld: Option<ProfileInput>,
    /// Position of the weld's deepest (filtered) point in its bay, as a
    /// fraction of the sleeper spacing in [0, 1) (5/6: 10 cm before the next
    /// sleeper of a 0.6 m bay, as in the paper).
    pub weld_position_fraction_of_bay: f64,
    /// Contact-patch filter length, mm (moving average; 0 = none).
    pub filter_mm: f64,
    /// Which contact filter: `"moving_average"` (default, over `filter_mm`)
    /// or `"rolling_circle"` (a wheel of `wheel_radius_mm`).
    #[serde(default)]
    pub contact_filter: ContactFilterKind,
    /// Wheel radius R of the rolling-circle filter, mm.
    #[serde(default = "default_wheel_radius_mm")]
    pub wheel_radius_mm: f64,
    /// Optional wheel flat.
    #[serde(default)]
    pub flat: Option<FlatInput>,
    /// Track ODE form.
    pub track_path: TrackPath,
    /// Distance rolled from x = 0 (over a sleeper), m.
    #[serde(default = "default_length_m")]
    pub length_m: f64,
    /// Output step, mm.
    #[serde(default = "default_output_step_mm")]
    pub output_step_mm: f64,
}

/// Interface field of a core simulation error.
fn sim_field(e: &SimError) -> &'static str {
    match e {
        SimError::InvalidParameter { field, .. } => match *field {
            "speed_m_per_s" => "speed_kmh",
            "vehicle.wheel_load_n" => "wheel_load_kn",
            "vehicle.unsprung_mass_kg" => "unsprung_mass_kg",
            "length_m" => "length_m",
            "output_step_m" => "output_step_mm",
            _ => "inputs",
        },
        SimError::TooManyOutputPoints { .. } => "output_step_mm",
        SimError::LengthShorterThanRunIn { .. } => "length_m",
        SimError::Contact(_) => "hertz_gn_per_m15",
        SimError::Irregularity(_) | SimError::IrregularityInRunIn { .. } => "weld",
        SimError::NotCommonPoles
        | SimError::UnequalOrder { .. }
        | SimError::UnstableInterpolation { .. }
        | SimError::DirectTerm { .. }
        | SimError::IllConditioned { .. }
        | SimError::InterpolationDeviates { .. } => "track_path",
        _ => "track",
    }
}

/// Interface field of an irregularity error of the weld.
fn weld_field(e: &IrregularityError) -> &'static str {
    match e {
        IrregularityError::InvalidParameter { field, .. } => match *field {
            "fraction_of_spacing" => "weld_position_fraction_of_bay",
            "filter.length_mm" => "filter_mm",
            _ => "weld",
        },
        _ => "weld",
    }
}

/// The contact filter of `filter_mm` (0 = none).
fn contact_filter(filter_mm: f64) -> ContactFilter {
    if filter_mm == 0.0 {
        ContactFilter::None
    } else {
        ContactFilter::MovingAverage {
            length_mm: filter_mm,
        }
    }
}

impl CalculatorInputs {
    /// Reads a JS object; errors name the field (path) at fault.
    pub fn from_js(value: JsValue) -> Result<Self, InputError> {
        let de = serde_wasm_bindgen::Deserializer::from(value);
        serde_path_to_error::deserialize(de).map_err(|e| {
            let path = e.path().to_string();
            let field = if path == "." || path.is_empty() {
                "inputs".to_string()
            } else {
                path
            };
            InputError {
                field,
                message: e.into_inner().to_string(),
            }
        })
    }

    /// The contact filter chosen.
    pub fn wheel_filter(&self) -> WheelFilter {
        match self.contact_filter {
            ContactFilterKind::MovingAverage => WheelFilter::MovingAverage {
                length_mm: self.filter_mm,
            },
            ContactFilterKind::RollingCircle => WheelFilter::RollingCircle {
                radius_mm: self.wheel_radius_mm,
            },
        }
    }

    /// The weld's profile, validated.
    pub fn profile(&self) -> Result<Option<MeasuredProfile>, InputError> {
        self.weld
            .as_ref()
            .map(|w| MeasuredProfile::new(w.x_mm.clone(), w.r_mm.clone()))
            .transpose()
            .map_err(|e| InputError::new("weld", e))
    }

    /// The core's [`Run`] for a bay of `bay_m`: the conversion of units and
    /// the placement (weld anchor at x = (3 + fraction)·L, see [`WELD_BAY`]),
    /// nothing else. Every error names its interface field.
    pub fn to_run(&self, bay_m: f64) -> Result<Run, InputError> {
        let contact = Contact::from_gn_per_m15(self.hertz_gn_per_m15)
            .map_err(|e| InputError::new("hertz_gn_per_m15", e))?;
        let placement = Placement::new(bay_m, 0.0, WELD_BAY, self.weld_position_fraction_of_bay)
            .map_err(|e| InputError::new("weld_position_fraction_of_bay", e))?;
        let mut parts = Vec::new();
        if let Some(profile) = self.profile()? {
            let (profile, filter) = prefilter(&profile, self.wheel_filter())?;
            let weld = Weld {
                filter,
                ..Weld::new(profile, placement)
            };
            let w = Irregularity::Weld(weld);
            w.prepare()
                .map_err(|e| InputError::new(weld_field(&e), e))?;
            parts.push(w);
        }
        if let Some(f) = self.flat {
            let flat = Irregularity::Flat(WheelFlat {
                depth_mm: f.depth_mm,
                length_mm: f.length_mm,
                first_contact_m: placement.anchor_m(),
                wheel_radius_m: None,
            });
            flat.prepare().map_err(|e| InputError::new("flat", e))?;
            parts.push(flat);
        }
        let irregularity = match parts.len() {
            0 => Irregularity::None,
            1 => parts.remove(0),
            _ => Irregularity::Sum { parts },
        };
        Ok(Run {
            vehicle: Vehicle {
                wheel_load_n: kn_to_n(self.wheel_load_kn),
                unsprung_mass_kg: self.unsprung_mass_kg,
                contact,
            },
            irregularity,
            speed_m_per_s: kmh_to_m_per_s(self.speed_kmh),
            x_start_m: 0.0,
            length_m: self.length_m,
            output_step_m: mm_to_m(self.output_step_mm),
            method: default_method(),
            solver: Default::default(),
        })
    }
}

/// A contact loss, in interface units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ContactLossOut {
    /// Where contact was lost, m.
    pub start_x_m: f64,
    /// Where it was regained, m (`null`: still in flight at the end).
    pub end_x_m: Option<f64>,
    /// Length in flight, mm (`null`: still in flight at the end).
    pub length_mm: Option<f64>,
}

/// The figures of a run, in interface units.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SummaryOut {
    /// Largest contact force, kN.
    pub max_force_kn: f64,
    /// Where, m.
    pub max_force_x_m: f64,
    /// Smallest contact force, kN (0 if contact was lost).
    pub min_force_kn: f64,
    /// Static force W, kN.
    pub static_force_kn: f64,
    /// (max force / W − 1)·100, %.
    pub dynamic_increment_percent: f64,
    /// Whether contact was lost.
    pub contact_lost: bool,
    /// Each loss of contact.
    pub contact_losses: Vec<ContactLossOut>,
    /// Largest rail displacement (positive down), mm.
    pub max_rail_displacement_mm: f64,
    /// Where, m.
    pub max_rail_displacement_x_m: f64,
    /// Largest wheel displacement (positive down), mm.
    pub max_wheel_displacement_mm: f64,
    /// Static rail displacement at x = 0, mm.
    pub static_rail_displacement_mm: f64,
    /// Static contact compression δ0, mm.
    pub static_compression_mm: f64,
    /// False if the solver's step limit stopped the run early.
    pub completed: bool,
    /// Accepted integrator steps.
    pub steps: u64,
    /// Right-hand-side evaluations.
    pub rhs_evals: u64,
}

impl From<&SimResult> for SummaryOut {
    fn from(r: &SimResult) -> Self {
        let s = &r.summary;
        Self {
            max_force_kn: n_to_kn(s.max_force_n),
            max_force_x_m: s.max_force_x_m,
            min_force_kn: n_to_kn(s.min_force_n),
            static_force_kn: n_to_kn(s.static_force_n),
            dynamic_increment_percent: 100.0 * s.dynamic_increment,
            contact_lost: !s.contact_losses.is_empty(),
            contact_losses: s
                .contact_losses
                .iter()
                .map(|l| ContactLossOut {
                    start_x_m: l.start_x_m,
                    end_x_m: l.end_x_m,
                    length_mm: l.end_x_m.map(|e| m_to_mm(e - l.start_x_m)),
                })
                .collect(),
            max_rail_displacement_mm: m_to_mm(s.max_rail_displacement_m),
            max_rail_displacement_x_m: s.max_rail_displacement_x_m,
            max_wheel_displacement_mm: m_to_mm(s.max_wheel_displacement_m),
            static_rail_displacement_mm: m_to_mm(s.static_rail_displacement_m),
            static_compression_mm: m_to_mm(s.static_compression_m),
            completed: matches!(s.status, crate::simulate::moving::SimStatus::Completed),
            steps: s.steps,
            rhs_evals: s.rhs_evals,
        }
    }
}

/// The filtered profile as the wheel sees it (chord removed, contact
/// filter), in the profile's own x (mm), from the core's prepared profile;
/// and the x (mm) of its deepest point (the weld's anchor).
fn filtered_profile(
    profile: &MeasuredProfile,
    wheel_filter: WheelFilter,
) -> Result<(Vec<f64>, Vec<f64>, f64), InputError> {
    let (prepared, filter) = prefilter(profile, wheel_filter)?;
    let filter_mm = match filter {
        ContactFilter::MovingAverage { length_mm } => length_mm,
        _ => 0.0,
    };
    let x = profile.x_mm();
    let (first, last) = (x[0], x[x.len() - 1]);
    let centre = 0.5 * (first + last);
    // Anchored at its centre at x = 0 of a unit-spaced track: track x (m) =
    // (profile x − centre)·1e-3.
    let placement = Placement::new(1.0, 0.0, 0, 0.0)
        .map_err(|e| InputError::new("weld_position_fraction_of_bay", e))?;
    let weld = Weld {
        filter,
        anchor: WeldAnchor::Centre,
        ..Weld::new(prepared, placement)
    };
    let grid = weld.grid_step_mm;
    let rail = Irregularity::Weld(weld)
        .prepare()
        .map_err(|e| InputError::new(weld_field(&e), e))?;
    let half = 0.5 * filter_mm;
    // The core's grid: aligned on the first sample, padded by the filter.
    let pad = (half / grid).ceil() * grid;
    let (lo, hi) = (first - pad, last + pad);
    let n = (((hi - lo) / grid).round() as usize + 1).clamp(2, PROFILE_VIEW_POINTS);
    let step = (hi - lo) / (n - 1) as f64;
    let xs: Vec<f64> = (0..n).map(|i| lo + i as f64 * step).collect();
    let rs: Vec<f64> = xs
        .iter()
        .map(|&u| m_to_mm(rail.r_m(mm_to_m(u - centre))))
        .collect();
    let deepest = xs
        .iter()
        .zip(&rs)
        .fold((centre, f64::NEG_INFINITY), |(bx, bv), (&x, &v)| {
            if v > bv { (x, v) } else { (bx, bv) }
        })
        .0;
    Ok((xs, rs, deepest))
}

/// A coefficient set with its track ODEs, built once per path and reused
/// across runs (plain Rust; the JS class [`Calculator`] wraps it).
#[derive(Debug)]
pub struct CalculatorCore {
    set: CoefficientSet,
    tracks: [Option<Result<MovingTrack, InputError>>; 2],
}

impl CalculatorCore {
    /// Parses and validates a coefficient-set JSON text.
    pub fn new(json: &str) -> Result<Self, InputError> {
        let set = CoefficientSet::from_json(json).map_err(|e| InputError::new("track", e))?;
        Ok(Self {
            set,
            tracks: [None, None],
        })
    }

    /// The coefficient set.
    pub fn set(&self) -> &CoefficientSet {
        &self.set
    }

    /// Sleeper spacing L, m.
    pub fn bay_m(&self) -> f64 {
        self.set.track.sleeper_spacing_m
    }

    /// The track ODEs of `path`, built on first use.
    pub fn track(&mut self, path: TrackPath) -> Result<&MovingTrack, InputError> {
        let fit = &self.set;
        let slot = &mut self.tracks[path.index()];
        slot.get_or_insert_with(|| {
            MovingTrack::new(&fit.track_fit(), path.form())
                .map_err(|e| InputError::new(sim_field(&e), e))
        })
        .as_ref()
        .map_err(Clone::clone)
    }

    /// One run of `inputs`.
    pub fn simulate(&mut self, inputs: &CalculatorInputs) -> Result<SimResult, InputError> {
        let run = inputs.to_run(self.bay_m())?;
        self.track(inputs.track_path)?
            .simulate(&run)
            .map_err(|e| InputError::new(sim_field(&e), e))
    }
}

/// Copies a slice into a new `Float64Array`.
fn f64_array(v: &[f64]) -> Float64Array {
    Float64Array::from(v)
}

fn to_js<T: Serialize>(value: &T) -> Result<JsValue, JsValue> {
    value
        .serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(|e| JsValue::from(js_sys::Error::new(&e.to_string())))
}

fn backend(canvas: &HtmlCanvasElement) -> Result<CanvasBackend, JsValue> {
    CanvasBackend::with_canvas_object(canvas.clone())
        .ok_or_else(|| js_sys::Error::new("canvas has no 2D rendering context").into())
}

fn plot_err(e: plot::PlotError) -> JsValue {
    InputError::new("chart", e).into()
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
    to_js(&M {
        left_px: m.left_px,
        right_px: m.right_px,
        top_px: m.top_px,
        bottom_px: m.bottom_px,
        x_left: m.x_left,
        x_right: m.x_right,
        y_top: m.y_top,
        y_bottom: m.y_bottom,
    })
}

/// The fit view's data: exact and fitted |α| at the sleeper and at midspan
/// on a log grid, and the set's stored errors there.
#[derive(Debug, Clone, Serialize)]
pub struct FitView {
    caption: String,
    /// Frequencies, Hz (5 Hz to the top of the fit band, log-spaced).
    pub freq_hz: Vec<f64>,
    /// The curves: exact then fit, per section.
    pub lines: Vec<FitViewLine>,
    /// The sections drawn with their stored errors.
    pub sections: Vec<FitViewSection>,
}

/// One curve of the [`FitView`].
#[derive(Debug, Clone, Serialize)]
pub struct FitViewLine {
    /// Legend text.
    pub label: String,
    /// |α| at each frequency, m/N.
    pub magnitude_m_per_n: Vec<f64>,
    #[serde(skip)]
    dashed: bool,
    #[serde(skip)]
    color: plotters::style::RGBColor,
}

/// A section of the [`FitView`] with the set's stored fit errors.
#[derive(Debug, Clone, Serialize)]
pub struct FitViewSection {
    /// Position from the sleeper, m.
    pub x_m: f64,
    /// Weighted complex relative RMS error, %.
    pub rms_relative_percent: Option<f64>,
    /// RMS magnitude error, dB.
    pub magnitude_rms_db: Option<f64>,
    /// RMS phase error, degrees.
    pub phase_rms_deg: Option<f64>,
}

impl FitView {
    /// Evaluates the exact periodic receptance of the set's track and the
    /// fitted model at the first and the last section.
    pub fn of(set: &CoefficientSet) -> Result<Self, InputError> {
        let n = set.sections_x_m.len();
        let picks = [0, n - 1];
        let f_hi = set.band_hz[1].max(100.0);
        let freq = crate::track::receptance::logspace(5.0, f_hi, 240);
        let exact =
            crate::track::receptance::periodic(&crate::track::receptance::ReceptanceProblem {
                track: set.track.clone(),
                positions_m: picks.iter().map(|&j| set.sections_x_m[j]).collect(),
                freq_hz: freq.clone(),
            })
            .map_err(|e| InputError::new("track", e))?;
        let mut lines = Vec::new();
        let mut sections = Vec::new();
        for (k, &j) in picks.iter().enumerate() {
            let x = set.sections_x_m[j];
            let what = if j == 0 { "sleeper" } else { "midspan" };
            let color = if k == 0 {
                plot::colors::BLUE
            } else {
                plot::colors::ORANGE
            };
            let fit: Vec<f64> = freq
                .iter()
                .map(|&f| set.eval(j, f).map(|a| a.norm()))
                .collect::<Result<_, _>>()
                .map_err(|e| InputError::new("track", e))?;
            let errors = set.errors.get(j);
            let overall = errors.and_then(|e| e.overall.as_ref());
            let (mag_db, phase_deg) = (
                overall.map(|o| o.mag_rms_db),
                overall.map(|o| o.phase_rms_deg),
            );
            lines.push(FitViewLine {
                label: format!("exact, {what} (x = {} m)", short_num(x)),
                magnitude_m_per_n: exact.alpha[k].iter().map(|a| a.norm()).collect(),
                dashed: false,
                color,
            });
            lines.push(FitViewLine {
                label: match (mag_db, phase_deg) {
                    (Some(m), Some(p)) => {
                        format!("fit, {what} (RMS |α| {m:.2} dB, phase {p:.1}°)")
                    }
                    _ => format!("fit, {what}"),
                },
                magnitude_m_per_n: fit,
                dashed: true,
                color,
            });
            sections.push(FitViewSection {
                x_m: x,
                rms_relative_percent: errors.map(|e| 100.0 * e.rms_relative),
                magnitude_rms_db: mag_db,
                phase_rms_deg: phase_deg,
            });
        }
        Ok(Self {
            caption: format!(
                "Fit view: {} ({:?}, order {}, {} sections)",
                set.track.id, set.method, set.order, n
            ),
            freq_hz: freq,
            lines,
            sections,
        })
    }

    /// The chart to draw.
    pub fn chart(&self) -> plot::ReceptanceChart<'_> {
        plot::ReceptanceChart {
            caption: self.caption.clone(),
            freq_hz: &self.freq_hz,
            lines: self
                .lines
                .iter()
                .map(|l| plot::MagnitudeLine {
                    label: l.label.clone(),
                    magnitude_m_per_n: &l.magnitude_m_per_n,
                    color: l.color,
                    dashed: l.dashed,
                })
                .collect(),
        }
    }
}

/// Largest SVG export side, CSS px.
pub const MAX_SVG_PX: u32 = 4000;

/// Renders `draw` onto an SVG document of `width`×`height` px (CSS px,
/// pixel ratio 1) and returns its text. Sizes outside
/// [[`plot::MIN_CHART_PX`], [`MAX_SVG_PX`]] are refused (field `"chart"`).
fn svg_string(
    width: u32,
    height: u32,
    draw: impl FnOnce(plotters::prelude::SVGBackend<'_>) -> Result<(), plot::PlotError>,
) -> Result<String, JsValue> {
    let ok = plot::MIN_CHART_PX..=MAX_SVG_PX;
    if !(ok.contains(&width) && ok.contains(&height)) {
        return Err(InputError::new(
            "chart",
            format!(
                "SVG size {width}×{height} px is out of range: each side must be in [{}, {MAX_SVG_PX}] px",
                plot::MIN_CHART_PX
            ),
        )
        .into());
    }
    let mut text = String::new();
    draw(plotters::prelude::SVGBackend::with_string(
        &mut text,
        (width, height),
    ))
    .map_err(plot_err)?;
    Ok(text)
}

/// A line chart as an SVG document (see [`svg_string`]).
fn line_chart_svg(chart: &plot::LineChart, width: u32, height: u32) -> Result<String, JsValue> {
    svg_string(width, height, |b| {
        plot::draw_line_chart(b, chart, 1.0).map(|_| ())
    })
}

/// A line chart on a canvas; returns its pixel ↔ data mapping.
fn line_chart_canvas(
    chart: &plot::LineChart,
    canvas: &HtmlCanvasElement,
    pixel_ratio: f64,
) -> Result<JsValue, JsValue> {
    let m = plot::draw_line_chart(backend(canvas)?, chart, pixel_ratio).map_err(plot_err)?;
    mapping_js(&m)
}

/// The wheel-over-weld calculator for one coefficient set (a fitted track).
/// Builds each track path's ODEs once and reuses them for every run.
#[wasm_bindgen]
pub struct Calculator {
    core: CalculatorCore,
}

#[wasm_bindgen]
impl Calculator {
    /// Parses a coefficient-set JSON text (`data/fits/*.json`); throws the
    /// core's message (field `"track"`) if it is not a valid set.
    #[wasm_bindgen(constructor)]
    pub fn new(coefficient_set_json: &str) -> Result<Calculator, JsValue> {
        Ok(Self {
            core: CalculatorCore::new(coefficient_set_json)?,
        })
    }

    /// The track's id, e.g. `"correa2012-table1"`.
    #[wasm_bindgen(getter, js_name = trackId)]
    pub fn track_id(&self) -> String {
        self.core.set.track.id.clone()
    }

    /// The track's descriptive name.
    #[wasm_bindgen(getter, js_name = trackName)]
    pub fn track_name(&self) -> String {
        self.core.set.track.name.clone()
    }

    /// Sleeper spacing L, m.
    #[wasm_bindgen(getter, js_name = bayM)]
    pub fn bay_m(&self) -> f64 {
        self.core.bay_m()
    }

    /// True for the paper's RFP–GA fits (one model per section: only the
    /// `"paper"` path applies); false for a common-pole fit (both paths).
    #[wasm_bindgen(getter, js_name = isPaperMethod)]
    pub fn is_paper_method(&self) -> bool {
        self.core.set.is_paper_method()
    }

    /// Whether the `"common-pole"` path applies (one pole set for the bay).
    #[wasm_bindgen(getter, js_name = supportsCommonPole)]
    pub fn supports_common_pole(&self) -> bool {
        matches!(self.core.set.model, BayModel::SharedPoles(_))
    }

    /// Draws the fit view: the fitted receptance magnitude (dashed) against
    /// the exact periodic one (solid) at the sleeper and at midspan, 5 Hz to
    /// the top of the fit band, log–log. Returns `{ sections: [{ x_m,
    /// rms_relative_percent, magnitude_rms_db, phase_rms_deg }], freq_hz,
    /// lines: [{ label, magnitude_m_per_n }] }`: the set's stored fit errors
    /// (the first is the weighted complex relative RMS) for the sections
    /// drawn, and the curves drawn (for a table).
    #[wasm_bindgen(js_name = drawFitView)]
    pub fn draw_fit_view(
        &self,
        canvas: &HtmlCanvasElement,
        pixel_ratio: f64,
    ) -> Result<JsValue, JsValue> {
        let view = FitView::of(&self.core.set)?;
        plot::draw_receptance_chart(backend(canvas)?, &view.chart(), pixel_ratio)
            .map_err(plot_err)?;
        to_js(&view)
    }

    /// The fit view as an SVG document of `widthCss`×`heightCss` px.
    #[wasm_bindgen(js_name = fitViewSvg)]
    pub fn fit_view_svg(&self, width_css: u32, height_css: u32) -> Result<String, JsValue> {
        let view = FitView::of(&self.core.set)?;
        svg_string(width_css, height_css, |b| {
            plot::draw_receptance_chart(b, &view.chart(), 1.0)
        })
    }

    /// Runs the wheel over the track (see the module docs for `inputs`).
    pub fn simulate(&mut self, inputs: JsValue) -> Result<SimOutput, JsValue> {
        let inputs = CalculatorInputs::from_js(inputs)?;
        let result = self.core.simulate(&inputs)?;
        Ok(SimOutput::new(&inputs, result, self.core.bay_m())?)
    }

    /// Largest contact force (kN) at each speed of `speeds_kmh`, all other
    /// inputs as given (`speed_kmh` is ignored).
    #[wasm_bindgen(js_name = sweepSpeeds)]
    pub fn sweep_speeds(
        &mut self,
        inputs: JsValue,
        speeds_kmh: Vec<f64>,
    ) -> Result<Float64Array, JsValue> {
        let mut inputs = CalculatorInputs::from_js(inputs)?;
        let mut out = Vec::with_capacity(speeds_kmh.len());
        for (i, &v) in speeds_kmh.iter().enumerate() {
            inputs.speed_kmh = v;
            let r = self.core.simulate(&inputs).map_err(|e| InputError {
                field: format!("speeds_kmh[{i}]"),
                message: e.text(),
            })?;
            out.push(n_to_kn(r.summary.max_force_n));
        }
        Ok(f64_array(&out))
    }

    /// Largest contact force (kN) with the weld at each fraction of the bay
    /// in `fractions` (`weld_position_fraction_of_bay` is ignored).
    #[wasm_bindgen(js_name = sweepPositions)]
    pub fn sweep_positions(
        &mut self,
        inputs: JsValue,
        fractions: Vec<f64>,
    ) -> Result<Float64Array, JsValue> {
        let mut inputs = CalculatorInputs::from_js(inputs)?;
        let mut out = Vec::with_capacity(fractions.len());
        for (i, &f) in fractions.iter().enumerate() {
            inputs.weld_position_fraction_of_bay = f;
            let r = self.core.simulate(&inputs).map_err(|e| InputError {
                field: format!("fractions[{i}]"),
                message: e.text(),
            })?;
            out.push(n_to_kn(r.summary.max_force_n));
        }
        Ok(f64_array(&out))
    }
}

/// The result of one run: series copied out as `Float64Array`s, the summary
/// as a plain object, and the charts.
#[wasm_bindgen]
pub struct SimOutput {
    x_m: Vec<f64>,
    force_kn: Vec<f64>,
    wheel_mm: Vec<f64>,
    rail_mm: Vec<f64>,
    irregularity_mm: Vec<f64>,
    irregularity_raw_mm: Vec<f64>,
    rail_surface_mm: Vec<f64>,
    max_force_label: String,
    max_force_mark_x: Vec<f64>,
    max_force_mark_y: Vec<f64>,
    summary: SummaryOut,
    bay_m: f64,
    speed_kmh: f64,
}

impl SimOutput {
    /// Converts a core result to interface units. The raw irregularity is the
    /// weld's samples as entered (no detrend, no filter, no flat), placed on
    /// the track like the filtered one.
    pub fn new(
        inputs: &CalculatorInputs,
        result: SimResult,
        bay_m: f64,
    ) -> Result<Self, InputError> {
        let s = &result.series;
        let irregularity_raw_mm = match inputs.profile()? {
            Some(p) => {
                let (_, _, deepest_mm) = filtered_profile(&p, inputs.wheel_filter())?;
                let anchor_m = (f64::from(WELD_BAY) + inputs.weld_position_fraction_of_bay) * bay_m;
                s.x_m
                    .iter()
                    .map(|&x| p.r_at_mm(deepest_mm + m_to_mm(x - anchor_m)))
                    .collect()
            }
            None => vec![0.0; s.len()],
        };
        let rail_mm = s.rail_mm();
        let irregularity_mm = s.irregularity_mm();
        let rail_surface_mm = rail_mm
            .iter()
            .zip(&irregularity_mm)
            .map(|(y, r)| y + r)
            .collect();
        let summary = SummaryOut::from(&result);
        let (fx, fmax, w) = (
            summary.max_force_x_m,
            summary.max_force_kn,
            summary.static_force_kn,
        );
        Ok(Self {
            max_force_label: format!("max force {fmax:.1} kN at x = {fx:.3} m"),
            max_force_mark_x: vec![fx, fx],
            max_force_mark_y: vec![w, fmax],
            summary,
            x_m: s.x_m.clone(),
            force_kn: s.force_kn(),
            wheel_mm: s.wheel_mm(),
            rail_mm,
            irregularity_mm,
            irregularity_raw_mm,
            rail_surface_mm,
            bay_m,
            speed_kmh: inputs.speed_kmh,
        })
    }

    /// The figures (plain Rust).
    pub fn summary_out(&self) -> &SummaryOut {
        &self.summary
    }
}

#[wasm_bindgen]
impl SimOutput {
    /// Number of output samples.
    #[wasm_bindgen(getter)]
    pub fn len(&self) -> usize {
        self.x_m.len()
    }

    /// True when there are no samples.
    #[wasm_bindgen(getter, js_name = isEmpty)]
    pub fn is_empty(&self) -> bool {
        self.x_m.is_empty()
    }

    /// Contact position along the track, m (sleepers at k·L).
    #[wasm_bindgen(getter, js_name = xM)]
    pub fn x_m(&self) -> Float64Array {
        f64_array(&self.x_m)
    }

    /// Contact force, kN.
    #[wasm_bindgen(getter, js_name = forceKn)]
    pub fn force_kn(&self) -> Float64Array {
        f64_array(&self.force_kn)
    }

    /// Wheel displacement, mm, positive down.
    #[wasm_bindgen(getter, js_name = wheelMm)]
    pub fn wheel_mm(&self) -> Float64Array {
        f64_array(&self.wheel_mm)
    }

    /// Rail displacement at the contact, mm, positive down.
    #[wasm_bindgen(getter, js_name = railMm)]
    pub fn rail_mm(&self) -> Float64Array {
        f64_array(&self.rail_mm)
    }

    /// Irregularity the wheel sees (detrended, filtered, plus any flat), mm,
    /// positive = dip.
    #[wasm_bindgen(getter, js_name = irregularityMm)]
    pub fn irregularity_mm(&self) -> Float64Array {
        f64_array(&self.irregularity_mm)
    }

    /// The weld's samples as entered, placed on the track, mm, positive = dip.
    #[wasm_bindgen(getter, js_name = irregularityRawMm)]
    pub fn irregularity_raw_mm(&self) -> Float64Array {
        f64_array(&self.irregularity_raw_mm)
    }

    /// The figures, as a plain object (see [`SummaryOut`]).
    #[wasm_bindgen(getter)]
    pub fn summary(&self) -> Result<JsValue, JsValue> {
        to_js(&self.summary)
    }

    /// Draws the contact force chart (static load and sleepers marked) on
    /// `canvas` (backing store in device px; `pixelRatio` = devicePixelRatio).
    /// Returns the plotting area's pixel ↔ data mapping.
    #[wasm_bindgen(js_name = drawForce)]
    pub fn draw_force(
        &self,
        canvas: &HtmlCanvasElement,
        pixel_ratio: f64,
    ) -> Result<JsValue, JsValue> {
        line_chart_canvas(&self.force_chart(), canvas, pixel_ratio)
    }

    /// The contact force chart as an SVG document of `widthCss`×`heightCss` px.
    #[wasm_bindgen(js_name = forceSvg)]
    pub fn force_svg(&self, width_css: u32, height_css: u32) -> Result<String, JsValue> {
        line_chart_svg(&self.force_chart(), width_css, height_css)
    }

    /// Draws wheel and rail displacements (mm, positive down, drawn
    /// downward as in the paper) and the rail surface y + r.
    #[wasm_bindgen(js_name = drawDisplacements)]
    pub fn draw_displacements(
        &self,
        canvas: &HtmlCanvasElement,
        pixel_ratio: f64,
    ) -> Result<JsValue, JsValue> {
        line_chart_canvas(&self.displacement_chart(), canvas, pixel_ratio)
    }

    /// The displacement chart as an SVG document of `widthCss`×`heightCss` px.
    #[wasm_bindgen(js_name = displacementsSvg)]
    pub fn displacements_svg(&self, width_css: u32, height_css: u32) -> Result<String, JsValue> {
        line_chart_svg(&self.displacement_chart(), width_css, height_css)
    }
}

impl SimOutput {
    fn x_range(&self) -> (f64, f64) {
        (
            self.x_m.first().copied().unwrap_or(0.0),
            self.x_m.last().copied().unwrap_or(0.0),
        )
    }

    fn sleepers(&self) -> Vec<f64> {
        let (lo, hi) = self.x_range();
        plot::sleepers_m(self.bay_m, lo, hi)
    }

    /// The contact force chart, the largest force marked.
    pub fn force_chart(&self) -> plot::LineChart<'_> {
        let mut chart = plot::force_chart(
            &self.x_m,
            &self.force_kn,
            self.summary.static_force_kn,
            self.sleepers(),
            format!(
                "Contact force at {} km/h: max {:.1} kN",
                short_num(self.speed_kmh),
                self.summary.max_force_kn
            ),
        );
        chart.lines.push(plot::Line {
            label: &self.max_force_label,
            x: &self.max_force_mark_x,
            y: &self.max_force_mark_y,
            color: plot::colors::RED,
            width_css: 1.6,
            dashed: false,
        });
        chart
    }

    /// The displacement chart (wheel, rail, rail surface y + r).
    pub fn displacement_chart(&self) -> plot::LineChart<'_> {
        plot::displacement_chart(
            &self.x_m,
            &self.wheel_mm,
            &self.rail_mm,
            &self.rail_surface_mm,
            self.sleepers(),
        )
    }
}

fn short_num(x: f64) -> String {
    let s = format!("{x:.2}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// A weld profile ready to draw: the samples and the filtered profile the
/// wheel sees, in the profile's own x (mm).
#[wasm_bindgen]
pub struct ProfileView {
    x_mm: Vec<f64>,
    r_mm: Vec<f64>,
    filtered_x_mm: Vec<f64>,
    filtered_r_mm: Vec<f64>,
    deepest_x_mm: f64,
    filter_label: String,
    /// Marks of the last [`ProfileView::assess`], drawn on the chart.
    marks: Vec<ProfileMark>,
}

/// A line drawn over the profile chart for the assessment (the straightedge,
/// its reading, the location of the largest gradient): points in the chart's
/// units (x mm, r mm dip positive).
#[derive(Debug, Clone, PartialEq)]
struct ProfileMark {
    label: String,
    x: Vec<f64>,
    y: Vec<f64>,
    color: plotters::style::RGBColor,
    dashed: bool,
}

impl ProfileView {
    /// Validates the samples and filters them as the simulation does.
    pub fn build(x_mm: Vec<f64>, r_mm: Vec<f64>, filter: WheelFilter) -> Result<Self, InputError> {
        let profile = MeasuredProfile::new(x_mm, r_mm).map_err(|e| InputError::new("weld", e))?;
        let (fx, fr, deepest) = filtered_profile(&profile, filter)?;
        Ok(Self {
            x_mm: profile.x_mm().to_vec(),
            r_mm: profile.r_mm().to_vec(),
            filtered_x_mm: fx,
            filtered_r_mm: fr,
            deepest_x_mm: deepest,
            filter_label: filter.label(),
            marks: Vec::new(),
        })
    }

    /// The geometry assessment of the samples at `speed_kmh` against
    /// `criteria` (the core's [`assess::assess_geometry`], straightedge
    /// centred on the middle of the profile); keeps the marks to draw.
    pub fn assessment(
        &mut self,
        speed_kmh: f64,
        criteria: &assess::Criteria,
    ) -> Result<assess::Assessment, InputError> {
        let profile = MeasuredProfile::new(self.x_mm.clone(), self.r_mm.clone())
            .map_err(|e| InputError::new("weld", e))?;
        let a = assess::assess_geometry(
            &profile,
            speed_kmh,
            criteria,
            &assess::GeometryOptions::default(),
        )
        .map_err(|e| assess_error(&e))?;
        let se = &a.straightedge;
        let [(x0, r0), (x1, r1)] = se.feet_mm(&profile);
        // The straightedge in r (dip positive): the chord between its feet.
        let chord = |x: f64| r0 + (x - x0) / (x1 - x0) * (r1 - r0);
        let r_lo = self.r_mm.iter().copied().fold(f64::INFINITY, f64::min);
        let r_hi = self.r_mm.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let xd = se.dip_low_x_mm;
        self.marks = vec![
            ProfileMark {
                label: format!(
                    "{} m straightedge (feet at x = {x0:.0}, {x1:.0} mm)",
                    short_num(se.base_mm / 1000.0)
                ),
                x: vec![x0, x1],
                y: vec![r0, r1],
                color: plotters::style::RGBColor(60, 60, 60),
                dashed: true,
            },
            ProfileMark {
                label: format!(
                    "straightedge reading {:+.3} mm (rail low) at x = {:.0} mm",
                    se.dip_low_mm, xd
                ),
                x: vec![xd, xd],
                y: vec![chord(xd), profile.r_at_mm(xd)],
                color: plot::colors::RED,
                dashed: false,
            },
            ProfileMark {
                label: format!(
                    "max gradient {:.2} mrad at x = {:.0} mm",
                    a.gradient.max_abs_slope_mrad, a.gradient.x_mm
                ),
                x: vec![a.gradient.x_mm, a.gradient.x_mm],
                y: vec![r_lo, r_hi],
                color: plot::colors::GREEN,
                dashed: true,
            },
        ];
        Ok(a)
    }
}

#[wasm_bindgen]
impl ProfileView {
    /// Validates and filters a profile (x mm increasing, r mm dip positive)
    /// with a `filterMm` moving average (0 = none), or, if `wheelRadiusMm`
    /// is given, with the rolling-circle filter of that wheel radius; throws
    /// naming the field.
    #[wasm_bindgen(constructor)]
    pub fn new(
        x_mm: Vec<f64>,
        r_mm: Vec<f64>,
        filter_mm: f64,
        wheel_radius_mm: Option<f64>,
    ) -> Result<ProfileView, JsValue> {
        let filter = match wheel_radius_mm {
            Some(radius_mm) => WheelFilter::RollingCircle { radius_mm },
            None => WheelFilter::MovingAverage {
                length_mm: filter_mm,
            },
        };
        Ok(Self::build(x_mm, r_mm, filter)?)
    }

    /// The samples' x, mm.
    #[wasm_bindgen(getter, js_name = xMm)]
    pub fn x_mm(&self) -> Float64Array {
        f64_array(&self.x_mm)
    }

    /// The samples' r, mm, dip positive.
    #[wasm_bindgen(getter, js_name = rMm)]
    pub fn r_mm(&self) -> Float64Array {
        f64_array(&self.r_mm)
    }

    /// x of the filtered curve, mm.
    #[wasm_bindgen(getter, js_name = filteredXMm)]
    pub fn filtered_x_mm(&self) -> Float64Array {
        f64_array(&self.filtered_x_mm)
    }

    /// The filtered, detrended r the wheel sees, mm, dip positive.
    #[wasm_bindgen(getter, js_name = filteredRMm)]
    pub fn filtered_r_mm(&self) -> Float64Array {
        f64_array(&self.filtered_r_mm)
    }

    /// Profile x of the deepest filtered point (what the weld position
    /// places), mm.
    #[wasm_bindgen(getter, js_name = deepestXMm)]
    pub fn deepest_x_mm(&self) -> f64 {
        self.deepest_x_mm
    }

    /// Draws the profile chart; `highlight` is the index of a sample to ring
    /// (the one being dragged), or undefined; `rMinMm`/`rMaxMm`, if both
    /// given, fix the r axis (held during a drag). Returns the pixel ↔ data
    /// mapping (x in mm, y = r in mm).
    pub fn draw(
        &self,
        canvas: &HtmlCanvasElement,
        pixel_ratio: f64,
        highlight: Option<u32>,
        r_min_mm: Option<f64>,
        r_max_mm: Option<f64>,
    ) -> Result<JsValue, JsValue> {
        let chart = self.chart(highlight.map(|i| i as usize), r_min_mm.zip(r_max_mm));
        line_chart_canvas(&chart, canvas, pixel_ratio)
    }

    /// Assesses the samples' geometry at `speedKmh` against `criteria` (an
    /// object as from [`shipped_criteria`]; null = the shipped defaults) and
    /// returns the core's assessment as a plain object (straightedge rail
    /// high +/rail low −, gradient index, band and limit with their sources,
    /// pass/fail). Later draws mark the straightedge, its reading and the
    /// largest gradient. Throws naming the field (`"weld"`, `"speed_kmh"`,
    /// `"criteria.bands.bands[1].from_kmh"`, …).
    pub fn assess(&mut self, speed_kmh: f64, criteria: JsValue) -> Result<JsValue, JsValue> {
        let criteria = criteria_from_js(criteria)?;
        let a = self.assessment(speed_kmh, &criteria)?;
        to_js(&a)
    }

    /// The profile chart as an SVG document of `widthCss`×`heightCss` px.
    pub fn svg(&self, width_css: u32, height_css: u32) -> Result<String, JsValue> {
        line_chart_svg(&self.chart(None, None), width_css, height_css)
    }
}

impl ProfileView {
    /// The profile chart.
    pub fn chart(
        &self,
        highlight: Option<usize>,
        r_range_mm: Option<(f64, f64)>,
    ) -> plot::LineChart<'_> {
        let mut chart = plot::profile_chart(
            &self.x_mm,
            &self.r_mm,
            &self.filtered_x_mm,
            &self.filtered_r_mm,
            &self.filter_label,
            highlight,
            r_range_mm,
        );
        chart.lines.extend(self.marks.iter().map(|m| plot::Line {
            label: &m.label,
            x: &m.x,
            y: &m.y,
            color: m.color,
            width_css: 1.6,
            dashed: m.dashed,
        }));
        chart
    }
}

/// CSV reading options from JS: `{ sign: "dip_positive" | "height_up",
/// x_unit: "millimetres" | "metres", r_unit: ... }`, all optional.
#[derive(Debug, Default, Deserialize)]
#[serde(default)]
struct CsvOptionsInput {
    sign: SignConvention,
    x_unit: LengthUnit,
    r_unit: LengthUnit,
}

/// Parses pasted profile text (two columns x, r; header and `#` lines
/// skipped) into `{ x_mm: Float64Array, r_mm: Float64Array }` (mm, dip
/// positive); throws the core's message naming the line (field `"csv"`).
#[wasm_bindgen(js_name = parseProfileCsv)]
pub fn parse_profile_csv_js(text: &str, options: JsValue) -> Result<JsValue, JsValue> {
    let opts: CsvOptionsInput = if options.is_undefined() || options.is_null() {
        CsvOptionsInput::default()
    } else {
        serde_path_to_error::deserialize(serde_wasm_bindgen::Deserializer::from(options)).map_err(
            |e| InputError {
                field: format!("csv_options.{}", e.path()),
                message: e.into_inner().to_string(),
            },
        )?
    };
    let profile = parse_profile_csv(
        text,
        &CsvOptions {
            x_unit: opts.x_unit,
            r_unit: opts.r_unit,
            sign: opts.sign,
        },
    )
    .map_err(|e| InputError::new("csv", e))?;
    let obj = js_sys::Object::new();
    js_sys::Reflect::set(&obj, &"x_mm".into(), &f64_array(profile.x_mm()))?;
    js_sys::Reflect::set(&obj, &"r_mm".into(), &f64_array(profile.r_mm()))?;
    Ok(obj.into())
}

/// What a sweep varied: `"speed"` (x in km/h) or `"position"` (x as the
/// fraction of the bay at which the weld's deepest point sits).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
enum SweepKind {
    Speed,
    Position,
}

/// Draws a sweep (from [`Calculator::sweep_speeds`] or
/// [`Calculator::sweep_positions`]): `maxForceKn` against `x` (km/h for
/// `kind` = "speed", fraction of the bay for "position"), the static load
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
    let kind = sweep_kind(kind)?;
    line_chart_canvas(
        &sweep_chart(kind, &x, &max_force_kn, static_kn),
        canvas,
        pixel_ratio,
    )
}

/// A sweep chart (see [`draw_sweep`]) as an SVG document of
/// `widthCss`×`heightCss` px.
#[wasm_bindgen(js_name = sweepSvg)]
pub fn sweep_svg(
    width_css: u32,
    height_css: u32,
    kind: JsValue,
    x: Vec<f64>,
    max_force_kn: Vec<f64>,
    static_kn: f64,
) -> Result<String, JsValue> {
    let kind = sweep_kind(kind)?;
    line_chart_svg(
        &sweep_chart(kind, &x, &max_force_kn, static_kn),
        width_css,
        height_css,
    )
}

fn sweep_kind(kind: JsValue) -> Result<SweepKind, InputError> {
    serde_wasm_bindgen::from_value(kind).map_err(|e| InputError::new("kind", e))
}

fn sweep_chart<'a>(
    kind: SweepKind,
    x: &'a [f64],
    max_force_kn: &'a [f64],
    static_kn: f64,
) -> plot::LineChart<'a> {
    let (x_desc, what) = match kind {
        SweepKind::Speed => ("Speed V (km/h)", "speed"),
        SweepKind::Position => (
            "Deepest point of the weld in the bay (fraction of the sleeper spacing; 0 = over a sleeper)",
            "weld position",
        ),
    };
    plot::sweep_chart(
        x,
        max_force_kn,
        x_desc,
        static_kn,
        format!("Largest contact force against {what}"),
    )
}

// ---------------------------------------------------------------------------
// A custom track: its parameters in interface units, fitted in the browser
// (receptance + vector fit; the page runs this in a Web Worker).
// ---------------------------------------------------------------------------

/// Damping of a rail pad or of the ballast, in interface units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", content = "value", rename_all = "snake_case")]
pub enum SpringDampingInput {
    /// Hysteretic loss factor η (–): k* = k(1 + iη).
    LossFactor(f64),
    /// Viscous dashpot c in kN·s/m: k* = k + iωc.
    ViscousKnSPerM(f64),
}

/// Damping of the rail, in interface units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", content = "value", rename_all = "snake_case")]
pub enum RailDampingInput {
    /// Hysteretic loss factor η (–): E* = E(1 + iη).
    LossFactor(f64),
    /// Stiffness-proportional (viscous) β in µs: E* = E(1 + iωβ).
    StiffnessProportionalUs(f64),
}

/// A track's parameters as the page edits them (interface units). The rail's
/// E, ν, κ and ρ come from the base track: the bending stiffness sets I =
/// EI/E and the mass per metre sets A = m/ρ.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CustomTrackInput {
    /// Standard track the rail material and section shape come from.
    pub base: String,
    /// Rail bending stiffness EI, MN·m².
    pub rail_bending_stiffness_mn_m2: f64,
    /// Rail mass per metre ρA, kg/m.
    pub rail_mass_kg_per_m: f64,
    /// Rail damping.
    pub rail_damping: RailDampingInput,
    /// Rail pad stiffness, kN/mm (per rail seat).
    pub pad_stiffness_kn_per_mm: f64,
    /// Rail pad damping.
    pub pad_damping: SpringDampingInput,
    /// Sleeper mass under one rail (half a sleeper), kg.
    pub sleeper_mass_kg: f64,
    /// Ballast stiffness under one rail seat, kN/mm.
    pub ballast_stiffness_kn_per_mm: f64,
    /// Ballast damping.
    pub ballast_damping: SpringDampingInput,
    /// Sleeper spacing L, mm.
    pub sleeper_spacing_mm: f64,
}

/// Options of the in-browser fit, all optional: the core's
/// [`crate::coefficients::GenerateOptions`] sections and `fmax_hz` (defaults:
/// the shipped sets' 4 cm sections and 2.5 kHz).
#[derive(Debug, Clone, Copy, Default, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CustomFitOptions {
    /// Sections over half a bay (≥ 2), or `null` for every 4 cm.
    pub sections: Option<usize>,
    /// Highest frequency line, Hz.
    pub fmax_hz: Option<f64>,
}

/// Smallest model order tried for a custom track (see [`CustomTrackInput::fit`]).
pub const CUSTOM_MIN_ORDER: usize = 6;

/// Interface field of a track-definition error (the core names its field in
/// SI; the page names it in interface units).
fn track_field(e: &crate::track::TrackError) -> String {
    use crate::track::TrackError as E;
    let core = match e {
        E::NotPositive { field, .. } | E::Negative { field, .. } | E::OutOfRange { field, .. } => {
            field.as_str()
        }
        _ => return "custom_track".into(),
    };
    let field = match core {
        "rail.second_moment_m4" | "rail.youngs_modulus_pa" => "rail_bending_stiffness_mn_m2",
        "rail.area_m2" | "rail.density_kg_per_m3" => "rail_mass_kg_per_m",
        f if f.starts_with("rail.damping") => "rail_damping",
        "pad.stiffness_n_per_m" => "pad_stiffness_kn_per_mm",
        f if f.starts_with("pad.damping") => "pad_damping",
        "ballast.stiffness_n_per_m" => "ballast_stiffness_kn_per_mm",
        f if f.starts_with("ballast.damping") => "ballast_damping",
        "sleeper_mass_kg" => "sleeper_mass_kg",
        "sleeper_spacing_m" => "sleeper_spacing_mm",
        _ => "custom_track",
    };
    field.into()
}

impl CustomTrackInput {
    /// Reads a JS object; errors name the field at fault.
    pub fn from_js(value: JsValue) -> Result<Self, InputError> {
        let de = serde_wasm_bindgen::Deserializer::from(value);
        serde_path_to_error::deserialize(de).map_err(|e| {
            let path = e.path().to_string();
            InputError {
                field: if path == "." || path.is_empty() {
                    "custom_track".into()
                } else {
                    path
                },
                message: e.into_inner().to_string(),
            }
        })
    }

    /// The parameters of a track definition, in interface units.
    pub fn of(track: &Track) -> Self {
        let r = &track.rail;
        let spring = |s: &crate::track::Spring| match s.damping {
            SpringDamping::LossFactor(eta) => SpringDampingInput::LossFactor(eta),
            SpringDamping::ViscousNSPerM(c) => SpringDampingInput::ViscousKnSPerM(n_to_kn(c)),
        };
        Self {
            base: track.id.clone(),
            rail_bending_stiffness_mn_m2: r.youngs_modulus_pa * r.second_moment_m4 * 1e-6,
            rail_mass_kg_per_m: r.density_kg_per_m3 * r.area_m2,
            rail_damping: match r.damping {
                RailDamping::LossFactor(eta) => RailDampingInput::LossFactor(eta),
                RailDamping::StiffnessProportionalS(b) => {
                    RailDampingInput::StiffnessProportionalUs(b * 1e6)
                }
            },
            // kN/mm = 1e6 N/m.
            pad_stiffness_kn_per_mm: track.pad.stiffness_n_per_m * 1e-6,
            pad_damping: spring(&track.pad),
            sleeper_mass_kg: track.sleeper_mass_kg,
            ballast_stiffness_kn_per_mm: track.ballast.stiffness_n_per_m * 1e-6,
            ballast_damping: spring(&track.ballast),
            sleeper_spacing_mm: m_to_mm(track.sleeper_spacing_m),
        }
    }

    /// The core's track definition, validated; errors name the interface field.
    pub fn to_track(&self) -> Result<Track, InputError> {
        let base = Track::standard(&self.base).map_err(|e| InputError::new("base", e))?;
        let r = &base.rail;
        let spring = |k_kn_per_mm: f64, d: SpringDampingInput| crate::track::Spring {
            stiffness_n_per_m: k_kn_per_mm * 1e6,
            damping: match d {
                SpringDampingInput::LossFactor(eta) => SpringDamping::LossFactor(eta),
                SpringDampingInput::ViscousKnSPerM(c) => SpringDamping::ViscousNSPerM(kn_to_n(c)),
            },
        };
        let track = Track {
            id: "custom".into(),
            name: format!("Custom track (edited from {})", base.id),
            source: format!(
                "Edited in the wheelrail browser calculator from {}: EI = {} MN·m², m = {} kg/m \
                 (E, ν, κ, ρ of {}), pad {} kN/mm, sleeper {} kg, ballast {} kN/mm, L = {} mm.",
                base.id,
                self.rail_bending_stiffness_mn_m2,
                self.rail_mass_kg_per_m,
                r.name,
                self.pad_stiffness_kn_per_mm,
                self.sleeper_mass_kg,
                self.ballast_stiffness_kn_per_mm,
                self.sleeper_spacing_mm
            ),
            rail: crate::track::Rail {
                second_moment_m4: self.rail_bending_stiffness_mn_m2 * 1e6 / r.youngs_modulus_pa,
                area_m2: self.rail_mass_kg_per_m / r.density_kg_per_m3,
                damping: match self.rail_damping {
                    RailDampingInput::LossFactor(eta) => RailDamping::LossFactor(eta),
                    RailDampingInput::StiffnessProportionalUs(b) => {
                        RailDamping::StiffnessProportionalS(b * 1e-6)
                    }
                },
                ..r.clone()
            },
            pad: spring(self.pad_stiffness_kn_per_mm, self.pad_damping),
            sleeper_mass_kg: self.sleeper_mass_kg,
            ballast: spring(self.ballast_stiffness_kn_per_mm, self.ballast_damping),
            sleeper_spacing_m: mm_to_m(self.sleeper_spacing_mm),
            ..base
        };
        track.validate().map_err(|e| {
            let field = track_field(&e);
            let message = match self.value_of(&field) {
                Some(v) => format!("{v} is invalid ({e})"),
                None => e.to_string(),
            };
            InputError { field, message }
        })?;
        Ok(track)
    }

    /// The value entered in interface field `field`, if it is a number field.
    fn value_of(&self, field: &str) -> Option<f64> {
        let damping = |d: SpringDampingInput| match d {
            SpringDampingInput::LossFactor(v) | SpringDampingInput::ViscousKnSPerM(v) => v,
        };
        Some(match field {
            "rail_bending_stiffness_mn_m2" => self.rail_bending_stiffness_mn_m2,
            "rail_mass_kg_per_m" => self.rail_mass_kg_per_m,
            "rail_damping" => match self.rail_damping {
                RailDampingInput::LossFactor(v) | RailDampingInput::StiffnessProportionalUs(v) => v,
            },
            "pad_stiffness_kn_per_mm" => self.pad_stiffness_kn_per_mm,
            "pad_damping" => damping(self.pad_damping),
            "sleeper_mass_kg" => self.sleeper_mass_kg,
            "ballast_stiffness_kn_per_mm" => self.ballast_stiffness_kn_per_mm,
            "ballast_damping" => damping(self.ballast_damping),
            "sleeper_spacing_mm" => self.sleeper_spacing_mm,
            _ => return None,
        })
    }

    /// Computes the receptances and fits them (the core's
    /// [`crate::coefficients::generate`], vector fitting with automatic
    /// order from [`CUSTOM_MIN_ORDER`]).
    pub fn fit(&self, options: CustomFitOptions) -> Result<CoefficientSet, InputError> {
        let track = self.to_track()?;
        let defaults = GenerateOptions::default();
        let mut fit = defaults.fit.clone();
        if let OrderSelection::Auto { min_order, .. } = &mut fit.order {
            // A discretely supported track has at least three resonances
            // (track on ballast, rail on pads, pinned–pinned): three pole
            // pairs, so lower orders are not tried (it saves the worker
            // their fits; the core's search no longer stops on their
            // plateau either: 10.5 dB at orders 2–6 for a 120 kN/mm pad,
            // 0.57 dB at 14, tests/coefficients.rs).
            *min_order = (*min_order).max(CUSTOM_MIN_ORDER);
        }
        let opts = GenerateOptions {
            fit,
            sections: options.sections,
            fmax_hz: options.fmax_hz.unwrap_or(defaults.fmax_hz),
        };
        generate(&track, &opts).map_err(|e| {
            let field = match &e {
                CoefficientError::Track(t) => track_field(t),
                CoefficientError::Invalid { field, .. } => format!("fit_options.{field}"),
                _ => "custom_track".into(),
            };
            InputError::new(&field, e)
        })
    }
}

/// The parameters of the standard track `id` in interface units (see
/// [`CustomTrackInput`]), to start editing from.
#[wasm_bindgen(js_name = customTrackParameters)]
pub fn custom_track_parameters(id: &str) -> Result<JsValue, JsValue> {
    let track = Track::standard(id).map_err(|e| InputError::new("base", e))?;
    to_js(&CustomTrackInput::of(&track))
}

/// The worst fit errors of a coefficient set, for the page to show.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FitSummary {
    /// Model order (states of the track ODE).
    pub order: usize,
    /// Sections fitted over half a bay.
    pub sections: usize,
    /// Frequency lines fitted.
    pub frequency_lines: usize,
    /// `"Converged"` or `"IterationLimit"`.
    pub status: String,
    /// Worst section's largest magnitude error at or above 100 Hz, dB.
    pub worst_mag_max_db_above_100_hz: f64,
    /// Worst section's largest magnitude error below 100 Hz, dB.
    pub worst_mag_max_db_below_100_hz: f64,
    /// Worst section's RMS phase error over all lines, degrees.
    pub worst_phase_rms_deg: f64,
}

impl FitSummary {
    /// The worst figures over the set's sections.
    pub fn of(set: &CoefficientSet) -> Self {
        let worst = |f: &dyn Fn(&crate::fit::metrics::SectionErrors) -> f64| {
            set.errors.iter().map(f).fold(0.0_f64, f64::max)
        };
        let band_max = |above: bool| {
            move |e: &crate::fit::metrics::SectionErrors| {
                e.bands
                    .iter()
                    .filter(|b| (b.f_lo_hz >= 100.0) == above)
                    .filter_map(|b| b.stats.as_ref().map(|s| s.mag_max_db))
                    .fold(0.0_f64, f64::max)
            }
        };
        Self {
            order: set.order,
            sections: set.sections_x_m.len(),
            frequency_lines: set.frequency_lines,
            status: format!("{:?}", set.status),
            worst_mag_max_db_above_100_hz: worst(&band_max(true)),
            worst_mag_max_db_below_100_hz: worst(&band_max(false)),
            worst_phase_rms_deg: worst(&|e| e.overall.as_ref().map_or(0.0, |o| o.phase_rms_deg)),
        }
    }
}

/// Fits a custom track (`parameters` as [`CustomTrackInput`], `options` as
/// [`CustomFitOptions`] or undefined) and returns `{ coefficient_set_json,
/// summary }`: the set's JSON text (for `new Calculator(...)`) and its worst
/// fit errors ([`FitSummary`]). Throws naming the field (e.g.
/// `"pad_stiffness_kn_per_mm"`). Takes seconds: call it from a Web Worker.
#[wasm_bindgen(js_name = fitCustomTrack)]
pub fn fit_custom_track(parameters: JsValue, options: JsValue) -> Result<JsValue, JsValue> {
    let input = CustomTrackInput::from_js(parameters)?;
    let options: CustomFitOptions = if options.is_undefined() || options.is_null() {
        CustomFitOptions::default()
    } else {
        serde_path_to_error::deserialize(serde_wasm_bindgen::Deserializer::from(options)).map_err(
            |e| InputError {
                field: format!("fit_options.{}", e.path()),
                message: e.into_inner().to_string(),
            },
        )?
    };
    let set = input.fit(options)?;
    #[derive(Serialize)]
    struct Out {
        coefficient_set_json: String,
        summary: FitSummary,
    }
    to_js(&Out {
        summary: FitSummary::of(&set),
        coefficient_set_json: set.to_json(),
    })
}

// ---------------------------------------------------------------------------
// Weld assessment (issue #8): thin conversions over `crate::assess`.
// ---------------------------------------------------------------------------

/// Interface field of an assessment error.
fn assess_error(e: &assess::AssessError) -> InputError {
    use assess::AssessError as E;
    let field = match e {
        E::InvalidParameter { field, .. } if field == "speed_kmh" => "speed_kmh".to_string(),
        E::InvalidParameter { field, .. } => format!("assessment.{field}"),
        E::SpeedNotCovered { .. } => "speed_kmh".into(),
        E::Simulation(s) => sim_field(s).into(),
        _ => "weld".into(),
    };
    InputError::new(&field, e)
}

/// Reads `{ bands, gradient_limits }` (null or undefined: the shipped
/// criteria) and validates both; errors name the field path under
/// `criteria.`.
fn criteria_from_js(value: JsValue) -> Result<assess::Criteria, InputError> {
    if value.is_null() || value.is_undefined() {
        return assess::Criteria::shipped().map_err(|e| InputError::new("criteria", e));
    }
    let de = serde_wasm_bindgen::Deserializer::from(value);
    let c: assess::Criteria = serde_path_to_error::deserialize(de).map_err(|e| {
        let path = e.path().to_string();
        let message = e.into_inner().to_string();
        let message = message
            .strip_prefix("Error: ")
            .unwrap_or(&message)
            .to_string();
        // The documents validate as they are read (the core's try_from): the
        // core's message then starts with the field inside the document.
        let inner = message
            .split_whitespace()
            .next()
            .filter(|t| {
                t.chars()
                    .all(|c| c.is_ascii_lowercase() || "_[].0123456789".contains(c))
                    && t.starts_with(|c: char| c.is_ascii_lowercase())
            })
            .filter(|_| path == "bands" || path == "gradient_limits");
        InputError {
            field: match inner {
                Some(f) => format!("criteria.{path}.{f}"),
                None => format!("criteria.{path}"),
            },
            message,
        }
    })?;
    let field_of = |doc: &str, e: &assess::AssessError| {
        use assess::AssessError as E;
        let f = match e {
            E::InvalidParameter { field, .. }
            | E::Empty { field, .. }
            | E::SpeedRangeNotContiguous { field, .. }
            | E::SpeedsNotIncreasing { field, .. }
            | E::OpenRangeNotLast { field } => field.clone(),
            _ => String::new(),
        };
        let field = if f.is_empty() {
            format!("criteria.{doc}")
        } else {
            format!("criteria.{doc}.{f}")
        };
        InputError::new(&field, e)
    };
    c.bands.validate().map_err(|e| field_of("bands", &e))?;
    c.gradient_limits
        .validate()
        .map_err(|e| field_of("gradient_limits", &e))?;
    Ok(c)
}

/// The shipped acceptance criteria `{ bands, gradient_limits }` (tolerance
/// bands on a 1 m straightedge by speed range, gradient-index limits against
/// speed), each with its named `source`, as a plain object to edit.
#[wasm_bindgen(js_name = shippedCriteria)]
pub fn shipped_criteria() -> Result<JsValue, JsValue> {
    let c = assess::Criteria::shipped().map_err(|e| InputError::new("criteria", e))?;
    to_js(&c)
}

#[wasm_bindgen]
impl Calculator {
    /// The worst case over the bay: the core's [`assess::bay_sweep`] with
    /// the weld's deepest point at `positions` (≥ 9) fractions of the
    /// sleeper spacing, at `inputs.speed_kmh`, with the vehicle and the
    /// contact filter of `inputs` (the weld position, flat and run length of
    /// `inputs` do not apply). Returns the core's `BaySweep` as a plain
    /// object (forces in kN).
    #[wasm_bindgen(js_name = baySweep)]
    pub fn bay_sweep(&mut self, inputs: JsValue, positions: u32) -> Result<JsValue, JsValue> {
        let inputs = CalculatorInputs::from_js(inputs)?;
        let profile = inputs
            .profile()?
            .ok_or_else(|| InputError::new("weld", "no weld profile: nothing to sweep"))?;
        let run = inputs.to_run(self.core.bay_m())?;
        let options = assess::BaySweepOptions {
            speed_kmh: inputs.speed_kmh,
            positions: positions as usize,
            vehicle: run.vehicle,
            filter: match inputs.wheel_filter() {
                WheelFilter::MovingAverage { length_mm } if length_mm > 0.0 => {
                    assess::DynamicFilter::MovingAverage { length_mm }
                }
                WheelFilter::MovingAverage { .. } => assess::DynamicFilter::None,
                WheelFilter::RollingCircle { radius_mm } => {
                    assess::DynamicFilter::RollingCircle { radius_mm }
                }
            },
            ..Default::default()
        };
        let track = self.core.track(inputs.track_path)?;
        let sweep = assess::bay_sweep(track, &profile, &options).map_err(|e| {
            let e = assess_error(&e);
            if e.field == "assessment.positions" {
                InputError {
                    field: "positions".into(),
                    ..e
                }
            } else {
                e
            }
        })?;
        to_js(&sweep)
    }
}

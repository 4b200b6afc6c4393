//! Charts drawn with [plotters] on any backend: an HTML canvas in the browser
//! (see `wasm.rs`), SVG natively (CLI, tests).
//!
//! The chart functions take plain data and a pixel ratio and hold no physics of
//! their own beyond what a placeholder needs. Sizes (fonts, margins, strokes) are
//! given in CSS pixels and multiplied by the pixel ratio, so a canvas whose backing
//! store is sized by `devicePixelRatio` draws sharp lines and readable labels.
//!
//! # Example
//!
//! ```
//! use plotters::prelude::SVGBackend;
//! use wheelrail::contact::Contact;
//! use wheelrail::plot::{HertzCurve, draw_hertz_chart};
//!
//! // Compression from 0 to 0.2 mm with the paper's C_H = 93.7 GN/m^1.5.
//! let curve = HertzCurve::new(&Contact::paper(), 0.2, 101)?;
//! // f = C_H·δ^{3/2}: 93.7e9 N/m^1.5 · (2e-4 m)^1.5 ≈ 265.0 kN.
//! assert!((curve.force_kn.last().unwrap() - 265.02).abs() < 0.01);
//!
//! let mut svg = String::new();
//! draw_hertz_chart(SVGBackend::with_string(&mut svg, (640, 400)), &curve, 1.0)?;
//! assert!(svg.contains("Contact force f (kN)"));
//! # Ok::<(), wheelrail::plot::PlotError>(())
//! ```
//!
//! One file each: the line chart ([`line`]: force, displacement, profile,
//! sweep — its presets, which take a run's outcome, are the scenario's
//! [`crate::scenario::view`]), the receptance chart ([`receptance`]), the
//! Hertzian curve ([`hertz`]), the axes and legend they share ([`axis`]) and
//! the backend adapter ([`backend`]). Numbers are written by
//! [`crate::format`].

mod axis;
mod backend;
mod hertz;
mod line;
mod receptance;

pub use backend::{AnyBackend, AnyBackendError};
pub use hertz::{HertzCurve, draw_hertz_chart};
pub use line::{
    ChartMapping, Line, LineChart, Markers, OVERLAY_COLORS, Overlay, PEAK_COLOR, PeakMark,
    SUPPORT_COLOR, SUPPORT_LEGEND, SupportMark, decimate_indices, draw_line_chart, sleepers_m,
};
pub use receptance::{MagnitudeLine, ReceptanceChart, draw_receptance_chart};

use crate::contact::ContactError;
use plotters::prelude::DrawingAreaErrorKind;

/// Most samples a curve may hold; more would not show on any screen.
pub const MAX_SAMPLES: usize = 100_000;

/// Smallest backing store (in device pixels, per side) a chart is drawn into.
pub const MIN_CHART_PX: u32 = 120;

/// Accepted range of the pixel ratio (CSS px → device px).
pub const PIXEL_RATIO_RANGE: std::ops::RangeInclusive<f64> = 0.25..=8.0;

/// Why a chart could not be computed or drawn.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlotError {
    /// An invalid contact law (e.g. C_H ≤ 0).
    #[error(transparent)]
    Contact(#[from] ContactError),
    /// The compression range must be a finite positive number (mm).
    #[error("maximum compression must be finite and > 0 mm, got {0}")]
    InvalidCompression(f64),
    /// A curve needs at least two samples and at most [`MAX_SAMPLES`].
    #[error("number of samples must be between 2 and {max}, got {found}")]
    SampleCount { found: usize, max: usize },
    /// The pixel ratio is outside [`PIXEL_RATIO_RANGE`].
    #[error("pixel ratio must be finite and between 0.25 and 8, got {0}")]
    InvalidPixelRatio(f64),
    /// The drawing area is smaller than [`MIN_CHART_PX`] on a side.
    #[error("drawing area of {width}×{height} px is too small (need at least {min}×{min} px)")]
    TooSmall { width: u32, height: u32, min: u32 },
    /// A series holds a NaN or infinite value.
    #[error("cannot draw: {0} has a non-finite value")]
    NonFinite(String),
    /// A series' x and y differ in length.
    #[error("cannot draw: {series} has {x_len} x values but {y_len} y values")]
    LengthMismatch {
        series: String,
        x_len: usize,
        y_len: usize,
    },
    /// A fixed axis range that is not finite and increasing.
    #[error("cannot draw: axis range [{lo}, {hi}] must be finite with lo < hi")]
    InvalidRange { lo: f64, hi: f64 },
    /// Nothing to draw.
    #[error("cannot draw: no data")]
    Empty,
    /// The backend failed while drawing.
    #[error("drawing failed: {0}")]
    Draw(String),
}

/// Checks a pixel ratio against [`PIXEL_RATIO_RANGE`].
fn check_pixel_ratio(pixel_ratio: f64) -> Result<f64, PlotError> {
    if pixel_ratio.is_finite() && PIXEL_RATIO_RANGE.contains(&pixel_ratio) {
        Ok(pixel_ratio)
    } else {
        Err(PlotError::InvalidPixelRatio(pixel_ratio))
    }
}

fn draw_err<E: std::error::Error + Send + Sync>(e: DrawingAreaErrorKind<E>) -> PlotError {
    PlotError::Draw(e.to_string())
}

/// Colours of the charts (matplotlib's "tab10" blue, orange, green, red, grey).
pub mod colors {
    use plotters::style::RGBColor;
    /// Main curve (force, rail, raw profile).
    pub const BLUE: RGBColor = RGBColor(31, 119, 180);
    /// Second curve (wheel, filtered profile).
    pub const ORANGE: RGBColor = RGBColor(255, 127, 14);
    /// Third curve (rail surface y + r).
    pub const GREEN: RGBColor = RGBColor(44, 160, 44);
    /// Reference lines (static load).
    pub const RED: RGBColor = RGBColor(214, 39, 40);
    /// Sleeper marks.
    pub const GREY: RGBColor = RGBColor(127, 127, 127);
}

/// The text of every `<text>` element, trimmed.
#[cfg(test)]
pub(crate) fn svg_texts(svg: &str) -> Vec<&str> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| Some(t.split_once('>')?.1.split_once("</text>")?.0.trim()))
        .collect()
}

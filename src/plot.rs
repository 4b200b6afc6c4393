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

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::contact::{Contact, ContactError};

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

/// Samples of the Hertzian contact law f = C_H·δ^{3/2} (paper, Eq. 7, from
/// [`Contact::force_n`]) for compressions 0 ≤ δ ≤ δ_max, in interface units.
#[derive(Debug, Clone, PartialEq)]
pub struct HertzCurve {
    /// Hertz constant C_H in GN/m^1.5.
    pub c_h_gn: f64,
    /// Compression δ in mm, evenly spaced from 0 to the maximum.
    pub delta_mm: Vec<f64>,
    /// Contact force f in kN at each `delta_mm`.
    pub force_kn: Vec<f64>,
}

impl HertzCurve {
    /// Samples `contact`'s force at `samples` evenly spaced δ from 0 to
    /// `delta_max_mm` (mm); forces come out in kN.
    pub fn new(contact: &Contact, delta_max_mm: f64, samples: usize) -> Result<Self, PlotError> {
        if !(delta_max_mm.is_finite() && delta_max_mm > 0.0) {
            return Err(PlotError::InvalidCompression(delta_max_mm));
        }
        if !(2..=MAX_SAMPLES).contains(&samples) {
            return Err(PlotError::SampleCount {
                found: samples,
                max: MAX_SAMPLES,
            });
        }
        let step = delta_max_mm / (samples - 1) as f64;
        let delta_mm: Vec<f64> = (0..samples).map(|i| i as f64 * step).collect();
        // mm → m in, N → kN out.
        let force_kn = delta_mm
            .iter()
            .map(|&d| contact.force_n(d * 1e-3) * 1e-3)
            .collect();
        Ok(Self {
            c_h_gn: contact.c_h_gn_per_m15(),
            delta_mm,
            force_kn,
        })
    }
}

/// Checks a pixel ratio against [`PIXEL_RATIO_RANGE`].
fn check_pixel_ratio(pixel_ratio: f64) -> Result<f64, PlotError> {
    if pixel_ratio.is_finite() && PIXEL_RATIO_RANGE.contains(&pixel_ratio) {
        Ok(pixel_ratio)
    } else {
        Err(PlotError::InvalidPixelRatio(pixel_ratio))
    }
}

/// A number with at most 4 decimals and no trailing zeros (93.70000000000001 → 93.7).
fn short(x: f64) -> String {
    let s = format!("{x:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
}

fn draw_err<E: std::error::Error + Send + Sync>(e: DrawingAreaErrorKind<E>) -> PlotError {
    PlotError::Draw(e.to_string())
}

/// Draws `curve` as a line chart, compression δ (mm) against contact force f (kN),
/// onto `backend`, whose size is in device pixels; `pixel_ratio` is device pixels
/// per CSS pixel (the browser's `devicePixelRatio`).
pub fn draw_hertz_chart<DB: DrawingBackend>(
    backend: DB,
    curve: &HertzCurve,
    pixel_ratio: f64,
) -> Result<(), PlotError> {
    let pr = check_pixel_ratio(pixel_ratio)?;
    let (width, height) = backend.get_size();
    if width < MIN_CHART_PX || height < MIN_CHART_PX {
        return Err(PlotError::TooSmall {
            width,
            height,
            min: MIN_CHART_PX,
        });
    }
    // CSS px → device px, for margins and strokes (integers in plotters) and fonts.
    let px = |css: f64| (css * pr).round().max(1.0) as u32;
    let font = |css: f64| (FontFamily::SansSerif, css * pr);

    let x_max = curve.delta_mm.iter().copied().fold(0.0, f64::max);
    let y_max = curve.force_kn.iter().copied().fold(0.0, f64::max);
    if !(x_max > 0.0 && y_max > 0.0) {
        return Err(PlotError::InvalidCompression(x_max));
    }

    let root = backend.into_drawing_area();
    root.fill(&WHITE).map_err(draw_err)?;
    let caption = format!(
        "Hertzian contact, Eq. (7): f = C_H·δ^1.5 with C_H = {} GN/m^1.5",
        short(curve.c_h_gn)
    );
    let mut chart = ChartBuilder::on(&root)
        .caption(caption, font(19.0))
        .margin(px(12.0))
        // Room for the last x tick label, centred on the right edge.
        .margin_right(px(28.0))
        .x_label_area_size(px(54.0))
        .y_label_area_size(px(70.0))
        .build_cartesian_2d(0.0..x_max, 0.0..y_max * 1.05)
        .map_err(draw_err)?;
    chart
        .configure_mesh()
        .x_desc("Contact compression δ (mm)")
        .y_desc("Contact force f (kN)")
        .label_style(font(15.0))
        .axis_desc_style(font(17.0))
        .axis_style(BLACK.stroke_width(px(1.0)))
        .bold_line_style(RGBColor(200, 200, 200).stroke_width(px(1.0)))
        .light_line_style(RGBColor(235, 235, 235).stroke_width(px(1.0)))
        .set_all_tick_mark_size(px(5.0))
        .x_label_formatter(&|v| format!("{v:.2}"))
        .y_label_formatter(&|v| format!("{v:.0}"))
        .draw()
        .map_err(draw_err)?;
    chart
        .draw_series(LineSeries::new(
            curve
                .delta_mm
                .iter()
                .copied()
                .zip(curve.force_kn.iter().copied()),
            RGBColor(31, 119, 180).stroke_width(px(2.5)),
        ))
        .map_err(draw_err)?;
    root.present().map_err(draw_err)?;
    Ok(())
}

/// The pixel ↔ data mapping of a drawn chart's plotting area, for
/// interactive pages (e.g. dragging a profile point: pointer y → r).
///
/// Pixels are in the backend's units (device pixels on a canvas), measured
/// from the top-left corner; data values are the displayed quantity (for an
/// axis drawn positive-down, `y_top` < `y_bottom`). Both directions are
/// linear.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChartMapping {
    /// Left edge of the plotting area, px.
    pub left_px: f64,
    /// Right edge of the plotting area, px.
    pub right_px: f64,
    /// Top edge of the plotting area, px.
    pub top_px: f64,
    /// Bottom edge of the plotting area, px.
    pub bottom_px: f64,
    /// Data x at the left edge.
    pub x_left: f64,
    /// Data x at the right edge.
    pub x_right: f64,
    /// Data y at the top edge.
    pub y_top: f64,
    /// Data y at the bottom edge.
    pub y_bottom: f64,
}

impl ChartMapping {
    /// Data x at horizontal pixel `px`.
    pub fn x_of_px(&self, px: f64) -> f64 {
        self.x_left
            + (px - self.left_px) / (self.right_px - self.left_px) * (self.x_right - self.x_left)
    }

    /// Data y at vertical pixel `px`.
    pub fn y_of_px(&self, px: f64) -> f64 {
        self.y_top
            + (px - self.top_px) / (self.bottom_px - self.top_px) * (self.y_bottom - self.y_top)
    }

    /// Horizontal pixel of data x.
    pub fn px_of_x(&self, x: f64) -> f64 {
        self.left_px
            + (x - self.x_left) / (self.x_right - self.x_left) * (self.right_px - self.left_px)
    }

    /// Vertical pixel of data y.
    pub fn px_of_y(&self, y: f64) -> f64 {
        self.top_px
            + (y - self.y_top) / (self.y_bottom - self.y_top) * (self.bottom_px - self.top_px)
    }
}

/// One curve of a [`LineChart`].
#[derive(Debug, Clone, PartialEq)]
pub struct Line<'a> {
    /// Legend text.
    pub label: &'a str,
    /// Abscissae (chart x units).
    pub x: &'a [f64],
    /// Ordinates (chart y units, the displayed quantity).
    pub y: &'a [f64],
    /// Colour.
    pub color: RGBColor,
    /// Stroke width, CSS px.
    pub width_css: f64,
    /// Dashed instead of solid.
    pub dashed: bool,
}

/// Sample markers of a [`LineChart`] (the editable points of a profile).
#[derive(Debug, Clone, PartialEq)]
pub struct Markers<'a> {
    /// Abscissae.
    pub x: &'a [f64],
    /// Ordinates.
    pub y: &'a [f64],
    /// Colour.
    pub color: RGBColor,
    /// Radius, CSS px.
    pub radius_css: f64,
    /// A marker drawn larger and ringed (the one being dragged).
    pub highlight: Option<usize>,
}

/// A generic x–y line chart: the building block of the force, displacement
/// and profile charts. Pure data; drawn by [`draw_line_chart`].
#[derive(Debug, Clone, PartialEq)]
pub struct LineChart<'a> {
    /// Title above the chart.
    pub caption: String,
    /// x-axis title, with its unit.
    pub x_desc: &'a str,
    /// y-axis title, with its unit and sign convention.
    pub y_desc: &'a str,
    /// Draw y positive downward (the paper's displacement axes).
    pub y_down: bool,
    /// The curves.
    pub lines: Vec<Line<'a>>,
    /// Optional sample markers.
    pub markers: Option<Markers<'a>>,
    /// Horizontal reference lines (y, legend text), e.g. the static load.
    pub h_refs: Vec<(f64, String)>,
    /// Vertical marks at these x (e.g. sleepers), labelled `v_mark_label`
    /// at the top of the plotting area.
    pub v_marks: Vec<f64>,
    /// Label of each vertical mark (the paper's "S" for a sleeper).
    pub v_mark_label: &'a str,
    /// Include y = 0 in the range.
    pub include_zero: bool,
    /// A fixed y range (lo < hi, displayed units) instead of the data's
    /// padded extent; e.g. held while a point is dragged, so the pixel
    /// mapping does not move under the pointer.
    pub y_range: Option<(f64, f64)>,
    /// The largest value marked (e.g. the maximum force), or none.
    pub peak: Option<PeakMark>,
}

/// A pinned run drawn over a chart to compare: a thin line in the pin's
/// colour ([`OVERLAY_COLORS`], by position), listed in the legend.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Overlay {
    /// Legend text (what differs from the run on screen).
    pub label: String,
    /// Abscissae (chart x units).
    pub x: Vec<f64>,
    /// Ordinates (chart y units).
    pub y: Vec<f64>,
}

/// Colours of pinned runs, in order (tab10 purple, brown, pink, olive).
pub const OVERLAY_COLORS: [RGBColor; 4] = [
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(188, 189, 34),
];

impl<'a> LineChart<'a> {
    /// The chart with `overlays` drawn over its own curves, thin, each in
    /// its [`OVERLAY_COLORS`] colour.
    pub fn with_overlays(mut self, overlays: &'a [Overlay]) -> Self {
        self.lines
            .extend(overlays.iter().enumerate().map(|(k, o)| Line {
                label: &o.label,
                x: &o.x,
                y: &o.y,
                color: OVERLAY_COLORS[k % OVERLAY_COLORS.len()],
                width_css: 1.3,
                dashed: false,
            }));
        self
    }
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

/// Decimals for tick labels over a span of `span` with ~5 ticks.
fn tick_decimals(span: f64) -> usize {
    if !(span.is_finite() && span > 0.0) {
        return 2;
    }
    (-(span / 5.0).log10()).ceil().clamp(0.0, 5.0) as usize
}

/// Finite (lo, hi) of all values, or an error naming the series.
fn extent<'b>(parts: impl Iterator<Item = (&'b str, &'b [f64])>) -> Result<(f64, f64), PlotError> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (name, v) in parts {
        for &x in v {
            if !x.is_finite() {
                return Err(PlotError::NonFinite(name.to_string()));
            }
            lo = lo.min(x);
            hi = hi.max(x);
        }
    }
    if lo > hi {
        return Err(PlotError::Empty);
    }
    Ok((lo, hi))
}

/// Pads a range by 6 % each side; widens a degenerate one.
fn padded(lo: f64, hi: f64) -> (f64, f64) {
    let span = hi - lo;
    let pad = if span > 0.0 {
        0.06 * span
    } else {
        (0.05 * lo.abs()).max(1e-3)
    };
    (lo - pad, hi + pad)
}

/// The largest mark of a [`LineChart`] (the maximum force): a downward
/// triangle just above the point, so it points at the peak without
/// covering it, in its own colour (not the static load's).
#[derive(Debug, Clone, PartialEq)]
pub struct PeakMark {
    /// Where the peak is (chart units).
    pub x: f64,
    /// Its value (chart units, the displayed quantity).
    pub y: f64,
    /// Legend text.
    pub label: String,
}

/// Colour of the peak mark: near-black, apart from every curve and the red static load.
pub const PEAK_COLOR: RGBColor = RGBColor(40, 40, 40);

/// How a legend entry is drawn.
enum Swatch {
    Line(ShapeStyle, bool),
    Triangle,
}

/// Indices of the samples to draw so that every pixel column of a curve
/// keeps its first, lowest, highest and last sample (in their order): the
/// deepest point and the peak are never lost, and at most 4 points per
/// column are drawn. `columns` pixel columns span x from `x_lo` to `x_hi`.
pub fn decimate_indices(x: &[f64], y: &[f64], x_lo: f64, x_hi: f64, columns: usize) -> Vec<usize> {
    let n = x.len().min(y.len());
    let columns = columns.max(1);
    if n <= 4 * columns || x_hi.partial_cmp(&x_lo) != Some(std::cmp::Ordering::Greater) {
        return (0..n).collect();
    }
    let scale = columns as f64 / (x_hi - x_lo);
    let column = |i: usize| ((x[i] - x_lo) * scale).floor() as i64;
    let mut out = Vec::with_capacity(4 * columns + 4);
    let mut start = 0;
    while start < n {
        let c = column(start);
        let (mut lo, mut hi, mut end) = (start, start, start);
        while end + 1 < n && column(end + 1) == c {
            end += 1;
            if y[end] < y[lo] {
                lo = end;
            }
            if y[end] > y[hi] {
                hi = end;
            }
        }
        let (a, b) = if lo < hi { (lo, hi) } else { (hi, lo) };
        for i in [start, a, b, end] {
            if out.last() != Some(&i) {
                out.push(i);
            }
        }
        start = end + 1;
    }
    out
}

/// A chart's title and its legend, above the plotting area (a legend never
/// covers data): the entries flow in rows across the width. Returns the
/// area left for the plot.
fn header<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    caption: &str,
    entries: &[(&str, Swatch)],
    pr: f64,
    fs: f64,
) -> Result<DrawingArea<DB, plotters::coord::Shift>, PlotError> {
    let px = |css: f64| (css * pr).round().max(1.0) as i32;
    let (width, _) = root.dim_in_pixel();
    let width = width as i32;
    let cap_font = TextStyle::from((FontFamily::SansSerif, 15.0 * fs * pr).into_font());
    let leg_font = TextStyle::from((FontFamily::SansSerif, 12.0 * fs * pr).into_font());
    let mut y = px(4.0);
    if !caption.is_empty() {
        root.draw(&Text::new(
            caption.to_string(),
            (width / 2, y),
            cap_font.pos(Pos::new(HPos::Center, VPos::Top)),
        ))
        .map_err(draw_err)?;
        y += px(15.0 * fs) + px(5.0);
    }
    let (sw, gap, row_h) = (px(22.0), px(14.0), px(12.0 * fs) + px(5.0));
    let left = px(12.0);
    let mut x = left;
    let mut rows = 0;
    for (label, swatch) in entries.iter().filter(|e| !e.0.is_empty()) {
        let (tw, _) = root
            .estimate_text_size(label, &leg_font)
            .map_err(draw_err)?;
        let w = sw + px(5.0) + tw as i32;
        if rows == 0 || (x + w > width - left && x > left) {
            if rows > 0 {
                y += row_h;
            }
            rows += 1;
            x = left;
        }
        let cy = y + row_h / 2;
        match swatch {
            Swatch::Line(style, dashed) => {
                if *dashed {
                    let dash = px(5.0);
                    let mut s = x;
                    while s < x + sw {
                        root.draw(&PathElement::new(
                            [(s, cy), ((s + dash).min(x + sw), cy)],
                            *style,
                        ))
                        .map_err(draw_err)?;
                        s += 2 * dash - dash / 3;
                    }
                } else {
                    root.draw(&PathElement::new([(x, cy), (x + sw, cy)], *style))
                        .map_err(draw_err)?;
                }
            }
            Swatch::Triangle => {
                let h = px(5.0);
                root.draw(&Polygon::new(
                    vec![
                        (x + sw / 2, cy + h),
                        (x + sw / 2 - h, cy - h),
                        (x + sw / 2 + h, cy - h),
                    ],
                    PEAK_COLOR.filled(),
                ))
                .map_err(draw_err)?;
            }
        }
        root.draw(&Text::new(
            label.to_string(),
            (x + sw + px(5.0), cy),
            leg_font.clone().pos(Pos::new(HPos::Left, VPos::Center)),
        ))
        .map_err(draw_err)?;
        x += w + gap;
    }
    if rows > 0 {
        y += row_h;
    }
    Ok(root.split_vertically(y.max(1)).1)
}

/// Sizes of a chart drawn into `width`×`height` device px: a font scale
/// (smaller on a small area) and how many ticks each axis gets (fewer on a
/// small area, never an error).
fn layout(width: u32, height: u32, pr: f64) -> (f64, usize, usize) {
    let (w, h) = (f64::from(width) / pr, f64::from(height) / pr);
    let fs = if w < 560.0 || h < 240.0 { 0.85 } else { 1.0 };
    let x_ticks = ((w - 60.0) / 70.0).clamp(3.0, 10.0) as usize;
    let y_ticks = ((h - 110.0) / 32.0).clamp(2.0, 6.0) as usize;
    (fs, x_ticks, y_ticks)
}

/// Checks the pixel ratio and the backend's size; returns the ratio.
fn check_area<DB: DrawingBackend>(backend: &DB, pixel_ratio: f64) -> Result<f64, PlotError> {
    let pr = check_pixel_ratio(pixel_ratio)?;
    let (width, height) = backend.get_size();
    if width < MIN_CHART_PX || height < MIN_CHART_PX {
        return Err(PlotError::TooSmall {
            width,
            height,
            min: MIN_CHART_PX,
        });
    }
    Ok(pr)
}

/// Draws `chart` onto `backend` (size in device pixels; `pixel_ratio` device
/// px per CSS px) and returns the plotting area's mapping. Curves longer
/// than the plot is wide are drawn min/max per pixel column
/// ([`decimate_indices`]); the title and legend sit above the plot.
pub fn draw_line_chart<DB: DrawingBackend>(
    backend: DB,
    chart: &LineChart,
    pixel_ratio: f64,
) -> Result<ChartMapping, PlotError> {
    draw_line_chart_with_supports(backend, chart, pixel_ratio, &[])
}

/// A sleeper whose support differs from the track's (a voided sleeper, a
/// worn pad), marked on a chart in [`SUPPORT_COLOR`] with a short label.
#[derive(Debug, Clone, PartialEq)]
pub struct SupportMark {
    /// Where the sleeper is (chart x units).
    pub x: f64,
    /// Its short label at the top of the plot, e.g. "0 voided".
    pub label: String,
}

/// Colour of the deviating-support marks: a dark teal, apart from every
/// curve, the static load, the peak mark and the pinned runs.
pub const SUPPORT_COLOR: RGBColor = RGBColor(0, 128, 128);

/// Legend text of the deviating-support marks.
pub const SUPPORT_LEGEND: &str = "deviating support";

/// [`draw_line_chart`] with the deviating supports `supports` marked: a
/// solid vertical line in [`SUPPORT_COLOR`], labelled
/// under the sleeper's "S", and a legend entry.
pub fn draw_line_chart_with_supports<DB: DrawingBackend>(
    backend: DB,
    chart: &LineChart,
    pixel_ratio: f64,
    supports: &[SupportMark],
) -> Result<ChartMapping, PlotError> {
    let pr = check_area(&backend, pixel_ratio)?;
    let (width, height) = backend.get_size();
    for l in &chart.lines {
        if l.x.len() != l.y.len() {
            return Err(PlotError::LengthMismatch {
                series: l.label.to_string(),
                x_len: l.x.len(),
                y_len: l.y.len(),
            });
        }
    }
    if let Some(m) = &chart.markers
        && m.x.len() != m.y.len()
    {
        return Err(PlotError::LengthMismatch {
            series: "markers".into(),
            x_len: m.x.len(),
            y_len: m.y.len(),
        });
    }
    let (fs, x_ticks, y_ticks) = layout(width, height, pr);
    let px = |css: f64| (css * pr).round().max(1.0) as u32;
    let font = |css: f64| (FontFamily::SansSerif, css * fs * pr);
    let sign = if chart.y_down { -1.0 } else { 1.0 };

    let marker_parts = chart.markers.iter().flat_map(|m| [("markers", m.x)]);
    let (x_lo, x_hi) = extent(
        chart
            .lines
            .iter()
            .map(|l| (l.label, l.x))
            .chain(marker_parts),
    )?;
    let refs: Vec<f64> = chart.h_refs.iter().map(|r| r.0).collect();
    let zero = [0.0];
    let (y_lo, y_hi) = extent(
        chart
            .lines
            .iter()
            .map(|l| (l.label, l.y))
            .chain(chart.markers.iter().map(|m| ("markers", m.y)))
            .chain([("reference line", refs.as_slice())])
            .chain(chart.include_zero.then_some(("zero", zero.as_slice()))),
    )?;
    let (y_lo, y_hi) = match chart.y_range {
        Some((lo, hi)) if lo.is_finite() && hi.is_finite() && lo < hi => (lo, hi),
        Some((lo, hi)) => return Err(PlotError::InvalidRange { lo, hi }),
        None => {
            let (lo, hi) = padded(y_lo, y_hi);
            // Room above a peak for its mark.
            if chart.peak.is_some() && !chart.y_down {
                (lo, hi + 0.08 * (hi - lo))
            } else {
                (lo, hi)
            }
        }
    };
    let x_hi = if x_hi > x_lo { x_hi } else { x_lo + 1.0 };
    // Plotted coordinate: sign·y, so a positive-down axis is increasing upward.
    let (p_lo, p_hi) = if chart.y_down {
        (-y_hi, -y_lo)
    } else {
        (y_lo, y_hi)
    };
    let x_dec = tick_decimals((x_hi - x_lo) * 5.0 / x_ticks as f64);
    let y_dec = tick_decimals((y_hi - y_lo) * 5.0 / y_ticks as f64);

    let root = backend.into_drawing_area();
    root.fill(&WHITE).map_err(draw_err)?;
    let mut entries: Vec<(&str, Swatch)> = Vec::new();
    for (_, label) in &chart.h_refs {
        entries.push((label, Swatch::Line(colors::RED.stroke_width(px(1.5)), true)));
    }
    for l in &chart.lines {
        entries.push((
            l.label,
            Swatch::Line(l.color.stroke_width(px(l.width_css)), l.dashed),
        ));
    }
    if let Some(p) = &chart.peak {
        entries.push((&p.label, Swatch::Triangle));
    }
    let supports: Vec<&SupportMark> = supports
        .iter()
        .filter(|m| m.x.is_finite() && (x_lo..=x_hi).contains(&m.x))
        .collect();
    if !supports.is_empty() {
        entries.push((
            SUPPORT_LEGEND,
            Swatch::Line(SUPPORT_COLOR.stroke_width(px(2.5)), false),
        ));
    }
    let area = header(&root, &chart.caption, &entries, pr, fs)?;
    let mut ctx = ChartBuilder::on(&area)
        .margin(px(6.0))
        .margin_right(px(20.0))
        .x_label_area_size(px(44.0 * fs))
        .y_label_area_size(px(64.0 * fs))
        .build_cartesian_2d(x_lo..x_hi, p_lo..p_hi)
        .map_err(draw_err)?;
    ctx.configure_mesh()
        .x_desc(chart.x_desc)
        .y_desc(chart.y_desc)
        .label_style(font(13.0))
        .axis_desc_style(font(14.0))
        .axis_style(BLACK.stroke_width(px(1.0)))
        .bold_line_style(RGBColor(215, 215, 215).stroke_width(px(1.0)))
        .light_line_style(RGBColor(240, 240, 240).stroke_width(px(1.0)))
        .set_all_tick_mark_size(px(4.0))
        .x_labels(x_ticks)
        .y_labels(y_ticks)
        .x_label_formatter(&|v| format!("{v:.x_dec$}"))
        .y_label_formatter(&|v| {
            let s = format!("{:.y_dec$}", sign * v);
            if s.trim_start_matches('-')
                .chars()
                .all(|c| c == '0' || c == '.')
            {
                s.trim_start_matches('-').to_string()
            } else {
                s
            }
        })
        .draw()
        .map_err(draw_err)?;
    let columns = ctx.plotting_area().dim_in_pixel().0 as usize;

    // Sleeper marks: thin dashed verticals with their label at the top.
    for &x in chart.v_marks.iter().filter(|x| (x_lo..=x_hi).contains(*x)) {
        ctx.draw_series(DashedLineSeries::new(
            [(x, p_lo), (x, p_hi)],
            px(4.0),
            px(4.0),
            colors::GREY.stroke_width(px(1.0)),
        ))
        .map_err(draw_err)?;
        let (bx, by) = ctx.backend_coord(&(x, p_hi));
        root.draw(&Text::new(
            chart.v_mark_label.to_string(),
            (bx + px(3.0) as i32, by + px(2.0) as i32),
            font(12.0).into_font().color(&colors::GREY),
        ))
        .map_err(draw_err)?;
    }
    // Deviating supports: a solid line, labelled below the "S".
    for (k, m) in supports.iter().enumerate() {
        ctx.draw_series(LineSeries::new(
            [(m.x, p_lo), (m.x, p_hi)],
            SUPPORT_COLOR.stroke_width(px(2.5)),
        ))
        .map_err(draw_err)?;
        let (bx, by) = ctx.backend_coord(&(m.x, p_hi));
        // Neighbouring sleepers' labels on alternate rows, so that they do not overlap.
        let row = 16.0 + 14.0 * (k % 2) as f64;
        root.draw(&Text::new(
            m.label.clone(),
            (bx + px(4.0) as i32, by + px(row * fs) as i32),
            font(12.0).into_font().color(&SUPPORT_COLOR),
        ))
        .map_err(draw_err)?;
    }
    for (y, _) in &chart.h_refs {
        let p = sign * y;
        ctx.draw_series(DashedLineSeries::new(
            [(x_lo, p), (x_hi, p)],
            px(8.0),
            px(5.0),
            colors::RED.stroke_width(px(1.5)),
        ))
        .map_err(draw_err)?;
    }
    for l in &chart.lines {
        let style = l.color.stroke_width(px(l.width_css));
        let keep = decimate_indices(l.x, l.y, x_lo, x_hi, columns);
        let pts = keep.into_iter().map(|i| (l.x[i], sign * l.y[i]));
        if l.dashed {
            ctx.draw_series(DashedLineSeries::new(pts, px(6.0), px(4.0), style))
                .map_err(draw_err)?;
        } else {
            ctx.draw_series(LineSeries::new(pts, style))
                .map_err(draw_err)?;
        }
    }
    if let Some(m) = &chart.markers {
        let r = px(m.radius_css);
        let color = m.color;
        // More samples than columns: the kept extremes only (a dot per sample would be a smear).
        let keep = decimate_indices(m.x, m.y, x_lo, x_hi, columns / 4);
        ctx.draw_series(
            keep.into_iter()
                .map(|i| Circle::new((m.x[i], sign * m.y[i]), r, color.filled())),
        )
        .map_err(draw_err)?;
        if let Some(i) = m.highlight.filter(|&i| i < m.x.len()) {
            let at = (m.x[i], sign * m.y[i]);
            ctx.draw_series([
                Circle::new(at, 2 * r + px(2.0), BLACK.stroke_width(px(1.5))),
                Circle::new(at, r + px(1.0), color.filled()),
            ])
            .map_err(draw_err)?;
        }
    }
    if let Some(p) = &chart.peak {
        let (bx, by) = ctx.backend_coord(&(p.x, sign * p.y));
        let (gap, h) = (px(4.0) as i32, px(6.0) as i32);
        // Tip just off the point, on the side away from the curve's inside.
        let d = if chart.y_down { 1 } else { -1 };
        let tip = by + d * gap;
        root.draw(&Polygon::new(
            vec![
                (bx, tip),
                (bx - h, tip + d * 2 * h),
                (bx + h, tip + d * 2 * h),
            ],
            PEAK_COLOR.filled(),
        ))
        .map_err(draw_err)?;
    }

    let (l, t) = ctx.backend_coord(&(x_lo, p_hi));
    let (r, b) = ctx.backend_coord(&(x_hi, p_lo));
    root.present().map_err(draw_err)?;
    Ok(ChartMapping {
        left_px: f64::from(l),
        right_px: f64::from(r),
        top_px: f64::from(t),
        bottom_px: f64::from(b),
        x_left: x_lo,
        x_right: x_hi,
        y_top: sign * p_hi,
        y_bottom: sign * p_lo,
    })
}

/// The marks of a run's deviating sleepers: each at its position, labelled
/// with its relative sleeper and "voided" (the preset) or "changed".
pub fn support_marks(sleepers: &[crate::scenario::DeviatingSleeper]) -> Vec<SupportMark> {
    sleepers
        .iter()
        .map(|d| SupportMark {
            x: d.x_m,
            label: format!(
                "{}{} {}",
                if d.relative_sleeper > 0 { "+" } else { "" },
                d.relative_sleeper,
                if d.description.starts_with("voided") {
                    "voided"
                } else if d.description == "nominal" {
                    "nominal"
                } else {
                    "changed"
                }
            ),
        })
        .collect()
}

/// Sleeper positions k·L (m) inside [x_lo, x_hi].
pub fn sleepers_m(bay_m: f64, x_lo: f64, x_hi: f64) -> Vec<f64> {
    if !(bay_m > 0.0 && x_lo.is_finite() && x_hi.is_finite()) || (x_hi - x_lo) / bay_m > 10_000.0 {
        return Vec::new();
    }
    let first = (x_lo / bay_m).ceil() as i64;
    let last = (x_hi / bay_m).floor() as i64;
    (first..=last).map(|k| k as f64 * bay_m).collect()
}

/// The contact force chart: f (kN) against the contact position x (m),
/// with the static load W and the sleepers ("S") marked.
pub fn force_chart<'a>(
    x_m: &'a [f64],
    force_kn: &'a [f64],
    static_kn: f64,
    sleepers_m: Vec<f64>,
    caption: String,
) -> LineChart<'a> {
    LineChart {
        caption,
        x_desc: "Contact position along the track x (m); S = sleeper",
        y_desc: "Contact force f (kN)",
        y_down: false,
        lines: vec![Line {
            label: "contact force f",
            x: x_m,
            y: force_kn,
            color: colors::BLUE,
            width_css: 1.8,
            dashed: false,
        }],
        markers: None,
        h_refs: vec![(
            static_kn,
            format!("static load W = {} kN", short(static_kn)),
        )],
        v_marks: sleepers_m,
        v_mark_label: "S",
        include_zero: false,
        y_range: None,
        peak: None,
    }
}

/// The displacement chart: wheel x_w, rail y at the contact, and the rail
/// surface y + r (mm) against x (m), drawn positive downward as in the
/// paper (Figs. 12–14).
pub fn displacement_chart<'a>(
    x_m: &'a [f64],
    wheel_mm: &'a [f64],
    rail_mm: &'a [f64],
    rail_surface_mm: &'a [f64],
    sleepers_m: Vec<f64>,
) -> LineChart<'a> {
    LineChart {
        caption: "Displacements at the contact".into(),
        x_desc: "Contact position along the track x (m); S = sleeper",
        y_desc: "Displacement (mm), positive down",
        y_down: true,
        // The surface first, so the rail line is drawn over it where they
        // coincide (everywhere but at the irregularity).
        lines: vec![
            Line {
                label: "rail surface y + r",
                x: x_m,
                y: rail_surface_mm,
                color: colors::GREEN,
                width_css: 1.2,
                dashed: false,
            },
            Line {
                label: "rail y",
                x: x_m,
                y: rail_mm,
                color: colors::BLUE,
                width_css: 1.8,
                dashed: false,
            },
            Line {
                label: "wheel x_w",
                x: x_m,
                y: wheel_mm,
                color: colors::ORANGE,
                width_css: 1.8,
                dashed: true,
            },
        ],
        markers: None,
        h_refs: Vec::new(),
        v_marks: sleepers_m,
        v_mark_label: "S",
        include_zero: false,
        y_range: None,
        peak: None,
    }
}

/// The weld profile chart: the samples (editable markers and the raw line)
/// and the profile as the wheel sees it (chord removed, contact-filtered),
/// r in mm, dip positive and drawn downward, against the profile's own x (mm).
pub fn profile_chart<'a>(
    x_mm: &'a [f64],
    r_mm: &'a [f64],
    filtered_x_mm: &'a [f64],
    filtered_r_mm: &'a [f64],
    filter_label: &'a str,
    highlight: Option<usize>,
    y_range: Option<(f64, f64)>,
) -> LineChart<'a> {
    // Markers only where they can be told apart (and picked).
    let markers = Markers {
        x: x_mm,
        y: r_mm,
        color: colors::BLUE,
        radius_css: if x_mm.len() <= 300 { 2.5 } else { 1.2 },
        highlight,
    };
    LineChart {
        caption: "Weld profile and what the wheel sees of it".into(),
        x_desc: "Position along the profile (mm)",
        y_desc: "Dip r (mm), drawn down",
        y_down: true,
        lines: vec![
            Line {
                label: "samples (raw)",
                x: x_mm,
                y: r_mm,
                color: colors::BLUE,
                width_css: 1.2,
                dashed: false,
            },
            Line {
                label: filter_label,
                x: filtered_x_mm,
                y: filtered_r_mm,
                color: colors::ORANGE,
                width_css: 2.0,
                dashed: false,
            },
        ],
        markers: Some(markers),
        h_refs: Vec::new(),
        v_marks: Vec::new(),
        v_mark_label: "",
        include_zero: true,
        y_range,
        peak: None,
    }
}

/// A sweep chart: the largest contact force (kN) against a swept input
/// (speed in km/h, weld position as a fraction of the bay), points joined,
/// with the static load marked.
pub fn sweep_chart<'a>(
    x: &'a [f64],
    max_force_kn: &'a [f64],
    x_desc: &'a str,
    static_kn: f64,
    caption: String,
) -> LineChart<'a> {
    LineChart {
        caption,
        x_desc,
        y_desc: "Largest contact force (kN)",
        y_down: false,
        lines: vec![Line {
            label: "largest contact force",
            x,
            y: max_force_kn,
            color: colors::BLUE,
            width_css: 1.8,
            dashed: false,
        }],
        markers: Some(Markers {
            x,
            y: max_force_kn,
            color: colors::BLUE,
            radius_css: 3.0,
            highlight: None,
        }),
        h_refs: vec![(
            static_kn,
            format!("static load W = {} kN", short(static_kn)),
        )],
        v_marks: Vec::new(),
        v_mark_label: "",
        include_zero: false,
        y_range: None,
        peak: None,
    }
}

/// One curve of a [`ReceptanceChart`]: |α(f)| in m/N.
#[derive(Debug, Clone, PartialEq)]
pub struct MagnitudeLine<'a> {
    /// Legend text.
    pub label: String,
    /// |α| at each frequency, m/N (> 0).
    pub magnitude_m_per_n: &'a [f64],
    /// Colour.
    pub color: RGBColor,
    /// Dashed (the fit) or solid (the exact receptance).
    pub dashed: bool,
}

/// The fit view: receptance magnitudes against frequency on log–log axes.
#[derive(Debug, Clone, PartialEq)]
pub struct ReceptanceChart<'a> {
    /// Title.
    pub caption: String,
    /// Frequencies, Hz (> 0, increasing).
    pub freq_hz: &'a [f64],
    /// The curves.
    pub lines: Vec<MagnitudeLine<'a>>,
}

/// A positive number with 3 significant digits, no trailing zeros and no
/// exponent (engineers' tick labels: 0.05, 1.2, 250).
pub fn sig3(v: f64) -> String {
    if !(v.is_finite() && v > 0.0) {
        return short(v);
    }
    let d = (2.0 - v.log10().floor()).clamp(0.0, 12.0) as usize;
    let s = format!("{v:.d$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// Draws a [`ReceptanceChart`] (log–log, |α| in nm/N) onto `backend`; see
/// [`draw_line_chart`] for sizes, the pixel ratio and the legend.
pub fn draw_receptance_chart<DB: DrawingBackend>(
    backend: DB,
    chart: &ReceptanceChart,
    pixel_ratio: f64,
) -> Result<(), PlotError> {
    let pr = check_area(&backend, pixel_ratio)?;
    let (width, height) = backend.get_size();
    let f = chart.freq_hz;
    for l in &chart.lines {
        if l.magnitude_m_per_n.len() != f.len() {
            return Err(PlotError::LengthMismatch {
                series: l.label.clone(),
                x_len: f.len(),
                y_len: l.magnitude_m_per_n.len(),
            });
        }
        if l.magnitude_m_per_n
            .iter()
            .any(|m| !(m.is_finite() && *m > 0.0))
        {
            return Err(PlotError::NonFinite(l.label.clone()));
        }
    }
    let (f_lo, f_hi) = extent([("frequency", f)].into_iter())?;
    let (m_lo, m_hi) = extent(
        chart
            .lines
            .iter()
            .map(|l| (l.label.as_str(), l.magnitude_m_per_n)),
    )?;
    if !(f_lo > 0.0 && f_hi > f_lo) {
        return Err(PlotError::InvalidRange { lo: f_lo, hi: f_hi });
    }
    let (fs, _, _) = layout(width, height, pr);
    let px = |css: f64| (css * pr).round().max(1.0) as u32;
    let font = |css: f64| (FontFamily::SansSerif, css * fs * pr);
    let root = backend.into_drawing_area();
    root.fill(&WHITE).map_err(draw_err)?;
    let styles: Vec<ShapeStyle> = chart
        .lines
        .iter()
        .map(|l| l.color.stroke_width(px(if l.dashed { 2.0 } else { 1.5 })))
        .collect();
    let entries: Vec<(&str, Swatch)> = chart
        .lines
        .iter()
        .zip(&styles)
        .map(|(l, s)| (l.label.as_str(), Swatch::Line(*s, l.dashed)))
        .collect();
    let area = header(&root, &chart.caption, &entries, pr, fs)?;
    // m/N → nm/N: tick labels without exponents.
    let (n_lo, n_hi) = (m_lo * 1e9 / 1.3, m_hi * 1e9 * 1.3);
    let mut ctx = ChartBuilder::on(&area)
        .margin(px(6.0))
        .margin_right(px(20.0))
        .x_label_area_size(px(44.0 * fs))
        .y_label_area_size(px(64.0 * fs))
        .build_cartesian_2d((f_lo..f_hi).log_scale(), (n_lo..n_hi).log_scale())
        .map_err(draw_err)?;
    ctx.configure_mesh()
        .x_desc("Frequency f (Hz)")
        .y_desc("Receptance magnitude |α| (nm/N)")
        .label_style(font(13.0))
        .axis_desc_style(font(14.0))
        .axis_style(BLACK.stroke_width(px(1.0)))
        .bold_line_style(RGBColor(215, 215, 215).stroke_width(px(1.0)))
        .light_line_style(RGBColor(240, 240, 240).stroke_width(px(1.0)))
        .set_all_tick_mark_size(px(4.0))
        .x_label_formatter(&|v| sig3(*v))
        .y_label_formatter(&|v| sig3(*v))
        .draw()
        .map_err(draw_err)?;
    for (l, style) in chart.lines.iter().zip(styles) {
        let pts = f
            .iter()
            .copied()
            .zip(l.magnitude_m_per_n.iter().map(|m| m * 1e9));
        if l.dashed {
            ctx.draw_series(DashedLineSeries::new(pts, px(6.0), px(4.0), style))
                .map_err(draw_err)?;
        } else {
            ctx.draw_series(LineSeries::new(pts, style))
                .map_err(draw_err)?;
        }
    }
    root.present().map_err(draw_err)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn hertz_curve_matches_eq7_in_interface_units() {
        let curve = HertzCurve::new(&Contact::paper(), 0.1, 11).unwrap();
        assert_eq!(curve.delta_mm.len(), 11);
        assert_eq!(curve.delta_mm[0], 0.0);
        assert_eq!(curve.force_kn[0], 0.0);
        // δ = 0.1 mm = 1e-4 m, δ^1.5 = 1e-6 m^1.5, so f = 93.7e9 · 1e-6 N = 93.7 kN.
        // Only rounding in the mm→m and N→kN scalings: a few ulps.
        assert_relative_eq!(curve.delta_mm[10], 0.1, max_relative = 1e-14);
        assert_relative_eq!(curve.force_kn[10], 93.7, max_relative = 1e-12);
        // Doubling δ multiplies f by 2^1.5.
        assert_relative_eq!(
            curve.force_kn[10] / curve.force_kn[5],
            2f64.powf(1.5),
            max_relative = 1e-12
        );
    }

    #[test]
    fn caption_numbers_are_short() {
        assert_eq!(short(93.700_000_000_000_01), "93.7");
        assert_eq!(short(100.0), "100");
        assert_eq!(short(0.125), "0.125");
        assert_eq!(short(-0.00001), "0");
    }

    #[test]
    fn force_is_monotone_and_non_negative() {
        let curve = HertzCurve::new(&Contact::paper(), 0.3, 200).unwrap();
        assert!(curve.force_kn.iter().all(|&f| f >= 0.0));
        assert!(curve.force_kn.windows(2).all(|w| w[1] > w[0]));
    }

    #[test]
    fn rejects_bad_inputs_with_a_reason() {
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let err = HertzCurve::new(&Contact::paper(), bad, 10).unwrap_err();
            assert!(
                matches!(err, PlotError::InvalidCompression(_)),
                "{bad}: {err:?}"
            );
            assert!(err.to_string().starts_with("maximum compression must be"));
        }
        let err = HertzCurve::new(&Contact::paper(), 0.1, 1).unwrap_err();
        assert_eq!(
            err.to_string(),
            "number of samples must be between 2 and 100000, got 1"
        );
    }

    fn svg_of(size: (u32, u32), pixel_ratio: f64) -> Result<String, PlotError> {
        let curve = HertzCurve::new(&Contact::paper(), 0.2, 50)?;
        let mut svg = String::new();
        draw_hertz_chart(SVGBackend::with_string(&mut svg, size), &curve, pixel_ratio)?;
        Ok(svg)
    }

    /// The text of every `<text>` element, trimmed.
    fn svg_texts(svg: &str) -> Vec<&str> {
        svg.split("<text")
            .skip(1)
            .filter_map(|t| Some(t.split_once('>')?.1.split_once("</text>")?.0.trim()))
            .collect()
    }

    #[test]
    fn chart_has_axis_titles_ticks_and_the_curve() {
        let svg = svg_of((800, 500), 1.0).unwrap();
        let texts = svg_texts(&svg);
        for want in [
            "Contact compression δ (mm)",
            "Contact force f (kN)",
            "Hertzian contact, Eq. (7): f = C_H·δ^1.5 with C_H = 93.7 GN/m^1.5",
            // Tick labels: both ends of each axis (f(0.2 mm) = 265 kN).
            "0.00",
            "0.20",
            "0",
            "250",
        ] {
            assert!(texts.contains(&want), "missing {want:?} in {texts:?}");
        }
        // The curve, in its colour.
        assert!(svg.contains(r##"<polyline fill="none" opacity="1" stroke="#1F77B4""##));
    }

    #[test]
    fn pixel_ratio_scales_fonts() {
        let font_sizes = |svg: &str| -> Vec<f64> {
            svg.split("font-size=\"")
                .skip(1)
                .filter_map(|s| s.split('"').next()?.parse().ok())
                .collect()
        };
        let one = font_sizes(&svg_of((800, 500), 1.0).unwrap());
        let two = font_sizes(&svg_of((1600, 1000), 2.0).unwrap());
        assert!(!one.is_empty());
        assert_eq!(one.len(), two.len());
        for (a, b) in one.iter().zip(&two) {
            assert_relative_eq!(2.0 * a, *b, max_relative = 1e-12);
        }
    }

    #[test]
    fn rejects_bad_pixel_ratio_and_tiny_areas() {
        for bad in [0.0, -1.0, 9.0, f64::NAN] {
            assert!(matches!(
                svg_of((800, 500), bad),
                Err(PlotError::InvalidPixelRatio(_))
            ));
        }
        assert_eq!(
            svg_of((100, 500), 1.0),
            Err(PlotError::TooSmall {
                width: 100,
                height: 500,
                min: MIN_CHART_PX
            })
        );
    }

    fn render(chart: &LineChart, size: (u32, u32), pr: f64) -> (String, ChartMapping) {
        let mut svg = String::new();
        let m = draw_line_chart(SVGBackend::with_string(&mut svg, size), chart, pr).unwrap();
        (svg, m)
    }

    fn ramp(n: usize, lo: f64, hi: f64) -> Vec<f64> {
        (0..n)
            .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
            .collect()
    }

    #[test]
    fn force_chart_has_units_static_load_and_sleepers() {
        let x = ramp(601, 0.0, 6.0);
        let f: Vec<f64> = x.iter().map(|x| 100.0 + 10.0 * (x * 10.0).sin()).collect();
        let chart = force_chart(&x, &f, 100.0, sleepers_m(0.6, 0.0, 6.0), "Force".into());
        let (svg, m) = render(&chart, (1200, 400), 1.0);
        let texts = svg_texts(&svg);
        for want in [
            "Contact force f (kN)",
            "Contact position along the track x (m); S = sleeper",
            "static load W = 100 kN",
            "contact force f",
            "Force",
        ] {
            assert!(texts.contains(&want), "missing {want:?} in {texts:?}");
        }
        // One "S" per sleeper at 0, 0.6, …, 6.0 m.
        assert_eq!(texts.iter().filter(|t| **t == "S").count(), 11);
        // The mapping: x runs 0 → 6 m left to right, force upward.
        assert_eq!((m.x_left, m.x_right), (0.0, 6.0));
        assert!(m.y_top > 110.0 && m.y_bottom < 90.0);
        assert!(m.left_px > 50.0 && m.right_px < 1200.0 && m.top_px < m.bottom_px);
        assert_relative_eq!(m.px_of_x(m.x_of_px(333.0)), 333.0, max_relative = 1e-12);
        assert_relative_eq!(m.y_of_px(m.px_of_y(97.5)), 97.5, max_relative = 1e-12);
    }

    #[test]
    fn displacement_axis_is_drawn_positive_down_with_true_tick_values() {
        let x = ramp(101, 0.0, 6.0);
        let y: Vec<f64> = x.iter().map(|x| 0.7 + 0.1 * x.sin()).collect();
        let w: Vec<f64> = y.iter().map(|v| v + 0.1).collect();
        let chart = displacement_chart(&x, &w, &y, &y, vec![]);
        let (svg, m) = render(&chart, (1200, 400), 1.0);
        let texts = svg_texts(&svg);
        assert!(texts.contains(&"Displacement (mm), positive down"));
        // Larger displacements lower on the screen.
        assert!(m.y_top < m.y_bottom, "{m:?}");
        assert!(m.px_of_y(0.9) > m.px_of_y(0.7));
        // Tick labels show the displacement itself, not its negative.
        assert!(
            texts.contains(&"0.70") && texts.contains(&"0.80"),
            "{texts:?}"
        );
        assert!(!texts.iter().any(|t| t.starts_with("-0.")), "{texts:?}");
    }

    #[test]
    fn profile_chart_draws_dips_down_and_holds_a_given_range() {
        let x = ramp(41, 0.0, 400.0);
        let r: Vec<f64> = x
            .iter()
            .map(|x| 0.1 * (1.0 - (2.0 * std::f64::consts::PI * x / 400.0).cos()))
            .collect();
        let chart = profile_chart(&x, &r, &x, &r, "filtered", Some(20), None);
        let (svg, m) = render(&chart, (900, 330), 2.0);
        assert!(svg_texts(&svg).contains(&"Dip r (mm), drawn down"));
        assert!(m.y_top <= 0.0 && m.y_bottom >= 0.2, "{m:?}");
        assert!(m.px_of_y(0.2) > m.px_of_y(0.0), "a dip is drawn downward");
        let held = profile_chart(&x, &r, &x, &r, "filtered", None, Some((-0.1, 0.5)));
        let (_, m) = render(&held, (900, 330), 2.0);
        assert_eq!((m.y_top, m.y_bottom), (-0.1, 0.5));
        let bad = profile_chart(&x, &r, &x, &r, "filtered", None, Some((0.5, -0.1)));
        let mut svg = String::new();
        let err = draw_line_chart(SVGBackend::with_string(&mut svg, (900, 330)), &bad, 1.0);
        assert!(matches!(err, Err(PlotError::InvalidRange { .. })));
    }

    #[test]
    fn line_chart_rejects_nan_mismatch_and_empty_data() {
        let x = [0.0, 1.0, 2.0];
        let y = [0.0, f64::NAN, 1.0];
        let draw = |chart: &LineChart| {
            let mut svg = String::new();
            draw_line_chart(SVGBackend::with_string(&mut svg, (400, 300)), chart, 1.0)
        };
        let chart = force_chart(&x, &y, 100.0, vec![], String::new());
        assert_eq!(
            draw(&chart).unwrap_err().to_string(),
            "cannot draw: contact force f has a non-finite value"
        );
        let chart = force_chart(&x, &y[..2], 100.0, vec![], String::new());
        assert!(matches!(
            draw(&chart),
            Err(PlotError::LengthMismatch {
                x_len: 3,
                y_len: 2,
                ..
            })
        ));
        let chart = force_chart(&[], &[], 100.0, vec![], String::new());
        assert_eq!(draw(&chart), Err(PlotError::Empty));
    }

    #[test]
    fn sweep_chart_names_its_axes() {
        let v = [40.0, 60.0, 80.0];
        let f = [112.0, 118.0, 123.0];
        let chart = sweep_chart(&v, &f, "Speed (km/h)", 100.0, "Sweep".into());
        let (svg, m) = render(&chart, (800, 300), 1.0);
        let texts = svg_texts(&svg);
        for want in [
            "Speed (km/h)",
            "Largest contact force (kN)",
            "static load W = 100 kN",
        ] {
            assert!(texts.contains(&want), "missing {want:?} in {texts:?}");
        }
        assert_eq!((m.x_left, m.x_right), (40.0, 80.0));
        assert!(m.y_bottom < 100.0 && m.y_top > 123.0);
    }

    #[test]
    fn receptance_chart_is_log_log_with_units() {
        let f: Vec<f64> = (0..50).map(|i| 10f64 * 1.1f64.powi(i)).collect();
        let a: Vec<f64> = f.iter().map(|f| 1e-8 / (1.0 + f / 100.0)).collect();
        let b: Vec<f64> = a.iter().map(|v| v * 1.05).collect();
        let chart = ReceptanceChart {
            caption: "Fit".into(),
            freq_hz: &f,
            lines: vec![
                MagnitudeLine {
                    label: "exact".into(),
                    magnitude_m_per_n: &a,
                    color: colors::BLUE,
                    dashed: false,
                },
                MagnitudeLine {
                    label: "fit".into(),
                    magnitude_m_per_n: &b,
                    color: colors::ORANGE,
                    dashed: true,
                },
            ],
        };
        let mut svg = String::new();
        draw_receptance_chart(SVGBackend::with_string(&mut svg, (900, 300)), &chart, 1.0).unwrap();
        let texts = svg_texts(&svg);
        for want in [
            "Frequency f (Hz)",
            "Receptance magnitude |α| (nm/N)",
            "exact",
            "fit",
        ] {
            assert!(texts.contains(&want), "missing {want:?} in {texts:?}");
        }
        assert!(
            !texts.iter().any(|t| t.contains("e-")),
            "exponent labels: {texts:?}"
        );
        let bad = [0.0; 50];
        let chart = ReceptanceChart {
            caption: String::new(),
            freq_hz: &f,
            lines: vec![MagnitudeLine {
                label: "zero".into(),
                magnitude_m_per_n: &bad,
                color: colors::BLUE,
                dashed: false,
            }],
        };
        let mut svg = String::new();
        let err = draw_receptance_chart(SVGBackend::with_string(&mut svg, (900, 300)), &chart, 1.0);
        assert_eq!(err, Err(PlotError::NonFinite("zero".into())));
    }

    #[test]
    fn decimation_keeps_every_columns_extremes_in_order() {
        // 100,000 samples of a slow wave with one deep one-sample dip and one
        // one-sample spike: both must survive a 300-column decimation.
        let n = 100_000;
        let x = ramp(n, 0.0, 1.0);
        let mut y: Vec<f64> = x.iter().map(|x| (20.0 * x).sin()).collect();
        y[31_337] = -5.0;
        y[77_777] = 7.0;
        let keep = decimate_indices(&x, &y, 0.0, 1.0, 300);
        assert!(keep.len() <= 4 * 300, "{} points", keep.len());
        assert!(keep.windows(2).all(|w| w[0] < w[1]), "in sample order");
        assert!(keep.contains(&31_337) && keep.contains(&77_777));
        assert_eq!((keep[0], *keep.last().unwrap()), (0, n - 1));
        // Each column's min and max kept: the decimated envelope equals the full one, column by column.
        for c in 0..300 {
            let in_col = |i: &usize| ((x[*i] * 300.0).floor() as usize).min(299) == c;
            let full: Vec<f64> = (0..n).filter(in_col).map(|i| y[i]).collect();
            let kept: Vec<f64> = keep.iter().filter(|i| in_col(i)).map(|&i| y[i]).collect();
            let mm = |v: &[f64]| {
                (
                    v.iter().copied().fold(f64::INFINITY, f64::min),
                    v.iter().copied().fold(f64::NEG_INFINITY, f64::max),
                )
            };
            assert_eq!(mm(&full), mm(&kept), "column {c}");
        }
        // Short series are drawn as they are.
        assert_eq!(
            decimate_indices(&x[..10], &y[..10], 0.0, 1.0, 300),
            (0..10).collect::<Vec<_>>()
        );
    }

    #[test]
    fn a_100k_sample_profile_draws_its_deepest_point() {
        let n = 100_000;
        let x = ramp(n, 0.0, 100_000.0);
        let mut r: Vec<f64> = x.iter().map(|x| 0.01 * (x / 700.0).sin()).collect();
        r[54_321] = 0.9; // one sample deep
        let chart = profile_chart(&x, &r, &x, &r, "filtered", None, None);
        let t0 = std::time::Instant::now();
        let (svg, m) = render(&chart, (1200, 400), 1.0);
        eprintln!(
            "100,000-sample profile chart drawn in {:?} ({} bytes of SVG)",
            t0.elapsed(),
            svg.len()
        );
        // The polyline reaches the dip's pixel row (within a pixel).
        let deepest = m.px_of_y(0.9);
        let ys: Vec<f64> = svg
            .split("points=\"")
            .skip(1)
            .flat_map(|s| {
                s.split('"')
                    .next()
                    .unwrap_or("")
                    .split(' ')
                    .filter_map(|p| p.split(',').nth(1)?.parse().ok())
                    .collect::<Vec<f64>>()
            })
            .collect();
        assert!(
            ys.iter().any(|y| (y - deepest).abs() <= 1.0),
            "no point near y = {deepest} px"
        );
        assert!(svg.len() < 2_000_000, "decimated: {} bytes", svg.len());
    }

    #[test]
    fn small_areas_draw_with_fewer_ticks_and_the_legend_above_the_plot() {
        let x = ramp(6001, 0.0, 6.0);
        let f: Vec<f64> = x.iter().map(|x| 100.0 + 20.0 * (x * 10.0).sin()).collect();
        let mut chart = force_chart(&x, &f, 100.0, sleepers_m(0.6, 0.0, 6.0), "Force".into());
        chart.peak = Some(PeakMark {
            x: 0.157,
            y: 120.0,
            label: "max force 120.0 kN".into(),
        });
        for (size, pr) in [
            ((320, 200), 1.0),
            ((640, 400), 2.0),
            ((351, 160), 1.0),
            ((1400, 420), 1.0),
        ] {
            let (svg, m) = render(&chart, size, pr);
            let texts = svg_texts(&svg);
            for want in [
                "static load W = 100 kN",
                "contact force f",
                "max force 120.0 kN",
            ] {
                assert!(texts.contains(&want), "{size:?}: missing {want:?}");
            }
            // Every legend text sits above the plotting area.
            for label in ["static load W = 100 kN", "max force 120.0 kN"] {
                let at = svg.find(label).unwrap();
                let tag = &svg[svg[..at].rfind("<text").unwrap()..at];
                let y: f64 = tag
                    .split("y=\"")
                    .nth(1)
                    .unwrap()
                    .split('"')
                    .next()
                    .unwrap()
                    .parse()
                    .unwrap();
                assert!(
                    y < m.top_px,
                    "{size:?}: {label} at y = {y}, plot from {}",
                    m.top_px
                );
            }
            let x_ticks = texts
                .iter()
                .filter(|t| t.parse::<f64>().is_ok_and(|v| (0.0..=6.0).contains(&v)))
                .count();
            if size.0 as f64 / pr < 400.0 {
                assert!(x_ticks <= 10, "{size:?}: {x_ticks} numeric labels");
            }
        }
    }

    #[test]
    fn overlays_are_drawn_in_their_colours_and_named_in_the_legend() {
        let x = ramp(601, 0.0, 6.0);
        let f: Vec<f64> = x.iter().map(|x| 100.0 + 10.0 * (x * 10.0).sin()).collect();
        let pins = [
            Overlay {
                label: "pinned A: 60 km/h".into(),
                x: x.clone(),
                y: f.iter().map(|v| v + 5.0).collect(),
            },
            Overlay {
                label: "pinned B: 120 km/h".into(),
                x: x.clone(),
                y: f.iter().map(|v| v - 5.0).collect(),
            },
        ];
        let chart = force_chart(&x, &f, 100.0, vec![], "Force".into()).with_overlays(&pins);
        let (svg, m) = render(&chart, (1000, 400), 1.0);
        let texts = svg_texts(&svg);
        assert!(texts.contains(&"pinned A: 60 km/h") && texts.contains(&"pinned B: 120 km/h"));
        assert!(svg.contains("stroke=\"#9467BD\"") && svg.contains("stroke=\"#8C564B\""));
        // The range covers the overlays too.
        assert!(m.y_top > 115.0 && m.y_bottom < 85.0, "{m:?}");
    }

    #[test]
    fn receptance_ticks_are_plain_numbers() {
        assert_eq!(sig3(12.345), "12.3");
        assert_eq!(sig3(0.05), "0.05");
        assert_eq!(sig3(1000.0), "1000");
        assert_eq!(sig3(1.2e-3), "0.0012");
    }

    #[test]
    fn sleepers_are_the_multiples_of_the_bay_in_range() {
        let s = sleepers_m(0.6, 0.1, 2.0);
        assert_eq!(s.len(), 3);
        assert_relative_eq!(s[0], 0.6);
        assert_relative_eq!(s[2], 1.8, max_relative = 1e-15);
        assert!(sleepers_m(0.0, 0.0, 1.0).is_empty());
        assert!(sleepers_m(1e-9, 0.0, 1.0).is_empty());
    }
}

pub use any_backend::{AnyBackend, AnyBackendError};

/// [`AnyBackend`], apart: its imports would make `stroke_width` and other
/// style methods ambiguous in the chart code above.
mod any_backend {
    use plotters::prelude::{DrawingBackend, SVGBackend};
    use plotters_backend::{
        BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingErrorKind,
    };

    /// One backend type for every chart a front end draws: the page draws on a
    /// canvas and exports SVG, and plotters' chart code, generic over the
    /// backend, is then compiled once for this enum instead of once per
    /// backend (it is most of the page module's plotting code).
    pub enum AnyBackend<'a> {
        /// SVG text.
        Svg(SVGBackend<'a>),
        /// An HTML canvas.
        #[cfg(target_arch = "wasm32")]
        Canvas(plotters_canvas::CanvasBackend),
    }

    /// A backend's error, as text.
    #[derive(Debug)]
    pub struct AnyBackendError(String);

    impl std::fmt::Display for AnyBackendError {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            f.write_str(&self.0)
        }
    }

    impl std::error::Error for AnyBackendError {}

    fn any_err<T, E: std::error::Error + Send + Sync>(
        r: Result<T, DrawingErrorKind<E>>,
    ) -> Result<T, DrawingErrorKind<AnyBackendError>> {
        r.map_err(|e| match e {
            DrawingErrorKind::DrawingError(e) => {
                DrawingErrorKind::DrawingError(AnyBackendError(e.to_string()))
            }
            DrawingErrorKind::FontError(f) => DrawingErrorKind::FontError(f),
        })
    }

    /// Forwards a call to the backend inside.
    macro_rules! any {
        ($self:ident, $b:ident => $e:expr) => {
            match $self {
                AnyBackend::Svg($b) => any_err($e),
                #[cfg(target_arch = "wasm32")]
                AnyBackend::Canvas($b) => any_err($e),
            }
        };
    }

    impl DrawingBackend for AnyBackend<'_> {
        type ErrorType = AnyBackendError;

        fn get_size(&self) -> (u32, u32) {
            match self {
                AnyBackend::Svg(b) => b.get_size(),
                #[cfg(target_arch = "wasm32")]
                AnyBackend::Canvas(b) => b.get_size(),
            }
        }

        fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<AnyBackendError>> {
            any!(self, b => b.ensure_prepared())
        }

        fn present(&mut self) -> Result<(), DrawingErrorKind<AnyBackendError>> {
            any!(self, b => b.present())
        }

        fn draw_pixel(
            &mut self,
            point: BackendCoord,
            color: BackendColor,
        ) -> Result<(), DrawingErrorKind<AnyBackendError>> {
            any!(self, b => b.draw_pixel(point, color))
        }

        fn draw_line<S: BackendStyle>(
            &mut self,
            from: BackendCoord,
            to: BackendCoord,
            style: &S,
        ) -> Result<(), DrawingErrorKind<AnyBackendError>> {
            any!(self, b => b.draw_line(from, to, style))
        }

        fn draw_rect<S: BackendStyle>(
            &mut self,
            upper_left: BackendCoord,
            bottom_right: BackendCoord,
            style: &S,
            fill: bool,
        ) -> Result<(), DrawingErrorKind<AnyBackendError>> {
            any!(self, b => b.draw_rect(upper_left, bottom_right, style, fill))
        }

        fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
            &mut self,
            path: I,
            style: &S,
        ) -> Result<(), DrawingErrorKind<AnyBackendError>> {
            any!(self, b => b.draw_path(path, style))
        }

        fn draw_circle<S: BackendStyle>(
            &mut self,
            center: BackendCoord,
            radius: u32,
            style: &S,
            fill: bool,
        ) -> Result<(), DrawingErrorKind<AnyBackendError>> {
            any!(self, b => b.draw_circle(center, radius, style, fill))
        }

        fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
            &mut self,
            vert: I,
            style: &S,
        ) -> Result<(), DrawingErrorKind<AnyBackendError>> {
            any!(self, b => b.fill_polygon(vert, style))
        }

        fn draw_text<T: BackendTextStyle>(
            &mut self,
            text: &str,
            style: &T,
            pos: BackendCoord,
        ) -> Result<(), DrawingErrorKind<AnyBackendError>> {
            any!(self, b => b.draw_text(text, style, pos))
        }

        fn estimate_text_size<T: BackendTextStyle>(
            &self,
            text: &str,
            style: &T,
        ) -> Result<(u32, u32), DrawingErrorKind<AnyBackendError>> {
            any!(self, b => b.estimate_text_size(text, style))
        }

        fn blit_bitmap(
            &mut self,
            pos: BackendCoord,
            size: (u32, u32),
            src: &[u8],
        ) -> Result<(), DrawingErrorKind<AnyBackendError>> {
            any!(self, b => b.blit_bitmap(pos, size, src))
        }
    }
}

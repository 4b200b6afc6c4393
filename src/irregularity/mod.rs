//! Irregularity r(x) along the rail: weld profiles, wheel flats, the
//! contact-patch filter.
//!
//! **Sign convention (paper, Eq. 7): r positive = a dip in the rail, negative
//! = an asperity (a rise).** r enters the contact compression
//! δ = x_w − y − r ([`crate::contact`]). x is the distance along the track.
//!
//! Interface units are mm for profiles and flats (as measured and as in the
//! paper's figures) and m for positions along the track; the prepared
//! evaluator [`RailProfile`] works in SI: [`RailProfile::r_m`] takes x in m
//! and returns r in m.
//!
//! The pieces:
//! - [`MeasuredProfile`]: samples (x mm, r mm, dip positive) at any spacing,
//!   validated, linearly interpolated, **zero outside** its x range.
//! - [`Weld`]: a profile with optional chord removal ([`Detrend`]), the
//!   paper's contact-patch filter ([`ContactFilter`], a 25 mm moving average
//!   by default, Section 5) and a [`Placement`] relative to the sleepers.
//! - [`WheelFlat`]: Eq. (8), r = d/2·(1 − cos(2π z/l)) for 0 ≤ z ≤ l, once per
//!   wheel revolution.
//! - [`Irregularity`]: none, a weld, a flat, or a sum of these.
//! - [`read_profile`] (and [`parse_profile_csv`], without the report):
//!   profile tables (CSV, a spreadsheet's export, text; any delimiter,
//!   decimal mark, columns, units and sign, detected and reported) →
//!   [`MeasuredProfile`] (no I/O; the browser passes pasted text). See the
//!   `table` module's rules (`src/irregularity/table/`) and the README.
//!
//! [`Irregularity::prepare`] turns the description into a [`RailProfile`]
//! whose `r_m(x)` is O(1) per call: each weld is precomputed (detrended and
//! filtered) on a uniform grid (1 mm by default) and linearly interpolated;
//! flats are evaluated in closed form.
//!
//! ```
//! use wheelrail::irregularity::{Irregularity, MeasuredProfile, Placement, Weld};
//! // A 0.2 mm deep, 200 mm long cosine dip (r positive = dip), filtered over 25 mm.
//! let x: Vec<f64> = (0..=200).map(|i| i as f64).collect();
//! let r: Vec<f64> = x
//!     .iter()
//!     .map(|&x| 0.1 * (1.0 - (2.0 * std::f64::consts::PI * x / 200.0).cos()))
//!     .collect();
//! let profile = MeasuredProfile::new(x, r).unwrap();
//! // Deepest point at midspan of the third bay of a 0.6 m sleeper spacing.
//! let weld = Weld::new(profile, Placement::new(0.6, 0.0, 2, 0.5).unwrap());
//! let rail = Irregularity::Weld(weld).prepare().unwrap();
//! let r_mid = rail.r_m(1.5); // m
//! assert!(r_mid > 0.19e-3 && r_mid < 0.2e-3); // the filter shaves the bottom slightly
//! assert_eq!(rail.r_m(0.0), 0.0);
//! ```

use crate::input::{InvalidValue, finite_where};
use serde::{Deserialize, Serialize};

mod rolling;
mod table;

pub use rolling::{DEFAULT_WHEEL_RADIUS_MM, MAX_ROLLING_CIRCLE_PAIRS, rolling_circle};
pub use table::{
    ColumnChoice, ColumnRef, CsvError, CsvOptions, DecimalMark, Delimiter, LengthUnit,
    MAX_DATA_LINES, MAX_PLAUSIBLE_R_RANGE_MM, MAX_PLAUSIBLE_X_SPAN_MM, MAX_TEXT_BYTES,
    MIN_PLAUSIBLE_R_RANGE_MM, MIN_PLAUSIBLE_X_SPAN_MM, ProfileRead, ReadReport, ReadWarning,
    SignConvention, Source, TablePreview, WarningCode, parse_profile_csv, preview_profile_table,
    read_profile,
};

/// Most grid points one prepared weld may hold (10⁷ ≈ 10 km at 1 mm).
pub const MAX_GRID_POINTS: usize = 10_000_000;

/// Invalid irregularity input: names the field, sample index and problem.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IrregularityError {
    /// Fewer than two samples.
    #[error("profile: need at least 2 samples, found {found}")]
    TooFewPoints { found: usize },
    /// `x_mm` and `r_mm` differ in length.
    #[error("profile: x_mm has {x_len} samples but r_mm has {r_len}")]
    LengthMismatch { x_len: usize, r_len: usize },
    /// A sample is NaN or infinite.
    #[error("profile: {field}[{index}] = {value} is not finite")]
    NonFiniteSample {
        field: &'static str,
        index: usize,
        value: f64,
    },
    /// Two samples share the same x.
    #[error("profile: duplicate x_mm = {x_mm} at index {index}")]
    DuplicateX { index: usize, x_mm: f64 },
    /// x decreases.
    #[error("profile: x_mm must increase: x_mm[{index}] = {x_mm} after {previous_x_mm}")]
    UnsortedX {
        index: usize,
        x_mm: f64,
        previous_x_mm: f64,
    },
    /// A scalar parameter is out of range.
    #[error("irregularity: {field} = {value} is invalid: {reason}")]
    InvalidParameter {
        field: &'static str,
        value: f64,
        reason: &'static str,
    },
    /// The anchor x lies outside the profile.
    #[error("weld: anchor x_mm = {x_mm} is outside the profile [{first_mm}, {last_mm}]")]
    AnchorOutsideProfile {
        x_mm: f64,
        first_mm: f64,
        last_mm: f64,
    },
    /// The precomputed grid would be too large (profile too long for the grid step).
    #[error("weld: {points} grid points needed, at most {max} allowed; increase grid_step_mm")]
    TooManyGridPoints { points: f64, max: usize },
    /// A filter would take too much work (too many samples for its reach).
    #[error(transparent)]
    TooLarge(#[from] TooMuchWork),
}

impl From<InvalidValue> for IrregularityError {
    fn from(e: InvalidValue) -> Self {
        IrregularityError::InvalidParameter {
            field: e.field,
            value: e.value,
            reason: e.reason,
        }
    }
}

/// A computation over a profile that would take too much work (too many
/// samples for its spacing or reach, e.g. a kilometre at 1 µm).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "profile: {what} needs {needed} {unit}, at most {max} allowed; resample the profile coarser"
)]
pub struct TooMuchWork {
    /// Which computation.
    pub what: &'static str,
    /// What it would need.
    pub needed: f64,
    /// Of what.
    pub unit: &'static str,
    /// The limit.
    pub max: f64,
}

/// A measured (or synthetic) rail profile: samples x in mm (strictly
/// increasing) and r in mm (**positive = dip**), at any spacing. Between
/// samples r is linear; outside [x_first, x_last] it is zero.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "ProfileRaw")]
pub struct MeasuredProfile {
    x_mm: Vec<f64>,
    r_mm: Vec<f64>,
}

#[derive(Deserialize)]
struct ProfileRaw {
    x_mm: Vec<f64>,
    r_mm: Vec<f64>,
}

impl TryFrom<ProfileRaw> for MeasuredProfile {
    type Error = IrregularityError;
    fn try_from(raw: ProfileRaw) -> Result<Self, Self::Error> {
        MeasuredProfile::new(raw.x_mm, raw.r_mm)
    }
}

impl MeasuredProfile {
    /// Validates and wraps samples: at least 2, equal lengths, all finite, x
    /// strictly increasing. Errors name the sample index.
    pub fn new(x_mm: Vec<f64>, r_mm: Vec<f64>) -> Result<Self, IrregularityError> {
        if x_mm.len() != r_mm.len() {
            return Err(IrregularityError::LengthMismatch {
                x_len: x_mm.len(),
                r_len: r_mm.len(),
            });
        }
        if x_mm.len() < 2 {
            return Err(IrregularityError::TooFewPoints { found: x_mm.len() });
        }
        for (i, (&x, &r)) in x_mm.iter().zip(&r_mm).enumerate() {
            if !x.is_finite() {
                return Err(IrregularityError::NonFiniteSample {
                    field: "x_mm",
                    index: i,
                    value: x,
                });
            }
            if !r.is_finite() {
                return Err(IrregularityError::NonFiniteSample {
                    field: "r_mm",
                    index: i,
                    value: r,
                });
            }
            if i > 0 {
                let p = x_mm[i - 1];
                if x == p {
                    return Err(IrregularityError::DuplicateX { index: i, x_mm: x });
                }
                if x < p {
                    return Err(IrregularityError::UnsortedX {
                        index: i,
                        x_mm: x,
                        previous_x_mm: p,
                    });
                }
            }
        }
        Ok(Self { x_mm, r_mm })
    }

    /// The samples with x in [`lo_mm`, `hi_mm`]: a stretch of a long
    /// profile. An error when fewer than two samples lie there.
    pub fn window_mm(&self, lo_mm: f64, hi_mm: f64) -> Result<MeasuredProfile, IrregularityError> {
        let a = self.x_mm.partition_point(|&x| x < lo_mm);
        let b = self.x_mm.partition_point(|&x| x <= hi_mm);
        if b < a + 2 {
            return Err(IrregularityError::TooFewPoints {
                found: b.saturating_sub(a),
            });
        }
        Ok(Self {
            x_mm: self.x_mm[a..b].to_vec(),
            r_mm: self.r_mm[a..b].to_vec(),
        })
    }

    /// Sample positions, mm.
    pub fn x_mm(&self) -> &[f64] {
        &self.x_mm
    }

    /// Sample values, mm, positive = dip.
    pub fn r_mm(&self) -> &[f64] {
        &self.r_mm
    }

    /// Length x_last − x_first, mm.
    pub fn length_mm(&self) -> f64 {
        self.x_mm[self.x_mm.len() - 1] - self.x_mm[0]
    }

    /// r at `x_mm` by linear interpolation, mm (positive = dip); zero outside
    /// the profile. O(log n) — for reference and tests; simulations use
    /// [`RailProfile`].
    pub fn r_at_mm(&self, x_mm: f64) -> f64 {
        let n = self.x_mm.len();
        if !(x_mm >= self.x_mm[0] && x_mm <= self.x_mm[n - 1]) {
            return 0.0;
        }
        let j = self.x_mm.partition_point(|&v| v <= x_mm).clamp(1, n - 1);
        let (x0, x1) = (self.x_mm[j - 1], self.x_mm[j]);
        let (r0, r1) = (self.r_mm[j - 1], self.r_mm[j]);
        r0 + (r1 - r0) * (x_mm - x0) / (x1 - x0)
    }

    /// Cumulative integrals C_i = ∫_{x_0}^{x_i} r dx (trapezoid rule, exact
    /// for the piecewise-linear profile), mm².
    fn cumulative(&self) -> Vec<f64> {
        let mut c = Vec::with_capacity(self.x_mm.len());
        c.push(0.0);
        for i in 1..self.x_mm.len() {
            let dx = self.x_mm[i] - self.x_mm[i - 1];
            c.push(c[i - 1] + 0.5 * dx * (self.r_mm[i] + self.r_mm[i - 1]));
        }
        c
    }

    /// ∫_{−∞}^{u} r dx of the zero-extended piecewise-linear profile, mm².
    fn integral_to(&self, cum: &[f64], u: f64) -> f64 {
        let n = self.x_mm.len();
        if u <= self.x_mm[0] {
            return 0.0;
        }
        if u >= self.x_mm[n - 1] {
            return cum[n - 1];
        }
        let j = self.x_mm.partition_point(|&v| v <= u).clamp(1, n - 1);
        let x0 = self.x_mm[j - 1];
        cum[j - 1] + 0.5 * (u - x0) * (self.r_mm[j - 1] + self.r_at_mm(u))
    }

    /// [`Self::integral_to`] for increasing `u`: `j` carries the search
    /// from one call to the next (start it at 0), so that a sweep over a
    /// long profile costs O(1) a call, with the same arithmetic.
    fn integral_to_sweep(&self, cum: &[f64], u: f64, j: &mut usize) -> f64 {
        let n = self.x_mm.len();
        if u <= self.x_mm[0] {
            return 0.0;
        }
        if u >= self.x_mm[n - 1] {
            return cum[n - 1];
        }
        // The first index with x > u, as partition_point(|v| v <= u).
        while *j < n && self.x_mm[*j] <= u {
            *j += 1;
        }
        let k = (*j).clamp(1, n - 1);
        let (x0, x1) = (self.x_mm[k - 1], self.x_mm[k]);
        let (r0, r1) = (self.r_mm[k - 1], self.r_mm[k]);
        cum[k - 1] + 0.5 * (u - x0) * (r0 + (r0 + (r1 - r0) * (u - x0) / (x1 - x0)))
    }

    /// The contact-patch filter at `x_mm`, exactly: the mean of the
    /// (zero-extended, piecewise-linear) profile over [x − L/2, x + L/2],
    /// r_f(x) = (1/L)∫ r ds, mm. `length_mm` = L > 0.
    pub fn moving_average_mm(&self, x_mm: f64, length_mm: f64) -> Result<f64, IrregularityError> {
        finite_where(
            "length_mm",
            length_mm,
            length_mm > 0.0,
            "must be finite and > 0",
        )?;
        finite_where("x_mm", x_mm, true, "must be finite")?;
        let cum = self.cumulative();
        let h = 0.5 * length_mm;
        Ok((self.integral_to(&cum, x_mm + h) - self.integral_to(&cum, x_mm - h)) / length_mm)
    }

    /// The profile minus the chord between its end points (so both ends are 0).
    pub fn chord_removed(&self) -> MeasuredProfile {
        let n = self.x_mm.len();
        let (x0, x1) = (self.x_mm[0], self.x_mm[n - 1]);
        let (r0, r1) = (self.r_mm[0], self.r_mm[n - 1]);
        let r_mm = self
            .x_mm
            .iter()
            .zip(&self.r_mm)
            .map(|(&x, &r)| r - (r0 + (r1 - r0) * (x - x0) / (x1 - x0)))
            .collect();
        MeasuredProfile {
            x_mm: self.x_mm.clone(),
            r_mm,
        }
    }
}

/// Removal of a linear trend from a weld profile before use.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Detrend {
    /// Use the samples as they are. Non-zero end values become steps to the
    /// zero outside (smoothed by the filter, if any).
    None,
    /// Subtract the chord between the end points (default): the profile then
    /// starts and ends at 0 and joins the smooth rail continuously, as a
    /// straightedge measurement implies.
    #[default]
    Chord,
}

/// What the wheel sees of a rail profile: the contact filter. One type for
/// every run (the CLI, the page, the bay sweep, the assessment and the FE
/// reference).
///
/// In JSON `{"kind": "none"}`, `{"kind": "moving_average", "length_mm":
/// 25}` or `{"kind": "rolling_circle", "radius_mm": 460}`; read through a
/// plain record ([`ContactFilterDoc`]), which keeps serde's buffering of
/// internally tagged enums out of the page's module.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(
    tag = "kind",
    rename_all = "snake_case",
    deny_unknown_fields,
    try_from = "ContactFilterDoc"
)]
pub enum ContactFilter {
    /// No filtering: the wheel meets the profile as measured.
    None,
    /// The paper's contact-patch filter (Section 5: "a continuous smoothing
    /// of five points (taking a 25 mm length)"): a moving average over
    /// `length_mm`, computed exactly as the integral of the piecewise-linear
    /// profile over [x − L/2, x + L/2] divided by L (the continuous form of
    /// the paper's 5-point average of 5 mm samples). Its transfer function is
    /// sin(πL/λ)/(πL/λ) for wavelength λ.
    MovingAverage {
        /// Window length L, mm (> 0).
        length_mm: f64,
    },
    /// The path of a wheel of radius R rolling over the profile
    /// ([`rolling_circle`], on the chord-removed samples), then no further
    /// filter.
    RollingCircle {
        /// Wheel radius R, mm (> 0).
        radius_mm: f64,
    },
}

/// The kinds of [`ContactFilter`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ContactFilterKind {
    /// [`ContactFilter::None`].
    None,
    /// [`ContactFilter::MovingAverage`].
    MovingAverage,
    /// [`ContactFilter::RollingCircle`].
    RollingCircle,
}

/// A contact filter as written in JSON: its kind and the one length that
/// kind takes.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactFilterDoc {
    /// The filter.
    pub kind: ContactFilterKind,
    /// Moving-average window, mm (`moving_average` only).
    #[serde(default)]
    pub length_mm: Option<f64>,
    /// Wheel radius, mm (`rolling_circle` only).
    #[serde(default)]
    pub radius_mm: Option<f64>,
}

impl TryFrom<ContactFilterDoc> for ContactFilter {
    type Error = String;

    fn try_from(d: ContactFilterDoc) -> Result<Self, String> {
        use ContactFilterKind as K;
        match (d.kind, d.length_mm, d.radius_mm) {
            (K::None, None, None) => Ok(ContactFilter::None),
            (K::MovingAverage, Some(length_mm), None) => {
                Ok(ContactFilter::MovingAverage { length_mm })
            }
            (K::RollingCircle, None, Some(radius_mm)) => {
                Ok(ContactFilter::RollingCircle { radius_mm })
            }
            (K::None, ..) => Err("kind \"none\" takes no length_mm or radius_mm".into()),
            (K::MovingAverage, _, _) => {
                Err("kind \"moving_average\" takes length_mm (mm), and no radius_mm".into())
            }
            (K::RollingCircle, _, _) => {
                Err("kind \"rolling_circle\" takes radius_mm (mm), and no length_mm".into())
            }
        }
    }
}

impl ContactFilter {
    /// The paper's window, 25 mm.
    pub const PAPER_LENGTH_MM: f64 = 25.0;

    /// The filter as applied: a moving average of zero length is none (the
    /// page's "0 = no filter").
    pub fn effective(self) -> Self {
        match self {
            ContactFilter::MovingAverage { length_mm: 0.0 } => ContactFilter::None,
            f => f,
        }
    }

    /// The profile as the wheel sees it before any moving average, and the
    /// half-width (mm) of the moving average still to apply: the rolling
    /// circle's path (of the chord-removed samples) with no average, or the
    /// samples themselves.
    fn apply(self, profile: &MeasuredProfile) -> Result<(MeasuredProfile, f64), IrregularityError> {
        match self {
            ContactFilter::None => Ok((profile.clone(), 0.0)),
            ContactFilter::MovingAverage { length_mm } => {
                finite_where(
                    "filter.length_mm",
                    length_mm,
                    length_mm > 0.0,
                    "must be finite and > 0",
                )?;
                Ok((profile.clone(), 0.5 * length_mm))
            }
            ContactFilter::RollingCircle { radius_mm } => {
                Ok((rolling_circle(&profile.chord_removed(), radius_mm)?, 0.0))
            }
        }
    }
}

impl Default for ContactFilter {
    /// `MovingAverage { length_mm: 25.0 }` (paper, Section 5).
    fn default() -> Self {
        ContactFilter::MovingAverage {
            length_mm: Self::PAPER_LENGTH_MM,
        }
    }
}

impl std::fmt::Display for ContactFilter {
    /// "25 mm moving average", "rolling circle R = 460 mm", "none".
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ContactFilter::MovingAverage { length_mm } => {
                write!(f, "{length_mm} mm moving average")
            }
            ContactFilter::RollingCircle { radius_mm } => {
                write!(f, "rolling circle R = {radius_mm} mm")
            }
            ContactFilter::None => f.write_str("none"),
        }
    }
}

/// Which point of the weld profile the [`Placement`] positions.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum WeldAnchor {
    /// The deepest point (largest r) of the detrended, filtered profile
    /// (default; the paper places "the dip" relative to the sleeper).
    #[default]
    DeepestPoint,
    /// The middle of the profile's x range.
    Centre,
    /// A given profile abscissa, mm (within the profile).
    ProfileX {
        /// Abscissa in the profile's own x, mm.
        x_mm: f64,
    },
}

/// Where the weld's anchor sits along the simulated track: at
/// x = `first_sleeper_m` + (`bay` + `fraction_of_spacing`)·`sleeper_spacing_m`.
/// Sleepers are at `first_sleeper_m` + k·L; `fraction_of_spacing` 0 puts the
/// anchor over a sleeper, 0.5 at midspan (paper, Fig. 16: 0L … 0.75L).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Placement {
    /// Sleeper spacing L, m (> 0).
    pub sleeper_spacing_m: f64,
    /// Position along the simulated track of the sleeper where bay 0 starts, m.
    pub first_sleeper_m: f64,
    /// Bay index counted from that sleeper.
    pub bay: u32,
    /// Position within the bay as a fraction of L, in [0, 1).
    pub fraction_of_spacing: f64,
}

impl Placement {
    /// A validated placement (see the field docs).
    pub fn new(
        sleeper_spacing_m: f64,
        first_sleeper_m: f64,
        bay: u32,
        fraction_of_spacing: f64,
    ) -> Result<Self, IrregularityError> {
        let p = Self {
            sleeper_spacing_m,
            first_sleeper_m,
            bay,
            fraction_of_spacing,
        };
        p.validate()?;
        Ok(p)
    }

    /// Checks the ranges.
    pub fn validate(&self) -> Result<(), IrregularityError> {
        finite_where(
            "sleeper_spacing_m",
            self.sleeper_spacing_m,
            self.sleeper_spacing_m > 0.0,
            "must be finite and > 0",
        )?;
        finite_where(
            "first_sleeper_m",
            self.first_sleeper_m,
            true,
            "must be finite",
        )?;
        finite_where(
            "fraction_of_spacing",
            self.fraction_of_spacing,
            (0.0..1.0).contains(&self.fraction_of_spacing),
            "must be in [0, 1)",
        )?;
        Ok(())
    }

    /// Anchor position along the track, m.
    pub fn anchor_m(&self) -> f64 {
        self.first_sleeper_m
            + (f64::from(self.bay) + self.fraction_of_spacing) * self.sleeper_spacing_m
    }
}

/// A weld: a profile (r positive = dip), its treatment and its placement.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Weld {
    /// The profile, x and r in mm, r positive = dip.
    pub profile: MeasuredProfile,
    /// Trend removal (default: chord).
    #[serde(default)]
    pub detrend: Detrend,
    /// Contact-patch filter (default: 25 mm moving average).
    #[serde(default)]
    pub filter: ContactFilter,
    /// Which profile point the placement positions (default: deepest point).
    #[serde(default)]
    pub anchor: WeldAnchor,
    /// Position relative to the sleepers.
    pub placement: Placement,
    /// Step of the precomputed grid, mm (> 0; default 1 mm).
    #[serde(default = "default_grid_step_mm")]
    pub grid_step_mm: f64,
}

fn default_grid_step_mm() -> f64 {
    1.0
}

impl Weld {
    /// A weld with the defaults: chord removed, 25 mm moving average, deepest
    /// point anchored, 1 mm grid.
    pub fn new(profile: MeasuredProfile, placement: Placement) -> Self {
        Self {
            profile,
            detrend: Detrend::default(),
            filter: ContactFilter::default(),
            anchor: WeldAnchor::default(),
            placement,
            grid_step_mm: default_grid_step_mm(),
        }
    }
}

/// A wheel flat, Eq. (8): r = d/2·(1 − cos(2π z/l)) for 0 ≤ z ≤ l (mm, r
/// positive = dip: the flat lowers the wheel like a rail dip), where z is the
/// distance rolled since the flat's leading edge met the rail. Met at
/// x = `first_contact_m` + k·2πR (k = 0, 1, …) when `wheel_radius_m` = R is
/// given, else once. Not filtered (the paper applies Eq. 8 directly).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WheelFlat {
    /// Depth d, mm (≥ 0). Paper: 2 mm (Fig. 6), 0.9 mm (Fig. 8).
    pub depth_mm: f64,
    /// Length l, mm (> 0). Paper: 150 mm (Fig. 6), 100 mm (Fig. 8).
    pub length_mm: f64,
    /// Track position of the first meeting of the flat's leading edge, m.
    pub first_contact_m: f64,
    /// Wheel radius R, m, for repetition every 2πR; `None` = the flat is met once.
    pub wheel_radius_m: Option<f64>,
}

impl WheelFlat {
    /// Checks the ranges (and that the flat is shorter than the circumference).
    pub fn validate(&self) -> Result<(), IrregularityError> {
        finite_where(
            "depth_mm",
            self.depth_mm,
            self.depth_mm >= 0.0,
            "must be finite and ≥ 0",
        )?;
        finite_where(
            "length_mm",
            self.length_mm,
            self.length_mm > 0.0,
            "must be finite and > 0",
        )?;
        finite_where(
            "first_contact_m",
            self.first_contact_m,
            true,
            "must be finite",
        )?;
        if let Some(r) = self.wheel_radius_m {
            finite_where("wheel_radius_m", r, r > 0.0, "must be finite and > 0")?;
            finite_where(
                "wheel_radius_m",
                r,
                2.0 * std::f64::consts::PI * r * 1e3 > self.length_mm,
                "circumference must exceed the flat's length",
            )?;
        }
        Ok(())
    }

    /// Eq. (8) at distance z (mm) from the leading edge, mm; 0 outside [0, l].
    pub fn r_of_z_mm(&self, z_mm: f64) -> f64 {
        if (0.0..=self.length_mm).contains(&z_mm) {
            0.5 * self.depth_mm
                * (1.0 - crate::math::cos(2.0 * std::f64::consts::PI * z_mm / self.length_mm))
        } else {
            0.0
        }
    }
}

/// The rail irregularity of a simulation (r positive = dip).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Irregularity {
    /// Smooth rail, r = 0.
    #[default]
    None,
    /// A weld profile.
    Weld(Weld),
    /// A wheel flat, Eq. (8).
    Flat(WheelFlat),
    /// The sum of several irregularities.
    Sum {
        /// The terms.
        parts: Vec<Irregularity>,
    },
}

impl Irregularity {
    /// Validates and precomputes: welds are detrended, filtered and sampled
    /// on their grid; flats are kept in closed form.
    pub fn prepare(&self) -> Result<RailProfile, IrregularityError> {
        let mut parts = Vec::new();
        self.collect(&mut parts)?;
        Ok(RailProfile { parts })
    }

    fn collect(&self, out: &mut Vec<Part>) -> Result<(), IrregularityError> {
        match self {
            Irregularity::None => {}
            Irregularity::Weld(w) => out.push(Part::Grid(GridPart::from_weld(w)?)),
            Irregularity::Flat(f) => {
                f.validate()?;
                out.push(Part::Flat(FlatPart {
                    depth_half_m: 0.5 * f.depth_mm * 1e-3,
                    length_m: f.length_mm * 1e-3,
                    k: 2.0 * std::f64::consts::PI / (f.length_mm * 1e-3),
                    start_m: f.first_contact_m,
                    period_m: f.wheel_radius_m.map(|r| 2.0 * std::f64::consts::PI * r),
                }))
            }
            Irregularity::Sum { parts } => {
                for p in parts {
                    p.collect(out)?;
                }
            }
        }
        Ok(())
    }
}

/// Prepared irregularity: r(x) in SI, O(1) per evaluation.
#[derive(Debug, Clone, PartialEq)]
pub struct RailProfile {
    parts: Vec<Part>,
}

#[derive(Debug, Clone, PartialEq)]
enum Part {
    Grid(GridPart),
    Flat(FlatPart),
}

/// r on a uniform grid x_j = x0 + j·dx (m), linear in between, 0 outside.
#[derive(Debug, Clone, PartialEq)]
struct GridPart {
    x0_m: f64,
    inv_dx: f64,
    dx_m: f64,
    values_m: Vec<f64>,
}

#[derive(Debug, Clone, PartialEq)]
struct FlatPart {
    depth_half_m: f64,
    length_m: f64,
    k: f64,
    start_m: f64,
    period_m: Option<f64>,
}

/// A weld sampled on its grid: the filtered, detrended values (mm) at
/// u0 + j·g (profile x, mm), and the profile x of its anchor.
struct WeldGrid {
    u0: f64,
    g: f64,
    values_mm: Vec<f64>,
    anchor_u: f64,
}

impl Weld {
    /// The profile abscissa (mm, in the profile's own x) that the placement
    /// puts at the anchor: the deepest point of the filtered, detrended
    /// profile by default.
    pub fn anchor_profile_x_mm(&self) -> Result<f64, IrregularityError> {
        Ok(WeldGrid::of(self)?.anchor_u)
    }

    /// What placing this weld takes, from one sampling of its grid (a long
    /// profile is sampled once, not once a question).
    pub fn placement_facts(&self) -> Result<WeldPlacementFacts, IrregularityError> {
        let grid = WeldGrid::of(self)?;
        let deepest = grid
            .values_mm
            .iter()
            .enumerate()
            .fold((0, f64::NEG_INFINITY), |(bj, bv), (j, &v)| {
                if v > bv { (j, v) } else { (bj, bv) }
            })
            .0;
        let (lo, hi) = nonzero_span(&grid.values_mm);
        let at = |j: usize| {
            self.placement.anchor_m() + (grid.u0 + j as f64 * grid.g - grid.anchor_u) * 1e-3
        };
        Ok(WeldPlacementFacts {
            anchor_mm: grid.anchor_u,
            deepest_mm: grid.u0 + deepest as f64 * grid.g,
            support_m: (at(lo), at(hi)),
        })
    }
}

/// See [`Weld::placement_facts`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WeldPlacementFacts {
    /// Profile x of the anchor, mm.
    pub anchor_mm: f64,
    /// Profile x of the deepest filtered point, mm.
    pub deepest_mm: f64,
    /// Where along the track the filtered profile is non-zero, m (as
    /// [`RailProfile::support_m`] of this weld alone).
    pub support_m: (f64, f64),
}

/// The grid indices that keep one zero on each side of the non-zero part
/// of `values` (all of them when it is zero throughout).
fn nonzero_span(values: &[f64]) -> (usize, usize) {
    let (lo, hi) = match (
        values.iter().position(|&v| v != 0.0),
        values.iter().rposition(|&v| v != 0.0),
    ) {
        (Some(a), Some(b)) => (a.saturating_sub(1), (b + 1).min(values.len() - 1)),
        _ => (0, values.len() - 1),
    };
    if hi > lo {
        (lo, hi)
    } else {
        (0, values.len() - 1)
    }
}

impl WeldGrid {
    fn of(w: &Weld) -> Result<Self, IrregularityError> {
        w.placement.validate()?;
        let g = w.grid_step_mm;
        finite_where("grid_step_mm", g, g > 0.0, "must be finite and > 0")?;
        let (filtered, half) = w.filter.apply(&w.profile)?;
        let prof = match w.detrend {
            Detrend::None => filtered,
            Detrend::Chord => filtered.chord_removed(),
        };
        let x = prof.x_mm();
        let (first, last) = (x[0], x[x.len() - 1]);
        // Grid aligned on the first sample, covering the filtered support.
        let pad = (half / g).ceil();
        let points = ((last - first) / g).ceil() + 2.0 * pad + 1.0;
        if !points.is_finite() || points > MAX_GRID_POINTS as f64 {
            return Err(IrregularityError::TooManyGridPoints {
                points,
                max: MAX_GRID_POINTS,
            });
        }
        let points = points as usize;
        let u0 = first - pad * g;
        let cum = prof.cumulative();
        let (mut hi, mut lo) = (0usize, 0usize);
        let values_mm: Vec<f64> = (0..points)
            .map(|j| {
                let u = u0 + j as f64 * g;
                if half > 0.0 {
                    (prof.integral_to_sweep(&cum, u + half, &mut hi)
                        - prof.integral_to_sweep(&cum, u - half, &mut lo))
                        / (2.0 * half)
                } else {
                    prof.r_at_mm(u)
                }
            })
            .collect();
        let anchor_u = match w.anchor {
            WeldAnchor::Centre => 0.5 * (first + last),
            WeldAnchor::ProfileX { x_mm } => {
                if !(x_mm >= first && x_mm <= last) {
                    return Err(IrregularityError::AnchorOutsideProfile {
                        x_mm,
                        first_mm: first,
                        last_mm: last,
                    });
                }
                x_mm
            }
            WeldAnchor::DeepestPoint => {
                let (j, _) = values_mm.iter().enumerate().fold(
                    (0, f64::NEG_INFINITY),
                    |(bj, bv), (j, &v)| {
                        if v > bv { (j, v) } else { (bj, bv) }
                    },
                );
                u0 + j as f64 * g
            }
        };
        Ok(Self {
            u0,
            g,
            values_mm,
            anchor_u,
        })
    }
}

impl GridPart {
    fn from_weld(w: &Weld) -> Result<Self, IrregularityError> {
        let WeldGrid {
            u0,
            g,
            values_mm,
            anchor_u,
        } = WeldGrid::of(w)?;
        // Exactly-zero ends change nothing (r is zero outside the grid):
        // keep one zero on each side of the non-zero part, so that the
        // support is tight (shorter runs, an earlier start allowed after the
        // run-in) and every evaluation is unchanged.
        let (lo, hi) = nonzero_span(&values_mm);
        let dx_m = g * 1e-3;
        Ok(Self {
            x0_m: w.placement.anchor_m() + (u0 + lo as f64 * g - anchor_u) * 1e-3,
            inv_dx: 1.0 / dx_m,
            dx_m,
            values_m: values_mm[lo..=hi].iter().map(|v| v * 1e-3).collect(),
        })
    }

    #[inline]
    fn eval(&self, x_m: f64) -> f64 {
        let s = (x_m - self.x0_m) * self.inv_dx;
        let last = (self.values_m.len() - 1) as f64;
        if !(s >= 0.0 && s <= last) {
            return 0.0;
        }
        let j = (s as usize).min(self.values_m.len() - 2);
        let f = s - j as f64;
        self.values_m[j] + f * (self.values_m[j + 1] - self.values_m[j])
    }
}

impl FlatPart {
    #[inline]
    fn eval(&self, x_m: f64) -> f64 {
        let mut z = x_m - self.start_m;
        if z.is_nan() || z < 0.0 {
            return 0.0;
        }
        if let Some(p) = self.period_m {
            z -= (z / p).floor() * p;
        }
        if z <= self.length_m {
            self.depth_half_m * (1.0 - crate::math::cos(self.k * z))
        } else {
            0.0
        }
    }
}

impl RailProfile {
    /// A smooth rail (r = 0 everywhere).
    pub fn smooth() -> Self {
        Self { parts: Vec::new() }
    }

    /// Irregularity r at track position `x_m` (m), in m, **positive = dip**.
    /// O(1) per call (per component). Zero outside every component; 0 for a
    /// NaN input.
    #[inline]
    pub fn r_m(&self, x_m: f64) -> f64 {
        let mut r = 0.0;
        for p in &self.parts {
            r += match p {
                Part::Grid(g) => g.eval(x_m),
                Part::Flat(f) => f.eval(x_m),
            };
        }
        r
    }

    /// Track interval [start, end] (m) outside which r = 0, or `None` if r is
    /// zero everywhere; a repeating flat extends to +∞.
    pub fn support_m(&self) -> Option<(f64, f64)> {
        let mut acc: Option<(f64, f64)> = None;
        for p in &self.parts {
            let (a, b) = match p {
                Part::Grid(g) => (g.x0_m, g.x0_m + (g.values_m.len() - 1) as f64 * g.dx_m),
                Part::Flat(f) => (
                    f.start_m,
                    if f.period_m.is_some() {
                        f64::INFINITY
                    } else {
                        f.start_m + f.length_m
                    },
                ),
            };
            acc = Some(acc.map_or((a, b), |(lo, hi)| (lo.min(a), hi.max(b))));
        }
        acc
    }
}

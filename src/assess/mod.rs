//! Weld assessment: the geometry criteria an engineer accepting a
//! weld works with, beside the force the weld causes.
//!
//! **Sign conventions.** Profiles are the crate's [`MeasuredProfile`] (x in
//! mm, **r positive = dip**, paper Eq. 7). Straightedge readings follow the
//! measuring straightedges: **rail high positive, rail low negative**
//! (`peak_high_mm` ≥ 0, `dip_low_mm` ≤ 0). Filtered dips
//! ([`FilterDips`]) are in the r convention (dip positive). Every field name
//! carries its unit (`_mm`, `_mrad`, `_kmh`, `_kn`).
//!
//! **Pieces (public API, stable):**
//! - [`straightedge_1m`] / [`straightedge`] → [`StraightedgeReading`]: the
//!   deviation from a straightedge standing on its two feet at the ends of a
//!   1 m window centred on the weld (the chord of the surface at both
//!   feet); the weld is at the middle of the profile unless given. Shorter
//!   profiles are an error. [`StraightedgeReading::feet_mm`] gives the line
//!   to draw.
//! - [`gradient_index`] → [`GradientIndex`]: resample to 5 mm, 5-sample
//!   moving average, max |slope| in mrad and its x.
//! - [`rolling_circle`] (from [`crate::irregularity`], where the contact
//!   filters live): the path of a wheel of radius R rolling over the
//!   profile, exactly (upper envelope of circles, O(n·k)).
//! - [`ToleranceBands`] (straightedge bands by speed range) and
//!   [`GradientLimits`] (limit against speed, interpolated linearly in 1/V
//!   by default, clamped): editable JSON (`data/bands/*.json`), validated,
//!   each with a named `source`; [`Criteria::shipped`] loads the defaults.
//! - [`assess_geometry`] → [`Assessment`]: all geometry figures and the
//!   pass/fail verdicts at one speed.
//! - The dynamic figures (the max contact force over ≥ 9 weld positions in
//!   the sleeper bay at one speed) are the scenario's bay sweep,
//!   [`crate::scenario::bay_sweep`].
//!
//! ```
//! use wheelrail::assess::{Criteria, GeometryOptions, assess_geometry};
//! use wheelrail::irregularity::MeasuredProfile;
//! // A 0.15 mm deep, 200 mm long cosine dip in the middle of 1 m (dip positive).
//! let x: Vec<f64> = (0..=1000).map(f64::from).collect();
//! let r: Vec<f64> = x
//!     .iter()
//!     .map(|&x| {
//!         let u = x - 400.0;
//!         if (0.0..=200.0).contains(&u) {
//!             0.075 * (1.0 - (2.0 * std::f64::consts::PI * u / 200.0).cos())
//!         } else {
//!             0.0
//!         }
//!     })
//!     .collect();
//! let profile = MeasuredProfile::new(x, r).unwrap();
//! let criteria = Criteria::shipped().unwrap();
//! let a = assess_geometry(&profile, 120.0, &criteria, &GeometryOptions::default()).unwrap();
//! assert!((a.straightedge.dip_low_mm + 0.15).abs() < 1e-12); // rail low: −0.15 mm
//! assert!(a.straightedge_pass); // within −0.2/+0.3 mm below 160 km/h
//! let a = assess_geometry(&profile, 200.0, &criteria, &GeometryOptions::default()).unwrap();
//! assert!(!a.straightedge_pass); // −0.0/+0.3 mm at or above 160 km/h
//! ```

mod error;
mod geometry;
mod limits;

pub mod p2;
pub mod sites;

pub use crate::irregularity::{DEFAULT_WHEEL_RADIUS_MM, MAX_ROLLING_CIRCLE_PAIRS, rolling_circle};
pub use error::AssessError;
pub use geometry::{
    GRADIENT_AVERAGE_SAMPLES, GRADIENT_STEP_MM, GradientIndex, STRAIGHTEDGE_BASE_MM,
    StraightedgeReading, gradient_index, straightedge, straightedge_1m,
};
pub use limits::{
    DEFAULT_BANDS_JSON, DEFAULT_GRADIENT_LIMITS_JSON, GradientLimitPoint, GradientLimits,
    GradientLimitsDocument, LIMITS_SCHEMA_VERSION, SpeedInterpolation, ToleranceBand,
    ToleranceBands, ToleranceBandsDocument,
};

use crate::irregularity::{
    ContactFilter, Detrend, Irregularity, MeasuredProfile, Placement, Weld, WeldAnchor,
};
use error::check;
use serde::{Deserialize, Serialize};

/// The acceptance criteria: tolerance bands and gradient limits.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Criteria {
    /// Straightedge bands by speed range.
    pub bands: ToleranceBands,
    /// Gradient-index limit against speed.
    pub gradient_limits: GradientLimits,
}

/// The acceptance criteria as written (a scenario, an edit on the page), not
/// yet validated: [`CriteriaDocument::validated`] checks both documents and
/// names the field at fault.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CriteriaDocument {
    /// Straightedge bands by speed range.
    pub bands: ToleranceBandsDocument,
    /// Gradient-index limit against speed.
    pub gradient_limits: GradientLimitsDocument,
}

impl From<&Criteria> for CriteriaDocument {
    fn from(c: &Criteria) -> Self {
        Self {
            bands: (&c.bands).into(),
            gradient_limits: (&c.gradient_limits).into(),
        }
    }
}

impl CriteriaDocument {
    /// The validated criteria, or the document (`"bands"`,
    /// `"gradient_limits"`) and the error naming the field inside it.
    pub fn validated(&self) -> Result<Criteria, (&'static str, AssessError)> {
        Ok(Criteria {
            bands: ToleranceBands::try_from(self.bands.clone()).map_err(|e| ("bands", e))?,
            gradient_limits: GradientLimits::try_from(self.gradient_limits.clone())
                .map_err(|e| ("gradient_limits", e))?,
        })
    }
}

impl Criteria {
    /// The shipped defaults, `data/bands/flash-butt-1m.json` and
    /// `data/bands/gradient-index.json` (see their `source`).
    pub fn shipped() -> Result<Self, AssessError> {
        Ok(Self {
            bands: ToleranceBands::shipped()?,
            gradient_limits: GradientLimits::shipped()?,
        })
    }
}

/// Where the straightedge sits and the two contact filters compared by
/// [`FilterDips`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct GeometryOptions {
    /// Weld centre, profile x, mm: the straightedge is centred on it;
    /// `None` (default) = the middle of the profile.
    pub weld_x_mm: Option<f64>,
    /// Moving-average length L, mm (the paper's 25 mm, Section 5; > 0).
    pub moving_average_mm: f64,
    /// Rolling-circle wheel radius R, mm (> 0; default 460 mm).
    pub wheel_radius_mm: f64,
}

impl Default for GeometryOptions {
    fn default() -> Self {
        Self {
            weld_x_mm: None,
            moving_average_mm: ContactFilter::PAPER_LENGTH_MM,
            wheel_radius_mm: DEFAULT_WHEEL_RADIUS_MM,
        }
    }
}

/// The deepest point the wheel sees under each contact filter, after the
/// chord between the profile's end points is removed (as the simulation
/// does, [`Detrend::Chord`]). **Dip positive** (r convention), mm.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FilterDips {
    /// max r of the unfiltered profile, mm (dip positive).
    pub dip_raw_mm: f64,
    /// max r after the moving average over L, evaluated exactly on a 1 mm
    /// grid ([`ContactFilter::MovingAverage`]), mm (dip positive).
    pub dip_moving_average_mm: f64,
    /// max r of the rolling-circle path ([`rolling_circle`]), mm (dip positive).
    pub dip_rolling_circle_mm: f64,
    /// Moving-average length L used, mm.
    pub moving_average_mm: f64,
    /// Wheel radius R used, mm.
    pub wheel_radius_mm: f64,
}

/// Computes [`FilterDips`] of `profile`.
pub fn filter_dips(
    profile: &MeasuredProfile,
    options: &GeometryOptions,
) -> Result<FilterDips, AssessError> {
    let l = check(
        "moving_average_mm",
        options.moving_average_mm,
        options.moving_average_mm > 0.0,
        "must be finite and > 0",
    )?;
    let detrended = profile.chord_removed();
    let max = |v: &[f64]| v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let dip_raw_mm = max(detrended.r_mm());
    let dip_rolling_circle_mm = max(rolling_circle(&detrended, options.wheel_radius_mm)?.r_mm());
    // The crate's exact moving average (integral of the piecewise-linear,
    // zero-extended profile), prepared on a 1 mm grid with the profile's
    // first sample at track x = 0.
    let first = profile.x_mm()[0];
    let weld = Weld {
        profile: detrended,
        detrend: Detrend::None,
        filter: ContactFilter::MovingAverage { length_mm: l },
        anchor: WeldAnchor::ProfileX { x_mm: first },
        placement: Placement::new(1.0, 0.0, 0, 0.0)?,
        grid_step_mm: 1.0,
    };
    let rail = Irregularity::Weld(weld).prepare()?;
    let steps = (profile.length_mm() + l).ceil() as usize;
    let dip_moving_average_mm = (0..=steps)
        .map(|k| rail.r_m((k as f64 - 0.5 * l) * 1e-3) * 1e3)
        .fold(f64::NEG_INFINITY, f64::max);
    Ok(FilterDips {
        dip_raw_mm,
        dip_moving_average_mm,
        dip_rolling_circle_mm,
        moving_average_mm: l,
        wheel_radius_mm: options.wheel_radius_mm,
    })
}

/// The geometry assessment of one weld at one line speed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Assessment {
    /// Line speed V, km/h.
    pub speed_kmh: f64,
    /// Straightedge reading (rail high +, rail low −) on the bands' base.
    pub straightedge: StraightedgeReading,
    /// The tolerance band applying at V.
    pub band: ToleranceBand,
    /// The bands' source.
    pub band_source: String,
    /// dip_low_min_mm ≤ dip_low_mm: the rail-low side is within the band.
    pub dip_low_pass: bool,
    /// peak_high_mm ≤ peak_high_max_mm: the rail-high side is within the band.
    pub peak_high_pass: bool,
    /// Both sides within the band.
    pub straightedge_pass: bool,
    /// Smallest margin to the band, mm: min(peak_high_max − peak_high,
    /// dip_low − dip_low_min); negative = out of tolerance by that much.
    pub straightedge_margin_mm: f64,
    /// Gradient index.
    pub gradient: GradientIndex,
    /// The gradient limit at V, mrad.
    pub gradient_limit_mrad: f64,
    /// The gradient limits' source.
    pub gradient_source: String,
    /// max_abs_slope_mrad ≤ gradient_limit_mrad.
    pub gradient_pass: bool,
    /// Dips under the two contact filters (dip positive).
    pub filters: FilterDips,
    /// Both criteria pass.
    pub pass: bool,
}

/// Assesses the geometry of `profile` at `speed_kmh` (> 0) against
/// `criteria`: straightedge on the bands' base centred on
/// `options.weld_x_mm`, gradient index, filtered dips, and the verdicts.
pub fn assess_geometry(
    profile: &MeasuredProfile,
    speed_kmh: f64,
    criteria: &Criteria,
    options: &GeometryOptions,
) -> Result<Assessment, AssessError> {
    let band = *criteria.bands.band_for(speed_kmh)?;
    let gradient_limit_mrad = criteria.gradient_limits.limit_mrad(speed_kmh)?;
    let se = straightedge(profile, criteria.bands.base_mm, options.weld_x_mm)?;
    let gradient = gradient_index(profile)?;
    let straightedge_margin_mm =
        (band.peak_high_max_mm - se.peak_high_mm).min(se.dip_low_mm - band.dip_low_min_mm);
    let dip_low_pass = se.dip_low_mm >= band.dip_low_min_mm;
    let peak_high_pass = se.peak_high_mm <= band.peak_high_max_mm;
    let straightedge_pass = dip_low_pass && peak_high_pass;
    let gradient_pass = gradient.max_abs_slope_mrad <= gradient_limit_mrad;
    Ok(Assessment {
        speed_kmh,
        straightedge: se,
        band,
        band_source: criteria.bands.source.clone(),
        dip_low_pass,
        peak_high_pass,
        straightedge_pass,
        straightedge_margin_mm,
        gradient,
        gradient_limit_mrad,
        gradient_source: criteria.gradient_limits.source.clone(),
        gradient_pass,
        filters: filter_dips(profile, options)?,
        pass: straightedge_pass && gradient_pass,
    })
}

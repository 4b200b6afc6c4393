//! The acceptance criteria the user can edit: straightedge tolerance bands by
//! speed range, and the speed-dependent gradient-index limit. Both are JSON
//! documents (`data/bands/*.json`) with a `schema_version` and a named
//! `source`; the shipped defaults say where their values come from.

use super::error::{AssessError, check, from_json};
use serde::{Deserialize, Serialize};

/// The `schema_version` this build reads and writes.
pub const LIMITS_SCHEMA_VERSION: u32 = 1;

/// The shipped tolerance bands (the text of `data/bands/flash-butt-1m.json`).
pub const DEFAULT_BANDS_JSON: &str = include_str!("../../data/bands/flash-butt-1m.json");

/// The shipped gradient limits (the text of `data/bands/gradient-index.json`).
pub const DEFAULT_GRADIENT_LIMITS_JSON: &str = include_str!("../../data/bands/gradient-index.json");

/// One speed range of [`ToleranceBands`]: accept when
/// `dip_low_min_mm` ≤ dip_low and peak_high ≤ `peak_high_max_mm` (straightedge
/// convention: rail high +, rail low −).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ToleranceBand {
    /// Lowest speed of the range (inclusive), km/h.
    pub from_kmh: f64,
    /// Highest speed (exclusive), km/h; `None` (JSON `null`) = no upper end
    /// (last band only).
    pub to_kmh: Option<f64>,
    /// Lowest reading allowed, **rail low, ≤ 0**, mm (−0.2 = a dip of up to 0.2 mm).
    pub dip_low_min_mm: f64,
    /// Highest reading allowed, **rail high, ≥ 0**, mm.
    pub peak_high_max_mm: f64,
}

impl ToleranceBand {
    /// Whether `speed_kmh` lies in [from_kmh, to_kmh).
    pub fn covers(&self, speed_kmh: f64) -> bool {
        speed_kmh >= self.from_kmh && self.to_kmh.is_none_or(|t| speed_kmh < t)
    }
}

/// Straightedge tolerance bands by speed range, on a base of `base_mm`.
///
/// Valid when: `schema_version` is 1; `source` is not empty; `base_mm` > 0;
/// at least one band; every `from_kmh` ≥ 0 and finite; each band's
/// `to_kmh` > `from_kmh`; each band starts where the previous one ends (no
/// gap, no overlap); only the last band may be open (`to_kmh: null`);
/// `dip_low_min_mm` ≤ 0 ≤ `peak_high_max_mm` (the straightedge reads 0 at
/// its feet, so a band excluding 0 could pass nothing).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "ToleranceBandsDocument")]
pub struct ToleranceBands {
    /// Document version, [`LIMITS_SCHEMA_VERSION`].
    pub schema_version: u32,
    /// Where the values come from (shown with every result).
    pub source: String,
    /// Straightedge base, mm.
    pub base_mm: f64,
    /// The ranges, by increasing speed.
    pub bands: Vec<ToleranceBand>,
}

/// A tolerance-bands document as written (in a file, a scenario, an edit on
/// the page), not yet validated: [`ToleranceBands::try_from`] checks it and
/// names the field at fault.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ToleranceBandsDocument {
    /// Document version.
    pub schema_version: u32,
    /// Where the values come from.
    pub source: String,
    /// Straightedge base, mm.
    pub base_mm: f64,
    /// The ranges.
    pub bands: Vec<ToleranceBand>,
}

impl From<&ToleranceBands> for ToleranceBandsDocument {
    fn from(b: &ToleranceBands) -> Self {
        Self {
            schema_version: b.schema_version,
            source: b.source.clone(),
            base_mm: b.base_mm,
            bands: b.bands.clone(),
        }
    }
}

impl TryFrom<ToleranceBandsDocument> for ToleranceBands {
    type Error = AssessError;
    fn try_from(raw: ToleranceBandsDocument) -> Result<Self, AssessError> {
        let b = ToleranceBands {
            schema_version: raw.schema_version,
            source: raw.source,
            base_mm: raw.base_mm,
            bands: raw.bands,
        };
        b.validate()?;
        Ok(b)
    }
}

fn check_schema(document: &'static str, found: u32) -> Result<(), AssessError> {
    if found == LIMITS_SCHEMA_VERSION {
        Ok(())
    } else {
        Err(AssessError::SchemaVersion {
            document,
            found,
            expected: LIMITS_SCHEMA_VERSION,
        })
    }
}

fn check_source(source: &str) -> Result<(), AssessError> {
    if source.trim().is_empty() {
        Err(AssessError::Empty {
            field: "source".into(),
            reason: "name where the values come from",
        })
    } else {
        Ok(())
    }
}

impl ToleranceBands {
    /// Parses and validates a bands document (see the type docs).
    pub fn from_json(text: &str) -> Result<Self, AssessError> {
        from_json("tolerance bands", text)
    }

    /// Checks the rules in the type docs.
    pub fn validate(&self) -> Result<(), AssessError> {
        check_schema("tolerance bands", self.schema_version)?;
        check_source(&self.source)?;
        check(
            "base_mm",
            self.base_mm,
            self.base_mm > 0.0,
            "must be finite and > 0",
        )?;
        if self.bands.is_empty() {
            return Err(AssessError::Empty {
                field: "bands".into(),
                reason: "need at least one speed range",
            });
        }
        let last = self.bands.len() - 1;
        for (i, b) in self.bands.iter().enumerate() {
            let f = |name: &str| format!("bands[{i}].{name}");
            check(
                f("from_kmh"),
                b.from_kmh,
                b.from_kmh >= 0.0,
                "must be finite and ≥ 0",
            )?;
            if i > 0 {
                // The previous band is closed (checked below on its turn).
                let expected = self.bands[i - 1].to_kmh.unwrap_or(f64::INFINITY);
                if b.from_kmh != expected {
                    return Err(AssessError::SpeedRangeNotContiguous {
                        field: f("from_kmh"),
                        found_kmh: b.from_kmh,
                        expected_kmh: expected,
                    });
                }
            }
            match b.to_kmh {
                Some(t) => {
                    check(
                        f("to_kmh"),
                        t,
                        t > b.from_kmh,
                        "must be finite and > from_kmh",
                    )?;
                }
                None if i < last => {
                    return Err(AssessError::OpenRangeNotLast { field: f("to_kmh") });
                }
                None => {}
            }
            check(
                f("dip_low_min_mm"),
                b.dip_low_min_mm,
                b.dip_low_min_mm <= 0.0,
                "must be finite and ≤ 0 (rail low is negative)",
            )?;
            check(
                f("peak_high_max_mm"),
                b.peak_high_max_mm,
                b.peak_high_max_mm >= 0.0,
                "must be finite and ≥ 0 (rail high is positive)",
            )?;
        }
        Ok(())
    }

    /// The band covering `speed_kmh` (ranges are [from, to)): at 160 km/h
    /// the band starting at 160 applies, at 159 the one below.
    pub fn band_for(&self, speed_kmh: f64) -> Result<&ToleranceBand, AssessError> {
        check(
            "speed_kmh",
            speed_kmh,
            speed_kmh > 0.0,
            "must be finite and > 0",
        )?;
        self.bands
            .iter()
            .find(|b| b.covers(speed_kmh))
            .ok_or_else(|| AssessError::SpeedNotCovered {
                speed_kmh,
                from_kmh: self.bands.first().map_or(f64::NAN, |b| b.from_kmh),
                to_kmh: self
                    .bands
                    .last()
                    .map_or(f64::NAN, |b| b.to_kmh.unwrap_or(f64::INFINITY)),
            })
    }

    /// The shipped bands ([`DEFAULT_BANDS_JSON`]): −0.2/+0.3 mm below
    /// 160 km/h and −0.0/+0.3 mm at or above, on a 1 m base: example
    /// acceptance values for new flash-butt welds, to be replaced by an
    /// administration's table (not an EN standard).
    pub fn shipped() -> Result<Self, AssessError> {
        Self::from_json(DEFAULT_BANDS_JSON)
    }
}

/// How [`GradientLimits`] interpolates between its points.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SpeedInterpolation {
    /// Linear in 1/V between neighbours (default):
    /// g(V) = g₀ + (g₁ − g₀)·(1/V − 1/V₀)/(1/V₁ − 1/V₀).
    /// The dynamic force a short ramp of angle α causes grows about as α·V
    /// (the P2 force of a dipped joint, Jenkins et al. 1974, is linear in
    /// α·V), so a limit meant to hold the force roughly constant falls like
    /// 1/V; interpolating in 1/V follows that shape between the table's
    /// points, where linear in V would be too lenient at intermediate speeds.
    #[default]
    LinearInInverseSpeed,
    /// Linear in ln V between neighbours.
    LinearInLogSpeed,
    /// Linear in V between neighbours.
    LinearInSpeed,
}

impl std::fmt::Display for SpeedInterpolation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            SpeedInterpolation::LinearInInverseSpeed => "linear in 1/V",
            SpeedInterpolation::LinearInLogSpeed => "linear in log V",
            SpeedInterpolation::LinearInSpeed => "linear in V",
        })
    }
}

/// One point of [`GradientLimits`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GradientLimitPoint {
    /// Speed V, km/h (> 0).
    pub speed_kmh: f64,
    /// Largest gradient index allowed at V, mrad (> 0).
    pub limit_mrad: f64,
}

/// The gradient-index limit as a function of line speed: a table of points
/// (speeds strictly increasing, limits > 0, all finite), interpolated by
/// `interpolation` and **clamped** outside the table (the first point's
/// limit below it, the last's above it).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "GradientLimitsDocument")]
pub struct GradientLimits {
    /// Document version, [`LIMITS_SCHEMA_VERSION`].
    pub schema_version: u32,
    /// Where the values come from.
    pub source: String,
    /// Interpolation between points (default linear in 1/V).
    pub interpolation: SpeedInterpolation,
    /// The table, by increasing speed.
    pub points: Vec<GradientLimitPoint>,
}

/// A gradient-limits document as written, not yet validated:
/// [`GradientLimits::try_from`] checks it and names the field at fault.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GradientLimitsDocument {
    /// Document version.
    pub schema_version: u32,
    /// Where the values come from.
    pub source: String,
    /// Interpolation between points.
    #[serde(default)]
    pub interpolation: SpeedInterpolation,
    /// The table.
    pub points: Vec<GradientLimitPoint>,
}

impl From<&GradientLimits> for GradientLimitsDocument {
    fn from(g: &GradientLimits) -> Self {
        Self {
            schema_version: g.schema_version,
            source: g.source.clone(),
            interpolation: g.interpolation,
            points: g.points.clone(),
        }
    }
}

impl TryFrom<GradientLimitsDocument> for GradientLimits {
    type Error = AssessError;
    fn try_from(raw: GradientLimitsDocument) -> Result<Self, AssessError> {
        let g = GradientLimits {
            schema_version: raw.schema_version,
            source: raw.source,
            interpolation: raw.interpolation,
            points: raw.points,
        };
        g.validate()?;
        Ok(g)
    }
}

impl GradientLimits {
    /// Parses and validates a gradient-limit document.
    pub fn from_json(text: &str) -> Result<Self, AssessError> {
        from_json("gradient limits", text)
    }

    /// Checks the rules in the type docs.
    pub fn validate(&self) -> Result<(), AssessError> {
        check_schema("gradient limits", self.schema_version)?;
        check_source(&self.source)?;
        if self.points.is_empty() {
            return Err(AssessError::Empty {
                field: "points".into(),
                reason: "need at least one (speed_kmh, limit_mrad) point",
            });
        }
        for (i, p) in self.points.iter().enumerate() {
            check(
                format!("points[{i}].speed_kmh"),
                p.speed_kmh,
                p.speed_kmh > 0.0,
                "must be finite and > 0",
            )?;
            check(
                format!("points[{i}].limit_mrad"),
                p.limit_mrad,
                p.limit_mrad > 0.0,
                "must be finite and > 0",
            )?;
            if i > 0 && p.speed_kmh <= self.points[i - 1].speed_kmh {
                return Err(AssessError::SpeedsNotIncreasing {
                    field: format!("points[{i}].speed_kmh"),
                    found_kmh: p.speed_kmh,
                    previous_kmh: self.points[i - 1].speed_kmh,
                });
            }
        }
        Ok(())
    }

    /// The limit at `speed_kmh` (> 0), mrad: interpolated between the
    /// neighbouring points, clamped outside the table.
    pub fn limit_mrad(&self, speed_kmh: f64) -> Result<f64, AssessError> {
        let v = check(
            "speed_kmh",
            speed_kmh,
            speed_kmh > 0.0,
            "must be finite and > 0",
        )?;
        let p = &self.points;
        let (Some(first), Some(last)) = (p.first(), p.last()) else {
            return Err(AssessError::Empty {
                field: "points".into(),
                reason: "need at least one (speed_kmh, limit_mrad) point",
            });
        };
        if v <= first.speed_kmh {
            return Ok(first.limit_mrad);
        }
        if v >= last.speed_kmh {
            return Ok(last.limit_mrad);
        }
        let j = p
            .partition_point(|q| q.speed_kmh <= v)
            .clamp(1, p.len() - 1);
        let (a, b) = (p[j - 1], p[j]);
        let map = |s: f64| match self.interpolation {
            SpeedInterpolation::LinearInInverseSpeed => 1.0 / s,
            SpeedInterpolation::LinearInLogSpeed => s.ln(),
            SpeedInterpolation::LinearInSpeed => s,
        };
        let t = (map(v) - map(a.speed_kmh)) / (map(b.speed_kmh) - map(a.speed_kmh));
        Ok(a.limit_mrad + t * (b.limit_mrad - a.limit_mrad))
    }

    /// The shipped limits ([`DEFAULT_GRADIENT_LIMITS_JSON`]): 3.2 mrad at
    /// 40 km/h and 1.0 mrad at 300 km/h, linear in 1/V; source: published
    /// limits of Steenbergen & Esveld, Proc. IMechE Part F 220 (2006), as
    /// introduced by ProRail (2005).
    pub fn shipped() -> Result<Self, AssessError> {
        Self::from_json(DEFAULT_GRADIENT_LIMITS_JSON)
    }
}

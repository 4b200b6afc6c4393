//! Local track deviations: supports near a weld that differ from the track's
//! nominal one (a voided sleeper, a worn pad, a stiffer sleeper), declared in
//! a file in interface units,
//!
//! `{"schema_version": 1, "supports": [{"relative_sleeper": 0,
//!   "ballast_stiffness_factor": 0.1, "ballast_damping_factor": 0.1}]}`.
//!
//! Each support names its sleeper relative to a reference sleeper (0 that
//! sleeper, −1 the one before, +1 the one after) and changes any of the pad
//! stiffness and damping, the ballast stiffness and damping and the
//! half-sleeper mass, each either as a factor on the nominal value or as an
//! absolute value (kN/mm, kN·s/m, kg), never both. `"preset": "voided"` is a
//! voided (hanging) sleeper: ballast stiffness and damping × 0.1
//! ([`VOIDED_BALLAST_FACTOR`]). Linear only: a true gap under the sleeper
//! would need a contact nonlinearity in the support.
//!
//! [`Deviations::supports_at`] resolves the file against a track and the
//! reference sleeper's index k₀ into [`SupportOverrides`] (factors, SI-free),
//! which the receptance models and the FE reference take.

use super::{SpringDamping, SpringScale, SupportOverrides, SupportScale, Track};
use crate::input::{Field, InputError};
use serde::{Deserialize, Serialize};
use std::ops::RangeInclusive;

/// The schema version of deviations files.
pub const DEVIATIONS_SCHEMA_VERSION: u32 = 1;

/// The ballast stiffness and damping factor of the "voided" preset (-): a
/// sleeper hanging over a void keeps a tenth of its ballast support.
pub const VOIDED_BALLAST_FACTOR: f64 = 0.1;

/// The version of [`Deviations::canonical`]'s encoding: a change of the
/// encoding changes it, and with it every key built on it.
pub const CANONICAL_ENCODING_VERSION: u32 = 1;

/// A named support condition.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Preset {
    /// A voided (hanging) sleeper: ballast stiffness and damping ×
    /// [`VOIDED_BALLAST_FACTOR`].
    Voided,
}

impl Preset {
    /// Its name in a file: "voided".
    pub fn name(self) -> &'static str {
        match self {
            Preset::Voided => "voided",
        }
    }
}

/// What a deviating support is, in one word (its mark on a chart).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SupportCondition {
    /// The "voided" preset, with or without other changes.
    Voided,
    /// Some other value changed.
    Changed,
    /// Nothing given: the track's own support.
    Nominal,
}

impl SupportCondition {
    /// The word: "voided", "changed" or "nominal".
    pub fn name(self) -> &'static str {
        match self {
            SupportCondition::Voided => "voided",
            SupportCondition::Changed => "changed",
            SupportCondition::Nominal => "nominal",
        }
    }
}

/// One support that differs from the nominal one. Every change is optional;
/// for each quantity give a factor or an absolute value, not both.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct SupportDeviation {
    /// The sleeper, counted from the reference sleeper (0 = it, −1 the one
    /// before, +1 the one after).
    pub relative_sleeper: i64,
    /// A named condition; it sets the ballast factors, so the ballast
    /// fields are then refused.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub preset: Option<Preset>,
    /// Pad stiffness factor (-), > 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pad_stiffness_factor: Option<f64>,
    /// Pad stiffness, kN/mm, > 0 (replaces the track's `pad.stiffness_n_per_m`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pad_stiffness_kn_per_mm: Option<f64>,
    /// Pad damping factor (-), ≥ 0: scales the dissipative part (kη, c or
    /// the Maxwell branches).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pad_damping_factor: Option<f64>,
    /// Pad viscous damping, kN·s/m, ≥ 0 (a track with viscous pad damping).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pad_damping_kn_s_per_m: Option<f64>,
    /// Ballast stiffness factor (-), > 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ballast_stiffness_factor: Option<f64>,
    /// Ballast stiffness, kN/mm, > 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ballast_stiffness_kn_per_mm: Option<f64>,
    /// Ballast damping factor (-), ≥ 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ballast_damping_factor: Option<f64>,
    /// Ballast viscous damping, kN·s/m, ≥ 0 (a track with viscous ballast
    /// damping).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ballast_damping_kn_s_per_m: Option<f64>,
    /// Half-sleeper mass factor (-), > 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sleeper_mass_factor: Option<f64>,
    /// Half-sleeper mass (under one rail), kg, > 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sleeper_mass_kg: Option<f64>,
}

/// The fields of a [`SupportDeviation`] as written in JSON: the sleeper,
/// the preset and the two fields of each of [`QUANTITIES`].
const SUPPORT_FIELDS: &[&str] = &[
    "relative_sleeper",
    "preset",
    QUANTITIES[0].factor.path,
    QUANTITIES[0].absolute.path,
    QUANTITIES[1].factor.path,
    QUANTITIES[1].absolute.path,
    QUANTITIES[2].factor.path,
    QUANTITIES[2].absolute.path,
    QUANTITIES[3].factor.path,
    QUANTITIES[3].absolute.path,
    QUANTITIES[4].factor.path,
    QUANTITIES[4].absolute.path,
];

/// Read by hand, as the derived reader would (unknown and repeated fields
/// refused, `relative_sleeper` required, the others optional or `null`),
/// in a third of its code: the page's module carries it.
impl<'de> Deserialize<'de> for SupportDeviation {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::{Error, MapAccess, Visitor};
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = SupportDeviation;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a support deviation")
            }
            fn visit_map<A: MapAccess<'de>>(
                self,
                mut map: A,
            ) -> Result<SupportDeviation, A::Error> {
                let mut out = SupportDeviation::default();
                let (mut sleeper, mut preset_seen) = (None, false);
                while let Some(key) = map.next_key::<String>()? {
                    let repeated = || A::Error::custom(format!("duplicate field `{key}`"));
                    let slot = match key.as_str() {
                        "relative_sleeper" => {
                            if sleeper.is_some() {
                                return Err(repeated());
                            }
                            sleeper = Some(map.next_value::<i64>()?);
                            continue;
                        }
                        "preset" => {
                            if preset_seen {
                                return Err(repeated());
                            }
                            preset_seen = true;
                            out.preset = map.next_value::<Option<Preset>>()?;
                            continue;
                        }
                        other => match out
                            .values_mut()
                            .into_iter()
                            .zip(QUANTITIES.iter())
                            .flat_map(|((f, a), q)| [(f, q.factor.path), (a, q.absolute.path)])
                            .find(|(_, name)| *name == other)
                        {
                            Some((slot, _)) => slot,
                            None => return Err(A::Error::unknown_field(other, SUPPORT_FIELDS)),
                        },
                    };
                    if slot.is_some() {
                        return Err(repeated());
                    }
                    *slot = map.next_value::<Option<f64>>()?;
                }
                out.relative_sleeper =
                    sleeper.ok_or_else(|| A::Error::missing_field("relative_sleeper"))?;
                Ok(out)
            }
        }
        d.deserialize_map(V)
    }
}

/// A deviations file.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Deviations {
    /// [`DEVIATIONS_SCHEMA_VERSION`].
    pub schema_version: u32,
    /// The supports that differ, each sleeper at most once.
    pub supports: Vec<SupportDeviation>,
}

/// Why a deviations file is refused. Each names the field path (e.g.
/// `supports[1].ballast_stiffness_factor`).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DeviationError {
    /// Not valid JSON for this schema (an unknown field, a wrong type).
    #[error("deviations file is not valid JSON for this schema: {0}")]
    Parse(String),
    /// Another schema version.
    #[error("deviations schema_version {found} is not supported (expected {expected})")]
    SchemaVersion {
        /// The file's version.
        found: u32,
        /// The supported one.
        expected: u32,
    },
    /// A value out of range, in its interface unit.
    #[error("{}: {}", .0.field(), .0)]
    Input(#[from] InputError),
    /// A factor and an absolute value for the same quantity.
    #[error("{path}: give {factor} or {absolute}, not both")]
    Both {
        /// The support, e.g. `supports[0]`.
        path: String,
        /// The factor field.
        factor: &'static str,
        /// The absolute field.
        absolute: &'static str,
    },
    /// A preset together with a field it sets.
    #[error("{path}.{field}: the preset {preset:?} sets it already")]
    PresetConflict {
        /// The support.
        path: String,
        /// The conflicting field.
        field: &'static str,
        /// The preset.
        preset: Preset,
    },
    /// The same sleeper twice.
    #[error("{path}.relative_sleeper = {sleeper}: sleeper already given at supports[{first}]")]
    Duplicate {
        /// The later support.
        path: String,
        /// Its relative sleeper.
        sleeper: i64,
        /// The index of the first one.
        first: usize,
    },
    /// A sleeper outside the range the caller allows.
    #[error("{path}.relative_sleeper = {sleeper}: must be between {min} and {max}")]
    SleeperOutOfRange {
        /// The support.
        path: String,
        /// Its relative sleeper.
        sleeper: i64,
        /// Lowest allowed.
        min: i64,
        /// Highest allowed.
        max: i64,
    },
    /// An absolute damping the track's damping cannot take as a factor.
    #[error("{field}: {reason}")]
    Damping {
        /// The field, e.g. `supports[0].pad_damping_kn_s_per_m`.
        field: String,
        /// Why.
        reason: &'static str,
    },
}

impl DeviationError {
    /// The field path the error is about.
    pub fn field(&self) -> String {
        match self {
            DeviationError::Parse(_) => String::new(),
            DeviationError::SchemaVersion { .. } => "schema_version".into(),
            DeviationError::Input(e) => e.field().to_string(),
            DeviationError::Both { path, factor, .. } => format!("{path}.{factor}"),
            DeviationError::PresetConflict { path, field, .. } => format!("{path}.{field}"),
            DeviationError::Duplicate { path, .. }
            | DeviationError::SleeperOutOfRange { path, .. } => format!("{path}.relative_sleeper"),
            DeviationError::Damping { field, .. } => field.clone(),
        }
    }
}

/// One quantity of a support: its factor field, its absolute field (with
/// the factor from the interface unit to SI), and whether zero is allowed.
pub struct Quantity {
    /// The factor field (-).
    pub factor: Field,
    /// The absolute field, in its interface unit (its label names the
    /// quantity in words: "pad stiffness").
    pub absolute: Field,
    /// Interface unit → SI.
    pub to_si: f64,
    /// Whether 0 is allowed (a damping), else the value must be > 0.
    pub zero_allowed: bool,
}

const PAD_K: Quantity = Quantity {
    factor: Field::new("pad_stiffness_factor", "pad stiffness factor", ""),
    absolute: Field::new("pad_stiffness_kn_per_mm", "pad stiffness", "kN/mm"),
    to_si: 1e6,
    zero_allowed: false,
};
const PAD_C: Quantity = Quantity {
    factor: Field::new("pad_damping_factor", "pad damping factor", ""),
    absolute: Field::new("pad_damping_kn_s_per_m", "pad damping", "kN·s/m"),
    to_si: 1e3,
    zero_allowed: true,
};
const BALLAST_K: Quantity = Quantity {
    factor: Field::new("ballast_stiffness_factor", "ballast stiffness factor", ""),
    absolute: Field::new("ballast_stiffness_kn_per_mm", "ballast stiffness", "kN/mm"),
    to_si: 1e6,
    zero_allowed: false,
};
const BALLAST_C: Quantity = Quantity {
    factor: Field::new("ballast_damping_factor", "ballast damping factor", ""),
    absolute: Field::new("ballast_damping_kn_s_per_m", "ballast damping", "kN·s/m"),
    to_si: 1e3,
    zero_allowed: true,
};
const MASS: Quantity = Quantity {
    factor: Field::new("sleeper_mass_factor", "sleeper mass factor", ""),
    absolute: Field::new("sleeper_mass_kg", "sleeper mass", "kg"),
    to_si: 1.0,
    zero_allowed: false,
};

/// The quantities of a support, in their one fixed order: the file's
/// fields, the description ([`SupportDeviation::describe`]), the canonical
/// encoding ([`Deviations::canonical`]) and the reader all take them from
/// here.
pub const QUANTITIES: [Quantity; 5] = [PAD_K, PAD_C, BALLAST_K, BALLAST_C, MASS];

/// What a quantity's nominal SI value is, so that an absolute value becomes a
/// factor: `Some(v)` (v > 0), or `None` with the reason it cannot.
type Nominal = Result<f64, &'static str>;

impl Quantity {
    /// The factor this support gives the quantity (1 when neither field is
    /// given), checked.
    fn resolve(
        &self,
        path: &str,
        factor: Option<f64>,
        absolute: Option<f64>,
        nominal: impl Fn() -> Nominal,
    ) -> Result<f64, DeviationError> {
        let check = |f: &Field, v: f64| {
            let r = if self.zero_allowed {
                f.non_negative(v)
            } else {
                f.positive(v)
            };
            r.map_err(|e| DeviationError::Input(e.at(format!("{path}.{}", f.path))))
        };
        match (factor, absolute) {
            (Some(_), Some(_)) => Err(DeviationError::Both {
                path: path.to_string(),
                factor: self.factor.path,
                absolute: self.absolute.path,
            }),
            (Some(f), None) => check(&self.factor, f),
            (None, Some(a)) => {
                let a = check(&self.absolute, a)?;
                let n = nominal().map_err(|reason| DeviationError::Damping {
                    field: format!("{path}.{}", self.absolute.path),
                    reason,
                })?;
                Ok(a * self.to_si / n)
            }
            (None, None) => Ok(1.0),
        }
    }
}

/// The nominal dashpot of a spring (N·s/m), if it is viscous and > 0.
fn viscous(d: &SpringDamping) -> Nominal {
    match d {
        SpringDamping::ViscousNSPerM(c) if *c > 0.0 => Ok(*c),
        SpringDamping::ViscousNSPerM(_) => {
            Err("the track's damping here is zero: give a damping factor instead")
        }
        _ => Err("an absolute damping in kN·s/m needs a track with viscous damping here"),
    }
}

impl SupportDeviation {
    /// A voided sleeper at `relative_sleeper` ([`Preset::Voided`]).
    pub fn voided(relative_sleeper: i64) -> SupportDeviation {
        SupportDeviation {
            relative_sleeper,
            preset: Some(Preset::Voided),
            ..SupportDeviation::default()
        }
    }

    /// The (factor, absolute) values of each of [`QUANTITIES`], in order.
    pub fn values(&self) -> [(Option<f64>, Option<f64>); 5] {
        [
            (self.pad_stiffness_factor, self.pad_stiffness_kn_per_mm),
            (self.pad_damping_factor, self.pad_damping_kn_s_per_m),
            (
                self.ballast_stiffness_factor,
                self.ballast_stiffness_kn_per_mm,
            ),
            (self.ballast_damping_factor, self.ballast_damping_kn_s_per_m),
            (self.sleeper_mass_factor, self.sleeper_mass_kg),
        ]
    }

    /// [`SupportDeviation::values`], to write.
    fn values_mut(&mut self) -> [(&mut Option<f64>, &mut Option<f64>); 5] {
        [
            (
                &mut self.pad_stiffness_factor,
                &mut self.pad_stiffness_kn_per_mm,
            ),
            (
                &mut self.pad_damping_factor,
                &mut self.pad_damping_kn_s_per_m,
            ),
            (
                &mut self.ballast_stiffness_factor,
                &mut self.ballast_stiffness_kn_per_mm,
            ),
            (
                &mut self.ballast_damping_factor,
                &mut self.ballast_damping_kn_s_per_m,
            ),
            (&mut self.sleeper_mass_factor, &mut self.sleeper_mass_kg),
        ]
    }

    /// Voided (the preset), changed, or nominal (nothing given).
    pub fn condition(&self) -> SupportCondition {
        if self.preset == Some(Preset::Voided) {
            SupportCondition::Voided
        } else if self
            == &(SupportDeviation {
                relative_sleeper: self.relative_sleeper,
                ..SupportDeviation::default()
            })
        {
            SupportCondition::Nominal
        } else {
            SupportCondition::Changed
        }
    }

    /// What this support changes, in words and interface units (for the
    /// charts, the CLI and the report): "voided (ballast stiffness and
    /// damping × 0.1)", "pad stiffness × 0.5, sleeper mass 150 kg", or
    /// "nominal" when nothing is given.
    pub fn describe(&self) -> String {
        let mut parts: Vec<String> = Vec::new();
        if self.preset == Some(Preset::Voided) {
            parts.push(format!(
                "voided (ballast stiffness and damping × {VOIDED_BALLAST_FACTOR})"
            ));
        }
        for (q, (factor, absolute)) in QUANTITIES.iter().zip(self.values()) {
            let name = q.absolute.label;
            if let Some(v) = factor {
                parts.push(format!("{name} × {v}"));
            }
            if let Some(v) = absolute {
                parts.push(format!("{name} {v} {}", q.absolute.unit));
            }
        }
        if parts.is_empty() {
            "nominal".into()
        } else {
            parts.join(", ")
        }
    }

    /// The factors of this support on `track`, every value checked (the
    /// errors name `path`.field). An absolute value becomes a factor on the
    /// track's nominal one.
    pub fn scale(&self, track: &Track, path: &str) -> Result<SupportScale, DeviationError> {
        let (mut ballast_k, mut ballast_c) =
            (self.ballast_stiffness_factor, self.ballast_damping_factor);
        if let Some(preset) = self.preset {
            let conflict = [
                (
                    BALLAST_K.factor.path,
                    self.ballast_stiffness_factor.is_some(),
                ),
                (
                    BALLAST_K.absolute.path,
                    self.ballast_stiffness_kn_per_mm.is_some(),
                ),
                (BALLAST_C.factor.path, self.ballast_damping_factor.is_some()),
                (
                    BALLAST_C.absolute.path,
                    self.ballast_damping_kn_s_per_m.is_some(),
                ),
            ];
            if let Some((field, _)) = conflict.iter().find(|(_, given)| *given) {
                return Err(DeviationError::PresetConflict {
                    path: path.to_string(),
                    field,
                    preset,
                });
            }
            match preset {
                Preset::Voided => {
                    ballast_k = Some(VOIDED_BALLAST_FACTOR);
                    ballast_c = Some(VOIDED_BALLAST_FACTOR);
                }
            }
        }
        let pad = SpringScale {
            stiffness: PAD_K.resolve(
                path,
                self.pad_stiffness_factor,
                self.pad_stiffness_kn_per_mm,
                || Ok(track.pad.stiffness_n_per_m),
            )?,
            damping: PAD_C.resolve(
                path,
                self.pad_damping_factor,
                self.pad_damping_kn_s_per_m,
                || viscous(&track.pad.damping),
            )?,
        };
        let ballast = SpringScale {
            stiffness: BALLAST_K.resolve(
                path,
                ballast_k,
                self.ballast_stiffness_kn_per_mm,
                || Ok(track.ballast.stiffness_n_per_m),
            )?,
            damping: BALLAST_C.resolve(path, ballast_c, self.ballast_damping_kn_s_per_m, || {
                viscous(&track.ballast.damping)
            })?,
        };
        let sleeper_mass =
            MASS.resolve(path, self.sleeper_mass_factor, self.sleeper_mass_kg, || {
                Ok(track.sleeper_mass_kg)
            })?;
        Ok(SupportScale {
            pad,
            ballast,
            sleeper_mass,
        })
    }
}

impl Deviations {
    /// The supports in the order of their sleepers (the order they were
    /// listed in kept among equals): what the charts, the outcome and the
    /// canonical encoding read.
    pub fn sorted_supports(&self) -> Vec<&SupportDeviation> {
        let mut order: Vec<&SupportDeviation> = self.supports.iter().collect();
        // Insertion sort (stable): a handful of supports, and less code in
        // the page's module than the standard library's sort.
        for i in 1..order.len() {
            let mut j = i;
            while j > 0 && order[j - 1].relative_sleeper > order[j].relative_sleeper {
                order.swap(j - 1, j);
                j -= 1;
            }
        }
        order
    }

    /// The canonical encoding of the deviations (version
    /// [`CANONICAL_ENCODING_VERSION`]), which the stretch fit's cache key
    /// hashes: one line of ASCII that depends only on the values, never on
    /// the order the supports were listed in nor on how a number was
    /// written.
    ///
    /// `deviations/1;schema=<schema_version>`, then for each support in the
    /// order of its sleeper (the order of the list among equals)
    /// `;<relative_sleeper>:<preset>`, the preset `-` (none) or its name
    /// (`voided`), followed by, for each of [`QUANTITIES`] in order, its
    /// factor and its absolute value, each `,` and either `-` (not given)
    /// or the 16 lower-case hex digits of the f64's bit pattern (−0 written
    /// as 0). E.g. a voided sleeper 0:
    /// `deviations/1;schema=1;0:voided,-,-,-,-,-,-,-,-,-,-`.
    pub fn canonical(&self) -> String {
        use std::fmt::Write;
        let mut out = format!(
            "deviations/{CANONICAL_ENCODING_VERSION};schema={}",
            self.schema_version
        );
        for s in self.sorted_supports() {
            let preset = s.preset.map_or("-", Preset::name);
            let _ = write!(out, ";{}:{preset}", s.relative_sleeper);
            for v in s.values().into_iter().flat_map(|(f, a)| [f, a]) {
                match v {
                    // +0 for −0: the same value.
                    Some(v) => {
                        let _ = write!(out, ",{:016x}", (v + 0.0).to_bits());
                    }
                    None => out.push_str(",-"),
                }
            }
        }
        out
    }

    /// No deviation.
    pub fn none() -> Deviations {
        Deviations {
            schema_version: DEVIATIONS_SCHEMA_VERSION,
            supports: Vec::new(),
        }
    }

    /// Parses a deviations file: the schema version first, then the
    /// structure (unknown fields refused). Values are checked against a
    /// track by [`Deviations::supports_at`].
    pub fn from_json(text: &str) -> Result<Deviations, DeviationError> {
        let unreadable = DeviationError::Parse;
        let other = |found, expected| DeviationError::SchemaVersion { found, expected };
        crate::json::version_is(text, DEVIATIONS_SCHEMA_VERSION, unreadable, other)?;
        crate::json::document(text)
            .map_err(|e| DeviationError::Parse(format!("at {}: {}", e.path, e.message)))
    }

    /// Resolves the file on `track` with the reference sleeper at index
    /// `k0` (x = k₀L): the support of relative sleeper r goes to sleeper
    /// k₀ + r. Every relative sleeper must lie in `allowed` (the caller's
    /// range, e.g. the sleepers of the run), and appear once; every value is
    /// checked in its interface unit.
    pub fn supports_at(
        &self,
        track: &Track,
        k0: i64,
        allowed: RangeInclusive<i64>,
    ) -> Result<SupportOverrides, DeviationError> {
        if self.schema_version != DEVIATIONS_SCHEMA_VERSION {
            return Err(DeviationError::SchemaVersion {
                found: self.schema_version,
                expected: DEVIATIONS_SCHEMA_VERSION,
            });
        }
        let mut out = SupportOverrides::none();
        for (i, s) in self.supports.iter().enumerate() {
            let path = format!("supports[{i}]");
            let r = s.relative_sleeper;
            if !allowed.contains(&r) {
                return Err(DeviationError::SleeperOutOfRange {
                    path,
                    sleeper: r,
                    min: *allowed.start(),
                    max: *allowed.end(),
                });
            }
            if let Some(first) = self.supports[..i]
                .iter()
                .position(|p| p.relative_sleeper == r)
            {
                return Err(DeviationError::Duplicate {
                    path,
                    sleeper: r,
                    first,
                });
            }
            out.insert(k0 + r, s.scale(track, &path)?);
        }
        Ok(out)
    }
}

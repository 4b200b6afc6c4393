//! Track models: the track definition (rail, pads, sleepers, ballast), its point
//! receptance α(x, ω) from the analytic Green's-function model
//! ([`receptance`]) and from an independent finite-element model ([`fe`]).
//!
//! Conventions: SI units, time dependence e^{iωt}, displacement positive
//! downward. A passive track therefore has Im α ≤ 0 at every frequency.

pub mod banded;
pub mod beam;
pub mod custom;
pub mod deviations;
pub mod fe;
pub mod matrix;
pub mod receptance;
pub mod viscoelastic;

use crate::C64;
use serde::{Deserialize, Serialize};
use thiserror::Error;
pub use viscoelastic::{
    CausalEquivalent, CausalMethod, CausalOptions, GeneralizedMaxwell, MaxwellBranch, MaxwellFit,
    MaxwellFitOptions, SupportMatch,
};

/// The schema version of track definition files (`data/tracks/*.json`).
pub const TRACK_SCHEMA_VERSION: u32 = 1;

/// Errors from track definitions and receptance computations. Each names the
/// offending field and says what is wrong with it.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum TrackError {
    /// A value that must be finite and strictly positive is not.
    #[error("{field} must be a finite number > 0, got {value}")]
    NotPositive { field: String, value: f64 },
    /// A value that must be finite and non-negative is not.
    #[error("{field} must be a finite number >= 0, got {value}")]
    Negative { field: String, value: f64 },
    /// A value outside its physical range.
    #[error("{field} = {value} is out of range: {expected}")]
    OutOfRange {
        field: String,
        value: f64,
        expected: String,
    },
    /// An empty list where at least one value is needed.
    #[error("{field} is empty: at least one value is needed")]
    Empty { field: String },
    /// The definition file is of another schema version.
    #[error("track schema_version {found} is not supported (expected {expected})")]
    SchemaVersion { found: u32, expected: u32 },
    /// The JSON text could not be parsed.
    #[error("track definition is not valid JSON for this schema: {0}")]
    Parse(String),
    /// No standard track of that id ships with wheelrail.
    #[error("unknown track id {id:?}; the standard tracks are: {known}")]
    UnknownTrack { id: String, known: String },
    /// A linear system could not be solved (singular at this frequency).
    #[error("the track system is singular at {freq_hz} Hz ({model} model)")]
    Singular { freq_hz: f64, model: &'static str },
    /// A numerical result came out non-finite.
    #[error("non-finite receptance at x = {x_m} m, f = {freq_hz} Hz ({model} model)")]
    NonFinite {
        x_m: f64,
        freq_hz: f64,
        model: &'static str,
    },
    /// The model was asked to do something it does not do.
    #[error("{0}")]
    Unsupported(String),
}

/// Damping of the rail material.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RailDamping {
    /// Hysteretic: E* = E(1 + iη), G* = G(1 + iη). Not causal in the time domain.
    LossFactor(f64),
    /// Viscous, stiffness-proportional: E* = E(1 + iωβ), G* = G(1 + iωβ), with β
    /// in seconds (Rayleigh damping C = βK). Causal, so a time-domain FE model
    /// of it is exact. This is also the rail's "viscous coefficient" form.
    StiffnessProportionalS(f64),
    /// Viscoelastic, generalized Maxwell: E* = E·m(ω), G* = G·m(ω),
    /// m(ω) = g_∞ + Σ_j g_j iωτ_j/(1 + iωτ_j) ([`viscoelastic`]). Causal:
    /// the FE reference integrates it exactly (one internal history per
    /// branch). Written by [`Track::causal_equivalent`].
    GeneralizedMaxwell(GeneralizedMaxwell),
}

/// Damping of a discrete spring (rail pad or ballast under one rail seat).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SpringDamping {
    /// Hysteretic: k* = k(1 + iη). Not causal in the time domain.
    LossFactor(f64),
    /// Viscous dashpot in parallel: k* = k + iωc, c in N·s/m.
    ViscousNSPerM(f64),
    /// Viscoelastic, generalized Maxwell: a static spring g_∞k in parallel
    /// with Maxwell branches (spring g_j k in series with a dashpot of
    /// relaxation time τ_j), k* = k·m(ω), m(ω) = g_∞ + Σ_j g_j
    /// iωτ_j/(1 + iωτ_j) ([`viscoelastic`]). Causal. Written by
    /// [`Track::causal_equivalent`].
    GeneralizedMaxwell(GeneralizedMaxwell),
}

/// The rail section and material (one rail).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rail {
    /// Section name, e.g. "60E1".
    pub name: String,
    /// Young's modulus E (Pa).
    pub youngs_modulus_pa: f64,
    /// Poisson's ratio ν (-); G = E / (2(1 + ν)).
    pub poisson_ratio: f64,
    /// Density ρ (kg/m³).
    pub density_kg_per_m3: f64,
    /// Cross-section area A (m²).
    pub area_m2: f64,
    /// Second moment of area about the horizontal axis I (m⁴).
    pub second_moment_m4: f64,
    /// Timoshenko shear coefficient κ (-).
    pub shear_coefficient: f64,
    /// Material damping of the rail.
    pub damping: RailDamping,
}

/// A discrete spring with damping (pad or ballast, per rail seat).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Spring {
    /// Stiffness k (N/m).
    pub stiffness_n_per_m: f64,
    /// Damping.
    pub damping: SpringDamping,
}

/// A complete track definition: one rail on discrete supports, each a rail
/// pad, a sleeper mass (the half sleeper under this rail) and ballast to ground.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Track {
    /// File schema version, [`TRACK_SCHEMA_VERSION`].
    pub schema_version: u32,
    /// Short identifier, e.g. "correa2012-table1".
    pub id: String,
    /// Human-readable name.
    pub name: String,
    /// Where the values come from, and what was assumed.
    pub source: String,
    /// The rail.
    pub rail: Rail,
    /// Rail pad under one rail seat.
    pub pad: Spring,
    /// Sleeper mass carried by one rail (half a sleeper) (kg).
    pub sleeper_mass_kg: f64,
    /// Ballast (and subgrade) under one rail seat.
    pub ballast: Spring,
    /// Sleeper spacing L (m).
    pub sleeper_spacing_m: f64,
}

/// The standard tracks shipped in `data/tracks/`, compiled in so that the
/// browser has them too.
const STANDARD_TRACKS: &[(&str, &str)] = &[
    (
        "correa2012-table1",
        include_str!("../../data/tracks/correa2012-table1.json"),
    ),
    (
        "pieringer2008",
        include_str!("../../data/tracks/pieringer2008.json"),
    ),
];

/// Beam properties of a Timoshenko rail at one angular frequency, with the
/// damping folded into complex moduli (e^{iωt}).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeamProps {
    /// Bending stiffness E*I (N·m²).
    pub ei: C64,
    /// Shear stiffness κG*A (N).
    pub kga: C64,
    /// Mass per unit length ρA (kg/m).
    pub rho_a: f64,
    /// Rotary inertia per unit length ρI (kg·m).
    pub rho_i: f64,
}

impl Track {
    /// Parses and validates a track definition from JSON text.
    pub fn from_json(text: &str) -> Result<Track, TrackError> {
        let unreadable = TrackError::Parse;
        let other = |found, expected| TrackError::SchemaVersion { found, expected };
        crate::json::version_is(text, TRACK_SCHEMA_VERSION, unreadable, other)?;
        let t: Track = crate::json::document(text)
            .map_err(|e| TrackError::Parse(format!("at {}: {}", e.path, e.message)))?;
        t.validate()?;
        Ok(t)
    }

    /// The ids of the standard tracks.
    pub fn standard_ids() -> Vec<&'static str> {
        STANDARD_TRACKS.iter().map(|(id, _)| *id).collect()
    }

    /// One of the standard tracks by id (see [`Track::standard_ids`]).
    pub fn standard(id: &str) -> Result<Track, TrackError> {
        match STANDARD_TRACKS.iter().find(|(i, _)| *i == id) {
            Some((_, text)) => Track::from_json(text),
            None => Err(TrackError::UnknownTrack {
                id: id.to_string(),
                known: Track::standard_ids().join(", "),
            }),
        }
    }

    /// Checks every field: stiffnesses, masses, section values and spacing
    /// finite and > 0, damping finite and ≥ 0 (a generalized Maxwell model:
    /// g_∞ > 0, every g_j ≥ 0 and τ_j > 0), Poisson's ratio in (−1, 0.5).
    pub fn validate(&self) -> Result<(), TrackError> {
        if self.schema_version != TRACK_SCHEMA_VERSION {
            return Err(TrackError::SchemaVersion {
                found: self.schema_version,
                expected: TRACK_SCHEMA_VERSION,
            });
        }
        let r = &self.rail;
        positive("rail.youngs_modulus_pa", r.youngs_modulus_pa)?;
        positive("rail.density_kg_per_m3", r.density_kg_per_m3)?;
        positive("rail.area_m2", r.area_m2)?;
        positive("rail.second_moment_m4", r.second_moment_m4)?;
        positive("rail.shear_coefficient", r.shear_coefficient)?;
        if !(r.poisson_ratio.is_finite() && r.poisson_ratio > -1.0 && r.poisson_ratio < 0.5) {
            return Err(TrackError::OutOfRange {
                field: "rail.poisson_ratio".into(),
                value: r.poisson_ratio,
                expected: "a number between -1 and 0.5".into(),
            });
        }
        match &r.damping {
            RailDamping::LossFactor(v) => non_negative("rail.damping.loss_factor", *v)?,
            RailDamping::StiffnessProportionalS(v) => {
                non_negative("rail.damping.stiffness_proportional_s", *v)?
            }
            RailDamping::GeneralizedMaxwell(m) => m.validate("rail.damping.generalized_maxwell")?,
        }
        for (name, s) in [("pad", &self.pad), ("ballast", &self.ballast)] {
            positive(&format!("{name}.stiffness_n_per_m"), s.stiffness_n_per_m)?;
            match &s.damping {
                SpringDamping::LossFactor(v) => {
                    non_negative(&format!("{name}.damping.loss_factor"), *v)?
                }
                SpringDamping::ViscousNSPerM(v) => {
                    non_negative(&format!("{name}.damping.viscous_n_s_per_m"), *v)?
                }
                SpringDamping::GeneralizedMaxwell(m) => {
                    m.validate(&format!("{name}.damping.generalized_maxwell"))?
                }
            }
        }
        positive("sleeper_mass_kg", self.sleeper_mass_kg)?;
        positive("sleeper_spacing_m", self.sleeper_spacing_m)?;
        Ok(())
    }

    /// True when no damping term is hysteretic (the rail stiffness-
    /// proportional or generalized Maxwell, pad and ballast viscous or
    /// generalized Maxwell), so that the track is causal and has an exact
    /// time-domain counterpart.
    pub fn is_causal(&self) -> bool {
        !matches!(self.rail.damping, RailDamping::LossFactor(_))
            && !matches!(self.pad.damping, SpringDamping::LossFactor(_))
            && !matches!(self.ballast.damping, SpringDamping::LossFactor(_))
    }

    /// The causal equivalent of a hysteretic track: every loss-factor
    /// damping (rail, pad, ballast) replaced by a generalized Maxwell model
    /// fitted by the method of `options` ([`viscoelastic::causal_equivalent`]);
    /// viscous terms are kept. The id gets the suffix `-causal`.
    pub fn causal_equivalent(
        &self,
        options: &CausalOptions,
    ) -> Result<CausalEquivalent, TrackError> {
        viscoelastic::causal_equivalent(self, options)
    }

    /// Shear modulus G = E / (2(1 + ν)) (Pa).
    pub fn shear_modulus_pa(&self) -> f64 {
        self.rail.youngs_modulus_pa / (2.0 * (1.0 + self.rail.poisson_ratio))
    }

    /// The rail's complex modulus factor at ω (rad/s): 1 + iη, 1 + iωβ or
    /// the generalized Maxwell m(ω).
    pub fn rail_damping_factor(&self, omega: f64) -> C64 {
        match &self.rail.damping {
            RailDamping::LossFactor(eta) => C64::new(1.0, *eta),
            RailDamping::StiffnessProportionalS(beta) => C64::new(1.0, omega * beta),
            RailDamping::GeneralizedMaxwell(m) => m.factor(omega),
        }
    }

    /// The undamped (nominal) bending and shear stiffnesses (EI, κGA) of
    /// the rail, N·m² and N: what the FE element matrices are built from,
    /// [`Track::rail_damping_factor`] scaling them.
    pub fn nominal_beam_stiffness(&self) -> (f64, f64) {
        let r = &self.rail;
        (
            r.youngs_modulus_pa * r.second_moment_m4,
            r.shear_coefficient * self.shear_modulus_pa() * r.area_m2,
        )
    }

    /// Rail beam properties at ω (rad/s), damping included.
    pub fn beam(&self, omega: f64) -> BeamProps {
        let r = &self.rail;
        let f = self.rail_damping_factor(omega);
        BeamProps {
            ei: f * (r.youngs_modulus_pa * r.second_moment_m4),
            kga: f * (r.shear_coefficient * self.shear_modulus_pa() * r.area_m2),
            rho_a: r.density_kg_per_m3 * r.area_m2,
            rho_i: r.density_kg_per_m3 * r.second_moment_m4,
        }
    }

    /// Dynamic stiffness of the support seen by the rail at ω (rad/s) (N/m):
    /// the pad k_p* in series with (ballast k_b* − m_s ω²), m_s the half-sleeper
    /// mass,
    ///
    /// K_s(ω) = k_p* (k_b* − m_s ω²) / (k_p* + k_b* − m_s ω²).
    pub fn support_stiffness(&self, omega: f64) -> C64 {
        self.local_support_stiffness(&SupportScale::NOMINAL, omega)
    }

    /// [`Track::support_stiffness`] of one support whose pad, ballast and
    /// sleeper mass are scaled by `scale` ([`spring_complex_scaled`]): the
    /// pad k_p* in series with (k_b* − s_m m_s ω²). With
    /// [`SupportScale::NOMINAL`] it is the nominal support, bit for bit.
    pub fn local_support_stiffness(&self, scale: &SupportScale, omega: f64) -> C64 {
        let kp = spring_complex_scaled(&self.pad, scale.pad, omega);
        let kb = spring_complex_scaled(&self.ballast, scale.ballast, omega);
        let lower = kb - self.sleeper_mass_kg * scale.sleeper_mass * omega * omega;
        kp * lower / (kp + lower)
    }
}

/// Factors on one spring (pad or ballast) of one support (-): `stiffness`
/// scales its elastic part, `damping` its dissipative part
/// ([`spring_complex_scaled`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpringScale {
    /// Factor on the elastic part: k for a loss-factor or viscous spring,
    /// the relaxed g_∞k of a generalized Maxwell one (-), > 0.
    pub stiffness: f64,
    /// Factor on the dissipative part: kη, the dashpot c, or the Maxwell
    /// branches k g_j (-), ≥ 0.
    pub damping: f64,
}

impl SpringScale {
    /// No change: both factors 1.
    pub const ONE: SpringScale = SpringScale {
        stiffness: 1.0,
        damping: 1.0,
    };
}

/// How one support (pad, half-sleeper mass, ballast) differs from the
/// track's nominal one, as factors (-). The sleeper mass becomes
/// `sleeper_mass`·m_s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SupportScale {
    /// Factors on the rail pad.
    pub pad: SpringScale,
    /// Factors on the ballast.
    pub ballast: SpringScale,
    /// Factor on the half-sleeper mass (-), > 0.
    pub sleeper_mass: f64,
}

impl SupportScale {
    /// The nominal support: every factor 1.
    pub const NOMINAL: SupportScale = SupportScale {
        pad: SpringScale::ONE,
        ballast: SpringScale::ONE,
        sleeper_mass: 1.0,
    };
}

/// Supports of a track that differ from the nominal one, by sleeper index k
/// (the sleeper at x = kL). Every sleeper not listed is nominal. Built from a
/// deviations file by [`deviations::Deviations::supports_at`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SupportOverrides {
    /// Sorted by k, one entry per sleeper (a handful: a plain vector keeps
    /// a map's code out of the page's module).
    by_sleeper: Vec<(i64, SupportScale)>,
}

impl SupportOverrides {
    /// No deviation: the periodic track.
    pub fn none() -> SupportOverrides {
        SupportOverrides::default()
    }

    /// Sets the support of sleeper `k` (replacing any earlier one).
    pub fn insert(&mut self, k: i64, scale: SupportScale) {
        let at = self.by_sleeper.partition_point(|(j, _)| *j < k);
        match self.by_sleeper.get_mut(at) {
            Some((j, s)) if *j == k => *s = scale,
            _ => self.by_sleeper.insert(at, (k, scale)),
        }
    }

    /// The support of sleeper `k`: its override, or [`SupportScale::NOMINAL`].
    pub fn at(&self, k: i64) -> &SupportScale {
        self.by_sleeper
            .iter()
            .find(|(j, _)| *j == k)
            .map_or(&SupportScale::NOMINAL, |(_, s)| s)
    }

    /// True when no sleeper is overridden.
    pub fn is_empty(&self) -> bool {
        self.by_sleeper.is_empty()
    }

    /// The overridden sleepers (k, scale), in increasing k.
    pub fn iter(&self) -> impl Iterator<Item = (i64, &SupportScale)> {
        self.by_sleeper.iter().map(|(k, s)| (*k, s))
    }
}

/// Complex stiffness of a spring at ω: k(1 + iη), k + iωc or k·m(ω) (N/m).
pub fn spring_complex(s: &Spring, omega: f64) -> C64 {
    spring_complex_scaled(s, SpringScale::ONE, omega)
}

/// Complex stiffness of a spring with its elastic part scaled by
/// s_k = `scale.stiffness` and its dissipative part by s_c = `scale.damping`
/// (N/m): k s_k + i k η s_c, k s_k + iω c s_c, or
/// k (g_∞ s_k + s_c Σ_j g_j iωτ_j/(1 + iωτ_j)). With [`SpringScale::ONE`] it
/// is [`spring_complex`], bit for bit.
pub fn spring_complex_scaled(s: &Spring, scale: SpringScale, omega: f64) -> C64 {
    let k = s.stiffness_n_per_m;
    match &s.damping {
        SpringDamping::LossFactor(eta) => C64::new(k * scale.stiffness, k * eta * scale.damping),
        SpringDamping::ViscousNSPerM(c) => C64::new(k * scale.stiffness, omega * c * scale.damping),
        SpringDamping::GeneralizedMaxwell(m) => {
            k * m.factor_scaled(omega, scale.stiffness, scale.damping)
        }
    }
}

fn positive(field: &str, value: f64) -> Result<(), TrackError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(TrackError::NotPositive {
            field: field.to_string(),
            value,
        })
    }
}

/// A count of at least 2 (elements, bays, grid points).
pub(crate) fn at_least_two(field: &str, count: usize) -> Result<(), TrackError> {
    if count >= 2 {
        Ok(())
    } else {
        Err(TrackError::OutOfRange {
            field: field.to_string(),
            value: count as f64,
            expected: "at least 2".into(),
        })
    }
}

fn non_negative(field: &str, value: f64) -> Result<(), TrackError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(TrackError::Negative {
            field: field.to_string(),
            value,
        })
    }
}

/// Checks a list of frequencies (Hz): non-empty, each finite and > 0.
pub fn validate_frequencies(freq_hz: &[f64]) -> Result<(), TrackError> {
    if freq_hz.is_empty() {
        return Err(TrackError::Empty {
            field: "freq_hz".into(),
        });
    }
    for (i, &f) in freq_hz.iter().enumerate() {
        positive(&format!("freq_hz[{i}]"), f)?;
    }
    Ok(())
}

/// Checks a list of positions (m): non-empty, each finite.
pub fn validate_positions(x_m: &[f64]) -> Result<(), TrackError> {
    if x_m.is_empty() {
        return Err(TrackError::Empty {
            field: "positions_m".into(),
        });
    }
    for (i, &x) in x_m.iter().enumerate() {
        if !x.is_finite() {
            return Err(TrackError::OutOfRange {
                field: format!("positions_m[{i}]"),
                value: x,
                expected: "a finite position in metres".into(),
            });
        }
    }
    Ok(())
}

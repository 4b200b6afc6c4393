//! A track as an engineer edits it: the parameters of one rail on its
//! supports in interface units (MN·m², kg/m, kN/mm, kN·s/m, mm), converted
//! to and from the core's SI [`Track`].
//!
//! The rail's E, ν, κ and ρ come from a standard base track: the bending
//! stiffness sets I = EI/E and the mass per metre sets A = m/ρ. Every field
//! is checked in its own unit ([`CustomTrack::validate`]), so an error reads
//! `pad stiffness -5 kN/mm: must be > 0` and names the field
//! `custom_track.pad_stiffness_kn_per_mm`.

use super::{Rail, RailDamping, Spring, SpringDamping, Track, TrackError};
use crate::input::{Field, InputError, nullable_f64};
use serde::{Deserialize, Serialize};

/// A damping value as written in JSON, `{"kind": …, "value": …}` (a
/// missing or null value reads as NaN, for the check to name): read
/// through this plain record, which keeps serde's buffering of tagged
/// enums out of the page's module.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TaggedValue<K> {
    /// The kind.
    pub kind: K,
    /// The value in the kind's unit.
    #[serde(default)]
    pub value: Option<f64>,
}

/// The kinds of [`SpringDampingInput`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SpringDampingKind {
    /// [`SpringDampingInput::LossFactor`].
    LossFactor,
    /// [`SpringDampingInput::ViscousKnSPerM`].
    ViscousKnSPerM,
}

/// The kinds of [`RailDampingInput`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RailDampingKind {
    /// [`RailDampingInput::LossFactor`].
    LossFactor,
    /// [`RailDampingInput::StiffnessProportionalUs`].
    StiffnessProportionalUs,
}

impl From<TaggedValue<SpringDampingKind>> for SpringDampingInput {
    fn from(t: TaggedValue<SpringDampingKind>) -> Self {
        let v = t.value.unwrap_or(f64::NAN);
        match t.kind {
            SpringDampingKind::LossFactor => SpringDampingInput::LossFactor(v),
            SpringDampingKind::ViscousKnSPerM => SpringDampingInput::ViscousKnSPerM(v),
        }
    }
}

impl From<TaggedValue<RailDampingKind>> for RailDampingInput {
    fn from(t: TaggedValue<RailDampingKind>) -> Self {
        let v = t.value.unwrap_or(f64::NAN);
        match t.kind {
            RailDampingKind::LossFactor => RailDampingInput::LossFactor(v),
            RailDampingKind::StiffnessProportionalUs => {
                RailDampingInput::StiffnessProportionalUs(v)
            }
        }
    }
}

/// Damping of a rail pad or of the ballast, in interface units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(
    tag = "kind",
    content = "value",
    rename_all = "snake_case",
    from = "TaggedValue<SpringDampingKind>"
)]
pub enum SpringDampingInput {
    /// Hysteretic loss factor η (–): k* = k(1 + iη).
    LossFactor(f64),
    /// Viscous dashpot c in kN·s/m: k* = k + iωc.
    ViscousKnSPerM(f64),
}

/// Damping of the rail, in interface units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(
    tag = "kind",
    content = "value",
    rename_all = "snake_case",
    from = "TaggedValue<RailDampingKind>"
)]
pub enum RailDampingInput {
    /// Hysteretic loss factor η (–): E* = E(1 + iη).
    LossFactor(f64),
    /// Stiffness-proportional (viscous) β in µs: E* = E(1 + iωβ).
    StiffnessProportionalUs(f64),
}

/// A track's parameters as the page edits them, per rail (interface units).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CustomTrack {
    /// Standard track the rail material and section shape come from.
    pub base: String,
    /// Rail bending stiffness EI, MN·m².
    #[serde(deserialize_with = "nullable_f64")]
    pub rail_bending_stiffness_mn_m2: f64,
    /// Rail mass per metre ρA, kg/m.
    #[serde(deserialize_with = "nullable_f64")]
    pub rail_mass_kg_per_m: f64,
    /// Rail damping.
    pub rail_damping: RailDampingInput,
    /// Rail pad stiffness, kN/mm (per rail seat).
    #[serde(deserialize_with = "nullable_f64")]
    pub pad_stiffness_kn_per_mm: f64,
    /// Rail pad damping.
    pub pad_damping: SpringDampingInput,
    /// Sleeper mass under one rail (half a sleeper), kg.
    #[serde(deserialize_with = "nullable_f64")]
    pub sleeper_mass_kg: f64,
    /// Ballast stiffness under one rail seat, kN/mm.
    #[serde(deserialize_with = "nullable_f64")]
    pub ballast_stiffness_kn_per_mm: f64,
    /// Ballast damping.
    pub ballast_damping: SpringDampingInput,
    /// Sleeper spacing L, mm.
    #[serde(deserialize_with = "nullable_f64")]
    pub sleeper_spacing_mm: f64,
}

/// An invalid custom track: a parameter out of range, or an unknown base.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CustomTrackError {
    /// A parameter out of range (in its interface unit).
    #[error(transparent)]
    Input(#[from] InputError),
    /// The base track is not a standard one.
    #[error("custom track, base {base:?}: {source}")]
    Base {
        /// The base asked for.
        base: String,
        /// Why it was refused.
        source: TrackError,
    },
    /// The converted definition is refused by the core (a limit the
    /// interface checks do not cover).
    #[error("custom track: {0}")]
    Track(TrackError),
    /// The definition's damping has no interface form (a generalized
    /// Maxwell model, as a causal equivalent has).
    #[error(
        "custom track: {field} is a generalized Maxwell model, which has no custom-track field"
    )]
    NotEditable {
        /// The track field.
        field: &'static str,
    },
}

impl CustomTrackError {
    /// The interface field (under `custom_track.`).
    pub fn field(&self) -> String {
        match self {
            CustomTrackError::Input(e) => e.field().to_string(),
            CustomTrackError::Base { .. } => "custom_track.base".into(),
            CustomTrackError::Track(_) | CustomTrackError::NotEditable { .. } => {
                "custom_track".into()
            }
        }
    }
}

const EI: Field = Field::new(
    "custom_track.rail_bending_stiffness_mn_m2",
    "rail bending stiffness EI",
    "MN·m²",
);
const RAIL_MASS: Field = Field::new("custom_track.rail_mass_kg_per_m", "rail mass", "kg/m");
const PAD: Field = Field::new(
    "custom_track.pad_stiffness_kn_per_mm",
    "pad stiffness",
    "kN/mm",
);
const SLEEPER: Field = Field::new(
    "custom_track.sleeper_mass_kg",
    "sleeper mass under one rail",
    "kg",
);
const BALLAST: Field = Field::new(
    "custom_track.ballast_stiffness_kn_per_mm",
    "ballast stiffness",
    "kN/mm",
);
const SPACING: Field = Field::new("custom_track.sleeper_spacing_mm", "sleeper spacing", "mm");

fn spring_damping_field(path: &'static str, what: &'static str, d: SpringDampingInput) -> Field {
    match (d, what) {
        (SpringDampingInput::LossFactor(_), "pad") => Field::new(path, "pad loss factor η", ""),
        (SpringDampingInput::LossFactor(_), _) => Field::new(path, "ballast loss factor η", ""),
        (SpringDampingInput::ViscousKnSPerM(_), "pad") => {
            Field::new(path, "pad viscous damping c", "kN·s/m")
        }
        (SpringDampingInput::ViscousKnSPerM(_), _) => {
            Field::new(path, "ballast viscous damping c", "kN·s/m")
        }
    }
}

fn spring_value(d: SpringDampingInput) -> f64 {
    match d {
        SpringDampingInput::LossFactor(v) | SpringDampingInput::ViscousKnSPerM(v) => v,
    }
}

impl CustomTrack {
    /// The parameters of a track definition, in interface units. A
    /// generalized Maxwell damping (a causal equivalent,
    /// [`Track::causal_equivalent`]) has no interface field: refused with
    /// [`CustomTrackError::NotEditable`] naming the field.
    pub fn of(track: &Track) -> Result<Self, CustomTrackError> {
        let r = &track.rail;
        let not_editable = |field: &'static str| CustomTrackError::NotEditable { field };
        let spring = |s: &Spring, field| match &s.damping {
            SpringDamping::LossFactor(eta) => Ok(SpringDampingInput::LossFactor(*eta)),
            SpringDamping::ViscousNSPerM(c) => Ok(SpringDampingInput::ViscousKnSPerM(c * 1e-3)),
            SpringDamping::GeneralizedMaxwell(_) => Err(not_editable(field)),
        };
        Ok(Self {
            base: track.id.clone(),
            rail_bending_stiffness_mn_m2: r.youngs_modulus_pa * r.second_moment_m4 * 1e-6,
            rail_mass_kg_per_m: r.density_kg_per_m3 * r.area_m2,
            rail_damping: match &r.damping {
                RailDamping::LossFactor(eta) => RailDampingInput::LossFactor(*eta),
                RailDamping::StiffnessProportionalS(b) => {
                    RailDampingInput::StiffnessProportionalUs(b * 1e6)
                }
                RailDamping::GeneralizedMaxwell(_) => return Err(not_editable("rail.damping")),
            },
            // kN/mm = 1e6 N/m.
            pad_stiffness_kn_per_mm: track.pad.stiffness_n_per_m * 1e-6,
            pad_damping: spring(&track.pad, "pad.damping")?,
            sleeper_mass_kg: track.sleeper_mass_kg,
            ballast_stiffness_kn_per_mm: track.ballast.stiffness_n_per_m * 1e-6,
            ballast_damping: spring(&track.ballast, "ballast.damping")?,
            sleeper_spacing_mm: track.sleeper_spacing_m * 1e3,
        })
    }

    /// The parameters of standard track `id`, to start editing from.
    pub fn standard(id: &str) -> Result<Self, CustomTrackError> {
        let track = Track::standard(id).map_err(|source| CustomTrackError::Base {
            base: id.to_string(),
            source,
        })?;
        Self::of(&track)
    }

    /// Checks every parameter in its interface unit: stiffnesses, masses and
    /// the spacing > 0, damping ≥ 0.
    pub fn validate(&self) -> Result<(), CustomTrackError> {
        EI.positive(self.rail_bending_stiffness_mn_m2)?;
        RAIL_MASS.positive(self.rail_mass_kg_per_m)?;
        let rail = match self.rail_damping {
            RailDampingInput::LossFactor(_) => {
                Field::new("custom_track.rail_damping", "rail loss factor η", "")
            }
            RailDampingInput::StiffnessProportionalUs(_) => Field::new(
                "custom_track.rail_damping",
                "rail stiffness-proportional damping β",
                "µs",
            ),
        };
        rail.non_negative(match self.rail_damping {
            RailDampingInput::LossFactor(v) | RailDampingInput::StiffnessProportionalUs(v) => v,
        })?;
        PAD.positive(self.pad_stiffness_kn_per_mm)?;
        spring_damping_field("custom_track.pad_damping", "pad", self.pad_damping)
            .non_negative(spring_value(self.pad_damping))?;
        SLEEPER.positive(self.sleeper_mass_kg)?;
        BALLAST.positive(self.ballast_stiffness_kn_per_mm)?;
        spring_damping_field(
            "custom_track.ballast_damping",
            "ballast",
            self.ballast_damping,
        )
        .non_negative(spring_value(self.ballast_damping))?;
        SPACING.positive(self.sleeper_spacing_mm)?;
        Ok(())
    }

    /// The core's track definition (SI), validated.
    pub fn to_track(&self) -> Result<Track, CustomTrackError> {
        self.validate()?;
        let base = Track::standard(&self.base).map_err(|source| CustomTrackError::Base {
            base: self.base.clone(),
            source,
        })?;
        let r = &base.rail;
        let spring = |k_kn_per_mm: f64, d: SpringDampingInput| Spring {
            stiffness_n_per_m: k_kn_per_mm * 1e6,
            damping: match d {
                SpringDampingInput::LossFactor(eta) => SpringDamping::LossFactor(eta),
                SpringDampingInput::ViscousKnSPerM(c) => SpringDamping::ViscousNSPerM(c * 1e3),
            },
        };
        let track = Track {
            id: "custom".into(),
            name: format!("Custom track (edited from {})", base.id),
            source: format!(
                "Edited in wheelrail from {}: EI = {} MN·m², m = {} kg/m \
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
            rail: Rail {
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
            sleeper_spacing_m: self.sleeper_spacing_mm * 1e-3,
            ..base
        };
        track.validate().map_err(CustomTrackError::Track)?;
        Ok(track)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shipped_tracks_round_trip_through_interface_units() {
        for id in Track::standard_ids() {
            let t = Track::standard(id).unwrap();
            let back = CustomTrack::of(&t).unwrap().to_track().unwrap();
            // Unit conversions by powers of ten and EI/E, m/ρ: a few ulps.
            let rel = |a: f64, b: f64| ((a - b) / b).abs();
            assert!(rel(back.rail.second_moment_m4, t.rail.second_moment_m4) < 1e-14);
            assert!(rel(back.rail.area_m2, t.rail.area_m2) < 1e-14);
            assert!(rel(back.pad.stiffness_n_per_m, t.pad.stiffness_n_per_m) < 1e-14);
            assert!(rel(back.sleeper_spacing_m, t.sleeper_spacing_m) < 1e-14);
            assert_eq!(back.sleeper_mass_kg, t.sleeper_mass_kg);
            assert_eq!(back.id, "custom");
        }
    }

    #[test]
    fn each_parameter_is_refused_in_its_own_unit() {
        let base = CustomTrack::standard("pieringer2008").unwrap();
        type Edit = fn(&mut CustomTrack);
        let cases: [(Edit, &str, &str); 9] = [
            (
                |t| t.rail_bending_stiffness_mn_m2 = 0.0,
                "custom_track.rail_bending_stiffness_mn_m2",
                "rail bending stiffness EI 0 MN·m²: must be > 0",
            ),
            (
                |t| t.rail_mass_kg_per_m = -60.0,
                "custom_track.rail_mass_kg_per_m",
                "rail mass -60 kg/m: must be > 0",
            ),
            (
                |t| t.rail_damping = RailDampingInput::StiffnessProportionalUs(-1.0),
                "custom_track.rail_damping",
                "rail stiffness-proportional damping β -1 µs: must be ≥ 0",
            ),
            (
                |t| t.pad_stiffness_kn_per_mm = -5.0,
                "custom_track.pad_stiffness_kn_per_mm",
                "pad stiffness -5 kN/mm: must be > 0",
            ),
            (
                |t| t.pad_damping = SpringDampingInput::ViscousKnSPerM(-2.0),
                "custom_track.pad_damping",
                "pad viscous damping c -2 kN·s/m: must be ≥ 0",
            ),
            (
                |t| t.sleeper_mass_kg = f64::NAN,
                "custom_track.sleeper_mass_kg",
                "sleeper mass under one rail (kg): enter a number",
            ),
            (
                |t| t.ballast_stiffness_kn_per_mm = 0.0,
                "custom_track.ballast_stiffness_kn_per_mm",
                "ballast stiffness 0 kN/mm: must be > 0",
            ),
            (
                |t| t.ballast_damping = SpringDampingInput::LossFactor(-0.1),
                "custom_track.ballast_damping",
                "ballast loss factor η -0.1: must be ≥ 0",
            ),
            (
                |t| t.sleeper_spacing_mm = 0.0,
                "custom_track.sleeper_spacing_mm",
                "sleeper spacing 0 mm: must be > 0",
            ),
        ];
        for (edit, field, message) in cases {
            let mut t = base.clone();
            edit(&mut t);
            let e = t.to_track().unwrap_err();
            assert_eq!(e.field(), field);
            assert_eq!(e.to_string(), message);
        }
        let mut t = base;
        t.base = "nowhere".into();
        assert_eq!(t.to_track().unwrap_err().field(), "custom_track.base");
    }
}

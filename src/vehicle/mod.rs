//! A vehicle: several wheels on one rail at fixed distances, each with its
//! own unsprung mass, Hertzian contact (Eq. 7) and static load, optionally
//! joined by a rigid bogie frame (bounce and pitch) on primary springs and
//! dampers.
//!
//! Two layers, as elsewhere in the crate: the [`VehicleDoc`] a user writes
//! (JSON, interface units, `schema_version`, unknown fields refused, each
//! error naming its field: `wheels[1].offset_m`), and the SI
//! [`VehicleModel`] the solvers take ([`VehicleDoc::model`]).
//!
//! **Statics of the bogie.** Wheel i (offset s_i behind the leading wheel,
//! unsprung mass m_i) carries its primary spring's static force P_i and its
//! own weight, so its static contact force is
//!
//! W_i = m_i g + P_i,  P_i = W_i − m_i g ≥ 0.
//!
//! The frame is in equilibrium under its static load (the body's weight
//! through the secondary suspension and its own), a force F and a moment M
//! about the frame's centre s̄ (the mean offset):
//!
//! F = Σ_i P_i,  M = Σ_i P_i (s_i − s̄)  (positive nose up: more load behind).
//!
//! With two wheels these two equations fix P_1 and P_2, so the frame's
//! static load (F, M) is exactly what makes each wheel's contact force its
//! W_i (equal W_i give M = 0, the load at the centre). With more wheels a
//! rigid frame on springs is statically indeterminate; the model then takes
//! each spring's static force P_i as given (its free length set so, as a
//! shim does), which keeps every W_i for any n and reduces to the two-wheel
//! case. The dynamic equations are written about that static state, so the
//! springs' preloads and the frame's load cancel (see [`Bogie`]).

use crate::contact::Contact;
use crate::input::{Field, InputError};
use serde::{Deserialize, Serialize};

/// The supported [`VehicleDoc::schema_version`].
pub const VEHICLE_SCHEMA_VERSION: u32 = 1;

/// Standard gravity g, m/s² (the weight m_i g of a wheel's unsprung mass).
pub const GRAVITY_M_PER_S2: f64 = 9.81;

/// One wheel of a vehicle document.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WheelDoc {
    /// Distance behind the leading wheel, m (0 for the first wheel,
    /// increasing).
    #[serde(deserialize_with = "crate::input::nullable_f64")]
    pub offset_m: f64,
    /// Unsprung mass m_i, kg; the run's single-wheel value when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub unsprung_kg: Option<f64>,
    /// Static contact force W_i, kN; the run's single-wheel value when
    /// absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wheel_load_kn: Option<f64>,
}

/// The bogie of a vehicle document: a rigid frame on one primary spring and
/// damper per wheel.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BogieDoc {
    /// Frame mass, kg (> 0).
    #[serde(deserialize_with = "crate::input::nullable_f64")]
    pub frame_mass_kg: f64,
    /// Frame pitch inertia about its centre, kg m² (> 0).
    #[serde(deserialize_with = "crate::input::nullable_f64")]
    pub frame_pitch_inertia_kg_m2: f64,
    /// Primary stiffness per wheel, MN/m (≥ 0).
    #[serde(deserialize_with = "crate::input::nullable_f64")]
    pub primary_stiffness_mn_per_m: f64,
    /// Primary damping per wheel, kN s/m (≥ 0).
    #[serde(deserialize_with = "crate::input::nullable_f64")]
    pub primary_damping_kn_s_per_m: f64,
}

/// A vehicle file: `{"schema_version": 1, "name": …, "wheels":
/// [{"offset_m": 0}, {"offset_m": 2.5}], "bogie": {…}}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleDoc {
    /// [`VEHICLE_SCHEMA_VERSION`].
    pub schema_version: u32,
    /// What the vehicle is.
    pub name: String,
    /// The wheels on the rail, leading wheel first.
    pub wheels: Vec<WheelDoc>,
    /// The bogie; without it each wheel carries a constant load W_i.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bogie: Option<BogieDoc>,
    /// Where the values come from (author, title, year).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source: Option<String>,
    /// How the values were derived, and which are assumptions.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub notes: Option<String>,
}

/// Why a vehicle is refused; each names its field.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum VehicleError {
    /// Not valid JSON for this schema (an unknown field, a wrong type).
    #[error("vehicle file is not valid JSON for this schema: at {path}: {message}")]
    Parse {
        /// JSON path of the problem.
        path: String,
        /// The parser's message.
        message: String,
    },
    /// Another schema version.
    #[error("vehicle schema_version {found} is not supported (expected {expected})")]
    SchemaVersion {
        /// The file's version.
        found: u32,
        /// The supported one.
        expected: u32,
    },
    /// No wheel.
    #[error("wheels: give at least one wheel")]
    NoWheels,
    /// A value out of range, in its interface unit.
    #[error("{}: {}", .0.field(), .0)]
    Input(#[from] InputError),
    /// A wheel whose static load is less than its own weight: its primary
    /// spring would have to pull it up.
    #[error(
        "wheels[{index}].wheel_load_kn {load_kn} kN: must be at least the wheel's own weight, {weight_kn:.3} kN (m g), with a bogie"
    )]
    LoadBelowWeight {
        /// The wheel.
        index: usize,
        /// Its load, kN.
        load_kn: f64,
        /// Its weight m_i g, kN.
        weight_kn: f64,
    },
}

impl VehicleError {
    /// The field path the error is about.
    pub fn field(&self) -> String {
        match self {
            VehicleError::Parse { path, .. } => path.clone(),
            VehicleError::SchemaVersion { .. } => "schema_version".into(),
            VehicleError::NoWheels => "wheels".into(),
            VehicleError::Input(e) => e.field().to_string(),
            VehicleError::LoadBelowWeight { index, .. } => {
                format!("wheels[{index}].wheel_load_kn")
            }
        }
    }
}

/// One wheel of the SI model.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Wheel {
    /// Distance behind the leading wheel s_i, m.
    pub offset_m: f64,
    /// Unsprung mass m_i, kg.
    pub unsprung_mass_kg: f64,
    /// Static contact force W_i, N.
    pub wheel_load_n: f64,
}

/// The bogie of the SI model. About the static state (module docs), with
/// wheel displacements x_i, frame bounce z and pitch θ (positive down and
/// nose up, so that the frame over wheel i moves z + θ (s_i − s̄)), the
/// primary deflection e_i = z + θ (s_i − s̄) − x_i + x_i⁰ and
///
/// m_i ẍ_i = W_i + k e_i + c ė_i − f_i,
/// M z̈ = −Σ_i (k e_i + c ė_i),
/// I θ̈ = −Σ_i (s_i − s̄)(k e_i + c ė_i).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Bogie {
    /// Frame mass M, kg.
    pub frame_mass_kg: f64,
    /// Frame pitch inertia I about its centre, kg m².
    pub pitch_inertia_kg_m2: f64,
    /// Primary stiffness k per wheel, N/m.
    pub primary_stiffness_n_per_m: f64,
    /// Primary damping c per wheel, N s/m.
    pub primary_damping_n_s_per_m: f64,
}

/// The frame's static load (module docs): F = Σ P_i (N, downward) and
/// M = Σ P_i (s_i − s̄) (N m) about the centre s̄ (m behind the leading
/// wheel), with P_i = W_i − m_i g each spring's static force.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameLoad {
    /// Frame centre s̄, m behind the leading wheel.
    pub centre_m: f64,
    /// Static force F on the frame, N.
    pub force_n: f64,
    /// Static moment M about the centre, N m.
    pub moment_n_m: f64,
    /// Each primary spring's static force P_i, N.
    pub spring_n: Vec<f64>,
}

/// A vehicle in SI: the wheels (leading first, offsets increasing from 0),
/// one Hertzian contact law for all, and the optional bogie.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VehicleModel {
    /// The wheels.
    pub wheels: Vec<Wheel>,
    /// Hertzian contact, C_H (Eq. 7), the same for every wheel.
    pub contact: Contact,
    /// The bogie, if any.
    pub bogie: Option<Bogie>,
}

impl VehicleModel {
    /// One wheel under a constant load: the paper's model.
    pub fn single(v: &crate::simulate::moving::Vehicle) -> VehicleModel {
        VehicleModel {
            wheels: vec![Wheel {
                offset_m: 0.0,
                unsprung_mass_kg: v.unsprung_mass_kg,
                wheel_load_n: v.wheel_load_n,
            }],
            contact: v.contact,
            bogie: None,
        }
    }

    /// The number of wheels.
    pub fn len(&self) -> usize {
        self.wheels.len()
    }

    /// No wheel (never, for a model made by [`VehicleDoc::model`]).
    pub fn is_empty(&self) -> bool {
        self.wheels.is_empty()
    }

    /// The frame centre s̄ (mean offset), m behind the leading wheel.
    pub fn frame_centre_m(&self) -> f64 {
        self.wheels.iter().map(|w| w.offset_m).sum::<f64>() / self.wheels.len().max(1) as f64
    }

    /// The frame's static load (module docs); `None` without a bogie.
    pub fn frame_load(&self) -> Option<FrameLoad> {
        self.bogie?;
        let centre_m = self.frame_centre_m();
        let spring_n: Vec<f64> = self
            .wheels
            .iter()
            .map(|w| w.wheel_load_n - w.unsprung_mass_kg * GRAVITY_M_PER_S2)
            .collect();
        let force_n = spring_n.iter().sum();
        let moment_n_m = spring_n
            .iter()
            .zip(&self.wheels)
            .map(|(p, w)| p * (w.offset_m - centre_m))
            .sum();
        Some(FrameLoad {
            centre_m,
            force_n,
            moment_n_m,
            spring_n,
        })
    }
}

impl VehicleDoc {
    /// A one-wheel vehicle (no bogie), the run's own wheel.
    pub fn single(name: &str) -> VehicleDoc {
        VehicleDoc {
            schema_version: VEHICLE_SCHEMA_VERSION,
            name: name.to_string(),
            wheels: vec![WheelDoc {
                offset_m: 0.0,
                unsprung_kg: None,
                wheel_load_kn: None,
            }],
            bogie: None,
            source: None,
            notes: None,
        }
    }

    /// Parses a vehicle file: the schema version first, then the structure
    /// (unknown fields refused), then every value ([`VehicleDoc::validate`]).
    pub fn from_json(text: &str) -> Result<VehicleDoc, VehicleError> {
        let unreadable = |message| VehicleError::Parse {
            path: "schema_version".into(),
            message,
        };
        let other = |found, expected| VehicleError::SchemaVersion { found, expected };
        crate::json::version_is(text, VEHICLE_SCHEMA_VERSION, unreadable, other)?;
        let doc: VehicleDoc = crate::json::document(text).map_err(|e| VehicleError::Parse {
            path: e.path,
            message: e.message,
        })?;
        doc.validate()?;
        Ok(doc)
    }

    /// Checks every value in its interface unit: the version, at least one
    /// wheel, offsets finite, the first 0 and each larger than the one
    /// before, masses > 0, loads > 0, the frame's mass and inertia > 0, the
    /// primary stiffness and damping ≥ 0.
    pub fn validate(&self) -> Result<(), VehicleError> {
        if self.schema_version != VEHICLE_SCHEMA_VERSION {
            return Err(VehicleError::SchemaVersion {
                found: self.schema_version,
                expected: VEHICLE_SCHEMA_VERSION,
            });
        }
        if self.wheels.is_empty() {
            return Err(VehicleError::NoWheels);
        }
        let offset = Field::new("offset_m", "wheel offset", "m");
        let mass = Field::new("unsprung_kg", "unsprung mass", "kg");
        let load = Field::new("wheel_load_kn", "wheel load", "kN");
        let mut previous = f64::NAN;
        for (i, w) in self.wheels.iter().enumerate() {
            let at = |f: &str| format!("wheels[{i}].{f}");
            let o = if i == 0 {
                offset.check(
                    w.offset_m,
                    |v| v == 0.0,
                    "the leading wheel's offset must be 0",
                )
            } else {
                offset.check(
                    w.offset_m,
                    |v| v > previous,
                    &format!(
                        "must be larger than the wheel before's, {previous} m (offsets increase behind the leading wheel)"
                    ),
                )
            };
            previous = o.map_err(|e| e.at(at("offset_m")))?;
            if let Some(m) = w.unsprung_kg {
                mass.positive(m).map_err(|e| e.at(at("unsprung_kg")))?;
            }
            if let Some(l) = w.wheel_load_kn {
                load.positive(l).map_err(|e| e.at(at("wheel_load_kn")))?;
            }
        }
        if let Some(b) = &self.bogie {
            // (field, value, whether 0 is allowed): the frame's inertias must
            // be > 0, its suspension ≥ 0.
            for (field, value, zero_allowed) in [
                (
                    Field::new("frame_mass_kg", "frame mass", "kg"),
                    b.frame_mass_kg,
                    false,
                ),
                (
                    Field::new("frame_pitch_inertia_kg_m2", "frame pitch inertia", "kg m²"),
                    b.frame_pitch_inertia_kg_m2,
                    false,
                ),
                (
                    Field::new("primary_stiffness_mn_per_m", "primary stiffness", "MN/m"),
                    b.primary_stiffness_mn_per_m,
                    true,
                ),
                (
                    Field::new("primary_damping_kn_s_per_m", "primary damping", "kN s/m"),
                    b.primary_damping_kn_s_per_m,
                    true,
                ),
            ] {
                let checked = if zero_allowed {
                    field.non_negative(value)
                } else {
                    field.positive(value)
                };
                checked.map_err(|e| e.at(format!("bogie.{}", field.path)))?;
            }
        }
        Ok(())
    }

    /// The SI model: each wheel's unsprung mass and load from the document,
    /// or `default` (the run's single wheel) where the wheel does not set
    /// them; the contact law of `default`. With a bogie every wheel's load
    /// must be at least its own weight (its spring pushes, P_i ≥ 0).
    pub fn model(
        &self,
        default: &crate::simulate::moving::Vehicle,
    ) -> Result<VehicleModel, VehicleError> {
        self.validate()?;
        let wheels: Vec<Wheel> = self
            .wheels
            .iter()
            .map(|w| Wheel {
                offset_m: w.offset_m,
                unsprung_mass_kg: w.unsprung_kg.unwrap_or(default.unsprung_mass_kg),
                wheel_load_n: w.wheel_load_kn.map_or(default.wheel_load_n, |kn| kn * 1e3),
            })
            .collect();
        let bogie = self.bogie.map(|b| Bogie {
            frame_mass_kg: b.frame_mass_kg,
            pitch_inertia_kg_m2: b.frame_pitch_inertia_kg_m2,
            primary_stiffness_n_per_m: b.primary_stiffness_mn_per_m * 1e6,
            primary_damping_n_s_per_m: b.primary_damping_kn_s_per_m * 1e3,
        });
        if bogie.is_some() {
            for (index, w) in wheels.iter().enumerate() {
                let weight = w.unsprung_mass_kg * GRAVITY_M_PER_S2;
                if w.wheel_load_n < weight {
                    return Err(VehicleError::LoadBelowWeight {
                        index,
                        load_kn: w.wheel_load_n * 1e-3,
                        weight_kn: weight * 1e-3,
                    });
                }
            }
        }
        Ok(VehicleModel {
            wheels,
            contact: default.contact,
            bogie,
        })
    }
}

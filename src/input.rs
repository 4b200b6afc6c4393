//! Checks of user input in interface units.
//!
//! The core works in SI; people type km/h, kN, mm and GN/m^1.5. Every number
//! a front end (the page, the CLI, a scenario file) hands to the core is
//! checked here first, so that an error names the field as the user knows it
//! (`vehicle.wheel_load_kn`, its JSON path in a scenario) and speaks in the
//! unit it was typed in: `speed 0 km/h: must be > 0`, never
//! `speed_m_per_s = 0 is invalid`.

use serde::Serialize;

/// A parameter of a core computation (SI, named as the core names it, e.g.
/// `"dt_s"`, `"x_mm"`) out of its range: the check of the core's own
/// options, below the interface checks of [`InputError`]. The modules whose
/// errors carry it take it through `From`.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("{field} = {value} is invalid: {reason}")]
pub struct InvalidValue {
    /// The parameter.
    pub field: &'static str,
    /// Its value.
    pub value: f64,
    /// What is required.
    pub reason: &'static str,
}

/// `Ok` when `ok` holds and `value` is finite, else [`InvalidValue`].
pub fn finite_where(
    field: &'static str,
    value: f64,
    ok: bool,
    reason: &'static str,
) -> Result<(), InvalidValue> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(InvalidValue {
            field,
            value,
            reason,
        })
    }
}

/// A number the user gave that the model cannot take. `field` is the
/// interface field (the path in a scenario file, e.g. `"speed_kmh"`,
/// `"custom_track.pad_stiffness_kn_per_mm"`); the message says what it is,
/// the value in the unit it was given in, and what is required.
#[derive(Debug, Clone, PartialEq, Serialize, thiserror::Error)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum InputError {
    /// The field is empty, NaN or infinite.
    #[error("{label}{}: enter a number", unit_in_brackets(unit))]
    NotANumber {
        /// Interface field.
        field: String,
        /// What it is, e.g. `"speed"`.
        label: &'static str,
        /// Its unit, e.g. `"km/h"` (empty for a pure number).
        unit: &'static str,
    },
    /// The number is outside the range the model accepts.
    #[error("{label} {}: {reason}", with_unit(*value, unit))]
    OutOfRange {
        /// Interface field.
        field: String,
        /// What it is.
        label: &'static str,
        /// The value given, in `unit`.
        value: f64,
        /// Its unit.
        unit: &'static str,
        /// What is required, e.g. `"must be > 0"`.
        reason: String,
    },
}

fn unit_in_brackets(unit: &str) -> String {
    if unit.is_empty() {
        String::new()
    } else {
        format!(" ({unit})")
    }
}

/// `0 km/h`, `1.2 of the bay`, `-0.1` (no unit).
fn with_unit(value: f64, unit: &str) -> String {
    if unit.is_empty() {
        format!("{value}")
    } else {
        format!("{value} {unit}")
    }
}

impl InputError {
    /// The interface field.
    pub fn field(&self) -> &str {
        match self {
            InputError::NotANumber { field, .. } | InputError::OutOfRange { field, .. } => field,
        }
    }

    /// The same error under another field path (e.g. a prefix added).
    pub fn at(self, field: String) -> Self {
        match self {
            InputError::NotANumber { label, unit, .. } => {
                InputError::NotANumber { field, label, unit }
            }
            InputError::OutOfRange {
                label,
                value,
                unit,
                reason,
                ..
            } => InputError::OutOfRange {
                field,
                label,
                value,
                unit,
                reason,
            },
        }
    }
}

/// One numeric input: its field path, label and unit.
#[derive(Debug, Clone, Copy)]
pub struct Field {
    /// Interface field (JSON path).
    pub path: &'static str,
    /// What it is, in words.
    pub label: &'static str,
    /// Its unit at the interface.
    pub unit: &'static str,
}

impl Field {
    /// A field.
    pub const fn new(path: &'static str, label: &'static str, unit: &'static str) -> Self {
        Self { path, label, unit }
    }

    /// `value` if it is finite and `ok(value)`, else the error saying
    /// `reason` (or that a number is needed).
    pub fn check(
        &self,
        value: f64,
        ok: impl Fn(f64) -> bool,
        reason: &str,
    ) -> Result<f64, InputError> {
        if !value.is_finite() {
            return Err(InputError::NotANumber {
                field: self.path.to_string(),
                label: self.label,
                unit: self.unit,
            });
        }
        if ok(value) {
            Ok(value)
        } else {
            Err(self.out_of_range(value, reason))
        }
    }

    /// > 0.
    pub fn positive(&self, value: f64) -> Result<f64, InputError> {
        self.check(value, |v| v > 0.0, "must be > 0")
    }

    /// ≥ 0.
    pub fn non_negative(&self, value: f64) -> Result<f64, InputError> {
        self.check(value, |v| v >= 0.0, "must be ≥ 0")
    }

    /// In [0, 1).
    pub fn fraction(&self, value: f64) -> Result<f64, InputError> {
        self.check(
            value,
            |v| (0.0..1.0).contains(&v),
            "must be in [0, 1) (0 = over a sleeper)",
        )
    }

    /// The error for `value`, with `reason`.
    pub fn out_of_range(&self, value: f64, reason: &str) -> InputError {
        InputError::OutOfRange {
            field: self.path.to_string(),
            label: self.label,
            value,
            unit: self.unit,
            reason: reason.to_string(),
        }
    }
}

/// Deserializes a number that may be `null` (an empty field) as NaN, so that
/// the check reports "enter a number" in the field's own words rather than
/// a JSON type error.
pub fn nullable_f64<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    use serde::Deserialize;
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

/// [`nullable_f64`] for a list: each `null` (an entry that is not a number)
/// as NaN, for the check to name by its index.
pub fn nullable_f64_vec<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
    use serde::Deserialize;
    Ok(Vec::<Option<f64>>::deserialize(d)?
        .into_iter()
        .map(|v| v.unwrap_or(f64::NAN))
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_speak_in_interface_units() {
        let speed = Field::new("speed_kmh", "speed", "km/h");
        assert_eq!(
            speed.positive(0.0).unwrap_err().to_string(),
            "speed 0 km/h: must be > 0"
        );
        assert_eq!(
            speed.positive(f64::NAN).unwrap_err().to_string(),
            "speed (km/h): enter a number"
        );
        let eta = Field::new("custom_track.pad_damping", "pad loss factor", "");
        assert_eq!(
            eta.non_negative(-0.5).unwrap_err().to_string(),
            "pad loss factor -0.5: must be ≥ 0"
        );
        assert_eq!(
            eta.non_negative(-0.5).unwrap_err().field(),
            "custom_track.pad_damping"
        );
    }
}

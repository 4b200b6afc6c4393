//! The assessment's error type: every variant names the field and the problem.

use crate::irregularity::{IrregularityError, TooMuchWork};
use crate::simulate::moving::SimError;

/// Invalid assessment input. `field` is the interface name (a JSON path
/// such as `"bands[1].from_kmh"`, or an argument such as `"speed_kmh"`).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AssessError {
    /// The profile itself is invalid.
    #[error("profile: {0}")]
    Profile(#[from] IrregularityError),
    /// A moving-wheel run failed.
    #[error("simulation: {0}")]
    Simulation(#[from] SimError),
    /// A scalar is NaN, infinite or out of range.
    #[error("{field} = {value} is invalid: {reason}")]
    InvalidParameter {
        /// Field name or path.
        field: String,
        /// The offending value.
        value: f64,
        /// What is required.
        reason: &'static str,
    },
    /// The profile is shorter than the straightedge base.
    #[error(
        "profile: {length_mm} mm long, shorter than the {base_mm} mm straightedge base; measure at least the base length"
    )]
    ProfileShorterThanBase {
        /// Profile length, mm.
        length_mm: f64,
        /// Straightedge base, mm.
        base_mm: f64,
    },
    /// The straightedge window centred on the weld reaches beyond the profile.
    #[error(
        "weld_x_mm = {centre_x_mm}: a {base_mm} mm straightedge centred there reaches beyond the profile [{first_mm}, {last_mm}] mm"
    )]
    StraightedgeOutsideProfile {
        /// Window centre, mm.
        centre_x_mm: f64,
        /// Base, mm.
        base_mm: f64,
        /// First profile x, mm.
        first_mm: f64,
        /// Last profile x, mm.
        last_mm: f64,
    },
    /// The profile is too short for the gradient index (5 mm resampling and a
    /// 5-sample average need at least 6 samples, 25 mm).
    #[error(
        "profile: {length_mm} mm long, too short for the gradient index (needs at least {needed_mm} mm)"
    )]
    ProfileTooShortForGradient {
        /// Profile length, mm.
        length_mm: f64,
        /// Length needed, mm.
        needed_mm: f64,
    },
    /// The profile would take too much work (too many samples for its
    /// spacing, e.g. a kilometre at 1 µm).
    #[error(transparent)]
    TooLarge(#[from] TooMuchWork),
    /// A JSON document could not be read.
    #[error("{document}: at {path}: {message}")]
    Json {
        /// Which document (`"tolerance bands"`, `"gradient limits"`).
        document: &'static str,
        /// JSON path of the problem (`"."` for the whole document).
        path: String,
        /// The parser's message.
        message: String,
    },
    /// A document's `schema_version` is not supported.
    #[error("{document}: schema_version = {found} is not supported (expected {expected})")]
    SchemaVersion {
        /// Which document.
        document: &'static str,
        /// Version found.
        found: u32,
        /// Version this build reads.
        expected: u32,
    },
    /// A table or a text field is empty.
    #[error("{field} is empty: {reason}")]
    Empty {
        /// Field path.
        field: String,
        /// Why it may not be empty.
        reason: &'static str,
    },
    /// Speed ranges of the tolerance bands leave a gap or overlap.
    #[error(
        "{field} = {found_kmh} km/h: speed ranges must join without gap or overlap; expected {expected_kmh} km/h (the previous band's to_kmh)"
    )]
    SpeedRangeNotContiguous {
        /// Field path, e.g. `"bands[1].from_kmh"`.
        field: String,
        /// The value found.
        found_kmh: f64,
        /// The value that would join the previous range.
        expected_kmh: f64,
    },
    /// Speeds of a table must increase strictly.
    #[error("{field} = {found_kmh} km/h must be greater than the previous {previous_kmh} km/h")]
    SpeedsNotIncreasing {
        /// Field path.
        field: String,
        /// Value found.
        found_kmh: f64,
        /// Previous value.
        previous_kmh: f64,
    },
    /// An open-ended range (`to_kmh: null`) before the last band.
    #[error(
        "{field} is null (open-ended) but further bands follow; only the last band may be open"
    )]
    OpenRangeNotLast {
        /// Field path.
        field: String,
    },
    /// No tolerance band covers the speed.
    #[error(
        "speed_kmh = {speed_kmh}: no tolerance band covers it (the bands cover {from_kmh} to {to_kmh} km/h)"
    )]
    SpeedNotCovered {
        /// The speed asked for, km/h.
        speed_kmh: f64,
        /// Lowest covered speed, km/h.
        from_kmh: f64,
        /// Highest covered speed, km/h (∞ for an open last band).
        to_kmh: f64,
    },
}

/// `Ok(value)` when `ok` holds and `value` is finite, else
/// [`AssessError::InvalidParameter`].
pub(crate) fn check(
    field: impl Into<String>,
    value: f64,
    ok: bool,
    reason: &'static str,
) -> Result<f64, AssessError> {
    if ok && value.is_finite() {
        Ok(value)
    } else {
        Err(AssessError::InvalidParameter {
            field: field.into(),
            value,
            reason,
        })
    }
}

/// Reads JSON text into `T`, naming the path of the first problem.
pub(crate) fn from_json<T: serde::de::DeserializeOwned>(
    document: &'static str,
    text: &str,
) -> Result<T, AssessError> {
    crate::json::document(text).map_err(|e| AssessError::Json {
        document,
        path: e.path,
        message: e.message,
    })
}

//! The documents a front end sends (a scenario, its deviations, a chart's
//! options), read as JSON text with the field of the first problem: its
//! JSON path under the document's place in the scenario (`"speed_kmh"`,
//! `"deviations.supports[0].preset"`, `"contact_filter.kind"`).

use super::{SCENARIO_SCHEMA_VERSION, Scenario, ScenarioError};
use crate::track::deviations::Deviations;
use serde::de::DeserializeOwned;

/// A document that could not be read: the field at fault and why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{message}")]
pub struct DocumentError {
    /// The JSON path of the problem under the document's root.
    pub field: String,
    /// What is wrong, starting with the field (`"speed_kmh: invalid type: …"`).
    pub message: String,
}

impl DocumentError {
    /// The interface field this error concerns.
    pub fn field(&self) -> &str {
        &self.field
    }
}

impl From<ScenarioError> for DocumentError {
    fn from(e: ScenarioError) -> Self {
        Self {
            field: e.field(),
            message: e.to_string(),
        }
    }
}

/// Reads `text` (JSON) as `T`, unknown fields refused; an error names the
/// path of the problem under `root` (`""` for a whole scenario). The
/// parser's position in the text is left out: the path says where.
pub fn read_document<T: DeserializeOwned>(text: &str, root: &str) -> Result<T, DocumentError> {
    crate::json::tracked(text).map_err(|e| {
        let field = match (e.path.as_str(), root) {
            (".", _) | ("", _) => root.to_string(),
            (path, "") => path.to_string(),
            (path, root) => format!("{root}.{path}"),
        };
        let message = e
            .message
            .rfind(" at line ")
            .map_or(e.message.as_str(), |i| &e.message[..i]);
        DocumentError {
            message: format!("{field}: {message}"),
            field,
        }
    })
}

/// Reads a whole scenario (JSON text), refusing another schema version.
pub fn read_scenario(text: &str) -> Result<Scenario, DocumentError> {
    let s: Scenario = read_document(text, "")?;
    if s.schema_version != SCENARIO_SCHEMA_VERSION {
        return Err(ScenarioError::SchemaVersion {
            found: s.schema_version,
            expected: SCENARIO_SCHEMA_VERSION,
        }
        .into());
    }
    Ok(s)
}

/// Reads a scenario's `deviations` document (JSON text) with the
/// scenario's own reader, so that an error names `deviations.…`; `null` is
/// no deviation.
pub fn read_deviations(text: &str) -> Result<Deviations, DocumentError> {
    Ok(read_scenario(&format!(
        r#"{{"schema_version": {SCENARIO_SCHEMA_VERSION}, "deviations": {text}}}"#
    ))?
    .deviations
    .unwrap_or_default())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bad_value_names_its_path_under_the_root() {
        let e = read_document::<crate::irregularity::ContactFilter>(
            r#"{"kind": "moving_average", "length_mm": "long"}"#,
            "contact_filter",
        )
        .unwrap_err();
        assert!(e.field().starts_with("contact_filter"), "{}", e.field());
        assert!(
            e.message.starts_with(&format!("{}: ", e.field())),
            "{}",
            e.message
        );
        assert!(!e.message.contains(" at line "), "{}", e.message);
    }

    #[test]
    fn a_scenario_error_names_the_field_at_the_root() {
        let e = read_scenario(r#"{"speed_kmh": "fast"}"#).unwrap_err();
        assert_eq!(e.field(), "speed_kmh");
        let e = read_scenario(r#"{"schema_version": 7}"#).unwrap_err();
        assert_eq!(e.field(), "schema_version");
        assert!(read_scenario("{}").is_ok());
    }

    #[test]
    fn deviations_are_read_as_the_scenarios() {
        let d = read_deviations(
            r#"{"schema_version": 1, "supports": [{"relative_sleeper": 2, "preset": "voided"}]}"#,
        )
        .unwrap();
        assert_eq!(d.supports[0].relative_sleeper, 2);
        let e =
            read_deviations(r#"{"schema_version": 1, "supports": [{"sleeper": 2}]}"#).unwrap_err();
        assert!(
            e.field().starts_with("deviations.supports[0]"),
            "{}",
            e.field()
        );
        assert_eq!(read_deviations("null").unwrap(), Deviations::default());
    }
}

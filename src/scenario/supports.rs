//! The support deviations as a front end handles them: the empty document
//! to start a list from, and the key a fit of them is cached under, every
//! value checked first in its interface unit.

use super::ScenarioError;
use crate::coefficients::stretch::MAX_RELATIVE_SLEEPER;
use crate::coefficients::{
    CoefficientError, CoefficientSet, StretchOptions, generate_stretch_from, stretch_key,
};
use crate::track::deviations::{DEVIATIONS_SCHEMA_VERSION, Deviations};

/// The deviations document with no support listed (every bay the track's),
/// of the current schema version: what a front end adds supports to.
pub fn default_deviations() -> Deviations {
    Deviations {
        schema_version: DEVIATIONS_SCHEMA_VERSION,
        supports: Vec::new(),
    }
}

/// The key of a fit of `deviations` on `set`'s track ([`stretch_key`]),
/// after every value is checked in its interface unit and every sleeper
/// lies within ±[`MAX_RELATIVE_SLEEPER`] of the reference sleeper (an error
/// names its field, `"deviations.supports[0].pad_stiffness_factor"`).
pub fn checked_stretch_key(
    set: &CoefficientSet,
    deviations: &Deviations,
) -> Result<String, ScenarioError> {
    deviations
        .supports_at(&set.track, 0, -MAX_RELATIVE_SLEEPER..=MAX_RELATIVE_SLEEPER)
        .map_err(ScenarioError::deviations)?;
    Ok(stretch_key(&set.track_hash, deviations))
}

/// `set` fitted over the stretch of `deviations` on its track, with its own
/// fit options (the joint fit of [`generate_stretch_from`]; seconds).
/// `progress(fraction, stage)` is called on the way; returning `false`
/// stops the fit.
pub fn fit_stretch(
    set: &CoefficientSet,
    deviations: &Deviations,
    progress: &mut dyn FnMut(f64, &str) -> bool,
) -> Result<CoefficientSet, CoefficientError> {
    let options = StretchOptions {
        base: set.options.clone(),
        ..StretchOptions::default()
    };
    generate_stretch_from(set, deviations, &options, progress)
}

// The shipped sets are read natively only.
#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;
    use crate::coefficients::shipped_json;

    fn set() -> CoefficientSet {
        CoefficientSet::from_json(shipped_json("pieringer2008").unwrap()).unwrap()
    }

    #[test]
    fn the_default_document_reads_back_with_its_version() {
        let d = default_deviations();
        assert!(d.supports.is_empty());
        let text = serde_json::to_string(&d).unwrap();
        assert_eq!(Deviations::from_json(&text).unwrap(), d);
    }

    #[test]
    fn a_good_document_gets_the_unchecked_key() {
        let d = Deviations::from_json(
            r#"{"schema_version": 1, "supports": [{"relative_sleeper": 1, "pad_stiffness_factor": 0.5}]}"#,
        )
        .unwrap();
        let s = set();
        assert_eq!(
            checked_stretch_key(&s, &d).unwrap(),
            stretch_key(&s.track_hash, &d)
        );
    }

    #[test]
    fn a_bad_value_names_its_field() {
        let d = Deviations::from_json(
            r#"{"schema_version": 1, "supports": [{"relative_sleeper": 0, "pad_stiffness_factor": -1}]}"#,
        )
        .unwrap();
        let e = checked_stretch_key(&set(), &d).unwrap_err();
        assert_eq!(e.field(), "deviations.supports[0].pad_stiffness_factor");
    }

    #[test]
    fn a_sleeper_too_far_is_refused() {
        let d = Deviations::from_json(&format!(
            r#"{{"schema_version": 1, "supports": [{{"relative_sleeper": {}, "preset": "voided"}}]}}"#,
            MAX_RELATIVE_SLEEPER + 1
        ))
        .unwrap();
        let e = checked_stretch_key(&set(), &d).unwrap_err();
        assert!(
            e.field().starts_with("deviations.supports[0]"),
            "{}",
            e.field()
        );
    }
}

//! What a front end says about a fitted stretch (the page's status line and
//! report, the worker's answer, the CLI's progress line): one summary of a
//! [`StretchFit`] and the set's order, so that the three say the same.

use super::{CoefficientSet, StretchFit};
use serde::{Deserialize, Serialize};

/// A fitted stretch in a few figures.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StretchSummary {
    /// The key of the fit: the hash of the track and the deviations
    /// ([`super::stretch_hash`]).
    pub hash: String,
    /// N: bays on each side of the outermost deviating sleeper.
    pub bays_each_side: usize,
    /// Largest relative change of the receptance at the stretch's ends from
    /// the periodic track's (-; 0.01 = 1 %).
    pub end_change: f64,
    /// Sections over the stretch (every 1 cm).
    pub sections: usize,
    /// Model order of the joint fit (states of the track ODE).
    pub order: usize,
}

impl StretchSummary {
    /// The summary of `stretch`, fitted with `order` states.
    pub fn of(stretch: &StretchFit, order: usize) -> Self {
        Self {
            hash: stretch.hash.clone(),
            bays_each_side: stretch.bays_each_side,
            end_change: stretch.end_change,
            sections: stretch.sections_x_m.len(),
            order,
        }
    }
}

impl std::fmt::Display for StretchSummary {
    /// `±4 bays, 481 sections, order 20`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "±{} bays, {} sections, order {}",
            self.bays_each_side, self.sections, self.order
        )
    }
}

impl CoefficientSet {
    /// The summary of the set's fitted stretch, or `None` for a periodic set.
    pub fn stretch_summary(&self) -> Option<StretchSummary> {
        self.stretch
            .as_ref()
            .map(|st| StretchSummary::of(st, self.order))
    }
}

// The shipped sets are read natively only.
#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;
    use crate::coefficients::shipped_json;

    /// A stretch with known figures on the shipped Table 1 set.
    fn with_stretch() -> CoefficientSet {
        let mut set =
            CoefficientSet::from_json(shipped_json("correa2012-table1").unwrap()).unwrap();
        set.stretch = Some(StretchFit {
            deviations: Default::default(),
            hash: "00ff".into(),
            bays_each_side: 4,
            end_change: 0.0042,
            sections_x_m: (0..=480).map(|k| -2.4 + 0.01 * f64::from(k)).collect(),
            sections: Vec::new(),
            errors: Vec::new(),
        });
        set
    }

    #[test]
    fn a_periodic_set_has_no_stretch_summary() {
        let set = CoefficientSet::from_json(shipped_json("correa2012-table1").unwrap()).unwrap();
        assert_eq!(set.stretch_summary(), None);
    }

    #[test]
    fn the_summary_carries_the_stretch_and_the_order() {
        let set = with_stretch();
        let s = set.stretch_summary().unwrap();
        assert_eq!(s.hash, "00ff");
        assert_eq!(s.bays_each_side, 4);
        assert_eq!(s.end_change, 0.0042);
        assert_eq!(s.sections, 481);
        assert_eq!(s.order, set.order);
        assert_eq!(
            s.to_string(),
            format!("±4 bays, 481 sections, order {}", set.order)
        );
    }

    #[test]
    fn the_summary_is_the_json_the_page_reads() {
        let s = with_stretch().stretch_summary().unwrap();
        let v: serde_json::Value = serde_json::to_value(&s).unwrap();
        for key in ["hash", "bays_each_side", "end_change", "sections", "order"] {
            assert!(v.get(key).is_some(), "{key} missing from {v}");
        }
        let back: StretchSummary = serde_json::from_value(v).unwrap();
        assert_eq!(back, s);
    }
}

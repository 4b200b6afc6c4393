//! The geometry assessment of one weld under a scenario (its speed, filter,
//! criteria and straightedge centre), and what a run reports of it.

use super::error::{check_criteria, shipped_criteria};
use super::{ContactFilter, Criteria, SPEED, Scenario, ScenarioError};
use crate::assess::{self, AssessError, Assessment, GeometryOptions};
use crate::irregularity::MeasuredProfile;
use serde::{Deserialize, Serialize};

/// The geometry assessment of the run's weld, or why there is none.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "status", rename_all = "snake_case")]
pub enum AssessmentOutcome {
    /// Assessed against the scenario's criteria at its speed.
    Assessed(Box<Assessment>),
    /// The weld could not be assessed (e.g. shorter than the straightedge);
    /// the run itself is unaffected.
    NotAssessed {
        /// Interface field at fault.
        field: String,
        /// Why.
        reason: String,
    },
}

impl AssessmentOutcome {
    /// The assessment, if there is one.
    pub fn assessed(&self) -> Option<&Assessment> {
        match self {
            AssessmentOutcome::Assessed(a) => Some(a),
            AssessmentOutcome::NotAssessed { .. } => None,
        }
    }
}

impl Scenario {
    /// The geometry options of the assessment under this scenario's filter.
    fn geometry_options(&self) -> GeometryOptions {
        let d = GeometryOptions::default();
        GeometryOptions {
            weld_x_mm: self.assessment.weld_x_mm,
            moving_average_mm: match self.contact_filter {
                ContactFilter::MovingAverage { length_mm } if length_mm > 0.0 => length_mm,
                _ => d.moving_average_mm,
            },
            wheel_radius_mm: match self.contact_filter {
                ContactFilter::RollingCircle { radius_mm } => radius_mm,
                _ => d.wheel_radius_mm,
            },
        }
    }

    /// The geometry assessment of `profile` at this scenario's speed
    /// against its criteria (the shipped ones by default).
    pub fn assess(&self, profile: &MeasuredProfile) -> Result<assess::Assessment, ScenarioError> {
        let criteria = match &self.assessment.criteria {
            Some(c) => check_criteria(c)?,
            None => shipped_criteria()?,
        };
        SPEED.positive(self.speed_kmh)?;
        self.assess_with(profile, &criteria, &self.geometry_options())
            .map_err(|e| {
                let field = match &e {
                    AssessError::SpeedNotCovered { .. } => "speed_kmh",
                    AssessError::StraightedgeOutsideProfile { .. } => "assessment.weld_x_mm",
                    AssessError::InvalidParameter { field, .. } if field == "wheel_radius_mm" => {
                        "contact_filter.radius_mm"
                    }
                    AssessError::InvalidParameter { field, .. } if field == "moving_average_mm" => {
                        "contact_filter.length_mm"
                    }
                    _ => "weld",
                };
                ScenarioError::Assessment {
                    field: field.into(),
                    source: e,
                }
            })
    }

    /// The geometry assessment of `profile` at this scenario's speed against
    /// `criteria` with the straightedge and filter `options` given (the
    /// batch report's own): [`Scenario::assess`] without the scenario's
    /// criteria and filter, its errors unmapped.
    pub fn assess_with(
        &self,
        profile: &MeasuredProfile,
        criteria: &Criteria,
        options: &GeometryOptions,
    ) -> Result<Assessment, AssessError> {
        assess::assess_geometry(profile, self.speed_kmh, criteria, options)
    }
}

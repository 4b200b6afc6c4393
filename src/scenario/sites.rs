//! The welds of a long profile, each with its own geometry (the 1 m
//! straightedge and the gradient index on its stretch,
//! [`crate::assess::sites`]), its P2 force and the largest force the run
//! gives near it.
//!
//! A profile longer than [`super::LONG_PROFILE_MM`], or one whose welds
//! the engineer marked (`assessment.welds_x_mm`), is a stretch of rail:
//! its welds are those marked, or else the `assessment.propose_welds`
//! deepest local dips. Each is assessed on [x − 750 mm, x + 750 mm]; the
//! outcome's own `assessment` and `p2` are then those of the most critical
//! weld (the smallest straightedge margin).

use super::p2::P2Outcome;
use super::prepare::PlacedProfile;
use super::{AssessmentOutcome, Scenario, ScenarioError};
use crate::assess::sites::{DEFAULT_MIN_SEPARATION_MM, propose_welds, site_window};
use crate::irregularity::MeasuredProfile;
use crate::simulate::moving::{BayPeak, n_to_kn};
use serde::{Deserialize, Serialize};

/// One weld of a long profile.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WeldSite {
    /// Where, profile x, mm.
    pub x_mm: f64,
    /// Where, m, in the outcome's positions.
    pub x_m: f64,
    /// Marked by the engineer (`true`) or proposed as a local dip.
    pub marked: bool,
    /// A proposed weld's depth below the 1 m mean level, mm.
    pub local_dip_mm: Option<f64>,
    /// The largest contact force from a bay before to a bay and a half
    /// after the weld, kN (`null`: the run did not cross it).
    pub peak_force_kn: Option<f64>,
    /// Where that force peaks, m, in the outcome's positions.
    pub peak_force_x_m: Option<f64>,
    /// The geometry of its stretch.
    pub assessment: AssessmentOutcome,
    /// Its P2 force, the dip angle read on its stretch.
    pub p2: Option<P2Outcome>,
}

/// Whether `s` is assessed weld by weld: a long profile, or marked welds.
pub(crate) fn by_site(s: &Scenario, placed: &PlacedProfile) -> bool {
    profile_by_site(s, &placed.profile)
}

fn profile_by_site(s: &Scenario, profile: &MeasuredProfile) -> bool {
    !s.assessment.welds_x_mm.is_empty() || profile.length_mm() > super::LONG_PROFILE_MM
}

/// The welds of `profile` to assess: marked, or proposed (x mm, marked,
/// local dip mm).
fn weld_positions(
    s: &Scenario,
    profile: &MeasuredProfile,
) -> Result<Vec<(f64, bool, Option<f64>)>, ScenarioError> {
    let base_mm = s
        .assessment
        .criteria
        .as_ref()
        .map_or(crate::assess::STRAIGHTEDGE_BASE_MM, |c| c.bands.base_mm);
    if !s.assessment.welds_x_mm.is_empty() {
        return Ok(s
            .assessment
            .welds_x_mm
            .iter()
            .map(|&x| (x, true, None))
            .collect());
    }
    Ok(propose_welds(
        profile,
        s.assessment.propose_welds,
        base_mm,
        DEFAULT_MIN_SEPARATION_MM,
    )
    .map_err(|source| ScenarioError::Assessment {
        field: "assessment.propose_welds".into(),
        source,
    })?
    .into_iter()
    .map(|w| (w.x_mm, false, Some(w.local_dip_mm)))
    .collect())
}

/// The geometry of the weld at `x_mm` on `window`, its stretch of the
/// profile ([`site_window`]).
fn site_assessment(
    s: &Scenario,
    window: &Result<MeasuredProfile, crate::assess::AssessError>,
    x_mm: f64,
) -> AssessmentOutcome {
    match window {
        Ok(w) => {
            let at = Scenario {
                assessment: super::AssessmentInput {
                    weld_x_mm: Some(x_mm),
                    ..s.assessment.clone()
                },
                ..s.without_weld()
            };
            match at.assess(w) {
                Ok(a) => AssessmentOutcome::Assessed(Box::new(a)),
                Err(e) => AssessmentOutcome::NotAssessed {
                    field: e.field(),
                    reason: e.to_string(),
                },
            }
        }
        Err(e) => AssessmentOutcome::NotAssessed {
            field: "assessment.welds_x_mm".into(),
            reason: e.to_string(),
        },
    }
}

impl Scenario {
    /// The geometry assessment of `profile` as the page's profile view
    /// shows it: the profile as one weld ([`Scenario::assess`]), or, on a
    /// long profile or with welds marked, its most critical weld's, on that
    /// weld's stretch (as the run's outcome gives it).
    pub fn assess_profile(
        &self,
        profile: &MeasuredProfile,
    ) -> Result<crate::assess::Assessment, ScenarioError> {
        if !profile_by_site(self, profile) {
            return self.assess(profile);
        }
        let outcomes: Vec<AssessmentOutcome> = weld_positions(self, profile)?
            .into_iter()
            .map(|(x, _, _)| site_assessment(self, &site_window(profile, x), x))
            .collect();
        let critical = most_critical(outcomes.iter()).and_then(|k| outcomes[k].assessed());
        match (critical, outcomes.first()) {
            (Some(a), _) => Ok(a.clone()),
            (None, Some(AssessmentOutcome::NotAssessed { field, reason })) => {
                Err(ScenarioError::Unassessed {
                    field: field.clone(),
                    reason: reason.clone(),
                })
            }
            _ => Err(ScenarioError::Unassessed {
                field: "assessment.welds_x_mm".into(),
                reason: "no weld found on the profile: mark the welds to assess".into(),
            }),
        }
    }
}

/// The welds of the profile of `s` (see the module docs), with the run's
/// bay peaks (bays of `bay_m`) and the outcome's offset of positions.
pub(crate) fn weld_sites(
    s: &Scenario,
    placed: &PlacedProfile,
    bay_peaks: &[BayPeak],
    bay_m: f64,
    offset_m: f64,
) -> Result<Vec<WeldSite>, ScenarioError> {
    let welds = weld_positions(s, &placed.profile)?;
    Ok(welds
        .into_iter()
        .map(|(x_mm, marked, local_dip_mm)| {
            let run_x = placed.run_x_m(x_mm);
            let near = bay_peaks
                .iter()
                .filter(|p| p.x_m >= run_x - bay_m && p.x_m <= run_x + 1.5 * bay_m)
                .max_by(|a, b| a.force_n.total_cmp(&b.force_n));
            let window = site_window(&placed.profile, x_mm);
            let assessment = site_assessment(s, &window, x_mm);
            let p2 = window
                .ok()
                .map(|w| P2Outcome::from_result(s.without_weld().p2_at(&w)));
            WeldSite {
                x_mm,
                x_m: run_x + offset_m,
                marked,
                local_dip_mm,
                peak_force_kn: near.map(|p| n_to_kn(p.force_n)),
                peak_force_x_m: near.map(|p| p.x_m + offset_m),
                assessment,
                p2,
            }
        })
        .collect())
}

/// The most critical site: the smallest straightedge margin among those
/// assessed (the first site when none is).
pub(crate) fn critical(sites: &[WeldSite]) -> Option<&WeldSite> {
    most_critical(sites.iter().map(|w| &w.assessment))
        .map(|k| &sites[k])
        .or(sites.first())
}

/// The index of the assessed outcome with the smallest straightedge margin
/// (the first of equals), `None` when none is assessed.
fn most_critical<'a>(outcomes: impl Iterator<Item = &'a AssessmentOutcome>) -> Option<usize> {
    outcomes
        .enumerate()
        .filter_map(|(k, o)| o.assessed().map(|a| (k, a.straightedge_margin_mm)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(k, _)| k)
}

impl Scenario {
    /// This scenario without its weld (what a site's assessment needs: the
    /// speed, filter, criteria and P2 inputs), cheap to clone.
    fn without_weld(&self) -> Scenario {
        Scenario {
            schema_version: self.schema_version,
            track: self.track.clone(),
            custom_track: None,
            fit_file: None,
            track_path: self.track_path,
            speed_kmh: self.speed_kmh,
            vehicle: self.vehicle.clone(),
            weld: None,
            flat: self.flat,
            flat_wheel: self.flat_wheel,
            contact_filter: self.contact_filter,
            run: self.run,
            assessment: self.assessment.clone(),
            deviations: self.deviations.clone(),
        }
    }
}

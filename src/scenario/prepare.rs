//! A scenario prepared for the core: its run in SI units, where its weld and
//! flat sit, the weld's profile as placed along the run, the reference
//! sleeper of its deviations, and the fitted stretch placed there.

use super::error::profile_error;
use super::summary::{Coordinates, DeviatingSleeper, Placed};
use super::{
    ContactFilter, DEFAULT_LENGTH_M, HERTZ, IRREGULARITY_BAY, MeasuredProfile, Scenario,
    ScenarioError, WELD_POSITION,
};
use crate::contact::Contact;
use crate::irregularity::{Irregularity, Placement, Weld, WeldAnchor, WheelFlat};
use crate::math::round_micro;
use crate::simulate::moving::{
    OutputOptions, RUN_IN_BAYS, Run, StretchPlacement, Vehicle, default_method, kmh_to_m_per_s,
    kn_to_n, m_to_mm, mm_to_m,
};

/// A scenario converted for the core: the run, where its irregularities
/// sit, and the weld's raw samples with the profile x placed at its anchor.
pub(crate) struct Prepared {
    pub run: Run,
    pub bay_m: f64,
    pub placed: Placed,
    pub weld: Option<PlacedProfile>,
    /// What the run keeps of its samples.
    pub output: OutputOptions,
    /// What the reported positions are measured in: the profile's own x for
    /// a measured stretch of rail (see [`Scenario::prepare`]), else the
    /// run's.
    pub coordinates: Coordinates,
    /// Reported positions are the run's plus this, m: 0 in the run's
    /// coordinates, the shift to the profile's own x in its.
    pub offset_m: f64,
    /// The reference sleeper k₀ of the deviations (at x = k₀L): nearest the
    /// weld's deepest point, the flat's centre where it first meets the
    /// rail, or the middle of the run.
    pub reference_sleeper: i64,
    /// The relative sleepers the run passes over (the deviations must lie
    /// among them).
    pub run_sleepers: std::ops::RangeInclusive<i64>,
}

impl Prepared {
    /// The scenario's deviations resolved at the reference sleeper (none
    /// when it has none).
    pub(crate) fn supports(
        &self,
        s: &Scenario,
        track: &crate::track::Track,
    ) -> Result<crate::track::SupportOverrides, ScenarioError> {
        match s.deviations.as_ref().filter(|d| !d.supports.is_empty()) {
            None => Ok(crate::track::SupportOverrides::none()),
            Some(d) => d
                .supports_at(track, self.reference_sleeper, self.run_sleepers.clone())
                .map_err(ScenarioError::deviations),
        }
    }

    /// Every deviating sleeper must lie in the run (the range of
    /// [`Deviations::supports_at`](crate::track::deviations::Deviations::supports_at),
    /// checked without reading the values).
    pub(crate) fn check_run_sleepers(
        &self,
        d: &crate::track::deviations::Deviations,
    ) -> Result<(), ScenarioError> {
        let (lo, hi) = (*self.run_sleepers.start(), *self.run_sleepers.end());
        match d
            .supports
            .iter()
            .position(|s| !self.run_sleepers.contains(&s.relative_sleeper))
        {
            None => Ok(()),
            Some(i) => Err(ScenarioError::Deviations {
                field: format!("deviations.supports[{i}].relative_sleeper"),
                message: format!(
                    "sleeper {} is not among the run's: must be between {lo} and {hi}",
                    d.supports[i].relative_sleeper
                ),
            }),
        }
    }

    /// The deviating sleepers where the run puts them (run x).
    pub(crate) fn deviating_sleepers(&self, s: &Scenario) -> Vec<DeviatingSleeper> {
        let Some(d) = &s.deviations else {
            return Vec::new();
        };
        d.sorted_supports()
            .into_iter()
            .map(|sd| DeviatingSleeper {
                relative_sleeper: sd.relative_sleeper,
                // k·L to the micrometre: no 1.9500000000000002 m.
                x_m: round_micro(
                    (self.reference_sleeper + sd.relative_sleeper) as f64 * self.bay_m,
                ),
                description: sd.describe(),
                condition: sd.condition(),
            })
            .collect()
    }
}

/// A weld profile as placed along the run: its profile x `anchor_mm` sits
/// at the run's `anchor_m`.
pub(crate) struct PlacedProfile {
    pub profile: MeasuredProfile,
    pub anchor_mm: f64,
    pub anchor_m: f64,
}

impl PlacedProfile {
    /// The run's x (m) of profile x `x_mm`.
    pub fn run_x_m(&self, x_mm: f64) -> f64 {
        self.anchor_m + mm_to_m(x_mm - self.anchor_mm)
    }

    /// The profile's x (mm) at run x `x_m`.
    pub fn profile_x_mm(&self, x_m: f64) -> f64 {
        self.anchor_mm + m_to_mm(x_m - self.anchor_m)
    }
}

/// The fitted `stretch` for the scenario's deviations on `track`, placed at
/// the run's reference sleeper; `None` without deviations. The stretch must
/// be a fit of exactly these deviations on this track
/// ([`crate::coefficients::stretch_key`] of `track_hash`, the set's), else
/// [`ScenarioError::StretchNotFitted`]; the deviations must lie among the
/// run's sleepers.
pub(crate) fn placed_stretch(
    track: &crate::track::Track,
    track_hash: &str,
    stretch: Option<&crate::coefficients::StretchFit>,
    s: &Scenario,
    prepared: &Prepared,
) -> Result<Option<StretchPlacement>, ScenarioError> {
    let Some(d) = s.deviations.as_ref().filter(|d| !d.supports.is_empty()) else {
        return Ok(None);
    };
    // Every value checked natively and in the worker (which fits the
    // stretch, so a set that carries it has had them checked); the page's
    // module checks only that the sleepers lie in the run.
    #[cfg(any(not(target_arch = "wasm32"), feature = "worker"))]
    prepared.supports(s, track)?;
    #[cfg(all(target_arch = "wasm32", not(feature = "worker")))]
    let _ = track;
    prepared.check_run_sleepers(d)?;
    let hash = crate::coefficients::stretch_key(track_hash, d);
    match stretch {
        Some(st) if st.hash == hash => Ok(Some(StretchPlacement {
            sleeper_m: prepared.reference_sleeper as f64 * prepared.bay_m,
            sections_m: st.sections_x_m.clone(),
            sections: st.sections.clone(),
        })),
        _ => Err(ScenarioError::StretchNotFitted),
    }
}

impl Scenario {
    /// The contact filter as applied, with a zero-length moving average
    /// read as none.
    fn filter(&self) -> ContactFilter {
        self.contact_filter.effective()
    }

    /// The core's run on a track of sleeper spacing `bay_m` (see the module
    /// docs for the layout). Checks the scenario first.
    ///
    /// A weld whose profile is long enough to reach back into the run-in is
    /// moved on by whole bays (its place in the bay unchanged), so that any
    /// length of profile runs whole; with `sleeper_at_mm`, the profile's
    /// first sample is placed in its bay by that sleeper.
    ///
    /// A measured stretch of rail (a profile longer than the run-in, or one
    /// placed by `sleeper_at_mm`) reports every position in the profile's
    /// own x, the frame the engineer measured it in; a short weld profile
    /// keeps the run's x, as the paper's figures do.
    pub(crate) fn prepare(&self, bay_m: f64) -> Result<Prepared, ScenarioError> {
        self.check()?;
        let contact = Contact::from_gn_per_m15(self.vehicle.hertz_gn_per_m15)
            .map_err(|_| HERTZ.out_of_range(self.vehicle.hertz_gn_per_m15, "must be > 0"))?;
        let filter = self.filter();
        let mut placed = Placed::default();
        let mut parts = Vec::new();
        let mut raw = None;
        let mut offset_m = 0.0;
        let mut coordinates = Coordinates::Run;
        let mut weld_end_m = None;
        if let Some(w) = &self.weld {
            let profile = w.profile()?;
            let first_mm = profile.x_mm()[0];
            let (anchor, fraction) = match w.sleeper_at_mm {
                // The first sample sits this far after a sleeper.
                Some(at_mm) => (
                    WeldAnchor::ProfileX { x_mm: first_mm },
                    ((first_mm - at_mm) / (bay_m * 1e3)).rem_euclid(1.0) % 1.0,
                ),
                None => (WeldAnchor::DeepestPoint, w.fraction_of_bay(bay_m)),
            };
            let placement = Placement::new(bay_m, 0.0, IRREGULARITY_BAY, fraction)
                .map_err(|_| WELD_POSITION.out_of_range(fraction, "must be in [0, 1)"))?;
            let mut weld = Weld {
                filter,
                anchor,
                ..Weld::new(profile.clone(), placement)
            };
            // One sampling of the (long) profile: its anchor, deepest point
            // and extent along the run.
            let facts = weld
                .placement_facts()
                .map_err(|e| profile_error(filter, e))?;
            let anchor_mm = facts.anchor_mm;
            let (start, end) = facts.support_m;
            let run_in_end = RUN_IN_BAYS * bay_m;
            let behind = ((run_in_end - start) / bay_m).ceil().max(0.0);
            if behind > 0.0 {
                if behind > f64::from(u32::MAX - IRREGULARITY_BAY) {
                    return Err(ScenarioError::ProfileSource {
                        reason: "the profile is too long for the run",
                    });
                }
                weld.placement.bay += behind as u32;
            }
            weld_end_m = Some(end + behind * bay_m);
            let anchor_m = weld.placement.anchor_m();
            // The summary's deepest point, wherever the sleepers put it.
            placed.weld_anchor_m = Some(anchor_m + (facts.deepest_mm - anchor_mm) * 1e-3);
            let run_in_mm = m_to_mm(RUN_IN_BAYS * bay_m);
            if w.sleeper_at_mm.is_some() || profile.length_mm() > run_in_mm {
                coordinates = Coordinates::Profile;
                offset_m = anchor_mm * 1e-3 - anchor_m;
            }
            raw = Some(PlacedProfile {
                profile,
                anchor_mm,
                anchor_m,
            });
            parts.push(Irregularity::Weld(weld));
        }
        if let Some(f) = &self.flat {
            let first = (f64::from(IRREGULARITY_BAY) + f.position_fraction_of_bay) * bay_m;
            placed.flat_first_contact_m = Some(first);
            parts.push(Irregularity::Flat(WheelFlat {
                depth_mm: f.depth_mm,
                length_mm: f.length_mm,
                first_contact_m: first,
                wheel_radius_m: f.wheel_radius_mm.map(mm_to_m),
            }));
        }
        let irregularity = match parts.len() {
            0 => Irregularity::None,
            1 => parts.remove(0),
            _ => Irregularity::Sum { parts },
        };
        // A weld was checked as it was sampled; a flat alone is checked here.
        if self.weld.is_none() {
            irregularity
                .prepare()
                .map_err(|e| profile_error(filter, e))?;
        }
        // The whole profile by default: to one bay past its end.
        let length_m = self.run.length_m.unwrap_or_else(|| {
            weld_end_m.map_or(DEFAULT_LENGTH_M, |end| DEFAULT_LENGTH_M.max(end + bay_m))
        });
        self.check_samples(length_m)?;
        let reference_x_m = match (placed.weld_anchor_m, self.flat) {
            (Some(x), _) => x,
            (None, Some(f)) => {
                placed.flat_first_contact_m.unwrap_or(0.0) + mm_to_m(0.5 * f.length_mm)
            }
            (None, None) => 0.5 * length_m,
        };
        let reference_sleeper = (reference_x_m / bay_m).round() as i64;
        let last_sleeper = (length_m / bay_m).floor() as i64;
        let run_sleepers = -reference_sleeper..=last_sleeper - reference_sleeper;
        Ok(Prepared {
            run: Run {
                vehicle: Vehicle {
                    wheel_load_n: kn_to_n(self.vehicle.wheel_load_kn),
                    unsprung_mass_kg: self.vehicle.unsprung_mass_kg,
                    contact,
                },
                irregularity,
                speed_m_per_s: kmh_to_m_per_s(self.speed_kmh),
                x_start_m: 0.0,
                length_m,
                output_step_m: mm_to_m(self.run.output_step_mm),
                method: default_method(),
                solver: Default::default(),
            },
            bay_m,
            placed,
            weld: raw,
            output: OutputOptions {
                max_points: Some(self.run.max_output_points),
            },
            coordinates,
            offset_m,
            reference_sleeper,
            run_sleepers,
        })
    }

    /// The core's run of this scenario on a track of sleeper spacing
    /// `bay_m` (SI units, the layout of the module docs), checked.
    pub fn to_run(&self, bay_m: f64) -> Result<Run, ScenarioError> {
        Ok(self.prepare(bay_m)?.run)
    }
}

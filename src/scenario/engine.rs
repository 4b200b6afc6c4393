//! The calculator: a coefficient set with its track ODEs, built once per
//! track path, and the conversion of a [`Scenario`] into the core's
//! [`Run`] — units, placement, contact filter, nothing else.

use super::outcome::{Coordinates, DeviatingSleeper, ForceEventOut, Placed, RunLayout};
use super::*;
use crate::assess::{self, AssessError, GeometryOptions};
use crate::coefficients::{CoefficientSet, GenerateOptions, generate};
use crate::contact::Contact;
use crate::irregularity::{
    Irregularity, IrregularityError, Placement, Weld, WeldAnchor, WheelFlat,
};
use crate::math::round_micro;
use crate::simulate::moving::{
    MovingTrack, OutputOptions, RUN_IN_BAYS, Run, SimError, SimResult, StretchPlacement, TrackForm,
    Vehicle, default_method, kmh_to_m_per_s, kn_to_n, m_to_mm, mm_to_m, n_to_kn,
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
    /// Reported positions are the run's plus this, m: 0, or in the
    /// profile's own x when the scenario places the sleepers in it.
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

/// The core's form of a track path.
fn form(path: TrackPath) -> TrackForm {
    match path {
        TrackPath::CommonPole => TrackForm::default(),
        TrackPath::Paper => TrackForm::PAPER,
    }
}

fn slot(path: TrackPath) -> usize {
    match path {
        TrackPath::CommonPole => 0,
        TrackPath::Paper => 1,
    }
}

/// The interface field of a profile error under `filter`.
fn profile_error(filter: ContactFilter, source: IrregularityError) -> ScenarioError {
    let field = match (&source, filter) {
        (IrregularityError::TooLarge { .. }, ContactFilter::RollingCircle { .. }) => {
            "contact_filter.radius_mm"
        }
        _ => "weld",
    };
    ScenarioError::Profile {
        field: field.into(),
        source,
    }
}

/// The interface field of a run's error: the layout ones name the input
/// that moves the irregularity or the run's end.
pub(crate) fn sim_error(e: SimError) -> ScenarioError {
    match e {
        SimError::IrregularityInRunIn { .. } => ScenarioError::Layout {
            field: "weld",
            source: e,
        },
        SimError::LengthShorterThanRunIn { .. } => ScenarioError::Layout {
            field: "run.length_m",
            source: e,
        },
        SimError::Irregularity(source) => ScenarioError::Profile {
            field: "weld".into(),
            source,
        },
        e => ScenarioError::Simulation(e),
    }
}

/// Validates both criteria documents; errors name the field under
/// `assessment.criteria.`.
pub(crate) fn check_criteria(c: &CriteriaDocument) -> Result<Criteria, ScenarioError> {
    c.validated().map_err(|(doc, e)| {
        use AssessError as E;
        let inner = match &e {
            E::InvalidParameter { field, .. }
            | E::Empty { field, .. }
            | E::SpeedRangeNotContiguous { field, .. }
            | E::SpeedsNotIncreasing { field, .. }
            | E::OpenRangeNotLast { field } => Some(field.clone()),
            _ => None,
        };
        ScenarioError::Criteria {
            field: match inner {
                Some(f) => format!("assessment.criteria.{doc}.{f}"),
                None => format!("assessment.criteria.{doc}"),
            },
            source: e,
        }
    })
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
    /// first sample is placed in its bay by that sleeper, and the reported
    /// positions are the profile's own x.
    pub(crate) fn prepare(&self, bay_m: f64) -> Result<Prepared, ScenarioError> {
        self.check()?;
        let contact = Contact::from_gn_per_m15(self.vehicle.hertz_gn_per_m15)
            .map_err(|_| HERTZ.out_of_range(self.vehicle.hertz_gn_per_m15, "must be > 0"))?;
        let filter = self.filter();
        let mut placed = Placed::default();
        let mut parts = Vec::new();
        let mut raw = None;
        let mut offset_m = 0.0;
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
            if w.sleeper_at_mm.is_some() {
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
            None => Criteria::shipped().map_err(|source| ScenarioError::Criteria {
                field: "assessment.criteria".into(),
                source,
            })?,
        };
        let speed = SPEED.positive(self.speed_kmh)?;
        assess::assess_geometry(profile, speed, &criteria, &self.geometry_options()).map_err(|e| {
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
}

/// The wheel-over-weld calculator for one coefficient set. Builds each
/// track path's ODEs on first use and reuses them for every run.
#[derive(Debug)]
pub struct Calculator {
    set: CoefficientSet,
    tracks: [Option<Result<MovingTrack, ScenarioError>>; 2],
}

impl Calculator {
    /// A calculator on `set`.
    pub fn new(set: CoefficientSet) -> Self {
        Self {
            set,
            tracks: [None, None],
        }
    }

    /// A calculator on the set of JSON text `json` (`data/fits/*.json`).
    pub fn from_json(json: &str) -> Result<Self, ScenarioError> {
        CoefficientSet::from_json(json)
            .map(Self::new)
            .map_err(ScenarioError::coefficients)
    }

    /// The coefficient set.
    pub fn set(&self) -> &CoefficientSet {
        &self.set
    }

    /// Sleeper spacing L, m.
    pub fn bay_m(&self) -> f64 {
        self.set.track.sleeper_spacing_m
    }

    /// Whether the `"common-pole"` path applies (one pole set for the bay).
    pub fn supports_common_pole(&self) -> bool {
        matches!(self.set.model, crate::fit::BayModel::SharedPoles(_))
    }

    /// The track ODEs of `path`, built on first use.
    pub fn track(&mut self, path: TrackPath) -> Result<&MovingTrack, ScenarioError> {
        let set = &self.set;
        self.tracks[slot(path)]
            .get_or_insert_with(|| {
                MovingTrack::new(&set.track_fit(), form(path)).map_err(|source| {
                    ScenarioError::TrackPath {
                        path: path.name(),
                        source,
                    }
                })
            })
            .as_ref()
            .map_err(Clone::clone)
    }

    /// The scenario with every default filled in for this set: the weld's
    /// position in the bay, and the coefficient set's name. What
    /// `wheelrail simulate --print-scenario` prints.
    pub fn resolved(&self, s: &Scenario) -> Result<Scenario, ScenarioError> {
        let mut r = s.clone();
        if let Some(w) = &mut r.weld {
            w.position_fraction_of_bay = Some(w.fraction_of_bay(self.bay_m()));
        }
        if r.fit_file.is_none()
            && let Some(name) = s.coefficient_set_name()?
        {
            r.track = name;
        }
        Ok(r)
    }

    fn labels(&self, s: &Scenario) -> [String; 4] {
        let set = match (&s.fit_file, s.coefficient_set_name()) {
            (Some(f), _) => f.clone(),
            (None, Ok(Some(n))) => n,
            _ => s.track.clone(),
        };
        [
            self.set.track.id.clone(),
            set,
            s.track_path.name().into(),
            match s.run.model {
                Model::Fast => "fast".into(),
                Model::Fe => "fe".into(),
            },
        ]
    }

    /// One fast run of `s`: the core's result and the layout.
    pub(crate) fn simulate(
        &mut self,
        s: &Scenario,
    ) -> Result<(SimResult, Prepared), ScenarioError> {
        let prepared = s.prepare(self.bay_m())?;
        let stretch = self.stretch(s, &prepared)?;
        let path = s.track_path;
        let track = self.track(path)?;
        let result = match stretch {
            None => track.simulate_with(&prepared.run, &prepared.output),
            Some(st) => track
                .with_stretch(&st)
                .map_err(|source| ScenarioError::TrackPath {
                    path: path.name(),
                    source,
                })?
                .simulate_with(&prepared.run, &prepared.output),
        }
        .map_err(sim_error)?;
        Ok((result, prepared))
    }

    /// The fitted stretch for the scenario's deviations, placed at its
    /// reference sleeper ([`placed_stretch`]).
    fn stretch(
        &self,
        s: &Scenario,
        prepared: &Prepared,
    ) -> Result<Option<StretchPlacement>, ScenarioError> {
        placed_stretch(
            &self.set.track,
            &self.set.track_hash,
            self.set.stretch.as_ref(),
            s,
            prepared,
        )
    }

    /// Runs the scenario on the fast model and returns the [`Outcome`]:
    /// the summary, the series and the weld's geometry assessment.
    /// `s.run.model` must be [`Model::Fast`] (the FE reference is
    /// [`run_reference`]).
    pub fn run(&mut self, s: &Scenario) -> Result<Outcome, ScenarioError> {
        if s.run.model == Model::Fe {
            return Err(ScenarioError::Unsupported {
                field: "run.model",
                reason: "the FE reference runs with run_reference (wheelrail simulate --model fe)",
            });
        }
        let (result, prepared) = self.simulate(s)?;
        Ok(self.outcome(s, &result, &prepared))
    }

    fn outcome(&self, s: &Scenario, result: &SimResult, prepared: &Prepared) -> Outcome {
        let labels = self.labels(s);
        let labels = [
            labels[0].as_str(),
            labels[1].as_str(),
            labels[2].as_str(),
            labels[3].as_str(),
        ];
        outcome(s, result, prepared, labels, TrackFacts::of(&self.set))
    }

    /// Largest contact force (kN) at each speed of `speeds_kmh`, the rest
    /// of `s` as given. An error names the speed (`speeds_kmh[3]`).
    pub fn sweep_speeds(
        &mut self,
        s: &Scenario,
        speeds_kmh: &[f64],
    ) -> Result<Vec<f64>, ScenarioError> {
        self.sweep(s, speeds_kmh, "speeds_kmh", |s, v| s.speed_kmh = v)
    }

    /// Largest contact force (kN) with the weld's deepest point at each
    /// fraction of the bay in `fractions` (with no weld, the flat's first
    /// contact moves instead), the rest of `s` as given.
    pub fn sweep_positions(
        &mut self,
        s: &Scenario,
        fractions: &[f64],
    ) -> Result<Vec<f64>, ScenarioError> {
        self.sweep(s, fractions, "fractions", |s, f| {
            match (&mut s.weld, &mut s.flat) {
                (Some(w), _) => w.position_fraction_of_bay = Some(f),
                (None, Some(flat)) => flat.position_fraction_of_bay = f,
                (None, None) => {}
            }
        })
    }

    /// The largest force of `s` with each of `values` put in by `put`; an
    /// error names `name[i]`.
    fn sweep(
        &mut self,
        s: &Scenario,
        values: &[f64],
        name: &str,
        put: impl Fn(&mut Scenario, f64),
    ) -> Result<Vec<f64>, ScenarioError> {
        let mut s = s.clone();
        values
            .iter()
            .enumerate()
            .map(|(i, &v)| {
                put(&mut s, v);
                self.max_force_kn(&s).map_err(|e| ScenarioError::Sweep {
                    field: format!("{name}[{i}]"),
                    source: Box::new(e),
                })
            })
            .collect()
    }

    fn max_force_kn(&mut self, s: &Scenario) -> Result<f64, ScenarioError> {
        Ok(crate::simulate::moving::n_to_kn(
            self.simulate(s)?.0.summary.max_force_n,
        ))
    }

    /// The worst case over the bay ([`super::bay_sweep`]) with `positions`
    /// weld positions.
    pub fn bay_sweep(
        &mut self,
        s: &Scenario,
        positions: usize,
    ) -> Result<super::BaySweep, ScenarioError> {
        let options = super::BaySweepOptions {
            positions,
            ..Default::default()
        };
        let facts = TrackFacts::of(&self.set);
        let stretch = self.stretch(s, &s.prepare(self.bay_m())?)?;
        let track = self.track(s.track_path)?;
        super::sweep::bay_sweep_with(track, stretch.as_ref(), &facts, s, &options)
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

/// The outcome of a run (fast or reference) in interface units.
fn outcome(
    s: &Scenario,
    result: &SimResult,
    prepared: &Prepared,
    labels: [&str; 4],
    facts: TrackFacts,
) -> Outcome {
    let series = &result.series;
    let irregularity_raw_mm = match &prepared.weld {
        Some(w) => series
            .x_m
            .iter()
            .map(|&x| w.profile.r_at_mm(w.profile_x_mm(x)))
            .collect(),
        None => vec![0.0; series.len()],
    };
    let site_mode = prepared
        .weld
        .as_ref()
        .is_some_and(|w| super::sites::by_site(s, w));
    let mut weld_sites = Vec::new();
    let mut site_error = None;
    if let Some(w) = prepared.weld.as_ref().filter(|_| site_mode) {
        match super::sites::weld_sites(s, w, &result.bay_peaks, prepared.bay_m, prepared.offset_m) {
            Ok(v) => weld_sites = v,
            Err(e) => site_error = Some(e),
        }
    }
    // A stretch of rail is assessed weld by weld below, not as one weld.
    let assessment =
        prepared
            .weld
            .as_ref()
            .filter(|_| !site_mode)
            .map(|w| match s.assess(&w.profile) {
                Ok(a) => AssessmentOutcome::Assessed(Box::new(a)),
                Err(e) => AssessmentOutcome::NotAssessed {
                    field: e.field(),
                    reason: e.to_string(),
                },
            });
    let summary = Summary::new(
        &result.summary,
        labels,
        s.speed_kmh,
        prepared.bay_m,
        prepared.placed,
    );
    let weld = prepared.weld.as_ref().map(|PlacedProfile { profile, .. }| {
        let depth_mm = series
            .irregularity_mm()
            .iter()
            .fold(0.0_f64, |a, r| a.max(r.abs()));
        super::warning::WeldFacts::new(profile, depth_mm)
    });
    let warnings = super::warning::warnings(s, facts, weld, Some(&summary));
    let output_samples = prepared.run.output_points() as usize;
    let decimated = series.len() < output_samples;
    // Not the run-in's: the wheel starts at rest there.
    let run_in_end = prepared.run.x_start_m + RUN_IN_BAYS * prepared.bay_m;
    let first_bay = result
        .bay_peaks
        .partition_point(|p| p.x_m < run_in_end - 1e-9);
    let events = crate::simulate::moving::force_events(
        &result.bay_peaks[first_bay..],
        prepared.bay_m,
        s.run.events,
    )
    .into_iter()
    .map(|e| ForceEventOut {
        x_m: e.x_m,
        force_kn: n_to_kn(e.force_n),
        dynamic_increment_percent: 100.0 * (e.force_n / result.summary.static_force_n - 1.0),
        sleeper_x_m: e.sleeper_x_m,
    })
    .collect();
    let series = Series {
        x_m: series.x_m.clone(),
        t_s: series.t_s.clone(),
        force_kn: series.force_kn(),
        wheel_mm: series.wheel_mm(),
        rail_mm: series.rail_mm(),
        irregularity_mm: series.irregularity_mm(),
        irregularity_raw_mm,
    };
    // The force split low-passes the whole series: not a decimated one.
    let mut p2 = if site_mode {
        None
    } else {
        s.p2((!decimated).then_some(&series))
            .map(super::p2::P2Outcome::from_result)
    };
    // A stretch of rail: the verdict and P2 of its most critical weld.
    let mut assessment = assessment;
    if site_mode {
        let critical = super::sites::critical(&weld_sites);
        assessment = Some(match (critical, site_error) {
            (_, Some(e)) => AssessmentOutcome::NotAssessed {
                field: e.field(),
                reason: e.to_string(),
            },
            (Some(c), None) => c.assessment.clone(),
            (None, None) => AssessmentOutcome::NotAssessed {
                field: "assessment.welds_x_mm".into(),
                reason: "no weld found on the profile: mark the welds to assess".into(),
            },
        });
        if let Some(c) = critical {
            p2 = c.p2.clone();
        }
    }
    let layout = RunLayout {
        coordinates: if s.weld.as_ref().is_some_and(|w| w.sleeper_at_mm.is_some()) {
            Coordinates::Profile
        } else {
            Coordinates::Run
        },
        start_x_m: prepared.run.x_start_m,
        length_m: prepared.run.length_m,
        sleeper_x_m: 0.0,
        reference_sleeper_x_m: prepared.reference_sleeper as f64 * prepared.bay_m,
        output_samples,
        series_samples: series.len(),
        series_decimated: decimated,
    };
    let mut out = Outcome {
        summary,
        series,
        assessment,
        p2,
        warnings,
        events,
        layout,
        weld_sites,
        deviating_sleepers: prepared.deviating_sleepers(s),
    };
    out.shift_x(prepared.offset_m);
    out
}

/// Runs the scenario on the FE reference ([`crate::reference`]) over the
/// track of `set` (causal tracks only; a hysteretic one is refused with the
/// reason), with the same layout, vehicle and filter as the fast model.
pub fn run_reference(
    set: &CoefficientSet,
    s: &Scenario,
    options: &crate::reference::ReferenceOptions,
) -> Result<Outcome, ScenarioError> {
    run_reference_with_progress(set, s, options, &mut |_| {})
}

/// [`run_reference`], telling `progress` the fraction of the run done (0 to
/// 1) as it goes.
pub fn run_reference_with_progress(
    set: &CoefficientSet,
    s: &Scenario,
    options: &crate::reference::ReferenceOptions,
    progress: &mut dyn FnMut(f64),
) -> Result<Outcome, ScenarioError> {
    let prepared = s.prepare(set.track.sleeper_spacing_m)?;
    let supports = prepared.supports(s, &set.track)?;
    let options = crate::reference::ReferenceOptions {
        output: prepared.output,
        ..*options
    };
    let result = crate::reference::simulate_reference_local(
        &set.track,
        &supports,
        &prepared.run,
        &options,
        progress,
    )
    .map_err(|e| match e {
        crate::reference::ReferenceError::Run(e) => sim_error(e),
        e => ScenarioError::Reference {
            message: e.to_string(),
        },
    })?;
    let calc = Calculator::new(set.clone());
    let fe = Scenario {
        run: RunOptions {
            model: Model::Fe,
            ..s.run
        },
        ..s.clone()
    };
    let labels = calc.labels(&fe);
    Ok(outcome(
        &fe,
        &result,
        &prepared,
        [&labels[0], &labels[1], &labels[2], &labels[3]],
        TrackFacts::of(set),
    ))
}

/// Computes the receptances of a custom track at the shipped sets' sections
/// and lines and fits them with the core's default options (vector fitting,
/// automatic order), as `wheelrail fit` does. Takes about a second natively;
/// the page runs it in a Web Worker. `sections` and `fmax_hz` override the
/// defaults (every 4 cm, 2.5 kHz).
pub fn fit_custom_track(
    track: &CustomTrack,
    sections: Option<usize>,
    fmax_hz: Option<f64>,
) -> Result<CoefficientSet, ScenarioError> {
    let track = track.to_track()?;
    let defaults = GenerateOptions::default();
    if let Some(n) = sections {
        Field::new("fit_options.sections", "sections over half a bay", "").check(
            n as f64,
            |v| v >= 2.0,
            "must be at least 2",
        )?;
    }
    if let Some(f) = fmax_hz {
        Field::new("fit_options.fmax_hz", "highest fitted frequency", "Hz").positive(f)?;
    }
    let options = GenerateOptions {
        sections,
        fmax_hz: fmax_hz.unwrap_or(defaults.fmax_hz),
        ..defaults
    };
    generate(&track, &options).map_err(ScenarioError::coefficients)
}

//! What a scenario run gives, in interface units, with one set of field
//! names for the CLI's JSON, the wasm API and the series CSV.

use crate::assess::Assessment;
use crate::math::round_micro;
use crate::simulate::moving::{SimStatus, Summary as CoreSummary, m_to_mm, n_to_kn};
use crate::track::deviations::SupportCondition;
use serde::{Deserialize, Serialize};

/// A contact loss, in interface units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ContactLossOut {
    /// Where contact was lost, m.
    pub start_x_m: f64,
    /// Where it was regained, m (`null`: still in flight at the end).
    pub end_x_m: Option<f64>,
    /// Length in flight, mm (`null`: still in flight at the end).
    pub length_mm: Option<f64>,
}

/// The figures of a run, in interface units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// The track's id (of its definition, e.g. `"correa2012-table1"`).
    pub track: String,
    /// The coefficient set run on (e.g. `"correa2012-table1-canonical"`).
    pub coefficient_set: String,
    /// `"common-pole"` or `"paper"`.
    pub track_path: String,
    /// `"fast"` or `"fe"`.
    pub model: String,
    /// Speed V, km/h.
    pub speed_kmh: f64,
    /// Sleeper spacing L, m (sleepers at x = k·L).
    pub sleeper_spacing_m: f64,
    /// Largest contact force, kN.
    pub max_force_kn: f64,
    /// Where, m.
    pub max_force_x_m: f64,
    /// Smallest contact force, kN (0 if contact was lost).
    pub min_force_kn: f64,
    /// Static force W, kN.
    pub static_force_kn: f64,
    /// (max force / W − 1)·100, %.
    pub dynamic_increment_percent: f64,
    /// Whether contact was lost.
    pub contact_lost: bool,
    /// Each loss of contact.
    pub contact_losses: Vec<ContactLossOut>,
    /// Largest rail displacement (positive down), mm.
    pub max_rail_displacement_mm: f64,
    /// Where, m.
    pub max_rail_displacement_x_m: f64,
    /// Largest wheel displacement (positive down), mm.
    pub max_wheel_displacement_mm: f64,
    /// Static rail displacement at the start (x = 0, over a sleeper), mm.
    pub static_rail_displacement_mm: f64,
    /// Static contact compression δ0, mm.
    pub static_compression_mm: f64,
    /// Where the weld's deepest point was placed, m (`null`: no weld).
    pub weld_deepest_point_x_m: Option<f64>,
    /// Where the flat's leading edge first met the rail, m (`null`: no flat).
    pub flat_first_contact_x_m: Option<f64>,
    /// False if the solver's step limit stopped the run early.
    pub completed: bool,
    /// Accepted integrator steps.
    pub steps: u64,
    /// Right-hand-side evaluations.
    pub rhs_evals: u64,
}

/// Where the run's irregularities were placed (for the summary).
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Placed {
    pub weld_anchor_m: Option<f64>,
    pub flat_first_contact_m: Option<f64>,
}

impl Summary {
    pub(crate) fn new(
        s: &CoreSummary,
        labels: [&str; 4],
        speed_kmh: f64,
        sleeper_spacing_m: f64,
        placed: Placed,
    ) -> Self {
        let [track, set, path, model] = labels;
        Self {
            track: track.into(),
            coefficient_set: set.into(),
            track_path: path.into(),
            model: model.into(),
            speed_kmh,
            sleeper_spacing_m,
            max_force_kn: n_to_kn(s.max_force_n),
            max_force_x_m: s.max_force_x_m,
            min_force_kn: n_to_kn(s.min_force_n),
            static_force_kn: n_to_kn(s.static_force_n),
            dynamic_increment_percent: 100.0 * s.dynamic_increment,
            contact_lost: !s.contact_losses.is_empty(),
            contact_losses: s
                .contact_losses
                .iter()
                .map(|l| ContactLossOut {
                    start_x_m: l.start_x_m,
                    end_x_m: l.end_x_m,
                    length_mm: l.end_x_m.map(|e| m_to_mm(e - l.start_x_m)),
                })
                .collect(),
            max_rail_displacement_mm: m_to_mm(s.max_rail_displacement_m),
            max_rail_displacement_x_m: s.max_rail_displacement_x_m,
            max_wheel_displacement_mm: m_to_mm(s.max_wheel_displacement_m),
            static_rail_displacement_mm: m_to_mm(s.static_rail_displacement_m),
            static_compression_mm: m_to_mm(s.static_compression_m),
            weld_deepest_point_x_m: placed.weld_anchor_m,
            flat_first_contact_x_m: placed.flat_first_contact_m,
            completed: matches!(s.status, SimStatus::Completed),
            steps: s.steps,
            rhs_evals: s.rhs_evals,
        }
    }
}

/// The columns of the series, in the order of [`Series::to_csv`] (and of
/// every series CSV wheelrail writes).
pub const SERIES_COLUMNS: [&str; 7] = [
    "x_m",
    "t_s",
    "force_kn",
    "wheel_mm",
    "rail_mm",
    "irregularity_mm",
    "irregularity_raw_mm",
];

/// The run's output samples, in interface units. Displacements positive
/// down; irregularity positive = dip.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Series {
    /// Contact position along the track, m (sleepers at k·L).
    pub x_m: Vec<f64>,
    /// Time, s.
    pub t_s: Vec<f64>,
    /// Contact force, kN.
    pub force_kn: Vec<f64>,
    /// Wheel displacement, mm.
    pub wheel_mm: Vec<f64>,
    /// Rail displacement at the contact, mm.
    pub rail_mm: Vec<f64>,
    /// The irregularity the wheel sees (detrended, filtered, plus any
    /// flat), mm.
    pub irregularity_mm: Vec<f64>,
    /// The weld's samples as entered (no detrend, no filter, no flat),
    /// placed on the track like the filtered profile, mm.
    pub irregularity_raw_mm: Vec<f64>,
}

impl Series {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.x_m.len()
    }

    /// True when there are no samples.
    pub fn is_empty(&self) -> bool {
        self.x_m.is_empty()
    }

    /// The rail surface under the wheel, y + r, mm.
    pub fn rail_surface_mm(&self) -> Vec<f64> {
        self.rail_mm
            .iter()
            .zip(&self.irregularity_mm)
            .map(|(y, r)| y + r)
            .collect()
    }

    /// The columns in [`SERIES_COLUMNS`] order.
    pub fn columns(&self) -> [&[f64]; 7] {
        [
            &self.x_m,
            &self.t_s,
            &self.force_kn,
            &self.wheel_mm,
            &self.rail_mm,
            &self.irregularity_mm,
            &self.irregularity_raw_mm,
        ]
    }

    /// CSV text: `comments` as `# ` lines, the header [`SERIES_COLUMNS`],
    /// one row per sample (shortest round-trip decimal).
    pub fn to_csv(&self, comments: &[String]) -> String {
        let mut out = String::with_capacity(self.len() * 96 + 256);
        for c in comments {
            for line in c.lines() {
                out.push_str("# ");
                out.push_str(line);
                out.push('\n');
            }
        }
        out.push_str(&SERIES_COLUMNS.join(","));
        out.push('\n');
        let cols = self.columns();
        for i in 0..self.len() {
            for (k, c) in cols.iter().enumerate() {
                if k > 0 {
                    out.push(',');
                }
                out.push_str(&c[i].to_string());
            }
            out.push('\n');
        }
        out
    }
}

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

/// Everything a run gives.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Outcome {
    /// The figures.
    pub summary: Summary,
    /// The samples.
    pub series: Series,
    /// The weld's geometry assessment (`null`: no weld).
    pub assessment: Option<AssessmentOutcome>,
    /// The P2 force of Jenkins et al. (1974) beside the run's force split
    /// (`null`: no weld and no dip angle given).
    pub p2: Option<super::p2::P2Outcome>,
    /// Where the answer may not hold (none for the documented default).
    pub warnings: Vec<super::Warning>,
    /// The largest force events of the run, largest first (at full
    /// resolution; one per impact).
    pub events: Vec<ForceEventOut>,
    /// How the run was laid out and what its series keeps.
    pub layout: RunLayout,
    /// The welds of a long profile, each assessed on its stretch (empty
    /// for a single weld; [`super::sites`]).
    pub weld_sites: Vec<super::sites::WeldSite>,
    /// The sleepers whose support differs from the track's (empty: every
    /// bay the same).
    #[serde(default)]
    pub deviating_sleepers: Vec<DeviatingSleeper>,
}

/// A sleeper whose support differs from the track's, where the run put it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DeviatingSleeper {
    /// Counted from the reference sleeper (0: nearest the weld's deepest
    /// point, the flat's centre, or the middle of the run).
    pub relative_sleeper: i64,
    /// Where, m (the positions of the summary).
    pub x_m: f64,
    /// What differs, in words and interface units ("voided: ballast
    /// stiffness and damping × 0.1").
    pub description: String,
    /// What it is, in one word (its mark on a chart).
    pub condition: SupportCondition,
}

/// A force event: where the force peaks in a bay, higher than in both
/// neighbouring bays.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ForceEventOut {
    /// Where, m (the positions of the summary).
    pub x_m: f64,
    /// The peak force, kN.
    pub force_kn: f64,
    /// (force / W − 1)·100, %.
    pub dynamic_increment_percent: f64,
    /// The nearest sleeper, m.
    pub sleeper_x_m: f64,
}

/// What a run's positions are measured in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Coordinates {
    /// `"run"`: x = 0 over the sleeper where the run starts.
    Run,
    /// `"profile"`: the weld profile's own x, in m (its sleepers placed in
    /// it by `weld.sleeper_at_mm`).
    Profile,
}

/// The run's layout along the track and what its series keeps.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RunLayout {
    /// What the reported positions are measured in.
    pub coordinates: Coordinates,
    /// Where the run starts, m (the wheel at rest, two bays of run-in).
    pub start_x_m: f64,
    /// Distance rolled, m.
    pub length_m: f64,
    /// A sleeper's position, m (the others at multiples of the spacing).
    pub sleeper_x_m: f64,
    /// The reference sleeper of support deviations (relative sleeper 0:
    /// nearest the weld's deepest point, the flat's centre where it first
    /// meets the rail, or the middle of the run), m.
    #[serde(default)]
    pub reference_sleeper_x_m: f64,
    /// Output samples of the full-resolution run.
    pub output_samples: usize,
    /// Samples kept in the series (fewer when decimated).
    pub series_samples: usize,
    /// Whether the series keeps only each stretch's smallest and largest
    /// force (the summary and events are at full resolution regardless).
    pub series_decimated: bool,
}

impl Outcome {
    /// The force events as CSV, as every front end writes it: comment
    /// lines (what the positions are measured in), then
    /// `x_m,force_kn,dynamic_increment_percent,sleeper_x_m`, largest first.
    pub fn events_csv(&self) -> String {
        let mut out = format!(
            "# wheelrail {}: the largest contact forces of the run, one per impact, largest first\n\
             # positions in m, {}; forces in kN\n\
             x_m,force_kn,dynamic_increment_percent,sleeper_x_m\n",
            env!("CARGO_PKG_VERSION"),
            match self.layout.coordinates {
                Coordinates::Run => "from the sleeper where the run starts",
                Coordinates::Profile => "in the weld profile's own x",
            }
        );
        for e in &self.events {
            out.push_str(&format!(
                "{},{},{},{}\n",
                e.x_m, e.force_kn, e.dynamic_increment_percent, e.sleeper_x_m
            ));
        }
        out
    }

    /// Adds `offset_m` to every position it reports (series, summary,
    /// contact losses, events, layout): from the run's x to the profile's.
    pub(crate) fn shift_x(&mut self, offset_m: f64) {
        if offset_m == 0.0 {
            return;
        }
        let shift = |x: &mut f64| *x += offset_m;
        self.series.x_m.iter_mut().for_each(shift);
        let s = &mut self.summary;
        for x in [&mut s.max_force_x_m, &mut s.max_rail_displacement_x_m] {
            shift(x);
        }
        for x in [&mut s.weld_deepest_point_x_m, &mut s.flat_first_contact_x_m]
            .into_iter()
            .flatten()
        {
            shift(x);
        }
        for l in &mut s.contact_losses {
            shift(&mut l.start_x_m);
            if let Some(e) = &mut l.end_x_m {
                shift(e);
            }
        }
        for e in &mut self.events {
            shift(&mut e.x_m);
            // k·L + offset, to the micrometre: no 12.299999999999999 m.
            e.sleeper_x_m = round_micro(e.sleeper_x_m + offset_m);
        }
        shift(&mut self.layout.start_x_m);
        shift(&mut self.layout.sleeper_x_m);
        self.layout.reference_sleeper_x_m =
            round_micro(self.layout.reference_sleeper_x_m + offset_m);
        for d in &mut self.deviating_sleepers {
            d.x_m = round_micro(d.x_m + offset_m);
        }
    }

    /// The series as CSV, as every front end writes it: comment lines with
    /// the program, the coefficient set, form and model, the units and sign
    /// conventions, and the scenario (its weld samples left out), then
    /// [`SERIES_COLUMNS`].
    pub fn series_csv(&self, scenario: &super::Scenario) -> String {
        let mut brief = scenario.clone();
        let mut samples = String::new();
        if let Some(w) = &mut brief.weld {
            samples = format!("; the weld profile ({} samples) is left out", w.x_mm.len());
            w.x_mm.clear();
            w.r_mm.clear();
        }
        let s = &self.summary;
        let comments = [
            format!(
                "wheelrail {} series: coefficient set {} (track {}), {} form, {} model, {} km/h",
                crate::VERSION,
                s.coefficient_set,
                s.track,
                s.track_path,
                s.model,
                s.speed_kmh
            ),
            "x_m along the track (sleepers at k·L), t_s, force_kn, displacements wheel_mm and \
             rail_mm positive down, irregularity_mm positive = dip (as the wheel sees it), \
             irregularity_raw_mm: the weld samples as entered"
                .to_string(),
            format!(
                "scenario{samples}: {}",
                serde_json::to_string(&brief).unwrap_or_default()
            ),
        ];
        self.series.to_csv(&comments)
    }
}

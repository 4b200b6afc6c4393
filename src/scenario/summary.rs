//! The parts of a scenario run's outcome, in interface units, with one set
//! of field names for the CLI's JSON, the wasm API and the series CSV: the
//! summary, the series, the force events, the layout and the deviating
//! sleepers (the [`super::Outcome`] that holds them is `outcome.rs`).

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
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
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
    /// With a vehicle of several wheels: the wheel these figures are of,
    /// the most loaded (its index in `vehicle.wheels`; its positions are
    /// its own place on the rail). `null`: the single wheel.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_force_wheel: Option<usize>,
}

/// One wheel of a vehicle's run, in interface units; positions are the
/// wheel's own place on the rail.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct WheelOut {
    /// Distance behind the leading wheel, m.
    pub offset_m: f64,
    /// Unsprung mass, kg.
    pub unsprung_mass_kg: f64,
    /// Static contact force W, kN.
    pub static_force_kn: f64,
    /// Largest contact force, kN.
    pub max_force_kn: f64,
    /// Where on the rail, m.
    pub max_force_x_m: f64,
    /// Smallest contact force, kN (0 if contact was lost).
    pub min_force_kn: f64,
    /// (max force / W − 1)·100, %.
    pub dynamic_increment_percent: f64,
    /// Largest rail displacement under the wheel (positive down), mm.
    pub max_rail_displacement_mm: f64,
    /// Static rail displacement under the wheel at the start, mm.
    pub static_rail_displacement_mm: f64,
    /// Whether contact was lost.
    pub contact_lost: bool,
    /// Each loss of contact.
    pub contact_losses: Vec<ContactLossOut>,
    /// Whether this wheel carries the flat.
    pub flat: bool,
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
            max_force_wheel: None,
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
    /// With a vehicle of several wheels: each wheel's contact force at the
    /// samples, kN, in the vehicle's order (the other columns are the
    /// leading wheel's, x its position); empty for the single wheel.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub wheel_force_kn: Vec<Vec<f64>>,
    /// With a vehicle of several wheels: the rail's displacement under each
    /// wheel at the samples, mm, positive down, in the vehicle's order;
    /// empty for the single wheel.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub wheel_rail_mm: Vec<Vec<f64>>,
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
        for i in 0..self.wheel_force_kn.len() {
            out.push_str(&format!(",force_wheel{i}_kn"));
        }
        out.push('\n');
        let cols = self.columns();
        for i in 0..self.len() {
            for (k, c) in cols.iter().enumerate() {
                if k > 0 {
                    out.push(',');
                }
                out.push_str(&c[i].to_string());
            }
            for w in &self.wheel_force_kn {
                out.push(',');
                out.push_str(&w[i].to_string());
            }
            out.push('\n');
        }
        out
    }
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
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Coordinates {
    /// `"run"`: x = 0 over the sleeper where the run starts.
    #[default]
    Run,
    /// `"profile"`: the weld profile's own x, in m (its sleepers placed in
    /// it by `weld.sleeper_at_mm`).
    Profile,
}

/// The run's layout along the track and what its series keeps.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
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

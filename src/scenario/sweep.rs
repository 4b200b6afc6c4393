//! The worst case over the bay: the largest contact force of a scenario's
//! weld at ≥ 9 positions in the sleeper bay, at the scenario's speed, from
//! short runs of the same scenario.

use super::engine::sim_error;
use super::*;
use crate::irregularity::{Irregularity, Placement, Weld};
use crate::simulate::moving::{MovingTrack, RUN_IN_BAYS, n_to_kn};

/// Weld positions of the default sweep: fractions k/9 of the bay, k = 0…8.
pub const DEFAULT_BAY_POSITIONS: usize = 9;

/// Fewest positions a sweep may use.
pub const MIN_BAY_POSITIONS: usize = 9;

/// How [`bay_sweep`] lays out its runs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BaySweepOptions {
    /// Number N of weld positions, ≥ [`MIN_BAY_POSITIONS`]: the weld's
    /// deepest point (after filtering) at fractions k/N of the sleeper
    /// spacing after a sleeper, k = 0 … N−1.
    pub positions: usize,
    /// Smooth rail rolled before the weld, in bays (≥ [`RUN_IN_BAYS`] = 2,
    /// the model's minimum): the start-up transient decays over it.
    pub run_in_bays: f64,
    /// Distance rolled past the end of the weld profile, m (≥ 0): the
    /// force peaks on the weld, the run only needs to see it settle.
    pub after_weld_m: f64,
}

impl Default for BaySweepOptions {
    fn default() -> Self {
        Self {
            positions: DEFAULT_BAY_POSITIONS,
            run_in_bays: RUN_IN_BAYS,
            after_weld_m: 0.3,
        }
    }
}

/// The result of [`bay_sweep`]: forces in kN, positions as fractions of the
/// sleeper spacing (0 = deepest point over a sleeper, 0.5 = midspan).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BaySweep {
    /// Speed V, km/h.
    pub speed_kmh: f64,
    /// The weld positions swept, fractions of the spacing.
    pub fractions: Vec<f64>,
    /// Largest contact force of the run at each position, kN.
    pub max_force_kn: Vec<f64>,
    /// The position with the largest force.
    pub worst_fraction: f64,
    /// The largest force over the bay, kN.
    pub worst_max_force_kn: f64,
    /// Static wheel load W, kN.
    pub static_force_kn: f64,
    /// Dynamic increment at the worst position, worst_max_force / W − 1.
    pub dynamic_increment: f64,
    /// Smallest contact force over all runs, kN (0 = contact lost).
    pub min_force_kn: f64,
    /// Whether the wheel lost contact in any run.
    pub contact_loss: bool,
    /// Integrator steps over all runs.
    pub steps: u64,
    /// Where the answer may not hold, over all runs (each code once).
    pub warnings: Vec<super::Warning>,
}

const POSITIONS: Field = Field::new("positions", "bay positions", "");
const RUN_IN: Field = Field::new("run_in_bays", "run-in", "bays");
const AFTER: Field = Field::new("after_weld_m", "run after the weld", "m");

/// Runs the scenario's weld on `track` at the scenario's speed with its
/// deepest point at each of `options.positions` fractions of the bay, and
/// returns the largest force per position and over the bay. The vehicle and
/// the contact filter are the scenario's; its weld position, flat and run
/// length do not apply (each run is laid out here).
///
/// **Run layout** (as short as the model allows): each run starts from
/// static equilibrium `run_in_bays` (≥ 2) bays before the weld's first
/// non-zero value (after filtering), and ends `after_weld_m` past its last
/// one.
pub fn bay_sweep(
    track: &MovingTrack,
    facts: &super::TrackFacts,
    scenario: &Scenario,
    options: &BaySweepOptions,
) -> Result<BaySweep, ScenarioError> {
    let s = Scenario {
        flat: None,
        ..scenario.clone()
    };
    let Some(weld_input) = &s.weld else {
        return Err(ScenarioError::ProfileSource {
            reason: "no weld profile: nothing to sweep over the bay",
        });
    };
    let l = track.bay_m();
    // The scenario's own checks, with its layout.
    let prepared = s.prepare(l)?;
    let n = options.positions;
    if n < MIN_BAY_POSITIONS {
        return Err(POSITIONS
            .out_of_range(n as f64, &format!("must be at least {MIN_BAY_POSITIONS}"))
            .into());
    }
    let run_in = RUN_IN.check(
        options.run_in_bays,
        |v| v >= RUN_IN_BAYS,
        &format!("must be at least {RUN_IN_BAYS}"),
    )?;
    let after = AFTER.non_negative(options.after_weld_m)?;
    let Irregularity::Weld(template) = &prepared.run.irregularity else {
        return Err(ScenarioError::ProfileSource {
            reason: "no weld profile: nothing to sweep over the bay",
        });
    };
    let profile = weld_input.profile()?;
    // The weld's extent relative to its anchor, from one preparation with
    // the anchor at 0.
    let mut weld = Weld {
        profile,
        placement: Placement::new(l, 0.0, 0, 0.0).map_err(|source| ScenarioError::Profile {
            field: "weld".into(),
            source,
        })?,
        ..template.clone()
    };
    let Some((lead, trail)) = Irregularity::Weld(weld.clone())
        .prepare()
        .map_err(|source| ScenarioError::Profile {
            field: "weld".into(),
            source,
        })?
        .support_m()
    else {
        return Err(ScenarioError::ProfileSource {
            reason: "the profile has no extent",
        });
    };
    // Bays before the anchor so that the run starts at x ≥ 0.
    let bay = (run_in.ceil() + 1.0 + (-lead / l).ceil()).max(0.0) as u32;
    let fractions: Vec<f64> = (0..n).map(|k| k as f64 / n as f64).collect();
    let mut max_force_kn = Vec::with_capacity(n);
    let (mut min_force_n, mut contact_loss, mut steps) = (f64::INFINITY, false, 0u64);
    let mut static_n = prepared.run.vehicle.wheel_load_n;
    let mut warnings = Vec::new();
    // The weld's depth as the wheel sees it (for the rolling circle's
    // shortest wavelength).
    let rail = Irregularity::Weld(weld.clone())
        .prepare()
        .map_err(|source| ScenarioError::Profile {
            field: "weld".into(),
            source,
        })?;
    let weld_depth_mm = (0..=((trail - lead) * 1e3) as usize)
        .map(|k| rail.r_m(lead + k as f64 * 1e-3).abs() * 1e3)
        .fold(0.0, f64::max);
    for &f in &fractions {
        weld.placement =
            Placement::new(l, 0.0, bay, f).map_err(|source| ScenarioError::Profile {
                field: "weld".into(),
                source,
            })?;
        let anchor = weld.placement.anchor_m();
        let x_start = anchor + lead - run_in * l;
        let run = crate::simulate::moving::Run {
            irregularity: Irregularity::Weld(weld.clone()),
            x_start_m: x_start,
            length_m: anchor + trail + after - x_start,
            ..prepared.run.clone()
        };
        let r = track.simulate(&run).map_err(sim_error)?.summary;
        let placed = super::outcome::Placed {
            weld_anchor_m: Some(anchor),
            flat_first_contact_m: None,
        };
        let labels = ["", "", s.track_path.name(), "fast"];
        let sum = super::Summary::new(&r, labels, s.speed_kmh, l, placed);
        let depth = Some(super::warning::WeldFacts::new(&weld.profile, weld_depth_mm));
        let at = Scenario {
            weld: Some(WeldInput {
                position_fraction_of_bay: Some(f),
                ..weld_input.clone()
            }),
            ..s.clone()
        };
        for w in super::warning::warnings(&at, *facts, depth, Some(&sum)) {
            if !warnings.iter().any(|x: &super::Warning| x.code == w.code) {
                warnings.push(w);
            }
        }
        max_force_kn.push(n_to_kn(r.max_force_n));
        min_force_n = min_force_n.min(r.min_force_n);
        contact_loss |= !r.contact_losses.is_empty();
        steps += r.steps;
        static_n = r.static_force_n;
    }
    let (k, &worst) = max_force_kn
        .iter()
        .enumerate()
        .fold(
            (0, &f64::NEG_INFINITY),
            |b, (i, v)| if *v > *b.1 { (i, v) } else { b },
        );
    Ok(BaySweep {
        speed_kmh: s.speed_kmh,
        worst_fraction: fractions[k],
        fractions,
        max_force_kn,
        worst_max_force_kn: worst,
        static_force_kn: n_to_kn(static_n),
        dynamic_increment: worst / n_to_kn(static_n) - 1.0,
        min_force_kn: n_to_kn(min_force_n),
        contact_loss,
        steps,
        warnings,
    })
}

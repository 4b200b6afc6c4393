//! The dynamic figures of a weld assessment: the largest contact force over
//! weld positions in the sleeper bay at one speed ("worst case over the
//! bay"), from short moving-wheel runs ([`crate::simulate::moving`]).

use super::error::{AssessError, check};
use super::rolling::rolling_circle;
use crate::irregularity::{
    ContactFilter, Detrend, Irregularity, MeasuredProfile, Placement, Weld, WeldAnchor,
};
use crate::simulate::integrate::Method;
use crate::simulate::moving::{
    MovingTrack, RUN_IN_BAYS, Run, Vehicle, default_method, kmh_to_m_per_s, n_to_kn,
};
use serde::{Deserialize, Serialize};

/// Weld positions of the default sweep: fractions k/9 of the bay, k = 0…8.
pub const DEFAULT_BAY_POSITIONS: usize = 9;

/// Fewest positions a sweep may use.
pub const MIN_BAY_POSITIONS: usize = 9;

/// The contact filter applied to the weld before the runs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum DynamicFilter {
    /// The paper's moving average over `length_mm` (Section 5: 25 mm).
    MovingAverage {
        /// Window L, mm (> 0).
        length_mm: f64,
    },
    /// The rolling-circle path of a wheel of radius `radius_mm`
    /// ([`rolling_circle`]).
    RollingCircle {
        /// Wheel radius R, mm (> 0).
        radius_mm: f64,
    },
    /// None: the wheel meets the profile as measured.
    None,
}

impl Default for DynamicFilter {
    /// The paper's 25 mm moving average, as in every other wheelrail run.
    fn default() -> Self {
        DynamicFilter::MovingAverage {
            length_mm: ContactFilter::PAPER_LENGTH_MM,
        }
    }
}

impl std::fmt::Display for DynamicFilter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            DynamicFilter::MovingAverage { length_mm } => {
                write!(f, "{length_mm} mm moving average")
            }
            DynamicFilter::RollingCircle { radius_mm } => {
                write!(f, "rolling circle R = {radius_mm} mm")
            }
            DynamicFilter::None => f.write_str("none"),
        }
    }
}

/// How [`bay_sweep`] runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct BaySweepOptions {
    /// Line speed V, km/h (> 0).
    pub speed_kmh: f64,
    /// Number N of weld positions, ≥ [`MIN_BAY_POSITIONS`]: the weld's
    /// deepest point (after filtering) at fractions k/N of the sleeper
    /// spacing after a sleeper, k = 0 … N−1.
    pub positions: usize,
    /// Wheel, load and contact (default: the paper's, W = 100 kN).
    pub vehicle: Vehicle,
    /// Contact filter (default: the paper's 25 mm moving average).
    pub filter: DynamicFilter,
    /// Smooth rail rolled before the weld, in bays (≥ [`RUN_IN_BAYS`] = 2,
    /// the model's minimum): the start-up transient decays over it.
    pub run_in_bays: f64,
    /// Distance rolled past the end of the weld profile, m (≥ 0): the
    /// force peaks on the weld, the run only needs to see it settle.
    pub after_weld_m: f64,
    /// Integration method (default [`default_method`]).
    pub method: Method,
    /// Output sample spacing, m (> 0). Extremes are also taken at every
    /// integrator step end.
    pub output_step_m: f64,
}

impl Default for BaySweepOptions {
    fn default() -> Self {
        Self {
            speed_kmh: 100.0,
            positions: DEFAULT_BAY_POSITIONS,
            vehicle: Vehicle::paper(),
            filter: DynamicFilter::default(),
            run_in_bays: RUN_IN_BAYS,
            after_weld_m: 0.3,
            method: default_method(),
            output_step_m: 1e-3,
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
}

/// The weld as the runs see it: chord removed, filtered per `filter`, and
/// trimmed of exactly-zero samples at both ends (which change nothing, r
/// being zero outside a profile) so the runs are no longer than needed.
fn prepared_weld(
    profile: &MeasuredProfile,
    filter: DynamicFilter,
) -> Result<(MeasuredProfile, ContactFilter), AssessError> {
    let detrended = profile.chord_removed();
    let (p, contact) = match filter {
        DynamicFilter::MovingAverage { length_mm } => {
            check(
                "filter.length_mm",
                length_mm,
                length_mm > 0.0,
                "must be finite and > 0",
            )?;
            (detrended, ContactFilter::MovingAverage { length_mm })
        }
        DynamicFilter::RollingCircle { radius_mm } => {
            (rolling_circle(&detrended, radius_mm)?, ContactFilter::None)
        }
        DynamicFilter::None => (detrended, ContactFilter::None),
    };
    let r = p.r_mm();
    let first = r.iter().position(|&v| v != 0.0);
    let last = r.iter().rposition(|&v| v != 0.0);
    let (lo, hi) = match (first, last) {
        (Some(a), Some(b)) => (a.saturating_sub(1), (b + 1).min(r.len() - 1)),
        _ => (0, r.len() - 1),
    };
    if hi - lo + 1 < 2 || (lo == 0 && hi == r.len() - 1) {
        return Ok((p, contact));
    }
    let trimmed = MeasuredProfile::new(p.x_mm()[lo..=hi].to_vec(), r[lo..=hi].to_vec())?;
    Ok((trimmed, contact))
}

/// Runs the wheel over `profile` (x mm, r mm, dip positive) on `track` at
/// `options.speed_kmh` with the weld's deepest point at each of
/// `options.positions` fractions of the bay, and returns the largest force
/// per position and over the bay.
///
/// **Run layout** (as short as the model allows): each run starts from
/// static equilibrium [`RUN_IN_BAYS`] = 2 bays before the first sample of
/// the (trimmed, filtered) weld, the smallest run-in the model accepts, and
/// ends `after_weld_m` past its last one. The weld sits at least 3 bays
/// from x = 0 so that the start lies at x ≥ 0.
pub fn bay_sweep(
    track: &MovingTrack,
    profile: &MeasuredProfile,
    options: &BaySweepOptions,
) -> Result<BaySweep, AssessError> {
    let v_kmh = check(
        "speed_kmh",
        options.speed_kmh,
        options.speed_kmh > 0.0,
        "must be finite and > 0",
    )?;
    let after = check(
        "after_weld_m",
        options.after_weld_m,
        options.after_weld_m >= 0.0,
        "must be finite and ≥ 0",
    )?;
    let run_in = check(
        "run_in_bays",
        options.run_in_bays,
        options.run_in_bays >= RUN_IN_BAYS,
        "must be finite and ≥ 2",
    )?;
    if options.positions < MIN_BAY_POSITIONS {
        return Err(AssessError::InvalidParameter {
            field: "positions".into(),
            value: options.positions as f64,
            reason: "must be at least 9",
        });
    }
    let l = track.bay_m();
    let (weld_profile, contact_filter) = prepared_weld(profile, options.filter)?;
    let n = options.positions;
    let fractions: Vec<f64> = (0..n).map(|k| k as f64 / n as f64).collect();
    // The weld's extent relative to its anchor, from one preparation with
    // the anchor at 0.
    let mut weld = Weld {
        profile: weld_profile,
        detrend: Detrend::None,
        filter: contact_filter,
        anchor: WeldAnchor::DeepestPoint,
        placement: Placement::new(l, 0.0, 0, 0.0)?,
        grid_step_mm: 1.0,
    };
    let Some((lead, trail)) = Irregularity::Weld(weld.clone()).prepare()?.support_m() else {
        // A prepared weld always has a support; treat a missing one as level rail.
        return Err(AssessError::InvalidParameter {
            field: "profile".into(),
            value: f64::NAN,
            reason: "has no extent",
        });
    };
    // Bays before the anchor so that the run starts at x ≥ 0.
    let bay = (run_in.ceil() + 1.0 + (-lead / l).ceil()).max(0.0) as u32;
    let mut max_force_kn = Vec::with_capacity(n);
    let (mut min_force_n, mut contact_loss, mut steps) = (f64::INFINITY, false, 0u64);
    let mut static_n = options.vehicle.wheel_load_n;
    for &f in &fractions {
        weld.placement = Placement::new(l, 0.0, bay, f)?;
        let anchor = weld.placement.anchor_m();
        let x_start = anchor + lead - run_in * l;
        let run = Run {
            vehicle: options.vehicle,
            irregularity: Irregularity::Weld(weld.clone()),
            speed_m_per_s: kmh_to_m_per_s(v_kmh),
            x_start_m: x_start,
            length_m: anchor + trail + after - x_start,
            output_step_m: options.output_step_m,
            method: options.method,
            solver: Default::default(),
        };
        let s = track.simulate(&run)?.summary;
        max_force_kn.push(n_to_kn(s.max_force_n));
        min_force_n = min_force_n.min(s.min_force_n);
        contact_loss |= !s.contact_losses.is_empty();
        steps += s.steps;
        static_n = s.static_force_n;
    }
    let (k, &worst) = max_force_kn
        .iter()
        .enumerate()
        .fold(
            (0, &f64::NEG_INFINITY),
            |b, (i, v)| if *v > *b.1 { (i, v) } else { b },
        );
    Ok(BaySweep {
        speed_kmh: v_kmh,
        worst_fraction: fractions[k],
        fractions,
        max_force_kn,
        worst_max_force_kn: worst,
        static_force_kn: n_to_kn(static_n),
        dynamic_increment: worst / n_to_kn(static_n) - 1.0,
        min_force_kn: n_to_kn(min_force_n),
        contact_loss,
        steps,
    })
}

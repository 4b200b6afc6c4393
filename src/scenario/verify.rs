//! Verification of the user's own case: the same scenario on the fast model
//! (the fitted ODEs) and on the full finite-element reference
//! ([`super::run_reference`]), and the figures that matter side by side with
//! their differences. Causal tracks only (viscous or stiffness-proportional
//! damping, custom ones included); a hysteretic track is refused with the
//! reason. The front ends run the two models (and time them); this module
//! compares.
//!
//! **A vehicle** of several wheels runs on both models too (the FE reference
//! with the same vehicle, [`crate::reference::vehicle`]): every wheel's peak
//! force, lowest force and contact loss are compared ([`WheelDifferences`],
//! in the vehicle's order), and the main comparison is that of the wheel
//! the FE reference finds most loaded (`wheel`), its figures on both models.

use super::{Calculator, Model, Outcome, Scenario, ScenarioError, Summary, Warning};
use crate::coefficients::CoefficientSet;
use crate::reference::ReferenceOptions;
use serde::{Deserialize, Serialize};

/// The figures compared between the models, from one run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct VerifyFigures {
    /// Largest contact force, kN.
    pub max_force_kn: f64,
    /// Smallest contact force, kN (0 = contact lost).
    pub min_force_kn: f64,
    /// Total length over which the wheel was off the rail, mm (a flight
    /// still open at the end of the run counts to the end).
    pub contact_loss_mm: f64,
    /// Smallest rail displacement under the wheel, mm (positive down).
    pub rail_min_mm: f64,
    /// Largest rail displacement under the wheel, mm.
    pub rail_max_mm: f64,
    /// Their difference, the rail displacement range, mm.
    pub rail_range_mm: f64,
}

impl VerifyFigures {
    /// The figures of `out` (the single wheel, or a vehicle's summary).
    pub fn of(out: &Outcome) -> Self {
        let x_end = out.series.x_m.last().copied().unwrap_or(0.0);
        Self::new(
            out.summary.max_force_kn,
            out.summary.min_force_kn,
            out.summary.contact_losses.iter().map(|l| l.length_mm),
            out.summary.contact_losses.iter().map(|l| l.start_x_m),
            x_end,
            &out.series.rail_mm,
        )
    }

    /// The figures of wheel `i` of a vehicle's `out` (`None`: no such
    /// wheel): its own forces, contact losses (a flight still open ends
    /// where the wheel is at the end of the run) and the rail under it.
    pub fn of_wheel(out: &Outcome, i: usize) -> Option<Self> {
        let w = out.wheels.get(i)?;
        let x_end = out.series.x_m.last().copied().unwrap_or(0.0) - w.offset_m;
        Some(Self::new(
            w.max_force_kn,
            w.min_force_kn,
            w.contact_losses.iter().map(|l| l.length_mm),
            w.contact_losses.iter().map(|l| l.start_x_m),
            x_end,
            out.series.wheel_rail_mm.get(i)?,
        ))
    }

    fn new(
        max_force_kn: f64,
        min_force_kn: f64,
        lengths_mm: impl Iterator<Item = Option<f64>>,
        starts_m: impl Iterator<Item = f64>,
        x_end_m: f64,
        rail_mm: &[f64],
    ) -> Self {
        let contact_loss_mm = lengths_mm
            .zip(starts_m)
            .map(|(len, start)| len.unwrap_or((x_end_m - start) * 1e3))
            .sum();
        let (lo, hi) = rail_mm
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &y| {
                (lo.min(y), hi.max(y))
            });
        Self {
            max_force_kn,
            min_force_kn,
            contact_loss_mm,
            rail_min_mm: lo,
            rail_max_mm: hi,
            rail_range_mm: hi - lo,
        }
    }

    /// The four compared figures of both models, in the verification's
    /// order.
    fn differences(a: &Self, b: &Self) -> Vec<Difference> {
        vec![
            Difference::new("peak contact force", "kN", a.max_force_kn, b.max_force_kn),
            Difference::new("lowest contact force", "kN", a.min_force_kn, b.min_force_kn),
            Difference::new(
                "contact loss (total length)",
                "mm",
                a.contact_loss_mm,
                b.contact_loss_mm,
            ),
            Difference::new(
                "rail displacement range",
                "mm",
                a.rail_range_mm,
                b.rail_range_mm,
            ),
        ]
    }
}

/// One figure of both models.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Difference {
    /// What it is ("peak contact force").
    pub figure: String,
    /// Its unit.
    pub unit: String,
    /// The fast model's value.
    pub fast: f64,
    /// The FE reference's value.
    pub fe: f64,
    /// fast − fe, in `unit`.
    pub difference: f64,
    /// (fast − fe)/|fe|, or `null` where the reference is 0 (no contact loss,
    /// a force of 0).
    pub relative: Option<f64>,
}

impl Difference {
    fn new(figure: &str, unit: &str, fast: f64, fe: f64) -> Self {
        let difference = fast - fe;
        Self {
            figure: figure.into(),
            unit: unit.into(),
            fast,
            fe,
            difference,
            relative: (fe != 0.0).then(|| difference / fe.abs()),
        }
    }
}

/// One wheel of a vehicle on both models.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WheelDifferences {
    /// The wheel's index in the vehicle's wheels (0 the leading wheel).
    pub wheel: usize,
    /// Its distance behind the leading wheel, m.
    pub offset_m: f64,
    /// Whether it carries the flat.
    pub flat: bool,
    /// Its peak force, lowest force, contact loss and the range of the rail
    /// under it.
    pub differences: Vec<Difference>,
}

/// The verification of a case: both summaries, the compared figures and
/// their differences, and how long each model took.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Verification {
    /// The fast model's summary.
    pub fast: Summary,
    /// The FE reference's summary.
    pub fe: Summary,
    /// Peak, lowest force, contact loss and rail displacement range (of a
    /// vehicle: of wheel `wheel`).
    pub differences: Vec<Difference>,
    /// With a vehicle of several wheels: the wheel of `differences`, the
    /// one the FE reference finds most loaded (absent: the single wheel).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wheel: Option<usize>,
    /// With a vehicle of several wheels: each wheel's comparison, in the
    /// vehicle's order (absent: the single wheel).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub wheels: Vec<WheelDifferences>,
    /// Wall time of the fast run, ms.
    pub fast_ms: f64,
    /// Wall time of the FE run, ms.
    pub fe_ms: f64,
    /// The fast run's validity warnings.
    pub warnings: Vec<Warning>,
}

/// Compares the fast outcome with the FE one (timed by the caller).
/// A vehicle's outcomes compare wheel by wheel (module docs); outcomes
/// whose wheels differ in number compare as single wheels.
pub fn compare(fast: &Outcome, fe: &Outcome, fast_ms: f64, fe_ms: f64) -> Verification {
    let per_wheel = |i: usize| {
        VerifyFigures::of_wheel(fast, i)
            .zip(VerifyFigures::of_wheel(fe, i))
            .map(|(a, b)| VerifyFigures::differences(&a, &b))
    };
    let wheels: Vec<WheelDifferences> = if fast.wheels.len() == fe.wheels.len() {
        (0..fe.wheels.len())
            .map_while(|i| {
                per_wheel(i).map(|differences| WheelDifferences {
                    wheel: i,
                    offset_m: fe.wheels[i].offset_m,
                    flat: fe.wheels[i].flat,
                    differences,
                })
            })
            .collect()
    } else {
        Vec::new()
    };
    let wheel = fe.summary.max_force_wheel.filter(|&k| k < wheels.len());
    let differences = match wheel {
        Some(k) => wheels[k].differences.clone(),
        None => VerifyFigures::differences(&VerifyFigures::of(fast), &VerifyFigures::of(fe)),
    };
    Verification {
        fast: fast.summary.clone(),
        fe: fe.summary.clone(),
        differences,
        wheel,
        wheels,
        fast_ms,
        fe_ms,
        warnings: fast.warnings.clone(),
    }
}

/// Verifies scenario `s` on `set`: refuses a hysteretic track, runs the fast
/// model and the FE reference (with `options`; `progress` hears the FE
/// run's fraction done), each timed with `now_ms` (a clock in ms: the CLI's
/// `Instant`, the worker's `Date.now`), and compares them. `s.run.model`
/// must be the fast one: both models run.
pub fn verify(
    set: &CoefficientSet,
    s: &Scenario,
    options: &ReferenceOptions,
    now_ms: &dyn Fn() -> f64,
    progress: &mut dyn FnMut(f64),
) -> Result<Verification, ScenarioError> {
    if s.run.model == Model::Fe {
        return Err(ScenarioError::Unsupported {
            field: "run.model",
            reason: "a verification runs both models: leave the model at \"fast\"",
        });
    }
    check_verifiable(set)?;
    s.check()?;
    let t0 = now_ms();
    let fast = Calculator::new(set.clone()).run(s)?;
    let t1 = now_ms();
    let fe = super::run_reference_with_progress(set, s, options, progress)?;
    let t2 = now_ms();
    Ok(compare(&fast, &fe, t1 - t0, t2 - t1))
}

/// Whether the FE reference can verify a case on `set`'s track: causal
/// damping only. The error gives the reason in the user's terms.
pub fn check_verifiable(set: &CoefficientSet) -> Result<(), ScenarioError> {
    if set.track.is_causal() {
        Ok(())
    } else {
        Err(ScenarioError::NotVerifiable {
            track: set.track.id.clone(),
        })
    }
}

//! The coupled moving-wheel model: a wheel mass rolling at
//! constant speed over a track whose receptance varies along the sleeper
//! bay, coupled through the non-linear Hertzian contact of Eq. (7).
//!
//! **Model.** With x = x_start + V·t the contact position (sleepers at
//! x = k·L), r(x) the irregularity (positive = dip), f the contact force:
//!
//! ```text
//! track (Sects. 2.1–2.2):  ż = A(x) z + b(x) f,  y = c(x)ᵀ z      (see MovingTrack)
//! wheel (Eq. 6):           m_w ẍ_w + f = W
//! contact (Eq. 7):         f = C_H δ^{3/2} for δ = x_w − y − r > 0, else 0
//! ```
//!
//! The run **starts from static equilibrium** at x_start: the frozen track
//! system under f = W (y = G(x_start, 0)·W), the wheel at
//! x_w = y + δ0 + r with δ0 = (W/C_H)^{2/3}, at rest. The start-up
//! transient of the moving system then decays over a **run-in of
//! [`RUN_IN_BAYS`] = 2 bays**, before which no irregularity may begin
//! ([`SimError::IrregularityInRunIn`]).
//!
//! **Integration** ([`crate::simulate::integrate`]): RK4 with a fixed step,
//! or Dormand–Prince 5(4) with event location on g = δ: contact loss and
//! re-contact are located to 1 ns and a step ends on each, so the kink of
//! Eq. (7) never sits inside a step. States are scaled so that the absolute
//! tolerance is in metres for all of them (track states, see
//! [`MovingTrack`]; wheel x_w in m; wheel velocity stored as v_w/ω_H, with
//! ω_H = √(k_H/m_w) the wheel-on-contact-spring frequency, k_H the contact
//! stiffness at W). Default [`default_method`]: Dopri5 with rtol 1e-7,
//! atol 1e-10 m (≈ 1e-6 of δ0 ≈ 0.1 mm: contact force to ~1e-5
//! relative; see `tests/simulate_methods.rs`).
//!
//! **Problem → solve → result**, plain serde data: [`Simulation`] (a
//! [`TrackFit`], a [`TrackForm`] and a [`Run`]) → [`simulate`] →
//! [`SimResult`] ([`Series`] + [`Summary`]). To run several cases on one
//! track, build the [`MovingTrack`] once and call [`MovingTrack::simulate`].
//! Core units are SI (m, s, N); the interfaces' km/h, mm and kN convert with
//! [`kmh_to_m_per_s`], [`m_to_mm`], [`n_to_kn`] and friends.
//!
//! ```
//! use wheelrail::fit::{BayModel, PoleResidueModel, SectionResidues};
//! use wheelrail::irregularity::{Irregularity, WheelFlat};
//! use wheelrail::simulate::moving::*;
//! // A one-mode track G(s) = 1/(m s² + c s + k), the same all along the bay
//! // (m = 150 kg, k = 100 MN/m, 30 % damping): poles σ ± iω_d, residue −i/(2mω_d).
//! let (m, k) = (150.0, 1e8);
//! let sigma = -0.3 * (k / m as f64).sqrt();
//! let wd = (k / m - sigma * sigma).sqrt();
//! let model = PoleResidueModel {
//!     real_poles: vec![],
//!     pair_poles: vec![[sigma, wd]],
//!     sections: vec![SectionResidues { real: vec![], pairs: vec![[0.0, -1.0 / (2.0 * m * wd)]], direct: 0.0 }],
//! };
//! let fit = TrackFit { bay_m: 0.6, sections_m: vec![0.0], model: BayModel::SharedPoles(model) };
//! let run = Run {
//!     vehicle: Vehicle::paper(),
//!     // A 2 mm × 150 mm wheel flat (Eq. 8) met after the 2-bay run-in.
//!     irregularity: Irregularity::Flat(WheelFlat {
//!         depth_mm: 2.0, length_mm: 150.0, first_contact_m: 1.5, wheel_radius_m: None,
//!     }),
//!     speed_m_per_s: kmh_to_m_per_s(80.0),
//!     x_start_m: 0.0,
//!     length_m: 2.5,
//!     output_step_m: 1e-3,
//!     method: default_method(),
//!     solver: Default::default(),
//! };
//! let sim = Simulation { track: fit, form: TrackForm::default(), run };
//! let res = simulate(&sim).unwrap();
//! assert_eq!(res.series.len(), 2501);
//! assert!(res.summary.max_force_n > 2.0 * res.summary.static_force_n);
//! assert!(!res.summary.contact_losses.is_empty());
//! ```

mod bay;
pub mod output;
mod stretch;
mod track;
pub mod vehicle;

pub use bay::{BayInterpolator, Interpolation};
pub use output::{BayPeak, ForceEvent, OutputOptions, force_events};
pub use stretch::StretchPlacement;
pub use track::{
    CONDITIONING_TOL, MAX_STATIC_DEVIATION, MAX_TRACK_ORDER, MovingTrack, TrackFit, TrackForm,
};

use crate::contact::{Contact, ContactError};
use crate::fit::FitError;
use crate::irregularity::{Irregularity, IrregularityError, RailProfile};
use crate::reference::vehicle::WheelSummary;
use crate::simulate::integrate::{
    Crossing, Event, IntegrateError, Method, OdeSystem, OutputGrid, Solver, SolverOptions, Stats,
    Stop,
};
use serde::{Deserialize, Serialize};

/// Bays of smooth rail between the start and the first irregularity, during
/// which the start-up transient decays.
pub const RUN_IN_BAYS: f64 = 2.0;

/// Most output samples of one run: 10⁶ (1 km at 1 mm spacing; the six
/// series then take 48 MB, which a browser tab can still hold).
pub const MAX_OUTPUT_POINTS: usize = 1_000_000;

/// km/h → m/s.
pub fn kmh_to_m_per_s(kmh: f64) -> f64 {
    kmh / 3.6
}

/// m/s → km/h.
pub fn m_per_s_to_kmh(m_per_s: f64) -> f64 {
    m_per_s * 3.6
}

/// N → kN.
pub fn n_to_kn(n: f64) -> f64 {
    n * 1e-3
}

/// kN → N.
pub fn kn_to_n(kn: f64) -> f64 {
    kn * 1e3
}

/// m → mm.
pub fn m_to_mm(m: f64) -> f64 {
    m * 1e3
}

/// mm → m.
pub fn mm_to_m(mm: f64) -> f64 {
    mm * 1e-3
}

/// The solver of a moving run: it stops after every step (the run counts
/// the steps against `solver.max_steps` and watches the contact events) and
/// gives the output samples every `dt_out` from t = 0.
pub(crate) fn step_solver<S: OdeSystem + ?Sized>(
    sys: &mut S,
    y0: &[f64],
    method: Method,
    solver: SolverOptions,
    dt_out: f64,
) -> Result<Solver, SimError> {
    let opts = SolverOptions {
        max_steps: 1,
        ..solver
    };
    let mut solver = Solver::new(sys, 0.0, y0, method, opts)?;
    solver.set_output_grid(Some(OutputGrid {
        t_first: 0.0,
        dt: dt_out,
    }))?;
    Ok(solver)
}

/// A contact event's mark in a wheel's `losses`: a fall of the compression
/// starts a loss at x (the leading wheel's position), a rise ends the open
/// one.
pub(crate) fn contact_event(losses: &mut Vec<ContactLoss>, e: &Event, x: f64) {
    match e.direction {
        Crossing::Falling => losses.push(ContactLoss {
            start_x_m: x,
            end_x_m: None,
            start_t_s: e.t,
            end_t_s: None,
        }),
        Crossing::Rising => {
            if let Some(last) = losses.last_mut().filter(|l| l.end_t_s.is_none()) {
                last.end_x_m = Some(x);
                last.end_t_s = Some(e.t);
            }
        }
    }
}

/// The run-in rule: a wheel starting at `x_start_m` rolls [`RUN_IN_BAYS`]
/// bays of bay length `bay_m` on smooth rail before an irregularity whose
/// support is `support` (None: no irregularity) may begin, and a run of
/// `length_m` must cover the run-in. A support that begins with zeros is fine
/// as long as r is zero before the end of the run-in; the support bound is
/// conservative.
pub(crate) fn check_run_in(
    support: Option<(f64, f64)>,
    x_start_m: f64,
    length_m: f64,
    bay_m: f64,
) -> Result<(), SimError> {
    let Some((start, _)) = support else {
        return Ok(());
    };
    let run_in_m = RUN_IN_BAYS * bay_m;
    let run_in_end_m = x_start_m + run_in_m;
    if start < run_in_end_m - 1e-9 * bay_m {
        return Err(SimError::IrregularityInRunIn {
            starts_m: start,
            run_in_end_m,
        });
    }
    if length_m < run_in_m {
        return Err(SimError::LengthShorterThanRunIn { length_m, run_in_m });
    }
    Ok(())
}

/// Errors of the moving-wheel model; each names the offending field.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// A scalar input is NaN, infinite or out of range.
    #[error("simulation: {field} = {value} is invalid: {reason}")]
    InvalidParameter {
        /// Field path, e.g. `"speed_m_per_s"`, `"vehicle.unsprung_mass_kg"`.
        field: &'static str,
        /// The offending value.
        value: f64,
        /// What is required.
        reason: &'static str,
    },
    /// The number of section positions differs from the model's sections.
    #[error(
        "track.sections_m has {positions} positions but the model has {model_sections} sections"
    )]
    SectionCountMismatch {
        /// Length of `sections_m`.
        positions: usize,
        /// Sections in the model.
        model_sections: usize,
    },
    /// A section lies outside the half bay.
    #[error("track.sections_m[{index}] = {x_m} m is outside the half bay [0, {half_bay_m}] m")]
    SectionOutsideHalfBay {
        /// Index in `sections_m`.
        index: usize,
        /// Its position, m.
        x_m: f64,
        /// L/2, m.
        half_bay_m: f64,
    },
    /// Section positions are not strictly increasing.
    #[error(
        "track.sections_m must increase strictly: sections_m[{index}] = {x_m} m after {previous_m} m"
    )]
    UnsortedSections {
        /// Index of the first offending position.
        index: usize,
        /// Its position, m.
        x_m: f64,
        /// The previous position, m.
        previous_m: f64,
    },
    /// Sections of different order (the canonical form needs equal orders).
    #[error(
        "track.model: section {section} has order {found}, section 0 has {expected}; \
         the paper's canonical form needs the same order for all sections"
    )]
    UnequalOrder {
        /// Offending section.
        section: usize,
        /// Order of section 0.
        expected: usize,
        /// Order found.
        found: usize,
    },
    /// A fitted pole is not strictly stable.
    #[error("track.model: section {section} has a pole with Re p = {re_rad_s} rad/s (must be < 0)")]
    UnstablePole {
        /// Offending section (0 for a shared pole set).
        section: usize,
        /// Largest real part, rad/s.
        re_rad_s: f64,
    },
    /// The interpolated canonical system is unstable between sections.
    #[error(
        "track.model: the interpolated canonical system is unstable at x = {x_m} m in the bay \
         (Re p = {re_rad_s} rad/s); use the common-pole form or more similar sections"
    )]
    UnstableInterpolation {
        /// Position in the bay, m.
        x_m: f64,
        /// Largest real part, rad/s.
        re_rad_s: f64,
    },
    /// The common-pole form needs one pole set for all sections.
    #[error(
        "track.model: the common-pole form needs one pole set for the bay (BayModel::SharedPoles), \
         got per-section models"
    )]
    NotCommonPoles,
    /// A stretch of non-identical bays needs a modal (common-pole) form.
    #[error(
        "track_path: a stretch of non-identical bays (local support deviations) needs the \
         common-pole form"
    )]
    StretchNeedsCommonPoles,
    /// The stretch's sections cannot be laid over the track.
    #[error("stretch: {reason}")]
    InvalidStretch {
        /// What is wrong.
        reason: &'static str,
    },
    /// A direct term (G(∞) ≠ 0) would make the contact force implicit.
    #[error(
        "track.model: section {section} has a direct term D = {d_m_per_n} m/N; \
         the moving model needs a strictly proper fit"
    )]
    DirectTerm {
        /// Offending section.
        section: usize,
        /// Its direct term, m/N.
        d_m_per_n: f64,
    },
    /// A section has no poles.
    #[error("track.model: section {section} has no poles")]
    EmptyModel {
        /// Offending section.
        section: usize,
    },
    /// A section's order exceeds [`MAX_TRACK_ORDER`].
    #[error("track.model: section {section} has order {order}, at most {max} supported")]
    OrderTooHigh {
        /// Offending section.
        section: usize,
        /// Its order.
        order: usize,
        /// The limit.
        max: usize,
    },
    /// The track ODE does not reproduce a section's fit in double precision
    /// (a canonical form of high order with widely spread poles).
    #[error(
        "track.model: the ODE of section {section} reproduces its fit only to {rel_error:.1e} \
         (relative); the canonical form's coefficients span too many orders of magnitude \
         for double precision: lower the fit order or use the common-pole form"
    )]
    IllConditioned {
        /// Offending section.
        section: usize,
        /// Worst relative difference found.
        rel_error: f64,
    },
    /// Between two sections the interpolated track departs from both
    /// (canonical form of per-section fits with different poles).
    #[error(
        "track.model: the interpolated static receptance at x = {x_m} m is {static_m_per_n:.3e} m/N, \
         but {expected_m_per_n:.3e} m/N between its neighbouring sections: interpolating the \
         polynomial coefficients of fits with different poles does not interpolate the track; \
         use a fit with common poles"
    )]
    InterpolationDeviates {
        /// Position, m.
        x_m: f64,
        /// The interpolated static receptance, m/N.
        static_m_per_n: f64,
        /// The straight line between the neighbouring sections, m/N.
        expected_m_per_n: f64,
    },
    /// A section's coefficients are not finite.
    #[error("track.model: section {section} has non-finite coefficients")]
    NonFiniteFit {
        /// Offending section.
        section: usize,
    },
    /// The irregularity begins inside the run-in.
    #[error(
        "irregularity starts at x = {starts_m} m, inside the run-in: it must start at or after \
         {run_in_end_m} m (x_start_m + {RUN_IN_BAYS} bays)"
    )]
    IrregularityInRunIn {
        /// Where r(x) first differs from zero, m.
        starts_m: f64,
        /// End of the run-in, m.
        run_in_end_m: f64,
    },
    /// The run ends before the run-in does, yet an irregularity is given.
    #[error(
        "length_m = {length_m} m is shorter than the run-in of {run_in_m} m ({RUN_IN_BAYS} bays) \
         that must precede the irregularity"
    )]
    LengthShorterThanRunIn {
        /// The run length, m.
        length_m: f64,
        /// The run-in, m.
        run_in_m: f64,
    },
    /// Too many output samples.
    #[error("output: {points} samples requested (length_m / output_step_m), at most {max}")]
    TooManyOutputPoints {
        /// Samples requested.
        points: f64,
        /// The limit.
        max: usize,
    },
    /// The frozen track system is singular at x (no static state).
    #[error("track: the static state at x = {x_m} m is singular")]
    SingularStatic {
        /// Position, m.
        x_m: f64,
    },
    /// A dense linear-algebra step failed.
    #[error("track: numerical failure in {stage}")]
    Numerical {
        /// The step.
        stage: &'static str,
    },
    /// A computed output is not finite.
    #[error("result: non-finite {field} at t = {t_s} s")]
    NonFiniteResult {
        /// The series, e.g. `"force_n"`.
        field: &'static str,
        /// Time, s.
        t_s: f64,
    },
    /// From the fit model.
    #[error("track.model: {0}")]
    Fit(#[from] FitError),
    /// From the contact.
    #[error("vehicle.contact: {0}")]
    Contact(#[from] ContactError),
    /// From the irregularity.
    #[error("irregularity: {0}")]
    Irregularity(#[from] IrregularityError),
    /// From the integrator.
    #[error("method: {0}")]
    Integrate(#[from] IntegrateError),
}

/// The wheel and its contact (Eqs. 6–7).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Vehicle {
    /// Static wheel load W (vehicle weight on this wheel), N.
    pub wheel_load_n: f64,
    /// Unsprung mass m_w, kg.
    pub unsprung_mass_kg: f64,
    /// Hertzian contact, C_H (Eq. 7).
    pub contact: Contact,
}

impl Vehicle {
    /// The paper's vehicle (Sects. 4–5): W = 100 kN, m_w = 600 kg,
    /// C_H = 93.7 GN/m^1.5.
    pub fn paper() -> Self {
        Self {
            wheel_load_n: 100e3,
            unsprung_mass_kg: 600.0,
            contact: Contact::paper(),
        }
    }
}

/// The default method: `Dopri5 { rtol: 1e-7, atol: 1e-10, h_max: None }`
/// (states scaled to metres, see the module docs).
pub fn default_method() -> Method {
    Method::Dopri5 {
        rtol: 1e-7,
        atol: 1e-10,
        h_max: None,
    }
}

/// One run of a wheel over a track: everything but the track. Plain data.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Run {
    /// Wheel and contact.
    pub vehicle: Vehicle,
    /// Rail (or wheel) irregularity r(x), positive = dip; must start at or
    /// after x_start_m + 2 bays.
    #[serde(default)]
    pub irregularity: Irregularity,
    /// Speed V, m/s (> 0).
    pub speed_m_per_s: f64,
    /// Start position of the contact along the track, m (sleepers at k·L).
    #[serde(default)]
    pub x_start_m: f64,
    /// Distance rolled, m (> 0).
    pub length_m: f64,
    /// Output sample spacing along the track, m (> 0).
    pub output_step_m: f64,
    /// Integration method (time in s; atol in m).
    #[serde(default = "default_method")]
    pub method: Method,
    /// Solver options (event tolerance 1e-9 s by default).
    #[serde(default)]
    pub solver: SolverOptions,
}

/// A complete problem: the fitted track, its ODE form and the run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Simulation {
    /// The fitted bay.
    pub track: TrackFit,
    /// The track ODE form (default: common poles, residues split between
    /// input and output, periodic spline; see [`TrackForm::default`]).
    #[serde(default)]
    pub form: TrackForm,
    /// The run.
    pub run: Run,
}

/// Sampled time series, one entry per output point x = x_start + k·Δx.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Series {
    /// Contact position along the track, m.
    pub x_m: Vec<f64>,
    /// Time, s.
    pub t_s: Vec<f64>,
    /// Wheel displacement x_w, m, positive down.
    pub wheel_m: Vec<f64>,
    /// Rail displacement at the contact y, m, positive down.
    pub rail_m: Vec<f64>,
    /// Irregularity r, m, positive = dip.
    pub irregularity_m: Vec<f64>,
    /// Contact force f, N (≥ 0).
    pub force_n: Vec<f64>,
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

    /// Contact force in kN.
    pub fn force_kn(&self) -> Vec<f64> {
        self.force_n.iter().map(|&f| n_to_kn(f)).collect()
    }

    /// Wheel displacement in mm.
    pub fn wheel_mm(&self) -> Vec<f64> {
        self.wheel_m.iter().map(|&v| m_to_mm(v)).collect()
    }

    /// Rail displacement in mm.
    pub fn rail_mm(&self) -> Vec<f64> {
        self.rail_m.iter().map(|&v| m_to_mm(v)).collect()
    }

    /// Irregularity in mm.
    pub fn irregularity_mm(&self) -> Vec<f64> {
        self.irregularity_m.iter().map(|&v| m_to_mm(v)).collect()
    }
}

/// A loss of contact (δ ≤ 0), located to the solver's event tolerance.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ContactLoss {
    /// Position where contact was lost, m.
    pub start_x_m: f64,
    /// Position of re-contact, m; `None` if the run ended in flight.
    pub end_x_m: Option<f64>,
    /// Time of loss, s.
    pub start_t_s: f64,
    /// Time of re-contact, s; `None` if the run ended in flight.
    pub end_t_s: Option<f64>,
}

/// How the run ended.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum SimStatus {
    /// Reached x_start + length.
    Completed,
    /// Stopped at the solver's `max_steps` (counted over the whole run).
    StepLimit {
        /// Position reached, m.
        x_m: f64,
    },
}

/// Figures of a run. Extremes are taken over the whole run (run-in
/// included) at the output samples and at every integrator step end.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Largest contact force, N.
    pub max_force_n: f64,
    /// Where it occurred, m.
    pub max_force_x_m: f64,
    /// Smallest contact force, N (0 if contact was lost).
    pub min_force_n: f64,
    /// Static force W, N.
    pub static_force_n: f64,
    /// max_force / static_force − 1.
    pub dynamic_increment: f64,
    /// Losses of contact in order.
    pub contact_losses: Vec<ContactLoss>,
    /// Largest rail displacement (positive down), m.
    pub max_rail_displacement_m: f64,
    /// Where it occurred, m.
    pub max_rail_displacement_x_m: f64,
    /// Largest wheel displacement (positive down), m.
    pub max_wheel_displacement_m: f64,
    /// Static rail displacement at the start, G(x_start, 0)·W, m.
    pub static_rail_displacement_m: f64,
    /// Static contact compression δ0 = (W/C_H)^{2/3}, m.
    pub static_compression_m: f64,
    /// Accepted integrator steps.
    pub steps: u64,
    /// Rejected steps (error control, or redone to end on an event).
    pub rejected_steps: u64,
    /// Right-hand-side evaluations.
    pub rhs_evals: u64,
    /// How the run ended.
    pub status: SimStatus,
}

/// The result of a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimResult {
    /// Sampled series (decimated when [`OutputOptions::max_points`] asks).
    pub series: Series,
    /// Figures (at full resolution).
    pub summary: Summary,
    /// The largest force in each bay the run crossed, at full resolution.
    #[serde(default)]
    pub bay_peaks: Vec<BayPeak>,
}

/// Builds the track of `sim` and runs it: [`MovingTrack::new`] then
/// [`MovingTrack::simulate`].
pub fn simulate(sim: &Simulation) -> Result<SimResult, SimError> {
    MovingTrack::new(&sim.track, sim.form)?.simulate(&sim.run)
}

fn finite_pos(field: &'static str, value: f64) -> Result<f64, SimError> {
    if !value.is_finite() {
        Err(SimError::InvalidParameter {
            field,
            value,
            reason: "must be finite",
        })
    } else if value <= 0.0 {
        Err(SimError::InvalidParameter {
            field,
            value,
            reason: "must be > 0",
        })
    } else {
        Ok(value)
    }
}

/// The coupled system: track states (scaled), then x_w (m) and v_w/ω_H (m).
struct Coupled<'a> {
    track: &'a MovingTrack,
    rail: &'a RailProfile,
    contact: Contact,
    load_n: f64,
    inv_mass: f64,
    omega_h: f64,
    x0: f64,
    v: f64,
    n: usize,
    coef: Vec<f64>,
}

/// Quantities at one instant.
#[derive(Debug, Clone, Copy)]
struct Point {
    x: f64,
    wheel: f64,
    rail: f64,
    r: f64,
    force: f64,
}

impl Coupled<'_> {
    #[inline]
    fn point(&mut self, t: f64, s: &[f64]) -> Point {
        let x = self.x0 + self.v * t;
        self.track.load_coefficients(x, &mut self.coef);
        let rail = self.track.rail_m(&self.coef, &s[..self.n]);
        let r = self.rail.r_m(x);
        let wheel = s[self.n];
        let force = self.contact.force_n(Contact::compression_m(wheel, rail, r));
        Point {
            x,
            wheel,
            rail,
            r,
            force,
        }
    }
}

impl OdeSystem for Coupled<'_> {
    fn dim(&self) -> usize {
        self.n + 2
    }

    fn rhs(&mut self, t: f64, s: &[f64], ds: &mut [f64]) {
        let p = self.point(t, s);
        let n = self.n;
        self.track
            .derivative(&self.coef, &s[..n], p.force, &mut ds[..n]);
        ds[n] = self.omega_h * s[n + 1];
        ds[n + 1] = (self.load_n - p.force) * self.inv_mass / self.omega_h;
    }

    fn event_count(&self) -> usize {
        1
    }

    fn events(&mut self, t: f64, s: &[f64], g: &mut [f64]) {
        let p = self.point(t, s);
        g[0] = Contact::compression_m(p.wheel, p.rail, p.r);
    }
}

/// Running extremes of one wheel's run: the largest and smallest contact
/// force f (and where the largest is), the largest rail displacement y at
/// the contact (and where), and the largest wheel displacement x_w, all
/// positive down. Shared by the fast model and the FE reference.
pub(crate) struct Extremes {
    pub(crate) max_f: f64,
    max_f_x: f64,
    pub(crate) min_f: f64,
    pub(crate) max_rail: f64,
    max_rail_x: f64,
    max_wheel: f64,
}

impl Extremes {
    pub(crate) fn new() -> Self {
        Self {
            max_f: f64::NEG_INFINITY,
            max_f_x: f64::NAN,
            min_f: f64::INFINITY,
            max_rail: f64::NEG_INFINITY,
            max_rail_x: f64::NAN,
            max_wheel: f64::NEG_INFINITY,
        }
    }

    /// The extremes of a run that starts at x (m) with force f (N), rail y
    /// and wheel x_w (m): [`Extremes::update`] from [`Extremes::new`].
    pub(crate) fn starting_at(x: f64, force: f64, rail: f64, wheel: f64) -> Self {
        let mut e = Self::new();
        e.update(x, force, rail, wheel);
        e
    }

    /// Takes the point at x (m): force f (N), rail y and wheel x_w (m).
    pub(crate) fn update(&mut self, x: f64, force: f64, rail: f64, wheel: f64) {
        if force > self.max_f {
            self.max_f = force;
            self.max_f_x = x;
        }
        self.min_f = self.min_f.min(force);
        if rail > self.max_rail {
            self.max_rail = rail;
            self.max_rail_x = x;
        }
        self.max_wheel = self.max_wheel.max(wheel);
    }

    fn add(&mut self, p: &Point) {
        self.update(p.x, p.force, p.rail, p.wheel);
    }

    /// The run's [`Summary`]: these extremes against the static load W (N,
    /// dynamic increment max f / W − 1), with the static rail displacement
    /// and contact compression δ0 (m), the contact losses, and the solver's
    /// counts and end.
    pub(crate) fn summary(
        &self,
        static_force_n: f64,
        (static_rail_displacement_m, static_compression_m): (f64, f64),
        contact_losses: Vec<ContactLoss>,
        stats: Stats,
        status: SimStatus,
    ) -> Summary {
        Summary {
            max_force_n: self.max_f,
            max_force_x_m: self.max_f_x,
            min_force_n: self.min_f,
            static_force_n,
            dynamic_increment: self.max_f / static_force_n - 1.0,
            contact_losses,
            max_rail_displacement_m: self.max_rail,
            max_rail_displacement_x_m: self.max_rail_x,
            max_wheel_displacement_m: self.max_wheel,
            static_rail_displacement_m,
            static_compression_m,
            steps: stats.accepted_steps,
            rejected_steps: stats.rejected_steps,
            rhs_evals: stats.rhs_evals,
            status,
        }
    }

    /// One wheel's [`WheelSummary`] of a vehicle run: these extremes with
    /// its static load (N), static rail displacement (m) and contact losses.
    pub(crate) fn wheel_summary(
        &self,
        static_force_n: f64,
        static_rail_displacement_m: f64,
        contact_losses: Vec<ContactLoss>,
    ) -> WheelSummary {
        WheelSummary {
            max_force_n: self.max_f,
            max_force_x_m: self.max_f_x,
            min_force_n: self.min_f,
            static_force_n,
            max_rail_displacement_m: self.max_rail,
            static_rail_displacement_m,
            contact_losses,
        }
    }
}

impl Run {
    /// Checks the scalar fields and the vehicle.
    pub fn validate(&self) -> Result<(), SimError> {
        finite_pos("speed_m_per_s", self.speed_m_per_s)?;
        finite_pos("length_m", self.length_m)?;
        finite_pos("output_step_m", self.output_step_m)?;
        finite_pos("vehicle.wheel_load_n", self.vehicle.wheel_load_n)?;
        finite_pos("vehicle.unsprung_mass_kg", self.vehicle.unsprung_mass_kg)?;
        if !self.x_start_m.is_finite() {
            return Err(SimError::InvalidParameter {
                field: "x_start_m",
                value: self.x_start_m,
                reason: "must be finite",
            });
        }
        // A Contact is valid by construction (and by deserialisation).
        Contact::new(self.vehicle.contact.c_h_n_per_m15())?;
        self.method.validate()?;
        self.solver.validate()?;
        Ok(())
    }

    /// Output samples on the grid, length / output step + 1.
    pub fn output_points(&self) -> f64 {
        (self.length_m / self.output_step_m).floor() + 1.0
    }

    /// Checks the run for output kept as `output` asks: every sample kept
    /// must fit in [`MAX_OUTPUT_POINTS`] (a decimated series always does).
    pub fn validate_output(&self, output: &OutputOptions) -> Result<(), SimError> {
        self.validate()?;
        let points = self.output_points();
        if output.max_points.is_none() && points > MAX_OUTPUT_POINTS as f64 {
            return Err(SimError::TooManyOutputPoints {
                points,
                max: MAX_OUTPUT_POINTS,
            });
        }
        Ok(())
    }
}

impl MovingTrack {
    /// Runs the wheel over this track (see the module docs): static start
    /// at `run.x_start_m`, run-in of 2 bays, integration to
    /// x_start + length, outputs every `output_step_m`.
    pub fn simulate(&self, run: &Run) -> Result<SimResult, SimError> {
        self.simulate_with(run, &OutputOptions::default())
    }

    /// [`MovingTrack::simulate`], keeping of the output what `output` asks
    /// (every sample, or a bounded series decimated min/max of the force);
    /// the summary and the bay peaks are at full resolution either way.
    pub fn simulate_with(&self, run: &Run, output: &OutputOptions) -> Result<SimResult, SimError> {
        run.validate_output(output)?;
        let l = self.bay_m();
        let rail = run.irregularity.prepare()?;
        check_run_in(rail.support_m(), run.x_start_m, run.length_m, l)?;
        let v = run.speed_m_per_s;
        let w_n = run.vehicle.wheel_load_n;
        let contact = run.vehicle.contact;
        let delta0 = contact.static_compression_m(w_n)?;
        let k_h = contact.static_stiffness_n_per_m(w_n)?;
        let omega_h = (k_h / run.vehicle.unsprung_mass_kg).sqrt();
        let n = self.dim();
        let mut sys = Coupled {
            track: self,
            rail: &rail,
            contact,
            load_n: w_n,
            inv_mass: 1.0 / run.vehicle.unsprung_mass_kg,
            omega_h,
            x0: run.x_start_m,
            v,
            n,
            coef: vec![0.0; self.coefficient_len()],
        };
        // Static equilibrium at x_start.
        let z0 = self.static_state(run.x_start_m, w_n)?;
        let mut s0 = z0.clone();
        self.load_coefficients(run.x_start_m, &mut sys.coef);
        let y0 = self.rail_m(&sys.coef, &z0);
        let r0 = rail.r_m(run.x_start_m);
        s0.push(y0 + delta0 + r0);
        s0.push(0.0);

        let t_end = run.length_m / v;
        let dt_out = run.output_step_m / v;
        let n_out = run.output_points() as usize;
        let mut rec = output::Recorder::new(output, n_out, l)?;
        let mut ext = Extremes::new();
        let max_steps = run.solver.max_steps;
        let mut solver = step_solver(&mut sys, &s0, run.method, run.solver, dt_out)?;
        let p0 = sys.point(0.0, &s0);
        ext.add(&p0);
        let mut losses: Vec<ContactLoss> = Vec::new();
        let mut attempts: u64 = 0;
        let status = loop {
            let stop = solver.advance(&mut sys, t_end, |sys, t, y| {
                let p = sys.point(t, y);
                rec.sample(output::Sample {
                    t_s: t,
                    x_m: p.x,
                    wheel_m: p.wheel,
                    rail_m: p.rail,
                    r_m: p.r,
                    force_n: p.force,
                });
                ext.add(&p);
            })?;
            let t = solver.t();
            let p = sys.point(t, solver.y());
            ext.add(&p);
            rec.point(p.x, p.force);
            match stop {
                Stop::Reached => break SimStatus::Completed,
                Stop::Event(e) => contact_event(&mut losses, &e, p.x),
                Stop::MaxSteps { .. } => {}
            }
            attempts += 1;
            if attempts >= max_steps {
                break SimStatus::StepLimit { x_m: p.x };
            }
        };
        let stats = solver.stats();
        // No NaN in a result.
        let (series, bay_peaks) = rec.finish()?;
        let summary = ext.summary(w_n, (y0, delta0), losses, stats, status);
        let figures = [
            ("max_force_n", summary.max_force_n),
            ("max_rail_displacement_m", summary.max_rail_displacement_m),
            ("max_wheel_displacement_m", summary.max_wheel_displacement_m),
            ("min_force_n", summary.min_force_n),
        ];
        for (field, v) in figures {
            if !v.is_finite() {
                return Err(SimError::NonFiniteResult { field, t_s: t_end });
            }
        }
        Ok(SimResult {
            series,
            summary,
            bay_peaks,
        })
    }
}

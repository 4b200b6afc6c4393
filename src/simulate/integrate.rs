//! ODE integrators for a small first-order system y' = f(t, y).
//!
//! Written for the moving-wheel model (10–60 states, many steps): all buffers
//! are allocated once in [`Solver::new`]; a step allocates nothing.
//!
//! - [`Method::Rk4`]: classic fourth-order Runge–Kutta with a fixed step `dt`
//!   (global error O(dt⁴)); dense output by cubic Hermite interpolation.
//! - [`Method::Dopri5`]: Dormand–Prince 5(4) (the standard tableau of Dormand &
//!   Prince 1980, FSAL: 6 new evaluations per step), local extrapolation with
//!   the 5th-order solution, PI step-size control (Hairer, Nørsett & Wanner,
//!   *Solving ODEs I*, §II.4 and its DOPRI5 code: β = 0.04, safety 0.9, step
//!   ratio within [0.2, 10]) on the RMS norm of err_i / (atol + rtol·max(|y_i|,
//!   |y_new,i|)), and the 4th-order continuous extension for dense output
//!   (Hairer et al. §II.6).
//!
//! **Dense output** serves two things: sampling on a fixed output grid
//! ([`OutputGrid`], e.g. every Δx/V), which never changes the steps taken,
//! and **event location**. An [`OdeSystem`] may declare scalar event functions
//! g_i(t, y); a sign change of some g_i across a step is located on the dense
//! output by a bracketing root finder (Illinois false position with a
//! bisection safeguard) to [`SolverOptions::event_time_tol`] (default 1e-9 in
//! the system's time unit). Because the stages of a step that straddles the
//! event mix both sides of a non-smooth RHS, that step is then **discarded
//! and redone** so that a step ends on the located root (repeating the
//! location on the shorter step if needed); the step that ends within the
//! tolerance after the root is accepted, and [`Solver::advance`] returns
//! [`Stop::Event`] with the solver sitting there, on the new side of g, with
//! its full-order state. The next `advance` restarts from there with a fresh f
//! evaluation, so the caller can switch the system's mode in between. For the
//! wheel–rail contact, g = δ = x_w − y − r (Eq. 7): a [`Crossing::Falling`]
//! event is a loss of contact, a [`Crossing::Rising`] one is re-contact.
//!
//! Limits: only forward integration (t_end ≥ t); two sign changes of the same
//! g inside one step cancel and go unseen, so bound the step with `h_max`
//! (e.g. a fraction of the shortest expected flight time) when that matters.
//!
//! ```
//! use wheelrail::simulate::integrate::{solve, Method, OdeSystem, SolverOptions};
//! struct Decay;
//! impl OdeSystem for Decay {
//!     fn dim(&self) -> usize { 1 }
//!     fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) { dy[0] = -y[0]; }
//! }
//! let sol = solve(&mut Decay, 0.0, &[1.0], 1.0, Method::default(),
//!                 SolverOptions::default(), 0.25).unwrap();
//! assert_eq!(sol.t.len(), 5); // 0, 0.25, 0.5, 0.75, 1
//! assert!((sol.y[4] - (-1.0f64).exp()).abs() < 1e-6); // default rtol 1e-6
//! ```

use crate::input::{InvalidValue, finite_where};
use serde::{Deserialize, Serialize};

/// A first-order system y' = f(t, y) with optional event functions g_i(t, y).
pub trait OdeSystem {
    /// Number of states n.
    fn dim(&self) -> usize;
    /// Writes f(t, y) into `dydt` (both of length [`dim`](Self::dim)).
    fn rhs(&mut self, t: f64, y: &[f64], dydt: &mut [f64]);
    /// Number of event functions (default none).
    fn event_count(&self) -> usize {
        0
    }
    /// Writes g_i(t, y) into `g` (length [`event_count`](Self::event_count)).
    /// An event is a sign change of g_i; exact zeros are not events.
    fn events(&mut self, t: f64, y: &[f64], g: &mut [f64]) {
        let _ = (t, y, g);
    }
}

/// Integration method and its accuracy parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Method {
    /// Classic RK4 with fixed step `dt` (> 0). The last step before `t_end`
    /// or an event is shortened; after an event stepping restarts with `dt`.
    Rk4 {
        /// Step, in the system's time unit.
        dt: f64,
    },
    /// Adaptive Dormand–Prince 5(4).
    Dopri5 {
        /// Relative tolerance (1e-14 ≤ rtol < 1).
        rtol: f64,
        /// Absolute tolerance (> 0), in the units of the states: scale the
        /// states so that one atol is meaningful for all of them.
        atol: f64,
        /// Largest step allowed; `None` = unbounded.
        h_max: Option<f64>,
    },
}

impl Method {
    /// Default relative tolerance of [`Method::default`].
    pub const DEFAULT_RTOL: f64 = 1e-6;
    /// Default absolute tolerance of [`Method::default`]. For the wheel–rail
    /// model with states in m, m/s this is 1 nm ≈ 1e-5 of the static
    /// compression δ0 ≈ 0.1 mm, i.e. ≈ 1.5e-5 relative in the contact force.
    pub const DEFAULT_ATOL: f64 = 1e-9;
}

impl Default for Method {
    /// `Dopri5 { rtol: 1e-6, atol: 1e-9, h_max: None }`: errors of order 1e-6
    /// relative (see the tests in `tests/integrate_dopri5.rs`), a few hundred
    /// steps per second of wheel–rail simulation.
    fn default() -> Self {
        Method::Dopri5 {
            rtol: Self::DEFAULT_RTOL,
            atol: Self::DEFAULT_ATOL,
            h_max: None,
        }
    }
}

/// Options common to both methods.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SolverOptions {
    /// Dopri5 first step; `None` = automatic (Hairer's starting-step heuristic).
    pub h_init: Option<f64>,
    /// Dopri5: smallest step the controller may ask for before
    /// [`IntegrateError::StepSizeTooSmall`] (≥ 0; a round-off floor of
    /// 16 ulp of t always applies).
    pub h_min: f64,
    /// Most steps per [`Solver::advance`] call; reaching it is the status
    /// [`Stop::MaxSteps`], not an error.
    pub max_steps: u64,
    /// Event location tolerance: width of the final bracket, in the system's
    /// time unit (> 0). Default 1e-9 (1 ns when t is in s).
    pub event_time_tol: f64,
}

impl Default for SolverOptions {
    fn default() -> Self {
        Self {
            h_init: None,
            h_min: 0.0,
            max_steps: 10_000_000,
            event_time_tol: 1e-9,
        }
    }
}

/// Output points t_k = t_first + k·dt (k ≥ 0) sampled from the dense output.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct OutputGrid {
    /// First output time.
    pub t_first: f64,
    /// Output interval (> 0).
    pub dt: f64,
}

/// Direction of an event function's sign change.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Crossing {
    /// g went from negative to positive (contact compression: re-contact).
    Rising,
    /// g went from positive to negative (contact compression: loss of contact).
    Falling,
}

/// A located event.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Event {
    /// Index of the event function.
    pub index: usize,
    /// Event time (within `event_time_tol` after the root, on the new side).
    pub t: f64,
    /// Direction of the crossing.
    pub direction: Crossing,
}

/// Why [`Solver::advance`] returned.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Stop {
    /// t = t_end.
    Reached,
    /// An event was located; the solver sits at the event time. Call
    /// `advance` again to continue (the system may change its mode first).
    Event(Event),
    /// `max_steps` steps were taken without reaching t_end.
    MaxSteps {
        /// Time reached.
        t: f64,
    },
}

/// Work counters.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Stats {
    /// Calls of [`OdeSystem::rhs`].
    pub rhs_evals: u64,
    /// Accepted steps (including those cut at an event).
    pub accepted_steps: u64,
    /// Rejected steps (Dopri5).
    pub rejected_steps: u64,
    /// Calls of [`OdeSystem::events`].
    pub event_evals: u64,
    /// Events located.
    pub events: u64,
}

/// Integration errors; each names the offending field or time.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IntegrateError {
    /// An option or argument is out of range.
    #[error("integrate: {field} = {value} is invalid: {reason}")]
    InvalidOption {
        field: &'static str,
        value: f64,
        reason: &'static str,
    },
    /// A slice has the wrong length.
    #[error("integrate: {field} has length {found}, expected {expected}")]
    DimensionMismatch {
        field: &'static str,
        expected: usize,
        found: usize,
    },
    /// The state or its derivative became NaN or infinite.
    #[error("integrate: non-finite state or derivative at t = {t}")]
    NonFiniteState { t: f64 },
    /// An event function returned NaN or infinity.
    #[error("integrate: event function {index} is not finite at t = {t}")]
    NonFiniteEvent { index: usize, t: f64 },
    /// The step-size controller asked for a step below `h_min`/round-off.
    #[error("integrate: step size {h} too small at t = {t}")]
    StepSizeTooSmall { t: f64, h: f64 },
    /// `t_end` is before the current time (only forward integration).
    #[error("integrate: t_end = {t_end} is before the current time {t}")]
    EndBeforeStart { t: f64, t_end: f64 },
}

impl From<InvalidValue> for IntegrateError {
    fn from(e: InvalidValue) -> Self {
        IntegrateError::InvalidOption {
            field: e.field,
            value: e.value,
            reason: e.reason,
        }
    }
}

impl Method {
    /// Checks the parameters' ranges.
    pub fn validate(&self) -> Result<(), IntegrateError> {
        match *self {
            Method::Rk4 { dt } => Ok(finite_where("dt", dt, dt > 0.0, "must be finite and > 0")?),
            Method::Dopri5 { rtol, atol, h_max } => {
                finite_where(
                    "rtol",
                    rtol,
                    (1e-14..1.0).contains(&rtol),
                    "must be in [1e-14, 1)",
                )?;
                finite_where("atol", atol, atol > 0.0, "must be finite and > 0")?;
                if let Some(h) = h_max {
                    finite_where("h_max", h, h > 0.0, "must be finite and > 0")?;
                }
                Ok(())
            }
        }
    }
}

impl SolverOptions {
    /// Checks the options' ranges.
    pub fn validate(&self) -> Result<(), IntegrateError> {
        if let Some(h) = self.h_init {
            finite_where("h_init", h, h > 0.0, "must be finite and > 0")?;
        }
        finite_where(
            "h_min",
            self.h_min,
            self.h_min >= 0.0,
            "must be finite and ≥ 0",
        )?;
        if self.max_steps == 0 {
            return Err(IntegrateError::InvalidOption {
                field: "max_steps",
                value: 0.0,
                reason: "must be ≥ 1",
            });
        }
        finite_where(
            "event_time_tol",
            self.event_time_tol,
            self.event_time_tol > 0.0,
            "must be finite and > 0",
        )?;
        Ok(())
    }
}

impl OutputGrid {
    /// Checks `t_first` finite and `dt` finite and > 0.
    pub fn validate(&self) -> Result<(), IntegrateError> {
        finite_where("t_first", self.t_first, true, "must be finite")?;
        finite_where("dt", self.dt, self.dt > 0.0, "must be finite and > 0")?;
        Ok(())
    }
}

// Dormand–Prince 5(4) tableau (Dormand & Prince 1980; Hairer et al. Table II.5.2).
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
// 5th-order weights (= row 7 of A: FSAL).
const B1: f64 = 35.0 / 384.0;
const B3: f64 = 500.0 / 1113.0;
const B4: f64 = 125.0 / 192.0;
const B5: f64 = -2187.0 / 6784.0;
const B6: f64 = 11.0 / 84.0;
// Error weights b − b̂ (5th minus embedded 4th order).
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
// Continuous extension of order 4 (Hairer et al. §II.6, dense output of DOPRI5).
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

// Step-size controller (Hairer's DOPRI5 defaults).
const SAFETY: f64 = 0.9;
const BETA: f64 = 0.04;
const EXPO1: f64 = 0.2 - BETA * 0.75;
/// h_new = h / fac with fac ∈ [FAC_MIN, FAC_MAX]: the step grows at most 10×
/// and shrinks at most 5× per step.
const FAC_MIN: f64 = 0.1;
const FAC_MAX: f64 = 5.0;

/// Stateful integrator for one [`OdeSystem`]: holds t, y, the last step's dense
/// output and all work buffers.
#[derive(Debug, Clone)]
pub struct Solver {
    method: Method,
    options: SolverOptions,
    n: usize,
    t: f64,
    y: Vec<f64>,
    /// Proposed next step (Dopri5); 0 = not yet chosen.
    h: f64,
    /// k[0] = f(t, y) when `fsal` is true; k[6] = f at the step end.
    k: [Vec<f64>; 7],
    fsal: bool,
    y_new: Vec<f64>,
    y_stage: Vec<f64>,
    /// Dense output of the last step: y(θ) = r1 + θ(r2 + (1−θ)(r3 + θ(r4 + (1−θ) r5))).
    dense: [Vec<f64>; 5],
    dense_t0: f64,
    dense_h: f64,
    y_interp: Vec<f64>,
    n_ev: usize,
    g_left: Vec<f64>,
    g_right: Vec<f64>,
    g_tmp: Vec<f64>,
    /// Sign (−1, +1) of the latest non-zero value of each g; 0 = not yet known.
    side: Vec<i8>,
    output: Option<OutputGrid>,
    next_output: u64,
    facold: f64,
    /// Estimated time of an event found in a discarded step.
    pending_event: Option<f64>,
    /// Steps discarded so far while homing in on the pending event.
    redo_count: u32,
    stats: Stats,
}

/// Most steps discarded while homing in on one event before falling back to
/// cutting the step on its dense output.
const MAX_REDO: u32 = 16;

fn all_finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

fn sign_of(x: f64) -> i8 {
    if x > 0.0 {
        1
    } else if x < 0.0 {
        -1
    } else {
        0
    }
}

/// Evaluates the dense output at θ ∈ [0, 1] into `out`.
#[inline]
fn eval_dense(dense: &[Vec<f64>; 5], theta: f64, out: &mut [f64]) {
    let t1 = 1.0 - theta;
    let [r1, r2, r3, r4, r5] = dense;
    for i in 0..out.len() {
        out[i] = r1[i] + theta * (r2[i] + t1 * (r3[i] + theta * (r4[i] + t1 * r5[i])));
    }
}

impl Solver {
    /// Creates a solver at (t0, y0), validating the method, options and the
    /// initial state, and evaluating the event functions at t0.
    pub fn new<S: OdeSystem + ?Sized>(
        sys: &mut S,
        t0: f64,
        y0: &[f64],
        method: Method,
        options: SolverOptions,
    ) -> Result<Self, IntegrateError> {
        method.validate()?;
        options.validate()?;
        finite_where("t0", t0, true, "must be finite")?;
        let n = sys.dim();
        if y0.len() != n {
            return Err(IntegrateError::DimensionMismatch {
                field: "y0",
                expected: n,
                found: y0.len(),
            });
        }
        if !all_finite(y0) {
            return Err(IntegrateError::NonFiniteState { t: t0 });
        }
        let n_ev = sys.event_count();
        let z = || vec![0.0; n];
        let mut s = Self {
            method,
            options,
            n,
            t: t0,
            y: y0.to_vec(),
            h: 0.0,
            k: [z(), z(), z(), z(), z(), z(), z()],
            fsal: false,
            y_new: z(),
            y_stage: z(),
            dense: [z(), z(), z(), z(), z()],
            dense_t0: t0,
            dense_h: 0.0,
            y_interp: z(),
            n_ev,
            g_left: vec![0.0; n_ev],
            g_right: vec![0.0; n_ev],
            g_tmp: vec![0.0; n_ev],
            side: vec![0; n_ev],
            output: None,
            next_output: 0,
            facold: 1e-4,
            pending_event: None,
            redo_count: 0,
            stats: Stats::default(),
        };
        if let Some(h) = options.h_init {
            s.h = h;
        }
        s.reset_events(sys)?;
        Ok(s)
    }

    fn reset_events<S: OdeSystem + ?Sized>(&mut self, sys: &mut S) -> Result<(), IntegrateError> {
        if self.n_ev == 0 {
            return Ok(());
        }
        sys.events(self.t, &self.y, &mut self.g_left);
        self.stats.event_evals += 1;
        for (i, &g) in self.g_left.iter().enumerate() {
            if !g.is_finite() {
                return Err(IntegrateError::NonFiniteEvent {
                    index: i,
                    t: self.t,
                });
            }
            self.side[i] = sign_of(g);
        }
        Ok(())
    }

    /// Current time.
    pub fn t(&self) -> f64 {
        self.t
    }

    /// Current state.
    pub fn y(&self) -> &[f64] {
        &self.y
    }

    /// Work counters so far.
    pub fn stats(&self) -> Stats {
        self.stats
    }

    /// The method in use.
    pub fn method(&self) -> Method {
        self.method
    }

    /// Step size the Dopri5 controller proposes next (0 before the first step;
    /// `dt` for RK4).
    pub fn proposed_step(&self) -> f64 {
        match self.method {
            Method::Rk4 { dt } => dt,
            Method::Dopri5 { .. } => self.h,
        }
    }

    /// Time interval [t0, t1] of the last step taken (its dense output is
    /// available through [`interpolate`](Self::interpolate)).
    pub fn last_step(&self) -> (f64, f64) {
        (self.dense_t0, self.dense_t0 + self.dense_h)
    }

    /// Writes the dense-output state at `t` (within [`last_step`](Self::last_step))
    /// into `out`.
    pub fn interpolate(&self, t: f64, out: &mut [f64]) -> Result<(), IntegrateError> {
        if out.len() != self.n {
            return Err(IntegrateError::DimensionMismatch {
                field: "out",
                expected: self.n,
                found: out.len(),
            });
        }
        let (a, b) = self.last_step();
        if self.dense_h <= 0.0 || !(t >= a && t <= b) {
            return Err(IntegrateError::InvalidOption {
                field: "t",
                value: t,
                reason: "outside the last step",
            });
        }
        eval_dense(&self.dense, (t - a) / self.dense_h, out);
        Ok(())
    }

    /// Sets (or clears) the output grid. Samples t_k ≥ the current time are
    /// delivered by later `advance` calls, each exactly once, across events.
    pub fn set_output_grid(&mut self, grid: Option<OutputGrid>) -> Result<(), IntegrateError> {
        if let Some(g) = grid {
            g.validate()?;
            let k = ((self.t - g.t_first) / g.dt).ceil();
            self.next_output = if k > 0.0 { k as u64 } else { 0 };
        }
        self.output = grid;
        Ok(())
    }

    /// Replaces the state (e.g. after a jump), discarding the carried
    /// derivative and re-evaluating the events; keeps the step-size proposal
    /// and the output grid position.
    pub fn set_state<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t: f64,
        y: &[f64],
    ) -> Result<(), IntegrateError> {
        finite_where("t", t, true, "must be finite")?;
        if y.len() != self.n {
            return Err(IntegrateError::DimensionMismatch {
                field: "y",
                expected: self.n,
                found: y.len(),
            });
        }
        if !all_finite(y) {
            return Err(IntegrateError::NonFiniteState { t });
        }
        self.t = t;
        self.y.copy_from_slice(y);
        self.fsal = false;
        self.facold = 1e-4;
        self.dense_h = 0.0;
        self.pending_event = None;
        self.redo_count = 0;
        if let Some(g) = self.output {
            let k = ((t - g.t_first) / g.dt).ceil();
            self.next_output = if k > 0.0 { k as u64 } else { 0 };
        }
        self.reset_events(sys)
    }

    /// Integrates towards `t_end`, calling `observer(sys, t_k, y(t_k))` at
    /// every output-grid point passed. Returns at `t_end`, at the first event,
    /// or after `max_steps` steps.
    pub fn advance<S, F>(
        &mut self,
        sys: &mut S,
        t_end: f64,
        mut observer: F,
    ) -> Result<Stop, IntegrateError>
    where
        S: OdeSystem + ?Sized,
        F: FnMut(&mut S, f64, &[f64]),
    {
        finite_where("t_end", t_end, true, "must be finite")?;
        if t_end < self.t {
            return Err(IntegrateError::EndBeforeStart { t: self.t, t_end });
        }
        let mut steps = 0u64;
        loop {
            if self.t >= t_end {
                return Ok(Stop::Reached);
            }
            if steps >= self.options.max_steps {
                return Ok(Stop::MaxSteps { t: self.t });
            }
            if !self.fsal {
                sys.rhs(self.t, &self.y, &mut self.k[0]);
                self.stats.rhs_evals += 1;
                if !all_finite(&self.k[0]) {
                    return Err(IntegrateError::NonFiniteState { t: self.t });
                }
                self.fsal = true;
            }
            // While an event is pending, steps aim at its estimated time so
            // that a step ends on it (see `locate_events`).
            let target = self.pending_event.map_or(t_end, |te| te.min(t_end));
            let t_new = match self.method {
                Method::Rk4 { dt } => self.step_rk4(sys, dt, target)?,
                Method::Dopri5 { rtol, atol, h_max } => {
                    self.step_dopri5(sys, rtol, atol, h_max.unwrap_or(f64::INFINITY), target)?
                }
            };
            steps += 1;
            let event = self.locate_events(sys, t_new)?;
            match event {
                Some(e)
                    if e.t < t_new - self.options.event_time_tol
                        && e.t > self.t + self.options.event_time_tol
                        && self.redo_count < MAX_REDO =>
                {
                    // The step straddles the kink: its stages mix both sides of
                    // the non-smooth RHS and its dense output is unreliable
                    // there. Discard it (k[0] = f(t, y) stays valid) and
                    // integrate up to the located root instead.
                    self.stats.rejected_steps += 1;
                    self.redo_count += 1;
                    self.pending_event = Some(e.t);
                }
                Some(e) => {
                    self.stats.accepted_steps += 1;
                    let at_end = e.t >= t_new - self.options.event_time_tol;
                    let e = if at_end {
                        // The root is within the tolerance before the step end:
                        // the step ends at the event, with its full-order state
                        // (already on the new side).
                        self.emit_outputs(sys, t_new, &mut observer);
                        self.t = t_new;
                        std::mem::swap(&mut self.y, &mut self.y_new);
                        std::mem::swap(&mut self.g_left, &mut self.g_right);
                        Event { t: t_new, ..e }
                    } else {
                        // The root is within the tolerance after the step
                        // start, where the dense output is accurate (it
                        // matches y and f there), or the redo budget is
                        // spent: cut the step on its dense output.
                        self.emit_outputs(sys, e.t, &mut observer);
                        let theta = (e.t - self.dense_t0) / self.dense_h;
                        eval_dense(&self.dense, theta, &mut self.y);
                        self.t = e.t;
                        sys.events(self.t, &self.y, &mut self.g_left);
                        self.stats.event_evals += 1;
                        e
                    };
                    // Restart at the event: the carried derivative is
                    // discarded (the RHS changes form here, and the caller may
                    // switch the system's mode before continuing). The step
                    // proposal stays the short one from homing in: growing
                    // from it (≤ 10× per step) resolves the δ^{3/2} onset of
                    // Eq. (7) far better than a fresh starting-step guess
                    // (energy error 2e-6 against 1e-4 in the bouncing test).
                    self.fsal = false;
                    self.facold = 1e-4;
                    self.pending_event = None;
                    self.redo_count = 0;
                    for i in 0..self.n_ev {
                        let s = sign_of(self.g_left[i]);
                        if s != 0 {
                            self.side[i] = s;
                        }
                    }
                    self.side[e.index] = match e.direction {
                        Crossing::Rising => 1,
                        Crossing::Falling => -1,
                    };
                    self.stats.events += 1;
                    return Ok(Stop::Event(e));
                }
                None => {
                    self.stats.accepted_steps += 1;
                    self.emit_outputs(sys, t_new, &mut observer);
                    self.t = t_new;
                    std::mem::swap(&mut self.y, &mut self.y_new);
                    self.k.swap(0, 6);
                    std::mem::swap(&mut self.g_left, &mut self.g_right);
                    for i in 0..self.n_ev {
                        let s = sign_of(self.g_left[i]);
                        if s != 0 {
                            self.side[i] = s;
                        }
                    }
                    if self.pending_event.is_some_and(|te| t_new >= te) {
                        // Reached the estimate still on the old side: the
                        // root is a little later; the next step finds it.
                        self.pending_event = None;
                    }
                }
            }
        }
    }

    /// End time of a step of length `h` from t towards t_end: snaps to t_end
    /// when within 1 % of a step (avoids a sliver step at the end).
    fn step_end(t: f64, h: f64, t_end: f64) -> (f64, f64) {
        if t + 1.01 * h >= t_end {
            (t_end - t, t_end)
        } else {
            (h, t + h)
        }
    }

    fn rhs_checked<S: OdeSystem + ?Sized>(
        sys: &mut S,
        stats: &mut Stats,
        t: f64,
        y: &[f64],
        dy: &mut [f64],
    ) {
        sys.rhs(t, y, dy);
        stats.rhs_evals += 1;
    }

    /// One RK4 step; fills y_new, k[6] = f(t_new, y_new) and the Hermite dense output.
    fn step_rk4<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        dt: f64,
        t_end: f64,
    ) -> Result<f64, IntegrateError> {
        let (h, t_new) = Self::step_end(self.t, dt, t_end);
        let t = self.t;
        let n = self.n;
        let [k1, k2, k3, k4, _, _, k7] = &mut self.k;
        let ys = &mut self.y_stage;
        let y = &self.y;
        for i in 0..n {
            ys[i] = y[i] + 0.5 * h * k1[i];
        }
        Self::rhs_checked(sys, &mut self.stats, t + 0.5 * h, ys, k2);
        for i in 0..n {
            ys[i] = y[i] + 0.5 * h * k2[i];
        }
        Self::rhs_checked(sys, &mut self.stats, t + 0.5 * h, ys, k3);
        for i in 0..n {
            ys[i] = y[i] + h * k3[i];
        }
        Self::rhs_checked(sys, &mut self.stats, t_new, ys, k4);
        let h6 = h / 6.0;
        for i in 0..n {
            self.y_new[i] = y[i] + h6 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
        }
        Self::rhs_checked(sys, &mut self.stats, t_new, &self.y_new, k7);
        if !all_finite(&self.y_new) || !all_finite(k7) {
            return Err(IntegrateError::NonFiniteState { t: t_new });
        }
        // Cubic Hermite: r3 = h f0 − Δy, r4 = Δy − h f1 − r3, r5 = 0.
        let [r1, r2, r3, r4, r5] = &mut self.dense;
        for i in 0..n {
            let dy = self.y_new[i] - y[i];
            r1[i] = y[i];
            r2[i] = dy;
            r3[i] = h * k1[i] - dy;
            r4[i] = dy - h * k7[i] - r3[i];
            r5[i] = 0.0;
        }
        self.dense_t0 = t;
        self.dense_h = h;
        Ok(t_new)
    }

    /// Hairer's starting step (Solving ODEs I, §II.4), with k[0] = f(t0, y0).
    fn initial_step<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        rtol: f64,
        atol: f64,
        h_max: f64,
    ) -> f64 {
        let n = self.n as f64;
        let (mut dny, mut dnf) = (0.0, 0.0);
        for i in 0..self.n {
            let sk = atol + rtol * self.y[i].abs();
            dny += (self.y[i] / sk).powi(2);
            dnf += (self.k[0][i] / sk).powi(2);
        }
        let (dny, dnf) = ((dny / n).sqrt(), (dnf / n).sqrt());
        let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
            1e-6
        } else {
            0.01 * dny / dnf
        };
        h = h.min(h_max);
        for i in 0..self.n {
            self.y_stage[i] = self.y[i] + h * self.k[0][i];
        }
        Self::rhs_checked(
            sys,
            &mut self.stats,
            self.t + h,
            &self.y_stage,
            &mut self.k[1],
        );
        let mut der2 = 0.0;
        for i in 0..self.n {
            let sk = atol + rtol * self.y[i].abs();
            der2 += ((self.k[1][i] - self.k[0][i]) / sk).powi(2);
        }
        let der2 = (der2 / n).sqrt() / h;
        let der12 = der2.max(dnf);
        let h1 = if !der12.is_finite() {
            h * 1e-3
        } else if der12 <= 1e-15 {
            (h * 1e-3).max(1e-6)
        } else {
            crate::math::pow(0.01 / der12, 0.2)
        };
        (100.0 * h).min(h1).min(h_max)
    }

    /// One accepted Dopri5 step (retrying rejected ones); fills y_new, k[6]
    /// and the dense output, updates the proposal `h`.
    fn step_dopri5<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        rtol: f64,
        atol: f64,
        h_max: f64,
        t_end: f64,
    ) -> Result<f64, IntegrateError> {
        if self.h <= 0.0 {
            self.h = self.initial_step(sys, rtol, atol, h_max);
        }
        let n = self.n;
        let t = self.t;
        let mut last_rejected = false;
        let mut nonfinite = false;
        loop {
            let h_want = self.h.min(h_max);
            let floor = self.options.h_min.max(16.0 * f64::EPSILON * t.abs());
            if h_want < floor || h_want <= 0.0 {
                return Err(if nonfinite {
                    IntegrateError::NonFiniteState { t }
                } else {
                    IntegrateError::StepSizeTooSmall { t, h: h_want }
                });
            }
            let (h, t_new) = Self::step_end(t, h_want, t_end);
            let y = &self.y;
            let ys = &mut self.y_stage;
            let [k1, k2, k3, k4, k5, k6, k7] = &mut self.k;
            for i in 0..n {
                ys[i] = y[i] + h * A21 * k1[i];
            }
            Self::rhs_checked(sys, &mut self.stats, t + C2 * h, ys, k2);
            for i in 0..n {
                ys[i] = y[i] + h * (A31 * k1[i] + A32 * k2[i]);
            }
            Self::rhs_checked(sys, &mut self.stats, t + C3 * h, ys, k3);
            for i in 0..n {
                ys[i] = y[i] + h * (A41 * k1[i] + A42 * k2[i] + A43 * k3[i]);
            }
            Self::rhs_checked(sys, &mut self.stats, t + C4 * h, ys, k4);
            for i in 0..n {
                ys[i] = y[i] + h * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i]);
            }
            Self::rhs_checked(sys, &mut self.stats, t + C5 * h, ys, k5);
            for i in 0..n {
                ys[i] = y[i]
                    + h * (A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i]);
            }
            Self::rhs_checked(sys, &mut self.stats, t_new, ys, k6);
            for i in 0..n {
                self.y_new[i] =
                    y[i] + h * (B1 * k1[i] + B3 * k3[i] + B4 * k4[i] + B5 * k5[i] + B6 * k6[i]);
            }
            Self::rhs_checked(sys, &mut self.stats, t_new, &self.y_new, k7);
            let mut err = 0.0;
            for i in 0..n {
                let e = h
                    * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
                let sk = atol + rtol * y[i].abs().max(self.y_new[i].abs());
                err += (e / sk) * (e / sk);
            }
            let err = (err / n as f64).sqrt();
            if !err.is_finite() || !all_finite(&self.y_new) || !all_finite(k7) {
                // Treat as a failed step: shrink hard and retry.
                nonfinite = true;
                self.stats.rejected_steps += 1;
                self.h = 0.1 * h;
                last_rejected = true;
                continue;
            }
            let fac11 = crate::math::pow(err, EXPO1);
            if err <= 1.0 {
                // PI controller: h_new = h · (1/err)^{0.17} · facold^{0.04} / safety, clamped.
                let fac =
                    (fac11 / crate::math::pow(self.facold, BETA) / SAFETY).clamp(FAC_MIN, FAC_MAX);
                let mut h_new = h / fac;
                if last_rejected {
                    h_new = h_new.min(h);
                }
                self.facold = err.max(1e-4);
                self.h = h_new.min(h_max);
                // Dense output coefficients (Hairer's contd5).
                let [r1, r2, r3, r4, r5] = &mut self.dense;
                for i in 0..n {
                    let dy = self.y_new[i] - y[i];
                    let bspl = h * k1[i] - dy;
                    r1[i] = y[i];
                    r2[i] = dy;
                    r3[i] = bspl;
                    r4[i] = dy - h * k7[i] - bspl;
                    r5[i] = h
                        * (D1 * k1[i]
                            + D3 * k3[i]
                            + D4 * k4[i]
                            + D5 * k5[i]
                            + D6 * k6[i]
                            + D7 * k7[i]);
                }
                self.dense_t0 = t;
                self.dense_h = h;
                return Ok(t_new);
            }
            self.stats.rejected_steps += 1;
            self.h = h / (fac11 / SAFETY).min(FAC_MAX);
            last_rejected = true;
        }
    }

    /// Event function i on the dense output at time s.
    fn g_at<S: OdeSystem + ?Sized>(&mut self, sys: &mut S, i: usize, s: f64) -> f64 {
        let theta = (s - self.dense_t0) / self.dense_h;
        eval_dense(&self.dense, theta, &mut self.y_interp);
        sys.events(s, &self.y_interp, &mut self.g_tmp);
        self.stats.event_evals += 1;
        self.g_tmp[i]
    }

    /// Checks the step [t, t_new] for sign changes and returns the earliest
    /// located event, if any.
    fn locate_events<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t_new: f64,
    ) -> Result<Option<Event>, IntegrateError> {
        if self.n_ev == 0 {
            return Ok(None);
        }
        sys.events(t_new, &self.y_new, &mut self.g_right);
        self.stats.event_evals += 1;
        let mut best: Option<Event> = None;
        for i in 0..self.n_ev {
            let gr = self.g_right[i];
            if !gr.is_finite() {
                return Err(IntegrateError::NonFiniteEvent { index: i, t: t_new });
            }
            let side = self.side[i];
            if side == 0 || f64::from(side) * gr >= 0.0 {
                continue;
            }
            // Bracket [a, b]: a on the old side, b on the new side.
            let mut a = self.t;
            let mut fa = self.g_left[i];
            if f64::from(side) * fa <= 0.0 {
                // Round-off right after a previous event: trust the recorded side.
                fa = f64::from(side) * f64::MIN_POSITIVE;
            }
            let mut b = t_new;
            let mut fb = gr;
            if let Some(e) = best
                && e.t < b
            {
                // Only an earlier root matters: test whether g_i already
                // changed sign by the current best event time.
                let ge = self.g_at(sys, i, e.t);
                if f64::from(side) * ge >= 0.0 {
                    continue;
                }
                b = e.t;
                fb = ge;
            }
            let tol = self.options.event_time_tol;
            let mut last_moved: i8 = 0; // −1 = a moved, +1 = b moved
            let mut width_before = b - a;
            let mut iter = 0;
            while b - a > tol && iter < 200 {
                iter += 1;
                let mut x = b - fb * (b - a) / (fb - fa);
                // Bisection when false position is not strictly inside or the
                // bracket has not halved in the last two iterations.
                if !(x > a && x < b) || (iter % 2 == 0 && b - a > 0.5 * width_before) {
                    x = 0.5 * (a + b);
                }
                if iter % 2 == 0 {
                    width_before = b - a;
                }
                let fx = self.g_at(sys, i, x);
                if !fx.is_finite() {
                    return Err(IntegrateError::NonFiniteEvent { index: i, t: x });
                }
                if f64::from(side) * fx < 0.0 {
                    b = x;
                    fb = fx;
                    if last_moved == 1 {
                        fa *= 0.5; // Illinois
                    }
                    last_moved = 1;
                } else {
                    a = x;
                    fa = if fx == 0.0 {
                        f64::from(side) * f64::MIN_POSITIVE
                    } else {
                        fx
                    };
                    if last_moved == -1 {
                        fb *= 0.5;
                    }
                    last_moved = -1;
                }
            }
            let direction = if side > 0 {
                Crossing::Falling
            } else {
                Crossing::Rising
            };
            if best.is_none_or(|e| b < e.t) {
                best = Some(Event {
                    index: i,
                    t: b,
                    direction,
                });
            }
        }
        Ok(best)
    }

    fn emit_outputs<S, F>(&mut self, sys: &mut S, t_stop: f64, observer: &mut F)
    where
        S: OdeSystem + ?Sized,
        F: FnMut(&mut S, f64, &[f64]),
    {
        let Some(grid) = self.output else {
            return;
        };
        // Slack for t_k computed as t_first + k·dt landing a few ulp past t_stop.
        let slack = 1e-9 * grid.dt;
        loop {
            let tk = grid.t_first + self.next_output as f64 * grid.dt;
            if tk > t_stop + slack {
                break;
            }
            let theta = ((tk - self.dense_t0) / self.dense_h).max(0.0);
            eval_dense(&self.dense, theta, &mut self.y_interp);
            observer(sys, tk, &self.y_interp);
            self.next_output += 1;
        }
    }
}

/// Completion status of [`solve`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Status {
    /// Integrated to t_end.
    Completed,
    /// Stopped after `max_steps` steps (counted per event-to-event segment) at `t`.
    MaxSteps {
        /// Time reached.
        t: f64,
    },
}

/// Result of [`solve`]: samples on the output grid, located events, status.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Solution {
    /// Number of states per sample.
    pub dim: usize,
    /// Output times t0 + k·output_dt up to t_end.
    pub t: Vec<f64>,
    /// States, row-major: sample k is `y[k*dim .. (k+1)*dim]`.
    pub y: Vec<f64>,
    /// Events in time order (the integration continues through them).
    pub events: Vec<Event>,
    /// How the run ended.
    pub status: Status,
    /// Work counters.
    pub stats: Stats,
}

impl Solution {
    /// State at sample k.
    pub fn state(&self, k: usize) -> &[f64] {
        &self.y[k * self.dim..(k + 1) * self.dim]
    }
}

/// Integrates `sys` from (t0, y0) to t_end, sampling every `output_dt` from t0
/// (dense output; steps are not shortened for it) and continuing through
/// events, which are recorded. Problem → solve → result.
pub fn solve<S: OdeSystem + ?Sized>(
    sys: &mut S,
    t0: f64,
    y0: &[f64],
    t_end: f64,
    method: Method,
    options: SolverOptions,
    output_dt: f64,
) -> Result<Solution, IntegrateError> {
    let mut solver = Solver::new(sys, t0, y0, method, options)?;
    finite_where("t_end", t_end, t_end >= t0, "must be finite and ≥ t0")?;
    solver.set_output_grid(Some(OutputGrid {
        t_first: t0,
        dt: output_dt,
    }))?;
    let n = solver.n;
    let n_out = ((t_end - t0) / output_dt + 1.0).min(1e7) as usize;
    let mut t_out = Vec::with_capacity(n_out);
    let mut y_out = Vec::with_capacity(n_out * n);
    let mut events = Vec::new();
    if t_end == t0 {
        t_out.push(t0);
        y_out.extend_from_slice(y0);
    }
    let status = loop {
        let stop = solver.advance(sys, t_end, |_, t, y| {
            t_out.push(t);
            y_out.extend_from_slice(y);
        })?;
        match stop {
            Stop::Reached => break Status::Completed,
            Stop::Event(e) => events.push(e),
            Stop::MaxSteps { t } => break Status::MaxSteps { t },
        }
    };
    Ok(Solution {
        dim: n,
        t: t_out,
        y: y_out,
        events,
        status,
        stats: solver.stats,
    })
}

//! Rational fits of track receptances.
//!
//! Input: the point receptance α_j(ω) (m/N, complex, e^{iωt}) of sections
//! j = 0 … J−1 along a sleeper bay, on one list of frequencies in Hz
//! ([`FitProblem`]). Output: stable rational transfer functions G_j(s)
//! (s in rad/s) in pole–residue form ([`BayModel`]) with a [`FitReport`].
//!
//! Two methods ([`Method`]):
//!
//! * [`Method::VectorFitting`]: relaxed vector fitting (Gustavsen 2006) with
//!   one pole set for the whole bay; only the residues vary with position.
//! * [`Method::RfpGa`]: the paper's method (Correa et al. 2012, Sects.
//!   2.3.3 b – 2.3.5): per section, Levy (+ Sanathanan–Koerner
//!   re-weightings, an addition) + damped Gauss–Newton fit of B/A of Eq. (1)
//!   minimising Eq. (2), stability forced by reflecting poles and restarting,
//!   with a binary weight vector over the frequency lines chosen by a
//!   two-objective NSGA-II (fit error, coefficient magnitude). The GA
//!   scores the fit error by default as the worst magnitude error in dB
//!   ([`GaErrorObjective`], an addition; `RelativeRms` is the paper's
//!   complex Eq. 2 reading): with hysteretic damping the complex error is
//!   dominated by the unfittable low-frequency phase.
//!
//! Both keep every pole strictly stable (Re p ≤ −σ_min/2 with the margin
//! [`FitOptions::min_decay_rad_s`]), reproduce the static value exactly (an
//! equality constraint; with hysteretic damping |α(0)| with phase 0,
//! reported in [`StaticFit`]), use relative weights 1/|α| unless the problem
//! gives weights, choose the order as in [`OrderSelection::Auto`] unless it
//! is fixed, and work internally in s̃ = s/ω_ref, ω_ref = 2π·f_max, and
//! α/α_ref.
//!
//! For the time domain prefer [`PoleResidueModel::to_state_space`] with
//! [`ResidueSide::Output`]: Λ and b do not depend on the position, so
//! interpolating c(x) along the bay never disturbs the state. The canonical
//! form of Eq. (4) is ill-conditioned at high order (about two digits lost
//! per pole pair, whatever the frequency scaling; see `tests/fit_forms.rs`).
//!
//! Derived forms: the modal real state spaces ([`ModalStateSpace`], input-
//! or output-side residues), the paper's polynomial form Eq. (1)
//! ([`RationalPolynomial`]) and canonical ODE Eqs. (3)–(4)
//! ([`CanonicalForm`]).
//!
//! ```
//! use wheelrail::C64;
//! use wheelrail::fit::{fit, FitOptions, FitProblem};
//! // A one-mode receptance: 1/(k − mω² + icω), k = 1e8 N/m, m = 200 kg, c = 2e4 N s/m.
//! let freqs_hz: Vec<f64> = (0..200).map(|i| 10.0 * i as f64).collect();
//! let resp: Vec<C64> = freqs_hz
//!     .iter()
//!     .map(|f| {
//!         let w = 2.0 * std::f64::consts::PI * f;
//!         C64::new(1.0, 0.0) / C64::new(1e8 - 200.0 * w * w, 2e4 * w)
//!     })
//!     .collect();
//! let problem = FitProblem { freqs_hz, responses: vec![resp], weights: None };
//! let report = fit(&problem, &FitOptions::default()).unwrap();
//! assert!(report.model.max_real_part() < 0.0);
//! assert!(report.sections[0].static_fit.as_ref().unwrap().error_pct.abs() < 0.5);
//! ```

pub mod error;
pub mod matrix;
pub mod metrics;
pub mod model;
pub mod polynomial;

mod data;
mod linalg;
mod nsga2;
mod rfp;
mod stability;
mod status;
mod vector_fit;

pub use data::FitProblem;
pub use error::FitError;
pub use metrics::{BandErrors, ErrorStats, REPORT_BANDS_HZ, SectionErrors, StaticFit};
pub use model::{
    BayModel, ModalStateSpace, PoleResidueModel, ResidueSide, SectionResidues, StateSpace,
};
pub use polynomial::{CanonicalForm, RationalPolynomial};
pub use status::FitStatus;

use crate::C64;
use data::Prepared;
use serde::{Deserialize, Serialize};
use vector_fit::Poles;

/// How the model order n (number of poles) is chosen.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum OrderSelection {
    /// Use exactly this order.
    Fixed {
        /// Number of poles n.
        order: usize,
    },
    /// Try n = min, min+2, … ≤ max (steps of 2: one more conjugate pair)
    /// with the method's full fit (VF: the whole pole iteration; RFP–GA: the
    /// GA over the weights of every section, whose fit with all weights 1
    /// says little about what the GA reaches), measuring e(n) = the worst
    /// section's **maximum** magnitude error |20·log10(|G|/|α|)| in dB over
    /// the non-static lines at or above `from_hz`. Stop at the first n with
    /// e(n) ≤ `target_max_db`, or after three orders in a row that do not
    /// lower the best e so far by 10 % once that best is within twice the
    /// target (else go on to `max_order`). Then choose the *smallest* order
    /// tried with e ≤ max(`target_max_db`, 1.1 × the best e) (parsimony: the
    /// paper, Sect. 2.2, warns that surplus poles cancel against zeros and
    /// hamper the integration).
    ///
    /// Magnitude rather than the complex error: with hysteretic damping the
    /// complex error has a floor set by the low-frequency phase (a real
    /// rational G has phase 0 at 0 Hz), which hides missing resonances such
    /// as the pinned–pinned one. The maximum rather than the RMS: the goal
    /// is a bound at every line, and an RMS lets one missed peak pass.
    /// Lines below `from_hz` are left out because there the complex least
    /// squares trades the unfittable hysteretic phase φ for a magnitude
    /// error of about 20·log10(cos φ) (−1.25 dB at φ = 30°) at *every*
    /// order, which would make e(n) flat and the choice arbitrary.
    Auto {
        /// Smallest order tried.
        min_order: usize,
        /// Largest order tried.
        max_order: usize,
        /// Target worst-section maximum magnitude error, dB.
        target_max_db: f64,
        /// Lowest line (Hz) counted in e(n); 0 counts every non-static line.
        from_hz: f64,
    },
}

impl Default for OrderSelection {
    /// `Auto { min_order: 2, max_order: 24, target_max_db: 0.75, from_hz:
    /// 100.0 }`: the issue's goal is 1 dB from 100 Hz up; 0.75 dB on the
    /// fitted lines leaves a quarter of a dB for the error between lines.
    /// 24 poles cover track, sleeper and pinned–pinned modes with room to
    /// spare.
    fn default() -> Self {
        OrderSelection::Auto {
            min_order: 2,
            max_order: 24,
            target_max_db: 0.75,
            from_hz: 100.0,
        }
    }
}

/// Starting poles for vector fitting, rad/s. Unstable ones are accepted and
/// reflected into the left half-plane before the first iteration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct InitialPoles {
    /// Real poles, rad/s.
    pub real: Vec<f64>,
    /// Complex pairs `[re, im]` (either sign of im; the pair is ±im), rad/s.
    pub pairs: Vec<[f64; 2]>,
}

/// Options of [`Method::VectorFitting`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VectorFitOptions {
    /// Maximum number of pole relocations.
    pub max_iterations: usize,
    /// Converged when the largest relative pole change of an iteration is
    /// below this.
    pub pole_tolerance: f64,
    /// Starting poles; `None` for the automatic log-spaced set. When given,
    /// they fix the order (the order selection must be `Fixed` with the same
    /// order, or `Auto`, which is then ignored).
    pub initial_poles: Option<InitialPoles>,
}

impl Default for VectorFitOptions {
    /// 30 relocations, relative pole change 1e-8 (exact rational data
    /// converges in 3–5 relocations; on non-rational data such as hysteretic
    /// receptances the poles keep moving by ~1e-6 and the fit stops at the
    /// limit, reported as `IterationLimit`).
    fn default() -> Self {
        VectorFitOptions {
            max_iterations: 30,
            pole_tolerance: 1e-8,
            initial_poles: None,
        }
    }
}

/// How the final solution is picked from the Pareto front of the GA.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum ParetoPick {
    /// The member with the smallest fit error.
    MinError,
    /// Among members whose fit error is ≤ `factor` × the front's smallest
    /// error, the one with the smallest coefficient norm.
    MinNormWithinError {
        /// Error factor ≥ 1.
        factor: f64,
    },
    /// The knee: the member farthest from the line joining the two extreme
    /// members, in objectives normalised to [0, 1].
    Knee,
}

/// The GA's first objective (paper, Sect. 2.3.4: "the weighted sum of
/// quadratic errors at each frequency"): how well the RFP fit obtained with
/// a weight vector reproduces the data. The inner fit always minimises
/// Eq. (2) with the GA's binary weights; this only says how the GA scores
/// the result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum GaErrorObjective {
    /// The paper's reading: Eq. (2) with the relative weights on *all*
    /// lines, normalised, √(Σ wₖ²|αₖ − Gₖ|² / Σ wₖ²|αₖ|²). With hysteretic
    /// damping it is dominated by the low-frequency phase that no real
    /// rational function matches, so the GA spends its effort there and the
    /// magnitude error above 100 Hz can exceed 1 dB (correa2012-table1:
    /// 1.28 dB).
    RelativeRms,
    /// The largest magnitude error |20·log10(|G|/|α|)| in dB over the
    /// non-static lines at or above `from_hz` (an addition to the paper):
    /// the GA then selects the lines whose complex fit gives the best
    /// magnitude everywhere, typically dropping lines whose hysteretic phase
    /// would pull the magnitude off.
    MaxMagnitudeDb {
        /// Lowest line (Hz) scored; 0 scores every non-static line.
        from_hz: f64,
    },
}

impl Default for GaErrorObjective {
    /// `MaxMagnitudeDb { from_hz: 0.0 }`: every non-static line counts, so
    /// the low-frequency range that sleeper passing excites stays fitted
    /// too (on correa2012-table1 this gives a smaller error above 100 Hz
    /// than scoring only from 100 Hz).
    fn default() -> Self {
        GaErrorObjective::MaxMagnitudeDb { from_hz: 0.0 }
    }
}

/// Options of [`Method::RfpGa`], the paper's method.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RfpGaOptions {
    /// Sanathanan–Koerner re-weightings of Levy's fit (weights w/|A_prev|)
    /// before Gauss–Newton; 0 gives plain Levy → Gauss–Newton as in
    /// invfreqs. They remove Levy's |A|² bias, giving Gauss–Newton a start
    /// near the output-error minimum (an addition to the paper's method;
    /// each re-weighting is kept only if it lowers the output error).
    pub sk_iterations: usize,
    /// Maximum damped Gauss–Newton iterations per fit (invfreqs' `iter`).
    pub gauss_newton_iterations: usize,
    /// Gauss–Newton stops when an iteration lowers the error by less than
    /// this fraction.
    pub gauss_newton_tolerance: f64,
    /// How many times Gauss–Newton may restart from reflected poles.
    pub stability_restarts: usize,
    /// GA population size.
    pub population: usize,
    /// GA generations.
    pub generations: usize,
    /// Probability of uniform crossover for a pair of parents.
    pub crossover_probability: f64,
    /// Expected number of flipped weight bits per child.
    pub mutation_bits: f64,
    /// Seed of the GA's random stream (PCG-64); section j uses seed + j.
    pub seed: u64,
    /// Choice from the Pareto front.
    pub pick: ParetoPick,
    /// Score a fit as infeasible when it has a pole pair too lightly damped
    /// for the lines to resolve (half-power half bandwidth below a tenth of
    /// the local line spacing; its peak or notch may lie between lines,
    /// unseen by the error). An addition to the paper, in the spirit of its
    /// stability constraint; `false` gives the paper's behaviour.
    pub reject_unresolved_poles: bool,
    /// The GA's first objective: how the fit of a weight vector is scored.
    /// Required in JSON (no default there): options written before it
    /// existed meant [`GaErrorObjective::RelativeRms`], so a silent default
    /// would change their meaning.
    pub error_objective: GaErrorObjective,
}

impl Default for RfpGaOptions {
    /// 4 Sanathanan–Koerner re-weightings; Gauss–Newton: 12 iterations,
    /// tolerance 1e-4, 5 restarts. GA: population 20 × 12 generations
    /// (≈ 260 distinct fits per section; a 9-section bay on 272 lines takes
    /// 0.5–3 s per order natively in release on two cores at orders 2–10,
    /// and the automatic order tries every even order up to the one chosen:
    /// 4–9 s in all for the standard tracks), crossover 0.9, 2 flipped bits
    /// per child, seed 1, pick `MinNormWithinError { factor: 1.1 }` (the
    /// smallest coefficients among fits within 10 % of the best error: the
    /// paper's aim of homogeneous coefficients along the bay at almost no
    /// cost in accuracy), error objective
    /// [`GaErrorObjective::MaxMagnitudeDb`] from 0 Hz, unresolved poles
    /// rejected. The paper's plain method: `sk_iterations: 0`,
    /// `error_objective: RelativeRms`, `reject_unresolved_poles: false`.
    fn default() -> Self {
        RfpGaOptions {
            sk_iterations: 4,
            gauss_newton_iterations: 12,
            gauss_newton_tolerance: 1e-4,
            stability_restarts: 5,
            population: 20,
            generations: 12,
            crossover_probability: 0.9,
            mutation_bits: 2.0,
            seed: 1,
            pick: ParetoPick::MinNormWithinError { factor: 1.1 },
            error_objective: GaErrorObjective::default(),
            reject_unresolved_poles: true,
        }
    }
}

/// The fitting method.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Method {
    /// Relaxed vector fitting, one pole set for all sections.
    VectorFitting(VectorFitOptions),
    /// The paper's RFP fit per section with GA-chosen binary weights.
    RfpGa(RfpGaOptions),
}

/// All options of [`fit`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FitOptions {
    /// Method and its settings.
    pub method: Method,
    /// Model order.
    pub order: OrderSelection,
    /// Include a direct term D (G(∞) ≠ 0). Off by default: receptances decay
    /// at high frequency, so a strictly proper model is adequate.
    pub direct_term: bool,
    /// Fit only the lines with f_lo ≤ f ≤ f_hi (Hz); `None` for all lines.
    pub band_hz: Option<[f64; 2]>,
    /// Stability margin σ_min (rad/s): a pole found with Re p > −σ_min/2 is
    /// reflected to Re p = −max(|Re p|, σ_min). `None`: a tenth of the lowest
    /// positive frequency line (2π·f₁/10). Without a margin, fits of
    /// hysteretic data tend to put a pole at ~10⁻³ rad/s (a near-integrator
    /// that mimics the constant low-frequency phase), useless in the time
    /// domain. `Some(0.0)` keeps only the rounding-level floor.
    #[serde(default)]
    pub min_decay_rad_s: Option<f64>,
}

impl Default for FitOptions {
    /// Vector fitting with its defaults, automatic order, no direct term,
    /// all lines.
    fn default() -> Self {
        FitOptions {
            method: Method::VectorFitting(VectorFitOptions::default()),
            order: OrderSelection::default(),
            direct_term: false,
            band_hz: None,
            min_decay_rad_s: None,
        }
    }
}

/// Which method produced a report.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum MethodKind {
    /// [`Method::VectorFitting`].
    VectorFitting,
    /// [`Method::RfpGa`].
    RfpGa,
}

/// One order tried by [`OrderSelection::Auto`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OrderTrial {
    /// Number of poles.
    pub order: usize,
    /// Worst-section maximum magnitude error, dB, over the lines from
    /// `from_hz` (the selection criterion; `None` if the fit failed).
    pub max_db: Option<f64>,
    /// Worst-section weighted relative RMS error (`None` if the fit failed).
    pub rms_relative: Option<f64>,
}

/// A member of a section's final Pareto front (paper, Sect. 2.3.4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ParetoPoint {
    /// First objective, as [`RfpGaOptions::error_objective`] defines it
    /// (dB for [`GaErrorObjective::MaxMagnitudeDb`], a ratio for
    /// [`GaErrorObjective::RelativeRms`]).
    pub error: f64,
    /// Second objective: ‖(a₁ … a_n, b)‖₂ of the normalised polynomial
    /// coefficients (σ = s/ω_ref, α/α_ref).
    pub coefficient_norm: f64,
    /// Number of lines with weight 1.
    pub lines_selected: usize,
}

/// GA outcome of one section.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GaSummary {
    /// The final non-dominated front, sorted by error.
    pub front: Vec<ParetoPoint>,
    /// Index in `front` of the solution kept.
    pub chosen: usize,
    /// Number of distinct weight vectors evaluated.
    pub evaluations: usize,
    /// Binary weight per line of the chosen solution.
    pub weights: Vec<bool>,
}

/// The result of [`fit`]. Elapsed time is for the caller to measure.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FitReport {
    /// Method used.
    pub method: MethodKind,
    /// The fitted model.
    pub model: BayModel,
    /// Model order n (poles per section).
    pub order: usize,
    /// Orders tried by the automatic selection (empty for a fixed order).
    pub order_trials: Vec<OrderTrial>,
    /// Convergence status.
    pub status: FitStatus,
    /// VF: pole relocations; RFP–GA: most Gauss–Newton iterations of a
    /// section's final fit.
    pub iterations: usize,
    /// ω_ref = 2π·f_max (rad/s) used to normalise s internally.
    pub omega_ref_rad_s: f64,
    /// α_ref (m/N) used to normalise the data internally.
    pub alpha_ref_m_per_n: f64,
    /// Frequencies of the lines fitted, Hz.
    pub freqs_hz: Vec<f64>,
    /// Errors per section.
    pub sections: Vec<SectionErrors>,
    /// RFP–GA only: the GA outcome per section.
    pub ga: Vec<GaSummary>,
    /// Plain-language notes (e.g. the 0 Hz phase forced to 0).
    pub notes: Vec<String>,
}

/// Fits all sections of `problem` with the chosen method.
///
/// Errors are returned for invalid input (see [`FitError`]); it never
/// panics on user data.
pub fn fit(problem: &FitProblem, options: &FitOptions) -> Result<FitReport, FitError> {
    let prep = data::prepare(problem, options.band_hz, options.min_decay_rad_s)?;
    match &options.method {
        Method::VectorFitting(vo) => fit_vf(&prep, options, vo),
        Method::RfpGa(ro) => fit_rfp(&prep, options, ro),
    }
}

fn check_order_options(order: &OrderSelection) -> Result<(), FitError> {
    if let OrderSelection::Auto {
        min_order,
        max_order,
        target_max_db,
        from_hz,
    } = order
    {
        if *min_order == 0 || min_order > max_order {
            return Err(FitError::InvalidOption {
                field: "order",
                reason: format!("need 1 <= min_order <= max_order, got {min_order}..{max_order}"),
            });
        }
        if !(target_max_db.is_finite() && *target_max_db >= 0.0) {
            return Err(FitError::InvalidOption {
                field: "order.target_max_db",
                reason: "must be finite and >= 0".into(),
            });
        }
        if !(from_hz.is_finite() && *from_hz >= 0.0) {
            return Err(FitError::InvalidOption {
                field: "order.from_hz",
                reason: "must be finite and >= 0".into(),
            });
        }
    }
    Ok(())
}

/// The `from_hz` of an automatic order selection (0 for a fixed order).
fn order_from_hz(order: &OrderSelection) -> f64 {
    match order {
        OrderSelection::Auto { from_hz, .. } => *from_hz,
        OrderSelection::Fixed { .. } => 0.0,
    }
}

/// The automatic order search shared by both methods: `trial(n)` returns the
/// worst-section (max dB from `from_hz`, relative RMS) errors of order n.
fn choose_order<F>(
    prep: &Prepared,
    order: &OrderSelection,
    direct: bool,
    mut trial: F,
) -> Result<(usize, Vec<OrderTrial>), FitError>
where
    F: FnMut(usize) -> Result<(f64, f64), FitError>,
{
    /// An order improves on the best error so far if it lowers it by 10 %.
    const IMPROVEMENT: f64 = 0.9;
    /// Orders in a row without improvement before the search stops (the
    /// maximum error is noisier from order to order than an RMS).
    const PATIENCE: usize = 3;
    /// Patience applies only once the best error is within this factor of
    /// the target: far from it, a plateau of a few orders (a stiff pad's
    /// track: 10 dB at orders 2–6, 0.6 dB at 14) is not convergence, and
    /// the search goes on to `max_order`.
    const PATIENCE_FROM: f64 = 2.0;
    /// The chosen order is the smallest within this factor of the best error.
    const PARSIMONY: f64 = 1.1;
    check_order_options(order)?;
    match *order {
        OrderSelection::Fixed { order } => {
            prep.check_order(order, direct)?;
            Ok((order, Vec::new()))
        }
        OrderSelection::Auto {
            min_order,
            max_order,
            target_max_db,
            from_hz,
        } => {
            prep.check_order(min_order, direct)?;
            let f_top = prep.freqs_hz.last().copied().unwrap_or(0.0);
            if from_hz > f_top {
                return Err(FitError::InvalidOption {
                    field: "order.from_hz",
                    reason: format!("{from_hz} Hz is above the highest line fitted ({f_top} Hz)"),
                });
            }
            let top = max_order.min(prep.max_order(direct));
            let mut trials = Vec::new();
            let mut best = f64::INFINITY;
            let mut stale = 0;
            let mut n = min_order;
            while n <= top {
                let r = trial(n)
                    .ok()
                    .filter(|(d, r)| d.is_finite() && r.is_finite());
                let e = r.map(|(d, _)| d);
                trials.push(OrderTrial {
                    order: n,
                    max_db: e,
                    rms_relative: r.map(|(_, r)| r),
                });
                match e {
                    Some(e) if e < IMPROVEMENT * best => stale = 0,
                    _ => stale += 1,
                }
                if let Some(e) = e {
                    best = best.min(e);
                    if e <= target_max_db {
                        break;
                    }
                }
                if stale >= PATIENCE && best <= PATIENCE_FROM * target_max_db {
                    break;
                }
                n += 2;
            }
            let accept = target_max_db.max(PARSIMONY * best);
            let chosen = trials
                .iter()
                .find(|t| t.max_db.is_some_and(|e| e <= accept))
                .map(|t| t.order)
                .ok_or(FitError::Numerical {
                    stage: "order selection: no order could be fitted",
                })?;
            Ok((chosen, trials))
        }
    }
}

fn poles_from_initial(ip: &InitialPoles, omega_ref: f64) -> Result<Poles, FitError> {
    let ok = ip.real.iter().all(|v| v.is_finite())
        && ip
            .pairs
            .iter()
            .all(|p| p[0].is_finite() && p[1].is_finite());
    if !ok {
        return Err(FitError::NonFinite {
            field: "initial_poles",
            section: 0,
            index: 0,
        });
    }
    if let Some(i) = ip.pairs.iter().position(|p| p[1] == 0.0) {
        return Err(FitError::InvalidOption {
            field: "initial_poles",
            reason: format!("pair {i} has zero imaginary part; list it as a real pole"),
        });
    }
    Ok(Poles {
        real: ip.real.iter().map(|p| p / omega_ref).collect(),
        pairs: ip
            .pairs
            .iter()
            .map(|p| C64::new(p[0] / omega_ref, p[1].abs() / omega_ref))
            .collect(),
    })
}

fn dc_notes(prep: &Prepared) -> Vec<String> {
    let mut notes = Vec::new();
    if !prep.has_dc() {
        notes.push("no 0 Hz line in the data: the static value is not constrained".into());
    } else if let Some(max_ph) = prep
        .dc
        .iter()
        .flatten()
        .map(|d| d.data_phase_deg.abs())
        .reduce(f64::max)
        .filter(|&p| p > 0.0)
    {
        notes.push(format!(
            "static value fitted as |α(0)| with phase 0° (data phase at 0 Hz up to {max_ph:.3}°, \
             e.g. hysteretic damping, which no real rational function can match)"
        ));
    }
    notes
}

fn fit_vf(
    prep: &Prepared,
    opts: &FitOptions,
    vo: &VectorFitOptions,
) -> Result<FitReport, FitError> {
    if vo.max_iterations == 0 {
        return Err(FitError::InvalidOption {
            field: "max_iterations",
            reason: "must be at least 1".into(),
        });
    }
    if !(vo.pole_tolerance.is_finite() && vo.pole_tolerance >= 0.0) {
        return Err(FitError::InvalidOption {
            field: "pole_tolerance",
            reason: "must be finite and >= 0".into(),
        });
    }
    let direct = opts.direct_term;
    let from_hz = order_from_hz(&opts.order);
    let worst = |out: &vector_fit::VfOutcome| -> (f64, f64) {
        out.coefs
            .iter()
            .enumerate()
            .map(|(j, c)| {
                let g = vector_fit::eval_norm(prep, &out.poles, c);
                (
                    metrics::max_mag_db(prep, j, &g, from_hz),
                    metrics::rms_relative(prep, j, &g),
                )
            })
            .fold((0.0, 0.0), |a, b| (a.0.max(b.0), a.1.max(b.1)))
    };
    let (order, trials, start) = match &vo.initial_poles {
        Some(ip) => {
            let start = poles_from_initial(ip, prep.omega_ref)?;
            let n = start.order();
            if let OrderSelection::Fixed { order } = opts.order
                && order != n
            {
                return Err(FitError::InvalidOption {
                    field: "initial_poles",
                    reason: format!("{n} initial poles but order {order} requested"),
                });
            }
            prep.check_order(n, direct)?;
            (n, Vec::new(), start)
        }
        None => {
            // Each order tried is the full fit (VF is cheap: ~0.1 s per
            // order for a bay), so e(n) is the error of the model returned.
            let sweep_iter = vo.max_iterations;
            let (n, trials) = choose_order(prep, &opts.order, direct, |n| {
                let out = vector_fit::run(
                    prep,
                    vector_fit::initial_poles(prep, n),
                    direct,
                    sweep_iter,
                    vo.pole_tolerance,
                )?;
                Ok(worst(&out))
            })?;
            (n, trials, vector_fit::initial_poles(prep, n))
        }
    };
    let out = vector_fit::run(prep, start, direct, vo.max_iterations, vo.pole_tolerance)?;
    let model = physical_model(prep, &out.poles, &out.coefs);
    let sections = section_report(prep, |j, w| model.eval(j, w))?;
    Ok(FitReport {
        method: MethodKind::VectorFitting,
        order,
        order_trials: trials,
        status: out.status,
        iterations: out.iterations,
        omega_ref_rad_s: prep.omega_ref,
        alpha_ref_m_per_n: prep.alpha_ref,
        freqs_hz: prep.freqs_hz.clone(),
        sections,
        ga: Vec::new(),
        notes: dc_notes(prep),
        model: BayModel::SharedPoles(model),
    })
}

/// The physical model of normalised `poles` and each section's normalised
/// coefficients `(c, d)` (the real poles' residues, then `[re, im]` of each
/// pair's, and the direct term): poles × ω_ref, residues × α_ref·ω_ref,
/// direct terms × α_ref.
fn physical_model(
    prep: &Prepared,
    poles: &vector_fit::Poles,
    coefs: &[(Vec<f64>, f64)],
) -> PoleResidueModel {
    let (wr, ar) = (prep.omega_ref, prep.alpha_ref);
    let nr = poles.real.len();
    PoleResidueModel {
        real_poles: poles.real.iter().map(|p| p * wr).collect(),
        pair_poles: poles.pairs.iter().map(|p| [p.re * wr, p.im * wr]).collect(),
        sections: coefs
            .iter()
            .map(|(c, d)| SectionResidues {
                real: c[..nr].iter().map(|r| r * ar * wr).collect(),
                pairs: c[nr..]
                    .chunks_exact(2)
                    .map(|q| [q[0] * ar * wr, q[1] * ar * wr])
                    .collect(),
                direct: d * ar,
            })
            .collect(),
    }
}

fn section_report<F>(prep: &Prepared, eval: F) -> Result<Vec<SectionErrors>, FitError>
where
    F: Fn(usize, f64) -> Result<C64, FitError>,
{
    (0..prep.sections())
        .map(|j| {
            let g: Vec<C64> = prep
                .freqs_hz
                .iter()
                .map(|f| eval(j, 2.0 * std::f64::consts::PI * f))
                .collect::<Result<_, _>>()?;
            Ok(metrics::section_errors(prep, j, &g))
        })
        .collect()
}

fn check_rfp_options(ro: &RfpGaOptions) -> Result<(), FitError> {
    let bad = |field: &'static str, reason: &str| {
        Err(FitError::InvalidOption {
            field,
            reason: reason.into(),
        })
    };
    if ro.population < 2 {
        return bad("population", "must be at least 2");
    }
    if !(0.0..=1.0).contains(&ro.crossover_probability) {
        return bad("crossover_probability", "must be in [0, 1]");
    }
    if !(ro.mutation_bits.is_finite() && ro.mutation_bits >= 0.0) {
        return bad("mutation_bits", "must be finite and >= 0");
    }
    if !(ro.gauss_newton_tolerance.is_finite() && ro.gauss_newton_tolerance >= 0.0) {
        return bad("gauss_newton_tolerance", "must be finite and >= 0");
    }
    match ro.pick {
        ParetoPick::MinNormWithinError { factor } if !(factor.is_finite() && factor >= 1.0) => {
            bad("pick.factor", "must be finite and >= 1")
        }
        _ => Ok(()),
    }
}

/// Picks a member of a front sorted by error (objectives [error, norm]).
fn pick(front: &[[f64; 2]], how: &ParetoPick) -> usize {
    if front.is_empty() {
        return 0;
    }
    let emin = front.iter().map(|o| o[0]).fold(f64::INFINITY, f64::min);
    match how {
        ParetoPick::MinError => (0..front.len())
            .min_by(|&a, &b| front[a][0].total_cmp(&front[b][0]))
            .unwrap_or(0),
        ParetoPick::MinNormWithinError { factor } => (0..front.len())
            .filter(|&i| front[i][0] <= factor * emin)
            .min_by(|&a, &b| front[a][1].total_cmp(&front[b][1]))
            .unwrap_or(0),
        ParetoPick::Knee => {
            let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
            for o in front {
                for m in 0..2 {
                    lo[m] = lo[m].min(o[m]);
                    hi[m] = hi[m].max(o[m]);
                }
            }
            let norm = |o: &[f64; 2], m: usize| {
                if hi[m] > lo[m] {
                    (o[m] - lo[m]) / (hi[m] - lo[m])
                } else {
                    0.0
                }
            };
            // Extremes: min error (0, y0) and min norm (x1, 0) after
            // normalisation the extremes are (0,1) and (1,0): distance to
            // the line x + y = 1 is (1 − x − y)/√2.
            (0..front.len())
                .max_by(|&a, &b| {
                    let da = 1.0 - norm(&front[a], 0) - norm(&front[a], 1);
                    let db = 1.0 - norm(&front[b], 0) - norm(&front[b], 1);
                    da.total_cmp(&db)
                })
                .unwrap_or(0)
        }
    }
}

/// Converts a normalised RFP fit to a physical single-section pole–residue
/// model, checking it against B/A on the lines (and refitting the residues
/// by LS on the same poles if partial fractions lost accuracy).
fn rfp_to_model(
    prep: &Prepared,
    j: usize,
    f: &rfp::RfpFit,
    direct: bool,
) -> Result<PoleResidueModel, FitError> {
    /// B/A and its partial fractions must agree this well (relative, worst
    /// line); beyond it the residues are recomputed.
    const PF_TOL: f64 = 1e-8;
    let poly = RationalPolynomial {
        s_scale: 1.0,
        b: f.b.clone(),
        a: f.a.clone(),
    };
    let pr = poly.to_pole_residue();
    let ba = f.eval_all(&prep.s);
    let mut poles = match &pr {
        Ok(m) => Poles {
            real: m.real_poles.clone(),
            pairs: m.pair_poles.iter().map(|p| C64::new(p[0], p[1])).collect(),
        },
        Err(_) => {
            Poles::from_eigenvalues(&polynomial::monic_roots(&f.a).ok_or(FitError::Numerical {
                stage: "roots of the RFP denominator",
            })?)
        }
    };
    let before = poles.clone();
    poles.stabilise(prep.margin);
    let mut coef = match (&pr, before == poles) {
        (Ok(m), true) => {
            let s = &m.sections[0];
            let mut c = s.real.clone();
            for r in &s.pairs {
                c.extend_from_slice(r);
            }
            Some((c, s.direct))
        }
        _ => None,
    };
    if let Some(c) = &coef {
        let g = vector_fit::eval_norm(prep, &poles, c);
        let worst = g
            .iter()
            .zip(&ba)
            .map(|(x, y)| (x - y).norm() / y.norm().max(1e-300))
            .fold(0.0, f64::max);
        if worst.is_nan() || worst > PF_TOL {
            coef = None;
        }
    }
    let (c, d) = match coef {
        Some(c) => c,
        None => vector_fit::residues(prep, j, &poles, direct)?,
    };
    Ok(physical_model(prep, &poles, &[(c, d)]))
}

/// Maps `f` over 0..n, on rayon's global thread pool natively (the one the
/// rest of the crate runs on, so a fit called from parallel work shares its
/// threads rather than starting more) and sequentially on wasm32. Results keep their order
/// and do not depend on the number of threads: each item is computed alone.
/// Every item is computed, and a panic in `f` reaches the caller; callers
/// collect the `Result`s themselves, so the error returned is the first by
/// index (rayon's own `collect` into a `Result` would stop at whichever
/// error it meets first).
fn par_map<T, F>(n: usize, f: F) -> Vec<T>
where
    T: Send,
    F: Fn(usize) -> T + Sync,
{
    #[cfg(not(target_arch = "wasm32"))]
    {
        use rayon::prelude::*;
        (0..n).into_par_iter().map(&f).collect()
    }
    #[cfg(target_arch = "wasm32")]
    {
        (0..n).map(f).collect()
    }
}

/// The GA's first objective of a fit `g` (normalised values) of section j.
fn ga_error(prep: &Prepared, j: usize, g: &[C64], how: &GaErrorObjective) -> f64 {
    match how {
        GaErrorObjective::RelativeRms => metrics::rms_relative(prep, j, g),
        GaErrorObjective::MaxMagnitudeDb { from_hz } => metrics::max_mag_db(prep, j, g, *from_hz),
    }
}

/// Whether the fit has a pole pair p̃ = σ + iω whose half-power half
/// bandwidth |σ| is below a tenth of the spacing Δ of the lines around ω
/// (the nearest end gap beyond the first or last line): its peak or notch
/// can then hide between two lines, up to ~14 dB (1/√(1 + (Δ/2σ)²)) from
/// what the lines show, where the fit error is not seen. Such poles come
/// from near pole–zero cancellations where the GA has dropped lines (on
/// correa2012-table1: a 4.7 Hz pair with ζ = 0.011, |σ| ≈ Δ/14, and an
/// 8 dB notch between two lines). The factor is loose on purpose: real
/// modes sampled coarsely (the pinned–pinned one on log-spaced lines,
/// |σ| ≈ Δ/4) must stay feasible. Unknown roots count as unresolved.
fn has_unresolved_pole(prep: &Prepared, f: &rfp::RfpFit) -> bool {
    /// |σ| below this fraction of the local line spacing is unresolved.
    const UNRESOLVED_FRACTION: f64 = 0.1;
    let Some(roots) = polynomial::monic_roots(&f.a) else {
        return true;
    };
    let w: Vec<f64> = prep.s.iter().map(|z| z.im).collect();
    if w.len() < 2 {
        return false;
    }
    roots.iter().filter(|z| z.im > 0.0).any(|z| {
        let k = w.partition_point(|&x| x <= z.im).clamp(1, w.len() - 1);
        let gap = w[k] - w[k - 1];
        z.re.abs() < UNRESOLVED_FRACTION * gap
    })
}

/// One section fitted by the paper's method at one order.
struct RfpSection {
    model: PoleResidueModel,
    ga: GaSummary,
    status: FitStatus,
    iterations: usize,
    /// Normalised model values at the lines.
    g: Vec<C64>,
}

/// The paper's method on section j at a given order: NSGA-II over binary
/// line weights, each evaluated by the RFP fit; the pick's fit is kept.
fn rfp_ga_section(
    prep: &Prepared,
    j: usize,
    ro: &RfpGaOptions,
    set: &rfp::RfpSettings,
) -> Result<RfpSection, FitError> {
    let k = prep.lines();
    let cfg = nsga2::GaConfig {
        population: ro.population,
        generations: ro.generations,
        crossover_probability: ro.crossover_probability,
        mutation_bits: ro.mutation_bits,
        seed: ro.seed.wrapping_add(j as u64),
    };
    let masked = |g: &[bool]| -> Vec<f64> {
        prep.w[j]
            .iter()
            .zip(g)
            .enumerate()
            .map(|(kk, (w, &b))| {
                // The static line is always kept (it is constrained anyway).
                if b || (kk == 0 && prep.has_dc()) {
                    *w
                } else {
                    0.0
                }
            })
            .collect()
    };
    let objective = |g: &[bool]| -> [f64; 2] {
        match rfp::fit_section(prep, j, &masked(g), set) {
            Some(f) if ro.reject_unresolved_poles && has_unresolved_pole(prep, &f) => {
                [f64::INFINITY, f64::INFINITY]
            }
            Some(f) => [
                ga_error(prep, j, &f.eval_all(&prep.s), &ro.error_objective),
                f.coefficient_norm(),
            ],
            None => [f64::INFINITY, f64::INFINITY],
        }
    };
    let all_ones = vec![true; k];
    let (front, evaluations) = nsga2::run(k, &cfg, std::slice::from_ref(&all_ones), objective);
    let objs: Vec<[f64; 2]> = front.iter().map(|m| m.objectives).collect();
    let chosen = pick(&objs, &ro.pick);
    let genome = front
        .get(chosen)
        .map(|m| m.genome.clone())
        .unwrap_or(all_ones);
    let f = rfp::fit_section(prep, j, &masked(&genome), set).ok_or(FitError::Numerical {
        stage: "RFP fit of the chosen weights",
    })?;
    let model = rfp_to_model(prep, j, &f, set.direct)?;
    let g = f.eval_all(&prep.s);
    Ok(RfpSection {
        model,
        ga: GaSummary {
            front: front
                .iter()
                .map(|m| ParetoPoint {
                    error: m.objectives[0],
                    coefficient_norm: m.objectives[1],
                    lines_selected: m.genome.iter().filter(|&&b| b).count(),
                })
                .collect(),
            chosen,
            evaluations,
            weights: genome,
        },
        status: f.status,
        iterations: f.iterations,
        g,
    })
}

fn fit_rfp(prep: &Prepared, opts: &FitOptions, ro: &RfpGaOptions) -> Result<FitReport, FitError> {
    check_rfp_options(ro)?;
    let direct = opts.direct_term;
    let settings = |n| rfp::RfpSettings {
        order: n,
        direct,
        sk_iterations: ro.sk_iterations,
        gn_iterations: ro.gauss_newton_iterations,
        gn_tolerance: ro.gauss_newton_tolerance,
        stability_restarts: ro.stability_restarts,
    };
    // The whole method (GA included) at order n, sections in parallel.
    let at_order = |n: usize| -> Result<Vec<RfpSection>, FitError> {
        let set = settings(n);
        par_map(prep.sections(), |j| rfp_ga_section(prep, j, ro, &set))
            .into_iter()
            .collect()
    };
    // Order: each order tried is the full method's fit (the plain fit with
    // all weights 1 says little about what the GA reaches); the chosen
    // order's fit is kept, not recomputed.
    let from_hz = order_from_hz(&opts.order);
    let mut tried: Vec<(usize, Vec<RfpSection>)> = Vec::new();
    let (order, trials) = choose_order(prep, &opts.order, direct, |n| {
        let secs = at_order(n)?;
        let mut worst = (0.0_f64, 0.0_f64);
        for (j, s) in secs.iter().enumerate() {
            worst.0 = worst.0.max(metrics::max_mag_db(prep, j, &s.g, from_hz));
            worst.1 = worst.1.max(metrics::rms_relative(prep, j, &s.g));
        }
        tried.push((n, secs));
        Ok(worst)
    })?;
    let secs = match tried.into_iter().find(|(n, _)| *n == order) {
        Some((_, secs)) => secs,
        None => at_order(order)?,
    };
    let mut models = Vec::with_capacity(prep.sections());
    let mut ga = Vec::with_capacity(prep.sections());
    let mut status = FitStatus::Converged;
    let mut iterations = 0;
    for s in secs {
        if s.status == FitStatus::IterationLimit {
            status = FitStatus::IterationLimit;
        }
        iterations = iterations.max(s.iterations);
        models.push(s.model);
        ga.push(s.ga);
    }
    let model = BayModel::PerSection(models);
    let sections = section_report(prep, |j, w| model.eval(j, w))?;
    Ok(FitReport {
        method: MethodKind::RfpGa,
        model,
        order,
        order_trials: trials,
        status,
        iterations,
        omega_ref_rad_s: prep.omega_ref,
        alpha_ref_m_per_n: prep.alpha_ref,
        freqs_hz: prep.freqs_hz.clone(),
        sections,
        ga,
        notes: dc_notes(prep),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A pole pair narrower than half the local line spacing is flagged; a
    /// well-damped one, or one as narrow but on a fine enough grid, is not.
    #[test]
    fn unresolved_poles_are_found() {
        // Lines every 10 Hz to 1000 Hz: spacing 0.01 in s̃ = s/ω_ref.
        let freqs_hz: Vec<f64> = (0..=100).map(|i| 10.0 * i as f64).collect();
        let problem = FitProblem {
            freqs_hz,
            responses: vec![vec![C64::new(1.0, 0.0); 101]],
            weights: None,
        };
        let prep = data::prepare(&problem, None, None).unwrap();
        let fit_with = |re: f64, im: f64| rfp::RfpFit {
            a: polynomial::poly_from_roots(&[C64::new(re, im), C64::new(re, -im)]),
            b: vec![1.0],
            status: FitStatus::Converged,
            iterations: 0,
        };
        // |σ| = 0.0005 < 0.001: a peak 0.1 % of ω_ref wide between lines 1 %
        // apart; |σ| = 0.003 is resolved enough.
        assert!(has_unresolved_pole(&prep, &fit_with(-0.0005, 0.305)));
        assert!(!has_unresolved_pole(&prep, &fit_with(-0.003, 0.305)));
        // Beyond the last line the last gap applies.
        assert!(has_unresolved_pole(&prep, &fit_with(-0.0005, 1.5)));
        // Real poles never are.
        let real = rfp::RfpFit {
            a: polynomial::poly_from_roots(&[C64::new(-1e-6, 0.0)]),
            ..fit_with(-0.1, 0.3)
        };
        assert!(!has_unresolved_pole(&prep, &real));
    }
}

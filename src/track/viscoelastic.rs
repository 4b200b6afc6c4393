//! Causal (viscoelastic) damping: the generalized Maxwell model, and its fit
//! to a hysteretic loss factor, so that a track of pads and ballast with
//! k* = k(1 + iη) gets a causal equivalent that the time-domain FE
//! reference ([`crate::reference`]) can integrate exactly.
//!
//! **The model.** A static spring g_∞·k in parallel with N Maxwell branches,
//! each a spring g_j·k in series with a dashpot of relaxation time τ_j
//! (dashpot c_j = g_j k τ_j). Its complex stiffness (e^{iωt}) is
//!
//! k*(ω) = k · m(ω),  m(ω) = g_∞ + Σ_j g_j · iωτ_j / (1 + iωτ_j),
//!
//! with k the nominal stiffness of the [`super::Spring`] (or E of the rail,
//! scaling E and G alike). With g_∞ > 0 and g_j ≥ 0 it is passive (Im m ≥ 0)
//! and causal: its relaxation function is k[g_∞ + Σ g_j e^{−t/τ_j}], t ≥ 0.
//! At ω = 0 it has the static stiffness g_∞ k and no loss; as ω → ∞ it
//! stiffens to (g_∞ + Σ g_j) k, again without loss.
//!
//! **Why a hysteretic spring has no exact causal equivalent.** A loss factor
//! η constant over all frequencies violates the Kramers–Kronig relations: a
//! causal stiffness with Im k = ηk over a band [ω₁, ω₂] must stiffen across
//! it, Re k(ω) ≈ Re k(ω₁) + (2ηk/π) ln(ω/ω₁). Over 5 Hz – 2.5 kHz that is a
//! rise of 3.96 ηk (η = 1: four times the nominal stiffness). A causal
//! equivalent of k(1 + iη) is therefore a compromise over the band, and the
//! larger η, the larger the unavoidable mismatch in Re k and in η
//! ([`MaxwellFit`] states it).
//!
//! **The fit** ([`GeneralizedMaxwell::fit_loss_factor`]), deterministic:
//! relaxation frequencies 1/(2πτ_j) log-spaced at `branches_per_decade` from
//! f_lo/2^`extend_octaves` to f_hi·2^`extend_octaves`; the weights
//! (g_∞, g_1 … g_N) ≥ 0 by non-negative linear least squares
//! (Lawson & Hanson 1974) on Re and Im of m(ω) − (1 + iη), relative to
//! |1 + iη|, on `grid_points` log-spaced frequencies over [f_lo, f_hi]
//! (equal weight per decade); g_∞ is kept ≥ `min_relaxed` so that the static
//! track stays supported.
//!
//! **A track's causal equivalent** ([`causal_equivalent`]). The rail sees
//! each support only through its dynamic stiffness
//! K_s(ω) = k_p* q/(k_p* + q), q = k_b* − m_s ω² ([`Track::support_stiffness`]),
//! so what matters is how closely the equivalent's receptance, through K_s,
//! matches the hysteretic one, not each spring's m(ω). Three methods
//! ([`CausalMethod`]): each spring's m(ω) fitted to 1 + iη alike at every
//! frequency; the same with each spring's residual weighted by the
//! sensitivity |∂ln K_s/∂ln k| (the linearised share of that spring in the
//! error of K_s); or (the default) pad and ballast fitted jointly to K_s
//! itself, min Σ w² |K_s/K_s^h − 1|² over the log grid with
//! w = |∂ln α/∂ln K_s| of the hysteretic periodic receptance α (so that the
//! sum is, to first order, Σ |δα/α|²), by Gauss–Newton steps each solved as
//! a non-negative least-squares problem in all weights, halved while they do
//! not lower the sum, started from the sensitivity-weighted fits. The rail's
//! loss factor is always fitted alike at every frequency.
//!
//! Measured on `correa2012-table1` (η = 0.02, 0.29, 1.0; default options,
//! `tests/hysteretic_equivalent.rs`): the equivalent's point receptance is
//! within a few dB of the hysteretic one over 5 Hz – 2.5 kHz, closest above
//! ~50 Hz, and departs below ~20 Hz, where a causal support must lose its
//! damping and soften towards its static stiffness.
//!
//! **Time domain** (used by the reference). For a branch with displacement
//! (or strain) u across it, the branch spring's share z_j obeys
//! ż_j + z_j/τ_j = g_j u̇, the branch force being k z_j. The trapezoidal rule
//! (which is what Newmark's average-acceleration method applies to a
//! massless internal DOF between spring and dashpot) gives
//!
//! z_j' = ρ_j z_j + κ_j (u' − u),  κ_j = g_j/(1 + Δt/(2τ_j)),
//! ρ_j = (1 − Δt/(2τ_j))/(1 + Δt/(2τ_j)),
//!
//! so each branch adds κ_j k to the effective stiffness and the history
//! k(ρ_j z_j − κ_j u) to the load; the discrete stiffness is m(ω) with
//! iω replaced by (2/Δt)(1 − e^{−iωΔt})/(1 + e^{−iωΔt}), accurate to
//! (ωΔt)²/12 as Newmark's own period error.

use super::{RailDamping, SpringDamping, Track, TrackError, spring_complex};
use crate::C64;
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// One Maxwell branch: a spring of weight g (fraction of the nominal
/// stiffness) in series with a dashpot, relaxation time τ = c/(g k).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaxwellBranch {
    /// Weight g_j of the branch spring, a fraction of the nominal stiffness
    /// (-), ≥ 0.
    pub weight: f64,
    /// Relaxation time τ_j = c_j / (g_j k), s, > 0.
    pub relaxation_time_s: f64,
}

/// A generalized Maxwell (Prony series) modulus factor:
/// m(ω) = g_∞ + Σ_j g_j iωτ_j/(1 + iωτ_j) (module docs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeneralizedMaxwell {
    /// g_∞: the static (fully relaxed) stiffness as a fraction of the
    /// nominal one (-), > 0.
    pub relaxed_weight: f64,
    /// The Maxwell branches.
    pub branches: Vec<MaxwellBranch>,
}

/// Options of [`GeneralizedMaxwell::fit_loss_factor`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MaxwellFitOptions {
    /// Lowest frequency of the matched band, Hz.
    pub f_lo_hz: f64,
    /// Highest frequency of the matched band, Hz.
    pub f_hi_hz: f64,
    /// Relaxation frequencies per decade.
    pub branches_per_decade: f64,
    /// Relaxation frequencies reach this many octaves beyond each band edge.
    pub extend_octaves: f64,
    /// Log-spaced frequencies of the least-squares grid.
    pub grid_points: usize,
    /// Lower bound of g_∞ (-), in (0, 1): the static stiffness stays at
    /// least this fraction of the nominal one. Without it the fit lets the
    /// static stiffness fall to whatever the band leaves unconstrained
    /// (constant η down to f_lo needs a support that creeps below it).
    pub min_relaxed: f64,
}

impl Default for MaxwellFitOptions {
    /// The band of the fits, 5 Hz – 2.5 kHz; 4 relaxation frequencies per
    /// decade from one octave below to one above it (14 candidates, 2.5 Hz
    /// – 5 kHz, of which the non-negative fit keeps a few); 400 grid
    /// points; g_∞ ≥ 0.3 (a dynamic-to-static stiffness ratio of at most
    /// ~3.3; with 0.01 instead, the flat's FE peak on `correa2012-table1`
    /// moves by 0.1 %).
    fn default() -> Self {
        MaxwellFitOptions {
            f_lo_hz: 5.0,
            f_hi_hz: 2500.0,
            branches_per_decade: 4.0,
            extend_octaves: 1.0,
            grid_points: 400,
            min_relaxed: 0.3,
        }
    }
}

/// How closely a fitted m(ω) matches the constant 1 + iη over the band.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MaxwellFit {
    /// The target loss factor η.
    pub loss_factor: f64,
    /// Largest |(|m| − |1 + iη|)| / |1 + iη| over the grid (-).
    pub max_magnitude_error: f64,
    /// Frequency of that largest magnitude error, Hz.
    pub max_magnitude_error_hz: f64,
    /// Largest |Im m / Re m − η| over the grid (-), absolute.
    pub max_loss_factor_error: f64,
    /// Frequency of that largest loss-factor error, Hz.
    pub max_loss_factor_error_hz: f64,
    /// RMS of |m − (1 + iη)| / |1 + iη| over the grid (-).
    pub rms_error: f64,
    /// m(0) = g_∞: the static stiffness over the nominal one.
    pub static_ratio: f64,
    /// m(∞) = g_∞ + Σ g_j: the instantaneous stiffness over the nominal one.
    pub instantaneous_ratio: f64,
}

impl GeneralizedMaxwell {
    /// m(ω) (module docs), ω in rad/s.
    pub fn factor(&self, omega: f64) -> C64 {
        self.factor_scaled(omega, 1.0, 1.0)
    }

    /// m(ω) with the relaxed weight scaled by `relaxed_scale` and every
    /// branch weight by `branch_scale`: g_∞ s_r + s_b Σ_j g_j iωτ_j/(1 + iωτ_j)
    /// (a local support's deviation, [`super::SpringScale`]). With both 1 it
    /// is [`GeneralizedMaxwell::factor`], bit for bit.
    pub fn factor_scaled(&self, omega: f64, relaxed_scale: f64, branch_scale: f64) -> C64 {
        let mut m = C64::new(self.relaxed_weight * relaxed_scale, 0.0);
        for b in &self.branches {
            let s = C64::new(0.0, omega * b.relaxation_time_s);
            m += b.weight * branch_scale * s / (1.0 + s);
        }
        m
    }

    /// m(∞) = g_∞ + Σ g_j.
    pub fn instantaneous_weight(&self) -> f64 {
        self.relaxed_weight + self.branches.iter().map(|b| b.weight).sum::<f64>()
    }

    /// Checks g_∞ > 0, every g_j ≥ 0 and τ_j > 0, all finite; `field`
    /// names the damping in the error.
    pub fn validate(&self, field: &str) -> Result<(), TrackError> {
        let g = self.relaxed_weight;
        if !(g.is_finite() && g > 0.0) {
            return Err(TrackError::NotPositive {
                field: format!("{field}.relaxed_weight"),
                value: g,
            });
        }
        for (i, b) in self.branches.iter().enumerate() {
            if !(b.weight.is_finite() && b.weight >= 0.0) {
                return Err(TrackError::Negative {
                    field: format!("{field}.branches[{i}].weight"),
                    value: b.weight,
                });
            }
            if !(b.relaxation_time_s.is_finite() && b.relaxation_time_s > 0.0) {
                return Err(TrackError::NotPositive {
                    field: format!("{field}.branches[{i}].relaxation_time_s"),
                    value: b.relaxation_time_s,
                });
            }
        }
        Ok(())
    }

    /// The branch recursion coefficients (κ_j, ρ_j) for a time step Δt
    /// (module docs).
    pub fn recursion(&self, dt: f64) -> Vec<(f64, f64)> {
        self.branches
            .iter()
            .map(|b| {
                let h = dt / (2.0 * b.relaxation_time_s);
                (b.weight / (1.0 + h), (1.0 - h) / (1.0 + h))
            })
            .collect()
    }

    /// Fits m(ω) to the constant 1 + iη over [f_lo, f_hi] (module docs),
    /// every grid frequency weighted alike, and states how well it matches.
    pub fn fit_loss_factor(
        eta: f64,
        options: &MaxwellFitOptions,
    ) -> Result<(GeneralizedMaxwell, MaxwellFit), TrackError> {
        Self::fit_loss_factor_weighted(eta, options, |_| 1.0)
    }

    /// [`GeneralizedMaxwell::fit_loss_factor`] with the residual at
    /// frequency f (Hz) multiplied by `weight(f)` ≥ 0. The statistics of the
    /// returned [`MaxwellFit`] are unweighted, over the whole band.
    pub fn fit_loss_factor_weighted(
        eta: f64,
        options: &MaxwellFitOptions,
        weight: impl Fn(f64) -> f64,
    ) -> Result<(GeneralizedMaxwell, MaxwellFit), TrackError> {
        if !(eta.is_finite() && eta >= 0.0) {
            return Err(TrackError::Negative {
                field: "loss_factor".into(),
                value: eta,
            });
        }
        let basis = Basis::new(options)?;
        if eta == 0.0 {
            // Nothing to fit: the undamped spring.
            let m = GeneralizedMaxwell {
                relaxed_weight: 1.0,
                branches: Vec::new(),
            };
            let report = m.report(eta, &basis.grid_hz);
            return Ok((m, report));
        }
        // Rows: Re and Im of m(ω) − (1 + iη), relative to |1 + iη|.
        let target = C64::new(1.0, eta);
        let scale = 1.0 / target.norm();
        let n = basis.len();
        let mut a = DMatrix::<f64>::zeros(2 * basis.grid_hz.len(), n);
        let mut b = DVector::<f64>::zeros(2 * basis.grid_hz.len());
        for (k, &f) in basis.grid_hz.iter().enumerate() {
            let wt = checked_weight(&weight, f)? * scale;
            for (j, phi) in basis.at(f).iter().enumerate() {
                a[(2 * k, j)] = phi.re * wt;
                a[(2 * k + 1, j)] = phi.im * wt;
            }
            b[2 * k] = target.re * wt;
            b[2 * k + 1] = target.im * wt;
        }
        let lower = basis.lower_bounds(options.min_relaxed);
        let x = nnls_bounded(&a, &b, &lower).ok_or_else(|| not_converged(eta))?;
        let m = basis.model(&x);
        let report = m.report(eta, &basis.grid_hz);
        Ok((m, report))
    }

    /// The match statistics against 1 + iη on `grid_hz`.
    pub fn report(&self, eta: f64, grid_hz: &[f64]) -> MaxwellFit {
        let target = C64::new(1.0, eta);
        let tn = target.norm();
        let mut r = MaxwellFit {
            loss_factor: eta,
            max_magnitude_error: 0.0,
            max_magnitude_error_hz: grid_hz.first().copied().unwrap_or(0.0),
            max_loss_factor_error: 0.0,
            max_loss_factor_error_hz: grid_hz.first().copied().unwrap_or(0.0),
            rms_error: 0.0,
            static_ratio: self.relaxed_weight,
            instantaneous_ratio: self.instantaneous_weight(),
        };
        let mut ss = 0.0;
        for &f in grid_hz {
            let m = self.factor(2.0 * PI * f);
            let em = (m.norm() - tn).abs() / tn;
            if em > r.max_magnitude_error {
                r.max_magnitude_error = em;
                r.max_magnitude_error_hz = f;
            }
            let ee = (m.im / m.re - eta).abs();
            if ee > r.max_loss_factor_error {
                r.max_loss_factor_error = ee;
                r.max_loss_factor_error_hz = f;
            }
            ss += ((m - target).norm() / tn).powi(2);
        }
        r.rms_error = (ss / grid_hz.len().max(1) as f64).sqrt();
        r
    }
}

/// The candidate relaxation times and the least-squares grid of a fit.
struct Basis {
    taus: Vec<f64>,
    grid_hz: Vec<f64>,
}

impl Basis {
    /// Checks the options and lays out τ_j and the grid (module docs).
    fn new(o: &MaxwellFitOptions) -> Result<Basis, TrackError> {
        for (field, v) in [
            ("maxwell.f_lo_hz", o.f_lo_hz),
            ("maxwell.branches_per_decade", o.branches_per_decade),
            ("maxwell.min_relaxed", o.min_relaxed),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(TrackError::NotPositive {
                    field: field.into(),
                    value: v,
                });
            }
        }
        if !(o.f_hi_hz.is_finite() && o.f_hi_hz > o.f_lo_hz) {
            return Err(TrackError::OutOfRange {
                field: "maxwell.f_hi_hz".into(),
                value: o.f_hi_hz,
                expected: format!("a finite frequency above f_lo_hz = {} Hz", o.f_lo_hz),
            });
        }
        if !(o.extend_octaves.is_finite() && o.extend_octaves >= 0.0) {
            return Err(TrackError::Negative {
                field: "maxwell.extend_octaves".into(),
                value: o.extend_octaves,
            });
        }
        if o.min_relaxed >= 1.0 {
            return Err(TrackError::OutOfRange {
                field: "maxwell.min_relaxed".into(),
                value: o.min_relaxed,
                expected: "a fraction below 1".into(),
            });
        }
        super::at_least_two("maxwell.grid_points", o.grid_points)?;
        let ext = 2f64.powf(o.extend_octaves);
        let (r_lo, r_hi) = (o.f_lo_hz / ext, o.f_hi_hz * ext);
        let decades = (r_hi / r_lo).log10();
        let n = ((decades * o.branches_per_decade).round() as usize).max(1) + 1;
        Ok(Basis {
            taus: log_grid(r_lo, r_hi, n)
                .iter()
                .map(|f| 1.0 / (2.0 * PI * f))
                .collect(),
            grid_hz: log_grid(o.f_lo_hz, o.f_hi_hz, o.grid_points),
        })
    }

    /// Unknowns: g_∞, then one weight per candidate τ_j.
    fn len(&self) -> usize {
        self.taus.len() + 1
    }

    /// The basis functions at f (Hz): 1, then iωτ_j/(1 + iωτ_j).
    fn at(&self, f: f64) -> Vec<C64> {
        let w = 2.0 * PI * f;
        std::iter::once(C64::new(1.0, 0.0))
            .chain(self.taus.iter().map(|&tau| {
                let s = C64::new(0.0, w * tau);
                s / (1.0 + s)
            }))
            .collect()
    }

    /// Lower bounds: g_∞ ≥ `min_relaxed`, g_j ≥ 0.
    fn lower_bounds(&self, min_relaxed: f64) -> Vec<f64> {
        let mut l = vec![0.0; self.len()];
        l[0] = min_relaxed;
        l
    }

    /// The model of weights x (branches of zero weight dropped).
    fn model(&self, x: &[f64]) -> GeneralizedMaxwell {
        GeneralizedMaxwell {
            relaxed_weight: x[0],
            branches: self
                .taus
                .iter()
                .zip(&x[1..])
                .filter(|(_, g)| **g > 0.0)
                .map(|(&tau, &g)| MaxwellBranch {
                    weight: g,
                    relaxation_time_s: tau,
                })
                .collect(),
        }
    }

    /// m(ω) of weights x at f (Hz).
    fn eval(&self, x: &[f64], f: f64) -> C64 {
        self.at(f).iter().zip(x).map(|(p, g)| p * *g).sum()
    }
}

fn checked_weight(weight: &impl Fn(f64) -> f64, f: f64) -> Result<f64, TrackError> {
    let w = weight(f);
    if w.is_finite() && w >= 0.0 {
        Ok(w)
    } else {
        Err(TrackError::Negative {
            field: format!("maxwell weight at {f} Hz"),
            value: w,
        })
    }
}

fn not_converged(eta: f64) -> TrackError {
    TrackError::Unsupported(format!(
        "the generalized Maxwell fit of loss factor {eta} did not converge"
    ))
}

/// How the springs of [`causal_equivalent`] are fitted (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CausalMethod {
    /// Each spring's m(ω) fitted to 1 + iη, every grid frequency alike
    /// (equal weight per decade).
    Uniform,
    /// The pad's and the ballast's residuals weighted by the sensitivity of
    /// the support stiffness to each, |∂ln K_s/∂ln k|, evaluated on the
    /// hysteretic track: ∂ln K_s/∂ln k_p = q/(k_p* + q), ∂ln K_s/∂ln k_b =
    /// k_p* k_b*/((k_p* + q) q). The ballast then counts below the
    /// pad–sleeper resonance and little above it (∝ f⁻⁴), the pad most
    /// above it.
    SupportSensitivity,
    /// Pad and ballast fitted jointly to the hysteretic track's support
    /// stiffness K_s(ω), min Σ |K_s/K_s^h − 1|² over the grid (Gauss–Newton
    /// with non-negative least squares, from the
    /// [`CausalMethod::SupportSensitivity`] fits). What the rail sees is
    /// matched directly.
    SupportStiffness,
}

/// Options of [`causal_equivalent`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CausalOptions {
    /// Band, branches and grid of every fit.
    pub maxwell: MaxwellFitOptions,
    /// How the pad and the ballast are fitted.
    pub method: CausalMethod,
}

impl Default for CausalOptions {
    /// The default [`MaxwellFitOptions`] (5 Hz – 2.5 kHz) with
    /// [`CausalMethod::SupportStiffness`].
    fn default() -> Self {
        CausalOptions {
            maxwell: MaxwellFitOptions::default(),
            method: CausalMethod::SupportStiffness,
        }
    }
}

/// How closely the equivalent's support stiffness K_s matches the
/// hysteretic one over the grid (log-spaced over the band).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SupportMatch {
    /// Largest |20 log10(|K_s|/|K_s^h|)|, dB.
    pub max_magnitude_db: f64,
    /// Its frequency, Hz.
    pub max_magnitude_db_hz: f64,
    /// Largest |arg(K_s/K_s^h)|, degrees.
    pub max_phase_deg: f64,
    /// Its frequency, Hz.
    pub max_phase_deg_hz: f64,
    /// RMS of |K_s/K_s^h − 1| (-).
    pub rms_error: f64,
}

/// A hysteretic track's causal equivalent ([`causal_equivalent`]), with how
/// well each replaced loss factor and the support stiffness are matched.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CausalEquivalent {
    /// The causal track.
    pub track: Track,
    /// The rail's m(ω) against 1 + iη, if its damping was a loss factor.
    pub rail: Option<MaxwellFit>,
    /// The pad's m(ω) against 1 + iη, if its damping was a loss factor.
    pub pad: Option<MaxwellFit>,
    /// The ballast's m(ω) against 1 + iη, if its damping was a loss factor.
    pub ballast: Option<MaxwellFit>,
    /// The support stiffness against the hysteretic track's.
    pub support: SupportMatch,
}

/// The causal equivalent of `track` (module docs): every loss-factor
/// damping replaced by a generalized Maxwell model, viscous terms kept,
/// nominal stiffnesses unchanged; id suffixed `-causal` and the method
/// appended to `source`.
pub fn causal_equivalent(
    track: &Track,
    options: &CausalOptions,
) -> Result<CausalEquivalent, TrackError> {
    track.validate()?;
    let o = &options.maxwell;
    let basis = Basis::new(o)?;
    let mut out = track.clone();
    let mut rail = None;
    if let RailDamping::LossFactor(eta) = track.rail.damping {
        let (m, r) = GeneralizedMaxwell::fit_loss_factor(eta, o)?;
        out.rail.damping = RailDamping::GeneralizedMaxwell(m);
        rail = Some(r);
    }
    let eta_of = |d: &SpringDamping| match d {
        SpringDamping::LossFactor(eta) => Some(*eta),
        _ => None,
    };
    let (eta_p, eta_b) = (eta_of(&track.pad.damping), eta_of(&track.ballast.damping));
    // Sensitivities |∂ln K_s/∂ln k| of the hysteretic supports.
    let sensitivity = |f: f64| {
        let w = 2.0 * PI * f;
        let kp = spring_complex(&track.pad, w);
        let kb = spring_complex(&track.ballast, w);
        let q = kb - track.sleeper_mass_kg * w * w;
        ((q / (kp + q)).norm(), (kp * kb / ((kp + q) * q)).norm())
    };
    let fit = |eta: f64, which: usize| {
        GeneralizedMaxwell::fit_loss_factor_weighted(eta, o, |f| match options.method {
            CausalMethod::Uniform => 1.0,
            _ if which == 0 => sensitivity(f).0,
            _ => sensitivity(f).1,
        })
    };
    let mut pad = None;
    if let Some(eta) = eta_p {
        let (m, r) = fit(eta, 0)?;
        out.pad.damping = SpringDamping::GeneralizedMaxwell(m);
        pad = Some(r);
    }
    let mut ballast = None;
    if let Some(eta) = eta_b {
        let (m, r) = fit(eta, 1)?;
        out.ballast.damping = SpringDamping::GeneralizedMaxwell(m);
        ballast = Some(r);
    }
    if options.method == CausalMethod::SupportStiffness && (eta_p.is_some() || eta_b.is_some()) {
        let weights = receptance_sensitivity(track, &basis.grid_hz)?;
        fit_support_stiffness(track, &mut out, &basis, &weights, o.min_relaxed)?;
        let grid = &basis.grid_hz;
        if let (Some(eta), SpringDamping::GeneralizedMaxwell(m)) = (eta_p, &out.pad.damping) {
            pad = Some(m.report(eta, grid));
        }
        if let (Some(eta), SpringDamping::GeneralizedMaxwell(m)) = (eta_b, &out.ballast.damping) {
            ballast = Some(m.report(eta, grid));
        }
    }
    out.id = format!("{}-causal", track.id);
    out.name = format!("{} (causal equivalent)", track.name);
    out.source = format!(
        "{} Causal equivalent: each loss factor replaced by a generalized Maxwell model over \
         {}-{} Hz ({} relaxation frequencies per decade, {} octave(s) beyond the band, \
         {} log-spaced lines, static weight >= {}), {}.",
        track.source,
        o.f_lo_hz,
        o.f_hi_hz,
        o.branches_per_decade,
        o.extend_octaves,
        o.grid_points,
        o.min_relaxed,
        match options.method {
            CausalMethod::Uniform => "each fitted to 1 + i*eta alike at every line",
            CausalMethod::SupportSensitivity =>
                "each fitted to 1 + i*eta, pad and ballast weighted by the support stiffness's \
                 sensitivity to them",
            CausalMethod::SupportStiffness =>
                "pad and ballast fitted jointly to the hysteretic support stiffness",
        }
    );
    out.validate()?;
    let support = support_match(track, &out, &basis.grid_hz);
    Ok(CausalEquivalent {
        track: out,
        rail,
        pad,
        ballast,
        support,
    })
}

/// K_s of `causal` against K_s of `hysteretic` on `grid_hz`.
pub fn support_match(hysteretic: &Track, causal: &Track, grid_hz: &[f64]) -> SupportMatch {
    let mut m = SupportMatch {
        max_magnitude_db: 0.0,
        max_magnitude_db_hz: grid_hz.first().copied().unwrap_or(0.0),
        max_phase_deg: 0.0,
        max_phase_deg_hz: grid_hz.first().copied().unwrap_or(0.0),
        rms_error: 0.0,
    };
    let mut ss = 0.0;
    for &f in grid_hz {
        let w = 2.0 * PI * f;
        let r = causal.support_stiffness(w) / hysteretic.support_stiffness(w);
        let db = (20.0 * r.norm().log10()).abs();
        if db > m.max_magnitude_db {
            m.max_magnitude_db = db;
            m.max_magnitude_db_hz = f;
        }
        let ph = r.arg().to_degrees().abs();
        if ph > m.max_phase_deg {
            m.max_phase_deg = ph;
            m.max_phase_deg_hz = f;
        }
        ss += (r - 1.0).norm_sqr();
    }
    m.rms_error = (ss / grid_hz.len().max(1) as f64).sqrt();
    m
}

/// |∂ln α/∂ln K_s| of the hysteretic track at each frequency of `grid_hz`,
/// averaged over the sleeper (x = 0) and midspan (x = L/2), α the periodic
/// receptance: K_s = k_p q/(k_p + q) is homogeneous of degree 1 in (k_p,
/// k_b, m_s), so scaling all three by 1 ± ε scales K_s by exactly 1 ± ε, and
/// the central difference (ε = 1e-4) gives the derivative.
fn receptance_sensitivity(track: &Track, grid_hz: &[f64]) -> Result<Vec<f64>, TrackError> {
    let eps = 1e-4;
    let scaled = |s: f64| {
        let mut t = track.clone();
        t.pad.stiffness_n_per_m *= s;
        t.ballast.stiffness_n_per_m *= s;
        t.sleeper_mass_kg *= s;
        if let SpringDamping::ViscousNSPerM(c) = &mut t.pad.damping {
            *c *= s;
        }
        if let SpringDamping::ViscousNSPerM(c) = &mut t.ballast.damping {
            *c *= s;
        }
        super::receptance::periodic(&super::receptance::ReceptanceProblem {
            track: t,
            positions_m: vec![0.0, 0.5 * track.sleeper_spacing_m],
            freq_hz: grid_hz.to_vec(),
        })
    };
    let (up, down) = (scaled(1.0 + eps)?, scaled(1.0 - eps)?);
    Ok((0..grid_hz.len())
        .map(|k| {
            (0..2)
                .map(|p| {
                    let (a, b) = (up.alpha[p][k], down.alpha[p][k]);
                    ((a - b) / (2.0 * eps) / (0.5 * (a + b))).norm()
                })
                .sum::<f64>()
                / 2.0
        })
        .collect())
}

/// Gauss–Newton steps on Σ w² |K_s(x)/K_s^h − 1|² over the grid (w the
/// receptance's sensitivity to K_s, so that the sum is, to first order,
/// that of |δα/α|²), x the
/// weights of the hysteretic springs of `hysteretic` (the others fixed as
/// in `out`), each step a bounded NNLS of the linearised problem, halved
/// (x ← (x + x_prev)/2, which keeps x ≥ its bounds) while the sum does not
/// fall. Starts from the models in `out`; writes the result there.
fn fit_support_stiffness(
    hysteretic: &Track,
    out: &mut Track,
    basis: &Basis,
    weights: &[f64],
    min_relaxed: f64,
) -> Result<(), TrackError> {
    let free_p = matches!(hysteretic.pad.damping, SpringDamping::LossFactor(_));
    let free_b = matches!(hysteretic.ballast.damping, SpringDamping::LossFactor(_));
    let nb = basis.len();
    // Weights on the full candidate basis, from the models in `out`.
    let weights_of = |d: &SpringDamping| -> Vec<f64> {
        let mut x = vec![0.0; nb];
        if let SpringDamping::GeneralizedMaxwell(m) = d {
            x[0] = m.relaxed_weight;
            for b in &m.branches {
                if let Some(j) = basis
                    .taus
                    .iter()
                    .position(|&t| (t / b.relaxation_time_s - 1.0).abs() < 1e-12)
                {
                    x[j + 1] = b.weight;
                }
            }
        }
        x
    };
    let mut xp = weights_of(&out.pad.damping);
    let mut xb = weights_of(&out.ballast.damping);
    let (kp, kb, ms) = (
        out.pad.stiffness_n_per_m,
        out.ballast.stiffness_n_per_m,
        out.sleeper_mass_kg,
    );
    let grid = &basis.grid_hz;
    let targets: Vec<C64> = grid
        .iter()
        .map(|&f| hysteretic.support_stiffness(2.0 * PI * f))
        .collect();
    let pad_c = |xp: &[f64], f: f64| {
        if free_p {
            kp * basis.eval(xp, f)
        } else {
            spring_complex(&out.pad, 2.0 * PI * f)
        }
    };
    let bal_c = |xb: &[f64], f: f64| {
        if free_b {
            kb * basis.eval(xb, f)
        } else {
            spring_complex(&out.ballast, 2.0 * PI * f)
        }
    };
    let ks = |p: C64, b: C64, f: f64| {
        let w = 2.0 * PI * f;
        let q = b - ms * w * w;
        p * q / (p + q)
    };
    let cost = |xp: &[f64], xb: &[f64]| -> f64 {
        grid.iter()
            .zip(&targets)
            .zip(weights)
            .map(|((&f, t), w)| (w * (ks(pad_c(xp, f), bal_c(xb, f), f) / t - 1.0)).norm_sqr())
            .sum()
    };
    let cols = (free_p as usize + free_b as usize) * nb;
    let mut lower = Vec::with_capacity(cols);
    for free in [free_p, free_b] {
        if free {
            lower.extend(basis.lower_bounds(min_relaxed));
        }
    }
    let mut best = cost(&xp, &xb);
    for _ in 0..60 {
        let mut a = DMatrix::<f64>::zeros(2 * grid.len(), cols);
        let mut rhs = DVector::<f64>::zeros(2 * grid.len());
        for (k, ((&f, t), &wt)) in grid.iter().zip(&targets).zip(weights).enumerate() {
            let w = 2.0 * PI * f;
            let (p, b) = (pad_c(&xp, f), bal_c(&xb, f));
            let q = b - ms * w * w;
            let k0 = p * q / (p + q);
            // ∂K_s/∂k_p* = (q/(p+q))², ∂K_s/∂k_b* = (p/(p+q))²; rows × w.
            let t = t / wt;
            let dp = (q / (p + q)).powi(2) * kp / t;
            let db = (p / (p + q)).powi(2) * kb / t;
            let phi = basis.at(f);
            // Linearised: K_s(x)/t ≈ k0/t + J(x − x0)/t; rhs = w − k0/t + J x0/t
            // (t already divided by w).
            let mut r = C64::new(wt, 0.0) - k0 / t;
            let mut c = 0;
            for (free, d, x) in [(free_p, dp, &xp), (free_b, db, &xb)] {
                if !free {
                    continue;
                }
                for (j, ph) in phi.iter().enumerate() {
                    let v = d * ph;
                    a[(2 * k, c)] = v.re;
                    a[(2 * k + 1, c)] = v.im;
                    r += v * x[j];
                    c += 1;
                }
            }
            rhs[2 * k] = r.re;
            rhs[2 * k + 1] = r.im;
        }
        let x = nnls_bounded(&a, &rhs, &lower).ok_or_else(|| {
            TrackError::Unsupported("the support-stiffness fit did not converge".into())
        })?;
        let (mut np, mut nbv) = (xp.clone(), xb.clone());
        let mut c = 0;
        if free_p {
            np.copy_from_slice(&x[c..c + nb]);
            c += nb;
        }
        if free_b {
            nbv.copy_from_slice(&x[c..c + nb]);
        }
        let mut improved = false;
        for _ in 0..30 {
            let trial = cost(&np, &nbv);
            if trial < best {
                improved = (best - trial) > 1e-9 * best;
                best = trial;
                xp = np;
                xb = nbv;
                break;
            }
            for (n, o) in np.iter_mut().zip(&xp) {
                *n = 0.5 * (*n + o);
            }
            for (n, o) in nbv.iter_mut().zip(&xb) {
                *n = 0.5 * (*n + o);
            }
        }
        if !improved {
            break;
        }
    }
    if free_p {
        out.pad.damping = SpringDamping::GeneralizedMaxwell(basis.model(&xp));
    }
    if free_b {
        out.ballast.damping = SpringDamping::GeneralizedMaxwell(basis.model(&xb));
    }
    Ok(())
}

/// [`nnls`] with lower bounds: x = l + y, y ≥ 0, min ‖A y − (b − A l)‖.
fn nnls_bounded(a: &DMatrix<f64>, b: &DVector<f64>, lower: &[f64]) -> Option<Vec<f64>> {
    let l = DVector::from_column_slice(lower);
    let y = nnls(a, &(b - a * &l))?;
    Some((y + l).iter().copied().collect())
}

/// `n` ≥ 2 log-spaced frequencies from `lo` to `hi`.
fn log_grid(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| lo * (hi / lo).powf(i as f64 / (n - 1) as f64))
        .collect()
}

/// Non-negative least squares, min ‖A x − b‖ subject to x ≥ 0, by the
/// active-set method of Lawson & Hanson (1974), Solving Least Squares
/// Problems, Ch. 23. Columns are scaled to unit norm first. `None` if the
/// iteration limit (3n outer steps) is reached or a subproblem fails.
pub(crate) fn nnls(a: &DMatrix<f64>, b: &DVector<f64>) -> Option<DVector<f64>> {
    let n = a.ncols();
    let mut a = a.clone();
    let mut colscale = vec![1.0; n];
    for (j, s) in colscale.iter_mut().enumerate() {
        let nrm = a.column(j).norm();
        if nrm > 0.0 {
            *s = 1.0 / nrm;
            a.column_mut(j).scale_mut(*s);
        }
    }
    let mut x = DVector::<f64>::zeros(n);
    let mut passive = vec![false; n];
    let tol = 1e-12 * (a.norm() * b.norm()).max(f64::MIN_POSITIVE);
    let solve_passive = |passive: &[bool]| -> Option<DVector<f64>> {
        let idx: Vec<usize> = (0..n).filter(|&j| passive[j]).collect();
        let sub = a.select_columns(&idx);
        let s = sub.svd(true, true).solve(b, 1e-13).ok()?;
        let mut full = DVector::<f64>::zeros(n);
        for (k, &j) in idx.iter().enumerate() {
            full[j] = s[k];
        }
        Some(full)
    };
    for _ in 0..3 * n.max(1) {
        let w = a.transpose() * (b - &a * &x);
        let pick = (0..n)
            .filter(|&j| !passive[j] && w[j] > tol)
            .max_by(|&i, &j| w[i].total_cmp(&w[j]));
        let Some(t) = pick else {
            for (j, s) in colscale.iter().enumerate() {
                x[j] *= s;
            }
            return Some(x);
        };
        passive[t] = true;
        loop {
            let s = solve_passive(&passive)?;
            if (0..n).all(|j| !passive[j] || s[j] > 0.0) {
                x = s;
                break;
            }
            let mut alpha = f64::INFINITY;
            for j in 0..n {
                if passive[j] && s[j] <= 0.0 {
                    alpha = alpha.min(x[j] / (x[j] - s[j]));
                }
            }
            for j in 0..n {
                x[j] += alpha * (s[j] - x[j]);
                if passive[j] && x[j] <= 1e-15 {
                    passive[j] = false;
                    x[j] = 0.0;
                }
            }
            if !passive.iter().any(|&p| p) {
                break;
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    /// NNLS on a problem whose unconstrained optimum has a negative
    /// component: that component is held at 0 and the rest solve the
    /// reduced problem exactly.
    #[test]
    fn nnls_clamps_the_negative_component() {
        // b = 2 a0 − 1 a1 exactly; with x1 ≥ 0 the optimum is x1 = 0, x0 =
        // (a0·b)/(a0·a0).
        let a = DMatrix::from_row_slice(3, 2, &[1.0, 0.0, 0.0, 1.0, 1.0, 1.0]);
        let b = DVector::from_row_slice(&[2.0, -1.0, 1.0]);
        let x = nnls(&a, &b).unwrap();
        assert!(x[1] == 0.0, "{x}");
        assert!((x[0] - 1.5).abs() < 1e-12, "{x}");
        // Unconstrained-feasible: the exact solution.
        let b = DVector::from_row_slice(&[2.0, 1.0, 3.0]);
        let x = nnls(&a, &b).unwrap();
        assert!((x[0] - 2.0).abs() < 1e-12 && (x[1] - 1.0).abs() < 1e-12);
    }

    /// The fits of the Table 1 loss factors: passive, the limits
    /// m(0) = g_∞ (no loss) and m(∞) = Σ g, and the stated error. The rail's
    /// η = 0.02 is nearly causal-compatible over the band (Kramers–Kronig
    /// asks a rise of 3.96η = 8 % in Re k): |k| within 2 % and η within
    /// 0.015 (measured 1.8 % and 0.013). η = 1 cannot be matched (the rise
    /// would be 4k): the error is stated, not small.
    #[test]
    fn loss_factor_fits_are_passive_and_state_their_error() {
        for eta in [0.02, 0.29, 1.0] {
            let (m, r) =
                GeneralizedMaxwell::fit_loss_factor(eta, &MaxwellFitOptions::default()).unwrap();
            m.validate("test").unwrap();
            for f in [0.0, 1.0, 10.0, 100.0, 1e3, 1e4] {
                assert!(m.factor(2.0 * PI * f).im >= 0.0);
            }
            assert!((m.factor(0.0).re - m.relaxed_weight).abs() < 1e-15);
            assert_eq!(m.factor(0.0).im, 0.0);
            assert_eq!(r.static_ratio, m.relaxed_weight);
            assert!(m.relaxed_weight >= 0.3 - 1e-15);
            let far = m.factor(1e12);
            assert!((far.re / m.instantaneous_weight() - 1.0).abs() < 1e-6);
            if eta == 0.02 {
                assert!(r.max_magnitude_error < 0.02, "{r:?}");
                assert!(r.max_loss_factor_error < 0.015, "{r:?}");
            }
            assert!(r.max_magnitude_error > 0.0 && r.rms_error > 0.0);
        }
        // η = 0: the undamped spring, exactly.
        let (m, r) =
            GeneralizedMaxwell::fit_loss_factor(0.0, &MaxwellFitOptions::default()).unwrap();
        assert!(m.branches.is_empty() && m.relaxed_weight == 1.0 && r.rms_error == 0.0);
    }

    /// Bad options are refused naming the field.
    #[test]
    fn bad_options_are_refused() {
        let o = MaxwellFitOptions::default();
        for (bad, field) in [
            (MaxwellFitOptions { f_lo_hz: 0.0, ..o }, "maxwell.f_lo_hz"),
            (MaxwellFitOptions { f_hi_hz: 1.0, ..o }, "maxwell.f_hi_hz"),
            (
                MaxwellFitOptions {
                    min_relaxed: 1.0,
                    ..o
                },
                "maxwell.min_relaxed",
            ),
            (
                MaxwellFitOptions {
                    grid_points: 1,
                    ..o
                },
                "maxwell.grid_points",
            ),
        ] {
            let e = GeneralizedMaxwell::fit_loss_factor(0.29, &bad).unwrap_err();
            assert!(e.to_string().contains(field), "{e}");
        }
        assert!(GeneralizedMaxwell::fit_loss_factor(-0.1, &o).is_err());
    }

    /// The recursion is the trapezoidal rule of ż + z/τ = g u̇: a step of u
    /// held constant relaxes z geometrically by ρ per step, ρ → e^{−Δt/τ}
    /// to O((Δt/τ)³).
    #[test]
    fn recursion_relaxes_like_the_exponential() {
        let m = GeneralizedMaxwell {
            relaxed_weight: 0.5,
            branches: vec![MaxwellBranch {
                weight: 2.0,
                relaxation_time_s: 1e-3,
            }],
        };
        let dt = 1e-5;
        let (kappa, rho) = m.recursion(dt)[0];
        assert!((kappa - 2.0 / (1.0 + 0.005)).abs() < 1e-15);
        let x: f64 = dt / 1e-3;
        assert!((rho - (-x).exp()).abs() < x.powi(3) / 12.0 * 1.01);
    }
}

//! Ground truth: a wheel mass rolling along the full finite-element track
//! ([`crate::track::fe::FeTrack`]), integrated in time with Newmark's
//! average-acceleration method, with the same Hertzian contact (Eq. 7) and
//! loss of contact as the fast model. It answers "how far can the fitted
//! ODEs be trusted", case by case.
//!
//! **Equations.** Rail and sleepers: M ü + C u̇ + K u = N(x_c)ᵀ f, with the
//! contact force f entering through the element's shape functions N at the
//! contact point x_c = x₀ + V t (so the wheel truly moves over the sleepers).
//! Wheel: m_w ẍ_w = W − f (Eq. 6). Contact: f = C_H (x_w − y − r)₊^{3/2}
//! (Eq. 7), y the rail displacement under the wheel.
//!
//! **Moving-load correction.** Read through the shape functions, y between
//! two nodes misses the element's own deflection under the load, so the
//! track looks stiffer mid-element than at the nodes, a spurious stiffness
//! variation at V/h. The element's clamped–clamped static deflection under the
//! load (the "bubble", exact for the static Timoshenko element) is added to y
//! and to the contact flexibility: y = N·u + b(ξ) f, with, for a load at a = ξh
//! (b' = h − a, φ = 12EI/(κGA h²)),
//!
//! V_A = [3(b'/h)² − 2(b'/h)³ + φ b'/h] / (1 + φ),  M_A = V_A h/2 − b'²/(2h),
//! b(ξ) = (M_A a²/2 − V_A a³/6)/EI + V_A a/κGA.
//!
//! **Time step.** K_eff = K + (2/Δt) C + (4/Δt²) M is factorised once
//! (banded LU). Each step solves K_eff û = R_n, adds f·g with g = K_eff⁻¹Nᵀ
//! (the unit solves of the current element's four DOFs are cached), so
//! y = y₀ + f h; with the wheel's own Newmark update x_w = A − f Δt²/(4m_w),
//! the contact law becomes one scalar equation f = C_H (D − f S)₊^{3/2},
//! solved by a safeguarded Newton iteration (unique root in [0, D/S]).
//!
//! **Viscoelastic parts.** A rail, pad or ballast with generalized Maxwell
//! damping ([`crate::track::viscoelastic`]), stiffness k·m(ω) with
//! m(ω) = g_∞ + Σ_j g_j iωτ_j/(1 + iωτ_j), contributes the static part g_∞K_p
//! (K_p the part's assembled stiffness) and one history vector z_j per
//! branch, ż_j + z_j/τ_j = g_j u̇, the branch forces being K_p z_j. The
//! trapezoidal rule (Newmark's average acceleration on a massless internal
//! DOF between the branch's spring and dashpot, so no DOF is added) gives
//! z_j' = ρ_j z_j + κ_j (u' − u), κ_j = g_j/(1 + Δt/2τ_j),
//! ρ_j = (1 − Δt/2τ_j)/(1 + Δt/2τ_j): K_eff gains (g_∞ + Σκ_j) K_p in place of
//! K_p, and the load the history −K_p Σ_j (ρ_j z_j − κ_j u). The static
//! start is the relaxed state (z_j = 0, stiffness g_∞K_p).
//!
//! Only tracks with causal damping (stiffness-proportional or generalized
//! Maxwell rail; viscous or generalized Maxwell pads and ballast) have an
//! exact time-domain model; hysteretic ones are refused (their causal
//! equivalent, [`Track::causal_equivalent`], is not).

use crate::contact::ContactError;
use crate::input::{InvalidValue, finite_where};
use crate::irregularity::IrregularityError;
use crate::simulate::integrate::Stats;
use crate::simulate::moving::output::{OutputOptions, Recorder, Sample};
use crate::simulate::moving::{ContactLoss, Extremes, Run, SimError, SimResult, SimStatus};
use crate::track::banded::Banded;
use crate::track::banded::BandedLu;
use crate::track::fe::{FeTrack, Part, shape};
use crate::track::{
    GeneralizedMaxwell, RailDamping, SpringDamping, SpringScale, SupportOverrides, SupportScale,
    Track, TrackError,
};
use serde::{Deserialize, Serialize};
use thiserror::Error;

pub mod vehicle;

/// Errors of the reference model.
#[derive(Debug, Error)]
pub enum ReferenceError {
    /// The track has hysteretic (loss-factor) damping.
    #[error(
        "the FE reference needs causal damping (stiffness-proportional or generalized Maxwell rail, viscous or generalized Maxwell pad and ballast); {field} is a loss factor (Track::causal_equivalent gives a causal counterpart)"
    )]
    NotCausal {
        /// The hysteretic field.
        field: &'static str,
    },
    /// The track definition is invalid.
    #[error(transparent)]
    Track(#[from] TrackError),
    /// The run is invalid.
    #[error(transparent)]
    Run(#[from] SimError),
    /// The irregularity is invalid.
    #[error(transparent)]
    Irregularity(#[from] IrregularityError),
    /// The contact is invalid.
    #[error(transparent)]
    Contact(#[from] ContactError),
    /// An option is invalid.
    #[error("{} = {}: {}", .0.field, .0.value, .0.reason)]
    Option(#[from] InvalidValue),
    /// The effective matrix could not be factorised.
    #[error("the FE track matrix is singular")]
    Singular,
    /// A non-finite value appeared.
    #[error("non-finite state at t = {t_s} s")]
    NonFinite {
        /// Time, s.
        t_s: f64,
    },
}

/// Mesh and time step of the reference.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ReferenceOptions {
    /// Beam elements per sleeper bay.
    pub elements_per_bay: usize,
    /// Bays of track beyond the run at each end, so that waves reflected at
    /// the rail ends do not come back during the run.
    pub margin_bays: usize,
    /// Time step Δt, s.
    pub dt_s: f64,
    /// What the run keeps of its output samples (as the fast model).
    #[serde(default)]
    pub output: OutputOptions,
}

impl Default for ReferenceOptions {
    /// 24 elements per bay (25–27 mm), 40 bays of margin (24–26 m), Δt = 10 µs
    /// (the contact resonance of ~1 kHz is resolved with 100 steps a period).
    fn default() -> Self {
        ReferenceOptions {
            elements_per_bay: 24,
            margin_bays: 40,
            dt_s: 1e-5,
            output: OutputOptions::default(),
        }
    }
}

/// The element's clamped–clamped static deflection under a unit load at
/// a = ξh (m/N): the bubble term of the moving-load correction (module docs).
pub fn bubble_flexibility(h: f64, ei: f64, kga: f64, xi: f64) -> f64 {
    let a = xi * h;
    let bp = h - a;
    let phi = 12.0 * ei / (kga * h * h);
    let r = bp / h;
    let va = (3.0 * r * r - 2.0 * r * r * r + phi * r) / (1.0 + phi);
    let ma = va * h / 2.0 - bp * bp / (2.0 * h);
    (ma * a * a / 2.0 - va * a * a * a / 6.0) / ei + va * a / kga
}

/// The time-domain damping of one stiffness part of the FE track.
#[derive(Debug, Clone)]
enum PartDamping {
    /// Viscous: C = (c/k) K_p, c the dashpot (N·s/m) or the rail's β·k.
    Viscous(f64),
    /// Generalized Maxwell (module docs).
    Maxwell(GeneralizedMaxwell),
}

/// One stiffness part (rail, pad or ballast): its nominal coefficient k (1
/// for the rail, whose element matrices carry EI and κGA; N/m for the
/// springs) and its causal damping.
#[derive(Debug, Clone)]
struct CausalPart {
    part: Part,
    k: f64,
    damping: PartDamping,
}

impl CausalPart {
    /// The factors of this part at a support: its pad or ballast factors
    /// (1 for the rail).
    fn scale(&self, s: &SupportScale) -> SpringScale {
        match self.part {
            Part::Pad => s.pad,
            Part::Ballast => s.ballast,
            _ => SpringScale::ONE,
        }
    }
    /// The coefficient of K_p in the static stiffness at a support of
    /// factors `s`: k s_k, or g_∞k s_k.
    fn static_coef(&self, s: &SupportScale) -> f64 {
        let sc = self.scale(s);
        match &self.damping {
            PartDamping::Viscous(_) => self.k * sc.stiffness,
            PartDamping::Maxwell(m) => self.k * m.relaxed_weight * sc.stiffness,
        }
    }
    /// The dashpot coefficient of K_p's pattern in C: c s_c.
    fn viscous_coef(&self, s: &SupportScale) -> f64 {
        match &self.damping {
            PartDamping::Viscous(c) => *c * self.scale(s).damping,
            PartDamping::Maxwell(_) => 0.0,
        }
    }
}

/// The three stiffness parts with their causal damping, or the first
/// hysteretic field.
fn causal_parts(track: &Track) -> Result<[CausalPart; 3], ReferenceError> {
    let rail = match &track.rail.damping {
        RailDamping::StiffnessProportionalS(b) => PartDamping::Viscous(*b),
        RailDamping::GeneralizedMaxwell(m) => PartDamping::Maxwell(m.clone()),
        RailDamping::LossFactor(_) => {
            return Err(ReferenceError::NotCausal {
                field: "rail.damping",
            });
        }
    };
    let spring = |d: &SpringDamping, field| match d {
        SpringDamping::ViscousNSPerM(c) => Ok(PartDamping::Viscous(*c)),
        SpringDamping::GeneralizedMaxwell(m) => Ok(PartDamping::Maxwell(m.clone())),
        SpringDamping::LossFactor(_) => Err(ReferenceError::NotCausal { field }),
    };
    Ok([
        CausalPart {
            part: Part::RailStiffness,
            k: 1.0,
            damping: rail,
        },
        CausalPart {
            part: Part::Pad,
            k: track.pad.stiffness_n_per_m,
            damping: spring(&track.pad.damping, "pad.damping")?,
        },
        CausalPart {
            part: Part::Ballast,
            k: track.ballast.stiffness_n_per_m,
            damping: spring(&track.ballast.damping, "ballast.damping")?,
        },
    ])
}

/// The static stiffness K of the FE track (Maxwell parts relaxed).
fn static_stiffness(fe: &FeTrack, parts: &[CausalPart; 3]) -> Banded<f64> {
    fe.assemble(|p, s| {
        parts
            .iter()
            .find(|c| c.part == p)
            .map_or(0.0, |c| c.static_coef(s))
    })
}

/// The branch histories of the generalized Maxwell parts (module docs):
/// for each such part its matrix k·K_p and, per branch, (κ_j, ρ_j) and z_j.
struct Relaxation {
    parts: Vec<RelaxingPart>,
}

struct RelaxingPart {
    k: Banded<f64>,
    branches: Vec<(f64, f64)>,
    z: Vec<Vec<f64>>,
}

impl Relaxation {
    fn new(fe: &FeTrack, parts: &[CausalPart; 3], dt: f64) -> Relaxation {
        let parts = parts
            .iter()
            .filter_map(|c| match &c.damping {
                PartDamping::Maxwell(m) if !m.branches.is_empty() => Some(RelaxingPart {
                    // The branches of a support scale with its damping
                    // factor s_c (k g_j s_c, [`SpringScale`]).
                    k: fe.assemble(|p, s| {
                        if p == c.part {
                            c.k * c.scale(s).damping
                        } else {
                            0.0
                        }
                    }),
                    branches: m.recursion(dt),
                    z: vec![vec![0.0; fe.n_dof]; m.branches.len()],
                }),
                _ => None,
            })
            .collect();
        Relaxation { parts }
    }

    /// Subtracts the branches' history load Σ_p K_p Σ_j (ρ_j z_j − κ_j u)
    /// from `rhs`. `work` is scratch of the system's size.
    fn subtract_history(&self, u: &[f64], rhs: &mut [f64], work: &mut [f64]) {
        for p in &self.parts {
            work.iter_mut().for_each(|w| *w = 0.0);
            for ((kappa, rho), z) in p.branches.iter().zip(&p.z) {
                for i in 0..u.len() {
                    work[i] += rho * z[i] - kappa * u[i];
                }
            }
            for (r, h) in rhs.iter_mut().zip(p.k.mul_vec(work)) {
                *r -= h;
            }
        }
    }

    /// z_j ← ρ_j z_j + κ_j (u_new − u).
    fn advance(&mut self, u: &[f64], u_new: &[f64]) {
        for p in &mut self.parts {
            for ((kappa, rho), z) in p.branches.iter().zip(p.z.iter_mut()) {
                for i in 0..u.len() {
                    z[i] = rho * z[i] + kappa * (u_new[i] - u[i]);
                }
            }
        }
    }
}

/// The FE track's matrices for Newmark's average-acceleration method:
/// C and M for the effective load, and K_eff = K + (2/Δt) C + (4/Δt²) M
/// factorised once (for a generalized Maxwell part, K_p enters K_eff with
/// g_∞ + Σκ_j; module docs).
struct Newmark {
    c: Banded<f64>,
    m: Banded<f64>,
    keff: BandedLu<f64>,
    dt: f64,
}

impl Newmark {
    fn new(fe: &FeTrack, parts: &[CausalPart; 3], dt: f64) -> Result<Newmark, ReferenceError> {
        let (a0, a1) = (4.0 / (dt * dt), 2.0 / dt);
        let coef = |p: Part, f: &dyn Fn(&CausalPart) -> f64| {
            parts.iter().find(|c| c.part == p).map_or(0.0, f)
        };
        let c = fe.assemble(|p, s| coef(p, &|c| c.viscous_coef(s)));
        let m = fe.assemble(|p, s| match p {
            Part::RailMass => 1.0,
            Part::SleeperMass => s.sleeper_mass,
            _ => 0.0,
        });
        let dynamic = |c: &CausalPart, s: &SupportScale| {
            let sc = c.scale(s);
            match &c.damping {
                PartDamping::Viscous(v) => c.k * sc.stiffness + a1 * v * sc.damping,
                PartDamping::Maxwell(m) => {
                    let branches = m.recursion(dt).iter().map(|b| b.0).sum::<f64>();
                    c.k * (m.relaxed_weight * sc.stiffness + branches * sc.damping)
                }
            }
        };
        let keff = fe
            .assemble(|p, s| match p {
                Part::RailMass => a0,
                Part::SleeperMass => a0 * s.sleeper_mass,
                _ => coef(p, &|c| dynamic(c, s)),
            })
            .lu()
            .ok_or(ReferenceError::Singular)?;
        Ok(Newmark { c, m, keff, dt })
    }

    /// The effective load of the state (u, v, a) without the external force:
    /// R = M((4/Δt²) u + (4/Δt) v + a) + C((2/Δt) u + v). `work` is scratch.
    fn history_load(&self, u: &[f64], v: &[f64], a: &[f64], work: &mut [f64]) -> Vec<f64> {
        let dt = self.dt;
        for i in 0..u.len() {
            work[i] = 4.0 / (dt * dt) * u[i] + 4.0 / dt * v[i] + a[i];
        }
        let mut r = self.m.mul_vec(work);
        for i in 0..u.len() {
            work[i] = 2.0 / dt * u[i] + v[i];
        }
        for (ri, ci) in r.iter_mut().zip(self.c.mul_vec(work)) {
            *ri += ci;
        }
        r
    }

    /// Updates (u, v, a) in place to the new displacement `u_new` at
    /// index i: a' = (4/Δt²)(u' − u) − (4/Δt) v − a, v' = v + Δt/2 (a + a').
    #[inline]
    fn advance(&self, i: usize, u_new: f64, u: &mut [f64], v: &mut [f64], a: &mut [f64]) {
        let dt = self.dt;
        let an = 4.0 / (dt * dt) * (u_new - u[i]) - 4.0 / dt * v[i] - a[i];
        v[i] += dt / 2.0 * (a[i] + an);
        a[i] = an;
        u[i] = u_new;
    }
}

/// The contact point inside the mesh: element, local coordinate, the four
/// DOFs and shape-function values, and the bubble flexibility.
struct Contact4 {
    element: usize,
    dofs: [usize; 4],
    n: [f64; 4],
    bubble: f64,
}

impl Contact4 {
    fn at(fe: &FeTrack, h_uniform: f64, x0: f64, x: f64, ei: f64, kga: f64) -> Contact4 {
        let last = fe.elements.len() - 1;
        let e = (((x - x0) / h_uniform).floor().max(0.0) as usize).min(last);
        let el = &fe.elements[e];
        let xi = ((x - fe.node_x[e]) / el.h).clamp(0.0, 1.0);
        let (nw, _, _, _) = shape(el.h, el.phi, xi);
        let d0 = fe.w_dof[e];
        let d1 = fe.w_dof[e + 1];
        Contact4 {
            element: e,
            dofs: [d0, d0 + 1, d1, d1 + 1],
            n: nw,
            bubble: bubble_flexibility(el.h, ei, kga, xi),
        }
    }
}

/// The meshed track of a run and its time-stepping matrices: the rail over
/// `options.margin_bays` bays beyond the contacts' span `(x_lo, x_hi)` (m),
/// the mesh's origin and uniform element length, the beam's nominal EI and
/// κGA, the Newmark and relaxation matrices and the factorised static
/// stiffness.
struct Setup {
    fe: FeTrack,
    mesh_x0: f64,
    h_uniform: f64,
    ei: f64,
    kga: f64,
    nm: Newmark,
    relax: Relaxation,
    kstat: BandedLu<f64>,
}

impl Setup {
    fn new(
        track: &Track,
        supports: &SupportOverrides,
        parts: &[CausalPart; 3],
        (x_lo, x_hi): (f64, f64),
        options: &ReferenceOptions,
    ) -> Result<Setup, ReferenceError> {
        let l = track.sleeper_spacing_m;
        let margin = options.margin_bays as i64;
        let first = (x_lo / l).floor() as i64 - margin;
        let last = (x_hi / l).ceil() as i64 + margin;
        let fe = FeTrack::spanning_with(track, supports, first, last, options.elements_per_bay)?;
        let (ei, kga) = track.nominal_beam_stiffness();
        let dt = options.dt_s;
        let nm = Newmark::new(&fe, parts, dt)?;
        let relax = Relaxation::new(&fe, parts, dt);
        let kstat = static_stiffness(&fe, parts)
            .lu()
            .ok_or(ReferenceError::Singular)?;
        Ok(Setup {
            mesh_x0: fe.node_x[0],
            h_uniform: l / options.elements_per_bay as f64,
            fe,
            ei,
            kga,
            nm,
            relax,
            kstat,
        })
    }

    /// The contact element and shape functions at x.
    fn contact(&self, x: f64) -> Contact4 {
        Contact4::at(&self.fe, self.h_uniform, self.mesh_x0, x, self.ei, self.kga)
    }

    /// The static deflection K⁻¹ Σ_i N(x_i)ᵀ W_i under `loads` (contact,
    /// W_i), and the rail under each load (its bubble included).
    fn static_state(&self, loads: &[(Contact4, f64)]) -> (Vec<f64>, Vec<f64>) {
        let mut u = vec![0.0; self.fe.n_dof];
        for (cp, w) in loads {
            for (d, nv) in cp.dofs.iter().zip(cp.n) {
                u[*d] += nv * w;
            }
        }
        self.kstat.solve_in_place(&mut u);
        let y = loads
            .iter()
            .map(|(cp, w)| dot4(cp, &u) + cp.bubble * w)
            .collect();
        (u, y)
    }

    /// The step's rail with no contact force, û = K_eff⁻¹ (history load −
    /// relaxation history).
    fn free_step(&self, u: &[f64], v: &[f64], a: &[f64], work: &mut [f64]) -> Vec<f64> {
        let mut rhs = self.nm.history_load(u, v, a, work);
        self.relax.subtract_history(u, &mut rhs, work);
        self.nm.keff.solve_in_place(&mut rhs);
        rhs
    }

    /// Moves the rail's state (u, u̇, ü) and the relaxation to `u_new`.
    fn advance(&mut self, u_new: &[f64], u: &mut [f64], v: &mut [f64], a: &mut [f64]) {
        self.relax.advance(u, u_new);
        for (i, &un) in u_new.iter().enumerate() {
            self.nm.advance(i, un, u, v, a);
        }
    }
}

/// A wheel's losses of contact, each end located by linear interpolation of
/// the compression δ within the step where the force changes sign.
struct ContactTrack {
    in_contact: bool,
    losses: Vec<ContactLoss>,
}

impl ContactTrack {
    fn new() -> Self {
        ContactTrack {
            in_contact: true,
            losses: Vec::new(),
        }
    }

    /// The step from `(t, x, δ)` at `prev` to `now`, ending with force `f`.
    fn step(&mut self, f: f64, prev: (f64, f64, f64), now: (f64, f64, f64)) {
        let now_contact = f > 0.0;
        if now_contact == self.in_contact {
            return;
        }
        let ((tp, xp, dp), (t, x, delta)) = (prev, now);
        let s = if (dp - delta).abs() > 0.0 {
            (dp / (dp - delta)).clamp(0.0, 1.0)
        } else {
            0.5
        };
        let (tc, xc) = (tp + s * (t - tp), xp + s * (x - xp));
        if self.in_contact {
            self.losses.push(ContactLoss {
                start_x_m: xc,
                end_x_m: None,
                start_t_s: tc,
                end_t_s: None,
            });
        } else if let Some(last) = self.losses.last_mut() {
            last.end_x_m = Some(xc);
            last.end_t_s = Some(tc);
        }
        self.in_contact = now_contact;
    }
}

/// The output samples due in the step from `x_prev` to `x` (the leading
/// wheel's positions): for each, `emit(x_o, s)` with s ∈ [0, 1] its
/// fraction of the step, for linear interpolation. `next_out` counts the
/// samples taken; they are every `dx_out` from `x_start` over `length`.
fn samples_due(
    next_out: &mut usize,
    (x_start, length, dx_out): (f64, f64, f64),
    x_prev: f64,
    x: f64,
    mut emit: impl FnMut(f64, f64),
) {
    while *next_out as f64 * dx_out <= length + 1e-12 * length {
        let xo = x_start + *next_out as f64 * dx_out;
        if xo > x + 1e-12 {
            break;
        }
        let s = if x > x_prev {
            ((xo - x_prev) / (x - x_prev)).clamp(0.0, 1.0)
        } else {
            1.0
        };
        emit(xo, s);
        *next_out += 1;
    }
}

/// K_eff⁻¹ e_d for the four DOFs `dofs` of a contact's element (systems of
/// `n` DOFs): the columns that give the rail's flexibility under a wheel.
fn unit_solves(lu: &BandedLu<f64>, n: usize, dofs: [usize; 4]) -> [Vec<f64>; 4] {
    std::array::from_fn(|k| {
        let mut e = vec![0.0; n];
        e[dofs[k]] = 1.0;
        lu.solve_in_place(&mut e);
        e
    })
}

/// Solves f = C_H (D − f S)₊^{3/2} for f ≥ 0 (S > 0): f = 0 when D ≤ 0, else
/// the unique root in (0, D/S), by Newton's method safeguarded by bisection.
fn contact_force(c_h: f64, d: f64, s: f64) -> f64 {
    if d <= 0.0 {
        return 0.0;
    }
    let (mut lo, mut hi) = (0.0, d / s);
    let mut f = (c_h * d.powf(1.5)).min(hi * 0.999);
    for _ in 0..60 {
        let delta = d - f * s;
        let g = f - c_h * delta.max(0.0).powf(1.5);
        if g > 0.0 {
            hi = f;
        } else {
            lo = f;
        }
        let dg = 1.0 + 1.5 * c_h * s * delta.max(0.0).sqrt();
        let mut next = f - g / dg;
        if !(next > lo && next < hi) {
            next = 0.5 * (lo + hi);
        }
        if (next - f).abs() <= 1e-14 * next.abs().max(1.0) {
            return next;
        }
        f = next;
    }
    f
}

/// Runs the wheel over the FE track. The run's `method` and `solver` belong
/// to the fast model and are not used; the time step is `options.dt_s`.
pub fn simulate_reference(
    track: &Track,
    run: &Run,
    options: &ReferenceOptions,
) -> Result<SimResult, ReferenceError> {
    simulate_reference_with_progress(track, run, options, &mut |_| {})
}

/// [`simulate_reference`], telling `progress` the fraction of the run done
/// (0 to 1) about every per cent of the time steps: the page's worker shows
/// it during a verification of tens of seconds.
pub fn simulate_reference_with_progress(
    track: &Track,
    run: &Run,
    options: &ReferenceOptions,
    progress: &mut dyn FnMut(f64),
) -> Result<SimResult, ReferenceError> {
    simulate_reference_local(track, &SupportOverrides::none(), run, options, progress)
}

/// [`simulate_reference_with_progress`] on a track with local supports:
/// the sleeper at kL (x = 0 at sleeper 0, as the run's `x_start_m`) takes
/// `supports.at(k)` (pad, ballast and sleeper-mass factors, [`SupportScale`]).
/// With no overrides it is the periodic run, bit for bit.
pub fn simulate_reference_local(
    track: &Track,
    supports: &SupportOverrides,
    run: &Run,
    options: &ReferenceOptions,
    progress: &mut dyn FnMut(f64),
) -> Result<SimResult, ReferenceError> {
    track.validate()?;
    let parts = causal_parts(track)?; // refuse hysteretic tracks before meshing
    run.validate_output(&options.output)?;
    let dt = options.dt_s;
    finite_where("dt_s", dt, dt > 0.0, "must be a finite time step > 0")?;
    let l = track.sleeper_spacing_m;
    let x_start = run.x_start_m;
    let mut setup = Setup::new(
        track,
        supports,
        &parts,
        (x_start, x_start + run.length_m),
        options,
    )?;
    let dt = options.dt_s;

    let profile = run.irregularity.prepare()?;
    let veh = &run.vehicle;
    let c_h = veh.contact.c_h_n_per_m15();
    let w_load = veh.wheel_load_n;
    let mw = veh.unsprung_mass_kg;
    let delta0 = veh.contact.static_compression_m(w_load)?;
    let n = setup.fe.n_dof;

    // Static equilibrium at x_start.
    let (mut u, y0s) = setup.static_state(&[(setup.contact(x_start), w_load)]);
    let y_static = y0s[0];
    let mut v = vec![0.0; n];
    let mut a = vec![0.0; n];
    let mut xw = y_static + delta0 + profile.r_m(x_start);
    let (mut vw, mut aw) = (0.0, 0.0);
    let mut f = w_load;
    let mut y = y_static;

    // Cached unit solves for the current element's four DOFs ([`unit_solves`]).
    let mut cached: Option<(usize, [Vec<f64>; 4])> = None;

    let speed = run.speed_m_per_s;
    let t_end = run.length_m / speed;
    let steps = (t_end / dt).ceil() as u64;
    let grid = (x_start, run.length_m, run.output_step_m);
    let mut rec = Recorder::new(&options.output, run.output_points() as usize, l)?;
    let mut next_out = 0usize;
    let mut contact = ContactTrack::new();
    let mut prev = (0.0, x_start, xw, y, profile.r_m(x_start), f, delta0);
    let mut ext = Extremes::starting_at(x_start, f, y, xw);
    let mut work = vec![0.0; n];
    let mut u_new = vec![0.0; n];
    let mut solves = 0u64;
    let report_every = (steps / 100).max(1);
    for step in 1..=steps {
        if step % report_every == 0 {
            progress(step as f64 / steps as f64);
        }
        let t = step as f64 * dt;
        let x = x_start + speed * t;
        let cp = setup.contact(x);
        if cached.as_ref().is_none_or(|(e, _)| *e != cp.element) {
            cached = Some((cp.element, unit_solves(&setup.nm.keff, n, cp.dofs)));
            solves += 4;
        }
        let cols = match &cached {
            Some((_, c)) => c,
            None => return Err(ReferenceError::Singular),
        };
        let rhs = setup.free_step(&u, &v, &a, &mut work);
        solves += 1;
        let y0 = dot4(&cp, &rhs);
        // g·N = Σ_k N_k col_k; its value under the wheel gives the flexibility.
        let mut hflex = cp.bubble;
        for (k, nk) in cp.n.iter().enumerate() {
            hflex += nk * dot4(&cp, &cols[k]);
        }
        let r = profile.r_m(x);
        let big_a = xw + dt * vw + dt * dt / 4.0 * aw + dt * dt / (4.0 * mw) * w_load;
        let s_flex = dt * dt / (4.0 * mw) + hflex;
        let d = big_a - y0 - r;
        let fnew = contact_force(c_h, d, s_flex);
        // u_{n+1} = û + f g
        for (i, un) in u_new.iter_mut().enumerate() {
            let mut g = 0.0;
            for (k, nk) in cp.n.iter().enumerate() {
                g += nk * cols[k][i];
            }
            *un = rhs[i] + fnew * g;
        }
        setup.advance(&u_new, &mut u, &mut v, &mut a);
        let xw_new = big_a - dt * dt / (4.0 * mw) * fnew;
        let aw_new = (w_load - fnew) / mw;
        vw += dt / 2.0 * (aw + aw_new);
        aw = aw_new;
        xw = xw_new;
        f = fnew;
        y = y0 + hflex * fnew;
        let delta = xw - y - r;
        if !(xw.is_finite() && y.is_finite() && f.is_finite()) {
            return Err(ReferenceError::NonFinite { t_s: t });
        }
        contact.step(f, (prev.0, prev.1, prev.6), (t, x, delta));
        ext.update(x, f, y, xw);
        // Output samples by linear interpolation within the step.
        samples_due(&mut next_out, grid, prev.1, x, |xo, s| {
            let lerp = |p: f64, q: f64| p + s * (q - p);
            rec.sample(Sample {
                t_s: lerp(prev.0, t),
                x_m: xo,
                wheel_m: lerp(prev.2, xw),
                rail_m: lerp(prev.3, y),
                r_m: lerp(prev.4, r),
                force_n: lerp(prev.5, f),
            });
        });
        rec.point(x, f);
        prev = (t, x, xw, y, r, f, delta);
    }
    let stats = Stats {
        accepted_steps: steps,
        rhs_evals: solves,
        ..Stats::default()
    };
    let summary = ext.summary(
        w_load,
        (y_static, delta0),
        contact.losses,
        stats,
        SimStatus::Completed,
    );
    let (series, bay_peaks) = rec.finish()?;
    Ok(SimResult {
        series,
        summary,
        bay_peaks,
    })
}

/// The FE track's steady response to a small harmonic force at a fixed
/// point, in the time domain: F(t) = F₀ sin(ωt) at x (ramped in over the first
/// `ramp_cycles`), Newmark steps of `options.dt_s`, the complex amplitude
/// of y(t) at ω taken by correlation over the last `measure_cycles`, divided
/// by F₀: an estimate of the point receptance α(x, f) (m/N, e^{iωt}).
pub fn harmonic_receptance(
    track: &Track,
    x_m: f64,
    freq_hz: f64,
    ramp_cycles: usize,
    total_cycles: usize,
    measure_cycles: usize,
    options: &ReferenceOptions,
) -> Result<crate::C64, ReferenceError> {
    harmonic_receptance_local(
        track,
        &SupportOverrides::none(),
        x_m,
        freq_hz,
        (ramp_cycles, total_cycles, measure_cycles),
        options,
    )
}

/// [`harmonic_receptance`] on a track with local supports (the sleeper at
/// kL takes `supports.at(k)`), `cycles` = (ramp, total, measure): the
/// time-domain check of the deviated supports' K, C, M and Maxwell
/// histories against the frequency-domain FE track.
pub fn harmonic_receptance_local(
    track: &Track,
    supports: &SupportOverrides,
    x_m: f64,
    freq_hz: f64,
    (ramp_cycles, total_cycles, measure_cycles): (usize, usize, usize),
    options: &ReferenceOptions,
) -> Result<crate::C64, ReferenceError> {
    track.validate()?;
    let parts = causal_parts(track)?; // refuse hysteretic tracks before meshing
    finite_where(
        "freq_hz / cycles",
        freq_hz,
        freq_hz > 0.0 && measure_cycles != 0 && total_cycles > ramp_cycles + measure_cycles,
        "need f > 0 and total > ramp + measure > ramp",
    )?;
    let l = track.sleeper_spacing_m;
    let margin = options.margin_bays as i64;
    let fe = FeTrack::spanning_with(track, supports, -margin, margin, options.elements_per_bay)?;
    let h_uniform = l / options.elements_per_bay as f64;
    let (ei, kga) = track.nominal_beam_stiffness();
    let cp = Contact4::at(&fe, h_uniform, fe.node_x[0], x_m, ei, kga);
    let dt = options.dt_s;
    let nm = Newmark::new(&fe, &parts, dt)?;
    let mut relax = Relaxation::new(&fe, &parts, dt);
    let n = fe.n_dof;
    let omega = 2.0 * std::f64::consts::PI * freq_hz;
    let period = 1.0 / freq_hz;
    let steps = (total_cycles as f64 * period / dt).round() as usize;
    let measure_from = ((total_cycles - measure_cycles) as f64 * period / dt).round() as usize;
    let (mut u, mut v, mut a) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut work = vec![0.0; n];
    let mut acc = crate::C64::new(0.0, 0.0);
    let mut count = 0usize;
    for step in 1..=steps {
        let t = step as f64 * dt;
        let ramp_t = ramp_cycles as f64 * period;
        let env = if t < ramp_t {
            0.5 * (1.0 - (std::f64::consts::PI * t / ramp_t).cos())
        } else {
            1.0
        };
        let force = env * (omega * t).sin();
        let mut rhs = nm.history_load(&u, &v, &a, &mut work);
        relax.subtract_history(&u, &mut rhs, &mut work);
        for (d, nv) in cp.dofs.iter().zip(cp.n) {
            rhs[*d] += nv * force;
        }
        nm.keff.solve_in_place(&mut rhs);
        relax.advance(&u, &rhs);
        for (i, &un) in rhs.iter().enumerate() {
            nm.advance(i, un, &mut u, &mut v, &mut a);
        }
        if step > measure_from {
            let y = dot4(&cp, &u) + cp.bubble * force;
            // y = Re(α e^{iωt}) · ... with F = sin ωt = Re(−i e^{iωt}):
            // y = Re(−i α e^{iωt}); correlate with e^{−iωt}.
            acc += crate::C64::from_polar(y, -omega * t);
            count += 1;
        }
    }
    if count == 0 {
        return Err(ReferenceError::NonFinite { t_s: 0.0 });
    }
    // mean of y e^{−iωt} = (−i α)/2 over whole periods.
    let alpha = acc * (2.0 / count as f64) * crate::C64::new(0.0, 1.0);
    if !alpha.is_finite() {
        return Err(ReferenceError::NonFinite {
            t_s: steps as f64 * dt,
        });
    }
    Ok(alpha)
}

#[inline]
fn dot4(cp: &Contact4, u: &[f64]) -> f64 {
    cp.dofs.iter().zip(cp.n).map(|(d, nv)| nv * u[*d]).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The bubble plus the shape-function interpolation reproduces the static
    /// deflection of a mesh with a node under the load: the correction is
    /// exact for the static Timoshenko element.
    #[test]
    fn bubble_makes_the_static_element_exact() {
        let t = Track::standard("pieringer2008").expect("track");
        let l = t.sleeper_spacing_m;
        let beam = t.beam(0.0);
        let (ei, kga) = (beam.ei.re, beam.kga.re);
        // Coarse mesh: 6 elements per bay; load at 0.37 of an element.
        let coarse = FeTrack::spanning(&t, -20, 20, 6).expect("mesh");
        let h = l / 6.0;
        let x = 2.0 * h + 0.37 * h;
        let cp = Contact4::at(&coarse, h, coarse.node_x[0], x, ei, kga);
        let k = coarse.assemble(|p, _| match p {
            Part::RailStiffness => 1.0,
            Part::Pad => t.pad.stiffness_n_per_m,
            Part::Ballast => t.ballast.stiffness_n_per_m,
            _ => 0.0,
        });
        let mut u = vec![0.0; coarse.n_dof];
        for (d, nv) in cp.dofs.iter().zip(cp.n) {
            u[*d] = nv;
        }
        k.lu().expect("lu").solve_in_place(&mut u);
        let with_bubble = dot4(&cp, &u) + cp.bubble;
        let without = dot4(&cp, &u);
        let exact = crate::track::fe::fe_static_compliance(
            &t,
            x,
            crate::track::fe::FeOptions {
                bays_each_side: 20,
                elements_per_bay: 6,
            },
        )
        .expect("static")
        .re;
        // Both are exact static Timoshenko solutions of the same structure:
        // agreement to round-off.
        assert!(
            (with_bubble - exact).abs() < 1e-9 * exact,
            "{with_bubble} vs {exact}"
        );
        // And the bubble matters: without it the track looks stiffer.
        assert!(without < exact * (1.0 - 1e-4), "{without} vs {exact}");
    }

    /// Clamped–clamped Euler beam, central load: h³/(192 EI).
    #[test]
    fn bubble_euler_limit() {
        let (h, ei) = (0.05, 6.38e6);
        // κGA = 1e26 N leaves a shear correction of order φ ≈ 3e-16.
        let b = bubble_flexibility(h, ei, 1e26, 0.5);
        assert!((b - h * h * h / (192.0 * ei)).abs() < 1e-9 * b);
    }

    #[test]
    fn contact_force_solves_the_scalar_equation() {
        let (c_h, s) = (93.7e9, 2e-9);
        for d in [1e-6, 5e-5, 2e-4, 1e-3] {
            let f = contact_force(c_h, d, s);
            let resid = f - c_h * (d - f * s).max(0.0).powf(1.5);
            assert!(
                resid.abs() < 1e-9 * f.max(1.0),
                "d={d}: f={f}, residual {resid}"
            );
        }
        assert_eq!(contact_force(c_h, -1e-6, s), 0.0);
    }
}

//! The FE reference with a vehicle: n wheels at fixed offsets rolling along
//! the FE track ([`super`]), coupled through the rail and, optionally, a
//! rigid bogie frame on primary springs and dampers
//! ([`crate::vehicle::Bogie`]).
//!
//! **Rail.** As for one wheel, M ü + C u̇ + K u = Σ_i N(x_i)ᵀ f_i, with wheel
//! i's contact at x_i = x − s_i (x the leading wheel's position), each
//! read with the element's bubble (the moving-load correction). A Newmark
//! step gives u' = û + Σ_j f_j g_j, g_j = K_eff⁻¹ N(x_j)ᵀ (four cached unit
//! solves per wheel and element), so the rail under wheel i is
//! y_i = y⁰_i + Σ_j H_ij f_j, H_ij = N(x_i)·g_j + δ_ij b_i: the rail's
//! flexibility at the n contacts for this step.
//!
//! **Vehicle.** The wheels, and with a bogie the frame's bounce and pitch,
//! are the linear system M_v q̈ + C_v q̇ + K_v q = F − Bᵀ f about the static
//! state (q the wheels' displacements from it, then z and θ; F the wheel
//! loads W_i; B picks the wheels), integrated with the same Newmark rule:
//! K_v,eff q′ = R_v − Bᵀ f, so the wheels move to x_i = x⁰_i + A_i −
//! Σ_j S_ij f_j, S = B K_v,eff⁻¹ Bᵀ (diagonal Δt²/(4m_i) without a bogie).
//!
//! **Contact.** With r_i the rail's irregularity at x_i plus wheel i's own
//! (a flat on its tread), the compressions δ = D − (S + H) f,
//! D_i = x⁰_i + A_i − y⁰_i − r_i, and f_i = φ(δ_i) = C_H (δ_i)₊^{3/2}
//! (Eq. 7). With 𝒮 = S + H (symmetric positive definite) these n equations
//! are the stationarity conditions of the strictly convex
//! Ψ(δ) = ½ δᵀ𝒮⁻¹δ − δᵀ𝒮⁻¹D + Σ_i Φ(δ_i), Φ(δ) = (2/5) C_H δ₊^{5/2},
//! so they have one solution, found by Newton's method on ∇Ψ = 0 with a
//! backtracking line search on Ψ (globally convergent); a wheel whose δ_i
//! ≤ 0 has lost contact (f_i = 0). One wheel keeps the scalar solver of
//! [`super::simulate_reference`].
//!
//! **Static start.** Every wheel starts at rest under its W_i: the rail's
//! static deflection K⁻¹ Σ_i N(x_i)ᵀ W_i, each wheel pressed into it by the
//! Hertzian compression of W_i, the frame at its static state.

use super::{
    Contact4, ContactTrack, ReferenceError, ReferenceOptions, Setup, causal_parts, contact_force,
    dot4, samples_due, unit_solves,
};
use crate::input::finite_where;
use crate::irregularity::{Irregularity, RailProfile};
use crate::simulate::moving::{ContactLoss, Extremes};
use crate::track::{SupportOverrides, Track};
use crate::vehicle::VehicleModel;
use nalgebra::{DMatrix, DVector};

/// A vehicle's run along the track. Plain data.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleRun {
    /// The vehicle (SI).
    pub vehicle: VehicleModel,
    /// The rail's irregularity r(x), positive = dip, seen by every wheel at
    /// its own position.
    pub rail: Irregularity,
    /// Each wheel's own tread irregularity (a flat, Eq. 8, whose
    /// `first_contact_m` is that wheel's position when the flat first meets
    /// the rail): empty, or one per wheel.
    pub treads: Vec<Irregularity>,
    /// Speed V, m/s.
    pub speed_m_per_s: f64,
    /// Leading wheel's start position, m (sleepers at kL).
    pub x_start_m: f64,
    /// Distance rolled, m.
    pub length_m: f64,
    /// Output sample spacing along the track, m.
    pub output_step_m: f64,
}

impl VehicleRun {
    /// Wheel `i`'s tread carries `flat` (the others none).
    pub fn with_flat_on(mut self, i: usize, flat: Irregularity) -> VehicleRun {
        let n = self.vehicle.len();
        self.treads = vec![Irregularity::None; n];
        if i < n {
            self.treads[i] = flat;
        }
        self
    }
}

/// What one wheel did.
#[derive(Debug, Clone, PartialEq)]
pub struct WheelSummary {
    /// Largest contact force, N.
    pub max_force_n: f64,
    /// The leading wheel's position at it, m.
    pub max_force_x_m: f64,
    /// Smallest contact force, N.
    pub min_force_n: f64,
    /// Static contact force W_i, N.
    pub static_force_n: f64,
    /// Largest rail displacement under the wheel, m.
    pub max_rail_displacement_m: f64,
    /// Static rail displacement under the wheel at the start, m.
    pub static_rail_displacement_m: f64,
    /// Contact losses (positions of the leading wheel).
    pub contact_losses: Vec<ContactLoss>,
}

/// The run's result: per wheel, its summary and, at every output point
/// (the leading wheel's position), its contact force, the rail under it and
/// its own displacement.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleResult {
    /// Per wheel, in the vehicle's order.
    pub wheels: Vec<WheelSummary>,
    /// Leading wheel's positions of the samples, m.
    pub x_m: Vec<f64>,
    /// Times of the samples, s.
    pub t_s: Vec<f64>,
    /// Contact force per wheel at each sample, N.
    pub force_n: Vec<Vec<f64>>,
    /// Rail displacement under each wheel at each sample, m.
    pub rail_m: Vec<Vec<f64>>,
    /// Each wheel's displacement at each sample, m, positive down.
    pub wheel_m: Vec<Vec<f64>>,
    /// Time steps.
    pub steps: u64,
    /// Solves with the factorised K_eff.
    pub solves: u64,
}

/// The vehicle's Newmark matrices (module docs): K_v,eff⁻¹ (dense, n or
/// n + 2 DOFs), M_v, C_v and the wheels' S.
struct VehicleNewmark {
    inv: DMatrix<f64>,
    m: DMatrix<f64>,
    c: DMatrix<f64>,
    s: DMatrix<f64>,
    loads: DVector<f64>,
    n: usize,
}

impl VehicleNewmark {
    fn new(v: &VehicleModel, dt: f64) -> Result<VehicleNewmark, ReferenceError> {
        let n = v.len();
        let dim = if v.bogie.is_some() { n + 2 } else { n };
        let mut m = DMatrix::<f64>::zeros(dim, dim);
        let mut k = DMatrix::<f64>::zeros(dim, dim);
        let mut c = DMatrix::<f64>::zeros(dim, dim);
        let mut loads = DVector::<f64>::zeros(dim);
        for (i, w) in v.wheels.iter().enumerate() {
            m[(i, i)] = w.unsprung_mass_kg;
            loads[i] = w.wheel_load_n;
        }
        if let Some(b) = &v.bogie {
            m[(n, n)] = b.frame_mass_kg;
            m[(n + 1, n + 1)] = b.pitch_inertia_kg_m2;
            let centre = v.frame_centre_m();
            // e_i = z + θ σ_i − x_i: T_i = (−1 at i, 1 at z, σ_i at θ);
            // K_v = k TᵀT, C_v = c TᵀT.
            for (i, w) in v.wheels.iter().enumerate() {
                let mut t = DVector::<f64>::zeros(dim);
                t[i] = -1.0;
                t[n] = 1.0;
                t[n + 1] = w.offset_m - centre;
                let tt = &t * t.transpose();
                k += &tt * b.primary_stiffness_n_per_m;
                c += &tt * b.primary_damping_n_s_per_m;
            }
        }
        let keff = &k + &c * (2.0 / dt) + &m * (4.0 / (dt * dt));
        let inv = keff.try_inverse().ok_or(ReferenceError::Singular)?;
        let s = inv.view((0, 0), (n, n)).into_owned();
        Ok(VehicleNewmark {
            inv,
            m,
            c,
            s,
            loads,
            n,
        })
    }

    /// R_v = M_v((4/Δt²) q + (4/Δt) q̇ + q̈) + C_v((2/Δt) q + q̇) + F.
    fn history(
        &self,
        q: &DVector<f64>,
        v: &DVector<f64>,
        a: &DVector<f64>,
        dt: f64,
    ) -> DVector<f64> {
        &self.m * (q * (4.0 / (dt * dt)) + v * (4.0 / dt) + a)
            + &self.c * (q * (2.0 / dt) + v)
            + &self.loads
    }

    /// q′ = K_v,eff⁻¹ (R_v − Bᵀ f), then the Newmark update of (q, q̇, q̈).
    fn advance(
        &self,
        r: &DVector<f64>,
        f: &[f64],
        dt: f64,
        q: &mut DVector<f64>,
        v: &mut DVector<f64>,
        a: &mut DVector<f64>,
    ) {
        let mut rhs = r.clone();
        for (i, fi) in f.iter().enumerate().take(self.n) {
            rhs[i] -= fi;
        }
        let qn = &self.inv * rhs;
        for i in 0..q.len() {
            let an = 4.0 / (dt * dt) * (qn[i] - q[i]) - 4.0 / dt * v[i] - a[i];
            v[i] += dt / 2.0 * (a[i] + an);
            a[i] = an;
            q[i] = qn[i];
        }
    }
}

/// Solves δ + 𝒮 φ(δ) = D, φ(δ) = C_H δ₊^{3/2}, for the contact forces
/// f = φ(δ) (module docs: Newton on ∇Ψ with a backtracking line search),
/// starting from `guess` (the last step's compressions).
fn contact_forces(
    c_h: f64,
    d: &DVector<f64>,
    s: &DMatrix<f64>,
    guess: &DVector<f64>,
) -> Option<Vec<f64>> {
    let n = d.len();
    let sinv = s.clone().try_inverse()?;
    let phi = |x: f64| c_h * x.max(0.0).powf(1.5);
    let big_phi = |x: f64| 0.4 * c_h * x.max(0.0).powf(2.5);
    let psi = |x: &DVector<f64>| {
        let sx = &sinv * x;
        0.5 * x.dot(&sx) - x.dot(&(&sinv * d)) + x.iter().map(|&v| big_phi(v)).sum::<f64>()
    };
    let mut x = guess.clone();
    let scale = d.amax().max(1e-12);
    for _ in 0..80 {
        let mut g = &sinv * (&x - d);
        let mut h = sinv.clone();
        for i in 0..n {
            g[i] += phi(x[i]);
            h[(i, i)] += 1.5 * c_h * x[i].max(0.0).sqrt();
        }
        let step = -h.cholesky()?.solve(&g);
        let slope = g.dot(&step);
        let p0 = psi(&x);
        let mut t = 1.0;
        while t > 1e-12 && psi(&(&x + &step * t)) > p0 + 1e-4 * t * slope {
            t *= 0.5;
        }
        x += &step * t;
        if (&step * t).amax() <= 1e-14 * scale {
            break;
        }
    }
    Some(x.iter().map(|&v| phi(v)).collect())
}

/// Runs the vehicle over the FE track with local supports (the sleeper at
/// kL takes `supports.at(k)`), telling `progress` the fraction done.
pub fn simulate_reference_vehicle(
    track: &Track,
    supports: &SupportOverrides,
    run: &VehicleRun,
    options: &ReferenceOptions,
    progress: &mut dyn FnMut(f64),
) -> Result<VehicleResult, ReferenceError> {
    track.validate()?;
    let parts = causal_parts(track)?;
    let veh = &run.vehicle;
    let nw = veh.len();
    finite_where(
        "vehicle.wheels",
        nw as f64,
        nw > 0,
        "needs at least one wheel",
    )?;
    finite_where(
        "treads",
        run.treads.len() as f64,
        run.treads.is_empty() || run.treads.len() == nw,
        "give none or one per wheel",
    )?;
    finite_where(
        "speed_m_per_s",
        run.speed_m_per_s,
        run.speed_m_per_s > 0.0,
        "must be > 0",
    )?;
    finite_where("length_m", run.length_m, run.length_m > 0.0, "must be > 0")?;
    finite_where("x_start_m", run.x_start_m, true, "must be finite")?;
    finite_where(
        "output_step_m",
        run.output_step_m,
        run.output_step_m > 0.0 && run.length_m / run.output_step_m < 1e7,
        "must be > 0 and give at most 10 million samples",
    )?;
    finite_where(
        "dt_s",
        options.dt_s,
        options.dt_s > 0.0,
        "must be a finite time step > 0",
    )?;
    let offsets: Vec<f64> = veh.wheels.iter().map(|w| w.offset_m).collect();
    let x_start = run.x_start_m;
    let s_last = offsets.iter().cloned().fold(0.0, f64::max);
    let mut setup = Setup::new(
        track,
        supports,
        &parts,
        (x_start - s_last, x_start + run.length_m),
        options,
    )?;
    let dt = options.dt_s;
    let vn = VehicleNewmark::new(veh, dt)?;

    let rail = run.rail.prepare()?;
    let treads: Vec<RailProfile> = if run.treads.is_empty() {
        vec![RailProfile::smooth(); nw]
    } else {
        run.treads
            .iter()
            .map(|t| t.prepare())
            .collect::<Result<_, _>>()?
    };
    let r_at = |i: usize, x: f64| {
        let xi = x - offsets[i];
        rail.r_m(xi) + treads[i].r_m(xi)
    };
    let c_h = veh.contact.c_h_n_per_m15();
    let loads: Vec<f64> = veh.wheels.iter().map(|w| w.wheel_load_n).collect();
    let delta0: Vec<f64> = loads
        .iter()
        .map(|&w| veh.contact.static_compression_m(w))
        .collect::<Result<_, _>>()?;
    let n = setup.fe.n_dof;
    let contact = |setup: &Setup, x: f64, i: usize| setup.contact(x - offsets[i]);

    // Static equilibrium at x_start: K u = Σ_i N_iᵀ W_i.
    let loaded: Vec<(Contact4, f64)> = (0..nw)
        .map(|i| (contact(&setup, x_start, i), loads[i]))
        .collect();
    let (mut u, y_static) = setup.static_state(&loaded);
    let x0: Vec<f64> = (0..nw)
        .map(|i| y_static[i] + delta0[i] + r_at(i, x_start))
        .collect();
    let mut v = vec![0.0; n];
    let mut a = vec![0.0; n];
    let dim = vn.m.nrows();
    let (mut q, mut qv, mut qa) = (
        DVector::<f64>::zeros(dim),
        DVector::<f64>::zeros(dim),
        DVector::<f64>::zeros(dim),
    );
    let mut f = loads.clone();
    let mut y = y_static.clone();
    let mut delta = DVector::from_vec(delta0.clone());

    let mut cached: Vec<Option<(usize, [Vec<f64>; 4])>> = (0..nw).map(|_| None).collect();

    let speed = run.speed_m_per_s;
    let steps = (run.length_m / speed / dt).ceil() as u64;
    let grid = (x_start, run.length_m, run.output_step_m);
    let mut next_out = 0usize;
    let mut out = VehicleResult {
        wheels: Vec::new(),
        x_m: Vec::new(),
        t_s: Vec::new(),
        force_n: vec![Vec::new(); nw],
        rail_m: vec![Vec::new(); nw],
        wheel_m: vec![Vec::new(); nw],
        steps,
        solves: 0,
    };
    let mut contacts: Vec<ContactTrack> = (0..nw).map(|_| ContactTrack::new()).collect();
    let mut ext: Vec<Extremes> = (0..nw)
        .map(|i| Extremes::starting_at(x_start, f[i], y[i], x0[i]))
        .collect();
    let (mut t_prev, mut x_prev) = (0.0, x_start);
    let mut f_prev = f.clone();
    let mut y_prev = y.clone();
    let mut xw_prev = x0.clone();
    let mut xw = x0.clone();
    let mut d_prev = delta0.clone();
    let mut work = vec![0.0; n];
    let mut u_new = vec![0.0; n];
    let mut g = vec![vec![0.0; n]; nw];
    let report_every = (steps / 100).max(1);
    for step in 1..=steps {
        if step % report_every == 0 {
            progress(step as f64 / steps as f64);
        }
        let t = step as f64 * dt;
        let x = x_start + speed * t;
        let cps: Vec<Contact4> = (0..nw).map(|i| contact(&setup, x, i)).collect();
        for (i, cp) in cps.iter().enumerate() {
            if cached[i].as_ref().is_none_or(|(e, _)| *e != cp.element) {
                cached[i] = Some((cp.element, unit_solves(&setup.nm.keff, n, cp.dofs)));
                out.solves += 4;
            }
        }
        let rhs = setup.free_step(&u, &v, &a, &mut work);
        out.solves += 1;
        // g_j = Σ_k N_jk col_jk, and the flexibility H_ij = N_i · g_j + δ_ij b_i.
        for (j, cp) in cps.iter().enumerate() {
            let cols = match &cached[j] {
                Some((_, c)) => c,
                None => return Err(ReferenceError::Singular),
            };
            for (idx, gv) in g[j].iter_mut().enumerate() {
                *gv = (0..4).map(|k| cp.n[k] * cols[k][idx]).sum();
            }
        }
        let hflex = DMatrix::from_fn(nw, nw, |i, j| {
            let b = if i == j { cps[i].bubble } else { 0.0 };
            dot4(&cps[i], &g[j]) + b
        });
        let y0: Vec<f64> = cps.iter().map(|cp| dot4(cp, &rhs)).collect();
        let r: Vec<f64> = (0..nw).map(|i| r_at(i, x)).collect();
        let rv = vn.history(&q, &qv, &qa, dt);
        let big_a = vn.inv.view((0, 0), (nw, dim)) * &rv;
        let d = DVector::from_fn(nw, |i, _| x0[i] + big_a[i] - y0[i] - r[i]);
        let s_all = &vn.s + &hflex;
        let fnew: Vec<f64> = if nw == 1 {
            vec![contact_force(c_h, d[0], s_all[(0, 0)])]
        } else {
            contact_forces(c_h, &d, &s_all, &delta).ok_or(ReferenceError::NonFinite { t_s: t })?
        };
        for (idx, un) in u_new.iter_mut().enumerate() {
            *un = rhs[idx] + (0..nw).map(|j| fnew[j] * g[j][idx]).sum::<f64>();
        }
        setup.advance(&u_new, &mut u, &mut v, &mut a);
        vn.advance(&rv, &fnew, dt, &mut q, &mut qv, &mut qa);
        f = fnew;
        for i in 0..nw {
            y[i] = y0[i] + (0..nw).map(|j| hflex[(i, j)] * f[j]).sum::<f64>();
            xw[i] = x0[i] + q[i];
            delta[i] = xw[i] - y[i] - r[i];
            if !(xw[i].is_finite() && y[i].is_finite() && f[i].is_finite()) {
                return Err(ReferenceError::NonFinite { t_s: t });
            }
            contacts[i].step(f[i], (t_prev, x_prev, d_prev[i]), (t, x, delta[i]));
            ext[i].update(x, f[i], y[i], xw[i]);
        }
        samples_due(&mut next_out, grid, x_prev, x, |xo, s| {
            let lerp = |p: f64, q: f64| p + s * (q - p);
            out.x_m.push(xo);
            out.t_s.push(lerp(t_prev, t));
            for i in 0..nw {
                out.force_n[i].push(lerp(f_prev[i], f[i]));
                out.rail_m[i].push(lerp(y_prev[i], y[i]));
                out.wheel_m[i].push(lerp(xw_prev[i], xw[i]));
            }
        });
        t_prev = t;
        x_prev = x;
        f_prev.clone_from(&f);
        y_prev.clone_from(&y);
        xw_prev.clone_from(&xw);
        d_prev = delta.iter().cloned().collect();
    }
    out.wheels = (0..nw)
        .map(|i| {
            ext[i].wheel_summary(
                loads[i],
                y_static[i],
                std::mem::take(&mut contacts[i].losses),
            )
        })
        .collect();
    Ok(out)
}

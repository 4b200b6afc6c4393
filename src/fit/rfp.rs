//! The paper's rational-fraction-polynomial fit of one section
//! (Sects. 2.3.3 b, 2.3.4 b, 2.3.5): an `invfreqs`-like fit of B/A,
//!
//! 1. Levy's linearisation: min Σ_k wt_k |B(s̃_k) − h_k A(s̃_k)|² (linear in
//!    the coefficients, A monic);
//! 2. damped Gauss–Newton iterations on the output error of Eq. (2),
//!    min Σ_k wt_k |h_k − B(s̃_k)/A(s̃_k)|², with step halving;
//! 3. stability forced as in the paper: whenever A has roots with Re ≥ 0 their
//!    real parts change sign, B is refitted with that A, and Gauss–Newton
//!    starts again from there.
//!
//! Everything is in the normalised variable s̃ = s/ω_ref and h̃ = α/α_ref.
//! The static value is imposed exactly through b_m = h̃(0)·a_n (so
//! B(0)/A(0) = h̃(0)); with `direct` the numerator has degree n, otherwise n − 1.

use super::FitStatus;
use super::data::Prepared;
use super::linalg::{lstsq, put_complex};
use super::polynomial::{horner, monic_roots, poly_from_roots};
use super::vector_fit::STABILITY_FLOOR;
use crate::C64;
use nalgebra::{DMatrix, DVector};

/// Maximum number of step halvings in one damped Gauss–Newton iteration
/// (invfreqs uses a similar small cap).
const MAX_HALVINGS: usize = 12;

/// Settings of one RFP fit (from [`super::RfpGaOptions`]).
#[derive(Debug, Clone, Copy)]
pub(crate) struct RfpSettings {
    pub order: usize,
    pub direct: bool,
    pub gn_iterations: usize,
    pub gn_tolerance: f64,
    pub stability_restarts: usize,
}

/// A fitted section in normalised polynomial form.
#[derive(Debug, Clone)]
pub(crate) struct RfpFit {
    /// Monic denominator, descending, length n + 1.
    pub a: Vec<f64>,
    /// Numerator, descending, length m + 1.
    pub b: Vec<f64>,
    pub status: FitStatus,
    pub iterations: usize,
}

impl RfpFit {
    /// ‖(a₁…a_n, b₀…b_m)‖₂ in normalised units: the paper's second GA
    /// objective (magnitude of the polynomial coefficients).
    pub fn coefficient_norm(&self) -> f64 {
        self.a[1..]
            .iter()
            .chain(&self.b)
            .map(|v| v * v)
            .sum::<f64>()
            .sqrt()
    }

    /// Normalised model values at the lines.
    pub fn eval_all(&self, s: &[C64]) -> Vec<C64> {
        s.iter()
            .map(|&z| horner(&self.b, z) / horner(&self.a, z))
            .collect()
    }
}

/// Precomputed powers s̃_k^i, i = 0..=n, for one line.
struct Lines {
    pow: Vec<Vec<C64>>,
}

impl Lines {
    fn new(s: &[C64], n: usize) -> Self {
        let pow = s
            .iter()
            .map(|&z| {
                let mut v = Vec::with_capacity(n + 1);
                let mut p = C64::new(1.0, 0.0);
                for _ in 0..=n {
                    v.push(p);
                    p *= z;
                }
                v
            })
            .collect();
        Lines { pow }
    }
}

/// Layout of the unknown vector θ = (b₀ … b_{m−1}[, b_m], a₁ … a_n).
struct Layout {
    n: usize,
    m: usize,
    /// Static target h̃(0) if b_m is tied to a_n.
    dc: Option<f64>,
}

impl Layout {
    fn nb_free(&self) -> usize {
        if self.dc.is_some() {
            self.m
        } else {
            self.m + 1
        }
    }
    fn len(&self) -> usize {
        self.nb_free() + self.n
    }
    fn unpack(&self, th: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let nb = self.nb_free();
        let mut a = Vec::with_capacity(self.n + 1);
        a.push(1.0);
        a.extend_from_slice(&th[nb..]);
        let mut b = th[..nb].to_vec();
        if let Some(h0) = self.dc {
            b.push(h0 * a[self.n]);
        }
        (a, b)
    }
    fn pack(&self, a: &[f64], b: &[f64]) -> Vec<f64> {
        let nb = self.nb_free();
        let mut th = b[..nb].to_vec();
        th.extend_from_slice(&a[1..]);
        th
    }
}

fn weighted_error(h: &[C64], w: &[f64], lines: &Lines, a: &[f64], b: &[f64]) -> f64 {
    let (n, m) = (a.len() - 1, b.len() - 1);
    let mut e = 0.0;
    for ((hk, &wk), pw) in h.iter().zip(w).zip(&lines.pow) {
        if wk == 0.0 {
            continue;
        }
        let av: C64 = (0..=n).map(|i| pw[n - i] * a[i]).sum();
        let bv: C64 = (0..=m).map(|i| pw[m - i] * b[i]).sum();
        e += (wk * (hk - bv / av).norm()).powi(2);
    }
    e
}

/// Roots of A, or `None` if they cannot be computed.
fn is_stable(a: &[f64]) -> Option<(bool, Vec<C64>)> {
    let r = monic_roots(a)?;
    let ok = r
        .iter()
        .all(|z| z.re < -STABILITY_FLOOR * z.norm().max(1e-3) * 0.5);
    Some((ok, r))
}

/// Reflects unstable roots of A (Re → −|Re|, with the stability floor).
fn reflect(roots: &[C64]) -> Vec<f64> {
    let r: Vec<C64> = roots
        .iter()
        .map(|z| {
            let re = -(z.re.abs().max(STABILITY_FLOOR * z.norm().max(1e-3)));
            C64::new(re, z.im)
        })
        .collect();
    poly_from_roots(&r)
}

/// With A fixed, the output error is linear in B: weighted LS for the free
/// numerator coefficients.
fn refit_b(h: &[C64], w: &[f64], lines: &Lines, lay: &Layout, a: &[f64]) -> Option<Vec<f64>> {
    let (n, m) = (lay.n, lay.m);
    let nb = lay.nb_free();
    let k = h.len();
    let mut mat = DMatrix::<f64>::zeros(2 * k, nb);
    let mut rhs = DVector::<f64>::zeros(2 * k);
    for (kk, ((hk, &wk), pw)) in h.iter().zip(w).zip(&lines.pow).enumerate() {
        if wk == 0.0 {
            continue;
        }
        let av: C64 = (0..=n).map(|i| pw[n - i] * a[i]).sum();
        let inv = av.inv() * wk;
        for i in 0..nb {
            put_complex(&mut mat, kk, i, pw[m - i] * inv);
        }
        let mut r = hk * wk;
        if let Some(h0) = lay.dc {
            r -= inv * (h0 * a[n]);
        }
        rhs[2 * kk] = r.re;
        rhs[2 * kk + 1] = r.im;
    }
    let x = lstsq(mat, &rhs)?;
    let mut b: Vec<f64> = x.iter().cloned().collect();
    if let Some(h0) = lay.dc {
        b.push(h0 * a[n]);
    }
    Some(b)
}

/// Fits section j with amplitude weights `w` (the relative weights times the
/// GA's binary mask). `None` if the data selected cannot determine the fit.
pub(crate) fn fit_section(
    prep: &Prepared,
    j: usize,
    w: &[f64],
    set: &RfpSettings,
) -> Option<RfpFit> {
    let n = set.order;
    let m = if set.direct { n } else { n.saturating_sub(1) };
    let h = &prep.h[j];
    let lay = Layout {
        n,
        m,
        dc: prep.dc[j].as_ref().map(|d| d.target),
    };
    let used = w.iter().filter(|&&x| x > 0.0).count();
    let eqs = (2 * used).saturating_sub(usize::from(
        prep.has_dc() && w.first().is_some_and(|&x| x > 0.0),
    ));
    if eqs < lay.len() + 1 {
        return None;
    }
    let lines = Lines::new(&prep.s, n.max(m));
    let k = h.len();
    let p = lay.len();
    let nb = lay.nb_free();

    // 1. Levy: Σ b_i s^{m−i} − h Σ_{j≥1} a_j s^{n−j} = h sⁿ  (b_m = h0·a_n tied).
    let mut mat = DMatrix::<f64>::zeros(2 * k, p);
    let mut rhs = DVector::<f64>::zeros(2 * k);
    for (kk, ((hk, &wk), pw)) in h.iter().zip(w).zip(&lines.pow).enumerate() {
        if wk == 0.0 {
            continue;
        }
        for i in 0..nb {
            put_complex(&mut mat, kk, i, pw[m - i] * wk);
        }
        for jj in 1..=n {
            let mut v = -(hk * pw[n - jj]);
            if let (true, Some(h0)) = (jj == n, lay.dc) {
                v += h0;
            }
            put_complex(&mut mat, kk, nb + jj - 1, v * wk);
        }
        let r = hk * pw[n] * wk;
        rhs[2 * kk] = r.re;
        rhs[2 * kk + 1] = r.im;
    }
    let th0 = lstsq(mat, &rhs)?;
    let (mut a, mut b) = lay.unpack(th0.as_slice());

    // Stabilise the Levy denominator and refit B.
    let (ok, roots) = is_stable(&a)?;
    if !ok {
        a = reflect(&roots);
        b = refit_b(h, w, &lines, &lay, &a)?;
    }
    let mut err = weighted_error(h, w, &lines, &a, &b);
    if !err.is_finite() {
        return None;
    }

    // 2. Damped Gauss–Newton on the output error.
    let mut status = FitStatus::IterationLimit;
    let mut restarts = 0;
    let mut it = 0;
    let mut jac = DMatrix::<f64>::zeros(2 * k, p);
    let mut res = DVector::<f64>::zeros(2 * k);
    while it < set.gn_iterations {
        it += 1;
        jac.fill(0.0);
        res.fill(0.0);
        for (kk, ((hk, &wk), pw)) in h.iter().zip(w).zip(&lines.pow).enumerate() {
            if wk == 0.0 {
                continue;
            }
            let av: C64 = (0..=n).map(|i| pw[n - i] * a[i]).sum();
            let bv: C64 = (0..=m).map(|i| pw[m - i] * b[i]).sum();
            let ia = av.inv();
            let g = bv * ia;
            let e = (hk - g) * wk;
            res[2 * kk] = e.re;
            res[2 * kk + 1] = e.im;
            for i in 0..nb {
                put_complex(&mut jac, kk, i, pw[m - i] * ia * wk);
            }
            let ga = -g * ia;
            for jj in 1..=n {
                let mut d = ga * pw[n - jj];
                if let (true, Some(h0)) = (jj == n, lay.dc) {
                    d += ia * h0;
                }
                put_complex(&mut jac, kk, nb + jj - 1, d * wk);
            }
        }
        let Some(delta) = lstsq(jac.clone(), &res) else {
            break;
        };
        let th = lay.pack(&a, &b);
        let mut mu = 1.0;
        let mut accepted = None;
        for _ in 0..MAX_HALVINGS {
            let trial: Vec<f64> = th
                .iter()
                .zip(delta.iter())
                .map(|(t, d)| t + mu * d)
                .collect();
            let (ta, tb) = lay.unpack(&trial);
            if let Some((ok, roots)) = is_stable(&ta) {
                let cand = if ok {
                    Some((ta, tb))
                } else if restarts < set.stability_restarts {
                    // The paper's restart: flip the unstable poles, refit B,
                    // and continue Gauss–Newton from there.
                    let ra = reflect(&roots);
                    refit_b(h, w, &lines, &lay, &ra).map(|rb| (ra, rb))
                } else {
                    None
                };
                if let Some((ca, cb)) = cand {
                    let ce = weighted_error(h, w, &lines, &ca, &cb);
                    if ce.is_finite() && ce < err {
                        if !ok {
                            restarts += 1;
                        }
                        accepted = Some((ca, cb, ce));
                        break;
                    }
                }
            }
            mu *= 0.5;
        }
        match accepted {
            Some((ca, cb, ce)) => {
                let rel = (err - ce) / err.max(1e-300);
                a = ca;
                b = cb;
                err = ce;
                if rel < set.gn_tolerance {
                    status = FitStatus::Converged;
                    break;
                }
            }
            None => {
                // No descent step: a (local) minimum of the output error.
                status = FitStatus::Converged;
                break;
            }
        }
    }
    Some(RfpFit {
        a,
        b,
        status,
        iterations: it,
    })
}

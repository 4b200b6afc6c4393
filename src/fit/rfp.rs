//! The paper's rational-fraction-polynomial fit of one section
//! (Sects. 2.3.3 b, 2.3.4 b, 2.3.5): an `invfreqs`-like fit of B/A,
//!
//! 1. Levy's linearisation: min Σ_k wt_k |B(s̃_k) − h_k A(s̃_k)|² (linear in
//!    the coefficients, A monic), then a few Sanathanan–Koerner re-weightings
//!    wt_k/|A_prev(s̃_k)|² that remove Levy's |A|² bias (not in the paper or
//!    invfreqs: without them Gauss–Newton from Levy's start often stalls in a
//!    poor minimum at orders ≥ 8; each is kept only if it lowers the output
//!    error, so they never make the start worse);
//! 2. damped Gauss–Newton iterations on the output error of Eq. (2),
//!    min Σ_k wt_k |h_k − B(s̃_k)/A(s̃_k)|², with step halving;
//! 3. stability forced as in the paper: whenever A has roots with Re ≥ 0 their
//!    real parts change sign, B is refitted with that A, and Gauss–Newton
//!    starts again from there.
//!
//! Everything is in the normalised variable s̃ = s/ω_ref and h̃ = α/α_ref.
//! The static value is imposed exactly through b_m = h̃(0)·a_n (so
//! B(0)/A(0) = h̃(0)); with `direct` the numerator has degree n, otherwise n − 1.

use super::data::Prepared;
use super::linalg::{lstsq, put_complex};
use super::polynomial::{horner, monic_roots, poly_from_roots};
use super::stability::{self, Margin, is_decayed};
use super::status::FitStatus;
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
    pub sk_iterations: usize,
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

/// Roots of A and whether all count as stable (with the margin), or `None`
/// if they cannot be computed.
fn is_stable(a: &[f64], m: Margin) -> Option<(bool, Vec<C64>)> {
    let r = monic_roots(a)?;
    let ok = r.iter().all(|&z| is_decayed(z, m));
    Some((ok, r))
}

/// The paper's stabilisation: the real parts of unstable roots of A change
/// sign (at least to the margin), and A is rebuilt from the roots.
fn reflect(roots: &[C64], m: Margin) -> Vec<f64> {
    let r: Vec<C64> = roots.iter().map(|&z| stability::reflect(z, m)).collect();
    poly_from_roots(&r)
}

/// With A fixed, the output error is linear in B: weighted LS for the free
/// numerator coefficients.
fn refit_b(h: &[C64], w: &[f64], lines: &Lines, lay: &Layout, a: &[f64]) -> Option<Vec<f64>> {
    let (n, m) = (lay.n, lay.m);
    let nb = lay.nb_free();
    let k = w.iter().filter(|&&x| x != 0.0).count();
    let mut mat = DMatrix::<f64>::zeros(2 * k, nb);
    let mut rhs = DVector::<f64>::zeros(2 * k);
    for (kk, (hk, wk, pw)) in weighted(h, w, lines).enumerate() {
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

/// The lines with non-zero weight (the GA masks many out): response,
/// weight and powers of s̃, the rows of the least-squares problems.
fn weighted<'a>(
    h: &'a [C64],
    w: &'a [f64],
    lines: &'a Lines,
) -> impl Iterator<Item = (&'a C64, f64, &'a Vec<C64>)> {
    h.iter()
        .zip(w)
        .zip(&lines.pow)
        .filter(|((_, wk), _)| **wk != 0.0)
        .map(|((hk, &wk), pw)| (hk, wk, pw))
}

/// Levy's linearised (equation-error) fit:
/// min Σ_k (w_k |B(s̃_k) − h_k A(s̃_k)|)² with A monic and b_m = h̃(0)·a_n,
/// i.e. Σ b_i s^{m−i} − h Σ_{j≥1} a_j s^{n−j} = h sⁿ in the least-squares sense.
fn levy(h: &[C64], w: &[f64], lines: &Lines, lay: &Layout) -> Option<(Vec<f64>, Vec<f64>)> {
    let (n, m) = (lay.n, lay.m);
    let k = w.iter().filter(|&&x| x != 0.0).count();
    let p = lay.len();
    let nb = lay.nb_free();
    // Only lines with non-zero weight get rows (the GA masks many out).
    let mut mat = DMatrix::<f64>::zeros(2 * k, p);
    let mut rhs = DVector::<f64>::zeros(2 * k);
    for (kk, (hk, wk, pw)) in weighted(h, w, lines).enumerate() {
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
    let th = lstsq(mat, &rhs)?;
    Some(lay.unpack(th.as_slice()))
}

/// Solves the column-equilibrated normal equations (D JᵀJ D + εI) y = D Jᵀe,
/// Δ = D y, by Cholesky (upper triangle of JᵀJ given, row-major p×p). The
/// tiny ridge ε only guards against exact singularity; the step-halving line
/// search makes an inexact step harmless.
fn solve_normal(jtj: &[f64], jte: &[f64], p: usize) -> Option<Vec<f64>> {
    /// Ridge relative to the unit diagonal of the equilibrated matrix.
    const RIDGE: [f64; 3] = [1e-14, 1e-10, 1e-6];
    let d: Vec<f64> = (0..p)
        .map(|i| {
            let v = jtj[i * p + i];
            if v > 0.0 && v.is_finite() {
                1.0 / v.sqrt()
            } else {
                0.0
            }
        })
        .collect();
    for ridge in RIDGE {
        let m = DMatrix::<f64>::from_fn(p, p, |i, j| {
            let (lo, hi) = if i <= j { (i, j) } else { (j, i) };
            let v = jtj[lo * p + hi] * d[i] * d[j];
            if i == j {
                v + ridge + if d[i] == 0.0 { 1.0 } else { 0.0 }
            } else {
                v
            }
        });
        if m.iter().any(|v| !v.is_finite()) {
            return None;
        }
        if let Some(ch) = m.cholesky() {
            let rhs = DVector::<f64>::from_iterator(p, (0..p).map(|i| jte[i] * d[i]));
            let y = ch.solve(&rhs);
            let x: Vec<f64> = (0..p).map(|i| y[i] * d[i]).collect();
            if x.iter().all(|v| v.is_finite()) {
                return Some(x);
            }
        }
    }
    None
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

    // 1. Levy, then Sanathanan–Koerner re-weightings w/|A_prev| (each
    //    stabilised); the best output error seeds Gauss–Newton.
    let (mut a, mut b) = levy(h, w, &lines, &lay)?;
    let (ok, roots) = is_stable(&a, prep.margin)?;
    if !ok {
        a = reflect(&roots, prep.margin);
        b = refit_b(h, w, &lines, &lay, &a)?;
    }
    let mut err = weighted_error(h, w, &lines, &a, &b);
    let mut ws = vec![0.0; k];
    for _ in 0..set.sk_iterations {
        for ((wsk, &wk), pw) in ws.iter_mut().zip(w).zip(&lines.pow) {
            let av: C64 = (0..=n).map(|i| pw[n - i] * a[i]).sum();
            *wsk = wk / av.norm().max(1e-300);
        }
        let Some((mut ta, mut tb)) = levy(h, &ws, &lines, &lay) else {
            break;
        };
        let Some((ok, roots)) = is_stable(&ta, prep.margin) else {
            break;
        };
        if !ok {
            ta = reflect(&roots, prep.margin);
            match refit_b(h, w, &lines, &lay, &ta) {
                Some(rb) => tb = rb,
                None => break,
            }
        }
        let te = weighted_error(h, w, &lines, &ta, &tb);
        if !(te.is_finite() && te < err) {
            break;
        }
        a = ta;
        b = tb;
        err = te;
    }
    if !err.is_finite() {
        return None;
    }
    let p = lay.len();
    let nb = lay.nb_free();

    // 2. Damped Gauss–Newton on the output error.
    let mut status = FitStatus::IterationLimit;
    let mut restarts = 0;
    let mut it = 0;
    let mut jtj = vec![0.0; p * p];
    let mut jte = vec![0.0; p];
    let mut row_re = vec![0.0; p];
    let mut row_im = vec![0.0; p];
    while it < set.gn_iterations {
        it += 1;
        // Normal equations JᵀJ Δ = Jᵀe of the real-stacked output error,
        // accumulated line by line (upper triangle).
        jtj.fill(0.0);
        jte.fill(0.0);
        for ((hk, &wk), pw) in h.iter().zip(w).zip(&lines.pow) {
            if wk == 0.0 {
                continue;
            }
            let av: C64 = (0..=n).map(|i| pw[n - i] * a[i]).sum();
            let bv: C64 = (0..=m).map(|i| pw[m - i] * b[i]).sum();
            let ia = av.inv();
            let g = bv * ia;
            let e = (hk - g) * wk;
            for i in 0..nb {
                let d = pw[m - i] * ia * wk;
                row_re[i] = d.re;
                row_im[i] = d.im;
            }
            let ga = -g * ia;
            for jj in 1..=n {
                let mut d = ga * pw[n - jj];
                if let (true, Some(h0)) = (jj == n, lay.dc) {
                    d += ia * h0;
                }
                let d = d * wk;
                row_re[nb + jj - 1] = d.re;
                row_im[nb + jj - 1] = d.im;
            }
            for i in 0..p {
                let (ri, ii) = (row_re[i], row_im[i]);
                jte[i] += ri * e.re + ii * e.im;
                let rowp = &mut jtj[i * p..(i + 1) * p];
                for j in i..p {
                    rowp[j] += ri * row_re[j] + ii * row_im[j];
                }
            }
        }
        let Some(delta) = solve_normal(&jtj, &jte, p) else {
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
            if let Some((ok, roots)) = is_stable(&ta, prep.margin) {
                let cand = if ok {
                    Some((ta, tb))
                } else if restarts < set.stability_restarts {
                    // The paper's restart: flip the unstable poles, refit B,
                    // and continue Gauss–Newton from there.
                    let ra = reflect(&roots, prep.margin);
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

//! Relaxed vector fitting with poles common to all sections
//! (Gustavsen & Semlyen 1999; relaxation after Gustavsen 2006; the
//! section-wise QR compression of "fast VF", Deschrijver et al. 2008).
//!
//! In the normalised variable s̃ = s/ω_ref, each pole-relocation step solves,
//! for all sections j at once, the linearised problem
//!
//! ```text
//! w_jk [ Σ_i c_ji φ_i(s̃_k) + d_j − h_jk (Σ_i c̃_i φ_i(s̃_k) + d̃) ] ≈ 0,
//! Re Σ_k (Σ_i c̃_i φ_i(s̃_k) + d̃) = K                      (relaxation)
//! ```
//!
//! with the real basis φ = 1/(s̃−a) for a real pole a and
//! φ′ = 1/(s̃−p) + 1/(s̃−p̄), φ″ = i/(s̃−p) − i/(s̃−p̄) for a pair p, so all
//! unknowns are real (complex pairs handled as real 2×2 blocks). The new
//! poles are the zeros of σ(s̃) = d̃ + Σ c̃_i φ_i, i.e. the eigenvalues of
//! Λ − b c̃ᵀ/d̃ (Λ real block diagonal, b = 1 or [2, 0]); unstable ones are
//! reflected into the left half-plane after every step. Residues then come
//! from a linear LS fit per section with the static value as an exact
//! equality constraint.

use super::data::Prepared;
use super::error::FitError;
use super::linalg::{self, lstsq, put_complex, qr_compress};
use super::stability::{Margin, reflect};
use super::status::FitStatus;
use crate::C64;
use nalgebra::{DMatrix, DVector};

/// Bounds on |d̃| outside which d̃ is fixed instead of free (vectfit3's
/// TOLlow/TOLhigh, loosened because our data are normalised to O(1)).
const D_TILDE_LOW: f64 = 1e-8;
const D_TILDE_HIGH: f64 = 1e8;

/// A pole set in normalised units (p̃ = p/ω_ref).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Poles {
    /// Real poles.
    pub real: Vec<f64>,
    /// Pairs, positive-imaginary member.
    pub pairs: Vec<C64>,
}

impl Poles {
    pub fn order(&self) -> usize {
        self.real.len() + 2 * self.pairs.len()
    }

    /// Reflects unstable (or too slowly decaying) poles into the left
    /// half-plane: Re p → −max(|Re p|, margin), see [`reflect`].
    pub fn stabilise(&mut self, m: Margin) {
        for a in &mut self.real {
            *a = reflect(C64::new(*a, 0.0), m).re;
        }
        for p in &mut self.pairs {
            *p = reflect(*p, m);
        }
    }

    /// Splits eigenvalues of a real matrix into real poles and pairs.
    pub fn from_eigenvalues(ev: &[C64]) -> Poles {
        let mut real = Vec::new();
        let mut pos = Vec::new();
        let mut neg = 0usize;
        for &z in ev {
            if z.im > 0.0 {
                pos.push(z);
            } else if z.im < 0.0 {
                neg += 1;
            } else {
                real.push(z.re);
            }
        }
        if neg != pos.len() {
            // Should not happen for a real matrix; fall back to a tolerance.
            real.clear();
            pos.clear();
            for &z in ev {
                if z.im.abs() <= 1e-12 * z.norm().max(1e-300) {
                    real.push(z.re);
                } else if z.im > 0.0 {
                    pos.push(z);
                }
            }
        }
        real.sort_by(|a, b| b.total_cmp(a));
        pos.sort_by(|a, b| a.im.total_cmp(&b.im));
        Poles { real, pairs: pos }
    }

    /// Largest relative change against another pole set (∞ if the
    /// real/complex split differs).
    pub fn change(&self, other: &Poles) -> f64 {
        if self.real.len() != other.real.len() || self.pairs.len() != other.pairs.len() {
            return f64::INFINITY;
        }
        let mut a = self.real.clone();
        let mut b = other.real.clone();
        a.sort_by(f64::total_cmp);
        b.sort_by(f64::total_cmp);
        let mut d = 0.0_f64;
        for (x, y) in a.iter().zip(&b) {
            d = d.max((x - y).abs() / y.abs().max(1e-300));
        }
        let mut pa = self.pairs.clone();
        let mut pb = other.pairs.clone();
        pa.sort_by(|x, y| x.im.total_cmp(&y.im));
        pb.sort_by(|x, y| x.im.total_cmp(&y.im));
        for (x, y) in pa.iter().zip(&pb) {
            d = d.max((x - y).norm() / y.norm().max(1e-300));
        }
        d
    }

    /// Values of the real basis functions at s̃ (length = order).
    #[inline]
    pub fn basis_into(&self, s: C64, out: &mut [C64]) {
        let nr = self.real.len();
        for (o, &a) in out.iter_mut().zip(&self.real) {
            *o = (s - a).inv();
        }
        let i = C64::new(0.0, 1.0);
        for (q, &p) in self.pairs.iter().enumerate() {
            let u = (s - p).inv();
            let v = (s - p.conj()).inv();
            out[nr + 2 * q] = u + v;
            out[nr + 2 * q + 1] = i * (u - v);
        }
    }
}

/// Default starting poles for order n: ⌊n/2⌋ lightly damped pairs
/// (Re = −Im/100) log-spaced in Im from the lowest positive line to ω_ref,
/// plus one real pole at the lowest positive line if n is odd
/// (Gustavsen & Semlyen's recommendation, log spacing for the wide band).
pub(crate) fn initial_poles(prep: &Prepared, order: usize) -> Poles {
    let lo = prep
        .s
        .iter()
        .map(|z| z.im)
        .find(|&w| w > 0.0)
        .unwrap_or(1e-3)
        .clamp(1e-4, 0.5);
    let np = order / 2;
    let mut pairs = Vec::with_capacity(np);
    for q in 0..np {
        let t = if np == 1 {
            0.5
        } else {
            q as f64 / (np - 1) as f64
        };
        let beta = lo * (1.0 / lo).powf(t);
        pairs.push(C64::new(-beta / 100.0, beta));
    }
    let real = if order % 2 == 1 {
        vec![-lo]
    } else {
        Vec::new()
    };
    Poles { real, pairs }
}

/// Outcome of a vector fit in normalised units.
#[derive(Debug, Clone)]
pub(crate) struct VfOutcome {
    pub poles: Poles,
    /// Per section: basis coefficients (order) and direct term, normalised.
    pub coefs: Vec<(Vec<f64>, f64)>,
    pub iterations: usize,
    pub status: FitStatus,
}

/// One pole-relocation step for all sections; returns the new (stabilised)
/// poles.
fn relocate(prep: &Prepared, poles: &Poles, direct: bool) -> Result<Poles, FitError> {
    let n = poles.order();
    let nd = usize::from(direct);
    let k = prep.lines();
    let cols = 2 * n + nd + 1;
    let off = n + nd;
    let mut phi = vec![C64::new(0.0, 0.0); n];
    let mut stacked: Vec<DMatrix<f64>> = Vec::with_capacity(prep.sections());
    let mut scale2 = 0.0;
    for j in 0..prep.sections() {
        let mut m = DMatrix::<f64>::zeros(2 * k, cols);
        for (kk, &s) in prep.s.iter().enumerate() {
            poles.basis_into(s, &mut phi);
            let w = prep.w[j][kk];
            let h = prep.h[j][kk];
            scale2 += (w * h.norm()).powi(2);
            for (i, &p) in phi.iter().enumerate() {
                put_complex(&mut m, kk, i, p * w);
                put_complex(&mut m, kk, off + i, -(p * h) * w);
            }
            if direct {
                put_complex(&mut m, kk, n, C64::new(w, 0.0));
            }
            put_complex(&mut m, kk, off + n, -h * w);
        }
        let zero = DVector::zeros(2 * k);
        let (r, _) = qr_compress(m, &zero).ok_or(FitError::Numerical {
            stage: "vector fitting: QR of a section",
        })?;
        let rows = r.nrows();
        if rows > off {
            stacked.push(r.view((off, off), (rows - off, n + 1)).into_owned());
        }
    }
    let total: usize = stacked.iter().map(|m| m.nrows()).sum();
    // Relaxation row: Re Σ_k σ(s̃_k) = K, scaled like the data rows.
    let scale = scale2.sqrt() / k as f64;
    let mut relax = vec![0.0; n + 1];
    for &s in &prep.s {
        poles.basis_into(s, &mut phi);
        for (i, p) in phi.iter().enumerate() {
            relax[i] += p.re;
        }
        relax[n] += 1.0;
    }
    let mut a = DMatrix::<f64>::zeros(total + 1, n + 1);
    let mut row = 0;
    for m in &stacked {
        a.view_mut((row, 0), (m.nrows(), n + 1)).copy_from(m);
        row += m.nrows();
    }
    for (i, v) in relax.iter().enumerate() {
        a[(total, i)] = scale * v;
    }
    let mut b = DVector::zeros(total + 1);
    b[total] = scale * k as f64;
    let x = lstsq(a.clone(), &b).ok_or(FitError::Numerical {
        stage: "vector fitting: σ least squares",
    })?;
    let mut ct: Vec<f64> = x.iter().take(n).cloned().collect();
    let mut dt = x[n];
    if !(dt.abs() >= D_TILDE_LOW && dt.abs() <= D_TILDE_HIGH) {
        // Fix d̃ and solve the non-relaxed problem for c̃.
        dt = if dt.abs() > D_TILDE_HIGH {
            D_TILDE_HIGH.copysign(dt)
        } else if dt == 0.0 {
            D_TILDE_LOW
        } else {
            D_TILDE_LOW.copysign(dt)
        };
        let a2 = a.view((0, 0), (total, n)).into_owned();
        let b2 = -a.view((0, n), (total, 1)).column(0).into_owned() * dt;
        let x2 = lstsq(a2, &b2).ok_or(FitError::Numerical {
            stage: "vector fitting: σ least squares with fixed d̃",
        })?;
        ct = x2.iter().cloned().collect();
    }
    // Zeros of σ: eig(Λ − b c̃ᵀ / d̃).
    let nr = poles.real.len();
    let mut h = DMatrix::<f64>::zeros(n, n);
    let mut bv = vec![0.0; n];
    for (i, &a) in poles.real.iter().enumerate() {
        h[(i, i)] = a;
        bv[i] = 1.0;
    }
    for (q, p) in poles.pairs.iter().enumerate() {
        let i = nr + 2 * q;
        h[(i, i)] = p.re;
        h[(i, i + 1)] = p.im;
        h[(i + 1, i)] = -p.im;
        h[(i + 1, i + 1)] = p.re;
        bv[i] = 2.0;
    }
    for i in 0..n {
        if bv[i] != 0.0 {
            for jj in 0..n {
                h[(i, jj)] -= bv[i] * ct[jj] / dt;
            }
        }
    }
    let ev = linalg::eigenvalues(h).ok_or(FitError::Numerical {
        stage: "vector fitting: zeros of σ",
    })?;
    let mut new = Poles::from_eigenvalues(&ev);
    new.stabilise(prep.margin);
    Ok(new)
}

/// Linear LS for the residues of one section with the poles fixed; the
/// static value (if any) is an exact equality constraint. Returns basis
/// coefficients and the direct term (normalised).
pub(crate) fn residues(
    prep: &Prepared,
    j: usize,
    poles: &Poles,
    direct: bool,
) -> Result<(Vec<f64>, f64), FitError> {
    let n = poles.order();
    let nd = usize::from(direct);
    let k = prep.lines();
    let mut m = DMatrix::<f64>::zeros(2 * k, n + nd);
    let mut rhs = DVector::<f64>::zeros(2 * k);
    let mut phi = vec![C64::new(0.0, 0.0); n];
    for (kk, &s) in prep.s.iter().enumerate() {
        poles.basis_into(s, &mut phi);
        let w = prep.w[j][kk];
        for (i, &p) in phi.iter().enumerate() {
            put_complex(&mut m, kk, i, p * w);
        }
        if direct {
            put_complex(&mut m, kk, n, C64::new(w, 0.0));
        }
        rhs[2 * kk] = w * prep.h[j][kk].re;
        rhs[2 * kk + 1] = w * prep.h[j][kk].im;
    }
    let x = match &prep.dc[j] {
        None => lstsq(m, &rhs),
        Some(dc) => {
            poles.basis_into(C64::new(0.0, 0.0), &mut phi);
            let mut g: Vec<f64> = phi.iter().map(|p| p.re).collect();
            if direct {
                g.push(1.0);
            }
            lstsq_eq(m, &rhs, &g, dc.target)
        }
    }
    .ok_or(FitError::Numerical {
        stage: "residue least squares",
    })?;
    let d = if direct { x[n] } else { 0.0 };
    Ok((x.iter().take(n).cloned().collect(), d))
}

/// Least squares `a x ≈ b` subject to the exact constraint gᵀx = g0, by
/// eliminating the unknown whose constraint coefficient is largest relative
/// to its column norm.
pub(crate) fn lstsq_eq(
    a: DMatrix<f64>,
    b: &DVector<f64>,
    g: &[f64],
    g0: f64,
) -> Option<DVector<f64>> {
    let n = a.ncols();
    if g.len() != n || n == 0 {
        return None;
    }
    let mut best = None;
    let mut best_v = 0.0;
    for (i, &gi) in g.iter().enumerate() {
        let cn = a.column(i).norm().max(1e-300);
        let v = gi.abs() / cn;
        if v > best_v && gi != 0.0 {
            best_v = v;
            best = Some(i);
        }
    }
    let p = best?;
    let ap = a.column(p).into_owned();
    let mut red = DMatrix::<f64>::zeros(a.nrows(), n - 1);
    let mut c = 0;
    for i in 0..n {
        if i == p {
            continue;
        }
        let col = a.column(i) - &ap * (g[i] / g[p]);
        red.set_column(c, &col);
        c += 1;
    }
    let rb = b - &ap * (g0 / g[p]);
    let y = lstsq(red, &rb)?;
    let mut x = DVector::zeros(n);
    let mut c = 0;
    let mut acc = g0;
    for i in 0..n {
        if i == p {
            continue;
        }
        x[i] = y[c];
        acc -= g[i] * y[c];
        c += 1;
    }
    x[p] = acc / g[p];
    Some(x)
}

/// Runs relaxed VF from `start` for at most `max_iter` relocations, stopping
/// when the largest relative pole change falls below `tol`.
pub(crate) fn run(
    prep: &Prepared,
    start: Poles,
    direct: bool,
    max_iter: usize,
    tol: f64,
) -> Result<VfOutcome, FitError> {
    let mut poles = start;
    poles.stabilise(prep.margin);
    let mut status = FitStatus::IterationLimit;
    let mut it = 0;
    while it < max_iter {
        let new = relocate(prep, &poles, direct)?;
        it += 1;
        let ch = new.change(&poles);
        poles = new;
        if ch < tol {
            status = FitStatus::Converged;
            break;
        }
    }
    let coefs = (0..prep.sections())
        .map(|j| residues(prep, j, &poles, direct))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(VfOutcome {
        poles,
        coefs,
        iterations: it,
        status,
    })
}

/// Normalised model values of section j at all lines.
pub(crate) fn eval_norm(prep: &Prepared, poles: &Poles, coef: &(Vec<f64>, f64)) -> Vec<C64> {
    let mut phi = vec![C64::new(0.0, 0.0); poles.order()];
    prep.s
        .iter()
        .map(|&s| {
            poles.basis_into(s, &mut phi);
            phi.iter()
                .zip(&coef.0)
                .fold(C64::new(coef.1, 0.0), |acc, (p, c)| acc + p * *c)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equality_constrained_least_squares() {
        // min ‖x − (1, 2, 3)‖ s.t. x₀ + x₁ + x₂ = 3: x = (0, 1, 2).
        let a = DMatrix::<f64>::identity(3, 3);
        let b = DVector::from_row_slice(&[1.0, 2.0, 3.0]);
        let x = lstsq_eq(a, &b, &[1.0, 1.0, 1.0], 3.0).unwrap();
        for (xi, yi) in x.iter().zip([0.0, 1.0, 2.0]) {
            // A 3×3 problem with O(1) entries: rounding only.
            assert!((xi - yi).abs() < 1e-14);
        }
    }
}

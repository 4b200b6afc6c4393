//! The paper's polynomial form, Eq. (1), and its controllable canonical ODE,
//! Eqs. (3)–(4).
//!
//! Both are *derived* from the pole–residue model (STYLE.md). Coefficients
//! are expressed in the scaled Laplace variable σ = s / s_scale: with
//! `s_scale = 1` rad/s they are the paper's physical coefficients, which grow
//! like ω^k (a 20th-order track model at ~10⁴ rad/s has a_n ~ 10⁸⁰); with
//! `s_scale` = a reference frequency they stay of order one. The frequency
//! response is the same either way.
//!
//! The conversions both ways live here, [`PoleResidueModel::to_polynomial`]
//! included (an `impl` block of a type from `model.rs`): the derived forms
//! depend on the stored one, never the reverse.

use super::error::FitError;
use super::linalg;
use super::model::{PoleResidueModel, SectionResidues, StateSpace};
use crate::C64;
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

/// G(s) = B(σ)/A(σ), σ = s/s_scale — Eq. (1) of the paper, with monic A.
///
/// Indexing: `a[k]` is the paper's a_k (`a[0]` = 1, length n + 1, descending
/// powers: A(σ) = σⁿ + a₁σⁿ⁻¹ + … + aₙ). `b[k]` is the paper's b_{k+1}
/// (length m + 1, descending powers: B(σ) = `b[0]`σᵐ + … + `b[m]`); the paper's
/// list `b_1 … b_m` has one coefficient too few for degree m — a typo.
/// Units: B/A in m/N.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RationalPolynomial {
    /// Scale of the Laplace variable, rad/s (σ = s / s_scale).
    pub s_scale: f64,
    /// Numerator coefficients, descending powers of σ, m/N.
    pub b: Vec<f64>,
    /// Monic denominator coefficients, descending powers of σ, `a[0]` = 1.
    pub a: Vec<f64>,
}

/// The paper's first-order system, Eqs. (4a)–(4b), in scaled time
/// τ = s_scale·t:
///
/// ```text
/// x₁' = x₂ + c₁ f, …, x_{n−1}' = x_n + c_{n−1} f,
/// x_n' = −a_n x₁ − a_{n−1} x₂ − … − a₁ x_n + c_n f,     y = x₁ + d f
/// ```
///
/// (' = d/dτ), with c from Eq. (4b): c_k = β_k − Σ_{j<k} a_{k−j} c_j, where
/// β_k is the coefficient of σ^{n−k} of the strictly proper part of B.
/// With s_scale = 1 this is exactly the paper's Eq. (4); the paper has no d
/// (its fits are strictly proper). In physical time ẋ = s_scale (A_c x + c f).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CanonicalForm {
    /// Scale of the Laplace variable / time, rad/s.
    pub s_scale: f64,
    /// a₁ … a_n of Eq. (3) (the monic leading 1 omitted).
    pub a: Vec<f64>,
    /// c₁ … c_n of Eq. (4b).
    pub c: Vec<f64>,
    /// Direct term d (m/N), 0 for a strictly proper model.
    pub d: f64,
}

/// Product of two polynomials in descending powers.
pub(crate) fn poly_mul(p: &[f64], q: &[f64]) -> Vec<f64> {
    if p.is_empty() || q.is_empty() {
        return Vec::new();
    }
    let mut r = vec![0.0; p.len() + q.len() - 1];
    for (i, &pi) in p.iter().enumerate() {
        for (j, &qj) in q.iter().enumerate() {
            r[i + j] += pi * qj;
        }
    }
    r
}

/// Horner evaluation of a real polynomial (descending powers) at complex z.
#[inline]
pub(crate) fn horner(p: &[f64], z: C64) -> C64 {
    let mut acc = C64::new(0.0, 0.0);
    for &c in p {
        acc = acc * z + c;
    }
    acc
}

/// Roots of a monic polynomial (descending powers, `a[0]` = 1) as the
/// eigenvalues of its balanced companion matrix.
pub(crate) fn monic_roots(a: &[f64]) -> Option<Vec<C64>> {
    let n = a.len().checked_sub(1)?;
    if n == 0 {
        return Some(Vec::new());
    }
    let m = DMatrix::<f64>::from_fn(n, n, |i, j| {
        if i == 0 {
            -a[j + 1] / a[0]
        } else if i == j + 1 {
            1.0
        } else {
            0.0
        }
    });
    linalg::eigenvalues(m)
}

/// Monic real polynomial with the given roots (conjugate pairs expected).
pub(crate) fn poly_from_roots(roots: &[C64]) -> Vec<f64> {
    let mut a = vec![1.0];
    for r in roots {
        if r.im > 0.0 {
            a = poly_mul(&a, &[1.0, -2.0 * r.re, r.norm_sqr()]);
        } else if r.im == 0.0 {
            a = poly_mul(&a, &[1.0, -r.re]);
        }
    }
    a
}

impl PoleResidueModel {
    /// The paper's polynomial form B(s)/A(s) of Eq. (1) for one section, in
    /// the scaled Laplace variable σ = s / `s_scale` (`s_scale` in rad/s;
    /// pass 1.0 for the paper's physical coefficients, or a reference
    /// frequency such as 2π·f_max to keep coefficients of order one).
    ///
    /// A(σ) = Π (σ − p/s_scale) is monic; B = D·A + Σ (r/s_scale)·Π_{other}.
    pub fn to_polynomial(
        &self,
        section: usize,
        s_scale: f64,
    ) -> Result<RationalPolynomial, FitError> {
        if !(s_scale.is_finite() && s_scale > 0.0) {
            return Err(FitError::InvalidOption {
                field: "s_scale",
                reason: format!("must be finite and > 0, got {s_scale}"),
            });
        }
        self.check_shape()?;
        let sec = self.section(section)?;
        // Factors of A and the numerators of each partial fraction, in σ.
        let mut factors: Vec<Vec<f64>> = Vec::new();
        let mut nums: Vec<Vec<f64>> = Vec::new();
        for (&p, &r) in self.real_poles.iter().zip(&sec.real) {
            factors.push(vec![1.0, -p / s_scale]);
            nums.push(vec![r / s_scale]);
        }
        for (&[sig, w0], &[rho, eta]) in self.pair_poles.iter().zip(&sec.pairs) {
            let (sig, w0) = (sig / s_scale, w0 / s_scale);
            let (rho, eta) = (rho / s_scale, eta / s_scale);
            factors.push(vec![1.0, -2.0 * sig, sig * sig + w0 * w0]);
            // r/(σ−p) + r̄/(σ−p̄) = (2ρ(σ − σ₀) − 2ηω₀) / |σ − p|²
            nums.push(vec![2.0 * rho, -2.0 * rho * sig - 2.0 * eta * w0]);
        }
        let n = self.order();
        let mut a = vec![1.0];
        for f in &factors {
            a = poly_mul(&a, f);
        }
        let mut b = vec![0.0; n + 1];
        for (k, num) in nums.iter().enumerate() {
            let mut term = num.clone();
            for (j, f) in factors.iter().enumerate() {
                if j != k {
                    term = poly_mul(&term, f);
                }
            }
            let off = b.len() - term.len();
            for (i, t) in term.iter().enumerate() {
                b[off + i] += t;
            }
        }
        for (bi, ai) in b.iter_mut().zip(&a) {
            *bi += sec.direct * ai;
        }
        if sec.direct == 0.0 && n > 0 {
            b.remove(0);
        }
        Ok(RationalPolynomial { s_scale, b, a })
    }
}

impl RationalPolynomial {
    /// Denominator degree n.
    pub fn order(&self) -> usize {
        self.a.len().saturating_sub(1)
    }

    /// B(σ)/A(σ) at σ = iω/s_scale: the receptance (m/N) at ω (rad/s), by
    /// Horner's rule.
    pub fn eval(&self, omega: f64) -> C64 {
        let z = C64::new(0.0, omega / self.s_scale);
        horner(&self.b, z) / horner(&self.a, z)
    }

    /// The paper's canonical first-order system (Eqs. 3–4), with the
    /// c coefficients of Eq. (4b). Errors if B has higher degree than A or
    /// A is not monic.
    pub fn to_canonical(&self) -> Result<CanonicalForm, FitError> {
        let n = self.order();
        if self.a.first() != Some(&1.0) {
            return Err(FitError::InvalidOption {
                field: "a",
                reason: "denominator must be monic (a[0] = 1)".into(),
            });
        }
        if self.b.len() > n + 1 {
            return Err(FitError::InvalidOption {
                field: "b",
                reason: format!(
                    "numerator degree {} exceeds denominator degree {n}",
                    self.b.len() - 1
                ),
            });
        }
        // Pad B to n + 1 coefficients; split off d = coefficient of σⁿ.
        let mut bb = vec![0.0; n + 1 - self.b.len()];
        bb.extend_from_slice(&self.b);
        let d = bb[0];
        // β_k, k = 1..n: strictly proper numerator B − d·A.
        let beta: Vec<f64> = (1..=n).map(|k| bb[k] - d * self.a[k]).collect();
        // Eq. (4b): c_k = β_k − Σ_{j=1}^{k−1} a_{k−j} c_j.
        let mut c: Vec<f64> = Vec::with_capacity(n);
        for k in 1..=n {
            let mut ck = beta[k - 1];
            for j in 1..k {
                ck -= self.a[k - j] * c[j - 1];
            }
            c.push(ck);
        }
        Ok(CanonicalForm {
            s_scale: self.s_scale,
            a: self.a[1..].to_vec(),
            c,
            d,
        })
    }

    /// Back to pole–residue form (one section): poles are the roots of A,
    /// residues r_k = s_scale·B(p̃_k)/Π_{j≠k}(p̃_k − p̃_j) (simple poles).
    /// Errors when A has a repeated root (residues not finite).
    pub fn to_pole_residue(&self) -> Result<PoleResidueModel, FitError> {
        let roots = monic_roots(&self.a).ok_or(FitError::Numerical {
            stage: "roots of the denominator",
        })?;
        let n = self.order();
        let mut bb = vec![0.0; (n + 1).saturating_sub(self.b.len())];
        bb.extend_from_slice(&self.b);
        if bb.len() > n + 1 {
            return Err(FitError::InvalidOption {
                field: "b",
                reason: "numerator degree exceeds denominator degree".into(),
            });
        }
        let d = bb[0];
        let num: Vec<f64> = bb.iter().zip(&self.a).map(|(b, a)| b - d * a).collect();
        let mut real_poles = Vec::new();
        let mut real_res = Vec::new();
        let mut pair_poles = Vec::new();
        let mut pair_res = Vec::new();
        for (k, &p) in roots.iter().enumerate() {
            if p.im < 0.0 {
                continue;
            }
            let mut den = C64::new(1.0, 0.0);
            for (j, &q) in roots.iter().enumerate() {
                if j != k {
                    den *= p - q;
                }
            }
            let r = horner(&num, p) / den * self.s_scale;
            if !(r.re.is_finite() && r.im.is_finite()) {
                return Err(FitError::Numerical {
                    stage: "residues of a repeated pole",
                });
            }
            if p.im == 0.0 {
                real_poles.push(p.re * self.s_scale);
                real_res.push(r.re);
            } else {
                pair_poles.push([p.re * self.s_scale, p.im * self.s_scale]);
                pair_res.push([r.re, r.im]);
            }
        }
        Ok(PoleResidueModel {
            real_poles,
            pair_poles,
            sections: vec![SectionResidues {
                real: real_res,
                pairs: pair_res,
                direct: d,
            }],
        })
    }
}

impl CanonicalForm {
    /// State dimension n.
    pub fn order(&self) -> usize {
        self.a.len()
    }

    /// The real state space in physical time of Eq. (4a):
    /// A = s_scale·A_c (A_c the companion matrix of Eq. 4a), b = s_scale·c,
    /// cᵀ = e₁ᵀ (y = x₁), d.
    pub fn to_state_space(&self) -> StateSpace {
        let n = self.a.len();
        let w = self.s_scale;
        let mut a = vec![vec![0.0; n]; n];
        for (i, row) in a.iter_mut().enumerate() {
            if i + 1 < n {
                row[i + 1] = w;
            } else {
                // x_n' = −a_n x₁ − a_{n−1} x₂ − … − a₁ x_n
                for (j, r) in row.iter_mut().enumerate() {
                    *r = -w * self.a[n - 1 - j];
                }
            }
        }
        let mut c_out = vec![0.0; n];
        if n > 0 {
            c_out[0] = 1.0;
        }
        StateSpace {
            a,
            b: self.c.iter().map(|&c| w * c).collect(),
            c: c_out,
            d: self.d,
        }
    }

    /// Receptance (m/N) at ω (rad/s) of Eq. (4), y/f = e₁ᵀ(σI − A_c)⁻¹c + d
    /// with σ = iω/s_scale, by forward substitution through the chain
    /// x_{k+1} = σx_k − c_k (so independent of the polynomial evaluation).
    pub fn eval(&self, omega: f64) -> C64 {
        let n = self.a.len();
        if n == 0 {
            return C64::new(self.d, 0.0);
        }
        let z = C64::new(0.0, omega / self.s_scale);
        // With f = 1: x_k = z^{k−1} x₁ − q_k where q_1 = 0, q_{k+1} = z q_k + c_k.
        // Last row: z x_n = −Σ a_{n−j+1} x_j + c_n ⇒ solve for x₁.
        let mut pcoef = Vec::with_capacity(n); // z^{k-1}
        let mut q = Vec::with_capacity(n);
        let mut zp = C64::new(1.0, 0.0);
        let mut qk = C64::new(0.0, 0.0);
        for k in 0..n {
            pcoef.push(zp);
            q.push(qk);
            zp *= z;
            qk = qk * z + self.c[k];
        }
        // Last row: zⁿ x₁ − z q_n + Σ_j a_{n−j+1}(z^{j−1} x₁ − q_j) = c_n.
        let mut coef_x1 = zp; // zⁿ
        let mut rhs = self.c[n - 1] + z * q[n - 1];
        for j in 0..n {
            let a = self.a[n - 1 - j];
            coef_x1 += pcoef[j] * a;
            rhs += q[j] * a;
        }
        rhs / coef_x1 + self.d
    }
}

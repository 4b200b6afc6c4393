//! The fitted model in pole–residue form, and its real state-space forms.
//!
//! Pole–residue is the stored, stable form (STYLE.md); polynomials
//! ([`RationalPolynomial`](super::RationalPolynomial)) and the paper's
//! canonical ODE ([`CanonicalForm`](super::CanonicalForm)) are derived from
//! it, in `polynomial.rs`, which also holds the conversion to them
//! ([`PoleResidueModel::to_polynomial`]) so that this module does not depend
//! on its derived forms.
//!
//! For one section j the model is
//!
//! ```text
//! G_j(s) = D_j + Σ_real r_jk / (s − p_k) + Σ_pairs [ r_jk / (s − p_k) + r̄_jk / (s − p̄_k) ]
//! ```
//!
//! with s = iω in rad/s, G in m/N, poles p in rad/s and residues r in
//! m/(N·s). The pole set is shared by all sections of a [`PoleResidueModel`]
//! (vector fitting); the paper's method gives each section its own model
//! ([`BayModel::PerSection`]). Time convention e^{iωt}.

use super::error::{FitError, same_length};
use crate::C64;
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// Residues and direct term of one section of a [`PoleResidueModel`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SectionResidues {
    /// Residues of the real poles, in the order of
    /// [`PoleResidueModel::real_poles`], m/(N·s).
    pub real: Vec<f64>,
    /// Residues `[re, im]` of the positive-imaginary member of each pair in
    /// [`PoleResidueModel::pair_poles`], m/(N·s). The conjugate member has
    /// the conjugate residue.
    pub pairs: Vec<[f64; 2]>,
    /// Direct term D (value of G at infinite frequency), m/N; 0 when the fit
    /// is strictly proper.
    pub direct: f64,
}

/// A rational model in pole–residue form with one pole set shared by all
/// sections (positions along the sleeper bay); only residues vary with
/// position. All poles have Re p < 0.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PoleResidueModel {
    /// Real poles p (rad/s), each < 0.
    pub real_poles: Vec<f64>,
    /// Complex pole pairs, stored once as the member `[re, im]` with im > 0
    /// (rad/s); the conjugate is implied. re < 0.
    pub pair_poles: Vec<[f64; 2]>,
    /// Residues per section, in section order.
    pub sections: Vec<SectionResidues>,
}

/// Which side of the modal state space carries the position-dependent
/// residues (see [`PoleResidueModel::to_state_space`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum ResidueSide {
    /// ż = Λz + b(x) f, y = cᵀz + D(x) f: residues in the input vector b(x),
    /// c fixed.
    Input,
    /// ż = Λz + b f, y = c(x)ᵀz + D(x) f: residues in the output vector c(x),
    /// b fixed. The state then evolves independently of the position, which
    /// suits interpolating along the bay under a moving wheel.
    Output,
}

/// Real modal state space of a [`PoleResidueModel`] for all sections.
///
/// Λ is block diagonal: one 1×1 block `[p]` per real pole (first, in order),
/// then one 2×2 block `[[σ, ω₀], [−ω₀, σ]]` per pair p = σ + iω₀. The fixed
/// vector is 1 for a real pole and `[1, 0]` for a pair; the varying vector is
/// `r` for a real pole and `[2ρ, −2η]` (input side) or `[2ρ, 2η]` (output
/// side) for a pair with residue r = ρ + iη. Then, for either side,
/// cᵀ(sI − Λ)⁻¹b + D = G(s). Units: Λ in rad/s; the product b·c in m/(N·s).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModalStateSpace {
    /// Which side holds the residues.
    pub side: ResidueSide,
    /// Λ as rows (n×n), rad/s.
    pub a: Vec<Vec<f64>>,
    /// The position-independent vector: c for [`ResidueSide::Input`], b for
    /// [`ResidueSide::Output`].
    pub fixed: Vec<f64>,
    /// The position-dependent vector per section: b(x_j) for
    /// [`ResidueSide::Input`], c(x_j) for [`ResidueSide::Output`].
    pub varying: Vec<Vec<f64>>,
    /// Direct term D(x_j) per section, m/N.
    pub d: Vec<f64>,
}

/// A single-input single-output real state space
/// ẋ = A x + b f, y = cᵀx + d f, so that H(s) = cᵀ(sI − A)⁻¹b + d
/// (s in rad/s, H in m/N, f in N, y in m).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StateSpace {
    /// A as rows (n×n), 1/s.
    pub a: Vec<Vec<f64>>,
    /// Input vector b.
    pub b: Vec<f64>,
    /// Output vector c.
    pub c: Vec<f64>,
    /// Direct term d, m/N.
    pub d: f64,
}

/// The result of a fit: one shared pole set (vector fitting) or one model per
/// section (the paper's RFP–GA method, which fits each section on its own).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum BayModel {
    /// One pole set for the whole bay; residues per section.
    SharedPoles(PoleResidueModel),
    /// One single-section model per section, each with its own poles.
    PerSection(Vec<PoleResidueModel>),
}

#[inline]
fn pair_c(p: [f64; 2]) -> C64 {
    C64::new(p[0], p[1])
}

impl PoleResidueModel {
    /// Number of poles n (real poles + 2 × pairs), i.e. the model order and
    /// the state dimension.
    pub fn order(&self) -> usize {
        self.real_poles.len() + 2 * self.pair_poles.len()
    }

    /// Number of sections.
    pub fn n_sections(&self) -> usize {
        self.sections.len()
    }

    /// All poles as complex numbers (both members of each pair), rad/s.
    pub fn poles(&self) -> Vec<C64> {
        let mut v: Vec<C64> = self.real_poles.iter().map(|&p| C64::new(p, 0.0)).collect();
        for &p in &self.pair_poles {
            v.push(pair_c(p));
            v.push(pair_c(p).conj());
        }
        v
    }

    /// Geometric mean of the pole moduli, (Π|p_k|)^{1/n} (rad/s): the
    /// natural `s_scale` for [`PoleResidueModel::to_polynomial`], making the
    /// constant coefficient a_n = 1 so that the low- and high-frequency ends
    /// of Eq. (1) and the c coefficients of Eq. (4b) are balanced. 1.0 for a
    /// model without poles.
    pub fn pole_scale(&self) -> f64 {
        let n = self.order();
        if n == 0 {
            return 1.0;
        }
        let log_sum: f64 = self
            .real_poles
            .iter()
            .map(|p| crate::math::ln(p.abs()))
            .sum::<f64>()
            + self
                .pair_poles
                .iter()
                .map(|p| 2.0 * crate::math::ln(crate::math::hypot(p[0], p[1])))
                .sum::<f64>();
        let g = crate::math::exp(log_sum / n as f64);
        if g.is_finite() && g > 0.0 { g } else { 1.0 }
    }

    /// Largest real part over all poles (rad/s); < 0 for a stable model,
    /// −∞ for a model without poles.
    pub fn max_real_part(&self) -> f64 {
        self.real_poles
            .iter()
            .cloned()
            .chain(self.pair_poles.iter().map(|p| p[0]))
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// The residues of section j (for the conversions in `polynomial.rs`).
    pub(super) fn section(&self, section: usize) -> Result<&SectionResidues, FitError> {
        self.sections
            .get(section)
            .ok_or(FitError::SectionOutOfRange {
                section,
                sections: self.sections.len(),
            })
    }

    /// G_j(s) at a complex Laplace variable s (rad/s), m/N:
    /// G(s) = D + Σ r/(s − p) (+ conjugates), the module-level formula.
    pub fn eval_s(&self, section: usize, s: C64) -> Result<C64, FitError> {
        let sec = self.section(section)?;
        let mut g = C64::new(sec.direct, 0.0);
        for (&p, &r) in self.real_poles.iter().zip(&sec.real) {
            g += C64::new(r, 0.0) / (s - p);
        }
        for (&p, &r) in self.pair_poles.iter().zip(&sec.pairs) {
            let (p, r) = (pair_c(p), pair_c(r));
            g += r / (s - p) + r.conj() / (s - p.conj());
        }
        Ok(g)
    }

    /// Receptance G_j(iω) (m/N) at angular frequency ω (rad/s).
    pub fn eval(&self, section: usize, omega: f64) -> Result<C64, FitError> {
        self.eval_s(section, C64::new(0.0, omega))
    }

    /// Static receptance G_j(0) = D − Σ r/p (+ conjugates), m/N (real).
    pub fn static_value(&self, section: usize) -> Result<f64, FitError> {
        Ok(self.eval_s(section, C64::new(0.0, 0.0))?.re)
    }

    /// Checks that the residue lists match the pole lists.
    pub fn check_shape(&self) -> Result<(), FitError> {
        for (j, s) in self.sections.iter().enumerate() {
            same_length("sections.real", j, self.real_poles.len(), s.real.len())?;
            same_length("sections.pairs", j, self.pair_poles.len(), s.pairs.len())?;
        }
        Ok(())
    }

    /// The single-section model of section j (same poles).
    pub fn single_section(&self, section: usize) -> Result<PoleResidueModel, FitError> {
        Ok(PoleResidueModel {
            real_poles: self.real_poles.clone(),
            pair_poles: self.pair_poles.clone(),
            sections: vec![self.section(section)?.clone()],
        })
    }

    /// Real modal state space for all sections, with the residues on the
    /// chosen side (see [`ModalStateSpace`] for the block layout).
    pub fn to_state_space(&self, side: ResidueSide) -> Result<ModalStateSpace, FitError> {
        self.check_shape()?;
        let n = self.order();
        let mut a = vec![vec![0.0; n]; n];
        let mut fixed = vec![0.0; n];
        let nr = self.real_poles.len();
        for (k, &p) in self.real_poles.iter().enumerate() {
            a[k][k] = p;
            fixed[k] = 1.0;
        }
        for (q, &[sig, w0]) in self.pair_poles.iter().enumerate() {
            let i = nr + 2 * q;
            a[i][i] = sig;
            a[i][i + 1] = w0;
            a[i + 1][i] = -w0;
            a[i + 1][i + 1] = sig;
            fixed[i] = 1.0;
        }
        let varying = self
            .sections
            .iter()
            .map(|sec| {
                let mut v = vec![0.0; n];
                v[..nr].copy_from_slice(&sec.real);
                for (q, &[rho, eta]) in sec.pairs.iter().enumerate() {
                    let i = nr + 2 * q;
                    v[i] = 2.0 * rho;
                    v[i + 1] = match side {
                        ResidueSide::Input => -2.0 * eta,
                        ResidueSide::Output => 2.0 * eta,
                    };
                }
                v
            })
            .collect();
        Ok(ModalStateSpace {
            side,
            a,
            fixed,
            varying,
            d: self.sections.iter().map(|s| s.direct).collect(),
        })
    }
}

impl ModalStateSpace {
    /// Number of sections.
    pub fn n_sections(&self) -> usize {
        self.varying.len()
    }

    /// The SISO state space of section j.
    pub fn section(&self, section: usize) -> Result<StateSpace, FitError> {
        let v = self
            .varying
            .get(section)
            .ok_or(FitError::SectionOutOfRange {
                section,
                sections: self.varying.len(),
            })?;
        let d = self.d.get(section).cloned().unwrap_or(0.0);
        let (b, c) = match self.side {
            ResidueSide::Input => (v.clone(), self.fixed.clone()),
            ResidueSide::Output => (self.fixed.clone(), v.clone()),
        };
        Ok(StateSpace {
            a: self.a.clone(),
            b,
            c,
            d,
        })
    }

    /// H_j(iω) = cᵀ(iωI − Λ)⁻¹b + D (m/N) at ω (rad/s), by a dense solve.
    pub fn eval(&self, section: usize, omega: f64) -> Result<C64, FitError> {
        self.section(section)?.eval(omega)
    }
}

impl StateSpace {
    /// State dimension n.
    pub fn order(&self) -> usize {
        self.b.len()
    }

    /// H(iω) = cᵀ(iωI − A)⁻¹b + d (m/N) at ω (rad/s), by a dense complex LU
    /// solve (independent of the pole–residue evaluation, hence usable as a
    /// cross-check).
    pub fn eval(&self, omega: f64) -> Result<C64, FitError> {
        let n = self.b.len();
        same_length("c", 0, n, self.c.len())?;
        if self.a.len() != n || self.a.iter().any(|r| r.len() != n) {
            return Err(FitError::LengthMismatch {
                field: "a",
                section: 0,
                expected: n,
                found: self.a.len(),
            });
        }
        let s = C64::new(0.0, omega);
        let m = DMatrix::<C64>::from_fn(n, n, |i, j| {
            let d = if i == j { s } else { C64::new(0.0, 0.0) };
            d - C64::new(self.a[i][j], 0.0)
        });
        let rhs = DVector::<C64>::from_iterator(n, self.b.iter().map(|&v| C64::new(v, 0.0)));
        let x = m.lu().solve(&rhs).ok_or(FitError::Numerical {
            stage: "state-space evaluation (sI − A singular)",
        })?;
        let mut y = C64::new(self.d, 0.0);
        for (ci, xi) in self.c.iter().zip(x.iter()) {
            y += *xi * *ci;
        }
        Ok(y)
    }
}

impl BayModel {
    /// Number of sections.
    pub fn n_sections(&self) -> usize {
        match self {
            BayModel::SharedPoles(m) => m.n_sections(),
            BayModel::PerSection(v) => v.len(),
        }
    }

    /// The single-section pole–residue model of section j.
    pub fn section_model(&self, section: usize) -> Result<PoleResidueModel, FitError> {
        match self {
            BayModel::SharedPoles(m) => m.single_section(section),
            BayModel::PerSection(v) => v.get(section).cloned().ok_or(FitError::SectionOutOfRange {
                section,
                sections: v.len(),
            }),
        }
    }

    /// Receptance of section j at ω (rad/s), m/N.
    pub fn eval(&self, section: usize, omega: f64) -> Result<C64, FitError> {
        match self {
            BayModel::SharedPoles(m) => m.eval(section, omega),
            BayModel::PerSection(v) => v
                .get(section)
                .ok_or(FitError::SectionOutOfRange {
                    section,
                    sections: v.len(),
                })?
                .eval(0, omega),
        }
    }

    /// Largest real part over every pole of every section (rad/s).
    pub fn max_real_part(&self) -> f64 {
        match self {
            BayModel::SharedPoles(m) => m.max_real_part(),
            BayModel::PerSection(v) => v
                .iter()
                .map(|m| m.max_real_part())
                .fold(f64::NEG_INFINITY, f64::max),
        }
    }
}

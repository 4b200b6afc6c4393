//! Small dense linear-algebra helpers shared by the fitting methods:
//! column-scaled least squares and eigenvalues with balancing.
//!
//! Everything here returns `None` instead of panicking on degenerate input.

use crate::C64;
use nalgebra::{DMatrix, DVector, linalg::Schur};

/// Relative threshold below which a diagonal entry of R counts as zero
/// (rank deficiency): then the solve falls back to an SVD with the same
/// relative cut-off.
const RANK_TOL: f64 = 1e-13;

/// Least-squares solution of `a x ≈ b` (real, tall or square).
///
/// Columns are scaled to unit 2-norm first (the classic remedy for badly
/// scaled LS columns, as in vectfit3); all-zero columns get x = 0. Uses
/// Householder QR, and a truncated SVD if R is numerically singular.
pub(crate) fn lstsq(mut a: DMatrix<f64>, b: &DVector<f64>) -> Option<DVector<f64>> {
    let (m, n) = a.shape();
    if n == 0 {
        return Some(DVector::zeros(0));
    }
    if m < n || b.len() != m {
        return None;
    }
    if a.iter().any(|v| !v.is_finite()) || b.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let mut scale = vec![0.0; n];
    for (j, s) in scale.iter_mut().enumerate() {
        let nrm = a.column(j).norm();
        if nrm > 0.0 {
            *s = 1.0 / nrm;
            a.column_mut(j).scale_mut(*s);
        }
    }
    let qr = a.clone().qr();
    let mut qtb = b.clone();
    qr.q_tr_mul(&mut qtb);
    let r = qr.r();
    let dmax = (0..n).map(|i| r[(i, i)].abs()).fold(0.0, f64::max);
    let rank_ok = dmax > 0.0 && (0..n).all(|i| r[(i, i)].abs() > RANK_TOL * dmax);
    let mut x = if rank_ok {
        let rhs = qtb.rows(0, n).into_owned();
        r.solve_upper_triangular(&rhs)?
    } else {
        let svd = a.svd(true, true);
        let smax = svd.singular_values.iter().cloned().fold(0.0, f64::max);
        if smax <= 0.0 {
            return Some(DVector::zeros(n));
        }
        svd.solve(b, RANK_TOL * smax).ok()?
    };
    for (j, s) in scale.iter().enumerate() {
        x[j] *= *s;
    }
    if x.iter().all(|v| v.is_finite()) {
        Some(x)
    } else {
        None
    }
}

/// Upper-triangular factor R (min(m,n) × n) of the QR factorisation of `a`
/// together with Qᵀb. Used by fast vector fitting to compress each section's
/// rows before stacking the σ-unknowns.
pub(crate) fn qr_compress(
    a: DMatrix<f64>,
    b: &DVector<f64>,
) -> Option<(DMatrix<f64>, DVector<f64>)> {
    let (m, n) = a.shape();
    if b.len() != m || a.iter().any(|v| !v.is_finite()) || b.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let k = m.min(n);
    let qr = a.qr();
    let mut qtb = b.clone();
    qr.q_tr_mul(&mut qtb);
    let r = qr.r();
    Some((r.rows(0, k).into_owned(), qtb.rows(0, k).into_owned()))
}

/// Eigenvalues of a real square matrix, with Parlett–Reinsch diagonal
/// balancing (companion matrices of polynomials need it). `None` when the
/// matrix is not finite or the QR iteration does not converge.
pub(crate) fn eigenvalues(mut m: DMatrix<f64>) -> Option<Vec<C64>> {
    let n = m.nrows();
    if n != m.ncols() {
        return None;
    }
    if n == 0 {
        return Some(Vec::new());
    }
    if m.iter().any(|v| !v.is_finite()) {
        return None;
    }
    balance(&mut m);
    let schur = Schur::try_new(m, f64::EPSILON, 200 * n.max(10))?;
    let ev = schur.complex_eigenvalues();
    let out: Vec<C64> = ev.iter().cloned().collect();
    if out.iter().all(|z| z.re.is_finite() && z.im.is_finite()) {
        Some(out)
    } else {
        None
    }
}

/// In-place diagonal similarity balancing with powers of 2 (exact in
/// floating point), after Parlett & Reinsch (1969).
fn balance(m: &mut DMatrix<f64>) {
    let n = m.nrows();
    let radix = 2.0_f64;
    for _sweep in 0..100 {
        let mut converged = true;
        for i in 0..n {
            let mut c = 0.0;
            let mut r = 0.0;
            for j in 0..n {
                if j != i {
                    c += m[(j, i)].abs();
                    r += m[(i, j)].abs();
                }
            }
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let s = c + r;
            let mut f = 1.0;
            let mut cc = c;
            let g = r / radix;
            while cc < g && f < 1e150 {
                f *= radix;
                cc *= radix * radix;
            }
            let g = r * radix;
            while cc > g && f > 1e-150 {
                f /= radix;
                cc /= radix * radix;
            }
            // (cc + r) / f is the new row + column norm after the scaling.
            if (cc + r) / f < 0.95 * s {
                converged = false;
                for j in 0..n {
                    m[(i, j)] /= f;
                }
                for j in 0..n {
                    m[(j, i)] *= f;
                }
            }
        }
        if converged {
            break;
        }
    }
}

/// Stack a complex row block (real parts then imaginary parts) into a real
/// matrix: row k of `re`/`im` goes to rows 2k and 2k+1. Helper for the
/// real-valued LS formulation of complex equations.
#[inline]
pub(crate) fn put_complex(a: &mut DMatrix<f64>, row: usize, col: usize, z: C64) {
    a[(2 * row, col)] = z.re;
    a[(2 * row + 1, col)] = z.im;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn companion_roots_with_wide_spread() {
        // (x + 1e-3)(x + 1)(x + 1e3): balancing keeps the small root
        // accurate. Relative tolerance 1e-10: the spread is 1e6, so plain
        // rounding costs ~1e-16·1e6.
        let (a, b, c) = (1e-3, 1.0, 1e3);
        let m = DMatrix::from_row_slice(
            3,
            3,
            &[
                -(a + b + c),
                -(a * b + b * c + a * c),
                -(a * b * c),
                1.0,
                0.0,
                0.0,
                0.0,
                1.0,
                0.0,
            ],
        );
        let mut ev: Vec<f64> = eigenvalues(m).unwrap().iter().map(|z| z.re).collect();
        ev.sort_by(f64::total_cmp);
        for (x, y) in ev.iter().zip([-c, -b, -a]) {
            assert!((x - y).abs() <= 1e-10 * y.abs(), "{x} vs {y}");
        }
    }

    #[test]
    fn non_finite_input_is_refused() {
        let m = DMatrix::from_element(2, 2, f64::NAN);
        assert!(eigenvalues(m).is_none());
        let a = DMatrix::from_element(3, 2, f64::INFINITY);
        assert!(lstsq(a, &DVector::zeros(3)).is_none());
    }

    #[test]
    fn rank_deficient_least_squares_falls_back_to_svd() {
        // Two identical columns: minimum-norm solution splits the weight.
        let a = DMatrix::from_row_slice(3, 2, &[1.0, 1.0, 2.0, 2.0, 3.0, 3.0]);
        let b = DVector::from_row_slice(&[2.0, 4.0, 6.0]);
        let x = lstsq(a, &b).unwrap();
        assert!((x[0] - 1.0).abs() < 1e-12 && (x[1] - 1.0).abs() < 1e-12);
    }
}

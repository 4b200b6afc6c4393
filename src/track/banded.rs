//! Banded matrices and their LU factorisation with partial pivoting, for the
//! finite-element track (real for the time domain, complex for the frequency
//! domain). Storage follows LAPACK's band layout idea: row i keeps the columns
//! i − kl … i + ku + kl, the extra kl columns holding the fill-in of pivoting.

use crate::C64;
use std::ops::{Add, Div, Mul, MulAssign, Neg, Sub, SubAssign};

/// The scalar types the banded solver works with (`f64`, [`C64`]).
pub trait Scalar:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + SubAssign
    + MulAssign
    + PartialEq
    + std::fmt::Debug
{
    /// Zero.
    fn zero() -> Self;
    /// Modulus, for pivot choice.
    fn modulus(self) -> f64;
}

impl Scalar for f64 {
    fn zero() -> Self {
        0.0
    }
    fn modulus(self) -> f64 {
        self.abs()
    }
}

impl Scalar for C64 {
    fn zero() -> Self {
        C64::new(0.0, 0.0)
    }
    fn modulus(self) -> f64 {
        self.norm()
    }
}

/// A square banded matrix with `kl` sub- and `ku` super-diagonals.
#[derive(Debug, Clone)]
pub struct Banded<T: Scalar> {
    n: usize,
    kl: usize,
    ku: usize,
    width: usize,
    data: Vec<T>,
}

/// An LU factorisation of a [`Banded`] matrix (P A = L U).
#[derive(Debug, Clone)]
pub struct BandedLu<T: Scalar> {
    a: Banded<T>,
    piv: Vec<usize>,
    /// The multipliers of L again, column by column (column k's kl entries
    /// below the diagonal at `k·kl`), so that the forward solve reads them
    /// contiguously; `a` keeps them too, in its band layout.
    lower: Vec<T>,
}

impl<T: Scalar> Banded<T> {
    /// A zero n × n matrix with the given bandwidths.
    pub fn zeros(n: usize, kl: usize, ku: usize) -> Self {
        let width = 2 * kl + ku + 1;
        Banded {
            n,
            kl,
            ku,
            width,
            data: vec![T::zero(); n * width],
        }
    }

    /// Order of the matrix.
    pub fn n(&self) -> usize {
        self.n
    }

    #[inline]
    fn idx(&self, i: usize, j: usize) -> usize {
        debug_assert!(j + self.kl >= i && j <= i + self.ku + self.kl);
        i * self.width + (j + self.kl - i)
    }

    /// True when (i, j) lies inside the band of the unfactorised matrix.
    #[inline]
    pub fn in_band(&self, i: usize, j: usize) -> bool {
        i < self.n && j < self.n && j + self.kl >= i && j <= i + self.ku
    }

    /// Adds `v` to entry (i, j), which must lie inside the band.
    #[inline]
    pub fn add(&mut self, i: usize, j: usize, v: T) {
        assert!(self.in_band(i, j), "entry ({i}, {j}) outside the band");
        let k = self.idx(i, j);
        self.data[k] = self.data[k] + v;
    }

    /// Entry (i, j) (zero outside the band).
    pub fn get(&self, i: usize, j: usize) -> T {
        if self.in_band(i, j) {
            self.data[self.idx(i, j)]
        } else {
            T::zero()
        }
    }

    /// y = A x.
    pub fn mul_vec(&self, x: &[T]) -> Vec<T> {
        let mut y = vec![T::zero(); self.n];
        self.mul_vec_into(x, &mut y);
        y
    }

    /// y = A x, into `y` (both of the matrix's order). Row i's band is one
    /// contiguous run of `data` against one of `x`, summed in increasing
    /// column order.
    pub fn mul_vec_into(&self, x: &[T], y: &mut [T]) {
        let (n, kl, ku, width) = (self.n, self.kl, self.ku, self.width);
        let (x, y) = (&x[..n], &mut y[..n]);
        for (i, yi) in y.iter_mut().enumerate() {
            let j0 = i.saturating_sub(kl);
            let j1 = (i + ku + 1).min(n);
            // idx(i, j0) = i·width + (j0 + kl − i), and the row runs on.
            let start = i * width + (j0 + kl - i);
            let row = &self.data[start..start + (j1 - j0)];
            let mut s = T::zero();
            for (a, xj) in row.iter().zip(&x[j0..j1]) {
                s = s + *a * *xj;
            }
            *yi = s;
        }
    }

    /// Factorises the matrix. Returns `None` when a zero pivot shows it is
    /// singular.
    #[allow(clippy::needless_range_loop)] // k indexes rows, columns and pivots alike
    pub fn lu(mut self) -> Option<BandedLu<T>> {
        let n = self.n;
        let (kl, ku) = (self.kl, self.ku);
        let mut piv = vec![0usize; n];
        let mut lower = vec![T::zero(); n * kl];
        for k in 0..n {
            let last_row = (k + kl + 1).min(n);
            let mut p = k;
            let mut best = self.data[self.idx(k, k)].modulus();
            for i in k + 1..last_row {
                let m = self.data[self.idx(i, k)].modulus();
                if m > best {
                    best = m;
                    p = i;
                }
            }
            if best == 0.0 || !best.is_finite() {
                return None;
            }
            piv[k] = p;
            let last_col = (k + ku + kl + 1).min(n);
            if p != k {
                for j in k..last_col {
                    let a = self.idx(k, j);
                    let b = self.idx(p, j);
                    self.data.swap(a, b);
                }
            }
            let rk = self.idx(k, k);
            let pivot = self.data[rk];
            let span = last_col - k; // row k's entries from the diagonal on
            for i in k + 1..last_row {
                let ik = self.idx(i, k);
                let l = self.data[ik] / pivot;
                self.data[ik] = l;
                lower[k * kl + (i - k - 1)] = l;
                if l == T::zero() {
                    continue;
                }
                // Row i's entries from column k on follow row k's in `data`
                // (ik > rk): split there to read one while writing the other.
                let (head, tail) = self.data.split_at_mut(ik);
                let pivot_row = &head[rk + 1..rk + span];
                for (d, v) in tail[1..span].iter_mut().zip(pivot_row) {
                    *d -= l * *v;
                }
            }
        }
        Some(BandedLu {
            a: self,
            piv,
            lower,
        })
    }
}

impl<T: Scalar> BandedLu<T> {
    /// Solves A x = b in place.
    pub fn solve_in_place(&self, b: &mut [T]) {
        let a = &self.a;
        let n = a.n;
        let (kl, ku, width) = (a.kl, a.ku, a.width);
        let b = &mut b[..n];
        // L y = P b, column by column.
        for k in 0..n {
            let p = self.piv[k];
            if p != k {
                b.swap(k, p);
            }
            let bk = b[k];
            if bk == T::zero() {
                continue;
            }
            let end = (k + kl + 1).min(n);
            let l = &self.lower[k * kl..k * kl + (end - k - 1)];
            for (bi, li) in b[k + 1..end].iter_mut().zip(l) {
                *bi -= *li * bk;
            }
        }
        // U x = y, row by row from the last; row k's entries right of the
        // diagonal are contiguous in `data` from idx(k, k) + 1.
        for k in (0..n).rev() {
            let mut s = b[k];
            let last_col = (k + ku + kl + 1).min(n);
            let diag = k * width + kl; // idx(k, k)
            let row = &a.data[diag + 1..diag + (last_col - k)];
            for (u, bj) in row.iter().zip(&b[k + 1..last_col]) {
                s -= *u * *bj;
            }
            b[k] = s / a.data[diag];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A banded system that needs pivoting (zero diagonal) against a dense
    /// solve by nalgebra.
    #[test]
    fn matches_dense_solve() {
        let n = 12;
        let (kl, ku) = (2, 3);
        let mut b = Banded::<f64>::zeros(n, kl, ku);
        let mut dense = nalgebra::DMatrix::<f64>::zeros(n, n);
        for i in 0..n {
            for j in 0..n {
                if b.in_band(i, j) {
                    let v = if i == j {
                        0.0
                    } else {
                        ((i * 7 + j * 3) % 11) as f64 - 4.5
                    };
                    b.add(i, j, v);
                    dense[(i, j)] = v;
                }
            }
        }
        let rhs: Vec<f64> = (0..n).map(|i| (i as f64).sin() + 1.0).collect();
        let expect = dense
            .lu()
            .solve(&nalgebra::DVector::from_vec(rhs.clone()))
            .expect("dense solve");
        let lu = b.lu().expect("banded lu");
        let mut x = rhs;
        lu.solve_in_place(&mut x);
        for i in 0..n {
            // Both are backward-stable solves of a well-conditioned system.
            assert!((x[i] - expect[i]).abs() < 1e-10 * (1.0 + expect[i].abs()));
        }
    }
}

//! Elementary functions that give the same bits natively and in the
//! browser.
//!
//! IEEE arithmetic and `sqrt` are exact on every target, but `pow`, `exp`,
//! `ln`, `cos` and `hypot` come from the platform's maths library natively
//! (glibc) and from the pure-Rust `libm` port in wasm, and the two may
//! differ in the last bit. In the moving-wheel run such a bit decides an
//! adaptive step now and then, and the summaries of the CLI and the page
//! then part at the integrator's tolerance (1e-7) instead of agreeing to
//! rounding. The run's path (the integrator's step control, the contact's
//! static compression, the wheel flat, the track forms' set-up) therefore
//! calls these, which are `libm`'s code on every target (in wasm, `pow`
//! and `ln` are the copy the standard library links there). So does the P2 force's
//! low-pass filter (`tan`), which also keeps a second copy of the
//! trigonometric argument reduction out of the page's module.

use crate::C64;

/// x^y.
#[inline]
pub fn pow(x: f64, y: f64) -> f64 {
    // In wasm the standard library's `powf` is the same `libm` code (linked
    // for the charts' log axes anyway): one copy in the module.
    #[cfg(target_arch = "wasm32")]
    {
        x.powf(y)
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        libm::pow(x, y)
    }
}

/// e^x.
#[inline]
pub fn exp(x: f64) -> f64 {
    libm::exp(x)
}

/// Natural logarithm.
#[inline]
pub fn ln(x: f64) -> f64 {
    // As for [`pow`]: in wasm, the standard library's copy of `libm`'s `log`.
    #[cfg(target_arch = "wasm32")]
    {
        x.ln()
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        libm::log(x)
    }
}

/// Cosine.
#[inline]
pub fn cos(x: f64) -> f64 {
    libm::cos(x)
}

/// Tangent.
#[inline]
pub fn tan(x: f64) -> f64 {
    libm::tan(x)
}

/// √(x² + y²) without overflow.
#[inline]
pub fn hypot(x: f64, y: f64) -> f64 {
    libm::hypot(x, y)
}

/// |z|.
#[inline]
pub fn norm(z: C64) -> f64 {
    hypot(z.re, z.im)
}

/// `x` rounded to the nearest 1e-6 (a position in m to the micrometre, a
/// length in mm to the nanometre): n/10⁶, the double nearest that decimal,
/// so that k·L prints as 1.95, not 1.9500000000000002. Exact on every
/// target (rounding and one correctly rounded division).
#[inline]
pub fn round_micro(x: f64) -> f64 {
    (x * 1e6).round() / 1e6
}

/// The principal square root of z (Re ≥ 0, the branch cut on the negative
/// real axis), by the algebraic formula √((|z| + Re z)/2) + i·sign(Im z)·
/// √((|z| − Re z)/2), the larger part computed first and the smaller from
/// Im z / (2·larger) to keep full precision.
pub fn csqrt(z: C64) -> C64 {
    if z.re == 0.0 && z.im == 0.0 {
        return C64::new(0.0, z.im);
    }
    let r = norm(z);
    if z.re >= 0.0 {
        let a = (0.5 * (r + z.re)).sqrt();
        C64::new(a, z.im / (2.0 * a))
    } else {
        let b = (0.5 * (r - z.re)).sqrt().copysign(z.im);
        C64::new(z.im / (2.0 * b), b)
    }
}

/// The roots of the monic polynomial z^n + a[n−1] z^{n−1} + … + a[0]
/// (n = `a.len()` ≥ 1, real coefficients), by the Aberth–Ehrlich
/// simultaneous iteration (Gauss–Seidel sweeps, cubic convergence for
/// simple roots):
///
/// z_i ← z_i − w_i / (1 − w_i Σ_{j≠i} 1/(z_i − z_j)),  w_i = p(z_i)/p′(z_i),
///
/// started on a circle of the Fujiwara bound's radius. `None` when a
/// coefficient is not finite or the sweeps do not settle (relative change
/// below 1e-13) within 500. A few hundred lines of eigenvalue code less
/// than a Schur decomposition of the companion matrix, for the page's
/// module; tested against it.
pub fn polynomial_roots(a: &[f64]) -> Option<Vec<C64>> {
    let n = a.len();
    if n == 0 || !a.iter().all(|v| v.is_finite()) {
        return None;
    }
    // Fujiwara: every root has |z| ≤ 2 max |a_k|^{1/(n−k)} (|a_0/2| for k = 0).
    let mut radius = 0.0f64;
    for (k, &ak) in a.iter().enumerate() {
        let v = if k == 0 { 0.5 * ak.abs() } else { ak.abs() };
        if v > 0.0 {
            radius = radius.max(pow(v, 1.0 / (n - k) as f64));
        }
    }
    let radius = if radius > 0.0 { 2.0 * radius } else { 1.0 };
    let eval = |z: C64| -> (C64, C64) {
        let (mut p, mut dp) = (C64::new(1.0, 0.0), C64::new(0.0, 0.0));
        for &ak in a.iter().rev() {
            dp = dp * z + p;
            p = p * z + C64::new(ak, 0.0);
        }
        (p, dp)
    };
    let mut z: Vec<C64> = (0..n)
        .map(|i| {
            let t = 2.0 * std::f64::consts::PI * i as f64 / n as f64 + 0.4;
            C64::new(
                radius * cos(t),
                radius * cos(t - 0.5 * std::f64::consts::PI),
            )
        })
        .collect();
    for _ in 0..500 {
        let mut change = 0.0f64;
        for i in 0..n {
            let (p, dp) = eval(z[i]);
            if p.re == 0.0 && p.im == 0.0 {
                continue;
            }
            let w = p / dp;
            let mut sum = C64::new(0.0, 0.0);
            for (j, zj) in z.iter().enumerate() {
                if j != i {
                    sum += C64::new(1.0, 0.0) / (z[i] - zj);
                }
            }
            let step = w / (C64::new(1.0, 0.0) - w * sum);
            if !step.is_finite() {
                return None;
            }
            z[i] -= step;
            change = change.max(norm(step) / norm(z[i]).max(f64::MIN_POSITIVE));
        }
        if change < 1e-13 {
            return Some(z);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polynomial_roots_of_known_factors() {
        // (z + 1)(z + 2)(z² + 0.02 z + 100)(z − 3): roots −1, −2, 3 and
        // −0.01 ± i·√(100 − 1e-4). Tolerance 1e-10 relative: simple roots
        // converge to round-off of the sweeps.
        let mut c = vec![1.0];
        for f in [
            vec![1.0, 1.0],
            vec![2.0, 1.0],
            vec![100.0, 0.02, 1.0],
            vec![-3.0, 1.0],
        ] {
            let mut next = vec![0.0; c.len() + f.len() - 1];
            for (i, ci) in c.iter().enumerate() {
                for (j, fj) in f.iter().enumerate() {
                    next[i + j] += ci * fj;
                }
            }
            c = next;
        }
        let roots = polynomial_roots(&c[..c.len() - 1]).expect("roots");
        let w = (100.0f64 - 1e-4).sqrt();
        for want in [
            C64::new(-1.0, 0.0),
            C64::new(-2.0, 0.0),
            C64::new(3.0, 0.0),
            C64::new(-0.01, w),
            C64::new(-0.01, -w),
        ] {
            let best = roots
                .iter()
                .map(|r| norm(*r - want))
                .fold(f64::INFINITY, f64::min);
            assert!(best < 1e-10 * norm(want).max(1.0), "{want}: {best:e}");
        }
        assert!(polynomial_roots(&[f64::NAN]).is_none());
    }

    #[test]
    fn the_square_root_squares_back_on_every_quadrant() {
        // Against the closed form z = w², w on a grid (round-off only: a
        // few ulps of |z|).
        for &re in &[-3.0, -1e-3, 0.0, 2e-7, 5.0] {
            for &im in &[-4.0, -1e-9, 0.0, 1e-9, 7.0] {
                let z = C64::new(re, im);
                let w = csqrt(z);
                assert!(w.re >= 0.0, "{z}: {w}");
                let e = norm(w * w - z);
                assert!(e <= 4.0 * f64::EPSILON * norm(z).max(1e-300), "{z}: {e}");
                // The principal branch, as num-complex's.
                if z.re != 0.0 || z.im != 0.0 {
                    assert!(norm(w - z.sqrt()) <= 4.0 * f64::EPSILON * norm(w), "{z}");
                }
            }
        }
    }
}

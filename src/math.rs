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
//! calls these, which are `libm` on every target.

use crate::C64;

/// x^y.
#[inline]
pub fn pow(x: f64, y: f64) -> f64 {
    libm::pow(x, y)
}

/// e^x.
#[inline]
pub fn exp(x: f64) -> f64 {
    libm::exp(x)
}

/// Natural logarithm.
#[inline]
pub fn ln(x: f64) -> f64 {
    libm::log(x)
}

/// Cosine.
#[inline]
pub fn cos(x: f64) -> f64 {
    libm::cos(x)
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

#[cfg(test)]
mod tests {
    use super::*;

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

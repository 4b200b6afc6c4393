//! Closed-form Green's function of an infinite Timoshenko beam, free or on a
//! continuous (Winkler) foundation, under a harmonic point force (e^{iωt}).
//!
//! Equations of motion (w displacement, positive down; ψ rotation; q load per
//! length; s foundation stiffness per length, complex):
//!
//! −ρAω² w − κGA (w'' − ψ') + s w = q,
//! −ρIω² ψ − EI ψ'' − κGA (w' − ψ) = 0.
//!
//! With w, ψ ∝ e^{−ikx} the wavenumbers satisfy, in z = k²,
//!
//! EI z² + [EI (s − ρAω²)/κGA − ρIω²] z + (s − ρAω²)(1 − ρIω²/κGA) = 0,
//!
//! two wave types. For x > 0 each root k_j is taken with Im k_j < 0 (decaying;
//! for vanishing damping this is the outgoing propagating wave e^{i(ωt − kx)}
//! or the evanescent one). The response to a unit force at x = 0 is
//! w(x) = Σ_j W_j e^{−i k_j |x|}, with the symmetry condition ψ(0) = 0 and the
//! shear-force jump 2κGA (w' − ψ)(0⁺) = −F, which give
//!
//! W_j = −i d_j / (2 EI k_j (z_j − z_other)),  d_j = 1 + (EI z_j − ρIω²)/κGA.
//!
//! This form has no cancellation in the Euler–Bernoulli limit κGA → ∞, where it
//! reduces to W = −i/(4EIk³), −1/(4EIk³).

use super::BeamProps;
use crate::C64;

/// The Green's function w(x)/F (m/N) of an infinite Timoshenko beam under a
/// unit harmonic point force at x = 0.
#[derive(Debug, Clone, Copy)]
pub struct BeamGreen {
    /// The two wavenumbers k_j (rad/m), Im k_j < 0.
    pub k: [C64; 2],
    /// Their amplitudes W_j (m/N).
    pub amp: [C64; 2],
}

impl BeamGreen {
    /// Builds the Green's function at angular frequency `omega` (rad/s > 0) on
    /// a foundation of complex stiffness per length `foundation` (N/m², zero for
    /// a free beam). Returns `None` where the wave solution degenerates (equal
    /// wavenumbers or a zero wavenumber), which happens only for ω = 0 on a free
    /// beam or at isolated exceptional points.
    pub fn new(beam: &BeamProps, omega: f64, foundation: C64) -> Option<BeamGreen> {
        let w2 = omega * omega;
        let ei = beam.ei;
        let kga = beam.kga;
        let p = foundation - beam.rho_a * w2; // s − ρAω²
        let a = ei;
        let b = ei * p / kga - beam.rho_i * w2;
        let c = p * (C64::new(1.0, 0.0) - beam.rho_i * w2 / kga);
        let sd = (b * b - a * c * 4.0).sqrt();
        // Stable quadratic roots: q = −(b ± sd)/2 with the larger modulus.
        let (q, sgn) = if (b + sd).norm() >= (b - sd).norm() {
            (-(b + sd) * 0.5, 1.0)
        } else {
            (-(b - sd) * 0.5, -1.0)
        };
        if q.norm() == 0.0 {
            return None;
        }
        let z = [q / a, c / q];
        // z[0] − z[1] = −sgn·sd/a, computed without cancellation.
        let dz = -sd * sgn / a;
        let mut k = [C64::new(0.0, 0.0); 2];
        let mut amp = [C64::new(0.0, 0.0); 2];
        for j in 0..2 {
            let mut kj = z[j].sqrt();
            if kj.im > 0.0 {
                kj = -kj;
            }
            let d = C64::new(1.0, 0.0) + (ei * z[j] - beam.rho_i * w2) / kga;
            let diff = if j == 0 { dz } else { -dz };
            let den = ei * kj * diff * 2.0;
            if den.norm() == 0.0 || !den.is_finite() {
                return None;
            }
            k[j] = kj;
            amp[j] = C64::new(0.0, -1.0) * d / den;
        }
        Some(BeamGreen { k, amp })
    }

    /// w(x)/F (m/N) at distance `x` (m) from the force.
    #[inline]
    pub fn eval(&self, x: f64) -> C64 {
        let ax = x.abs();
        let i = C64::new(0.0, 1.0);
        self.amp[0] * (-i * self.k[0] * ax).exp() + self.amp[1] * (-i * self.k[1] * ax).exp()
    }
}

/// Static Green's function of an infinite Timoshenko beam, defined up to a
/// rigid-body motion: g(x) = |x|³/(12 EI) − |x|/(2 κGA) (m/N). It satisfies
/// EI w'''' = δ − (EI/κGA) δ''; used with equilibrium conditions to close a
/// statically determinate superposition.
pub fn static_green(ei: C64, kga: C64, x: f64) -> C64 {
    let ax = x.abs();
    C64::new(ax * ax * ax / 12.0, 0.0) / ei - C64::new(ax / 2.0, 0.0) / kga
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn euler_beam() -> BeamProps {
        BeamProps {
            ei: C64::new(6.38e6, 0.0),
            kga: C64::new(1.0e18, 0.0),
            rho_a: 60.2,
            rho_i: 0.0,
        }
    }

    /// The Euler–Bernoulli closed form (κGA → ∞, no rotary inertia):
    /// w(x) = −(i e^{−ik|x|} + e^{−k|x|}) / (4 EI k³), k⁴ = ρAω²/EI.
    #[test]
    fn euler_limit_matches_closed_form() {
        let b = euler_beam();
        for f in [1.0, 50.0, 500.0, 3000.0] {
            let omega = 2.0 * std::f64::consts::PI * f;
            let g = BeamGreen::new(&b, omega, C64::new(0.0, 0.0)).expect("green");
            let k = (b.rho_a * omega * omega / b.ei.re).powf(0.25);
            let i = C64::new(0.0, 1.0);
            for x in [0.0, 0.1, 0.7, 2.0] {
                let exact = -(i * (-i * k * x).exp() + C64::new((-k * x).exp(), 0.0))
                    / (4.0 * b.ei.re * k * k * k);
                let got = g.eval(x);
                // κGA = 1e18 leaves a shear correction of order EI k²/κGA < 1e-8.
                assert_relative_eq!(
                    got.re,
                    exact.re,
                    max_relative = 1e-7,
                    epsilon = 1e-12 * exact.norm()
                );
                assert_relative_eq!(
                    got.im,
                    exact.im,
                    max_relative = 1e-7,
                    epsilon = 1e-12 * exact.norm()
                );
            }
        }
    }

    /// Winkler beam (Euler, static limit): drive-point compliance β/(2s),
    /// β = (s/4EI)^{1/4}.
    #[test]
    fn winkler_low_frequency_limit() {
        let b = euler_beam();
        let s = 7.0e7;
        let g = BeamGreen::new(&b, 1e-3, C64::new(s, 0.0)).expect("green");
        let beta = (s / (4.0 * b.ei.re)).powf(0.25);
        let exact = beta / (2.0 * s);
        // ω = 1e-3 rad/s: the inertia term ρAω² / s ~ 1e-12 is negligible.
        assert_relative_eq!(g.eval(0.0).re, exact, max_relative = 1e-9);
        assert!(g.eval(0.0).im.abs() < 1e-9 * exact);
    }
}

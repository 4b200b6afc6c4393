//! The stability margin both methods force on their poles (normalised
//! units, p̃ = p/ω_ref): what counts as decayed enough, and how a pole that
//! is not gets reflected into the left half-plane. Vector fitting reflects
//! its relocated poles (`vector_fit::Poles::stabilise`), the RFP fit the
//! roots of its denominator; the margin itself is set once, when the data
//! are prepared (`data::prepare`, from
//! [`FitOptions::min_decay_rad_s`](super::FitOptions::min_decay_rad_s)).

use crate::C64;

/// Relative part of the stability margin: a reflected pole gets
/// Re p̃ ≤ −STABILITY_FLOOR·max(|p̃|, 1e-3) at least, so "strictly stable" is
/// robust to rounding even with a zero absolute margin.
pub(crate) const STABILITY_FLOOR: f64 = 1e-9;

/// Stability margins (normalised): the smallest decay −Re p̃ of a reflected
/// complex pair, and of a reflected real pole.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Margin {
    pub pair: f64,
    pub real: f64,
}

/// Decay a pole of modulus |p̃| must reach when it is reflected:
/// max(margin, STABILITY_FLOOR·max(|p̃|, 1e-3)).
#[inline]
fn decay_margin(modulus: f64, margin: f64) -> f64 {
    margin.max(STABILITY_FLOOR * modulus.max(1e-3))
}

/// Whether a pole (real if `im == 0`) counts as stable: Re p̃ ≤ −½·margin.
/// The factor ½ lets a pole placed exactly at the margin survive a round
/// trip through polynomial coefficients and root finding.
#[inline]
pub(crate) fn is_decayed(p: C64, m: Margin) -> bool {
    let margin = if p.im == 0.0 { m.real } else { m.pair };
    p.re <= -0.5 * decay_margin(p.norm(), margin)
}

/// Reflects a pole into the left half-plane with the margin (Re → −|Re|, at
/// least the margin), leaving poles that already count as stable alone.
#[inline]
pub(crate) fn reflect(p: C64, m: Margin) -> C64 {
    if is_decayed(p, m) {
        p
    } else {
        let margin = if p.im == 0.0 { m.real } else { m.pair };
        C64::new(-(p.re.abs().max(decay_margin(p.norm(), margin))), p.im)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reflection_respects_the_margin() {
        let m = Margin {
            pair: 0.1,
            real: 0.2,
        };
        // Unstable pair → mirrored; stable but too slow real pole → margin.
        assert_eq!(reflect(C64::new(0.3, 1.0), m), C64::new(-0.3, 1.0));
        assert_eq!(reflect(C64::new(-0.05, 0.0), m), C64::new(-0.2, 0.0));
        // Already stable enough: untouched (≤ −½ margin counts).
        assert_eq!(reflect(C64::new(-0.06, 1.0), m), C64::new(-0.06, 1.0));
    }
}

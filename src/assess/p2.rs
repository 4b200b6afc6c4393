//! The practitioners' check of a dipped weld or joint: the P2 force of
//! Jenkins, Stephenson, Clayton, Morland and Lyon, *The effect of track and
//! vehicle parameters on wheel/rail vertical dynamic forces*, Railway
//! Engineering Journal 3 (1974) 2–16, beside the simulated force split into
//! its low-frequency (P2-like) part and its full (P1-like) peak.
//!
//! **The formula, exactly in this form** (versions with other damping terms
//! circulate; this is the one used here):
//!
//! P2 = P0 + 2α V √(Mu/(Mu+Mt)) · [1 − Ct π / (4 √(Kt (Mu+Mt)))] · √(Kt Mu)
//!
//! with P0 the static wheel load, 2α the total dip angle (rad), V the speed,
//! Mu the unsprung mass per wheel and Kt, Ct, Mt the equivalent track
//! stiffness, damping and mass per wheel. [`BRITISH_RAIL_TRACK`] holds the
//! track values usually quoted with it.
//!
//! **The dip angle from a profile** ([`dip_angle`]): on the profile as the
//! wheel sees it (dip positive), the deepest point x₀ and the two ramps to
//! the points a base b before and after it:
//! 2α = (r(x₀) − r(x₀ − b))/b + (r(x₀) − r(x₀ + b))/b.
//!
//! **The split of the simulated force** ([`low_pass`]): the force through a
//! zero-phase (forward and backward) second-order Butterworth low-pass
//! filter; its peak is the P2-like figure, the unfiltered peak the P1-like.

use serde::{Deserialize, Serialize};

/// Equivalent track of a P2 calculation, per wheel (SI).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct P2Track {
    /// Kt, N/m.
    pub stiffness_n_per_m: f64,
    /// Ct, N·s/m.
    pub damping_ns_per_m: f64,
    /// Mt, kg.
    pub mass_kg: f64,
}

/// The British Rail track values usually quoted with the formula: Kt =
/// 150 MN/m, Ct = 55.4 kN·s/m, Mt = 245 kg.
pub const BRITISH_RAIL_TRACK: P2Track = P2Track {
    stiffness_n_per_m: 150e6,
    damping_ns_per_m: 55.4e3,
    mass_kg: 245.0,
};

/// Inputs of the formula (SI).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct P2Problem {
    /// Total dip angle 2α, rad.
    pub dip_angle_rad: f64,
    /// Speed V, m/s.
    pub speed_m_s: f64,
    /// Unsprung mass per wheel Mu, kg.
    pub unsprung_mass_kg: f64,
    /// Static wheel load P0, N.
    pub wheel_load_n: f64,
    /// The equivalent track.
    pub track: P2Track,
}

/// The formula's result (SI), with its two factors.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct P2Force {
    /// P2, N.
    pub p2_n: f64,
    /// P2 − P0, N.
    pub increment_n: f64,
    /// √(Mu/(Mu+Mt)).
    pub mass_factor: f64,
    /// 1 − Ct π / (4 √(Kt (Mu+Mt))).
    pub damping_factor: f64,
}

/// Why the formula or the dip angle cannot be given.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum P2Error {
    /// The damping term reaches 1: the formula's track is overdamped beyond
    /// what it was derived for.
    #[error(
        "track damping Ct: its term Ct π / (4 √(Kt (Mu+Mt))) = {term:.3} is not below 1, where the formula does not hold; lower Ct or raise Kt"
    )]
    Overdamped {
        /// The damping term.
        term: f64,
    },
    /// A ramp's base reaches beyond the profile.
    #[error(
        "dip-angle base {base_mm} mm: the profile extends only {available_mm:.0} mm {side} its deepest point (x = {deepest_x_mm:.0} mm); shorten the base or measure a longer profile"
    )]
    BaseBeyondProfile {
        /// The base, mm.
        base_mm: f64,
        /// `"before"` or `"after"`.
        side: &'static str,
        /// What the profile has on that side, mm.
        available_mm: f64,
        /// The deepest point, mm.
        deepest_x_mm: f64,
    },
    /// The cut-off is not below the Nyquist frequency of the samples.
    #[error(
        "low-pass cut-off {cutoff_hz} Hz: the force is sampled at {sample_hz:.0} Hz, which resolves only below {nyquist_hz:.0} Hz; take a shorter output step"
    )]
    CutoffAboveNyquist {
        /// Cut-off, Hz.
        cutoff_hz: f64,
        /// Sampling rate, Hz.
        sample_hz: f64,
        /// Half of it, Hz.
        nyquist_hz: f64,
    },
}

/// The P2 force of Jenkins et al. (1974), in the form of the module docs.
/// The inputs are taken as checked (positive and finite) by the caller.
pub fn p2_force(p: &P2Problem) -> Result<P2Force, P2Error> {
    let (mu, t) = (p.unsprung_mass_kg, p.track);
    let total = mu + t.mass_kg;
    let mass_factor = (mu / total).sqrt();
    let term =
        t.damping_ns_per_m * std::f64::consts::PI / (4.0 * (t.stiffness_n_per_m * total).sqrt());
    if term >= 1.0 {
        return Err(P2Error::Overdamped { term });
    }
    let damping_factor = 1.0 - term;
    let increment_n = p.dip_angle_rad
        * p.speed_m_s
        * mass_factor
        * damping_factor
        * (t.stiffness_n_per_m * mu).sqrt();
    Ok(P2Force {
        p2_n: p.wheel_load_n + increment_n,
        increment_n,
        mass_factor,
        damping_factor,
    })
}

/// A dip angle read from a profile.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DipAngle {
    /// 2α, rad.
    pub total_rad: f64,
    /// The ramp before the deepest point, rad.
    pub before_rad: f64,
    /// The ramp after it, rad.
    pub after_rad: f64,
    /// The deepest point, mm.
    pub deepest_x_mm: f64,
    /// Its depth r(x₀), mm (dip positive).
    pub depth_mm: f64,
    /// The base b, mm.
    pub base_mm: f64,
}

/// Linear interpolation of (x, r) at `at` (x increasing, `at` inside).
fn interp(x: &[f64], r: &[f64], at: f64) -> f64 {
    let k = x.partition_point(|&v| v <= at).clamp(1, x.len() - 1);
    let (x0, x1) = (x[k - 1], x[k]);
    let u = if x1 > x0 { (at - x0) / (x1 - x0) } else { 0.0 };
    r[k - 1] + u * (r[k] - r[k - 1])
}

/// The total dip angle 2α of a profile (x mm increasing, r mm dip positive)
/// by the ramps over base `base_mm` each side of its deepest point (see the
/// module docs). A ramp that rises away from the dip counts; a base beyond
/// the profile is an error.
pub fn dip_angle(x_mm: &[f64], r_mm: &[f64], base_mm: f64) -> Result<DipAngle, P2Error> {
    let (k0, depth_mm) =
        r_mm.iter()
            .copied()
            .enumerate()
            .fold((0, f64::NEG_INFINITY), |(kb, rb), (k, r)| {
                if r > rb { (k, r) } else { (kb, rb) }
            });
    let x0 = x_mm[k0];
    let (first, last) = (x_mm[0], x_mm[x_mm.len() - 1]);
    // A hair of tolerance: a base that ends on the last sample is inside.
    let slack = 1e-9 * base_mm.max(1.0);
    for (side, available_mm) in [("before", x0 - first), ("after", last - x0)] {
        if available_mm + slack < base_mm {
            return Err(P2Error::BaseBeyondProfile {
                base_mm,
                side,
                available_mm,
                deepest_x_mm: x0,
            });
        }
    }
    let before = (x0 - base_mm).max(first);
    let after = (x0 + base_mm).min(last);
    let before_rad = (depth_mm - interp(x_mm, r_mm, before)) / base_mm;
    let after_rad = (depth_mm - interp(x_mm, r_mm, after)) / base_mm;
    Ok(DipAngle {
        total_rad: before_rad + after_rad,
        before_rad,
        after_rad,
        deepest_x_mm: x0,
        depth_mm,
        base_mm,
    })
}

/// `y` sampled every `dt_s` through a zero-phase second-order Butterworth
/// low-pass at `cutoff_hz`: the bilinear-transform biquad (cut-off
/// pre-warped, K = tan(π fc dt)) run forward, then backward, each started
/// in its steady state for the first sample it meets. Its gain is
/// |H(f)|² = 1 / (1 + (tan(π f dt)/K)⁴), no phase shift; a constant passes
/// unchanged.
pub fn low_pass(y: &[f64], dt_s: f64, cutoff_hz: f64) -> Result<Vec<f64>, P2Error> {
    let sample_hz = 1.0 / dt_s;
    if cutoff_hz.is_nan() || cutoff_hz >= 0.5 * sample_hz {
        return Err(P2Error::CutoffAboveNyquist {
            cutoff_hz,
            sample_hz,
            nyquist_hz: 0.5 * sample_hz,
        });
    }
    let k = crate::math::tan(std::f64::consts::PI * cutoff_hz * dt_s);
    let s2 = std::f64::consts::SQRT_2;
    let norm = 1.0 / (1.0 + s2 * k + k * k);
    let b0 = k * k * norm;
    let (b1, b2) = (2.0 * b0, b0);
    let a1 = 2.0 * (k * k - 1.0) * norm;
    let a2 = (1.0 - s2 * k + k * k) * norm;
    // Direct form II transposed; steady state for a constant u: y = u,
    // z1 = (1 − b0) u, z2 = (b2 − a2) u.
    let pass = |data: &mut [f64]| {
        let Some(&u) = data.first() else { return };
        let (mut z1, mut z2) = ((1.0 - b0) * u, (b2 - a2) * u);
        for v in data.iter_mut() {
            let x = *v;
            let out = b0 * x + z1;
            z1 = b1 * x - a1 * out + z2;
            z2 = b2 * x - a2 * out;
            *v = out;
        }
    };
    let mut out = y.to_vec();
    pass(&mut out);
    out.reverse();
    pass(&mut out);
    out.reverse();
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_constant_passes_the_low_pass_unchanged() {
        let y = vec![100.0; 500];
        let f = low_pass(&y, 1e-4, 200.0).unwrap();
        for v in f {
            assert!((v - 100.0).abs() < 1e-9, "{v}");
        }
    }

    #[test]
    fn the_cut_off_must_be_below_nyquist() {
        let e = low_pass(&[1.0, 2.0], 1e-3, 600.0).unwrap_err();
        assert!(e.to_string().contains("1000 Hz"), "{e}");
    }
}

//! Welds along a long measured profile: where they are, when the engineer
//! has not marked them, and the stretch of profile that each is assessed
//! on.
//!
//! **Proposed welds.** A weld shows on a rail survey as a local dip. The
//! profile is resampled at [`SITE_STEP_MM`] and smoothed by a 25 mm moving
//! average (as the wheel sees it, [`crate::irregularity::ContactFilter`]),
//! and at each point its local dip is
//!
//! d(x) = r̄(x) − mean of r̄ over [x − B/2, x + B/2]   (r positive = dip),
//!
//! the depth below the mean level of a base B (the straightedge's 1 m by
//! default). The proposed welds are the `count` largest local maxima of d
//! with d ≥ [`MIN_PROPOSED_DIP_MM`], at least `min_separation_mm` apart (a larger one wins),
//! deepest first. O(n) in the samples (prefix sums).

use super::AssessError;
use crate::irregularity::MeasuredProfile;
use serde::{Deserialize, Serialize};

/// Resampling step of the weld search, mm (the gradient index's).
pub const SITE_STEP_MM: f64 = super::GRADIENT_STEP_MM;

/// Smoothing of the weld search, mm (the paper's contact filter).
pub const SITE_SMOOTHING_MM: f64 = 25.0;

/// Default shortest distance between two proposed welds, mm.
pub const DEFAULT_MIN_SEPARATION_MM: f64 = 2000.0;

/// Half the stretch of profile each weld is assessed on, mm: the 1 m
/// straightedge centred on it and a quarter metre beyond each foot.
pub const SITE_HALF_WINDOW_MM: f64 = 750.0;

/// The shallowest local dip proposed as a weld, mm: below it, a dip is
/// the rail's roughness, not a weld worth a verdict.
pub const MIN_PROPOSED_DIP_MM: f64 = 0.02;

/// A weld proposed along a profile.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ProposedWeld {
    /// Where, profile x, mm (the deepest point of its local dip).
    pub x_mm: f64,
    /// Its local dip d (module docs), mm, > 0.
    pub local_dip_mm: f64,
}

/// The `count` deepest local dips of `profile` below the mean over
/// `base_mm`, at least `min_separation_mm` apart, deepest first (module
/// docs). Fewer when the profile has fewer dips.
pub fn propose_welds(
    profile: &MeasuredProfile,
    count: usize,
    base_mm: f64,
    min_separation_mm: f64,
) -> Result<Vec<ProposedWeld>, AssessError> {
    for (field, v) in [
        ("base_mm", base_mm),
        ("min_separation_mm", min_separation_mm),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(AssessError::InvalidParameter {
                field: field.into(),
                value: v,
                reason: "must be finite and > 0",
            });
        }
    }
    let h = SITE_STEP_MM;
    let first = profile.x_mm()[0];
    let r = super::geometry::resampled_5mm(profile, "the weld search")?;
    let n = r.len();
    let smooth = moving_mean(&r, (SITE_SMOOTHING_MM / h / 2.0).round() as usize);
    let level = moving_mean(&smooth, (base_mm / h / 2.0).round() as usize);
    let d: Vec<f64> = smooth.iter().zip(&level).map(|(a, b)| a - b).collect();
    let mut candidates: Vec<usize> = (0..n)
        .filter(|&k| {
            d[k] >= MIN_PROPOSED_DIP_MM
                && (k == 0 || d[k] >= d[k - 1])
                && (k + 1 == n || d[k] > d[k + 1])
        })
        .collect();
    // Deepest first, greedily: the deepest candidate left is taken when it
    // is far enough from those taken, else dropped (no general sort: a few
    // welds of many candidates, and a smaller page module).
    let mut out: Vec<ProposedWeld> = Vec::new();
    while out.len() < count {
        let Some((slot, &k)) = candidates
            .iter()
            .enumerate()
            .reduce(|a, b| if d[*b.1] > d[*a.1] { b } else { a })
        else {
            break;
        };
        candidates.swap_remove(slot);
        let xk = first + k as f64 * h;
        if out.iter().all(|w| (w.x_mm - xk).abs() >= min_separation_mm) {
            out.push(ProposedWeld {
                x_mm: xk,
                local_dip_mm: d[k],
            });
        }
    }
    Ok(out)
}

/// The centred moving mean over 2·half + 1 samples, the window shortened
/// at the ends (prefix sums).
fn moving_mean(v: &[f64], half: usize) -> Vec<f64> {
    let mut prefix = Vec::with_capacity(v.len() + 1);
    prefix.push(0.0);
    for &x in v {
        prefix.push(prefix[prefix.len() - 1] + x);
    }
    (0..v.len())
        .map(|k| {
            let lo = k.saturating_sub(half);
            let hi = (k + half + 1).min(v.len());
            (prefix[hi] - prefix[lo]) / (hi - lo) as f64
        })
        .collect()
}

/// The stretch of `profile` on which the weld at `x_mm` is assessed:
/// [x − 750 mm, x + 750 mm] ([`SITE_HALF_WINDOW_MM`]) within the profile.
pub fn site_window(profile: &MeasuredProfile, x_mm: f64) -> Result<MeasuredProfile, AssessError> {
    profile
        .window_mm(x_mm - SITE_HALF_WINDOW_MM, x_mm + SITE_HALF_WINDOW_MM)
        .map_err(|_| AssessError::InvalidParameter {
            field: "weld_x_mm".into(),
            value: x_mm,
            reason: "the weld must lie within the profile, with at least two samples near it",
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Three cosine dips of 0.3, 0.1 and 0.2 mm (200 mm long) on a 30 m
    /// profile with a gentle long wave: they are found deepest first, at
    /// their centres to the search step, with their depths (the long wave
    /// moves the local dip by < 0.01 mm; the 25 mm smoothing lowers a
    /// 200 mm cosine dip by 1 − sinc-like factor ≈ 1.5 %).
    #[test]
    fn finds_the_dips_deepest_first() {
        let dips = [(5000.0, 0.1), (12000.0, 0.3), (21000.0, 0.2)];
        let x: Vec<f64> = (0..=30000).map(f64::from).collect();
        let r: Vec<f64> = x
            .iter()
            .map(|&x| {
                let mut r = 0.02 * (2.0 * std::f64::consts::PI * x / 9000.0).sin();
                for (c, d) in dips {
                    let u: f64 = x - c;
                    if u.abs() < 100.0 {
                        r += d * 0.5 * (1.0 + (std::f64::consts::PI * u / 100.0).cos());
                    }
                }
                r
            })
            .collect();
        let p = MeasuredProfile::new(x, r).unwrap();
        let w = propose_welds(&p, 5, 1000.0, 2000.0).unwrap();
        assert!(w.len() >= 3);
        let want = [(12000.0, 0.3), (21000.0, 0.2), (5000.0, 0.1)];
        for (got, (x, d)) in w.iter().zip(want) {
            assert!((got.x_mm - x).abs() <= SITE_STEP_MM, "{got:?}");
            // Depth below the 1 m mean: the dip's own mean (0.2 m × d/2 over
            // 1 m = 0.1 d) is part of that mean, so d(x) ≈ 0.9 d, less the
            // smoothing; within 5 %.
            assert!((got.local_dip_mm / (0.9 * d) - 1.0).abs() < 0.05, "{got:?}");
        }
        // Only two asked: the two deepest.
        assert_eq!(propose_welds(&p, 2, 1000.0, 2000.0).unwrap().len(), 2);
        // A window around a dip, and none outside the profile.
        let win = site_window(&p, 12000.0).unwrap();
        assert_eq!(win.x_mm()[0], 11250.0);
        assert!(site_window(&p, 40000.0).is_err());
    }
}

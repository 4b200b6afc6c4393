//! The rolling-circle filter: the path of a wheel of radius R rolling over
//! the profile.
//!
//! With the running surface height z = −r (r positive = dip, paper Eq. 7),
//! taken as the piecewise-linear interpolant of the samples, the wheel
//! centre at abscissa x rests at the height of the **upper envelope of the
//! circles** of radius R centred on every point of the surface:
//!
//! ```text
//! c(x) = max over surface points s, |x − s| ≤ R, of  z(s) + √(R² − (x − s)²)
//! ```
//!
//! and the filtered surface is the path of the wheel's lowest point,
//! z_f(x) = c(x) − R, i.e. **r_f(x) = R − c(x)** in the dip-positive
//! convention. The wheel rests on the rail's high points: it bridges a dip
//! narrower than its contact and follows a dip wider than it. Since the
//! point s = x itself gives c ≥ z(x) + R, **r_f ≤ r everywhere**, with
//! equality wherever the wheel touches directly below its centre (at the
//! highest point of the profile, for one).
//!
//! **Exact evaluation.** The maximum over a segment z(s) = z_j + m(s − x_j)
//! is either at an end (a sample) or where the circle is tangent to it,
//! at s* = x + mR/√(1 + m²), where it equals z_line(x) + R·√(1 + m²).
//! Both are evaluated in closed form. **Pruning, exact too:** a surface
//! point can only beat the point below the centre if z(s) + √(R² − d²) ≥
//! z(x) + R; since z(s) ≤ z_max, only points within the half-width
//! w(x) = √(2RΔ − Δ²), Δ = z_max − z(x), can, so the cost is O(n·k) with k
//! the samples within ±w (≈ ±19 mm for a 0.4 mm deep weld at R = 460 mm).
//!
//! On a straight line of slope m the wheel centre sits R·√(1 + m²) above
//! the line: the filter returns the line shifted by R(√(1 + m²) − 1)
//! (2.3e-4 mm at 1 mrad for R = 460 mm), a constant that does not change
//! the dynamics. The surface beyond the measured ends is unknown and is
//! not used.

use super::{IrregularityError, MeasuredProfile, TooMuchWork};
use crate::input::finite_where;

/// A typical wheel radius, mm (a 920 mm diameter wheel).
pub const DEFAULT_WHEEL_RADIUS_MM: f64 = 460.0;

/// Most (output point, candidate sample) pairs one call may visit, 10⁸
/// (about 0.5 s); a 1 m weld at 1 mm needs ~10⁵.
pub const MAX_ROLLING_CIRCLE_PAIRS: usize = 100_000_000;

/// The rolling-circle filter of `profile` (x in mm, r in mm, dip positive)
/// for a wheel of radius `radius_mm` (> 0), evaluated at the profile's own
/// samples; returns r_f on the same x (see the module docs).
pub fn rolling_circle(
    profile: &MeasuredProfile,
    radius_mm: f64,
) -> Result<MeasuredProfile, IrregularityError> {
    finite_where(
        "wheel_radius_mm",
        radius_mm,
        radius_mm > 0.0,
        "must be finite and > 0",
    )?;
    let rr = radius_mm;
    let x = profile.x_mm();
    let z: Vec<f64> = profile.r_mm().iter().map(|&r| -r).collect();
    let n = x.len();
    let z_max = z.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let rr2 = rr * rr;
    // The reach of each output point: [lo, hi) of the samples that can win.
    let reach: Vec<(usize, usize)> = (0..n)
        .map(|i| {
            let delta = z_max - z[i];
            let w = if delta >= rr {
                rr
            } else {
                (2.0 * rr * delta - delta * delta).sqrt()
            };
            // A little slack against rounding; extra candidates cannot win wrongly.
            let w = (w * (1.0 + 1e-9) + 1e-9).min(rr);
            (
                x.partition_point(|&v| v < x[i] - w),
                x.partition_point(|&v| v <= x[i] + w),
            )
        })
        .collect();
    let pairs: usize = reach.iter().map(|(lo, hi)| hi - lo).sum();
    if pairs > MAX_ROLLING_CIRCLE_PAIRS {
        return Err(TooMuchWork {
            what: "the rolling circle",
            needed: pairs as f64,
            unit: "point pairs",
            max: MAX_ROLLING_CIRCLE_PAIRS as f64,
        }
        .into());
    }
    let mut out = Vec::with_capacity(n);
    for (i, &(lo, hi)) in reach.iter().enumerate() {
        let xi = x[i];
        let mut c = z[i] + rr;
        // Samples within reach.
        for j in lo..hi {
            let d = x[j] - xi;
            let under = rr2 - d * d;
            if under >= 0.0 {
                c = c.max(z[j] + under.sqrt());
            }
        }
        // Segments touching [x − w, x + w]: tangent contact inside a segment.
        for j in lo.saturating_sub(1)..hi.min(n - 1) {
            let (x0, x1) = (x[j], x[j + 1]);
            let m = (z[j + 1] - z[j]) / (x1 - x0);
            let root = (1.0 + m * m).sqrt();
            let s = xi + m * rr / root;
            if s > x0 && s < x1 {
                c = c.max(z[j] + m * (xi - x0) + rr * root);
            }
        }
        out.push(rr - c);
    }
    MeasuredProfile::new(x.to_vec(), out)
}

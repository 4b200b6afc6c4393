//! Straightedge deviation and gradient index of a weld profile.
//!
//! Input profiles use the crate's convention (**r positive = dip**, paper
//! Eq. 7). The straightedge readings use the measuring straightedges'
//! convention, **rail high positive, rail low negative**: a reading is the
//! height of the running surface above the straightedge, h = c − r, with c
//! the straightedge line in the r convention. Field names carry the sign:
//! `peak_high_mm` ≥ 0, `dip_low_mm` ≤ 0.

use super::error::{AssessError, check};
use crate::irregularity::{MeasuredProfile, TooMuchWork};
use serde::{Deserialize, Serialize};

/// The straightedge base, mm (1 m).
pub const STRAIGHTEDGE_BASE_MM: f64 = 1000.0;

/// Resampling step of the gradient index, mm.
pub const GRADIENT_STEP_MM: f64 = 5.0;

/// Samples of the gradient index's moving average.
pub const GRADIENT_AVERAGE_SAMPLES: usize = 5;

/// Relative slack on the base length, so that a profile measured over
/// exactly 1 m (x from 0 to 1000 mm, possibly with rounding in the last
/// digit) counts as 1 m long.
const BASE_SLACK: f64 = 1e-9;

/// What a straightedge of base B reads on a profile.
///
/// **How the base is laid.** The straightedge stands on its two feet at the
/// ends of the window [a, a + B] **centred on the weld** (a = x_c − B/2), as
/// electronic weld straightedges do (they measure from the line through
/// their end supports, placed symmetrically over the weld): the reference
/// is the chord through the surface at both feet,
/// c(x) = r(a) + (r(a+B) − r(a))·(x − a)/B (r convention, feet interpolated
/// linearly between samples). The reading at a sample x_j inside the window
/// is h_j = c(x_j) − r_j (**rail high +, rail low −**); both feet read 0. A
/// straight ramp therefore reads 0 whatever its slope.
///
/// **The weld centre x_c** is given, or by default the middle of the
/// profile (a profile of exactly B is then read over its whole length; a
/// longer one, e.g. a 1.2 m measurement, over its central 1 m). A window
/// reaching beyond the profile (by more than 1e-9·B) is an error. A
/// straightedge slid along a long profile is deliberately not offered: with
/// a foot in a dip it reports the level rail beside the dip as "high".
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StraightedgeReading {
    /// Base length B, mm.
    pub base_mm: f64,
    /// Near foot a of the window, profile x, mm (far foot at a + B).
    pub window_start_x_mm: f64,
    /// Largest height of the surface above the straightedge, **rail high,
    /// positive** (≥ 0), mm.
    pub peak_high_mm: f64,
    /// Where it is, profile x, mm.
    pub peak_high_x_mm: f64,
    /// Lowest height of the surface relative to the straightedge, **rail
    /// low, negative** (≤ 0), mm: a 0.15 mm dip reads −0.15.
    pub dip_low_mm: f64,
    /// Where it is, profile x, mm.
    pub dip_low_x_mm: f64,
}

impl StraightedgeReading {
    /// The straightedge's two feet on `profile` (the one it was read on):
    /// (x mm, r mm, dip positive) at x = a and x = a + B (the far foot
    /// clamped to the last sample within the 1e-9·B slack). The line between
    /// them is the straightedge, for drawing.
    pub fn feet_mm(&self, profile: &MeasuredProfile) -> [(f64, f64); 2] {
        let x = profile.x_mm();
        let b = (self.window_start_x_mm + self.base_mm).min(x[x.len() - 1]);
        [
            (
                self.window_start_x_mm,
                profile.r_at_mm(self.window_start_x_mm),
            ),
            (b, profile.r_at_mm(b)),
        ]
    }
}

/// The straightedge reading on a 1 m base ([`STRAIGHTEDGE_BASE_MM`])
/// centred on the middle of the profile; see [`StraightedgeReading`].
pub fn straightedge_1m(profile: &MeasuredProfile) -> Result<StraightedgeReading, AssessError> {
    straightedge(profile, STRAIGHTEDGE_BASE_MM, None)
}

/// The straightedge reading on a base of `base_mm` (> 0) centred on
/// `centre_x_mm` (profile x; `None` = the middle of the profile); see
/// [`StraightedgeReading`]. O(n).
pub fn straightedge(
    profile: &MeasuredProfile,
    base_mm: f64,
    centre_x_mm: Option<f64>,
) -> Result<StraightedgeReading, AssessError> {
    check("base_mm", base_mm, base_mm > 0.0, "must be finite and > 0")?;
    let (x, r) = (profile.x_mm(), profile.r_mm());
    let n = x.len();
    let (first, last) = (x[0], x[n - 1]);
    let length_mm = profile.length_mm();
    let slack = BASE_SLACK * base_mm;
    if length_mm < base_mm - slack {
        return Err(AssessError::ProfileShorterThanBase { length_mm, base_mm });
    }
    let centre = match centre_x_mm {
        Some(c) => check("weld_x_mm", c, true, "must be finite")?,
        None => 0.5 * (first + last),
    };
    let (mut a, mut b) = (centre - 0.5 * base_mm, centre + 0.5 * base_mm);
    if a < first - slack || b > last + slack {
        return Err(AssessError::StraightedgeOutsideProfile {
            centre_x_mm: centre,
            base_mm,
            first_mm: first,
            last_mm: last,
        });
    }
    // Within the slack, the feet sit on the end samples.
    a = a.max(first);
    b = b.min(last);
    let (r_a, r_b) = (profile.r_at_mm(a), profile.r_at_mm(b));
    let slope = (r_b - r_a) / (b - a);
    let mut out = StraightedgeReading {
        base_mm,
        window_start_x_mm: a,
        peak_high_mm: 0.0,
        peak_high_x_mm: a,
        dip_low_mm: 0.0,
        dip_low_x_mm: a,
    };
    for (&xj, &rj) in x.iter().zip(r) {
        if xj <= a || xj >= b {
            continue;
        }
        let h = r_a + slope * (xj - a) - rj;
        if h > out.peak_high_mm {
            out.peak_high_mm = h;
            out.peak_high_x_mm = xj;
        }
        if h < out.dip_low_mm {
            out.dip_low_mm = h;
            out.dip_low_x_mm = xj;
        }
    }
    Ok(out)
}

/// The gradient index: the largest slope of the running surface after
/// resampling to 5 mm and a 5-sample moving average.
///
/// With the profile resampled by linear interpolation at u_k = x_first +
/// k·h (h = [`GRADIENT_STEP_MM`], k = 0 … while u_k ≤ x_last), the moving
/// average s_j = (1/5)·Σ_{m=0}^{4} r(u_{j+m}) sits at u_{j+2}, and the slope
/// between neighbours g_j = (s_{j+1} − s_j)/h sits at u_{j+2} + h/2. The
/// index is max_j |g_j| in mrad (1 mrad = 0.001 mm/mm). The sign convention
/// does not matter for |g|.
///
/// On a sinusoid of wavelength λ and slope amplitude A (both filters
/// linear), the average multiplies the amplitude by sin(5kh/2)/(5·sin(kh/2))
/// and the difference quotient the slope by sin(kh/2)/(kh/2), k = 2π/λ:
/// together g_max = A·sin(πL/λ)/(πL/λ) with L = 5h = 25 mm (at the sample
/// phase where the peak falls on a midpoint).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GradientIndex {
    /// max |g|, mrad.
    pub max_abs_slope_mrad: f64,
    /// Where, profile x, mm (a midpoint u_{j+2} + h/2).
    pub x_mm: f64,
}

/// `profile` resampled every [`GRADIENT_STEP_MM`] from its first sample
/// (linear in between; an end lying on the grid up to rounding is kept);
/// `what` names the computation in the size error.
pub(crate) fn resampled_5mm(
    profile: &MeasuredProfile,
    what: &'static str,
) -> Result<Vec<f64>, AssessError> {
    let h = GRADIENT_STEP_MM;
    let x = profile.x_mm();
    let (first, last) = (x[0], x[x.len() - 1]);
    let count_f = ((profile.length_mm() + 1e-9 * h) / h).floor() + 1.0;
    let max = crate::irregularity::MAX_GRID_POINTS as f64;
    if count_f > max {
        return Err(TooMuchWork {
            what,
            needed: count_f,
            unit: "5 mm samples",
            max,
        }
        .into());
    }
    Ok((0..count_f as usize)
        .map(|k| profile.r_at_mm((first + k as f64 * h).min(last)))
        .collect())
}

/// Computes the [`GradientIndex`] of `profile`. Needs at least 25 mm of
/// profile (6 resampled points).
pub fn gradient_index(profile: &MeasuredProfile) -> Result<GradientIndex, AssessError> {
    let h = GRADIENT_STEP_MM;
    let m = GRADIENT_AVERAGE_SAMPLES;
    let first = profile.x_mm()[0];

    let needed_mm = m as f64 * h;
    let length_mm = profile.length_mm();
    let resampled = resampled_5mm(profile, "the gradient index")?;
    if resampled.len() < m + 1 {
        return Err(AssessError::ProfileTooShortForGradient {
            length_mm,
            needed_mm,
        });
    }
    let averaged: Vec<f64> = resampled
        .windows(m)
        .map(|w| w.iter().sum::<f64>() / m as f64)
        .collect();
    let mut best = GradientIndex {
        max_abs_slope_mrad: 0.0,
        x_mm: first + (m / 2) as f64 * h + 0.5 * h,
    };
    for (j, pair) in averaged.windows(2).enumerate() {
        let g = ((pair[1] - pair[0]) / h).abs() * 1e3;
        if g > best.max_abs_slope_mrad {
            best.max_abs_slope_mrad = g;
            best.x_mm = first + (j + m / 2) as f64 * h + 0.5 * h;
        }
    }
    Ok(best)
}

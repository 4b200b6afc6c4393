//! Property tests of the weld-assessment geometry: the rolling-circle path
//! never lies below the rail surface and touches it; no profile makes the
//! geometry panic or return a non-finite figure.
#![cfg(not(target_arch = "wasm32"))]

use proptest::prelude::*;
use wheelrail::assess::{gradient_index, rolling_circle, straightedge};
use wheelrail::irregularity::MeasuredProfile;

/// Rounding of R − (z + √(R² − d²)) at R ≤ 2000 mm: ~1e-12 mm; 1e-9 is ample.
const ROUNDING_MM: f64 = 1e-9;

/// Profiles of 2…300 samples, spacings 0.1…20 mm, r in ±2 mm.
fn profiles() -> impl Strategy<Value = MeasuredProfile> {
    prop::collection::vec((0.1f64..20.0, -2.0f64..2.0), 2..300).prop_map(|v| {
        let mut x = 0.0;
        let (mut xs, mut rs) = (Vec::new(), Vec::new());
        for (dx, r) in v {
            xs.push(x);
            rs.push(r);
            x += dx;
        }
        MeasuredProfile::new(xs, rs).expect("valid by construction")
    })
}

proptest! {
    #[test]
    fn rolling_circle_path_never_below_rail_and_touches(
        p in profiles(),
        radius in 20.0f64..2000.0,
    ) {
        let f = rolling_circle(&p, radius).unwrap();
        // Dip positive: the wheel path is above the rail ⇔ r_f ≤ r.
        let mut gap_min = f64::INFINITY;
        for (&r, &rf) in p.r_mm().iter().zip(f.r_mm()) {
            prop_assert!(rf.is_finite());
            prop_assert!(rf <= r + ROUNDING_MM, "r_f = {rf} below the rail r = {r}");
            gap_min = gap_min.min(r - rf);
        }
        // It touches somewhere (at least at the profile's highest point).
        prop_assert!(gap_min <= ROUNDING_MM, "never touches: min gap {gap_min}");
    }

    #[test]
    fn geometry_never_panics_and_is_finite(p in profiles(), base in 1.0f64..3000.0) {
        if let Ok(s) = straightedge(&p, base, None) {
            prop_assert!(s.peak_high_mm >= 0.0 && s.dip_low_mm <= 0.0);
            prop_assert!(s.peak_high_mm.is_finite() && s.dip_low_mm.is_finite());
        }
        if let Ok(g) = gradient_index(&p) {
            prop_assert!(g.max_abs_slope_mrad.is_finite() && g.max_abs_slope_mrad >= 0.0);
        }
    }
}

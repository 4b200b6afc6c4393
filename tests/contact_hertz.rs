//! Hertzian contact, paper Eq. (7).

use approx::assert_relative_eq;
use wheelrail::contact::{Contact, ContactError, PAPER_C_H_GN_PER_M15};

#[test]
fn static_compression_closed_form() {
    let c = Contact::from_gn_per_m15(PAPER_C_H_GN_PER_M15).unwrap();
    let w = 100e3; // paper: W = 100 kN
    let d0 = c.static_compression_m(w).unwrap();
    // Closed form (W/C_H)^{2/3} = (100e3 / 93.7e9)^{2/3} = 1.0443e-4 m.
    let expected = (w / 93.7e9_f64).powf(2.0 / 3.0);
    // Same formula: only rounding differences allowed.
    assert_relative_eq!(d0, expected, max_relative = 1e-14);
    assert_relative_eq!(d0, 1.044_3e-4, max_relative = 1e-4);
    // And the force at δ0 gives back W (round trip through the 3/2 power).
    assert_relative_eq!(c.force_n(d0), w, max_relative = 1e-12);
    // Linearised stiffness 3/2 C_H^{2/3} W^{1/3}.
    let k = c.static_stiffness_n_per_m(w).unwrap();
    assert_relative_eq!(
        k,
        1.5 * 93.7e9_f64.powf(2.0 / 3.0) * w.powf(1.0 / 3.0),
        max_relative = 1e-12
    );
    assert_eq!(c.static_compression_m(0.0).unwrap(), 0.0);
}

#[test]
fn unit_conversion_round_trip() {
    let c = Contact::from_gn_per_m15(93.7).unwrap();
    assert_relative_eq!(c.c_h_n_per_m15(), 93.7e9, max_relative = 1e-15);
    assert_relative_eq!(c.c_h_gn_per_m15(), 93.7, max_relative = 1e-15);
    assert_eq!(c, Contact::paper());
}

#[test]
fn continuity_at_zero_compression() {
    let c = Contact::paper();
    assert_eq!(c.force_n(0.0), 0.0);
    assert_eq!(c.force_n(-1e-3), 0.0);
    assert_eq!(c.stiffness_n_per_m(0.0), 0.0);
    // f(ε) = C_H ε^{3/2} → 0 as ε → 0⁺: at ε = 1e-12 m, f = 93.7e9·1e-18 ≈ 9.4e-8 N.
    let eps = 1e-12;
    assert!(c.force_n(eps) < 1e-7);
    assert!(c.force_n(eps) > 0.0);
    // Derivative also continuous: 1.5·C_H·ε^{1/2} = 1.4e5 N/m at 1e-12 m, vs 1.4e9 N/m at
    // 1e-4 m (≈ δ0): it vanishes like √ε.
    assert!(c.stiffness_n_per_m(eps) < 1.01e-4 * c.stiffness_n_per_m(1e-4));
    // Finite-difference check of df/dδ at δ0 (central difference, h = 1e-9 m, error O(h²)).
    let d = 1e-4;
    let h = 1e-9;
    let fd = (c.force_n(d + h) - c.force_n(d - h)) / (2.0 * h);
    assert_relative_eq!(c.stiffness_n_per_m(d), fd, max_relative = 1e-6);
    let (f, k) = c.force_and_stiffness(d);
    assert_eq!(f, c.force_n(d));
    assert_eq!(k, c.stiffness_n_per_m(d));
}

#[test]
fn invalid_inputs_are_typed_errors() {
    assert!(matches!(
        Contact::new(0.0),
        Err(ContactError::NotPositive {
            field: "c_h_n_per_m15",
            ..
        })
    ));
    assert!(matches!(
        Contact::new(f64::NAN),
        Err(ContactError::NotFinite { .. })
    ));
    assert!(matches!(
        Contact::from_gn_per_m15(-1.0),
        Err(ContactError::NotPositive {
            field: "c_h_gn_per_m15",
            ..
        })
    ));
    let c = Contact::paper();
    assert!(matches!(
        c.static_compression_m(-1.0),
        Err(ContactError::Negative {
            field: "load_n",
            ..
        })
    ));
    assert!(matches!(
        c.static_compression_m(f64::INFINITY),
        Err(ContactError::NotFinite { .. })
    ));
}

#[test]
fn serde_validates() {
    let c: Contact = serde_json::from_str(r#"{"c_h_n_per_m15": 9.37e10}"#).unwrap();
    assert_eq!(c.c_h_n_per_m15(), 9.37e10);
    assert!(serde_json::from_str::<Contact>(r#"{"c_h_n_per_m15": -1}"#).is_err());
    let json = serde_json::to_string(&c).unwrap();
    assert_eq!(serde_json::from_str::<Contact>(&json).unwrap(), c);
}

#[cfg(not(target_arch = "wasm32"))]
mod props {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// Eq. (7) is unilateral: the force is never negative (nor NaN) for any finite δ.
        #[test]
        fn force_never_negative(delta in -1.0f64..1.0, c_h in 1e6f64..1e12) {
            let c = Contact::new(c_h).unwrap();
            let f = c.force_n(delta);
            prop_assert!(f >= 0.0);
            prop_assert!(f.is_finite());
            prop_assert!(c.stiffness_n_per_m(delta) >= 0.0);
            if delta <= 0.0 { prop_assert_eq!(f, 0.0); }
        }

        /// Monotone: more compression, more force.
        #[test]
        fn force_monotone(a in -1e-3f64..1e-3, b in -1e-3f64..1e-3) {
            let c = Contact::paper();
            let (lo, hi) = if a < b { (a, b) } else { (b, a) };
            prop_assert!(c.force_n(lo) <= c.force_n(hi));
        }
    }
}

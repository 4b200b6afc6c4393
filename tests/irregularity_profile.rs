//! Irregularity r(x) (positive = dip): interpolation, contact-patch filter,
//! wheel flat (Eq. 8), placement, sums, validation.

use approx::assert_relative_eq;
use std::f64::consts::PI;
use wheelrail::irregularity::{
    ContactFilter, Detrend, Irregularity, IrregularityError, MeasuredProfile, Placement,
    RailProfile, Weld, WeldAnchor, WheelFlat,
};

/// Placement that maps profile x (mm) to track x = x_mm/1000 m: anchor on
/// profile x = 0 at track 0.
fn identity_weld(profile: MeasuredProfile, filter: ContactFilter, detrend: Detrend) -> Weld {
    Weld {
        filter,
        detrend,
        anchor: WeldAnchor::ProfileX {
            x_mm: profile.x_mm()[0],
        },
        ..Weld::new(
            profile,
            Placement::new(0.6, profile_origin_m(), 0, 0.0).unwrap(),
        )
    }
}

fn profile_origin_m() -> f64 {
    0.0
}

fn sampled(x0: f64, x1: f64, dx: f64, f: impl Fn(f64) -> f64) -> MeasuredProfile {
    let n = ((x1 - x0) / dx).round() as usize;
    let x: Vec<f64> = (0..=n).map(|i| x0 + i as f64 * dx).collect();
    let r = x.iter().map(|&x| f(x)).collect();
    MeasuredProfile::new(x, r).unwrap()
}

#[test]
fn linear_interpolation_hand_computed() {
    let p = MeasuredProfile::new(vec![0.0, 10.0, 20.0], vec![0.0, 1.0, -1.0]).unwrap();
    assert_eq!(p.r_at_mm(5.0), 0.5);
    assert_eq!(p.r_at_mm(10.0), 1.0);
    assert_eq!(p.r_at_mm(15.0), 0.0);
    assert_eq!(p.r_at_mm(17.5), -0.5);
    assert_eq!(p.r_at_mm(20.0), -1.0);
    // Zero outside the profile.
    assert_eq!(p.r_at_mm(-0.1), 0.0);
    assert_eq!(p.r_at_mm(20.1), 0.0);
    assert_eq!(p.r_at_mm(f64::NAN), 0.0);
    // Prepared without filter or detrend on a 1 mm grid, in SI: the same
    // values (the knots lie on the grid, so linear-on-linear is exact).
    let rail = Irregularity::Weld(identity_weld(p, ContactFilter::None, Detrend::None))
        .prepare()
        .unwrap();
    assert_relative_eq!(rail.r_m(0.005), 0.5e-3, max_relative = 1e-12);
    assert_relative_eq!(rail.r_m(0.0175), -0.5e-3, max_relative = 1e-12);
    assert_eq!(rail.r_m(0.0201), 0.0);
    assert_eq!(rail.r_m(-1.0), 0.0);
}

#[test]
fn moving_average_of_a_ramp_is_the_ramp() {
    // r = 0.001·x on [0, 1000] mm at 5 mm spacing, 25 mm window: the mean of
    // a linear function over a centred window is its centre value, exactly,
    // wherever the window lies inside the profile.
    let p = sampled(0.0, 1000.0, 5.0, |x| 1e-3 * x);
    for x in [12.5, 100.0, 333.3, 500.0, 987.5] {
        assert_relative_eq!(
            p.moving_average_mm(x, 25.0).unwrap(),
            1e-3 * x,
            max_relative = 1e-12
        );
    }
    // Near an end the zero extension pulls it down: at x = 0, the window is
    // half outside: mean = (1/25)∫₀^12.5 0.001 s ds = 0.001·12.5²/50 = 3.125e-3.
    assert_relative_eq!(
        p.moving_average_mm(0.0, 25.0).unwrap(),
        3.125e-3,
        max_relative = 1e-12
    );
    // The prepared profile (exact window integral sampled on a 1 mm grid).
    let rail = Irregularity::Weld(identity_weld(p, ContactFilter::default(), Detrend::None))
        .prepare()
        .unwrap();
    for x_mm in [50.0, 250.5, 600.0] {
        assert_relative_eq!(
            rail.r_m(x_mm * 1e-3),
            1e-3 * x_mm * 1e-3,
            max_relative = 1e-9
        );
    }
    // With the chord removed, a ramp is no irregularity at all.
    let p = sampled(0.0, 1000.0, 5.0, |x| 1e-3 * x);
    let rail = Irregularity::Weld(identity_weld(p, ContactFilter::default(), Detrend::Chord))
        .prepare()
        .unwrap();
    assert!(rail.r_m(0.5).abs() < 1e-15);
}

#[test]
fn moving_average_of_a_cosine_attenuates_by_sinc() {
    // Moving average over L of cos(2πx/λ): gain sin(πL/λ)/(πL/λ).
    // Profile sampled every 0.25 mm: the piecewise-linear approximation of the
    // cosine changes the gain by ≈ (2π·0.25/λ)²/12 < 2.1e-4 for λ ≥ 25 mm.
    let l = 25.0;
    // (λ, a crest kλ inside the profile and on the 1 mm grid)
    for (lambda, x) in [
        (400.0, 800.0),
        (100.0, 1000.0),
        (50.0, 1000.0),
        (37.5, 1050.0),
    ] {
        let p = sampled(0.0, 2000.0, 0.25, |x| (2.0 * PI * x / lambda).cos());
        let a = PI * l / lambda;
        let gain = a.sin() / a;
        let direct = p.moving_average_mm(x, l).unwrap();
        assert!(
            (direct - gain).abs() < 3e-4,
            "λ {lambda}: {direct} vs {gain}"
        );
        let rail = Irregularity::Weld(identity_weld(p, ContactFilter::default(), Detrend::None))
            .prepare()
            .unwrap();
        // Grid points every 1 mm from x = −13 mm: the crest is on the grid.
        assert!((rail.r_m(x * 1e-3) * 1e3 - gain).abs() < 3e-4, "λ {lambda}");
    }
    // λ = L: the window spans one full wavelength, the output vanishes.
    let p = sampled(0.0, 2000.0, 0.25, |x| (2.0 * PI * x / 25.0).cos());
    assert!(p.moving_average_mm(1000.0, 25.0).unwrap().abs() < 1e-12);
}

#[test]
fn wheel_flat_depth_and_length_eq8() {
    // Paper Fig. 8: d = 0.9 mm, l = 100 mm, R = 0.45 m.
    let flat = WheelFlat {
        depth_mm: 0.9,
        length_mm: 100.0,
        first_contact_m: 1.0,
        wheel_radius_m: Some(0.45),
    };
    assert_eq!(flat.r_of_z_mm(0.0), 0.0);
    assert_relative_eq!(flat.r_of_z_mm(50.0), 0.9, max_relative = 1e-15);
    assert_relative_eq!(flat.r_of_z_mm(25.0), 0.45, max_relative = 1e-14);
    assert!(flat.r_of_z_mm(100.0).abs() < 1e-15);
    assert_eq!(flat.r_of_z_mm(100.1), 0.0);
    let rail = Irregularity::Flat(flat).prepare().unwrap();
    // Depth d at the middle, zero at both ends and outside.
    assert_relative_eq!(rail.r_m(1.05), 0.9e-3, max_relative = 1e-12);
    assert_eq!(rail.r_m(0.999), 0.0);
    assert!(rail.r_m(1.0).abs() < 1e-18);
    assert!(rail.r_m(1.1).abs() < 1e-15);
    assert_eq!(rail.r_m(1.1001), 0.0);
    // Once per revolution: again at 1 + 2π·0.45 = 3.8274 m, and at k = 3.
    let c = 2.0 * PI * 0.45;
    assert_relative_eq!(rail.r_m(1.05 + c), 0.9e-3, max_relative = 1e-9);
    assert_relative_eq!(rail.r_m(1.025 + 3.0 * c), 0.45e-3, max_relative = 1e-9);
    assert_eq!(rail.r_m(1.2 + c), 0.0);
    // Without a radius: once only.
    let once = Irregularity::Flat(WheelFlat {
        wheel_radius_m: None,
        ..flat
    })
    .prepare()
    .unwrap();
    assert_eq!(once.r_m(1.05 + c), 0.0);
    assert_eq!(once.support_m(), Some((1.0, 1.1)));
    assert_eq!(rail.support_m(), Some((1.0, f64::INFINITY)));
}

#[test]
fn placement_relative_to_the_sleepers() {
    // A symmetric cosine dip, 0.3 mm deep, 200 mm long, deepest at profile x = 100 mm.
    let dip = || {
        sampled(0.0, 200.0, 1.0, |x| {
            0.15 * (1.0 - (2.0 * PI * x / 200.0).cos())
        })
    };
    // Paper, Section 5: the dip 10 cm before a sleeper on a 0.6 m spacing:
    // fraction (0.6 − 0.1)/0.6 of bay 2, counted from a sleeper at 0.3 m.
    let place = Placement::new(0.6, 0.3, 2, 5.0 / 6.0).unwrap();
    assert_relative_eq!(
        place.anchor_m(),
        0.3 + 2.0 * 0.6 + 0.5,
        max_relative = 1e-15
    );
    let rail = Irregularity::Weld(Weld::new(dip(), place))
        .prepare()
        .unwrap();
    // The deepest point is at the anchor, 0.1 m before the sleeper at 2.1 m.
    let (mut best_x, mut best_r) = (0.0, f64::NEG_INFINITY);
    for i in 0..=4000 {
        let x = 1.8 + i as f64 * 1e-4;
        if rail.r_m(x) > best_r {
            (best_x, best_r) = (x, rail.r_m(x));
        }
    }
    assert!((best_x - 2.0).abs() < 1.5e-3, "deepest at {best_x}");
    assert!((2.1 - best_x - 0.1).abs() < 1.5e-3);
    // Symmetric around the anchor (filter and dip both symmetric).
    for d in [0.01, 0.05, 0.09] {
        assert_relative_eq!(rail.r_m(2.0 - d), rail.r_m(2.0 + d), max_relative = 1e-9);
    }
    // Over a sleeper (fraction 0) and at midspan (0.5).
    for (frac, at) in [(0.0, 0.3 + 1.2), (0.5, 0.3 + 1.2 + 0.3)] {
        let place = Placement::new(0.6, 0.3, 2, frac).unwrap();
        let rail = Irregularity::Weld(Weld {
            anchor: WeldAnchor::Centre,
            ..Weld::new(dip(), place)
        })
        .prepare()
        .unwrap();
        assert!(rail.r_m(at) > rail.r_m(at - 0.01) && rail.r_m(at) > rail.r_m(at + 0.01));
        // The filtered profile spans the 200 mm dip plus L/2 = 12.5 mm each
        // side; the 1 mm grid, aligned on the first sample, pads 13 mm.
        let (a, b) = rail.support_m().unwrap();
        assert_relative_eq!(a, at - 0.1 - 0.013, max_relative = 1e-12);
        assert_relative_eq!(b, at + 0.1 + 0.013, max_relative = 1e-12);
        assert_eq!(rail.r_m(a - 1e-9), 0.0);
        assert_eq!(rail.r_m(a), 0.0); // grid end: the window [−25.5, −0.5] mm misses the profile
    }
}

#[test]
fn chord_removal_and_straightedge() {
    // A 0.2 mm dip on a tilted base from −0.05 to +0.05 mm.
    let p = sampled(0.0, 1000.0, 1.0, |x| {
        -0.05
            + 1e-4 * x
            + if (400.0..=600.0).contains(&x) {
                0.1 * (1.0 - (2.0 * PI * (x - 400.0) / 200.0).cos())
            } else {
                0.0
            }
    });
    let d = p.chord_removed();
    assert!(d.r_mm()[0].abs() < 1e-15 && d.r_mm()[1000].abs() < 1e-15);
    assert_relative_eq!(d.r_mm()[500], 0.2, max_relative = 1e-12);
    // The 1 m straightedge on this 1 m profile stands on its end points:
    // it reads the chord-removed dip.
    let s = wheelrail::assess::straightedge_1m(&p).unwrap();
    assert_relative_eq!(s.dip_low_mm, -0.2, max_relative = 1e-12);
    assert!(s.peak_high_mm < 1e-12);
}

#[test]
fn sum_and_none() {
    assert_eq!(Irregularity::None.prepare().unwrap().r_m(1.0), 0.0);
    assert_eq!(RailProfile::smooth().r_m(1.0), 0.0);
    assert_eq!(Irregularity::None.prepare().unwrap().support_m(), None);
    let flat = WheelFlat {
        depth_mm: 2.0,
        length_mm: 150.0,
        first_contact_m: 0.5,
        wheel_radius_m: None,
    };
    let weld = Weld::new(
        sampled(0.0, 200.0, 1.0, |x| {
            0.15 * (1.0 - (2.0 * PI * x / 200.0).cos())
        }),
        Placement::new(0.6, 0.0, 1, 0.0).unwrap(),
    );
    let a = Irregularity::Flat(flat).prepare().unwrap();
    let b = Irregularity::Weld(weld.clone()).prepare().unwrap();
    let sum = Irregularity::Sum {
        parts: vec![
            Irregularity::Flat(flat),
            Irregularity::Sum {
                parts: vec![Irregularity::Weld(weld), Irregularity::None],
            },
        ],
    }
    .prepare()
    .unwrap();
    for i in 0..200 {
        let x = i as f64 * 0.005;
        assert_eq!(sum.r_m(x), a.r_m(x) + b.r_m(x));
    }
    // Flat on [0.5, 0.65] m; weld deepest point at 0.6 m, profile ±0.1 m, grid pad 13 mm.
    let (lo, hi) = sum.support_m().unwrap();
    assert_relative_eq!(lo, 0.5 - 0.013, max_relative = 1e-12);
    assert_relative_eq!(hi, 0.7 + 0.013, max_relative = 1e-12);
}

#[test]
fn serde_round_trip_validates() {
    let irr = Irregularity::Sum {
        parts: vec![
            Irregularity::Flat(WheelFlat {
                depth_mm: 0.9,
                length_mm: 100.0,
                first_contact_m: 0.08,
                wheel_radius_m: Some(0.45),
            }),
            Irregularity::Weld(Weld::new(
                MeasuredProfile::new(vec![0.0, 1.0, 2.0], vec![0.0, 0.1, 0.0]).unwrap(),
                Placement::new(0.6, 0.0, 0, 0.5).unwrap(),
            )),
        ],
    };
    let j = serde_json::to_string(&irr).unwrap();
    assert_eq!(serde_json::from_str::<Irregularity>(&j).unwrap(), irr);
    // A profile read from JSON is validated.
    let bad = r#"{"kind":"weld","profile":{"x_mm":[0,2,1],"r_mm":[0,0,0]},
        "placement":{"sleeper_spacing_m":0.6,"first_sleeper_m":0,"bay":0,"fraction_of_spacing":0}}"#;
    assert!(serde_json::from_str::<Irregularity>(bad).is_err());
    // Defaults fill detrend, filter, anchor, grid step.
    let ok = r#"{"kind":"weld","profile":{"x_mm":[0,1,2],"r_mm":[0,0.1,0]},
        "placement":{"sleeper_spacing_m":0.6,"first_sleeper_m":0,"bay":0,"fraction_of_spacing":0}}"#;
    let w: Irregularity = serde_json::from_str(ok).unwrap();
    let Irregularity::Weld(w) = w else { panic!() };
    assert_eq!(w.filter, ContactFilter::MovingAverage { length_mm: 25.0 });
    assert_eq!(w.detrend, Detrend::Chord);
    assert_eq!(w.grid_step_mm, 1.0);
}

#[test]
fn invalid_inputs_are_typed_errors() {
    use IrregularityError::*;
    let e = MeasuredProfile::new(vec![0.0], vec![0.0]).unwrap_err();
    assert_eq!(e, TooFewPoints { found: 1 });
    let e = MeasuredProfile::new(vec![0.0, 1.0], vec![0.0]).unwrap_err();
    assert_eq!(e, LengthMismatch { x_len: 2, r_len: 1 });
    let e = MeasuredProfile::new(vec![0.0, 1.0, 1.0], vec![0.0; 3]).unwrap_err();
    assert_eq!(
        e,
        DuplicateX {
            index: 2,
            x_mm: 1.0
        }
    );
    let e = MeasuredProfile::new(vec![0.0, 2.0, 1.0], vec![0.0; 3]).unwrap_err();
    assert!(matches!(e, UnsortedX { index: 2, .. }));
    let e = MeasuredProfile::new(vec![0.0, 1.0], vec![0.0, f64::NAN]).unwrap_err();
    assert!(matches!(
        e,
        NonFiniteSample {
            field: "r_mm",
            index: 1,
            ..
        }
    ));
    let e = MeasuredProfile::new(vec![f64::INFINITY, 1.0], vec![0.0, 0.0]).unwrap_err();
    assert!(matches!(
        e,
        NonFiniteSample {
            field: "x_mm",
            index: 0,
            ..
        }
    ));
    assert!(matches!(
        Placement::new(0.6, 0.0, 0, 1.0).unwrap_err(),
        InvalidParameter {
            field: "fraction_of_spacing",
            ..
        }
    ));
    assert!(matches!(
        Placement::new(0.0, 0.0, 0, 0.0).unwrap_err(),
        InvalidParameter {
            field: "sleeper_spacing_m",
            ..
        }
    ));
    let p = MeasuredProfile::new(vec![0.0, 1.0], vec![0.0, 0.0]).unwrap();
    let pl = Placement::new(0.6, 0.0, 0, 0.0).unwrap();
    let weld = |f: fn(&mut Weld)| {
        let mut w = Weld::new(p.clone(), pl);
        f(&mut w);
        Irregularity::Weld(w).prepare().unwrap_err()
    };
    assert!(matches!(
        weld(|w| w.filter = ContactFilter::MovingAverage { length_mm: -1.0 }),
        InvalidParameter {
            field: "filter.length_mm",
            ..
        }
    ));
    assert!(matches!(
        weld(|w| w.grid_step_mm = 0.0),
        InvalidParameter {
            field: "grid_step_mm",
            ..
        }
    ));
    assert!(matches!(
        weld(|w| w.grid_step_mm = 1e-12),
        TooManyGridPoints { .. }
    ));
    assert!(matches!(
        weld(|w| w.anchor = WeldAnchor::ProfileX { x_mm: 5.0 }),
        AnchorOutsideProfile { .. }
    ));
    let flat = WheelFlat {
        depth_mm: 1.0,
        length_mm: 100.0,
        first_contact_m: 0.0,
        wheel_radius_m: Some(0.01),
    };
    assert!(matches!(
        Irregularity::Flat(flat).prepare().unwrap_err(),
        InvalidParameter {
            field: "wheel_radius_m",
            ..
        }
    ));
    assert!(matches!(
        Irregularity::Flat(WheelFlat {
            length_mm: 0.0,
            ..flat
        })
        .prepare()
        .unwrap_err(),
        InvalidParameter {
            field: "length_mm",
            ..
        }
    ));
    assert!(matches!(
        Irregularity::Flat(WheelFlat {
            depth_mm: f64::NAN,
            ..flat
        })
        .prepare()
        .unwrap_err(),
        InvalidParameter {
            field: "depth_mm",
            ..
        }
    ));
}

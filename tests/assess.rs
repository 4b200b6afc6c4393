//! Weld assessment geometry (issue #8) against hand-computed cases:
//! straightedge, gradient index, rolling circle, bands and limits.

use approx::assert_relative_eq;
use std::f64::consts::PI;
use wheelrail::assess::{
    AssessError, Criteria, GeometryOptions, GradientLimits, SpeedInterpolation, ToleranceBands,
    assess_geometry, gradient_index, rolling_circle, straightedge, straightedge_1m,
};
use wheelrail::irregularity::{CsvOptions, MeasuredProfile, parse_profile_csv};

/// Rounding of sums of a few hundred terms of size ≤ 1 mm: far below this.
const ROUNDING_MM: f64 = 1e-12;

fn profile(x: Vec<f64>, f: impl Fn(f64) -> f64) -> MeasuredProfile {
    let r = x.iter().map(|&x| f(x)).collect();
    MeasuredProfile::new(x, r).unwrap()
}

fn grid(first: f64, last: f64, step: f64) -> Vec<f64> {
    let n = ((last - first) / step).round() as usize;
    (0..=n).map(|i| first + i as f64 * step).collect()
}

/// r = d/2·(1 − cos(2π(x − x0)/λ)) on [x0, x0 + λ], 0 elsewhere (dip positive).
fn cosine_dip(d: f64, lambda: f64, x0: f64) -> impl Fn(f64) -> f64 {
    move |x| {
        let u = x - x0;
        if (0.0..=lambda).contains(&u) {
            0.5 * d * (1.0 - (2.0 * PI * u / lambda).cos())
        } else {
            0.0
        }
    }
}

#[test]
fn cosine_dip_gradient_is_analytic_slope_times_the_25mm_sinc() {
    // d = 0.2 mm, λ = 200 mm: the raw maximum slope is πd/λ = 3.1416 mrad.
    // The dip starts at 402.5 mm so that its steepest point, x0 + λ/4 =
    // 452.5 mm, is a midpoint u + h/2 of the 5 mm resampling grid (u = 0, 5,
    // …). The 5-sample average of 5 mm samples scales a sinusoid by
    // sin(5kh/2)/(5 sin(kh/2)); the difference quotient scales its slope by
    // sin(kh/2)/(kh/2); together by sin(πL/λ)/(πL/λ), L = 25 mm. The
    // averaging window (440…465 mm) lies inside the dip, where the profile
    // is exactly the cosine, so the index equals that value.
    let (d, lambda) = (0.2, 200.0);
    let p = profile(grid(0.0, 1000.0, 1.0), cosine_dip(d, lambda, 402.5));
    let g = gradient_index(&p).unwrap();
    let raw_mrad = PI * d / lambda * 1e3;
    let a = PI * 25.0 / lambda;
    let expected = raw_mrad * a.sin() / a;
    // Only rounding: slopes from differences of 1e-1 mm values over 5 mm.
    assert_relative_eq!(g.max_abs_slope_mrad, expected, max_relative = 1e-9);
    assert!(g.x_mm == 452.5 || g.x_mm == 552.5, "at {}", g.x_mm);
    // The average never steepens it: below the raw πd/λ, by 2.5 % here.
    assert!(g.max_abs_slope_mrad < raw_mrad && g.max_abs_slope_mrad > 0.97 * raw_mrad);
}

#[test]
fn cosine_dip_gradient_same_from_5mm_samples() {
    // The same dip sampled every 5 mm on the grid: resampling is the identity.
    let (d, lambda) = (0.3, 300.0);
    let x0 = 302.5 - 75.0; // steepest point 302.5 mm, a midpoint
    let p = profile(grid(0.0, 1000.0, 5.0), cosine_dip(d, lambda, x0));
    let g = gradient_index(&p).unwrap();
    let a = PI * 25.0 / lambda;
    assert_relative_eq!(
        g.max_abs_slope_mrad,
        PI * d / lambda * 1e3 * a.sin() / a,
        max_relative = 1e-9 // rounding only
    );
}

#[test]
fn straight_ramp_reads_zero_and_its_slope() {
    // r = 0.05 + 0.002·x (2 mrad), 1 m at 1 mm: the straightedge on its two
    // feet lies along the ramp, so it reads 0; the average of a line is the
    // line, so the gradient index is the slope exactly.
    let p = profile(grid(0.0, 1000.0, 1.0), |x| 0.05 + 0.002 * x);
    let s = straightedge_1m(&p).unwrap();
    assert!(s.peak_high_mm.abs() < ROUNDING_MM && s.dip_low_mm.abs() < ROUNDING_MM);
    let g = gradient_index(&p).unwrap();
    assert_relative_eq!(g.max_abs_slope_mrad, 2.0, max_relative = 1e-9); // rounding
    // Same on a 2.5 m ramp (every 1 m window).
    let p = profile(grid(0.0, 2500.0, 1.0), |x| -0.001 * x);
    let s = straightedge_1m(&p).unwrap();
    assert!(s.peak_high_mm.abs() < 1e-11 && s.dip_low_mm.abs() < 1e-11); // |r| ≤ 2.5 mm
}

#[test]
fn straightedge_signs_rail_low_negative_rail_high_positive() {
    // A 0.15 mm dip at 500 mm and a 0.04 mm crown (r = −0.04) at 200 mm.
    let dip = cosine_dip(0.15, 200.0, 400.0);
    let crown = cosine_dip(-0.04, 100.0, 150.0);
    let p = profile(grid(0.0, 1000.0, 1.0), |x| dip(x) + crown(x));
    let s = straightedge_1m(&p).unwrap();
    assert_relative_eq!(s.dip_low_mm, -0.15, epsilon = ROUNDING_MM);
    assert_eq!(s.dip_low_x_mm, 500.0);
    assert_relative_eq!(s.peak_high_mm, 0.04, epsilon = ROUNDING_MM);
    assert_eq!(s.peak_high_x_mm, 200.0);
    assert_eq!(s.base_mm, 1000.0);
}

#[test]
fn straightedge_on_a_tilted_profile_reads_from_the_chord_of_its_feet() {
    // The dip on a 1 mrad slope: the feet follow the slope, the reading is
    // the dip alone.
    let dip = cosine_dip(0.2, 200.0, 400.0);
    let p = profile(grid(0.0, 1000.0, 1.0), |x| dip(x) + 1e-3 * x);
    let s = straightedge_1m(&p).unwrap();
    assert_relative_eq!(s.dip_low_mm, -0.2, epsilon = ROUNDING_MM);
}

#[test]
fn longer_profile_reads_the_window_centred_on_the_weld() {
    // 3 m at 1 mm with a 0.12 mm dip at 2.1 m and a 0.05 mm crown at 0.4 m,
    // on level rail, plus a 1 mrad tilt.
    let dip = cosine_dip(0.12, 200.0, 2000.0);
    let crown = cosine_dip(-0.05, 100.0, 350.0);
    let p = profile(grid(0.0, 3000.0, 1.0), |x| dip(x) + crown(x) + 1e-3 * x);
    // Centred on the dip: feet at 1600 and 2600 mm on level rail.
    let s = straightedge(&p, 1000.0, Some(2100.0)).unwrap();
    assert_eq!(s.window_start_x_mm, 1600.0);
    assert_relative_eq!(s.dip_low_mm, -0.12, epsilon = ROUNDING_MM);
    assert_eq!(s.dip_low_x_mm, 2100.0);
    assert!(s.peak_high_mm.abs() < ROUNDING_MM);
    // Centred on the crown.
    let s = straightedge(&p, 1000.0, Some(600.0)).unwrap();
    assert_relative_eq!(s.peak_high_mm, 0.05, epsilon = ROUNDING_MM);
    assert_eq!(s.peak_high_x_mm, 400.0);
    // Default: the middle, [1000, 2000] mm: level rail, reads 0.
    let s = straightedge_1m(&p).unwrap();
    assert_eq!(s.window_start_x_mm, 1000.0);
    assert!(s.peak_high_mm.abs() < ROUNDING_MM && s.dip_low_mm.abs() < ROUNDING_MM);
    // A window beyond the profile is an error naming weld_x_mm.
    let e = straightedge(&p, 1000.0, Some(2700.0)).unwrap_err();
    assert!(e.to_string().starts_with("weld_x_mm = 2700"), "{e}");
    // Feet between samples are interpolated: 5 mm samples, centre 2102.5 mm.
    let p = profile(grid(0.0, 3000.0, 5.0), |x| dip(x) + 2e-3 * x);
    let s = straightedge(&p, 1000.0, Some(2102.5)).unwrap();
    assert_eq!(s.window_start_x_mm, 1602.5);
    assert_relative_eq!(s.dip_low_mm, -0.12, epsilon = ROUNDING_MM);
    let [(xa, ra), (xb, rb)] = s.feet_mm(&p);
    assert_eq!((xa, xb), (1602.5, 2602.5));
    assert_relative_eq!(ra, 2e-3 * 1602.5, epsilon = ROUNDING_MM); // on the tilt
    assert_relative_eq!(rb, 2e-3 * 2602.5, epsilon = ROUNDING_MM);
}

#[test]
fn short_profiles_are_errors_naming_the_problem() {
    let p = profile(grid(0.0, 999.0, 1.0), |_| 0.0);
    let e = straightedge_1m(&p).unwrap_err();
    assert!(matches!(e, AssessError::ProfileShorterThanBase { .. }));
    assert!(e.to_string().contains("999 mm long"), "{e}");
    let p = profile(grid(0.0, 20.0, 1.0), |_| 0.0);
    assert!(matches!(
        gradient_index(&p).unwrap_err(),
        AssessError::ProfileTooShortForGradient { .. }
    ));
    let p = profile(grid(0.0, 1000.0, 1.0), |_| 0.0);
    let e = straightedge(&p, f64::NAN, None).unwrap_err();
    assert!(e.to_string().starts_with("base_mm = NaN"), "{e}");
    let e = rolling_circle(&p, -1.0).unwrap_err();
    assert_eq!(
        e.to_string(),
        "irregularity: wheel_radius_mm = -1 is invalid: must be finite and > 0"
    );
    // Absurd sizes are refused, not attempted: 1 km between two samples
    // (2·10⁸ samples of 5 mm), and 2·10⁵ samples of 1 µm all within reach.
    let p = MeasuredProfile::new(vec![0.0, 1e9], vec![0.0, 0.0]).unwrap();
    let e = gradient_index(&p).unwrap_err();
    assert!(matches!(e, AssessError::TooLarge { .. }), "{e}");
    let x = grid(0.0, 200.0, 1e-3);
    let r = x.iter().map(|&x| (x * 0.1).sin()).collect();
    let e = rolling_circle(&MeasuredProfile::new(x, r).unwrap(), 460.0).unwrap_err();
    assert!(e.to_string().contains("rolling circle needs"), "{e}");
}

#[test]
fn rolling_circle_bridges_a_v_notch_at_the_circle_sag() {
    // A V-notch 2 mm deep and 20 mm wide (half-width a = 10 mm) in flat rail.
    // Its flanks (slope 0.2) are far steeper than the wheel's circle at the
    // rims (a/√(R² − a²) = 0.022), so the wheel centred over the notch rests
    // on the two rims and its lowest point sinks by the sag
    // R − √(R² − a²) = a²/(R + √(R² − a²)) = 0.1087 mm, not 2 mm.
    let (rr, a, depth) = (460.0, 10.0, 2.0);
    let p = profile(grid(-200.0, 200.0, 0.5), |x: f64| {
        (depth * (1.0 - x.abs() / a)).max(0.0)
    });
    let f = rolling_circle(&p, rr).unwrap();
    let sag = a * a / (rr + (rr * rr - a * a).sqrt());
    let (i_max, max) =
        f.r_mm()
            .iter()
            .copied()
            .enumerate()
            .fold(
                (0, f64::NEG_INFINITY),
                |b, (i, v)| if v > b.1 { (i, v) } else { b },
            );
    // R − √(R² − a²) evaluated at R = 460 mm loses ~1e-13 mm to cancellation.
    assert_relative_eq!(max, sag, epsilon = 1e-10);
    assert_eq!(f.x_mm()[i_max], 0.0);
    assert!(max < 0.06 * depth);
    // Outside the wheel's reach of the notch the rail is unchanged.
    for (&x, (&r, &rf)) in f.x_mm().iter().zip(p.r_mm().iter().zip(f.r_mm())) {
        if x.abs() >= a + 1.0 {
            assert!((rf - r).abs() < ROUNDING_MM * 1e3, "x = {x}: {rf} vs {r}");
        }
    }
}

#[test]
fn rolling_circle_follows_a_wide_dip() {
    // A 0.2 mm × 1000 mm cosine dip: its curvature (d/2)(2π/λ)² = 7.9e-6 /mm
    // is far below the wheel's 1/R, so the wheel reaches the bottom. The only
    // change: on a sampled (piecewise-linear) slope m the wheel rides
    // R(√(1+m²) − 1) ≤ R m²/2 high; m ≤ πd/λ = 6.3e-4 gives ≤ 9.1e-5 mm.
    let (rr, d, lambda) = (460.0, 0.2, 1000.0);
    let p = profile(grid(0.0, 1400.0, 1.0), cosine_dip(d, lambda, 200.0));
    let f = rolling_circle(&p, rr).unwrap();
    let m = PI * d / lambda;
    let bound = rr * m * m / 2.0 + ROUNDING_MM * 1e3;
    for (&r, &rf) in p.r_mm().iter().zip(f.r_mm()) {
        assert!(
            rf <= r + ROUNDING_MM * 1e3 && r - rf <= bound,
            "{rf} vs {r}"
        );
    }
    let max = f.r_mm().iter().copied().fold(f64::NEG_INFINITY, f64::max);
    assert_relative_eq!(max, d, epsilon = bound);
}

#[test]
fn rolling_circle_on_constant_and_linear_profiles() {
    let rr = 460.0;
    // Constant: unchanged (rounding of R + z at R = 460 mm: ~1e-13 mm).
    let p = profile(grid(0.0, 500.0, 1.0), |_| 0.1);
    let f = rolling_circle(&p, rr).unwrap();
    for (&r, &rf) in p.r_mm().iter().zip(f.r_mm()) {
        assert_relative_eq!(rf, r, epsilon = ROUNDING_MM * 1e1);
    }
    // A line of slope m (here falling: r increases): the centre rides
    // R·√(1+m²) above it, so r_f = r − R(√(1+m²) − 1) exactly, except
    // within R|m|/√(1+m²) of the ends, where the tangent point would lie
    // beyond the measured profile.
    for m in [3e-3, -2e-2] {
        let p = profile(grid(0.0, 800.0, 2.0), |x| 0.3 + m * x);
        let f = rolling_circle(&p, rr).unwrap();
        let shift = rr * ((1.0 + m * m).sqrt() - 1.0);
        let reach = rr * m.abs() + 1.0;
        let mut checked = 0;
        for ((&x, &r), &rf) in p.x_mm().iter().zip(p.r_mm()).zip(f.r_mm()) {
            if x > reach && x < 800.0 - reach {
                // rounding of z + m(x − x0) + R√(1+m²) at ~460 mm
                assert_relative_eq!(rf, r - shift, epsilon = 1e-11);
                checked += 1;
            }
        }
        assert!(checked > 300);
    }
}

#[test]
fn rolling_circle_matches_a_dense_brute_force_envelope() {
    // Oracle: circles centred on the piecewise-linear surface sampled every
    // δ = 0.01 mm, all within R. It can only miss the true maximum by the
    // change of z(s) + √(R² − (x − s)²) over δ/2 (slope of the surface plus
    // that of the circle, ≤ 2·max|m| + 0.2 here), so
    // 0 ≤ exact − brute ≤ (2·max|m| + 0.2)·δ/2.
    let rr = 300.0;
    let x = grid(0.0, 120.0, 4.0);
    let r: Vec<f64> = x
        .iter()
        .map(|&x| 0.3 * (x * 0.37).sin() + 0.2 * (x * 0.11).cos())
        .collect();
    let p = MeasuredProfile::new(x.clone(), r).unwrap();
    let f = rolling_circle(&p, rr).unwrap();
    let max_m = p
        .r_mm()
        .windows(2)
        .map(|w| ((w[1] - w[0]) / 4.0).abs())
        .fold(0.0, f64::max);
    let delta = 0.01;
    let dense = grid(0.0, 120.0, delta);
    for (i, &xi) in x.iter().enumerate() {
        let c = dense
            .iter()
            .filter(|&&s| (s - xi).abs() <= rr)
            .map(|&s| -p.r_at_mm(s) + (rr * rr - (s - xi).powi(2)).sqrt())
            .fold(f64::NEG_INFINITY, f64::max);
        let brute = rr - c;
        let exact = f.r_mm()[i];
        let bound = (2.0 * max_m + 0.2) * delta / 2.0;
        assert!(
            brute - exact >= -1e-9 && brute - exact <= bound,
            "x = {xi}: exact {exact}, brute {brute}, bound {bound}"
        );
    }
}

#[test]
fn gradient_limit_table_hits_the_published_points_and_is_monotone() {
    let g = GradientLimits::shipped().unwrap();
    assert_eq!(g.interpolation, SpeedInterpolation::LinearInInverseSpeed);
    // The published values (rounding only).
    assert_relative_eq!(g.limit_mrad(40.0).unwrap(), 3.2, max_relative = 1e-12);
    assert_relative_eq!(g.limit_mrad(300.0).unwrap(), 1.0, max_relative = 1e-12);
    // Halfway in 1/V, 1/V = (1/40 + 1/300)/2, V = 70.588 km/h: halfway in limit.
    let v = 2.0 / (1.0 / 40.0 + 1.0 / 300.0);
    assert_relative_eq!(g.limit_mrad(v).unwrap(), 2.1, max_relative = 1e-12);
    // Clamped outside the table.
    assert_eq!(g.limit_mrad(10.0).unwrap(), 3.2);
    assert_eq!(g.limit_mrad(350.0).unwrap(), 1.0);
    // Monotone non-increasing over 1…400 km/h, strictly inside the table.
    let mut prev = f64::INFINITY;
    for k in 1..=400 {
        let l = g.limit_mrad(f64::from(k)).unwrap();
        assert!(l <= prev, "{k} km/h: {l} > {prev}");
        if k > 40 && k <= 300 {
            assert!(l < prev);
        }
        prev = l;
    }
    // The other interpolations also hit the points; log V at the geometric mean.
    for interp in [
        SpeedInterpolation::LinearInLogSpeed,
        SpeedInterpolation::LinearInSpeed,
    ] {
        let h = GradientLimits {
            interpolation: interp,
            ..g.clone()
        };
        assert_relative_eq!(h.limit_mrad(40.0).unwrap(), 3.2, max_relative = 1e-12);
        assert_relative_eq!(h.limit_mrad(300.0).unwrap(), 1.0, max_relative = 1e-12);
    }
    let h = GradientLimits {
        interpolation: SpeedInterpolation::LinearInLogSpeed,
        ..g.clone()
    };
    assert_relative_eq!(
        h.limit_mrad((40.0f64 * 300.0).sqrt()).unwrap(),
        2.1,
        max_relative = 1e-12
    );
    assert!(g.limit_mrad(0.0).is_err() && g.limit_mrad(f64::NAN).is_err());
}

#[test]
fn band_selection_by_speed() {
    let b = ToleranceBands::shipped().unwrap();
    // Labelled as example values, not claimed from a standard.
    assert!(
        b.source.contains("example acceptance values"),
        "{}",
        b.source
    );
    assert!(!b.source.to_lowercase().contains("issue"), "{}", b.source);
    let low = b.band_for(159.0).unwrap();
    assert_eq!((low.dip_low_min_mm, low.peak_high_max_mm), (-0.2, 0.3));
    let high = b.band_for(160.0).unwrap();
    assert_eq!((high.dip_low_min_mm, high.peak_high_max_mm), (0.0, 0.3));
    assert_eq!(b.band_for(400.0).unwrap(), high);
    assert_eq!(b.band_for(1.0).unwrap(), low);
}

fn bands_json(bands: &str) -> String {
    format!(r#"{{"schema_version": 1, "source": "test", "base_mm": 1000, "bands": [{bands}]}}"#)
}

#[test]
fn bad_bands_are_typed_errors_naming_the_field() {
    let band = |from: &str, to: &str| {
        format!(
            r#"{{"from_kmh": {from}, "to_kmh": {to}, "dip_low_min_mm": -0.2, "peak_high_max_mm": 0.3}}"#
        )
    };
    let cases = [
        (
            bands_json(&format!("{},{}", band("0", "100"), band("120", "null"))),
            "bands[1].from_kmh = 120 km/h",
        ),
        (
            bands_json(&format!("{},{}", band("0", "130"), band("120", "null"))),
            "bands[1].from_kmh = 120 km/h",
        ),
        (
            bands_json(&format!("{},{}", band("0", "null"), band("120", "null"))),
            "bands[0].to_kmh is null",
        ),
        (
            bands_json(&band("50", "40")),
            "bands[0].to_kmh = 40 is invalid",
        ),
        (bands_json(""), "bands is empty"),
        (
            bands_json(
                r#"{"from_kmh": 0, "to_kmh": null, "dip_low_min_mm": 0.1, "peak_high_max_mm": 0.3}"#,
            ),
            "bands[0].dip_low_min_mm = 0.1 is invalid",
        ),
        (
            bands_json(&band("0", "null"))
                .replace("\"schema_version\": 1", "\"schema_version\": 2"),
            "schema_version = 2",
        ),
        (
            bands_json(&band("0", "null")).replace("\"test\"", "\" \""),
            "source is empty",
        ),
        (
            bands_json(&band("0", "null")).replace("base_mm", "base"),
            "unknown field `base`",
        ),
    ];
    for (text, expect) in cases {
        let e = ToleranceBands::from_json(&text).unwrap_err();
        assert!(e.to_string().contains(expect), "{text}\n→ {e}");
    }
    // A valid user table; a speed below its first range is not covered.
    let b = ToleranceBands::from_json(&bands_json(&band("40", "null"))).unwrap();
    let e = b.band_for(30.0).unwrap_err();
    assert!(matches!(e, AssessError::SpeedNotCovered { .. }), "{e}");
}

#[test]
fn bad_gradient_tables_are_typed_errors() {
    let doc =
        |points: &str| format!(r#"{{"schema_version": 1, "source": "s", "points": [{points}]}}"#);
    let cases = [
        (
            doc(r#"{"speed_kmh": 100, "limit_mrad": 2}, {"speed_kmh": 100, "limit_mrad": 1}"#),
            "points[1].speed_kmh = 100 km/h must be greater",
        ),
        (
            doc(r#"{"speed_kmh": 100, "limit_mrad": 0}"#),
            "points[0].limit_mrad = 0 is invalid",
        ),
        (doc(""), "points is empty"),
    ];
    for (text, expect) in cases {
        let e = GradientLimits::from_json(&text).unwrap_err();
        assert!(e.to_string().contains(expect), "{text}\n→ {e}");
    }
    let g = GradientLimits::from_json(&doc(r#"{"speed_kmh": 100, "limit_mrad": 2}"#)).unwrap();
    assert_eq!(g.interpolation, SpeedInterpolation::LinearInInverseSpeed);
    assert_eq!(g.limit_mrad(20.0).unwrap(), 2.0);
}

fn shipped(name: &str) -> MeasuredProfile {
    let text = match name {
        "0.15" => include_str!("../data/welds/synthetic-dip-0.15mm-1mm.csv"),
        "0.15-5mm" => include_str!("../data/welds/synthetic-dip-0.15mm-5mm.csv"),
        "0.35" => include_str!("../data/welds/synthetic-dip-0.35mm-fails-1mm.csv"),
        _ => include_str!("../data/welds/synthetic-dip-0.10mm-1mm.csv"),
    };
    parse_profile_csv(text, &CsvOptions::default()).unwrap()
}

#[test]
fn shipped_welds_assess_as_their_readme_says() {
    // data/welds/README.md: dip d at 540 mm, rise e at 275 mm, values printed
    // to 1e-6 mm.
    let c = Criteria::shipped().unwrap();
    let opts = GeometryOptions::default();
    for (name, d, e, pass) in [
        ("0.10", 0.10, 0.02, true),
        ("0.15", 0.15, 0.03, true),
        ("0.15-5mm", 0.15, 0.03, true),
        ("0.35", 0.35, 0.05, false),
    ] {
        let a = assess_geometry(&shipped(name), 120.0, &c, &opts).unwrap();
        assert_relative_eq!(a.straightedge.dip_low_mm, -d, epsilon = 1e-6);
        assert_eq!(a.straightedge.dip_low_x_mm, 540.0);
        assert_relative_eq!(a.straightedge.peak_high_mm, e, epsilon = 1e-6);
        assert_eq!(a.straightedge.peak_high_x_mm, 275.0);
        assert_eq!(a.straightedge_pass, pass, "{name}");
        assert_relative_eq!(a.filters.dip_raw_mm, d, epsilon = 1e-6);
        // Both filters shave the dip; neither deepens it.
        assert!(a.filters.dip_moving_average_mm < d && a.filters.dip_rolling_circle_mm <= d);
        // At 160 km/h the band allows no dip at all.
        let a = assess_geometry(&shipped(name), 160.0, &c, &opts).unwrap();
        assert!(!a.straightedge_pass && !a.pass);
        assert_eq!(a.band.dip_low_min_mm, 0.0);
    }
    let a = assess_geometry(&shipped("0.35"), 120.0, &c, &opts).unwrap();
    assert_relative_eq!(a.straightedge_margin_mm, -0.15, epsilon = 1e-6);
}

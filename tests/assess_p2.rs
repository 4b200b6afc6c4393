#![cfg(not(target_arch = "wasm32"))]
//! The P2 force of Jenkins et al. (1974) against a hand computation and its
//! limit cases; the dip angle from a profile against closed forms; the
//! low-pass filter against its transfer function; the scenario, CLI and
//! report carrying P2 and its inputs.

use approx::assert_relative_eq;
use std::f64::consts::PI;
use wheelrail::assess::p2::{
    BRITISH_RAIL_TRACK, P2Error, P2Problem, P2Track, dip_angle, low_pass, p2_force,
};
use wheelrail::irregularity::{ContactFilter, MeasuredProfile};
use wheelrail::scenario::p2::{DipAngleSource, P2Outcome};
use wheelrail::scenario::{Calculator, Scenario, WeldInput};

fn problem(dip_mrad: f64, speed_kmh: f64) -> P2Problem {
    P2Problem {
        dip_angle_rad: dip_mrad * 1e-3,
        speed_m_s: speed_kmh / 3.6,
        unsprung_mass_kg: 600.0,
        wheel_load_n: 100e3,
        track: BRITISH_RAIL_TRACK,
    }
}

#[test]
fn p2_matches_the_hand_computation() {
    // 2α = 10 mrad, V = 100 km/h = 27.7778 m/s, Mu = 600 kg, P0 = 100 kN,
    // Kt = 150 MN/m, Ct = 55.4 kN·s/m, Mt = 245 kg:
    //   Mu + Mt                       = 845 kg
    //   √(Mu/(Mu+Mt)) = √0.710059     = 0.842650
    //   √(Kt (Mu+Mt)) = √1.2675e11    = 356 019.7 N·s/m
    //   Ct π / (4 · 356 019.7)        = 174 044.2 / 1 424 078.9 = 0.122215
    //   1 − 0.122215                  = 0.877785
    //   √(Kt Mu) = √9e10              = 300 000 N·s/m
    //   2α V = 0.01 · 27.7778         = 0.277778 m/s
    //   0.277778 · 0.842650 · 0.877785 · 300 000 = 61 638.8 N
    //   P2 = 100 kN + 61.64 kN        = 161.64 kN
    let f = p2_force(&problem(10.0, 100.0)).unwrap();
    // Tolerance: the hand computation carries six figures.
    assert_relative_eq!(f.mass_factor, 0.842650, max_relative = 1e-6);
    assert_relative_eq!(f.damping_factor, 0.877785, max_relative = 1e-6);
    assert_relative_eq!(f.increment_n, 61_638.8, max_relative = 2e-6);
    assert_relative_eq!(f.p2_n, 161_638.8, max_relative = 1e-6);
}

#[test]
fn p2_limit_cases() {
    // No track damping and no track mass: P2 − P0 = 2α V √(Kt Mu), the
    // undamped mass–spring's peak velocity response (Mu on Kt).
    let p = P2Problem {
        track: P2Track {
            damping_ns_per_m: 0.0,
            mass_kg: 0.0,
            ..BRITISH_RAIL_TRACK
        },
        ..problem(4.0, 120.0)
    };
    let f = p2_force(&p).unwrap();
    let want = 4e-3 * (120.0 / 3.6) * (150e6_f64 * 600.0).sqrt();
    assert_relative_eq!(f.increment_n, want, max_relative = 1e-14);
    // Linear in 2α and in V; no dip, no increment.
    let a = p2_force(&problem(3.0, 80.0)).unwrap().increment_n;
    let b = p2_force(&problem(6.0, 80.0)).unwrap().increment_n;
    let c = p2_force(&problem(3.0, 160.0)).unwrap().increment_n;
    assert_relative_eq!(b, 2.0 * a, max_relative = 1e-14);
    assert_relative_eq!(c, 2.0 * a, max_relative = 1e-14);
    assert_eq!(p2_force(&problem(0.0, 80.0)).unwrap().p2_n, 100e3);
    // A damping term of 1 or more: the formula does not hold.
    let over = P2Problem {
        track: P2Track {
            damping_ns_per_m: 1e6,
            ..BRITISH_RAIL_TRACK
        },
        ..problem(4.0, 120.0)
    };
    let e = p2_force(&over).unwrap_err();
    assert!(
        matches!(e, P2Error::Overdamped { term } if term > 1.0),
        "{e}"
    );
}

/// A V: level, a ramp down at slope s1 to depth d at x0, a ramp up at s2,
/// level; sampled every 1 mm over [0, 1000].
fn vee(x0: f64, d: f64, s1: f64, s2: f64) -> (Vec<f64>, Vec<f64>) {
    let x: Vec<f64> = (0..=1000).map(f64::from).collect();
    let r = x
        .iter()
        .map(|&x| {
            if x <= x0 {
                (d - s1 * (x0 - x)).max(0.0)
            } else {
                (d - s2 * (x - x0)).max(0.0)
            }
        })
        .collect();
    (x, r)
}

#[test]
fn the_dip_angle_of_a_vee_is_its_two_slopes() {
    // Ramps of 2 and 1.5 mrad reaching 0.6 mm: they run 300 and 400 mm, so
    // over a 200 mm base the ramps are the slopes: 2α = 3.5 mrad exactly
    // (linear interpolation of a piecewise-linear profile).
    let (x, r) = vee(500.0, 0.6, 2e-3, 1.5e-3);
    let d = dip_angle(&x, &r, 200.0).unwrap();
    assert_relative_eq!(d.total_rad, 3.5e-3, max_relative = 1e-12);
    assert_relative_eq!(d.before_rad, 2e-3, max_relative = 1e-12);
    assert_eq!(d.deepest_x_mm, 500.0);
    // Over a base longer than a ramp, the level rail beyond counts: the
    // ramp after the dip (400 mm) over 450 mm reads 0.6/450.
    let d = dip_angle(&x, &r, 450.0).unwrap();
    assert_relative_eq!(d.after_rad, 0.6 / 450.0, max_relative = 1e-12);
    // A base beyond the profile: an error in mm, naming the side.
    let e = dip_angle(&x, &r, 600.0).unwrap_err();
    assert_eq!(
        e.to_string(),
        "dip-angle base 600 mm: the profile extends only 500 mm before its deepest point \
         (x = 500 mm); shorten the base or measure a longer profile"
    );
}

#[test]
fn the_low_pass_has_its_transfer_function() {
    // Forward and backward through the bilinear Butterworth: gain
    // |H|² = 1/(1 + (tan(π f dt)/tan(π fc dt))⁴), no phase. A sinusoid well
    // inside a long record (edges 0.1 s away) is checked against it.
    let dt = 1.0 / 20_000.0;
    let fc = 200.0;
    for f in [50.0, 200.0, 600.0] {
        let n = 20_000;
        let y: Vec<f64> = (0..n)
            .map(|k| (2.0 * PI * f * k as f64 * dt).sin())
            .collect();
        let out = low_pass(&y, dt, fc).unwrap();
        let ratio = ((PI * f * dt).tan() / (PI * fc * dt).tan()).powi(4);
        let gain = 1.0 / (1.0 + ratio);
        let mid = &out[2000..n - 2000];
        let amp = mid.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
        // The sampled peak of a sinusoid sampled 20000/f times per period
        // is within 1 − cos(π f dt) ≈ 1e-3 of its amplitude; the start-up
        // transient has decayed below 1e-6 after 2000 samples.
        assert_relative_eq!(amp, gain, max_relative = 2e-3);
        // Zero phase: the output peaks where the input does.
        let k = (mid.len() / 2..mid.len())
            .find(|&k| mid[k] > 0.999 * amp)
            .unwrap();
        let kin = k + 2000;
        assert!(
            y[kin] > 0.99,
            "{f} Hz: the output's peak at sample {kin} is not the input's"
        );
    }
}

fn calc() -> Calculator {
    Calculator::from_json(include_str!("../data/fits/correa2012-table1.json")).unwrap()
}

/// A symmetric V of slope s each side reaching depth d at the middle of
/// 1 m, as a scenario weld.
fn vee_weld(d: f64, s: f64) -> WeldInput {
    let (x, r) = vee(500.0, d, s, s);
    WeldInput::inline(&MeasuredProfile::new(x, r).unwrap())
}

#[test]
fn a_run_gives_p2_from_its_profile_as_the_wheel_sees_it() {
    // The 25 mm moving average rounds the V's vertex: at x0 it reads
    // d − s·L/4 (the mean of s|u| over |u| < L/2), and leaves the straight
    // ramps: 2α = 2 s (1 − L/(4 b)) = 2·2 mrad·(1 − 25/800) = 3.875 mrad.
    let s = Scenario {
        speed_kmh: 100.0,
        weld: Some(vee_weld(0.6, 2e-3)),
        ..Scenario::default()
    };
    let out = calc().run(&s).unwrap();
    let p = match out.p2.expect("a weld gives P2") {
        P2Outcome::Computed(p) => p,
        P2Outcome::NotComputed { reason, .. } => panic!("{reason}"),
    };
    // Tolerance: the moving average of the 1 mm samples as the run grids
    // it (the same as the view's); 1e-6 mrad.
    assert_relative_eq!(p.dip_angle_mrad, 3.875, epsilon = 1e-6);
    assert!(matches!(p.dip_angle, DipAngleSource::Profile { base_mm, .. } if base_mm == 200.0));
    let direct = p2_force(&problem(p.dip_angle_mrad, 100.0)).unwrap();
    assert_relative_eq!(p.p2_kn, direct.p2_n * 1e-3, max_relative = 1e-14);
    // The split: the low-passed force never exceeds… its own peak is below
    // the full peak, and above the static load.
    let split = p.simulated.expect("a run gives the split");
    assert_eq!(split.full_peak_kn, out.summary.max_force_kn);
    assert!(split.low_frequency_peak_kn < split.full_peak_kn);
    assert!(split.low_frequency_peak_kn > out.summary.static_force_kn);
    assert_eq!(split.low_pass_hz, 200.0);
    // The inputs are printed with it.
    let text = p.inputs_text();
    assert!(
        text.contains(&format!("2α = {:.2} mrad", p.dip_angle_mrad))
            && text.contains("Kt = 150 MN/m")
            && text.contains("Ct = 55.4 kN·s/m"),
        "{text}"
    );
}

#[test]
fn p2_without_a_weld_needs_a_given_angle() {
    let out = calc().run(&Scenario::default()).unwrap();
    assert!(out.p2.is_none(), "smooth rail, no angle: no P2");
    let mut s = Scenario::default();
    s.assessment.p2.dip_angle_mrad = Some(10.0);
    s.speed_kmh = 100.0;
    let p = calc().run(&s).unwrap().p2.unwrap();
    let p = p.computed().unwrap();
    assert_relative_eq!(p.p2_kn, 161.6388, max_relative = 1e-6);
    assert_eq!(p.dip_angle, DipAngleSource::Given);
}

#[test]
fn bad_p2_inputs_name_their_field_in_its_unit() {
    let mut s = Scenario::default();
    s.assessment.p2.track_stiffness_mn_per_m = -3.0;
    let e = calc().run(&s).unwrap_err();
    assert_eq!(e.field(), "assessment.p2.track_stiffness_mn_per_m");
    assert_eq!(e.to_string(), "track stiffness Kt -3 MN/m: must be > 0");
    let mut s = Scenario::default();
    s.assessment.p2.dip_angle_mrad = Some(f64::NAN);
    assert_eq!(
        calc().run(&s).unwrap_err().to_string(),
        "dip angle 2α (mrad): enter a number"
    );
    // A base beyond the profile: the run goes on; P2 says why it is missing.
    let mut s = Scenario {
        weld: Some(vee_weld(0.6, 2e-3)),
        ..Scenario::default()
    };
    s.assessment.p2.dip_base_mm = 700.0;
    match calc().run(&s).unwrap().p2.unwrap() {
        P2Outcome::NotComputed { field, reason } => {
            assert_eq!(field, "assessment.p2.dip_base_mm");
            assert!(
                reason.starts_with("P2 force: dip-angle base 700 mm:"),
                "{reason}"
            );
        }
        P2Outcome::Computed(_) => panic!("computed beyond the profile"),
    }
}

#[test]
fn the_cli_prints_p2_and_its_inputs() {
    let bin = env!("CARGO_BIN_EXE_wheelrail");
    let out = std::process::Command::new(bin)
        .args([
            "p2",
            "--dip-angle-mrad",
            "10",
            "--speed-kmh",
            "100",
            "--unsprung-kg",
            "600",
            "--wheel-load-kn",
            "100",
            "--json",
        ])
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    // The hand computation above.
    assert_relative_eq!(v["p2_kn"].as_f64().unwrap(), 161.6388, max_relative = 1e-6);
    assert_eq!(v["track_stiffness_mn_per_m"], 150.0);
    assert_eq!(v["track_damping_kns_per_m"], 55.4);
    assert_eq!(v["track_mass_kg"], 245.0);
    // Other track values.
    let out = std::process::Command::new(bin)
        .args([
            "p2",
            "--dip-angle-mrad",
            "10",
            "--speed-kmh",
            "100",
            "--track-stiffness-mn-per-m",
            "100",
            "--track-damping-kns-per-m",
            "0",
            "--track-mass-kg",
            "0",
        ])
        .output()
        .unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    // 2α V √(Kt Mu) = 0.01 · 27.778 · √(1e8 · 600) = 68.04 kN.
    assert!(
        text.starts_with("P2 = 168.04 kN (+68.04 kN over P0)"),
        "{text}"
    );
    assert!(text.contains("Jenkins, Stephenson, Clayton, Morland, Lyon"));
    // The weld's profile instead of a given angle.
    let out = std::process::Command::new(bin)
        .args([
            "p2",
            "--speed-kmh",
            "80",
            "--weld",
            "data/welds/synthetic-dip-0.15mm-5mm.csv",
        ])
        .output()
        .unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("over 200 mm each side of the deepest point"),
        "{text}"
    );
    // Neither: the error says what to give.
    let out = std::process::Command::new(bin)
        .args(["p2", "--speed-kmh", "80"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(
        String::from_utf8(out.stderr)
            .unwrap()
            .contains("--dip-angle-mrad")
    );
}

#[test]
fn a_rolling_circle_leaves_a_vees_ramps() {
    // A wheel of radius R cannot reach a V's vertex: it rests on both
    // flanks R(1/cos θ − 1) ≈ R θ²/2 above it, and along each flank its path
    // is the flank shifted by the same amount. The ramps, and 2α, are the
    // V's: 4 mrad; the depth seen is 0.6 − 460·(2e-3)²/2 = 0.59908 mm.
    let s = Scenario {
        weld: Some(vee_weld(0.6, 2e-3)),
        contact_filter: ContactFilter::RollingCircle { radius_mm: 460.0 },
        ..Scenario::default()
    };
    let p = calc().run(&s).unwrap().p2.unwrap();
    let p = p.computed().unwrap().clone();
    // Tolerance: R θ⁴ terms, 1e-9 mm over the 200 mm base.
    assert_relative_eq!(p.dip_angle_mrad, 4.0, epsilon = 1e-6);
    match p.dip_angle {
        DipAngleSource::Profile { depth_mm, .. } => {
            assert_relative_eq!(depth_mm, 0.6 - 460.0 * 4e-6 / 2.0, epsilon = 1e-8)
        }
        DipAngleSource::Given => panic!("read from the profile"),
    }
}

#[test]
fn the_assess_reports_carry_p2_and_its_inputs() {
    let bin = env!("CARGO_BIN_EXE_wheelrail");
    let dir = std::env::temp_dir().join(format!("wheelrail-p2-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (csv, html) = (dir.join("a.csv"), dir.join("a.html"));
    let weld = "data/welds/synthetic-dip-0.15mm-5mm.csv";
    let out = std::process::Command::new(bin)
        .args([
            "assess",
            weld,
            "--track",
            "pieringer2008",
            "--speed-kmh",
            "120",
        ])
        .args(["--track-stiffness-mn-per-m", "120", "--out"])
        .arg(&csv)
        .arg("--html")
        .arg(&html)
        .output()
        .unwrap();
    assert!(out.status.code().is_some(), "{out:?}");
    let mut r = csv::Reader::from_path(&csv).unwrap();
    let head = r.headers().unwrap().clone();
    let row = r.records().next().unwrap().unwrap();
    let col = |name: &str| {
        let k = head.iter().position(|h| h == name).expect(name);
        row[k].to_string()
    };
    // The same P2 as `wheelrail p2` of the same profile and inputs.
    let one = std::process::Command::new(bin)
        .args(["p2", "--speed-kmh", "120", "--weld", weld])
        .args(["--track-stiffness-mn-per-m", "120", "--json"])
        .output()
        .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&one.stdout).unwrap();
    let p2: f64 = col("p2_kn").parse().unwrap();
    // The CSV carries six decimals.
    assert_relative_eq!(p2, v["p2_kn"].as_f64().unwrap(), epsilon = 1e-6);
    assert_eq!(col("p2_track_stiffness_mn_per_m"), "120.000000");
    assert_eq!(col("p2_track_damping_kns_per_m"), "55.400000");
    assert_eq!(col("p2_dip_base_mm"), "200.000000");
    let html = std::fs::read_to_string(&html).unwrap();
    assert!(
        html.contains(&format!("<b>{p2:.1} kN</b>")),
        "P2 in the weld's section"
    );
    assert!(html.contains("track Kt 120 MN/m, Ct 55.4 kN&middot;s/m, Mt 245 kg"));
    std::fs::remove_dir_all(&dir).ok();
}

#![cfg(not(target_arch = "wasm32"))]
//! The validity warnings of a run: each one fires where the model does not
//! hold and stays silent where it does; the documented default case gives
//! none.

use crate::scenario_common;

use scenario_common::{SCENARIOS, fit_json, weld_file};
use wheelrail::irregularity::ContactFilter;
use wheelrail::scenario::warning::{
    CHECKED_SPEEDS_KMH, LONG_FLIGHT_MM, MOVING_AVERAGE_HALF_GAIN, PLAUSIBLE_FILTER_MM,
    PLAUSIBLE_WHEEL_LOAD_KN, warnings,
};
use wheelrail::scenario::{
    Calculator, FlatInput, Outcome, Scenario, TrackFacts, WarningCode, WeldInput,
};

fn calculator(set: &str) -> Calculator {
    Calculator::from_json(fit_json(set)).expect("shipped set")
}

/// The shipped example weld (0.15 mm deep, sampled every 5 mm), as the page
/// opens.
fn example_weld() -> WeldInput {
    WeldInput {
        file: Some("../../data/welds/synthetic-dip-0.15mm-5mm.csv".into()),
        ..WeldInput::default()
    }
}

fn with_weld(set: &str, speed_kmh: f64) -> Scenario {
    let mut s = Scenario {
        track: set.into(),
        speed_kmh,
        weld: Some(example_weld()),
        ..Scenario::default()
    };
    s.read_files(weld_file).expect("weld file");
    s
}

fn with_flat(set: &str, speed_kmh: f64, depth_mm: f64, length_mm: f64) -> Scenario {
    Scenario {
        track: set.into(),
        speed_kmh,
        flat: Some(FlatInput {
            depth_mm,
            length_mm,
            position_fraction_of_bay: 0.0,
            wheel_radius_mm: None,
        }),
        ..Scenario::default()
    }
}

fn run(s: &Scenario) -> Outcome {
    calculator(&s.track).run(s).expect("run")
}

fn codes(out: &Outcome) -> Vec<WarningCode> {
    out.warnings.iter().map(|w| w.code).collect()
}

fn find(out: &Outcome, code: WarningCode) -> Option<&str> {
    out.warnings
        .iter()
        .find(|w| w.code == code)
        .map(|w| w.message.as_str())
}

#[test]
fn the_default_case_gives_no_warning() {
    // The page's first result, and the CLI's command of the README.
    let (_, text, _) = SCENARIOS
        .iter()
        .find(|(n, ..)| *n == "page-default")
        .expect("page-default");
    let mut s = Scenario::from_json(text).expect("scenario");
    s.read_files(weld_file).expect("weld");
    let out = run(&s);
    assert!(out.warnings.is_empty(), "{:#?}", out.warnings);
    // And the bare default scenario (smooth rail).
    let out = run(&Scenario::default());
    assert!(out.warnings.is_empty(), "{:#?}", out.warnings);
}

#[test]
fn a_filtered_profile_too_fast_for_the_fit_is_flagged() {
    // The 25 mm moving average passes wavelengths down to 1.657 × 25 =
    // 41.4 mm (half gain); at V the profile excites V/λ: 400 km/h → 2682 Hz,
    // above the set's 2500 Hz; 160 km/h → 1073 Hz, inside.
    let f_max = calculator("correa2012-table1").set().band_hz[1];
    let lambda = MOVING_AVERAGE_HALF_GAIN * 25.0e-3;
    assert!(400.0 / 3.6 / lambda > f_max && 160.0 / 3.6 / lambda < f_max);
    let fast = run(&with_weld("correa2012-table1", 400.0));
    let msg = find(&fast, WarningCode::ExcitationBeyondFit).expect("fires at 400 km/h");
    assert!(msg.contains("41 mm") && msg.contains("2682 Hz"), "{msg}");
    assert!(msg.contains("2500 Hz"), "{msg}");
    let slow = run(&with_weld("correa2012-table1", 160.0));
    assert_eq!(find(&slow, WarningCode::ExcitationBeyondFit), None);
}

#[test]
fn an_unfiltered_profile_is_judged_by_its_sample_spacing() {
    // No filter: the shortest wavelength is two samples. The shipped weld
    // sampled every 1 mm: 2 mm, at 80 km/h 11 kHz, beyond the band; the same
    // weld every 5 mm: 10 mm, 2222 Hz, inside.
    let mut s = with_weld("correa2012-table1", 80.0);
    s.contact_filter = ContactFilter::None;
    let out = run(&s);
    assert_eq!(find(&out, WarningCode::ExcitationBeyondFit), None);
    s.weld = Some(WeldInput {
        file: Some("../../data/welds/synthetic-dip-0.15mm-1mm.csv".into()),
        ..WeldInput::default()
    });
    s.read_files(weld_file).expect("weld file");
    let out = run(&s);
    let msg = find(&out, WarningCode::ExcitationBeyondFit).expect("fires");
    assert!(
        msg.contains("sampled every 1 mm") && msg.contains("2 mm"),
        "{msg}"
    );
}

#[test]
fn a_rolling_circle_passes_wavelengths_its_curvature_allows() {
    // The wheel follows a sinusoid of amplitude a while a(2π/λ)² ≤ 1/R:
    // λ_min = 2π √(aR). The example weld, 0.15 mm deep (a = 0.075 mm) under a
    // 460 mm wheel: λ_min = 36.9 mm; 80 km/h → 602 Hz (silent), 380 km/h →
    // 2861 Hz (fires).
    let lambda_mm = 2.0 * std::f64::consts::PI * (0.075_f64 * 460.0).sqrt();
    assert!((lambda_mm - 36.9).abs() < 0.05);
    for (v, fires) in [(80.0, false), (380.0, true)] {
        let mut s = with_weld("correa2012-table1", v);
        s.contact_filter = ContactFilter::RollingCircle { radius_mm: 460.0 };
        let out = run(&s);
        assert_eq!(
            find(&out, WarningCode::ExcitationBeyondFit).is_some(),
            fires,
            "{v} km/h: {:#?}",
            out.warnings
        );
    }
}

#[test]
fn a_short_flat_too_fast_for_the_fit_is_flagged() {
    // A flat's raised cosine (Eq. 8) holds wavelengths down to l/2: a 20 mm
    // flat at 100 km/h excites 27.8 m/s / 10 mm = 2778 Hz > 2500 Hz; the
    // paper's 150 mm flat 370 Hz.
    let short = run(&with_flat("pieringer2008", 100.0, 0.1, 20.0));
    let msg = find(&short, WarningCode::ExcitationBeyondFit).expect("fires");
    assert!(msg.contains("2778 Hz"), "{msg}");
    let paper = run(&with_flat("pieringer2008", 100.0, 2.0, 150.0));
    assert_eq!(find(&paper, WarningCode::ExcitationBeyondFit), None);
}

#[test]
fn sleeper_passing_beyond_the_fit_is_flagged() {
    // Ten sleeper-passing harmonics at V/L each: 10 × V/0.6 m > 2500 Hz for
    // V > 540 km/h. Checked on the input warnings alone (no run).
    let facts = TrackFacts::of(calculator("correa2012-table1").set());
    let at = |v: f64| {
        let s = Scenario {
            speed_kmh: v,
            ..Scenario::default()
        };
        warnings(&s, facts, None, None)
            .iter()
            .any(|w| w.code == WarningCode::ExcitationBeyondFit)
    };
    assert!(at(560.0));
    assert!(!at(520.0));
}

#[test]
fn a_flat_deeper_than_its_chord_allows_is_flagged() {
    // A rounded flat of length l on a wheel of radius R is l²/(16R) deep
    // (the relation used with Eq. 8's flat; a fresh flat's chord stands
    // l²/(8R)): 10 mm long, R = 460 mm: 0.0136 mm.
    let s = with_flat("pieringer2008", 100.0, 50.0, 10.0);
    let facts = TrackFacts::of(calculator("pieringer2008").set());
    let w = warnings(&s, facts, None, None);
    let msg = &w
        .iter()
        .find(|w| w.code == WarningCode::FlatTooDeep)
        .expect("fires")
        .message;
    assert!(msg.contains("0.0136 mm"), "{msg}");
    assert!(
        msg.contains("assumed: 460 mm"),
        "names the assumed radius: {msg}"
    );
    // With the radius given, it is not assumed.
    let mut given = s.clone();
    given.flat.as_mut().unwrap().wheel_radius_mm = Some(500.0);
    let w = warnings(&given, facts, None, None);
    let msg = &w
        .iter()
        .find(|w| w.code == WarningCode::FlatTooDeep)
        .unwrap()
        .message;
    assert!(
        msg.contains("0.0125 mm") && !msg.contains("assumed"),
        "{msg}"
    );
    // The paper's flat, 2 mm deep over 150 mm (at most 3.06 mm): silent.
    let paper = with_flat("pieringer2008", 100.0, 2.0, 150.0);
    assert!(
        !warnings(&paper, facts, None, None)
            .iter()
            .any(|w| w.code == WarningCode::FlatTooDeep)
    );
}

#[test]
fn a_speed_outside_the_checked_range_is_flagged() {
    let facts = TrackFacts::of(calculator("correa2012-table1").set());
    let flagged = |v: f64| {
        let s = Scenario {
            speed_kmh: v,
            ..Scenario::default()
        };
        warnings(&s, facts, None, None)
            .iter()
            .any(|w| w.code == WarningCode::SpeedOutsideCheckedRange)
    };
    let [lo, _, hi] = CHECKED_SPEEDS_KMH;
    for v in [lo, 80.0, hi] {
        assert!(!flagged(v), "{v} km/h was checked");
    }
    for v in [lo - 1.0, hi + 1.0, 1e9] {
        assert!(flagged(v), "{v} km/h was not");
    }
    // The run the user reported: 1e9 km/h gives its figures, with the
    // warning (and the fit-band warnings: the sleepers pass at 4.6e8 Hz).
    let out = run(&Scenario {
        speed_kmh: 1e9,
        ..Scenario::default()
    });
    let c = codes(&out);
    assert!(c.contains(&WarningCode::SpeedOutsideCheckedRange), "{c:?}");
    assert!(c.contains(&WarningCode::ExcitationBeyondFit), "{c:?}");
}

#[test]
fn a_long_flight_is_flagged() {
    // Measured: a 3 × 200 mm flat at 160 km/h on pieringer2008 leaves the
    // rail over 133 mm; the paper's 2 × 150 mm flat over 93 mm (below the
    // 100 mm threshold).
    let long = run(&with_flat("pieringer2008", 160.0, 3.0, 200.0));
    let longest = long.summary.contact_losses[0].length_mm.unwrap();
    assert!(longest > LONG_FLIGHT_MM, "{longest} mm");
    let msg = find(&long, WarningCode::LongContactLoss).expect("fires");
    assert!(msg.contains(&format!("{longest:.0} mm")), "{msg}");
    let short = run(&with_flat("pieringer2008", 160.0, 2.0, 150.0));
    assert!(short.summary.contact_lost);
    assert_eq!(find(&short, WarningCode::LongContactLoss), None);
}

#[test]
fn a_run_the_integrator_did_not_finish_is_flagged() {
    // The solver's step limit (10 million steps) is out of a scenario's
    // reach; the warning reads the summary's `completed`, so the summary of
    // a real run is marked as stopped early.
    let s = with_weld("correa2012-table1", 80.0);
    let facts = TrackFacts::of(calculator("correa2012-table1").set());
    let out = run(&s);
    assert!(out.summary.completed);
    let mut stopped = out.summary.clone();
    stopped.completed = false;
    let w = warnings(&s, facts, None, Some(&stopped));
    let msg = &w
        .iter()
        .find(|w| w.code == WarningCode::IntegratorLimit)
        .expect("fires")
        .message;
    assert!(msg.contains(&format!("{} steps", stopped.steps)), "{msg}");
    assert!(!codes(&out).contains(&WarningCode::IntegratorLimit));
}

#[test]
fn a_hysteretic_track_on_an_impact_is_flagged() {
    // correa2012-table1's pads and ballast have loss factors; pieringer2008
    // is viscous. The paper's flat is an impact on either; only the
    // hysteretic track is flagged.
    let hyst = run(&with_flat("correa2012-table1", 86.4, 2.0, 150.0));
    assert!(find(&hyst, WarningCode::HystereticTrack).is_some());
    let causal = run(&with_flat("pieringer2008", 86.4, 2.0, 150.0));
    assert!(causal.summary.contact_lost);
    assert_eq!(find(&causal, WarningCode::HystereticTrack), None);
    // The example weld at 80 km/h, over the sleeper as the page opens
    // (+26 %): the fits agree to 1.2 %: silent.
    let weld = run(&with_weld("correa2012-table1", 80.0));
    assert_eq!(find(&weld, WarningCode::HystereticTrack), None);
}

#[test]
fn warnings_reach_the_cli_text_and_json() {
    let bin = env!("CARGO_BIN_EXE_wheelrail");
    let args = [
        "simulate",
        "--track",
        "correa2012-table1",
        "--speed-kmh",
        "1e9",
    ];
    let text = std::process::Command::new(bin).args(args).output().unwrap();
    let text = String::from_utf8(text.stdout).unwrap();
    assert!(
        text.contains("warning (speed_outside_checked_range):"),
        "{text}"
    );
    let json = std::process::Command::new(bin)
        .args(args)
        .arg("--json")
        .output()
        .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    let w = v["warnings"].as_array().expect("warnings array");
    assert!(
        w.iter()
            .any(|w| w["code"] == "speed_outside_checked_range" && w["message"].is_string())
    );
}

/// The input warnings of `s` on the Table 1 track (no run: they are the
/// same before and after it).
fn input_codes(s: &Scenario) -> Vec<WarningCode> {
    let calc = calculator("correa2012-table1");
    warnings(s, TrackFacts::of(calc.set()), None, None)
        .iter()
        .map(|w| w.code)
        .collect()
}

#[test]
fn wheel_loads_no_real_wheel_carries_are_flagged() {
    // 5–250 kN (PLAUSIBLE_WHEEL_LOAD_KN): the bounds themselves and the
    // paper's and Pieringer's loads are silent; 5,000 kN (a 1,000 t axle),
    // 10⁹ kN and 1 kN fire.
    let [lo, hi] = PLAUSIBLE_WHEEL_LOAD_KN;
    for (w, fires) in [(100.0, false), (117.72, false), (lo, false), (hi, false)]
        .into_iter()
        .chain([(5000.0, true), (1e9, true), (1.0, true)])
    {
        let mut s = Scenario::default();
        s.vehicle.wheel_load_kn = w;
        assert_eq!(
            input_codes(&s).contains(&WarningCode::WheelLoadImplausible),
            fires,
            "W = {w} kN"
        );
    }
    // On a run, the warning comes with the outcome, in kN.
    let mut s = Scenario::default();
    s.vehicle.wheel_load_kn = 5000.0;
    let out = run(&s);
    let msg = find(&out, WarningCode::WheelLoadImplausible).expect("fires on the run");
    assert!(msg.contains("5000 kN") && msg.contains("5–250 kN"), "{msg}");
}

#[test]
fn unsprung_masses_and_hertz_constants_far_from_real_wheels_are_flagged() {
    // m_w: 100–5,000 kg; 10⁷ kg (the 10,000 t) and 50 kg fire.
    for (m, fires) in [(600.0, false), (592.5, false), (1e7, true), (50.0, true)] {
        let mut s = Scenario::default();
        s.vehicle.unsprung_mass_kg = m;
        let codes = input_codes(&s);
        assert_eq!(
            codes.contains(&WarningCode::UnsprungMassImplausible),
            fires,
            "m_w = {m} kg"
        );
    }
    // C_H: 50–150 GN/m^1.5 (Hertz's theory: 61–120 for real radii).
    for (c, fires) in [(93.7, false), (87.0, false), (10.0, true), (1000.0, true)] {
        let mut s = Scenario::default();
        s.vehicle.hertz_gn_per_m15 = c;
        assert_eq!(
            input_codes(&s).contains(&WarningCode::HertzConstantImplausible),
            fires,
            "C_H = {c} GN/m^1.5"
        );
    }
    // The documented default has none of these (the first test: no warning
    // at all).
    assert!(input_codes(&Scenario::default()).is_empty());
}

#[test]
fn a_contact_filter_longer_than_the_profile_or_a_contact_patch_is_flagged() {
    let calc = calculator("correa2012-table1");
    let track = TrackFacts::of(calc.set());
    // The example weld covers 1,000 mm (sampled every 5 mm on [0, 1000]).
    let weld = |s: &Scenario| {
        let w = s.weld.as_ref().expect("weld");
        let p = wheelrail::irregularity::MeasuredProfile::new(w.x_mm.clone(), w.r_mm.clone())
            .expect("profile");
        wheelrail::scenario::warning::WeldFacts::new(&p, 0.15)
    };
    let mut s = with_weld("correa2012-table1", 80.0);
    assert_eq!(weld(&s).span_mm, 1000.0);
    let codes = |s: &Scenario| -> Vec<WarningCode> {
        warnings(s, track, Some(weld(s)), None)
            .iter()
            .map(|w| w.code)
            .collect()
    };
    // The paper's 25 mm and a 150 mm average are silent.
    for len in [25.0, 150.0] {
        s.contact_filter = ContactFilter::MovingAverage { length_mm: len };
        assert!(
            !codes(&s).contains(&WarningCode::ContactFilterTooLong),
            "{len} mm"
        );
    }
    // 300 mm: longer than PLAUSIBLE_FILTER_MM, shorter than the profile.
    s.contact_filter = ContactFilter::MovingAverage { length_mm: 300.0 };
    const { assert!(300.0 > PLAUSIBLE_FILTER_MM) };
    let w = warnings(&s, track, Some(weld(&s)), None);
    let msg = w
        .iter()
        .find(|w| w.code == WarningCode::ContactFilterTooLong)
        .map(|w| w.message.clone())
        .expect("fires at 300 mm");
    assert!(msg.contains("300 mm") && msg.contains("200 mm"), "{msg}");
    // 1 km: longer than the profile itself, which it averages away.
    s.contact_filter = ContactFilter::MovingAverage { length_mm: 1.0e6 };
    let w = warnings(&s, track, Some(weld(&s)), None);
    let msg = w
        .iter()
        .find(|w| w.code == WarningCode::ContactFilterTooLong)
        .map(|w| w.message.clone())
        .expect("fires at 1 km");
    assert!(msg.contains("1000 mm the profile covers"), "{msg}");
    // The rolling circle is a wheel's radius, not a window: silent.
    s.contact_filter = ContactFilter::RollingCircle { radius_mm: 460.0 };
    assert!(!codes(&s).contains(&WarningCode::ContactFilterTooLong));
}

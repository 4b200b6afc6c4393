//! The bay sweep of the weld assessment: the short runs (2 bays of run-in,
//! the trimmed weld, 0.3 m after) give the forces of long runs.
#![cfg(not(target_arch = "wasm32"))]

use approx::assert_relative_eq;
use wheelrail::coefficients::CoefficientSet;
use wheelrail::irregularity::{ContactFilter, CsvOptions, MeasuredProfile, parse_profile_csv};
use wheelrail::scenario::{
    BaySweep, BaySweepOptions, Scenario, ScenarioError, TrackFacts, WeldInput,
};
use wheelrail::simulate::moving::{MovingTrack, TrackForm};

/// The scenario's bay sweep of weld `p` at `speed_kmh` under `filter`.
fn bay_sweep(
    t: &MovingTrack,
    p: &MeasuredProfile,
    speed_kmh: f64,
    filter: ContactFilter,
    o: &BaySweepOptions,
) -> Result<BaySweep, ScenarioError> {
    let s = Scenario {
        speed_kmh,
        weld: Some(WeldInput::inline(p)),
        contact_filter: filter,
        ..Scenario::default()
    };
    wheelrail::scenario::bay_sweep(t, &facts(), &s, o)
}

fn set() -> CoefficientSet {
    CoefficientSet::from_json(include_str!("../data/fits/correa2012-table1.json")).unwrap()
}

fn track() -> MovingTrack {
    MovingTrack::new(&set().track_fit(), TrackForm::default()).unwrap()
}

fn facts() -> TrackFacts {
    TrackFacts::of(&set())
}

fn fails_weld() -> MeasuredProfile {
    let text = include_str!("../data/welds/synthetic-dip-0.35mm-fails-1mm.csv");
    parse_profile_csv(text, &CsvOptions::default()).unwrap()
}

fn sweep(t: &MovingTrack, p: &MeasuredProfile, v: f64, o: BaySweepOptions) -> Vec<f64> {
    bay_sweep(t, p, v, ContactFilter::default(), &o)
        .unwrap()
        .max_force_kn
}

#[test]
fn two_bay_run_in_matches_a_long_run_in() {
    // Reference: 16 bays of run-in (9.6 m), where the start-up transient has
    // died out (changes between 10 and 16 bays ≤ 1e-4). With the minimum of
    // 2 bays the left-over transient shifts the per-position maxima by
    // (measured) 8.8e-4 at 120 km/h and 3.7e-3 at 300 km/h; bound 5e-3.
    let (t, p) = (track(), fails_weld());
    for v in [40.0, 120.0, 300.0] {
        let short = sweep(&t, &p, v, BaySweepOptions::default());
        let long = sweep(
            &t,
            &p,
            v,
            BaySweepOptions {
                run_in_bays: 16.0,
                ..Default::default()
            },
        );
        for (s, l) in short.iter().zip(&long) {
            assert_relative_eq!(*s, *l, max_relative = 5e-3);
        }
    }
}

#[test]
fn the_run_ends_late_enough() {
    // Rolling 1.5 m instead of 0.3 m past the weld finds no larger maximum:
    // the peak is on the weld. The runs differ only by Dopri5's step
    // sequence (its first step depends on the time span): measured 5e-5
    // relative at 40 km/h, bound 2e-4.
    let (t, p) = (track(), fails_weld());
    for v in [40.0, 300.0] {
        let a = sweep(&t, &p, v, BaySweepOptions::default());
        let b = sweep(
            &t,
            &p,
            v,
            BaySweepOptions {
                after_weld_m: 1.5,
                ..Default::default()
            },
        );
        for (x, y) in a.iter().zip(&b) {
            assert_relative_eq!(*x, *y, max_relative = 2e-4);
        }
    }
}

#[test]
fn sweep_figures_are_consistent() {
    let (t, p) = (track(), fails_weld());
    let s = bay_sweep(
        &t,
        &p,
        120.0,
        ContactFilter::default(),
        &BaySweepOptions::default(),
    )
    .unwrap();
    assert_eq!(s.fractions.len(), 9);
    for (k, f) in s.fractions.iter().enumerate() {
        assert_relative_eq!(*f, k as f64 / 9.0, epsilon = 1e-15);
    }
    let worst = s
        .max_force_kn
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max);
    assert_eq!(s.worst_max_force_kn, worst);
    assert_eq!(s.static_force_kn, 100.0);
    assert_relative_eq!(s.dynamic_increment, worst / 100.0 - 1.0, epsilon = 1e-12);
    // A 0.35 mm dip at 120 km/h: a large increment, and the bay matters.
    assert!(s.dynamic_increment > 0.5, "{}", s.dynamic_increment);
    let best = s.max_force_kn.iter().copied().fold(f64::INFINITY, f64::min);
    assert!(worst - best > 5.0, "{worst} vs {best}");
    // Level rail: only the sleeper-passing excitation, a few per cent.
    let level = MeasuredProfile::new(vec![0.0, 500.0, 1000.0], vec![0.0; 3]).unwrap();
    let s = bay_sweep(
        &t,
        &level,
        120.0,
        ContactFilter::default(),
        &BaySweepOptions::default(),
    )
    .unwrap();
    assert!(s.dynamic_increment.abs() < 0.05, "{}", s.dynamic_increment);
    assert!(!s.contact_loss);
}

#[test]
fn filters_bridge_a_short_notch() {
    // A V-notch 0.3 mm deep and 20 mm wide (a short defect). Unfiltered the
    // wheel meets all of it; the rolling circle (R = 460 mm) sinks only by
    // the sag a²/2R ≈ 0.11 mm and the 25 mm average to its mean, 0.12 mm, so
    // both give a smaller worst force. (On the long shipped dips the
    // rolling circle follows the profile: the wheel fits inside them.)
    let t = track();
    let x: Vec<f64> = (0..=1000).map(f64::from).collect();
    let r = x
        .iter()
        .map(|&x| (0.3 * (1.0 - (x - 500.0).abs() / 10.0)).max(0.0))
        .collect();
    let p = MeasuredProfile::new(x, r).unwrap();
    let worst = |filter| {
        bay_sweep(&t, &p, 120.0, filter, &BaySweepOptions::default())
            .unwrap()
            .worst_max_force_kn
    };
    let none = worst(ContactFilter::None);
    let ma = worst(ContactFilter::default());
    let rc = worst(ContactFilter::RollingCircle { radius_mm: 460.0 });
    assert!(
        ma < 0.9 * none && rc < 0.9 * none,
        "none {none}, ma {ma}, rc {rc}"
    );
}

#[test]
fn bad_options_name_the_field() {
    let (t, p) = (track(), fails_weld());
    let f = ContactFilter::default();
    let e = bay_sweep(
        &t,
        &p,
        120.0,
        f,
        &BaySweepOptions {
            positions: 8,
            ..Default::default()
        },
    )
    .unwrap_err();
    assert_eq!(e.field(), "positions");
    assert_eq!(e.to_string(), "bay positions 8: must be at least 9");
    let e = bay_sweep(&t, &p, 0.0, f, &BaySweepOptions::default()).unwrap_err();
    assert_eq!(e.field(), "speed_kmh");
    assert_eq!(e.to_string(), "speed 0 km/h: must be > 0");
    let e = bay_sweep(
        &t,
        &p,
        120.0,
        f,
        &BaySweepOptions {
            run_in_bays: 1.0,
            ..Default::default()
        },
    )
    .unwrap_err();
    assert_eq!(e.to_string(), "run-in 1 bays: must be at least 2");
    // A scenario without a weld has nothing to sweep.
    let e = wheelrail::scenario::bay_sweep(
        &t,
        &facts(),
        &Scenario::default(),
        &BaySweepOptions::default(),
    )
    .unwrap_err();
    assert_eq!(e.field(), "weld");
}

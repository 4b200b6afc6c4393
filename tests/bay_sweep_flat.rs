#![cfg(not(target_arch = "wasm32"))]
//! The worst case over the bay covers every irregularity of the run: a flat
//! alone, a weld alone, or both moved together. Each position's force is
//! checked against a full run of the same case laid out by the scenario
//! (a second layout: a longer run-in and run-out, the same physics).

use wheelrail::scenario::{
    BaySweepOptions, Calculator, FlatInput, Scenario, TrackFacts, WeldInput, bay_sweep,
};
use wheelrail::simulate::moving::{MovingTrack, TrackForm};

fn set(name: &str) -> wheelrail::coefficients::CoefficientSet {
    wheelrail::fixtures::shipped_set(name)
}

fn flat(depth_mm: f64, length_mm: f64, at: f64) -> FlatInput {
    FlatInput {
        depth_mm,
        length_mm,
        position_fraction_of_bay: at,
        wheel_radius_mm: None,
    }
}

fn weld(at: f64) -> WeldInput {
    WeldInput {
        position_fraction_of_bay: Some(at),
        ..WeldInput::inline(&wheelrail::fixtures::weld_profile(
            "synthetic-dip-0.15mm-5mm.csv",
        ))
    }
}

/// The sweep's short runs start 2 bays before the irregularity from static
/// equilibrium, the scenario's 3 bays before (and the sweep's runs stop
/// sooner after it); the start-up transient left after 2 bays moves a peak
/// by well under 0.5 % (measured: up to 0.15 %, 0.26 kN, on 170–490 kN
/// peaks).
const LAYOUT_REL_TOL: f64 = 5e-3;

#[test]
fn a_flat_alone_is_swept_over_the_bay() {
    // The paper's flat of Fig. 8 (0.9 × 100 mm) at 100 km/h on pieringer2008.
    let set = set("pieringer2008");
    let track = MovingTrack::new(&set.track_fit(), TrackForm::default()).unwrap();
    let s = Scenario {
        track: "pieringer2008".into(),
        speed_kmh: 100.0,
        flat: Some(flat(0.9, 100.0, 0.0)),
        ..Scenario::default()
    };
    let b = bay_sweep(
        &track,
        &TrackFacts::of(&set),
        &s,
        &BaySweepOptions::default(),
    )
    .unwrap();
    assert!(
        b.covers
            .starts_with("where the flat first meets the rail at 9 places")
    );
    let mut calc = Calculator::new(set.clone());
    for (k, &f) in b.fractions.iter().enumerate() {
        let full = calc
            .run(&Scenario {
                flat: Some(flat(0.9, 100.0, f)),
                ..s.clone()
            })
            .unwrap()
            .summary
            .max_force_kn;
        let rel = (b.max_force_kn[k] / full - 1.0).abs();
        assert!(
            rel < LAYOUT_REL_TOL,
            "flat at {f:.3} of the bay: sweep {} kN, full run {full} kN",
            b.max_force_kn[k]
        );
    }
    // The flat's impact, not a smooth-rail figure: far above the static load.
    assert!(b.worst_max_force_kn > 1.5 * b.static_force_kn, "{b:?}");
}

#[test]
fn a_weld_and_a_flat_move_together_and_the_worst_case_includes_the_flat() {
    // The case the worst case used to miss: the weld and a 2 × 150 mm flat
    // at 120 km/h on correa2012-table1 (max force ≈ 490 kN, the weld alone
    // ≈ 137 kN).
    let set = set("correa2012-table1");
    let track = MovingTrack::new(&set.track_fit(), TrackForm::default()).unwrap();
    let s = Scenario {
        speed_kmh: 120.0,
        weld: Some(weld(0.2)),
        flat: Some(flat(2.0, 150.0, 0.5)),
        ..Scenario::default()
    };
    let facts = TrackFacts::of(&set);
    let both = bay_sweep(&track, &facts, &s, &BaySweepOptions::default()).unwrap();
    assert!(
        both.covers
            .contains("with the flat 0.18 m after it (moved together)"),
        "{}",
        both.covers
    );
    let weld_only = bay_sweep(
        &track,
        &facts,
        &Scenario {
            flat: None,
            ..s.clone()
        },
        &BaySweepOptions::default(),
    )
    .unwrap();
    assert!(
        weld_only
            .covers
            .starts_with("the weld's deepest point at 9 places")
    );
    assert!(
        both.worst_max_force_kn > 2.5 * weld_only.worst_max_force_kn,
        "with the flat {} kN, weld alone {} kN",
        both.worst_max_force_kn,
        weld_only.worst_max_force_kn
    );
    // Each position against the full run with the two placed as the sweep
    // places them: the weld at f, the flat (0.5 − 0.2)·L after it (where
    // that stays in the same bay, f + 0.3 < 1).
    let mut calc = Calculator::new(set.clone());
    let mut checked = 0;
    for (k, &f) in both.fractions.iter().enumerate() {
        if f + 0.3 >= 1.0 {
            continue;
        }
        let full = calc
            .run(&Scenario {
                weld: Some(weld(f)),
                flat: Some(flat(2.0, 150.0, f + 0.3)),
                ..s.clone()
            })
            .unwrap()
            .summary
            .max_force_kn;
        let rel = (both.max_force_kn[k] / full - 1.0).abs();
        assert!(
            rel < LAYOUT_REL_TOL,
            "weld at {f:.3}: sweep {} kN, full run {full} kN",
            both.max_force_kn[k]
        );
        checked += 1;
    }
    assert!(checked >= 6, "{checked} positions checked");
}

#[test]
fn a_smooth_rail_without_a_flat_has_nothing_to_sweep() {
    let set = set("correa2012-table1");
    let track = MovingTrack::new(&set.track_fit(), TrackForm::default()).unwrap();
    let e = bay_sweep(
        &track,
        &TrackFacts::of(&set),
        &Scenario::default(),
        &BaySweepOptions::default(),
    )
    .unwrap_err();
    assert_eq!(
        e.to_string(),
        "weld: smooth rail and no wheel flat: nothing to sweep over the bay"
    );
}

#![cfg(not(target_arch = "wasm32"))]
//! A stretch of non-identical bays, end to end: the stretch fit over a
//! voided sleeper on pieringer2008 (N, the receptance at the stretch's
//! ends, the fit errors per section, the file), the fast model laid over
//! it (exact at the stretch's sections), and scenarios with deviations
//! (where the deviating sleepers go, the errors for deviations the set was
//! not fitted for or that lie outside the run, the bay sweep).
//!
//! The accuracy against the FE reference with the same supports is in
//! tests/validate.rs (docs/accuracy.md).

use std::sync::OnceLock;
use wheelrail::coefficients::{
    CoefficientSet, StretchOptions, generate_stretch, stretch::STRETCH_END_TOL, stretch_hash,
};
use wheelrail::fixtures::shipped_set;
use wheelrail::scenario::{Calculator, FlatInput, Scenario, ScenarioError, WeldInput};
use wheelrail::simulate::moving::{MovingTrack, StretchPlacement, TrackForm};
use wheelrail::track::deviations::{Deviations, SupportDeviation};

fn voided() -> Deviations {
    Deviations {
        schema_version: 1,
        supports: vec![SupportDeviation::voided(0)],
    }
}

/// The stretch fit of one voided sleeper with the shipped set's options
/// (once for all tests: ~3 s).
fn voided_set() -> &'static CoefficientSet {
    static SET: OnceLock<CoefficientSet> = OnceLock::new();
    SET.get_or_init(|| {
        let base = shipped_set("pieringer2008");
        let options = StretchOptions {
            base: base.options.clone(),
            ..StretchOptions::default()
        };
        generate_stretch(&base.track, &voided(), &options, &mut |_, _| true).expect("stretch fit")
    })
}

/// Largest magnitude error (dB) of a section over every band.
fn worst_db(e: &wheelrail::fit::SectionErrors) -> f64 {
    e.bands
        .iter()
        .filter_map(|b| b.stats.as_ref().map(|s| s.mag_max_db))
        .fold(0.0, f64::max)
}

/// N is the smallest number of bays whose ends are within 1 % of the
/// periodic track: 4 on pieringer2008 (worst change at the stretch's ends
/// 0.97 %), and 3 bays would not do (1.2 %). Every section, periodic and
/// stretch, is fitted with the same poles to within 1 dB (measured worst
/// 0.32 dB at order 14, the shipped set's), its static value within 0.1 %.
#[test]
fn the_stretch_fit_over_a_voided_sleeper() {
    let set = voided_set();
    let st = set.stretch.as_ref().expect("stretch");
    let l = set.track.sleeper_spacing_m;
    assert_eq!(st.bays_each_side, 4);
    assert!(st.end_change <= STRETCH_END_TOL, "{}", st.end_change);
    assert_eq!(st.end_sleepers(l), (-4, 4));
    // Every 1 cm (65 sections per 0.65 m bay), sleepers on sections.
    assert_eq!(st.sections_x_m.len(), 8 * 65 + 1);
    assert!((st.sections_x_m[65] - (-3.0 * l)).abs() < 1e-12);
    assert_eq!(st.errors.len(), st.sections_x_m.len());
    for (x, e) in st.sections_x_m.iter().zip(&st.errors) {
        let db = worst_db(e);
        assert!(db < 1.0, "section at {x} m: {db} dB");
        let s = e.static_fit.as_ref().expect("static line");
        assert!(
            s.error_pct.abs() < 0.1,
            "section at {x} m: static {} %",
            s.error_pct
        );
    }
    for e in &set.errors {
        assert!(worst_db(e) < 1.0);
    }
    // Three bays: the ends are more than 1 % off the periodic track.
    let base = shipped_set("pieringer2008");
    let three = generate_stretch(
        &base.track,
        &voided(),
        &StretchOptions {
            base: base.options.clone(),
            bays_each_side: Some(3),
            ..StretchOptions::default()
        },
        &mut |_, _| true,
    )
    .expect("three bays");
    let c3 = three.stretch.as_ref().expect("stretch").end_change;
    println!("end change: N = 3 {c3:.4}, N = 4 {:.4}", st.end_change);
    assert!(c3 > STRETCH_END_TOL, "{c3}");
    // The file: written and read back as it was; a stretch that does not
    // match the poles is refused with the field named.
    let back = CoefficientSet::from_json(&set.to_json()).expect("read back");
    assert_eq!(&back, set);
    let mut bad = set.clone();
    if let Some(s) = &mut bad.stretch {
        s.sections[3].pairs.pop();
    }
    let e = CoefficientSet::from_json(&bad.to_json()).expect_err("bad stretch");
    assert!(e.to_string().contains("stretch.sections"), "{e}");
}

/// Cancelling the fit from its progress callback stops it with an error,
/// and the progress it reports increases to 1.
#[test]
fn the_stretch_fit_reports_progress_and_can_be_cancelled() {
    let base = shipped_set("pieringer2008");
    let options = StretchOptions {
        base: base.options.clone(),
        ..StretchOptions::default()
    };
    let mut calls = 0;
    let e = generate_stretch(&base.track, &voided(), &options, &mut |_, _| {
        calls += 1;
        calls < 3
    })
    .expect_err("cancelled");
    assert!(e.to_string().contains("cancelled"), "{e}");
    // Nothing to fit: refused with the field named.
    let none = Deviations {
        schema_version: 1,
        supports: Vec::new(),
    };
    let e = generate_stretch(&base.track, &none, &options, &mut |_, _| true).expect_err("empty");
    assert!(e.to_string().contains("deviations.supports"), "{e}");
}

/// Laid over the track ODE, the stretch reproduces each of its sections'
/// fitted receptance exactly where the blend is 1 (the spline of Δ passes
/// through its nodes): relative 1e-9 at the static line and at 50, 300 and
/// 1000 Hz (round-off of the modal sums is ~1e-14). Outside the stretch
/// the track is the periodic one, bit for bit.
#[test]
fn the_fast_model_meets_the_stretch_sections() {
    let set = voided_set();
    let st = set.stretch.as_ref().expect("stretch");
    let l = set.track.sleeper_spacing_m;
    let periodic = MovingTrack::new(&set.track_fit(), TrackForm::default()).expect("track");
    let sleeper_m = 5.0 * l;
    let track = periodic
        .with_stretch(&StretchPlacement {
            sleeper_m,
            sections_m: st.sections_x_m.clone(),
            sections: st.sections.clone(),
        })
        .expect("with stretch");
    let model = wheelrail::fit::PoleResidueModel {
        sections: st.sections.clone(),
        ..match &set.model {
            wheelrail::fit::BayModel::SharedPoles(m) => m.clone(),
            _ => panic!("common poles"),
        }
    };
    for j in (100..=420).step_by(40) {
        let x = st.sections_x_m[j];
        for f in [0.0, 50.0, 300.0, 1000.0] {
            let w = 2.0 * std::f64::consts::PI * f;
            let want = model.eval(j, w).expect("model");
            let got = track.receptance(sleeper_m + x, w).expect("frozen");
            let e = (got - want).norm() / want.norm();
            assert!(e < 1e-9, "section {j} (x = {x} m), {f} Hz: {e:e}");
        }
    }
    for x in [0.0, 0.3 * l, 0.5 * l, 9.9 * l] {
        let a = periodic.receptance(x, 600.0).expect("periodic");
        let b = track.receptance(x, 600.0).expect("stretch");
        assert_eq!(a, b, "x = {x} m");
    }
    let (a, b) = track.stretch_range_m().expect("range");
    assert!((a - l).abs() < 1e-12 && (b - 9.0 * l).abs() < 1e-12);
}

fn pieringer_scenario() -> Scenario {
    Scenario {
        track: "pieringer2008".into(),
        speed_kmh: 100.0,
        ..Scenario::default()
    }
}

/// Where the deviating sleepers go: relative to the sleeper nearest the
/// weld's deepest point, the flat's centre where it first meets the rail,
/// or the middle of the run. The voided sleeper raises the flat's peak
/// (FE +14.6 % at 100 km/h, docs/accuracy.md; here more than 10 %).
#[test]
fn deviations_count_from_the_irregularity() {
    let set = voided_set();
    let l = set.track.sleeper_spacing_m;
    let mut calc = Calculator::new(set.clone());
    let profile = wheelrail::fixtures::weld_profile("synthetic-dip-0.15mm-1mm.csv");
    // Weld: deepest point 0.6 of the way into bay 3 → nearest sleeper 4.
    let weld = Scenario {
        weld: Some(WeldInput {
            position_fraction_of_bay: Some(0.6),
            ..WeldInput::inline(&profile)
        }),
        deviations: Some(voided()),
        ..pieringer_scenario()
    };
    let o = calc.run(&weld).expect("weld");
    assert_eq!(o.deviating_sleepers.len(), 1);
    assert!((o.deviating_sleepers[0].x_m - 4.0 * l).abs() < 1e-9);
    assert!((o.layout.reference_sleeper_x_m - 4.0 * l).abs() < 1e-9);
    assert!(o.deviating_sleepers[0].description.starts_with("voided"));
    // Flat: leading edge at 3.95 L, centre 5 cm later → sleeper 4; with
    // the paper's flat length 100 mm the centre is at 3.95L + 0.05 m.
    let flat = FlatInput {
        depth_mm: 0.9,
        length_mm: 100.0,
        position_fraction_of_bay: 1.0 - 0.05 / l,
        wheel_radius_mm: None,
    };
    let with = Scenario {
        flat: Some(flat),
        deviations: Some(voided()),
        ..pieringer_scenario()
    };
    let o = calc.run(&with).expect("flat");
    assert!((o.deviating_sleepers[0].x_m - 4.0 * l).abs() < 1e-9);
    let nominal = calc
        .run(&Scenario {
            deviations: None,
            ..with.clone()
        })
        .expect("nominal");
    let rise = o.summary.max_force_kn / nominal.summary.max_force_kn - 1.0;
    assert!(
        rise > 0.1,
        "voided sleeper under the flat: peak rise {rise}"
    );
    // Smooth rail, 6 m: the middle of the run, 3 m → sleeper round(3/0.65) = 5.
    let smooth = Scenario {
        deviations: Some(voided()),
        ..pieringer_scenario()
    };
    let o = calc.run(&smooth).expect("smooth");
    assert!((o.deviating_sleepers[0].x_m - 5.0 * l).abs() < 1e-9);
}

/// Deviations the set was not fitted for, or outside the run, are refused
/// with the field named; the order the supports are listed in does not
/// matter; no deviations (or none listed) runs the periodic model.
#[test]
fn deviations_the_set_cannot_run() {
    let set = voided_set();
    let mut calc = Calculator::new(set.clone());
    let other = Deviations {
        schema_version: 1,
        supports: vec![SupportDeviation {
            relative_sleeper: 1,
            pad_stiffness_factor: Some(0.5),
            ..SupportDeviation::default()
        }],
    };
    let e = calc
        .run(&Scenario {
            deviations: Some(other),
            ..pieringer_scenario()
        })
        .expect_err("not fitted");
    assert_eq!(e, ScenarioError::StretchNotFitted);
    assert_eq!(e.field(), "deviations");
    // The shipped (periodic) set has no stretch at all.
    let mut shipped = Calculator::new(shipped_set("pieringer2008"));
    let e = shipped
        .run(&Scenario {
            deviations: Some(voided()),
            ..pieringer_scenario()
        })
        .expect_err("no stretch");
    assert_eq!(e.field(), "deviations");
    // Outside the run (6 m, sleepers 0 … 9; the reference sleeper is 5).
    let far = Deviations {
        schema_version: 1,
        supports: vec![SupportDeviation::voided(7)],
    };
    let e = calc
        .run(&Scenario {
            deviations: Some(far),
            ..pieringer_scenario()
        })
        .expect_err("outside");
    assert_eq!(e.field(), "deviations.supports[0].relative_sleeper");
    assert!(e.to_string().contains("between -5 and 4"), "{e}");
    // A bad value is named in the deviations' own terms.
    let negative = Deviations {
        schema_version: 1,
        supports: vec![SupportDeviation {
            relative_sleeper: 0,
            ballast_stiffness_factor: Some(-1.0),
            ..SupportDeviation::default()
        }],
    };
    let e = calc
        .run(&Scenario {
            deviations: Some(negative),
            ..pieringer_scenario()
        })
        .expect_err("negative");
    assert_eq!(e.field(), "deviations.supports[0].ballast_stiffness_factor");
    // Order of listing: one fit for the same supports.
    let a = Deviations {
        schema_version: 1,
        supports: vec![SupportDeviation::voided(0), SupportDeviation::voided(1)],
    };
    let b = Deviations {
        schema_version: 1,
        supports: vec![SupportDeviation::voided(1), SupportDeviation::voided(0)],
    };
    assert_eq!(stretch_hash(&set.track, &a), stretch_hash(&set.track, &b));
    // The page keys fits by a set's stored track hash: the shipped sets'
    // are current.
    for name in wheelrail::coefficients::SHIPPED_SETS {
        let s = shipped_set(name);
        assert_eq!(
            s.track_hash,
            wheelrail::coefficients::track_hash(&s.track),
            "{name}"
        );
    }
    // None listed: the periodic model, even on a stretch set.
    let empty = Scenario {
        deviations: Some(Deviations {
            schema_version: 1,
            supports: Vec::new(),
        }),
        ..pieringer_scenario()
    };
    let plain = Scenario {
        deviations: None,
        ..pieringer_scenario()
    };
    let x = calc.run(&empty).expect("empty");
    let y = calc.run(&plain).expect("plain");
    assert_eq!(x.summary.max_force_kn, y.summary.max_force_kn);
    assert!(x.deviating_sleepers.is_empty());
}

/// The worst case over the bay with a voided sleeper: the stretch follows
/// the weld to its nearest sleeper at every position, so each swept
/// position agrees with a full run placed there (to 0.5 %, the sweep's own
/// agreement on the periodic track being 0.15 %), and the sweep differs
/// from the nominal track's.
#[test]
fn the_bay_sweep_over_a_voided_sleeper() {
    let set = voided_set();
    let mut calc = Calculator::new(set.clone());
    let profile = wheelrail::fixtures::weld_profile("synthetic-dip-0.15mm-1mm.csv");
    let s = Scenario {
        weld: Some(WeldInput {
            position_fraction_of_bay: Some(0.0),
            ..WeldInput::inline(&profile)
        }),
        deviations: Some(voided()),
        ..pieringer_scenario()
    };
    let sweep = calc.bay_sweep(&s, 9).expect("sweep");
    let nominal = calc
        .bay_sweep(
            &Scenario {
                deviations: None,
                ..s.clone()
            },
            9,
        )
        .expect("nominal sweep");
    for (k, &f) in sweep.fractions.iter().enumerate() {
        let run = calc
            .run(&Scenario {
                weld: Some(WeldInput {
                    position_fraction_of_bay: Some(f),
                    ..WeldInput::inline(&profile)
                }),
                ..s.clone()
            })
            .expect("run");
        let e = sweep.max_force_kn[k] / run.summary.max_force_kn - 1.0;
        assert!(e.abs() < 0.005, "position {f}: sweep vs run {e:+.4}");
    }
    let differs = sweep
        .max_force_kn
        .iter()
        .zip(&nominal.max_force_kn)
        .any(|(a, b)| (a / b - 1.0).abs() > 0.01);
    assert!(
        differs,
        "{:?} vs {:?}",
        sweep.max_force_kn, nominal.max_force_kn
    );
}

/// A stretch whose ends still differ from the periodic track by more than
/// 1 % (a set edited to say 2.56 %, what two deviating sleepers on the
/// hysteretic correa2012-table1 track reach at the most bays tried) gives
/// the `stretch_ends_disturbed` warning with the figure; the pieringer2008
/// fit (0.97 %) and a run without deviations give none.
#[test]
fn a_stretch_whose_ends_are_still_disturbed_is_flagged() {
    use wheelrail::scenario::WarningCode;
    let set = voided_set();
    let s = Scenario {
        deviations: Some(voided()),
        ..pieringer_scenario()
    };
    let code = WarningCode::StretchEndsDisturbed;
    let has =
        |o: &wheelrail::scenario::Outcome| o.warnings.iter().find(|w| w.code == code).cloned();
    assert!(has(&Calculator::new(set.clone()).run(&s).expect("run")).is_none());
    let mut edited = set.clone();
    if let Some(st) = &mut edited.stretch {
        st.end_change = 0.0256;
    }
    let mut calc = Calculator::new(edited);
    let w = has(&calc.run(&s).expect("run")).expect("warning");
    assert!(
        w.message.contains("2.6 %") && w.message.contains("4 bays"),
        "{}",
        w.message
    );
    let plain = Scenario {
        deviations: None,
        ..s.clone()
    };
    assert!(has(&calc.run(&plain).expect("run")).is_none());
}

/// Two deviating sleepers on the hysteretic, lightly damped Table 1 track
/// (the page's default): the automatic N stops at its most bays with the
/// ends 2.6 % off the periodic track, the fit adds pole pairs (order 18 →
/// 22), and the fast model still lays the stretch over the track (each
/// pair's √r meets the periodic track's branch at both ends) and runs,
/// with the warning that the stretch's ends are disturbed.
#[test]
fn two_deviating_sleepers_on_the_table1_track() {
    use wheelrail::scenario::WarningCode;
    let base = shipped_set("correa2012-table1");
    let d = Deviations {
        schema_version: 1,
        supports: vec![
            SupportDeviation {
                relative_sleeper: -1,
                pad_stiffness_factor: Some(0.5),
                sleeper_mass_kg: Some(150.0),
                ..SupportDeviation::default()
            },
            SupportDeviation::voided(0),
        ],
    };
    let options = StretchOptions {
        base: base.options.clone(),
        ..StretchOptions::default()
    };
    let set = generate_stretch(&base.track, &d, &options, &mut |_, _| true).expect("fit");
    let st = set.stretch.as_ref().expect("stretch");
    assert_eq!(
        st.bays_each_side,
        wheelrail::coefficients::stretch::MAX_BAYS_EACH_SIDE
    );
    assert!(st.end_change > STRETCH_END_TOL);
    assert!(set.order > base.order);
    let s = Scenario {
        track: "correa2012-table1".into(),
        flat: Some(FlatInput {
            depth_mm: 0.9,
            length_mm: 100.0,
            position_fraction_of_bay: 0.9,
            wheel_radius_mm: None,
        }),
        deviations: Some(d),
        ..Scenario::default()
    };
    let o = Calculator::new(set).run(&s).expect("run");
    assert!(o.summary.max_force_kn.is_finite());
    assert!(
        o.warnings
            .iter()
            .any(|w| w.code == WarningCode::StretchEndsDisturbed)
    );
    assert_eq!(o.deviating_sleepers.len(), 2);
}

/// The stretch's cache key is the FNV-1a hash of a canonical, versioned
/// encoding: pinned here, so that a change of the encoding (which would
/// orphan every cached fit) is a deliberate one, with its version raised.
/// The expected string and hash were worked out by hand from the encoding's
/// documentation (f64 bit patterns: 0.5 = 0x3fe0…, 150 = 0x4062c…).
#[test]
fn the_stretch_key_hashes_the_canonical_encoding_and_is_pinned() {
    let d = Deviations {
        schema_version: 1,
        supports: vec![
            SupportDeviation {
                relative_sleeper: 1,
                pad_stiffness_factor: Some(0.5),
                sleeper_mass_kg: Some(150.0),
                ..SupportDeviation::default()
            },
            SupportDeviation::voided(0),
        ],
    };
    assert_eq!(
        d.canonical(),
        "deviations/1;schema=1;0:voided,-,-,-,-,-,-,-,-,-,-;\
         1:-,3fe0000000000000,-,-,-,-,-,-,-,-,4062c00000000000"
    );
    assert_eq!(
        wheelrail::coefficients::stretch_key("00d5ebd795970e3d", &d),
        "ca20973f5041a43c"
    );
    // −0 is 0: the same key.
    let mut zero = d.clone();
    zero.supports[0].pad_damping_factor = Some(0.0);
    let mut minus_zero = d.clone();
    minus_zero.supports[0].pad_damping_factor = Some(-0.0);
    assert_eq!(zero.canonical(), minus_zero.canonical());
}

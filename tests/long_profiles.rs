#![cfg(not(target_arch = "wasm32"))]
//! Measured rails of any length in one run: a stretch that crosses several
//! welds runs whole, by its position in the bay or with its sleepers placed
//! in the profile's own x; the series is decimated without losing a peak;
//! the largest forces are listed as events; each weld is assessed on its
//! own stretch. The reference for each weld's force is a second, short run
//! of that weld alone, laid out the same way relative to the sleepers.

use wheelrail::irregularity::MeasuredProfile;
use wheelrail::scenario::{Calculator, Coordinates, Outcome, Scenario, ScenarioError, WeldInput};

/// The sleeper spacing of correa2012-table1, m.
const BAY_M: f64 = 0.6;

/// The welds of the survey (its first 100 m).
const WELDS: [(f64, f64); 4] = wheelrail::fixtures::SURVEY_WELDS;

/// A survey at 0.5 mm (100 m: 200 001 points; four welds in each 100 m).
fn survey(length_mm: f64, dx_mm: f64, from_mm: f64) -> MeasuredProfile {
    wheelrail::fixtures::survey_profile(length_mm, dx_mm, from_mm)
}

fn scenario(profile: &MeasuredProfile, sleeper_at_mm: Option<f64>) -> Scenario {
    Scenario {
        speed_kmh: 100.0,
        weld: Some(WeldInput {
            sleeper_at_mm,
            ..WeldInput::inline(profile)
        }),
        ..Scenario::default()
    }
}

fn calc() -> Calculator {
    Calculator::new(wheelrail::fixtures::shipped_set("correa2012-table1"))
}

fn run(s: &Scenario) -> Outcome {
    calc().run(s).expect("run")
}

/// The force near x_m (± 1.5 bays) in a run's events.
fn event_near(out: &Outcome, x_m: f64) -> f64 {
    out.events
        .iter()
        .filter(|e| (e.x_m - x_m).abs() < 1.5 * BAY_M)
        .map(|e| e.force_kn)
        .fold(f64::NAN, f64::max)
}

/// The long run starts from rest 2 bays before the profile, the short
/// reference 2 bays before its 2 m window: the start-up transient and the
/// earlier welds' free vibration left 25 m on move a weld's peak by well
/// under 0.5 % (measured: ≤ 0.05 %, 0.06 kN on 126 kN).
const LAYOUT_REL_TOL: f64 = 5e-3;

/// With its sleepers placed in its own x, a 100 m survey runs whole; every
/// position is in the profile's x; each weld's peak force is that of a
/// short run of the weld's 2 m alone with the same sleepers; the events
/// are one per weld, largest first, with the nearest sleeper on the
/// given sleeper grid.
#[test]
fn a_survey_with_its_sleepers_runs_whole_in_its_own_coordinates() {
    let sleeper_at_mm = 300.0;
    let long = survey(100_000.0, 0.5, 0.0);
    let out = run(&scenario(&long, Some(sleeper_at_mm)));
    assert_eq!(out.layout.coordinates, Coordinates::Profile);
    // The run covers the profile: from before 0 to beyond 100 m.
    assert!(out.layout.start_x_m < 0.0);
    assert!(out.layout.start_x_m + out.layout.length_m > 100.0);
    assert!(out.summary.completed);
    // The deepest weld (0.30 mm at 37.5 m) gives the largest force.
    assert!((out.summary.max_force_x_m - 37.5).abs() < BAY_M);
    assert!((out.summary.weld_deepest_point_x_m.unwrap() - 37.5).abs() < 0.01);
    // A sleeper of the layout is on the given grid.
    let on_grid = |x_m: f64| {
        let k = (x_m - sleeper_at_mm * 1e-3) / BAY_M;
        (k - k.round()).abs() < 1e-6
    };
    assert!(on_grid(out.layout.sleeper_x_m));
    // One event per weld, largest first, on the sleeper grid.
    let forces: Vec<f64> = out.events.iter().map(|e| e.force_kn).collect();
    assert!(forces.windows(2).all(|w| w[0] >= w[1]), "{forces:?}");
    for e in &out.events {
        assert!(on_grid(e.sleeper_x_m), "{e:?}");
        assert!((e.x_m - e.sleeper_x_m).abs() <= 0.5 * BAY_M + 1e-9, "{e:?}");
    }
    let top4: Vec<f64> = out.events[..4].iter().map(|e| e.x_m).collect();
    for (c, _) in WELDS {
        assert!(
            top4.iter().any(|x| (x - c * 1e-3).abs() < BAY_M),
            "no event near {c} mm in {top4:?}"
        );
    }
    // Each weld against a short run of its own 2 m, same sleepers.
    for (c, d) in WELDS {
        let short = survey(2000.0, 0.5, c - 1000.0);
        let alone = run(&scenario(&short, Some(sleeper_at_mm)));
        let x = c * 1e-3;
        let (f_long, f_short) = (event_near(&out, x), event_near(&alone, x));
        println!("weld {d} mm: survey {f_long} kN, alone {f_short} kN");
        assert!(
            (f_long / f_short - 1.0).abs() < LAYOUT_REL_TOL,
            "weld {d} mm at {c} mm: {f_long} kN in the survey, {f_short} kN alone"
        );
    }
}

/// Placed by its deepest point in the bay (no sleeper given), a long
/// profile runs whole too: it is moved on by whole bays until the run-in
/// fits before it, and the run continues to a bay past its end. It is a
/// measured stretch of rail, so its positions are its own x. Placing the
/// sleepers in the profile so that its deepest point sits at the same
/// place in the bay gives the same run (to the placement's rounding).
#[test]
fn a_long_profile_placed_by_its_deepest_point_runs_whole() {
    let long = survey(100_000.0, 0.5, 0.0);
    let by_bay = run(&scenario(&long, None));
    assert_eq!(by_bay.layout.coordinates, Coordinates::Profile);
    let deepest = by_bay.summary.weld_deepest_point_x_m.unwrap();
    // The deepest weld of the survey, 0.30 mm at 37.5 m of its own x (to
    // the 0.5 mm sampling).
    assert!((deepest - 37.5).abs() < 1e-3, "{deepest}");
    // The default place: 10 cm before a sleeper.
    let rel = (deepest - by_bay.layout.sleeper_x_m) / BAY_M;
    let f = rel - rel.floor();
    assert!((f - (1.0 - 0.1 / BAY_M)).abs() < 1e-9, "{f}");
    // The run covers the profile: from before 0 to beyond 100 m.
    assert!(by_bay.layout.start_x_m < 0.0);
    assert!(by_bay.layout.start_x_m + by_bay.layout.length_m > 100.0);
    // The same sleepers, given in the profile's x: the deepest filtered
    // point is at 37 500 mm, 100 mm before a sleeper.
    let at = run(&scenario(&long, Some(37_500.0 + 100.0)));
    let rel = at.summary.max_force_kn / by_bay.summary.max_force_kn - 1.0;
    println!("by the bay against by the sleepers: {rel:e}");
    // Same samples relative to the sleepers; the run starts elsewhere
    // (whole bays), so only the start transient's remainder differs
    // (measured 7e-5).
    assert!(rel.abs() < 5e-4, "{rel}");
}

/// One frame of reference: a 100 m stretch with dips at 20, 50 and 80 m
/// and no sleeper position given reports its largest forces at about 20,
/// 50 and 80 m, in its events, its summary, its weld table and its
/// series, and its JSON says so. A short weld profile keeps the run's x.
#[test]
fn a_measured_stretch_reports_positions_in_its_own_x() {
    use std::f64::consts::PI;
    let dips_m = [20.0, 50.0, 80.0];
    let dx_mm = 1.0;
    let x: Vec<f64> = (0..=100_000).map(|k| k as f64 * dx_mm).collect();
    // Cosine dips 0.2 mm deep and 200 mm long (r positive = dip).
    let r: Vec<f64> = x
        .iter()
        .map(|&x| {
            dips_m
                .iter()
                .map(|c| x - c * 1e3)
                .filter(|u| u.abs() < 100.0)
                .map(|u| 0.1 * (1.0 + (PI * u / 100.0).cos()))
                .sum()
        })
        .collect();
    let profile = MeasuredProfile::new(x, r).unwrap();
    let out = run(&scenario(&profile, None));
    assert_eq!(out.layout.coordinates, Coordinates::Profile);
    // A dip's force peaks within a bay after it (the wheel drops into it,
    // the P1/P2 peaks follow within a few hundred millimetres).
    let near_a_dip = |x_m: f64| dips_m.iter().any(|c| x_m > c - 0.1 && x_m < c + BAY_M);
    let top3: Vec<f64> = out.events[..3].iter().map(|e| e.x_m).collect();
    println!("largest forces at {top3:?} m");
    for c in dips_m {
        assert!(
            top3.iter().any(|x| x > &(c - 0.1) && x < &(c + BAY_M)),
            "no event near {c} m in {top3:?}"
        );
    }
    assert!(near_a_dip(out.summary.max_force_x_m), "{:?}", out.summary);
    // The weld table: each proposed weld at its dip, in mm and in m of the
    // same x, and its force near it.
    assert_eq!(out.weld_sites.len(), 3);
    for w in &out.weld_sites {
        assert!((w.x_m - w.x_mm * 1e-3).abs() < 1e-9, "{w:?}");
        assert!(dips_m.iter().any(|c| (w.x_m - c).abs() < 0.01), "{w:?}");
        let p = w.peak_force_x_m.unwrap();
        assert!(p > w.x_m - 0.1 && p < w.x_m + BAY_M, "{w:?}");
    }
    // The series' largest force is where the summary says.
    let (i, _) = out
        .series
        .force_kn
        .iter()
        .enumerate()
        .fold((0, f64::MIN), |a, (i, &f)| if f > a.1 { (i, f) } else { a });
    assert!((out.series.x_m[i] - out.summary.max_force_x_m).abs() < 0.01);
    // The JSON names the frame.
    let json = serde_json::to_value(out.layout).unwrap();
    assert_eq!(json["coordinates"], "profile");

    // A short weld profile (1 m) keeps the run's x.
    let short = wheelrail::fixtures::weld_profile("synthetic-dip-0.15mm-1mm.csv");
    let out = run(&scenario(&short, None));
    assert_eq!(out.layout.coordinates, Coordinates::Run);
    assert_eq!(out.layout.start_x_m, 0.0);
}

/// The series of a long run is decimated to the samples asked for, keeping
/// each stretch's smallest and largest force: the same extremes as the
/// full series, and the summary, from the full-resolution run, unchanged
/// to the last bit.
#[test]
fn decimation_keeps_the_extremes_and_the_summary() {
    let long = survey(30_000.0, 0.5, 0.0);
    let mut s = scenario(&long, Some(300.0));
    s.run.max_output_points = 1_000_000;
    let full = run(&s);
    s.run.max_output_points = 2_000;
    let few = run(&s);
    assert!(!full.layout.series_decimated);
    assert!(few.layout.series_decimated);
    assert!(few.series.x_m.len() <= 2_000);
    assert_eq!(few.layout.output_samples, full.series.x_m.len());
    assert_eq!(few.summary, full.summary);
    assert_eq!(few.events, full.events);
    let max = |v: &[f64]| v.iter().copied().fold(f64::MIN, f64::max);
    let min = |v: &[f64]| v.iter().copied().fold(f64::MAX, f64::min);
    assert_eq!(max(&few.series.force_kn), max(&full.series.force_kn));
    assert_eq!(min(&few.series.force_kn), min(&full.series.force_kn));
    // The force split of P2 needs the whole series: left out, and said.
    let split = |o: &Outcome| match &o.p2 {
        Some(wheelrail::scenario::p2::P2Outcome::Computed(p)) => p.simulated.is_some(),
        _ => false,
    };
    assert!(!split(&few));
}

/// A long profile's welds are proposed as its deepest local dips and each
/// is assessed on its own stretch, with its P2 force and the largest force
/// near it; marked welds are assessed instead; the outcome's verdict is the
/// most critical weld's. Against the single-weld assessment of each weld's
/// own 2 m: the same straightedge reading (both centred on the weld).
#[test]
fn each_weld_of_a_long_profile_is_assessed_on_its_stretch() {
    let long = survey(100_000.0, 0.5, 0.0);
    let out = run(&scenario(&long, Some(300.0)));
    // Four dips, deepest first (the roughness is below the 0.02 mm floor).
    let xs: Vec<f64> = out.weld_sites.iter().map(|w| w.x_mm).collect();
    let want = [37_500.0, 87_500.0, 12_500.0, 62_500.0];
    assert_eq!(xs.len(), 4, "{xs:?}");
    for (x, w) in xs.iter().zip(want) {
        assert!((x - w).abs() <= 5.0, "{xs:?}");
    }
    for w in &out.weld_sites {
        assert!(!w.marked);
        let a = w.assessment.assessed().expect("assessed");
        // Against the single-weld assessment of the same 1.5 m around it.
        let short = wheelrail::assess::sites::site_window(&long, w.x_mm).unwrap();
        let s = Scenario {
            assessment: wheelrail::scenario::AssessmentInput {
                weld_x_mm: Some(w.x_mm),
                ..Default::default()
            },
            ..scenario(&short, None)
        };
        let single = s.assess(&short).unwrap();
        assert_eq!(a.straightedge, single.straightedge);
        assert_eq!(a.pass, single.pass);
        let peak = w.peak_force_kn.unwrap();
        assert!((peak - event_near(&out, w.x_mm * 1e-3)).abs() < 1e-9);
        assert!(matches!(
            w.p2,
            Some(wheelrail::scenario::p2::P2Outcome::Computed(_))
        ));
    }
    // The verdict is the deepest (most critical) weld's, and the page's
    // profile view, which assesses without a run, shows the same.
    let critical = out.assessment.as_ref().unwrap().assessed().unwrap();
    let first = out.weld_sites[0].assessment.assessed().unwrap();
    assert_eq!(critical.straightedge, first.straightedge);
    let view = scenario(&long, Some(300.0)).assess_profile(&long).unwrap();
    assert_eq!(&view, critical);
    // Marked welds instead of proposed ones.
    let mut s = scenario(&long, Some(300.0));
    s.assessment.welds_x_mm = vec![62_500.0, 12_500.0];
    let marked = run(&s);
    let xs: Vec<f64> = marked.weld_sites.iter().map(|w| w.x_mm).collect();
    assert_eq!(xs, vec![62_500.0, 12_500.0]);
    assert!(marked.weld_sites.iter().all(|w| w.marked));
    // A weld marked outside the profile is not assessed, and says why.
    s.assessment.welds_x_mm = vec![150_000.0];
    let outside = run(&s);
    assert!(outside.weld_sites[0].assessment.assessed().is_none());
}

/// The events CSV: comment lines saying what the positions are, the
/// columns, the events largest first.
#[test]
fn events_csv_lists_the_events() {
    let long = survey(30_000.0, 0.5, 0.0);
    let out = run(&scenario(&long, Some(300.0)));
    let csv = out.events_csv();
    let lines: Vec<&str> = csv.lines().filter(|l| !l.starts_with('#')).collect();
    assert_eq!(
        lines[0],
        "x_m,force_kn,dynamic_increment_percent,sleeper_x_m"
    );
    assert_eq!(lines.len(), out.events.len() + 1);
    assert!(csv.contains("profile's own x"));
    let first: Vec<f64> = lines[1].split(',').map(|v| v.parse().unwrap()).collect();
    assert_eq!(first[1], out.events[0].force_kn);
}

/// Bad inputs of a long run name the field in its unit.
#[test]
fn bad_layout_inputs_name_the_field() {
    let long = survey(10_000.0, 1.0, 0.0);
    let mut s = scenario(&long, Some(f64::NAN));
    let e = calc().run(&s).unwrap_err();
    assert_eq!(e.field(), "weld.sleeper_at_mm");
    s.weld.as_mut().unwrap().sleeper_at_mm = Some(0.0);
    s.run.max_output_points = 2;
    let e: ScenarioError = calc().run(&s).unwrap_err();
    assert_eq!(e.field(), "run.max_output_points");
    assert!(e.to_string().contains("must be from 4"), "{e}");
    s.run.max_output_points = 1000;
    s.run.length_m = Some(-1.0);
    assert_eq!(calc().run(&s).unwrap_err().field(), "run.length_m");
}

/// The force chart marks the layout's sleepers: in a short survey's own x
/// with its sleeper at 300 mm, at 0.3 + k·0.6 m; none on a run too long to
/// read them (the events name the nearest sleeper instead).
#[test]
fn the_charts_mark_the_layouts_sleepers() {
    use wheelrail::scenario::view::OutcomeView;
    let short = survey(2000.0, 1.0, 36_500.0);
    let out = run(&scenario(&short, Some(300.0)));
    let marks = OutcomeView::new(out).force_chart().v_marks;
    assert!(marks.len() >= 5, "{marks:?}");
    for x in &marks {
        let k = (x - 0.3) / BAY_M;
        assert!(
            (k - k.round()).abs() < 1e-9,
            "{x} is not on the grid 0.3 + k·0.6 m"
        );
    }
    let long = survey(100_000.0, 1.0, 0.0);
    let out = run(&scenario(&long, Some(300.0)));
    assert!(OutcomeView::new(out).force_chart().v_marks.is_empty());
}

#![cfg(not(target_arch = "wasm32"))]
//! The accuracy table of `docs/accuracy.md`, re-run: the fast model on every
//! track path against the FE moving-wheel reference on pieringer2008 at 36,
//! 100 and 180 km/h, with the tolerances each path reaches asserted, and the
//! committed table checked against the run (figures, not times).
//! Takes ~80 s (12 FE runs, and 24 over a voided sleeper, two at a time).

use wheelrail::accuracy::{DeviationCases, NamedProfile, ValidationProblem, track_paths, validate};
use wheelrail::fixtures::{shipped_set, weld_profile};

const PEAK: &str = "peak force (kN)";
const LOSS: &str = "contact-loss length (mm)";
const LOWEST: &str = "lowest force (kN)";
const FLUCT: &str = "force fluctuation max − min (kN)";
const RANGE: &str = "rail displacement range (mm)";
const PEAK_RAIL: &str = "peak rail displacement (mm)";

fn read(rel: &str) -> String {
    let p = format!("{}/{rel}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{p}: {e}"))
}

/// The problem exactly as `wheelrail validate` builds it by default.
fn problem() -> ValidationProblem {
    let set = shipped_set("pieringer2008");
    let l = set.track.sleeper_spacing_m;
    let profile = weld_profile("synthetic-dip-0.15mm-1mm.csv");
    let weld = NamedProfile::before_sleeper("synthetic-dip-0.15mm-1mm.csv".into(), profile, l);
    let mut p = ValidationProblem::pieringer2008(set.track_fit(), track_paths(), Some(weld))
        .expect("problem");
    p.deviations = Some(DeviationCases::voided_sleeper(&set, vec![100.0, 180.0]).expect("stretch"));
    p
}

#[test]
fn fast_model_against_the_fe_reference() {
    let report = validate(&problem()).expect("validation");
    println!("{}", report.to_markdown("accuracy", ""));
    // Tolerances reached per path (measured worst in brackets, see
    // docs/accuracy.md). Goal of issue #6: impact peaks within 2 %, the
    // sleeper-passing fluctuation within 10 %, at every speed.
    //                        (path, peak, loss, lowest, fluctuation, range)
    let tolerances = [
        // paper's canonical form: fluctuation +11.2 % at 36 km/h, rail
        // range +8.3 % at 180 km/h; peaks ≤ 0.3 %.
        ("paper (canonical, linear)", 0.01, 0.01, 0.01, 0.15, 0.10),
        // input-side residues: +8.8 %, +8.4 %.
        ("common-pole input", 0.01, 0.01, 0.01, 0.12, 0.10),
        // output-side residues: −4.8 %, −4.9 %.
        ("common-pole output", 0.01, 0.01, 0.01, 0.07, 0.07),
        // the default split: +2.9 %, 1.7 %.
        ("common-pole split (default)", 0.01, 0.01, 0.01, 0.05, 0.03),
    ];
    assert_eq!(report.forms.len(), tolerances.len());
    for (k, (name, peak, loss, lowest, fluct, range)) in tolerances.iter().enumerate() {
        assert_eq!(&report.forms[k], name);
        for (figure, tol) in [
            (PEAK, peak),
            (LOSS, loss),
            (LOWEST, lowest),
            (FLUCT, fluct),
            (RANGE, range),
        ] {
            let worst = report.worst_relative_error(k, figure);
            assert!(
                worst < *tol,
                "{name}: {figure} off by {:.2} % (tolerance {:.0} %)",
                100.0 * worst,
                100.0 * tol
            );
        }
    }
    // Contact loss where the reference has none, or the reverse, is an error
    // the relative figures cannot show.
    for r in report.rows.iter().filter(|r| r.figure == LOSS) {
        for (k, v) in r.fast.iter().enumerate() {
            assert_eq!(
                *v == 0.0,
                r.reference == 0.0,
                "{} at {} km/h, {}: loss {v} mm vs reference {} mm",
                r.case,
                r.speed_kmh,
                report.forms[k],
                r.reference
            );
        }
    }
    // Over one voided sleeper (the flat centred over it, the weld's deepest
    // point over it, the smooth rail), at 100 and 180 km/h: the fast model
    // on the stretch fit against the FE reference with the same supports,
    // peak force within 2 % and peak rail displacement within 3 % (the
    // goal; measured worst 0.4 % and 0.5 %, docs/accuracy.md).
    let dev = &report.deviation_rows;
    assert_eq!(dev.len(), 2 * 3 * 2, "3 cases × 2 speeds × 2 figures");
    for r in dev {
        let tol = if r.figure == PEAK { 0.02 } else { 0.03 };
        assert!(r.figure == PEAK || r.figure == PEAK_RAIL, "{}", r.figure);
        let e = r.relative_error(0).expect("non-zero reference");
        assert!(
            e.abs() < tol,
            "{} at {} km/h, {}: fast {} vs FE {} ({:+.2} %)",
            r.case,
            r.speed_kmh,
            r.figure,
            r.fast[0],
            r.reference,
            100.0 * e
        );
    }
    // The effect the fast model must carry is large: the voided sleeper
    // raises the flat's peak at 100 km/h by more than 10 % (FE: about
    // +15 %) and the rail's peak displacement everywhere by more than 20 %
    // (FE: +28 to +68 %), so agreement within 2 % is not agreement with the
    // periodic track.
    for r in dev {
        let rise = r.reference / r.fast[1] - 1.0;
        if r.figure == PEAK_RAIL {
            assert!(
                rise > 0.2,
                "{} at {} km/h: rail rise {rise}",
                r.case,
                r.speed_kmh
            );
        } else if r.case.starts_with("flat") && r.speed_kmh == 100.0 {
            assert!(rise > 0.1, "flat at 100 km/h: peak rise {rise}");
        }
    }
    // The flat at 180 km/h loses contact in the reference, so the table
    // has a loss length to compare. (Wall times are reported in the table
    // and benchmarked in benches/simulate.rs, not asserted here.)
    assert!(
        report
            .rows
            .iter()
            .any(|r| r.figure == LOSS && r.speed_kmh == 180.0 && r.reference > 10.0)
    );
    // The committed table holds these figures (times aside): every figure
    // row of this run appears verbatim in docs/accuracy.md.
    let doc = read("docs/accuracy.md");
    let md = report.to_markdown("", "");
    for line in md.lines().filter(|l| {
        l.starts_with("| ")
            && (l.contains("(kN)") || l.contains("(mm)"))
            && l.split('|')
                .nth(2)
                .is_some_and(|c| c.trim().parse::<f64>().is_ok())
    }) {
        assert!(
            doc.contains(line),
            "docs/accuracy.md is out of date (run `wheelrail validate --out docs/accuracy.md`): \
             missing\n{line}"
        );
    }
}

/// The vehicle rows of `docs/accuracy.md` ("Two wheels and a bogie"): the
/// fast moving vehicle (the scenario's matrix fit of `pieringer2008` for
/// wheels 2.5 m apart) against the FE reference with the same vehicle, two
/// wheels and the bogie of `tests/vehicle_common` (W = 117.72 kN, m_w =
/// 592.5 kg), at 36, 100 and 180 km/h. One run per vehicle and speed
/// carries both defects, far enough apart that the first's response has
/// died out: the paper's flat (0.9 × 100 mm) on the leading wheel, met over
/// the sleeper at 3L, and the shipped weld (its deepest point 10 cm before
/// the sleeper at 7L) that both wheels pass. Each peak is the largest
/// output sample (1 mm) in its window: the flat's (the leading wheel from
/// 3L to 5L, both wheels), and the weld's (each wheel within a bay of the
/// weld, at its own place). Tolerances: the wheel with the defect within
/// 1 % (the flat's wheel; at the weld, each wheel as it passes), the other
/// (the trailing wheel at the flat's impact) within 3 %. Six FE runs, two
/// at a time (about 40 s in the test profile); the committed rows are
/// checked against the run.
#[test]
fn vehicle_rows_against_the_fe_reference() {
    use crate::vehicle_common::{two_wheels, vehicle_run};
    use wheelrail::fixtures::pieringer_flat;
    use wheelrail::irregularity::{Irregularity, Placement, Weld};
    use wheelrail::reference::ReferenceOptions;
    use wheelrail::reference::vehicle::simulate_reference_vehicle;
    use wheelrail::scenario::vehicle::fit_vehicle_track;
    use wheelrail::simulate::moving::vehicle::{MatrixTrack, VehicleMethod, VehicleTrack};
    use wheelrail::track::{SupportOverrides, Track};

    let track = Track::standard("pieringer2008").expect("track");
    let l = track.sleeper_spacing_m;
    let fast = VehicleTrack::Matrix(
        MatrixTrack::new(&fit_vehicle_track(&track, &[0.0, 2.5]).expect("fit")).expect("track"),
    );
    let weld_x = 7.0 * l - 0.1;
    let weld = Weld::new(
        weld_profile("synthetic-dip-0.15mm-1mm.csv"),
        Placement::new(l, 0.0, 6, (weld_x - 6.0 * l) / l).expect("placement"),
    );
    let length = weld_x + 2.5 + l;
    // Per case: [flat leading, flat trailing, weld leading, weld trailing]
    // peaks (kN), fast and FE.
    let run_case = |bogie: bool, kmh: f64| -> Peaks {
        let mut run =
            vehicle_run(two_wheels(bogie), kmh, length).with_flat_on(0, pieringer_flat(3.0 * l));
        run.rail = Irregularity::Weld(weld.clone());
        run.output_step_m = 1e-3;
        let windows = |x: &[f64], force: &[Vec<f64>]| -> [f64; 4] {
            let peak = |w: usize, lo: f64, hi: f64| {
                x.iter()
                    .zip(&force[w])
                    .filter(|(x, _)| **x >= lo && **x <= hi)
                    .fold(f64::MIN, |m, (_, f)| m.max(*f))
                    * 1e-3
            };
            [
                peak(0, 3.0 * l, 5.0 * l),
                peak(1, 3.0 * l, 5.0 * l),
                peak(0, weld_x - l, weld_x + l),
                peak(1, weld_x - l + 2.5, weld_x + l + 2.5),
            ]
        };
        let f = fast
            .simulate(&run, &VehicleMethod::default())
            .expect("fast");
        let forces: Vec<Vec<f64>> = f.series.iter().map(|s| s.force_n.clone()).collect();
        let a = windows(&f.x_m, &forces);
        let fe = simulate_reference_vehicle(
            &track,
            &SupportOverrides::none(),
            &run,
            &ReferenceOptions::default(),
            &mut |_| {},
        )
        .expect("FE");
        (a, windows(&fe.x_m, &fe.force_n))
    };
    let speeds = [36.0, 100.0, 180.0];
    type Peaks = ([f64; 4], [f64; 4]);
    let results: Vec<(bool, Vec<Peaks>)> = std::thread::scope(|scope| {
        let handles: Vec<_> = [false, true]
            .into_iter()
            .map(|bogie| {
                let run_case = &run_case;
                scope.spawn(move || (bogie, speeds.iter().map(|&v| run_case(bogie, v)).collect()))
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("thread"))
            .collect()
    });
    let figures = [
        ("flat on the leading wheel", "leading (flat)", 0.01),
        ("flat on the leading wheel", "trailing", 0.03),
        ("weld under both wheels", "leading", 0.01),
        ("weld under both wheels", "trailing", 0.01),
    ];
    let mut rows = Vec::new();
    for (bogie, cases) in &results {
        for (&kmh, (fast, fe)) in speeds.iter().zip(cases) {
            for (k, (case, wheel, tol)) in figures.iter().enumerate() {
                let d = fast[k] / fe[k] - 1.0;
                let row = format!(
                    "| {} | {case} | {wheel} | {kmh} | {:.1} | {:.1} ({:+.2} %) |",
                    if *bogie {
                        "bogie, wheelbase 2.5 m"
                    } else {
                        "two wheels, 2.5 m apart"
                    },
                    fe[k],
                    fast[k],
                    100.0 * d
                );
                println!("{row}");
                assert!(d.abs() < *tol, "{row}: beyond {} %", 100.0 * tol);
                rows.push(row);
            }
        }
    }
    let doc = read("docs/accuracy.md");
    for row in &rows {
        assert!(
            doc.contains(row.as_str()),
            "docs/accuracy.md lacks the run's row\n{row}"
        );
    }
}

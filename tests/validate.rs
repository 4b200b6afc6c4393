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
/// wheels and the bogie of `wheelrail::accuracy::vehicle` (W = 117.72 kN,
/// m_w = 592.5 kg), at 36, 100 and 180 km/h, as `wheelrail validate`
/// writes them. One run per vehicle and speed carries both defects, far
/// enough apart that the first's response has died out: the paper's flat
/// (0.9 × 100 mm) on the leading wheel, met over the sleeper at 3L, and the
/// shipped weld (its deepest point 10 cm before the sleeper at 7L) that
/// both wheels pass. Each peak is the largest output sample (1 mm) in its
/// window. Tolerances: the wheel with the defect within 1 % (the flat's
/// wheel; at the weld, each wheel as it passes), the other (the trailing
/// wheel at the flat's impact) within 3 %. Six FE runs, two at a time
/// (about 40 s in the test profile); the committed rows are checked
/// against the run.
#[test]
fn vehicle_rows_against_the_fe_reference() {
    use wheelrail::accuracy::vehicle::{VehicleCases, vehicle_rows};

    let weld = "synthetic-dip-0.15mm-1mm.csv";
    let cases =
        VehicleCases::pieringer2008(weld.into(), weld_profile(weld), vec![36.0, 100.0, 180.0])
            .expect("cases");
    let got = vehicle_rows(&cases).expect("rows");
    assert_eq!(
        got.len(),
        2 * 3 * 4,
        "two vehicles × three speeds × four peaks"
    );
    // (case, wheel) → tolerance on (fast − FE)/FE.
    let tolerance = |case: &str, wheel: &str| match (case, wheel) {
        ("flat on the leading wheel", "leading (flat)") => 0.01, // the wheel with the defect
        ("flat on the leading wheel", "trailing") => 0.03,       // loaded through the rail only
        ("weld under both wheels", _) => 0.01,                   // each wheel as it passes the weld
        other => panic!("unexpected row {other:?}"),
    };
    let mut rows = Vec::new();
    for r in &got {
        let row = r.to_markdown();
        println!("{row}");
        let tol = tolerance(&r.case, &r.wheel);
        assert!(
            r.relative_error().abs() < tol,
            "{row}: beyond {} %",
            100.0 * tol
        );
        rows.push(row);
    }
    let doc = read("docs/accuracy.md");
    for row in &rows {
        assert!(
            doc.contains(row.as_str()),
            "docs/accuracy.md lacks the run's row\n{row}"
        );
    }
    // The whole section, as `wheelrail validate --out` writes it.
    assert!(
        doc.contains(&wheelrail::accuracy::vehicle::to_markdown(&got, weld)),
        "docs/accuracy.md's section \"Two wheels and a bogie\" is not the one `wheelrail validate` writes"
    );
}

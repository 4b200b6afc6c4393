#![cfg(not(target_arch = "wasm32"))]
//! The accuracy table of `docs/accuracy.md`, re-run: the fast model on every
//! track path against the FE moving-wheel reference on pieringer2008 at 36,
//! 100 and 180 km/h, with the tolerances each path reaches asserted, and the
//! committed table checked against the run (figures, not times).
//! Takes ~40 s (12 FE runs, two at a time).

use wheelrail::fixtures::{shipped_set, weld_profile};
use wheelrail::reference::validate::{NamedProfile, ValidationProblem, track_paths, validate};

const PEAK: &str = "peak force (kN)";
const LOSS: &str = "contact-loss length (mm)";
const LOWEST: &str = "lowest force (kN)";
const FLUCT: &str = "force fluctuation max − min (kN)";
const RANGE: &str = "rail displacement range (mm)";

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
    ValidationProblem::pieringer2008(set.track_fit(), track_paths(), Some(weld)).expect("problem")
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

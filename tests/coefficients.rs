#![cfg(not(target_arch = "wasm32"))]
//! The shipped coefficient sets (`data/fits/*.json`): they regenerate from
//! the code, they meet the fit goals, and `wheelrail fit` refuses bad input.

use std::process::Command;
use wheelrail::C64;
use wheelrail::coefficients::{
    COEFFICIENT_SCHEMA_VERSION, CoefficientError, CoefficientSet, generate,
};
use wheelrail::fixtures::shipped_set;
use wheelrail::track::Track;
use wheelrail::track::receptance::{ReceptanceProblem, linspace, periodic};

const SHIPPED: &[&str] = &[
    "correa2012-table1",
    "correa2012-table1-rfp-ga",
    "correa2012-table1-canonical",
    "pieringer2008",
    "pieringer2008-rfp-ga",
];

fn db(a: C64, b: C64) -> f64 {
    20.0 * (a.norm() / b.norm()).log10()
}

/// Regenerating each shipped set with the options stored in it gives the same
/// model: frequency responses within 1e-6 relative at every section, 1 Hz to
/// 2.5 kHz. Not byte for byte: the fit may differ in the last bits across
/// platforms, and poles may come out in another order.
#[test]
fn shipped_sets_regenerate_from_the_code() {
    for name in SHIPPED {
        let set = shipped_set(name);
        assert_eq!(
            set.track,
            Track::standard(&set.track.id).expect("standard track"),
            "{name}: track drifted"
        );
        let again = generate(&set.track, &set.options).expect("regenerate");
        assert_eq!(again.order, set.order, "{name}");
        // Positions to the last bits (linspace may round differently
        // between builds).
        assert_eq!(again.sections_x_m.len(), set.sections_x_m.len(), "{name}");
        for (a, b) in again.sections_x_m.iter().zip(&set.sections_x_m) {
            assert!((a - b).abs() < 1e-12, "{name}: section {a} vs {b}");
        }
        let mut worst = 0.0f64;
        for j in 0..set.sections_x_m.len() {
            for f in linspace(1.0, 2500.0, 300) {
                let (a, b) = (
                    set.eval(j, f).expect("eval"),
                    again.eval(j, f).expect("eval"),
                );
                worst = worst.max((a - b).norm() / b.norm());
            }
        }
        assert!(
            worst < 1e-6,
            "{name}: shipped vs regenerated differ by {worst:e}; run scripts/fits.sh"
        );
    }
}

/// The fit goals on both standard tracks, both methods, every section:
/// every pole strictly stable, static value within 0.5 %, magnitude error
/// within 1 dB from 100 Hz to 2.5 kHz, and the pinned–pinned peak or
/// anti-resonance present in the fit wherever the receptance has it.
#[test]
fn shipped_sets_meet_the_fit_goals() {
    for name in SHIPPED {
        let set = shipped_set(name);
        let l = set.track.sleeper_spacing_m;
        let freqs = linspace(100.0, 2500.0, 481);
        let exact = periodic(&ReceptanceProblem {
            track: set.track.clone(),
            positions_m: set.sections_x_m.clone(),
            freq_hz: freqs.clone(),
        })
        .expect("receptance");
        let mut worst_db = 0.0f64;
        for (j, &x) in set.sections_x_m.iter().enumerate() {
            let e = &set.errors[j];
            let st = e.static_fit.as_ref().expect("static line fitted");
            assert!(
                st.error_pct.abs() < 0.5,
                "{name} x={x}: static error {} %",
                st.error_pct
            );
            let fit: Vec<C64> = freqs
                .iter()
                .map(|&f| set.eval(j, f).expect("eval"))
                .collect();
            for (k, g) in fit.iter().enumerate() {
                worst_db = worst_db.max(db(*g, exact.alpha[j][k]).abs());
            }
            // Pinned–pinned: a local extremum of |α| within 800–1300 Hz whose
            // prominence is > 3 dB must be matched by one in the fit within 30 Hz.
            for (want_max, what) in [(true, "peak"), (false, "anti-resonance")] {
                let mags: Vec<f64> = exact.alpha[j].iter().map(|a| a.norm()).collect();
                let fm: Vec<f64> = fit.iter().map(|a| a.norm()).collect();
                if let Some(fe) = extremum(&freqs, &mags, want_max) {
                    let ff = extremum(&freqs, &fm, want_max);
                    assert!(
                        ff.is_some_and(|ff| (ff - fe).abs() <= 30.0),
                        "{name} x={x} ({:.2} L): receptance {what} at {fe} Hz, fit {ff:?}",
                        x / l
                    );
                }
            }
        }
        // Goal 1 dB; the set for the paper's canonical path is capped at the
        // highest order its canonical form holds in double precision (12 on
        // correa2012-table1), which costs it 0.3 dB: 1.3 dB there.
        let goal_db = if name.ends_with("-canonical") {
            1.3
        } else {
            1.0
        };
        assert!(
            worst_db < goal_db,
            "{name}: worst magnitude error {worst_db:.3} dB in 100–2500 Hz (goal {goal_db})"
        );
        println!(
            "{name}: order {}, worst |dB| 100–2500 Hz {worst_db:.3}",
            set.order
        );
    }
}

/// A local extremum with > 3 dB prominence inside 800–1300 Hz, if any.
fn extremum(f: &[f64], m: &[f64], want_max: bool) -> Option<f64> {
    let sign = if want_max { 1.0 } else { -1.0 };
    let mut best: Option<(f64, f64)> = None;
    for k in 1..f.len() - 1 {
        if !(800.0..=1300.0).contains(&f[k]) {
            continue;
        }
        let v = sign * m[k].ln();
        if v > sign * m[k - 1].ln() && v >= sign * m[k + 1].ln() {
            // Prominence against the band edges of ±150 Hz.
            let lo = f.partition_point(|&x| x < f[k] - 150.0);
            let hi = f.partition_point(|&x| x <= f[k] + 150.0).min(f.len() - 1);
            let edge = (sign * m[lo].ln()).max(sign * m[hi].ln());
            let prom_db = 20.0 / std::f64::consts::LN_10 * (v - edge);
            if prom_db > 3.0 && best.is_none_or(|(_, b)| v > b) {
                best = Some((f[k], v));
            }
        }
    }
    best.map(|(fk, _)| fk)
}

/// Files of another schema version, or with an unstable pole, are refused.
#[test]
fn bad_sets_are_refused() {
    let set = shipped_set("pieringer2008");
    let text = set.to_json();
    let other = text.replacen(
        &format!("\"schema_version\": {COEFFICIENT_SCHEMA_VERSION}"),
        "\"schema_version\": 99",
        1,
    );
    assert!(matches!(
        CoefficientSet::from_json(&other),
        Err(CoefficientError::SchemaVersion { found: 99, .. })
    ));
    let mut unstable = set.clone();
    if let wheelrail::fit::BayModel::SharedPoles(m) = &mut unstable.model {
        m.real_poles.push(10.0);
        for s in &mut m.sections {
            s.real.push(0.0);
        }
    }
    let e = CoefficientSet::from_json(&unstable.to_json()).unwrap_err();
    assert!(
        e.to_string().contains("stable") || e.to_string().contains("pole"),
        "{e}"
    );
    assert!(CoefficientSet::from_json("{").is_err());
}

/// `wheelrail fit` on a track file with bad data exits 2 with a message
/// naming the field, and writes nothing.
#[test]
fn cli_fit_refuses_bad_tracks_and_writes_nothing() {
    let dir = std::env::temp_dir().join(format!("wheelrail-fit-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("tmp dir");
    let base = Track::standard("pieringer2008").expect("track");
    let mut neg = base.clone();
    neg.pad.stiffness_n_per_m = -1.0;
    let mut nan = base.clone();
    nan.sleeper_mass_kg = f64::NAN;
    let cases: Vec<(String, Vec<&str>, &str)> = vec![
        (
            serde_json::to_string(&neg).expect("json"),
            vec![],
            "pad.stiffness_n_per_m",
        ),
        // JSON has no NaN: serde writes null, which the parser refuses.
        (
            serde_json::to_string(&nan).expect("json"),
            vec![],
            "sleeper_mass_kg",
        ),
        (
            serde_json::to_string(&base).expect("json"),
            vec!["--fmax", "50"],
            "fmax_hz",
        ),
        (
            serde_json::to_string(&base).expect("json"),
            vec!["--sections", "1"],
            "sections",
        ),
    ];
    for (i, (text, extra, needle)) in cases.into_iter().enumerate() {
        let track = dir.join(format!("track-{i}.json"));
        std::fs::write(&track, text).expect("write");
        let out = dir.join(format!("fit-{i}.json"));
        let mut args = vec![
            "fit",
            "--track",
            track.to_str().expect("utf8"),
            "--out",
            out.to_str().expect("utf8"),
        ];
        args.extend(extra);
        let o = Command::new(env!("CARGO_BIN_EXE_wheelrail"))
            .args(&args)
            .output()
            .expect("runs");
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
        assert!(!out.exists(), "{args:?}: wrote {}", out.display());
        assert!(!out.with_extension("json.tmp").exists());
    }
}

/// The automatic order does not stop on a plateau far from its target: a
/// track with a stiff 120 kN/mm pad is fitted by vector fitting to 10.5 dB
/// at orders 2–6 and 0.57 dB at order 14; the search must go on and reach
/// the 0.75 dB target from 100 Hz up (on the fitted lines, every section).
#[test]
fn automatic_order_passes_a_plateau_far_from_the_target() {
    /// The default target of `OrderSelection::Auto` on the fitted lines.
    const TARGET_DB: f64 = 0.75;
    let mut track = Track::standard("correa2012-table1").expect("track");
    track.pad.stiffness_n_per_m = 120e6;
    let set = generate(&track, &Default::default()).expect("fit");
    let worst = set
        .errors
        .iter()
        .flat_map(|e| e.bands.iter())
        .filter(|b| b.f_lo_hz >= 100.0)
        .filter_map(|b| b.stats.as_ref().map(|s| s.mag_max_db))
        .fold(0.0, f64::max);
    println!(
        "stiff pad: order {}, worst {worst:.3} dB from 100 Hz",
        set.order
    );
    assert!(set.order >= 8, "order {}", set.order);
    assert!(
        worst <= TARGET_DB,
        "worst {worst} dB at order {}",
        set.order
    );
}

#![cfg(not(target_arch = "wasm32"))]
//! What left the wasm binding for the core, tested natively: the profile
//! view (the profile as the wheel sees it), the contact filters as a run
//! applies them, the fit view's data and the fit summary.

use approx::assert_relative_eq;
use std::f64::consts::PI;
use wheelrail::irregularity::{ContactFilter, Irregularity, MeasuredProfile, Placement, Weld};
use wheelrail::scenario::view::{FitView, ProfileView};
use wheelrail::scenario::{Calculator, Scenario, WeldInput};
use wheelrail::track::fe::{FeOptions, fe_receptance};
use wheelrail::track::receptance::ReceptanceProblem;

/// A raised-cosine dip of depth d and length λ in the middle of 1 m, 1 mm.
fn cosine_dip(d: f64, lambda: f64) -> MeasuredProfile {
    let x: Vec<f64> = (0..=1000).map(f64::from).collect();
    let r = x
        .iter()
        .map(|&x| {
            let u = x - (500.0 - 0.5 * lambda);
            if (0.0..=lambda).contains(&u) {
                0.5 * d * (1.0 - (2.0 * PI * u / lambda).cos())
            } else {
                0.0
            }
        })
        .collect();
    MeasuredProfile::new(x, r).unwrap()
}

#[test]
fn the_profile_view_shows_the_closed_form_moving_average() {
    // The moving average over L of r = d/2·(1 − cos 2πu/λ) at the dip's
    // centre: d/2·(1 + sinc(πL/λ)), sinc(z) = sin z / z (for L < λ).
    let (d, lambda, l) = (0.2, 200.0, 25.0);
    let view = ProfileView::new(
        &cosine_dip(d, lambda),
        ContactFilter::MovingAverage { length_mm: l },
    )
    .unwrap();
    let z = PI * l / lambda;
    let want = 0.5 * d * (1.0 + z.sin() / z);
    let got = view
        .filtered_r_mm
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max);
    // The average is exact for the piecewise-linear interpolant of the 1 mm
    // samples, which lies below the cosine by the chord error, on average
    // h²/12·|r''| = (1 mm)²/12 · d/2·(2π/λ)² = 8.2e-6 mm near the bottom
    // (measured 8.0e-6); bound 1.2e-5 mm.
    assert_relative_eq!(got, want, epsilon = 1.2e-5);
    assert!(got < want, "the interpolant lies inside the concave bottom");
    // The deepest point is at the dip's centre, x = 500 mm.
    assert_relative_eq!(view.deepest_x_mm, 500.0, epsilon = 0.5);
    // The raw samples are kept as entered.
    assert_eq!(view.r_mm.len(), 1001);
    assert!(view.filter_label.contains("25 mm filter"));
}

#[test]
fn the_rolling_circle_is_applied_as_a_run_applies_it() {
    // A weld with the rolling-circle filter equals a weld of the
    // rolling-circle path (of the chord-removed samples) with no filter.
    let p = cosine_dip(0.3, 30.0);
    let place = Placement::new(0.6, 0.0, 3, 0.5).unwrap();
    let a = Irregularity::Weld(Weld {
        filter: ContactFilter::RollingCircle { radius_mm: 460.0 },
        ..Weld::new(p.clone(), place)
    })
    .prepare()
    .unwrap();
    let path = wheelrail::irregularity::rolling_circle(&p.chord_removed(), 460.0).unwrap();
    let b = Irregularity::Weld(Weld {
        filter: ContactFilter::None,
        ..Weld::new(path, place)
    })
    .prepare()
    .unwrap();
    for k in 0..2000 {
        let x = 1.5 + k as f64 * 5e-4;
        assert_eq!(a.r_m(x), b.r_m(x), "x = {x} m");
    }
    // A 30 mm dip 0.3 mm deep is sharper than the wheel: its bottom's radius
    // of curvature, (λ/2π)²·2/d = 152 mm, is below R = 460 mm, so the wheel
    // rests on the flanks and sinks less than the depth.
    let deepest = (0..2000)
        .map(|k| a.r_m(1.5 + k as f64 * 5e-4))
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(deepest < 0.3e-3 && deepest > 0.0, "{deepest} m");
}

#[test]
fn a_zero_length_moving_average_is_no_filter() {
    let p = cosine_dip(0.1, 200.0);
    let run = |filter| {
        let s = Scenario {
            weld: Some(WeldInput::inline(&p)),
            contact_filter: filter,
            ..Scenario::default()
        };
        Calculator::new(wheelrail::fixtures::shipped_set("correa2012-table1"))
            .run(&s)
            .unwrap()
            .summary
    };
    assert_eq!(
        run(ContactFilter::MovingAverage { length_mm: 0.0 }),
        run(ContactFilter::None)
    );
}

#[test]
fn the_fit_view_shows_the_exact_receptance_and_the_fit() {
    let set = wheelrail::fixtures::shipped_set("pieringer2008");
    let view = FitView::of(&set).unwrap();
    assert_eq!(view.lines.len(), 4);
    assert_eq!(view.sections.len(), 2);
    // The exact curves against the independent FE track below 600 Hz
    // (agreement ≤ 3.1e-4 there, tests/track_receptance.rs; bound 1e-3).
    let picks: Vec<usize> = (0..view.freq_hz.len())
        .filter(|&i| view.freq_hz[i] < 600.0)
        .step_by(12)
        .collect();
    let fe = fe_receptance(
        &ReceptanceProblem {
            track: set.track.clone(),
            positions_m: vec![0.0, 0.5 * set.track.sleeper_spacing_m],
            freq_hz: picks.iter().map(|&i| view.freq_hz[i]).collect(),
        },
        FeOptions::default(),
    )
    .unwrap();
    for (k, line) in view.lines.iter().filter(|l| !l.dashed).enumerate() {
        for (n, &i) in picks.iter().enumerate() {
            assert_relative_eq!(
                line.magnitude_m_per_n[i],
                fe.alpha[k][n].norm(),
                max_relative = 1e-3
            );
        }
    }
    // The fit curves are the set's model.
    let last = set.sections_x_m.len() - 1;
    for (line, j) in view.lines.iter().filter(|l| l.dashed).zip([0, last]) {
        for (i, &f) in view.freq_hz.iter().enumerate().step_by(20) {
            assert_eq!(line.magnitude_m_per_n[i], set.eval(j, f).unwrap().norm());
        }
    }
    // The stored errors are shown: the shipped set's RMS magnitude error is
    // a few hundredths of a dB (README, coefficient sets).
    for s in &view.sections {
        let db = s.magnitude_rms_db.unwrap();
        assert!((0.0..0.2).contains(&db), "{db} dB");
    }
}

#[test]
fn the_fit_summary_is_the_worst_over_the_sections() {
    let set = wheelrail::fixtures::shipped_set("correa2012-table1");
    let s = set.summary();
    assert_eq!((s.order, s.sections), (set.order, set.sections_x_m.len()));
    assert_eq!(s.frequency_lines, set.frequency_lines);
    // The shipped set's table in the README: worst 0.71 dB from 100 Hz up
    // (its > 1.5 kHz band) and 2.23 dB below 100 Hz (the hysteretic phase
    // no real rational function follows), on the fitted lines.
    assert!(
        (s.worst_mag_max_db_above_100_hz - 0.71).abs() < 0.01,
        "{s:?}"
    );
    assert!(
        (s.worst_mag_max_db_below_100_hz - 2.23).abs() < 0.01,
        "{s:?}"
    );
    // It is the maximum: no section exceeds it, one reaches it.
    let per_section: Vec<f64> = set
        .errors
        .iter()
        .map(|e| {
            e.bands
                .iter()
                .filter(|b| b.f_lo_hz >= 100.0)
                .filter_map(|b| b.stats.as_ref().map(|st| st.mag_max_db))
                .fold(0.0, f64::max)
        })
        .collect();
    assert!(
        per_section
            .iter()
            .all(|&v| v <= s.worst_mag_max_db_above_100_hz)
    );
    assert!(per_section.contains(&s.worst_mag_max_db_above_100_hz));
}

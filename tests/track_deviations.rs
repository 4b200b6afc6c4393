#![cfg(not(target_arch = "wasm32"))]
//! Local track deviations (a voided sleeper and friends): the deviations
//! file, the receptance of the non-periodic track by the truncated
//! superposition and by the FE track (cross-checked, and both reducing to
//! the periodic track when every factor is 1), how far a voided sleeper's
//! influence reaches, and the FE reference over a voided sleeper.

use crate::track_common;

use track_common::{FE_HIGH_TOL, FE_LOW_TOL, fe_band_errors, problem, rel};
use wheelrail::fixtures::{pieringer_flat, pieringer_run};
use wheelrail::reference::{
    ReferenceOptions, harmonic_receptance_local, simulate_reference, simulate_reference_local,
};
use wheelrail::track::deviations::{
    DeviationError, Deviations, SupportDeviation, VOIDED_BALLAST_FACTOR,
};
use wheelrail::track::fe::{FeOptions, fe_local_receptance, fe_receptance};
use wheelrail::track::receptance::{
    SupportTruncation, linspace, logspace, periodic, periodic_local, static_compliance_local,
    truncated, truncated_local,
};
use wheelrail::track::{CausalOptions, SupportOverrides, Track};

fn pieringer() -> Track {
    Track::standard("pieringer2008").expect("track")
}

/// A voided sleeper at sleeper index k.
fn voided_at(track: &Track, k: i64) -> SupportOverrides {
    Deviations {
        schema_version: 1,
        supports: vec![SupportDeviation::voided(0)],
    }
    .supports_at(track, k, -10..=10)
    .expect("voided")
}

/// Every factor given, all 1: the deviations file that changes nothing.
fn all_ones() -> Deviations {
    Deviations {
        schema_version: 1,
        supports: (-2..=2)
            .map(|r| SupportDeviation {
                relative_sleeper: r,
                pad_stiffness_factor: Some(1.0),
                pad_damping_factor: Some(1.0),
                ballast_stiffness_factor: Some(1.0),
                ballast_damping_factor: Some(1.0),
                sleeper_mass_factor: Some(1.0),
                ..SupportDeviation::default()
            })
            .collect(),
    }
}

/// (a) Every factor 1 is the periodic track: both methods reproduce their
/// periodic results. The factors multiply the nominal values by exactly
/// 1.0, so the all-ones file gives the same numbers bit for bit as no file;
/// the FE track with no override is the periodic FE mesh, bit for bit; and
/// the truncated sum on the track's sleepers equals the periodic truncated
/// sum up to the order of summation (stated tolerance 1e-12, round-off of
/// a ~100-term complex sum).
#[test]
fn all_factors_one_recover_the_periodic_track() {
    let t = pieringer();
    let l = t.sleeper_spacing_m;
    let ones = all_ones().supports_at(&t, 0, -2..=2).expect("ones");
    assert!(!ones.is_empty());
    let freqs = logspace(5.0, 2500.0, 12);
    // FE: positions in bay 0, the default mesh.
    let p = problem(&t, vec![0.0, 0.25 * l, 0.5 * l], freqs.clone());
    let fe_periodic = fe_receptance(&p, FeOptions::default()).expect("fe");
    let fe_none =
        fe_local_receptance(&p, &SupportOverrides::none(), FeOptions::default()).expect("fe none");
    let fe_ones = fe_local_receptance(&p, &ones, FeOptions::default()).expect("fe ones");
    assert_eq!(fe_none.alpha, fe_periodic.alpha);
    assert_eq!(fe_ones.alpha, fe_periodic.alpha);
    // Truncated: one position at a time (the periodic sum centres its
    // supports on each position's nearest sleeper), N = 40.
    for x in [0.0, 0.25 * l, -0.3 * l] {
        let p = problem(&t, vec![x], freqs.clone());
        let n = SupportTruncation::Fixed(40);
        let periodic = truncated(&p, n).expect("truncated");
        let none = truncated_local(&p, &SupportOverrides::none(), n).expect("local");
        let with_ones = truncated_local(&p, &ones, n).expect("ones");
        assert_eq!(with_ones.alpha, none.alpha);
        for (a, b) in none.alpha[0].iter().zip(&periodic.alpha[0]) {
            assert!(rel(*a, *b) < 1e-12, "x = {x}: {a} vs {b}");
        }
    }
}

/// (b) Truncated superposition vs FE on pieringer2008 with one voided
/// sleeper at sleeper 0, 1 or 3, the response over sleeper 0 and at the
/// midspan of bay 0. The tolerances are those of the periodic cross-check
/// (`analytic_agrees_with_fe_track` in tests/track_receptance.rs): 1 % in
/// magnitude below 600 Hz, 4 % to 3 kHz (the FE's shear-dominated elements
/// converge as h²). The truncated sum uses N chosen by convergence (1e-6).
#[test]
fn truncated_agrees_with_fe_on_a_voided_sleeper() {
    let t = pieringer();
    let l = t.sleeper_spacing_m;
    let freqs = logspace(5.0, 3000.0, 24);
    let p = problem(&t, vec![0.0, 0.5 * l], freqs.clone());
    for k in [0, 1, 3] {
        let dev = voided_at(&t, k);
        let a = truncated_local(&p, &dev, SupportTruncation::default()).expect("truncated");
        let fe = fe_local_receptance(&p, &dev, FeOptions::default()).expect("fe");
        let (low, high) = fe_band_errors(&a, &fe);
        println!("voided sleeper {k}: truncated vs FE below 600 Hz {low:.2e}, above {high:.2e}");
        assert!(low < FE_LOW_TOL, "voided {k}: {low:e} below 600 Hz");
        assert!(high < FE_HIGH_TOL, "voided {k}: {high:e} above 600 Hz");
    }
}

/// A voided sleeper (ballast × 0.1) lets the rail over it sink more: the
/// quasi-static (0.01 Hz, within 1e-4 of static, tests/track_receptance.rs)
/// point receptance over it rises, in both models alike.
#[test]
fn voided_sleeper_raises_the_static_receptance() {
    let t = pieringer();
    let p = problem(&t, vec![0.0], vec![0.01]);
    let dev = voided_at(&t, 0);
    let n = SupportTruncation::default();
    let nominal = truncated_local(&p, &SupportOverrides::none(), n).expect("nominal");
    let voided = truncated_local(&p, &dev, n).expect("voided");
    let fe = fe_local_receptance(&p, &dev, FeOptions::default()).expect("fe");
    let (a0, a1) = (nominal.alpha[0][0], voided.alpha[0][0]);
    let rise = a1.norm() / a0.norm() - 1.0;
    println!(
        "static receptance over the sleeper: nominal {:.4} mm/MN, voided {:.4} mm/MN (+{:.1} %)",
        a0.norm() * 1e9,
        a1.norm() * 1e9,
        100.0 * rise
    );
    // Two methods, static Timoshenko beam exact in both: round-off.
    assert!(rel(fe.alpha[0][0], a1) < 1e-6);
    // The sleeper's support falls from K_s to about a tenth, carried by its
    // neighbours through the rail: a rise of tens of per cent, less than
    // the 10× of a lone support.
    assert!(rise > 0.2 && rise < 1.5, "rise {rise}");
}

/// (c) How far a voided sleeper (at sleeper 0) changes the receptance: the
/// largest relative change of the point receptance over 5–2500 Hz (the fit
/// band, 100 lines) at sections x = kL + s, s = 0 … L/2 (5 sections), for
/// bays k = 0 … 6, against the same truncated sum (N = 40 beyond the
/// outermost section) without the void. N is the smallest k from which on
/// every section is within 1 %.
#[test]
fn voided_sleeper_influence_reaches_n_bays() {
    let t = pieringer();
    let l = t.sleeper_spacing_m;
    let freqs = linspace(5.0, 2500.0, 100);
    let dev = voided_at(&t, 0);
    let n = SupportTruncation::Fixed(40);
    let mut worst = Vec::new();
    for k in 0..=6 {
        let xs: Vec<f64> = (0..5).map(|i| (k as f64 + 0.125 * i as f64) * l).collect();
        let p = problem(&t, xs, freqs.clone());
        let a = truncated_local(&p, &dev, n).expect("voided");
        let b = truncated_local(&p, &SupportOverrides::none(), n).expect("nominal");
        let w = a
            .alpha
            .iter()
            .zip(&b.alpha)
            .flat_map(|(ra, rb)| ra.iter().zip(rb).map(|(x, y)| rel(*x, *y)))
            .fold(0.0, f64::max);
        worst.push(w);
    }
    println!("largest change by bay from the void: {worst:?}");
    let big_n = worst
        .iter()
        .enumerate()
        .rev()
        .take_while(|(_, w)| **w < 0.01)
        .last()
        .map(|(k, _)| k);
    println!("N = {big_n:?}");
    // Over the void the change is large (tens of per cent).
    assert!(worst[0] > 0.1, "{worst:?}");
    assert_eq!(big_n, Some(EXPECTED_N), "{worst:?}");
}

/// The N measured by `voided_sleeper_influence_reaches_n_bays`, so that a
/// change in the model shows up.
const EXPECTED_N: usize = 4;

/// (d) The file: the example parses; unknown fields, another schema
/// version, bad values (negative, NaN, zero stiffness), a factor with an
/// absolute value, a duplicate sleeper and a sleeper outside the caller's
/// range are refused, each naming the field.
#[test]
fn deviations_file_is_checked() {
    let t = pieringer();
    let ok = Deviations::from_json(
        r#"{"schema_version": 1, "supports": [{"relative_sleeper": 0, "ballast_stiffness_factor": 0.1, "ballast_damping_factor": 0.1}]}"#,
    )
    .expect("example");
    let s = ok.supports_at(&t, 5, -3..=3).expect("resolved");
    assert_eq!(s.at(5).ballast.stiffness, 0.1);
    assert_eq!(s.at(5).ballast.damping, 0.1);
    assert_eq!(s.at(5).pad.stiffness, 1.0);
    assert_eq!(s.at(4).ballast.stiffness, 1.0);
    // The preset is the same support.
    let preset = Deviations::from_json(
        r#"{"schema_version": 1, "supports": [{"relative_sleeper": 0, "preset": "voided"}]}"#,
    )
    .expect("preset");
    assert_eq!(preset.supports_at(&t, 5, -3..=3).expect("preset"), s);
    assert_eq!(VOIDED_BALLAST_FACTOR, 0.1);
    // Absolute values become factors on the nominal ones: 60 kN/mm on a
    // 120 kN/mm pad, 330 kN·s/m on 165 kN·s/m ballast damping, 250 kg on 125.
    let abs = Deviations::from_json(
        r#"{"schema_version": 1, "supports": [{"relative_sleeper": -1, "pad_stiffness_kn_per_mm": 60, "ballast_damping_kn_s_per_m": 330, "sleeper_mass_kg": 250}]}"#,
    )
    .expect("absolute")
    .supports_at(&t, 0, -3..=3)
    .expect("absolute");
    let a = abs.at(-1);
    assert!((a.pad.stiffness - 0.5).abs() < 1e-15);
    assert!((a.ballast.damping - 2.0).abs() < 1e-15);
    assert!((a.sleeper_mass - 2.0).abs() < 1e-15);

    let parse_err = |text: &str| Deviations::from_json(text).unwrap_err();
    assert!(matches!(
        parse_err(r#"{"schema_version": 2, "supports": []}"#),
        DeviationError::SchemaVersion { found: 2, .. }
    ));
    let e = parse_err(
        r#"{"schema_version": 1, "supports": [{"relative_sleeper": 0, "ballast_factor": 0.1}]}"#,
    );
    assert!(
        matches!(e, DeviationError::Parse(_)) && e.to_string().contains("ballast_factor"),
        "{e}"
    );

    let resolve = |d: SupportDeviation| {
        Deviations {
            schema_version: 1,
            supports: vec![SupportDeviation::voided(-1), d],
        }
        .supports_at(&t, 0, -3..=3)
        .unwrap_err()
    };
    let base = SupportDeviation {
        relative_sleeper: 1,
        ..SupportDeviation::default()
    };
    let e = resolve(SupportDeviation {
        ballast_stiffness_factor: Some(-0.1),
        ..base.clone()
    });
    assert_eq!(e.field(), "supports[1].ballast_stiffness_factor", "{e}");
    assert!(e.to_string().contains("-0.1"), "{e}");
    let e = resolve(SupportDeviation {
        pad_damping_kn_s_per_m: Some(f64::NAN),
        ..base.clone()
    });
    assert_eq!(e.field(), "supports[1].pad_damping_kn_s_per_m", "{e}");
    assert!(e.to_string().contains("kN·s/m"), "{e}");
    let e = resolve(SupportDeviation {
        pad_stiffness_kn_per_mm: Some(0.0),
        ..base.clone()
    });
    assert_eq!(e.field(), "supports[1].pad_stiffness_kn_per_mm", "{e}");
    assert!(e.to_string().contains("0 kN/mm"), "{e}");
    let e = resolve(SupportDeviation {
        sleeper_mass_factor: Some(2.0),
        sleeper_mass_kg: Some(250.0),
        ..base.clone()
    });
    assert!(matches!(e, DeviationError::Both { .. }), "{e}");
    assert_eq!(e.field(), "supports[1].sleeper_mass_factor");
    let e = resolve(SupportDeviation {
        preset: Some(wheelrail::track::deviations::Preset::Voided),
        ballast_damping_factor: Some(0.5),
        ..base.clone()
    });
    assert_eq!(e.field(), "supports[1].ballast_damping_factor", "{e}");
    let e = resolve(SupportDeviation {
        relative_sleeper: -1,
        ..base.clone()
    });
    assert!(
        matches!(e, DeviationError::Duplicate { first: 0, .. }),
        "{e}"
    );
    assert_eq!(e.field(), "supports[1].relative_sleeper");
    let e = resolve(SupportDeviation {
        relative_sleeper: 4,
        ..base.clone()
    });
    assert!(
        matches!(
            e,
            DeviationError::SleeperOutOfRange {
                sleeper: 4,
                min: -3,
                max: 3,
                ..
            }
        ),
        "{e}"
    );
    assert_eq!(e.field(), "supports[1].relative_sleeper");
    // Zero damping is allowed (a factor 0), zero stiffness is not.
    let zero_c = Deviations {
        schema_version: 1,
        supports: vec![SupportDeviation {
            pad_damping_factor: Some(0.0),
            ..base
        }],
    };
    assert!(zero_c.supports_at(&t, 0, -3..=3).is_ok());
}

/// The FE reference over a voided sleeper: the paper's flat (0.9 × 100 mm,
/// pieringer2008, 100 km/h) centred over sleeper 2 of a three-bay run, with
/// that sleeper voided (ballast × 0.1) and nominal. The softer support under
/// the impact raises the peak force (the issue expects about +15 %); the
/// band asserted, +5 … +40 %, allows for the reference's own figures. The
/// rail sinks more under the static load over the void. All factors 1
/// reproduce the periodic run bit for bit.
#[test]
fn reference_flat_over_a_voided_sleeper() {
    let t = pieringer();
    let l = t.sleeper_spacing_m;
    // Trimmed for time: three bays (the peak comes within half a bay of the
    // flat), 20 bays of margin. Checked against four bays and the default
    // 40 bays of margin: the same peaks, 197.1 → 227.0 kN (+15.1 %), and
    // maximum rail displacements, 1.408 → 1.810 mm (+28.5 %).
    let run = pieringer_run(100.0 / 3.6, 3.0 * l, pieringer_flat(2.0 * l));
    let opts = ReferenceOptions {
        margin_bays: 20,
        ..ReferenceOptions::default()
    };
    let started = std::time::Instant::now();
    let nominal = simulate_reference(&t, &run, &opts).expect("nominal");
    let voided =
        simulate_reference_local(&t, &voided_at(&t, 2), &run, &opts, &mut |_| {}).expect("voided");
    let (n, v) = (&nominal.summary, &voided.summary);
    let peak = v.max_force_n / n.max_force_n - 1.0;
    let disp = v.max_rail_displacement_m / n.max_rail_displacement_m - 1.0;
    println!(
        "flat at 100 km/h: peak {:.1} → {:.1} kN ({:+.1} %), max rail displacement {:.3} → {:.3} mm ({:+.1} %), static rail displacement {:.3} → {:.3} mm; two runs in {:.1} s",
        n.max_force_n / 1e3,
        v.max_force_n / 1e3,
        100.0 * peak,
        n.max_rail_displacement_m * 1e3,
        v.max_rail_displacement_m * 1e3,
        100.0 * disp,
        n.static_rail_displacement_m * 1e3,
        v.static_rail_displacement_m * 1e3,
        started.elapsed().as_secs_f64()
    );
    // All factors 1 (on sleepers 0 … 4): the periodic run bit for bit, checked
    // on a short run (one bay, 10 bays of margin) to keep the test short.
    let short = pieringer_run(100.0 / 3.6, l, pieringer_flat(0.5 * l));
    let short_opts = ReferenceOptions {
        margin_bays: 10,
        ..opts
    };
    let ones = all_ones().supports_at(&t, 2, -2..=2).expect("ones");
    let periodic = simulate_reference(&t, &short, &short_opts).expect("periodic");
    let same = simulate_reference_local(&t, &ones, &short, &short_opts, &mut |_| {}).expect("ones");
    assert_eq!(same.series.force_n, periodic.series.force_n);
    assert_eq!(same.series.rail_m, periodic.series.rail_m);
    assert!(peak > 0.05 && peak < 0.40, "peak change {peak}");
    assert!(disp > 0.0, "rail displacement change {disp}");
}

/// The FE reference's time-domain matrices of deviated supports (K, C, M
/// and the generalized Maxwell histories, scaled per support) against the
/// frequency-domain FE track with the same supports: a harmonic force over
/// a voided sleeper whose pad also has half its stiffness and twice its
/// damping, on the causal (generalized Maxwell) equivalent of the Table 1
/// track, where the stiffness and damping factors act on different terms.
/// 1 % in magnitude and 0.02 rad in phase, as the periodic check
/// `harmonic_force_gives_the_receptance` (tests/reference.rs): Newmark's
/// period error, the mesh and the residual transient.
#[test]
fn reference_matrices_take_the_deviated_supports() {
    let base = Track::standard("correa2012-table1").expect("track");
    let t = base
        .causal_equivalent(&CausalOptions::default())
        .expect("causal")
        .track;
    let dev = Deviations {
        schema_version: 1,
        supports: vec![SupportDeviation {
            pad_stiffness_factor: Some(0.5),
            pad_damping_factor: Some(2.0),
            ..SupportDeviation::voided(0)
        }],
    }
    .supports_at(&t, 0, -1..=1)
    .expect("deviation");
    // Trimmed for time (15 bays of margin, 0.12 s of forcing); checked
    // against 30 bays and 0.25 s as in tests/reference.rs: errors 8.7e-6 at
    // 100 Hz and 1.5e-4 at 400 Hz there.
    let opts = ReferenceOptions {
        margin_bays: 15,
        ..ReferenceOptions::default()
    };
    for f in [100.0, 400.0] {
        let cycles = (0.12 * f) as usize; // 0.12 s of forcing
        let got =
            harmonic_receptance_local(&t, &dev, 0.0, f, (cycles / 5, cycles, cycles / 5), &opts)
                .expect("harmonic");
        let want =
            fe_local_receptance(&problem(&t, vec![0.0], vec![f]), &dev, FeOptions::default())
                .expect("fe")
                .alpha[0][0];
        let nominal = fe_local_receptance(
            &problem(&t, vec![0.0], vec![f]),
            &SupportOverrides::none(),
            FeOptions::default(),
        )
        .expect("fe")
        .alpha[0][0];
        let e = (got.norm() / want.norm() - 1.0).abs();
        println!(
            "f = {f} Hz: |α| time domain {:.4e}, frequency domain {:.4e} ({e:.2e}); nominal {:.4e}",
            got.norm(),
            want.norm(),
            nominal.norm()
        );
        // The deviation matters here (so the check can fail): > 5 %.
        assert!(rel(want, nominal) > 0.05);
        assert!(e < 0.01, "f = {f}: {got} vs {want}");
        assert!(
            (got.arg() - want.arg()).abs() < 0.02,
            "phase {got} vs {want}"
        );
    }
}

/// The closed-form periodic track with the deviating supports added as
/// point springs (periodic_local, the stretch fit's receptance) against
/// the truncated superposition (an independent sum over finitely many
/// supports, N per frequency until the outermost reactions are 1e-6 of the
/// largest). Measured 8e-13 on every case: the sum's tail barely reaches
/// the point receptance; tolerance 1e-9, far above that round-off and far
/// below any physical effect (a voided sleeper changes the receptance by
/// per cent to hundreds of per cent). Without overrides it is
/// the periodic closed form, exactly; at 0.01 Hz it meets the static
/// superposition with the same local supports to 1e-3 (the quasi-static
/// line is within 1e-4 of static on the periodic track).
#[test]
fn closed_form_with_local_supports_matches_the_truncated_sum() {
    let t = pieringer();
    let l = t.sleeper_spacing_m;
    let xs = vec![-0.3 * l, 0.0, 0.25 * l, 0.5 * l, 1.7 * l, 3.0 * l];
    let freqs = logspace(5.0, 2500.0, 25);
    let p = problem(&t, xs.clone(), freqs.clone());
    for k in [0, 1, -2] {
        let dev = voided_at(&t, k);
        let exact = periodic_local(&p, &dev).expect("closed form");
        let sum = truncated_local(&p, &dev, SupportTruncation::default()).expect("truncated");
        let mut worst = 0.0f64;
        for (a, b) in exact.alpha.iter().zip(&sum.alpha) {
            for (x, y) in a.iter().zip(b) {
                worst = worst.max(rel(*x, *y));
            }
        }
        println!("voided sleeper {k}: closed form vs truncated sum {worst:.2e}");
        assert!(worst < 1e-9, "voided {k}: {worst:e}");
        let q = problem(&t, xs.clone(), vec![0.01]);
        let quasi = periodic_local(&q, &dev).expect("quasi-static");
        for (i, &x) in xs.iter().enumerate() {
            let st = static_compliance_local(&t, &dev, x, 40).expect("static");
            let e = rel(quasi.alpha[i][0], st);
            assert!(
                e < 1e-3,
                "voided {k}, x = {x}: quasi-static vs static {e:e}"
            );
        }
    }
    let none = periodic_local(&p, &SupportOverrides::none()).expect("none");
    let reduced: Vec<f64> = xs.iter().map(|x| x.rem_euclid(l)).collect();
    let per = periodic(&problem(&t, reduced, freqs)).expect("periodic");
    assert_eq!(none.alpha, per.alpha);
}

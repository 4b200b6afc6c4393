#![cfg(not(target_arch = "wasm32"))]
//! Receptance of the discretely supported Timoshenko rail: limits, passivity,
//! the analytic model against the finite-element track, and the pinned–pinned
//! resonance of the paper's Table 1 track.

use crate::track_common;

use proptest::prelude::*;
use track_common::{FE_HIGH_TOL, FE_LOW_TOL, fe_band_errors, problem, rel};
use wheelrail::track::fe::{FeOptions, fe_receptance, fe_static_compliance};
use wheelrail::track::receptance::{
    SupportSum, SupportTruncation, analytic, continuous_foundation, linspace, logspace, periodic,
    static_compliance, truncated,
};
use wheelrail::track::{SpringDamping, Track, TrackError};

fn standard(id: &str) -> Track {
    Track::standard(id).expect("standard track parses")
}

/// Low-frequency limit: α(x, f → 0) tends to the static compliance of the same
/// model solved statically (static beam kernel + equilibrium), and to the FE
/// track's static solution.
#[test]
fn low_frequency_tends_to_static_compliance() {
    for id in ["correa2012-table1", "pieringer2008"] {
        let t = standard(id);
        let l = t.sleeper_spacing_m;
        for x in [0.0, 0.25 * l, 0.5 * l] {
            let stat = static_compliance(&t, x, 40).expect("static");
            let fe_stat = fe_static_compliance(&t, x, FeOptions::default()).expect("fe static");
            // Two static methods (kernel superposition, FE): both exact for the
            // static Timoshenko beam, so they agree to round-off.
            assert!(
                rel(fe_stat, stat) < 1e-8,
                "{id} x={x}: FE static {fe_stat} vs {stat}"
            );
            let r = periodic(&problem(&t, vec![x], vec![0.01, 0.001])).expect("periodic");
            let (d2, d3) = (rel(r.alpha[0][0], stat), rel(r.alpha[0][1], stat));
            // Inertia terms vanish as f², viscous damping terms as f (ωc/k ≈
            // 7e-5 at 0.01 Hz for the Pieringer ballast): the gap closes at
            // least linearly in f, to below 1e-5 at 1 mHz.
            assert!(
                d2 < 1e-4 && d3 < 1e-5,
                "{id} x={x}: {d2:e} at 0.01 Hz, {d3:e} at 1 mHz"
            );
            assert!(
                d3 < 0.2 * d2 || d3 < 1e-7,
                "{id} x={x}: not converging, {d2:e} → {d3:e}"
            );
        }
    }
}

/// Very short spacing with the supports smeared (stiffness and mass per length
/// kept) approaches the closed-form beam on a continuous two-layer foundation.
/// The discreteness error falls as L²: measured 1.9e-2 at L/4, 1.2e-3 at L/16,
/// 7e-5 at L/64 for the Table 1 track, 5–3000 Hz.
#[test]
fn short_spacing_approaches_continuous_foundation() {
    let base = standard("correa2012-table1");
    let freqs = logspace(5.0, 3000.0, 40);
    let mut worst_by_div = Vec::new();
    for div in [4.0, 16.0, 64.0] {
        let mut t = base.clone();
        t.sleeper_spacing_m /= div;
        t.pad.stiffness_n_per_m /= div;
        t.ballast.stiffness_n_per_m /= div;
        t.sleeper_mass_kg /= div;
        let l = t.sleeper_spacing_m;
        let r = periodic(&problem(&t, vec![0.0, 0.5 * l], freqs.clone())).expect("periodic");
        let mut worst = 0.0f64;
        for (j, &f) in freqs.iter().enumerate() {
            let c = continuous_foundation(&t, f).expect("continuous");
            for row in &r.alpha {
                worst = worst.max(rel(row[j], c));
            }
        }
        worst_by_div.push(worst);
    }
    // L/64 (9.4 mm spacing): within 2e-4 of the continuous closed form.
    assert!(worst_by_div[2] < 2e-4, "worst errors {worst_by_div:?}");
    // Second-order convergence in L: each 4× shorter spacing gains ≥ 8×.
    assert!(worst_by_div[0] / worst_by_div[1] > 8.0, "{worst_by_div:?}");
    assert!(worst_by_div[1] / worst_by_div[2] > 8.0, "{worst_by_div:?}");
}

/// The infinite support sum in closed form equals the explicit sum over N
/// supports with N chosen by convergence (|w_±N| ≤ 1e-6 max|w|), and a fixed
/// N converges to it as N grows: the result is insensitive to N.
#[test]
fn support_sum_converges_in_n() {
    for id in ["correa2012-table1", "pieringer2008"] {
        let t = standard(id);
        let l = t.sleeper_spacing_m;
        let freqs = logspace(5.0, 3000.0, 16);
        let p = problem(&t, vec![0.0, 0.3 * l, 0.5 * l], freqs.clone());
        let inf = periodic(&p).expect("periodic");
        let auto = truncated(&p, SupportTruncation::default()).expect("truncated");
        let mut worst = 0.0f64;
        for i in 0..3 {
            for j in 0..freqs.len() {
                worst = worst.max(rel(auto.alpha[i][j], inf.alpha[i][j]));
            }
        }
        // Neglected reactions are 1e-6 of the largest and act through a
        // decaying Green's function: measured ≤ 3e-13.
        assert!(worst < 1e-9, "{id}: auto-N vs infinite sum {worst:e}");
        let n_max = auto.supports_each_side.iter().flatten().max().copied();
        assert!(n_max.is_some_and(|n| n > 50), "{id}: N used {n_max:?}");
        // Fixed N: the error at the pinned–pinned band shrinks as N grows.
        let pp = problem(&t, vec![0.5 * l], vec![1050.0, 1100.0]);
        let inf_pp = periodic(&pp).expect("periodic");
        let err = |n| {
            let r = truncated(&pp, SupportTruncation::Fixed(n)).expect("fixed");
            (0..2)
                .map(|j| rel(r.alpha[0][j], inf_pp.alpha[0][j]))
                .fold(0.0, f64::max)
        };
        let (e10, e40, e160) = (err(10), err(40), err(160));
        assert!(
            e40 < e10 && e160 < e40 && e160 < 1e-4,
            "{id}: {e10:e} {e40:e} {e160:e}"
        );
    }
}

/// Passivity (e^{iωt}, displacement along the force): Im α ≤ 0 everywhere,
/// in both models.
#[test]
fn receptance_is_passive() {
    for id in ["correa2012-table1", "pieringer2008"] {
        let t = standard(id);
        let l = t.sleeper_spacing_m;
        let positions: Vec<f64> = (0..9).map(|i| i as f64 * l / 16.0).collect();
        let p = problem(&t, positions, logspace(1.0, 5000.0, 300));
        for r in [
            periodic(&p).expect("analytic"),
            fe_receptance(
                &p,
                FeOptions {
                    bays_each_side: 30,
                    elements_per_bay: 12,
                },
            )
            .expect("fe"),
        ] {
            for (i, row) in r.alpha.iter().enumerate() {
                for (j, a) in row.iter().enumerate() {
                    // Round-off allowance: 1e-12 of |α|.
                    assert!(
                        a.im <= 1e-12 * a.norm(),
                        "{id} x={} f={}: α={a}",
                        r.positions_m[i],
                        r.freq_hz[j]
                    );
                }
            }
        }
    }
}

/// The analytic model against the FE track at x = 0 (over a sleeper) and
/// x = L/2 (midspan): within 1 % in magnitude below 600 Hz, and within a few
/// per cent to 3 kHz. Measured with the default mesh (60 bays each side, 24
/// elements per bay): ≤ 4e-4 below 600 Hz; ≤ 3 % to 3 kHz, the largest at the
/// over-sleeper anti-resonance and near 3 kHz where the shear-dominated
/// elements converge as h².
#[test]
fn analytic_agrees_with_fe_track() {
    for id in ["correa2012-table1", "pieringer2008"] {
        let t = standard(id);
        let l = t.sleeper_spacing_m;
        let freqs = logspace(5.0, 3000.0, 120);
        let p = problem(&t, vec![0.0, 0.5 * l], freqs.clone());
        let a = analytic(&p, SupportSum::Infinite).expect("analytic");
        let fe = fe_receptance(&p, FeOptions::default()).expect("fe");
        let (low, high) = fe_band_errors(&a, &fe);
        println!("{id}: max magnitude error below 600 Hz {low:.2e}, 600–3000 Hz {high:.2e}");
        assert!(low < FE_LOW_TOL, "{id}: {low:e} below 600 Hz");
        assert!(high < FE_HIGH_TOL, "{id}: {high:e} above 600 Hz");
    }
}

/// The FE track is long enough: doubling the bays changes the centre
/// receptance by less than 1e-3 over the band.
#[test]
fn fe_track_insensitive_to_its_length() {
    let t = standard("pieringer2008");
    let l = t.sleeper_spacing_m;
    let p = problem(&t, vec![0.0, 0.5 * l], logspace(20.0, 3000.0, 40));
    let base = FeOptions {
        bays_each_side: 60,
        elements_per_bay: 12,
    };
    let long = FeOptions {
        bays_each_side: 120,
        ..base
    };
    let a = fe_receptance(&p, base).expect("fe");
    let b = fe_receptance(&p, long).expect("fe long");
    for i in 0..2 {
        for j in 0..p.freq_hz.len() {
            let d = rel(a.alpha[i][j], b.alpha[i][j]);
            assert!(d < 1e-3, "f = {} Hz: {d:e}", p.freq_hz[j]);
        }
    }
}

/// Table 1 track: the midspan receptance peaks, and the over-sleeper one
/// dips, at the pinned–pinned frequency near 1.1 kHz (the paper: about
/// 1080 Hz). Found: midspan peak 1067 Hz, over-sleeper anti-resonance 1107 Hz.
#[test]
fn pinned_pinned_near_1100_hz() {
    let t = standard("correa2012-table1");
    let l = t.sleeper_spacing_m;
    let f = linspace(800.0, 1400.0, 601);
    let r = periodic(&problem(&t, vec![0.0, 0.5 * l], f.clone())).expect("periodic");
    let argmin =
        (0..f.len()).min_by(|&a, &b| r.alpha[0][a].norm().total_cmp(&r.alpha[0][b].norm()));
    let argmax =
        (0..f.len()).max_by(|&a, &b| r.alpha[1][a].norm().total_cmp(&r.alpha[1][b].norm()));
    let (f_anti, f_peak) = (f[argmin.expect("min")], f[argmax.expect("max")]);
    println!("over-sleeper anti-resonance {f_anti} Hz, midspan peak {f_peak} Hz");
    // Within 5 % of the paper's 1080 Hz: its receptance model is a different
    // (full-section) one.
    for v in [f_anti, f_peak] {
        assert!((v - 1080.0).abs() < 0.05 * 1080.0, "{v} Hz");
    }
    // A real peak and a real dip: midspan well above over-sleeper there.
    let i = argmax.expect("max");
    assert!(r.alpha[1][i].norm() > 3.0 * r.alpha[0][i].norm());
    // The exact values found, so a change in the model shows up here.
    assert!((f_peak - 1067.0).abs() <= 2.0 && (f_anti - 1107.0).abs() <= 2.0);
}

/// Bad input gives a typed error naming the field.
#[test]
fn bad_input_is_a_clear_error() {
    let t = standard("correa2012-table1");
    let mut neg = t.clone();
    neg.pad.stiffness_n_per_m = -1.0;
    let e = periodic(&problem(&neg, vec![0.0], vec![100.0])).unwrap_err();
    assert!(e.to_string().contains("pad.stiffness_n_per_m"), "{e}");
    let mut zero = t.clone();
    zero.sleeper_spacing_m = 0.0;
    let e = fe_receptance(
        &problem(&zero, vec![0.0], vec![100.0]),
        FeOptions::default(),
    )
    .unwrap_err();
    assert!(matches!(e, TrackError::NotPositive { ref field, .. } if field == "sleeper_spacing_m"));
    let e = periodic(&problem(&t, vec![0.0], vec![100.0, 0.0])).unwrap_err();
    assert!(e.to_string().contains("freq_hz[1]"), "{e}");
    let e = periodic(&problem(&t, vec![f64::NAN], vec![100.0])).unwrap_err();
    assert!(e.to_string().contains("positions_m[0]"), "{e}");
    let mut nan = t.clone();
    nan.ballast.damping = SpringDamping::LossFactor(f64::NAN);
    let e = periodic(&problem(&nan, vec![0.0], vec![100.0])).unwrap_err();
    assert!(e.to_string().contains("ballast.damping.loss_factor"), "{e}");
    let e = periodic(&problem(&t, vec![0.0], vec![])).unwrap_err();
    assert!(matches!(e, TrackError::Empty { .. }));
    assert!(matches!(
        Track::from_json("{\"schema_version\": 7}"),
        Err(TrackError::SchemaVersion { found: 7, .. })
    ));
    assert!(matches!(
        Track::standard("nope"),
        Err(TrackError::UnknownTrack { .. })
    ));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    /// Any valid track is passive in the analytic model, and the result is
    /// finite.
    #[test]
    fn random_tracks_are_passive(
        kp in 2e7f64..2e9, kb in 1e7f64..5e8, ms in 50.0f64..300.0, l in 0.4f64..0.8,
        eta_p in 0.0f64..1.0, c_b in 0.0f64..3e5, eta_r in 0.0f64..0.1, x in 0.0f64..1.0,
        f in 1.0f64..5000.0,
    ) {
        let mut t = standard("correa2012-table1");
        t.pad.stiffness_n_per_m = kp;
        t.pad.damping = SpringDamping::LossFactor(eta_p);
        t.ballast.stiffness_n_per_m = kb;
        t.ballast.damping = SpringDamping::ViscousNSPerM(c_b);
        t.sleeper_mass_kg = ms;
        t.sleeper_spacing_m = l;
        t.rail.damping = wheelrail::track::RailDamping::LossFactor(eta_r);
        let r = periodic(&problem(&t, vec![x * l], vec![f])).expect("valid track");
        let a = r.alpha[0][0];
        prop_assert!(a.is_finite());
        prop_assert!(a.im <= 1e-9 * a.norm(), "α = {}", a);
    }
}

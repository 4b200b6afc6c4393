//! Shared helpers of the `simulate_*` integration tests. The reference
//! cases (the fit of the paper's track built on the fly, the paper's runs,
//! the track paths) come from `wheelrail::fixtures`, which the benchmarks
//! share; here are what only the tests use: the fit cached per test binary,
//! a synthetic one-mode track, and signal analysis.
#![allow(dead_code, unused_imports)] // not every test binary uses every helper

use std::f64::consts::PI;
use std::sync::OnceLock;
use wheelrail::fit::{BayModel, PoleResidueModel, SectionResidues};
pub use wheelrail::fixtures::{BAY_M, FORMS, paper_flat, paper_run, weld_profile};
use wheelrail::simulate::moving::{MovingTrack, Run, SimResult, TrackFit, TrackForm};

/// Relative round-off of the frozen track ODE against its fit: ~1e-14 for
/// the modal forms, but the canonical form of the order-14 fit, whose
/// c coefficients span ~20 orders of magnitude, reproduces its fit only to
/// 2.4e-6 (static value; 7e-7 between the same x one bay apart).
pub fn round_off(form: &TrackForm) -> f64 {
    match form {
        TrackForm::Canonical { .. } => 1e-5,
        _ => 1e-9,
    }
}

/// [`wheelrail::fixtures::table1_fit`], computed once per test binary.
pub fn table1_fit() -> &'static TrackFit {
    static FIT: OnceLock<TrackFit> = OnceLock::new();
    FIT.get_or_init(wheelrail::fixtures::table1_fit)
}

/// A one-mode track G(s) = 1/(m s² + c s + k) as a fit model with one
/// section (position independent), pole pair σ ± iω_d, residue
/// −i/(2 m ω_d) on the upper pole.
pub fn one_mode_fit(m: f64, c: f64, k: f64) -> TrackFit {
    let sigma = -c / (2.0 * m);
    let wd = (k / m - sigma * sigma).sqrt();
    let model = PoleResidueModel {
        real_poles: vec![],
        pair_poles: vec![[sigma, wd]],
        sections: vec![SectionResidues {
            real: vec![],
            pairs: vec![[0.0, -1.0 / (2.0 * m * wd)]],
            direct: 0.0,
        }],
    };
    TrackFit {
        bay_m: BAY_M,
        sections_m: vec![0.0],
        model: BayModel::SharedPoles(model),
    }
}

/// Runs `run` on `fit` in every form of [`FORMS`].
pub fn run_all_forms(fit: &TrackFit, run: &Run) -> Vec<(&'static str, SimResult)> {
    FORMS
        .iter()
        .map(|(name, form)| {
            let track = MovingTrack::new(fit, *form).expect("moving track");
            (*name, track.simulate(run).expect("simulation"))
        })
        .collect()
}

/// Largest force in the samples with x in [a, b), N.
pub fn max_force_between(res: &SimResult, a: f64, b: f64) -> f64 {
    res.series
        .x_m
        .iter()
        .zip(&res.series.force_n)
        .filter(|(x, _)| **x >= a && **x < b)
        .map(|(_, f)| *f)
        .fold(0.0, f64::max)
}

/// Peak force after each re-contact, up to the next loss (or the end), N.
pub fn peaks_after_losses(res: &SimResult) -> Vec<f64> {
    let losses = &res.summary.contact_losses;
    losses
        .iter()
        .enumerate()
        .filter_map(|(i, l)| {
            let end = l.end_x_m?;
            let next = losses
                .get(i + 1)
                .map(|n| n.start_x_m)
                .unwrap_or(f64::INFINITY);
            Some(max_force_between(res, end, next))
        })
        .collect()
}

/// Frequency (Hz) of the largest Hann-windowed DFT magnitude of `v`
/// (sampled every `dt` s, mean removed), scanned on [f_lo, f_hi] in steps
/// of `df`.
pub fn dominant_frequency_hz(v: &[f64], dt: f64, f_lo: f64, f_hi: f64, df: f64) -> f64 {
    let n = v.len();
    let mean = v.iter().sum::<f64>() / n as f64;
    let w: Vec<f64> = (0..n)
        .map(|i| 0.5 - 0.5 * (2.0 * PI * i as f64 / (n - 1) as f64).cos())
        .collect();
    let mut best = (f_lo, 0.0);
    let mut f = f_lo;
    while f <= f_hi {
        let (mut re, mut im) = (0.0, 0.0);
        for (i, (&x, &wi)) in v.iter().zip(&w).enumerate() {
            let ph = 2.0 * PI * f * i as f64 * dt;
            re += wi * (x - mean) * ph.cos();
            im -= wi * (x - mean) * ph.sin();
        }
        let mag = re.hypot(im);
        if mag > best.1 {
            best = (f, mag);
        }
        f += df;
    }
    best.0
}

/// Least-squares fit v(t) ≈ C + A cos(Ωt) + B sin(Ωt); returns the complex
/// amplitude A − iB (so v = C + Re[(A − iB) e^{iΩt}]) as (re, im) and C.
pub fn harmonic_fit(t: &[f64], v: &[f64], omega: f64) -> ((f64, f64), f64) {
    let mut m = [[0.0f64; 3]; 3];
    let mut rhs = [0.0f64; 3];
    for (&ti, &vi) in t.iter().zip(v) {
        let basis = [1.0, (omega * ti).cos(), (omega * ti).sin()];
        for i in 0..3 {
            rhs[i] += basis[i] * vi;
            for j in 0..3 {
                m[i][j] += basis[i] * basis[j];
            }
        }
    }
    let sol = solve3(m, rhs);
    ((sol[1], -sol[2]), sol[0])
}

fn solve3(mut m: [[f64; 3]; 3], mut r: [f64; 3]) -> [f64; 3] {
    for c in 0..3 {
        let p = (c..3)
            .max_by(|&a, &b| m[a][c].abs().total_cmp(&m[b][c].abs()))
            .unwrap_or(c);
        m.swap(c, p);
        r.swap(c, p);
        let pivot = m[c];
        for row in c + 1..3 {
            let f = m[row][c] / pivot[c];
            for (a, p) in m[row].iter_mut().zip(pivot).skip(c) {
                *a -= f * p;
            }
            r[row] -= f * r[c];
        }
    }
    let mut x = [0.0; 3];
    for c in (0..3).rev() {
        let mut s = r[c];
        for k in c + 1..3 {
            s -= m[c][k] * x[k];
        }
        x[c] = s / m[c][c];
    }
    x
}

/// Relative difference |a − b| / |b|.
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

//! Which side should the position-dependent residues sit on? An oracle
//! where the answer is known: a reciprocal track of two true modes with
//! mode shapes φ_k(x) periodic over the bay. Its exact moving-load model is
//!
//! q̈_k + 2ζ_kω_k q̇_k + ω_k² q_k = φ_k(x(t)) f / m_k,   y = Σ φ_k(x(t)) q_k,
//!
//! and its point receptance α(x, s) = Σ φ_k(x)² / (m_k (s² + 2ζ_kω_k s + ω_k²))
//! has common poles and residues r_k(x) = −i φ_k(x)² / (2 m_k ω_dk). The
//! wheel and contact are the crate's (Eqs. 6–7); the oracle is integrated
//! with the crate's Dopri5 at a tight tolerance.
//!
//! Result: the symmetric split (√r on both sides) reproduces the oracle to
//! the interpolation error; the input- and output-side placements do not.

use crate::simulate_common;
use simulate_common::*;
use std::f64::consts::PI;
use wheelrail::contact::Contact;
use wheelrail::fit::{BayModel, PoleResidueModel, ResidueSide, SectionResidues};
use wheelrail::irregularity::Irregularity;
use wheelrail::simulate::integrate::{Method, OdeSystem, SolverOptions, solve};
use wheelrail::simulate::moving::{Interpolation, MovingTrack, TrackFit, TrackForm, Vehicle};

/// Mode k: (modal mass kg, natural frequency Hz, damping ratio, a_k, b_k)
/// with φ_k(x) = a_k + b_k cos(2πx/L): stiffest over the sleeper for mode 1;
/// mode 2 changes sign along the bay.
const MODES: [(f64, f64, f64, f64, f64); 2] = [
    (300.0, 100.0, 0.2, 1.0, 0.1),
    (80.0, 450.0, 0.05, 0.2, -0.3),
];

fn phi(k: usize, x: f64) -> f64 {
    let (_, _, _, a, b) = MODES[k];
    a + b * (2.0 * PI * x / BAY_M).cos()
}

/// The modal track's receptances as a common-pole fit at `sections` positions
/// over the half bay.
fn modal_fit(sections: usize) -> TrackFit {
    let xs: Vec<f64> = (0..sections)
        .map(|i| 0.5 * BAY_M * i as f64 / (sections - 1) as f64)
        .collect();
    let pair_poles = MODES
        .iter()
        .map(|&(_, f, z, _, _)| {
            let w = 2.0 * PI * f;
            [-z * w, w * (1.0 - z * z).sqrt()]
        })
        .collect::<Vec<_>>();
    let secs = xs
        .iter()
        .map(|&x| SectionResidues {
            real: vec![],
            pairs: (0..2)
                .map(|k| {
                    [
                        0.0,
                        -phi(k, x).powi(2) / (2.0 * MODES[k].0 * pair_poles[k][1]),
                    ]
                })
                .collect(),
            direct: 0.0,
        })
        .collect();
    TrackFit {
        bay_m: BAY_M,
        sections_m: xs,
        model: BayModel::SharedPoles(PoleResidueModel {
            real_poles: vec![],
            pair_poles,
            sections: secs,
        }),
    }
}

/// The exact moving modal system with the wheel: [q1, q̇1, q2, q̇2, x_w, v_w].
struct Oracle {
    v: f64,
    contact: Contact,
    load_n: f64,
    mass_kg: f64,
}

impl Oracle {
    fn rail(&self, t: f64, s: &[f64]) -> f64 {
        let x = self.v * t;
        phi(0, x) * s[0] + phi(1, x) * s[2]
    }
    fn force(&self, t: f64, s: &[f64]) -> f64 {
        self.contact.force_n(s[4] - self.rail(t, s))
    }
}

impl OdeSystem for Oracle {
    fn dim(&self) -> usize {
        6
    }
    fn rhs(&mut self, t: f64, s: &[f64], ds: &mut [f64]) {
        let x = self.v * t;
        let f = self.force(t, s);
        for k in 0..2 {
            let (m, fr, z, _, _) = MODES[k];
            let w = 2.0 * PI * fr;
            ds[2 * k] = s[2 * k + 1];
            ds[2 * k + 1] = -2.0 * z * w * s[2 * k + 1] - w * w * s[2 * k] + phi(k, x) * f / m;
        }
        ds[4] = s[5];
        ds[5] = (self.load_n - f) / self.mass_kg;
    }
    fn event_count(&self) -> usize {
        1
    }
    fn events(&mut self, t: f64, s: &[f64], g: &mut [f64]) {
        g[0] = s[4] - self.rail(t, s);
    }
}

#[test]
fn symmetric_split_is_exact_for_a_modal_track_input_and_output_sides_are_not() {
    let vehicle = Vehicle::paper();
    let w = vehicle.wheel_load_n;
    let delta0 = vehicle.contact.static_compression_m(w).unwrap();
    // 40 m/s: sleeper passing at 67 Hz, below mode 1 (100 Hz) — a strong
    // parametric excitation. 8 bays, the first 2 discarded (run-in).
    let speed = 40.0;
    let run = paper_run(speed, 8.0 * BAY_M, Irregularity::None);
    // Oracle from the same static equilibrium at x = 0.
    let mut oracle = Oracle {
        v: speed,
        contact: vehicle.contact,
        load_n: w,
        mass_kg: vehicle.unsprung_mass_kg,
    };
    let q: Vec<f64> = (0..2)
        .map(|k| {
            let (m, f, _, _, _) = MODES[k];
            phi(k, 0.0) * w / (m * (2.0 * PI * f).powi(2))
        })
        .collect();
    let y0 = phi(0, 0.0) * q[0] + phi(1, 0.0) * q[1];
    let s0 = [q[0], 0.0, q[1], 0.0, y0 + delta0, 0.0];
    let dt_out = run.output_step_m / speed;
    let t_end = run.length_m / speed;
    let sol = solve(
        &mut oracle,
        0.0,
        &s0,
        t_end,
        Method::Dopri5 {
            rtol: 1e-11,
            atol: 1e-15,
            h_max: None,
        },
        SolverOptions::default(),
        dt_out,
    )
    .expect("oracle");
    let f_oracle: Vec<f64> = (0..sol.t.len())
        .map(|k| oracle.force(sol.t[k], sol.state(k)))
        .collect();
    let steady: Vec<usize> = (0..sol.t.len())
        .filter(|&k| sol.t[k] * speed >= 2.0 * BAY_M)
        .collect();
    let (lo, hi) = steady.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &k| {
        (lo.min(f_oracle[k]), hi.max(f_oracle[k]))
    });
    let swing = hi - lo;
    println!("oracle: force {:.2}–{:.2} kN", lo * 1e-3, hi * 1e-3);
    // 33 sections over the half bay: the spline error of φ is negligible
    // (≈ 1e-7 of φ), so what remains is the placement.
    let fit = modal_fit(33);
    let mut errors = Vec::new();
    for (name, form) in [
        (
            "symmetric split",
            TrackForm::CommonPoleSymmetric {
                interpolation: Interpolation::CubicSpline,
            },
        ),
        (
            "input side",
            TrackForm::CommonPole {
                side: ResidueSide::Input,
                interpolation: Interpolation::CubicSpline,
            },
        ),
        (
            "output side",
            TrackForm::CommonPole {
                side: ResidueSide::Output,
                interpolation: Interpolation::CubicSpline,
            },
        ),
        ("paper canonical (linear)", TrackForm::PAPER),
    ] {
        let res = MovingTrack::new(&fit, form)
            .expect("track")
            .simulate(&run)
            .expect("run");
        assert_eq!(res.series.len(), sol.t.len());
        let err = steady
            .iter()
            .map(|&k| (res.series.force_n[k] - f_oracle[k]).abs())
            .fold(0.0, f64::max);
        println!(
            "{name}: max |f − f_oracle| {:.1} N = {:.2e} of the oracle's force swing {:.1} kN",
            err,
            err / swing,
            swing * 1e-3
        );
        errors.push(err / swing);
    }
    // The split reproduces the oracle to 1e-3 of the swing (measured
    // ~1e-5: default tolerance and the spline); input and output sides are
    // at least 10× worse (measured: several %).
    assert!(errors[0] < 1e-3, "split {}", errors[0]);
    assert!(errors[1] > 10.0 * errors[0] && errors[2] > 10.0 * errors[0]);
}

//! Shared helpers of the `fit_*` integration tests: synthetic receptances
//! with known poles, and an independent lumped track model.
#![allow(dead_code)]

use std::f64::consts::PI;
use wheelrail::C64;
use wheelrail::fit::{FitProblem, PoleResidueModel, SectionResidues};

/// Frequency lines 0, Δf, …, f_max (n lines including 0 Hz).
pub fn lines(n: usize, f_max: f64) -> Vec<f64> {
    (0..n).map(|i| f_max * i as f64 / (n - 1) as f64).collect()
}

/// A known stable model with a realistic spread of poles: pairs at
/// 50 Hz … 2.9 kHz with damping ratios 30 % … 2 %, two real poles, and
/// `sections` different residue sets of receptance size (~1e-9 m/N) with
/// a positive static value, as a receptance has.
pub fn known_model(sections: usize) -> PoleResidueModel {
    let pairs_hz_zeta = [
        (50.0, 0.30),
        (180.0, 0.15),
        (420.0, 0.05),
        (1050.0, 0.02),
        (1600.0, 0.04),
        (2900.0, 0.08),
    ];
    let pair_poles: Vec<[f64; 2]> = pairs_hz_zeta
        .iter()
        .map(|&(f, z)| {
            let w = 2.0 * PI * f;
            [-z * w, w * (1.0 - z * z).sqrt()]
        })
        .collect();
    let real_poles = vec![-2.0 * PI * 300.0, -2.0 * PI * 2000.0];
    let secs = (0..sections)
        .map(|j| {
            let t = j as f64 / sections.max(1) as f64;
            SectionResidues {
                real: vec![2e-6 * (1.0 + t), -5e-7 * (1.0 + 2.0 * t)],
                pairs: pair_poles
                    .iter()
                    .enumerate()
                    .map(|(q, p)| {
                        // residue ~ α·ω scaled: size 1e-9 m/N × |p|.
                        let mag = 1e-9 * p[1] * (0.3 + 0.2 * ((q + j) % 3) as f64);
                        let ph = -1.2 + 0.4 * q as f64 + 0.7 * t;
                        [mag * ph.cos(), mag * ph.sin()]
                    })
                    .collect(),
                direct: 0.0,
            }
        })
        .collect();
    PoleResidueModel {
        real_poles,
        pair_poles,
        sections: secs,
    }
}

/// Samples a model on the lines (Hz) into a fit problem.
pub fn sample(model: &PoleResidueModel, freqs_hz: &[f64]) -> FitProblem {
    let responses = (0..model.n_sections())
        .map(|j| {
            freqs_hz
                .iter()
                .map(|f| model.eval(j, 2.0 * PI * f).unwrap())
                .collect()
        })
        .collect();
    FitProblem {
        freqs_hz: freqs_hz.to_vec(),
        responses,
        weights: None,
    }
}

/// Independent closed form of a lumped track: rail mass m_r on a pad
/// (stiffness k_p, loss factor η_p, viscous c_p) on a sleeper mass m_s on
/// ballast (k_b, η_b, c_b), plus a lightly damped "pinned–pinned" rail
/// mode (modal mass m_pp at f_pp, damping ratio ζ_pp) added in parallel with
/// participation `pp` (0 over a sleeper … 1 at midspan):
///
/// α = 1 / (k_p* − m_r ω² − k_p*² / (k_p* + k_b* − m_s ω²)) + pp / (m_pp (ω_pp² − ω² + 2iζω_ppω)),
/// k* = k(1 + iη) + iωc.
pub struct LumpedTrack {
    pub m_r: f64,
    pub k_p: f64,
    pub eta_p: f64,
    pub c_p: f64,
    pub m_s: f64,
    pub k_b: f64,
    pub eta_b: f64,
    pub c_b: f64,
    pub m_pp: f64,
    pub f_pp: f64,
    pub zeta_pp: f64,
}

impl LumpedTrack {
    /// Table-1-like values of the paper (pad 348.6 kN/mm, ballast 50 kN/mm,
    /// sleeper 324 kg), rail effective mass 60 kg, viscous damping only.
    pub fn viscous() -> Self {
        LumpedTrack {
            m_r: 60.0,
            k_p: 348.6e6,
            eta_p: 0.0,
            c_p: 4.0e4,
            m_s: 324.0 / 2.0,
            k_b: 50e6,
            eta_b: 0.0,
            c_b: 6.0e4,
            m_pp: 40.0,
            f_pp: 1080.0,
            zeta_pp: 0.02,
        }
    }

    /// The same with hysteretic pad damping (loss factor 0.29 as in
    /// Table 1) and a lightly hysteretic ballast (0.1) on top of its viscous
    /// damping: α(0) is then complex (phase ≈ −4°), so no real rational
    /// function matches it at 0 Hz. (Table 1's ballast loss factor of 1 in
    /// this single-support lumped model gives −40° at 10 Hz, far more than a
    /// real track, whose rail spreads the load over several sleepers.)
    pub fn hysteretic() -> Self {
        LumpedTrack {
            eta_p: 0.29,
            c_p: 1.0e4,
            eta_b: 0.1,
            ..Self::viscous()
        }
    }

    pub fn receptance(&self, f_hz: f64, pp: f64) -> C64 {
        let w = 2.0 * PI * f_hz;
        let i = C64::new(0.0, 1.0);
        let kp = C64::new(self.k_p, self.k_p * self.eta_p) + i * (w * self.c_p);
        let kb = C64::new(self.k_b, self.k_b * self.eta_b) + i * (w * self.c_b);
        let dyn_stiff = kp - self.m_r * w * w - kp * kp / (kp + kb - self.m_s * w * w);
        let wpp = 2.0 * PI * self.f_pp;
        let modal = C64::new(wpp * wpp - w * w, 2.0 * self.zeta_pp * wpp * w) * self.m_pp;
        dyn_stiff.inv() + modal.inv() * pp
    }

    /// A bay of `sections` responses, participation from −0.5 (an
    /// anti-resonance near f_pp, "over the sleeper") to 1 (a resonance,
    /// "midspan").
    pub fn problem(&self, freqs_hz: &[f64], sections: usize) -> FitProblem {
        let responses = (0..sections)
            .map(|j| {
                let pp = if sections > 1 {
                    -0.5 + 1.5 * j as f64 / (sections - 1) as f64
                } else {
                    0.5
                };
                freqs_hz.iter().map(|&f| self.receptance(f, pp)).collect()
            })
            .collect();
        FitProblem {
            freqs_hz: freqs_hz.to_vec(),
            responses,
            weights: None,
        }
    }
}

/// Worst relative difference between two complex vectors and its index.
pub fn worst_rel(a: &[C64], b: &[C64]) -> (f64, usize) {
    a.iter()
        .zip(b)
        .enumerate()
        .map(|(i, (x, y))| ((x - y).norm() / y.norm(), i))
        .fold((0.0, 0), |acc, v| if v.0 > acc.0 { v } else { acc })
}

/// 0 Hz plus `n − 1` log-spaced lines from `f_lo` to `f_max` (Hz): the low
/// band, where the sleeper-passing frequency lies, gets as many lines per
/// octave as the pinned–pinned band.
pub fn log_lines(n: usize, f_lo: f64, f_max: f64) -> Vec<f64> {
    let mut v = vec![0.0];
    v.extend((0..n - 1).map(|i| f_lo * (f_max / f_lo).powf(i as f64 / (n - 2) as f64)));
    v
}

/// Worst magnitude error (dB) over all bands of a report section.
pub fn worst_mag_db(s: &wheelrail::fit::SectionErrors) -> f64 {
    s.overall.as_ref().map(|o| o.mag_max_db).unwrap_or(0.0)
}

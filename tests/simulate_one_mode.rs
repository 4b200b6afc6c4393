//! A one-mode synthetic track against the closed-form linear response.
//!
//! Track: G(s) = 1/(m_t s² + c_t s + k_t), the same at every x. Wheel:
//! m_w ẍ_w + f = W. Contact linearised about δ0: f = W + k_H (δ − δ0),
//! k_H = (3/2) C_H^{2/3} W^{1/3}. For a harmonic irregularity
//! r = Re[R e^{iΩt}], Ω = 2πV/λ, the steady force is f = W + Re[F e^{iΩt}]
//! with
//!
//! F = −k_H R / (1 + k_H G(iΩ) − k_H / (m_w Ω²)),  Y = G F,  X = F / (m_w Ω²).

use crate::simulate_common;
use simulate_common::*;
use std::f64::consts::PI;
use wheelrail::C64;
use wheelrail::irregularity::{
    ContactFilter, Detrend, Irregularity, MeasuredProfile, Placement, Weld, WeldAnchor,
};
use wheelrail::simulate::moving::{MovingTrack, Run, Vehicle, default_method};

const M_T: f64 = 150.0; // kg
const K_T: f64 = 1.0e8; // N/m
const ZETA_T: f64 = 0.3;
/// Irregularity amplitude, m: small, so that the Hertz non-linearity is
/// negligible (|δ − δ0|/δ0 ≈ 1e-4, second-order terms ≈ 3e-5 relative).
const AMP_M: f64 = 1e-6;
/// Wavelength, m (the weld placement puts a crest-free zero at x = 1.2 m).
const WAVELENGTH_M: f64 = 0.1;
const RAMP_M: f64 = 0.3;
const PROFILE_M: f64 = 4.0;

/// r(u) = a·w(u)·sin(2πu/λ) for u in [0, 4 m], w a raised-cosine ramp
/// over the first 0.3 m, sampled every 0.05 mm (in mm, dip positive).
///
/// The grid must be fine: the wheel follows r closely (X − Y ≈ R), so the
/// force F = k_H (X − Y − R) amplifies a relative error of R by
/// |k_H R / F| ≈ 20 at 10 m/s. Linear interpolation on a grid Δx lowers the
/// fundamental by (kΔx)²/12: 2e-5 at 0.25 mm (seen as 2e-4 in F), 8e-7 at
/// 0.05 mm.
fn harmonic_irregularity() -> Irregularity {
    let step_mm = 0.05;
    let n = (PROFILE_M * 1e3 / step_mm) as usize;
    let x_mm: Vec<f64> = (0..=n).map(|i| i as f64 * step_mm).collect();
    let r_mm: Vec<f64> = x_mm
        .iter()
        .map(|&x| {
            let u = x * 1e-3;
            let w = if u < RAMP_M {
                0.5 - 0.5 * (PI * u / RAMP_M).cos()
            } else {
                1.0
            };
            AMP_M * 1e3 * w * (2.0 * PI * u / WAVELENGTH_M).sin()
        })
        .collect();
    let profile = MeasuredProfile::new(x_mm, r_mm).expect("profile");
    Irregularity::Weld(Weld {
        profile,
        detrend: Detrend::None,
        filter: ContactFilter::None,
        anchor: WeldAnchor::ProfileX { x_mm: 0.0 },
        // Profile x = 0 at 2 bays (1.2 m), the end of the run-in.
        placement: Placement::new(BAY_M, 0.0, 2, 0.0).expect("placement"),
        grid_step_mm: 0.05,
    })
}

#[test]
fn one_mode_track_matches_the_closed_form_linear_response() {
    let c_t = 2.0 * ZETA_T * (K_T * M_T).sqrt();
    let fit = one_mode_fit(M_T, c_t, K_T);
    let vehicle = Vehicle::paper();
    let w = vehicle.wheel_load_n;
    let k_h = vehicle.contact.static_stiffness_n_per_m(w).unwrap();
    for speed in [10.0, 20.0, 30.0] {
        let omega = 2.0 * PI * speed / WAVELENGTH_M;
        let s = C64::new(0.0, omega);
        let g = C64::new(1.0, 0.0) / (s * s * M_T + s * c_t + K_T);
        // r = a sin(Ω t − 2π·1.2/λ) = a sin(Ω t) (1.2/λ = 12 periods):
        // R = −i a.
        let r = C64::new(0.0, -AMP_M);
        let f = -r * k_h
            / (C64::new(1.0, 0.0) + g * k_h - k_h / (vehicle.unsprung_mass_kg * omega * omega));
        let y = g * f;
        let run = Run {
            vehicle,
            irregularity: harmonic_irregularity(),
            speed_m_per_s: speed,
            x_start_m: 0.0,
            length_m: 2.0 * BAY_M + PROFILE_M,
            output_step_m: WAVELENGTH_M / 40.0,
            method: default_method(),
            solver: Default::default(),
        };
        for (name, form) in FORMS {
            let res = MovingTrack::new(&fit, form)
                .expect("track")
                .simulate(&run)
                .expect("run");
            // Steady part: the last 2 m (20 wavelengths); the slowest
            // coupled mode decays in ≈ 0.02 s, i.e. well before (ramp ends
            // at 1.5 m, analysis starts at 3.2 m).
            let sel: Vec<usize> = (0..res.series.len())
                .filter(|&k| res.series.x_m[k] >= 3.2 - 1e-9 && res.series.x_m[k] < 5.2 - 1e-9)
                .collect();
            let t: Vec<f64> = sel.iter().map(|&k| res.series.t_s[k]).collect();
            let fs: Vec<f64> = sel.iter().map(|&k| res.series.force_n[k]).collect();
            let ys: Vec<f64> = sel.iter().map(|&k| res.series.rail_m[k]).collect();
            let ((fr, fi), f_mean) = harmonic_fit(&t, &fs, omega);
            let ((yr, yi), _) = harmonic_fit(&t, &ys, omega);
            let f_sim = C64::new(fr, fi);
            let y_sim = C64::new(yr, yi);
            println!(
                "{name} V={speed}: |F| sim {:.4} N closed {:.4} N (rel {:.2e}), phase diff {:.2e} rad; |Y| rel {:.2e}",
                f_sim.norm(),
                f.norm(),
                rel(f_sim.norm(), f.norm()),
                (f_sim / f).arg(),
                rel(y_sim.norm(), y.norm())
            );
            // Budget (measured worst: |F| 2e-4, arg F 1.3e-4 rad, |Y| 2e-5):
            // Hertz non-linearity ~3e-5 (2nd-order terms go to DC and 2Ω),
            // irregularity grid 8e-7 × 20 (see above), and the default
            // tolerance: state errors ~1e-11 m against a dynamic compression
            // of only 5e-8 m at 10 m/s, i.e. ~2e-4 in F. Allow 5e-4.
            assert!(rel(f_sim.norm(), f.norm()) < 5e-4, "{name} V={speed}: |F|");
            assert!(rel(y_sim.norm(), y.norm()) < 5e-4, "{name} V={speed}: |Y|");
            // Phase: the same budget, in radians.
            assert!((f_sim / f).arg().abs() < 5e-4, "{name} V={speed}: arg F");
            assert!((y_sim / y).arg().abs() < 5e-4, "{name} V={speed}: arg Y");
            // Mean force: W plus the second-order Hertz term, of order
            // k_H |Δ|²/(8 δ0) ≈ 0.01 N here; 1e-3 of W is generous.
            assert!(rel(f_mean, w) < 1e-3, "{name}: mean force {f_mean}");
        }
    }
}

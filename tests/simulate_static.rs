//! A standing wheel (V tiny) on a smooth track stays at the static
//! deflection of the fitted model: y = G(x, 0)·W and δ = δ0 = (W/C_H)^{2/3}.

use crate::simulate_common;
use simulate_common::*;
use wheelrail::irregularity::Irregularity;
use wheelrail::simulate::moving::{MovingTrack, Run, SimStatus, Vehicle, default_method};

/// A crawling wheel: 1 mm/s over 0.1 mm, i.e. 0.1 s of simulated time
/// (≫ the track's and the wheel's time constants, a few ms).
fn standing(x_start_m: f64) -> Run {
    Run {
        vehicle: Vehicle::paper(),
        irregularity: Irregularity::None,
        speed_m_per_s: 1e-3,
        x_start_m,
        length_m: 1e-4,
        output_step_m: 1e-5,
        method: default_method(),
        solver: Default::default(),
    }
}

#[test]
fn standing_wheel_stays_at_the_static_deflection_of_the_fit() {
    let fit = table1_fit();
    let w = Vehicle::paper().wheel_load_n;
    let delta0 = Vehicle::paper()
        .contact
        .static_compression_m(w)
        .expect("delta0");
    for (name, form) in FORMS {
        let track = MovingTrack::new(fit, form).expect("track");
        for (j, &x) in fit.sections_m.iter().enumerate() {
            // At a section the frozen model is that section's fit exactly.
            let g0 = fit.model.section_model(j).unwrap().static_value(0).unwrap();
            let res = track.simulate(&standing(x)).expect("run");
            assert_eq!(res.summary.status, SimStatus::Completed);
            // Start: the static state solve reproduces G(0)·W to the form's
            // round-off (see `round_off`).
            let y0 = res.summary.static_rail_displacement_m;
            assert!(
                rel(y0, g0 * w) < round_off(&form),
                "{name} x={x}: y0 {y0} vs G(0)W {}",
                g0 * w
            );
            // Over the run the wheel moves 0.1 mm; G(x, 0) changes by at
            // most |dG/dx|·0.1 mm ≈ 2e-5 relative (G varies by 4 % over
            // 0.3 m); allow 5e-5. δ stays δ0 to the same order (the force
            // equals W to the integrator's accuracy, ~1e-7).
            for k in 0..res.series.len() {
                let y = res.series.rail_m[k];
                let d = res.series.wheel_m[k] - y - res.series.irregularity_m[k];
                assert!(rel(y, g0 * w) < 5e-5, "{name} x={x} k={k}: y {y}");
                assert!(rel(d, delta0) < 5e-5, "{name} x={x} k={k}: δ {d}");
                assert!(rel(res.series.force_n[k], w) < 1e-4);
            }
            assert!(res.summary.contact_losses.is_empty());
        }
    }
}

#[test]
fn static_deflection_between_sections_interpolates_the_fits() {
    // Between sections the frozen G(x, 0) lies between the neighbouring
    // sections' values (G(0) increases monotonically from the sleeper to
    // midspan on this track, and both interpolations preserve that here).
    let fit = table1_fit();
    let g: Vec<f64> = (0..fit.sections_m.len())
        .map(|j| fit.model.section_model(j).unwrap().static_value(0).unwrap())
        .collect();
    for (name, form) in FORMS {
        let track = MovingTrack::new(fit, form).expect("track");
        for j in 0..g.len() - 1 {
            let x = 0.5 * (fit.sections_m[j] + fit.sections_m[j + 1]);
            let gx = track.static_receptance_m_per_n(x).unwrap();
            assert!(
                gx > g[j].min(g[j + 1]) && gx < g[j].max(g[j + 1]),
                "{name}: G({x}) = {gx} not between {} and {}",
                g[j],
                g[j + 1]
            );
            // Mirror symmetry α(x) = α(L − x) and periodicity α(x + L) = α(x),
            // to round-off of the static solve.
            let mirror = track.static_receptance_m_per_n(BAY_M - x).unwrap();
            let next = track.static_receptance_m_per_n(x + 3.0 * BAY_M).unwrap();
            let tol = round_off(&form);
            assert!(rel(mirror, gx) < tol, "{name}: mirror {mirror} vs {gx}");
            assert!(rel(next, gx) < tol, "{name}: periodic {next} vs {gx}");
        }
    }
}

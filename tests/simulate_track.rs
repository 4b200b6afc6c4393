//! The track ODE itself: at every section (and its mirror image) the frozen
//! system reproduces the fitted receptance; the interpolation is periodic,
//! symmetric and of the stated kind; the per-step path does not allocate.
#![cfg(not(target_arch = "wasm32"))]

mod simulate_common;
use simulate_common::*;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::f64::consts::PI;
use wheelrail::fit::ResidueSide;
use wheelrail::simulate::moving::{Interpolation, MovingTrack, TrackForm};

/// Counts allocations per thread (a const thread-local `Cell` needs no
/// allocation or destructor itself), to check that the RHS path allocates
/// nothing while other tests run in parallel threads.
struct Counting;
thread_local! {
    static ALLOCS: Cell<usize> = const { Cell::new(0) };
}
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        ALLOCS.with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) }
    }
}
#[global_allocator]
static GLOBAL: Counting = Counting;

fn all_forms() -> Vec<TrackForm> {
    let mut v: Vec<TrackForm> = FORMS.iter().map(|(_, f)| *f).collect();
    v.push(TrackForm::Canonical {
        interpolation: Interpolation::CubicSpline,
    });
    v.push(TrackForm::CommonPole {
        side: ResidueSide::Input,
        interpolation: Interpolation::Linear,
    });
    v.push(TrackForm::CommonPoleSymmetric {
        interpolation: Interpolation::CubicSpline,
    });
    v
}

#[test]
fn frozen_system_at_each_section_is_that_sections_fit() {
    let fit = table1_fit();
    for form in all_forms() {
        let track = MovingTrack::new(fit, form).expect("track");
        for (j, &x) in fit.sections_m.iter().enumerate() {
            let model = fit.model.section_model(j).unwrap();
            let mut worst = 0.0f64;
            for f_hz in [0.5, 10.0, 60.0, 100.0, 300.0, 1000.0, 1070.0, 2000.0] {
                let w = 2.0 * PI * f_hz;
                let g = model.eval(0, w).unwrap();
                // Also at the mirror image L − x and one bay on.
                for xe in [x, BAY_M - x, x + BAY_M] {
                    let h = track.receptance(xe, w).unwrap();
                    worst = worst.max((h - g).norm() / g.norm());
                }
            }
            // Same system up to the state scaling and (canonical form) the
            // polynomial round trip: agreement to the form's round-off.
            assert!(
                worst < round_off(&form),
                "{form:?} section {j}: worst rel {worst:.2e}"
            );
        }
    }
}

#[test]
fn interpolation_is_periodic_symmetric_and_of_the_stated_kind() {
    let fit = table1_fit();
    for form in all_forms() {
        let track = MovingTrack::new(fit, form).expect("track");
        // Nodes: 5 sections on [0, L/2] → 8 nodes over the bay (0 and L/2
        // are their own mirrors).
        let nodes = track.nodes_m();
        assert_eq!(nodes.len(), 8, "{form:?}");
        for (a, b) in nodes
            .iter()
            .zip([0.0, 0.075, 0.15, 0.225, 0.3, 0.375, 0.45, 0.525])
        {
            assert!((a - b).abs() < 1e-12, "{form:?}: nodes {nodes:?}");
        }
        let n = track.coefficient_len();
        let (mut c1, mut c2, mut c3) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        for k in 0..60 {
            let x = 0.01 * k as f64 + 0.0013;
            track.load_coefficients(x, &mut c1);
            track.load_coefficients(BAY_M - x, &mut c2);
            track.load_coefficients(x - 7.0 * BAY_M, &mut c3);
            for i in 0..n {
                let scale = c1[i].abs().max(1e-300);
                // Mirror and period: exact up to round-off of x (1e-12).
                assert!(
                    (c1[i] - c2[i]).abs() <= 1e-9 * scale + 1e-300,
                    "{form:?} mirror at {x}"
                );
                assert!(
                    (c1[i] - c3[i]).abs() <= 1e-9 * scale + 1e-300,
                    "{form:?} period at {x}"
                );
            }
        }
        // Linear: the midpoint of two nodes is the mean of their values.
        if matches!(
            form,
            TrackForm::PAPER
                | TrackForm::CommonPole {
                    interpolation: Interpolation::Linear,
                    ..
                }
        ) {
            track.load_coefficients(0.075, &mut c1);
            track.load_coefficients(0.15, &mut c2);
            track.load_coefficients(0.1125, &mut c3);
            for i in 0..n {
                let mean = 0.5 * (c1[i] + c2[i]);
                assert!((c3[i] - mean).abs() <= 1e-12 * mean.abs().max(c1[i].abs()));
            }
        }
    }
}

#[test]
fn spline_and_linear_agree_at_nodes_and_differ_between() {
    let fit = table1_fit();
    let lin = MovingTrack::new(
        fit,
        TrackForm::CommonPole {
            side: ResidueSide::Input,
            interpolation: Interpolation::Linear,
        },
    )
    .unwrap();
    let spl = MovingTrack::new(
        fit,
        TrackForm::CommonPole {
            side: ResidueSide::Input,
            interpolation: Interpolation::CubicSpline,
        },
    )
    .unwrap();
    let w = 2.0 * PI * 60.0;
    for x in [0.0, 0.075, 0.3, 0.45] {
        let (a, b) = (lin.receptance(x, w).unwrap(), spl.receptance(x, w).unwrap());
        assert!((a - b).norm() < 1e-10 * b.norm());
    }
    // Between nodes the static receptances differ (measured 2.3e-3 at
    // 37.5 mm, next to the sleeper where α(x) has a shear cusp), but by much
    // less than their variation along the bay (4 %): allow 5e-3.
    let g = |t: &MovingTrack, x| t.static_receptance_m_per_n(x).unwrap();
    let d = (g(&lin, 0.0375) - g(&spl, 0.0375)).abs() / g(&spl, 0.0375);
    println!("static receptance at 37.5 mm: linear vs spline rel diff {d:.2e}");
    assert!(d > 0.0 && d < 5e-3);
}

#[test]
fn rhs_path_does_not_allocate() {
    let fit = table1_fit();
    for form in all_forms() {
        let track = MovingTrack::new(fit, form).expect("track");
        let n = track.dim();
        let mut coef = vec![0.0; track.coefficient_len()];
        let z = track.static_state(0.1, 1e5).unwrap();
        let mut dz = vec![0.0; n];
        let before = ALLOCS.with(|c| c.get());
        let mut acc = 0.0;
        for k in 0..1000 {
            let x = 1e-3 * k as f64;
            track.load_coefficients(x, &mut coef);
            acc += track.rail_m(&coef, &z);
            track.derivative(&coef, &z, 1e5, &mut dz);
            acc += dz[0];
        }
        let after = ALLOCS.with(|c| c.get());
        assert!(acc.is_finite());
        // Interpolation, output and derivative: no allocation at all.
        assert_eq!(
            after - before,
            0,
            "{form:?}: {} allocations",
            after - before
        );
    }
}

#[test]
fn static_state_is_an_equilibrium_of_the_ode() {
    let fit = table1_fit();
    for form in all_forms() {
        let track = MovingTrack::new(fit, form).expect("track");
        for x in [0.0, 0.05, 0.3, 0.41] {
            let z = track.static_state(x, 1e5).unwrap();
            let mut coef = vec![0.0; track.coefficient_len()];
            track.load_coefficients(x, &mut coef);
            let mut dz = vec![0.0; track.dim()];
            track.derivative(&coef, &z, 1e5, &mut dz);
            // ż = A z + b f = 0 to round-off: compare with the size of the
            // terms, |A||z| ~ |p_max||z|.
            let zmax = z.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let dmax = dz.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            assert!(
                dmax < 1e-9 * zmax * 1e4,
                "{form:?} x={x}: |ż| {dmax} vs |z| {zmax}"
            );
        }
    }
}

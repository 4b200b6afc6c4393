//! The FE reference with a vehicle on `pieringer2008` (W = 117.72 kN,
//! m_w = 592.5 kg): one wheel is the single-wheel reference to round-off;
//! at rest every wheel's contact force is its W_i and the rail under the
//! wheels is the static flexibility matrix times the loads; and the
//! figures of two wheels 2.5 m apart and of a bogie with the paper's flat
//! (0.9 × 100 mm) on the leading wheel (ignored: ~1 min, run with
//! `--ignored`).
#![cfg(not(target_arch = "wasm32"))]

use crate::vehicle_common;
use vehicle_common::*;

use wheelrail::fixtures::pieringer_flat;
use wheelrail::irregularity::Irregularity;
use wheelrail::reference::vehicle::{VehicleResult, VehicleRun, simulate_reference_vehicle};
use wheelrail::reference::{ReferenceOptions, simulate_reference};
use wheelrail::simulate::moving::Run;
use wheelrail::track::matrix::static_flexibility;
use wheelrail::track::{SupportOverrides, Track};
use wheelrail::vehicle::{Bogie, VehicleModel, Wheel};

fn run_fe(track: &Track, run: &VehicleRun) -> VehicleResult {
    simulate_reference_vehicle(
        track,
        &SupportOverrides::none(),
        run,
        &ReferenceOptions::default(),
        &mut |_| {},
    )
    .expect("vehicle reference")
}

/// One wheel through the vehicle path: the same mesh, Newmark step and
/// scalar contact solve as the single-wheel reference; only the wheel's own
/// Newmark update is written as the vehicle's linear system, so the two
/// agree to round-off over a flat's impact.
#[test]
fn one_wheel_is_the_single_wheel_reference() {
    let track = Track::standard("pieringer2008").expect("track");
    let flat = pieringer_flat(0.3);
    let single = Run {
        vehicle: wheel(),
        irregularity: Irregularity::None,
        speed_m_per_s: 100.0 / 3.6,
        x_start_m: 0.0,
        length_m: 0.6,
        output_step_m: 0.0025,
        method: wheelrail::simulate::moving::default_method(),
        solver: Default::default(),
    };
    let opts = ReferenceOptions::default();
    let reference = simulate_reference(
        &track,
        &Run {
            irregularity: flat.clone(),
            ..single.clone()
        },
        &opts,
    )
    .expect("reference");
    let vr = vehicle_run(VehicleModel::single(&wheel()), 100.0, 0.6).with_flat_on(0, flat);
    let res = run_fe(&track, &vr);
    let w = &res.wheels[0];
    let s = &reference.summary;
    let scale = s.max_force_n;
    let worst = res.force_n[0]
        .iter()
        .zip(&reference.series.force_n)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    println!(
        "peak {:.3} kN vs {:.3} kN, worst force difference {worst:.2e} N",
        w.max_force_n * 1e-3,
        s.max_force_n * 1e-3
    );
    assert_eq!(res.force_n[0].len(), reference.series.len());
    // Round-off of the two ways of writing the wheel's Newmark update,
    // carried through ~2200 steps and the impact (measured 3e-12).
    assert!(worst <= 1e-11 * scale, "{worst:.2e} N");
    assert!((w.max_force_n - s.max_force_n).abs() <= 1e-9 * scale);
    assert!((w.min_force_n - s.min_force_n).abs() <= 1e-9 * scale);
    assert_eq!(w.contact_losses.len(), s.contact_losses.len());
    assert_eq!(w.static_rail_displacement_m, s.static_rail_displacement_m);
}

/// At rest (a smooth rail, 500 steps at a crawl): each wheel's contact
/// force stays its W_i, also with a bogie and unequal loads on three
/// wheels, and the rail under the wheels is the static flexibility matrix
/// of the static superposition times the loads.
#[test]
fn at_rest_the_wheels_carry_their_loads() {
    let track = Track::standard("pieringer2008").expect("track");
    let three = VehicleModel {
        wheels: vec![
            Wheel {
                offset_m: 0.0,
                unsprung_mass_kg: 592.5,
                wheel_load_n: 117.72e3,
            },
            Wheel {
                offset_m: 1.8,
                unsprung_mass_kg: 700.0,
                wheel_load_n: 90e3,
            },
            Wheel {
                offset_m: 2.5,
                unsprung_mass_kg: 500.0,
                wheel_load_n: 130e3,
            },
        ],
        contact: wheel().contact,
        bogie: Some(Bogie {
            frame_mass_kg: 2600.0,
            pitch_inertia_kg_m2: 1500.0,
            primary_stiffness_n_per_m: 1.2e6,
            primary_damping_n_s_per_m: 12e3,
        }),
    };
    for v in [two_wheels(false), two_wheels(true), three] {
        // 0.01 m/s for 0.05 mm: 500 steps (5 ms) at rest.
        let run = VehicleRun {
            speed_m_per_s: 0.01,
            length_m: 5e-5,
            x_start_m: 0.2,
            ..vehicle_run(v.clone(), 1.0, 1.0)
        };
        let res = run_fe(&track, &run);
        let contacts: Vec<f64> = v.wheels.iter().map(|w| 0.2 - w.offset_m).collect();
        let flex = static_flexibility(&track, &contacts, 80).expect("static");
        for (i, (w, s)) in v.wheels.iter().zip(&res.wheels).enumerate() {
            // The mesh's static solution is exact at a node or, with the
            // bubble, inside an element; 40 bays of rail beyond the wheels
            // (the infinite track's tail of the deflection ~1e-7).
            let y: f64 = (0..v.len())
                .map(|j| flex[(i, j)].re * v.wheels[j].wheel_load_n)
                .sum();
            let ey = (s.static_rail_displacement_m / y - 1.0).abs();
            // Forces at rest: only the 0.05 mm of rolling and its start
            // change them (the rail's flexibility under a wheel varies by
            // ~6 % along a half bay, ~3e-5 over 0.05 mm).
            let ef = (s.max_force_n - w.wheel_load_n)
                .abs()
                .max((s.min_force_n - w.wheel_load_n).abs())
                / w.wheel_load_n;
            println!(
                "{} wheels, bogie {}: wheel {i}: rail {:.4} mm (F W: {ey:.1e}), force within {ef:.1e} of W",
                v.len(),
                v.bogie.is_some(),
                s.static_rail_displacement_m * 1e3
            );
            assert!(ey < 1e-6, "wheel {i}: y {ey:.2e}");
            assert!(ef < 5e-5, "wheel {i}: force {ef:.2e}");
            assert!(s.contact_losses.is_empty());
        }
    }
}

/// The figures: the flat on the leading wheel, met over the
/// sleeper at 2L after a run-in of two bays (both wheels start static).
#[test]
#[ignore = "six FE runs, about a minute: cargo test --test vehicle_reference -- --ignored"]
fn figures_two_wheels_and_a_bogie() {
    let track = Track::standard("pieringer2008").expect("track");
    let l = track.sleeper_spacing_m;
    let flat = pieringer_flat(2.0 * l);
    for speed in [100.0, 180.0] {
        let one = run_fe(
            &track,
            &vehicle_run(VehicleModel::single(&wheel()), speed, 4.0 * l)
                .with_flat_on(0, flat.clone()),
        );
        let p1 = one.wheels[0].max_force_n;
        println!("{speed} km/h, one wheel: {:.1} kN", p1 * 1e-3);
        for bogie in [false, true] {
            let res = run_fe(
                &track,
                &vehicle_run(two_wheels(bogie), speed, 4.0 * l).with_flat_on(0, flat.clone()),
            );
            let (lead, trail) = (&res.wheels[0], &res.wheels[1]);
            println!(
                "  {}: leading {:.1} kN ({:+.2} %), trailing {:.1} kN (min {:.1} kN)",
                if bogie { "bogie" } else { "two wheels" },
                lead.max_force_n * 1e-3,
                100.0 * (lead.max_force_n / p1 - 1.0),
                trail.max_force_n * 1e-3,
                trail.min_force_n * 1e-3,
            );
            // The figures of an independent FE model of this case: the
            // leading wheel about +3.5 % (two wheels) and +2.5 % (bogie) at
            // 100 km/h and about 0 % at 180 km/h; the trailing wheel about
            // 143 kN and 236–238 kN. Measured: +3.66 %, +2.41 %, 142.8 and
            // 142.5 kN; −0.09 %, −0.05 %, 238.2 and 239.2 kN.
            let gain = 100.0 * (lead.max_force_n / p1 - 1.0);
            let (want_gain, want_trail) = match (speed == 100.0, bogie) {
                (true, false) => (3.5, 143.0),
                (true, true) => (2.5, 143.0),
                (false, false) => (0.0, 236.0),
                (false, true) => (0.0, 238.0),
            };
            assert!((gain - want_gain).abs() < 0.5, "leading {gain:+.2} %");
            assert!(
                (trail.max_force_n * 1e-3 / want_trail - 1.0).abs() < 0.02,
                "trailing {:.1} kN",
                trail.max_force_n * 1e-3
            );
        }
    }
}

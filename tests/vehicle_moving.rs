//! The moving vehicle in the fast model against the FE reference with the
//! same vehicle (`pieringer2008`, W = 117.72 kN, m_w = 592.5 kg, the
//! paper's flat 0.9 × 100 mm on the leading wheel met over the sleeper at
//! 2L): two wheels 2.5 m apart and a bogie, at 100 and 180 km/h; and a
//! one-wheel vehicle is the single-wheel run bit for bit.
#![cfg(not(target_arch = "wasm32"))]

use crate::vehicle_common;
use vehicle_common::*;

use wheelrail::fit::matrix::{bay_problem, fit_matrix};
use wheelrail::fixtures::{pieringer_flat, vector_fit};
use wheelrail::reference::ReferenceOptions;
use wheelrail::reference::vehicle::simulate_reference_vehicle;
use wheelrail::simulate::moving::vehicle::{
    MatrixTrack, MatrixTrackFit, VehicleMethod, VehicleTrack,
};
use wheelrail::simulate::moving::{MovingTrack, Run, TrackForm, default_method};
use wheelrail::track::{SupportOverrides, Track};
use wheelrail::vehicle::VehicleModel;

/// A one-wheel vehicle goes through the single-wheel model: its series and
/// figures are those of `MovingTrack::simulate` exactly.
#[test]
fn one_wheel_is_the_single_wheel_run_bit_for_bit() {
    let track = Track::standard("pieringer2008").expect("track");
    let l = track.sleeper_spacing_m;
    let moving = MovingTrack::new(&vector_fit(&track, 5), TrackForm::default()).expect("track");
    let flat = pieringer_flat(2.0 * l);
    let single = Run {
        vehicle: wheel(),
        irregularity: flat.clone(),
        speed_m_per_s: 100.0 / 3.6,
        x_start_m: 0.0,
        length_m: 3.0 * l,
        output_step_m: 0.0025,
        method: default_method(),
        solver: Default::default(),
    };
    let plain = moving.simulate(&single).expect("run");
    let run = vehicle_run(VehicleModel::single(&wheel()), 100.0, 3.0 * l).with_flat_on(0, flat);
    let res = VehicleTrack::Single(moving)
        .simulate(&run, &VehicleMethod::default())
        .expect("vehicle run");
    assert_eq!(res.series[0].force_n, plain.series.force_n);
    assert_eq!(res.series[0].rail_m, plain.series.rail_m);
    assert_eq!(res.x_m, plain.series.x_m);
    assert_eq!(res.wheels[0].max_force_n, plain.summary.max_force_n);
    assert_eq!(res.wheels[0].min_force_n, plain.summary.min_force_n);
    assert_eq!(res.steps, plain.summary.steps);
}

/// The fast model of `pieringer2008` for wheels at 0 and 2.5 m: the
/// matrix fit of order 24 on 8 sections over the bay. The fit order is
/// what limits the agreement: at order 16 (0.4 dB / 4.4° on the transfer
/// entry) the bogie at 100 km/h gives +0.61 % / −0.32 % and two wheels at
/// 180 km/h +0.04 % / +0.90 % (leading / trailing wheel), against the
/// figures below at order 24.
fn fast_track(track: &Track) -> VehicleTrack {
    let fit = fit_matrix(&bay_problem(track, &[0.0, 2.5], 0.0, 8, 160), 24).expect("matrix fit");
    VehicleTrack::Matrix(
        MatrixTrack::new(&MatrixTrackFit::from_matrix_fit(
            &fit,
            track.sleeper_spacing_m,
        ))
        .expect("matrix track"),
    )
}

/// The flat on the leading wheel, 4 bays at `speed_kmh`: each wheel's peak
/// in the fast model relative to the FE reference's, and the static rail
/// under each wheel.
fn compare(track: &Track, fast: &VehicleTrack, speed_kmh: f64, bogie: bool) -> Vec<(f64, f64)> {
    let l = track.sleeper_spacing_m;
    let run =
        vehicle_run(two_wheels(bogie), speed_kmh, 4.0 * l).with_flat_on(0, pieringer_flat(2.0 * l));
    let res = fast
        .simulate(&run, &VehicleMethod::default())
        .expect("fast");
    let fe = simulate_reference_vehicle(
        track,
        &SupportOverrides::none(),
        &run,
        &ReferenceOptions::default(),
        &mut |_| {},
    )
    .expect("FE");
    (0..2)
        .map(|i| {
            let (a, b) = (&res.wheels[i], &fe.wheels[i]);
            let dpeak = a.max_force_n / b.max_force_n - 1.0;
            let dy = a.static_rail_displacement_m / b.static_rail_displacement_m - 1.0;
            println!(
                "{speed_kmh} km/h, {}, wheel {i}: fast {:.2} kN, FE {:.2} kN ({:+.2} %); min {:.1} / {:.1} kN; static rail {dy:+.1e}",
                if bogie { "bogie" } else { "two wheels" },
                a.max_force_n * 1e-3,
                b.max_force_n * 1e-3,
                100.0 * dpeak,
                a.min_force_n * 1e-3,
                b.min_force_n * 1e-3,
            );
            (dpeak, dy)
        })
        .collect()
}

/// The tolerances: the wheel with the flat within 1 %, the other within
/// 3 %; the static rail under each wheel within 1e-6 (the fit's statics
/// are exact, the FE mesh's to ~1e-7 with 40 bays of rail beyond the
/// wheels; measured 2e-9).
fn check(figures: &[(f64, f64)]) {
    let (lead, trail) = (figures[0], figures[1]);
    assert!(
        lead.0.abs() < 0.01,
        "leading wheel {:+.2} %",
        100.0 * lead.0
    );
    assert!(
        trail.0.abs() < 0.03,
        "trailing wheel {:+.2} %",
        100.0 * trail.0
    );
    for f in figures {
        assert!(f.1.abs() < 1e-6, "static rail {:.1e}", f.1);
    }
}

/// Two of the four cases (about 10 s: the FE runs): the bogie at 100 km/h
/// and two wheels at 180 km/h, where the trailing wheel's peak is twice its
/// static load. Measured: leading +0.26 % / −0.09 %, trailing −0.24 % /
/// +0.27 %.
#[test]
fn two_wheels_and_a_bogie_against_the_fe_reference() {
    let track = Track::standard("pieringer2008").expect("track");
    let fast = fast_track(&track);
    check(&compare(&track, &fast, 100.0, true));
    check(&compare(&track, &fast, 180.0, false));
}

/// Every case at 36, 100 and 180 km/h (about 50 s). Measured (fast
/// against FE, leading / trailing wheel):
///
/// | case | 36 km/h | 100 km/h | 180 km/h |
/// |---|---|---|---|
/// | two wheels | −0.02 % / +0.14 % (231.0 / 126.4 kN) | +0.26 % / −0.24 % (204.9 / 142.4 kN) | −0.09 % / +0.27 % (366.9 / 238.9 kN) |
/// | bogie | −0.03 % / +0.30 % (226.0 / 125.2 kN) | +0.26 % / −0.24 % (202.5 / 142.1 kN) | −0.04 % / +0.23 % (367.2 / 239.8 kN) |
#[test]
#[ignore = "six FE runs, about 50 s: cargo test --test native vehicle_moving:: -- --ignored"]
fn every_case_against_the_fe_reference() {
    let track = Track::standard("pieringer2008").expect("track");
    let fast = fast_track(&track);
    for speed in [36.0, 100.0, 180.0] {
        for bogie in [false, true] {
            check(&compare(&track, &fast, speed, bogie));
        }
    }
}

/// A synthetic two-wheel track: one mode (150 kg, 100 MN/m, 30 % damping)
/// under each wheel and a tenth of it as the transfer, the same all along
/// a 0.6 m bay.
fn one_mode_pair() -> VehicleTrack {
    use wheelrail::fit::{PoleResidueModel, SectionResidues};
    let (m, k) = (150.0f64, 1e8f64);
    let sigma = -0.3 * (k / m).sqrt();
    let wd = (k / m - sigma * sigma).sqrt();
    let r = -1.0 / (2.0 * m * wd);
    let section = |scale: f64| SectionResidues {
        real: vec![],
        pairs: vec![[0.0, scale * r]],
        direct: 0.0,
    };
    let fit = MatrixTrackFit {
        bay_m: 0.6,
        offsets_m: vec![0.0, 2.5],
        positions_m: vec![0.0, 0.3],
        model: PoleResidueModel {
            real_poles: vec![],
            pair_poles: vec![[sigma, wd]],
            sections: [1.0, 0.1, 1.0, 1.0, 0.1, 1.0].map(section).to_vec(),
        },
    };
    VehicleTrack::Matrix(MatrixTrack::new(&fit).expect("track"))
}

/// At rest each wheel's force is its W and the rail under wheel i is
/// Σ_j G_ij(0) W_j; bad input is refused with the field named.
#[test]
fn statics_and_refused_input() {
    use wheelrail::simulate::moving::SimError;
    let track = one_mode_pair();
    let mut run = vehicle_run(two_wheels(true), 36.0, 1.5);
    run.vehicle.wheels[1].wheel_load_n = 90e3;
    let res = track
        .simulate(&run, &VehicleMethod::default())
        .expect("run");
    // G(0) = 2 Re(r/(−p)) = 1/k per unit residue.
    let g = 1.0 / 1e8;
    let loads = [117.72e3, 90e3];
    for (i, w) in res.wheels.iter().enumerate() {
        let other = loads[1 - i];
        let y = g * (loads[i] + 0.1 * other);
        // Round-off of the static solve (1e-12); the integration drifts by
        // ~1e-9 m (rtol 1e-7 of the 1.3 mm displacements over ~10³ steps)
        // against the 0.1 mm compression: measured 1.6e-5 of the force. A
        // missing transfer term (0.1 × 90 kN / k = 0.09 mm) would change it
        // by ~100 %.
        assert!((w.static_rail_displacement_m / y - 1.0).abs() < 1e-12);
        assert!((w.max_force_n / loads[i] - 1.0).abs() < 1e-4, "{w:?}");
        assert!((w.min_force_n / loads[i] - 1.0).abs() < 1e-4, "{w:?}");
    }
    // A flat on the trailing wheel inside its run-in (it starts at −2.5 m).
    let early = vehicle_run(two_wheels(false), 36.0, 3.0).with_flat_on(1, pieringer_flat(-2.0));
    assert!(matches!(
        track.simulate(&early, &VehicleMethod::default()),
        Err(SimError::IrregularityInRunIn { .. })
    ));
    // Offsets other than the fit's.
    let mut other = vehicle_run(two_wheels(false), 36.0, 1.5);
    other.vehicle.wheels[1].offset_m = 2.0;
    let e = track
        .simulate(&other, &VehicleMethod::default())
        .unwrap_err();
    assert!(e.to_string().contains("offset_m"), "{e}");
    // A negative speed.
    let slow = vehicle_run(two_wheels(false), -1.0, 1.5);
    let e = track
        .simulate(&slow, &VehicleMethod::default())
        .unwrap_err();
    assert!(e.to_string().contains("speed_m_per_s"), "{e}");
}

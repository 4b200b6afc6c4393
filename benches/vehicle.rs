//! Vehicle speed: a two-wheel bogie (wheelbase 2.5 m; frame 2600 kg,
//! 1500 kg m², primary 1.2 MN/m and 12 kN s/m per wheel) rolling 6 m at
//! 80 km/h over the synthetic 0.15 mm weld, which both wheels pass, against
//! the one-wheel run of the same case on the shipped `correa2012-table1`
//! set's track (goal: at most twice its time). Default method (Dopri5,
//! rtol 1e-7, atol 1e-10 m), 1 mm output.
//!
//! The vehicle's track is the matrix fit of `correa2012-table1` for
//! contacts 2.5 m apart (order 24, and 16 for comparison; 8 sections over
//! the bay; built in the setup and not timed).

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use wheelrail::fit::matrix::{bay_problem, fit_matrix};
use wheelrail::fixtures::{paper_run, shipped_set, table1_track, table1_weld};
use wheelrail::irregularity::Irregularity;
use wheelrail::reference::vehicle::VehicleRun;
use wheelrail::simulate::moving::vehicle::{
    MatrixTrack, MatrixTrackFit, VehicleMethod, VehicleTrack,
};
use wheelrail::simulate::moving::{MovingTrack, TrackForm, Vehicle, kmh_to_m_per_s};
use wheelrail::vehicle::{Bogie, VehicleModel, Wheel};

fn bench(c: &mut Criterion) {
    let weld = Irregularity::Weld(table1_weld());
    let single = paper_run(kmh_to_m_per_s(80.0), 6.0, weld.clone());
    let single = wheelrail::simulate::moving::Run {
        output_step_m: 1e-3,
        ..single
    };
    let set = shipped_set("correa2012-table1");
    let one = MovingTrack::new(&set.track_fit(), TrackForm::default()).expect("track");

    let track = table1_track();
    let l = track.sleeper_spacing_m;
    let matrix_track = |order| {
        let fit =
            fit_matrix(&bay_problem(&track, &[0.0, 2.5], 0.0, 8, 160), order).expect("matrix fit");
        VehicleTrack::Matrix(
            MatrixTrack::new(&MatrixTrackFit::from_matrix_fit(&fit, l)).expect("matrix track"),
        )
    };
    let two = matrix_track(24);
    // Order 16: fewer states, the peaks against the FE reference within
    // 0.9 % instead of 0.3 % (tests/vehicle_moving.rs).
    let two16 = matrix_track(16);
    let w: Vehicle = single.vehicle;
    let wheel = |offset_m| Wheel {
        offset_m,
        unsprung_mass_kg: w.unsprung_mass_kg,
        wheel_load_n: w.wheel_load_n,
    };
    let run = VehicleRun {
        vehicle: VehicleModel {
            wheels: vec![wheel(0.0), wheel(2.5)],
            contact: w.contact,
            bogie: Some(Bogie {
                frame_mass_kg: 2600.0,
                pitch_inertia_kg_m2: 1500.0,
                primary_stiffness_n_per_m: 1.2e6,
                primary_damping_n_s_per_m: 12e3,
            }),
        },
        rail: weld,
        treads: Vec::new(),
        speed_m_per_s: single.speed_m_per_s,
        x_start_m: single.x_start_m,
        length_m: single.length_m,
        output_step_m: single.output_step_m,
    };
    let method = VehicleMethod::default();
    let res1 = one.simulate(&single).expect("one wheel");
    let res2 = two.simulate(&run, &method).expect("bogie");
    eprintln!(
        "one wheel: {} steps, {} rhs, peak {:.1} kN; bogie: {} steps, {} rhs, peaks {:.1} / {:.1} kN",
        res1.summary.steps,
        res1.summary.rhs_evals,
        res1.summary.max_force_n * 1e-3,
        res2.steps,
        res2.rhs_evals,
        res2.wheels[0].max_force_n * 1e-3,
        res2.wheels[1].max_force_n * 1e-3,
    );
    let mut g = c.benchmark_group("vehicle 6 m at 80 km/h over a weld");
    g.bench_function("one wheel, shipped set (default form)", |b| {
        b.iter(|| one.simulate(black_box(&single)).expect("run"))
    });
    g.bench_function("two-wheel bogie, matrix fit order 24", |b| {
        b.iter(|| two.simulate(black_box(&run), &method).expect("run"))
    });
    g.bench_function("two-wheel bogie, matrix fit order 16", |b| {
        b.iter(|| two16.simulate(black_box(&run), &method).expect("run"))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

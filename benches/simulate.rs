//! Moving-wheel speed: 6 m of track at 80 km/h over the synthetic 0.15 mm
//! weld (issue #5: goal < 5 ms natively in release), on each track path,
//! with the default method (Dopri5, rtol 1e-7, atol 1e-10 m) and RK4.
//!
//! The fit is built in the setup as in the tests: `correa2012-table1`, 5
//! sections over half a bay, a static line + 249 log-spaced lines
//! 5 Hz … 2.5 kHz from the periodic receptance, vector fitting of order 14
//! (as `tests/simulate_common`: the automatic order adds a fast real pole
//! that the canonical form cannot represent).

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use wheelrail::coefficients::CoefficientSet;
use wheelrail::fit::{FitOptions, FitProblem, OrderSelection, ResidueSide, fit};
use wheelrail::irregularity::{CsvOptions, Irregularity, Placement, Weld, parse_profile_csv};
use wheelrail::simulate::integrate::Method;
use wheelrail::simulate::moving::{
    Interpolation, MovingTrack, Run, TrackFit, TrackForm, Vehicle, default_method, kmh_to_m_per_s,
};
use wheelrail::track::Track;
use wheelrail::track::receptance::{ReceptanceProblem, logspace, periodic};

fn table1_fit() -> TrackFit {
    let track = Track::standard("correa2012-table1").expect("standard track");
    let l = track.sleeper_spacing_m;
    let sections: Vec<f64> = (0..5).map(|i| 0.5 * l * i as f64 / 4.0).collect();
    let mut f = vec![1e-3];
    f.extend(logspace(5.0, 2500.0, 249));
    let rec = periodic(&ReceptanceProblem {
        track,
        positions_m: sections.clone(),
        freq_hz: f.clone(),
    })
    .expect("receptance");
    f[0] = 0.0;
    let problem = FitProblem {
        freqs_hz: f,
        responses: rec.alpha,
        weights: None,
    };
    let options = FitOptions {
        order: OrderSelection::Fixed { order: 14 },
        ..FitOptions::default()
    };
    let report = fit(&problem, &options).expect("fit");
    eprintln!("fit: order {}", report.order);
    TrackFit::from_report(&report, l, sections)
}

fn weld_run(method: Method) -> Run {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/data/welds/synthetic-dip-0.15mm-1mm.csv"
    );
    let text = std::fs::read_to_string(path).expect("weld file");
    let profile = parse_profile_csv(&text, &CsvOptions::default()).expect("csv");
    // Deepest point 0.1 m before the sleeper at 2.4 m.
    let weld = Weld::new(
        profile,
        Placement::new(0.6, 0.0, 3, 5.0 / 6.0).expect("placement"),
    );
    Run {
        vehicle: Vehicle::paper(),
        irregularity: Irregularity::Weld(weld),
        speed_m_per_s: kmh_to_m_per_s(80.0),
        x_start_m: 0.0,
        length_m: 6.0,
        output_step_m: 1e-3,
        method,
        solver: Default::default(),
    }
}

fn bench(c: &mut Criterion) {
    let fit = table1_fit();
    let forms = [
        ("paper canonical", TrackForm::PAPER),
        (
            "common-pole input",
            TrackForm::CommonPole {
                side: ResidueSide::Input,
                interpolation: Interpolation::CubicSpline,
            },
        ),
        (
            "common-pole output",
            TrackForm::CommonPole {
                side: ResidueSide::Output,
                interpolation: Interpolation::CubicSpline,
            },
        ),
        ("common-pole split (default)", TrackForm::default()),
    ];
    let mut g = c.benchmark_group("moving wheel 6 m at 80 km/h over a weld");
    for (name, form) in forms {
        let track = MovingTrack::new(&fit, form).expect("track");
        for (mname, method) in [
            ("dopri5", default_method()),
            ("rk4 10us", Method::Rk4 { dt: 1e-5 }),
        ] {
            let run = weld_run(method);
            let res = track.simulate(&run).expect("run");
            eprintln!(
                "{name} {mname}: {} steps, {} rejected, {} rhs, peak {:.1} kN",
                res.summary.steps,
                res.summary.rejected_steps,
                res.summary.rhs_evals,
                res.summary.max_force_n * 1e-3
            );
            g.bench_function(format!("{name} {mname}"), |b| {
                b.iter(|| track.simulate(black_box(&run)).expect("run"))
            });
        }
    }
    // The shipped vector-fitting set (data/fits, automatic order) on the
    // default form.
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/data/fits/correa2012-table1.json"
    ))
    .expect("shipped fit");
    let set = CoefficientSet::from_json(&text).expect("coefficient set");
    eprintln!("shipped correa2012-table1: order {}", set.order);
    let shipped = TrackFit {
        bay_m: set.track.sleeper_spacing_m,
        sections_m: set.sections_x_m.clone(),
        model: set.model,
    };
    let track = MovingTrack::new(&shipped, TrackForm::default()).expect("track");
    let run = weld_run(default_method());
    let res = track.simulate(&run).expect("run");
    eprintln!(
        "shipped set, default form: {} steps, {} rhs, peak {:.1} kN",
        res.summary.steps,
        res.summary.rhs_evals,
        res.summary.max_force_n * 1e-3
    );
    g.bench_function("shipped VF set, common-pole split (default) dopri5", |b| {
        b.iter(|| track.simulate(black_box(&run)).expect("run"))
    });
    g.bench_function("track build (common-pole split)", |b| {
        b.iter(|| MovingTrack::new(black_box(&fit), TrackForm::default()).expect("track"))
    });
    g.bench_function("track build (paper canonical)", |b| {
        b.iter(|| MovingTrack::new(black_box(&fit), TrackForm::PAPER).expect("track"))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

//! Moving-wheel speed: 6 m of track at 80 km/h over the synthetic 0.15 mm
//! weld (issue #5: goal < 5 ms natively in release), on each track path,
//! with the default method (Dopri5, rtol 1e-7, atol 1e-10 m) and RK4.
//!
//! The fit is built in the setup by the tests' own fixture,
//! `wheelrail::fixtures::table1_fit`: `correa2012-table1`, 5 sections over
//! half a bay, a static line + 249 log-spaced lines 5 Hz … 2.5 kHz from the
//! periodic receptance, vector fitting of order 14 (the automatic order
//! adds a fast real pole that the canonical form cannot represent).

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use wheelrail::fit::BayModel;
use wheelrail::fixtures::{FORMS, paper_run, shipped_set, table1_fit, table1_weld};
use wheelrail::irregularity::Irregularity;
use wheelrail::simulate::integrate::Method;
use wheelrail::simulate::moving::{MovingTrack, Run, TrackForm, default_method, kmh_to_m_per_s};

/// 6 m at 80 km/h over the fixtures' weld (deepest point 0.1 m before the
/// sleeper at 2.4 m), 1 mm output.
fn weld_run(method: Method) -> Run {
    Run {
        output_step_m: 1e-3,
        method,
        ..paper_run(kmh_to_m_per_s(80.0), 6.0, Irregularity::Weld(table1_weld()))
    }
}

fn bench(c: &mut Criterion) {
    let fit = table1_fit();
    if let BayModel::SharedPoles(m) = &fit.model {
        eprintln!("fit: order {}", m.order());
    }
    let mut g = c.benchmark_group("moving wheel 6 m at 80 km/h over a weld");
    for (name, form) in FORMS {
        // The benchmark names (and criterion's saved baselines) of before
        // the shared fixture: the default form is marked.
        let name = if form == TrackForm::default() {
            format!("{name} (default)")
        } else {
            name.to_string()
        };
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
    let set = shipped_set("correa2012-table1");
    eprintln!("shipped correa2012-table1: order {}", set.order);
    let shipped = set.track_fit();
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

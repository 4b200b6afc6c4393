//! A stretch of non-identical bays: the stretch fit of one voided sleeper
//! on pieringer2008 (receptance of the disturbed track at every 1 cm
//! section plus the periodic half bay, and the common-pole vector fit) at
//! ±3 bays and at the automatic N (4), with the shipped set's options; and
//! the paper's flat centred over the voided sleeper at 100 km/h on the
//! fast model across the stretch (`Calculator::run`, 7 bays), against the
//! same run on the periodic track.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use wheelrail::coefficients::{StretchOptions, generate_stretch};
use wheelrail::fixtures::shipped_set;
use wheelrail::scenario::{Calculator, FlatInput, Scenario};
use wheelrail::track::deviations::{Deviations, SupportDeviation};

fn bench(c: &mut Criterion) {
    let base = shipped_set("pieringer2008");
    let deviations = Deviations {
        schema_version: 1,
        supports: vec![SupportDeviation::voided(0)],
    };
    let mut g = c.benchmark_group("stretch over a voided sleeper");
    g.sample_size(10);
    for (name, n) in [("±3 bays", Some(3)), ("automatic N (±4 bays)", None)] {
        let options = StretchOptions {
            base: base.options.clone(),
            bays_each_side: n,
            ..StretchOptions::default()
        };
        g.bench_function(format!("fit, {name}, 1 cm sections"), |b| {
            b.iter(|| {
                generate_stretch(
                    &base.track,
                    &deviations,
                    black_box(&options),
                    &mut |_, _| true,
                )
                .expect("fit")
            })
        });
    }
    let set = generate_stretch(
        &base.track,
        &deviations,
        &StretchOptions {
            base: base.options.clone(),
            ..StretchOptions::default()
        },
        &mut |_, _| true,
    )
    .expect("fit");
    let l = set.track.sleeper_spacing_m;
    let s = Scenario {
        track: "pieringer2008".into(),
        speed_kmh: 100.0,
        flat: Some(FlatInput {
            depth_mm: 0.9,
            length_mm: 100.0,
            position_fraction_of_bay: 1.0 - 0.05 / l,
            wheel_radius_mm: None,
        }),
        deviations: Some(deviations.clone()),
        run: wheelrail::scenario::RunOptions {
            length_m: Some(7.0 * l),
            ..Default::default()
        },
        ..Scenario::default()
    };
    let mut calc = Calculator::new(set);
    g.bench_function(
        "flat over it at 100 km/h, fast model across the stretch",
        |b| b.iter(|| calc.run(black_box(&s)).expect("run")),
    );
    let nominal = Scenario {
        deviations: None,
        ..s.clone()
    };
    g.bench_function("the same run, every bay the same", |b| {
        b.iter(|| calc.run(black_box(&nominal)).expect("run"))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

//! A stretch of non-identical bays: the stretch fit of one voided sleeper
//! on pieringer2008 (receptance of the disturbed track at every 1 cm
//! section plus the periodic half bay, and the common-pole vector fit) at
//! ±3 bays and at the automatic N (4), with the shipped set's options; and
//! the paper's flat centred over the voided sleeper at 100 km/h on the
//! fast model across the stretch (`Calculator::run`, 7 bays), against the
//! same run on the periodic track. Then the page's default track,
//! correa2012-table1, with one voided sleeper at the automatic N: the poles
//! placed from every 4th stretch section (the default) against every
//! section throughout (`pole_section_stride` 1), each printing the
//! worst section's error so that the speed is seen with what it costs; and
//! the page worker's fit, from the set it holds (`generate_stretch_from`,
//! the periodic fit not repeated).

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use wheelrail::coefficients::stretch::STRETCH_POLE_SECTION_STRIDE;
use wheelrail::coefficients::{StretchOptions, generate_stretch, generate_stretch_from};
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

    let correa = shipped_set("correa2012-table1");
    let mut g = c.benchmark_group("stretch fit of the page's default track");
    g.sample_size(10);
    for stride in [STRETCH_POLE_SECTION_STRIDE, 1] {
        let options = StretchOptions {
            base: correa.options.clone(),
            pole_section_stride: stride,
            ..StretchOptions::default()
        };
        let set =
            generate_stretch(&correa.track, &deviations, &options, &mut |_, _| true).expect("fit");
        let st = set.stretch.as_ref().expect("stretch");
        // The worst magnitude error from 100 Hz up over every section, periodic and stretch, dB
        // (the figure `wheelrail fit --deviations` prints).
        let worst = set
            .errors
            .iter()
            .chain(&st.errors)
            .flat_map(|e| e.bands.iter())
            .filter(|b| b.f_lo_hz >= 100.0)
            .filter_map(|b| b.stats.as_ref().map(|s| s.mag_max_db))
            .fold(0.0_f64, f64::max);
        println!(
            "correa2012-table1, one voided sleeper, poles from every {stride} stretch section(s): \
             N = {}, order {}, {} sections, worst from 100 Hz {worst:.3} dB",
            st.bays_each_side,
            set.order,
            st.sections_x_m.len()
        );
        g.bench_function(
            format!("correa2012-table1, one voided sleeper, poles from every {stride}"),
            |b| {
                b.iter(|| {
                    generate_stretch(
                        &correa.track,
                        &deviations,
                        black_box(&options),
                        &mut |_, _| true,
                    )
                    .expect("fit")
                })
            },
        );
    }
    // What the page's worker runs: the stretch from the set it holds (its
    // periodic fit not repeated), the default stride.
    let options = StretchOptions {
        base: correa.options.clone(),
        ..StretchOptions::default()
    };
    g.bench_function(
        "correa2012-table1, one voided sleeper, from the page's set (as the worker)",
        |b| {
            b.iter(|| {
                generate_stretch_from(&correa, &deviations, black_box(&options), &mut |_, _| true)
                    .expect("fit")
            })
        },
    );
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

//! One run on the FE reference and on the fast model, side by side (issue
//! #6: the fast model should be ≥ 100× faster): pieringer2008, W = 117.7 kN,
//! m_w = 592.5 kg, the paper's flat (d = 0.9 mm, l = 100 mm) over a sleeper
//! after a two-bay run-in, 4 bays at 100 km/h. Fast model: the shipped
//! vector fit on the default form, track set-up included; reference: the
//! default options (24 elements per bay, 40 margin bays, Δt = 10 µs),
//! meshing and factorisation included.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use wheelrail::fixtures::{pieringer_flat, pieringer_run, shipped_set};
use wheelrail::reference::{ReferenceOptions, simulate_reference};
use wheelrail::simulate::moving::{MovingTrack, Run, TrackForm, kmh_to_m_per_s};

fn bench(c: &mut Criterion) {
    let set = shipped_set("pieringer2008");
    let track = set.track.clone();
    let l = track.sleeper_spacing_m;
    let fit = set.track_fit();
    let run = Run {
        output_step_m: 1e-3,
        ..pieringer_run(kmh_to_m_per_s(100.0), 4.0 * l, pieringer_flat(2.0 * l))
    };
    let mut g = c.benchmark_group("flat 0.9 x 100 mm, 4 bays at 100 km/h, pieringer2008");
    g.sample_size(10);
    g.bench_function("fast model (shipped VF set, default form)", |b| {
        b.iter(|| {
            MovingTrack::new(black_box(&fit), TrackForm::default())
                .and_then(|t| t.simulate(black_box(&run)))
                .expect("run")
        })
    });
    g.bench_function("FE reference (default options)", |b| {
        b.iter(|| {
            simulate_reference(
                black_box(&track),
                black_box(&run),
                &ReferenceOptions::default(),
            )
            .expect("reference")
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

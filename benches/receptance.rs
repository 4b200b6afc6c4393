//! Receptance speed: 9 positions × 500 frequencies, as the fitter needs for
//! one track (issue: well under a second natively).

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use wheelrail::track::Track;
use wheelrail::track::fe::{FeOptions, fe_receptance};
use wheelrail::track::receptance::{
    ReceptanceProblem, SupportTruncation, linspace, periodic, truncated,
};

fn problem(id: &str) -> ReceptanceProblem {
    let track = Track::standard(id).expect("standard track");
    let l = track.sleeper_spacing_m;
    ReceptanceProblem {
        positions_m: (0..9).map(|i| i as f64 * l / 16.0).collect(),
        freq_hz: linspace(5.0, 3000.0, 500),
        track,
    }
}

fn bench(c: &mut Criterion) {
    let p = problem("correa2012-table1");
    c.bench_function("receptance analytic (infinite sum) 9 x 500", |b| {
        b.iter(|| periodic(black_box(&p)).expect("periodic"))
    });
    let mut g = c.benchmark_group("slow models");
    g.sample_size(10);
    g.bench_function("receptance analytic (auto N) 9 x 500", |b| {
        b.iter(|| truncated(black_box(&p), SupportTruncation::default()).expect("truncated"))
    });
    g.bench_function("receptance FE (60 bays, 24 el/bay) 9 x 500", |b| {
        b.iter(|| fe_receptance(black_box(&p), FeOptions::default()).expect("fe"))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

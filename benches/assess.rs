//! Weld-assessment throughput (issue #8: goal ≥ 100 welds/s per core):
//! one weld = geometry (straightedge, gradient index, both filters) plus a
//! 9-position bay sweep at one speed, on one thread, with the shipped
//! `correa2012-table1` fit on the default track form and the synthetic
//! 0.15 mm weld (1 m at 1 mm). welds/s = 1 / (time per iteration).

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use wheelrail::assess::{Criteria, GeometryOptions, assess_geometry};
use wheelrail::fixtures::{shipped_set, weld_profile};
use wheelrail::scenario::{BaySweepOptions, Scenario, TrackFacts, WeldInput, bay_sweep};
use wheelrail::simulate::moving::{MovingTrack, TrackForm};

/// CPU time of this thread, s (Linux: utime + stime of
/// /proc/thread-self/stat, 10 ms ticks), or `None` elsewhere. On a machine
/// shared with other jobs, wall time per iteration grows with the load;
/// CPU time is what one core spends.
fn thread_cpu_s() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/thread-self/stat").ok()?;
    // Fields after the ")" that closes the command name; utime, stime are 14, 15.
    let rest = stat.rsplit_once(')')?.1;
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks = f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?;
    Some(ticks / 100.0)
}

/// Welds per CPU-second over at least 3 s of CPU time.
fn cpu_rate(mut one: impl FnMut()) -> Option<f64> {
    let t0 = thread_cpu_s()?;
    let mut n = 0u32;
    while thread_cpu_s()? - t0 < 3.0 {
        one();
        n += 1;
    }
    Some(f64::from(n) / (thread_cpu_s()? - t0))
}

fn bench(c: &mut Criterion) {
    let set = shipped_set("correa2012-table1");
    let track = MovingTrack::new(&set.track_fit(), TrackForm::default()).expect("track");
    let facts = TrackFacts::of(&set);
    let profile = weld_profile("synthetic-dip-0.15mm-1mm.csv");
    let criteria = Criteria::shipped().expect("criteria");
    let geometry = GeometryOptions::default();
    let mut g = c.benchmark_group("assess one weld (1 thread)");
    g.bench_function("geometry only", |b| {
        b.iter(|| {
            assess_geometry(black_box(&profile), 120.0, &criteria, &geometry).expect("geometry")
        })
    });
    for v in [40.0, 80.0, 120.0, 300.0] {
        let sweep = BaySweepOptions::default();
        let scenario = Scenario {
            speed_kmh: v,
            weld: Some(WeldInput::inline(&profile)),
            ..Scenario::default()
        };
        let s = bay_sweep(&track, &facts, &scenario, &sweep).expect("sweep");
        let rate = cpu_rate(|| {
            let a =
                assess_geometry(black_box(&profile), v, &criteria, &geometry).expect("geometry");
            let s = bay_sweep(&track, &facts, black_box(&scenario), &sweep).expect("sweep");
            black_box((a, s));
        });
        eprintln!(
            "{v} km/h: worst {:.1} kN at {:.3}·L, {} steps over 9 runs; {} welds per CPU-second",
            s.worst_max_force_kn,
            s.worst_fraction,
            s.steps,
            rate.map_or("?".into(), |r| format!("{r:.0}"))
        );
        g.bench_function(format!("geometry + 9-position sweep at {v} km/h"), |b| {
            b.iter(|| {
                let a = assess_geometry(black_box(&profile), v, &criteria, &geometry)
                    .expect("geometry");
                let s = bay_sweep(&track, &facts, black_box(&scenario), &sweep).expect("sweep");
                (a, s)
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

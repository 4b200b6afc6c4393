//! A measured rail as it comes: 1 km of survey at 1 mm samples (1 000 001
//! points, 40 welds) in one run at 100 km/h on the shipped
//! correa2012-table1 set, its sleepers placed in the profile's own x, 1 mm
//! output decimated to the default 100 000 samples, the force events and
//! each weld assessed on its stretch: `Calculator::run`, everything the
//! CLI and the page do after reading the file. Also 100 m, the page's
//! measured case. And the profile table reader alone on 100,000 lines,
//! as a point-decimal CSV with a header and as a semicolon export with
//! decimal commas.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use wheelrail::fixtures::{shipped_set, survey_profile};
use wheelrail::irregularity::{CsvOptions, read_profile};
use wheelrail::scenario::{Calculator, Scenario, WeldInput};

fn scenario(length_mm: f64) -> Scenario {
    Scenario {
        speed_kmh: 100.0,
        weld: Some(WeldInput {
            sleeper_at_mm: Some(300.0),
            ..WeldInput::inline(&survey_profile(length_mm, 1.0, 0.0))
        }),
        ..Scenario::default()
    }
}

fn bench(c: &mut Criterion) {
    let mut calc = Calculator::new(shipped_set("correa2012-table1"));
    let mut g = c.benchmark_group("long profile at 100 km/h");
    g.sample_size(10);
    for (name, length_mm) in [("100 m", 100_000.0), ("1 km", 1_000_000.0)] {
        let s = scenario(length_mm);
        let out = calc.run(&s).expect("run");
        eprintln!(
            "{name}: {} steps, {} of {} samples kept, {} events, {} welds, peak {:.1} kN",
            out.summary.steps,
            out.layout.series_samples,
            out.layout.output_samples,
            out.events.len(),
            out.weld_sites.len(),
            out.summary.max_force_kn
        );
        g.bench_function(format!("{name}, 1 mm samples"), |b| {
            b.iter(|| calc.run(black_box(&s)).expect("run"))
        });
    }
    g.finish();
}

/// 100,000 lines of a 100 m survey at 1 mm: `x_mm,r_mm` with decimal points,
/// or `x [m];r [mm]` with decimal commas.
fn table(european: bool) -> String {
    let p = survey_profile(99_999.0, 1.0, 0.0);
    let mut text = String::from(if european {
        "x [m];r [mm]\n"
    } else {
        "x_mm,r_mm\n"
    });
    for (x, r) in p.x_mm().iter().zip(p.r_mm()) {
        let line = if european {
            format!("{:.3};{r:.6}\n", x * 1e-3).replace('.', ",")
        } else {
            format!("{x:.1},{r:.6}\n")
        };
        text.push_str(&line);
    }
    text
}

fn bench_reader(c: &mut Criterion) {
    let mut g = c.benchmark_group("profile table reader");
    g.sample_size(20);
    for (name, european) in [("csv", false), ("semicolon, decimal comma", true)] {
        let text = table(european);
        let read = read_profile(&text, &CsvOptions::default()).expect("read");
        assert_eq!(read.profile.x_mm().len(), 100_000);
        g.bench_function(format!("100,000 lines, {name}"), |b| {
            b.iter(|| read_profile(black_box(&text), &CsvOptions::default()).expect("read"))
        });
    }
    g.finish();
}

criterion_group!(benches, bench, bench_reader);
criterion_main!(benches);

//! The shipped synthetic welds in data/welds/: labels, closed-form shape,
//! acceptance band, and the filtered profiles at 1 mm and 5 mm spacing.

use std::f64::consts::PI;
use wheelrail::assess::{ToleranceBands, straightedge_1m};
use wheelrail::irregularity::{
    CsvOptions, Irregularity, MeasuredProfile, Placement, Weld, WeldAnchor, parse_profile_csv,
};

/// The documented shape (data/welds/README.md): r = −e·S(x) + d·D(x), mm.
fn shape(x: f64, d: f64, e: f64) -> f64 {
    let s = if (100.0..=450.0).contains(&x) {
        (PI * (x - 100.0) / 350.0).sin().powi(2)
    } else {
        0.0
    };
    let dd = if (400.0..=540.0).contains(&x) {
        0.5 * (1.0 - (PI * (x - 400.0) / 140.0).cos())
    } else if x > 540.0 && x <= 620.0 {
        0.5 * (1.0 + (PI * (x - 540.0) / 80.0).cos())
    } else {
        0.0
    };
    -e * s + d * dd
}

/// (file, d, e, spacing, within the band)
const WELDS: [(&str, f64, f64, usize, bool); 4] = [
    ("synthetic-dip-0.10mm-1mm.csv", 0.10, 0.02, 1, true),
    ("synthetic-dip-0.15mm-1mm.csv", 0.15, 0.03, 1, true),
    ("synthetic-dip-0.15mm-5mm.csv", 0.15, 0.03, 5, true),
    ("synthetic-dip-0.35mm-fails-1mm.csv", 0.35, 0.05, 1, false),
];

fn load(name: &str) -> (String, MeasuredProfile) {
    let path = format!("{}/data/welds/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap();
    let p = parse_profile_csv(&text, &CsvOptions::default()).unwrap();
    (text, p)
}

#[test]
fn shipped_welds_match_their_labels_and_formula() {
    for (name, d, e, dx, within) in WELDS {
        let (text, p) = load(name);
        // Labelled synthetic in the name and in the first comment line.
        assert!(name.starts_with("synthetic-"));
        assert!(text.lines().next().unwrap().contains("SYNTHETIC"), "{name}");
        assert_eq!(p.x_mm().len(), 1000 / dx + 1, "{name}");
        assert_eq!(p.x_mm()[1] - p.x_mm()[0], dx as f64);
        // Printed to 1e-6 mm: matches the closed form within rounding.
        for (&x, &r) in p.x_mm().iter().zip(p.r_mm()) {
            assert!((r - shape(x, d, e)).abs() <= 5e-7, "{name} at {x}");
        }
        // Straightedge readings on the 1 m base (rail low −, rail high +):
        // dip d at 540 mm, rise e at 275 mm (for the 5 mm file 275 is a
        // sample too).
        let s = straightedge_1m(&p).unwrap();
        assert!((s.dip_low_mm + d).abs() < 1e-6, "{name}: {s:?}");
        assert!((s.peak_high_mm - e).abs() < 1e-6, "{name}: {s:?}");
        // The shipped band below 160 km/h (−0.2 / +0.3 mm) the files are
        // labelled against.
        let bands = ToleranceBands::shipped().unwrap();
        let band = bands.band_for(120.0).unwrap();
        let inside = s.dip_low_mm >= band.dip_low_min_mm && s.peak_high_mm <= band.peak_high_max_mm;
        assert_eq!(inside, within, "{name}: {s:?}");
    }
}

#[test]
fn filtered_welds_at_1mm_and_5mm_agree() {
    let place = Placement::new(0.6, 0.0, 3, 0.0).unwrap();
    // Anchor the same profile abscissa (the dip bottom, 540 mm) over the sleeper.
    let weld = |name| Weld {
        anchor: WeldAnchor::ProfileX { x_mm: 540.0 },
        ..Weld::new(load(name).1, place)
    };
    let a = Irregularity::Weld(weld(WELDS[1].0)).prepare().unwrap();
    let b = Irregularity::Weld(weld(WELDS[2].0)).prepare().unwrap();
    // Same shape at 1 mm and 5 mm: after the 25 mm filter they differ only by
    // the linear interpolation of 5 mm samples, (5 mm)²/8·max|r''| ≈ 3.6e-4 mm
    // before filtering (on the upward ramp); below 3e-4 mm (3e-7 m), measured 2.0e-7 m.
    let mut worst = 0.0f64;
    let mut deepest = 0.0f64;
    for i in 0..=2000 {
        let x = 1.3 + i as f64 * 0.0005;
        worst = worst.max((a.r_m(x) - b.r_m(x)).abs());
        deepest = deepest.max(a.r_m(x));
    }
    eprintln!("1 mm vs 5 mm filtered: worst {worst:e} m; filtered depth {deepest:e} m");
    assert!(worst < 3e-7, "{worst}");
    // The 25 mm filter shaves the 0.15 mm dip bottom by a few µm only
    // (the dip is ~200 mm long): filtered depth within [0.14, 0.15] mm.
    assert!(deepest > 0.14e-3 && deepest <= 0.15e-3, "{deepest}");
    // The dip bottom sits over the sleeper at 1.8 m; the filter moves the
    // deepest point a little towards the gentler side (the descent).
    assert!((a.r_m(1.8) - deepest).abs() < 1e-6);
    // With the default anchor (deepest point of the filtered profile) both
    // files put their deepest point over the sleeper.
    for name in [WELDS[1].0, WELDS[2].0] {
        let rail = Irregularity::Weld(Weld::new(load(name).1, place))
            .prepare()
            .unwrap();
        let (lo, hi) = rail.support_m().unwrap();
        let mut best = (0.0, f64::NEG_INFINITY);
        let n = 20000;
        for i in 0..=n {
            let x = lo + (hi - lo) * i as f64 / n as f64;
            if rail.r_m(x) > best.1 {
                best = (x, rail.r_m(x));
            }
        }
        assert!((best.0 - 1.8).abs() < 1e-3, "{name}: deepest at {}", best.0);
    }
}

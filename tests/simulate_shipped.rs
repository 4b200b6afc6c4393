//! The shipped coefficient sets (`data/fits/`) on every track path: which
//! forms accept which set, and the paper's cases on the accepted ones.
//! Printed for the report; asserted: the default form runs the shipped
//! vector-fitting sets, and a refusal is always one of the typed errors.

use crate::simulate_common;
use simulate_common::*;
use wheelrail::fixtures::shipped_set;
use wheelrail::irregularity::{Irregularity, Placement, Weld};
use wheelrail::simulate::moving::{
    MovingTrack, SimError, TrackFit, TrackForm, kmh_to_m_per_s, n_to_kn,
};

fn shipped(name: &str) -> TrackFit {
    shipped_set(name).track_fit()
}

#[test]
fn shipped_sets_on_every_path() {
    for name in [
        "correa2012-table1",
        "correa2012-table1-rfp-ga",
        "correa2012-table1-canonical",
        "pieringer2008",
        "pieringer2008-rfp-ga",
    ] {
        let fit = shipped(name);
        let l = fit.bay_m;
        for (form_name, form) in FORMS {
            let track = match MovingTrack::new(&fit, form) {
                Ok(t) => t,
                Err(e) => {
                    println!("{name} / {form_name}: refused: {e}");
                    assert!(
                        matches!(
                            e,
                            SimError::NotCommonPoles
                                | SimError::IllConditioned { .. }
                                | SimError::InterpolationDeviates { .. }
                                | SimError::UnstableInterpolation { .. }
                        ),
                        "{e:?}"
                    );
                    assert!(
                        !(name.ends_with("table1") || name.ends_with("2008"))
                            || form != TrackForm::default(),
                        "the default form must run the shipped VF set {name}"
                    );
                    // The CLI's --path paper sets (src/bin/wheelrail.rs).
                    assert!(
                        !(name == "correa2012-table1-canonical" || name == "pieringer2008")
                            || form != TrackForm::PAPER,
                        "the paper's path must run {name}"
                    );
                    continue;
                }
            };
            let flat = paper_flat(3.0 * l);
            let f = track
                .simulate(&paper_run(24.0, 5.0 * l, flat))
                .expect("flat");
            let weld = Weld::new(
                weld_profile("synthetic-dip-0.15mm-1mm.csv"),
                Placement::new(l, 0.0, 3, 1.0 - 0.1 / l).expect("placement"),
            );
            let w = track
                .simulate(&paper_run(
                    kmh_to_m_per_s(80.0),
                    6.0,
                    Irregularity::Weld(weld),
                ))
                .expect("weld");
            let peaks = peaks_after_losses(&f);
            println!(
                "{name} / {form_name}: flat 24 m/s peaks {:?} kN ({} losses); weld 80 km/h peak \
                 {:.1} kN; 6 m at 80 km/h: {} steps",
                peaks
                    .iter()
                    .map(|p| (n_to_kn(*p) * 10.0).round() / 10.0)
                    .collect::<Vec<_>>(),
                f.summary.contact_losses.len(),
                n_to_kn(w.summary.max_force_n),
                w.summary.steps
            );
            // Sanity on any accepted set: the flat impact is a few hundred kN,
            // the weld peak a little above the static load.
            assert!(peaks[0] > 200e3 && peaks[0] < 1000e3, "{name} {form_name}");
            assert!(w.summary.dynamic_increment > 0.0 && w.summary.dynamic_increment < 1.0);
        }
    }
}

/// The canonical form's stability check finds the largest real part of the
/// frozen system's eigenvalues from its characteristic polynomial (the
/// page's module carries no eigenvalue decomposition): against the
/// balanced Schur decomposition of the same frozen matrix (nalgebra), on
/// the shipped sets the paper's path runs and on the per-section RFP fits,
/// at 41 points over the bay. Tolerance: 1e-6 of the largest |λ| (the
/// polynomial's roots carry round-off of about 1e-12 of |λ|; the Schur
/// iteration on a matrix spanning orders of magnitude, more).
#[test]
fn the_stability_check_matches_a_schur_decomposition() {
    use nalgebra::DMatrix;
    for name in [
        "correa2012-table1-canonical",
        "pieringer2008",
        "correa2012-table1-rfp-ga",
    ] {
        let fit = shipped(name);
        let Ok(track) = MovingTrack::new(&fit, TrackForm::PAPER) else {
            // A refused set was refused by this very check or an earlier
            // one (see above); nothing to compare.
            continue;
        };
        let n = track.dim();
        for k in 0..=40 {
            let x = fit.bay_m * k as f64 / 40.0;
            let ss = track.frozen_state_space(x);
            let mut a = DMatrix::from_fn(n, n, |i, j| ss.a[i][j]);
            // Balance by powers of 2 (exact), as a Schur decomposition of a
            // companion matrix needs.
            for _ in 0..100 {
                for i in 0..n {
                    let c: f64 = (0..n).filter(|&j| j != i).map(|j| a[(j, i)].abs()).sum();
                    let r: f64 = (0..n).filter(|&j| j != i).map(|j| a[(i, j)].abs()).sum();
                    if c > 0.0 && r > 0.0 {
                        let f = 2f64.powi(((r / c).log2() / 2.0).round() as i32);
                        for j in 0..n {
                            a[(i, j)] /= f;
                            a[(j, i)] *= f;
                        }
                    }
                }
            }
            let ev = a.complex_eigenvalues();
            let schur = ev.iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max);
            let scale = ev.iter().map(|z| z.norm()).fold(0.0, f64::max);
            let got = track.frozen_max_real_part(x).expect("roots");
            assert!(
                (got - schur).abs() < 1e-6 * scale,
                "{name} at x = {x} m: {got} vs Schur {schur} rad/s (|λ| up to {scale})"
            );
        }
        println!("{name}: the canonical form's stability check agrees with Schur");
    }
}

//! The shipped coefficient sets (`data/fits/`) on every track path: which
//! forms accept which set, and the paper's cases on the accepted ones.
//! Printed for the report; asserted: the default form runs the shipped
//! vector-fitting sets, and a refusal is always one of the typed errors.

mod simulate_common;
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

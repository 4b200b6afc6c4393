//! The receptance matrix between two wheel contacts 2.5 m apart on
//! `pieringer2008`, the leading wheel at several places in the bay: the
//! closed form against the point receptance (its diagonal), against the FE
//! track (the crate's analytic-vs-FE tolerances), reciprocity, and the
//! static limit against the static superposition.

use crate::track_common;
use track_common::{FE_HIGH_TOL, FE_LOW_TOL, FE_SPLIT_HZ, problem, rel};
use wheelrail::track::Track;
use wheelrail::track::fe::FeOptions;
use wheelrail::track::matrix::{
    MatrixProblem, fe_matrix, fe_static_flexibility, periodic_matrix, periodic_matrix_unmirrored,
    static_flexibility,
};
use wheelrail::track::receptance::{linspace, periodic};

fn matrix_problem(track: &Track, freq_hz: Vec<f64>) -> MatrixProblem {
    let l = track.sleeper_spacing_m;
    MatrixProblem {
        track: track.clone(),
        offsets_m: vec![0.0, 2.5],
        // Over a sleeper, a quarter and mid-bay, in bay 5 (the trailing
        // contact is then in another bay at another place in it).
        positions_m: vec![5.0 * l, 5.25 * l, 5.5 * l],
        freq_hz,
    }
}

/// The diagonal of the closed-form matrix is the periodic track's point
/// receptance, an independent formula (a contour integral) for the same
/// quantity; and the matrix is symmetric entry by entry, both triangles
/// computed.
#[test]
fn diagonal_is_the_point_receptance_and_the_matrix_is_reciprocal() {
    let track = Track::standard("pieringer2008").expect("track");
    let freq = linspace(20.0, 3000.0, 60);
    let mp = matrix_problem(&track, freq.clone());
    let m = periodic_matrix_unmirrored(&mp).expect("matrix");
    let (mut diag, mut recip) = (0.0f64, 0.0f64);
    for (p, &x) in mp.positions_m.iter().enumerate() {
        let contacts = mp.contacts_m(x);
        let point = periodic(&problem(&track, contacts.clone(), freq.clone())).expect("point");
        for (k, a) in m.alpha[p].iter().enumerate() {
            for i in 0..2 {
                diag = diag.max(rel(a[(i, i)], point.alpha[i][k]));
            }
            recip = recip.max(rel(a[(0, 1)], a[(1, 0)]));
        }
    }
    println!("diagonal vs point receptance {diag:.2e}, reciprocity {recip:.2e}");
    // Two closed forms of one quantity: round-off of the geometric sums.
    assert!(diag < 1e-9, "diagonal {diag:.2e}");
    assert!(recip < 1e-9, "reciprocity {recip:.2e}");
}

/// The closed form against the FE track over the band, each entry: the
/// magnitude error below and above the split (the point receptance's
/// tolerances, `track_common`), and the phase error of the transfer entry,
/// which carries the delay of the bending waves over 2.5 m.
#[test]
fn closed_form_matches_the_fe_track_over_the_band() {
    let track = Track::standard("pieringer2008").expect("track");
    let freq = linspace(20.0, 3000.0, 40);
    let mp = matrix_problem(&track, freq.clone());
    let a = periodic_matrix(&mp).expect("analytic");
    let fe = fe_matrix(&mp, FeOptions::default()).expect("fe");
    for (i, j) in [(0, 0), (1, 1), (0, 1)] {
        let (mut low, mut high, mut phase) = (0.0f64, 0.0f64, 0.0f64);
        for p in 0..mp.positions_m.len() {
            for ((x, y), &f) in a.entry(p, i, j).iter().zip(fe.entry(p, i, j)).zip(&freq) {
                let e = (x.norm() / y.norm() - 1.0).abs();
                let dphi = (x / y).arg().abs();
                if f < FE_SPLIT_HZ {
                    low = low.max(e);
                } else {
                    high = high.max(e);
                }
                phase = phase.max(dphi);
            }
        }
        println!(
            "α{}{}: |α| error {low:.2e} below {FE_SPLIT_HZ} Hz, {high:.2e} above; phase {:.2}°",
            i + 1,
            j + 1,
            phase.to_degrees()
        );
        assert!(low < FE_LOW_TOL, "α{i}{j} low {low:.2e}");
        assert!(high < FE_HIGH_TOL, "α{i}{j} high {high:.2e}");
        // The FE phase error of a wave over 2.5 m (h² convergence of the
        // wavenumber): a few degrees at 3 kHz.
        assert!(phase < 0.1, "α{i}{j} phase {:.2}°", phase.to_degrees());
    }
    // The FE matrix is reciprocal too (a symmetric D(ω)).
    for row in &fe.alpha {
        for m in row {
            assert!(rel(m[(0, 1)], m[(1, 0)]) < 1e-9);
        }
    }
}

/// The static limit: the closed form at 0.05 Hz, the static superposition
/// and the FE track's K⁻¹ give the same flexibility matrix, and the
/// transfer flexibility is a real fraction of the point one.
#[test]
fn static_limit_is_the_static_superposition() {
    let track = Track::standard("pieringer2008").expect("track");
    let mp = matrix_problem(&track, vec![0.05]);
    let a = periodic_matrix(&mp).expect("analytic");
    for (p, &x) in mp.positions_m.iter().enumerate() {
        let contacts = mp.contacts_m(x);
        let s = static_flexibility(&track, &contacts, 80).expect("static");
        let fe = fe_static_flexibility(&track, &contacts, FeOptions::default()).expect("fe");
        // Errors relative to the point flexibility √(F_ii F_jj): the
        // transfer entry is a few per cent of it, and every error is a
        // fraction of the point value.
        let scale = |i: usize, j: usize| (s[(i, i)].norm() * s[(j, j)].norm()).sqrt();
        for i in 0..2 {
            for j in 0..2 {
                let dyn_ = a.alpha[p][0][(i, j)];
                // 0.05 Hz is 4e-4 of the track's first resonance: the
                // dynamic part is (f/f_0)² ~ 1e-7, the damping's phase
                // ~ 1e-4, of the point value.
                let e_dyn = (dyn_ - s[(i, j)]).norm() / scale(i, j);
                assert!(e_dyn < 1e-3, "({i},{j}): {dyn_} vs {}", s[(i, j)]);
                let e_re = (dyn_.re - s[(i, j)].re).abs() / scale(i, j);
                assert!(e_re < 1e-5, "({i},{j}) real: {dyn_} vs {}", s[(i, j)]);
                // The FE mesh is exact statically for the Timoshenko beam
                // with a node under each load; 60 bays of rail either side.
                let e_fe = (fe[(i, j)] - s[(i, j)]).norm() / scale(i, j);
                assert!(e_fe < 1e-6, "({i},{j}) FE {} vs {}", fe[(i, j)], s[(i, j)]);
                println!(
                    "({i},{j}) at x = {x:.3} m: 0.05 Hz {e_dyn:.1e} (real {e_re:.1e}), FE {e_fe:.1e}"
                );
            }
        }
        let ratio = s[(0, 1)].re / s[(0, 0)].re;
        println!(
            "x = {x:.3} m: F = [{:.4e} {:.4e}; {:.4e} {:.4e}] m/N",
            s[(0, 0)].re,
            s[(0, 1)].re,
            s[(1, 0)].re,
            s[(1, 1)].re
        );
        assert!(ratio.abs() < 0.2, "transfer/point {ratio}");
    }
}

//! Vector fitting: recovery of known poles and residues from synthetic data.

use crate::fit_common;

use fit_common::{known_model, lines, sample};
use wheelrail::C64;
use wheelrail::fit::{
    BayModel, FitOptions, FitStatus, InitialPoles, Method, OrderSelection, PoleResidueModel,
    VectorFitOptions, fit,
};

/// Poles with their original index, sorted for matching.
type Indexed<T> = Vec<(T, usize)>;

/// Sorted poles (real ones by value, pairs by imaginary part) for matching.
fn sorted(m: &PoleResidueModel) -> (Indexed<f64>, Indexed<[f64; 2]>) {
    let mut r: Vec<(f64, usize)> = m.real_poles.iter().cloned().zip(0..).collect();
    r.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut p: Vec<([f64; 2], usize)> = m.pair_poles.iter().cloned().zip(0..).collect();
    p.sort_by(|a, b| a.0[1].total_cmp(&b.0[1]));
    (r, p)
}

/// Worst relative pole and residue errors (value, description).
fn recovery_errors(
    fitted: &PoleResidueModel,
    truth: &PoleResidueModel,
) -> (f64, String, f64, String) {
    let (fr, fp) = sorted(fitted);
    let (tr, tp) = sorted(truth);
    assert_eq!(fr.len(), tr.len(), "number of real poles");
    assert_eq!(fp.len(), tp.len(), "number of pole pairs");
    let (mut pe, mut pw) = (0.0, String::new());
    let (mut re, mut rw) = (0.0, String::new());
    for (&(a, ia), &(b, ib)) in fr.iter().zip(&tr) {
        let e = (a - b).abs() / b.abs();
        if e > pe {
            pe = e;
            pw = format!("real pole {ib} ({b:.6e} rad/s)");
        }
        for j in 0..truth.n_sections() {
            let (x, y) = (fitted.sections[j].real[ia], truth.sections[j].real[ib]);
            let e = (x - y).abs() / y.abs();
            if e > re {
                re = e;
                rw = format!("section {j}, real pole {ib}");
            }
        }
    }
    for (&(a, ia), &(b, ib)) in fp.iter().zip(&tp) {
        let e = (C64::new(a[0], a[1]) - C64::new(b[0], b[1])).norm() / C64::new(b[0], b[1]).norm();
        if e > pe {
            pe = e;
            pw = format!("pair {ib} ({:.1} Hz)", b[1] / (2.0 * std::f64::consts::PI));
        }
        for j in 0..truth.n_sections() {
            let x = fitted.sections[j].pairs[ia];
            let y = truth.sections[j].pairs[ib];
            let e =
                (C64::new(x[0], x[1]) - C64::new(y[0], y[1])).norm() / C64::new(y[0], y[1]).norm();
            if e > re {
                re = e;
                rw = format!("section {j}, pair {ib}");
            }
        }
    }
    (pe, pw, re, rw)
}

fn shared(model: &BayModel) -> &PoleResidueModel {
    match model {
        BayModel::SharedPoles(m) => m,
        BayModel::PerSection(_) => panic!("vector fitting must share poles"),
    }
}

/// Relative recovery tolerance for poles and residues from exact rational
/// data: VF converges to the true poles up to rounding amplified by the
/// conditioning of the LS problems (~1e4 here across a 60:1 frequency
/// spread and 14 poles), so 1e-8 leaves margin above ~1e-12 observed.
const RECOVERY_TOL: f64 = 1e-8;

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test::wasm_bindgen_test)]
fn recovers_known_poles_and_residues() {
    let truth = known_model(4);
    let freqs = lines(401, 4000.0);
    let problem = sample(&truth, &freqs);
    let opts = FitOptions {
        method: Method::VectorFitting(VectorFitOptions {
            max_iterations: 50,
            pole_tolerance: 1e-13,
            initial_poles: None,
        }),
        order: OrderSelection::Fixed { order: 14 },
        ..FitOptions::default()
    };
    let report = fit(&problem, &opts).unwrap();
    let m = shared(&report.model);
    assert!(m.max_real_part() < 0.0);
    let (pe, pw, re, rw) = recovery_errors(m, &truth);
    println!(
        "worst pole error {pe:.3e} at {pw}; worst residue error {re:.3e} at {rw}; status {:?} after {} iterations",
        report.status, report.iterations
    );
    assert!(pe < RECOVERY_TOL, "pole error {pe:e} at {pw}");
    assert!(re < RECOVERY_TOL, "residue error {re:e} at {rw}");
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test::wasm_bindgen_test)]
fn unstable_initial_poles_end_stable_and_recover() {
    let truth = known_model(3);
    let freqs = lines(301, 4000.0);
    let problem = sample(&truth, &freqs);
    // Seven pairs in the right half-plane, 30 Hz … 3.5 kHz.
    let pairs: Vec<[f64; 2]> = (0..7)
        .map(|q| {
            let w = 2.0 * std::f64::consts::PI * 30.0 * (3500.0_f64 / 30.0).powf(q as f64 / 6.0);
            [0.05 * w, w]
        })
        .collect();
    let opts = FitOptions {
        method: Method::VectorFitting(VectorFitOptions {
            max_iterations: 60,
            pole_tolerance: 1e-13,
            initial_poles: Some(InitialPoles {
                real: vec![],
                pairs,
            }),
        }),
        order: OrderSelection::Fixed { order: 14 },
        ..FitOptions::default()
    };
    let report = fit(&problem, &opts).unwrap();
    let m = shared(&report.model);
    assert!(m.max_real_part() < 0.0, "max Re p = {}", m.max_real_part());
    let (pe, pw, re, rw) = recovery_errors(m, &truth);
    println!(
        "from unstable start: worst pole error {pe:.3e} at {pw}; residue {re:.3e} at {rw}; {:?}",
        report.status
    );
    assert!(pe < RECOVERY_TOL && re < RECOVERY_TOL);
    assert_eq!(report.status, FitStatus::Converged);
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test::wasm_bindgen_test)]
fn fits_a_hysteretic_lumped_bay_with_shared_poles() {
    /// Required by the issue.
    const STATIC_TOL_PCT: f64 = 0.5;
    /// Required by the issue.
    const MAG_TOL_DB: f64 = 1.0;
    let track = fit_common::LumpedTrack::hysteretic();
    let freqs = fit_common::log_lines(300, 2.0, 3000.0);
    let problem = track.problem(&freqs, 9);
    let report = fit(&problem, &FitOptions::default()).unwrap();
    let m = shared(&report.model);
    assert_eq!(m.n_sections(), 9);
    assert!(m.max_real_part() < 0.0);
    println!(
        "auto order {} (trials {:?}), {:?} after {} iterations",
        report.order,
        report
            .order_trials
            .iter()
            .map(|t| (t.order, t.max_db))
            .collect::<Vec<_>>(),
        report.status,
        report.iterations
    );
    for (j, s) in report.sections.iter().enumerate() {
        let st = s.static_fit.as_ref().unwrap();
        let db = fit_common::worst_mag_db(s);
        println!(
            "section {j}: static {:.1e} %, max |mag err| {db:.3} dB, max |phase err| {:.2}°",
            st.error_pct,
            s.overall.as_ref().unwrap().phase_max_deg
        );
        assert!(st.error_pct.abs() < STATIC_TOL_PCT);
        assert!(st.phase_forced_zero);
        assert!(db < MAG_TOL_DB);
    }
}

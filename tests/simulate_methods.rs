//! Integration methods on the moving-wheel model: RK4 and Dopri5 agree,
//! the default tolerance is accurate, and contact loss / re-contact
//! instants are located to better than 1e-6 s.

use crate::simulate_common;
use simulate_common::*;
use wheelrail::irregularity::Irregularity;
use wheelrail::simulate::integrate::Method;
use wheelrail::simulate::moving::{MovingTrack, Run, SimResult, default_method};

/// The 2 mm × 150 mm flat over the sleeper at 1.8 m, 24 m/s, 3 m run:
/// two losses of contact and a 550 kN impact, the hardest case here.
fn flat_case(method: Method) -> Run {
    let mut run = paper_run(24.0, 5.0 * BAY_M, paper_flat(3.0 * BAY_M));
    run.method = method;
    run
}

/// Loss and re-contact times, in order.
fn event_times(res: &SimResult) -> Vec<f64> {
    res.summary
        .contact_losses
        .iter()
        .flat_map(|l| [Some(l.start_t_s), l.end_t_s])
        .flatten()
        .collect()
}

/// Worst |difference| of the force series, N.
fn max_force_diff(a: &SimResult, b: &SimResult) -> f64 {
    assert_eq!(a.series.len(), b.series.len());
    a.series
        .force_n
        .iter()
        .zip(&b.series.force_n)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// Reference: Dopri5 at rtol 1e-11, atol 1e-14 m (converged: it agrees with
/// rtol 1e-10 to ~1e-2 N and 1e-9 s).
const REFERENCE: Method = Method::Dopri5 {
    rtol: 1e-11,
    atol: 1e-14,
    h_max: None,
};

#[test]
fn rk4_dopri5_and_a_tight_reference_agree_on_every_path() {
    let fit = table1_fit();
    for (name, form) in FORMS {
        let track = MovingTrack::new(fit, form).expect("track");
        let reference = track.simulate(&flat_case(REFERENCE)).expect("reference");
        let t_ref = event_times(&reference);
        let peak = reference.summary.max_force_n;
        for (label, method, force_tol, event_tol) in [
            // Default Dopri5 (rtol 1e-7, atol 1e-10 m): force within 2e-5 of
            // the 550 kN peak (≈ 11 N; measured ≈ 5 N), events within 1e-7 s
            // (measured ≈ 1e-8 s).
            ("dopri5 default", default_method(), 2e-5, 1e-7),
            // RK4 at 10 µs (12 500 steps): global error O(dt⁴), measured
            // ≈ 0.5 N and 1e-9 s; the same bounds.
            ("rk4 10 µs", Method::Rk4 { dt: 1e-5 }, 2e-5, 1e-7),
            // A looser Dopri5 (rtol 1e-6, atol 1e-9 m) still meets the
            // brief's 1e-6 s on the events; force within 2e-4 of the peak.
            (
                "dopri5 1e-6",
                Method::Dopri5 {
                    rtol: 1e-6,
                    atol: 1e-9,
                    h_max: None,
                },
                2e-4,
                1e-6,
            ),
        ] {
            let res = track.simulate(&flat_case(method)).expect("run");
            let t = event_times(&res);
            assert_eq!(t.len(), t_ref.len(), "{name} {label}: number of events");
            let dt = t
                .iter()
                .zip(&t_ref)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            let df = max_force_diff(&res, &reference);
            println!(
                "{name} {label}: max |Δf| {df:.3} N ({:.1e} of the peak), max |Δt_event| {dt:.2e} s, \
                 {} steps, {} rhs (reference {} steps)",
                df / peak,
                res.summary.steps,
                res.summary.rhs_evals,
                reference.summary.steps
            );
            assert!(df < force_tol * peak, "{name} {label}: Δf {df}");
            assert!(dt < event_tol, "{name} {label}: Δt {dt}");
        }
    }
}

#[test]
fn rk4_converges_at_fourth_order_on_the_smooth_track() {
    // Error against the reference at dt, dt/2 on the smooth rail (no
    // events, a smooth RHS with the spline form): ratio ≈ 2⁴ = 16; accept
    // 10–25 (the error is measured on sampled outputs, dense-output error
    // included).
    let fit = table1_fit();
    let track = MovingTrack::new(fit, FORMS[1].1).expect("track");
    let mut run = paper_run(36.0, 4.0 * BAY_M, Irregularity::None);
    run.method = REFERENCE;
    let reference = track.simulate(&run).expect("reference");
    let err = |dt: f64| {
        let mut r = run.clone();
        r.method = Method::Rk4 { dt };
        let res = track.simulate(&r).expect("rk4");
        res.series
            .rail_m
            .iter()
            .zip(&reference.series.rail_m)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    };
    let (e1, e2) = (err(4e-5), err(2e-5));
    println!(
        "rk4 smooth: err(40 µs) {e1:.3e} m, err(20 µs) {e2:.3e} m, ratio {:.1}",
        e1 / e2
    );
    assert!(e1 / e2 > 10.0 && e1 / e2 < 25.0, "ratio {}", e1 / e2);
}

#[test]
fn contact_instants_are_bracketed_to_a_microsecond() {
    // Each located loss (re-contact) lies between a time 1 µs before, with
    // contact (no contact), and 1 µs after, without (with): two probe runs
    // end at t_e ∓ 1 µs and their final sample is read.
    let fit = table1_fit();
    let track = MovingTrack::new(fit, FORMS[1].1).expect("track");
    let run = flat_case(default_method());
    let res = track.simulate(&run).expect("run");
    let v = run.speed_m_per_s;
    let force_at = |t: f64| {
        let mut probe = run.clone();
        probe.length_m = t * v;
        probe.output_step_m = probe.length_m; // samples at 0 and at the end
        let p = track.simulate(&probe).expect("probe");
        let n = p.series.len();
        assert!((p.series.t_s[n - 1] - t).abs() < 1e-12);
        p.series.force_n[n - 1]
    };
    assert!(!res.summary.contact_losses.is_empty());
    for (i, loss) in res.summary.contact_losses.iter().enumerate() {
        for (t_e, falling) in [(loss.start_t_s, true), (loss.end_t_s.unwrap(), false)] {
            let (before, after) = (force_at(t_e - 1e-6), force_at(t_e + 1e-6));
            println!("event {i} at {t_e:.9} s: force {before:.3} N before, {after:.3} N after");
            if falling {
                assert!(
                    before > 0.0 && after == 0.0,
                    "loss {i} at {t_e}: {before} {after}"
                );
            } else {
                assert!(
                    before == 0.0 && after > 0.0,
                    "re-contact {i} at {t_e}: {before} {after}"
                );
            }
        }
    }
}

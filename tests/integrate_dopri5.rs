//! Adaptive Dormand–Prince 5(4): tolerance proportionality, dense output,
//! sampling independence, statuses and errors.

use wheelrail::simulate::integrate::{
    IntegrateError, Method, OdeSystem, OutputGrid, Solver, SolverOptions, Status, Stop, solve,
};

/// x'' + 2ζω x' + ω² x = 0 as y = [x, v].
struct Damped {
    omega: f64,
    zeta: f64,
}

impl Damped {
    fn new() -> Self {
        Self {
            omega: 2.0 * std::f64::consts::PI,
            zeta: 0.05,
        }
    }
    /// Analytic solution for x(0) = 1, v(0) = 0.
    fn exact(&self, t: f64) -> [f64; 2] {
        let a = self.zeta * self.omega;
        let wd = self.omega * (1.0 - self.zeta * self.zeta).sqrt();
        let e = (-a * t).exp();
        [
            e * ((wd * t).cos() + a / wd * (wd * t).sin()),
            -e * self.omega * self.omega / wd * (wd * t).sin(),
        ]
    }
}

impl OdeSystem for Damped {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) {
        dy[0] = y[1];
        dy[1] = -2.0 * self.zeta * self.omega * y[1] - self.omega * self.omega * y[0];
    }
}

/// Worst error of x over dense-output samples every 0.01 s on [0, 5] s
/// (5 periods), with atol = rtol (the states are O(1)).
fn dense_error(tol: f64) -> (f64, u64) {
    let mut sys = Damped::new();
    let sol = solve(
        &mut sys,
        0.0,
        &[1.0, 0.0],
        5.0,
        Method::Dopri5 {
            rtol: tol,
            atol: tol,
            h_max: None,
        },
        SolverOptions::default(),
        0.01,
    )
    .unwrap();
    assert_eq!(sol.status, Status::Completed);
    assert_eq!(sol.t.len(), 501);
    let mut worst = 0.0f64;
    for (k, &t) in sol.t.iter().enumerate() {
        let ex = sys.exact(t);
        worst = worst.max((sol.state(k)[0] - ex[0]).abs());
    }
    (worst, sol.stats.accepted_steps)
}

#[test]
fn dopri5_error_scales_with_tolerance() {
    let tols = [1e-4, 1e-6, 1e-8, 1e-10];
    let res: Vec<(f64, u64)> = tols.iter().map(|&t| dense_error(t)).collect();
    eprintln!("dopri5 (error, steps) per tol {tols:?}: {res:?}");
    for (i, &(err, _)) in res.iter().enumerate() {
        // Global error over 5 periods stays below 5× the tolerance (measured
        // 2.2–2.4×): the controller bounds the local error per step, which
        // accumulates over the run.
        assert!(err < 5.0 * tols[i], "tol {} err {err}", tols[i]);
    }
    for w in res.windows(2) {
        // Tolerance 100× smaller → error smaller by a factor in [50, 200]
        // (measured 101–106: the error is proportional to the tolerance).
        let r = w[0].0 / w[1].0;
        assert!((50.0..200.0).contains(&r), "ratio {r}: {res:?}");
        // And costs more steps: about 100^{1/5} ≈ 2.5× per decade pair.
        assert!(w[1].1 > w[0].1);
    }
}

#[test]
fn default_method_is_accurate() {
    // Method::default() (rtol 1e-6, atol 1e-9): worst error below 5e-6 over 5
    // periods (measured 6.9e-7, 165 steps).
    let mut sys = Damped::new();
    let sol = solve(
        &mut sys,
        0.0,
        &[1.0, 0.0],
        5.0,
        Method::default(),
        SolverOptions::default(),
        0.01,
    )
    .unwrap();
    let mut worst = 0.0f64;
    for (k, &t) in sol.t.iter().enumerate() {
        worst = worst.max((sol.state(k)[0] - sys.exact(t)[0]).abs());
    }
    eprintln!("default: worst {worst:e}, {:?}", sol.stats);
    assert!(worst < 5e-6, "worst {worst}");
}

#[test]
fn output_sampling_does_not_change_the_steps() {
    let run = |grid: Option<OutputGrid>| {
        let mut sys = Damped::new();
        let mut s = Solver::new(
            &mut sys,
            0.0,
            &[1.0, 0.0],
            Method::default(),
            SolverOptions::default(),
        )
        .unwrap();
        s.set_output_grid(grid).unwrap();
        let mut n = 0usize;
        let stop = s.advance(&mut sys, 3.0, |_, _, _| n += 1).unwrap();
        assert_eq!(stop, Stop::Reached);
        (s.stats(), s.y().to_vec(), n)
    };
    let (a, ya, na) = run(None);
    let (b, yb, nb) = run(Some(OutputGrid {
        t_first: 0.0,
        dt: 1e-4,
    }));
    assert_eq!(na, 0);
    assert_eq!(nb, 30_001);
    // Identical step sequence and final state, bit for bit (same code path).
    assert_eq!(a, b);
    assert_eq!(ya, yb);
    // Far fewer steps than samples.
    assert!(a.accepted_steps < 1000, "{a:?}");
}

#[test]
fn max_steps_is_a_status() {
    let mut sys = Damped::new();
    let opts = SolverOptions {
        max_steps: 5,
        ..SolverOptions::default()
    };
    let sol = solve(
        &mut sys,
        0.0,
        &[1.0, 0.0],
        100.0,
        Method::default(),
        opts,
        0.1,
    )
    .unwrap();
    match sol.status {
        Status::MaxSteps { t } => assert!(t > 0.0 && t < 100.0),
        s => panic!("expected MaxSteps, got {s:?}"),
    }
    assert_eq!(sol.stats.accepted_steps, 5);
}

#[test]
fn invalid_options_are_typed_errors() {
    let mut sys = Damped::new();
    let bad = |m: Method, o: SolverOptions| {
        Solver::new(&mut Damped::new(), 0.0, &[1.0, 0.0], m, o).unwrap_err()
    };
    let d = SolverOptions::default();
    assert!(matches!(
        bad(Method::Rk4 { dt: 0.0 }, d),
        IntegrateError::InvalidOption { field: "dt", .. }
    ));
    assert!(matches!(
        bad(Method::Rk4 { dt: f64::NAN }, d),
        IntegrateError::InvalidOption { field: "dt", .. }
    ));
    assert!(matches!(
        bad(
            Method::Dopri5 {
                rtol: 0.0,
                atol: 1e-9,
                h_max: None
            },
            d
        ),
        IntegrateError::InvalidOption { field: "rtol", .. }
    ));
    assert!(matches!(
        bad(
            Method::Dopri5 {
                rtol: 1e-6,
                atol: -1.0,
                h_max: None
            },
            d
        ),
        IntegrateError::InvalidOption { field: "atol", .. }
    ));
    assert!(matches!(
        bad(
            Method::Dopri5 {
                rtol: 1e-6,
                atol: 1e-9,
                h_max: Some(f64::INFINITY)
            },
            d
        ),
        IntegrateError::InvalidOption { field: "h_max", .. }
    ));
    assert!(matches!(
        bad(
            Method::default(),
            SolverOptions {
                event_time_tol: 0.0,
                ..d
            }
        ),
        IntegrateError::InvalidOption {
            field: "event_time_tol",
            ..
        }
    ));
    assert!(matches!(
        Solver::new(&mut sys, 0.0, &[1.0], Method::default(), d).unwrap_err(),
        IntegrateError::DimensionMismatch {
            field: "y0",
            expected: 2,
            found: 1
        }
    ));
    assert!(matches!(
        Solver::new(&mut sys, 0.0, &[f64::NAN, 0.0], Method::default(), d).unwrap_err(),
        IntegrateError::NonFiniteState { .. }
    ));
    let mut s = Solver::new(&mut sys, 1.0, &[1.0, 0.0], Method::default(), d).unwrap();
    assert!(matches!(
        s.advance(&mut sys, 0.5, |_, _, _| {}).unwrap_err(),
        IntegrateError::EndBeforeStart { .. }
    ));
}

/// y' = sqrt(y − 1): NaN once y < 1 … here from the start below 1.
struct Nan;
impl OdeSystem for Nan {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) {
        dy[0] = (y[0] - 1.0).sqrt();
    }
}

/// y' = y², blows up at t = 1 for y(0) = 1.
struct Blowup;
impl OdeSystem for Blowup {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) {
        dy[0] = y[0] * y[0];
    }
}

#[test]
fn non_finite_rhs_and_blowup_are_errors_not_panics() {
    let d = SolverOptions::default();
    let e = solve(&mut Nan, 0.0, &[0.0], 1.0, Method::default(), d, 0.1).unwrap_err();
    assert!(matches!(e, IntegrateError::NonFiniteState { .. }), "{e:?}");
    let e = solve(&mut Nan, 0.0, &[0.0], 1.0, Method::Rk4 { dt: 0.1 }, d, 0.1).unwrap_err();
    assert!(matches!(e, IntegrateError::NonFiniteState { .. }), "{e:?}");
    let e = solve(&mut Blowup, 0.0, &[1.0], 2.0, Method::default(), d, 0.1).unwrap_err();
    match e {
        IntegrateError::StepSizeTooSmall { t, .. } | IntegrateError::NonFiniteState { t } => {
            // Blow-up at t = 1: the solver gives up within 1e-3 of it.
            assert!((t - 1.0).abs() < 1e-3, "t {t}")
        }
        e => panic!("unexpected {e:?}"),
    }
}

#[test]
fn method_serde_round_trip() {
    let m = Method::Dopri5 {
        rtol: 1e-6,
        atol: 1e-9,
        h_max: Some(1e-4),
    };
    let j = serde_json::to_string(&m).unwrap();
    assert_eq!(
        j,
        r#"{"kind":"dopri5","rtol":1e-6,"atol":1e-9,"h_max":0.0001}"#
    );
    assert_eq!(serde_json::from_str::<Method>(&j).unwrap(), m);
    let r: Method = serde_json::from_str(r#"{"kind":"rk4","dt":1e-5}"#).unwrap();
    assert_eq!(r, Method::Rk4 { dt: 1e-5 });
}

//! Fixed-step RK4: order of convergence on a damped harmonic oscillator.

use wheelrail::simulate::integrate::{Method, OdeSystem, SolverOptions, Status, solve};

/// x'' + 2ζω x' + ω² x = 0 as y = [x, v].
struct Damped {
    omega: f64,
    zeta: f64,
}

impl Damped {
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

/// Max-norm error over the samples (every 0.05 s to 2 s) for step dt.
fn max_error(dt: f64) -> f64 {
    let mut sys = Damped {
        omega: 2.0 * std::f64::consts::PI,
        zeta: 0.05,
    };
    let sol = solve(
        &mut sys,
        0.0,
        &[1.0, 0.0],
        2.0,
        Method::Rk4 { dt },
        SolverOptions::default(),
        0.05,
    )
    .unwrap();
    assert_eq!(sol.status, Status::Completed);
    // Only grid points that coincide with step ends: compare the final state
    // (dense output is the 3rd-order Hermite cubic, tested separately).
    let last = sol.t.len() - 1;
    assert!((sol.t[last] - 2.0).abs() < 1e-12);
    let ex = sys.exact(2.0);
    let y = sol.state(last);
    (y[0] - ex[0]).abs().max((y[1] - ex[1]).abs() / sys.omega)
}

#[test]
fn rk4_order_of_convergence_is_four() {
    // Ladder from 20 to 640 steps per period of 1 s.
    let dts: Vec<f64> = (0..6).map(|k| 0.05 / 2f64.powi(k)).collect();
    let errs: Vec<f64> = dts.iter().map(|&dt| max_error(dt)).collect();
    // Least-squares slope of log(err) against log(dt).
    let xs: Vec<f64> = dts.iter().map(|d| d.ln()).collect();
    let ys: Vec<f64> = errs.iter().map(|e| e.ln()).collect();
    let n = xs.len() as f64;
    let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    let slope = sxy / sxx;
    eprintln!("rk4 errors {errs:?}, slope {slope}");
    // Classic RK4 is 4th order: slope within ±0.2 of 4 (measured 4.01).
    assert!((slope - 4.0).abs() < 0.2, "slope {slope}, errors {errs:?}");
    // Each halving cuts the error by 16× within [12, 20] (local pairwise order ∈ [3.6, 4.3]).
    for w in errs.windows(2) {
        let r = w[0] / w[1];
        assert!((12.0..20.0).contains(&r), "ratio {r}, errors {errs:?}");
    }
}

#[test]
fn rk4_hermite_dense_output_is_third_order_accurate() {
    // Samples between step ends come from the cubic Hermite interpolant: its
    // error is O(dt⁴) locally, so at dt = 1/160 s it stays below 1e-6 (measured 7.4e-8).
    let mut sys = Damped {
        omega: 2.0 * std::f64::consts::PI,
        zeta: 0.05,
    };
    let dt = 1.0 / 160.0;
    let sol = solve(
        &mut sys,
        0.0,
        &[1.0, 0.0],
        1.0,
        Method::Rk4 { dt },
        SolverOptions::default(),
        0.0013,
    )
    .unwrap();
    let mut worst = 0.0f64;
    for (k, &t) in sol.t.iter().enumerate() {
        let ex = sys.exact(t);
        worst = worst.max((sol.state(k)[0] - ex[0]).abs());
    }
    eprintln!("rk4 dense worst error {worst:e}");
    assert!(worst < 1e-6, "worst {worst}");
    assert_eq!(sol.t.len(), (1.0f64 / 0.0013).floor() as usize + 1);
}

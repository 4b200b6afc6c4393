//! Event location on the dense output: closed-form crossing times, a Hertzian
//! impact (Eq. 7) with a closed-form contact duration, and a bouncing mass on
//! a one-sided Hertzian spring checked against energy, free flight and a fine RK4.

use wheelrail::simulate::integrate::{
    Crossing, Method, OdeSystem, OutputGrid, Solver, SolverOptions, Status, Stop, solve,
};

/// Brief: events located to better than 1e-9 s.
const EVENT_TOL_S: f64 = 1e-9;

/// Free fall x'' = −g from height x0 > 0; event g = x (ground).
struct Fall {
    g: f64,
}

impl OdeSystem for Fall {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) {
        dy[0] = y[1];
        dy[1] = -self.g;
    }
    fn event_count(&self) -> usize {
        1
    }
    fn events(&mut self, _t: f64, y: &[f64], g: &mut [f64]) {
        g[0] = y[0];
    }
}

#[test]
fn falling_body_hits_the_ground_at_sqrt_2h_over_g() {
    for method in [Method::default(), Method::Rk4 { dt: 0.01 }] {
        let mut sys = Fall { g: 9.81 };
        let h0 = 1.0;
        let mut s =
            Solver::new(&mut sys, 0.0, &[h0, 0.0], method, SolverOptions::default()).unwrap();
        let stop = s.advance(&mut sys, 2.0, |_, _, _| {}).unwrap();
        let exact = (2.0 * h0 / 9.81f64).sqrt();
        let Stop::Event(e) = stop else {
            panic!("no event: {stop:?}")
        };
        assert_eq!(e.index, 0);
        assert_eq!(e.direction, Crossing::Falling);
        // Both methods are exact on a quadratic; only the root tolerance remains.
        assert!(
            (e.t - exact).abs() < EVENT_TOL_S,
            "{method:?}: {} vs {exact}",
            e.t
        );
        assert_eq!(s.t(), e.t);
        // The returned state is on the new side (below ground) by at most v·tol.
        assert!(
            s.y()[0] <= 0.0 && s.y()[0] > -4.5 * EVENT_TOL_S,
            "{}",
            s.y()[0]
        );
    }
}

/// x'' = −ω² x, x(0) = 1: zeros at (k + ½)π/ω; event g = x.
struct Osc {
    omega: f64,
}

impl OdeSystem for Osc {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) {
        dy[0] = y[1];
        dy[1] = -self.omega * self.omega * y[0];
    }
    fn event_count(&self) -> usize {
        1
    }
    fn events(&mut self, _t: f64, y: &[f64], g: &mut [f64]) {
        g[0] = y[0];
    }
}

#[test]
fn oscillator_zero_crossings_located_to_1ns() {
    let omega = 2.0 * std::f64::consts::PI * 10.0; // 10 Hz
    let mut sys = Osc { omega };
    // Tight integration tolerance so that the state error (≈ 1e-10 → 1.6e-12 s
    // at |x'| = ω) is far below the root tolerance being tested.
    let method = Method::Dopri5 {
        rtol: 1e-11,
        atol: 1e-12,
        h_max: None,
    };
    let sol = solve(
        &mut sys,
        0.0,
        &[1.0, 0.0],
        1.0,
        method,
        SolverOptions::default(),
        0.01,
    )
    .unwrap();
    assert_eq!(sol.status, Status::Completed);
    assert_eq!(sol.events.len(), 20, "{:?}", sol.events);
    let mut worst = 0.0f64;
    for (k, e) in sol.events.iter().enumerate() {
        let exact = (k as f64 + 0.5) * std::f64::consts::PI / omega;
        worst = worst.max((e.t - exact).abs());
        let dir = if k % 2 == 0 {
            Crossing::Falling
        } else {
            Crossing::Rising
        };
        assert_eq!(e.direction, dir);
    }
    eprintln!(
        "oscillator: worst event time error {worst:e} s, {:?}",
        sol.stats
    );
    // The reported time lies on the new side within the bracket tolerance
    // (1e-9 s by default; measured 9.2e-10).
    assert!(worst < EVENT_TOL_S, "worst {worst}");
    // A tighter event_time_tol is honoured (1e-11 s → error < 1e-10 s, the
    // remainder being the integration error).
    let opts = SolverOptions {
        event_time_tol: 1e-11,
        ..SolverOptions::default()
    };
    let sol2 = solve(&mut sys, 0.0, &[1.0, 0.0], 1.0, method, opts, 0.01).unwrap();
    let worst2 = sol2
        .events
        .iter()
        .enumerate()
        .map(|(k, e)| (e.t - (k as f64 + 0.5) * std::f64::consts::PI / omega).abs())
        .fold(0.0, f64::max);
    eprintln!("oscillator: tol 1e-11 → worst {worst2:e} s");
    assert!(worst2 < 1e-10, "{worst2}");
    // Output samples stay on the grid t_k = k·0.01 across the 20 restarts,
    // each exactly once.
    assert_eq!(sol.t.len(), 101);
    for (k, &t) in sol.t.iter().enumerate() {
        assert!((t - 0.01 * k as f64).abs() < 1e-12);
    }
}

/// Mass m on a one-sided Hertzian spring (Eq. 7) under gravity g (x positive
/// down, contact when x > 0): m x'' = m g − C_H·max(x, 0)^{3/2}.
/// Event g = x (the contact compression).
struct Ball {
    m: f64,
    c_h: f64,
    g: f64,
}

impl Ball {
    fn force(&self, x: f64) -> f64 {
        if x > 0.0 {
            self.c_h * x * x.sqrt()
        } else {
            0.0
        }
    }
    /// Total energy (kinetic − gravity potential + Hertz potential 2/5 C_H δ^{5/2}).
    fn energy(&self, y: &[f64]) -> f64 {
        let d = y[0].max(0.0);
        0.5 * self.m * y[1] * y[1] - self.m * self.g * y[0] + 0.4 * self.c_h * d * d * d.sqrt()
    }
}

impl OdeSystem for Ball {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) {
        dy[0] = y[1];
        dy[1] = self.g - self.force(y[0]) / self.m;
    }
    fn event_count(&self) -> usize {
        1
    }
    fn events(&mut self, _t: f64, y: &[f64], g: &mut [f64]) {
        g[0] = y[0];
    }
}

#[test]
fn hertz_impact_contact_duration_closed_form() {
    // No gravity: the paper's wheel mass and C_H, impact speed v0 = 0.5 m/s
    // from a 0.1 mm gap. Hertz: δ_max = (5 m v0² / (4 C_H))^{2/5}, contact
    // duration T = κ·δ_max/v0 with κ = 2∫₀¹(1 − ξ^{5/2})^{−1/2} dξ
    // = (4/5)·B(2/5, 1/2) = 2.943275184324705, exit velocity −v0.
    let (m, c_h, v0, gap) = (600.0, 93.7e9, 0.5, 1e-4);
    let mut sys = Ball { m, c_h, g: 0.0 };
    let method = Method::Dopri5 {
        rtol: 1e-10,
        atol: 1e-14,
        h_max: None,
    };
    let sol = solve(
        &mut sys,
        0.0,
        &[-gap, v0],
        0.01,
        method,
        SolverOptions::default(),
        1e-3,
    )
    .unwrap();
    assert_eq!(sol.events.len(), 2, "{:?}", sol.events);
    let (hit, lose) = (sol.events[0], sol.events[1]);
    assert_eq!(hit.direction, Crossing::Rising);
    assert_eq!(lose.direction, Crossing::Falling);
    // Free flight is linear: contact at gap/v0 exactly (up to the root tolerance).
    assert!((hit.t - gap / v0).abs() < EVENT_TOL_S, "{}", hit.t);
    let d_max = (5.0 * m * v0 * v0 / (4.0 * c_h)).powf(0.4);
    let t_contact = 2.943_275_184_324_705 * d_max / v0;
    let measured = lose.t - hit.t;
    eprintln!(
        "Hertz impact: T = {measured:e} s, closed form {t_contact:e} s, diff {:e}",
        measured - t_contact
    );
    // Two event tolerances plus the integration error (rtol 1e-10 of ~1 ms).
    assert!((measured - t_contact).abs() < 3.0 * EVENT_TOL_S);
    // Elastic: exit velocity −v0 (relative 1e-8, from rtol 1e-10 over ~100 steps).
    let last = sol.state(sol.t.len() - 1);
    assert!((last[1] + v0).abs() < 1e-8 * v0, "{}", last[1]);
}

fn bounce(method: Method, t_end: f64) -> (Ball, wheelrail::simulate::integrate::Solution) {
    // 600 kg on C_H = 93.7 GN/m^1.5 dropped from 1 mm: impacts at 0.14 m/s,
    // elastic bounces every ≈ 2·14.3 ms.
    let mut sys = Ball {
        m: 600.0,
        c_h: 93.7e9,
        g: 9.81,
    };
    let sol = solve(
        &mut sys,
        0.0,
        &[-1e-3, 0.0],
        t_end,
        method,
        SolverOptions::default(),
        1e-4,
    )
    .unwrap();
    (sys, sol)
}

#[test]
fn bouncing_ball_contact_loss_and_recontact() {
    let t_end = 0.2;
    let (sys, sol) = bounce(Method::default(), t_end);
    let e0 = sys.energy(&[-1e-3, 0.0]);
    eprintln!("bouncing: {} events, {:?}", sol.events.len(), sol.stats);
    // Period ≈ 2·14.28 ms of flight + 2.57 ms of contact = 31.1 ms: 0.2 s holds
    // 6 bounces (contact/loss pairs).
    assert_eq!(sol.events.len(), 12, "{:?}", sol.events);
    for (k, e) in sol.events.iter().enumerate() {
        let dir = if k % 2 == 0 {
            Crossing::Rising
        } else {
            Crossing::Falling
        };
        assert_eq!(e.direction, dir, "event {k}");
    }
    // First contact after free fall from 1 mm: t = sqrt(2h/g).
    assert!((sol.events[0].t - (2e-3f64 / 9.81).sqrt()).abs() < EVENT_TOL_S);

    // Re-run segment by segment to inspect the state at every event.
    let mut s = Ball { ..sys };
    let mut solver = Solver::new(
        &mut s,
        0.0,
        &[-1e-3, 0.0],
        Method::default(),
        SolverOptions::default(),
    )
    .unwrap();
    let mut loss: Option<(f64, f64)> = None; // (t, v) at the last contact loss
    let mut worst_energy = 0.0f64;
    let mut worst_flight = 0.0f64;
    while let Stop::Event(e) = solver.advance(&mut s, t_end, |_, _, _| {}).unwrap() {
        let y = solver.y().to_vec();
        worst_energy = worst_energy.max(((s.energy(&y) - e0) / e0).abs());
        match e.direction {
            Crossing::Falling => loss = Some((e.t, y[1])),
            Crossing::Rising => {
                if let Some((tl, vl)) = loss {
                    // Free flight is a parabola: back at x = 0 after 2|v|/g.
                    let flight = 2.0 * vl.abs() / 9.81;
                    worst_flight = worst_flight.max(((e.t - tl) - flight).abs());
                }
            }
        }
    }
    eprintln!(
        "bouncing: worst energy drift {worst_energy:e}, worst flight-time error {worst_flight:e} s"
    );
    // Energy conserved to 2e-5 relative with default tolerances (rtol 1e-6;
    // measured 7.8e-6): the Hertz phases are the only inexact part, since the
    // steps end on the events and free flight is integrated exactly.
    assert!(worst_energy < 2e-5, "{worst_energy}");
    // Flight time from the state at loss: two root tolerances plus the state error.
    assert!(worst_flight < 5.0 * EVENT_TOL_S, "{worst_flight}");

    // Against a very fine RK4 (dt = 1 µs, 2e5 steps).
    let (_, fine) = bounce(Method::Rk4 { dt: 1e-6 }, t_end);
    let tight = Method::Dopri5 {
        rtol: 1e-10,
        atol: 1e-14,
        h_max: None,
    };
    let (_, precise) = bounce(tight, t_end);
    let worst_diff = |a: &[wheelrail::simulate::integrate::Event],
                      b: &[wheelrail::simulate::integrate::Event]| {
        assert_eq!(a.len(), b.len());
        let mut worst = 0.0f64;
        for (a, b) in a.iter().zip(b) {
            assert_eq!(a.direction, b.direction);
            worst = worst.max((a.t - b.t).abs());
        }
        worst
    };
    let default_vs_rk4 = worst_diff(&sol.events, &fine.events);
    let tight_vs_rk4 = worst_diff(&precise.events, &fine.events);
    eprintln!(
        "bouncing: worst |t − t_rk4|: default {default_vs_rk4:e} s, rtol 1e-10 {tight_vs_rk4:e} s"
    );
    // Default tolerances: the energy error (≤ 1e-5) shifts each bounce period
    // by ≈ ½·1e-5·28 ms; after 6 bounces the times drift by < 1e-6 s (measured 3.7e-7).
    assert!(default_vs_rk4 < 1e-6, "{default_vs_rk4}");
    // Tight tolerance: agreement with the fine RK4 to a few event tolerances.
    assert!(tight_vs_rk4 < 5.0 * EVENT_TOL_S, "{tight_vs_rk4}");
    // Samples every 0.1 ms, once each, through all the restarts.
    assert_eq!(sol.t.len(), 2001);
}

#[test]
fn grazing_restart_does_not_repeat_the_event() {
    // After an event the solver restarts exactly there; advancing again must
    // not report the same crossing twice.
    let mut sys = Fall { g: 9.81 };
    let mut s = Solver::new(
        &mut sys,
        0.0,
        &[1.0, 0.0],
        Method::default(),
        SolverOptions::default(),
    )
    .unwrap();
    s.set_output_grid(Some(OutputGrid {
        t_first: 0.0,
        dt: 0.1,
    }))
    .unwrap();
    let mut n = 0;
    assert!(matches!(
        s.advance(&mut sys, 2.0, |_, _, _| n += 1).unwrap(),
        Stop::Event(_)
    ));
    assert_eq!(
        s.advance(&mut sys, 2.0, |_, _, _| n += 1).unwrap(),
        Stop::Reached
    );
    assert_eq!(n, 21);
}

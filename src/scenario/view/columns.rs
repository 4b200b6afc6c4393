//! A run's charts as one array of numbers, for a front end that draws a run
//! computed elsewhere: the page draws a vehicle's run made in its worker (the
//! page's own module carries neither the run of several wheels nor a reader
//! of a whole [`Outcome`], to stay small). [`chart_columns`] packs what
//! [`super::OutcomeView`]'s force and displacement charts draw;
//! [`from_chart_columns`] gives an outcome that draws the same charts (its
//! other parts empty: the front end has them from the outcome itself).
//!
//! Layout, `n` samples and `w` wheels (none for the single wheel):
//! `[n, w, speed_kmh, max_force_kn, max_force_x_m, static_force_kn,
//! sleeper_spacing_m, layout.sleeper_x_m, max_force_wheel (−1: none),
//! flat wheel (−1: none)]`, then the `w` wheel offsets (m), then `x_m`,
//! `force_kn`, `wheel_mm`, `rail_mm`, `irregularity_mm` (`n` each), then
//! each wheel's force (kN) and each wheel's rail displacement (mm), `n`
//! each. The deviating sleepers are not carried (a vehicle of several wheels
//! runs without support deviations).

use crate::scenario::summary::WheelOut;
use crate::scenario::{Outcome, ScenarioError};

/// Numbers before the wheel offsets.
const HEAD: usize = 10;

const BAD: ScenarioError = ScenarioError::Unsupported {
    field: "chart",
    reason: "the run's chart columns are not laid out as packed (sample and wheel counts, then the columns)",
};

/// `out`'s charts packed (module docs).
pub fn chart_columns(out: &Outcome) -> Vec<f64> {
    let (s, series) = (&out.summary, &out.series);
    let w = out.wheels.len();
    let flat = out.wheels.iter().position(|w| w.flat);
    let index = |k: Option<usize>| k.map_or(-1.0, |k| k as f64);
    let mut c = vec![
        series.len() as f64,
        w as f64,
        s.speed_kmh,
        s.max_force_kn,
        s.max_force_x_m,
        s.static_force_kn,
        s.sleeper_spacing_m,
        out.layout.sleeper_x_m,
        index(s.max_force_wheel),
        index(flat),
    ];
    c.extend(out.wheels.iter().map(|w| w.offset_m));
    for col in [
        &series.x_m,
        &series.force_kn,
        &series.wheel_mm,
        &series.rail_mm,
        &series.irregularity_mm,
    ] {
        c.extend_from_slice(col);
    }
    for col in series.wheel_force_kn.iter().chain(&series.wheel_rail_mm) {
        c.extend_from_slice(col);
    }
    c
}

/// An outcome that draws the charts packed in `c` (module docs); a layout
/// that does not add up is refused (field `"chart"`).
pub fn from_chart_columns(c: &[f64]) -> Result<Outcome, ScenarioError> {
    if c.len() < HEAD || !(c[0] >= 0.0 && c[1] >= 0.0) {
        return Err(BAD);
    }
    let (n, w) = (c[0] as usize, c[1] as usize);
    let columns = if w > 0 { 5 + 2 * w } else { 5 };
    if c.len() != HEAD + w + columns * n {
        return Err(BAD);
    }
    // A wheel's index, or none (−1).
    let wheel = |v: f64| (v >= 0.0).then_some(v as usize).filter(|&k| k < w);
    let mut cols = c[HEAD + w..].chunks(n.max(1)).map(<[f64]>::to_vec);
    let mut next = || cols.next().unwrap_or_default();
    let mut out = Outcome::default();
    let s = &mut out.summary;
    s.speed_kmh = c[2];
    s.max_force_kn = c[3];
    s.max_force_x_m = c[4];
    s.static_force_kn = c[5];
    s.sleeper_spacing_m = c[6];
    out.layout.sleeper_x_m = c[7];
    s.max_force_wheel = wheel(c[8]);
    let flat = wheel(c[9]);
    out.wheels = c[HEAD..HEAD + w]
        .iter()
        .enumerate()
        .map(|(i, &offset_m)| WheelOut {
            offset_m,
            flat: flat == Some(i),
            ..WheelOut::default()
        })
        .collect();
    let series = &mut out.series;
    series.x_m = next();
    series.force_kn = next();
    series.wheel_mm = next();
    series.rail_mm = next();
    series.irregularity_mm = next();
    series.wheel_force_kn = (0..w).map(|_| next()).collect();
    series.wheel_rail_mm = (0..w).map(|_| next()).collect();
    Ok(out)
}

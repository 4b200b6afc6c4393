//! The scenario files of `tests/scenarios/` and the comparison of their
//! summaries, shared by the CLI test (`tests/scenarios.rs`) and the browser
//! test (`tests/web_scenarios.rs`).
#![allow(dead_code)]

/// Relative agreement of every number of two summaries: the same core
/// code, compiled natively and to wasm, on the same inputs; IEEE doubles in
/// both, but libm's sin/cos/pow/exp may differ in the last bit, which the
/// adaptive integrator's tolerance (1e-7) keeps far below this.
pub const SUMMARY_REL_TOL: f64 = 1e-9;

/// Absolute floor for numbers near zero (kN, mm, m): below any figure shown.
pub const SUMMARY_ABS_FLOOR: f64 = 1e-12;

macro_rules! scenario {
    ($name:literal) => {
        (
            $name,
            include_str!(concat!("../scenarios/", $name, ".json")),
            include_str!(concat!("../scenarios/expected/", $name, ".json")),
        )
    };
}

/// `(name, scenario JSON, expected summary JSON)` of every scenario file.
pub const SCENARIOS: &[(&str, &str, &str)] = &[
    scenario!("page-default"),
    scenario!("correa-weld-over-sleeper"),
    scenario!("correa-weld-quarter-bay"),
    scenario!("correa-weld-midspan"),
    scenario!("correa-rolling-circle"),
    scenario!("correa-paper-path-flat"),
    scenario!("pieringer-weld-before-sleeper"),
    scenario!("pieringer-flat-over-sleeper"),
    scenario!("pieringer-flat-midspan"),
    scenario!("pieringer-weld-and-flat"),
    scenario!("pieringer-smooth-rail"),
    scenario!("inline-profile"),
];

/// The weld files the scenarios name, relative to `tests/scenarios/`.
pub fn weld_file(name: &str) -> Result<String, String> {
    Ok(match name {
        "../../data/welds/synthetic-dip-0.15mm-5mm.csv" => {
            include_str!("../../data/welds/synthetic-dip-0.15mm-5mm.csv")
        }
        "../../data/welds/synthetic-dip-0.15mm-1mm.csv" => {
            include_str!("../../data/welds/synthetic-dip-0.15mm-1mm.csv")
        }
        "../../data/welds/synthetic-dip-0.35mm-fails-1mm.csv" => {
            include_str!("../../data/welds/synthetic-dip-0.35mm-fails-1mm.csv")
        }
        _ => return Err(format!("{name}: not one of the shipped welds")),
    }
    .to_string())
}

/// The shipped coefficient set `name` (`data/fits/<name>.json`).
pub fn fit_json(name: &str) -> &'static str {
    match name {
        "correa2012-table1" => include_str!("../../data/fits/correa2012-table1.json"),
        "correa2012-table1-canonical" => {
            include_str!("../../data/fits/correa2012-table1-canonical.json")
        }
        "pieringer2008" => include_str!("../../data/fits/pieringer2008.json"),
        _ => panic!("no shipped set {name} in the scenario tests"),
    }
}

/// Compares two JSON values: numbers to [`SUMMARY_REL_TOL`], everything
/// else exactly. Returns the first difference, with its path.
pub fn compare(a: &serde_json::Value, b: &serde_json::Value, path: &str) -> Result<(), String> {
    use serde_json::Value as V;
    match (a, b) {
        (V::Number(x), V::Number(y)) => {
            let (x, y) = (
                x.as_f64().unwrap_or(f64::NAN),
                y.as_f64().unwrap_or(f64::NAN),
            );
            let tol = SUMMARY_REL_TOL * x.abs().max(y.abs()) + SUMMARY_ABS_FLOOR;
            if (x - y).abs() <= tol {
                Ok(())
            } else {
                Err(format!(
                    "{path}: {x} vs {y} (relative {:.2e})",
                    (x - y).abs() / x.abs().max(y.abs())
                ))
            }
        }
        (V::Array(x), V::Array(y)) => {
            if x.len() != y.len() {
                return Err(format!("{path}: {} vs {} elements", x.len(), y.len()));
            }
            for (k, (p, q)) in x.iter().zip(y).enumerate() {
                compare(p, q, &format!("{path}[{k}]"))?;
            }
            Ok(())
        }
        (V::Object(x), V::Object(y)) => {
            let mut keys: Vec<&String> = x.keys().chain(y.keys()).collect();
            keys.sort();
            keys.dedup();
            for k in keys {
                match (x.get(k), y.get(k)) {
                    (Some(p), Some(q)) => compare(p, q, &format!("{path}.{k}"))?,
                    _ => return Err(format!("{path}.{k}: present on one side only")),
                }
            }
            Ok(())
        }
        _ if a == b => Ok(()),
        _ => Err(format!("{path}: {a} vs {b}")),
    }
}

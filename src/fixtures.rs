//! Reference cases shared by the integration tests and the benchmarks, as
//! diffsol's `test_models/`: one builder per case, so that a benchmark
//! times the very fit and run that the tests check. Benchmarks cannot
//! import a test module, hence a module of the library, hidden from the
//! docs and not part of its API.
//!
//! The cases:
//! * the test fit of the paper's track, [`table1_fit`]
//!   (`correa2012-table1`, 5 sections over the half bay), and the same
//!   recipe on any track, [`vector_fit`] (5 Hz … 2.5 kHz, vector fitting
//!   of the fixed order [`FIT_ORDER`]);
//! * the track paths every case runs on, [`FORMS`];
//! * the paper's vehicle, [`paper_run`], and its weld case,
//!   [`table1_weld`];
//! * the shipped data: [`weld_profile`], [`shipped_set`];
//! * the FE-reference case on `pieringer2008`: [`pieringer_vehicle`],
//!   [`pieringer_run`], [`pieringer_flat`].
//!
//! The inputs are fixed (shipped tracks and profiles), so the builders
//! panic rather than return errors. [`weld_profile`] and [`shipped_set`]
//! read from the source tree (`CARGO_MANIFEST_DIR`), as tests and
//! benchmarks run there.

use crate::coefficients::CoefficientSet;
use crate::contact::Contact;
use crate::fit::{FitOptions, FitProblem, OrderSelection, ResidueSide, fit};
use crate::irregularity::{
    CsvOptions, Irregularity, MeasuredProfile, Placement, Weld, WheelFlat, parse_profile_csv,
};
use crate::simulate::moving::{Interpolation, Run, TrackFit, TrackForm, Vehicle, default_method};
use crate::track::Track;
use crate::track::receptance::{ReceptanceProblem, logspace, periodic};

/// The paper's track (its Table 1).
pub const TABLE1: &str = "correa2012-table1";

/// Sleeper spacing of [`TABLE1`], m.
pub const BAY_M: f64 = 0.6;

/// Fit order of the test fits. Fixed rather than automatic so that the
/// tests do not follow the fit module's order selection: order 14 fits
/// `correa2012-table1` best among 10–16 (worst 1.8 dB above the first
/// band) and has no fast real pole; the automatic choice (18 on
/// 2026-12-13) adds a real pole at −66 000 rad/s, which makes the paper's
/// canonical form unrepresentable in double precision
/// ([`SimError::IllConditioned`](crate::simulate::moving::SimError)) and the
/// modal form stiff (explicit steps ≤ 40 µs).
pub const FIT_ORDER: usize = 14;

/// The track paths every case runs on: the paper's canonical form (linear
/// interpolation of a_i, c_i) and the common-pole form with the residues on
/// the input side, the output side, or split between both (periodic
/// spline; the default form).
pub const FORMS: [(&str, TrackForm); 4] = [
    ("paper canonical", TrackForm::PAPER),
    (
        "common-pole input",
        TrackForm::CommonPole {
            side: ResidueSide::Input,
            interpolation: Interpolation::CubicSpline,
        },
    ),
    (
        "common-pole output",
        TrackForm::CommonPole {
            side: ResidueSide::Output,
            interpolation: Interpolation::CubicSpline,
        },
    ),
    (
        "common-pole split",
        TrackForm::CommonPoleSymmetric {
            interpolation: Interpolation::CubicSpline,
        },
    ),
];

/// `n` ≥ 2 section positions evenly over the half bay, 0 … `bay_m`/2, m.
pub fn half_bay_sections(bay_m: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| 0.5 * bay_m * i as f64 / (n - 1) as f64)
        .collect()
}

/// The fit problem of the test fits on `track` at `sections_m`: a static
/// line and 249 log-spaced lines 5 Hz … 2.5 kHz from the exact periodic
/// receptance. The static line is the periodic receptance at 1 mHz (a
/// hysteretic track's 0 Hz value is complex anyway, and the fit uses
/// |α(0)|).
pub fn fit_problem(track: &Track, sections_m: &[f64]) -> FitProblem {
    let mut f = vec![1e-3];
    f.extend(logspace(5.0, 2500.0, 249));
    let rec = periodic(&ReceptanceProblem {
        track: track.clone(),
        positions_m: sections_m.to_vec(),
        freq_hz: f.clone(),
    })
    .expect("periodic receptance");
    f[0] = 0.0;
    FitProblem {
        freqs_hz: f,
        responses: rec.alpha,
        weights: None,
    }
}

/// Vector fit (default options, order [`FIT_ORDER`]) of [`fit_problem`] on
/// `sections` positions over the half bay of `track`.
pub fn vector_fit(track: &Track, sections: usize) -> TrackFit {
    let bay_m = track.sleeper_spacing_m;
    let sections_m = half_bay_sections(bay_m, sections);
    let options = FitOptions {
        order: OrderSelection::Fixed { order: FIT_ORDER },
        ..FitOptions::default()
    };
    let report = fit(&fit_problem(track, &sections_m), &options).expect("vector fit");
    TrackFit::from_report(&report, bay_m, sections_m)
}

/// The track [`TABLE1`].
pub fn table1_track() -> Track {
    Track::standard(TABLE1).expect("standard track")
}

/// [`vector_fit`] of [`TABLE1`] on 5 sections over the half bay, 0 … L/2
/// every 75 mm (cache it where several tests use it).
pub fn table1_fit() -> TrackFit {
    vector_fit(&table1_track(), 5)
}

/// A run of the paper's vehicle (W = 100 kN, m_w = 600 kg, C_H = 93.7
/// GN/m^1.5) from x = 0 (over a sleeper), default method, 0.5 mm output.
pub fn paper_run(speed_m_per_s: f64, length_m: f64, irregularity: Irregularity) -> Run {
    Run {
        vehicle: Vehicle::paper(),
        irregularity,
        speed_m_per_s,
        x_start_m: 0.0,
        length_m,
        output_step_m: 5e-4,
        method: default_method(),
        solver: Default::default(),
    }
}

/// A shipped weld profile, `data/welds/{file}`.
pub fn weld_profile(file: &str) -> MeasuredProfile {
    let path = format!("{}/data/welds/{file}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    parse_profile_csv(&text, &CsvOptions::default()).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// A shipped coefficient set, `data/fits/{name}.json`.
pub fn shipped_set(name: &str) -> CoefficientSet {
    let path = format!("{}/data/fits/{name}.json", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    CoefficientSet::from_json(&text).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// The weld case on [`TABLE1`]: the synthetic 0.15 mm weld (1 mm
/// sampling), its deepest point 10 cm before the sleeper at 2.4 m (bay 3,
/// 5/6 of the spacing).
pub fn table1_weld() -> Weld {
    Weld::new(
        weld_profile("synthetic-dip-0.15mm-1mm.csv"),
        Placement::new(BAY_M, 0.0, crate::scenario::IRREGULARITY_BAY, 5.0 / 6.0)
            .expect("placement"),
    )
}

/// The vehicle of the FE-reference case (the accuracy table):
/// W = 117.7 kN, m_w = 592.5 kg, C_H = 93.7 GN/m^1.5.
pub fn pieringer_vehicle() -> Vehicle {
    Vehicle {
        wheel_load_n: 117.7e3,
        unsprung_mass_kg: 592.5,
        contact: Contact::paper(),
    }
}

/// A run of [`pieringer_vehicle`] from x = 0 (over a sleeper), default
/// method, 2.5 mm output.
pub fn pieringer_run(speed_m_per_s: f64, length_m: f64, irregularity: Irregularity) -> Run {
    Run {
        vehicle: pieringer_vehicle(),
        output_step_m: 0.0025,
        ..paper_run(speed_m_per_s, length_m, irregularity)
    }
}

/// The paper's wheel flat of Fig. 7 (Eq. 8): d = 2 mm, l = 150 mm, first
/// met at `first_contact_m`.
pub fn paper_flat(first_contact_m: f64) -> Irregularity {
    Irregularity::Flat(WheelFlat {
        depth_mm: 2.0,
        length_mm: 150.0,
        first_contact_m,
        wheel_radius_m: None,
    })
}

/// The accuracy table's wheel flat (Eq. 8): d = 0.9 mm, l = 100 mm, first
/// met at `first_contact_m`.
pub fn pieringer_flat(first_contact_m: f64) -> Irregularity {
    Irregularity::Flat(WheelFlat {
        depth_mm: 0.9,
        length_mm: 100.0,
        first_contact_m,
        wheel_radius_m: None,
    })
}

/// The welds of [`survey_profile`] in each 100 m: centre (mm from the
/// start of the 100 m) and depth (mm), 25 m apart.
pub const SURVEY_WELDS: [(f64, f64); 4] = [
    (12_500.0, 0.15),
    (37_500.0, 0.30),
    (62_500.0, 0.10),
    (87_500.0, 0.22),
];

/// A synthetic rail survey: samples every `dx_mm` over `length_mm` from
/// `from_mm`; in each 100 m the four cosine dips of [`SURVEY_WELDS`], each
/// 200 mm long, on a 5 µm roughness of 317 mm wavelength; r positive = dip.
pub fn survey_profile(length_mm: f64, dx_mm: f64, from_mm: f64) -> MeasuredProfile {
    let n = (length_mm / dx_mm).round() as usize + 1;
    let x: Vec<f64> = (0..n).map(|k| from_mm + k as f64 * dx_mm).collect();
    let r = x.iter().map(|&x| survey_r_mm(x)).collect();
    MeasuredProfile::new(x, r).expect("a valid profile")
}

/// r of [`survey_profile`] at `x_mm`, mm.
pub fn survey_r_mm(x_mm: f64) -> f64 {
    use std::f64::consts::PI;
    let mut r = 0.005 * (2.0 * PI * x_mm / 317.0).sin();
    let u0 = x_mm.rem_euclid(100_000.0);
    for (c, d) in SURVEY_WELDS {
        let u: f64 = u0 - c;
        if u.abs() < 100.0 {
            r += d * 0.5 * (1.0 + (PI * u / 100.0).cos());
        }
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The constants agree with what they stand for.
    #[test]
    fn constants_match_the_track_and_the_default_form() {
        assert_eq!(table1_track().sleeper_spacing_m, BAY_M);
        assert_eq!(half_bay_sections(BAY_M, 5).len(), 5);
        assert_eq!(FORMS[3].1, TrackForm::default());
    }
}

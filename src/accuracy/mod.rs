//! The accuracy table: the fast model, on every track path, against the FE
//! moving-wheel reference ([`simulate_reference`]) on the same cases, with
//! each model's wall time (regenerate with `wheelrail validate`).
//!
//! Cases, for each speed: the smooth rail (sleeper-passing force
//! fluctuation max − min and rail displacement range over the bays after
//! the two-bay run-in), the paper's wheel flat (Eq. 8) meeting the rail
//! over a sleeper and at midspan (peak force, total contact-loss length),
//! and a weld profile (peak and lowest force after the run-in). A relative
//! error is (fast − reference)/reference; a figure whose reference value is
//! zero (no loss of contact) is compared in absolute terms only.
//!
//! Every case is a [`Scenario`] (the layout, units and defaults of every
//! other run: the irregularity in the fourth bay, after the run-in), turned
//! into the core's run by the same code as the CLI's and the page's.
//!
//! Native only: the reference takes seconds per run.

use crate::coefficients::CoefficientSet;
use crate::fit::ResidueSide;
use crate::irregularity::MeasuredProfile;
use crate::reference::{
    ReferenceError, ReferenceOptions, simulate_reference, simulate_reference_local,
};
use crate::scenario::Calculator;
use crate::scenario::{FlatInput, RunOptions, Scenario, ScenarioError, VehicleInput, WeldInput};
use crate::simulate::moving::{
    Interpolation, MovingTrack, SimError, SimResult, TrackFit, TrackForm,
};
use crate::track::Track;
use crate::track::deviations::Deviations;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::time::Instant;

pub mod vehicle;

/// A weld profile with the name it is reported under.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NamedProfile {
    /// Shown in the table (e.g. the file name).
    pub name: String,
    /// The profile (x, r in mm, r positive = dip).
    pub profile: MeasuredProfile,
    /// Where the profile's anchor sits in the bay, fraction of the spacing.
    pub fraction_of_spacing: f64,
}

impl NamedProfile {
    /// The table's weld placement: the deepest point 10 cm before a
    /// sleeper (as the paper's weld case), on a bay of `bay_m`.
    pub fn before_sleeper(name: String, profile: MeasuredProfile, bay_m: f64) -> Self {
        Self {
            name,
            profile,
            fraction_of_spacing: (bay_m - 0.1) / bay_m,
        }
    }
}

/// What to validate. Plain data.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ValidationProblem {
    /// The track (causal damping: the reference refuses hysteretic tracks).
    pub track: Track,
    /// The fitted bay of the fast model.
    pub fit: TrackFit,
    /// The fast model's track paths, each with the name it is reported under.
    pub forms: Vec<(String, TrackForm)>,
    /// Wheel and contact, in interface units.
    pub vehicle: VehicleInput,
    /// Speeds, km/h.
    pub speeds_kmh: Vec<f64>,
    /// The wheel flat, Eq. (8): depth d and length l, mm.
    pub flat_depth_mm: f64,
    /// See `flat_depth_mm`.
    pub flat_length_mm: f64,
    /// A weld case, if any.
    pub weld: Option<NamedProfile>,
    /// The reference's mesh and time step.
    pub reference: ReferenceOptions,
    /// Output sample spacing of every run, m.
    pub output_step_m: f64,
    /// Cases over a stretch of non-identical bays, if any.
    pub deviations: Option<DeviationCases>,
    /// The rows of two wheels and a bogie, if any.
    pub vehicles: Option<vehicle::VehicleCases>,
}

/// The table's cases over local support deviations: the paper's flat
/// centred over the reference sleeper, the weld with its deepest point over
/// it, and the smooth rail passing over it, on the fast model's default
/// path with the stretch fitted for them, against the FE reference with
/// the same supports (and the FE reference with every bay the same, for
/// the size of the effect).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DeviationCases {
    /// What the table calls them, e.g. "one voided sleeper".
    pub label: String,
    /// The deviations (relative sleeper 0 at the irregularity).
    pub deviations: Deviations,
    /// The coefficient set fitted for them (with its stretch).
    pub set: CoefficientSet,
    /// Speeds, km/h.
    pub speeds_kmh: Vec<f64>,
}

impl ValidationProblem {
    /// The accuracy table: `pieringer2008` with the given fit, W = 117.7
    /// kN, m_w = 592.5 kg, C_H = 93.7 GN/m^1.5, 36 / 100 / 180 km/h, the
    /// paper's flat d = 0.9 mm, l = 100 mm, the default reference options
    /// and 1 mm output.
    pub fn pieringer2008(
        fit: TrackFit,
        forms: Vec<(String, TrackForm)>,
        weld: Option<NamedProfile>,
    ) -> Result<Self, ReferenceError> {
        Ok(Self {
            track: Track::standard("pieringer2008")?,
            fit,
            forms,
            vehicle: VehicleInput {
                wheel_load_kn: 117.7,
                unsprung_mass_kg: 592.5,
                ..VehicleInput::default()
            },
            speeds_kmh: vec![36.0, 100.0, 180.0],
            flat_depth_mm: 0.9,
            flat_length_mm: 100.0,
            weld,
            reference: ReferenceOptions::default(),
            output_step_m: 1e-3,
            deviations: None,
            vehicles: None,
        })
    }
}

/// The fast model's track paths the table compares, with their column
/// names: the paper's canonical form (linear a_i, c_i), common poles with
/// the residues on the input side, on the output side (both with periodic
/// splines), and split between both (the default).
pub fn track_paths() -> Vec<(String, TrackForm)> {
    let spline = Interpolation::CubicSpline;
    vec![
        ("paper (canonical, linear)".into(), TrackForm::PAPER),
        (
            "common-pole input".into(),
            TrackForm::CommonPole {
                side: ResidueSide::Input,
                interpolation: spline,
            },
        ),
        (
            "common-pole output".into(),
            TrackForm::CommonPole {
                side: ResidueSide::Output,
                interpolation: spline,
            },
        ),
        ("common-pole split (default)".into(), TrackForm::default()),
    ]
}

/// One figure of one case: the reference value and each path's.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FigureRow {
    /// The case, e.g. "flat over a sleeper".
    pub case: String,
    /// Speed, km/h.
    pub speed_kmh: f64,
    /// The figure, with its unit, e.g. "peak force (kN)".
    pub figure: String,
    /// The reference's value (in the figure's unit).
    pub reference: f64,
    /// Each path's value, in the order of [`ValidationProblem::forms`].
    pub fast: Vec<f64>,
}

impl FigureRow {
    /// (fast − reference)/reference of path `k`; `None` when the reference
    /// value is zero.
    pub fn relative_error(&self, k: usize) -> Option<f64> {
        (self.reference != 0.0).then(|| self.fast[k] / self.reference - 1.0)
    }
}

/// Wall times of one case, s.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseTiming {
    /// The case.
    pub case: String,
    /// Speed, km/h.
    pub speed_kmh: f64,
    /// Distance rolled, m.
    pub length_m: f64,
    /// The reference's wall time, s.
    pub reference_s: f64,
    /// Each path's wall time (track set-up included), s.
    pub fast_s: Vec<f64>,
}

/// The accuracy table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ValidationReport {
    /// The paths' names, in column order.
    pub forms: Vec<String>,
    /// Every figure.
    pub rows: Vec<FigureRow>,
    /// Every case's wall times.
    pub timings: Vec<CaseTiming>,
    /// The cases over support deviations: `fast` holds the default path's
    /// value, then the FE reference's with every bay the same.
    #[serde(default)]
    pub deviation_rows: Vec<FigureRow>,
    /// What the deviation cases are ([`DeviationCases::label`]).
    #[serde(default)]
    pub deviation_label: String,
    /// The rows of two wheels and a bogie ([`vehicle::vehicle_rows`]).
    #[serde(default)]
    pub vehicle_rows: Vec<vehicle::VehicleRow>,
    /// The weld those rows pass ([`vehicle::VehicleCases::weld_name`]).
    #[serde(default)]
    pub vehicle_weld: String,
}

/// Errors of a validation run.
#[derive(Debug, thiserror::Error)]
pub enum ValidationError {
    /// The reference model refused or failed.
    #[error("reference model, {case} at {speed_kmh} km/h: {source}")]
    Reference {
        /// The case.
        case: String,
        /// Speed, km/h.
        speed_kmh: f64,
        /// Why.
        source: ReferenceError,
    },
    /// A fast path refused or failed.
    #[error("fast model ({form}), {case} at {speed_kmh} km/h: {source}")]
    Fast {
        /// The path.
        form: String,
        /// The case.
        case: String,
        /// Speed, km/h.
        speed_kmh: f64,
        /// Why.
        source: SimError,
    },
    /// A case's scenario is invalid.
    #[error("{case}: {source}")]
    Scenario {
        /// The case.
        case: String,
        /// Why.
        source: ScenarioError,
    },
    /// A parameter of the problem is out of range.
    #[error("{field}: {reason}")]
    Invalid {
        /// The field.
        field: &'static str,
        /// Why.
        reason: String,
    },
}

/// What a case measures, after the run-in (x ≥ `from_m`).
#[derive(Debug, Clone, Copy)]
enum Measure {
    /// Force max − min (kN) and rail displacement max − min (mm).
    Smooth,
    /// Peak force (kN) and total contact-loss length (mm).
    Impact,
    /// Peak and lowest force (kN).
    Weld,
    /// Peak force (kN) and peak rail displacement (mm).
    Peaks,
}

struct Case {
    name: String,
    weld: Option<WeldInput>,
    flat: Option<FlatInput>,
    bays: f64,
    measure: Measure,
}

/// Figures of one result, in the order of the case's [`Measure`].
fn figures(res: &SimResult, from_m: f64, measure: Measure) -> [f64; 2] {
    let s = &res.series;
    let idx: Vec<usize> = (0..s.len()).filter(|&k| s.x_m[k] >= from_m).collect();
    let range = |v: &[f64]| {
        idx.iter()
            .map(|&k| v[k])
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
                (lo.min(x), hi.max(x))
            })
    };
    let (f_lo, f_hi) = range(&s.force_n);
    match measure {
        Measure::Smooth => {
            let (y_lo, y_hi) = range(&s.rail_m);
            [(f_hi - f_lo) * 1e-3, (y_hi - y_lo) * 1e3]
        }
        Measure::Impact => {
            let end = s.x_m.last().copied().unwrap_or(0.0);
            let lost: f64 = res
                .summary
                .contact_losses
                .iter()
                .map(|c| c.end_x_m.unwrap_or(end) - c.start_x_m)
                .sum();
            [res.summary.max_force_n * 1e-3, lost * 1e3]
        }
        Measure::Weld => [f_hi * 1e-3, f_lo * 1e-3],
        Measure::Peaks => [f_hi * 1e-3, range(&s.rail_m).1 * 1e3],
    }
}

fn figure_names(measure: Measure) -> [&'static str; 2] {
    match measure {
        Measure::Smooth => [
            "force fluctuation max − min (kN)",
            "rail displacement range (mm)",
        ],
        Measure::Impact => ["peak force (kN)", "contact-loss length (mm)"],
        Measure::Weld => ["peak force (kN)", "lowest force (kN)"],
        Measure::Peaks => ["peak force (kN)", "peak rail displacement (mm)"],
    }
}

/// Runs every case on the reference and on every fast path.
///
/// Cases run in parallel on the available cores (rayon); each model's
/// wall time is measured alone, so concurrent cases slow each other only
/// by memory contention.
pub fn validate(problem: &ValidationProblem) -> Result<ValidationReport, ValidationError> {
    let l = problem.track.sleeper_spacing_m;
    if problem.speeds_kmh.is_empty()
        || problem
            .speeds_kmh
            .iter()
            .any(|v| !(v.is_finite() && *v > 0.0))
    {
        return Err(ValidationError::Invalid {
            field: "speeds_kmh",
            reason: "needs at least one speed, each finite and > 0".into(),
        });
    }
    if problem.forms.is_empty() {
        return Err(ValidationError::Invalid {
            field: "forms",
            reason: "needs at least one track path".into(),
        });
    }
    let flat = |fraction: f64| FlatInput {
        depth_mm: problem.flat_depth_mm,
        length_mm: problem.flat_length_mm,
        position_fraction_of_bay: fraction,
        wheel_radius_mm: None,
    };
    // Lengths: the irregularity sits in the fourth bay (after the run-in
    // and one more), then a bay or two for the decay of the response.
    let mut cases = vec![
        Case {
            name: "smooth rail".into(),
            weld: None,
            flat: None,
            bays: 6.0,
            measure: Measure::Smooth,
        },
        Case {
            name: "flat over a sleeper".into(),
            weld: None,
            flat: Some(flat(0.0)),
            bays: 5.0,
            measure: Measure::Impact,
        },
        Case {
            name: "flat at midspan".into(),
            weld: None,
            flat: Some(flat(0.5)),
            bays: 5.5,
            measure: Measure::Impact,
        },
    ];
    if let Some(w) = &problem.weld {
        let weld = WeldInput {
            name: Some(w.name.clone()),
            position_fraction_of_bay: Some(w.fraction_of_spacing),
            ..WeldInput::inline(&w.profile)
        };
        // The profile's end plus two bays for the decay of the response.
        let s = problem.scenario(&weld_case(&weld), 100.0);
        let end_m = s
            .prepare(l)
            .ok()
            .and_then(|p| p.run.irregularity.prepare().ok())
            .and_then(|p| p.support_m())
            .map_or(5.0 * l, |(_, b)| b);
        cases.push(Case {
            name: format!("weld {}", w.name),
            weld: Some(weld),
            flat: None,
            bays: (end_m / l).ceil() + 2.0,
            measure: Measure::Weld,
        });
    }
    let (rows, mut timings) = run_all(&problem.speeds_kmh, &cases, |case, v| {
        run_case(problem, case, v)
    })?;
    let mut deviation_rows = Vec::new();
    let mut deviation_label = String::new();
    if let Some(dc) = &problem.deviations {
        deviation_label = dc.label.clone();
        let cases = deviation_cases(problem, dc)?;
        let (r, mut t) = run_all(&dc.speeds_kmh, &cases, |case, v| {
            run_deviation_case(problem, dc, case, v)
        })?;
        deviation_rows = r;
        timings.append(&mut t);
    }
    let (vehicle_rows, vehicle_weld) = match &problem.vehicles {
        Some(vc) => (vehicle::vehicle_rows(vc)?, vc.weld_name.clone()),
        None => (Vec::new(), String::new()),
    };
    Ok(ValidationReport {
        forms: problem.forms.iter().map(|(n, _)| n.clone()).collect(),
        rows,
        timings,
        deviation_rows,
        deviation_label,
        vehicle_rows,
        vehicle_weld,
    })
}

/// Every case at every speed, in parallel (rayon), rows and timings in
/// order.
fn run_all(
    speeds_kmh: &[f64],
    cases: &[Case],
    run: impl Fn(&Case, f64) -> Result<(Vec<FigureRow>, CaseTiming), ValidationError> + Sync,
) -> Result<(Vec<FigureRow>, Vec<CaseTiming>), ValidationError> {
    let jobs: Vec<(f64, &Case)> = speeds_kmh
        .iter()
        .flat_map(|&v| cases.iter().map(move |c| (v, c)))
        .collect();
    let results: Vec<_> = jobs.par_iter().map(|&(v, case)| run(case, v)).collect();
    let (mut rows, mut timings) = (Vec::new(), Vec::new());
    for r in results {
        let (mut r_rows, t) = r?;
        rows.append(&mut r_rows);
        timings.push(t);
    }
    Ok((rows, timings))
}

/// The deviation cases: the flat centred over the reference sleeper (its
/// leading edge meets the rail half its length before it), the weld with
/// its deepest point over it, the smooth rail with it at the middle of the
/// run; each with the reference sleeper past the run-in.
fn deviation_cases(
    problem: &ValidationProblem,
    dc: &DeviationCases,
) -> Result<Vec<Case>, ValidationError> {
    let l = problem.track.sleeper_spacing_m;
    let mut cases = vec![
        Case {
            name: format!("flat centred over {}", dc.label),
            weld: None,
            flat: Some(FlatInput {
                depth_mm: problem.flat_depth_mm,
                length_mm: problem.flat_length_mm,
                position_fraction_of_bay: 1.0 - 0.5e-3 * problem.flat_length_mm / l,
                wheel_radius_mm: None,
            }),
            bays: 7.0,
            measure: Measure::Peaks,
        },
        Case {
            name: format!("smooth rail over {}", dc.label),
            weld: None,
            flat: None,
            bays: 8.0,
            measure: Measure::Peaks,
        },
    ];
    if let Some(w) = &problem.weld {
        let weld = WeldInput {
            name: Some(w.name.clone()),
            position_fraction_of_bay: Some(0.0),
            ..WeldInput::inline(&w.profile)
        };
        let s = problem.scenario(&weld_case(&weld), 100.0);
        let end_m = s
            .prepare(l)
            .map_err(|source| ValidationError::Scenario {
                case: "weld".into(),
                source,
            })?
            .run
            .irregularity
            .prepare()
            .ok()
            .and_then(|p| p.support_m())
            .map_or(5.0 * l, |(_, b)| b);
        cases.insert(
            1,
            Case {
                name: format!("weld {}, deepest point over {}", w.name, dc.label),
                weld: Some(weld),
                flat: None,
                bays: (end_m / l).ceil() + 3.0,
                measure: Measure::Peaks,
            },
        );
    }
    Ok(cases)
}

impl DeviationCases {
    /// One voided sleeper (ballast stiffness and damping × 0.1) at the
    /// reference sleeper of `set`'s track, fitted with `set`'s options, at
    /// `speeds_kmh`.
    pub fn voided_sleeper(
        set: &CoefficientSet,
        speeds_kmh: Vec<f64>,
    ) -> Result<Self, crate::coefficients::CoefficientError> {
        use crate::coefficients::{StretchOptions, generate_stretch};
        use crate::track::deviations::{SupportDeviation, VOIDED_BALLAST_FACTOR};
        let deviations = Deviations {
            schema_version: crate::track::deviations::DEVIATIONS_SCHEMA_VERSION,
            supports: vec![SupportDeviation::voided(0)],
        };
        let options = StretchOptions {
            base: set.options.clone(),
            ..StretchOptions::default()
        };
        let set = generate_stretch(&set.track, &deviations, &options, &mut |_, _| true)?;
        Ok(Self {
            label: format!("one voided sleeper (ballast × {VOIDED_BALLAST_FACTOR})"),
            deviations,
            set,
            speeds_kmh,
        })
    }
}

/// One deviation case: the FE reference with the deviating supports, the
/// fast model on the stretch set (the calculator's path, default form),
/// and the FE reference with every bay the same.
fn run_deviation_case(
    problem: &ValidationProblem,
    dc: &DeviationCases,
    case: &Case,
    speed_kmh: f64,
) -> Result<(Vec<FigureRow>, CaseTiming), ValidationError> {
    let l = problem.track.sleeper_spacing_m;
    let scenario_err = |source| ValidationError::Scenario {
        case: case.name.clone(),
        source,
    };
    let s = Scenario {
        deviations: Some(dc.deviations.clone()),
        ..problem.scenario(case, speed_kmh)
    };
    let prepared = s.prepare(l).map_err(scenario_err)?;
    let supports = prepared
        .supports(&s, &problem.track)
        .map_err(scenario_err)?;
    let ref_err = |e| ValidationError::Reference {
        case: case.name.clone(),
        speed_kmh,
        source: e,
    };
    let t0 = Instant::now();
    let reference = simulate_reference_local(
        &problem.track,
        &supports,
        &prepared.run,
        &problem.reference,
        &mut |_| {},
    )
    .map_err(ref_err)?;
    let reference_s = t0.elapsed().as_secs_f64();
    let nominal =
        simulate_reference(&problem.track, &prepared.run, &problem.reference).map_err(ref_err)?;
    let t0 = Instant::now();
    let (fast, _) = Calculator::new(dc.set.clone())
        .simulate(&s)
        .map_err(scenario_err)?;
    let fast_s = t0.elapsed().as_secs_f64();
    let from_m = 2.0 * l;
    let [r, f, n] = [&reference, &fast, &nominal].map(|res| figures(res, from_m, case.measure));
    let rows = figure_rows(case, speed_kmh, r, &[f, n]);
    Ok((
        rows,
        CaseTiming {
            case: case.name.clone(),
            speed_kmh,
            length_m: prepared.run.length_m,
            reference_s,
            fast_s: vec![fast_s],
        },
    ))
}

fn weld_case(weld: &WeldInput) -> Case {
    Case {
        name: String::new(),
        weld: Some(weld.clone()),
        flat: None,
        bays: 6.0,
        measure: Measure::Weld,
    }
}

impl ValidationProblem {
    /// The scenario of `case` at `speed_kmh`.
    fn scenario(&self, case: &Case, speed_kmh: f64) -> Scenario {
        Scenario {
            track: self.track.id.clone(),
            speed_kmh,
            vehicle: self.vehicle.clone(),
            weld: case.weld.clone(),
            flat: case.flat,
            run: RunOptions {
                length_m: Some(case.bays * self.track.sleeper_spacing_m),
                output_step_mm: self.output_step_m * 1e3,
                ..RunOptions::default()
            },
            ..Scenario::default()
        }
    }
}

/// The rows of a case's two figures: the reference's and each fast value.
fn figure_rows(
    case: &Case,
    speed_kmh: f64,
    reference: [f64; 2],
    fast: &[[f64; 2]],
) -> Vec<FigureRow> {
    figure_names(case.measure)
        .iter()
        .enumerate()
        .map(|(i, name)| FigureRow {
            case: case.name.clone(),
            speed_kmh,
            figure: (*name).into(),
            reference: reference[i],
            fast: fast.iter().map(|f| f[i]).collect(),
        })
        .collect()
}

fn run_case(
    problem: &ValidationProblem,
    case: &Case,
    speed_kmh: f64,
) -> Result<(Vec<FigureRow>, CaseTiming), ValidationError> {
    let l = problem.track.sleeper_spacing_m;
    let run = problem
        .scenario(case, speed_kmh)
        .prepare(l)
        .map_err(|source| ValidationError::Scenario {
            case: case.name.clone(),
            source,
        })?
        .run;
    let t0 = Instant::now();
    let reference = simulate_reference(&problem.track, &run, &problem.reference).map_err(|e| {
        ValidationError::Reference {
            case: case.name.clone(),
            speed_kmh,
            source: e,
        }
    })?;
    let reference_s = t0.elapsed().as_secs_f64();
    let from_m = 2.0 * l;
    let ref_fig = figures(&reference, from_m, case.measure);
    let mut fast_fig = Vec::new();
    let mut fast_s = Vec::new();
    for (name, form) in &problem.forms {
        let err = |e| ValidationError::Fast {
            form: name.clone(),
            case: case.name.clone(),
            speed_kmh,
            source: e,
        };
        let t0 = Instant::now();
        let res = MovingTrack::new(&problem.fit, *form)
            .and_then(|t| t.simulate(&run))
            .map_err(err)?;
        fast_s.push(t0.elapsed().as_secs_f64());
        fast_fig.push(figures(&res, from_m, case.measure));
    }
    let rows = figure_rows(case, speed_kmh, ref_fig, &fast_fig);
    Ok((
        rows,
        CaseTiming {
            case: case.name.clone(),
            speed_kmh,
            length_m: run.length_m,
            reference_s,
            fast_s,
        },
    ))
}

impl ValidationReport {
    /// Largest |relative error| of path `k` over the rows whose figure is
    /// `figure` (rows with a zero reference skipped).
    pub fn worst_relative_error(&self, k: usize, figure: &str) -> f64 {
        self.rows
            .iter()
            .filter(|r| r.figure == figure)
            .filter_map(|r| r.relative_error(k))
            .fold(0.0, |m, e| m.max(e.abs()))
    }

    /// A Markdown table's header: the `lead` columns (`rule` their
    /// alignment row), then one right-aligned column per path.
    fn header(&self, s: &mut String, lead: &str, rule: &str) {
        s.push_str(lead);
        for f in &self.forms {
            s.push_str(&format!(" {f} |"));
        }
        s.push('\n');
        s.push_str(rule);
        for _ in &self.forms {
            s.push_str("---:|");
        }
        s.push('\n');
    }

    /// The table as Markdown: figures with each path's value and relative
    /// error, a worst-error summary per path, and the wall times.
    pub fn to_markdown(&self, title: &str, notes: &str) -> String {
        use std::fmt::Write;
        let mut s = String::new();
        let _ = writeln!(s, "# {title}\n\n{notes}\n");
        self.header(
            &mut s,
            "| case | km/h | figure | FE reference |",
            "|---|---:|---|---:|",
        );
        for r in &self.rows {
            let _ = write!(
                s,
                "| {} | {} | {} | {} |",
                r.case,
                r.speed_kmh,
                r.figure,
                crate::format::table4(r.reference)
            );
            for k in 0..self.forms.len() {
                let e = r
                    .relative_error(k)
                    .map_or(String::new(), |e| format!(" ({:+.1} %)", 100.0 * e));
                let _ = write!(s, " {}{e} |", crate::format::table4(r.fast[k]));
            }
            s.push('\n');
        }
        s.push_str("\nWorst |relative error| per path:\n\n");
        self.header(&mut s, "| figure |", "|---|");
        let mut names: Vec<&str> = Vec::new();
        for r in &self.rows {
            if !names.contains(&r.figure.as_str()) {
                names.push(&r.figure);
            }
        }
        for n in names {
            let _ = write!(s, "| {n} |");
            for k in 0..self.forms.len() {
                let _ = write!(s, " {:.1} % |", 100.0 * self.worst_relative_error(k, n));
            }
            s.push('\n');
        }
        if !self.vehicle_rows.is_empty() {
            s.push_str(&vehicle::to_markdown(
                &self.vehicle_rows,
                &self.vehicle_weld,
            ));
        }
        if !self.deviation_rows.is_empty() {
            let _ = write!(
                s,
                "\n## Over {label}\n\nThe fast model on its default path (common-pole split) \
                 with the stretch fitted for {label}, against the FE reference with the same \
                 supports; the last column is the FE reference with every bay the same, for the \
                 size of the effect.\n\n\
                 | case | km/h | figure | FE reference | fast, stretch fit | FE, every bay the same |\n\
                 |---|---:|---|---:|---:|---:|\n",
                label = self.deviation_label
            );
            for r in &self.deviation_rows {
                let e = r
                    .relative_error(0)
                    .map_or(String::new(), |e| format!(" ({:+.1} %)", 100.0 * e));
                let change = r.relative_error(1).map_or(String::new(), |e| {
                    format!(" ({:+.1} %)", -100.0 * e / (1.0 + e))
                });
                let _ = writeln!(
                    s,
                    "| {} | {} | {} | {} | {}{e} | {}{change} |",
                    r.case,
                    r.speed_kmh,
                    r.figure,
                    crate::format::table4(r.reference),
                    crate::format::table4(r.fast[0]),
                    crate::format::table4(r.fast[1]),
                );
            }
            let worst = |figure: &str| {
                self.deviation_rows
                    .iter()
                    .filter(|r| r.figure == figure)
                    .filter_map(|r| r.relative_error(0))
                    .fold(0.0, |m: f64, e| m.max(e.abs()))
            };
            let _ = writeln!(
                s,
                "\nWorst |relative error|: peak force {:.1} %, peak rail displacement {:.1} %. \
                 In brackets after the last column: the deviations' effect, \
                 (FE with them − FE without)/FE without.",
                100.0 * worst("peak force (kN)"),
                100.0 * worst("peak rail displacement (mm)")
            );
        }
        let _ = write!(
            s,
            "\nWall time per run ({} build, cases run two at a time on this machine):\n\n\
             | case | km/h | length (m) | FE reference (s) |",
            if cfg!(debug_assertions) {
                "dev"
            } else {
                "release"
            }
        );
        for f in &self.forms {
            let _ = write!(s, " {f} (ms) |");
        }
        let _ = write!(s, " FE / fastest |\n|---|---:|---:|---:|");
        for _ in &self.forms {
            let _ = write!(s, "---:|");
        }
        let _ = writeln!(s, "---:|");
        for t in &self.timings {
            let _ = write!(
                s,
                "| {} | {} | {:.2} | {:.2} |",
                t.case, t.speed_kmh, t.length_m, t.reference_s
            );
            // A deviation case runs the default path only: its column.
            for _ in t.fast_s.len()..self.forms.len() {
                let _ = write!(s, " — |");
            }
            for f in &t.fast_s {
                let _ = write!(s, " {:.1} |", f * 1e3);
            }
            let fastest = t.fast_s.iter().cloned().fold(f64::INFINITY, f64::min);
            let _ = writeln!(s, " {:.0}× |", t.reference_s / fastest);
        }
        s
    }
}

//! The accuracy table's vehicle rows ("Two wheels and a bogie"): the fast
//! moving vehicle (the matrix fit of the track for the wheels' offsets,
//! [`fit_vehicle_track`]) against the FE reference with the same vehicle
//! ([`simulate_reference_vehicle`]).
//!
//! The vehicles: two wheels 2.5 m apart, each under a constant load, and a
//! bogie of wheelbase 2.5 m (frame 2600 kg and 1500 kg m², primary 1.2 MN/m
//! and 12 kN s/m per wheel), W = 117.72 kN and m_w = 592.5 kg per wheel
//! (Pieringer and Kropp, 2008, as in Correa et al., 2012, Table 2). One run
//! per vehicle and speed carries both defects, far enough apart that the
//! first's response has died out: the paper's flat (Eq. 8, 0.9 × 100 mm)
//! on the leading wheel, met over the sleeper at 3L, and the weld (its
//! deepest point 10 cm before the sleeper at 7L), which both wheels pass.
//! Each peak is the largest output sample (1 mm) in its window: the
//! flat's (the leading wheel from 3L to 5L, both wheels), and the weld's
//! (each wheel within a bay of the weld, at its own place).

use super::ValidationError;
use crate::irregularity::{Irregularity, MeasuredProfile, Placement, Weld};
use crate::reference::ReferenceOptions;
use crate::reference::vehicle::{VehicleRun, simulate_reference_vehicle};
use crate::scenario::vehicle::{MATRIX_ORDER, MATRIX_SECTIONS, fit_vehicle_track};
use crate::simulate::moving::Vehicle;
use crate::simulate::moving::vehicle::{MatrixTrack, VehicleMethod, VehicleTrack};
use crate::track::{SupportOverrides, Track};
use crate::vehicle::{VehicleDoc, VehicleModel};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Distance of the trailing wheel behind the leading one, m.
const WHEELBASE_M: f64 = 2.5;

/// The wheel of the vehicle rows: W = 117.72 kN (12 t × 9.81 m/s²), m_w =
/// 592.5 kg, the paper's contact.
pub fn wheel() -> Vehicle {
    Vehicle {
        wheel_load_n: 117.72e3,
        unsprung_mass_kg: 592.5,
        ..Vehicle::paper()
    }
}

/// The vehicle document of the rows: two wheels 2.5 m apart under
/// constant loads, or (`bogie`) on the bogie's primary suspension.
pub fn two_wheels_doc(bogie: bool) -> &'static str {
    if bogie {
        r#"{"schema_version": 1, "name": "bogie, wheelbase 2.5 m",
            "wheels": [{"offset_m": 0}, {"offset_m": 2.5}],
            "bogie": {"frame_mass_kg": 2600, "frame_pitch_inertia_kg_m2": 1500,
                      "primary_stiffness_mn_per_m": 1.2, "primary_damping_kn_s_per_m": 12}}"#
    } else {
        r#"{"schema_version": 1, "name": "two wheels, 2.5 m apart",
            "wheels": [{"offset_m": 0}, {"offset_m": 2.5}]}"#
    }
}

/// The vehicle of [`two_wheels_doc`] with the wheels of [`wheel`].
pub fn two_wheels(bogie: bool) -> Result<VehicleModel, ValidationError> {
    let invalid = |e: &dyn std::fmt::Display| ValidationError::Invalid {
        field: "vehicle",
        reason: e.to_string(),
    };
    VehicleDoc::from_json(two_wheels_doc(bogie))
        .map_err(|e| invalid(&e))?
        .model(&wheel())
        .map_err(|e| invalid(&e))
}

/// What the vehicle rows compare. Plain data.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VehicleCases {
    /// The track (causal damping).
    pub track: Track,
    /// The weld both wheels pass (x, r in mm, r positive = dip).
    pub weld: MeasuredProfile,
    /// The name the weld is reported under (e.g. the file name).
    pub weld_name: String,
    /// Speeds, km/h.
    pub speeds_kmh: Vec<f64>,
    /// The reference's mesh and time step.
    pub reference: ReferenceOptions,
}

impl VehicleCases {
    /// The table's cases: `pieringer2008`, the given weld, 36 / 100 / 180
    /// km/h, the default reference options.
    pub fn pieringer2008(
        weld_name: String,
        weld: MeasuredProfile,
        speeds_kmh: Vec<f64>,
    ) -> Result<Self, ValidationError> {
        let track = Track::standard("pieringer2008").map_err(|e| ValidationError::Invalid {
            field: "track",
            reason: e.to_string(),
        })?;
        Ok(Self {
            track,
            weld,
            weld_name,
            speeds_kmh,
            reference: ReferenceOptions::default(),
        })
    }
}

/// One row: a wheel's peak force in one case, on both models.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VehicleRow {
    /// The vehicle ("two wheels, 2.5 m apart", "bogie, wheelbase 2.5 m").
    pub vehicle: String,
    /// "flat on the leading wheel" or "weld under both wheels".
    pub case: String,
    /// "leading (flat)", "leading" or "trailing".
    pub wheel: String,
    /// Speed, km/h.
    pub speed_kmh: f64,
    /// The FE reference's peak, kN.
    pub reference_kn: f64,
    /// The fast model's peak, kN.
    pub fast_kn: f64,
}

impl VehicleRow {
    /// (fast − reference)/reference.
    pub fn relative_error(&self) -> f64 {
        self.fast_kn / self.reference_kn - 1.0
    }

    /// The row of the Markdown table.
    pub fn to_markdown(&self) -> String {
        format!(
            "| {} | {} | {} | {} | {:.1} | {:.1} ({:+.2} %) |",
            self.vehicle,
            self.case,
            self.wheel,
            self.speed_kmh,
            self.reference_kn,
            self.fast_kn,
            100.0 * self.relative_error()
        )
    }
}

/// The rows' cases and wheels, in the order of [`peaks`]' windows.
const FIGURES: [(&str, &str); 4] = [
    ("flat on the leading wheel", "leading (flat)"),
    ("flat on the leading wheel", "trailing"),
    ("weld under both wheels", "leading"),
    ("weld under both wheels", "trailing"),
];

/// The largest force (kN) of each window of [`FIGURES`]: the flat's
/// (both wheels, the leading wheel from 3L to 5L) and the weld's (each
/// wheel within a bay of the weld at `weld_x`).
fn peaks(x: &[f64], force: &[Vec<f64>], l: f64, weld_x: f64) -> [f64; 4] {
    let peak = |w: usize, lo: f64, hi: f64| {
        x.iter()
            .zip(&force[w])
            .filter(|(x, _)| **x >= lo && **x <= hi)
            .fold(f64::MIN, |m, (_, f)| m.max(*f))
            * 1e-3
    };
    [
        peak(0, 3.0 * l, 5.0 * l),
        peak(1, 3.0 * l, 5.0 * l),
        peak(0, weld_x - l, weld_x + l),
        peak(1, weld_x - l + WHEELBASE_M, weld_x + l + WHEELBASE_M),
    ]
}

/// The vehicle rows: for each vehicle (two wheels, then the bogie) and
/// speed, the four peaks of [`FIGURES`] on the fast model and on the FE
/// reference. The two vehicles run in parallel (rayon).
pub fn vehicle_rows(cases: &VehicleCases) -> Result<Vec<VehicleRow>, ValidationError> {
    let track = &cases.track;
    let l = track.sleeper_spacing_m;
    let invalid = |field: &'static str, e: &dyn std::fmt::Display| ValidationError::Invalid {
        field,
        reason: e.to_string(),
    };
    let fit = fit_vehicle_track(track, &[0.0, WHEELBASE_M]).map_err(|e| invalid("fit", &e))?;
    let fast = VehicleTrack::Matrix(MatrixTrack::new(&fit).map_err(|e| invalid("fit", &e))?);
    let weld_x = 7.0 * l - 0.1;
    let weld = Weld::new(
        cases.weld.clone(),
        Placement::new(l, 0.0, 6, (weld_x - 6.0 * l) / l).map_err(|e| invalid("weld", &e))?,
    );
    let length = weld_x + WHEELBASE_M + l;
    let run_case = |bogie: bool, kmh: f64| -> Result<Vec<VehicleRow>, ValidationError> {
        let vehicle = two_wheels(bogie)?;
        let name = if bogie {
            "bogie, wheelbase 2.5 m"
        } else {
            "two wheels, 2.5 m apart"
        };
        let run = VehicleRun {
            vehicle,
            rail: Irregularity::Weld(weld.clone()),
            treads: Vec::new(),
            speed_m_per_s: kmh / 3.6,
            x_start_m: 0.0,
            length_m: length,
            output_step_m: 1e-3,
        }
        .with_flat_on(0, crate::fixtures::pieringer_flat(3.0 * l));
        let f = fast
            .simulate(&run, &VehicleMethod::default())
            .map_err(|source| ValidationError::Fast {
                form: "matrix fit".into(),
                case: name.into(),
                speed_kmh: kmh,
                source,
            })?;
        let forces: Vec<Vec<f64>> = f.series.iter().map(|s| s.force_n.clone()).collect();
        let a = peaks(&f.x_m, &forces, l, weld_x);
        let fe = simulate_reference_vehicle(
            track,
            &SupportOverrides::none(),
            &run,
            &cases.reference,
            &mut |_| {},
        )
        .map_err(|source| ValidationError::Reference {
            case: name.into(),
            speed_kmh: kmh,
            source,
        })?;
        let b = peaks(&fe.x_m, &fe.force_n, l, weld_x);
        Ok(FIGURES
            .iter()
            .enumerate()
            .map(|(k, (case, wheel))| VehicleRow {
                vehicle: name.into(),
                case: (*case).into(),
                wheel: (*wheel).into(),
                speed_kmh: kmh,
                reference_kn: b[k],
                fast_kn: a[k],
            })
            .collect())
    };
    let per_vehicle: Vec<Result<Vec<VehicleRow>, ValidationError>> = [false, true]
        .into_par_iter()
        .map(|bogie| {
            let mut rows = Vec::new();
            for &v in &cases.speeds_kmh {
                rows.extend(run_case(bogie, v)?);
            }
            Ok(rows)
        })
        .collect();
    let mut rows = Vec::new();
    for r in per_vehicle {
        rows.extend(r?);
    }
    Ok(rows)
}

/// The section "Two wheels and a bogie" of the accuracy table (`weld`: the
/// weld's name).
pub fn to_markdown(rows: &[VehicleRow], weld: &str) -> String {
    use std::fmt::Write;
    let mut s = format!(
        "\n## Two wheels and a bogie\n\n\
         The fast moving vehicle (the matrix fit of `pieringer2008` for wheels 2.5 m apart: order \
         {MATRIX_ORDER} on {MATRIX_SECTIONS} sections over the bay) against the FE reference with \
         the same vehicle, W = 117.72 kN and m_w = 592.5 kg per wheel: two wheels 2.5 m apart, and \
         a bogie of wheelbase 2.5 m (frame 2600 kg and 1500 kg m², primary 1.2 MN/m and 12 kN s/m \
         per wheel). Each run carries the paper's flat (0.9 × 100 mm) on the leading wheel, met \
         over a sleeper, and, four bays on, the shipped weld `{weld}` (its deepest point 10 cm \
         before a sleeper), which both wheels pass. Peak forces in kN: at the flat, each wheel's \
         largest force at the impact (the trailing wheel's tread is perfect: it is loaded through \
         the rail); at the weld, each wheel's largest force as it passes. Asserted by \
         `tests/validate.rs` (`vehicle_rows_against_the_fe_reference`): the wheel with the defect \
         within 1 % (at the weld, each wheel as it passes it), the other within 3 %.\n\n\
         | vehicle | case | wheel | km/h | FE reference | fast |\n\
         |---|---|---|---:|---:|---:|\n"
    );
    for r in rows {
        let _ = writeln!(s, "{}", r.to_markdown());
    }
    s
}

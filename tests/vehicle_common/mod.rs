//! Shared helpers of the `vehicle_*` integration tests: the FE-reference
//! case's wheel on `pieringer2008` (W = 117.72 kN, m_w = 592.5 kg), its
//! two-wheel and bogie vehicles (2.5 m apart) and a run of them.
#![allow(dead_code)] // not every test binary uses every helper

use wheelrail::irregularity::Irregularity;
use wheelrail::reference::vehicle::VehicleRun;
use wheelrail::simulate::moving::Vehicle;
use wheelrail::vehicle::{VehicleDoc, VehicleModel};

/// The wheel: W = 117.72 kN, m_w = 592.5 kg, the paper's contact.
pub fn wheel() -> Vehicle {
    Vehicle {
        wheel_load_n: 117.72e3,
        unsprung_mass_kg: 592.5,
        ..Vehicle::paper()
    }
}

/// Two wheels 2.5 m apart, with or without the bogie (frame 2600 kg,
/// pitch 1500 kg m², primary 1.2 MN/m and 12 kN s/m per wheel).
pub fn two_wheels(bogie: bool) -> VehicleModel {
    let text = if bogie {
        r#"{"schema_version": 1, "name": "bogie", "wheels": [{"offset_m": 0}, {"offset_m": 2.5}],
            "bogie": {"frame_mass_kg": 2600, "frame_pitch_inertia_kg_m2": 1500,
                      "primary_stiffness_mn_per_m": 1.2, "primary_damping_kn_s_per_m": 12}}"#
    } else {
        r#"{"schema_version": 1, "name": "two wheels", "wheels": [{"offset_m": 0}, {"offset_m": 2.5}]}"#
    };
    VehicleDoc::from_json(text)
        .expect("doc")
        .model(&wheel())
        .expect("model")
}

/// A run from x = 0 on a smooth rail, 2.5 mm output.
pub fn vehicle_run(vehicle: VehicleModel, speed_kmh: f64, length_m: f64) -> VehicleRun {
    VehicleRun {
        vehicle,
        rail: Irregularity::None,
        treads: Vec::new(),
        speed_m_per_s: speed_kmh / 3.6,
        x_start_m: 0.0,
        length_m,
        output_step_m: 0.0025,
    }
}

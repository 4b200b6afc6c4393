//! Invariants over random runs: the simulation never panics, returns either
//! a typed error or finite series, and the contact force is never negative
//! (Eq. 7). Native only (proptest).
#![cfg(not(target_arch = "wasm32"))]

use crate::simulate_common;
use proptest::prelude::*;
use simulate_common::*;
use wheelrail::irregularity::{Irregularity, WheelFlat};
use wheelrail::simulate::moving::{MovingTrack, Run, Vehicle, default_method};

proptest! {
    // Each case is a full run (~1 ms); 48 cases over the four paths.
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn runs_are_finite_and_the_force_is_never_negative(
        form in 0usize..4,
        speed in 1.0f64..70.0,
        depth_mm in 0.0f64..3.0,
        length_mm in 20.0f64..300.0,
        frac in 0.0f64..1.0,
        load_kn in 20.0f64..200.0,
        mass_kg in 100.0f64..1500.0,
        x_start in -1.0f64..1.0,
    ) {
        let track = MovingTrack::new(table1_fit(), FORMS[form].1).expect("track");
        let run = Run {
            vehicle: Vehicle {
                wheel_load_n: load_kn * 1e3,
                unsprung_mass_kg: mass_kg,
                ..Vehicle::paper()
            },
            irregularity: Irregularity::Flat(WheelFlat {
                depth_mm,
                length_mm,
                first_contact_m: x_start + (2.0 + frac) * BAY_M,
                wheel_radius_m: None,
            }),
            speed_m_per_s: speed,
            x_start_m: x_start,
            length_m: 4.0 * BAY_M,
            output_step_m: 2e-3,
            method: default_method(),
            solver: Default::default(),
        };
        let res = track.simulate(&run).expect("a valid run succeeds");
        let s = &res.series;
        prop_assert!(!s.is_empty());
        for k in 0..s.len() {
            prop_assert!(s.force_n[k] >= 0.0 && s.force_n[k].is_finite());
            prop_assert!(s.wheel_m[k].is_finite() && s.rail_m[k].is_finite());
        }
        prop_assert!(res.summary.min_force_n >= 0.0);
        prop_assert!(res.summary.max_force_n >= res.summary.min_force_n);
        for l in &res.summary.contact_losses {
            if let (Some(e), Some(te)) = (l.end_x_m, l.end_t_s) {
                prop_assert!(e > l.start_x_m && te > l.start_t_s);
            }
        }
    }

    #[test]
    fn arbitrary_scalars_never_panic(
        speed in prop::num::f64::ANY,
        length in prop::num::f64::ANY,
        step in prop::num::f64::ANY,
        mass in prop::num::f64::ANY,
        load in prop::num::f64::ANY,
    ) {
        let track = MovingTrack::new(table1_fit(), FORMS[3].1).expect("track");
        let mut run = paper_run(speed, length, Irregularity::None);
        run.output_step_m = step;
        run.vehicle.unsprung_mass_kg = mass;
        run.vehicle.wheel_load_n = load;
        // Either a typed error or a result; huge lengths are bounded by the
        // output-point limit, tiny steps too.
        if let Ok(res) = track.simulate(&run) {
            prop_assert!(res.series.force_n.iter().all(|f| f.is_finite() && *f >= 0.0));
        }
    }
}

//! `wheelrail p2`: the P2 force of Jenkins et al. (1974) for a dip angle
//! (given, or read from a weld profile), a speed, a vehicle and the
//! equivalent track; the formula and its inputs printed with it.

use crate::common::{P2Args, set, weld_from_file};
use std::path::PathBuf;
use wheelrail::irregularity::ContactFilter;
use wheelrail::scenario::Scenario;
use wheelrail::scenario::p2::P2_FORMULA;

/// Arguments of `wheelrail p2`.
#[derive(clap::Args, Debug)]
pub struct P2CliArgs {
    /// Speed V (km/h).
    #[arg(long, allow_negative_numbers = true)]
    speed_kmh: f64,
    /// Unsprung mass per wheel Mu (kg) [default: 600].
    #[arg(long, allow_negative_numbers = true)]
    unsprung_kg: Option<f64>,
    /// Static wheel load P0 (kN) [default: 100].
    #[arg(long, allow_negative_numbers = true)]
    wheel_load_kn: Option<f64>,
    /// A weld profile file (x, r columns, units and sign from its header or the options below
    /// [default: x mm, r mm dip positive]) to read the dip angle from, instead of --dip-angle-mrad.
    #[arg(long)]
    weld: Option<PathBuf>,
    /// How to read the --weld file.
    #[command(flatten, next_help_heading = "Weld profile file")]
    read: crate::common::ProfileReadArgs,
    /// Moving-average length the wheel sees the profile through (mm, 0 = none) [default: 25].
    #[arg(long, allow_negative_numbers = true)]
    filter_mm: Option<f64>,
    #[command(flatten)]
    p2: P2Args,
    /// Print the figures as JSON (`p2_kn`, the inputs, the formula).
    #[arg(long)]
    json: bool,
}

/// Runs the subcommand.
pub fn run(a: &P2CliArgs) -> Result<(), String> {
    let mut s = Scenario {
        speed_kmh: a.speed_kmh,
        ..Scenario::default()
    };
    set(a.unsprung_kg, &mut s.vehicle.unsprung_mass_kg);
    set(a.wheel_load_kn, &mut s.vehicle.wheel_load_kn);
    if let Some(l) = a.filter_mm {
        s.contact_filter = ContactFilter::MovingAverage { length_mm: l };
    }
    a.p2.apply(&mut s.assessment.p2);
    if a.weld.is_none() && a.read.any() {
        return Err("the profile reading options (--x-col, --r-col, --x-unit, --r-unit, --sign, --height-up, --decimal, --delimiter) apply to the --weld file".into());
    }
    let mut read = None;
    match (&a.weld, a.p2.dip_angle_mrad) {
        (Some(_), Some(_)) => {
            return Err("give either --dip-angle-mrad or --weld, not both".into());
        }
        (Some(p), None) => {
            let (w, r) = weld_from_file(p, &a.read)?;
            s.weld = Some(w);
            read = r;
        }
        (None, None) => {
            return Err(
                "give the dip angle: --dip-angle-mrad, or --weld with a profile to read it from"
                    .into(),
            );
        }
        (None, Some(_)) => {}
    }
    s.check().map_err(|e| e.to_string())?;
    let f = s
        .p2(None)
        .expect("a dip angle or a weld is given")
        .map_err(|e| e.to_string())?;
    if a.json {
        let mut text = serde_json::to_string(&f).map_err(|e| format!("JSON: {e}"))?;
        if let Some(r) = &read
            && text.ends_with('}')
        {
            // The figures' fields in their order, then the reader's report.
            text.pop();
            let r = serde_json::to_string(r).map_err(|e| format!("JSON: {e}"))?;
            text.push_str(&format!(",\"profile_read\":{r}}}"));
        }
        println!("{text}");
    } else {
        println!(
            "P2 = {:.2} kN ({:+.2} kN over P0); {}",
            f.p2_kn,
            f.increment_kn,
            f.inputs_text()
        );
        println!("{P2_FORMULA}");
        if let Some(r) = &read {
            crate::common::print_read_report(r);
        }
    }
    Ok(())
}

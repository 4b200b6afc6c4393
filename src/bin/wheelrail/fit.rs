//! `wheelrail fit`: fit a track's receptances and write the coefficient set.

use crate::common::{load_track, write_atomically};
use clap::ValueEnum;

/// The fitting method.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq)]
pub enum FitMethodArg {
    /// Vector fitting with poles common to all sections.
    Vf,
    /// The paper's RFP fit per section with GA-chosen binary weights.
    RfpGa,
}

#[derive(clap::Args, Debug)]
pub struct FitArgs {
    /// A standard track id (correa2012-table1, pieringer2008) or a track JSON file.
    #[arg(long)]
    track: String,
    /// Fitting method.
    #[arg(long, value_enum, default_value = "vf")]
    method: FitMethodArg,
    /// Sections over half a bay, equally spaced (default: every 4 cm plus midspan).
    #[arg(long)]
    sections: Option<usize>,
    /// Highest frequency line (Hz).
    #[arg(long, default_value_t = 2500.0)]
    fmax: f64,
    /// Fixed model order (poles per section); default: chosen automatically.
    #[arg(long)]
    order: Option<usize>,
    /// Seed of the GA (rfp-ga).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Output file (written only when the fit succeeds).
    #[arg(long)]
    out: std::path::PathBuf,
}

/// Runs the subcommand.
pub fn run(a: &FitArgs) -> Result<(), String> {
    use wheelrail::coefficients::{GenerateOptions, generate};
    use wheelrail::fit::{Method, OrderSelection, RfpGaOptions};
    let track = load_track(&a.track)?;
    let mut opts = GenerateOptions {
        sections: a.sections,
        fmax_hz: a.fmax,
        ..GenerateOptions::default()
    };
    if a.method == FitMethodArg::RfpGa {
        opts.fit.method = Method::RfpGa(RfpGaOptions {
            seed: a.seed,
            ..RfpGaOptions::default()
        });
    }
    if let Some(order) = a.order {
        opts.fit.order = OrderSelection::Fixed { order };
    }
    let t0 = std::time::Instant::now();
    let set = generate(&track, &opts).map_err(|e| e.to_string())?;
    let secs = t0.elapsed().as_secs_f64();
    write_atomically(&a.out, &format!("{}\n", set.to_json()))?;
    println!(
        "{}: {:?}, order {}, {} sections, {} lines to {} Hz, {:?}, {:.2} s -> {}",
        track.id,
        set.method,
        set.order,
        set.sections_x_m.len(),
        set.frequency_lines,
        set.band_hz[1],
        set.status,
        secs,
        a.out.display()
    );
    println!(
        "{:>8} {:>10} {:>12} {:>12} {:>12} {:>12}",
        "x_m", "static_%", "<100Hz_dB", "0.1-0.8k_dB", "0.8-1.5k_dB", ">1.5k_dB"
    );
    for (x, e) in set.sections_x_m.iter().zip(&set.errors) {
        let band = |i: usize| {
            e.bands
                .get(i)
                .and_then(|b| b.stats.as_ref())
                .map_or("-".to_string(), |s| format!("{:.3}", s.mag_max_db))
        };
        let stat = e
            .static_fit
            .as_ref()
            .map_or("-".to_string(), |s| format!("{:.2e}", s.error_pct));
        println!(
            "{:>8.3} {:>10} {:>12} {:>12} {:>12} {:>12}",
            x,
            stat,
            band(0),
            band(1),
            band(2),
            band(3)
        );
    }
    for n in &set.notes {
        println!("note: {n}");
    }
    Ok(())
}

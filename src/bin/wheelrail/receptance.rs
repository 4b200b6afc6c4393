//! `wheelrail receptance`: the point receptance of a track.

use crate::common::load_track;
use clap::ValueEnum;
use wheelrail::track::fe::{FeOptions, fe_receptance};
use wheelrail::track::receptance::{
    ReceptanceProblem, SupportSum, SupportTruncation, analytic, linspace, logspace,
};

/// Which receptance model to use.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq)]
pub enum ReceptanceModelArg {
    /// Timoshenko Green's function, all supports of the infinite track summed exactly.
    Analytic,
    /// The same, summed over N supports on each side, N chosen by convergence.
    Truncated,
    /// The finite-element track (the independent check).
    Fe,
}

#[derive(clap::Args, Debug)]
pub struct ReceptanceArgs {
    /// A standard track id (correa2012-table1, pieringer2008) or a track JSON file.
    #[arg(long)]
    track: String,
    /// Position along the rail from a sleeper (m).
    #[arg(long = "x", value_name = "M", allow_negative_numbers = true)]
    x_m: f64,
    /// Frequencies (Hz): a comma list "100,200,400" or "lo:hi:n" (n points, linear).
    #[arg(long, value_name = "LIST|LO:HI:N")]
    freq: String,
    /// Space "lo:hi:n" logarithmically instead of linearly.
    #[arg(long)]
    log: bool,
    /// The receptance model.
    #[arg(long, value_enum, default_value = "analytic")]
    model: ReceptanceModelArg,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

/// Parses "a,b,c" or "lo:hi:n".
fn parse_freq(s: &str, log: bool) -> Result<Vec<f64>, String> {
    let num = |t: &str| {
        t.trim()
            .parse::<f64>()
            .map_err(|_| format!("--freq: {t:?} is not a number"))
    };
    if s.contains(':') {
        let parts: Vec<&str> = s.split(':').collect();
        if parts.len() != 3 {
            return Err(format!("--freq {s:?}: expected lo:hi:n"));
        }
        let (lo, hi) = (num(parts[0])?, num(parts[1])?);
        let n: usize = parts[2]
            .trim()
            .parse()
            .map_err(|_| format!("--freq {s:?}: n must be a whole number"))?;
        if n == 0 || hi < lo || hi.is_nan() {
            return Err(format!("--freq {s:?}: need n ≥ 1 and hi ≥ lo"));
        }
        Ok(if log {
            logspace(lo, hi, n)
        } else {
            linspace(lo, hi, n)
        })
    } else {
        s.split(',').map(num).collect()
    }
}

/// Runs the subcommand.
pub fn run(a: &ReceptanceArgs) -> Result<(), String> {
    let track = load_track(&a.track)?;
    let freq_hz = parse_freq(&a.freq, a.log)?;
    let problem = ReceptanceProblem {
        track: track.clone(),
        positions_m: vec![a.x_m],
        freq_hz,
    };
    let r = match a.model {
        ReceptanceModelArg::Analytic => analytic(&problem, SupportSum::Infinite),
        ReceptanceModelArg::Truncated => analytic(
            &problem,
            SupportSum::Truncated(SupportTruncation::default()),
        ),
        ReceptanceModelArg::Fe => fe_receptance(&problem, FeOptions::default()),
    }
    .map_err(|e| e.to_string())?;
    let alpha = &r.alpha[0];
    if a.json {
        let out = serde_json::json!({
            "track": track.id,
            "model": format!("{:?}", a.model).to_lowercase(),
            "x_m": a.x_m,
            "freq_hz": r.freq_hz,
            "re_m_per_n": alpha.iter().map(|v| v.re).collect::<Vec<_>>(),
            "im_m_per_n": alpha.iter().map(|v| v.im).collect::<Vec<_>>(),
        });
        println!("{out}");
    } else {
        println!(
            "# track {}, x = {} m, model {:?}; e^(iωt), displacement positive down",
            track.id, a.x_m, a.model
        );
        println!(
            "{:>12} {:>14} {:>10} {:>14} {:>14}",
            "freq_hz", "|α| m/N", "phase_deg", "re_m_per_n", "im_m_per_n"
        );
        for (f, v) in r.freq_hz.iter().zip(alpha) {
            println!(
                "{:>12.3} {:>14.6e} {:>10.2} {:>14.6e} {:>14.6e}",
                f,
                v.norm(),
                v.arg().to_degrees(),
                v.re,
                v.im
            );
        }
    }
    Ok(())
}

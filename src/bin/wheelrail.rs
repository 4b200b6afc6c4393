//! `wheelrail`: the command-line tool over the wheelrail core.
//!
//! It only parses arguments, reads files and prints; the physics lives in the
//! library.

// The CLI is native-only; under wasm32 (e.g. `wasm-pack test` building all
// targets) this binary compiles to an empty main.
#[cfg(target_arch = "wasm32")]
fn main() {}

#[cfg(not(target_arch = "wasm32"))]
mod cli {
    use clap::{Parser, Subcommand, ValueEnum};
    use std::process::ExitCode;
    use wheelrail::track::Track;
    use wheelrail::track::fe::{FeOptions, fe_receptance};
    use wheelrail::track::receptance::{
        ReceptanceProblem, SupportSum, SupportTruncation, analytic, linspace, logspace,
    };

    /// Vertical wheel–rail interaction over welds and wheel flats (Correa et al., JSV 2012).
    #[derive(Parser, Debug)]
    #[command(name = "wheelrail", version, about, long_about = None)]
    struct Cli {
        #[command(subcommand)]
        command: Option<Command>,
    }

    #[derive(Subcommand, Debug)]
    enum Command {
        /// Print version and build information.
        Info,
        /// Point receptance α(x, f) of a track (m/N), e^{iωt}, displacement positive down.
        Receptance(ReceptanceArgs),
        /// Fit a track's receptances along the bay and write the coefficient set (JSON).
        Fit(FitArgs),
    }

    /// The fitting method.
    #[derive(ValueEnum, Clone, Copy, Debug, PartialEq)]
    enum FitMethodArg {
        /// Vector fitting with poles common to all sections.
        Vf,
        /// The paper's RFP fit per section with GA-chosen binary weights.
        RfpGa,
    }

    #[derive(clap::Args, Debug)]
    struct FitArgs {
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

    /// Which receptance model to use.
    #[derive(ValueEnum, Clone, Copy, Debug, PartialEq)]
    enum ReceptanceModelArg {
        /// Timoshenko Green's function, all supports of the infinite track summed exactly.
        Analytic,
        /// The same, summed over N supports on each side, N chosen by convergence.
        Truncated,
        /// The finite-element track (the independent check).
        Fe,
    }

    #[derive(clap::Args, Debug)]
    struct ReceptanceArgs {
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

    /// Loads a standard track by id, or a track definition file.
    fn load_track(arg: &str) -> Result<Track, String> {
        if Track::standard_ids().contains(&arg) {
            return Track::standard(arg).map_err(|e| e.to_string());
        }
        let text = std::fs::read_to_string(arg).map_err(|e| {
            format!(
                "--track {arg:?} is neither a standard track ({}) nor a readable file: {e}",
                Track::standard_ids().join(", ")
            )
        })?;
        Track::from_json(&text).map_err(|e| format!("{arg}: {e}"))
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

    fn receptance(a: &ReceptanceArgs) -> Result<(), String> {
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

    fn fit_track(a: &FitArgs) -> Result<(), String> {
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
        let text = set.to_json();
        // Write beside the target and rename, so a failed write leaves no
        // partial file and an existing one intact.
        let tmp = a.out.with_extension("json.tmp");
        std::fs::write(&tmp, format!("{text}\n"))
            .and_then(|_| std::fs::rename(&tmp, &a.out))
            .map_err(|e| format!("--out {}: {e}", a.out.display()))?;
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

    pub fn main() -> ExitCode {
        let cli = Cli::parse();
        let result = match &cli.command {
            Some(Command::Info) | None => {
                println!("wheelrail {}", wheelrail::VERSION);
                Ok(())
            }
            Some(Command::Receptance(a)) => receptance(a),
            Some(Command::Fit(a)) => fit_track(a),
        };
        match result {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::from(2)
            }
        }
    }
}

#[cfg(not(target_arch = "wasm32"))]
fn main() -> std::process::ExitCode {
    cli::main()
}

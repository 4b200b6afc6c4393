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
        /// Roll a wheel over a weld or with a wheel flat; print the summary (kN, mm).
        Simulate(SimulateArgs),
        /// The accuracy table: every fast-model path against the FE reference (pieringer2008).
        Validate(ValidateArgs),
        /// Assess weld profiles (a file or a folder): 1 m straightedge and gradient index
        /// against the tolerance band and limit at the line speed, and the worst contact
        /// force over the sleeper bay; one CSV row per file (and an HTML report).
        ///
        /// Exit status: 0 when every file was assessed; otherwise the number of files that
        /// could not be assessed (listed in the reports with their reasons), capped at 125;
        /// with --strict, out-of-tolerance welds count too. A setup error (unknown track,
        /// bad --band file, unwritable --out) stops before any file with status 2 and an
        /// "error:" line. Runs on all cores (RAYON_NUM_THREADS=n to change); a progress bar
        /// is drawn when stderr is a terminal.
        Assess(AssessArgs),
    }

    #[derive(clap::Args, Debug)]
    struct ValidateArgs {
        /// A pieringer2008 coefficient-set file to use instead of the shipped one.
        #[arg(long)]
        fit: Option<std::path::PathBuf>,
        /// Speeds (km/h), comma-separated.
        #[arg(long, value_delimiter = ',', default_values_t = [36.0, 100.0, 180.0])]
        speeds_kmh: Vec<f64>,
        /// Weld profile CSV (x mm, r mm dip positive) [default: the shipped synthetic-dip-0.15mm-1mm.csv].
        #[arg(long)]
        weld: Option<std::path::PathBuf>,
        /// Where the weld's deepest point sits in the bay, fraction of the spacing [default: 10 cm before a sleeper].
        #[arg(long)]
        weld_at: Option<f64>,
        /// Reference mesh: beam elements per sleeper bay.
        #[arg(long, default_value_t = 24)]
        elements_per_bay: usize,
        /// Reference time step (µs).
        #[arg(long, default_value_t = 10.0)]
        dt_us: f64,
        /// Write the table (Markdown) to this file, e.g. docs/accuracy.md.
        #[arg(long)]
        out: Option<std::path::PathBuf>,
        /// Print the report as JSON instead of Markdown.
        #[arg(long)]
        json: bool,
    }

    /// The contact filter of the assessment's runs.
    #[derive(ValueEnum, Clone, Copy, Debug, PartialEq)]
    enum AssessFilterArg {
        /// The paper's moving average over --filter-mm.
        MovingAverage,
        /// The path of a wheel of --wheel-radius-mm rolling over the profile.
        RollingCircle,
        /// The profile as measured.
        None,
    }

    /// Length unit of a profile column.
    #[derive(ValueEnum, Clone, Copy, Debug, PartialEq)]
    enum UnitArg {
        Mm,
        M,
    }

    #[derive(clap::Args, Debug)]
    struct AssessArgs {
        /// A profile file, or a folder searched (with subfolders) for *.csv, *.txt, *.dat.
        input: std::path::PathBuf,
        /// A standard track id (correa2012-table1, pieringer2008): its shipped fit is used.
        #[arg(long)]
        track: String,
        /// A coefficient-set file to use instead of the shipped one.
        #[arg(long)]
        fit: Option<std::path::PathBuf>,
        /// Line speed (km/h): selects the band and the gradient limit, and is the sweep's speed.
        #[arg(long)]
        speed_kmh: f64,
        /// Tolerance bands JSON (default: data/bands/flash-butt-1m.json, built in).
        #[arg(long)]
        band: Option<std::path::PathBuf>,
        /// Gradient-limit JSON (default: data/bands/gradient-index.json, built in).
        #[arg(long)]
        gradient_limits: Option<std::path::PathBuf>,
        /// CSV report to write.
        #[arg(long)]
        out: std::path::PathBuf,
        /// HTML report to write (self-contained, one file).
        #[arg(long)]
        html: Option<std::path::PathBuf>,
        /// The profiles' second column is the height of the running surface (up positive).
        #[arg(long)]
        height_up: bool,
        /// Unit of the profiles' x column.
        #[arg(long, value_enum, default_value = "mm")]
        x_unit: UnitArg,
        /// Unit of the profiles' vertical column.
        #[arg(long, value_enum, default_value = "mm")]
        r_unit: UnitArg,
        /// Weld centre in profile x (mm), where the 1 m straightedge is centred (default: the middle).
        #[arg(long, allow_negative_numbers = true)]
        weld_x_mm: Option<f64>,
        /// Contact filter of the runs.
        #[arg(long, value_enum, default_value = "moving-average")]
        filter: AssessFilterArg,
        /// Moving-average length (mm).
        #[arg(long, default_value_t = 25.0)]
        filter_mm: f64,
        /// Wheel radius of the rolling-circle filter (mm).
        #[arg(long, default_value_t = 460.0)]
        wheel_radius_mm: f64,
        /// Weld positions in the sleeper bay (at least 9).
        #[arg(long, default_value_t = 9)]
        positions: usize,
        /// Static wheel load W (kN).
        #[arg(long, default_value_t = 100.0)]
        wheel_load_kn: f64,
        /// Also count out-of-tolerance welds in the exit status.
        #[arg(long)]
        strict: bool,
    }

    /// Which track ODE path the fast model uses.
    #[derive(ValueEnum, Clone, Copy, Debug, PartialEq)]
    enum PathArg {
        /// The paper's: canonical form per section (Eqs. 4a-4b), a_i and c_i interpolated linearly (on a common-pole fit).
        Paper,
        /// Poles common to the bay (vector fit), residues interpolated.
        CommonPole,
    }

    /// Which model integrates the run.
    #[derive(ValueEnum, Clone, Copy, Debug, PartialEq)]
    enum ModelArg {
        /// The fitted track ODEs (fast).
        Fast,
        /// The full finite-element track (reference; causal tracks only).
        Fe,
    }

    #[derive(clap::Args, Debug)]
    struct SimulateArgs {
        /// A standard track id (correa2012-table1, pieringer2008).
        #[arg(long)]
        track: String,
        /// A coefficient-set file to use instead of the shipped one.
        #[arg(long)]
        fit: Option<std::path::PathBuf>,
        /// Speed (km/h).
        #[arg(long)]
        speed_kmh: f64,
        /// Static wheel load W (kN).
        #[arg(long, default_value_t = 100.0)]
        wheel_load_kn: f64,
        /// Unsprung mass m_w (kg).
        #[arg(long, default_value_t = 600.0)]
        unsprung_kg: f64,
        /// Hertz constant C_H (GN/m^1.5).
        #[arg(long, default_value_t = 93.7)]
        hertz_gn: f64,
        /// Weld profile CSV: x (mm), r (mm, dip positive unless --height-up).
        #[arg(long)]
        weld: Option<std::path::PathBuf>,
        /// The CSV's second column is the height of the running surface (up positive).
        #[arg(long)]
        height_up: bool,
        /// Where the weld's deepest point sits in the bay, as a fraction of the spacing (0 = over a sleeper).
        #[arg(long, default_value_t = 0.0)]
        weld_at: f64,
        /// Contact-filter length (mm).
        #[arg(long, default_value_t = 25.0)]
        filter_mm: f64,
        /// Wheel flat depth d (mm), Eq. (8).
        #[arg(long)]
        flat_depth_mm: Option<f64>,
        /// Wheel flat length l (mm), Eq. (8).
        #[arg(long)]
        flat_length_mm: Option<f64>,
        /// Where the flat first meets the rail, as a fraction of the spacing.
        #[arg(long, default_value_t = 0.0)]
        flat_at: f64,
        /// Wheel radius (m): the flat then recurs once per revolution.
        #[arg(long)]
        wheel_radius_m: Option<f64>,
        /// Distance rolled (m), from a sleeper; the irregularity sits after 3 bays of run-in.
        #[arg(long, default_value_t = 6.0)]
        length_m: f64,
        /// Track ODE path of the fast model.
        #[arg(long, value_enum, default_value = "common-pole")]
        path: PathArg,
        /// The model: fitted ODEs or the FE reference.
        #[arg(long, value_enum, default_value = "fast")]
        model: ModelArg,
        /// Write the series as CSV (x_m, t_s, wheel_mm, rail_mm, irregularity_mm, force_kn).
        #[arg(long)]
        out: Option<std::path::PathBuf>,
        /// Print the summary as JSON.
        #[arg(long)]
        json: bool,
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

    /// The shipped coefficient sets, compiled into the CLI.
    const SHIPPED_FITS: &[(&str, &str)] = &[
        (
            "correa2012-table1",
            include_str!("../../data/fits/correa2012-table1.json"),
        ),
        (
            "correa2012-table1-rfp-ga",
            include_str!("../../data/fits/correa2012-table1-rfp-ga.json"),
        ),
        (
            "correa2012-table1-canonical",
            include_str!("../../data/fits/correa2012-table1-canonical.json"),
        ),
        (
            "pieringer2008",
            include_str!("../../data/fits/pieringer2008.json"),
        ),
        (
            "pieringer2008-rfp-ga",
            include_str!("../../data/fits/pieringer2008-rfp-ga.json"),
        ),
    ];

    /// The shipped set the paper's path uses for a track: one with common
    /// poles whose canonical form double precision holds (`<id>-canonical`
    /// where the track's default set is of too high an order, else the
    /// default set). The per-section RFP–GA sets are refused by that path:
    /// interpolating the c_i of Eq. (4b) between sections with different
    /// poles does not interpolate the receptance (README, "Limits found").
    fn paper_path_fit(track: &str) -> String {
        let canonical = format!("{track}-canonical");
        if SHIPPED_FITS.iter().any(|(n, _)| *n == canonical) {
            canonical
        } else {
            track.to_string()
        }
    }

    /// The coefficient set of `--fit FILE`, or the shipped fit `name`.
    fn coefficient_set(
        fit: Option<&std::path::Path>,
        name: &str,
        track: &str,
    ) -> Result<wheelrail::coefficients::CoefficientSet, String> {
        use wheelrail::coefficients::CoefficientSet;
        if let Some(p) = fit {
            let text =
                std::fs::read_to_string(p).map_err(|e| format!("--fit {}: {e}", p.display()))?;
            return CoefficientSet::from_json(&text).map_err(|e| format!("{}: {e}", p.display()));
        }
        let text = SHIPPED_FITS
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, t)| *t)
            .ok_or_else(|| {
                format!(
                    "--track {track:?}: no shipped fit; the standard tracks are: {}",
                    Track::standard_ids().join(", ")
                )
            })?;
        CoefficientSet::from_json(text).map_err(|e| e.to_string())
    }

    fn assess(a: &AssessArgs) -> Result<u8, String> {
        use wheelrail::assess::{DynamicFilter, batch};
        use wheelrail::irregularity::{LengthUnit, SignConvention};
        use wheelrail::simulate::moving::{MovingTrack, TrackForm};
        let set = coefficient_set(a.fit.as_deref(), &a.track, &a.track)?;
        let track =
            MovingTrack::new(&set.track_fit(), TrackForm::default()).map_err(|e| e.to_string())?;
        let unit = |u| match u {
            UnitArg::Mm => LengthUnit::Millimetres,
            UnitArg::M => LengthUnit::Metres,
        };
        let criteria = batch::load_criteria(a.band.as_deref(), a.gradient_limits.as_deref())?;
        let mut o = batch::BatchOptions::new(&set.track.id, a.speed_kmh, criteria);
        o.csv.x_unit = unit(a.x_unit);
        o.csv.r_unit = unit(a.r_unit);
        if a.height_up {
            o.csv.sign = SignConvention::HeightUp;
        }
        o.geometry.weld_x_mm = a.weld_x_mm;
        o.geometry.moving_average_mm = a.filter_mm;
        o.geometry.wheel_radius_mm = a.wheel_radius_mm;
        o.sweep.positions = a.positions;
        o.sweep.vehicle.wheel_load_n = a.wheel_load_kn * 1e3;
        o.sweep.filter = match a.filter {
            AssessFilterArg::MovingAverage => DynamicFilter::MovingAverage {
                length_mm: a.filter_mm,
            },
            AssessFilterArg::RollingCircle => DynamicFilter::RollingCircle {
                radius_mm: a.wheel_radius_mm,
            },
            AssessFilterArg::None => DynamicFilter::None,
        };
        let summary = batch::run_to_files(&track, &a.input, &o, &a.out, a.html.as_deref())?;
        println!("{summary}");
        Ok(batch::exit_status(&summary.counts, a.strict))
    }

    fn simulate(a: &SimulateArgs) -> Result<(), String> {
        use wheelrail::contact::Contact;
        use wheelrail::irregularity::{
            ContactFilter, CsvOptions, Irregularity, Placement, SignConvention, Weld, WheelFlat,
            parse_profile_csv,
        };
        use wheelrail::reference::{ReferenceOptions, simulate_reference};
        use wheelrail::simulate::moving::{
            Interpolation, MovingTrack, Run, TrackForm, Vehicle, default_method,
        };
        let name = match a.path {
            PathArg::Paper => paper_path_fit(&a.track),
            PathArg::CommonPole => a.track.clone(),
        };
        let set = coefficient_set(a.fit.as_deref(), &name, &a.track)?;
        let l = set.track.sleeper_spacing_m;
        let contact =
            Contact::from_gn_per_m15(a.hertz_gn).map_err(|e| format!("--hertz-gn: {e}"))?;
        let vehicle = Vehicle {
            wheel_load_n: a.wheel_load_kn * 1e3,
            unsprung_mass_kg: a.unsprung_kg,
            contact,
        };
        let mut parts = Vec::new();
        if let Some(p) = &a.weld {
            let text =
                std::fs::read_to_string(p).map_err(|e| format!("--weld {}: {e}", p.display()))?;
            let opts = CsvOptions {
                sign: if a.height_up {
                    SignConvention::HeightUp
                } else {
                    SignConvention::DipPositive
                },
                ..CsvOptions::default()
            };
            let profile = parse_profile_csv(&text, &opts)
                .map_err(|e| format!("--weld {}: {e}", p.display()))?;
            let placement =
                Placement::new(l, 0.0, 3, a.weld_at).map_err(|e| format!("--weld-at: {e}"))?;
            let mut weld = Weld::new(profile, placement);
            weld.filter = if a.filter_mm > 0.0 {
                ContactFilter::MovingAverage {
                    length_mm: a.filter_mm,
                }
            } else {
                ContactFilter::None
            };
            parts.push(Irregularity::Weld(weld));
        }
        match (a.flat_depth_mm, a.flat_length_mm) {
            (Some(depth_mm), Some(length_mm)) => parts.push(Irregularity::Flat(WheelFlat {
                depth_mm,
                length_mm,
                first_contact_m: (3.0 + a.flat_at) * l,
                wheel_radius_m: a.wheel_radius_m,
            })),
            (None, None) => {}
            _ => return Err("--flat-depth-mm and --flat-length-mm go together".into()),
        }
        let irregularity = match parts.len() {
            0 => Irregularity::None,
            1 => parts.remove(0),
            _ => Irregularity::Sum { parts },
        };
        let run = Run {
            vehicle,
            irregularity,
            speed_m_per_s: a.speed_kmh / 3.6,
            x_start_m: 0.0,
            length_m: a.length_m,
            output_step_m: 0.001,
            method: default_method(),
            solver: Default::default(),
        };
        let t0 = std::time::Instant::now();
        let result = match a.model {
            ModelArg::Fast => {
                let form = match a.path {
                    PathArg::Paper => TrackForm::Canonical {
                        interpolation: Interpolation::Linear,
                    },
                    PathArg::CommonPole => TrackForm::default(),
                };
                MovingTrack::new(&set.track_fit(), form)
                    .and_then(|t| t.simulate(&run))
                    .map_err(|e| e.to_string())?
            }
            ModelArg::Fe => simulate_reference(&set.track, &run, &ReferenceOptions::default())
                .map_err(|e| e.to_string())?,
        };
        let ms = t0.elapsed().as_secs_f64() * 1e3;
        let s = &result.summary;
        if let Some(p) = &a.out {
            let mut text = String::from("x_m,t_s,wheel_mm,rail_mm,irregularity_mm,force_kn\n");
            let se = &result.series;
            for i in 0..se.len() {
                text.push_str(&format!(
                    "{},{},{},{},{},{}\n",
                    se.x_m[i],
                    se.t_s[i],
                    se.wheel_m[i] * 1e3,
                    se.rail_m[i] * 1e3,
                    se.irregularity_m[i] * 1e3,
                    se.force_n[i] * 1e-3
                ));
            }
            std::fs::write(p, text).map_err(|e| format!("--out {}: {e}", p.display()))?;
        }
        let losses: Vec<serde_json::Value> = s
            .contact_losses
            .iter()
            .map(|c| {
                serde_json::json!({
                    "start_x_m": c.start_x_m,
                    "end_x_m": c.end_x_m,
                    "length_mm": c.end_x_m.map(|e| (e - c.start_x_m) * 1e3),
                })
            })
            .collect();
        let summary = serde_json::json!({
            "track": set.track.id,
            "model": format!("{:?}", a.model).to_lowercase(),
            "path": match a.path { PathArg::Paper => "paper", PathArg::CommonPole => "common-pole" },
            "speed_kmh": a.speed_kmh,
            "max_force_kn": s.max_force_n * 1e-3,
            "max_force_x_m": s.max_force_x_m,
            "min_force_kn": s.min_force_n * 1e-3,
            "static_force_kn": s.static_force_n * 1e-3,
            "dynamic_increment": s.dynamic_increment,
            "contact_losses": losses,
            "max_rail_displacement_mm": s.max_rail_displacement_m * 1e3,
            "max_wheel_displacement_mm": s.max_wheel_displacement_m * 1e3,
            "steps": s.steps,
            "wall_time_ms": ms,
        });
        if a.json {
            println!("{summary}");
        } else {
            println!(
                "{} at {} km/h ({:?} model): max force {:.2} kN at x = {:.3} m, min {:.2} kN, static {:.2} kN, dynamic increment {:.3}, {} contact loss(es), max rail displacement {:.4} mm; {} steps, {:.1} ms",
                set.track.id,
                a.speed_kmh,
                a.model,
                s.max_force_n * 1e-3,
                s.max_force_x_m,
                s.min_force_n * 1e-3,
                s.static_force_n * 1e-3,
                s.dynamic_increment,
                s.contact_losses.len(),
                s.max_rail_displacement_m * 1e3,
                s.steps,
                ms
            );
        }
        Ok(())
    }

    /// Writes beside the target and renames, so a failed write leaves no
    /// partial file and an existing one intact.
    fn write_atomically(path: &std::path::Path, text: &str) -> Result<(), String> {
        let mut tmp = path.as_os_str().to_owned();
        tmp.push(".tmp");
        let tmp = std::path::PathBuf::from(tmp);
        std::fs::write(&tmp, text)
            .and_then(|_| std::fs::rename(&tmp, path))
            .map_err(|e| format!("--out {}: {e}", path.display()))
    }

    /// The shipped weld the accuracy table uses by default.
    const VALIDATION_WELD: (&str, &str) = (
        "synthetic-dip-0.15mm-1mm.csv",
        include_str!("../../data/welds/synthetic-dip-0.15mm-1mm.csv"),
    );

    fn validate(a: &ValidateArgs) -> Result<(), String> {
        use wheelrail::irregularity::{CsvOptions, parse_profile_csv};
        use wheelrail::reference::ReferenceOptions;
        use wheelrail::reference::validate::{
            NamedProfile, ValidationProblem, track_paths, validate,
        };
        let set = coefficient_set(a.fit.as_deref(), "pieringer2008", "pieringer2008")?;
        if set.track.id != "pieringer2008" {
            return Err(format!(
                "--fit: the accuracy table is for pieringer2008, the set is for {}",
                set.track.id
            ));
        }
        let l = set.track.sleeper_spacing_m;
        let (name, csv) = match &a.weld {
            Some(p) => (
                p.file_name()
                    .map_or_else(String::new, |n| n.to_string_lossy().into_owned()),
                std::fs::read_to_string(p).map_err(|e| format!("--weld {}: {e}", p.display()))?,
            ),
            None => (VALIDATION_WELD.0.to_string(), VALIDATION_WELD.1.to_string()),
        };
        let profile = parse_profile_csv(&csv, &CsvOptions::default())
            .map_err(|e| format!("--weld {name}: {e}"))?;
        let mut weld = NamedProfile::before_sleeper(name.clone(), profile, l);
        if let Some(f) = a.weld_at {
            weld.fraction_of_spacing = f;
        }
        let fraction = weld.fraction_of_spacing;
        let mut problem =
            ValidationProblem::pieringer2008(set.track_fit(), track_paths(), Some(weld))
                .map_err(|e| e.to_string())?;
        problem.speeds_kmh = a.speeds_kmh.clone();
        problem.reference = ReferenceOptions {
            elements_per_bay: a.elements_per_bay,
            dt_s: a.dt_us * 1e-6,
            ..ReferenceOptions::default()
        };
        let t0 = std::time::Instant::now();
        let report = validate(&problem).map_err(|e| e.to_string())?;
        let notes = format!(
            "Generated by `wheelrail validate` (wheelrail {}), release build, in {:.0} s. \
             Track pieringer2008 (causal damping), W = 117.7 kN, m_w = 592.5 kg, \
             C_H = 93.7 GN/m^1.5. Fast model: the vector fit {} \
             (common poles, order {}, {} sections over the half bay) \
             on each track path. Reference: FE track, {} Timoshenko elements per bay, {} bays of \
             margin each side, Newmark average acceleration, Δt = {} µs. Run-in: two bays from \
             x = 0 (over a sleeper); figures are taken after it. Flat: Eq. (8), d = {} mm, \
             l = {} mm. Weld: {name}, deepest point at {:.3} L. Relative errors against the \
             reference in brackets; a contact-loss length whose reference is zero has none.",
            wheelrail::VERSION,
            t0.elapsed().as_secs_f64(),
            a.fit
                .as_ref()
                .map_or("`data/fits/pieringer2008.json`".to_string(), |p| format!(
                    "`{}`",
                    p.display()
                )),
            set.order,
            set.sections_x_m.len(),
            problem.reference.elements_per_bay,
            problem.reference.margin_bays,
            a.dt_us,
            problem.flat_depth_mm,
            problem.flat_length_mm,
            fraction,
        );
        let md = report.to_markdown(
            "Accuracy of the fast model against the FE reference",
            &notes,
        );
        if let Some(p) = &a.out {
            write_atomically(p, &md)?;
            eprintln!("wrote {}", p.display());
        }
        if a.json {
            println!(
                "{}",
                serde_json::to_string_pretty(&report).map_err(|e| e.to_string())?
            );
        } else if a.out.is_none() {
            print!("{md}");
        }
        Ok(())
    }

    /// Restores the default SIGPIPE action, so that `wheelrail … | head`
    /// ends quietly when the reader closes the pipe, as Unix tools do,
    /// instead of panicking in `println!` (Rust ignores SIGPIPE by default).
    #[cfg(unix)]
    fn default_sigpipe() {
        // SAFETY: setting a signal's disposition to SIG_DFL before any other
        // thread exists has no memory-safety preconditions.
        unsafe {
            libc::signal(libc::SIGPIPE, libc::SIG_DFL);
        }
    }

    #[cfg(not(unix))]
    fn default_sigpipe() {}

    pub fn main() -> ExitCode {
        default_sigpipe();
        let cli = Cli::parse();
        if let Some(Command::Assess(a)) = &cli.command {
            return assess(a).map_or_else(
                |e| {
                    eprintln!("error: {e}");
                    ExitCode::from(2)
                },
                ExitCode::from,
            );
        }
        let result = match &cli.command {
            Some(Command::Info) | None => {
                println!("wheelrail {}", wheelrail::VERSION);
                Ok(())
            }
            Some(Command::Receptance(a)) => receptance(a),
            Some(Command::Fit(a)) => fit_track(a),
            Some(Command::Simulate(a)) => simulate(a),
            Some(Command::Validate(a)) => validate(a),
            Some(Command::Assess(_)) => Ok(()),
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

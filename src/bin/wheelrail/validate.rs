//! `wheelrail validate`: the accuracy table of the fast model against the
//! FE reference.

use crate::common::{coefficient_set, write_atomically};

#[derive(clap::Args, Debug)]
pub struct ValidateArgs {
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
    /// Speeds (km/h) of the cases over one voided sleeper, comma-separated; none to skip them.
    #[arg(long, value_delimiter = ',', default_values_t = [100.0, 180.0])]
    voided_speeds_kmh: Vec<f64>,
    /// Speeds (km/h) of the rows of two wheels and a bogie, comma-separated; none to skip them.
    #[arg(long, value_delimiter = ',', default_values_t = [36.0, 100.0, 180.0])]
    vehicle_speeds_kmh: Vec<f64>,
}

/// The shipped weld the accuracy table uses by default.
const VALIDATION_WELD: (&str, &str) = (
    "synthetic-dip-0.15mm-1mm.csv",
    include_str!("../../../data/welds/synthetic-dip-0.15mm-1mm.csv"),
);

/// Runs the subcommand.
pub fn run(a: &ValidateArgs) -> Result<(), String> {
    use wheelrail::accuracy::vehicle::VehicleCases;
    use wheelrail::accuracy::{
        DeviationCases, NamedProfile, ValidationProblem, track_paths, validate,
    };
    use wheelrail::irregularity::{CsvOptions, parse_profile_csv};
    use wheelrail::reference::ReferenceOptions;
    let set = coefficient_set(a.fit.as_deref(), "pieringer2008")?;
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
    let mut weld = NamedProfile::before_sleeper(name.clone(), profile.clone(), l);
    if let Some(f) = a.weld_at {
        weld.fraction_of_spacing = f;
    }
    let fraction = weld.fraction_of_spacing;
    let mut problem = ValidationProblem::pieringer2008(set.track_fit(), track_paths(), Some(weld))
        .map_err(|e| e.to_string())?;
    problem.speeds_kmh = a.speeds_kmh.clone();
    problem.reference = ReferenceOptions {
        elements_per_bay: a.elements_per_bay,
        dt_s: a.dt_us * 1e-6,
        ..ReferenceOptions::default()
    };
    let t0 = std::time::Instant::now();
    let stretch_note = if a.voided_speeds_kmh.is_empty() {
        String::new()
    } else {
        let t1 = std::time::Instant::now();
        let dc = DeviationCases::voided_sleeper(&set, a.voided_speeds_kmh.clone())
            .map_err(|e| format!("fitting the stretch over a voided sleeper: {e}"))?;
        let st = dc
            .set
            .stretch
            .as_ref()
            .ok_or("the stretch fit has no stretch")?;
        let note = format!(
            " Over a voided sleeper: the stretch fit (common poles, order {}, the half bay's \
             {} sections and {} sections every {:.1} mm over ±{} bays, receptance at the \
             stretch ends within {:.2} % of the periodic track's) took {:.1} s.",
            dc.set.order,
            dc.set.sections_x_m.len(),
            st.sections_x_m.len(),
            1e3 * (st.sections_x_m[1] - st.sections_x_m[0]),
            st.bays_each_side,
            100.0 * st.end_change,
            t1.elapsed().as_secs_f64()
        );
        problem.deviations = Some(dc);
        note
    };
    if !a.vehicle_speeds_kmh.is_empty() {
        let mut cases =
            VehicleCases::pieringer2008(name.clone(), profile, a.vehicle_speeds_kmh.clone())
                .map_err(|e| e.to_string())?;
        cases.reference = problem.reference;
        problem.vehicles = Some(cases);
    }
    let report = validate(&problem).map_err(|e| e.to_string())?;
    let notes = format!(
        "Generated by `wheelrail validate` (wheelrail {}), {} build, in {:.0} s. \
         Track pieringer2008 (causal damping), W = 117.7 kN, m_w = 592.5 kg, \
         C_H = 93.7 GN/m^1.5. Fast model: the vector fit {} \
         (common poles, order {}, {} sections over the half bay) \
         on each track path. Reference: FE track, {} Timoshenko elements per bay, {} bays of \
         margin each side, Newmark average acceleration, Δt = {} µs. Run-in: two bays from \
         x = 0 (over a sleeper); figures are taken after it. Flat: Eq. (8), d = {} mm, \
         l = {} mm. Weld: {name}, deepest point at {:.3} L. Relative errors against the \
         reference in brackets; a contact-loss length whose reference is zero has none.{stretch_note}",
        wheelrail::VERSION,
        if cfg!(debug_assertions) {
            "dev"
        } else {
            "release"
        },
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

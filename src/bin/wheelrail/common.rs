//! What the subcommands share: loading tracks and coefficient sets, and
//! writing files atomically.

use wheelrail::coefficients::{CoefficientSet, shipped_json, stretch_hash};
use wheelrail::irregularity::{
    ColumnRef, CsvOptions, DecimalMark, Delimiter, LengthUnit, ReadReport, SignConvention,
};
use wheelrail::track::Track;
use wheelrail::track::deviations::Deviations;

/// Loads a standard track by id, or a track definition file.
pub fn load_track(arg: &str) -> Result<Track, String> {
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

/// The coefficient set of `--fit FILE`, or the shipped set `name`.
pub fn coefficient_set(
    fit: Option<&std::path::Path>,
    name: &str,
) -> Result<CoefficientSet, String> {
    if let Some(p) = fit {
        let text = std::fs::read_to_string(p).map_err(|e| format!("--fit {}: {e}", p.display()))?;
        return CoefficientSet::from_json(&text).map_err(|e| format!("{}: {e}", p.display()));
    }
    let text = shipped_json(name).ok_or_else(|| {
        format!(
            "--track {name:?}: no shipped fit; the shipped sets are: {}",
            wheelrail::coefficients::SHIPPED_SETS.join(", ")
        )
    })?;
    CoefficientSet::from_json(text).map_err(|e| e.to_string())
}

/// Reads a deviations file (`{"schema_version": 1, "supports": [...]}`).
pub fn load_deviations(path: &std::path::Path) -> Result<Deviations, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("--deviations {}: {e}", path.display()))?;
    Deviations::from_json(&text).map_err(|e| format!("--deviations {}: {e}", path.display()))
}

/// Reads a vehicle file (`--vehicle`): its errors name the file and the
/// field (`wheels[1].offset_m`).
pub fn load_vehicle(path: &std::path::Path) -> Result<wheelrail::vehicle::VehicleDoc, String> {
    let text =
        std::fs::read_to_string(path).map_err(|e| format!("--vehicle {}: {e}", path.display()))?;
    wheelrail::vehicle::VehicleDoc::from_json(&text)
        .map_err(|e| format!("--vehicle {}: {e}", path.display()))
}

/// Where fitted stretches are cached: `$WHEELRAIL_CACHE`, else
/// `$XDG_CACHE_HOME/wheelrail`, else `~/.cache/wheelrail`.
fn cache_dir() -> Option<std::path::PathBuf> {
    let env = |k: &str| std::env::var_os(k).filter(|v| !v.is_empty());
    env("WHEELRAIL_CACHE")
        .map(std::path::PathBuf::from)
        .or_else(|| env("XDG_CACHE_HOME").map(|d| std::path::Path::new(&d).join("wheelrail")))
        .or_else(|| env("HOME").map(|h| std::path::Path::new(&h).join(".cache/wheelrail")))
}

/// `set` with a stretch fitted for `deviations` on its track: the set
/// itself when it already carries that fit, else a cached fit (by the hash
/// of track and deviations), else a new fit with the set's options
/// (cached when the cache directory is writable).
pub fn stretch_set(set: CoefficientSet, deviations: &Deviations) -> Result<CoefficientSet, String> {
    let hash = stretch_hash(&set.track, deviations);
    if set.stretch.as_ref().is_some_and(|s| s.hash == hash) {
        return Ok(set);
    }
    let cached = cache_dir().map(|d| d.join(format!("stretch-{hash}.json")));
    if let Some(p) = &cached
        && let Ok(text) = std::fs::read_to_string(p)
        && let Ok(c) = CoefficientSet::from_json(&text)
        && c.stretch.as_ref().is_some_and(|s| s.hash == hash)
    {
        eprintln!("using the stretch fit cached in {}", p.display());
        return Ok(c);
    }
    eprintln!("fitting the stretch over the support deviations (receptance and vector fit)…");
    let t0 = std::time::Instant::now();
    let fitted = wheelrail::scenario::supports::fit_stretch(&set, deviations, &mut |_, _| true)
        .map_err(|e| format!("fitting the stretch: {e}"))?;
    if let Some(st) = fitted.stretch_summary() {
        eprintln!(
            "stretch fitted in {:.1} s: {st}",
            t0.elapsed().as_secs_f64()
        );
    }
    if let Some(p) = &cached {
        let written = p
            .parent()
            .map_or(Ok(()), std::fs::create_dir_all)
            .map_err(|e| e.to_string())
            .and_then(|_| write_atomically(p, &fitted.to_json()));
        if written.is_ok() {
            eprintln!("cached in {}", p.display());
        }
    }
    Ok(fitted)
}

/// Writes beside the target and renames, so a failed write leaves no
/// partial file and an existing one intact.
pub fn write_atomically(path: &std::path::Path, text: &str) -> Result<(), String> {
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".tmp");
    let tmp = std::path::PathBuf::from(tmp);
    std::fs::write(&tmp, text)
        .and_then(|_| std::fs::rename(&tmp, path))
        .map_err(|e| format!("--out {}: {e}", path.display()))
}

/// The P2 calculation's options (Jenkins et al. 1974), shared by
/// `wheelrail p2` and `wheelrail simulate`; unset options keep the
/// scenario's values (by default the British Rail track values).
#[derive(clap::Args, Debug, Clone, Default)]
pub struct P2Args {
    /// Total dip angle 2α (mrad) [default: from the weld profile's ramps].
    #[arg(long, allow_negative_numbers = true)]
    pub dip_angle_mrad: Option<f64>,
    /// Ramp base each side of the deepest point, for the dip angle from a profile (mm) [default: 200].
    #[arg(long, allow_negative_numbers = true)]
    pub dip_base_mm: Option<f64>,
    /// Equivalent track stiffness per wheel Kt (MN/m) [default: 150].
    #[arg(long, allow_negative_numbers = true)]
    pub track_stiffness_mn_per_m: Option<f64>,
    /// Equivalent track damping per wheel Ct (kN·s/m) [default: 55.4].
    #[arg(long, allow_negative_numbers = true)]
    pub track_damping_kns_per_m: Option<f64>,
    /// Equivalent track mass per wheel Mt (kg) [default: 245].
    #[arg(long, allow_negative_numbers = true)]
    pub track_mass_kg: Option<f64>,
    /// Cut-off of the low-pass filter giving the simulated force's P2-like part (Hz) [default: 200].
    #[arg(long, allow_negative_numbers = true)]
    pub low_pass_hz: Option<f64>,
}

impl P2Args {
    /// Sets the given options on `p`.
    pub fn apply(&self, p: &mut wheelrail::scenario::p2::P2Input) {
        if self.dip_angle_mrad.is_some() {
            p.dip_angle_mrad = self.dip_angle_mrad;
        }
        set(self.dip_base_mm, &mut p.dip_base_mm);
        set(
            self.track_stiffness_mn_per_m,
            &mut p.track_stiffness_mn_per_m,
        );
        set(self.track_damping_kns_per_m, &mut p.track_damping_kns_per_m);
        set(self.track_mass_kg, &mut p.track_mass_kg);
        set(self.low_pass_hz, &mut p.low_pass_hz);
    }
}

/// An option given on the command line replaces the scenario's value.
pub fn set<T>(given: Option<T>, value: &mut T) {
    if let Some(v) = given {
        *value = v;
    }
}

/// Length unit of a profile column: every unit the table reader converts.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq)]
pub enum UnitArg {
    /// Millimetres.
    Mm,
    /// Centimetres.
    Cm,
    /// Decimetres.
    Dm,
    /// Metres.
    M,
    /// Micrometres.
    #[value(alias = "µm")]
    Um,
    /// Nanometres.
    Nm,
    /// International inches (25.4 mm).
    #[value(alias = "inch")]
    In,
    /// International feet (304.8 mm).
    Ft,
    /// Thousandths of an inch (0.0254 mm).
    #[value(alias = "mil")]
    Thou,
}

impl From<UnitArg> for LengthUnit {
    fn from(u: UnitArg) -> Self {
        match u {
            UnitArg::Mm => LengthUnit::Millimetres,
            UnitArg::Cm => LengthUnit::Centimetres,
            UnitArg::Dm => LengthUnit::Decimetres,
            UnitArg::M => LengthUnit::Metres,
            UnitArg::Um => LengthUnit::Micrometres,
            UnitArg::Nm => LengthUnit::Nanometres,
            UnitArg::In => LengthUnit::Inches,
            UnitArg::Ft => LengthUnit::Feet,
            UnitArg::Thou => LengthUnit::Thou,
        }
    }
}

/// Sign of the profile's r column.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq)]
pub enum SignArg {
    /// r positive = dip (the paper's convention).
    DipPositive,
    /// The height of the running surface, up positive (negated on reading).
    HeightUp,
}

/// Decimal mark of the profile's numbers.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq)]
pub enum DecimalArg {
    /// 0.25
    Point,
    /// 0,25
    Comma,
}

/// Field delimiter of the profile file.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq)]
pub enum DelimiterArg {
    /// ,
    Comma,
    /// ;
    Semicolon,
    /// A tab.
    Tab,
    /// Spaces or tabs.
    Whitespace,
}

/// How to read weld profile files, shared by `simulate`, `assess` and `p2`;
/// every option is detected from the file (header, data) when not given.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct ProfileReadArgs {
    /// The profile's x column: a header name (or unique prefix) or a 1-based number [default: from the header, or column 1 of two].
    #[arg(long = "x-col", value_name = "NAME|N")]
    pub x_col: Option<ColumnRef>,
    /// The profile's r column: a header name (or unique prefix) or a 1-based number [default: from the header, or column 2 of two].
    #[arg(long = "r-col", value_name = "NAME|N")]
    pub r_col: Option<ColumnRef>,
    /// Unit of the profile's x column [default: the header's, else mm].
    #[arg(long, value_enum)]
    pub x_unit: Option<UnitArg>,
    /// Unit of the profile's r column [default: the header's, else mm].
    #[arg(long, value_enum)]
    pub r_unit: Option<UnitArg>,
    /// Sign of the profile's r column [default: from the header's words (height, elevation, level: height-up), else dip-positive].
    #[arg(long, value_enum, conflicts_with = "height_up")]
    pub sign: Option<SignArg>,
    /// The profile's r column is the height of the running surface (up positive): --sign height-up.
    #[arg(long)]
    pub height_up: bool,
    /// Decimal mark of the profile's numbers [default: detected].
    #[arg(long, value_enum)]
    pub decimal: Option<DecimalArg>,
    /// Field delimiter of the profile file [default: detected].
    #[arg(long, value_enum)]
    pub delimiter: Option<DelimiterArg>,
}

impl ProfileReadArgs {
    /// The reader's options.
    pub fn options(&self) -> CsvOptions {
        CsvOptions {
            x_unit: self.x_unit.map(LengthUnit::from),
            r_unit: self.r_unit.map(LengthUnit::from),
            sign: match (self.sign, self.height_up) {
                (Some(SignArg::HeightUp), _) | (None, true) => Some(SignConvention::HeightUp),
                (Some(SignArg::DipPositive), _) => Some(SignConvention::DipPositive),
                (None, false) => None,
            },
            x_column: self.x_col.clone(),
            r_column: self.r_col.clone(),
            delimiter: self.delimiter.map(|d| match d {
                DelimiterArg::Comma => Delimiter::Comma,
                DelimiterArg::Semicolon => Delimiter::Semicolon,
                DelimiterArg::Tab => Delimiter::Tab,
                DelimiterArg::Whitespace => Delimiter::Whitespace,
            }),
            decimal: self.decimal.map(|d| match d {
                DecimalArg::Point => DecimalMark::Point,
                DecimalArg::Comma => DecimalMark::Comma,
            }),
        }
    }

    /// Whether any option is given.
    pub fn any(&self) -> bool {
        self.options() != CsvOptions::default()
    }
}

/// Prints the reader's one-line summary (`read: columns …, units …, sign
/// … (from …)`) and its warnings, for the text output.
pub fn print_read_report(report: &ReadReport) {
    println!("read: {}", report.summary());
    for w in &report.warnings {
        println!("warning ({}): {}", w.code.name(), w.message);
    }
}

/// The weld of profile file `path`, read with `args` (see
/// [`ProfileReadArgs`]), and the reader's report.
pub fn weld_from_file(
    path: &std::path::Path,
    args: &ProfileReadArgs,
) -> Result<(wheelrail::scenario::WeldInput, Option<ReadReport>), String> {
    use wheelrail::scenario::{Scenario, WeldInput};
    let w = WeldInput {
        file: Some(path.display().to_string()),
        csv: Some(args.options()),
        ..WeldInput::default()
    };
    let mut one = Scenario {
        weld: Some(w),
        ..Scenario::default()
    };
    let report = one
        .read_files_reported(|f| std::fs::read_to_string(f).map_err(|e| e.to_string()))
        .map_err(|e| format!("--weld: {e}"))?;
    Ok((one.weld.take().unwrap_or_default(), report))
}

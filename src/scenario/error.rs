//! The scenario's error type: every variant names the interface field it
//! concerns ([`ScenarioError::field`], the JSON path in a scenario file) and
//! speaks in the interface's units.

use crate::assess::{AssessError, Criteria, CriteriaDocument};
use crate::coefficients::CoefficientError;
use crate::input::InputError;
use crate::irregularity::ContactFilter;
#[cfg(any(not(target_arch = "wasm32"), feature = "worker"))]
use crate::irregularity::CsvError;
use crate::irregularity::IrregularityError;
use crate::simulate::moving::SimError;
use crate::track::custom::CustomTrackError;

/// Why a scenario cannot be run as given.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScenarioError {
    /// A number out of range or missing, in its interface unit
    /// (`speed 0 km/h: must be > 0`).
    #[error(transparent)]
    Input(#[from] InputError),
    /// The scenario document could not be read.
    #[error("scenario: at {path}: {message}")]
    Json {
        /// JSON path of the problem (`.` for the whole document).
        path: String,
        /// The parser's message.
        message: String,
    },
    /// The document is of another schema version.
    #[error("scenario: schema_version {found} is not supported (this build reads {expected})")]
    SchemaVersion {
        /// Found.
        found: u32,
        /// Read by this build.
        expected: u32,
    },
    /// No shipped coefficient set of that name.
    #[error("track {id:?}: not a shipped coefficient set; the shipped sets are {known}")]
    UnknownTrack {
        /// The name asked for.
        id: String,
        /// The shipped names.
        known: String,
    },
    /// A custom track is asked for without its parameters.
    #[error("track \"custom\": the custom_track parameters are missing")]
    MissingCustomTrack,
    /// The custom track's parameters are invalid.
    #[error(transparent)]
    CustomTrack(#[from] CustomTrackError),
    /// The coefficient set could not be read or fitted.
    #[error("track: {message}")]
    CoefficientSet {
        /// The core's message.
        message: String,
    },
    /// The track ODE form cannot be built from this coefficient set.
    #[error("track ODE form {path}: {source}")]
    TrackPath {
        /// `"common-pole"` or `"paper"`.
        path: &'static str,
        /// Why.
        source: SimError,
    },
    /// The weld profile is invalid (the samples, or a filter of them).
    #[error("weld profile: {source}")]
    Profile {
        /// Interface field (`"weld"`, `"contact_filter.radius_mm"`).
        field: String,
        /// Why.
        source: IrregularityError,
    },
    /// The weld profile's file could not be read.
    #[error("weld file {file}: {message}")]
    ProfileFile {
        /// The file as named in the scenario.
        file: String,
        /// Why.
        message: String,
    },
    /// The weld profile's CSV text could not be read (not in the page's
    /// module, which reads no files).
    #[cfg(any(not(target_arch = "wasm32"), feature = "worker"))]
    #[error("weld file {file}: {source}")]
    ProfileCsv {
        /// The file as named.
        file: String,
        /// Why (boxed: the reader's errors carry the line's text).
        source: Box<CsvError>,
    },
    /// The weld gives neither samples nor a file, or both.
    #[error("weld: {reason}")]
    ProfileSource {
        /// What is wrong.
        reason: &'static str,
    },
    /// The irregularity does not fit the run (it starts inside the run-in,
    /// or the run is too short).
    #[error("{field}: {source}")]
    Layout {
        /// Interface field (`"weld.position_fraction_of_bay"`, `"run.length_m"`).
        field: &'static str,
        /// The core's reason.
        source: SimError,
    },
    /// The run itself failed (a numerical failure, an integrator limit).
    #[error("simulation: {0}")]
    Simulation(SimError),
    /// The FE reference refused or failed.
    #[error("finite-element reference: {message}")]
    Reference {
        /// The reference's message.
        message: String,
    },
    /// The acceptance criteria are invalid.
    #[error("acceptance criteria: {source}")]
    Criteria {
        /// Interface field (`"assessment.criteria.bands.bands[1].from_kmh"`).
        field: String,
        /// Why.
        source: AssessError,
    },
    /// The weld's geometry cannot be assessed (too short for the
    /// straightedge, a speed the criteria do not cover).
    #[error("weld geometry: {source}")]
    Assessment {
        /// Interface field (`"weld"`, `"speed_kmh"`, `"assessment.weld_x_mm"`).
        field: String,
        /// Why.
        source: AssessError,
    },
    /// The FE reference cannot verify this track (hysteretic damping).
    #[error(
        "verification: {track} has hysteretic damping (loss factors), which no time-domain model follows exactly, so the finite-element reference cannot run it; verification needs a causal track (viscous or stiffness-proportional damping, e.g. pieringer2008 or a custom track with viscous pads and ballast)"
    )]
    NotVerifiable {
        /// The track's name.
        track: String,
    },
    /// The P2 force cannot be given (a ramp base beyond the profile, an
    /// overdamped track, a cut-off the samples do not resolve).
    #[error("P2 force: {message}")]
    P2 {
        /// Interface field (`"assessment.p2.dip_base_mm"`).
        field: String,
        /// Why.
        message: String,
    },
    /// The weld could not be assessed (a long profile's weld: why).
    #[error("{reason}")]
    Unassessed {
        /// Interface field at fault.
        field: String,
        /// Why.
        reason: String,
    },
    /// One run of a sweep failed.
    #[error("{field}: {source}")]
    Sweep {
        /// Interface field of the swept value (`"speeds_kmh[3]"`).
        field: String,
        /// Why that run failed.
        source: Box<ScenarioError>,
    },
    /// The deviations file is invalid, or does not fit the run.
    #[error("{field}: {message}")]
    Deviations {
        /// JSON path (`"deviations.supports[0].ballast_stiffness_factor"`).
        field: String,
        /// What is wrong, in interface units.
        message: String,
    },
    /// The coefficient set has no fit for the scenario's deviations.
    #[error(
        "deviations: the coefficient set has no fit for these support deviations; fit them first \
         (wheelrail fit --deviations, or the page's fit)"
    )]
    StretchNotFitted,
    /// The vehicle (its wheels, its bogie, the flat's wheel) is invalid,
    /// or its track cannot be fitted.
    #[error("{message}")]
    Vehicle {
        /// JSON path (`"vehicle.wheels[1].offset_m"`, `"flat_wheel"`).
        field: String,
        /// What is wrong, in interface units, starting with the field.
        message: String,
    },
    /// Not available on this front end (e.g. a file in the browser).
    #[error("{field}: {reason}")]
    Unsupported {
        /// Interface field.
        field: &'static str,
        /// Why.
        reason: &'static str,
    },
}

impl ScenarioError {
    /// The interface field this error concerns: a JSON path in the scenario
    /// (`"speed_kmh"`, `"vehicle.wheel_load_kn"`, `"weld"`,
    /// `"custom_track.pad_stiffness_kn_per_mm"`, …).
    pub fn field(&self) -> String {
        use ScenarioError as E;
        match self {
            E::Input(e) => e.field().to_string(),
            E::Json { path, .. } => {
                if path == "." || path.is_empty() {
                    "scenario".into()
                } else {
                    path.clone()
                }
            }
            E::SchemaVersion { .. } => "schema_version".into(),
            E::UnknownTrack { .. } | E::CoefficientSet { .. } => "track".into(),
            E::MissingCustomTrack => "custom_track".into(),
            E::CustomTrack(e) => e.field(),
            E::TrackPath { .. } => "track_path".into(),
            E::NotVerifiable { .. } => "track".into(),
            E::Profile { field, .. } => field.clone(),
            E::ProfileFile { .. } => "weld.file".into(),
            #[cfg(any(not(target_arch = "wasm32"), feature = "worker"))]
            E::ProfileCsv { .. } => "weld.file".into(),
            E::ProfileSource { .. } => "weld".into(),
            E::Layout { field, .. } => (*field).into(),
            E::Simulation(_) => "run".into(),
            E::Reference { .. } => "run.model".into(),
            E::Criteria { field, .. } | E::Assessment { field, .. } => field.clone(),
            E::Sweep { field, .. } | E::P2 { field, .. } | E::Unassessed { field, .. } => {
                field.clone()
            }
            E::Unsupported { field, .. } => (*field).into(),
            E::Deviations { field, .. } | E::Vehicle { field, .. } => field.clone(),
            E::StretchNotFitted => "deviations".into(),
        }
    }

    pub(crate) fn deviations(e: crate::track::deviations::DeviationError) -> Self {
        ScenarioError::Deviations {
            field: format!("deviations.{}", e.field()),
            message: e.to_string(),
        }
    }

    pub(crate) fn coefficients(e: CoefficientError) -> Self {
        ScenarioError::CoefficientSet {
            message: e.to_string(),
        }
    }
}

/// The interface field of a profile error under `filter`.
pub(crate) fn profile_error(filter: ContactFilter, source: IrregularityError) -> ScenarioError {
    let field = match (&source, filter) {
        (IrregularityError::TooLarge { .. }, ContactFilter::RollingCircle { .. }) => {
            "contact_filter.radius_mm"
        }
        _ => "weld",
    };
    ScenarioError::Profile {
        field: field.into(),
        source,
    }
}

/// The interface field of a run's error: the layout ones name the input
/// that moves the irregularity or the run's end.
pub(crate) fn sim_error(e: SimError) -> ScenarioError {
    match e {
        SimError::IrregularityInRunIn { .. } => ScenarioError::Layout {
            field: "weld",
            source: e,
        },
        SimError::LengthShorterThanRunIn { .. } => ScenarioError::Layout {
            field: "run.length_m",
            source: e,
        },
        SimError::Irregularity(source) => ScenarioError::Profile {
            field: "weld".into(),
            source,
        },
        e => ScenarioError::Simulation(e),
    }
}

/// The shipped acceptance criteria (errors name `assessment.criteria`: the
/// criteria a scenario without its own takes).
pub fn shipped_criteria() -> Result<Criteria, ScenarioError> {
    Criteria::shipped().map_err(|source| ScenarioError::Criteria {
        field: "assessment.criteria".into(),
        source,
    })
}

/// Validates both criteria documents; errors name the field under
/// `assessment.criteria.`.
pub(crate) fn check_criteria(c: &CriteriaDocument) -> Result<Criteria, ScenarioError> {
    c.validated().map_err(|(doc, e)| {
        use AssessError as E;
        let inner = match &e {
            E::InvalidParameter { field, .. }
            | E::Empty { field, .. }
            | E::SpeedRangeNotContiguous { field, .. }
            | E::SpeedsNotIncreasing { field, .. }
            | E::OpenRangeNotLast { field } => Some(field.clone()),
            _ => None,
        };
        ScenarioError::Criteria {
            field: match inner {
                Some(f) => format!("assessment.criteria.{doc}.{f}"),
                None => format!("assessment.criteria.{doc}"),
            },
            source: e,
        }
    })
}

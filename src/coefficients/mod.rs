//! Fitted coefficient sets: a track's receptances at sections along the
//! sleeper bay, fitted with stable rational functions ([`crate::fit`]),
//! stored as the JSON files that ship in `data/fits/` and that the browser
//! loads. This is the paper's Sect. 2.4 done once per track, offline.
//!
//! **Sections.** By symmetry of the bay about midspan, α(x) = α(L − x), so
//! the sections cover half a bay, x ∈ [0, L/2]: every 4 cm from the sleeper
//! (the paper's spacing) and midspan itself; a section closer than 1 cm to
//! midspan is dropped in its favour. The simulation mirrors the other half.
//!
//! **Frequency lines.** The static line (0 Hz, from
//! [`static_compliance`]), 30 log-spaced lines 1–100 Hz for the low-frequency
//! behaviour that sleeper passing excites, and lines every 10 Hz from 100 Hz
//! to f_max for the track, sleeper and pinned–pinned resonances.
//!
//! **Schema** (`schema_version` [`COEFFICIENT_SCHEMA_VERSION`]): see
//! [`CoefficientSet`]; the README documents it for users.

use crate::C64;
use crate::fit::{
    BayModel, FitError, FitOptions, FitProblem, FitStatus, MethodKind, OrderSelection,
    RationalPolynomial, SectionErrors, fit,
};
use crate::track::receptance::{
    ReceptanceProblem, linspace, logspace, periodic, static_compliance,
};
use crate::track::{Track, TrackError};
use serde::{Deserialize, Serialize};
use thiserror::Error;

pub mod stretch;
pub use stretch::{
    StretchFit, StretchOptions, generate_stretch, generate_stretch_from, stretch_hash, stretch_key,
};
mod summary;
pub use summary::StretchSummary;

/// The schema version of coefficient-set files.
pub const COEFFICIENT_SCHEMA_VERSION: u32 = 1;

/// The coefficient sets that ship in `data/fits/` (file `<name>.json`).
pub const SHIPPED_SETS: &[&str] = &[
    "correa2012-table1",
    "correa2012-table1-canonical",
    "correa2012-table1-rfp-ga",
    "pieringer2008",
    "pieringer2008-rfp-ga",
];

/// The JSON text of shipped set `name` (compiled into native builds; the
/// browser fetches `data/fits/<name>.json`).
#[cfg(not(target_arch = "wasm32"))]
pub fn shipped_json(name: &str) -> Option<&'static str> {
    Some(match name {
        "correa2012-table1" => include_str!("../../data/fits/correa2012-table1.json"),
        "correa2012-table1-canonical" => {
            include_str!("../../data/fits/correa2012-table1-canonical.json")
        }
        "correa2012-table1-rfp-ga" => include_str!("../../data/fits/correa2012-table1-rfp-ga.json"),
        "pieringer2008" => include_str!("../../data/fits/pieringer2008.json"),
        "pieringer2008-rfp-ga" => include_str!("../../data/fits/pieringer2008-rfp-ga.json"),
        _ => return None,
    })
}

/// The paper's section spacing, 4 cm (Sect. 2.4).
pub const PAPER_SECTION_SPACING_M: f64 = 0.04;

/// Errors from generating or loading a coefficient set.
#[derive(Debug, Error)]
pub enum CoefficientError {
    /// The track definition is invalid.
    #[error(transparent)]
    Track(#[from] TrackError),
    /// The fit failed.
    #[error("fit: {0}")]
    Fit(#[from] FitError),
    /// The file is of another schema version.
    #[error("coefficient set schema_version {found} is not supported (expected {expected})")]
    SchemaVersion {
        /// Found in the file.
        found: u32,
        /// Supported.
        expected: u32,
    },
    /// The JSON text could not be parsed.
    #[error("coefficient set is not valid JSON for this schema: {0}")]
    Parse(String),
    /// A field is invalid.
    #[error("{field}: {reason}")]
    Invalid {
        /// The field.
        field: String,
        /// What is wrong.
        reason: String,
    },
}

/// Options of [`generate`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GenerateOptions {
    /// Fit method, order selection and its settings.
    pub fit: FitOptions,
    /// Number of sections over half a bay (equally spaced, sleeper to
    /// midspan, ≥ 2); `None` for the paper's 4 cm spacing plus midspan.
    pub sections: Option<usize>,
    /// Highest frequency line, Hz.
    pub fmax_hz: f64,
}

impl GenerateOptions {
    /// The fit's order selection.
    pub fn order_selection(&self) -> OrderSelection {
        self.fit.order.clone()
    }
}

impl Default for GenerateOptions {
    /// Vector fitting with automatic order, 4 cm sections, f_max = 2.5 kHz.
    fn default() -> Self {
        GenerateOptions {
            fit: FitOptions::default(),
            sections: None,
            fmax_hz: 2500.0,
        }
    }
}

/// One section's model in the paper's polynomial form (derived from the
/// pole–residue form, informational): B(σ)/A(σ), σ = s / `s_scale`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SectionPolynomial {
    /// Section position x (m) from the sleeper.
    pub x_m: f64,
    /// The polynomials (Eq. 1), with σ = s / s_scale, s_scale = 2π f_max.
    pub polynomial: RationalPolynomial,
}

/// A fitted coefficient set, as stored in `data/fits/<id>.json`.
///
/// The same type in every build. The browser's page module reads a file
/// through [`RunFields`] (what a run needs), so that the readers of the fit's
/// options, polynomial form, error statistics and notes stay out of its code.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CoefficientSet {
    /// [`COEFFICIENT_SCHEMA_VERSION`].
    pub schema_version: u32,
    /// The program that wrote it, e.g. "wheelrail 0.1.0".
    pub generator: String,
    /// The track definition the receptances came from.
    pub track: Track,
    /// FNV-1a 64-bit hash (hex) of the track definition's compact JSON, to
    /// tell at a glance whether two sets share a track.
    pub track_hash: String,
    /// The options used.
    pub options: GenerateOptions,
    /// Fit method that produced the model.
    pub method: MethodKind,
    /// Lowest and highest frequency line, Hz (the lowest is the 0 Hz static
    /// line).
    pub band_hz: [f64; 2],
    /// Number of frequency lines fitted.
    pub frequency_lines: usize,
    /// Section positions x (m) from a sleeper, increasing, covering
    /// [0, L/2]; the other half of the bay is the mirror image.
    pub sections_x_m: Vec<f64>,
    /// How the other half of the bay is obtained.
    pub symmetry: String,
    /// Model order (poles per section = states of the track ODE).
    pub order: usize,
    /// The fitted model, pole–residue form (poles rad/s, residues m/(N·s)).
    pub model: BayModel,
    /// The same model per section as the paper's polynomials (Eq. 1).
    pub polynomials: Vec<SectionPolynomial>,
    /// Fit status.
    pub status: FitStatus,
    /// Fit errors per section (magnitude dB, phase degrees, per band).
    pub errors: Vec<SectionErrors>,
    /// Notes of the fit (e.g. the 0 Hz phase forced to 0).
    pub notes: Vec<String>,
    /// Sections over a stretch of non-identical bays (local support
    /// deviations), fitted with the same poles; absent for a periodic
    /// track.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stretch: Option<StretchFit>,
}

/// The fields of a [`CoefficientSet`] that a run needs, as the browser's page
/// module reads a file: the fit's options, polynomial form, error statistics
/// and notes are passed over (left at their defaults in the set), and other
/// fields are not refused there (the native and worker readers refuse them).
#[cfg(any(
    all(test, not(target_arch = "wasm32")),
    all(target_arch = "wasm32", not(feature = "worker"))
))]
#[derive(Deserialize)]
struct RunFields {
    schema_version: u32,
    generator: String,
    track: Track,
    track_hash: String,
    method: MethodKind,
    band_hz: [f64; 2],
    frequency_lines: usize,
    sections_x_m: Vec<f64>,
    symmetry: String,
    order: usize,
    model: BayModel,
    status: FitStatus,
    #[serde(default)]
    stretch: Option<stretch::StretchRunFields>,
}

#[cfg(any(
    all(test, not(target_arch = "wasm32")),
    all(target_arch = "wasm32", not(feature = "worker"))
))]
impl From<RunFields> for CoefficientSet {
    fn from(f: RunFields) -> Self {
        CoefficientSet {
            schema_version: f.schema_version,
            generator: f.generator,
            track: f.track,
            track_hash: f.track_hash,
            options: GenerateOptions::default(),
            method: f.method,
            band_hz: f.band_hz,
            frequency_lines: f.frequency_lines,
            sections_x_m: f.sections_x_m,
            symmetry: f.symmetry,
            order: f.order,
            model: f.model,
            polynomials: Vec::new(),
            status: f.status,
            errors: Vec::new(),
            notes: Vec::new(),
            stretch: f.stretch.map(StretchFit::from),
        }
    }
}

/// Section positions over half a bay: every 4 cm from 0, then L/2, dropping
/// one closer than 1 cm to L/2; or `n` equal steps.
pub fn section_positions(l: f64, n: Option<usize>) -> Result<Vec<f64>, CoefficientError> {
    let half = 0.5 * l;
    match n {
        Some(n) if n < 2 => Err(CoefficientError::Invalid {
            field: "sections".into(),
            reason: format!("need at least 2 sections (sleeper and midspan), got {n}"),
        }),
        Some(n) => Ok(linspace(0.0, half, n)),
        None => {
            let s = PAPER_SECTION_SPACING_M;
            let mut x: Vec<f64> = (0..)
                .map(|i| i as f64 * s)
                .take_while(|&x| x < half - 0.01)
                .collect();
            x.push(half);
            Ok(x)
        }
    }
}

/// The frequency lines fitted, Hz: 0, 30 log-spaced in [1, 100), then every
/// 10 Hz from 100 Hz to `fmax_hz`.
pub fn frequency_lines(fmax_hz: f64) -> Result<Vec<f64>, CoefficientError> {
    if !(fmax_hz.is_finite() && fmax_hz >= 200.0) {
        return Err(CoefficientError::Invalid {
            field: "fmax_hz".into(),
            reason: format!("must be a finite frequency ≥ 200 Hz, got {fmax_hz}"),
        });
    }
    let mut f = vec![0.0];
    let low = logspace(1.0, 100.0, 31);
    f.extend_from_slice(&low[..30]);
    let n = ((fmax_hz - 100.0) / 10.0).round() as usize + 1;
    f.extend(linspace(100.0, fmax_hz, n));
    Ok(f)
}

/// FNV-1a 64-bit hash of the track's compact JSON, as hex.
pub fn track_hash(track: &Track) -> String {
    fnv1a_hex(&serde_json::to_string(track).unwrap_or_default())
}

/// FNV-1a 64-bit hash of `text`, as hex.
pub(crate) fn fnv1a_hex(text: &str) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
}

/// Computes the receptances of `track` at the sections and fits them.
pub fn generate(
    track: &Track,
    options: &GenerateOptions,
) -> Result<CoefficientSet, CoefficientError> {
    track.validate()?;
    let l = track.sleeper_spacing_m;
    let xs = section_positions(l, options.sections)?;
    let freqs = frequency_lines(options.fmax_hz)?;
    let dynamic = periodic(&ReceptanceProblem {
        track: track.clone(),
        positions_m: xs.clone(),
        freq_hz: freqs[1..].to_vec(),
    })?;
    let mut responses: Vec<Vec<C64>> = Vec::with_capacity(xs.len());
    for (i, &x) in xs.iter().enumerate() {
        let mut r = Vec::with_capacity(freqs.len());
        // 40 supports each side: the static solution has decayed by ~1e-20 there.
        r.push(static_compliance(track, x, 40)?);
        r.extend_from_slice(&dynamic.alpha[i]);
        responses.push(r);
    }
    let report = fit(
        &FitProblem {
            freqs_hz: freqs.clone(),
            responses,
            weights: None,
        },
        &options.fit,
    )?;
    let s_scale = 2.0 * std::f64::consts::PI * options.fmax_hz;
    let mut polynomials = Vec::with_capacity(xs.len());
    for (j, &x) in xs.iter().enumerate() {
        let polynomial = match &report.model {
            BayModel::SharedPoles(m) => m.to_polynomial(j, s_scale)?,
            BayModel::PerSection(ms) => {
                let m = ms.get(j).ok_or_else(|| CoefficientError::Invalid {
                    field: "model".into(),
                    reason: format!("no model for section {j}"),
                })?;
                m.to_polynomial(0, s_scale)?
            }
        };
        polynomials.push(SectionPolynomial { x_m: x, polynomial });
    }
    Ok(CoefficientSet {
        schema_version: COEFFICIENT_SCHEMA_VERSION,
        generator: format!("wheelrail {}", crate::VERSION),
        track: track.clone(),
        track_hash: track_hash(track),
        options: options.clone(),
        method: report.method,
        band_hz: [freqs[0], freqs[freqs.len() - 1]],
        frequency_lines: freqs.len(),
        sections_x_m: xs,
        symmetry: "sections cover x in [0, L/2]; for x in (L/2, L) use alpha(L - x)".into(),
        order: report.order,
        model: report.model,
        polynomials,
        status: report.status,
        errors: report.sections,
        notes: report.notes,
        stretch: None,
    })
}

impl CoefficientSet {
    /// Parses and checks a coefficient set: schema version, track, section
    /// positions (increasing, in [0, L/2]) and model shape (one model per
    /// section, every pole stable).
    pub fn from_json(text: &str) -> Result<CoefficientSet, CoefficientError> {
        let unreadable = CoefficientError::Parse;
        let other = |found, expected| CoefficientError::SchemaVersion { found, expected };
        crate::json::version_is(text, COEFFICIENT_SCHEMA_VERSION, unreadable, other)?;
        #[cfg(all(target_arch = "wasm32", not(feature = "worker")))]
        let read = crate::json::document::<RunFields>(text).map(CoefficientSet::from);
        #[cfg(not(all(target_arch = "wasm32", not(feature = "worker"))))]
        let read = crate::json::document::<CoefficientSet>(text);
        let set =
            read.map_err(|e| CoefficientError::Parse(format!("at {}: {}", e.path, e.message)))?;
        set.validate()?;
        Ok(set)
    }

    /// Checks the set's consistency (see [`CoefficientSet::from_json`]).
    pub fn validate(&self) -> Result<(), CoefficientError> {
        self.track.validate()?;
        let half = 0.5 * self.track.sleeper_spacing_m;
        let xs = &self.sections_x_m;
        let bad = |reason: String| CoefficientError::Invalid {
            field: "sections_x_m".into(),
            reason,
        };
        if xs.len() < 2 {
            return Err(bad(format!("need at least 2 sections, got {}", xs.len())));
        }
        for (i, &x) in xs.iter().enumerate() {
            if !(x.is_finite() && (0.0..=half * (1.0 + 1e-12)).contains(&x)) {
                return Err(bad(format!(
                    "sections_x_m[{i}] = {x} is outside [0, L/2 = {half}]"
                )));
            }
            if i > 0 && x <= xs[i - 1] {
                return Err(bad(format!("sections_x_m[{i}] = {x} does not increase")));
            }
        }
        let n_models = match &self.model {
            BayModel::SharedPoles(m) => {
                m.check_shape()?;
                m.n_sections()
            }
            BayModel::PerSection(ms) => {
                for m in ms {
                    m.check_shape()?;
                }
                ms.len()
            }
        };
        if n_models != xs.len() {
            return Err(CoefficientError::Invalid {
                field: "model".into(),
                reason: format!("{n_models} section models for {} sections", xs.len()),
            });
        }
        let max_re = match &self.model {
            BayModel::SharedPoles(m) => m.max_real_part(),
            BayModel::PerSection(ms) => ms
                .iter()
                .map(|m| m.max_real_part())
                .fold(f64::MIN, f64::max),
        };
        if max_re.is_nan() || max_re >= 0.0 {
            return Err(CoefficientError::Invalid {
                field: "model".into(),
                reason: format!("a pole is not strictly stable (max Re p = {max_re} rad/s)"),
            });
        }
        if let Some(st) = &self.stretch {
            self.validate_stretch(st)?;
        }
        Ok(())
    }

    /// A stretch needs common poles, one residue set per section of that
    /// pole set, and equally spaced, increasing sections.
    fn validate_stretch(&self, st: &StretchFit) -> Result<(), CoefficientError> {
        let bad = |field: &str, reason: String| CoefficientError::Invalid {
            field: format!("stretch.{field}"),
            reason,
        };
        let BayModel::SharedPoles(m) = &self.model else {
            return Err(bad("model", "a stretch needs a common-pole model".into()));
        };
        let xs = &st.sections_x_m;
        if xs.len() < 3 || xs.len() != st.sections.len() {
            return Err(bad(
                "sections",
                format!(
                    "{} residue sets for {} sections",
                    st.sections.len(),
                    xs.len()
                ),
            ));
        }
        let h = (xs[xs.len() - 1] - xs[0]) / (xs.len() - 1) as f64;
        for (i, x) in xs.iter().enumerate() {
            let expected = xs[0] + i as f64 * h;
            if !(x.is_finite() && h > 0.0 && (x - expected).abs() <= 1e-9 * (1.0 + x.abs())) {
                return Err(bad(
                    "sections_x_m",
                    format!("sections_x_m[{i}] = {x} m is not on the grid of spacing {h} m"),
                ));
            }
        }
        for (j, sec) in st.sections.iter().enumerate() {
            if sec.real.len() != m.real_poles.len()
                || sec.pairs.len() != m.pair_poles.len()
                || !sec
                    .real
                    .iter()
                    .chain(sec.pairs.iter().flatten())
                    .all(|v| v.is_finite())
            {
                return Err(bad(
                    "sections",
                    format!("section {j} does not match the set's poles"),
                ));
            }
        }
        Ok(())
    }

    /// The model's receptance (m/N) at section `j` and frequency `f_hz`.
    pub fn eval(&self, j: usize, f_hz: f64) -> Result<C64, CoefficientError> {
        let omega = 2.0 * std::f64::consts::PI * f_hz;
        Ok(match &self.model {
            BayModel::SharedPoles(m) => m.eval(j, omega)?,
            BayModel::PerSection(ms) => ms
                .get(j)
                .ok_or_else(|| CoefficientError::Invalid {
                    field: "model".into(),
                    reason: format!("no model for section {j}"),
                })?
                .eval(0, omega)?,
        })
    }

    /// The fitted bay as the simulation takes it.
    pub fn track_fit(&self) -> crate::simulate::moving::TrackFit {
        crate::simulate::moving::TrackFit {
            bay_m: self.track.sleeper_spacing_m,
            sections_m: self.sections_x_m.clone(),
            model: self.model.clone(),
        }
    }

    /// Pretty JSON text of the set.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default()
    }

    /// True when the set was made with the paper's RFP–GA method.
    pub fn is_paper_method(&self) -> bool {
        self.method == MethodKind::RfpGa
    }
}

/// The worst fit errors of a coefficient set over its sections, as the page
/// and the CLI report them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FitSummary {
    /// Model order (states of the track ODE).
    pub order: usize,
    /// Sections fitted over half a bay.
    pub sections: usize,
    /// Frequency lines fitted.
    pub frequency_lines: usize,
    /// `"Converged"` or `"IterationLimit"`.
    pub status: String,
    /// Worst section's largest magnitude error at or above 100 Hz, dB.
    pub worst_mag_max_db_above_100_hz: f64,
    /// Worst section's largest magnitude error below 100 Hz, dB.
    pub worst_mag_max_db_below_100_hz: f64,
    /// Worst section's RMS phase error over all lines, degrees.
    pub worst_phase_rms_deg: f64,
}

impl CoefficientSet {
    /// The worst figures over the set's sections ([`FitSummary`]).
    pub fn summary(&self) -> FitSummary {
        let worst =
            |f: &dyn Fn(&SectionErrors) -> f64| self.errors.iter().map(f).fold(0.0_f64, f64::max);
        let band_max = |above: bool| {
            move |e: &SectionErrors| {
                e.bands
                    .iter()
                    .filter(|b| (b.f_lo_hz >= 100.0) == above)
                    .filter_map(|b| b.stats.as_ref().map(|s| s.mag_max_db))
                    .fold(0.0_f64, f64::max)
            }
        };
        FitSummary {
            order: self.order,
            sections: self.sections_x_m.len(),
            frequency_lines: self.frequency_lines,
            status: format!("{:?}", self.status),
            worst_mag_max_db_above_100_hz: worst(&band_max(true)),
            worst_mag_max_db_below_100_hz: worst(&band_max(false)),
            worst_phase_rms_deg: worst(&|e| e.overall.as_ref().map_or(0.0, |o| o.phase_rms_deg)),
        }
    }
}

// The shipped sets' text is compiled into native builds only.
#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;

    /// The page's reading of every shipped set is the full reading with the
    /// fit's options, polynomials, error statistics and notes at their
    /// defaults: the same numbers to the bit (same parser, same fields).
    #[test]
    fn the_pages_reading_is_the_full_reading_less_the_fit_report() {
        for name in SHIPPED_SETS {
            let text = shipped_json(name).unwrap();
            let mut full: CoefficientSet = crate::json::document(text).unwrap();
            let light = CoefficientSet::from(crate::json::document::<RunFields>(text).unwrap());
            assert!(
                !full.polynomials.is_empty() && !full.errors.is_empty(),
                "{name}"
            );
            full.options = GenerateOptions::default();
            full.polynomials.clear();
            full.errors.clear();
            full.notes.clear();
            assert_eq!(light, full, "{name}");
            light.validate().unwrap();
        }
    }

    /// The page's reading of a set with a stretch is the full reading with
    /// the stretch's deviations and fit errors left empty: the same
    /// sections, residues, hash and end change (same parser, same fields).
    #[test]
    fn the_pages_reading_of_a_stretch_is_the_full_reading_less_its_report() {
        let text = shipped_json("correa2012-table1").unwrap();
        let mut set: CoefficientSet = crate::json::document(text).unwrap();
        let BayModel::SharedPoles(model) = &set.model else {
            panic!("Table 1 is fitted with shared poles");
        };
        set.stretch = Some(StretchFit {
            deviations: serde_json::from_str(
                r#"{"schema_version": 1, "supports": [{"relative_sleeper": 0, "preset": "voided"}]}"#,
            )
            .unwrap(),
            hash: "00ff".into(),
            bays_each_side: 4,
            end_change: 0.0042,
            sections_x_m: vec![-0.3, 0.0, 0.3],
            sections: model.sections[..3].to_vec(),
            errors: set.errors[..3].to_vec(),
        });
        let text = set.to_json();
        let full: CoefficientSet = crate::json::document(&text).unwrap();
        assert_eq!(full, set, "the full reading is the set written");
        let light = CoefficientSet::from(crate::json::document::<RunFields>(&text).unwrap());
        let (mut want, got) = (full.stretch.unwrap(), light.stretch.unwrap());
        assert!(!want.deviations.supports.is_empty() && !want.errors.is_empty());
        want.deviations = crate::track::deviations::Deviations::default();
        want.errors.clear();
        assert_eq!(got, want);
    }
}

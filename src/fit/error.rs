//! Errors of the fitting module.
//!
//! Every variant names the offending field and what is wrong with it, so the
//! CLI and the wasm layer can print it as is and callers can match on it.
//! Reaching an iteration limit is *not* an error: it is
//! [`FitStatus::IterationLimit`](super::FitStatus::IterationLimit) in the report.

use thiserror::Error;

/// Why a fit could not be started or carried out.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FitError {
    /// A required list is empty.
    #[error("`{field}` is empty")]
    Empty {
        /// Name of the empty field, e.g. `"freqs_hz"`.
        field: &'static str,
    },

    /// Two lists that must have the same length do not.
    #[error("`{field}` (section {section}) has length {found}, expected {expected}")]
    LengthMismatch {
        /// Name of the field whose length is wrong.
        field: &'static str,
        /// Section index (0 when the field is not per section).
        section: usize,
        /// Length required (the number of frequency lines or sections).
        expected: usize,
        /// Length found.
        found: usize,
    },

    /// A value is NaN or infinite.
    #[error("`{field}` (section {section}, index {index}) is not finite")]
    NonFinite {
        /// Name of the field, e.g. `"responses"`.
        field: &'static str,
        /// Section index (0 when the field is not per section).
        section: usize,
        /// Index of the frequency line.
        index: usize,
    },

    /// A frequency is negative (only the first line may be exactly 0 Hz).
    #[error(
        "`freqs_hz[{index}]` = {value} Hz is not allowed (negative, or 0 Hz other than the first line)"
    )]
    NonPositiveFrequency {
        /// Index of the frequency line.
        index: usize,
        /// The frequency in Hz.
        value: f64,
    },

    /// Frequencies are not strictly increasing.
    #[error(
        "`freqs_hz` is not strictly increasing at index {index}: {previous} Hz then {value} Hz"
    )]
    UnsortedFrequency {
        /// Index of the first line that is not above its predecessor.
        index: usize,
        /// The previous frequency in Hz.
        previous: f64,
        /// The offending frequency in Hz.
        value: f64,
    },

    /// A user-given weight is negative, or all weights of a section are zero.
    #[error(
        "`weights` (section {section}, index {index}) = {value}: weights must be finite, >= 0 and not all zero"
    )]
    InvalidWeight {
        /// Section index.
        section: usize,
        /// Index of the frequency line (the section length when all are zero).
        index: usize,
        /// The weight.
        value: f64,
    },

    /// The frequency band selected for the fit holds no line.
    #[error("band [{f_lo_hz}, {f_hi_hz}] Hz holds no frequency line")]
    EmptyBand {
        /// Lower band edge, Hz.
        f_lo_hz: f64,
        /// Upper band edge, Hz.
        f_hi_hz: f64,
    },

    /// The model order asks for more unknowns than the data can determine.
    #[error("order {order} is too high for {lines} frequency lines (at most {max})")]
    OrderTooHigh {
        /// Requested model order (number of poles).
        order: usize,
        /// Largest order the data supports.
        max: usize,
        /// Number of frequency lines used.
        lines: usize,
    },

    /// An option has a value outside its domain.
    #[error("option `{field}` is invalid: {reason}")]
    InvalidOption {
        /// Name of the option, e.g. `"population"`.
        field: &'static str,
        /// What is wrong with it.
        reason: String,
    },

    /// A section index is out of range.
    #[error("section {section} out of range (model has {sections} sections)")]
    SectionOutOfRange {
        /// Requested section.
        section: usize,
        /// Number of sections in the model.
        sections: usize,
    },

    /// A linear algebra step failed (singular system, eigenvalue iteration
    /// without convergence). The data is usually degenerate (all zero,
    /// or far too few lines for the order).
    #[error("numerical failure in {stage}")]
    Numerical {
        /// The step that failed, e.g. `"residue least squares"`.
        stage: &'static str,
    },
}

/// `Ok` when `found` = `expected`, else [`FitError::LengthMismatch`] of
/// `field` in `section` (0 when the field is not per section).
pub(crate) fn same_length(
    field: &'static str,
    section: usize,
    expected: usize,
    found: usize,
) -> Result<(), FitError> {
    let mismatch = FitError::LengthMismatch {
        field,
        section,
        expected,
        found,
    };
    if found == expected {
        Ok(())
    } else {
        Err(mismatch)
    }
}

//! What the reader used and why: [`ReadReport`], its warnings, and the
//! column picker's [`TablePreview`].

use super::super::MeasuredProfile;
use super::error::col_label;
use super::options::{DecimalMark, Delimiter, SignConvention};
use super::units::LengthUnit;
use serde::{Deserialize, Serialize};

/// Where a reading choice came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Source {
    /// Given in [`CsvOptions`](super::CsvOptions) (CLI flag, page control, scenario file).
    Option,
    /// From the header line (a column name, a unit token, a sign word).
    Header,
    /// Detected from the data.
    Detected,
    /// The default (mm, dip positive, x then r of two columns).
    Default,
}

impl Source {
    /// `option`, `header`, `detected`, `default`.
    pub fn label(self) -> &'static str {
        match self {
            Source::Option => "option",
            Source::Header => "header",
            Source::Detected => "detected",
            Source::Default => "default",
        }
    }
}

/// A column used: 1-based `index`, the header's `name` if any, and why.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ColumnChoice {
    /// 1-based column number.
    pub index: usize,
    /// The header's name of the column, if there is a header.
    pub name: Option<String>,
    /// Why this column.
    pub source: Source,
}

impl ColumnChoice {
    /// `2 "height_mm"` or `2`.
    pub(super) fn label(&self) -> String {
        col_label(&self.index, &self.name).replacen("column ", "", 1)
    }
}

/// What a [`ReadWarning`] is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WarningCode {
    /// The x span is below [`MIN_PLAUSIBLE_X_SPAN_MM`](super::MIN_PLAUSIBLE_X_SPAN_MM): x probably in a larger unit.
    XSpanShort,
    /// The x span is above [`MAX_PLAUSIBLE_X_SPAN_MM`](super::MAX_PLAUSIBLE_X_SPAN_MM): x probably in a smaller unit.
    XSpanLong,
    /// The r range is above [`MAX_PLAUSIBLE_R_RANGE_MM`](super::MAX_PLAUSIBLE_R_RANGE_MM): r probably in a smaller unit.
    RRangeLarge,
    /// The r range is below [`MIN_PLAUSIBLE_R_RANGE_MM`](super::MIN_PLAUSIBLE_R_RANGE_MM): r probably in a larger unit.
    RRangeSmall,
    /// A unit or sign option differs from what the header says.
    OptionOverridesHeader,
    /// A whitespace-delimited header line could not be split into the data's columns; its names were not used.
    HeaderNotUsed,
}

impl WarningCode {
    /// The snake_case name, as serialized.
    pub fn name(self) -> &'static str {
        match self {
            WarningCode::XSpanShort => "x_span_short",
            WarningCode::XSpanLong => "x_span_long",
            WarningCode::RRangeLarge => "r_range_large",
            WarningCode::RRangeSmall => "r_range_small",
            WarningCode::OptionOverridesHeader => "option_overrides_header",
            WarningCode::HeaderNotUsed => "header_not_used",
        }
    }
}

/// A reading warning: the profile was read, but something looks wrong.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ReadWarning {
    /// What it is about.
    pub code: WarningCode,
    /// A sentence for the user, naming the option to set.
    pub message: String,
}

/// What [`read_profile`](super::read_profile) used and why.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReadReport {
    /// The field delimiter.
    pub delimiter: Delimiter,
    /// Where it came from (option or detected).
    pub delimiter_source: Source,
    /// The decimal mark.
    pub decimal: DecimalMark,
    /// Where it came from (option, detected, or default when every number is an integer).
    pub decimal_source: Source,
    /// 1-based line of the column header, if any.
    pub header_line: Option<usize>,
    /// The header's column names, if any.
    pub header: Option<Vec<String>>,
    /// Number of columns of the table.
    pub columns: usize,
    /// The x column.
    pub x_column: ColumnChoice,
    /// The r column.
    pub r_column: ColumnChoice,
    /// The other columns (1-based), not read.
    pub ignored_columns: Vec<usize>,
    /// Unit of x in the file.
    pub x_unit: LengthUnit,
    /// Where it came from.
    pub x_unit_source: Source,
    /// Unit of r in the file.
    pub r_unit: LengthUnit,
    /// Where it came from.
    pub r_unit_source: Source,
    /// Sign of r in the file.
    pub sign: SignConvention,
    /// Where it came from.
    pub sign_source: Source,
    /// Why this sign, in words (the header word, the option, the default).
    pub sign_reason: String,
    /// Data lines read (= samples).
    pub data_lines: usize,
    /// Lines skipped: blank, comments, title lines and the header.
    pub skipped_lines: usize,
    /// What looks wrong.
    pub warnings: Vec<ReadWarning>,
}

impl ReadReport {
    /// One line: columns, units, sign (each with its source), delimiter and
    /// decimal mark, lines.
    pub fn summary(&self) -> String {
        let ignored = if self.ignored_columns.is_empty() {
            String::new()
        } else {
            format!(
                ", column(s) {} not used",
                self.ignored_columns
                    .iter()
                    .map(|c| c.to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        };
        format!(
            "columns x = {} ({}), r = {} ({}) of {}{ignored}; units x {} ({}), r {} ({}); sign {} ({}); {} delimiter, decimal {} ({}); {} data lines, {} skipped",
            self.x_column.label(),
            self.x_column.source.label(),
            self.r_column.label(),
            self.r_column.source.label(),
            self.columns,
            self.x_unit,
            self.x_unit_source.label(),
            self.r_unit,
            self.r_unit_source.label(),
            self.sign.label(),
            self.sign_reason,
            self.delimiter.label(),
            self.decimal.label(),
            self.decimal_source.label(),
            self.data_lines,
            self.skipped_lines,
        )
    }
}

/// A read profile and how it was read.
#[derive(Debug, Clone, PartialEq)]
pub struct ProfileRead {
    /// The samples (mm, r positive = dip).
    pub profile: MeasuredProfile,
    /// What was used and why, and the warnings.
    pub report: ReadReport,
}

/// The start of a table and the reader's guesses, for a column picker.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TablePreview {
    /// The field delimiter (option or detected).
    pub delimiter: Delimiter,
    /// The decimal mark (option or detected).
    pub decimal: DecimalMark,
    /// 1-based line of the column header, if any.
    pub header_line: Option<usize>,
    /// The header's column names, if any.
    pub header: Option<Vec<String>>,
    /// The first data rows, as written (fields trimmed).
    pub first_rows: Vec<Vec<String>>,
    /// Number of columns.
    pub columns: usize,
    /// Number of data lines in the whole text.
    pub data_lines: usize,
    /// The x column the reader would use, if it can tell (also when it
    /// cannot tell r).
    pub x_column: Option<ColumnChoice>,
    /// The r column the reader would use, if it can tell (also when it
    /// cannot tell x).
    pub r_column: Option<ColumnChoice>,
    /// Why the reader would refuse the columns (what to choose), if it
    /// would; then `x_column` and `r_column` are only what it could tell.
    pub columns_note: Option<String>,
    /// Each column's unit as its header names it (the header style, or a
    /// units line), when the reader converts it; `None` without a header,
    /// for a name without a unit, or for a unit it refuses (then
    /// `columns_note` names it, if the column is x or r).
    pub column_units: Vec<Option<LengthUnit>>,
    /// Unit of x the reader would use (mm when the columns are not told).
    pub x_unit: LengthUnit,
    /// Where it came from.
    pub x_unit_source: Source,
    /// Unit of r the reader would use.
    pub r_unit: LengthUnit,
    /// Where it came from.
    pub r_unit_source: Source,
    /// Sign the reader would use.
    pub sign: SignConvention,
    /// Where it came from.
    pub sign_source: Source,
}

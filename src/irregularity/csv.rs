//! Measured rail profiles from the tables engineers actually have (CSV, a
//! spreadsheet's export, a logger's text file) → [`MeasuredProfile`] (x mm,
//! r mm, **r positive = dip**), with a [`ReadReport`] saying what was used
//! and why. No I/O: the CLI reads files, the browser passes pasted text.
//!
//! What is detected (each can be forced by a [`CsvOptions`] field):
//! - **Lines**: a BOM, CRLF, blank lines, comment lines (`#`, `//`) and
//!   delimiter-only lines (`;;;`, a spreadsheet's empty row) are skipped.
//!   The data starts at the first line whose first field is a number
//!   (digit, sign or point first); lines before it are title lines, the last
//!   one with as many fields as the data being the column header (a line
//!   of units only, `mm;mm`, under a header is read as that header's units).
//! - **Delimiter** ([`Delimiter`]): `;` if a data line holds one, else tab if
//!   every data line holds one, else `,` (or whitespace with decimal commas,
//!   `0,5 0,25`), else whitespace (runs count once).
//! - **Decimal mark** ([`DecimalMark`]): a comma-delimited table uses
//!   points; otherwise commas inside fields mean decimal commas, points
//!   decimal points, and both kinds in one table are refused. Thousands
//!   separators (`1.234,5`, `1,234.5`, `1 234`) are not supported and are
//!   refused, naming the field.
//! - **Ambiguity**: a comma-delimited table without any decimal point whose
//!   rows hold an even number ≥ 4 of fields (`1,5,2,5`: two decimal-comma
//!   numbers or four numbers?) or differing numbers of fields, and no header
//!   with as many names, is refused ([`CsvError::Ambiguous`]), naming the
//!   `decimal` and `delimiter` options.
//! - **Columns** ([`ColumnRef`], 1-based or a header name, case-insensitive,
//!   exact or a unique prefix): by default a header column named like a
//!   position (x, pos, position, distance, chainage, s, km, Abstand, …) is x and one
//!   named like a level (r, dip, depression, height, elevation, level, z, y,
//!   irregularity, rail, left, right, …) is r; columns named like a row index
//!   (index, i, n, no, id, point, sample, …) are never taken as x, nor a column
//!   whose values are consecutive integers when another position column
//!   exists. Two columns without usable names are x, r. Anything else (three
//!   or more columns without a header, several candidates) is refused with
//!   [`CsvError::ColumnsNotGiven`], naming the options to give.
//! - **Units** ([`LengthUnit`]: mm, m, µm): from the header name (`x [mm]`,
//!   `x (m)`, `r (µm)`, `r(um)`, `x_mm`, `x_m`, `r_um`, `x mm`, `x/mm`, or a
//!   units line), else mm. Other length units (km, cm, inches, …) are refused
//!   unless the option is given.
//! - **Sign** ([`SignConvention`]): a header r name with dip, depression,
//!   irregularity or r is dip positive; with height, elevation, level, top,
//!   surface or altitude (or Höhe, hauteur, altezza, altura, hoogte; and none
//!   of the former) it is up positive, negated on reading; else dip positive.
//!
//! Options always win over the header (a disagreement is warned about).
//! Plausibility warnings ([`WarningCode`]) name the likely unit when the x
//! span or the r range does not fit a weld profile (thresholds
//! [`MIN_PLAUSIBLE_X_SPAN_MM`], [`MAX_PLAUSIBLE_X_SPAN_MM`],
//! [`MAX_PLAUSIBLE_R_RANGE_MM`], [`MIN_PLAUSIBLE_R_RANGE_MM`]).
//!
//! Limits: [`MAX_TEXT_BYTES`] of text, [`MAX_DATA_LINES`] data lines. Errors
//! ([`CsvError`]) name the 1-based line and column (with the header's name
//! when there is one) in the file's units. Never panics, whatever the text.

use super::MeasuredProfile;
use serde::{Deserialize, Serialize};
use std::fmt;

/// Most text read: 200 MiB (about 5 million lines of a dense three-column table).
pub const MAX_TEXT_BYTES: usize = 200 * 1024 * 1024;

/// Most data lines read: 5,000,000 (5 km at 1 mm spacing).
pub const MAX_DATA_LINES: usize = 5_000_000;

/// An x span shorter than this (mm) is implausible for a weld profile (they
/// are 0.1–10 m long): a warning suggests the x unit is larger (metres).
pub const MIN_PLAUSIBLE_X_SPAN_MM: f64 = 10.0;

/// An x span longer than this (mm, = 100 km) is implausible for a profile
/// read at once: a warning suggests the x unit is smaller (µm).
pub const MAX_PLAUSIBLE_X_SPAN_MM: f64 = 1e8;

/// An r range (max − min) larger than this (mm) is implausible for a rail
/// surface (weld dips are tenths of a mm, worn rail a few mm): a warning
/// suggests r is in µm.
pub const MAX_PLAUSIBLE_R_RANGE_MM: f64 = 20.0;

/// A non-zero r range smaller than this (mm, = 0.1 µm) is below any
/// profile instrument's resolution: a warning suggests r is in metres.
pub const MIN_PLAUSIBLE_R_RANGE_MM: f64 = 1e-4;

/// Length unit of a profile column.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LengthUnit {
    /// Millimetres (default).
    #[default]
    Millimetres,
    /// Metres.
    Metres,
    /// Micrometres (µm).
    Micrometres,
}

impl LengthUnit {
    /// Millimetres per unit.
    pub fn to_mm(self) -> f64 {
        match self {
            LengthUnit::Millimetres => 1.0,
            LengthUnit::Metres => 1e3,
            LengthUnit::Micrometres => 1e-3,
        }
    }

    /// The unit's symbol: `mm`, `m`, `µm`.
    pub fn symbol(self) -> &'static str {
        match self {
            LengthUnit::Millimetres => "mm",
            LengthUnit::Metres => "m",
            LengthUnit::Micrometres => "µm",
        }
    }

    /// The next unit 1000 times larger, if any.
    fn larger(self) -> Option<LengthUnit> {
        match self {
            LengthUnit::Micrometres => Some(LengthUnit::Millimetres),
            LengthUnit::Millimetres => Some(LengthUnit::Metres),
            LengthUnit::Metres => None,
        }
    }

    /// The next unit 1000 times smaller, if any.
    fn smaller(self) -> Option<LengthUnit> {
        match self {
            LengthUnit::Metres => Some(LengthUnit::Millimetres),
            LengthUnit::Millimetres => Some(LengthUnit::Micrometres),
            LengthUnit::Micrometres => None,
        }
    }
}

impl fmt::Display for LengthUnit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.symbol())
    }
}

/// Sign convention of the r column.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SignConvention {
    /// r positive = dip (the paper's and the core's convention; default).
    #[default]
    DipPositive,
    /// Surface height, positive up (a dip is negative): negated on reading.
    HeightUp,
}

impl SignConvention {
    /// `dip positive` or `height up, negated`.
    pub fn label(self) -> &'static str {
        match self {
            SignConvention::DipPositive => "dip positive",
            SignConvention::HeightUp => "height up, negated",
        }
    }
}

/// The field delimiter of a table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Delimiter {
    /// `,` (numbers then use decimal points).
    Comma,
    /// `;` (a European spreadsheet's export).
    Semicolon,
    /// A tab.
    Tab,
    /// Spaces or tabs; a run counts once.
    Whitespace,
}

impl Delimiter {
    /// `comma`, `semicolon`, `tab`, `whitespace`.
    pub fn label(self) -> &'static str {
        match self {
            Delimiter::Comma => "comma",
            Delimiter::Semicolon => "semicolon",
            Delimiter::Tab => "tab",
            Delimiter::Whitespace => "whitespace",
        }
    }
}

/// The decimal mark of the numbers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DecimalMark {
    /// `0.25`.
    Point,
    /// `0,25`.
    Comma,
}

impl DecimalMark {
    /// `point` or `comma`.
    pub fn label(self) -> &'static str {
        match self {
            DecimalMark::Point => "point",
            DecimalMark::Comma => "comma",
        }
    }
}

/// A column: its 1-based number, or a header name (case-insensitive, the
/// exact name, the name without its unit, or a unique prefix). In JSON a
/// number (`2`) or a string (`"height_mm"`).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum ColumnRef {
    /// 1-based column number.
    Index(usize),
    /// A header name.
    Name(String),
}

impl std::str::FromStr for ColumnRef {
    type Err = std::convert::Infallible;
    /// All digits → [`ColumnRef::Index`], else [`ColumnRef::Name`].
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let t = s.trim();
        Ok(match t.parse::<usize>() {
            Ok(i) if t.bytes().all(|b| b.is_ascii_digit()) => ColumnRef::Index(i),
            _ => ColumnRef::Name(t.to_string()),
        })
    }
}

/// How to read a profile table; every field is optional and detected (or
/// defaulted) when absent. Unknown fields are refused.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CsvOptions {
    /// Unit of the x column [default: the header's, else mm].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub x_unit: Option<LengthUnit>,
    /// Unit of the r column [default: the header's, else mm].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub r_unit: Option<LengthUnit>,
    /// Sign of the r column [default: from the header's words, else dip positive].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sign: Option<SignConvention>,
    /// The x column [default: from the header names, or column 1 of two].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub x_column: Option<ColumnRef>,
    /// The r column [default: from the header names, or column 2 of two].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub r_column: Option<ColumnRef>,
    /// The field delimiter [default: detected].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub delimiter: Option<Delimiter>,
    /// The decimal mark [default: detected].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub decimal: Option<DecimalMark>,
}

/// Where a reading choice came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Source {
    /// Given in [`CsvOptions`] (CLI flag, page control, scenario file).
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
    fn label(&self) -> String {
        col_label(&self.index, &self.name).replacen("column ", "", 1)
    }
}

/// What a [`ReadWarning`] is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WarningCode {
    /// The x span is below [`MIN_PLAUSIBLE_X_SPAN_MM`]: x probably in a larger unit.
    XSpanShort,
    /// The x span is above [`MAX_PLAUSIBLE_X_SPAN_MM`]: x probably in a smaller unit.
    XSpanLong,
    /// The r range is above [`MAX_PLAUSIBLE_R_RANGE_MM`]: r probably in a smaller unit.
    RRangeLarge,
    /// The r range is below [`MIN_PLAUSIBLE_R_RANGE_MM`]: r probably in a larger unit.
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

/// What [`read_profile`] used and why.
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

/// `column 2 ("height_mm")` or `column 2`.
fn col_label(column: &usize, name: &Option<String>) -> String {
    match name {
        Some(n) => format!("column {column} (\"{n}\")"),
        None => format!("column {column}"),
    }
}

/// Profile table errors: lines and columns are 1-based, values in the
/// file's units.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CsvError {
    /// A data line lacks the x or r column.
    #[error("line {line}: expected at least {needed} columns (x, r), found {found}")]
    TooFewColumns {
        /// Line.
        line: usize,
        /// Fields on the line.
        found: usize,
        /// Columns needed to reach x and r.
        needed: usize,
    },
    /// A data line has more fields than the first data line.
    #[error(
        "line {line}: {found} columns, but the first data line (line {first_line}) has {expected}; every row must have the same columns{hint}"
    )]
    TooManyColumns {
        /// Line.
        line: usize,
        /// Fields on the line.
        found: usize,
        /// Fields on the first data line.
        expected: usize,
        /// The first data line.
        first_line: usize,
        /// A hint on decimal commas (or empty).
        hint: String,
    },
    /// A field is not a number.
    #[error("line {line}, {}: '{text}' is not a number{}", col_label(.column, .name), decimal_hint(.decimal))]
    NotANumber {
        /// Line.
        line: usize,
        /// Column.
        column: usize,
        /// The header's name of the column, if any.
        name: Option<String>,
        /// The field.
        text: String,
        /// The decimal mark numbers were read with.
        decimal: DecimalMark,
    },
    /// A field is NaN or infinite (also after unit conversion).
    #[error("line {line}, {}: '{text}' is not a finite number", col_label(.column, .name))]
    NonFinite {
        /// Line.
        line: usize,
        /// Column.
        column: usize,
        /// The header's name of the column, if any.
        name: Option<String>,
        /// The field.
        text: String,
    },
    /// A field has a thousands separator.
    #[error(
        "line {line}, {}: '{text}' has a thousands separator (or mixes decimal marks), which is not supported: write the number without grouping, with a decimal {}",
        col_label(.column, .name), .decimal.label()
    )]
    ThousandsSeparator {
        /// Line.
        line: usize,
        /// Column.
        column: usize,
        /// The header's name of the column, if any.
        name: Option<String>,
        /// The field.
        text: String,
        /// The decimal mark numbers are read with.
        decimal: DecimalMark,
    },
    /// Decimal points and decimal commas both occur.
    #[error(
        "decimal points (line {point_line}: '{point_text}') and decimal commas (line {comma_line}: '{comma_text}') both occur; set the decimal option (point or comma; CLI --decimal)"
    )]
    MixedDecimalMarks {
        /// A line with a decimal point.
        point_line: usize,
        /// Its field.
        point_text: String,
        /// A line with a decimal comma.
        comma_line: usize,
        /// Its field.
        comma_text: String,
    },
    /// The delimiter or decimal mark cannot be told from the text.
    #[error(
        "line {line}: '{text}' is ambiguous: {reason}; set the decimal option (point or comma; CLI --decimal) and, if needed, the delimiter (comma, semicolon, tab, whitespace; CLI --delimiter)"
    )]
    Ambiguous {
        /// A line showing it.
        line: usize,
        /// The line.
        text: String,
        /// The readings it allows.
        reason: String,
    },
    /// The options contradict each other or the text.
    #[error("{reason}")]
    Conflict {
        /// What contradicts what.
        reason: String,
    },
    /// The x and r columns cannot be told without guessing.
    #[error(
        "{reason}: say which columns are x and r (options x_column and r_column, a 1-based number or a header name; CLI --x-col, --r-col)"
    )]
    ColumnsNotGiven {
        /// Why (the layout seen).
        reason: String,
    },
    /// A column named in the options is not in the header.
    #[error("{option} \"{name}\": no such column; the header (line {line}) has {available}")]
    UnknownColumn {
        /// `x_column` or `r_column`.
        option: &'static str,
        /// The name given.
        name: String,
        /// The header line.
        line: usize,
        /// The header's names, listed.
        available: String,
    },
    /// A column name given matches several columns.
    #[error(
        "{option} \"{name}\" matches several columns: {matches}; give the full name or the number"
    )]
    AmbiguousColumn {
        /// `x_column` or `r_column`.
        option: &'static str,
        /// The name given.
        name: String,
        /// The columns it matches, listed.
        matches: String,
    },
    /// A column name is given but the table has no header.
    #[error(
        "{option} \"{name}\": the table has no header line to find it in; give the column's number (1-based)"
    )]
    NoHeader {
        /// `x_column` or `r_column`.
        option: &'static str,
        /// The name given.
        name: String,
    },
    /// A column number is out of range.
    #[error("{option} {index}: the table has {columns} columns, numbered from 1")]
    ColumnOutOfRange {
        /// `x_column` or `r_column`.
        option: &'static str,
        /// The number given.
        index: usize,
        /// Columns of the table.
        columns: usize,
    },
    /// x and r are the same column.
    #[error("x and r are both {}: give two different columns", col_label(.column, .name))]
    SameColumn {
        /// The column.
        column: usize,
        /// Its name, if any.
        name: Option<String>,
    },
    /// The header's names do not match the data's columns.
    #[error(
        "line {line}: the header names {names} columns but line {data_line} has {columns} fields{hint}"
    )]
    HeaderMismatch {
        /// The header line.
        line: usize,
        /// Names in the header.
        names: usize,
        /// The first data line.
        data_line: usize,
        /// Fields on it.
        columns: usize,
        /// A hint on the delimiter and decimal mark (or empty).
        hint: String,
    },
    /// The header gives a length unit the reader does not convert.
    #[error(
        "line {line}, {}: unit '{unit}' is not supported (mm, m, µm): convert the column, or give the {option} option if the header is wrong",
        col_label(.column, .name)
    )]
    UnsupportedUnit {
        /// The header line.
        line: usize,
        /// Column.
        column: usize,
        /// Its name.
        name: Option<String>,
        /// The unit written.
        unit: String,
        /// `x_unit` or `r_unit`.
        option: &'static str,
    },
    /// Same x as the previous data line.
    #[error(
        "line {line}, {}: duplicate x = {text} {unit} (same as line {previous_line})",
        col_label(.column, .name)
    )]
    DuplicateX {
        /// Line.
        line: usize,
        /// The previous data line.
        previous_line: usize,
        /// The x column.
        column: usize,
        /// Its name, if any.
        name: Option<String>,
        /// x, mm.
        x_mm: f64,
        /// x as written.
        text: String,
        /// The x unit of the file.
        unit: LengthUnit,
    },
    /// x smaller than on the previous data line.
    #[error(
        "line {line}, {}: x = {text} {unit} is smaller than {previous_text} {unit} on line {previous_line}; x must increase",
        col_label(.column, .name)
    )]
    UnsortedX {
        /// Line.
        line: usize,
        /// The previous data line.
        previous_line: usize,
        /// The x column.
        column: usize,
        /// Its name, if any.
        name: Option<String>,
        /// x, mm.
        x_mm: f64,
        /// Previous x, mm.
        previous_x_mm: f64,
        /// x as written.
        text: String,
        /// Previous x as written.
        previous_text: String,
        /// The x unit of the file.
        unit: LengthUnit,
    },
    /// Fewer than two data lines.
    #[error("need at least 2 data lines, found {found}")]
    TooFewPoints {
        /// Data lines found.
        found: usize,
    },
    /// More text than [`MAX_TEXT_BYTES`].
    #[error("the text is {bytes} bytes, more than the {limit} bytes (200 MiB) read")]
    TooLarge {
        /// Size of the text.
        bytes: usize,
        /// The limit.
        limit: usize,
    },
    /// More data lines than [`MAX_DATA_LINES`].
    #[error("line {line}: more than {limit} data lines; split the profile")]
    TooManyLines {
        /// The first line over the limit.
        line: usize,
        /// The limit.
        limit: usize,
    },
}

fn decimal_hint(d: &DecimalMark) -> &'static str {
    match d {
        DecimalMark::Point => "",
        DecimalMark::Comma => " (read with decimal commas)",
    }
}

/// Parses profile text into a [`MeasuredProfile`] (mm, r positive = dip):
/// [`read_profile`] without its report.
pub fn parse_profile_csv(text: &str, options: &CsvOptions) -> Result<MeasuredProfile, CsvError> {
    read_profile(text, options).map(|r| r.profile)
}

// ---------------------------------------------------------------------------
// Lines
// ---------------------------------------------------------------------------

/// The text's lines: content lines before the data (titles, header), the
/// data lines, and the count of skipped lines.
struct Lines<'a> {
    pre: Vec<(usize, &'a str)>,
    data: Vec<(usize, &'a str)>,
    skipped: usize,
}

fn is_skipped(s: &str) -> bool {
    s.is_empty()
        || s.starts_with('#')
        || s.starts_with("//")
        || s.chars().all(|c| c == ',' || c == ';' || c.is_whitespace())
}

fn strip_quotes(f: &str) -> &str {
    let f = f.trim();
    f.strip_prefix('"')
        .and_then(|g| g.strip_suffix('"'))
        .map_or(f, str::trim)
}

/// Whether the line starts a table's data: its first field is a number
/// starting with a digit, sign or point.
fn starts_data(s: &str) -> bool {
    let first = s
        .split(|c: char| c == ',' || c == ';' || c.is_whitespace())
        .map(strip_quotes)
        .find(|f| !f.is_empty())
        .unwrap_or("");
    first
        .chars()
        .next()
        .is_some_and(|c| c.is_ascii_digit() || c == '-' || c == '+' || c == '.')
        && first.parse::<f64>().is_ok()
}

fn split_lines(text: &str) -> Result<Lines<'_>, CsvError> {
    if text.len() > MAX_TEXT_BYTES {
        return Err(CsvError::TooLarge {
            bytes: text.len(),
            limit: MAX_TEXT_BYTES,
        });
    }
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut out = Lines {
        pre: Vec::new(),
        data: Vec::new(),
        skipped: 0,
    };
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let s = raw.trim();
        if is_skipped(s) {
            out.skipped += 1;
        } else if out.data.is_empty() && !starts_data(s) {
            out.pre.push((line, s));
        } else {
            if out.data.len() == MAX_DATA_LINES {
                return Err(CsvError::TooManyLines {
                    line,
                    limit: MAX_DATA_LINES,
                });
            }
            out.data.push((line, s));
        }
    }
    Ok(out)
}

/// The fields of a line: trimmed, quotes stripped, trailing empty fields
/// dropped.
fn split_fields(line: &str, d: Delimiter) -> Vec<&str> {
    let mut v = Vec::new();
    split_into(line, d, &mut v);
    v
}

/// [`split_fields`] into a reused buffer (no allocation per line).
fn split_into<'a>(line: &'a str, d: Delimiter, v: &mut Vec<&'a str>) {
    v.clear();
    match d {
        Delimiter::Comma => v.extend(line.split(',').map(strip_quotes)),
        Delimiter::Semicolon => v.extend(line.split(';').map(strip_quotes)),
        Delimiter::Tab => v.extend(line.split('\t').map(strip_quotes)),
        Delimiter::Whitespace => v.extend(line.split_whitespace().map(strip_quotes)),
    }
    while v.last().is_some_and(|f| f.is_empty()) {
        v.pop();
    }
}

// ---------------------------------------------------------------------------
// Delimiter and decimal mark
// ---------------------------------------------------------------------------

/// A whitespace-separated token that is a decimal-comma number (`0,25`,
/// `-3`, `1,5e-3`): at most one comma, with digits each side.
fn is_comma_number(t: &str) -> bool {
    let t = strip_quotes(t);
    if t.contains('.') || t.matches(',').count() > 1 {
        return false;
    }
    if let Some((a, b)) = t.split_once(',')
        && (!a.ends_with(|c: char| c.is_ascii_digit())
            || !b.starts_with(|c: char| c.is_ascii_digit()))
    {
        return false;
    }
    t.replacen(',', ".", 1).parse::<f64>().is_ok()
}

struct Format {
    delimiter: Delimiter,
    delimiter_source: Source,
    decimal: DecimalMark,
    decimal_source: Source,
}

fn detect_delimiter(data: &[(usize, &str)], opts: &CsvOptions) -> Result<Delimiter, CsvError> {
    let any = |c: char| data.iter().any(|(_, l)| l.contains(c));
    if any(';') {
        return Ok(Delimiter::Semicolon);
    }
    if data.iter().all(|(_, l)| l.contains('\t')) {
        return Ok(Delimiter::Tab);
    }
    if !any(',') {
        return Ok(Delimiter::Whitespace);
    }
    // Commas only: a comma delimiter, or decimal commas between whitespace.
    let ws_commas = data.iter().all(|(_, l)| {
        let mut n = 0;
        l.split_whitespace().all(|t| {
            n += 1;
            is_comma_number(t)
        }) && n >= 2
    });
    if ws_commas && opts.decimal != Some(DecimalMark::Point) {
        return Ok(Delimiter::Whitespace);
    }
    if opts.decimal == Some(DecimalMark::Comma) {
        return Err(CsvError::Conflict {
            reason: "decimal comma given, but the fields are separated by commas only; give the delimiter (semicolon, tab or whitespace; CLI --delimiter), or fix the export".into(),
        });
    }
    Ok(Delimiter::Comma)
}

fn detect_decimal(data: &[(usize, &str)], d: Delimiter) -> Result<(DecimalMark, Source), CsvError> {
    if d == Delimiter::Comma {
        return Ok((DecimalMark::Point, Source::Detected));
    }
    let mut point: Option<(usize, &str)> = None;
    let mut comma: Option<(usize, &str)> = None;
    let mut fields = Vec::new();
    for &(line, l) in data {
        split_into(l, d, &mut fields);
        for (i, &f) in fields.iter().enumerate() {
            let (p, c) = (f.contains('.'), f.contains(','));
            if p && c {
                return Err(CsvError::ThousandsSeparator {
                    line,
                    column: i + 1,
                    name: None,
                    text: f.to_string(),
                    decimal: DecimalMark::Comma,
                });
            }
            if p && point.is_none() {
                point = Some((line, f));
            }
            if c && comma.is_none() {
                comma = Some((line, f));
            }
        }
        if point.is_some() && comma.is_some() {
            break;
        }
    }
    match (point, comma) {
        (Some((pl, pt)), Some((cl, ct))) => Err(CsvError::MixedDecimalMarks {
            point_line: pl,
            point_text: pt.to_string(),
            comma_line: cl,
            comma_text: ct.to_string(),
        }),
        (None, Some(_)) => Ok((DecimalMark::Comma, Source::Detected)),
        (Some(_), None) => Ok((DecimalMark::Point, Source::Detected)),
        (None, None) => Ok((DecimalMark::Point, Source::Default)),
    }
}

fn detect_format(lines: &Lines, opts: &CsvOptions) -> Result<Format, CsvError> {
    let (delimiter, delimiter_source) = match opts.delimiter {
        Some(d) => (d, Source::Option),
        None => (detect_delimiter(&lines.data, opts)?, Source::Detected),
    };
    let (decimal, decimal_source) = match opts.decimal {
        Some(m) => (m, Source::Option),
        None => detect_decimal(&lines.data, delimiter)?,
    };
    if delimiter == Delimiter::Comma && decimal == DecimalMark::Comma {
        return Err(CsvError::Conflict {
            reason: "a decimal comma and a comma delimiter cannot be read unambiguously; export with semicolons or tabs, or give another delimiter".into(),
        });
    }
    Ok(Format {
        delimiter,
        delimiter_source,
        decimal,
        decimal_source,
    })
}

/// A comma-delimited table with no decimal point anywhere could be decimal
/// commas in a comma-delimited export (`1,5,2,5`): refused when the first
/// data line holds an even number ≥ 4 of fields, unless the line before the
/// data (the header) names as many columns. (Rows of differing lengths are
/// refused later, naming the line.)
fn check_ambiguity(lines: &Lines, fmt: &Format, opts: &CsvOptions) -> Result<(), CsvError> {
    if fmt.delimiter != Delimiter::Comma || opts.decimal.is_some() || opts.delimiter.is_some() {
        return Ok(());
    }
    if lines.data.iter().any(|(_, l)| l.contains('.')) {
        return Ok(());
    }
    let Some(&(line, first)) = lines.data.first() else {
        return Ok(());
    };
    let n = split_fields(first, Delimiter::Comma).len();
    let header_names = lines
        .pre
        .last()
        .map(|(_, h)| split_fields(h, Delimiter::Comma).len());
    if n >= 4 && n.is_multiple_of(2) && header_names != Some(n) {
        return Err(CsvError::Ambiguous {
            line,
            text: first.to_string(),
            reason: format!(
                "it could be {} numbers with decimal commas or {n} numbers separated by commas",
                n / 2
            ),
        });
    }
    Ok(())
}

// ---------------------------------------------------------------------------
// Header names: units, roles, sign words
// ---------------------------------------------------------------------------

/// A unit written in a header.
#[derive(Debug, Clone, PartialEq)]
enum HeaderUnit {
    Known(LengthUnit),
    Unsupported(String),
}

fn unit_word(w: &str) -> Option<HeaderUnit> {
    use HeaderUnit::*;
    Some(match w {
        "mm" | "millimetre" | "millimetres" | "millimeter" | "millimeters" => {
            Known(LengthUnit::Millimetres)
        }
        "m" | "metre" | "metres" | "meter" | "meters" => Known(LengthUnit::Metres),
        "um" | "µm" | "μm" | "micron" | "microns" | "micrometre" | "micrometres" | "micrometer"
        | "micrometers" => Known(LengthUnit::Micrometres),
        "km" | "cm" | "dm" | "nm" | "in" | "inch" | "inches" | "ft" | "feet" | "mil" | "mils"
        | "thou" => Unsupported(w.to_string()),
        _ => return None,
    })
}

/// What a header name says.
#[derive(Debug, Clone, Default, PartialEq)]
struct NameInfo {
    /// Lowercase words of the name without its unit.
    words: Vec<String>,
    /// The unit written, if any.
    unit: Option<HeaderUnit>,
    /// The name without its unit, lowercase, trimmed.
    base: String,
}

fn words_of(s: &str) -> Vec<String> {
    s.split(|c: char| !c.is_alphanumeric())
        .filter(|w| !w.is_empty())
        .map(str::to_string)
        .collect()
}

fn name_info(name: &str) -> NameInfo {
    let lower = name.trim().to_lowercase();
    // A bracketed unit: `x [mm]`, `r (µm)`.
    for (open, close) in [('[', ']'), ('(', ')')] {
        if let (Some(a), Some(b)) = (lower.find(open), lower.rfind(close))
            && a < b
        {
            let inside = lower[a + 1..b].trim();
            if let Some(u) = unit_word(inside) {
                let base = format!("{}{}", &lower[..a], &lower[b + 1..]);
                return NameInfo {
                    words: words_of(&base),
                    unit: Some(u),
                    base: base.trim().to_string(),
                };
            }
        }
    }
    // A trailing unit word: `x_mm`, `x mm`, `x/m`, `r_um`.
    let words = words_of(&lower);
    if words.len() >= 2
        && let Some(last) = words.last()
        && last != "in"
        && let Some(u) = unit_word(last)
    {
        let cut = lower.rfind(last.as_str()).unwrap_or(lower.len());
        let base = lower[..cut]
            .trim_end_matches(|c: char| !c.is_alphanumeric())
            .to_string();
        let mut words = words;
        words.pop();
        // `x in mm`: drop the `in`.
        if words.last().is_some_and(|w| w == "in") && words.len() >= 2 {
            words.pop();
        }
        return NameInfo {
            words,
            unit: Some(u),
            base,
        };
    }
    NameInfo {
        words,
        unit: None,
        base: lower.trim().to_string(),
    }
}

const POSITION_WORDS: &[&str] = &[
    "x", "pos", "position", "distance", "dist", "chainage", "s", "km", "kp", "abscissa", "along",
    "station", "length",
];
const LEVEL_WORDS: &[&str] = &[
    "r",
    "dip",
    "depression",
    "height",
    "elevation",
    "level",
    "z",
    "y",
    "irregularity",
    "rail",
    "left",
    "right",
    "h",
    "vertical",
    "profile",
    "depth",
    "deviation",
    "top",
    "surface",
    "altitude",
    "höhe",
    "hoehe",
    "tiefe",
    "hauteur",
    "profondeur",
    "altezza",
    "altura",
    "hoogte",
];
const INDEX_WORDS: &[&str] = &[
    "index", "idx", "i", "n", "no", "nr", "num", "number", "point", "pt", "sample", "id", "row",
];
const DIP_WORDS: &[&str] = &["dip", "depression", "irregularity", "r"];
const UP_WORDS: &[&str] = &[
    "height",
    "elevation",
    "level",
    "top",
    "surface",
    "altitude",
    "höhe",
    "hoehe",
    "hauteur",
    "altezza",
    "altura",
    "hoogte",
];

fn has_word(info: &NameInfo, set: &[&str]) -> Option<String> {
    info.words
        .iter()
        .find(|w| set.contains(&w.as_str()))
        .cloned()
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Role {
    Position,
    Level,
    Index,
    Other,
}

fn role(info: &NameInfo) -> Role {
    if has_word(info, POSITION_WORDS).is_some() {
        Role::Position
    } else if has_word(info, LEVEL_WORDS).is_some() {
        Role::Level
    } else if has_word(info, INDEX_WORDS).is_some() || info.base == "#" {
        Role::Index
    } else {
        Role::Other
    }
}

/// The table's header: its line and names (with the units line's units
/// appended when there was one).
struct Header {
    line: usize,
    names: Vec<String>,
}

/// Splits a whitespace-delimited header, attaching unit tokens (`(mm)`,
/// `[m]`, `mm`) to the name before them (`x (mm) r (mm)` → `x (mm)`,
/// `r (mm)`), unless the plain split already gives `columns` names.
fn header_fields(line: &str, d: Delimiter, columns: usize) -> Vec<String> {
    let f = split_fields(line, d);
    if d != Delimiter::Whitespace || f.len() == columns {
        return f.into_iter().map(str::to_string).collect();
    }
    let mut out: Vec<String> = Vec::new();
    for t in f {
        match out.last_mut() {
            Some(prev) if unit_word(&unbracket(t)).is_some() => {
                prev.push(' ');
                prev.push_str(t);
            }
            _ => out.push(t.to_string()),
        }
    }
    out
}

/// `[mm]`, `(mm)` → `mm`, lowercase.
fn unbracket(t: &str) -> String {
    t.trim_matches(|c| matches!(c, '[' | ']' | '(' | ')'))
        .trim()
        .to_lowercase()
}

/// Finds the header among the lines before the data: the last one with as
/// many names as the data has columns (a units-only line under it gives
/// the units). A mismatching last line is an error (a whitespace-delimited
/// one only a warning).
fn find_header(
    lines: &Lines,
    fmt: &Format,
    columns: usize,
    warnings: &mut Vec<ReadWarning>,
) -> Result<Option<Header>, CsvError> {
    let Some(&(last_line, last)) = lines.pre.last() else {
        return Ok(None);
    };
    let names = header_fields(last, fmt.delimiter, columns);
    let units_only =
        names.len() == columns && names.iter().all(|n| unit_word(&unbracket(n)).is_some());
    if units_only && lines.pre.len() >= 2 {
        let (line, above) = lines.pre[lines.pre.len() - 2];
        let above = header_fields(above, fmt.delimiter, columns);
        if above.len() == columns {
            let names = above
                .into_iter()
                .zip(&names)
                .map(|(n, u)| format!("{n} [{}]", unbracket(u)))
                .collect();
            return Ok(Some(Header { line, names }));
        }
    }
    if names.len() == columns {
        return Ok(Some(Header {
            line: last_line,
            names,
        }));
    }
    if names.len() <= 1 {
        // A title line.
        return Ok(None);
    }
    let data_line = lines.data.first().map_or(0, |d| d.0);
    if fmt.delimiter == Delimiter::Whitespace {
        warnings.push(ReadWarning {
            code: WarningCode::HeaderNotUsed,
            message: format!(
                "line {last_line} looks like a header but splits into {} names for {columns} columns; its names and units were not used (give the columns and units as options if they matter)",
                names.len()
            ),
        });
        return Ok(None);
    }
    let hint = if fmt.delimiter == Delimiter::Comma && names.len() < columns {
        "; with a comma delimiter, decimal commas split numbers: set the decimal and delimiter options (CLI --decimal, --delimiter)".to_string()
    } else {
        String::new()
    };
    Err(CsvError::HeaderMismatch {
        line: last_line,
        names: names.len(),
        data_line,
        columns,
        hint,
    })
}

// ---------------------------------------------------------------------------
// Columns
// ---------------------------------------------------------------------------

fn list_names(names: &[String], idx: impl IntoIterator<Item = usize>) -> String {
    idx.into_iter()
        .map(|i| format!("\"{}\" ({})", names[i], i + 1))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Resolves a [`ColumnRef`] to a 0-based column.
fn resolve(
    r: &ColumnRef,
    option: &'static str,
    header: Option<&Header>,
    infos: &[NameInfo],
    columns: usize,
) -> Result<usize, CsvError> {
    match r {
        ColumnRef::Index(i) => {
            if *i == 0 || *i > columns {
                Err(CsvError::ColumnOutOfRange {
                    option,
                    index: *i,
                    columns,
                })
            } else {
                Ok(i - 1)
            }
        }
        ColumnRef::Name(name) => {
            let Some(h) = header else {
                return Err(CsvError::NoHeader {
                    option,
                    name: name.clone(),
                });
            };
            let want = name.trim().to_lowercase();
            let lower: Vec<String> = h.names.iter().map(|n| n.trim().to_lowercase()).collect();
            let pick = |m: Vec<usize>| -> Option<Result<usize, CsvError>> {
                match m.len() {
                    0 => None,
                    1 => Some(Ok(m[0])),
                    _ => Some(Err(CsvError::AmbiguousColumn {
                        option,
                        name: name.clone(),
                        matches: list_names(&h.names, m),
                    })),
                }
            };
            let exact: Vec<usize> = (0..lower.len()).filter(|&i| lower[i] == want).collect();
            let base: Vec<usize> = (0..lower.len())
                .filter(|&i| infos[i].base == want)
                .collect();
            let prefix: Vec<usize> = (0..lower.len())
                .filter(|&i| lower[i].starts_with(&want))
                .collect();
            pick(exact)
                .or_else(|| pick(base))
                .or_else(|| if want.is_empty() { None } else { pick(prefix) })
                .unwrap_or_else(|| {
                    Err(CsvError::UnknownColumn {
                        option,
                        name: name.clone(),
                        line: h.line,
                        available: list_names(&h.names, 0..h.names.len()),
                    })
                })
        }
    }
}

/// Whether column `c` holds consecutive integers (0, 1, 2, … or 1, 2, 3, …),
/// i.e. a row index.
fn index_like(lines: &Lines, fmt: &Format, c: usize) -> bool {
    let mut prev: Option<f64> = None;
    for (_, l) in &lines.data {
        let f = split_fields(l, fmt.delimiter);
        let Some(v) = f.get(c).and_then(|t| parse_number(t, fmt.decimal).ok()) else {
            return false;
        };
        if v.fract() != 0.0 || prev.is_some_and(|p| v != p + 1.0) {
            return false;
        }
        prev = Some(v);
    }
    prev.is_some()
}

fn choose_columns(
    lines: &Lines,
    fmt: &Format,
    header: Option<&Header>,
    infos: &[NameInfo],
    columns: usize,
    opts: &CsvOptions,
    partial: Option<&mut [Option<ColumnChoice>; 2]>,
) -> Result<(ColumnChoice, ColumnChoice), CsvError> {
    let xo = opts
        .x_column
        .as_ref()
        .map(|r| resolve(r, "x_column", header, infos, columns))
        .transpose()?;
    let ro = opts
        .r_column
        .as_ref()
        .map(|r| resolve(r, "r_column", header, infos, columns))
        .transpose()?;
    let roles: Vec<Role> = infos.iter().map(role).collect();
    let mut notes: Vec<String> = Vec::new();
    let names = header.map(|h| h.names.as_slice()).unwrap_or(&[]);
    let x_named = match (xo, header) {
        (None, Some(_)) => {
            let mut c: Vec<usize> = (0..columns)
                .filter(|&i| roles[i] == Role::Position && Some(i) != ro)
                .collect();
            if c.len() > 1 {
                let not_index: Vec<usize> = c
                    .iter()
                    .copied()
                    .filter(|&i| !index_like(lines, fmt, i))
                    .collect();
                if !not_index.is_empty() {
                    c = not_index;
                }
            }
            match c.len() {
                1 => Some(c[0]),
                0 => None,
                _ => {
                    notes.push(format!(
                        "several columns could be x: {}",
                        list_names(names, c)
                    ));
                    None
                }
            }
        }
        _ => None,
    };
    let x = xo.or(x_named);
    let r_named = match (ro, header) {
        (None, Some(_)) => {
            let c: Vec<usize> = (0..columns)
                .filter(|&i| roles[i] == Role::Level && Some(i) != x)
                .collect();
            match c.len() {
                1 => Some(c[0]),
                0 => None,
                _ => {
                    notes.push(format!(
                        "several columns could be r: {}",
                        list_names(names, c)
                    ));
                    None
                }
            }
        }
        _ => None,
    };
    let r = ro.or(r_named);
    if let Some(p) = partial {
        // What is known even if the pair cannot be told (for a picker).
        let choice = |i: usize, given: bool| ColumnChoice {
            index: i + 1,
            name: names.get(i).cloned(),
            source: if given {
                Source::Option
            } else {
                Source::Header
            },
        };
        *p = [
            x.map(|i| choice(i, xo.is_some())),
            r.map(|i| choice(i, ro.is_some())),
        ];
    }
    let other = |i: usize| 1 - i;
    let indexish = |i: usize| roles.get(i) == Some(&Role::Index);
    let (x, r) = match (x, r) {
        (Some(x), Some(r)) => (x, r),
        (Some(x), None) if columns == 2 && notes.is_empty() => (x, other(x)),
        (None, Some(r)) if columns == 2 && notes.is_empty() && !indexish(other(r)) => (other(r), r),
        (None, None) if columns == 2 && notes.is_empty() && !indexish(0) && !indexish(1) => (0, 1),
        _ => {
            let reason = if !notes.is_empty() {
                notes.join("; ")
            } else if columns < 2 {
                format!("the table has {columns} column(s)")
            } else if let Some(h) = header {
                format!(
                    "the header (line {}) has {columns} columns, {}, and the reader does not guess which are x and r",
                    h.line,
                    list_names(&h.names, 0..columns)
                )
            } else {
                format!(
                    "the table has {columns} columns and no header line, and the reader does not guess which are x and r"
                )
            };
            return Err(CsvError::ColumnsNotGiven { reason });
        }
    };
    if x == r {
        return Err(CsvError::SameColumn {
            column: x + 1,
            name: names.get(x).cloned(),
        });
    }
    let source = |given: Option<usize>, named: Option<usize>| {
        if given.is_some() {
            Source::Option
        } else if named.is_some() {
            Source::Header
        } else {
            Source::Default
        }
    };
    Ok((
        ColumnChoice {
            index: x + 1,
            name: names.get(x).cloned(),
            source: source(xo, x_named),
        },
        ColumnChoice {
            index: r + 1,
            name: names.get(r).cloned(),
            source: source(ro, r_named),
        },
    ))
}

// ---------------------------------------------------------------------------
// Units and sign
// ---------------------------------------------------------------------------

struct UnitsAndSign {
    x_unit: LengthUnit,
    x_unit_source: Source,
    r_unit: LengthUnit,
    r_unit_source: Source,
    sign: SignConvention,
    sign_source: Source,
    sign_reason: String,
}

fn units_and_sign(
    header: Option<&Header>,
    infos: &[NameInfo],
    x: &ColumnChoice,
    r: &ColumnChoice,
    opts: &CsvOptions,
    warnings: &mut Vec<ReadWarning>,
) -> Result<UnitsAndSign, CsvError> {
    let unit = |c: &ColumnChoice,
                given: Option<LengthUnit>,
                option: &'static str,
                warnings: &mut Vec<ReadWarning>|
     -> Result<(LengthUnit, Source), CsvError> {
        let written = infos.get(c.index - 1).and_then(|i| i.unit.clone());
        match (given, written) {
            (Some(u), Some(HeaderUnit::Known(h))) => {
                if u != h {
                    warnings.push(ReadWarning {
                        code: WarningCode::OptionOverridesHeader,
                        message: format!(
                            "{option} {u} (option) overrides the header's {h} for {}",
                            col_label(&c.index, &c.name)
                        ),
                    });
                }
                Ok((u, Source::Option))
            }
            (Some(u), _) => Ok((u, Source::Option)),
            (None, Some(HeaderUnit::Known(h))) => Ok((h, Source::Header)),
            (None, Some(HeaderUnit::Unsupported(unit))) => Err(CsvError::UnsupportedUnit {
                line: header.map_or(0, |h| h.line),
                column: c.index,
                name: c.name.clone(),
                unit,
                option,
            }),
            (None, None) => Ok((LengthUnit::Millimetres, Source::Default)),
        }
    };
    let (x_unit, x_unit_source) = unit(x, opts.x_unit, "x_unit", warnings)?;
    let (r_unit, r_unit_source) = unit(r, opts.r_unit, "r_unit", warnings)?;
    let info = infos.get(r.index - 1);
    let from_header = info.and_then(|i| {
        has_word(i, DIP_WORDS)
            .map(|w| (SignConvention::DipPositive, w))
            .or_else(|| has_word(i, UP_WORDS).map(|w| (SignConvention::HeightUp, w)))
    });
    let r_name = r.name.clone().unwrap_or_default();
    let (sign, sign_source, sign_reason) = match (opts.sign, from_header) {
        (Some(s), h) => {
            if let Some((hs, w)) = h
                && hs != s
            {
                warnings.push(ReadWarning {
                    code: WarningCode::OptionOverridesHeader,
                    message: format!(
                        "sign {} (option) overrides the header's \"{r_name}\" ({w}: {})",
                        s.label(),
                        hs.label()
                    ),
                });
            }
            (s, Source::Option, "option".to_string())
        }
        (None, Some((s, w))) => (s, Source::Header, format!("header \"{r_name}\": {w}")),
        (None, None) => (
            SignConvention::DipPositive,
            Source::Default,
            "default".to_string(),
        ),
    };
    Ok(UnitsAndSign {
        x_unit,
        x_unit_source,
        r_unit,
        r_unit_source,
        sign,
        sign_source,
        sign_reason,
    })
}

// ---------------------------------------------------------------------------
// Numbers
// ---------------------------------------------------------------------------

/// `t` with its (one) decimal comma made a point; borrowed when it has none.
fn with_point(t: &str) -> std::borrow::Cow<'_, str> {
    if t.contains(',') {
        std::borrow::Cow::Owned(t.replacen(',', ".", 1))
    } else {
        std::borrow::Cow::Borrowed(t)
    }
}

#[derive(Debug, PartialEq)]
enum NumError {
    NotANumber,
    NonFinite,
    Thousands,
}

fn parse_number(t: &str, decimal: DecimalMark) -> Result<f64, NumError> {
    let grouped = |t: &str| {
        t.contains(['\'', '\u{a0}', '\u{202f}'])
            || t.trim().contains(' ') && t.split(' ').all(|g| !g.is_empty())
    };
    let v = match decimal {
        DecimalMark::Point => {
            if t.contains(',') || grouped(t) {
                return Err(if t.chars().any(|c| c.is_ascii_digit()) {
                    NumError::Thousands
                } else {
                    NumError::NotANumber
                });
            }
            t.parse::<f64>()
        }
        DecimalMark::Comma => {
            if t.contains('.') || grouped(t) || t.matches(',').count() > 1 {
                return Err(if t.chars().any(|c| c.is_ascii_digit()) {
                    NumError::Thousands
                } else {
                    NumError::NotANumber
                });
            }
            with_point(t).parse::<f64>()
        }
    };
    match v {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(NumError::NonFinite),
        Err(_) => Err(NumError::NotANumber),
    }
}

// ---------------------------------------------------------------------------
// The reader
// ---------------------------------------------------------------------------

/// Everything known about a table before its numbers are read.
struct Table<'a> {
    lines: Lines<'a>,
    fmt: Format,
    columns: usize,
    header: Option<Header>,
    infos: Vec<NameInfo>,
    warnings: Vec<ReadWarning>,
}

fn analyse<'a>(text: &'a str, opts: &CsvOptions) -> Result<Table<'a>, CsvError> {
    let lines = split_lines(text)?;
    if lines.data.len() < 2 {
        return Err(CsvError::TooFewPoints {
            found: lines.data.len(),
        });
    }
    let fmt = detect_format(&lines, opts)?;
    let columns = split_fields(lines.data[0].1, fmt.delimiter).len();
    check_ambiguity(&lines, &fmt, opts)?;
    let mut warnings = Vec::new();
    let header = find_header(&lines, &fmt, columns, &mut warnings)?;
    let infos = match &header {
        Some(h) => h.names.iter().map(|n| name_info(n)).collect(),
        None => vec![NameInfo::default(); columns],
    };
    Ok(Table {
        lines,
        fmt,
        columns,
        header,
        infos,
        warnings,
    })
}

/// Reads a profile table (see the module docs for the layouts and the
/// detection rules) into a [`MeasuredProfile`] (x mm, r mm, positive =
/// dip) and a [`ReadReport`] of what was used and why, with warnings.
///
/// x must increase strictly; errors name the 1-based line and column (and
/// the header's name of the column). Never panics, whatever the text.
pub fn read_profile(text: &str, options: &CsvOptions) -> Result<ProfileRead, CsvError> {
    let Table {
        lines,
        fmt,
        columns,
        header,
        infos,
        mut warnings,
    } = analyse(text, options)?;
    let (xc, rc) = choose_columns(
        &lines,
        &fmt,
        header.as_ref(),
        &infos,
        columns,
        options,
        None,
    )?;
    let us = units_and_sign(header.as_ref(), &infos, &xc, &rc, options, &mut warnings)?;
    let (xi, ri) = (xc.index - 1, rc.index - 1);
    let needed = xi.max(ri) + 1;
    let sx = us.x_unit.to_mm();
    let sr = us.r_unit.to_mm()
        * match us.sign {
            SignConvention::DipPositive => 1.0,
            SignConvention::HeightUp => -1.0,
        };
    let first_line = lines.data[0].0;
    let n = lines.data.len();
    let mut x_mm = Vec::with_capacity(n);
    let mut r_mm = Vec::with_capacity(n);
    let mut prev: Option<(usize, &str)> = None;
    let mut f = Vec::new();
    for &(line, l) in &lines.data {
        split_into(l, fmt.delimiter, &mut f);
        if f.len() > columns {
            return Err(CsvError::TooManyColumns {
                line,
                found: f.len(),
                expected: columns,
                first_line,
                hint: if fmt.delimiter == Delimiter::Comma {
                    " (decimal commas in a comma-separated file split numbers: set the decimal and delimiter options)".into()
                } else {
                    String::new()
                },
            });
        }
        let value = |c: &ColumnChoice, scale: f64| -> Result<f64, CsvError> {
            let Some(&t) = f.get(c.index - 1) else {
                return Err(CsvError::TooFewColumns {
                    line,
                    found: f.len(),
                    needed,
                });
            };
            let err = match parse_number(t, fmt.decimal).map(|v| v * scale) {
                Ok(v) if v.is_finite() => return Ok(v),
                Ok(_) | Err(NumError::NonFinite) => NumError::NonFinite,
                Err(e) => e,
            };
            // Only on error: the column's name and the text, owned.
            let (column, name, text) = (c.index, c.name.clone(), t.to_string());
            Err(match err {
                NumError::NonFinite => CsvError::NonFinite {
                    line,
                    column,
                    name,
                    text,
                },
                NumError::Thousands => CsvError::ThousandsSeparator {
                    line,
                    column,
                    name,
                    text,
                    decimal: fmt.decimal,
                },
                NumError::NotANumber => CsvError::NotANumber {
                    line,
                    column,
                    name,
                    text,
                    decimal: fmt.decimal,
                },
            })
        };
        // A text line in the data reports its first field, not its length.
        let x = value(&xc, sx)?;
        let r = value(&rc, sr)?;
        if let (Some(&p), Some((pl, pt))) = (x_mm.last(), prev) {
            if x == p {
                return Err(CsvError::DuplicateX {
                    line,
                    previous_line: pl,
                    column: xc.index,
                    name: xc.name.clone(),
                    x_mm: x,
                    text: f[xi].to_string(),
                    unit: us.x_unit,
                });
            }
            if x < p {
                return Err(CsvError::UnsortedX {
                    line,
                    previous_line: pl,
                    column: xc.index,
                    name: xc.name.clone(),
                    x_mm: x,
                    previous_x_mm: p,
                    text: f[xi].to_string(),
                    previous_text: pt.to_string(),
                    unit: us.x_unit,
                });
            }
        }
        x_mm.push(x);
        r_mm.push(r);
        prev = Some((line, f[xi]));
    }
    plausibility(&x_mm, &r_mm, us.x_unit, us.r_unit, &mut warnings);
    let report = ReadReport {
        delimiter: fmt.delimiter,
        delimiter_source: fmt.delimiter_source,
        decimal: fmt.decimal,
        decimal_source: fmt.decimal_source,
        header_line: header.as_ref().map(|h| h.line),
        header: header.map(|h| h.names),
        columns,
        ignored_columns: (1..=columns)
            .filter(|&c| c != xc.index && c != rc.index)
            .collect(),
        x_column: xc,
        r_column: rc,
        x_unit: us.x_unit,
        x_unit_source: us.x_unit_source,
        r_unit: us.r_unit,
        r_unit_source: us.r_unit_source,
        sign: us.sign,
        sign_source: us.sign_source,
        sign_reason: us.sign_reason,
        data_lines: n,
        skipped_lines: lines.skipped + lines.pre.len(),
        warnings,
    };
    // Validated line by line above: finite, x strictly increasing, ≥ 2.
    Ok(ProfileRead {
        profile: MeasuredProfile { x_mm, r_mm },
        report,
    })
}

/// `0.0012` → `0.0012`, with few digits: for messages.
fn short(v: f64) -> String {
    format!("{}", (v * 1e6).round() / 1e6)
}

fn plausibility(
    x_mm: &[f64],
    r_mm: &[f64],
    xu: LengthUnit,
    ru: LengthUnit,
    warnings: &mut Vec<ReadWarning>,
) {
    let span = x_mm.last().copied().unwrap_or(0.0) - x_mm.first().copied().unwrap_or(0.0);
    let (lo, hi) = r_mm
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &r| {
            (a.min(r), b.max(r))
        });
    let range = hi - lo;
    let suggest = |u: Option<LengthUnit>, option: &str| match u {
        Some(u) => format!("if it is in {u}, set {option} {u}"),
        None => "check the unit".to_string(),
    };
    if span < MIN_PLAUSIBLE_X_SPAN_MM {
        warnings.push(ReadWarning {
            code: WarningCode::XSpanShort,
            message: format!(
                "x spans only {} {xu} ({} mm), shorter than any weld profile (at least {MIN_PLAUSIBLE_X_SPAN_MM} mm): {}",
                short(span / xu.to_mm()),
                short(span),
                suggest(xu.larger(), "x_unit")
            ),
        });
    } else if span > MAX_PLAUSIBLE_X_SPAN_MM {
        warnings.push(ReadWarning {
            code: WarningCode::XSpanLong,
            message: format!(
                "x spans {} {xu} ({} km), longer than {} km: {}",
                short(span / xu.to_mm()),
                short(span * 1e-6),
                MAX_PLAUSIBLE_X_SPAN_MM * 1e-6,
                suggest(xu.smaller(), "x_unit")
            ),
        });
    }
    if range > MAX_PLAUSIBLE_R_RANGE_MM {
        warnings.push(ReadWarning {
            code: WarningCode::RRangeLarge,
            message: format!(
                "r ranges over {} {ru} ({} mm), more than {MAX_PLAUSIBLE_R_RANGE_MM} mm for a rail surface: {}",
                short(range / ru.to_mm()),
                short(range),
                suggest(ru.smaller(), "r_unit")
            ),
        });
    } else if range > 0.0 && range < MIN_PLAUSIBLE_R_RANGE_MM {
        warnings.push(ReadWarning {
            code: WarningCode::RRangeSmall,
            message: format!(
                "r ranges over only {:e} {ru} ({:e} mm), below {MIN_PLAUSIBLE_R_RANGE_MM} mm (0.1 µm): {}",
                range / ru.to_mm(),
                range,
                suggest(ru.larger(), "r_unit")
            ),
        });
    }
}

/// The start of a table for a column picker: delimiter, decimal mark,
/// header, the first `max_lines` data rows as written, and the columns,
/// units and sign [`read_profile`] would use with `options` (`None` with a
/// note when it would refuse to guess). Numbers are not checked; errors are
/// those of the layout (size, ambiguity, header).
pub fn preview_profile_table(
    text: &str,
    options: &CsvOptions,
    max_lines: usize,
) -> Result<TablePreview, CsvError> {
    let t = analyse(text, options)?;
    let first_rows = t
        .lines
        .data
        .iter()
        .take(max_lines)
        .map(|(_, l)| {
            split_fields(l, t.fmt.delimiter)
                .into_iter()
                .map(str::to_string)
                .collect()
        })
        .collect();
    let mut partial = [None, None];
    let chosen = choose_columns(
        &t.lines,
        &t.fmt,
        t.header.as_ref(),
        &t.infos,
        t.columns,
        options,
        Some(&mut partial),
    );
    let mut sink = Vec::new();
    let (x_column, r_column, columns_note, us) = match chosen {
        Ok((x, r)) => {
            let us = units_and_sign(t.header.as_ref(), &t.infos, &x, &r, options, &mut sink);
            match us {
                Ok(us) => (Some(x), Some(r), None, Some(us)),
                Err(e) => (Some(x), Some(r), Some(e.to_string()), None),
            }
        }
        Err(e) => {
            let [x, r] = partial;
            (x, r, Some(e.to_string()), None)
        }
    };
    let us = us.unwrap_or(UnitsAndSign {
        x_unit: options.x_unit.unwrap_or_default(),
        x_unit_source: options.x_unit.map_or(Source::Default, |_| Source::Option),
        r_unit: options.r_unit.unwrap_or_default(),
        r_unit_source: options.r_unit.map_or(Source::Default, |_| Source::Option),
        sign: options.sign.unwrap_or_default(),
        sign_source: options.sign.map_or(Source::Default, |_| Source::Option),
        sign_reason: String::new(),
    });
    Ok(TablePreview {
        delimiter: t.fmt.delimiter,
        decimal: t.fmt.decimal,
        header_line: t.header.as_ref().map(|h| h.line),
        header: t.header.map(|h| h.names),
        first_rows,
        columns: t.columns,
        data_lines: t.lines.data.len(),
        x_column,
        r_column,
        columns_note,
        x_unit: us.x_unit,
        x_unit_source: us.x_unit_source,
        r_unit: us.r_unit,
        r_unit_source: us.r_unit_source,
        sign: us.sign,
        sign_source: us.sign_source,
    })
}

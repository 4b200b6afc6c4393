//! [`CsvError`]: what the reader refuses, naming the 1-based line and
//! column in the file's units.

use super::options::DecimalMark;
use super::units::{CONVERTED, LengthUnit};

/// `column 2 ("height_mm")` or `column 2`.
pub(super) fn col_label(column: &usize, name: &Option<String>) -> String {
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
    /// The header names a unit the reader does not convert (a length it
    /// does not know, km, or not a length).
    #[error(
        "line {line}, {}: unit '{unit}' is not supported ({CONVERTED}): convert the column, or give the {option} option if the header is wrong",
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
    /// More text than [`MAX_TEXT_BYTES`](super::MAX_TEXT_BYTES).
    #[error("the text is {bytes} bytes, more than the {limit} bytes (200 MiB) read")]
    TooLarge {
        /// Size of the text.
        bytes: usize,
        /// The limit.
        limit: usize,
    },
    /// More data lines than [`MAX_DATA_LINES`](super::MAX_DATA_LINES).
    #[error("line {line}: more than {limit} data lines; split the profile")]
    TooManyLines {
        /// The first line over the limit.
        line: usize,
        /// The limit.
        limit: usize,
    },
}

impl CsvError {
    /// The interface field every profile table error concerns: the table's
    /// text (`"csv"`); the message names the line and column in it.
    pub fn field(&self) -> &'static str {
        "csv"
    }
}

pub(super) fn decimal_hint(d: &DecimalMark) -> &'static str {
    match d {
        DecimalMark::Point => "",
        DecimalMark::Comma => " (read with decimal commas)",
    }
}

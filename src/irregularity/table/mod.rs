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
//! - **Fields**: split by `csv-core` (RFC 4180 quoting: `"x, mm"` holds
//!   its comma), trimmed, trailing empty fields dropped.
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
//! - **Units** ([`LengthUnit`]: mm, cm, dm, m, µm, nm, in, ft, thou): from
//!   the header name in any style (`x [mm]`, `x (in)`, `x_in`, `x mm`,
//!   `x/m`, `x, in`, `x in metres`, `x"`, a units line), else mm. Every
//!   other unit a header names (km, yd, `°`, anything in square brackets)
//!   is refused ([`CsvError::UnsupportedUnit`], naming it and the column)
//!   unless the option is given; a name alone (`in`, `index`, `m`) is not
//!   a unit.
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

mod columns;
mod error;
mod fields;
mod format;
mod header;
mod lines;
mod numbers;
mod options;
mod plausibility;
mod reader;
mod report;
mod units;

pub use error::CsvError;
pub use lines::{MAX_DATA_LINES, MAX_TEXT_BYTES};
pub use options::{ColumnRef, CsvOptions, DecimalMark, Delimiter, SignConvention};
pub use plausibility::{
    MAX_PLAUSIBLE_R_RANGE_MM, MAX_PLAUSIBLE_X_SPAN_MM, MIN_PLAUSIBLE_R_RANGE_MM,
    MIN_PLAUSIBLE_X_SPAN_MM,
};
pub use reader::{parse_profile_csv, preview_profile_table, read_profile};
pub use report::{
    ColumnChoice, ProfileRead, ReadReport, ReadWarning, Source, TablePreview, WarningCode,
};
pub use units::LengthUnit;

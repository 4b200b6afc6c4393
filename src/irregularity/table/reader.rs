//! The reader: lines → format → header → columns → units and sign →
//! numbers, and the column picker's preview.

use super::super::MeasuredProfile;
use super::columns::choose_columns;
use super::error::CsvError;
use super::fields::{Fields, split_fields};
use super::format::{Format, check_ambiguity, detect_format};
use super::header::{Header, NameInfo, find_header, name_info};
use super::lines::{Lines, split_lines};
use super::numbers::{NumError, parse_number};
use super::options::{CsvOptions, Delimiter, SignConvention};
use super::plausibility::plausibility;
use super::report::{ColumnChoice, ProfileRead, ReadReport, ReadWarning, Source, TablePreview};
use super::units::{HeaderUnit, UnitsAndSign, units_and_sign};

/// Parses profile text into a [`MeasuredProfile`] (mm, r positive = dip):
/// [`read_profile`] without its report.
pub fn parse_profile_csv(text: &str, options: &CsvOptions) -> Result<MeasuredProfile, CsvError> {
    read_profile(text, options).map(|r| r.profile)
}
/// Everything known about a table before its numbers are read.
pub(super) struct Table<'a> {
    pub(super) lines: Lines<'a>,
    pub(super) fmt: Format,
    pub(super) columns: usize,
    pub(super) header: Option<Header>,
    pub(super) infos: Vec<NameInfo>,
    pub(super) warnings: Vec<ReadWarning>,
}

pub(super) fn analyse<'a>(text: &'a str, opts: &CsvOptions) -> Result<Table<'a>, CsvError> {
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
    // The previous data line and its text (split again only for an error).
    let mut prev: Option<(usize, &str)> = None;
    let mut fields = Fields::new(fmt.delimiter);
    for &(line, l) in &lines.data {
        let f = fields.split(l);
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
            let Some(t) = f.get(c.index - 1) else {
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
        let x_text = f.get(xi).unwrap_or_default();
        if let (Some(&p), Some((pl, pt))) = (x_mm.last(), prev) {
            if x == p {
                return Err(CsvError::DuplicateX {
                    line,
                    previous_line: pl,
                    column: xc.index,
                    name: xc.name.clone(),
                    x_mm: x,
                    text: x_text.to_string(),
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
                    text: x_text.to_string(),
                    previous_text: Fields::new(fmt.delimiter)
                        .split(pt)
                        .get(xi)
                        .unwrap_or_default()
                        .to_string(),
                    unit: us.x_unit,
                });
            }
        }
        x_mm.push(x);
        r_mm.push(r);
        prev = Some((line, l));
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
        .map(|(_, l)| split_fields(l, t.fmt.delimiter))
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
        column_units: t
            .infos
            .iter()
            .map(|i| match i.unit {
                Some(HeaderUnit::Known(u)) => Some(u),
                _ => None,
            })
            .collect(),
        x_unit: us.x_unit,
        x_unit_source: us.x_unit_source,
        r_unit: us.r_unit,
        r_unit_source: us.r_unit_source,
        sign: us.sign,
        sign_source: us.sign_source,
    })
}

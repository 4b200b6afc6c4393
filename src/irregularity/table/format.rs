//! The delimiter and the decimal mark: detected from the data lines, or
//! given, and the comma-delimited ambiguity refused.

use super::error::CsvError;
use super::fields::{Fields, split_fields};
use super::lines::Lines;
use super::numbers::is_comma_number;
use super::options::{CsvOptions, DecimalMark, Delimiter};
use super::report::Source;

pub(super) struct Format {
    pub(super) delimiter: Delimiter,
    pub(super) delimiter_source: Source,
    pub(super) decimal: DecimalMark,
    pub(super) decimal_source: Source,
}

pub(super) fn detect_delimiter(
    data: &[(usize, &str)],
    opts: &CsvOptions,
) -> Result<Delimiter, CsvError> {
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

pub(super) fn detect_decimal(
    data: &[(usize, &str)],
    d: Delimiter,
) -> Result<(DecimalMark, Source), CsvError> {
    if d == Delimiter::Comma {
        return Ok((DecimalMark::Point, Source::Detected));
    }
    let mut point: Option<(usize, String)> = None;
    let mut comma: Option<(usize, String)> = None;
    let mut fields = Fields::new(d);
    for &(line, l) in data {
        // Neither mark is the delimiter here, so a line's marks are its
        // fields': a line is split only when it holds both (a thousands
        // separator?) or a mark not yet found (its field is named).
        let (p, c) = (l.contains('.'), l.contains(','));
        let telling = (p && (c || point.is_none())) || (c && comma.is_none());
        if !telling {
            continue;
        }
        for (i, f) in fields.split(l).iter().enumerate() {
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
                point = Some((line, f.to_string()));
            }
            if c && comma.is_none() {
                comma = Some((line, f.to_string()));
            }
        }
        if point.is_some() && comma.is_some() {
            break;
        }
    }
    match (point, comma) {
        (Some((pl, pt)), Some((cl, ct))) => Err(CsvError::MixedDecimalMarks {
            point_line: pl,
            point_text: pt,
            comma_line: cl,
            comma_text: ct,
        }),
        (None, Some(_)) => Ok((DecimalMark::Comma, Source::Detected)),
        (Some(_), None) => Ok((DecimalMark::Point, Source::Detected)),
        (None, None) => Ok((DecimalMark::Point, Source::Default)),
    }
}

pub(super) fn detect_format(lines: &Lines, opts: &CsvOptions) -> Result<Format, CsvError> {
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
pub(super) fn check_ambiguity(
    lines: &Lines,
    fmt: &Format,
    opts: &CsvOptions,
) -> Result<(), CsvError> {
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

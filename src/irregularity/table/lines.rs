//! The text's lines: skipped lines, title and header lines, data lines.

use super::error::CsvError;
use super::fields::strip_quotes;

/// Most text read: 200 MiB (about 5 million lines of a dense three-column table).
pub const MAX_TEXT_BYTES: usize = 200 * 1024 * 1024;

/// Most data lines read: 5,000,000 (5 km at 1 mm spacing).
pub const MAX_DATA_LINES: usize = 5_000_000;

/// The text's lines: content lines before the data (titles, header), the
/// data lines, and the count of skipped lines.
pub(super) struct Lines<'a> {
    pub(super) pre: Vec<(usize, &'a str)>,
    pub(super) data: Vec<(usize, &'a str)>,
    pub(super) skipped: usize,
}

pub(super) fn is_skipped(s: &str) -> bool {
    s.is_empty()
        || s.starts_with('#')
        || s.starts_with("//")
        || s.chars().all(|c| c == ',' || c == ';' || c.is_whitespace())
}

/// Whether the line starts a table's data: its first field is a number
/// starting with a digit, sign or point.
pub(super) fn starts_data(s: &str) -> bool {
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

pub(super) fn split_lines(text: &str) -> Result<Lines<'_>, CsvError> {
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

//! The column header: which line it is, its names, the unit and the words
//! each name holds.

use super::error::CsvError;
use super::fields::split_fields;
use super::format::Format;
use super::lines::Lines;
use super::options::Delimiter;
use super::report::{ReadWarning, WarningCode};
use super::units::{HeaderUnit, bracket_unit, unit_word};

/// What a header name says.
#[derive(Debug, Clone, Default, PartialEq)]
pub(super) struct NameInfo {
    /// Lowercase words of the name without its unit.
    pub(super) words: Vec<String>,
    /// The unit written, if any.
    pub(super) unit: Option<HeaderUnit>,
    /// The name without its unit, lowercase, trimmed.
    pub(super) base: String,
}

pub(super) fn words_of(s: &str) -> Vec<String> {
    s.split(|c: char| !c.is_alphanumeric())
        .filter(|w| !w.is_empty())
        .map(str::to_string)
        .collect()
}

pub(super) fn name_info(name: &str) -> NameInfo {
    let lower = name.trim().to_lowercase();
    // A bracketed unit: `x [mm]`, `r (µm)`, `x (in)`, `x ["]`.
    for (open, close) in [('[', ']'), ('(', ')')] {
        if let (Some(a), Some(b)) = (lower.find(open), lower.rfind(close))
            && a < b
        {
            let inside = lower[a + 1..b].trim();
            if let Some(u) = bracket_unit(inside, open == '[') {
                let base = format!("{}{}", &lower[..a], &lower[b + 1..]);
                return NameInfo {
                    words: words_of(&base),
                    unit: Some(u),
                    base: base.trim().to_string(),
                };
            }
        }
    }
    // A trailing unit symbol: `x"` (inches), `x'` (feet).
    if let Some(sym) = lower
        .chars()
        .last()
        .filter(|c| matches!(c, '"' | '″' | '\'' | '′'))
        && let Some(u) = unit_word(&sym.to_string())
    {
        let base = lower[..lower.len() - sym.len_utf8()].trim().to_string();
        if base.contains(char::is_alphanumeric) {
            return NameInfo {
                words: words_of(&base),
                unit: Some(u),
                base,
            };
        }
    }
    // A trailing unit word: `x_mm`, `x mm`, `x/m`, `r_um`, `x_in`, `x, in`.
    // Only after a name: a column called `in` (or `index`, `m`, `mm`)
    // alone names no unit.
    let words = words_of(&lower);
    if words.len() >= 2
        && let Some(last) = words.last()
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

pub(super) const DIP_WORDS: &[&str] = &["dip", "depression", "irregularity", "r"];
pub(super) const UP_WORDS: &[&str] = &[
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

pub(super) fn has_word(info: &NameInfo, set: &[&str]) -> Option<String> {
    info.words
        .iter()
        .find(|w| set.contains(&w.as_str()))
        .cloned()
}
/// The table's header: its line and names (with the units line's units
/// appended when there was one).
pub(super) struct Header {
    pub(super) line: usize,
    pub(super) names: Vec<String>,
}

/// Splits a whitespace-delimited header, attaching unit tokens (`(mm)`,
/// `[m]`, `mm`) to the name before them (`x (mm) r (mm)` → `x (mm)`,
/// `r (mm)`), unless the plain split already gives `columns` names.
pub(super) fn header_fields(line: &str, d: Delimiter, columns: usize) -> Vec<String> {
    let f = split_fields(line, d);
    if d != Delimiter::Whitespace || f.len() == columns {
        return f;
    }
    let mut out: Vec<String> = Vec::new();
    for t in f {
        match out.last_mut() {
            Some(prev) if unit_word(&unbracket(&t)).is_some() => {
                prev.push(' ');
                prev.push_str(&t);
            }
            _ => out.push(t),
        }
    }
    out
}

/// `[mm]`, `(mm)` → `mm`, lowercase.
pub(super) fn unbracket(t: &str) -> String {
    t.trim_matches(|c| matches!(c, '[' | ']' | '(' | ')'))
        .trim()
        .to_lowercase()
}

/// Finds the header among the lines before the data: the last one with as
/// many names as the data has columns (a units-only line under it gives
/// the units). A mismatching last line is an error (a whitespace-delimited
/// one only a warning).
pub(super) fn find_header(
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

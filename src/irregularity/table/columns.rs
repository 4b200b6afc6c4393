//! Which columns are x and r: given (a number or a header name) or told
//! from the header's words and the data.

use super::error::CsvError;
use super::fields::Fields;
use super::format::Format;
use super::header::{Header, NameInfo, has_word};
use super::lines::Lines;
use super::numbers::parse_number;
use super::options::{ColumnRef, CsvOptions};
use super::report::{ColumnChoice, Source};

pub(super) const POSITION_WORDS: &[&str] = &[
    "x", "pos", "position", "distance", "dist", "chainage", "s", "km", "kp", "abscissa", "along",
    "station", "length",
];
pub(super) const LEVEL_WORDS: &[&str] = &[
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
pub(super) const INDEX_WORDS: &[&str] = &[
    "index", "idx", "i", "n", "no", "nr", "num", "number", "point", "pt", "sample", "id", "row",
];
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Role {
    Position,
    Level,
    Index,
    Other,
}

pub(super) fn role(info: &NameInfo) -> Role {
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

pub(super) fn list_names(names: &[String], idx: impl IntoIterator<Item = usize>) -> String {
    idx.into_iter()
        .map(|i| format!("\"{}\" ({})", names[i], i + 1))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Resolves a [`ColumnRef`] to a 0-based column.
pub(super) fn resolve(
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
pub(super) fn index_like(lines: &Lines, fmt: &Format, c: usize) -> bool {
    let mut prev: Option<f64> = None;
    let mut fields = Fields::new(fmt.delimiter);
    for (_, l) in &lines.data {
        let f = fields.split(l);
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

pub(super) fn choose_columns(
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

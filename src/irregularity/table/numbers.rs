//! Numbers as written: decimal points or commas, thousands separators
//! refused.

use super::fields::strip_quotes;
use super::options::DecimalMark;

/// A whitespace-separated token that is a decimal-comma number (`0,25`,
/// `-3`, `1,5e-3`): at most one comma, with digits each side.
pub(super) fn is_comma_number(t: &str) -> bool {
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

/// `t` with its (one) decimal comma made a point; borrowed when it has none.
pub(super) fn with_point(t: &str) -> std::borrow::Cow<'_, str> {
    if t.contains(',') {
        std::borrow::Cow::Owned(t.replacen(',', ".", 1))
    } else {
        std::borrow::Cow::Borrowed(t)
    }
}

#[derive(Debug, PartialEq)]
pub(super) enum NumError {
    NotANumber,
    NonFinite,
    Thousands,
}

pub(super) fn parse_number(t: &str, decimal: DecimalMark) -> Result<f64, NumError> {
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

//! Numbers as people read them: one function per style, shared by the
//! charts, the warnings, the reports and the captions, so that a value is
//! written the same way wherever it appears. None of them uses an exponent.
//!
//! | style | example | used for |
//! |---|---|---|
//! | [`short`] | `93.7`, `0.125`, `100` (≤ 4 decimals) | captions, the static load |
//! | [`short2`] | `1`, `0.25`, `460` (≤ 2 decimals) | speeds, lengths and radii in labels |
//! | [`sig3`] | `0.05`, `1.2`, `250` (3 significant digits, trimmed) | log-axis ticks |
//! | [`sig3_fixed`] | `0.014`, `1.36`, `3.06`, `1.50` (3 significant digits) | warning figures |
//! | [`as_typed`] | `6`, `6.35` (to the micrometre, then Rust's shortest form) | lengths as typed |
//! | [`table4`] | `0`, `123.4`, `1.234`, `0.1234` | the accuracy table |

use crate::math::round_micro;

/// `x` with at most `max_decimals` decimals and no trailing zeros; never
/// "-0".
pub fn trimmed(x: f64, max_decimals: usize) -> String {
    let s = format!("{x:.max_decimals$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s.as_str()
    };
    if s == "-0" { "0".into() } else { s.into() }
}

/// A number with at most 4 decimals and no trailing zeros
/// (93.70000000000001 → 93.7).
pub fn short(x: f64) -> String {
    trimmed(x, 4)
}

/// `1`, `0.25`, `460`: at most two decimals, no trailing zeros.
pub fn short2(x: f64) -> String {
    trimmed(x, 2)
}

/// A positive number with 3 significant digits, no trailing zeros and no
/// exponent (engineers' tick labels: 0.05, 1.2, 250); anything else as
/// [`short`].
pub fn sig3(v: f64) -> String {
    if !(v.is_finite() && v > 0.0) {
        return short(v);
    }
    let d = (2.0 - v.log10().floor()).clamp(0.0, 12.0) as usize;
    trimmed(v, d)
}

/// `0.014`, `1.36`, `3.06`: three significant digits, trailing zeros kept
/// (at least none after the point for 100 and above).
pub fn sig3_fixed(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let digits = (2 - x.abs().log10().floor() as i32).max(0) as usize;
    format!("{x:.digits$}")
}

/// `6`, `6.35`: a length as typed, rounded to the micrometre
/// ([`round_micro`]) and written in Rust's shortest form.
pub fn as_typed(v: f64) -> String {
    format!("{}", round_micro(v))
}

/// The accuracy table's figures: 0, else one decimal from 100 up, three
/// from 1 up, four below.
pub fn table4(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else if v.abs() >= 100.0 {
        format!("{v:.1}")
    } else if v.abs() >= 1.0 {
        format!("{v:.3}")
    } else {
        format!("{v:.4}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn caption_numbers_are_short() {
        assert_eq!(short(93.700_000_000_000_01), "93.7");
        assert_eq!(short(100.0), "100");
        assert_eq!(short(0.125), "0.125");
        assert_eq!(short(-0.00001), "0");
    }

    #[test]
    fn receptance_ticks_are_plain_numbers() {
        assert_eq!(sig3(12.345), "12.3");
        assert_eq!(sig3(0.05), "0.05");
        assert_eq!(sig3(1000.0), "1000");
        assert_eq!(sig3(1.2e-3), "0.0012");
    }

    #[test]
    fn every_style_writes_its_examples() {
        // The examples of the module's table, one per style.
        assert_eq!(short2(0.25), "0.25");
        assert_eq!(short2(460.0), "460");
        assert_eq!(short2(1.0), "1");
        assert_eq!(sig3_fixed(0.0141), "0.0141");
        assert_eq!(sig3_fixed(1.364), "1.36");
        assert_eq!(sig3_fixed(1.5), "1.50");
        assert_eq!(as_typed(6.0), "6");
        assert_eq!(as_typed(6.350_000_000_001), "6.35");
        assert_eq!(table4(123.45), "123.5");
        assert_eq!(table4(1.23456), "1.235");
        assert_eq!(table4(0.123456), "0.1235");
        assert_eq!(table4(0.0), "0");
    }
}

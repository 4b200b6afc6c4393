//! Plausibility warnings: an x span or r range that does not fit a weld
//! profile names the unit it probably is in.

use super::report::{ReadWarning, WarningCode};
use super::units::LengthUnit;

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

/// `0.0012` → `0.0012`, with few digits: for messages.
pub(super) fn short(v: f64) -> String {
    format!("{}", (v * 1e6).round() / 1e6)
}

pub(super) fn plausibility(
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
    // "0.012 m (12 mm)": a length in the file's unit, then in mm.
    let in_unit =
        |mm: f64, u: LengthUnit| format!("{} {u} ({} mm)", short(mm / u.to_mm()), short(mm));
    let mut warn = |code, message| warnings.push(ReadWarning { code, message });
    if span < MIN_PLAUSIBLE_X_SPAN_MM {
        warn(
            WarningCode::XSpanShort,
            format!(
                "x spans only {}, shorter than any weld profile (at least {MIN_PLAUSIBLE_X_SPAN_MM} mm): {}",
                in_unit(span, xu),
                suggest(xu.larger(), "x_unit")
            ),
        );
    } else if span > MAX_PLAUSIBLE_X_SPAN_MM {
        warn(
            WarningCode::XSpanLong,
            format!(
                "x spans {} {xu} ({} km), longer than {} km: {}",
                short(span / xu.to_mm()),
                short(span * 1e-6),
                MAX_PLAUSIBLE_X_SPAN_MM * 1e-6,
                suggest(xu.smaller(), "x_unit")
            ),
        );
    }
    if range > MAX_PLAUSIBLE_R_RANGE_MM {
        warn(
            WarningCode::RRangeLarge,
            format!(
                "r ranges over {}, more than {MAX_PLAUSIBLE_R_RANGE_MM} mm for a rail surface: {}",
                in_unit(range, ru),
                suggest(ru.smaller(), "r_unit")
            ),
        );
    } else if range > 0.0 && range < MIN_PLAUSIBLE_R_RANGE_MM {
        warn(
            WarningCode::RRangeSmall,
            format!(
                "r ranges over only {:e} {ru} ({:e} mm), below {MIN_PLAUSIBLE_R_RANGE_MM} mm (0.1 µm): {}",
                range / ru.to_mm(),
                range,
                suggest(ru.larger(), "r_unit")
            ),
        );
    }
}

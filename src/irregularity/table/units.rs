//! Length units: the [`LengthUnit`]s a column may be in, the words and
//! symbols a header writes them with, and the units and sign read for the
//! chosen x and r columns.

use super::error::{CsvError, col_label};
use super::header::{DIP_WORDS, Header, NameInfo, UP_WORDS, has_word};
use super::options::{CsvOptions, SignConvention};

use super::report::{ColumnChoice, ReadWarning, Source, WarningCode};
use serde::{Deserialize, Serialize};
use std::fmt;

/// Length unit of a profile column: read from the header (`x_in`, `x (in)`,
/// `x [in]`, `x, in`, a units line) or given as an option, and converted to
/// mm on reading (x mm = x · [`LengthUnit::to_mm`]).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LengthUnit {
    /// Millimetres (default).
    #[default]
    Millimetres,
    /// Metres.
    Metres,
    /// Micrometres (µm).
    Micrometres,
    /// Centimetres.
    Centimetres,
    /// Decimetres.
    Decimetres,
    /// Nanometres.
    Nanometres,
    /// International inches (25.4 mm exactly), as North American measuring
    /// trolleys write.
    Inches,
    /// International feet (12 in = 304.8 mm exactly).
    Feet,
    /// Thousandths of an inch (thou, mil: 0.0254 mm).
    Thou,
}

impl LengthUnit {
    /// Millimetres per unit (exact by definition; the inch is 25.4 mm since
    /// the international yard and pound agreement of 1959).
    pub fn to_mm(self) -> f64 {
        match self {
            LengthUnit::Millimetres => 1.0,
            LengthUnit::Metres => 1e3,
            LengthUnit::Micrometres => 1e-3,
            LengthUnit::Centimetres => 10.0,
            LengthUnit::Decimetres => 100.0,
            LengthUnit::Nanometres => 1e-6,
            LengthUnit::Inches => 25.4,
            LengthUnit::Feet => 304.8,
            LengthUnit::Thou => 0.0254,
        }
    }

    /// The unit's symbol: `mm`, `m`, `µm`, `cm`, `dm`, `nm`, `in`, `ft`, `thou`.
    pub fn symbol(self) -> &'static str {
        match self {
            LengthUnit::Millimetres => "mm",
            LengthUnit::Metres => "m",
            LengthUnit::Micrometres => "µm",
            LengthUnit::Centimetres => "cm",
            LengthUnit::Decimetres => "dm",
            LengthUnit::Nanometres => "nm",
            LengthUnit::Inches => "in",
            LengthUnit::Feet => "ft",
            LengthUnit::Thou => "thou",
        }
    }

    /// The larger unit a misread column is likely in (µm → mm → m, in the
    /// metric 1000 steps; thou → in → ft), if any.
    pub(super) fn larger(self) -> Option<LengthUnit> {
        use LengthUnit::*;
        match self {
            Nanometres => Some(Micrometres),
            Micrometres => Some(Millimetres),
            Millimetres | Centimetres | Decimetres => Some(Metres),
            Metres | Feet => None,
            Thou => Some(Inches),
            Inches => Some(Feet),
        }
    }

    /// The smaller unit a misread column is likely in (m → mm → µm; ft →
    /// in → thou), if any.
    pub(super) fn smaller(self) -> Option<LengthUnit> {
        use LengthUnit::*;
        match self {
            Metres | Decimetres | Centimetres => Some(Millimetres),
            Millimetres => Some(Micrometres),
            Micrometres | Nanometres | Thou => None,
            Feet => Some(Inches),
            Inches => Some(Thou),
        }
    }
}

impl fmt::Display for LengthUnit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.symbol())
    }
}

/// The units the reader converts, for messages.
pub(super) const CONVERTED: &str = "mm, cm, dm, m, µm, nm, in, ft, thou";

/// A unit written in a header: converted, or refused naming it.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum HeaderUnit {
    Known(LengthUnit),
    Unsupported(String),
}

/// A length unit's word or symbol (lowercase), if the reader converts it.
fn length_unit(w: &str) -> Option<LengthUnit> {
    use LengthUnit::*;
    Some(match w {
        "mm" | "millimetre" | "millimetres" | "millimeter" | "millimeters" => Millimetres,
        "m" | "metre" | "metres" | "meter" | "meters" => Metres,
        "um" | "µm" | "μm" | "micron" | "microns" | "micrometre" | "micrometres" | "micrometer"
        | "micrometers" => Micrometres,
        "cm" | "centimetre" | "centimetres" | "centimeter" | "centimeters" => Centimetres,
        "dm" | "decimetre" | "decimetres" | "decimeter" | "decimeters" => Decimetres,
        "nm" | "nanometre" | "nanometres" | "nanometer" | "nanometers" => Nanometres,
        "in" | "in." | "inch" | "inches" | "\"" | "″" => Inches,
        "ft" | "ft." | "foot" | "feet" | "'" | "′" => Feet,
        "thou" | "mil" | "mils" => Thou,
        _ => return None,
    })
}

/// Units a header may name that the reader does not convert: km (a
/// chainage in km, usually written to the metre, cannot place the
/// millimetre samples of a profile), other lengths, and units that are not
/// lengths. Refused, naming the unit.
const REFUSED_UNITS: &[&str] = &[
    "km",
    "kilometre",
    "kilometres",
    "kilometer",
    "kilometers",
    "yd",
    "yard",
    "yards",
    "mi",
    "mile",
    "miles",
    "chain",
    "chains",
    "furlong",
    "furlongs",
    "pm",
    "å",
    "angstrom",
    "ms",
    "kg",
    "kn",
    "hz",
    "deg",
    "°",
    "rad",
    "mrad",
    "%",
    "‰",
    "mv",
];

/// A word of a header name that is a unit (`x_in`, `x mm`, a units line),
/// converted or refused; words that are also ordinary names (`s`, `n`, `i`)
/// are units only in brackets ([`bracket_unit`]).
pub(super) fn unit_word(w: &str) -> Option<HeaderUnit> {
    if let Some(u) = length_unit(w) {
        return Some(HeaderUnit::Known(u));
    }
    REFUSED_UNITS
        .contains(&w)
        .then(|| HeaderUnit::Unsupported(w.to_string()))
}

/// What a bracket holds (lowercase, trimmed): `(in)`, `[mm]`, `(%)`. A unit
/// word as for [`unit_word`]; in square brackets, which hold units only
/// (`x [yd]`, DIN 1313), any single word is a unit, refused if unknown; a
/// round bracket may also qualify a name (`r (left)`), so only a single
/// symbol is refused there (`(°)`, `(%)`).
pub(super) fn bracket_unit(inside: &str, square: bool) -> Option<HeaderUnit> {
    if let Some(u) = unit_word(inside) {
        return Some(u);
    }
    let one_word = !inside.is_empty() && !inside.contains(char::is_whitespace);
    let symbol = inside.chars().count() == 1 && !inside.contains(char::is_alphanumeric);
    (one_word && (square || symbol)).then(|| HeaderUnit::Unsupported(inside.to_string()))
}

pub(super) struct UnitsAndSign {
    pub(super) x_unit: LengthUnit,
    pub(super) x_unit_source: Source,
    pub(super) r_unit: LengthUnit,
    pub(super) r_unit_source: Source,
    pub(super) sign: SignConvention,
    pub(super) sign_source: Source,
    pub(super) sign_reason: String,
}

pub(super) fn units_and_sign(
    header: Option<&Header>,
    infos: &[NameInfo],
    x: &ColumnChoice,
    r: &ColumnChoice,
    opts: &CsvOptions,
    warnings: &mut Vec<ReadWarning>,
) -> Result<UnitsAndSign, CsvError> {
    let unit = |c: &ColumnChoice,
                given: Option<LengthUnit>,
                option: &'static str,
                warnings: &mut Vec<ReadWarning>|
     -> Result<(LengthUnit, Source), CsvError> {
        let written = infos.get(c.index - 1).and_then(|i| i.unit.clone());
        match (given, written) {
            (Some(u), Some(HeaderUnit::Known(h))) => {
                if u != h {
                    warnings.push(ReadWarning {
                        code: WarningCode::OptionOverridesHeader,
                        message: format!(
                            "{option} {u} (option) overrides the header's {h} for {}",
                            col_label(&c.index, &c.name)
                        ),
                    });
                }
                Ok((u, Source::Option))
            }
            (Some(u), _) => Ok((u, Source::Option)),
            (None, Some(HeaderUnit::Known(h))) => Ok((h, Source::Header)),
            (None, Some(HeaderUnit::Unsupported(unit))) => Err(CsvError::UnsupportedUnit {
                line: header.map_or(0, |h| h.line),
                column: c.index,
                name: c.name.clone(),
                unit,
                option,
            }),
            (None, None) => Ok((LengthUnit::Millimetres, Source::Default)),
        }
    };
    let (x_unit, x_unit_source) = unit(x, opts.x_unit, "x_unit", warnings)?;
    let (r_unit, r_unit_source) = unit(r, opts.r_unit, "r_unit", warnings)?;
    let info = infos.get(r.index - 1);
    let from_header = info.and_then(|i| {
        has_word(i, DIP_WORDS)
            .map(|w| (SignConvention::DipPositive, w))
            .or_else(|| has_word(i, UP_WORDS).map(|w| (SignConvention::HeightUp, w)))
    });
    let r_name = r.name.clone().unwrap_or_default();
    let (sign, sign_source, sign_reason) = match (opts.sign, from_header) {
        (Some(s), h) => {
            if let Some((hs, w)) = h
                && hs != s
            {
                warnings.push(ReadWarning {
                    code: WarningCode::OptionOverridesHeader,
                    message: format!(
                        "sign {} (option) overrides the header's \"{r_name}\" ({w}: {})",
                        s.label(),
                        hs.label()
                    ),
                });
            }
            (s, Source::Option, "option".to_string())
        }
        (None, Some((s, w))) => (s, Source::Header, format!("header \"{r_name}\": {w}")),
        (None, None) => (
            SignConvention::DipPositive,
            Source::Default,
            "default".to_string(),
        ),
    };
    Ok(UnitsAndSign {
        x_unit,
        x_unit_source,
        r_unit,
        r_unit_source,
        sign,
        sign_source,
        sign_reason,
    })
}

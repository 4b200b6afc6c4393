//! How to read a table: the options a caller gives ([`CsvOptions`]) and
//! the choices they name (delimiter, decimal mark, sign, a column).

use super::units::LengthUnit;
use serde::{Deserialize, Serialize};

/// Sign convention of the r column.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SignConvention {
    /// r positive = dip (the paper's and the core's convention; default).
    #[default]
    DipPositive,
    /// Surface height, positive up (a dip is negative): negated on reading.
    HeightUp,
}

impl SignConvention {
    /// `dip positive` or `height up, negated`.
    pub fn label(self) -> &'static str {
        match self {
            SignConvention::DipPositive => "dip positive",
            SignConvention::HeightUp => "height up, negated",
        }
    }
}

/// The field delimiter of a table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Delimiter {
    /// `,` (numbers then use decimal points).
    Comma,
    /// `;` (a European spreadsheet's export).
    Semicolon,
    /// A tab.
    Tab,
    /// Spaces or tabs; a run counts once.
    Whitespace,
}

impl Delimiter {
    /// `comma`, `semicolon`, `tab`, `whitespace`.
    pub fn label(self) -> &'static str {
        match self {
            Delimiter::Comma => "comma",
            Delimiter::Semicolon => "semicolon",
            Delimiter::Tab => "tab",
            Delimiter::Whitespace => "whitespace",
        }
    }
}

/// The decimal mark of the numbers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DecimalMark {
    /// `0.25`.
    Point,
    /// `0,25`.
    Comma,
}

impl DecimalMark {
    /// `point` or `comma`.
    pub fn label(self) -> &'static str {
        match self {
            DecimalMark::Point => "point",
            DecimalMark::Comma => "comma",
        }
    }
}

/// A column: its 1-based number, or a header name (case-insensitive, the
/// exact name, the name without its unit, or a unique prefix). In JSON a
/// number (`2`) or a string (`"height_mm"`).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum ColumnRef {
    /// 1-based column number.
    Index(usize),
    /// A header name.
    Name(String),
}

impl std::str::FromStr for ColumnRef {
    type Err = std::convert::Infallible;
    /// All digits → [`ColumnRef::Index`], else [`ColumnRef::Name`].
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let t = s.trim();
        Ok(match t.parse::<usize>() {
            Ok(i) if t.bytes().all(|b| b.is_ascii_digit()) => ColumnRef::Index(i),
            _ => ColumnRef::Name(t.to_string()),
        })
    }
}

/// How to read a profile table; every field is optional and detected (or
/// defaulted) when absent. Unknown fields are refused.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CsvOptions {
    /// Unit of the x column [default: the header's, else mm].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub x_unit: Option<LengthUnit>,
    /// Unit of the r column [default: the header's, else mm].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub r_unit: Option<LengthUnit>,
    /// Sign of the r column [default: from the header's words, else dip positive].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sign: Option<SignConvention>,
    /// The x column [default: from the header names, or column 1 of two].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub x_column: Option<ColumnRef>,
    /// The r column [default: from the header names, or column 2 of two].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub r_column: Option<ColumnRef>,
    /// The field delimiter [default: detected].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub delimiter: Option<Delimiter>,
    /// The decimal mark [default: detected].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub decimal: Option<DecimalMark>,
}

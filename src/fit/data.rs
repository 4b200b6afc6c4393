//! The fit data: the problem as given ([`FitProblem`]), its validation and
//! its normalisation.
//!
//! Internally every method works on
//! * the normalised Laplace variable s̃ = s/ω_ref = i ω/ω_ref, with
//!   ω_ref = 2π·f_max of the lines used (so |s̃| ≤ 1), and
//! * the normalised receptance h̃ = α/α_ref, α_ref = the largest |α| of the
//!   data (usually the static compliance),
//!
//! so that poles, residues and polynomial coefficients are of order one
//! (STYLE.md: "avoid fitting on unnormalised frequencies").

use super::error::{FitError, same_length};
use super::stability::Margin;
use crate::C64;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// The data to fit: receptances of several sections on shared frequency
/// lines.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FitProblem {
    /// Frequency lines, Hz: finite, strictly increasing, ≥ 0; only the first
    /// may be 0 Hz (the static line, fitted as |α(0)| with phase 0).
    pub freqs_hz: Vec<f64>,
    /// α_j(f_k), m/N, one vector per section (`responses[j][k]`). In JSON each
    /// value is `[re, im]`.
    #[serde(with = "c64_nested")]
    pub responses: Vec<Vec<C64>>,
    /// Optional amplitude weights `weights[j][k]` ≥ 0 multiplying the residual
    /// α − G (so Eq. 2's wt(k) = weight²). `None`: relative weights 1/|α|.
    #[serde(default)]
    pub weights: Option<Vec<Vec<f64>>>,
}

/// Floor on |α| used to form relative weights 1/|α|, relative to α_ref
/// (protects against an exact zero in the data).
const REL_WEIGHT_FLOOR: f64 = 1e-12;

/// Default stability margin as a fraction of the lowest positive line:
/// reflected poles decay at least this fast (see
/// [`FitOptions::min_decay_rad_s`](super::FitOptions::min_decay_rad_s)).
pub(crate) const DEFAULT_MIN_DECAY_FRACTION: f64 = 0.1;

/// Static-value handling for one section.
#[derive(Debug, Clone)]
pub(crate) struct DcLine {
    /// Target of the fit at 0 Hz, normalised: ±|α(0)|/α_ref (phase forced to 0,
    /// or to 180° if Re α(0) < 0).
    pub target: f64,
    /// Phase of the data at 0 Hz relative to the target's (0° or 180°),
    /// degrees (non-zero with hysteretic damping).
    pub data_phase_deg: f64,
}

/// Validated, normalised data of all sections.
#[derive(Debug, Clone)]
pub(crate) struct Prepared {
    /// Reference angular frequency ω_ref (rad/s).
    pub omega_ref: f64,
    /// Reference receptance α_ref (m/N).
    pub alpha_ref: f64,
    /// Frequencies of the lines used, Hz.
    pub freqs_hz: Vec<f64>,
    /// s̃_k = i ω_k / ω_ref.
    pub s: Vec<C64>,
    /// Normalised data per section; the 0 Hz value is replaced by its
    /// magnitude (phase 0) when present.
    pub h: Vec<Vec<C64>>,
    /// Original physical data of the lines used (m/N), for the report.
    pub h_phys: Vec<Vec<C64>>,
    /// Amplitude weights per section and line (residual multiplier).
    pub w: Vec<Vec<f64>>,
    /// Per section: the static line (index 0) if the data has a 0 Hz line.
    pub dc: Vec<Option<DcLine>>,
    /// Smallest decay −Re p̃ of reflected poles (normalised).
    pub margin: Margin,
}

impl Prepared {
    /// Number of frequency lines.
    pub fn lines(&self) -> usize {
        self.s.len()
    }
    /// Number of sections.
    pub fn sections(&self) -> usize {
        self.h.len()
    }
    /// Whether line 0 is the 0 Hz (static) line.
    pub fn has_dc(&self) -> bool {
        self.freqs_hz.first() == Some(&0.0)
    }
    /// Largest order n the data can determine: the σ/Levy systems need
    /// 2n + 1 (+1 with a direct term) real equations, each non-static line
    /// gives 2 and the static line 1.
    pub fn max_order(&self, direct: bool) -> usize {
        let eqs = 2 * self.lines() - usize::from(self.has_dc());
        eqs.saturating_sub(1 + usize::from(direct)) / 2
    }
    /// Checks a requested order against [`Prepared::max_order`].
    pub fn check_order(&self, order: usize, direct: bool) -> Result<(), FitError> {
        let max = self.max_order(direct);
        if order == 0 {
            return Err(FitError::InvalidOption {
                field: "order",
                reason: "must be at least 1".into(),
            });
        }
        if order > max {
            return Err(FitError::OrderTooHigh {
                order,
                max,
                lines: self.lines(),
            });
        }
        Ok(())
    }
}

/// Validates the problem and builds the normalised data. `band_hz` keeps
/// only the lines with f_lo ≤ f ≤ f_hi.
pub(crate) fn prepare(
    p: &FitProblem,
    band_hz: Option<[f64; 2]>,
    min_decay_rad_s: Option<f64>,
) -> Result<Prepared, FitError> {
    if let Some(v) = min_decay_rad_s
        && !(v.is_finite() && v >= 0.0)
    {
        return Err(FitError::InvalidOption {
            field: "min_decay_rad_s",
            reason: format!("must be finite and >= 0, got {v}"),
        });
    }
    let nf = p.freqs_hz.len();
    if nf == 0 {
        return Err(FitError::Empty { field: "freqs_hz" });
    }
    if p.responses.is_empty() {
        return Err(FitError::Empty { field: "responses" });
    }
    for (i, &f) in p.freqs_hz.iter().enumerate() {
        if !f.is_finite() {
            return Err(FitError::NonFinite {
                field: "freqs_hz",
                section: 0,
                index: i,
            });
        }
        if f < 0.0 || (f == 0.0 && i > 0) {
            return Err(FitError::NonPositiveFrequency { index: i, value: f });
        }
        if i > 0 && f <= p.freqs_hz[i - 1] {
            return Err(FitError::UnsortedFrequency {
                index: i,
                previous: p.freqs_hz[i - 1],
                value: f,
            });
        }
    }
    for (j, r) in p.responses.iter().enumerate() {
        same_length("responses", j, nf, r.len())?;
        if let Some(k) = r
            .iter()
            .position(|z| !(z.re.is_finite() && z.im.is_finite()))
        {
            return Err(FitError::NonFinite {
                field: "responses",
                section: j,
                index: k,
            });
        }
    }
    if let Some(ws) = &p.weights {
        same_length("weights", 0, p.responses.len(), ws.len())?;
        for (j, w) in ws.iter().enumerate() {
            same_length("weights", j, nf, w.len())?;
            if let Some(k) = w.iter().position(|v| !v.is_finite() || *v < 0.0) {
                return Err(FitError::InvalidWeight {
                    section: j,
                    index: k,
                    value: w[k],
                });
            }
        }
    }
    // Band selection.
    let keep: Vec<usize> = match band_hz {
        None => (0..nf).collect(),
        Some([lo, hi]) => {
            if !(lo.is_finite() && hi.is_finite() && lo >= 0.0 && lo < hi) {
                return Err(FitError::InvalidOption {
                    field: "band_hz",
                    reason: format!("need finite 0 <= f_lo < f_hi, got [{lo}, {hi}]"),
                });
            }
            let k: Vec<usize> = (0..nf)
                .filter(|&i| p.freqs_hz[i] >= lo && p.freqs_hz[i] <= hi)
                .collect();
            if k.is_empty() {
                return Err(FitError::EmptyBand {
                    f_lo_hz: lo,
                    f_hi_hz: hi,
                });
            }
            k
        }
    };
    let freqs_hz: Vec<f64> = keep.iter().map(|&i| p.freqs_hz[i]).collect();
    let f_max = freqs_hz.last().cloned().unwrap_or(0.0);
    if f_max <= 0.0 {
        return Err(FitError::OrderTooHigh {
            order: 1,
            max: 0,
            lines: freqs_hz.len(),
        });
    }
    let omega_ref = 2.0 * PI * f_max;
    let h_phys: Vec<Vec<C64>> = p
        .responses
        .iter()
        .map(|r| keep.iter().map(|&i| r[i]).collect())
        .collect();
    let alpha_ref = h_phys
        .iter()
        .flat_map(|r| r.iter().map(|z| z.norm()))
        .fold(0.0, f64::max);
    if !(alpha_ref > 0.0 && alpha_ref.is_finite()) {
        return Err(FitError::InvalidOption {
            field: "responses",
            reason: "all responses are zero".into(),
        });
    }
    let s: Vec<C64> = freqs_hz
        .iter()
        .map(|&f| C64::new(0.0, 2.0 * PI * f / omega_ref))
        .collect();
    let has_dc = freqs_hz[0] == 0.0;
    let mut h = Vec::with_capacity(h_phys.len());
    let mut dc = Vec::with_capacity(h_phys.len());
    for r in &h_phys {
        let mut hn: Vec<C64> = r.iter().map(|z| z / alpha_ref).collect();
        if has_dc {
            // The nearest real value of the same magnitude: phase 0 (or 180°
            // for a negative static value, which no receptance has but
            // synthetic data may).
            let z = hn[0];
            let target = if z.re < 0.0 { -z.norm() } else { z.norm() };
            let data_phase_deg = if z.re < 0.0 {
                (z / C64::new(-1.0, 0.0)).arg().to_degrees()
            } else {
                z.arg().to_degrees()
            };
            dc.push(Some(DcLine {
                target,
                data_phase_deg,
            }));
            hn[0] = C64::new(target, 0.0);
        } else {
            dc.push(None);
        }
        h.push(hn);
    }
    let w: Vec<Vec<f64>> = match &p.weights {
        Some(ws) => {
            let mut out = Vec::with_capacity(ws.len());
            for (j, wsec) in ws.iter().enumerate() {
                let v: Vec<f64> = keep.iter().map(|&i| wsec[i]).collect();
                if v.iter().all(|&x| x == 0.0) {
                    return Err(FitError::InvalidWeight {
                        section: j,
                        index: v.len(),
                        value: 0.0,
                    });
                }
                out.push(v);
            }
            out
        }
        None => h
            .iter()
            .map(|r| {
                r.iter()
                    .map(|z| 1.0 / z.norm().max(REL_WEIGHT_FLOOR))
                    .collect()
            })
            .collect(),
    };
    // Default margin: a tenth of the lowest positive line (rad/s).
    let lowest = s.iter().map(|z| z.im).find(|&w| w > 0.0).unwrap_or(0.0);
    // One margin for pairs and real poles (kept apart in [`Margin`] so a
    // method may tighten one of them).
    let m = match min_decay_rad_s {
        Some(v) => v / omega_ref,
        None => DEFAULT_MIN_DECAY_FRACTION * lowest,
    };
    let margin = Margin { pair: m, real: m };
    Ok(Prepared {
        margin,
        omega_ref,
        alpha_ref,
        freqs_hz,
        s,
        h,
        h_phys,
        w,
        dc,
    })
}

/// Serde adapter: `Vec<Vec<C64>>` as nested lists of `[re, im]`.
mod c64_nested {
    use crate::C64;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer>(v: &[Vec<C64>], s: S) -> Result<S::Ok, S::Error> {
        let pairs: Vec<Vec<[f64; 2]>> = v
            .iter()
            .map(|r| r.iter().map(|z| [z.re, z.im]).collect())
            .collect();
        pairs.serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<Vec<C64>>, D::Error> {
        let pairs: Vec<Vec<[f64; 2]>> = Vec::deserialize(d)?;
        Ok(pairs
            .into_iter()
            .map(|r| r.into_iter().map(|[a, b]| C64::new(a, b)).collect())
            .collect())
    }
}

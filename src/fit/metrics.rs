//! Fit-quality figures for the report: magnitude error in dB and phase error
//! in degrees, per frequency band, and the static-value error.

use super::data::Prepared;
use crate::C64;
use serde::{Deserialize, Serialize};

/// The report bands, Hz: [lo, hi). The last band is closed at f_max.
/// They follow the track physics: below the track resonance, around the
/// track/sleeper resonances, around the pinned–pinned frequency, above it.
pub const REPORT_BANDS_HZ: [(f64, f64); 4] = [
    (0.0, 100.0),
    (100.0, 800.0),
    (800.0, 1500.0),
    (1500.0, f64::INFINITY),
];

/// Error statistics over the lines of one band.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ErrorStats {
    /// RMS of 20·log10(|G|/|α|), dB.
    pub mag_rms_db: f64,
    /// Largest |20·log10(|G|/|α|)|, dB.
    pub mag_max_db: f64,
    /// RMS of the phase error arg(G/α), degrees.
    pub phase_rms_deg: f64,
    /// Largest |arg(G/α)|, degrees.
    pub phase_max_deg: f64,
}

/// Errors in one report band.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BandErrors {
    /// Lower band edge, Hz (inclusive).
    pub f_lo_hz: f64,
    /// Upper band edge, Hz (exclusive; the last band ends at f_max inclusive).
    pub f_hi_hz: f64,
    /// Number of lines in the band (the 0 Hz line is never counted: it is
    /// reported in [`StaticFit`]; nor are lines where α = 0).
    pub lines: usize,
    /// Statistics, `None` when the band holds no line.
    pub stats: Option<ErrorStats>,
}

/// How the static (0 Hz) receptance was fitted.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StaticFit {
    /// The fitted target |α(0)| (m/N), phase forced to 0 (−|α(0)| if
    /// Re α(0) < 0, which no physical receptance has).
    pub target_m_per_n: f64,
    /// The model's G(0) (m/N), real.
    pub model_m_per_n: f64,
    /// 100·(G(0) − target)/|target|, percent.
    pub error_pct: f64,
    /// Phase of the data at 0 Hz, degrees. Non-zero with hysteretic damping:
    /// no real rational function can match it (the paper, Sect. 2.4, notes
    /// that the method forces the phase at 0 Hz to 0°).
    pub data_phase_deg: f64,
    /// True when the data's 0 Hz phase was not 0 and was replaced by 0.
    pub phase_forced_zero: bool,
}

/// Fit errors of one section.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SectionErrors {
    /// Weighted relative RMS error ‖w(α − G)‖/‖wα‖ over all lines used
    /// (the criterion of the order selection).
    pub rms_relative: f64,
    /// Errors in the bands of [`REPORT_BANDS_HZ`].
    pub bands: Vec<BandErrors>,
    /// Error over all non-static lines.
    pub overall: Option<ErrorStats>,
    /// Static-value fit, `None` if the data has no 0 Hz line.
    pub static_fit: Option<StaticFit>,
}

fn stats(pairs: &[(f64, f64)]) -> Option<ErrorStats> {
    if pairs.is_empty() {
        return None;
    }
    let n = pairs.len() as f64;
    let (mut sm, mut sp, mut mm, mut mp) = (0.0, 0.0, 0.0_f64, 0.0_f64);
    for &(m, p) in pairs {
        sm += m * m;
        sp += p * p;
        mm = mm.max(m.abs());
        mp = mp.max(p.abs());
    }
    Some(ErrorStats {
        mag_rms_db: (sm / n).sqrt(),
        mag_max_db: mm,
        phase_rms_deg: (sp / n).sqrt(),
        phase_max_deg: mp,
    })
}

/// Weighted relative RMS error of normalised model values `g` against the
/// normalised data of section j.
pub(crate) fn rms_relative(prep: &Prepared, j: usize, g: &[C64]) -> f64 {
    let (mut num, mut den) = (0.0, 0.0);
    for ((h, w), gk) in prep.h[j].iter().zip(&prep.w[j]).zip(g) {
        num += (w * (h - gk).norm()).powi(2);
        den += (w * h.norm()).powi(2);
    }
    if den > 0.0 { (num / den).sqrt() } else { 0.0 }
}

/// Largest magnitude error |20·log10(|G|/|α|)| (dB) of normalised model
/// values `g` over the non-static lines of section j at or above `from_hz`
/// (lines with α = 0 are skipped); 0 if no line qualifies.
pub(crate) fn max_mag_db(prep: &Prepared, j: usize, g: &[C64], from_hz: f64) -> f64 {
    let mut worst = 0.0_f64;
    for ((&f, h), gk) in prep.freqs_hz.iter().zip(&prep.h[j]).zip(g) {
        let hn = h.norm();
        if f == 0.0 || f < from_hz || hn == 0.0 {
            continue;
        }
        let d = (20.0 * (gk.norm() / hn).log10()).abs();
        // A NaN model value must not read as a perfect fit.
        worst = if d.is_nan() {
            f64::INFINITY
        } else {
            worst.max(d)
        };
    }
    worst
}

/// All figures of section j, from the model's physical values `g_phys`
/// (m/N) at the lines used.
pub(crate) fn section_errors(prep: &Prepared, j: usize, g_phys: &[C64]) -> SectionErrors {
    let g_norm: Vec<C64> = g_phys.iter().map(|g| g / prep.alpha_ref).collect();
    let mut per_line = Vec::with_capacity(g_phys.len());
    for (k, (&f, g)) in prep.freqs_hz.iter().zip(g_phys).enumerate() {
        if f == 0.0 {
            continue;
        }
        let h = prep.h_phys[j][k];
        if h.norm() == 0.0 {
            // No relative error is defined against a zero.
            continue;
        }
        let ratio = g / h;
        let mag_db = 20.0 * ratio.norm().log10();
        let ph = ratio.arg().to_degrees();
        per_line.push((f, mag_db, ph));
    }
    let f_max = prep.freqs_hz.last().cloned().unwrap_or(0.0);
    let bands = REPORT_BANDS_HZ
        .iter()
        .map(|&(lo, hi)| {
            let sel: Vec<(f64, f64)> = per_line
                .iter()
                .filter(|(f, _, _)| *f >= lo && (*f < hi || (hi.is_infinite() && *f <= f_max)))
                .map(|&(_, m, p)| (m, p))
                .collect();
            BandErrors {
                f_lo_hz: lo,
                f_hi_hz: if hi.is_infinite() { f_max.max(lo) } else { hi },
                lines: sel.len(),
                stats: stats(&sel),
            }
        })
        .collect();
    let all: Vec<(f64, f64)> = per_line.iter().map(|&(_, m, p)| (m, p)).collect();
    let static_fit = prep.dc[j].as_ref().map(|dc| {
        let target = dc.target * prep.alpha_ref;
        let model = g_phys[0].re;
        StaticFit {
            target_m_per_n: target,
            model_m_per_n: model,
            error_pct: 100.0 * (model - target) / target.abs().max(f64::MIN_POSITIVE),
            data_phase_deg: dc.data_phase_deg,
            phase_forced_zero: dc.data_phase_deg != 0.0,
        }
    });
    SectionErrors {
        rms_relative: rms_relative(prep, j, &g_norm),
        bands,
        overall: stats(&all),
        static_fit,
    }
}

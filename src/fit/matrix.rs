//! A fit of the receptance matrix between n wheel contacts
//! ([`crate::track::matrix`]): one pole set common to every entry and to
//! every section of the bay (the leading wheel's positions), residue
//! matrices varying along the bay. It is the paper's common-pole fit
//! generalised to several inputs and outputs: the entries α_ij (i ≤ j) of
//! every section are the responses of one vector fit
//! ([`super::vector_fit`]), so
//!
//! α_ij(s; x_p) ≈ Σ_k R_k,ij(x_p)/(s − p_k) (+ conjugates),
//!
//! with the same p_k for all (i, j, p). Properties:
//!
//! - **stable**: the vector fit reflects any pole into the left half-plane;
//! - **reciprocal**: only the upper triangle is fitted and mirrored, so
//!   G_ij = G_ji exactly;
//! - **exact statics**: the 0 Hz line of every entry is the static
//!   flexibility matrix of the static superposition
//!   ([`crate::track::matrix::static_flexibility`]) and the vector fit keeps
//!   a static line as an equality constraint, as for the point receptance.

use super::metrics::REPORT_BANDS_HZ;
use super::{
    BayModel, FitError, FitOptions, FitProblem, FitReport, OrderSelection, PoleResidueModel, fit,
};
use crate::C64;
use crate::track::matrix::{MatrixProblem, periodic_matrix, static_flexibility};
use crate::track::{Track, TrackError};
use std::f64::consts::PI;

/// Errors of the matrix fit.
#[derive(Debug, thiserror::Error)]
pub enum MatrixFitError {
    /// From the receptance.
    #[error(transparent)]
    Track(#[from] TrackError),
    /// From the fit.
    #[error(transparent)]
    Fit(#[from] FitError),
}

/// Supports each side of the static superposition (the static deflection's
/// tail beyond 80 bays is below 1e-12 of its peak on the standard tracks).
const STATIC_SUPPORTS: usize = 80;

/// The fitted matrix: the common-pole model whose section q = p·m + e holds
/// entry e (the e-th pair (i ≤ j) of [`MatrixFit::entries`]) at position p.
#[derive(Debug, Clone)]
pub struct MatrixFit {
    /// Offsets s_i of the contacts behind the leading one, m.
    pub offsets_m: Vec<f64>,
    /// Leading contact's positions of the sections, m.
    pub positions_m: Vec<f64>,
    /// The upper-triangle entries (i, j), i ≤ j, in section order.
    pub entries: Vec<(usize, usize)>,
    /// The common-pole model.
    pub model: PoleResidueModel,
    /// The fit's report (errors per section are per entry and position).
    pub report: FitReport,
}

/// The upper-triangle entries of an n × n matrix, row by row.
pub fn upper_entries(n: usize) -> Vec<(usize, usize)> {
    (0..n).flat_map(|i| (i..n).map(move |j| (i, j))).collect()
}

impl MatrixFit {
    /// The section index of entry (i, j) (either order) at position p.
    pub fn section(&self, p: usize, i: usize, j: usize) -> usize {
        let (a, b) = if i <= j { (i, j) } else { (j, i) };
        let e = self.entries.iter().position(|&q| q == (a, b)).unwrap_or(0);
        p * self.entries.len() + e
    }

    /// G_ij(iω) at position p, m/N.
    pub fn eval(&self, p: usize, i: usize, j: usize, omega: f64) -> Result<C64, FitError> {
        self.model.eval(self.section(p, i, j), omega)
    }

    /// G_ij(0) at position p, m/N.
    pub fn static_value(&self, p: usize, i: usize, j: usize) -> Result<f64, FitError> {
        self.model.static_value(self.section(p, i, j))
    }
}

/// The fit's data: the closed-form matrix of `problem` at its `freq_hz`
/// (each above 0 Hz) with a 0 Hz line of the static flexibility matrix
/// first, as a [`FitProblem`] whose responses are the upper-triangle
/// entries per position.
pub fn matrix_fit_problem(problem: &MatrixProblem) -> Result<FitProblem, MatrixFitError> {
    let m = periodic_matrix(problem)?;
    let entries = upper_entries(problem.offsets_m.len());
    let mut freqs = vec![0.0];
    freqs.extend(&problem.freq_hz);
    let mut responses = Vec::with_capacity(problem.positions_m.len() * entries.len());
    for (p, &x) in problem.positions_m.iter().enumerate() {
        let stat = static_flexibility(&problem.track, &problem.contacts_m(x), STATIC_SUPPORTS)?;
        for &(i, j) in &entries {
            let mut r = vec![C64::new(stat[(i, j)].re, 0.0)];
            r.extend(m.alpha[p].iter().map(|a| a[(i, j)]));
            responses.push(r);
        }
    }
    Ok(FitProblem {
        freqs_hz: freqs,
        responses,
        weights: None,
    })
}

/// Fits the matrix of `problem` with `order` common poles (vector fitting,
/// default options otherwise).
pub fn fit_matrix(problem: &MatrixProblem, order: usize) -> Result<MatrixFit, MatrixFitError> {
    let data = matrix_fit_problem(problem)?;
    let options = FitOptions {
        order: OrderSelection::Fixed { order },
        ..FitOptions::default()
    };
    let report = fit(&data, &options)?;
    let model = match &report.model {
        BayModel::SharedPoles(m) => m.clone(),
        BayModel::PerSection(_) => {
            return Err(FitError::InvalidOption {
                field: "method",
                reason: "the matrix fit needs common poles (vector fitting)".into(),
            }
            .into());
        }
    };
    Ok(MatrixFit {
        offsets_m: problem.offsets_m.clone(),
        positions_m: problem.positions_m.clone(),
        entries: upper_entries(problem.offsets_m.len()),
        model,
        report,
    })
}

/// The fit's error of one entry over every section, against the closed
/// form at `freq_hz`: the largest magnitude error |20 log10(|G|/|α|)| (dB)
/// and phase error |arg(G/α)| (degrees) in each band of
/// [`REPORT_BANDS_HZ`] (`None` where the band has no line).
#[derive(Debug, Clone, PartialEq)]
pub struct EntryErrors {
    /// The entry (i, j).
    pub entry: (usize, usize),
    /// Per band of [`REPORT_BANDS_HZ`].
    pub bands: Vec<BandError>,
    /// Largest relative static error |G(0)/F − 1|.
    pub static_error: f64,
}

/// One band's largest errors of an entry.
#[derive(Debug, Clone, PartialEq)]
pub struct BandError {
    /// The band, Hz (lo ≤ f < hi).
    pub band_hz: (f64, f64),
    /// Largest magnitude error (dB) and phase error (degrees); `None`
    /// where the band has no line.
    pub worst: Option<(f64, f64)>,
}

/// [`EntryErrors`] of every entry of `fit` against the closed form of
/// `problem` (the same track, offsets and positions; any frequencies).
pub fn entry_errors(
    fit: &MatrixFit,
    problem: &MatrixProblem,
) -> Result<Vec<EntryErrors>, MatrixFitError> {
    let exact = periodic_matrix(problem)?;
    let mut out = Vec::new();
    for &(i, j) in &fit.entries {
        let mut bands = Vec::new();
        for &(lo, hi) in REPORT_BANDS_HZ.iter() {
            let mut worst: Option<(f64, f64)> = None;
            for p in 0..problem.positions_m.len() {
                for (k, &f) in problem.freq_hz.iter().enumerate() {
                    if f < lo || f >= hi {
                        continue;
                    }
                    let g = fit.eval(p, i, j, 2.0 * PI * f)?;
                    let a = exact.alpha[p][k][(i, j)];
                    let db = (20.0 * (g.norm() / a.norm()).log10()).abs();
                    let ph = (g / a).arg().abs().to_degrees();
                    let w = worst.get_or_insert((0.0, 0.0));
                    w.0 = w.0.max(db);
                    w.1 = w.1.max(ph);
                }
            }
            bands.push(BandError {
                band_hz: (lo, hi),
                worst,
            });
        }
        let mut static_error = 0.0f64;
        for (p, &x) in problem.positions_m.iter().enumerate() {
            let stat = static_flexibility(&problem.track, &problem.contacts_m(x), STATIC_SUPPORTS)?;
            let g0 = fit.static_value(p, i, j)?;
            static_error = static_error.max((g0 / stat[(i, j)].re - 1.0).abs());
        }
        out.push(EntryErrors {
            entry: (i, j),
            bands,
            static_error,
        });
    }
    Ok(out)
}

/// A matrix problem for the fit: `sections` positions of the leading
/// contact over one bay from x₀ (the pair's matrix has no mirror symmetry
/// in the bay), lines log-spaced 5–2500 Hz.
pub fn bay_problem(
    track: &Track,
    offsets_m: &[f64],
    x0_m: f64,
    sections: usize,
    lines: usize,
) -> MatrixProblem {
    let l = track.sleeper_spacing_m;
    MatrixProblem {
        track: track.clone(),
        offsets_m: offsets_m.to_vec(),
        positions_m: (0..sections)
            .map(|p| x0_m + l * p as f64 / sections as f64)
            .collect(),
        freq_hz: crate::track::receptance::logspace(5.0, 2500.0, lines),
    }
}

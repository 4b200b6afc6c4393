//! Periodic interpolation of per-section coefficient vectors along a sleeper
//! bay, with O(1) evaluation.
//!
//! Input: coefficient vectors v_j (all of one length m) at section positions
//! x_j in the half bay [0, L/2], measured from a sleeper. **By the symmetry of
//! the bay about midspan, α(x) = α(L − x)** (the receptance at x equals the
//! receptance at the mirror point L − x), so the data is mirrored: the full
//! bay's nodes are the x_j plus L − x_j for every 0 < x_j < L/2 (a section at
//! 0 or L/2 is its own mirror). The coefficients are then periodic with
//! period L: v(x + L) = v(x).
//!
//! Between nodes the vector is interpolated componentwise
//! ([`Interpolation`]): linearly (the paper's choice, Sect. 2.2) or by a
//! periodic cubic spline (C², exact on cubics, error O(h⁴) against O(h²)).
//!
//! Evaluation is O(m) per call with no search: each segment's polynomial
//! coefficients are precomputed, and the segment holding a position is found
//! by arithmetic on a uniform table of cells no wider than the shortest
//! segment (so a cell holds at most one node, and one comparison finishes
//! the lookup).

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use super::SimError;

/// How coefficients are interpolated between sections along the bay.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Interpolation {
    /// Piecewise linear between the two nearest sections (paper, Sect. 2.2).
    /// Continuous; its slope jumps at every section.
    Linear,
    /// Periodic cubic spline through the (mirrored) sections: continuous
    /// with two continuous derivatives, periodic with the bay.
    CubicSpline,
}

/// Why a bay interpolation cannot be built.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum BayError {
    /// A section lies outside [0, L/2].
    OutsideHalfBay { index: usize, x_m: f64 },
    /// Sections not strictly increasing (or too close to tell apart).
    Unsorted {
        index: usize,
        x_m: f64,
        previous_m: f64,
    },
    /// A coefficient vector has the wrong length or a non-finite entry.
    BadValues { index: usize },
    /// No sections.
    Empty,
}

impl BayError {
    /// The run's error: unsorted sections and bad values mean the same for
    /// every model; a section outside the half bay and an empty model are
    /// the caller's to name (`outside` gets the index and position, m).
    pub(crate) fn into_sim(
        self,
        outside: impl FnOnce(usize, f64) -> SimError,
        empty: impl FnOnce() -> SimError,
    ) -> SimError {
        match self {
            BayError::OutsideHalfBay { index, x_m } => outside(index, x_m),
            BayError::Unsorted {
                index,
                x_m,
                previous_m,
            } => SimError::UnsortedSections {
                index,
                x_m,
                previous_m,
            },
            BayError::BadValues { index } => SimError::NonFiniteFit { section: index },
            BayError::Empty => empty(),
        }
    }
}

/// Relative tolerance on section positions (fraction of L, 0.6 µm on a 0.6 m
/// bay): sections closer than this to 0 or L/2 count as lying on them, and
/// sections closer than this to each other are duplicates (an error). Every
/// segment of the mirrored bay is then at least this long, which bounds the
/// lookup table to 1/POS_TOL cells.
const POS_TOL: f64 = 1e-6;
/// Most lookup cells (a safeguard; POS_TOL already bounds the count).
const MAX_CELLS: usize = 1 << 21;

/// Periodic piecewise-polynomial interpolant of an m-vector along a bay.
#[derive(Debug, Clone, PartialEq)]
pub struct BayInterpolator {
    bay_m: f64,
    width: usize,
    /// Node positions relative to the first node, v_s ∈ [0, L), increasing;
    /// `offsets[N]` = L closes the period.
    offsets: Vec<f64>,
    /// Position of the first node within the bay, m.
    origin_m: f64,
    /// Per segment s: 4 blocks of `width` coefficients (powers 0..3 of the
    /// distance from the segment start, m).
    coef: Vec<f64>,
    /// Segment containing the start of each lookup cell.
    cell_segment: Vec<u32>,
    /// Cells per metre.
    cells_per_m: f64,
}

/// The common length of the coefficient vectors, one per position, all
/// finite.
fn value_width(positions_m: &[f64], values: &[Vec<f64>]) -> Result<usize, BayError> {
    if positions_m.is_empty() || values.len() != positions_m.len() {
        return Err(BayError::Empty);
    }
    let width = values[0].len();
    for (j, v) in values.iter().enumerate() {
        if v.len() != width || !v.iter().all(|c| c.is_finite()) {
            return Err(BayError::BadValues { index: j });
        }
    }
    Ok(width)
}

impl BayInterpolator {
    /// Builds the interpolant. `sections_m[j]` ∈ [0, L/2], strictly
    /// increasing; `values[j]` is the coefficient vector there (all of the
    /// same length).
    pub(crate) fn new(
        bay_m: f64,
        sections_m: &[f64],
        values: &[Vec<f64>],
        interpolation: Interpolation,
    ) -> Result<Self, BayError> {
        let width = value_width(sections_m, values)?;
        let half = 0.5 * bay_m;
        let tol = POS_TOL * bay_m;
        for (j, &x) in sections_m.iter().enumerate() {
            if !(x >= -tol && x <= half + tol) {
                return Err(BayError::OutsideHalfBay { index: j, x_m: x });
            }
            if j > 0 && (x <= sections_m[j - 1] + tol || x.is_nan()) {
                return Err(BayError::Unsorted {
                    index: j,
                    x_m: x,
                    previous_m: sections_m[j - 1],
                });
            }
        }
        // Full-bay nodes: the sections, then the mirrors of the interior ones
        // in decreasing order of x (increasing L − x).
        let mut nodes: Vec<(f64, &[f64])> = sections_m
            .iter()
            .zip(values)
            .map(|(&x, v)| (x.clamp(0.0, half), v.as_slice()))
            .collect();
        for (&x, v) in sections_m.iter().zip(values).rev() {
            if x > tol && x < half - tol {
                // Mirror point L − x (α(x) = α(L − x)).
                nodes.push((bay_m - x, v.as_slice()));
            }
        }
        Ok(Self::from_nodes(bay_m, &nodes, width, interpolation))
    }

    /// The interpolant through full-period nodes (x, v), x increasing over
    /// less than one period `bay_m`, with no mirroring: the coefficients of
    /// a quantity without the bay's mirror symmetry (the receptance matrix
    /// of several contacts), or, with `bay_m` two bays, one that changes
    /// sign from one bay to the next.
    pub(crate) fn periodic(
        bay_m: f64,
        positions_m: &[f64],
        values: &[Vec<f64>],
        interpolation: Interpolation,
    ) -> Result<Self, BayError> {
        let width = value_width(positions_m, values)?;
        let tol = POS_TOL * bay_m;
        let first = positions_m[0];
        for (j, &x) in positions_m.iter().enumerate() {
            let prev = if j > 0 {
                positions_m[j - 1]
            } else {
                first - 1.0
            };
            if !(x.is_finite() && x > prev + tol && x < first + bay_m - tol) {
                return Err(BayError::Unsorted {
                    index: j,
                    x_m: x,
                    previous_m: prev,
                });
            }
        }
        let nodes: Vec<(f64, &[f64])> = positions_m
            .iter()
            .zip(values)
            .map(|(&x, v)| (x, v.as_slice()))
            .collect();
        Ok(Self::from_nodes(bay_m, &nodes, width, interpolation))
    }

    fn from_nodes(
        bay_m: f64,
        nodes: &[(f64, &[f64])],
        width: usize,
        interpolation: Interpolation,
    ) -> Self {
        let n = nodes.len();
        let origin_m = nodes[0].0;
        let mut offsets: Vec<f64> = nodes.iter().map(|(x, _)| x - origin_m).collect();
        offsets.push(bay_m);
        let h: Vec<f64> = (0..n).map(|s| offsets[s + 1] - offsets[s]).collect();
        // Second derivatives at the nodes (spline) or none (linear).
        let second: Option<DMatrix<f64>> = match interpolation {
            Interpolation::CubicSpline if n >= 2 => Some(periodic_second_derivatives(
                &h,
                &nodes.iter().map(|(_, v)| *v).collect::<Vec<_>>(),
                width,
            )),
            _ => None,
        };
        let mut coef = vec![0.0; 4 * width * n];
        for s in 0..n {
            let (y0, y1) = (nodes[s].1, nodes[(s + 1) % n].1);
            let hs = h[s];
            let base = 4 * width * s;
            for k in 0..width {
                let slope = if n >= 2 { (y1[k] - y0[k]) / hs } else { 0.0 };
                coef[base + k] = y0[k];
                match &second {
                    Some(m2) => {
                        let (m0, m1) = (m2[(s, k)], m2[((s + 1) % n, k)]);
                        coef[base + width + k] = slope - hs * (2.0 * m0 + m1) / 6.0;
                        coef[base + 2 * width + k] = 0.5 * m0;
                        coef[base + 3 * width + k] = (m1 - m0) / (6.0 * hs);
                    }
                    None => coef[base + width + k] = slope,
                }
            }
        }
        // Lookup cells no wider than the shortest segment.
        let h_min = h.iter().cloned().fold(f64::INFINITY, f64::min);
        let cells = ((bay_m / h_min).ceil() as usize).clamp(1, MAX_CELLS);
        let cells_per_m = cells as f64 / bay_m;
        let mut cell_segment = Vec::with_capacity(cells);
        let mut s = 0usize;
        for c in 0..cells {
            let v = c as f64 / cells_per_m;
            while s + 1 < n && offsets[s + 1] <= v {
                s += 1;
            }
            cell_segment.push(s as u32);
        }
        Self {
            bay_m,
            width,
            offsets,
            origin_m,
            coef,
            cell_segment,
            cells_per_m,
        }
    }

    /// Length m of the interpolated vectors.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Bay length L, m.
    pub fn bay_m(&self) -> f64 {
        self.bay_m
    }

    /// Full-bay node positions in [0, L), m (sections and their mirrors).
    pub fn nodes_m(&self) -> Vec<f64> {
        self.offsets[..self.offsets.len() - 1]
            .iter()
            .map(|v| (v + self.origin_m).rem_euclid(self.bay_m))
            .collect()
    }

    /// The interpolated vector at track position `x_m` (any real x; the
    /// pattern repeats every L, sleepers at x = kL) into `out` (length
    /// [`width`](Self::width)). O(width), no allocation, no search.
    #[inline]
    pub fn eval_into(&self, x_m: f64, out: &mut [f64]) {
        let mut v = (x_m - self.origin_m).rem_euclid(self.bay_m);
        if v >= self.bay_m || v.is_nan() {
            v = 0.0; // rem_euclid may round up to L
        }
        let cells = self.cell_segment.len();
        let cell = ((v * self.cells_per_m) as usize).min(cells - 1);
        let mut s = self.cell_segment[cell] as usize;
        if v >= self.offsets[s + 1] && s + 2 < self.offsets.len() {
            s += 1;
        }
        let t = v - self.offsets[s];
        let w = self.width;
        let c = &self.coef[4 * w * s..4 * w * (s + 1)];
        let (c0, rest) = c.split_at(w);
        let (c1, rest) = rest.split_at(w);
        let (c2, c3) = rest.split_at(w);
        for k in 0..w.min(out.len()) {
            out[k] = c0[k] + t * (c1[k] + t * (c2[k] + t * c3[k]));
        }
    }
}

/// Second derivatives M_i (rows: nodes, columns: components) of the periodic
/// cubic spline with segment lengths h (segment i from node i to node i+1,
/// the last closing the period):
/// h_{i−1} M_{i−1} + 2(h_{i−1} + h_i) M_i + h_i M_{i+1}
///   = 6 [(y_{i+1} − y_i)/h_i − (y_i − y_{i−1})/h_{i−1}], indices mod N.
fn periodic_second_derivatives(h: &[f64], y: &[&[f64]], width: usize) -> DMatrix<f64> {
    let n = h.len();
    let mut a = DMatrix::<f64>::zeros(n, n);
    let mut rhs = DMatrix::<f64>::zeros(n, width);
    for i in 0..n {
        let im = (i + n - 1) % n;
        let ip = (i + 1) % n;
        a[(i, im)] += h[im];
        a[(i, i)] += 2.0 * (h[im] + h[i]);
        a[(i, ip)] += h[i];
        for k in 0..width {
            rhs[(i, k)] = 6.0 * ((y[ip][k] - y[i][k]) / h[i] - (y[i][k] - y[im][k]) / h[im]);
        }
    }
    // The matrix is strictly diagonally dominant (for N ≥ 3; for N = 2 it is
    // [[2H, H], [H, 2H]]), hence non-singular.
    let lu = a.lu();
    let mut out = DMatrix::<f64>::zeros(n, width);
    for k in 0..width {
        let col = DVector::from_iterator(n, rhs.column(k).iter().cloned());
        if let Some(sol) = lu.solve(&col) {
            out.set_column(k, &sol);
        }
    }
    out
}

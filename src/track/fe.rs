//! Finite-element track: the rail as Timoshenko beam elements on the same
//! discrete supports (pad, half-sleeper mass, ballast) over `2·bays_each_side`
//! sleeper bays, free rail ends. It is the independent check of the analytic
//! receptance model and, moved along in time, the ground-truth reference of
//! the moving-wheel simulation.
//!
//! **Element.** Two nodes, DOFs (w, ψ) at each, with the interdependent
//! (exact static) Timoshenko interpolation (Friedman & Kosmatka 1993), φ =
//! 12 EI / (κGA h²), ξ = x/h:
//!
//! N_w = 1/(1+φ) · [2ξ³ − 3ξ² − φξ + 1 + φ,  h(ξ³ − (2 + φ/2)ξ² + (1 + φ/2)ξ),
//!                  −2ξ³ + 3ξ² + φξ,         h(ξ³ − (1 − φ/2)ξ² − (φ/2)ξ)],
//! N_ψ = 1/(1+φ) · [6(ξ² − ξ)/h,  3ξ² − (4 + φ)ξ + 1 + φ,  −6(ξ² − ξ)/h,  3ξ² − (2 − φ)ξ].
//!
//! Stiffness K_e = ∫ EI N_ψ'ᵀN_ψ' + κGA (N_w' − N_ψ)ᵀ(N_w' − N_ψ) dx (equal to the
//! closed form EI/(h³(1+φ))·[12, 6h, …], tested), consistent mass
//! M_e = ∫ ρA N_wᵀN_w + ρI N_ψᵀN_ψ dx, both by 4-point Gauss quadrature (exact
//! for these polynomials).
//!
//! **Damping.** The rail's complex modulus factor (1 + iη, 1 + iωβ or the
//! generalized Maxwell m(ω)) scales K_e (E and G alike, so φ is unchanged);
//! pads and ballast are k(1 + iη), k + iωc or k·m(ω), as in the analytic
//! model ([`super::spring_complex`]).

use super::banded::{Banded, BandedLu, Scalar};
use super::receptance::{Receptance, ReceptanceProblem, finite};
use super::{
    SupportOverrides, SupportScale, Track, TrackError, spring_complex_scaled, validate_frequencies,
    validate_positions,
};
use crate::C64;
use std::f64::consts::PI;

/// Mesh options of the FE track.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FeOptions {
    /// Sleeper bays on each side of the centre (the rail spans
    /// −bays·L … +bays·L).
    pub bays_each_side: usize,
    /// Beam elements per sleeper bay (more are added where extra nodes are
    /// needed).
    pub elements_per_bay: usize,
}

impl Default for FeOptions {
    /// 60 bays each side (78 m of rail for L = 0.65 m; the ends' reflections
    /// change the centre receptance by < 1e-4 below 3 kHz, measured against 160
    /// bays) and 24 elements per bay (25 mm for L = 0.6 m). These elements are
    /// shear-dominated (φ ≈ 500), so the receptance converges as h²: 24
    /// elements keep the error below ~3 % up to 3 kHz.
    fn default() -> Self {
        FeOptions {
            bays_each_side: 60,
            elements_per_bay: 24,
        }
    }
}

/// What an assembled matrix entry belongs to, so that the same mesh yields
/// the frequency-domain dynamic stiffness and the time-domain K, C, M.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Part {
    /// Rail bending + shear stiffness (scaled by the rail's damping factor).
    RailStiffness,
    /// Rail consistent mass.
    RailMass,
    /// Rail pad spring (N/m) between rail and sleeper.
    Pad,
    /// Ballast spring (N/m) between sleeper and ground.
    Ballast,
    /// Half-sleeper mass (kg).
    SleeperMass,
}

/// One Timoshenko beam element.
#[derive(Debug, Clone, Copy)]
pub struct Element {
    /// Left node index.
    pub node: usize,
    /// Length h (m).
    pub h: f64,
    /// Stiffness matrix for DOFs (w₁, ψ₁, w₂, ψ₂), undamped.
    pub k: [[f64; 4]; 4],
    /// Consistent mass matrix.
    pub m: [[f64; 4]; 4],
    /// φ = 12 EI / (κGA h²).
    pub phi: f64,
}

/// The meshed FE track.
#[derive(Debug, Clone)]
pub struct FeTrack {
    /// The track definition.
    pub track: Track,
    /// Node positions x (m), increasing.
    pub node_x: Vec<f64>,
    /// DOF index of each node's displacement w (its rotation ψ is the next).
    pub w_dof: Vec<usize>,
    /// (node index, sleeper DOF) of each support.
    pub sleepers: Vec<(usize, usize)>,
    /// The factors of each support (aligned with `sleepers`):
    /// [`SupportScale::NOMINAL`] except where a [`SupportOverrides`] says
    /// otherwise.
    pub support_scales: Vec<SupportScale>,
    /// The elements, left to right.
    pub elements: Vec<Element>,
    /// Number of DOFs.
    pub n_dof: usize,
    /// Half bandwidth of the assembled matrices.
    pub bandwidth: usize,
}

/// Shape functions (N_w, N_ψ) and their derivatives at ξ ∈ [0, 1] for an
/// element of length h and shear parameter φ.
pub fn shape(h: f64, phi: f64, xi: f64) -> ([f64; 4], [f64; 4], [f64; 4], [f64; 4]) {
    let c = 1.0 / (1.0 + phi);
    let (x, x2, x3) = (xi, xi * xi, xi * xi * xi);
    let nw = [
        c * (2.0 * x3 - 3.0 * x2 - phi * x + 1.0 + phi),
        c * h * (x3 - (2.0 + phi / 2.0) * x2 + (1.0 + phi / 2.0) * x),
        c * (-2.0 * x3 + 3.0 * x2 + phi * x),
        c * h * (x3 - (1.0 - phi / 2.0) * x2 - (phi / 2.0) * x),
    ];
    // d/dx = (1/h) d/dξ
    let dnw = [
        c * (6.0 * x2 - 6.0 * x - phi) / h,
        c * (3.0 * x2 - (4.0 + phi) * x + 1.0 + phi / 2.0),
        c * (-6.0 * x2 + 6.0 * x + phi) / h,
        c * (3.0 * x2 - (2.0 - phi) * x - phi / 2.0),
    ];
    let npsi = [
        c * 6.0 * (x2 - x) / h,
        c * (3.0 * x2 - (4.0 + phi) * x + 1.0 + phi),
        -c * 6.0 * (x2 - x) / h,
        c * (3.0 * x2 - (2.0 - phi) * x),
    ];
    let dnpsi = [
        c * 6.0 * (2.0 * x - 1.0) / (h * h),
        c * (6.0 * x - (4.0 + phi)) / h,
        -c * 6.0 * (2.0 * x - 1.0) / (h * h),
        c * (6.0 * x - (2.0 - phi)) / h,
    ];
    (nw, dnw, npsi, dnpsi)
}

/// 4-point Gauss–Legendre nodes and weights on [0, 1].
const GAUSS4: [(f64, f64); 4] = [
    (0.069_431_844_202_973_71, 0.173_927_422_568_726_93),
    (0.330_009_478_207_571_87, 0.326_072_577_431_273_07),
    (0.669_990_521_792_428_1, 0.326_072_577_431_273_07),
    (0.930_568_155_797_026_3, 0.173_927_422_568_726_93),
];

impl Element {
    /// Element matrices for length `h` (m) with EI (N·m²), κGA (N), ρA (kg/m),
    /// ρI (kg·m), by quadrature of the shape functions.
    pub fn new(node: usize, h: f64, ei: f64, kga: f64, rho_a: f64, rho_i: f64) -> Element {
        let phi = 12.0 * ei / (kga * h * h);
        let mut k = [[0.0; 4]; 4];
        let mut m = [[0.0; 4]; 4];
        for &(xi, wt) in &GAUSS4 {
            let (nw, dnw, npsi, dnpsi) = shape(h, phi, xi);
            let gam: [f64; 4] = std::array::from_fn(|a| dnw[a] - npsi[a]);
            for a in 0..4 {
                for b in 0..4 {
                    k[a][b] += wt * h * (ei * dnpsi[a] * dnpsi[b] + kga * gam[a] * gam[b]);
                    m[a][b] += wt * h * (rho_a * nw[a] * nw[b] + rho_i * npsi[a] * npsi[b]);
                }
            }
        }
        Element { node, h, k, m, phi }
    }
}

impl FeTrack {
    /// Meshes the track: the rail from −bays·L to +bays·L, sleepers at every
    /// nL, `elements_per_bay` equal elements per bay, plus nodes at every
    /// x in `extra_nodes_m` (reduced into the central bay [0, L)) so that
    /// loads and responses can sit exactly at them.
    pub fn new(
        track: &Track,
        options: FeOptions,
        extra_nodes_m: &[f64],
    ) -> Result<FeTrack, TrackError> {
        let l = track.sleeper_spacing_m;
        let reduced: Vec<f64> = extra_nodes_m.iter().map(|x| x.rem_euclid(l)).collect();
        FeTrack::around(track, &SupportOverrides::none(), options, &reduced)
    }

    /// Meshes the track around the positions `nodes_m` (on the track,
    /// sleepers at kL, at least one; with none, bay 0): from
    /// (k_min − bays)·L to (k_max + bays)·L, k_min and k_max the bays
    /// holding the first and last position, `elements_per_bay` equal
    /// elements per bay, and in bays k_min … k_max extra nodes at every
    /// position's offset in its bay. The sleeper at kL takes
    /// `supports.at(k)`. With positions in [0, L) and no overrides it is the
    /// mesh of [`FeTrack::new`].
    pub fn around(
        track: &Track,
        supports: &SupportOverrides,
        options: FeOptions,
        nodes_m: &[f64],
    ) -> Result<FeTrack, TrackError> {
        track.validate()?;
        validate_positions(if nodes_m.is_empty() { &[0.0] } else { nodes_m })?;
        super::at_least_two("fe.bays_each_side", options.bays_each_side)?;
        super::at_least_two("fe.elements_per_bay", options.elements_per_bay)?;
        let l = track.sleeper_spacing_m;
        let nb = options.bays_each_side as i64;
        let ne = options.elements_per_bay;
        let bay_of = |x: f64| (x / l).floor() as i64;
        let k_min = nodes_m.iter().map(|&x| bay_of(x)).min().unwrap_or(0);
        let k_max = nodes_m.iter().map(|&x| bay_of(x)).max().unwrap_or(0);
        let mut central: Vec<f64> = (0..ne).map(|i| l * i as f64 / ne as f64).collect();
        for &x in nodes_m {
            central.push(x.rem_euclid(l));
        }
        central.sort_by(f64::total_cmp);
        // Merge nodes closer than 1e-9 L, and drop one that equals L.
        let tol = 1e-9 * l;
        let mut merged: Vec<f64> = Vec::with_capacity(central.len());
        for x in central {
            if x > l - tol {
                continue;
            }
            if merged.last().is_none_or(|&p| x - p > tol) {
                merged.push(x);
            }
        }
        Ok(FeTrack::build(
            track,
            supports,
            (k_min - nb, k_max + nb),
            ne,
            (k_min, k_max, &merged),
        ))
    }

    /// Meshes the rail from `first_bay`·L to `last_bay`·L (a track for a
    /// wheel that moves along it), `elements_per_bay` equal elements per bay,
    /// sleepers at every kL.
    pub fn spanning(
        track: &Track,
        first_bay: i64,
        last_bay: i64,
        elements_per_bay: usize,
    ) -> Result<FeTrack, TrackError> {
        FeTrack::spanning_with(
            track,
            &SupportOverrides::none(),
            first_bay,
            last_bay,
            elements_per_bay,
        )
    }

    /// [`FeTrack::spanning`] with local supports: the sleeper at kL takes
    /// `supports.at(k)` (overrides outside the span have no effect).
    pub fn spanning_with(
        track: &Track,
        supports: &SupportOverrides,
        first_bay: i64,
        last_bay: i64,
        elements_per_bay: usize,
    ) -> Result<FeTrack, TrackError> {
        track.validate()?;
        if last_bay - first_bay < 2 || elements_per_bay < 2 {
            return Err(TrackError::OutOfRange {
                field: "fe.bays".into(),
                value: (last_bay - first_bay) as f64,
                expected: "at least 2 bays of at least 2 elements".into(),
            });
        }
        let l = track.sleeper_spacing_m;
        let uniform: Vec<f64> = (0..elements_per_bay)
            .map(|i| l * i as f64 / elements_per_bay as f64)
            .collect();
        Ok(FeTrack::build(
            track,
            supports,
            (first_bay, last_bay),
            elements_per_bay,
            (0, 0, &uniform),
        ))
    }

    /// The mesh of bays first..last, bays lo..=hi of `refined = (lo, hi,
    /// offsets)` with the node offsets (sorted, in [0, L), starting at 0),
    /// the others uniform; the sleeper at kL with the support
    /// `supports.at(k)`.
    fn build(
        track: &Track,
        supports: &SupportOverrides,
        (first, last): (i64, i64),
        ne: usize,
        (lo, hi, central): (i64, i64, &[f64]),
    ) -> FeTrack {
        let l = track.sleeper_spacing_m;
        let mut node_x = Vec::new();
        // The sleeper index k of each node that carries a sleeper.
        let mut sleeper_of: Vec<Option<i64>> = Vec::new();
        for bay in first..last {
            let x0 = bay as f64 * l;
            if (lo..=hi).contains(&bay) {
                for (i, &x) in central.iter().enumerate() {
                    node_x.push(x0 + x);
                    sleeper_of.push((i == 0).then_some(bay));
                }
            } else {
                for i in 0..ne {
                    node_x.push(x0 + l * i as f64 / ne as f64);
                    sleeper_of.push((i == 0).then_some(bay));
                }
            }
        }
        node_x.push(last as f64 * l);
        sleeper_of.push(Some(last));

        // The undamped stiffnesses: the damping factor scales K_e later
        // (D(ω) below, the reference's K, C and branch histories).
        let beam = track.beam(0.0);
        let (ei, kga) = track.nominal_beam_stiffness();
        let mut w_dof = Vec::with_capacity(node_x.len());
        let mut sleepers = Vec::new();
        let mut support_scales = Vec::new();
        let mut dof = 0usize;
        for (i, s) in sleeper_of.iter().enumerate() {
            w_dof.push(dof);
            dof += 2;
            if let Some(k) = s {
                sleepers.push((i, dof));
                support_scales.push(*supports.at(*k));
                dof += 1;
            }
        }
        let elements: Vec<Element> = (0..node_x.len() - 1)
            .map(|i| {
                Element::new(
                    i,
                    node_x[i + 1] - node_x[i],
                    ei,
                    kga,
                    beam.rho_a,
                    beam.rho_i,
                )
            })
            .collect();
        let bandwidth = (0..node_x.len() - 1)
            .map(|i| w_dof[i + 1] + 1 - w_dof[i])
            .max()
            .unwrap_or(2)
            .max(2);
        FeTrack {
            track: track.clone(),
            node_x,
            w_dof,
            sleepers,
            support_scales,
            elements,
            n_dof: dof,
            bandwidth,
        }
    }

    /// Index of the node at `x` (m), if there is one within 1e-9 L.
    pub fn node_at(&self, x: f64) -> Option<usize> {
        let tol = 1e-9 * self.track.sleeper_spacing_m;
        let i = self.node_x.partition_point(|&n| n < x - tol);
        (i < self.node_x.len() && (self.node_x[i] - x).abs() <= tol).then_some(i)
    }

    /// Visits every matrix entry with the part it belongs to and the factors
    /// of its support ([`SupportScale::NOMINAL`] for the rail's parts):
    /// `visit(i, j, part, scale, value)`. The sleeper mass entry is the
    /// nominal m_s; its factor is `scale.sleeper_mass`.
    pub fn for_each_entry(&self, mut visit: impl FnMut(usize, usize, Part, &SupportScale, f64)) {
        for e in &self.elements {
            let d0 = self.w_dof[e.node];
            let d1 = self.w_dof[e.node + 1];
            let dofs = [d0, d0 + 1, d1, d1 + 1];
            for a in 0..4 {
                for b in 0..4 {
                    let nominal = &SupportScale::NOMINAL;
                    visit(dofs[a], dofs[b], Part::RailStiffness, nominal, e.k[a][b]);
                    visit(dofs[a], dofs[b], Part::RailMass, nominal, e.m[a][b]);
                }
            }
        }
        let t = &self.track;
        for (&(node, sd), scale) in self.sleepers.iter().zip(&self.support_scales) {
            let rw = self.w_dof[node];
            visit(rw, rw, Part::Pad, scale, 1.0);
            visit(sd, sd, Part::Pad, scale, 1.0);
            visit(rw, sd, Part::Pad, scale, -1.0);
            visit(sd, rw, Part::Pad, scale, -1.0);
            visit(sd, sd, Part::Ballast, scale, 1.0);
            visit(sd, sd, Part::SleeperMass, scale, t.sleeper_mass_kg);
        }
    }

    /// A banded matrix of this mesh's size, assembled with
    /// `coef(part, scale)` multiplying each part (`scale` the factors of the
    /// entry's support, [`FeTrack::for_each_entry`]).
    pub fn assemble<T>(&self, coef: impl Fn(Part, &SupportScale) -> T) -> Banded<T>
    where
        T: Scalar + From<f64>,
    {
        let mut a = Banded::zeros(self.n_dof, self.bandwidth, self.bandwidth);
        self.for_each_entry(|i, j, p, s, v| {
            if v != 0.0 {
                a.add(i, j, coef(p, s) * T::from(v));
            }
        });
        a
    }

    /// Dynamic stiffness D(ω) = K*(ω) − ω² M (e^{iωt}), each support with
    /// its own pad k_p* and ballast k_b* ([`spring_complex_scaled`]) and
    /// sleeper mass.
    pub fn dynamic_stiffness(&self, omega: f64) -> Banded<C64> {
        let t = &self.track;
        let rail = t.rail_damping_factor(omega);
        let w2 = C64::new(omega * omega, 0.0);
        self.assemble(|p, s| match p {
            Part::RailStiffness => rail,
            Part::RailMass => -w2,
            Part::SleeperMass => -w2 * s.sleeper_mass,
            Part::Pad => spring_complex_scaled(&t.pad, s.pad, omega),
            Part::Ballast => spring_complex_scaled(&t.ballast, s.ballast, omega),
        })
    }

    /// Factorises D(ω).
    pub fn factor(&self, omega: f64) -> Result<BandedLu<C64>, TrackError> {
        self.dynamic_stiffness(omega)
            .lu()
            .ok_or(TrackError::Singular {
                freq_hz: omega / (2.0 * PI),
                model: "fe",
            })
    }
}

/// Point receptances from the FE track, with the load at a node placed at
/// each requested position of the central bay.
pub fn fe_receptance(
    problem: &ReceptanceProblem,
    options: FeOptions,
) -> Result<Receptance, TrackError> {
    problem.track.validate()?;
    validate_positions(&problem.positions_m)?;
    let l = problem.track.sleeper_spacing_m;
    let reduced = ReceptanceProblem {
        positions_m: problem
            .positions_m
            .iter()
            .map(|x| x.rem_euclid(l))
            .collect(),
        ..problem.clone()
    };
    let mut r = fe_local_receptance(&reduced, &SupportOverrides::none(), options)?;
    r.positions_m.clone_from(&problem.positions_m);
    Ok(r)
}

/// Point receptances α(x, f) (m/N) of the FE track with local supports:
/// `problem.positions_m` are positions on the track (sleepers at kL, not
/// reduced into a bay), the sleeper at kL has the support `supports.at(k)`,
/// and the rail spans `options.bays_each_side` bays beyond the outermost
/// positions ([`FeTrack::around`]). D(ω) u = e_x, α = u_x.
pub fn fe_local_receptance(
    problem: &ReceptanceProblem,
    supports: &SupportOverrides,
    options: FeOptions,
) -> Result<Receptance, TrackError> {
    validate_positions(&problem.positions_m)?;
    validate_frequencies(&problem.freq_hz)?;
    let fe = FeTrack::around(&problem.track, supports, options, &problem.positions_m)?;
    let mut dofs = Vec::with_capacity(problem.positions_m.len());
    for &x in &problem.positions_m {
        let node = fe
            .node_at(x)
            .ok_or(TrackError::Unsupported(format!("no FE node at x = {x} m")))?;
        dofs.push(fe.w_dof[node]);
    }
    let mut alpha = vec![Vec::with_capacity(problem.freq_hz.len()); dofs.len()];
    let mut rhs = vec![C64::new(0.0, 0.0); fe.n_dof];
    for &f in &problem.freq_hz {
        let omega = 2.0 * PI * f;
        let lu = fe.factor(omega)?;
        for (p, &d) in dofs.iter().enumerate() {
            rhs.iter_mut().for_each(|v| *v = C64::new(0.0, 0.0));
            rhs[d] = C64::new(1.0, 0.0);
            lu.solve_in_place(&mut rhs);
            alpha[p].push(finite(rhs[d], problem.positions_m[p], f, "fe")?);
        }
    }
    Ok(Receptance {
        positions_m: problem.positions_m.clone(),
        freq_hz: problem.freq_hz.clone(),
        alpha,
        supports_each_side: vec![Some(options.bays_each_side); problem.freq_hz.len()],
    })
}

/// Static compliance w(x₀)/F (m/N) of the FE track (D(0) = K, damping as at
/// ω = 0).
pub fn fe_static_compliance(track: &Track, x0: f64, options: FeOptions) -> Result<C64, TrackError> {
    let fe = FeTrack::new(track, options, &[x0])?;
    let node = fe
        .node_at(x0.rem_euclid(track.sleeper_spacing_m))
        .ok_or(TrackError::Unsupported(format!("no FE node at x = {x0} m")))?;
    let lu = fe.dynamic_stiffness(0.0).lu().ok_or(TrackError::Singular {
        freq_hz: 0.0,
        model: "fe",
    })?;
    let mut rhs = vec![C64::new(0.0, 0.0); fe.n_dof];
    let d = fe.w_dof[node];
    rhs[d] = C64::new(1.0, 0.0);
    lu.solve_in_place(&mut rhs);
    Ok(rhs[d])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Quadrature of the interdependent shape functions reproduces the
    /// closed-form Timoshenko stiffness matrix.
    #[test]
    #[allow(clippy::needless_range_loop)] // (a, b) index two matrices at once
    fn element_stiffness_matches_closed_form() {
        let (ei, kga, h) = (6.38e6, 2.48e8, 0.05);
        let e = Element::new(0, h, ei, kga, 60.2, 0.24);
        let phi = 12.0 * ei / (kga * h * h);
        let c = ei / (h * h * h * (1.0 + phi));
        let exact = [
            [12.0, 6.0 * h, -12.0, 6.0 * h],
            [6.0 * h, (4.0 + phi) * h * h, -6.0 * h, (2.0 - phi) * h * h],
            [-12.0, -6.0 * h, 12.0, -6.0 * h],
            [6.0 * h, (2.0 - phi) * h * h, -6.0 * h, (4.0 + phi) * h * h],
        ];
        for a in 0..4 {
            for b in 0..4 {
                let want = c * exact[a][b];
                // Quadrature is exact for these polynomials: round-off only.
                assert!(
                    (e.k[a][b] - want).abs() <= 1e-9 * c * 12.0,
                    "K[{a}][{b}] = {} vs {want}",
                    e.k[a][b]
                );
            }
        }
        // Total translational mass: rigid-body w = 1 gives 1ᵀ M_ww 1 = ρA h.
        let mw: f64 = [0, 2].iter().flat_map(|&a| [0, 2].map(|b| e.m[a][b])).sum();
        assert!((mw - 60.2 * h).abs() < 1e-12 * 60.2 * h);
    }
}

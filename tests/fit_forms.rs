//! The derived forms (modal state spaces, Eq. 1 polynomials, Eqs. 3–4
//! canonical ODE) give the same frequency response as the pole–residue form.

use crate::fit_common;

use fit_common::{known_model, lines, worst_rel};
use std::f64::consts::PI;
use wheelrail::C64;
use wheelrail::fit::{RationalPolynomial, ResidueSide};

/// Tight agreement between forms evaluated on scaled coefficients: each
/// path is a handful of O(n²) well-conditioned operations on O(1) numbers,
/// so errors are ~1e-13; 1e-9 is the target stated in the issue.
const FORMS_TOL: f64 = 1e-9;

/// Reference scale for the polynomial forms: σ = s/(2π·4 kHz), the top of
/// the band, so |σ| ≤ 1 on the data and coefficients stay O(1).
const S_SCALE: f64 = 2.0 * PI * 4000.0;

fn omegas() -> Vec<f64> {
    lines(400, 4000.0).iter().map(|f| 2.0 * PI * f).collect()
}

fn pole_residue(model: &wheelrail::fit::PoleResidueModel, j: usize) -> Vec<C64> {
    omegas()
        .iter()
        .map(|&w| model.eval(j, w).unwrap())
        .collect()
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test::wasm_bindgen_test)]
fn state_space_forms_match_pole_residue() {
    let mut model = known_model(3);
    model.sections[1].direct = 3e-11; // exercise D too
    for side in [ResidueSide::Input, ResidueSide::Output] {
        let ss = model.to_state_space(side).unwrap();
        for j in 0..3 {
            let r = pole_residue(&model, j);
            let h: Vec<C64> = omegas().iter().map(|&w| ss.eval(j, w).unwrap()).collect();
            let (e, k) = worst_rel(&h, &r);
            println!("{side:?} section {j}: worst rel {e:.2e} at line {k}");
            assert!(e < FORMS_TOL, "{side:?} section {j}: {e:e} at line {k}");
        }
        // Input side: c is the fixed vector; output side: b is.
        let s0 = ss.section(0).unwrap();
        let s2 = ss.section(2).unwrap();
        match side {
            ResidueSide::Input => assert_eq!(s0.c, s2.c),
            ResidueSide::Output => assert_eq!(s0.b, s2.b),
        }
    }
}

/// The model of `known_model` cut down to `pairs` pole pairs and one real
/// pole.
fn truncated(pairs: usize) -> wheelrail::fit::PoleResidueModel {
    let mut m = known_model(3);
    m.pair_poles.truncate(pairs);
    m.real_poles.truncate(1);
    for s in &mut m.sections {
        s.pairs.truncate(pairs);
        s.real.truncate(1);
    }
    m
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test::wasm_bindgen_test)]
fn polynomial_form_matches_pole_residue() {
    let mut model = known_model(3);
    model.sections[2].direct = -2e-11;
    for j in 0..3 {
        let r = pole_residue(&model, j);
        for scale in [S_SCALE, model.pole_scale()] {
            let poly = model.to_polynomial(j, scale).unwrap();
            assert_eq!(poly.a.len(), 15);
            assert_eq!(poly.a[0], 1.0);
            let hp: Vec<C64> = omegas().iter().map(|&w| poly.eval(w)).collect();
            let (e, k) = worst_rel(&hp, &r);
            println!("section {j} B/A (s_scale {scale:.0}): worst rel {e:.2e} at line {k}");
            assert!(e < FORMS_TOL, "section {j} B/A: {e:e} at line {k}");
            // Round trip back to pole–residue.
            let back = poly.to_pole_residue().unwrap();
            let hb: Vec<C64> = omegas().iter().map(|&w| back.eval(0, w).unwrap()).collect();
            let (e, k) = worst_rel(&hb, &r);
            println!("section {j} round trip: worst rel {e:.2e} at line {k}");
            assert!(e < FORMS_TOL);
        }
    }
}

/// Eq. (4) in canonical form, c from Eq. (4b), evaluated two independent
/// ways (the chain x_{k+1} = σx_k − c_k, and a dense solve of its state
/// space).
///
/// The c of Eq. (4b) are Markov parameters: G(σ) = Σ c_k σ^{−k}. Rebuilding
/// the low-frequency response from them cancels terms |a_{n−k}c_k| ≫ |β_n|,
/// so the realisation itself is ill-conditioned and loses about two digits
/// per added pole pair *whatever the frequency scaling* (observed with
/// s_scale = 2π·4 kHz and with the geometric pole scale: 2e-15 at 3 poles,
/// 2e-13 at 7, 3e-9 at 11, 1e-6 at 13, 3e-6 … 4e-5 at 14). Hence the tight check at
/// up to 9 poles, and a looser bound at 14.
#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test::wasm_bindgen_test)]
fn canonical_form_matches_pole_residue() {
    /// Loose bound for Eq. (4) at 14 poles (observed ≤ 4e-5, see above).
    const CANONICAL_TOL_14: f64 = 1e-3;
    for (pairs, tol) in [
        (1, FORMS_TOL),
        (2, FORMS_TOL),
        (3, FORMS_TOL),
        (4, FORMS_TOL),
        (6, CANONICAL_TOL_14),
    ] {
        let model = if pairs == 6 {
            known_model(3)
        } else {
            truncated(pairs)
        };
        for j in 0..3 {
            let r = pole_residue(&model, j);
            let poly = model.to_polynomial(j, model.pole_scale()).unwrap();
            let canon = poly.to_canonical().unwrap();
            let hc: Vec<C64> = omegas().iter().map(|&w| canon.eval(w)).collect();
            let css = canon.to_state_space();
            let hs: Vec<C64> = omegas().iter().map(|&w| css.eval(w).unwrap()).collect();
            for (name, h) in [("Eq. 4 chain", &hc), ("Eq. 4 state space", &hs)] {
                let (e, k) = worst_rel(h, &r);
                println!(
                    "order {} section {j} {name}: worst rel {e:.2e} at line {k}",
                    model.order()
                );
                assert!(
                    e < tol,
                    "order {} section {j} {name}: {e:e} at line {k}",
                    model.order()
                );
            }
        }
    }
}

/// Hand-checked Eq. (4b) on a small case: G = (2s + 3)/(s² + 4s + 5).
/// c₁ = b₁ = 2, c₂ = b₂ − a₁c₁ = 3 − 8 = −5.
#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test::wasm_bindgen_test)]
fn eq_4b_small_case() {
    let p = RationalPolynomial {
        s_scale: 1.0,
        b: vec![2.0, 3.0],
        a: vec![1.0, 4.0, 5.0],
    };
    let c = p.to_canonical().unwrap();
    assert_eq!(c.c, vec![2.0, -5.0]);
    assert_eq!(c.a, vec![4.0, 5.0]);
    let w = 1.7;
    let s = C64::new(0.0, w);
    let exact = (s * 2.0 + 3.0) / (s * s + s * 4.0 + 5.0);
    // Exact small integers: only rounding of a few operations.
    approx::assert_relative_eq!((c.eval(w) - exact).norm(), 0.0, epsilon = 1e-14);
}

/// With the paper's physical coefficients (s_scale = 1 rad/s) a 14th-order
/// model has a_n ~ 3e49. B/A by Horner is still accurate (each term is the
/// scaled one times an exact-ish power), but the state space of Eq. (4a)
/// then holds entries from 1 to 1e50 and a dense solve is meaningless —
/// which is why the crate stores pole–residue and derives *scaled*
/// polynomials.
#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test::wasm_bindgen_test)]
fn physical_coefficients() {
    let model = known_model(1);
    let r = pole_residue(&model, 0);
    let poly = model.to_polynomial(0, 1.0).unwrap();
    println!("a_n (physical) = {:.3e}", poly.a.last().unwrap());
    assert!(*poly.a.last().unwrap() > 1e40);
    let hp: Vec<C64> = omegas().iter().map(|&w| poly.eval(w)).collect();
    let (e, k) = worst_rel(&hp, &r);
    println!("physical B/A: {e:.2e} at line {k}");
    assert!(e < FORMS_TOL);
}

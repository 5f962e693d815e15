//! The official solution's formulas *as printed* where they are wrong, so that the
//! discrepancy document's numbers are reproducible (`properties/tests/discrepancies.rs`).
//! Nothing else in the oracle uses them.

use super::closed_form::{inertia_matrix, tip_jacobian_yz};

/// Solution text, item i): `g₁ = a₄g₀ cos q₁ sin q₂ + a₅g₀ sin q₁ + a₆g₀ cos q₁` (the MATLAB
/// output has `a₄g₀ cos q₂ sin q₁`, which is right).
pub fn gravity_text(a: &[f64; 6], g0: f64, q: [f64; 2]) -> [f64; 2] {
    let (s1, c1, s2) = (q[0].sin(), q[0].cos(), q[1].sin());
    [a[3] * g0 * c1 * s2 + a[4] * g0 * s1 + a[5] * g0 * c1, a[3] * g0 * c1 * s2]
}

/// Solution text, item ii): `Y₂₂ = sin q₂ cos q₂ q̇₁ q̇₂` (MATLAB: `q̇₁² sin(2q₂)/2`, right).
pub fn regressor_y22_text(q: [f64; 2], dq: [f64; 2]) -> f64 {
    q[1].sin() * q[1].cos() * dq[0] * dq[1]
}

/// Solution text, item iii): `τ_d1 = a₅g₀ + a₄(√2/2)g₀ sin 2t + a₆g₀ cos 2t` (the `a₅` term
/// lost its `sin 2t`; the MATLAB output has it).
pub fn desired_torque_1_text(a: &[f64; 6], g0: f64, t: f64) -> f64 {
    a[4] * g0 + a[3] * 0.5 * 2f64.sqrt() * g0 * (2.0 * t).sin() + a[5] * g0 * (2.0 * t).cos()
}

/// Solution text, item iv), `q₂ = π`: `q₁ = ±2 arctan((a₄ − a₅ ± √((a₄+a₅)² + a₆²))/a₆)` —
/// the four sign combinations.
pub fn folded_equilibria_text(a: &[f64; 6]) -> Vec<f64> {
    let (a4, a5, a6) = (a[3], a[4], a[5]);
    let root = ((a4 + a5).powi(2) + a6 * a6).sqrt();
    let mut out = Vec::new();
    for outer in [1.0, -1.0] {
        for inner in [1.0, -1.0] {
            out.push(outer * 2.0 * ((a4 - a5 + inner * root) / a6).atan());
        }
    }
    out
}

/// MATLAB item vi): `M_ee_inv = J_ee_yz*M*J_ee_yz'` — the inertia matrix where its inverse
/// belongs — and the printed `ddp` built from it.
pub fn tip_acceleration_matlab(a: &[f64; 6], l2: f64, q: [f64; 2], force: [f64; 2]) -> [f64; 2] {
    let m = inertia_matrix(a, q);
    let j = tip_jacobian_yz(l2, q);
    let w = [m[0][0], m[1][1]];
    let l = |r: usize, c: usize| (0..2).map(|k| j[r][k] * w[k] * j[c][k]).sum::<f64>();
    [l(0, 0) * force[0] + l(0, 1) * force[1], l(1, 0) * force[0] + l(1, 1) * force[1]]
}

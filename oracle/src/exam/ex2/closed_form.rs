//! The closed forms of Exercise 2 (the 2R spatial robot), as derived in the official
//! solution — corrected where it is wrong (see `docs/discrepancies.md`; the wrong printed
//! forms are in [`super::official`]). They are checked *against* the general DH machinery
//! (`properties/tests/exam_ex2.rs`), never used instead of it.
//!
//! DH table: `(α, a, d, θ) = (−π/2, 0, l₁, q₁), (0, l₂, 0, q₂)`; gravity `g = (−g₀, 0, 0)`
//! in the base frame; `ⁱr_c1 = (r_c1x, r_c1y, r_c1z)`, `²r_c2 = (r_c2x, 0, 0)`, `I_c1` full,
//! `I_c2` diagonal.

use std::f64::consts::PI;

/// The symbols of Exercise 2 as numbers (the contract's type).
pub use midterm_contract::ex2::Ex2Parameters;

/// The dynamic coefficients `a₁ … a₆`.
pub fn coefficients(p: &Ex2Parameters) -> [f64; 6] {
    let [rx, _, rz] = p.rc1;
    let k = p.l2 + p.rc2x;
    [
        p.ic1[1][1] + p.ic2[0] + p.m1 * (rx * rx + rz * rz),
        p.ic2[1] - p.ic2[0] + p.m2 * k * k,
        p.ic2[2] + p.m2 * k * k,
        -p.m2 * k,
        -p.m1 * rx,
        -p.m1 * rz,
    ]
}

/// `M(q) = [[a₁ + a₂ cos²q₂, 0], [0, a₃]]`.
pub fn inertia_matrix(a: &[f64; 6], q: [f64; 2]) -> [[f64; 2]; 2] {
    let c2 = q[1].cos();
    [[a[0] + a[1] * c2 * c2, 0.0], [0.0, a[2]]]
}

/// `c(q, q̇) = (−2a₂ q̇₁q̇₂ cos q₂ sin q₂, a₂ q̇₁² cos q₂ sin q₂)`.
pub fn velocity_terms(a: &[f64; 6], q: [f64; 2], dq: [f64; 2]) -> [f64; 2] {
    let cs = q[1].cos() * q[1].sin();
    [-2.0 * a[1] * dq[0] * dq[1] * cs, a[1] * dq[0] * dq[0] * cs]
}

/// The Christoffel factorization `S = [[−a₂q̇₂ cs, −a₂q̇₁ cs], [a₂q̇₁ cs, 0]]`, `cs = cos q₂ sin q₂`.
pub fn factorization(a: &[f64; 6], q: [f64; 2], dq: [f64; 2]) -> [[f64; 2]; 2] {
    let cs = q[1].cos() * q[1].sin();
    [[-a[1] * dq[1] * cs, -a[1] * dq[0] * cs], [a[1] * dq[0] * cs, 0.0]]
}

/// `Ṁ = [[−2a₂ q̇₂ cos q₂ sin q₂, 0], [0, 0]]`.
pub fn inertia_matrix_rate(a: &[f64; 6], q: [f64; 2], dq: [f64; 2]) -> [[f64; 2]; 2] {
    [[-2.0 * a[1] * dq[1] * q[1].cos() * q[1].sin(), 0.0], [0.0, 0.0]]
}

/// `g(q) = (a₄g₀ sin q₁ cos q₂ + a₅g₀ sin q₁ + a₆g₀ cos q₁, a₄g₀ cos q₁ sin q₂)` (as in the
/// MATLAB output; the solution text's first component is wrong).
pub fn gravity(a: &[f64; 6], g0: f64, q: [f64; 2]) -> [f64; 2] {
    let (s1, c1, s2, c2) = (q[0].sin(), q[0].cos(), q[1].sin(), q[1].cos());
    [g0 * (a[3] * s1 * c2 + a[4] * s1 + a[5] * c1), a[3] * g0 * c1 * s2]
}

/// The 2×6 regressor with `Y a = τ` (as in the MATLAB output; the text's `Y₂₂` is wrong).
pub fn regressor(g0: f64, q: [f64; 2], dq: [f64; 2], ddq: [f64; 2]) -> [[f64; 6]; 2] {
    let (s1, c1, s2, c2) = (q[0].sin(), q[0].cos(), q[1].sin(), q[1].cos());
    [
        [ddq[0], c2 * c2 * ddq[0] - 2.0 * s2 * c2 * dq[0] * dq[1], 0.0, g0 * s1 * c2, g0 * s1, g0 * c1],
        [0.0, s2 * c2 * dq[0] * dq[0], ddq[1], g0 * c1 * s2, 0.0, 0.0],
    ]
}

/// `τ_d(t)` for `q_d = (2t, π/4)`: `((a₅ + a₄√2/2) g₀ sin 2t + a₆ g₀ cos 2t, 2a₂ + a₄(√2/2) g₀ cos 2t)`.
pub fn desired_torque(a: &[f64; 6], g0: f64, t: f64) -> [f64; 2] {
    let h = 0.5 * 2f64.sqrt();
    let (s, c) = (2.0 * t).sin_cos();
    [(a[4] + a[3] * h) * g0 * s + a[5] * g0 * c, 2.0 * a[1] + a[3] * h * g0 * c]
}

/// The family an unforced equilibrium belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum Family {
    /// `cos q₁ = 0`, `cos q₂ = −a₅/a₄` (needs `|a₅| ≤ |a₄|`).
    ElbowBalancesShoulder,
    /// `q₂ = 0`, `tan(q₁/2) = (a₄ + a₅ ± √((a₄+a₅)² + a₆²))/a₆`.
    ForearmStretched,
    /// `q₂ = π`, `tan(q₁/2) = (a₅ − a₄ ± √((a₄−a₅)² + a₆²))/a₆`.
    ForearmFolded,
}

/// Wraps an angle to `(−π, π]`.
pub fn wrap(x: f64) -> f64 {
    let y = (x + PI).rem_euclid(2.0 * PI) - PI;
    if y <= -PI { y + 2.0 * PI } else { y }
}

/// Every unforced equilibrium `g(q_e) = 0` in `(−π, π]²` (angles modulo 2π), with its
/// family, for `a₄, a₆, g₀ ≠ 0`, from the half-angle closed forms.
pub fn equilibria(a: &[f64; 6]) -> Vec<([f64; 2], Family)> {
    let (a4, a5, a6) = (a[3], a[4], a[5]);
    let mut out = Vec::new();
    if a5.abs() <= a4.abs() {
        let q2 = (-a5 / a4).acos();
        for q1 in [PI / 2.0, -PI / 2.0] {
            for s in [1.0, -1.0] {
                out.push(([q1, wrap(s * q2)], Family::ElbowBalancesShoulder));
            }
        }
    }
    let root = ((a4 + a5).powi(2) + a6 * a6).sqrt();
    for s in [1.0, -1.0] {
        out.push(([wrap(2.0 * ((a4 + a5 + s * root) / a6).atan()), 0.0], Family::ForearmStretched));
    }
    let root = ((a4 - a5).powi(2) + a6 * a6).sqrt();
    for s in [1.0, -1.0] {
        out.push(([wrap(2.0 * ((a5 - a4 + s * root) / a6).atan()), PI], Family::ForearmFolded));
    }
    // |a₅| = |a₄| makes cos q₂ = ∓1 and merges families: remove duplicates.
    let mut unique: Vec<([f64; 2], Family)> = Vec::new();
    for e in out {
        let same = |u: &([f64; 2], Family)| (0..2).all(|k| wrap(u.0[k] - e.0[k]).abs() < 1e-12);
        if !unique.iter().any(same) {
            unique.push(e);
        }
    }
    unique
}

/// The gravity-balancing choice of item v): `r_c2x = −l₂`, `r_c1x = r_c1z = 0` (so
/// `a₄ = a₅ = a₆ = 0`), other parameters unchanged.
pub fn balanced(p: &Ex2Parameters) -> Ex2Parameters {
    Ex2Parameters { rc2x: -p.l2, rc1: [0.0, p.rc1[1], 0.0], ..*p }
}

/// `J_yz(q) = [[l₂ cos q₁ cos q₂, −l₂ sin q₁ sin q₂], [0, −l₂ cos q₂]]`: rows `y, z` of the
/// tip Jacobian.
pub fn tip_jacobian_yz(l2: f64, q: [f64; 2]) -> [[f64; 2]; 2] {
    let (s1, c1, s2, c2) = (q[0].sin(), q[0].cos(), q[1].sin(), q[1].cos());
    [[l2 * c1 * c2, -l2 * s1 * s2], [0.0, -l2 * c2]]
}

/// `p̈_yz = J_yz M⁻¹ J_yzᵀ F` at rest with `g ≡ 0` and `τ = 0` (a force `F = (F_y, F_z)` on the
/// tip): with `M = diag(m₁₁, a₃)`,
/// `p̈_y = l₂²(F_y (c₁²c₂²/m₁₁ + s₁²s₂²/a₃) + F_z s₁s₂c₂/a₃)`, `p̈_z = l₂² c₂ (F_y s₁s₂ + F_z c₂)/a₃`.
pub fn tip_acceleration_yz(a: &[f64; 6], l2: f64, q: [f64; 2], force: [f64; 2]) -> [f64; 2] {
    let m = inertia_matrix(a, q);
    let j = tip_jacobian_yz(l2, q);
    // J M⁻¹ Jᵀ with M diagonal.
    let w = [1.0 / m[0][0], 1.0 / m[1][1]];
    let mut lambda_inv = [[0.0; 2]; 2];
    for (r, row) in lambda_inv.iter_mut().enumerate() {
        for (c, x) in row.iter_mut().enumerate() {
            *x = (0..2).map(|k| j[r][k] * w[k] * j[c][k]).sum();
        }
    }
    [lambda_inv[0][0] * force[0] + lambda_inv[0][1] * force[1], lambda_inv[1][0] * force[0] + lambda_inv[1][1] * force[1]]
}

//! Redundancy resolution and the planar-arm clearance pipeline (Exercise 1).

use crate::chain::Chain;
use crate::obstacle::Obstacle;
use crate::{Answer, Unavailable};
use faer::{Col, Mat, MatRef};

/// Clearance `H`, the closest robot point `P_m` (base frame) and the exact gradient `∇H`.
#[derive(Clone, Debug, PartialEq)]
pub struct ClearanceAnswer {
    /// `H = ‖P_m − C‖ − r` (m); `H ≤ 0` is contact.
    pub clearance: f64,
    /// `P_m`, the skeleton point closest to the centre `C`, `[x, y, z]` in the base frame (m;
    /// `z = 0` for a planar arm).
    pub closest_point: [f64; 3],
    /// `∇H = J_mᵀ (P_m − C)/‖P_m − C‖`, one entry per joint (n), with `J_m` the linear
    /// Jacobian of `P_m` held fixed on its link: the exact gradient, not the exam's
    /// `nablaH = ½ ∇H`.
    pub gradient: Col<f64>,
}

/// Redundancy resolution (Exercise 1 and its generalisations), with the kinematics of the
/// arm it acts on.
pub trait Redundancy {
    /// `P_e`, the origin of frame `n` of `chain` at `q` (n entries), as `[x, y, z]` in the
    /// base frame (m; `z = 0` for a planar arm), standard DH.
    fn end_effector_position(&self, chain: &Chain, q: &[f64]) -> Answer<[f64; 3]> {
        let _ = (chain, q);
        Err(Unavailable::NotImplemented)
    }
    /// The geometric Jacobian of frame `n` at `q`: 6×n, base frame, rows `ṗ_e` (x, y, z)
    /// then `ω` (x, y, z); column `i` is `(z_{i−1} × (p_e − p_{i−1}); z_{i−1})` for a
    /// revolute joint and `(z_{i−1}; 0)` for a prismatic one. All six rows, also for a
    /// planar arm.
    fn end_effector_jacobian(&self, chain: &Chain, q: &[f64]) -> Answer<Mat<f64>> {
        let _ = (chain, q);
        Err(Unavailable::NotImplemented)
    }
    /// The Moore–Penrose pseudoinverse `J#` (n×m) of `J` (m×n) of any rank: the four Penrose
    /// conditions hold, and singular values at round-off level count as zero (for a
    /// rank-deficient `B = J₂P₁` the checks require `‖B#‖₂ ≤ 1/σ_r`, `σ_r` the smallest
    /// singular value of `B` above round-off).
    fn pseudoinverse(&self, j: MatRef<'_, f64>) -> Answer<Mat<f64>> {
        let _ = j;
        Err(Unavailable::NotImplemented)
    }
    /// Projected Gradient `q̇ = J# v + α (I − J# J) ∇H` (n entries), for `J` (m×n) of full
    /// row rank, `v` (m entries), `α > 0` and `grad = ∇H` (n entries) used as given (no ½
    /// applied: the exam's frozen check passes its `nablaH`).
    fn projected_gradient(&self, j: MatRef<'_, f64>, v: &Col<f64>, alpha: f64, grad: &Col<f64>) -> Answer<Col<f64>> {
        let _ = (j, v, alpha, grad);
        Err(Unavailable::NotImplemented)
    }
    /// Task Priority for two tasks, task 1 first: `q̇ = J₁# v₁ + (J₂ P₁)# (v₂ − J₂ J₁# v₁)`
    /// (n entries), `P₁ = I − J₁# J₁`, for `J₁` (m₁×n) of full row rank and any `J₂` (m₂×n);
    /// `J₂ P₁` may be rank deficient (the exam's case B) and is pseudoinverted as in
    /// [`Redundancy::pseudoinverse`].
    fn task_priority(&self, j1: MatRef<'_, f64>, v1: &Col<f64>, j2: MatRef<'_, f64>, v2: &Col<f64>) -> Answer<Col<f64>> {
        let _ = (j1, v1, j2, v2);
        Err(Unavailable::NotImplemented)
    }
    /// `H`, `P_m` and `∇H` ([`ClearanceAnswer`]) between the skeleton of `chain` at `q` and
    /// `obstacle` (centre `C`, radius `r`): link `i` is the polyline
    /// `O_{i−1} → O_{i−1} + d_i z_{i−1} → O_i`. Graded where the closest point is unique and
    /// `‖P_m − C‖ ≥ 0.05`, on planar arms and spatial R/P chains.
    fn clearance(&self, chain: &Chain, q: &[f64], obstacle: &Obstacle) -> Answer<ClearanceAnswer> {
        let _ = (chain, q, obstacle);
        Err(Unavailable::NotImplemented)
    }
}

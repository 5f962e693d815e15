//! Redundancy resolution and the planar-arm clearance pipeline (Exercise 1).

use super::{Answer, Unavailable};
use faer::{Col, Mat, MatRef};
use oracle::chain::Chain;
use oracle::clearance::Obstacle;

/// Clearance `H`, the closest robot point `P_m` (base frame) and the exact gradient `∇H`.
#[derive(Clone, Debug, PartialEq)]
pub struct ClearanceAnswer {
    pub clearance: f64,
    pub closest_point: [f64; 3],
    pub gradient: Col<f64>,
}

/// Redundancy resolution (Exercise 1 and its generalisations), with the kinematics of the
/// arm it acts on.
pub trait Redundancy {
    /// Position `P_e` of the origin of frame `n` (base frame).
    fn end_effector_position(&self, chain: &Chain, q: &[f64]) -> Answer<[f64; 3]> {
        let _ = (chain, q);
        Err(Unavailable::NotImplemented)
    }
    /// Geometric Jacobian of frame `n` (6×n, linear rows first, base frame).
    fn end_effector_jacobian(&self, chain: &Chain, q: &[f64]) -> Answer<Mat<f64>> {
        let _ = (chain, q);
        Err(Unavailable::NotImplemented)
    }
    /// Moore–Penrose pseudoinverse `J#` (n×m) of `J` (m×n), rank deficiency allowed.
    fn pseudoinverse(&self, j: MatRef<'_, f64>) -> Answer<Mat<f64>> {
        let _ = j;
        Err(Unavailable::NotImplemented)
    }
    /// Projected Gradient `q̇ = J# v + α (I − J# J) ∇H` (J of full row rank).
    fn projected_gradient(&self, j: MatRef<'_, f64>, v: &Col<f64>, alpha: f64, grad: &Col<f64>) -> Answer<Col<f64>> {
        let _ = (j, v, alpha, grad);
        Err(Unavailable::NotImplemented)
    }
    /// Task Priority for two tasks, task 1 first: `q̇ = J₁# v₁ + (J₂ P₁)# (v₂ − J₂ J₁# v₁)`.
    fn task_priority(&self, j1: MatRef<'_, f64>, v1: &Col<f64>, j2: MatRef<'_, f64>, v2: &Col<f64>) -> Answer<Col<f64>> {
        let _ = (j1, v1, j2, v2);
        Err(Unavailable::NotImplemented)
    }
    /// Clearance between the skeleton of `chain` at `q` and `obstacle`, with `∇H`.
    fn clearance(&self, chain: &Chain, q: &[f64], obstacle: &Obstacle) -> Answer<ClearanceAnswer> {
        let _ = (chain, q, obstacle);
        Err(Unavailable::NotImplemented)
    }
}

//! Dynamics of a DH chain (Exercises 2–4): Newton–Euler with the gravity switch and an
//! end-effector wrench, the terms of `M(q) q̈ + c(q, q̇) + g(q) = τ`, the factorization `S`,
//! the Jacobian and the energy.
//!
//! Conventions (as in the oracle): DH and frames of [`crate::chain`]; gravity is the robot's
//! vector in the base frame; the wrench `F_e = (f_e, μ_e)` is the one the end-effector
//! **exerts on the environment**, base frame, moment about the origin of frame `n`, so that
//! `NE₀(q, 0, 0; F_e) = Jᵀ F_e`.

use crate::robot::Robot;
use crate::{Answer, Unavailable};
use faer::Mat;

/// Newton–Euler and the dynamic model of a serial DH robot.
pub trait Dynamics {
    /// Newton–Euler at `(q, q̇, q̈)` (n entries each):
    /// `τ = M(q) q̈ + c(q, q̇) + g(q) + J(q)ᵀ F_e`, n entries (N·m for a revolute joint, N for
    /// a prismatic one). `gravity = false` drops `g` whatever the robot's gravity vector (the
    /// exam's `NE₀`); `wrench = None` is `F_e = 0`, `Some([f_x, f_y, f_z, μ_x, μ_y, μ_z])` the
    /// wrench the end-effector exerts on the environment, base frame, moment about `O_n`.
    fn inverse_dynamics(&self, robot: &Robot, q: &[f64], dq: &[f64], ddq: &[f64], gravity: bool, wrench: Option<[f64; 6]>) -> Answer<Vec<f64>> {
        let _ = (robot, q, dq, ddq, gravity, wrench);
        Err(Unavailable::NotImplemented)
    }
    /// The inertia matrix `M(q)`: n×n, symmetric positive definite.
    fn inertia_matrix(&self, robot: &Robot, q: &[f64]) -> Answer<Mat<f64>> {
        let _ = (robot, q);
        Err(Unavailable::NotImplemented)
    }
    /// `c(q, q̇)` (n entries): the centrifugal and Coriolis terms, `NE₀(q, q̇, 0)` with no
    /// wrench.
    fn velocity_terms(&self, robot: &Robot, q: &[f64], dq: &[f64]) -> Answer<Vec<f64>> {
        let _ = (robot, q, dq);
        Err(Unavailable::NotImplemented)
    }
    /// `g(q) = (∂U/∂q)ᵀ` (n entries) for the robot's gravity vector: the efforts that hold
    /// the robot at rest, `NE(q, 0, 0)` with no wrench.
    fn gravity_terms(&self, robot: &Robot, q: &[f64]) -> Answer<Vec<f64>> {
        let _ = (robot, q);
        Err(Unavailable::NotImplemented)
    }
    /// The Christoffel factorization `S(q, q̇)` (n×n), `S_ij = Σ_k Γ_ijk q̇_k` with
    /// `Γ_ijk = ½ (∂M_ij/∂q_k + ∂M_ik/∂q_j − ∂M_jk/∂q_i)`: `S q̇ = c` and `Ṁ − 2S` is
    /// skew-symmetric (checked against the submission's own `M` and `c`).
    fn factorization(&self, robot: &Robot, q: &[f64], dq: &[f64]) -> Answer<Mat<f64>> {
        let _ = (robot, q, dq);
        Err(Unavailable::NotImplemented)
    }
    /// The geometric Jacobian of frame `n` of `robot.chain()` at `q`: 6×n, base frame, linear
    /// rows first, as [`Redundancy::end_effector_jacobian`](crate::Redundancy::end_effector_jacobian).
    fn jacobian(&self, robot: &Robot, q: &[f64]) -> Answer<Mat<f64>> {
        let _ = (robot, q);
        Err(Unavailable::NotImplemented)
    }
    /// Kinetic and potential energy `(T, U)`, in that order (joules): `T = ½ q̇ᵀ M q̇`, and
    /// `U = −Σ_i m_i gᵀ p_ci` (here `g` is the robot's gravity vector) with `p_ci` the centre
    /// of mass of link `i` in the base frame. Its reference is the base origin (`U = 0` when
    /// every centre of mass lies in the plane through `O_0` orthogonal to `g`), with no
    /// constant added: not `U(q) − U(q₀)` for a home configuration `q₀`.
    fn energy(&self, robot: &Robot, q: &[f64], dq: &[f64]) -> Answer<(f64, f64)> {
        let _ = (robot, q, dq);
        Err(Unavailable::NotImplemented)
    }
}

//! Dynamics of a DH chain (Exercises 2–4): Newton–Euler with the gravity switch and an
//! end-effector wrench, the terms of `M(q) q̈ + c(q, q̇) + g(q) = τ`, the factorization `S`,
//! the Jacobian and the energy.
//!
//! Conventions (as in the oracle): DH and frames of `oracle::chain`; gravity is the robot's
//! vector in the base frame; the wrench `F_e = (f_e, μ_e)` is the one the end-effector
//! **exerts on the environment**, base frame, moment about the origin of frame `n`, so that
//! `NE₀(q, 0, 0; F_e) = Jᵀ F_e`.

use super::{Answer, Unavailable};
use faer::Mat;
use oracle::dynamics::Robot;

/// Newton–Euler and the dynamic model of a serial DH robot.
pub trait Dynamics {
    /// `NE_α(q, q̇, q̈; F_e)`: with `gravity = false` this is the exam's `NE₀`.
    fn inverse_dynamics(&self, robot: &Robot, q: &[f64], dq: &[f64], ddq: &[f64], gravity: bool, wrench: Option<[f64; 6]>) -> Answer<Vec<f64>> {
        let _ = (robot, q, dq, ddq, gravity, wrench);
        Err(Unavailable::NotImplemented)
    }
    /// `M(q)` (n×n).
    fn inertia_matrix(&self, robot: &Robot, q: &[f64]) -> Answer<Mat<f64>> {
        let _ = (robot, q);
        Err(Unavailable::NotImplemented)
    }
    /// `c(q, q̇)`: centrifugal and Coriolis terms.
    fn velocity_terms(&self, robot: &Robot, q: &[f64], dq: &[f64]) -> Answer<Vec<f64>> {
        let _ = (robot, q, dq);
        Err(Unavailable::NotImplemented)
    }
    /// `g(q)`.
    fn gravity_terms(&self, robot: &Robot, q: &[f64]) -> Answer<Vec<f64>> {
        let _ = (robot, q);
        Err(Unavailable::NotImplemented)
    }
    /// A factorization `S(q, q̇)` with `S q̇ = c` and `Ṁ − 2S` skew-symmetric (Christoffel).
    fn factorization(&self, robot: &Robot, q: &[f64], dq: &[f64]) -> Answer<Mat<f64>> {
        let _ = (robot, q, dq);
        Err(Unavailable::NotImplemented)
    }
    /// Geometric Jacobian of frame `n` (6×n, linear rows first, base frame).
    fn jacobian(&self, robot: &Robot, q: &[f64]) -> Answer<Mat<f64>> {
        let _ = (robot, q);
        Err(Unavailable::NotImplemented)
    }
    /// Kinetic and potential energy `(T, U)`: `U = −Σ_i m_i gᵀ p_ci` with `p_ci` the centre
    /// of mass of link `i` in the base frame. Its reference is the base origin (`U = 0` when
    /// every centre of mass lies in the plane through `O_0` orthogonal to `g`), with no
    /// constant added: not `U(q) − U(q₀)` for a home configuration `q₀`.
    fn energy(&self, robot: &Robot, q: &[f64], dq: &[f64]) -> Answer<(f64, f64)> {
        let _ = (robot, q, dq);
        Err(Unavailable::NotImplemented)
    }
}

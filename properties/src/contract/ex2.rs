//! The model of the Exercise-2 robot (2R spatial, DH `(−π/2, 0, l₁, q₁), (0, l₂, 0, q₂)`,
//! gravity `(−g₀, 0, 0)`), from its symbolic parameters given as numbers.

use super::{Answer, Unavailable};
use faer::Mat;
pub use oracle::exam::ex2::closed_form::Ex2Parameters;

/// Every deliverable of Exercise 2.
pub trait Ex2Model {
    /// The dynamic coefficients `a` of a minimal linear parametrization (any valid choice:
    /// the checks only require `Y a = τ` with `p = 6` independent columns).
    fn coefficients(&self, p: &Ex2Parameters) -> Answer<Vec<f64>> {
        let _ = p;
        Err(Unavailable::NotImplemented)
    }
    /// The regressor `Y(q, q̇, q̈)` (2×p) matching [`Ex2Model::coefficients`].
    fn regressor(&self, p: &Ex2Parameters, q: [f64; 2], dq: [f64; 2], ddq: [f64; 2]) -> Answer<Mat<f64>> {
        let _ = (p, q, dq, ddq);
        Err(Unavailable::NotImplemented)
    }
    /// `M(q)`.
    fn inertia_matrix(&self, p: &Ex2Parameters, q: [f64; 2]) -> Answer<Mat<f64>> {
        let _ = (p, q);
        Err(Unavailable::NotImplemented)
    }
    /// `c(q, q̇)`.
    fn velocity_terms(&self, p: &Ex2Parameters, q: [f64; 2], dq: [f64; 2]) -> Answer<Vec<f64>> {
        let _ = (p, q, dq);
        Err(Unavailable::NotImplemented)
    }
    /// A factorization `S(q, q̇)` with `S q̇ = c` and `Ṁ − 2S` skew-symmetric.
    fn factorization(&self, p: &Ex2Parameters, q: [f64; 2], dq: [f64; 2]) -> Answer<Mat<f64>> {
        let _ = (p, q, dq);
        Err(Unavailable::NotImplemented)
    }
    /// `g(q)`.
    fn gravity_terms(&self, p: &Ex2Parameters, q: [f64; 2]) -> Answer<Vec<f64>> {
        let _ = (p, q);
        Err(Unavailable::NotImplemented)
    }
    /// `τ_d(t)` for `q_d(t) = (2t, π/4)`.
    fn desired_torque(&self, p: &Ex2Parameters, t: f64) -> Answer<Vec<f64>> {
        let _ = (p, t);
        Err(Unavailable::NotImplemented)
    }
    /// Every unforced equilibrium `q_e` (`g(q_e) = 0`), each once, in any order. Angles are
    /// compared modulo 2π: any representative passes (`(−π, π]`, `[0, 2π)`, …).
    fn equilibria(&self, p: &Ex2Parameters) -> Answer<Vec<[f64; 2]>> {
        let _ = p;
        Err(Unavailable::NotImplemented)
    }
    /// Parameters for which `g(q) ≡ 0` (changing only centres of mass).
    fn balancing(&self, p: &Ex2Parameters) -> Answer<Ex2Parameters> {
        let _ = p;
        Err(Unavailable::NotImplemented)
    }
    /// For a gravity-balanced parameter set `p`, at rest at `q` with `τ = 0`, the tip
    /// acceleration `(p̈_y, p̈_z)` under a tip force `(F_y, F_z)` in the `(y₀, z₀)` plane.
    fn tip_acceleration(&self, p: &Ex2Parameters, q: [f64; 2], force: [f64; 2]) -> Answer<Vec<f64>> {
        let _ = (p, q, force);
        Err(Unavailable::NotImplemented)
    }
}

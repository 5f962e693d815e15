//! The model of the Exercise-2 robot (2R spatial, DH `(−π/2, 0, l₁, q₁), (0, l₂, 0, q₂)`,
//! gravity `(−g₀, 0, 0)`), from its symbolic parameters given as numbers.

use crate::{Answer, Unavailable};
use faer::Mat;

/// The symbols of Exercise 2 as numbers.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Ex2Parameters {
    /// `l₁` (m): DH offset `d₁` of link 1 along `z₀`.
    pub l1: f64,
    /// `l₂` (m): DH length `a₂` of link 2 along `x₂`.
    pub l2: f64,
    /// `g₀` (m/s²): gravity is `(−g₀, 0, 0)` in the base frame (the MATLAB `gv0`).
    pub g0: f64,
    /// Mass `m₁` of link 1 (kg).
    pub m1: f64,
    /// Mass `m₂` of link 2 (kg).
    pub m2: f64,
    /// `¹r_c1`: centre of mass of link 1 in frame 1 (m).
    pub rc1: [f64; 3],
    /// `r_c2x` (m): centre of mass of link 2 in frame 2 is `(r_c2x, 0, 0)`.
    pub rc2x: f64,
    /// `¹I_c1`: inertia of link 1 about its centre of mass, frame-1 axes (kg·m², symmetric).
    pub ic1: [[f64; 3]; 3],
    /// `(I_c2,xx, I_c2,yy, I_c2,zz)`: the diagonal of `²I_c2`, frame-2 axes (kg·m²).
    pub ic2: [f64; 3],
}

/// Every deliverable of Exercise 2. Vectors have 2 entries and matrices are 2×2 unless
/// said otherwise; `g(q)` and every torque include gravity `(−g₀, 0, 0)`.
pub trait Ex2Model {
    /// The dynamic coefficients `a` (6 entries) of a minimal linear parametrization
    /// `τ = Y(q, q̇, q̈) a`, with `g₀` known (any valid choice: the checks only require
    /// `Y a = τ` with `p = 6` independent columns).
    fn coefficients(&self, p: &Ex2Parameters) -> Answer<Vec<f64>> {
        let _ = p;
        Err(Unavailable::NotImplemented)
    }
    /// The regressor `Y(q, q̇, q̈)` (2×6) matching [`Ex2Model::coefficients`]: `Y a` is the
    /// Newton–Euler torque at that state, and `Y` stacked over random states has rank 6.
    fn regressor(&self, p: &Ex2Parameters, q: [f64; 2], dq: [f64; 2], ddq: [f64; 2]) -> Answer<Mat<f64>> {
        let _ = (p, q, dq, ddq);
        Err(Unavailable::NotImplemented)
    }
    /// The inertia matrix `M(q)` (2×2).
    fn inertia_matrix(&self, p: &Ex2Parameters, q: [f64; 2]) -> Answer<Mat<f64>> {
        let _ = (p, q);
        Err(Unavailable::NotImplemented)
    }
    /// The centrifugal and Coriolis terms `c(q, q̇)`.
    fn velocity_terms(&self, p: &Ex2Parameters, q: [f64; 2], dq: [f64; 2]) -> Answer<Vec<f64>> {
        let _ = (p, q, dq);
        Err(Unavailable::NotImplemented)
    }
    /// A factorization `S(q, q̇)` (2×2) with `S q̇ = c` and `Ṁ − 2S` skew-symmetric (checked
    /// against the submission's own `M` and `c`).
    fn factorization(&self, p: &Ex2Parameters, q: [f64; 2], dq: [f64; 2]) -> Answer<Mat<f64>> {
        let _ = (p, q, dq);
        Err(Unavailable::NotImplemented)
    }
    /// The gravity terms `g(q) = (∂U/∂q)ᵀ`.
    fn gravity_terms(&self, p: &Ex2Parameters, q: [f64; 2]) -> Answer<Vec<f64>> {
        let _ = (p, q);
        Err(Unavailable::NotImplemented)
    }
    /// The torque `τ_d(t) = M q̈_d + c + g` that makes the robot follow `q_d(t) = (2t, π/4)`
    /// (`q̇_d = (2, 0)`, `q̈_d = 0`), at time `t` (s).
    fn desired_torque(&self, p: &Ex2Parameters, t: f64) -> Answer<Vec<f64>> {
        let _ = (p, t);
        Err(Unavailable::NotImplemented)
    }
    /// Every unforced equilibrium `q_e = [q₁, q₂]` (`g(q_e) = 0`), each once, in any order.
    /// Angles are compared modulo 2π: any representative passes (`(−π, π]`, `[0, 2π)`, …).
    fn equilibria(&self, p: &Ex2Parameters) -> Answer<Vec<[f64; 2]>> {
        let _ = p;
        Err(Unavailable::NotImplemented)
    }
    /// Parameters for which `g(q) ≡ 0`, changing only the centres of mass (`rc1`, `rc2x`):
    /// lengths, masses, inertias and `g₀` must be returned unchanged, and the result must be
    /// a physically valid robot.
    fn balancing(&self, p: &Ex2Parameters) -> Answer<Ex2Parameters> {
        let _ = p;
        Err(Unavailable::NotImplemented)
    }
    /// For a gravity-balanced parameter set `p`, at rest at `q` with `τ = 0`, the tip
    /// acceleration `(p̈_y, p̈_z)` (m/s², base frame; the tip is `O_2`) under a force
    /// `(0, F_y, F_z)` (N, base frame) applied *to* the tip:
    /// `p̈_yz = J_yz M⁻¹ J_yzᵀ F`, `J_yz` the `y, z` rows of the linear Jacobian.
    fn tip_acceleration(&self, p: &Ex2Parameters, q: [f64; 2], force: [f64; 2]) -> Answer<Vec<f64>> {
        let _ = (p, q, force);
        Err(Unavailable::NotImplemented)
    }
}

#[cfg(test)]
mod tests {
    /// The documentation of `Ex2Model::equilibria` says how angles are compared (modulo 2π,
    /// any representative), which the harness's checks do.
    #[test]
    fn the_contract_states_how_equilibria_are_compared() {
        let contract = include_str!("ex2.rs");
        assert!(contract.contains("compared modulo 2π") && !contract.contains(concat!("(−π, π]", "²")), "the contract states how equilibria are compared");
    }
}

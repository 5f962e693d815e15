//! Energy-decreasing torques (Exercise 4).

use super::{Answer, Unavailable};
use oracle::dynamics::Robot;

/// The torques that make the total energy `E = T + U` decrease fastest under the box
/// bounds `|τ_i| ≤ T_i`.
pub trait EnergyDecrease {
    /// i) A moving robot: the `τ` in the box minimising `Ė = q̇ᵀτ`.
    fn fastest_energy_decrease(&self, robot: &Robot, q: &[f64], dq: &[f64], bounds: &[f64]) -> Answer<Vec<f64>> {
        let _ = (robot, q, dq, bounds);
        Err(Unavailable::NotImplemented)
    }
    /// ii) A robot at rest at `q` with `g(q) ≠ 0`: the `τ` in the box minimising `Ë`.
    fn energy_decrease_at_rest(&self, robot: &Robot, q: &[f64], bounds: &[f64]) -> Answer<Vec<f64>> {
        let _ = (robot, q, bounds);
        Err(Unavailable::NotImplemented)
    }
}

//! Energy-decreasing torques (Exercise 4).

use crate::robot::Robot;
use crate::{Answer, Unavailable};

/// The torques that make the total energy `E = T + U` decrease fastest under the box
/// bounds `|τ_i| ≤ T_i` (`bounds`, n entries `≥ 0`). Graded on the Exercise-2 robot (n = 2),
/// no friction, no contact.
pub trait EnergyDecrease {
    /// i) A moving robot at `(q, q̇)`: a `τ` (n entries) in the box minimising `Ė = q̇ᵀτ`,
    /// that is `τ_i = −T_i sign q̇_i`; for a joint at rest (`q̇_i = 0`) any `τ_i` in the box
    /// passes.
    fn fastest_energy_decrease(&self, robot: &Robot, q: &[f64], dq: &[f64], bounds: &[f64]) -> Answer<Vec<f64>> {
        let _ = (robot, q, dq, bounds);
        Err(Unavailable::NotImplemented)
    }
    /// ii) A robot at rest at `q` with `g(q) ≠ 0`: the `τ` (n entries) in the box minimising
    /// `Ë = τᵀM⁻¹τ − gᵀM⁻¹τ` (`Ė = 0` for every `τ` at rest), which is unique; the checks'
    /// bounds `T_i = margin · max_q |g_i|`, `margin ≥ 1`, contain it.
    fn energy_decrease_at_rest(&self, robot: &Robot, q: &[f64], bounds: &[f64]) -> Answer<Vec<f64>> {
        let _ = (robot, q, bounds);
        Err(Unavailable::NotImplemented)
    }
}

//! Theorems of Exercise 4: the torques that decrease the total energy fastest.

use super::answer;
use crate::compare::{ensure, Tol};
use crate::contract::EnergyDecrease;
use crate::strategies::exam::Ex4Case;
use oracle::dynamics;
use proptest::test_runner::TestCaseError;

fn oracle_err(e: oracle::OracleError) -> TestCaseError {
    TestCaseError::reject(e.to_string())
}

fn in_box(tau: &[f64], bounds: &[f64]) -> super::Outcome {
    ensure(tau.len() == bounds.len(), || format!("τ has {} entries, expected {}", tau.len(), bounds.len()))?;
    for (i, (t, b)) in tau.iter().zip(bounds).enumerate() {
        ensure(t.is_finite() && t.abs() <= b * (1.0 + 1e-12), || format!("τ_{} = {t} violates |τ_{}| ≤ T_{} = {b}", i + 1, i + 1, i + 1))?;
    }
    Ok(())
}

/// `Ë(τ) = q̈ᵀτ` at rest, with `q̈ = M⁻¹(τ − g)` from the oracle's forward dynamics.
pub fn energy_acceleration_at_rest(c: &Ex4Case, tau: &[f64]) -> Result<f64, TestCaseError> {
    let ddq = dynamics::forward_dynamics(&c.robot, &c.q, &[0.0, 0.0], tau).map_err(oracle_err)?;
    Ok(ddq.iter().zip(tau).map(|(a, t)| a * t).sum())
}

/// `τ` lies in the box `|τ_j| ≤ T_j` and attains the minimum of `Ė = q̇ᵀτ` over it,
/// `−Σ T_j |q̇_j|`: `τ_j = −T_j sign q̇_j` for a moving joint, any `τ_j` in the box for a
/// joint at rest (the exam: "any, if q̇_j = 0"). Returns `Ė(τ)`.
pub fn minimises_energy_rate(tau: &[f64], dq: &[f64], bounds: &[f64]) -> Result<f64, super::CaseError> {
    in_box(tau, bounds)?;
    let rate: f64 = dq.iter().zip(tau).map(|(v, t)| v * t).sum();
    let optimum: f64 = -dq.iter().zip(bounds).map(|(v, t)| v.abs() * t).sum::<f64>();
    ensure(Tol::scaled(1e-9, optimum.abs()).matches(rate, optimum), || format!("Ė = q̇ᵀτ = {rate:.9} for τ = {tau:?}, but the minimum over the box is −Σ T|q̇| = {optimum:.9}"))?;
    Ok(rate)
}

/// **Bang-bang decreases E fastest (item i).** With `Ė = q̇ᵀτ` and `|τ_i| ≤ T_i`, the
/// submission's `τ` lies in the box and `q̇ᵀτ = −Σ T_j |q̇_j| ≤ q̇ᵀτ'` for every `τ'` in the
/// box (here a random one) ([`minimises_energy_rate`]). Hypotheses: no contact, no friction.
pub fn bang_bang_minimises_energy_rate<S: EnergyDecrease + ?Sized>(s: &S, c: &Ex4Case) -> super::Outcome {
    let tau = answer("fastest_energy_decrease", s.fastest_energy_decrease(&c.robot, &c.q, &c.dq, &c.bounds))?;
    let rate = minimises_energy_rate(&tau, &c.dq, &c.bounds)?;
    let other: f64 = c.dq.iter().zip(&c.other_torque).map(|(v, t)| v * t).sum();
    let slack = Tol::scaled(1e-9, rate.abs()).abs;
    ensure(rate <= other + slack, || format!("Ė(τ) = {rate:.9} > Ė(τ') = {other:.9} for τ' = {:?} in the box", c.other_torque))
}

/// **At rest, `τ = g/2` minimises Ë (item ii).** At `q̇ = 0`, `Ė = 0` for every `τ` and
/// `Ë(τ) = τᵀM⁻¹τ − gᵀM⁻¹τ`, strictly convex with minimiser `g/2` and minimum
/// `−¼ gᵀM⁻¹g < 0`. So the submission's `τ` is feasible (`T_i = 5 max|g_i| ≥ |g_i|/2`),
/// attains `−¼ gᵀM⁻¹g` and is below `Ë(τ')` for a random feasible `τ'`.
pub fn half_gravity_minimises_energy_acceleration<S: EnergyDecrease + ?Sized>(s: &S, c: &Ex4Case) -> super::Outcome {
    let tau = answer("energy_decrease_at_rest", s.energy_decrease_at_rest(&c.robot, &c.q, &c.bounds))?;
    in_box(&tau, &c.bounds)?;
    let g = dynamics::gravity_terms(&c.robot, &c.q).map_err(oracle_err)?;
    let minv_g = dynamics::forward_dynamics(&c.robot, &c.q, &[0.0, 0.0], &[2.0 * g[0], 2.0 * g[1]]).map_err(oracle_err)?; // M⁻¹(2g − g) = M⁻¹g
    let optimum = -0.25 * (g[0] * minv_g[0] + g[1] * minv_g[1]);
    let value = energy_acceleration_at_rest(c, &tau)?;
    let other = energy_acceleration_at_rest(c, &c.other_torque)?;
    let tol = Tol::scaled(1e-8, optimum.abs());
    ensure(tol.matches(value, optimum), || format!("Ë(τ) = {value:.9}, but the minimum is −¼ gᵀM⁻¹g = {optimum:.9} (τ = {tau:?}, g/2 = {:?})", [g[0] / 2.0, g[1] / 2.0]))?;
    ensure(value <= other + tol.abs, || format!("Ë(τ) = {value:.9} > Ë(τ') = {other:.9}"))
}

/// **From rest, the energy decreases with second-order coefficient Ë/2.** Simulating from
/// `(q₀, 0)` with `τ` held constant (RK4, `h = 0.01` s in 50 steps): `E(h) − E(0) < 0` and
/// `(E(h) − E(0)) / (Ë h²/2) ∈ [0.99, 1.01]` (the cubic term vanishes at rest, so the
/// relative error is `O(h²)`).
pub fn energy_decreases_from_rest<S: EnergyDecrease + ?Sized>(s: &S, c: &Ex4Case) -> super::Outcome {
    let tau = answer("energy_decrease_at_rest", s.energy_decrease_at_rest(&c.robot, &c.q, &c.bounds))?;
    in_box(&tau, &c.bounds)?;
    let h = 0.01;
    let held = tau.clone();
    let traj = dynamics::simulate(&c.robot, &c.q, &[0.0, 0.0], |_, _, _| held.clone(), h / 50.0, 50).map_err(oracle_err)?;
    let e = |q: &[f64], dq: &[f64]| dynamics::energy(&c.robot, q, dq).map(|e| e.total).map_err(oracle_err);
    let last = traj.q.len() - 1;
    let change = e(&traj.q[last], &traj.dq[last])? - e(&c.q, &[0.0, 0.0])?;
    let predicted = 0.5 * energy_acceleration_at_rest(c, &tau)? * h * h;
    ensure(change < 0.0, || format!("E(h) − E(0) = {change:.3e} ≥ 0: the energy does not decrease"))?;
    let ratio = change / predicted;
    ensure((0.99..=1.01).contains(&ratio), || format!("E(h) − E(0) = {change:.6e} vs Ë h²/2 = {predicted:.6e} (ratio {ratio:.4})"))
}

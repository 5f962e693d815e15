//! Wrong energy-decreasing torques (Exercise 4), each one realistic mistake.

use super::Oracle;
use crate::contract::{Answer, EnergyDecrease};
use oracle::dynamics::{self, Robot};

/// A mistake in the torques of Exercise 4; what it does not concern is the oracle's.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EnergyMutant {
    /// `τ = g` at rest (holds the weight instead of letting it work: `Ë = 0`).
    FullGravity,
    /// `τ = −g/2` at rest.
    NegativeHalfGravity,
    /// Bang-bang with the sign flipped: `τ = +T sign q̇` (pumps energy in).
    FlippedBangBang,
    /// Bang-bang without the bounds: `τ = −sign q̇`.
    UnitBangBang,
}

impl EnergyMutant {
    /// Every energy mutant, in corpus order.
    pub const ALL: [EnergyMutant; 4] = [EnergyMutant::FullGravity, EnergyMutant::NegativeHalfGravity, EnergyMutant::FlippedBangBang, EnergyMutant::UnitBangBang];
}

impl EnergyDecrease for EnergyMutant {
    fn fastest_energy_decrease(&self, robot: &Robot, q: &[f64], dq: &[f64], bounds: &[f64]) -> Answer<Vec<f64>> {
        let tau = Oracle.fastest_energy_decrease(robot, q, dq, bounds)?;
        Ok(match self {
            EnergyMutant::FlippedBangBang => tau.iter().map(|t| -t).collect(),
            EnergyMutant::UnitBangBang => dq.iter().map(|v| if *v == 0.0 { 0.0 } else { -v.signum() }).collect(),
            _ => tau,
        })
    }
    fn energy_decrease_at_rest(&self, robot: &Robot, q: &[f64], bounds: &[f64]) -> Answer<Vec<f64>> {
        let g = dynamics::gravity_terms(robot, q)?;
        match self {
            EnergyMutant::FullGravity => Ok(g),
            EnergyMutant::NegativeHalfGravity => Ok(g.iter().map(|x| -x / 2.0).collect()),
            _ => Oracle.energy_decrease_at_rest(robot, q, bounds),
        }
    }
}

//! The mutant corpus as full submissions: each mutant is the oracle with one realistic
//! mistake. The mutation test grades every one and requires some check to catch it.

use super::energy_mutants::EnergyMutant;
use super::ex2_mutants::Ex2Mutant;
use super::mutants::{DynamicsMutant, RedundancyMutant};
use super::Oracle;
use crate::contract::{Answer, ClearanceAnswer, Dynamics, EnergyDecrease, Ex2Model, Ex2Parameters, Redundancy};
use faer::{Col, Mat, MatRef};
use oracle::chain::Chain;
use oracle::clearance::Obstacle;
use oracle::dynamics::Robot;

/// One mistake, in one contract.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mutant {
    /// A mistake in [`Redundancy`]; the other contracts are the oracle's.
    Redundancy(RedundancyMutant),
    /// A mistake in [`Ex2Model`]; the other contracts are the oracle's.
    Ex2(Ex2Mutant),
    /// A mistake in [`EnergyDecrease`]; the other contracts are the oracle's.
    Energy(EnergyMutant),
    /// A mistake in [`Dynamics`]; the other contracts are the oracle's.
    Dynamics(DynamicsMutant),
}

impl Mutant {
    /// The whole corpus.
    pub fn all() -> Vec<Mutant> {
        let mut v: Vec<Mutant> = RedundancyMutant::ALL.iter().map(|m| Mutant::Redundancy(*m)).collect();
        v.extend(Ex2Mutant::ALL.iter().map(|m| Mutant::Ex2(*m)));
        v.extend(EnergyMutant::ALL.iter().map(|m| Mutant::Energy(*m)));
        v.extend(DynamicsMutant::ALL.iter().map(|m| Mutant::Dynamics(*m)));
        v
    }
}

macro_rules! dispatch {
    ($self:ident, $variant:ident, $tr:ident :: $method:ident($($arg:expr),*)) => {
        match $self {
            Mutant::$variant(m) => $tr::$method(m, $($arg),*),
            _ => $tr::$method(&Oracle, $($arg),*),
        }
    };
}

impl Redundancy for Mutant {
    fn end_effector_position(&self, chain: &Chain, q: &[f64]) -> Answer<[f64; 3]> {
        dispatch!(self, Redundancy, Redundancy::end_effector_position(chain, q))
    }
    fn end_effector_jacobian(&self, chain: &Chain, q: &[f64]) -> Answer<Mat<f64>> {
        dispatch!(self, Redundancy, Redundancy::end_effector_jacobian(chain, q))
    }
    fn pseudoinverse(&self, j: MatRef<'_, f64>) -> Answer<Mat<f64>> {
        dispatch!(self, Redundancy, Redundancy::pseudoinverse(j))
    }
    fn projected_gradient(&self, j: MatRef<'_, f64>, v: &Col<f64>, alpha: f64, grad: &Col<f64>) -> Answer<Col<f64>> {
        dispatch!(self, Redundancy, Redundancy::projected_gradient(j, v, alpha, grad))
    }
    fn task_priority(&self, j1: MatRef<'_, f64>, v1: &Col<f64>, j2: MatRef<'_, f64>, v2: &Col<f64>) -> Answer<Col<f64>> {
        dispatch!(self, Redundancy, Redundancy::task_priority(j1, v1, j2, v2))
    }
    fn clearance(&self, chain: &Chain, q: &[f64], obstacle: &Obstacle) -> Answer<ClearanceAnswer> {
        dispatch!(self, Redundancy, Redundancy::clearance(chain, q, obstacle))
    }
}

impl Ex2Model for Mutant {
    fn coefficients(&self, p: &Ex2Parameters) -> Answer<Vec<f64>> {
        dispatch!(self, Ex2, Ex2Model::coefficients(p))
    }
    fn regressor(&self, p: &Ex2Parameters, q: [f64; 2], dq: [f64; 2], ddq: [f64; 2]) -> Answer<Mat<f64>> {
        dispatch!(self, Ex2, Ex2Model::regressor(p, q, dq, ddq))
    }
    fn inertia_matrix(&self, p: &Ex2Parameters, q: [f64; 2]) -> Answer<Mat<f64>> {
        dispatch!(self, Ex2, Ex2Model::inertia_matrix(p, q))
    }
    fn velocity_terms(&self, p: &Ex2Parameters, q: [f64; 2], dq: [f64; 2]) -> Answer<Vec<f64>> {
        dispatch!(self, Ex2, Ex2Model::velocity_terms(p, q, dq))
    }
    fn factorization(&self, p: &Ex2Parameters, q: [f64; 2], dq: [f64; 2]) -> Answer<Mat<f64>> {
        dispatch!(self, Ex2, Ex2Model::factorization(p, q, dq))
    }
    fn gravity_terms(&self, p: &Ex2Parameters, q: [f64; 2]) -> Answer<Vec<f64>> {
        dispatch!(self, Ex2, Ex2Model::gravity_terms(p, q))
    }
    fn desired_torque(&self, p: &Ex2Parameters, t: f64) -> Answer<Vec<f64>> {
        dispatch!(self, Ex2, Ex2Model::desired_torque(p, t))
    }
    fn equilibria(&self, p: &Ex2Parameters) -> Answer<Vec<[f64; 2]>> {
        dispatch!(self, Ex2, Ex2Model::equilibria(p))
    }
    fn balancing(&self, p: &Ex2Parameters) -> Answer<Ex2Parameters> {
        dispatch!(self, Ex2, Ex2Model::balancing(p))
    }
    fn tip_acceleration(&self, p: &Ex2Parameters, q: [f64; 2], force: [f64; 2]) -> Answer<Vec<f64>> {
        dispatch!(self, Ex2, Ex2Model::tip_acceleration(p, q, force))
    }
}

impl EnergyDecrease for Mutant {
    fn fastest_energy_decrease(&self, robot: &Robot, q: &[f64], dq: &[f64], bounds: &[f64]) -> Answer<Vec<f64>> {
        dispatch!(self, Energy, EnergyDecrease::fastest_energy_decrease(robot, q, dq, bounds))
    }
    fn energy_decrease_at_rest(&self, robot: &Robot, q: &[f64], bounds: &[f64]) -> Answer<Vec<f64>> {
        dispatch!(self, Energy, EnergyDecrease::energy_decrease_at_rest(robot, q, bounds))
    }
}

impl Dynamics for Mutant {
    fn inverse_dynamics(&self, robot: &Robot, q: &[f64], dq: &[f64], ddq: &[f64], gravity: bool, wrench: Option<[f64; 6]>) -> Answer<Vec<f64>> {
        dispatch!(self, Dynamics, Dynamics::inverse_dynamics(robot, q, dq, ddq, gravity, wrench))
    }
    fn inertia_matrix(&self, robot: &Robot, q: &[f64]) -> Answer<Mat<f64>> {
        dispatch!(self, Dynamics, Dynamics::inertia_matrix(robot, q))
    }
    fn velocity_terms(&self, robot: &Robot, q: &[f64], dq: &[f64]) -> Answer<Vec<f64>> {
        dispatch!(self, Dynamics, Dynamics::velocity_terms(robot, q, dq))
    }
    fn gravity_terms(&self, robot: &Robot, q: &[f64]) -> Answer<Vec<f64>> {
        dispatch!(self, Dynamics, Dynamics::gravity_terms(robot, q))
    }
    fn factorization(&self, robot: &Robot, q: &[f64], dq: &[f64]) -> Answer<Mat<f64>> {
        dispatch!(self, Dynamics, Dynamics::factorization(robot, q, dq))
    }
    fn jacobian(&self, robot: &Robot, q: &[f64]) -> Answer<Mat<f64>> {
        dispatch!(self, Dynamics, Dynamics::jacobian(robot, q))
    }
    fn energy(&self, robot: &Robot, q: &[f64], dq: &[f64]) -> Answer<(f64, f64)> {
        dispatch!(self, Dynamics, Dynamics::energy(robot, q, dq))
    }
}

//! The oracle wrapped as a submission.

use crate::contract::{Answer, ClearanceAnswer, Redundancy};
use faer::{Col, Mat, MatRef};
use oracle::chain::Chain;
use oracle::clearance::{clearance, Obstacle};
use oracle::dynamics::{self, Gravity, Robot, Wrench};
use oracle::exam::ex2::{self, closed_form as cf};
use crate::contract::Ex2Parameters;
use oracle::redundancy::{self, RankPolicy};

/// The reference implementation as a submission.
#[derive(Clone, Copy, Debug, Default)]
pub struct Oracle;

impl Redundancy for Oracle {
    fn end_effector_position(&self, chain: &Chain, q: &[f64]) -> Answer<[f64; 3]> {
        Ok(oracle::kinematics::forward_kinematics(chain, q)?[chain.dof()].pos.0)
    }
    fn end_effector_jacobian(&self, chain: &Chain, q: &[f64]) -> Answer<Mat<f64>> {
        Ok(oracle::kinematics::jacobian(chain, q)?)
    }
    fn pseudoinverse(&self, j: MatRef<'_, f64>) -> Answer<Mat<f64>> {
        Ok(redundancy::pseudoinverse(j)?.matrix)
    }
    fn projected_gradient(&self, j: MatRef<'_, f64>, v: &Col<f64>, alpha: f64, grad: &Col<f64>) -> Answer<Col<f64>> {
        Ok(redundancy::projected_gradient(j, v, alpha, grad, RankPolicy::default())?.qdot)
    }
    fn task_priority(&self, j1: MatRef<'_, f64>, v1: &Col<f64>, j2: MatRef<'_, f64>, v2: &Col<f64>) -> Answer<Col<f64>> {
        Ok(redundancy::task_priority_two(j1, v1, j2, v2, RankPolicy::default())?.qdot)
    }
    fn clearance(&self, chain: &Chain, q: &[f64], obstacle: &Obstacle) -> Answer<ClearanceAnswer> {
        let c = clearance(chain, q, obstacle)?;
        Ok(ClearanceAnswer { clearance: c.clearance, closest_point: c.closest.position.0, gradient: c.gradient(chain, q)? })
    }
}

impl crate::contract::Dynamics for Oracle {
    fn inverse_dynamics(&self, robot: &Robot, q: &[f64], dq: &[f64], ddq: &[f64], gravity: bool, wrench: Option<[f64; 6]>) -> Answer<Vec<f64>> {
        let w = wrench.map(|w| Wrench::from_slice(&w)).transpose()?;
        let g = if gravity { Gravity::On } else { Gravity::Off };
        Ok(dynamics::inverse_dynamics(robot, q, dq, ddq, g, w.as_ref())?)
    }
    fn inertia_matrix(&self, robot: &Robot, q: &[f64]) -> Answer<Mat<f64>> {
        Ok(dynamics::inertia_matrix(robot, q)?)
    }
    fn velocity_terms(&self, robot: &Robot, q: &[f64], dq: &[f64]) -> Answer<Vec<f64>> {
        Ok(dynamics::velocity_terms(robot, q, dq)?)
    }
    fn gravity_terms(&self, robot: &Robot, q: &[f64]) -> Answer<Vec<f64>> {
        Ok(dynamics::gravity_terms(robot, q)?)
    }
    fn factorization(&self, robot: &Robot, q: &[f64], dq: &[f64]) -> Answer<Mat<f64>> {
        Ok(dynamics::coriolis_matrix(robot, q, dq)?)
    }
    fn jacobian(&self, robot: &Robot, q: &[f64]) -> Answer<Mat<f64>> {
        Ok(oracle::kinematics::jacobian(robot.chain(), q)?)
    }
    fn energy(&self, robot: &Robot, q: &[f64], dq: &[f64]) -> Answer<(f64, f64)> {
        let e = dynamics::energy(robot, q, dq)?;
        Ok((e.kinetic, e.potential))
    }
}

impl crate::contract::EnergyDecrease for Oracle {
    fn fastest_energy_decrease(&self, _robot: &Robot, _q: &[f64], dq: &[f64], bounds: &[f64]) -> Answer<Vec<f64>> {
        Ok(oracle::exam::ex4::fastest_energy_decrease(dq, bounds)?)
    }
    fn energy_decrease_at_rest(&self, robot: &Robot, q: &[f64], bounds: &[f64]) -> Answer<Vec<f64>> {
        Ok(oracle::exam::ex4::energy_decrease_at_rest(robot, q, bounds)?)
    }
}

/// The Exercise-2 answers of the oracle come from the general DH machinery (not from the
/// closed forms, which are what the checks compare against).
impl crate::contract::Ex2Model for Oracle {
    fn coefficients(&self, p: &Ex2Parameters) -> Answer<Vec<f64>> {
        Ok(cf::coefficients(p).to_vec())
    }
    fn regressor(&self, p: &Ex2Parameters, q: [f64; 2], dq: [f64; 2], ddq: [f64; 2]) -> Answer<Mat<f64>> {
        let y = cf::regressor(p.g0, q, dq, ddq);
        Ok(Mat::from_fn(2, 6, |i, j| y[i][j]))
    }
    fn inertia_matrix(&self, p: &Ex2Parameters, q: [f64; 2]) -> Answer<Mat<f64>> {
        Ok(dynamics::inertia_matrix(&ex2::robot(p)?, &q)?)
    }
    fn velocity_terms(&self, p: &Ex2Parameters, q: [f64; 2], dq: [f64; 2]) -> Answer<Vec<f64>> {
        Ok(dynamics::velocity_terms(&ex2::robot(p)?, &q, &dq)?)
    }
    fn factorization(&self, p: &Ex2Parameters, q: [f64; 2], dq: [f64; 2]) -> Answer<Mat<f64>> {
        Ok(dynamics::coriolis_matrix(&ex2::robot(p)?, &q, &dq)?)
    }
    fn gravity_terms(&self, p: &Ex2Parameters, q: [f64; 2]) -> Answer<Vec<f64>> {
        Ok(dynamics::gravity_terms(&ex2::robot(p)?, &q)?)
    }
    fn desired_torque(&self, p: &Ex2Parameters, t: f64) -> Answer<Vec<f64>> {
        let pi4 = std::f64::consts::FRAC_PI_4;
        Ok(dynamics::inverse_dynamics(&ex2::robot(p)?, &[2.0 * t, pi4], &[2.0, 0.0], &[0.0, 0.0], Gravity::On, None)?)
    }
    fn equilibria(&self, p: &Ex2Parameters) -> Answer<Vec<[f64; 2]>> {
        Ok(ex2::equilibria(&ex2::robot(p)?, 24)?.into_iter().map(|e| e.q).collect())
    }
    fn balancing(&self, p: &Ex2Parameters) -> Answer<Ex2Parameters> {
        Ok(cf::balanced(p))
    }
    fn tip_acceleration(&self, p: &Ex2Parameters, q: [f64; 2], force: [f64; 2]) -> Answer<Vec<f64>> {
        let robot = ex2::robot(p)?;
        let j = oracle::kinematics::jacobian(robot.chain(), &q)?;
        let f3 = [0.0, force[0], force[1]];
        let jtf: Vec<f64> = (0..2).map(|k| (0..3).map(|r| j[(r, k)] * f3[r]).sum()).collect();
        // At rest with τ = 0: M q̈ + g = Jᵀ F, with g ≡ 0 for balanced parameters.
        let ddq = dynamics::forward_dynamics(&robot, &q, &[0.0, 0.0], &jtf)?;
        Ok((1..3).map(|r| (0..2).map(|k| j[(r, k)] * ddq[k]).sum()).collect())
    }
}

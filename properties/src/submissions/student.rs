//! A "typical student" submission: mostly right, with the mistakes students actually make
//! (several copied from the official solution's typos). It earns partial credit, and the
//! report says where each mistake is. Newton–Euler for general chains is not implemented.

use crate::contract::{Answer, ClearanceAnswer, Dynamics, EnergyDecrease, Ex2Model, Ex2Parameters, Redundancy, Unavailable};
use faer::linalg::solvers::DenseSolveCore;
use faer::{Col, Mat, MatRef};
use oracle::chain::Chain;
use oracle::clearance::Obstacle;
use oracle::dynamics::Robot;
use oracle::exam::ex2::closed_form as cf;
use std::f64::consts::PI;

/// The typical student.
#[derive(Clone, Copy, Debug, Default)]
pub struct TypicalStudent;

/// `Jᵀ(JJᵀ)⁻¹`, always (mistake: no rank handling; fine for full row rank only).
fn normal_equations_pinv(j: MatRef<'_, f64>) -> Mat<f64> {
    let jjt = j * j.transpose();
    j.transpose() * jjt.partial_piv_lu().inverse()
}

impl Redundancy for TypicalStudent {
    fn end_effector_position(&self, chain: &Chain, q: &[f64]) -> Answer<[f64; 3]> {
        crate::submissions::Oracle.end_effector_position(chain, q)
    }
    fn end_effector_jacobian(&self, chain: &Chain, q: &[f64]) -> Answer<Mat<f64>> {
        crate::submissions::Oracle.end_effector_jacobian(chain, q)
    }
    fn pseudoinverse(&self, j: MatRef<'_, f64>) -> Answer<Mat<f64>> {
        Ok(normal_equations_pinv(j))
    }
    fn projected_gradient(&self, j: MatRef<'_, f64>, v: &Col<f64>, alpha: f64, grad: &Col<f64>) -> Answer<Col<f64>> {
        let jp = normal_equations_pinv(j);
        let step = grad * faer::Scale(alpha);
        Ok(&step + &jp * (v - j * &step))
    }
    fn task_priority(&self, j1: MatRef<'_, f64>, v1: &Col<f64>, j2: MatRef<'_, f64>, v2: &Col<f64>) -> Answer<Col<f64>> {
        let j1p = normal_equations_pinv(j1);
        let n = j1.ncols();
        let p1 = Mat::<f64>::identity(n, n) - &j1p * j1;
        let b = j2 * &p1;
        let base = &j1p * v1;
        Ok(&base + normal_equations_pinv(b.as_ref()) * (v2 - j2 * &base))
    }
    fn clearance(&self, chain: &Chain, q: &[f64], obstacle: &Obstacle) -> Answer<ClearanceAnswer> {
        // Right closest point and clearance (from the oracle's geometry), but the gradient
        // copied from the exam: ½ J_mᵀ (P_m − C)/‖P_m − C‖.
        let c = oracle::clearance::clearance(chain, q, obstacle)?;
        let g = c.gradient(chain, q)?;
        Ok(ClearanceAnswer { clearance: c.clearance, closest_point: c.closest.position.0, gradient: g * faer::Scale(0.5) })
    }
}

impl Dynamics for TypicalStudent {}

impl Ex2Model for TypicalStudent {
    fn coefficients(&self, p: &Ex2Parameters) -> Answer<Vec<f64>> {
        Ok(cf::coefficients(p).to_vec())
    }
    fn regressor(&self, p: &Ex2Parameters, q: [f64; 2], dq: [f64; 2], ddq: [f64; 2]) -> Answer<Mat<f64>> {
        // The solution text's Y₂₂ = sin q₂ cos q₂ q̇₁ q̇₂.
        let mut y = cf::regressor(p.g0, q, dq, ddq);
        y[1][1] = oracle::exam::ex2::official::regressor_y22_text(q, dq);
        Ok(Mat::from_fn(2, 6, |i, j| y[i][j]))
    }
    fn inertia_matrix(&self, p: &Ex2Parameters, q: [f64; 2]) -> Answer<Mat<f64>> {
        let m = cf::inertia_matrix(&cf::coefficients(p), q);
        Ok(Mat::from_fn(2, 2, |i, j| m[i][j]))
    }
    fn velocity_terms(&self, p: &Ex2Parameters, q: [f64; 2], dq: [f64; 2]) -> Answer<Vec<f64>> {
        Ok(cf::velocity_terms(&cf::coefficients(p), q, dq).to_vec())
    }
    fn factorization(&self, p: &Ex2Parameters, q: [f64; 2], dq: [f64; 2]) -> Answer<Mat<f64>> {
        let s = cf::factorization(&cf::coefficients(p), q, dq);
        Ok(Mat::from_fn(2, 2, |i, j| s[i][j]))
    }
    fn gravity_terms(&self, p: &Ex2Parameters, q: [f64; 2]) -> Answer<Vec<f64>> {
        // The solution text's g₁ (a₄ g₀ cos q₁ sin q₂ instead of sin q₁ cos q₂).
        Ok(oracle::exam::ex2::official::gravity_text(&cf::coefficients(p), p.g0, q).to_vec())
    }
    fn desired_torque(&self, p: &Ex2Parameters, t: f64) -> Answer<Vec<f64>> {
        let a = cf::coefficients(p);
        let right = cf::desired_torque(&a, p.g0, t);
        Ok(vec![oracle::exam::ex2::official::desired_torque_1_text(&a, p.g0, t), right[1]])
    }
    fn equilibria(&self, p: &Ex2Parameters) -> Answer<Vec<[f64; 2]>> {
        // Forgets the q₂ = π family.
        Ok(cf::equilibria(&cf::coefficients(p)).into_iter().filter(|(q, _)| (q[1] - PI).abs() > 1e-9).map(|(q, _)| q).collect())
    }
    fn balancing(&self, p: &Ex2Parameters) -> Answer<Ex2Parameters> {
        Ok(cf::balanced(p))
    }
    fn tip_acceleration(&self, p: &Ex2Parameters, q: [f64; 2], force: [f64; 2]) -> Answer<Vec<f64>> {
        // As the official MATLAB: J M Jᵀ F.
        Ok(oracle::exam::ex2::official::tip_acceleration_matlab(&cf::coefficients(p), p.l2, q, force).to_vec())
    }
}

impl EnergyDecrease for TypicalStudent {
    fn fastest_energy_decrease(&self, _robot: &Robot, _q: &[f64], dq: &[f64], bounds: &[f64]) -> Answer<Vec<f64>> {
        if dq.len() != bounds.len() {
            return Err(Unavailable::Failed("length mismatch".into()));
        }
        Ok(dq.iter().zip(bounds).map(|(v, t)| if *v == 0.0 { 0.0 } else { -t * v.signum() }).collect())
    }
    fn energy_decrease_at_rest(&self, robot: &Robot, q: &[f64], _bounds: &[f64]) -> Answer<Vec<f64>> {
        // τ = g: "compensate gravity" instead of minimising Ë.
        Ok(oracle::dynamics::gravity_terms(robot, q)?)
    }
}

//! Kinetic, potential and total energy, and the gradient of the potential energy.
//!
//! ```text
//! T(q, q̇) = Σ_i ½ m_i |v_i|² + v_iᵀ(ω_i × h_i) + ½ ω_iᵀ I_{O,i} ω_i   (= ½ q̇ᵀ M(q) q̇)
//! U(q)    = −Σ_i m_i gᵀ p_ci(q)                                      (base frame)
//! E       = T + U
//! ```
//!
//! `v_i`, `ω_i` are the velocity of `O_i` and the angular velocity of link `i` (frame `i`),
//! from their own forward recursion, independent of the CRBA. The reference of `U` is the
//! base origin: `U = 0` when every centre of mass lies in the plane through `O_0`
//! orthogonal to `g`. With it, `∂U/∂q = g(q)ᵀ` and, without friction or contact,
//! `Ė = q̇ᵀ τ`.

use super::link_frame::LinkFrame;
use super::robot::{Robot, RobotConstants};
use crate::chain::Joint;
use crate::error::Result;
use crate::kinematics::frames;
use crate::scalar::{seed, Real};
use crate::vec3::Vec3;

/// The energies of a state `(q, q̇)` (J).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Energy {
    /// Kinetic energy `T = ½ q̇ᵀ M(q) q̇`.
    pub kinetic: f64,
    /// Potential energy `U = −Σ_i m_i gᵀ p_ci(q)`, zero reference at the base origin.
    pub potential: f64,
    /// `kinetic + potential`.
    pub total: f64,
}

/// Kinetic energy from the link velocities (see the module documentation).
pub fn kinetic_energy(robot: &Robot, q: &[f64], dq: &[f64]) -> Result<f64> {
    robot.chain().check_joints("q", q)?;
    robot.chain().check_joints("q̇", dq)?;
    let (mut omega, mut v) = (Vec3::<f64>::zero(), Vec3::<f64>::zero());
    let mut kinetic = 0.0;
    for (i, link) in robot.dh().iter().enumerate() {
        let frame = LinkFrame::new(link, q[i]);
        omega = frame.rot.tr_mul(omega);
        v = frame.rot.tr_mul(v);
        match link.joint {
            Joint::Revolute => omega += frame.axis.scale(dq[i]),
            Joint::Prismatic => v += frame.axis.scale(dq[i]),
        }
        v += omega.cross(frame.r);
        let p = &robot.inertial_parameters()[i];
        let h = Vec3(p.first_moment);
        let i_omega = crate::vec3::Mat3(p.inertia_origin) * omega;
        kinetic +=
            0.5 * p.mass * v.norm_squared() + v.dot(omega.cross(h)) + 0.5 * omega.dot(i_omega);
    }
    Ok(kinetic)
}

/// `U(q) = −Σ m_i gᵀ p_ci(q)` on any [`Real`] scalar (`q` of length `n`).
pub(crate) fn potential_energy_unchecked<T: Real>(robot: &Robot, q: &[T]) -> T {
    let g = Vec3::<T>::lift(Vec3(robot.gravity()));
    let poses = frames(robot.chain(), q);
    let mut u = T::from(0.0);
    for (p, pose) in robot.inertial_parameters().iter().zip(&poses[1..]) {
        // m p_c = m O_i + ⁰R_i h_i
        let moment = pose.pos.scale(T::from(p.mass)) + pose.rot * Vec3::lift(Vec3(p.first_moment));
        u -= g.dot(moment);
    }
    u
}

/// Potential energy of gravity, referred to the base origin.
pub fn potential_energy(robot: &Robot, q: &[f64]) -> Result<f64> {
    robot.chain().check_joints("q", q)?;
    Ok(potential_energy_unchecked(robot, q))
}

/// `∂U/∂q` by forward-mode AD (one dual pass per joint); equals `g(q)`.
pub fn potential_energy_gradient(robot: &Robot, q: &[f64]) -> Result<Vec<f64>> {
    robot.chain().check_joints("q", q)?;
    let n = robot.dof();
    Ok((0..n)
        .map(|k| {
            let e: Vec<f64> = (0..n).map(|i| if i == k { 1.0 } else { 0.0 }).collect();
            potential_energy_unchecked(robot, &seed(q, &e)).eps
        })
        .collect())
}

/// Kinetic, potential and total energy.
pub fn energy(robot: &Robot, q: &[f64], dq: &[f64]) -> Result<Energy> {
    let kinetic = kinetic_energy(robot, q, dq)?;
    let potential = potential_energy(robot, q)?;
    Ok(Energy {
        kinetic,
        potential,
        total: kinetic + potential,
    })
}

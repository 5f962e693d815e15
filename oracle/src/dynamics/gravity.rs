//! The gravity terms `g(q) = (∂U/∂q)ᵀ = NE(q, 0, 0)` by composite first moments, in the base
//! frame (`dynamics/world.rs`).
//!
//! With `g₀` the gravity acceleration, `U = −Σ_k m_k g₀ᵀ c_k` (`c_k` the centre of mass of
//! link `k`, base frame). Joint `j` (axis `z = z_{j−1}` through `p = O_{j−1}`) moves links
//! `k ≥ j` with `∂c_k/∂q_j = z × (c_k − p)` (revolute) or `z` (prismatic), so with the
//! composite mass and first moment of links `j..n`
//!
//! ```text
//! m^C_j = Σ_{k ≥ j} m_k,   h^C_j = Σ_{k ≥ j} m_k c_k
//! revolute:  g_j = −zᵀ ((h^C_j − m^C_j p) × g₀)        prismatic:  g_j = −m^C_j zᵀ g₀
//! ```
//!
//! that is `g_j = −s_jᵀ W_j` for the gravity wrench `W_j = (h^C_j × g₀; m^C_j g₀)` of links
//! `j..n` about `O_0`. One forward pass for the frames and the `m_k c_k`, one backward pass
//! for the sums: about 100 operations per link, against the full force recursion of
//! Newton–Euler. `tests/reference_dynamics.rs` checks it against `NE(q, 0, 0)`.

use super::robot::{Robot, RobotConstants};
use super::world::{joint_trig, with_scratch, WorldFrame};
use crate::chain::Joint;
use crate::error::Result;
use crate::scalar::Real;
use crate::vec3::Vec3;
use faer::Mat;

/// What the backward pass needs of joint and link `j`: `z_{j−1}`, `O_{j−1}`, `m_j`, `m_j c_j`.
#[derive(Clone, Copy)]
struct GravityLink<T> {
    joint: Joint,
    z: Vec3<T>,
    p: Vec3<T>,
    mass: f64,
    moment: Vec3<T>,
}

/// The per-thread buffers ([`with_scratch`]).
struct GravityScratch<T> {
    links: Vec<GravityLink<T>>,
}

impl<T> Default for GravityScratch<T> {
    fn default() -> Self {
        GravityScratch { links: Vec::new() }
    }
}

/// `g(q)` (module documentation) on any [`Real`] scalar for the gravity acceleration
/// `gravity`; `q` must have length `n`.
pub(crate) fn gravity_unchecked<T: Real>(robot: &Robot, q: &[T], gravity: [f64; 3]) -> Vec<T> {
    let k = robot.constants();
    with_scratch(|w: &mut GravityScratch<T>| {
        let g0 = Vec3::lift(Vec3(gravity));
        w.links.clear();
        let mut frame = WorldFrame::base();
        for ((c, b), &qi) in k.dh.iter().zip(&k.bodies).zip(q) {
            let (z, p) = (frame.z, frame.p);
            frame = frame.next(c, joint_trig(c, qi));
            let com = frame.p
                + frame.x.scale(T::from(b.com[0]))
                + frame.y.scale(T::from(b.com[1]))
                + frame.z.scale(T::from(b.com[2]));
            w.links.push(GravityLink { joint: c.joint, z, p, mass: b.mass, moment: com.scale(T::from(b.mass)) });
        }
        let mut tau = vec![T::from(0.0); w.links.len()];
        let (mut mass, mut moment) = (T::from(0.0), Vec3::zero());
        for (t, link) in tau.iter_mut().zip(&w.links).rev() {
            mass += T::from(link.mass);
            moment += link.moment;
            *t = match link.joint {
                Joint::Revolute => -link.z.dot((moment - link.p.scale(mass)).cross(g0)),
                Joint::Prismatic => -(link.z.dot(g0) * mass),
            };
        }
        tau
    })
}

/// Gravity terms `g(q) = NE(q, 0, 0) = (∂U/∂q)ᵀ`, with the robot's gravity vector (module
/// documentation).
pub fn gravity_terms(robot: &Robot, q: &[f64]) -> Result<Vec<f64>> {
    robot.chain().check_joints("q", q)?;
    Ok(gravity_unchecked(robot, q, robot.gravity()))
}

/// `g(q)` and its exact Jacobian `∂g/∂q` (the Hessian of `U`, symmetric): column `k` is the
/// derivative part of `g(q + ε e_k)` on dual numbers (forward-mode AD, `n` passes).
pub fn gravity_jacobian(robot: &Robot, q: &[f64]) -> Result<(Vec<f64>, Mat<f64>)> {
    robot.chain().check_joints("q", q)?;
    let n = robot.dof();
    let mut g = vec![0.0; n];
    let mut jac = Mat::zeros(n, n);
    let mut dir = vec![0.0; n];
    for k in 0..n {
        dir[k] = 1.0;
        let tau = gravity_unchecked(robot, &crate::scalar::seed(q, &dir), robot.gravity());
        dir[k] = 0.0;
        for i in 0..n {
            jac[(i, k)] = tau[i].eps;
            g[i] = tau[i].re;
        }
    }
    Ok((g, jac))
}

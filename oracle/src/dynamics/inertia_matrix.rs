//! The terms of `M(q) q̈ + c(q, q̇) + g(q) = τ`: the inertia matrix by the composite rigid
//! body algorithm (CRBA), and `c`, `g` as special calls of Newton–Euler.
//!
//! **CRBA.** `C_i` is the composite inertia of links `i..n` about `O_{i−1}`, in frame-`i`
//! axes, as parameters `(m, h, I)` (see [`InertialParameters`](super::InertialParameters)):
//!
//! ```text
//! C_i = shift_{r_i}( π_i + rotate_{ⁱR_{i+1}}(C_{i+1}) )
//! rotate_R(m, h, I) = (m, R h, R I Rᵀ)
//! shift_p(m, h, I)  = (m, h + m p, I + (2 pᵀh + m pᵀp) 𝟙 − h pᵀ − p hᵀ − m p pᵀ)
//! ```
//!
//! (`shift_p` moves the reference point from `O` to `O − p`). A unit acceleration of joint
//! `i` needs the wrench about `O_{i−1}` (frame `i`)
//!
//! ```text
//! revolute: f = z × h,  n = I z          prismatic: f = m z,  n = h × z
//! ```
//!
//! and `M_ji` (`j ≤ i`) is the effort of that wrench on joint `j` after carrying it down
//! the chain like the backward recursion of Newton–Euler. Cost `O(n²)` with small
//! constants, no `n`-fold Newton–Euler.

use super::body::LinkInertia;
use super::link_frame::LinkFrame;
use super::newton_euler::{joint_effort, rnea_unchecked};
use super::robot::Robot;
use crate::chain::Joint;
use crate::error::Result;
use crate::scalar::Real;
use crate::vec3::{Mat3, Vec3};
use faer::Mat;

pub(crate) fn rotate<T: Real>(rot: &Mat3<T>, c: &LinkInertia<T>) -> LinkInertia<T> {
    LinkInertia {
        mass: c.mass,
        first_moment: *rot * c.first_moment,
        inertia_origin: rot.similarity(&c.inertia_origin),
    }
}

pub(crate) fn shift<T: Real>(p: Vec3<T>, c: &LinkInertia<T>) -> LinkInertia<T> {
    let (m, h) = (c.mass, c.first_moment);
    let diag = p.dot(h) * T::from(2.0) + p.norm_squared() * m;
    let mut inertia = c.inertia_origin.0;
    for (j, row) in inertia.iter_mut().enumerate() {
        for (k, x) in row.iter_mut().enumerate() {
            let mut d = -(h[j] * p[k] + p[j] * h[k] + m * p[j] * p[k]);
            if j == k {
                d += diag;
            }
            *x += d;
        }
    }
    LinkInertia {
        mass: m,
        first_moment: h + p.scale(m),
        inertia_origin: Mat3(inertia),
    }
}

fn add<T: Real>(a: &LinkInertia<T>, b: &LinkInertia<T>) -> LinkInertia<T> {
    LinkInertia {
        mass: a.mass + b.mass,
        first_moment: a.first_moment + b.first_moment,
        inertia_origin: a.inertia_origin + b.inertia_origin,
    }
}

/// `M(q)` by the CRBA on any [`Real`] scalar, row-major `n×n`, exactly symmetric (each
/// entry is computed once and mirrored). `q` must have length `n`.
pub(crate) fn crba_unchecked<T: Real>(robot: &Robot, q: &[T]) -> Vec<T> {
    let dh = robot.dh();
    let n = dh.len();
    let frames: Vec<LinkFrame<T>> = dh
        .iter()
        .zip(q)
        .map(|(l, &qi)| LinkFrame::new(l, qi))
        .collect();
    let mut m = vec![T::from(0.0); n * n];
    let mut composite: Option<LinkInertia<T>> = None;
    for i in (0..n).rev() {
        let own = robot.inertial_parameters()[i].lift::<T>();
        let about_origin = match &composite {
            None => own,
            Some(child) => add(&own, &rotate(&frames[i + 1].rot, child)),
        };
        let c = shift(frames[i].r, &about_origin);
        let z = frames[i].axis;
        let (mut f, mut nm) = match dh[i].joint {
            Joint::Revolute => (z.cross(c.first_moment), c.inertia_origin * z),
            Joint::Prismatic => (z.scale(c.mass), c.first_moment.cross(z)),
        };
        m[i * n + i] = joint_effort(dh[i].joint, z, f, nm);
        for j in (0..i).rev() {
            f = frames[j + 1].rot * f;
            nm = frames[j + 1].rot * nm + frames[j].r.cross(f);
            let value = joint_effort(dh[j].joint, frames[j].axis, f, nm);
            m[j * n + i] = value;
            m[i * n + j] = value;
        }
        composite = Some(c);
    }
    m
}

/// `M(q)` on any [`Real`] scalar (row-major `n×n`); only the length of `q` is checked.
pub fn crba<T: Real>(robot: &Robot, q: &[T]) -> Result<Vec<T>> {
    crate::error::ensure_len("q", robot.dof(), q.len())?;
    Ok(crba_unchecked(robot, q))
}

/// The joint-space inertia matrix `M(q)` (symmetric, positive definite for a physical
/// robot): kinetic energy `T = ½ q̇ᵀ M(q) q̇`.
pub fn inertia_matrix(robot: &Robot, q: &[f64]) -> Result<Mat<f64>> {
    robot.chain().check_joints("q", q)?;
    let n = robot.dof();
    let m = crba_unchecked(robot, q);
    Ok(Mat::from_fn(n, n, |i, j| m[i * n + j]))
}

/// Gravity terms `g(q) = NE(q, 0, 0) = (∂U/∂q)ᵀ`, with the robot's gravity vector.
pub fn gravity_terms(robot: &Robot, q: &[f64]) -> Result<Vec<f64>> {
    robot.chain().check_joints("q", q)?;
    Ok(rnea_unchecked(robot, q, None, None, robot.gravity(), None))
}

/// `g(q)` and its exact Jacobian `∂g/∂q` (the Hessian of `U`, symmetric): column `k` is the
/// derivative part of `NE(q + ε e_k, 0, 0)` on dual numbers (forward-mode AD, `n` passes).
pub fn gravity_jacobian(robot: &Robot, q: &[f64]) -> Result<(Vec<f64>, Mat<f64>)> {
    robot.chain().check_joints("q", q)?;
    let n = robot.dof();
    let mut g = vec![0.0; n];
    let mut jac = Mat::zeros(n, n);
    let mut dir = vec![0.0; n];
    for k in 0..n {
        dir[k] = 1.0;
        let tau = rnea_unchecked(robot, &crate::scalar::seed(q, &dir), None, None, robot.gravity(), None);
        dir[k] = 0.0;
        for i in 0..n {
            jac[(i, k)] = tau[i].eps;
            g[i] = tau[i].re;
        }
    }
    Ok((g, jac))
}

/// Centrifugal and Coriolis terms `c(q, q̇) = NE_0(q, q̇, 0)` (quadratic in `q̇`).
pub fn velocity_terms(robot: &Robot, q: &[f64], dq: &[f64]) -> Result<Vec<f64>> {
    robot.chain().check_joints("q", q)?;
    robot.chain().check_joints("q̇", dq)?;
    Ok(rnea_unchecked(robot, q, Some(dq), None, [0.0; 3], None))
}

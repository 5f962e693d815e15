//! Recursive Newton–Euler inverse dynamics `τ = NE_α(q, q̇, q̈)` (with an optional
//! end-effector wrench), in the notation of the exam: `NE` with gravity, `NE_0` without.
//!
//! Every quantity of link `i` is expressed in its own frame `i`; `R = ⁱ⁻¹R_i`,
//! `r = ⁱ(O_i − O_{i−1}) = (a, d sin α, d cos α)` and `z = ⁱz_{i−1} = (0, sin α, cos α)` come
//! from the DH row of link `i`.
//!
//! **Forward recursion** (`ω_0 = ω̇_0 = 0`, `a_0 = −g`: gravity enters as a fictitious
//! upward acceleration of the base; `a_i` is the acceleration of the origin `O_i`):
//!
//! ```text
//! revolute:  ω_i = Rᵀω_{i−1} + q̇_i z
//!            ω̇_i = Rᵀω̇_{i−1} + q̈_i z + q̇_i (Rᵀω_{i−1}) × z
//!            a_i = Rᵀa_{i−1} + ω̇_i × r + ω_i × (ω_i × r)
//! prismatic: ω_i = Rᵀω_{i−1},  ω̇_i = Rᵀω̇_{i−1}
//!            a_i = Rᵀa_{i−1} + ω̇_i × r + ω_i × (ω_i × r) + 2 q̇_i ω_i × z + q̈_i z
//! ```
//!
//! **Link wrench**, with the parameters about `O_i` (`m`, `h = m c`, `I_O`; see
//! [`InertialParameters`]), linear in them:
//!
//! ```text
//! F_i = m a_i + ω̇_i × h + ω_i × (ω_i × h)
//! N_i = I_O ω̇_i + ω_i × I_O ω_i + h × a_i          (moment about O_i)
//! ```
//!
//! **Backward recursion** (`f_i`, `n_i`: force and moment about `O_{i−1}` that link `i−1`
//! exerts on link `i`, in frame `i`; `R = ⁱR_{i+1}`):
//!
//! ```text
//! f_i = F_i + R f_{i+1}
//! n_i = N_i + R n_{i+1} + r_i × f_i
//! τ_i = zᵀ n_i (revolute, torque about z_{i−1}),   τ_i = zᵀ f_i (prismatic, force along z_{i−1})
//! ```
//!
//! **End-effector wrench.** `F_e = (f_e, μ_e)` is the wrench that the end-effector
//! **exerts on the environment**: force `f_e` and moment `μ_e` about the origin `O_n` of
//! frame `n`, both in the **base** frame. The environment pushes back with `−F_e`, so the
//! recursion starts from `f_{n+1} = ⁿR_0 f_e`, `n_{n+1} = ⁿR_0 μ_e`, and
//! `NE_0(q, 0, 0; F_e) = Jᵀ(q) F_e` with `J` the geometric Jacobian of `O_n` (linear rows
//! first, [`crate::kinematics::jacobian`]): the torque the motors must deliver to push
//! with `F_e` while at rest.

use super::body::{lift, InertialParameters, LinkInertia};
use super::link_frame::{DhConstants, LinkFrame};
use super::robot::{Robot, RobotConstants};
use crate::chain::Joint;
use crate::error::{ensure_finite, ensure_len, Result};
use crate::scalar::Real;
use crate::vec3::{Mat3, Vec3};

/// Which gravity the recursion uses (`NE` vs `NE_0` of the exam).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Gravity {
    /// No gravity: `NE_0`.
    Off,
    /// The robot's gravity vector: `NE`.
    On,
    /// Another gravity vector (base frame, m/s²).
    Custom([f64; 3]),
}

impl Gravity {
    /// The gravity vector in the base frame.
    pub fn vector(self, robot: &Robot) -> [f64; 3] {
        match self {
            Gravity::Off => [0.0; 3],
            Gravity::On => robot.gravity(),
            Gravity::Custom(g) => g,
        }
    }
}

/// The wrench the end-effector exerts on the environment: force and moment about the
/// origin of frame `n`, both in base-frame coordinates.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Wrench {
    /// `f_e` (N).
    pub force: [f64; 3],
    /// `μ_e` about `O_n` (N·m).
    pub moment: [f64; 3],
}

impl Wrench {
    /// From the 6-vector `(f_e, μ_e)`, linear part first as in the Jacobian.
    pub fn from_slice(w: &[f64]) -> Result<Wrench> {
        ensure_len("wrench (f, μ)", 6, w.len())?;
        ensure_finite("wrench", w)?;
        Ok(Wrench {
            force: [w[0], w[1], w[2]],
            moment: [w[3], w[4], w[5]],
        })
    }
}

/// Velocity and acceleration state of link `i` in frame `i` after the forward recursion.
#[derive(Clone, Copy, Debug)]
pub(crate) struct LinkMotion<T> {
    pub frame: LinkFrame<T>,
    /// `ω_i`.
    pub omega: Vec3<T>,
    /// `ω̇_i`.
    pub domega: Vec3<T>,
    /// `a_i`: acceleration of `O_i`, including `−g`.
    pub acc: Vec3<T>,
}

/// The forward recursion of the module documentation; `dq`/`ddq` = `None` means zero
/// (both `None`: the robot is at rest and only `−g` is propagated).
/// Returns `⁰R_n` (needed to express an end-effector wrench in frame `n`) when
/// `track_base_rot`, the identity otherwise.
pub(crate) fn forward_recursion<T: Real>(
    dh: &[DhConstants],
    q: &[T],
    dq: Option<&[T]>,
    ddq: Option<&[T]>,
    gravity: [f64; 3],
    track_base_rot: bool,
    out: &mut Vec<LinkMotion<T>>,
) -> Mat3<T> {
    out.clear();
    let zero = T::from(0.0);
    let (mut omega, mut domega) = (Vec3::zero(), Vec3::zero());
    let mut acc = Vec3::lift(Vec3(gravity.map(|g| -g)));
    let mut base_rot = Mat3::identity();
    let at_rest = dq.is_none() && ddq.is_none();
    for (i, link) in dh.iter().enumerate() {
        let frame = LinkFrame::new(link, q[i]);
        let (rot, r, z) = (frame.rot, frame.r, frame.axis);
        let qd = dq.map_or(zero, |v| v[i]);
        let qdd = ddq.map_or(zero, |v| v[i]);
        let acc_prev = rot.tr_mul(acc);
        if at_rest {
            // ω = ω̇ = 0 throughout, only the base acceleration −g propagates
            acc = acc_prev;
        } else {
            let omega_prev = rot.tr_mul(omega);
            let domega_prev = rot.tr_mul(domega);
            match link.joint {
                Joint::Revolute => {
                    omega = omega_prev + z.scale(qd);
                    domega = domega_prev + z.scale(qdd) + omega_prev.cross(z).scale(qd);
                    acc = acc_prev + domega.cross(r) + omega.cross(omega.cross(r));
                }
                Joint::Prismatic => {
                    omega = omega_prev;
                    domega = domega_prev;
                    acc = acc_prev
                        + domega.cross(r)
                        + omega.cross(omega.cross(r))
                        + omega.cross(z).scale(qd + qd)
                        + z.scale(qdd);
                }
            }
        }
        if track_base_rot {
            base_rot = base_rot * rot;
        }
        out.push(LinkMotion {
            frame,
            omega,
            domega,
            acc,
        });
    }
    base_rot
}

/// Force `F_i` and moment `N_i` about `O_i` (frame `i`) needed to move link `i`.
#[inline]
pub(crate) fn link_wrench<T: Real>(p: &LinkInertia<T>, s: &LinkMotion<T>) -> (Vec3<T>, Vec3<T>) {
    let h = p.first_moment;
    let force = s.acc.scale(p.mass) + s.domega.cross(h) + s.omega.cross(s.omega.cross(h));
    let i_omega = p.inertia_origin * s.omega;
    let moment = p.inertia_origin * s.domega + s.omega.cross(i_omega) + h.cross(s.acc);
    (force, moment)
}

/// Joint effort of a wrench `(f, n)` (frame `i`, moment about `O_{i−1}`) on joint `i`.
#[inline]
pub(crate) fn joint_effort<T: Real>(joint: Joint, axis: Vec3<T>, f: Vec3<T>, n: Vec3<T>) -> T {
    match joint {
        Joint::Revolute => axis.dot(n),
        Joint::Prismatic => axis.dot(f),
    }
}

/// The backward recursion over motions already computed; writes `τ` into `tau`.
/// `at_rest` (all `ω`, `ω̇` zero) skips the velocity terms of the link wrenches.
pub(crate) fn backward_recursion<T: Real>(
    dh: &[DhConstants],
    parameters: &[InertialParameters],
    motion: &[LinkMotion<T>],
    tip: (Vec3<T>, Vec3<T>),
    at_rest: bool,
    tau: &mut [T],
) {
    // (f, n): wrench on the next link in the current frame; n about the current origin.
    let (mut f, mut n) = tip;
    let mut child_rot = Mat3::identity();
    for i in (0..motion.len()).rev() {
        let s = &motion[i];
        let p = lift(&parameters[i]);
        let (force, moment) = if at_rest {
            // ω = ω̇ = 0: F = m a, N = h × a
            (s.acc.scale(p.mass), p.first_moment.cross(s.acc))
        } else {
            link_wrench(&p, s)
        };
        f = force + child_rot * f;
        n = moment + child_rot * n + s.frame.r.cross(f);
        tau[i] = joint_effort(dh[i].joint, s.frame.axis, f, n);
        child_rot = s.frame.rot;
    }
}

/// `NE` without any checks (lengths must be `n`).
pub(crate) fn rnea_unchecked<T: Real>(
    robot: &Robot,
    q: &[T],
    dq: Option<&[T]>,
    ddq: Option<&[T]>,
    gravity: [f64; 3],
    wrench: Option<&Wrench>,
) -> Vec<T> {
    let n = robot.dof();
    let dh = robot.dh();
    let mut motion = Vec::with_capacity(n);
    let base_rot = forward_recursion(
        dh,
        q,
        dq,
        ddq,
        gravity,
        wrench.is_some(),
        &mut motion,
    );
    let tip = match wrench {
        None => (Vec3::zero(), Vec3::zero()),
        Some(w) => (
            base_rot.tr_mul(Vec3::lift(Vec3(w.force))),
            base_rot.tr_mul(Vec3::lift(Vec3(w.moment))),
        ),
    };
    let mut tau = vec![T::from(0.0); n];
    let at_rest = dq.is_none() && ddq.is_none();
    backward_recursion(
        dh,
        robot.inertial_parameters(),
        &motion,
        tip,
        at_rest,
        &mut tau,
    );
    tau
}

/// Recursive Newton–Euler `τ = NE_α(q, q̇, q̈; F_e)` on any [`Real`] scalar (run it on
/// dual numbers for exact derivatives). See the module documentation for the formulas and
/// the sign of the wrench. Only the lengths are checked.
pub fn rnea<T: Real>(
    robot: &Robot,
    q: &[T],
    dq: &[T],
    ddq: &[T],
    gravity: Gravity,
    wrench: Option<&Wrench>,
) -> Result<Vec<T>> {
    let n = robot.dof();
    ensure_len("q", n, q.len())?;
    ensure_len("q̇", n, dq.len())?;
    ensure_len("q̈", n, ddq.len())?;
    Ok(rnea_unchecked(
        robot,
        q,
        Some(dq),
        Some(ddq),
        gravity.vector(robot),
        wrench,
    ))
}

/// Validated `f64` inverse dynamics `τ = M(q) q̈ + c(q, q̇) + g(q) + Jᵀ(q) F_e` (the
/// gravity term is absent with [`Gravity::Off`]). Lengths and finiteness are checked.
pub fn inverse_dynamics(
    robot: &Robot,
    q: &[f64],
    dq: &[f64],
    ddq: &[f64],
    gravity: Gravity,
    wrench: Option<&Wrench>,
) -> Result<Vec<f64>> {
    let chain = robot.chain();
    chain.check_joints("q", q)?;
    chain.check_joints("q̇", dq)?;
    chain.check_joints("q̈", ddq)?;
    ensure_finite("gravity", &gravity.vector(robot))?;
    if let Some(w) = wrench {
        ensure_finite("wrench force", &w.force)?;
        ensure_finite("wrench moment", &w.moment)?;
    }
    rnea(robot, q, dq, ddq, gravity, wrench)
}

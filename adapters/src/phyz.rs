//! `phyz-rigid` 0.4 adapter: the contract's [`Dynamics`] answered by phyz's Featherstone
//! algorithms (`rnea`, `crba`, `point_jacobian`, `body_angular_jacobian`, `kinetic_energy`,
//! `potential_energy`) on a phyz [`Model`] built from the contract's standard-DH [`Robot`].
//!
//! # Translation (see `docs/adapters/phyz-rigid.md`)
//!
//! DH: `F_i = F_{i−1} · Rz(θ_i) Tz(d_i) · Tx(a_i) Rx(α_i)`, joint `i` about/along `z_{i−1}`.
//! phyz: body `i` hangs from its parent through a constant placement `T_i` followed by the
//! joint motion about/along the joint frame's `z`: `B_i = B_{i−1} · T_i · J_i(q_i)`,
//! `J = Rz(q)` (revolute) or `Tz(q)` (prismatic). Choosing the body frame
//!
//! ```text
//! B_i = F_{i−1} · Rz(θ_i) Tz(d_i),   so   F_i = B_i · L_i,   L_i = Tx(a_i) Rx(α_i),
//! ```
//!
//! gives (`Rz` and `Tz` commute) `T_i = L_{i−1} · Rz(θ⁰_i) Tz(d⁰_i)`, with `L_0 = 𝟙` and
//! `θ⁰, d⁰` the DH row's constant `theta`, `d` (the offset of the joint variable, or the
//! full value of the other parameter).
//!
//! A pose `(R, p)` (child axes and origin in the parent) is phyz's Plücker transform
//! `SpatialTransform { rot: Rᵀ, pos: p }` (parent→child coordinate map, child origin in
//! parent coordinates). The link inertia given in `F_i` (COM `c`, barycentric `I_c`) is,
//! in `B_i`: COM `p_L + R_L c`, barycentric inertia `R_L I_c R_Lᵀ` (`L_i = (R_L, p_L)`);
//! phyz's `SpatialInertia` is about the COM too. Spatial vectors are angular-first in
//! phyz; the contract's Jacobian is linear-first: `J = [J_p(O_n); J_ω]`, base frame.
//!
//! Gravity: `Model::gravity` is the gravity vector itself (phyz's `rnea` uses the
//! `a_0 = −g` trick internally), so it is `robot.gravity()`, or `0` for `NE₀`.
//!
//! Wrench: phyz's `rnea` takes no external force. The end effector exerting
//! `F_e = (f_e, μ_e)` on the environment (moment about `O_n`) is loaded by `−F_e`, which
//! the joints must balance: `τ = rnea(q, q̇, q̈) + J(q)ᵀ F_e`, with phyz's own Jacobian.

use faer::Mat;
use oracle::chain::DhLink;
use oracle::dynamics::{RigidBody, Robot};
use phyz_math::{DMat, DVec, Mat3, SpatialInertia, SpatialTransform, SpatialTransformExt, Vec3};
use phyz_model::{Model, ModelBuilder, State};
use properties::contract::{Answer, Dynamics, EnergyDecrease, Ex2Model, Redundancy, Unavailable};

/// The published crate `phyz-rigid` 0.4.0 as a submission (Dynamics only).
#[derive(Clone, Copy, Debug, Default)]
pub struct PhyzRigid;

/// Rigid poses and the DH → Featherstone placements.
pub mod placement {
    use super::*;

    /// A rigid pose: `rot` has the child's axes as columns (in the parent), `pos` is the
    /// child's origin in parent coordinates.
    #[derive(Clone, Copy, Debug)]
    pub struct Pose {
        pub rot: Mat3,
        pub pos: Vec3,
    }

    impl Pose {
        pub fn identity() -> Self {
            Pose { rot: Mat3::identity(), pos: Vec3::zeros() }
        }
        /// `self · other`.
        pub fn then(&self, other: &Pose) -> Pose {
            Pose { rot: self.rot.mul_mat(&other.rot), pos: self.pos + self.rot.mul_vec(other.pos) }
        }
        /// phyz's Plücker transform parent→child: `rot = Rᵀ`, `pos = p`.
        pub fn plucker(&self) -> SpatialTransform {
            SpatialTransform::new(self.rot.transpose(), self.pos)
        }
    }

    /// `Rz(θ)`.
    pub fn rot_z(theta: f64) -> Pose {
        Pose { rot: Mat3::rotation_z(theta), pos: Vec3::zeros() }
    }
    /// `Rx(α)`.
    pub fn rot_x(alpha: f64) -> Pose {
        Pose { rot: Mat3::rotation_x(alpha), pos: Vec3::zeros() }
    }
    /// `Tx(a)`.
    pub fn trans_x(a: f64) -> Pose {
        Pose { rot: Mat3::identity(), pos: Vec3::new(a, 0.0, 0.0) }
    }
    /// `Tz(d)`.
    pub fn trans_z(d: f64) -> Pose {
        Pose { rot: Mat3::identity(), pos: Vec3::new(0.0, 0.0, d) }
    }

    /// `L_i = Tx(a_i) Rx(α_i)`: DH frame `i` in body frame `B_i`.
    pub fn link_offset(link: &DhLink) -> Pose {
        trans_x(link.a).then(&rot_x(link.alpha))
    }

    /// `Rz(θ⁰_i) Tz(d⁰_i)`: the constant part of `Rz(θ_i) Tz(d_i)`.
    pub fn joint_constant(link: &DhLink) -> Pose {
        rot_z(link.theta).then(&trans_z(link.d))
    }

    /// `T_i = L_{i−1} · Rz(θ⁰_i) Tz(d⁰_i)` for every link (`L_0 = 𝟙`).
    pub fn tree(links: &[DhLink]) -> Vec<Pose> {
        let previous = std::iter::once(Pose::identity()).chain(links.iter().map(link_offset));
        previous.zip(links).map(|(l, link)| l.then(&joint_constant(link))).collect()
    }
}

/// Link inertia moved from DH frame `i` to body frame `B_i`.
pub mod inertia {
    use super::*;

    fn mat3(m: &[[f64; 3]; 3]) -> Mat3 {
        Mat3::new(m[0][0], m[0][1], m[0][2], m[1][0], m[1][1], m[1][2], m[2][0], m[2][1], m[2][2])
    }

    /// With `L_i = (R, p)`: COM `p + R c`, barycentric inertia `R I_c Rᵀ`.
    pub fn in_body_frame(body: &RigidBody, link: &DhLink) -> SpatialInertia {
        let l = super::placement::link_offset(link);
        let [x, y, z] = body.com;
        let com = l.pos + l.rot.mul_vec(Vec3::new(x, y, z));
        let ic = l.rot.mul_mat(&mat3(&body.inertia)).mul_mat(&l.rot.transpose());
        SpatialInertia::new(body.mass, com, ic)
    }
}

/// The phyz model of `robot`, with gravity `robot.gravity()` or none; the crate's fatal
/// validation issues are errors.
pub fn model(robot: &Robot, gravity: bool) -> Answer<Model> {
    let links = robot.chain().links();
    let g = if gravity { robot.gravity() } else { [0.0; 3] };
    let mut builder = ModelBuilder::new().gravity(Vec3::new(g[0], g[1], g[2]));
    for (i, ((link, body), t)) in links.iter().zip(robot.bodies()).zip(placement::tree(links)).enumerate() {
        let (name, parent, x, inertia) = (format!("link{}", i + 1), i as i32 - 1, t.plucker(), inertia::in_body_frame(body, link));
        builder = match link.joint {
            oracle::chain::Joint::Revolute => builder.add_revolute_body(&name, parent, x, inertia),
            oracle::chain::Joint::Prismatic => builder.add_prismatic_body(&name, parent, x, Vec3::new(0.0, 0.0, 1.0), inertia),
        };
    }
    let model = builder.build();
    let fatal = model.fatal_issues();
    if fatal.is_empty() {
        Ok(model)
    } else {
        Err(Unavailable::Failed(format!("phyz rejects the model: {}", fatal.iter().map(|i| i.to_string()).collect::<Vec<_>>().join("; "))))
    }
}

fn joint_vector(what: &str, n: usize, v: &[f64]) -> Answer<DVec> {
    if v.len() != n || v.iter().any(|x| !x.is_finite()) {
        return Err(Unavailable::Failed(format!("{what} must have {n} finite entries, got {v:?}")));
    }
    Ok(DVec::from_slice(v))
}

/// phyz's state at `(q, q̇)`.
pub fn state(model: &Model, q: &[f64], dq: &[f64]) -> Answer<State> {
    let mut s = model.default_state();
    s.q = joint_vector("q", model.nq, q)?;
    s.v = joint_vector("q̇", model.nv, dq)?;
    Ok(s)
}

fn to_faer(m: &DMat) -> Mat<f64> {
    Mat::from_fn(m.nrows(), m.ncols(), |r, c| m.get(r, c))
}

/// `τ = rnea(q, q̇, q̈)` of phyz (with the model's gravity).
fn rnea(robot: &Robot, q: &[f64], dq: &[f64], ddq: &[f64], gravity: bool) -> Answer<Vec<f64>> {
    let m = model(robot, gravity)?;
    let s = state(&m, q, dq)?;
    let a = joint_vector("q̈", m.nv, ddq)?;
    Ok(phyz_rigid::rnea(&m, &s, &a).into_vec())
}

/// `J = [J_p(O_n); J_ω(link n)]` (6×n, base frame) from phyz's point and angular Jacobians,
/// `O_n = B_n · (a_n, 0, 0)`.
fn geometric_jacobian(robot: &Robot, m: &Model, s: &State) -> Mat<f64> {
    let n = m.nv;
    let (xforms, _) = phyz_rigid::forward_kinematics(m, s);
    let a_n = robot.chain().links()[n - 1].a;
    let tip = xforms[n - 1].body_to_world_point(Vec3::new(a_n, 0.0, 0.0));
    let linear = phyz_rigid::point_jacobian(m, &xforms, n - 1, tip);
    let angular = phyz_rigid::body_angular_jacobian(m, &xforms, n - 1);
    Mat::from_fn(6, n, |r, c| if r < 3 { linear.get(r, c) } else { angular.get(r - 3, c) })
}

impl Dynamics for PhyzRigid {
    /// `rnea(q, q̇, q̈) + Jᵀ F_e` (gravity in the model only when `gravity`).
    fn inverse_dynamics(&self, robot: &Robot, q: &[f64], dq: &[f64], ddq: &[f64], gravity: bool, wrench: Option<[f64; 6]>) -> Answer<Vec<f64>> {
        let mut tau = rnea(robot, q, dq, ddq, gravity)?;
        if let Some(f) = wrench {
            let j = self.jacobian(robot, q)?;
            for (c, t) in tau.iter_mut().enumerate() {
                *t += (0..6).map(|r| j[(r, c)] * f[r]).sum::<f64>();
            }
        }
        Ok(tau)
    }
    /// `crba`.
    fn inertia_matrix(&self, robot: &Robot, q: &[f64]) -> Answer<Mat<f64>> {
        let m = model(robot, false)?;
        let s = state(&m, q, &vec![0.0; m.nv])?;
        Ok(to_faer(&phyz_rigid::crba(&m, &s)))
    }
    /// `rnea(q, q̇, 0)` without gravity.
    fn velocity_terms(&self, robot: &Robot, q: &[f64], dq: &[f64]) -> Answer<Vec<f64>> {
        rnea(robot, q, dq, &vec![0.0; q.len()], false)
    }
    /// `rnea(q, 0, 0)` with gravity.
    fn gravity_terms(&self, robot: &Robot, q: &[f64]) -> Answer<Vec<f64>> {
        let zero = vec![0.0; q.len()];
        rnea(robot, q, &zero, &zero, true)
    }
    fn jacobian(&self, robot: &Robot, q: &[f64]) -> Answer<Mat<f64>> {
        let m = model(robot, false)?;
        let s = state(&m, q, &vec![0.0; m.nv])?;
        Ok(geometric_jacobian(robot, &m, &s))
    }
    /// `(kinetic_energy, potential_energy)`: `½ q̇ᵀ M q̇` and `−Σ m_i gᵀ p_ci`.
    fn energy(&self, robot: &Robot, q: &[f64], dq: &[f64]) -> Answer<(f64, f64)> {
        let m = model(robot, true)?;
        let s = state(&m, q, dq)?;
        Ok((phyz_rigid::kinetic_energy(&m, &s), phyz_rigid::potential_energy(&m, &s)))
    }
}

impl Redundancy for PhyzRigid {}
impl Ex2Model for PhyzRigid {}
impl EnergyDecrease for PhyzRigid {}

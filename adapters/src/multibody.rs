//! Adapter from the grading contract to [`multibody_dynamics`] 0.4.2 (GPL-3.0, used only by
//! this unpublished test member).
//!
//! # Translation of a standard-DH chain
//!
//! The crate models a tree of bodies; body `i` has the pose `h_i = H_i · X_i(q_i)` relative to
//! its parent (`H_i` the fixed "offset matrix", `X_i` the joint motion `Rot_axis(q)` or
//! `Trans_axis(q)` about/along an axis of body `i`'s own frame), spatial vectors ordered
//! `[linear; angular]` in body coordinates, and a 6×6 body mass matrix
//! `[[m 𝟙, −m [r]×], [m [r]×, I_O]]` with `r` the centre of mass and `I_O` the inertia about
//! the **body-frame origin** (the crate's own `mass_matrix` test builds `I_O = I_c − m [r]×²`).
//!
//! A DH link `A_i = Rz(θ_i) Tz(d_i) · Tx(a_i) Rx(α_i)` has its joint motion *first*, so the
//! crate's body frame `B_i` is not the DH frame `i` but the frame after the joint part:
//!
//! ```text
//! B_i = F_{i−1} · Rz(θ_i) Tz(d_i)          F_i = B_i · E_i,   E_i = Tx(a_i) Rx(α_i)
//! H_i = E_{i−1} · Rz(θ_off) Tz(d)   (E_0 = 𝟙),   X_i = Rz(q_i) (revolute) / Tz(q_i) (prismatic)
//! ```
//!
//! (`θ_off`, `d` are the DH row's `theta`, `d`; `Rz` and `Tz` commute, so `H_i X_i(q_i)` is
//! `E_{i−1} Rz(θ_i) Tz(d_i)` for both joint kinds.) Joint `i` is the crate's
//! `Revolute(Axis::Z)` / `Prismatic(Axis::Z)`, i.e. about/along `z_{i−1}` as in DH.
//!
//! Body `i`'s data given in frame `i` are moved to `B_i`: `r = a_i x̂ + Rx(α_i) ⁱr_c`,
//! `I_c^B = Rx(α_i) ⁱI_c Rx(α_i)ᵀ`, `I_O = I_c^B + m (rᵀr 𝟙 − r rᵀ)`.
//!
//! # Contract methods
//!
//! - `inverse_dynamics`: `generalized_newton_euler(conf, q̇, q̇, q̈, loads, η = 0)`; gravity is
//!   the crate's `Environment::gravity` = the robot's vector (base frame, the crate applies
//!   the weight `m g` as a body force) or zero. The end-effector wrench goes through the
//!   crate's `rigid_body_forces` argument, which `generalized_newton_euler` **adds** to the
//!   wrench each body needs (so it is a load the body exerts on the environment, the
//!   contract's sign): column `n` is `Ad(E_n⁻¹)ᵀ (⁰R_nᵀ f_e; ⁰R_nᵀ μ_e)`, the wrench moved
//!   from `O_n` (frame `n`) to `B_n`.
//! - `inertia_matrix`: `compute_mass_matrix` (composite rigid bodies).
//! - `gravity_terms`: `NE(q, 0, 0)` with gravity; `velocity_terms`: `NE₀(q, q̇, 0)`.
//! - `jacobian`: `compute_jacobian(conf, n−1)` is the body Jacobian of `B_n` (in `B_n`,
//!   `[linear; angular]`); `J = diag(⁰R_n, ⁰R_n) · Ad(E_n⁻¹) · J_B`.
//! - `energy`: `T = ½ q̇ᵀ M q̇` with the crate's `M`, `U = −Σ m_i gᵀ p_ci` with the crate's
//!   body poses (`compute_body_configurations`) — the crate has no energy function.
//! - `factorization`: not implemented (the crate has no `C(q, q̇)`).
//!
//! The crate's models are const-generic (`MultiBody<NUM_BODIES, NUM_DOFS>`): chains of
//! `1..=`[`MAX_DOF`] joints are dispatched to monomorphised models, longer ones answer
//! `Err(Unavailable::Failed(..))`, as do inputs of the wrong length or non-finite inputs.

use faer::Mat;
use multibody_dynamics::math_functions::Ad_inv;
use multibody_dynamics::multibody::{Axis, Environment, JointType, LinkProperties, MultiBody, MultiBodyConfig, Topology};
use nalgebra::{Isometry3, Matrix3, Point3, SMatrix, SVector, Translation3, UnitQuaternion, Vector3, Vector6};
use oracle::chain::{DhLink, Joint};
use oracle::dynamics::Robot;
use properties::contract::{Answer, Dynamics, EnergyDecrease, Ex2Model, Redundancy, Unavailable};

/// Longest chain the adapter dispatches to the crate's const-generic models.
pub const MAX_DOF: usize = 8;

/// `multibody_dynamics` 0.4.2 as a submission (Dynamics only; the other contracts are
/// "not implemented").
#[derive(Clone, Copy, Debug, Default)]
pub struct MultibodyDynamics;

impl Redundancy for MultibodyDynamics {}
impl Ex2Model for MultibodyDynamics {}
impl EnergyDecrease for MultibodyDynamics {}

fn failed(why: impl Into<String>) -> Unavailable {
    Unavailable::Failed(why.into())
}

fn rot(axis: &nalgebra::Unit<Vector3<f64>>, angle: f64) -> Isometry3<f64> {
    Isometry3::from_parts(Translation3::identity(), UnitQuaternion::from_axis_angle(axis, angle))
}

/// `E_i = Tx(a_i) Rx(α_i)`: the pose of DH frame `i` in the crate's body frame `B_i`.
pub fn distal(link: &DhLink) -> Isometry3<f64> {
    Isometry3::from_parts(Translation3::new(link.a, 0.0, 0.0), UnitQuaternion::identity()) * rot(&Vector3::x_axis(), link.alpha)
}

/// `Rz(θ) Tz(d)` with the row's fixed `θ`, `d` (the joint offsets): the joint-independent
/// part of `Rz(θ_i) Tz(d_i)`.
pub fn proximal(link: &DhLink) -> Isometry3<f64> {
    rot(&Vector3::z_axis(), link.theta) * Isometry3::from_parts(Translation3::new(0.0, 0.0, link.d), UnitQuaternion::identity())
}

/// The crate's offset matrices `H_i = E_{i−1} Rz(θ_off) Tz(d)` (`E_0 = 𝟙`).
pub fn offset_matrices(robot: &Robot) -> Vec<Isometry3<f64>> {
    let links = robot.chain().links();
    (0..links.len())
        .map(|i| {
            let before = if i == 0 { Isometry3::identity() } else { distal(&links[i - 1]) };
            before * proximal(&links[i])
        })
        .collect()
}

/// Mass, centre of mass and inertia about the origin of the crate's body frame `B_i`
/// (`r = E_i ⁱr_c`, `I_O = R ⁱI_c Rᵀ + m (rᵀr 𝟙 − r rᵀ)`, `R = Rx(α_i)`).
pub fn body_properties(robot: &Robot) -> Vec<(f64, Vector3<f64>, Matrix3<f64>)> {
    robot
        .chain()
        .links()
        .iter()
        .zip(robot.bodies())
        .map(|(link, body)| {
            let e = distal(link);
            let r = (e * Point3::from(body.com)).coords;
            let rm = e.rotation.to_rotation_matrix().into_inner();
            let ic = Matrix3::from_fn(|i, j| body.inertia[i][j]);
            let io = rm * ic * rm.transpose() + body.mass * (r.dot(&r) * Matrix3::identity() - r * r.transpose());
            (body.mass, r, io)
        })
        .collect()
}

/// The crate's model of `robot` with gravity `gravity` (base frame), and its tip transform
/// `E_n`.
struct Model<const N: usize> {
    mb: MultiBody<N, N>,
    tip: Isometry3<f64>,
}

fn model<const N: usize>(robot: &Robot, gravity: [f64; 3]) -> Answer<Model<N>> {
    let links = robot.chain().links();
    let joint_types = links
        .iter()
        .map(|l| match l.joint {
            Joint::Revolute => JointType::Revolute(Axis::Z),
            Joint::Prismatic => JointType::Prismatic(Axis::Z),
        })
        .collect();
    let link_props = body_properties(robot)
        .into_iter()
        .map(|(m, r, io)| LinkProperties { mass: Some(m), r_com: Some(r), inertia3: Some(io), ..LinkProperties::default() })
        .collect();
    let cfg = MultiBodyConfig::<N, N> {
        topology: Topology { offset_matrices: offset_matrices(robot), joint_types, parent: (0..N as u16).collect() },
        link_props: Some(link_props),
        env: Environment { gravity: Vector3::from(gravity), ..Environment::default() },
    };
    let mb = MultiBody::from_config(cfg).map_err(|e| failed(format!("multibody_dynamics rejected the model: {e}")))?;
    Ok(Model { mb, tip: distal(&links[N - 1]) })
}

impl<const N: usize> Model<N> {
    fn conf(&self, q: &[f64]) -> Answer<Vec<Isometry3<f64>>> {
        self.mb
            .try_minimal_to_homogeneous_configuration(&Vec::<Isometry3<f64>>::new(), &SVector::<f64, N>::from_column_slice(q))
            .map_err(|e| failed(format!("multibody_dynamics rejected q: {e}")))
    }
    /// Pose of DH frame `n` in the base: `g_n E_n`.
    fn tip_pose(&self, conf: &[Isometry3<f64>]) -> Isometry3<f64> {
        self.mb.compute_body_configurations(conf)[N - 1] * self.tip
    }
}

fn ne<const N: usize>(robot: &Robot, q: &[f64], dq: &[f64], ddq: &[f64], gravity: [f64; 3], wrench: Option<[f64; 6]>) -> Answer<Vec<f64>> {
    let m = model::<N>(robot, gravity)?;
    let conf = m.conf(q)?;
    let mut loads = SMatrix::<f64, 6, N>::zeros();
    if let Some(w) = wrench {
        let rt = m.tip_pose(&conf).rotation.inverse();
        let f = rt * Vector3::new(w[0], w[1], w[2]);
        let mu = rt * Vector3::new(w[3], w[4], w[5]);
        let at_tip = Vector6::new(f[0], f[1], f[2], mu[0], mu[1], mu[2]);
        loads.set_column(N - 1, &(Ad_inv(&m.tip).transpose() * at_tip));
    }
    let mu = SVector::<f64, N>::from_column_slice(dq);
    let sigma = SVector::<f64, N>::from_column_slice(ddq);
    let tau = m.mb.generalized_newton_euler(&conf, &mu, &mu, &sigma, move |_: &[Vector6<f64>], _: &[Vector6<f64>]| loads, &SVector::<f64, N>::zeros());
    Ok(tau.iter().copied().collect())
}

fn mass_matrix<const N: usize>(robot: &Robot, q: &[f64]) -> Answer<Mat<f64>> {
    let m = model::<N>(robot, [0.0; 3])?;
    let mm = m.mb.compute_mass_matrix(&m.conf(q)?);
    Ok(Mat::from_fn(N, N, |i, j| mm[(i, j)]))
}

fn jacobian<const N: usize>(robot: &Robot, q: &[f64]) -> Answer<Mat<f64>> {
    let m = model::<N>(robot, [0.0; 3])?;
    let conf = m.conf(q)?;
    let jb = m.mb.compute_jacobian(&conf, N - 1);
    let jf = Ad_inv(&m.tip) * jb;
    let r = m.tip_pose(&conf).rotation.to_rotation_matrix().into_inner();
    let lin = r * jf.fixed_rows::<3>(0);
    let ang = r * jf.fixed_rows::<3>(3);
    Ok(Mat::from_fn(6, N, |i, j| if i < 3 { lin[(i, j)] } else { ang[(i - 3, j)] }))
}

fn energy<const N: usize>(robot: &Robot, q: &[f64], dq: &[f64]) -> Answer<(f64, f64)> {
    let m = model::<N>(robot, robot.gravity())?;
    let conf = m.conf(q)?;
    let v = SVector::<f64, N>::from_column_slice(dq);
    let kinetic = 0.5 * (v.transpose() * m.mb.compute_mass_matrix(&conf) * v)[(0, 0)];
    let g = Vector3::from(robot.gravity());
    let poses = m.mb.compute_body_configurations(&conf);
    let potential = -body_properties(robot).iter().zip(&poses).map(|((mass, r, _), pose)| mass * g.dot(&(pose * Point3::from(*r)).coords)).sum::<f64>();
    Ok((kinetic, potential))
}

/// Checks the lengths (`n`) and finiteness of the joint vectors, and `1 ≤ n ≤ MAX_DOF`.
fn validate(robot: &Robot, vectors: &[(&str, &[f64])]) -> Answer<()> {
    let n = robot.dof();
    if n == 0 || n > MAX_DOF {
        return Err(failed(format!("the adapter supports 1..={MAX_DOF} joints, the robot has {n}")));
    }
    for (what, v) in vectors {
        if v.len() != n {
            return Err(failed(format!("{what} has {} entries, the robot {n} joints", v.len())));
        }
        if let Some(x) = v.iter().find(|x| !x.is_finite()) {
            return Err(failed(format!("{what} has a non-finite entry {x}")));
        }
    }
    Ok(())
}

/// `$f::<n>(args)` for the robot's number of joints `n ∈ 1..=MAX_DOF`.
macro_rules! dispatch {
    ($n:expr, $f:ident ( $($arg:expr),* )) => {
        match $n {
            1 => $f::<1>($($arg),*),
            2 => $f::<2>($($arg),*),
            3 => $f::<3>($($arg),*),
            4 => $f::<4>($($arg),*),
            5 => $f::<5>($($arg),*),
            6 => $f::<6>($($arg),*),
            7 => $f::<7>($($arg),*),
            8 => $f::<8>($($arg),*),
            n => Err(failed(format!("the adapter supports 1..={MAX_DOF} joints, the robot has {n}"))),
        }
    };
}

impl Dynamics for MultibodyDynamics {
    fn inverse_dynamics(&self, robot: &Robot, q: &[f64], dq: &[f64], ddq: &[f64], gravity: bool, wrench: Option<[f64; 6]>) -> Answer<Vec<f64>> {
        validate(robot, &[("q", q), ("dq", dq), ("ddq", ddq)])?;
        if let Some(w) = &wrench {
            if w.iter().any(|x| !x.is_finite()) {
                return Err(failed("the wrench has a non-finite entry"));
            }
        }
        let g = if gravity { robot.gravity() } else { [0.0; 3] };
        dispatch!(robot.dof(), ne(robot, q, dq, ddq, g, wrench))
    }
    fn inertia_matrix(&self, robot: &Robot, q: &[f64]) -> Answer<Mat<f64>> {
        validate(robot, &[("q", q)])?;
        dispatch!(robot.dof(), mass_matrix(robot, q))
    }
    fn velocity_terms(&self, robot: &Robot, q: &[f64], dq: &[f64]) -> Answer<Vec<f64>> {
        validate(robot, &[("q", q), ("dq", dq)])?;
        let zero = vec![0.0; robot.dof()];
        dispatch!(robot.dof(), ne(robot, q, dq, &zero, [0.0; 3], None))
    }
    fn gravity_terms(&self, robot: &Robot, q: &[f64]) -> Answer<Vec<f64>> {
        validate(robot, &[("q", q)])?;
        let zero = vec![0.0; robot.dof()];
        dispatch!(robot.dof(), ne(robot, q, &zero, &zero, robot.gravity(), None))
    }
    fn jacobian(&self, robot: &Robot, q: &[f64]) -> Answer<Mat<f64>> {
        validate(robot, &[("q", q)])?;
        dispatch!(robot.dof(), jacobian(robot, q))
    }
    fn energy(&self, robot: &Robot, q: &[f64], dq: &[f64]) -> Answer<(f64, f64)> {
        validate(robot, &[("q", q), ("dq", dq)])?;
        dispatch!(robot.dof(), energy(robot, q, dq))
    }
}

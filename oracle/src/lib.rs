//! # oracle
//!
//! A reference implementation of serial-chain kinematics, redundancy resolution and
//! dynamics, built on [faer] around the Robotics 2 midterm of 24 April 2024. Conventions are
//! given once in the repository README and in the module documentation of [`chain`],
//! [`kinematics`] and [`dynamics`]: standard DH; geometric Jacobians `6×n` in the base
//! frame, **linear rows first**; inertial data of link `i` in frame `i`, inertia about the
//! centre of mass; gravity an acceleration in the base frame; the end-effector wrench is the
//! one it **exerts on the environment**. Units are SI (m, kg, s, rad, N, N·m). The validated
//! `f64` entry points return an [`OracleError`] for invalid input rather than panicking.
//!
//! | module | content |
//! | --- | --- |
//! | [`chain`] | DH rows and serial chains ([`Chain::planar`](chain::Chain::planar) for a planar nR arm) |
//! | [`kinematics`] | frames, forward kinematics, geometric Jacobians of points on links |
//! | [`clearance`] | closest point `P_m` of the skeleton to an obstacle, `H = ‖P_m − C‖ − r`, exact `∇H` |
//! | [`redundancy`] | pseudoinverse with a rank policy, null-space projector, DLS, Projected Gradient, Task Priority |
//! | [`dynamics`] | Newton–Euler, CRBA `M(q)`, `c`, `g`, Christoffel symbols and `S`, `Ṁ`, energy, forward dynamics and RK4 |
//! | [`regressor`] | the standard regressor `Y π = τ` and the base parameters |
//! | [`spec`], [`eval`] | robots as TOML or JSON files; the JSON-to-JSON `eval` entry point |
//! | [`exam`] | the four exercises of the midterm, computed from `fixtures/*.toml` |
//! | [`scalar`], [`vec3`] | the `f64`/dual-number scalar of the recursions; fixed-size 3-vectors and 3×3 matrices |
//!
//! The data types — chains, bodies, robots, obstacles, [`Vec3`](vec3::Vec3), the scalar
//! trait [`Real`](scalar::Real), the robot schema of [`spec`], [`OracleError`] and the
//! validation of the data — are those of the grading contract, `midterm-contract` (library
//! `midterm_contract`, which holds no algorithm), re-exported here at their paths
//! (`oracle::chain::Chain`, `oracle::dynamics::Robot`, …).
//!
//! # Example: Exercise 1 by hand
//!
//! The planar 3R arm with unit links at `q₀ = (0, π/2, −π/2)`, the obstacle `C = (0, 2)`,
//! `r = 0.5`, and the PG command for `v_e = (0, 1)` m/s, with the exam's ½ on `∇H`
//! (`gradient_scale`, README "Gradient scaling") and `α₁ = 1`. [`exam::ex1::solve`] does the
//! same from `fixtures/ex1.toml`.
//!
//! ```
//! use oracle::chain::Chain;
//! use oracle::clearance::{clearance, Obstacle};
//! use oracle::faer::{Col, Scale};
//! use oracle::kinematics::{jacobian, rows};
//! use oracle::redundancy::{projected_gradient, pseudoinverse, RankPolicy};
//! use oracle::vec3::Vec3;
//! use std::f64::consts::FRAC_PI_2;
//! # fn main() -> oracle::Result<()> {
//! let round4 = |x: f64| (x * 1e4).round() / 1e4;
//!
//! let arm = Chain::planar(&[1.0, 1.0, 1.0])?;
//! let q0 = [0.0, FRAC_PI_2, -FRAC_PI_2];
//!
//! // J_e: rows x, y of the 6×3 geometric Jacobian; the exam's J_e# = [0 1/3; −1 −1/3; 1 2/3].
//! let je = rows(&jacobian(&arm, &q0)?, 0..2);
//! let je_pinv = pseudoinverse(je.as_ref())?;
//! assert!((je_pinv.matrix[(1, 0)] + 1.0).abs() < 1e-12);
//! assert!((je_pinv.matrix[(2, 1)] - 2.0 / 3.0).abs() < 1e-12);
//!
//! // P_m = (1, 1), the tip of link 2; H = √2 − ½; exact ∇H = J_mᵀ u = (−√2, −√2/2, 0).
//! let obstacle = Obstacle::new(Vec3::new(0.0, 2.0, 0.0), 0.5)?;
//! let clr = clearance(&arm, &q0, &obstacle)?;
//! assert_eq!(clr.closest.skeleton_link, 2);
//! assert!((clr.clearance - (2f64.sqrt() - 0.5)).abs() < 1e-12);
//! let grad_h = clr.gradient(&arm, &q0)?;
//!
//! // q̇_PG = J_e# v_e + α₁ (I − J_e# J_e) (½ ∇H): the exam prints (0.2155, −0.2155, 0.7845).
//! let ve = Col::from_fn(2, |i| [0.0, 1.0][i]);
//! let nabla_h = &grad_h * Scale(0.5);
//! let pg = projected_gradient(je.as_ref(), &ve, 1.0, &nabla_h, RankPolicy::default())?;
//! let dq_pg: Vec<f64> = pg.qdot.iter().map(|&x| round4(x)).collect();
//! assert_eq!(dq_pg, [0.2155, -0.2155, 0.7845]);
//! assert!((&je * &pg.qdot - &ve).norm_l2() < 1e-12); // J_e q̇_PG = v_e
//! # Ok(())
//! # }
//! ```
//!
//! # Example: a pendulum
//!
//! One revolute link of length `l` (DH `a = l`), a uniform rod of mass `m` whose centre of
//! mass is `¹r_c = (−l/2, 0, 0)` in frame 1, swinging in the vertical plane `x₀y₀` under
//! `g = (0, −g₀, 0)`: `M = m l²/3` and `τ = m l²/3 · q̈ + m g₀ l/2 · cos q`.
//!
//! ```
//! use oracle::chain::Chain;
//! use oracle::dynamics::{inertia_matrix, inverse_dynamics, Gravity, RigidBody, Robot};
//! # fn main() -> oracle::Result<()> {
//! let (l, m, g0) = (0.8, 2.0, 9.81);
//! let rod = RigidBody::with_diagonal_inertia(m, [-l / 2.0, 0.0, 0.0], 0.0, m * l * l / 12.0, m * l * l / 12.0);
//! let pendulum = Robot::new(Chain::planar(&[l])?, vec![rod], [0.0, -g0, 0.0])?;
//!
//! let (q, dq, ddq) = (0.3_f64, 0.0, 1.5);
//! let inertia = inertia_matrix(&pendulum, &[q])?;
//! assert!((inertia[(0, 0)] - m * l * l / 3.0).abs() < 1e-12);
//! let tau = inverse_dynamics(&pendulum, &[q], &[dq], &[ddq], Gravity::On, None)?;
//! assert!((tau[0] - (m * l * l / 3.0 * ddq + m * g0 * l / 2.0 * q.cos())).abs() < 1e-12);
//! # Ok(())
//! # }
//! ```
//!
//! [faer]: https://docs.rs/faer

#![deny(missing_docs)]

pub mod chain;
pub mod clearance;
pub mod dynamics;
pub mod error;
pub mod eval;
pub mod exam;
pub mod kinematics;
pub mod redundancy;
pub mod regressor;
pub mod scalar;
pub mod spec;
pub mod vec3;

pub use error::{OracleError, Result};
/// The linear-algebra crate of every matrix in the API, re-exported so that callers use the
/// same version.
pub use faer;

/// Use faer sequentially: on the small matrices of robotics its thread pool only costs time.
pub fn init() {
    faer::set_global_parallelism(faer::Par::Seq);
}

//! # oracle
//!
//! A reference implementation of serial-chain kinematics, redundancy resolution and
//! dynamics, built around the Robotics 2 midterm of 24 April 2024. Conventions (DH,
//! frames, Jacobian row order, wrench sign) are given once in the repository README and
//! in the module documentation of [`chain`], [`kinematics`] and [`dynamics`].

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
pub use faer;

/// Use faer sequentially: on the small matrices of robotics its thread pool only costs time.
pub fn init() {
    faer::set_global_parallelism(faer::Par::Seq);
}

//! # midterm-contract (library `midterm_contract`)
//!
//! The grading contract of the Robotics 2 midterm harness: what a submission implements and
//! the data it is given, without the reference implementation (`midterm-oracle`) or the
//! checks (`midterm-harness`), so that a student's hand-in depends on this crate alone.
//!
//! | item | content |
//! | --- | --- |
//! | [`Redundancy`], [`Dynamics`], [`Ex2Model`], [`EnergyDecrease`] | the four contracts; every method defaults to "not implemented" |
//! | [`Answer`], [`Unavailable`], [`Submission`] | a method's answer, why there is none, all four contracts |
//! | [`selection`] | a submission graded on some contracts only |
//! | [`chain`], [`body`], [`robot`], [`obstacle`], [`vec3`], [`scalar`] | the data: DH chains, rigid bodies, robots, obstacles, 3-vectors, the scalar |
//! | [`spec`], [`error`] | robots read from JSON; the validation of the data and its errors |
//! | [`process`] | the JSON-RPC 2.0 protocol on stdin/stdout: its server and wire format |
//!
//! Conventions: standard DH (see [`chain`]); geometric Jacobians `6×n` in the base frame,
//! **linear rows first**; inertial data of link `i` in frame `i`, inertia about the centre
//! of mass; gravity an acceleration in the base frame; the end-effector wrench is the one
//! it **exerts on the environment**. Units are SI (m, kg, s, rad, N, N·m). Matrices are
//! [faer]'s, re-exported as [`faer`] so that a submission uses the same version.
//!
//! # Example
//!
//! A submission implements the traits it covers; [`selection::Selection`] answers "not
//! implemented" for the contracts it is not graded on.
//!
//! ```
//! use midterm_contract::body::RigidBody;
//! use midterm_contract::chain::Chain;
//! use midterm_contract::robot::Robot;
//! use midterm_contract::selection::{Selected, Selection, Unselected};
//! use midterm_contract::{Answer, EnergyDecrease, Redundancy, Unavailable};
//!
//! /// Exercise 4 i) only: bang-bang, `τ_j = −T_j sign q̇_j`.
//! struct Mine;
//!
//! impl EnergyDecrease for Mine {
//!     fn fastest_energy_decrease(&self, robot: &Robot, _q: &[f64], dq: &[f64], bounds: &[f64]) -> Answer<Vec<f64>> {
//!         robot.chain().check_joints("dq", dq)?; // invalid data: `Unavailable::Failed`, by `?`
//!         Ok(dq.iter().zip(bounds).map(|(v, t)| if *v == 0.0 { 0.0 } else { -t * v.signum() }).collect())
//!     }
//! }
//!
//! // Graded on EnergyDecrease alone (the markers: Redundancy, Dynamics, Ex2Model, EnergyDecrease).
//! let graded = Selection::<_, Unselected, Unselected, Unselected, Selected>::new(Mine);
//! let arm = Chain::planar(&[1.0, 1.0]).unwrap();
//! assert_eq!(graded.end_effector_position(&arm, &[0.0, 0.0]), Err(Unavailable::NotImplemented));
//!
//! let rod = RigidBody::point_mass(1.0, [-0.5, 0.0, 0.0]);
//! let robot = Robot::new(arm, vec![rod; 2], [0.0, -9.81, 0.0]).unwrap();
//! assert_eq!(graded.fastest_energy_decrease(&robot, &[0.0; 2], &[1.0, 0.0], &[2.0, 3.0]), Ok(vec![-2.0, 0.0]));
//! assert!(matches!(graded.fastest_energy_decrease(&robot, &[0.0; 2], &[1.0], &[2.0]), Err(Unavailable::Failed(_))));
//! ```
//!
//! [faer]: https://docs.rs/faer

#![deny(missing_docs)]

pub mod body;
pub mod chain;
pub mod dynamics;
pub mod energy;
pub mod error;
pub mod ex2;
pub mod obstacle;
pub mod process;
pub mod redundancy;
pub mod robot;
pub mod scalar;
pub mod selection;
pub mod spec;
pub mod vec3;

pub use dynamics::Dynamics;
pub use energy::EnergyDecrease;
pub use error::OracleError;
pub use ex2::{Ex2Model, Ex2Parameters};
/// The linear-algebra crate of every matrix in the contract, re-exported so that a
/// submission uses the same version.
pub use faer;
pub use redundancy::{ClearanceAnswer, Redundancy};

/// Everything a submission can implement. A type graded by the harness's `grade!`
/// implements only the traits it is graded on ([`selection::Selection`] supplies the
/// others); an empty `impl Dynamics for Mine {}` also means "not implemented" for all of
/// its methods.
pub trait Submission: Redundancy + Dynamics + Ex2Model + EnergyDecrease {}

impl<T: Redundancy + Dynamics + Ex2Model + EnergyDecrease + ?Sized> Submission for T {}

/// Why a submission gave no answer.
#[derive(Clone, Debug, PartialEq)]
pub enum Unavailable {
    /// The method is not implemented (the trait's default).
    NotImplemented,
    /// The submission reported an error of its own, or its answer is unusable (a wrong
    /// shape, malformed, a crash on this input): the claim fails on this case.
    Failed(String),
    /// The submission could not be asked at all: a child process that hangs, cannot
    /// start or stopped answering, or a check whose time ran out. The check errors (it
    /// does not fail, and its case is not shrunk).
    Unanswered(String),
}

impl std::fmt::Display for Unavailable {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Unavailable::NotImplemented => write!(f, "not implemented"),
            Unavailable::Failed(why) => write!(f, "the submission reported an error: {why}"),
            Unavailable::Unanswered(why) => write!(f, "no answer: {why}"),
        }
    }
}

/// A submission's answer.
pub type Answer<T> = Result<T, Unavailable>;

/// An error of the data's validation (or of the oracle) becomes [`Unavailable::Failed`]
/// through `?`.
impl From<OracleError> for Unavailable {
    fn from(e: OracleError) -> Self {
        Unavailable::Failed(e.to_string())
    }
}

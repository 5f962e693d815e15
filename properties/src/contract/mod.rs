//! The grading contract: traits a submission implements so that the theorems and checks
//! can run against it. Every method has a default meaning "not implemented" (a value, not
//! a panic), so a partial submission compiles and earns partial credit.
//!
//! ```
//! use properties::contract::{Answer, Redundancy, Unavailable};
//! use properties::faer::{Mat, MatRef};
//! use properties::oracle::chain::Chain;
//!
//! /// Implements the pseudoinverse only (by the oracle's, for brevity).
//! struct Mine;
//!
//! impl Redundancy for Mine {
//!     fn pseudoinverse(&self, j: MatRef<'_, f64>) -> Answer<Mat<f64>> {
//!         // An oracle error becomes `Unavailable::Failed` through `?`.
//!         Ok(properties::oracle::redundancy::pseudoinverse(j)?.matrix)
//!     }
//! }
//!
//! let j = Mat::from_fn(1, 2, |_, k| [3.0, 4.0][k]); // J = [3 4]: J# = Jᵀ/25
//! let jp = Mine.pseudoinverse(j.as_ref()).unwrap();
//! assert_eq!((jp.nrows(), jp.ncols()), (2, 1));
//! assert!((jp[(1, 0)] - 0.16).abs() < 1e-15);
//!
//! let arm = Chain::planar(&[1.0, 1.0]).unwrap();
//! assert_eq!(Mine.end_effector_position(&arm, &[0.0, 0.0]), Err(Unavailable::NotImplemented));
//! ```

pub mod dynamics;
pub mod energy;
pub mod ex2;
pub mod redundancy;
pub mod selection;

pub use dynamics::Dynamics;
pub use energy::EnergyDecrease;
pub use ex2::{Ex2Model, Ex2Parameters};
pub use redundancy::{ClearanceAnswer, Redundancy};

/// Everything a submission can implement. A type graded by [`crate::grade!`] implements
/// only the traits it is graded on ([`selection::Selection`] supplies the others); an
/// empty `impl Dynamics for Mine {}` also means "not implemented" for all of its methods.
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

impl From<oracle::OracleError> for Unavailable {
    fn from(e: oracle::OracleError) -> Self {
        Unavailable::Failed(e.to_string())
    }
}

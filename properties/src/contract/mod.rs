//! The grading contract: traits a submission implements so that the theorems and checks
//! can run against it. Every method has a default meaning "not implemented" (a value, not
//! a panic), so a partial submission compiles and earns partial credit.
//!
//! The traits and the data they take are the package `midterm-contract` (library
//! `midterm_contract`), re-exported here: a hand-in depends on it alone and implements
//! `midterm_contract::Redundancy` (the same trait as `properties::contract::Redundancy`),
//! with the harness as a dev-dependency for `grade!`.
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

pub use midterm_contract::{dynamics, energy, ex2, redundancy, selection};
pub use midterm_contract::{Answer, ClearanceAnswer, Dynamics, EnergyDecrease, Ex2Model, Ex2Parameters, Redundancy, Submission, Unavailable};

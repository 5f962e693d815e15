//! Adapters from the grading contract to published dynamics crates.
//!
//! Each adapter translates the contract's standard-DH chains into the crate's own model
//! description and answers the contract's methods with the crate's algorithms; the
//! harness's Newton–Euler, inertia-matrix and Jacobian checks then compare the crate with
//! the oracle. Verdicts are in `docs/adapters/` (one file per crate) and asserted by `tests/`.

pub mod multibody;
pub mod phyz;

//! The oracle's error type: every invalid input is a value, never a panic.

use thiserror::Error;

/// Why the oracle refused to compute something.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum OracleError {
    /// A number in the input is NaN or infinite.
    #[error("non-finite value in {what}: {value}")]
    NonFinite { what: String, value: f64 },
    /// A vector or matrix has the wrong size.
    #[error("wrong shape for {what}: expected {expected}, got {got}")]
    Shape { what: String, expected: String, got: String },
    /// Physically meaningless data (negative mass, inertia violating the triangle inequality …).
    #[error("physically invalid {what}: {why}")]
    Physical { what: String, why: String },
    /// A matrix that must have full rank (or bounded condition number) does not.
    #[error(
        "{what} is singular or ill-conditioned: smallest singular value {sigma_min:.3e} \
         (largest {sigma_max:.3e}, condition bound {max_condition:.1e})"
    )]
    Singular { what: String, sigma_min: f64, sigma_max: f64, max_condition: f64 },
    /// Singular values fall between the zero tolerance and the conditioning bound, so the
    /// numerical rank is ambiguous.
    #[error(
        "{what} has an ambiguous numerical rank: singular value {sigma:.3e} lies between the \
         zero tolerance {zero_tol:.3e} and the smallest trusted value {trusted:.3e}"
    )]
    AmbiguousRank { what: String, sigma: f64, zero_tol: f64, trusted: f64 },
    /// The closest point between robot and obstacle is not unique, so `∇H` does not exist.
    #[error("closest point is not unique: {why}")]
    NonUniqueClosestPoint { why: String },
    /// A decomposition failed to converge.
    #[error("numerical failure in {what}: {why}")]
    Numerical { what: String, why: String },
    /// A fixture or JSON document could not be read.
    #[error("cannot read {what}: {why}")]
    Parse { what: String, why: String },
}

pub type Result<T> = std::result::Result<T, OracleError>;

/// Checks that every number is finite.
pub fn ensure_finite(what: &str, values: &[f64]) -> Result<()> {
    match values.iter().find(|x| !x.is_finite()) {
        Some(&value) => Err(OracleError::NonFinite { what: what.to_string(), value }),
        None => Ok(()),
    }
}

/// Checks a length.
pub fn ensure_len(what: &str, expected: usize, got: usize) -> Result<()> {
    if expected == got {
        Ok(())
    } else {
        Err(OracleError::Shape {
            what: what.to_string(),
            expected: expected.to_string(),
            got: got.to_string(),
        })
    }
}

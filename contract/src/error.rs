//! The error type of the data and of the oracle: every invalid input is a value, never a
//! panic. The checks here validate the contract's data; the oracle returns the same type.

use thiserror::Error;

/// Why the data were refused, or why the oracle refused to compute something.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum OracleError {
    /// A number in the input is NaN or infinite.
    #[error("non-finite value in {what}: {value}")]
    NonFinite {
        /// The input that holds it.
        what: String,
        /// The first non-finite entry.
        value: f64,
    },
    /// A vector or matrix has the wrong size.
    #[error("wrong shape for {what}: expected {expected}, got {got}")]
    Shape {
        /// The vector, matrix or index concerned.
        what: String,
        /// The required size (or range).
        expected: String,
        /// The size given.
        got: String,
    },
    /// Physically meaningless data (negative mass, inertia violating the triangle inequality …).
    #[error("physically invalid {what}: {why}")]
    Physical {
        /// The object refused (a link, the obstacle, the damping …).
        what: String,
        /// The violated condition, with the numbers.
        why: String,
    },
    /// A matrix that must have full rank (or bounded condition number) does not.
    #[error(
        "{what} is singular or ill-conditioned: smallest singular value {sigma_min:.3e} \
         (largest {sigma_max:.3e}, condition bound {max_condition:.1e})"
    )]
    Singular {
        /// The matrix (e.g. `task Jacobian`).
        what: String,
        /// Its smallest singular value.
        sigma_min: f64,
        /// Its largest singular value.
        sigma_max: f64,
        /// The accepted bound on `σ_max/σ_min`.
        max_condition: f64,
    },
    /// Singular values fall between the zero tolerance and the conditioning bound, so the
    /// numerical rank is ambiguous.
    #[error(
        "{what} has an ambiguous numerical rank: singular value {sigma:.3e} lies between the \
         zero tolerance {zero_tol:.3e} and the smallest trusted value {trusted:.3e}"
    )]
    AmbiguousRank {
        /// The matrix (e.g. `J_2 P_1`).
        what: String,
        /// The first singular value in the ambiguous band (for the base parameters, a
        /// ratio `|R_kk|/|R_00|` of the pivoted QR).
        sigma: f64,
        /// The zero tolerance: values at or below it are zero (`zero_rtol · s`).
        zero_tol: f64,
        /// The smallest trusted value: values at or above it are inverted
        /// (`s / max_condition`).
        trusted: f64,
    },
    /// The closest point between robot and obstacle is not unique, so `∇H` does not exist.
    #[error("closest point is not unique: {why}")]
    NonUniqueClosestPoint {
        /// The tied points and their distance, or `P_m = C`.
        why: String,
    },
    /// A computation failed: a decomposition did not converge, a result overflowed or is NaN,
    /// or a check of the result (a residual bound) was not met.
    #[error("numerical failure in {what}: {why}")]
    Numerical {
        /// The computation or result concerned.
        what: String,
        /// The reason, with the numbers.
        why: String,
    },
    /// A number outside the range in which the computation stays finite and exact to
    /// round-off (the accepted range is in the message).
    #[error("{what} = {} is out of range: accepted {range}", short(*value))]
    OutOfRange {
        /// The quantity, with its index when it is a vector entry (`v_e[1]`).
        what: String,
        /// The value given.
        value: f64,
        /// The accepted range, with its unit (`|x| ≤ 1e6 m/s`).
        range: String,
    },
    /// A fixture or JSON document could not be read.
    #[error("cannot read {what}: {why}")]
    Parse {
        /// The file name or document (never its content).
        what: String,
        /// Position, key and reason.
        why: String,
    },
}

/// The result type of the data's validation and of the oracle, with [`OracleError`].
pub type Result<T> = std::result::Result<T, OracleError>;

/// Checks that every number is finite. Inlined: the oracle's entry points call it on every input.
#[inline]
pub fn ensure_finite(what: &str, values: &[f64]) -> Result<()> {
    match values.iter().find(|x| !x.is_finite()) {
        Some(&value) => Err(OracleError::NonFinite { what: what.to_string(), value }),
        None => Ok(()),
    }
}

/// Whether `x` is written in exponent notation: `|x| ≥ 1e6` or `0 < |x| < 1e-4`.
pub fn exponent_notation(x: f64) -> bool {
    x.is_finite() && x != 0.0 && !(1e-4..1e6).contains(&x.abs())
}

/// `x` as written by a user: `0.5`, `2000`, `1e10`, `-1e-5` (exponent notation as in
/// [`exponent_notation`]): never 300 digits for a number given as `1e300`.
pub fn short(x: f64) -> String {
    if exponent_notation(x) { format!("{x:e}") } else { format!("{x}") }
}

/// Checks `min ≤ |x| ≤ max` for every value (`unit` for the message); `values[i]` is named
/// `what[i]` when there are several.
pub fn ensure_range(what: &str, values: &[f64], min: f64, max: f64, unit: &str) -> Result<()> {
    let Some((i, &value)) = values.iter().enumerate().find(|(_, x)| !(min..=max).contains(&x.abs())) else { return Ok(()) };
    let what = if values.len() > 1 { format!("{what}[{i}]") } else { what.to_string() };
    let range = if min > 0.0 { format!("{min:e} ≤ |x| ≤ {max:e} {unit}") } else { format!("|x| ≤ {max:e} {unit}") };
    Err(OracleError::OutOfRange { what, value, range: range.trim_end().to_string() })
}

/// Checks a length. Inlined: the oracle's entry points call it on every input.
#[inline]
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

//! Comparing numbers with one tolerance policy and precise messages.
//!
//! Policy: `got` matches `expected` when it is finite and `|got − expected| ≤ abs` or
//! `|got − expected| ≤ rel·max(|got|, |expected|)` ([`Tol::matches`]), with
//! `abs = rel · scale` where `scale` is the magnitude of the problem's data (e.g. the
//! largest entry of the matrices involved, at least 1). Defaults: `rel = 1e-8`.
//!
//! Overridable: the environment variable `MIDTERM_TOLERANCE` (a positive factor, default 1)
//! multiplies every tolerance of every check, e.g. `MIDTERM_TOLERANCE=100` for a class
//! whose implementations use single precision somewhere.

use faer::{Col, Mat, MatRef};
use crate::outcome::CaseError;

/// Relative and absolute tolerance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tol {
    /// Relative tolerance, a fraction of `max(|got|, |expected|)`.
    pub rel: f64,
    /// Absolute tolerance, in the units of the compared numbers.
    pub abs: f64,
}

/// The factor `MIDTERM_TOLERANCE` (default 1) applied to every tolerance. An invalid value
/// is refused by [`crate::grade::Settings::from_env`] before any check runs; reached here
/// (a test of the repository), it panics with the same message.
pub fn tolerance_factor() -> f64 {
    static FACTOR: std::sync::OnceLock<f64> = std::sync::OnceLock::new();
    *FACTOR.get_or_init(|| crate::config::tolerance_factor().unwrap_or_else(|e| panic!("{e}")))
}

impl Tol {
    /// `rel` relative, `rel · max(scale, 1)` absolute, both times [`tolerance_factor`].
    pub fn scaled(rel: f64, scale: f64) -> Self {
        let rel = rel * tolerance_factor();
        Tol { rel, abs: rel * scale.abs().max(1.0) }
    }
    /// `got` is finite and `|got − expected| ≤ abs` or `≤ rel·max(|got|, |expected|)`
    /// (approx's `relative_eq!`).
    pub fn matches(&self, got: f64, expected: f64) -> bool {
        got.is_finite() && approx::relative_eq!(got, expected, epsilon = self.abs, max_relative = self.rel)
    }
}

impl Default for Tol {
    fn default() -> Self {
        Tol::scaled(1e-8, 1.0)
    }
}

/// Largest absolute entry.
pub fn max_abs(m: MatRef<'_, f64>) -> f64 {
    let mut x: f64 = 0.0;
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            x = x.max(m[(i, j)].abs());
        }
    }
    x
}

fn fmt_mat(m: MatRef<'_, f64>) -> String {
    (0..m.nrows())
        .map(|i| {
            let row: Vec<String> = (0..m.ncols()).map(|j| format!("{:>12.6}", m[(i, j)])).collect();
            format!("  [{}]", row.join(" "))
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Compares two matrices; on mismatch the message names the first differing entry and
/// shows both matrices.
pub fn mat_close(what: &str, got: MatRef<'_, f64>, expected: MatRef<'_, f64>, tol: Tol) -> Result<(), CaseError> {
    if got.nrows() != expected.nrows() || got.ncols() != expected.ncols() {
        return Err(CaseError::Fails(format!(
            "{what}: wrong shape: got {}×{}, expected {}×{}",
            got.nrows(),
            got.ncols(),
            expected.nrows(),
            expected.ncols()
        )));
    }
    for j in 0..got.ncols() {
        for i in 0..got.nrows() {
            let (g, e) = (got[(i, j)], expected[(i, j)]);
            if !tol.matches(g, e) {
                return Err(CaseError::Fails(format!(
                    "{what}: entry ({i}, {j}) is {g:.9}, expected {e:.9} (difference {:.3e}, tolerance {:.1e} + {:.1e}·|expected|)\n got:\n{}\n expected:\n{}",
                    g - e,
                    tol.abs,
                    tol.rel,
                    fmt_mat(got),
                    fmt_mat(expected)
                )));
            }
        }
    }
    Ok(())
}

/// Compares two vectors (as n×1 matrices).
pub fn col_close(what: &str, got: &Col<f64>, expected: &Col<f64>, tol: Tol) -> Result<(), CaseError> {
    mat_close(what, got.as_mat(), expected.as_mat(), tol)
}

/// A vector as a column matrix.
pub fn as_mat(c: &Col<f64>) -> Mat<f64> {
    c.as_mat().to_owned()
}

/// Fails unless `cond`, with the message.
pub fn ensure(cond: bool, msg: impl FnOnce() -> String) -> Result<(), CaseError> {
    if cond {
        Ok(())
    } else {
        Err(CaseError::Fails(msg()))
    }
}

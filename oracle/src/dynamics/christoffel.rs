//! Exact derivatives of the inertia matrix by forward-mode automatic differentiation
//! (the CRBA and Newton–Euler run on [`Dual64`](num_dual::Dual64); no finite differences), the Christoffel
//! symbols of the first kind and the factorization `c(q, q̇) = S(q, q̇) q̇`.
//!
//! ```text
//! Γ_ijk  = ½ (∂M_ij/∂q_k + ∂M_ik/∂q_j − ∂M_jk/∂q_i)
//! S_ij   = Σ_k Γ_ijk q̇_k       ⇒  S q̇ = c,   Ṁ − 2S skew-symmetric
//! Ṁ      = Σ_k ∂M/∂q_k q̇_k     (one dual CRBA with seed q̇)
//! ```
//!
//! [`coriolis_matrix`] evaluates the same `S` in `O(n²)` without derivatives
//! ([`super::coriolis`]); the tests check it against the contraction of the exact `Γ_ijk`.

use super::coriolis::coriolis_into;
use super::inertia_matrix::crba_unchecked;
use super::robot::Robot;
use crate::error::{OracleError, Result};
use crate::scalar::seed;
use faer::Mat;

fn unit(n: usize, k: usize) -> Vec<f64> {
    (0..n).map(|i| if i == k { 1.0 } else { 0.0 }).collect()
}

/// The derivative part of a dual CRBA run at `q + ε direction`: `Σ_k ∂M/∂q_k direction_k`.
fn directional_derivative(robot: &Robot, q: &[f64], direction: &[f64]) -> Mat<f64> {
    let n = robot.dof();
    let m = crba_unchecked(robot, &seed(q, direction));
    Mat::from_fn(n, n, |i, j| m[i * n + j].eps)
}

/// `∂M/∂q_k (q)` (`k` 0-based), exact.
pub fn inertia_matrix_partial(robot: &Robot, q: &[f64], k: usize) -> Result<Mat<f64>> {
    robot.chain().check_joints("q", q)?;
    let n = robot.dof();
    if k >= n {
        return Err(OracleError::Shape {
            what: "joint index k of ∂M/∂q_k".into(),
            expected: format!("0..{n}"),
            got: k.to_string(),
        });
    }
    Ok(directional_derivative(robot, q, &unit(n, k)))
}

/// `[∂M/∂q_0, …, ∂M/∂q_{n−1}]` at `q`, exact.
pub fn inertia_matrix_partials(robot: &Robot, q: &[f64]) -> Result<Vec<Mat<f64>>> {
    robot.chain().check_joints("q", q)?;
    let n = robot.dof();
    Ok((0..n)
        .map(|k| directional_derivative(robot, q, &unit(n, k)))
        .collect())
}

/// `Ṁ(q, q̇) = Σ_k ∂M/∂q_k q̇_k`, exact (one dual CRBA).
pub fn inertia_matrix_rate(robot: &Robot, q: &[f64], dq: &[f64]) -> Result<Mat<f64>> {
    robot.chain().check_joints("q", q)?;
    robot.chain().check_joints("q̇", dq)?;
    Ok(directional_derivative(robot, q, dq))
}

/// Short name of [`inertia_matrix_rate`].
pub use self::inertia_matrix_rate as mdot;

/// Christoffel symbols of the first kind `Γ_ijk` (all indices 0-based), symmetric in
/// `(j, k)`.
#[derive(Clone, Debug, PartialEq)]
pub struct ChristoffelSymbols {
    n: usize,
    /// `Γ_ijk` at `(i n + j) n + k`.
    values: Vec<f64>,
}

impl ChristoffelSymbols {
    /// Number of joints `n` (each index runs over `0..n`).
    pub fn dof(&self) -> usize {
        self.n
    }
    /// `Γ_ijk = ½ (∂M_ij/∂q_k + ∂M_ik/∂q_j − ∂M_jk/∂q_i)`. Panics if an index is `≥ n`.
    pub fn get(&self, i: usize, j: usize, k: usize) -> f64 {
        assert!(
            i < self.n && j < self.n && k < self.n,
            "Christoffel index out of range"
        );
        self.values[(i * self.n + j) * self.n + k]
    }
    /// The symmetric matrix `C_i` with entries `(C_i)_jk = Γ_ijk`, so that
    /// `c_i = q̇ᵀ C_i q̇` (the "Christoffel matrices" `C1`, `C2` of the exam's MATLAB code).
    pub fn matrix(&self, i: usize) -> Mat<f64> {
        Mat::from_fn(self.n, self.n, |j, k| self.get(i, j, k))
    }
    /// `S_ij = Σ_k Γ_ijk q̇_k`.
    pub fn contract(&self, dq: &[f64]) -> Result<Mat<f64>> {
        crate::error::ensure_len("q̇", self.n, dq.len())?;
        Ok(Mat::from_fn(self.n, self.n, |i, j| {
            (0..self.n).map(|k| self.get(i, j, k) * dq[k]).sum()
        }))
    }
}

/// All `Γ_ijk(q)` from the `n` exact partials `∂M/∂q_k`.
pub fn christoffel_symbols(robot: &Robot, q: &[f64]) -> Result<ChristoffelSymbols> {
    let partials = inertia_matrix_partials(robot, q)?;
    let n = robot.dof();
    let mut values = vec![0.0; n * n * n];
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                values[(i * n + j) * n + k] =
                    0.5 * (partials[k][(i, j)] + partials[j][(i, k)] - partials[i][(j, k)]);
            }
        }
    }
    Ok(ChristoffelSymbols { n, values })
}

/// The factorization matrix `S(q, q̇)` with `S_ij = Σ_k Γ_ijk q̇_k`: `S q̇ = c(q, q̇)` and
/// `Ṁ − 2S` is skew-symmetric. Evaluated in `O(n²)` without derivatives by
/// [`super::coriolis`]; it equals [`ChristoffelSymbols::contract`] of the exact symbols.
pub fn coriolis_matrix(robot: &Robot, q: &[f64], dq: &[f64]) -> Result<Mat<f64>> {
    robot.chain().check_joints("q", q)?;
    robot.chain().check_joints("q̇", dq)?;
    let n = robot.dof();
    let mut s = Mat::zeros(n, n);
    coriolis_into(robot, q, dq, &mut s.as_mut());
    Ok(s)
}

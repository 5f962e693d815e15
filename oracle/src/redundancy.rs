//! Redundancy resolution: pseudoinverse with an explicit rank policy, null-space projector,
//! damped least squares, Projected Gradient and Task Priority.
//!
//! # Rank policy
//! Singular values are compared with a *scale* `s = max(σ_max(A), reference)`, where
//! `reference` is the magnitude of the data the matrix was computed from (for the products
//! `J_i P_{i−1}` of Task Priority it is `max_k ‖J_k‖_F` over the whole stack, so that a
//! product — or a task Jacobian — that is pure round-off is recognised as zero). Then
//! - `σ_i ≤ zero_rtol · s` is a zero singular value (round-off), dropped;
//! - `σ_i ≥ s / max_condition` is trusted and inverted;
//! - anything in between has an ambiguous numerical rank and is an
//!   [`OracleError::AmbiguousRank`] error, never a silently huge `1/σ_i`.
//!
//! With the defaults (`zero_rtol = 1e-10`, `max_condition = 1e6`) the rank-1 product
//! `J_m P_e` of case B of the exam (second singular value ≈ 1e-17) has rank 1, and the
//! pseudoinverse stays of order 1 instead of 1e15.

use crate::error::{OracleError, Result};
use faer::{Col, Mat, MatRef};

/// Thresholds that decide the numerical rank; see the module documentation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RankPolicy {
    /// Singular values at or below `zero_rtol · scale` are zero.
    pub zero_rtol: f64,
    /// Retained singular values must be at least `scale / max_condition`.
    pub max_condition: f64,
}

impl Default for RankPolicy {
    fn default() -> Self {
        RankPolicy { zero_rtol: 1e-10, max_condition: 1e6 }
    }
}

/// The pseudoinverse of `A` with the SVD data it came from.
#[derive(Clone, Debug)]
pub struct Pseudoinverse {
    /// `A#` (n×m).
    pub matrix: Mat<f64>,
    /// Numerical rank of `A`.
    pub rank: usize,
    /// All singular values of `A`, non-increasing.
    pub singular_values: Vec<f64>,
    /// Orthonormal basis of the row space of `A` (n×rank): `A# A = V_r V_rᵀ`.
    pub row_basis: Mat<f64>,
}

impl Pseudoinverse {
    /// Null-space projector `I − A# A = I − V_r V_rᵀ` (n×n, symmetric, idempotent).
    pub fn null_projector(&self) -> Mat<f64> {
        let n = self.row_basis.nrows();
        Mat::<f64>::identity(n, n) - &self.row_basis * self.row_basis.transpose()
    }
    /// Smallest singular value (0 for an empty matrix).
    pub fn sigma_min(&self) -> f64 {
        self.singular_values.last().copied().unwrap_or(0.0)
    }
}

fn svd_of(what: &str, a: MatRef<'_, f64>) -> Result<(Mat<f64>, Vec<f64>, Mat<f64>)> {
    if let Some(x) = a.col_iter().flat_map(|c| c.iter().copied().collect::<Vec<_>>()).find(|x| !x.is_finite()) {
        return Err(OracleError::NonFinite { what: what.into(), value: x });
    }
    let svd = a.thin_svd().map_err(|e| OracleError::Numerical { what: what.into(), why: format!("{e:?}") })?;
    let s: Vec<f64> = svd.S().column_vector().iter().copied().collect();
    Ok((svd.U().to_owned(), s, svd.V().to_owned()))
}

/// Pseudoinverse of `a` under `policy`, with singular values measured against
/// `max(σ_max, reference)`. Rank deficiency is allowed; an ambiguous rank is an error.
pub fn pseudoinverse_scaled(what: &str, a: MatRef<'_, f64>, reference: f64, policy: RankPolicy) -> Result<Pseudoinverse> {
    let (u, s, v) = svd_of(what, a)?;
    let scale = s.first().copied().unwrap_or(0.0).max(reference);
    let zero_tol = policy.zero_rtol * scale;
    let trusted = scale / policy.max_condition;
    let mut rank = 0;
    for &sigma in &s {
        if sigma <= zero_tol {
            break;
        }
        if sigma < trusted {
            return Err(OracleError::AmbiguousRank { what: what.into(), sigma, zero_tol, trusted });
        }
        rank += 1;
    }
    let (m, n) = (a.nrows(), a.ncols());
    let mut matrix = Mat::zeros(n, m);
    for k in 0..rank {
        let inv = 1.0 / s[k];
        for j in 0..m {
            let ujk = u[(j, k)] * inv;
            for i in 0..n {
                matrix[(i, j)] += v[(i, k)] * ujk;
            }
        }
    }
    let row_basis = v.subcols(0, rank).to_owned();
    Ok(Pseudoinverse { matrix, rank, singular_values: s, row_basis })
}

/// Pseudoinverse of `a` with the default policy and no external reference scale.
pub fn pseudoinverse(a: MatRef<'_, f64>) -> Result<Pseudoinverse> {
    pseudoinverse_scaled("matrix", a, 0.0, RankPolicy::default())
}

/// Pseudoinverse of a matrix that must have full row rank with `κ ≤ max_condition`
/// (a primary task Jacobian): otherwise [`OracleError::Singular`] with `σ_min`.
pub fn pseudoinverse_full_row_rank(what: &str, a: MatRef<'_, f64>, policy: RankPolicy) -> Result<Pseudoinverse> {
    let (m, n) = (a.nrows(), a.ncols());
    if m > n {
        return Err(OracleError::Shape {
            what: what.into(),
            expected: format!("at most {n} rows (a task no larger than the joint space)"),
            got: format!("{m} rows"),
        });
    }
    let singular = |sigma_min: f64, sigma_max: f64| OracleError::Singular {
        what: what.into(),
        sigma_min,
        sigma_max,
        max_condition: policy.max_condition,
    };
    let (_, s, _) = svd_of(what, a)?;
    let (smax, smin) = (s.first().copied().unwrap_or(0.0), s.last().copied().unwrap_or(0.0));
    if s.len() < m || smax == 0.0 || smin < smax / policy.max_condition {
        return Err(singular(smin, smax));
    }
    pseudoinverse_scaled(what, a, 0.0, policy)
}

/// Frobenius norm.
pub fn frobenius(a: MatRef<'_, f64>) -> f64 {
    let mut s = 0.0;
    for j in 0..a.ncols() {
        for i in 0..a.nrows() {
            s += a[(i, j)] * a[(i, j)];
        }
    }
    s.sqrt()
}

/// Damped least squares `Jᵀ (J Jᵀ + λ² I)⁻¹ = V diag(σ/(σ² + λ²)) Uᵀ`; needs `λ > 0`.
pub fn damped_least_squares(j: MatRef<'_, f64>, damping: f64) -> Result<Mat<f64>> {
    if !(damping > 0.0 && damping.is_finite()) {
        return Err(OracleError::Physical { what: "damping".into(), why: format!("must be positive and finite, got {damping}") });
    }
    let (u, s, v) = svd_of("Jacobian", j)?;
    let (m, n) = (j.nrows(), j.ncols());
    let mut out = Mat::zeros(n, m);
    for (k, &sigma) in s.iter().enumerate() {
        let w = sigma / (sigma * sigma + damping * damping);
        for c in 0..m {
            for r in 0..n {
                out[(r, c)] += v[(r, k)] * w * u[(c, k)];
            }
        }
    }
    Ok(out)
}

/// The parts of a Projected Gradient command.
#[derive(Clone, Debug)]
pub struct ProjectedGradient {
    /// `J#` of the (full row rank) task Jacobian.
    pub pinv: Pseudoinverse,
    /// Null-space projector `P = I − J# J`.
    pub projector: Mat<f64>,
    /// Minimum-norm task term `J# v`.
    pub task_term: Col<f64>,
    /// Secondary term `α P ∇H`, in `null(J)`.
    pub null_term: Col<f64>,
    /// `q̇ = J# v + α P ∇H`.
    pub qdot: Col<f64>,
}

fn check_len(what: &str, expected: usize, got: usize) -> Result<()> {
    crate::error::ensure_len(what, expected, got)
}

fn finite_col(what: &str, c: &Col<f64>) -> Result<()> {
    crate::error::ensure_finite(what, &c.iter().copied().collect::<Vec<_>>())
}

/// Projected Gradient: `q̇ = J# v + α (I − J# J) ∇H`, for `J` of full row rank.
pub fn projected_gradient(j: MatRef<'_, f64>, v: &Col<f64>, alpha: f64, grad: &Col<f64>, policy: RankPolicy) -> Result<ProjectedGradient> {
    check_len("task velocity", j.nrows(), v.nrows())?;
    check_len("gradient", j.ncols(), grad.nrows())?;
    finite_col("task velocity", v)?;
    finite_col("gradient", grad)?;
    crate::error::ensure_finite("step α", &[alpha])?;
    let pinv = pseudoinverse_full_row_rank("task Jacobian", j, policy)?;
    let projector = pinv.null_projector();
    let task_term = &pinv.matrix * v;
    let null_term = (&projector * grad) * faer::Scale(alpha);
    let qdot = &task_term + &null_term;
    Ok(ProjectedGradient { pinv, projector, task_term, null_term, qdot })
}

/// One task of a priority stack: `J_i q̇ = v_i`.
#[derive(Clone, Debug)]
pub struct Task {
    /// Task Jacobian `J_i` (`m_i×n`).
    pub jacobian: Mat<f64>,
    /// Desired task velocity `v_i` (`m_i`).
    pub velocity: Col<f64>,
}

/// The result of Task Priority, with the per-level data.
#[derive(Clone, Debug)]
pub struct TaskPriority {
    /// Final joint velocity.
    pub qdot: Col<f64>,
    /// Rank of `J_i P_{i−1}` for each task.
    pub ranks: Vec<usize>,
    /// `P_{i}` after each task (`P_0 = I` is not stored).
    pub projectors: Vec<Mat<f64>>,
}

/// Recursive Task Priority for `k` tasks:
///
/// ```text
/// q̇_0 = 0, P_0 = I,
/// q̇_i = q̇_{i−1} + (J_i P_{i−1})# (v_i − J_i q̇_{i−1}),   P_i = P_{i−1} − (J_i P_{i−1})# (J_i P_{i−1}).
/// ```
///
/// For two tasks this is the exam's `q̇ = J₁# v₁ + (J₂ P₁)# (v₂ − J₂ J₁# v₁)`. Each
/// `J_i P_{i−1}` may be rank deficient (its rank is measured against `max_k ‖J_k‖_F`, see
/// the module documentation); the first task is not required to be feasible.
pub fn task_priority(tasks: &[Task], policy: RankPolicy) -> Result<TaskPriority> {
    let n = match tasks.first() {
        Some(t) => t.jacobian.ncols(),
        None => return Err(OracleError::Shape { what: "task stack".into(), expected: "at least one task".into(), got: "none".into() }),
    };
    let reference = tasks.iter().map(|t| frobenius(t.jacobian.as_ref())).fold(0.0, f64::max);
    let mut qdot = Col::<f64>::zeros(n);
    let mut projector = Mat::<f64>::identity(n, n);
    let mut ranks = Vec::new();
    let mut projectors = Vec::new();
    for (i, t) in tasks.iter().enumerate() {
        let what = format!("J_{} P_{}", i + 1, i);
        check_len(&format!("columns of J_{}", i + 1), n, t.jacobian.ncols())?;
        check_len(&format!("task velocity v_{}", i + 1), t.jacobian.nrows(), t.velocity.nrows())?;
        finite_col(&format!("task velocity v_{}", i + 1), &t.velocity)?;
        let restricted = &t.jacobian * &projector;
        let pinv = pseudoinverse_scaled(&what, restricted.as_ref(), reference, policy)?;
        let residual = &t.velocity - &t.jacobian * &qdot;
        qdot = &qdot + &pinv.matrix * &residual;
        projector = &projector - &pinv.row_basis * pinv.row_basis.transpose();
        ranks.push(pinv.rank);
        projectors.push(projector.clone());
    }
    Ok(TaskPriority { qdot, ranks, projectors })
}

/// Two-task priority in the exam's form (the `k = 2` case of [`task_priority`]).
pub fn task_priority_two(j1: MatRef<'_, f64>, v1: &Col<f64>, j2: MatRef<'_, f64>, v2: &Col<f64>, policy: RankPolicy) -> Result<TaskPriority> {
    task_priority(
        &[Task { jacobian: j1.to_owned(), velocity: v1.clone() }, Task { jacobian: j2.to_owned(), velocity: v2.clone() }],
        policy,
    )
}

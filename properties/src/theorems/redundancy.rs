//! Theorems of redundancy resolution (Exercise 1, generalised to any redundant chain).

use super::{answer, answer_col};
use crate::compare::{col_close, ensure, mat_close, max_abs, Tol};
use crate::contract::Redundancy;
use crate::strategies::{PgCase, TpCase};
use faer::{Col, Mat};
use oracle::redundancy::RankPolicy;
use proptest::test_runner::TestCaseError;

fn tol_for(j: &Mat<f64>, v: &Col<f64>) -> Tol {
    Tol::scaled(1e-8, max_abs(j.as_ref()).max(max_abs(v.as_mat())))
}

/// **PG realises the primary task exactly.** For `J` (m×n) of full row rank,
/// `J q̇_PG = v` for every `v`, `α` and `∇H`, because `J (I − J# J) = 0` and `J J# = I`.
pub fn pg_realises_primary_task<S: Redundancy + ?Sized>(s: &S, c: &PgCase) -> super::Outcome {
    let qdot = answer_col("projected_gradient", s.projected_gradient(c.j.as_ref(), &c.v, c.alpha, &c.grad), c.j.ncols())?;
    ensure(qdot.nrows() == c.j.ncols(), || format!("q̇_PG has {} entries, expected {}", qdot.nrows(), c.j.ncols()))?;
    col_close("J q̇_PG (must equal v)", &(&c.j * &qdot), &c.v, tol_for(&c.j, &c.v))
}

/// **PG's secondary term lies in `null(J)` and never decreases H to first order.**
/// With `q̇_0 = q̇_PG(∇H = 0)` (the minimum-norm solution), the secondary term
/// `δ = q̇_PG − q̇_0 = α P ∇H` satisfies `J δ = 0` and `∇Hᵀ δ = α ‖P ∇H‖² ≥ 0`, and
/// `δ ⊥ q̇_0` (`q̇_0 ∈ row(J)`). Hypotheses: `J` full row rank, `α > 0`.
pub fn pg_secondary_term_in_null_space<S: Redundancy + ?Sized>(s: &S, c: &PgCase) -> super::Outcome {
    let n = c.j.ncols();
    let qdot = answer_col("projected_gradient", s.projected_gradient(c.j.as_ref(), &c.v, c.alpha, &c.grad), c.j.ncols())?;
    let q0 = answer_col("projected_gradient", s.projected_gradient(c.j.as_ref(), &c.v, c.alpha, &Col::zeros(n)), c.j.ncols())?;
    let delta = &qdot - &q0;
    let tol = tol_for(&c.j, &c.grad);
    col_close("J · (secondary term) (must be 0)", &(&c.j * &delta), &Col::zeros(c.j.nrows()), tol)?;
    let rate = c.grad.transpose() * &delta;
    ensure(rate >= -tol.abs, || format!("∇Hᵀ (secondary term) = {rate:.3e} < 0: the null-space motion decreases H"))?;
    let dot = q0.transpose() * &delta;
    ensure(dot.abs() <= tol.abs * (1.0 + q0.norm_l2() * delta.norm_l2()), || {
        format!("the secondary term is not orthogonal to the minimum-norm solution: dot = {dot:.3e}")
    })
}

/// **TP equals PG when `v₂ := J₂ q̇_PG`,** under the hypothesis `P₁ ∇H ∈ row(J₂ P₁)`.
///
/// Proof: `q̇_PG − J₁#v₁ = α P₁∇H`, so TP returns `J₁#v₁ + α (J₂P₁)#(J₂P₁) ∇H`, and
/// `(J₂P₁)#(J₂P₁)` is the orthogonal projector onto `row(J₂P₁) ⊆ range(P₁)`; it maps
/// `∇H` to `P₁∇H` iff `P₁∇H ∈ row(J₂P₁)`. The hypothesis holds for every gradient
/// `∇H = J₂ᵀu + J₁ᵀs`, in particular for the clearance gradient `J_mᵀu` of the point
/// whose velocity is the second task, for any `n` — here generated that way. (The task
/// order does not matter here: both tasks are then compatible and either order returns
/// the minimum-norm solution of the stacked system, which is `q̇_PG`.)
pub fn tp_equals_pg_when_realisable<S: Redundancy + ?Sized>(s: &S, c: &TpCase) -> super::Outcome {
    let grad = c.j2.transpose() * &c.u + c.j1.transpose() * &c.s;
    let pg = answer_col("projected_gradient", s.projected_gradient(c.j1.as_ref(), &c.v1, c.alpha, &grad), c.j1.ncols())?;
    let v2 = &c.j2 * &pg;
    let tp = answer_col("task_priority", s.task_priority(c.j1.as_ref(), &c.v1, c.j2.as_ref(), &v2), c.j1.ncols())?;
    col_close("q̇_TP (must equal q̇_PG)", &tp, &pg, Tol::scaled(1e-7, max_abs(pg.as_mat())))
}

/// **Without the hypothesis, TP still realises both tasks and is never longer than PG.**
/// For an arbitrary `∇H` and `v₂ := J₂ q̇_PG`: `J₁ q̇_TP = v₁`, `J₂ q̇_TP = v₂`, and
/// `‖q̇_TP‖ ≤ ‖q̇_PG‖` (TP keeps only the projection of `α P₁∇H` onto `row(J₂P₁)`).
pub fn tp_realises_both_tasks_and_is_shorter<S: Redundancy + ?Sized>(s: &S, c: &TpCase) -> super::Outcome {
    let pg = answer_col("projected_gradient", s.projected_gradient(c.j1.as_ref(), &c.v1, c.alpha, &c.w), c.j1.ncols())?;
    let v2 = &c.j2 * &pg;
    let tp = answer_col("task_priority", s.task_priority(c.j1.as_ref(), &c.v1, c.j2.as_ref(), &v2), c.j1.ncols())?;
    let tol = Tol::scaled(1e-7, max_abs(pg.as_mat()).max(max_abs(c.j1.as_ref())));
    col_close("J₁ q̇_TP (must equal v₁)", &(&c.j1 * &tp), &c.v1, tol)?;
    col_close("J₂ q̇_TP (must equal v₂ = J₂ q̇_PG)", &(&c.j2 * &tp), &v2, tol)?;
    ensure(tp.norm_l2() <= pg.norm_l2() + tol.abs, || format!("‖q̇_TP‖ = {:.9} > ‖q̇_PG‖ = {:.9}", tp.norm_l2(), pg.norm_l2()))
}

/// **TP with conflicting tasks: the first task is exact and the second is solved in the
/// least-squares sense under it.** For `J₁` of full row rank and any `J₂, v₂`:
/// `J₁ q̇_TP = v₁`, and the residual `e = v₂ − J₂ q̇_TP` satisfies the optimality condition
/// `(J₂ P₁)ᵀ e = 0` of `min ‖v₂ − J₂ q̇‖` over `{q̇ : J₁ q̇ = v₁} = q̇_TP + range(P₁)`
/// (a convex problem, so this characterises the optimum). Among the optima `q̇_TP` has
/// the minimum norm: `q̇_TP − J₁#v₁ ∈ row(J₂P₁)`.
pub fn tp_second_task_least_squares<S: Redundancy + ?Sized>(s: &S, c: &TpCase) -> super::Outcome {
    let tp = answer_col("task_priority", s.task_priority(c.j1.as_ref(), &c.v1, c.j2.as_ref(), &c.v2), c.j1.ncols())?;
    let tol = Tol::scaled(1e-7, max_abs(c.j1.as_ref()).max(max_abs(c.j2.as_ref())).max(max_abs(c.v2.as_mat())));
    col_close("J₁ q̇_TP (must equal v₁)", &(&c.j1 * &tp), &c.v1, tol)?;
    let p1 = oracle::redundancy::pseudoinverse(c.j1.as_ref()).map_err(|e| TestCaseError::reject(e.to_string()))?.null_projector();
    let b = &c.j2 * &p1;
    let e = &c.v2 - &c.j2 * &tp;
    col_close("(J₂ P₁)ᵀ (v₂ − J₂ q̇_TP) (optimality, must be 0)", &(b.transpose() * &e), &Col::zeros(b.ncols()), tol)?;
    let j1p = oracle::redundancy::pseudoinverse(c.j1.as_ref()).map_err(|e| TestCaseError::reject(e.to_string()))?.matrix;
    let d = &tp - &j1p * &c.v1;
    let row_b = oracle::redundancy::pseudoinverse_scaled("J₂ P₁", b.as_ref(), crate::strategies::rank_scale(&c.j1, &c.j2), RankPolicy::default())
        .map_err(|e| TestCaseError::reject(e.to_string()))?
        .row_basis;
    let outside = &d - &row_b * (row_b.transpose() * &d);
    col_close("component of q̇_TP − J₁#v₁ outside row(J₂P₁) (minimum norm, must be 0)", &outside, &Col::zeros(d.nrows()), tol)
}

/// `J₂` with its first row replaced by `uᵀ J₁` (a combination of the rows of `J₁`), so
/// that the first row of `J₂ P₁` is zero up to round-off; with `B = J₂ P₁` and its
/// singular values above the round-off level (`≥ RANK_GAP·max(‖J₁‖_F, ‖J₂‖_F)`, else the case is
/// rejected as ambiguous).
fn rank_deficient_second_task(c: &TpCase) -> Result<(Mat<f64>, Mat<f64>, Vec<f64>), TestCaseError> {
    let p1 = oracle::redundancy::pseudoinverse(c.j1.as_ref()).map_err(|e| TestCaseError::reject(e.to_string()))?.null_projector();
    let mut j2 = c.j2.clone();
    let comb = c.j1.transpose() * &c.u;
    for k in 0..j2.ncols() {
        j2[(0, k)] = comb[k];
    }
    let b = &j2 * &p1;
    let scale = crate::strategies::rank_scale(&c.j1, &j2);
    let sv = b.singular_values().map_err(|e| TestCaseError::reject(format!("{e:?}")))?;
    if sv.iter().any(|&x| x > 1e-12 * scale && x < crate::strategies::RANK_GAP * scale) {
        return Err(TestCaseError::reject("ambiguous rank"));
    }
    let trusted = sv.into_iter().filter(|&x| x >= crate::strategies::RANK_GAP * scale).collect();
    Ok((j2, b, trusted))
}

fn spectral_norm(m: &Mat<f64>) -> Result<f64, TestCaseError> {
    Ok(m.singular_values().map_err(|e| TestCaseError::reject(format!("{e:?}")))?.first().copied().unwrap_or(0.0))
}

/// **The pseudoinverse of a structurally rank-deficient product has the true rank.**
/// For `B = J₂ P₁` with one row zero up to round-off and `rank B ≥ 1` (so that round-off
/// is small relative to `σ_max(B)`), `B#` must not invert round-off: `B# B` is an
/// orthogonal projector of rank `rank B` and `‖B#‖₂ ≤ (1 + 1e-6)/σ_r(B)`, `σ_r` the
/// smallest singular value above the round-off level.
pub fn pseudoinverse_of_rank_deficient_product<S: Redundancy + ?Sized>(s: &S, c: &TpCase) -> super::Outcome {
    let (_, b, trusted) = rank_deficient_second_task(c)?;
    let Some(&sigma_r) = trusted.last() else {
        return Err(super::CaseError::Rejected("B is zero up to round-off: its scale is not in B alone".into()));
    };
    let bp = answer("pseudoinverse", s.pseudoinverse(b.as_ref()))?;
    ensure(bp.nrows() == b.ncols() && bp.ncols() == b.nrows(), || format!("B# is {}×{}, expected {}×{}", bp.nrows(), bp.ncols(), b.ncols(), b.nrows()))?;
    let norm = spectral_norm(&bp)?;
    let bound = (1.0 + 1e-6) / sigma_r;
    ensure(norm <= bound, || format!("‖B#‖₂ = {norm:.3e} > 1/σ_r = {bound:.3e}: round-off singular values of B = J₂P₁ were inverted (rank B = {})", trusted.len()))?;
    let proj = &bp * &b;
    let rank = (0..proj.nrows()).map(|i| proj[(i, i)]).sum::<f64>();
    ensure((rank - trusted.len() as f64).abs() <= 1e-6, || format!("trace(B# B) = {rank:.9}, expected rank B = {}", trusted.len()))
}

/// **TP stays bounded when `J₂ P₁` is rank deficient** (case B of the exam, where
/// `J_m P_e` has rank 1). With one row of `J₂` a combination of the rows of `J₁` and any
/// `v₂`: `J₁ q̇_TP = v₁` and `‖q̇_TP‖ ≤ ‖J₁#v₁‖ + ‖v₂ − J₂J₁#v₁‖/σ_r(J₂P₁)` (the bound on
/// the minimum-norm least-squares correction; just `‖J₁#v₁‖` when `J₂P₁` is round-off).
pub fn tp_bounded_for_rank_deficient_second_task<S: Redundancy + ?Sized>(s: &S, c: &TpCase) -> super::Outcome {
    let (j2, _, trusted) = rank_deficient_second_task(c)?;
    let tp = answer_col("task_priority", s.task_priority(c.j1.as_ref(), &c.v1, j2.as_ref(), &c.v2), c.j1.ncols())?;
    let tol = Tol::scaled(1e-7, max_abs(c.j1.as_ref()).max(max_abs(j2.as_ref())).max(max_abs(c.v2.as_mat())));
    col_close("J₁ q̇_TP (must equal v₁)", &(&c.j1 * &tp), &c.v1, tol)?;
    let j1p = oracle::redundancy::pseudoinverse(c.j1.as_ref()).map_err(|e| TestCaseError::reject(e.to_string()))?.matrix;
    let base = &j1p * &c.v1;
    let correction = trusted.last().map(|sr| (&c.v2 - &j2 * &base).norm_l2() / sr).unwrap_or(0.0);
    let bound = (base.norm_l2() + correction) * (1.0 + 1e-6) + tol.abs;
    ensure(tp.norm_l2() <= bound, || {
        format!("‖q̇_TP‖ = {:.3e} exceeds the least-squares bound {bound:.3e}: round-off singular values of J₂P₁ were inverted (rank J₂P₁ = {})", tp.norm_l2(), trusted.len())
    })
}

/// **The pseudoinverse satisfies the four Penrose conditions** (any correct route to it
/// passes): `A A# A = A`, `A# A A# = A#`, `(A A#)ᵀ = A A#`, `(A# A)ᵀ = A# A`, for `A` of
/// unambiguous numerical rank (possibly rank deficient).
pub fn pseudoinverse_penrose<S: Redundancy + ?Sized>(s: &S, a: &Mat<f64>) -> super::Outcome {
    let p = answer("pseudoinverse", s.pseudoinverse(a.as_ref()))?;
    ensure(p.nrows() == a.ncols() && p.ncols() == a.nrows(), || format!("A# is {}×{}, expected {}×{}", p.nrows(), p.ncols(), a.ncols(), a.nrows()))?;
    let tol = Tol::scaled(1e-7, max_abs(a.as_ref()).max(max_abs(p.as_ref())));
    mat_close("A A# A (must equal A)", (a * &p * a).as_ref(), a.as_ref(), tol)?;
    mat_close("A# A A# (must equal A#)", (&p * a * &p).as_ref(), p.as_ref(), tol)?;
    let ap = a * &p;
    mat_close("(A A#)ᵀ (must equal A A#)", ap.transpose(), ap.as_ref(), tol)?;
    let pa = &p * a;
    mat_close("(A# A)ᵀ (must equal A# A)", pa.transpose(), pa.as_ref(), tol)
}

/// **PG equals the oracle's** for the same `J, v, α, ∇H` (the PG command is unique).
pub fn pg_matches_oracle<S: Redundancy + ?Sized>(s: &S, c: &PgCase) -> super::Outcome {
    let got = answer_col("projected_gradient", s.projected_gradient(c.j.as_ref(), &c.v, c.alpha, &c.grad), c.j.ncols())?;
    let expected = oracle::redundancy::projected_gradient(c.j.as_ref(), &c.v, c.alpha, &c.grad, RankPolicy::default())
        .map_err(|e| TestCaseError::reject(e.to_string()))?
        .qdot;
    col_close("q̇_PG", &got, &expected, Tol::scaled(1e-7, max_abs(expected.as_mat())))
}

/// **TP equals the oracle's** for two arbitrary tasks (`J₁` full row rank, `J₂P₁` of
/// unambiguous rank): the TP command is unique.
pub fn tp_matches_oracle<S: Redundancy + ?Sized>(s: &S, c: &TpCase) -> super::Outcome {
    let got = answer_col("task_priority", s.task_priority(c.j1.as_ref(), &c.v1, c.j2.as_ref(), &c.v2), c.j1.ncols())?;
    let expected = oracle::redundancy::task_priority_two(c.j1.as_ref(), &c.v1, c.j2.as_ref(), &c.v2, RankPolicy::default())
        .map_err(|e| TestCaseError::reject(e.to_string()))?
        .qdot;
    col_close("q̇_TP", &got, &expected, Tol::scaled(1e-7, max_abs(expected.as_mat())))
}

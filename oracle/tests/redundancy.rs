//! Redundancy resolution on hand-made cases: the exam's rank-deficient product, the rank
//! policy's errors, damped least squares and the k-task recursion.

use approx::assert_abs_diff_eq;
use faer::linalg::solvers::DenseSolveCore;
use faer::{mat, Col, Mat};
use oracle::redundancy::*;
use oracle::OracleError;

fn exam_jacobians() -> (Mat<f64>, Mat<f64>) {
    (mat![[-1.0, -1.0, 0.0], [2.0, 1.0, 1.0]], mat![[-1.0, -1.0, 0.0], [1.0, 0.0, 0.0]])
}

fn max_abs(m: &Mat<f64>) -> f64 {
    (0..m.nrows()).flat_map(|i| (0..m.ncols()).map(move |j| (i, j))).map(|(i, j)| m[(i, j)].abs()).fold(0.0, f64::max)
}

/// Case B of the exam: `J_m P_e` has rank 1 (its first row is zero up to round-off).
#[test]
fn exam_case_b_product_has_rank_one_and_a_bounded_pseudoinverse() {
    oracle::init();
    let (je, jm) = exam_jacobians();
    let pe = pseudoinverse_full_row_rank("J_e", je.as_ref(), RankPolicy::default()).unwrap().null_projector();
    let b = &jm * &pe;
    let p = pseudoinverse_scaled("J_m P_e", b.as_ref(), frobenius(jm.as_ref()), RankPolicy::default()).unwrap();
    assert_eq!(p.rank, 1);
    // B = [0 0 0; 1/3 −1/3 −1/3] exactly, so B# = [0 1; 0 −1; 0 −1].
    let expected = mat![[0.0, 1.0], [0.0, -1.0], [0.0, -1.0]];
    for i in 0..3 {
        for j in 0..2 {
            assert_abs_diff_eq!(p.matrix[(i, j)], expected[(i, j)], epsilon = 1e-12);
        }
    }
    // Without a rank tolerance the round-off singular value would be inverted.
    let sigma2 = p.singular_values[1];
    eprintln!("round-off singular value of J_m P_e: {sigma2:e}");
    if sigma2 > 0.0 {
        let naive = pseudoinverse_scaled("J_m P_e", b.as_ref(), 0.0, RankPolicy { zero_rtol: 0.0, max_condition: f64::INFINITY }).unwrap();
        assert!(max_abs(&naive.matrix) > 1e10, "naive pinv stays bounded: {}", max_abs(&naive.matrix));
    }
}

#[test]
fn ambiguous_rank_is_an_error_carrying_the_singular_value() {
    let a = mat![[1.0, 0.0], [0.0, 1e-8]];
    match pseudoinverse(a.as_ref()) {
        Err(OracleError::AmbiguousRank { sigma, .. }) => assert_abs_diff_eq!(sigma, 1e-8, epsilon = 1e-20),
        other => panic!("expected an ambiguous-rank error, got {other:?}"),
    }
}

#[test]
fn singular_primary_task_is_reported_with_sigma_min() {
    // Planar 3R stretched along x: the x row of J is zero.
    let j = mat![[0.0, 0.0, 0.0], [3.0, 2.0, 1.0]];
    let v = Col::from_fn(2, |i| i as f64);
    let err = projected_gradient(j.as_ref(), &v, 1.0, &Col::zeros(3), RankPolicy::default()).unwrap_err();
    match err {
        OracleError::Singular { sigma_min, sigma_max, .. } => {
            assert_eq!(sigma_min, 0.0);
            assert_abs_diff_eq!(sigma_max, 14f64.sqrt(), epsilon = 1e-12);
        }
        other => panic!("expected Singular, got {other:?}"),
    }
}

#[test]
fn non_finite_input_is_an_error() {
    let j = mat![[f64::NAN, 0.0, 0.0], [3.0, 2.0, 1.0]];
    assert!(matches!(pseudoinverse(j.as_ref()), Err(OracleError::NonFinite { .. })));
}

#[test]
fn damped_least_squares_is_the_regularised_normal_equation_solution() {
    let (je, _) = exam_jacobians();
    let lambda = 0.3;
    let dls = damped_least_squares(je.as_ref(), lambda).unwrap();
    let jjt = &je * je.transpose() + Mat::<f64>::identity(2, 2) * faer::Scale(lambda * lambda);
    let inv = jjt.partial_piv_lu().inverse();
    let expected = je.transpose() * inv;
    for i in 0..3 {
        for j in 0..2 {
            assert_abs_diff_eq!(dls[(i, j)], expected[(i, j)], epsilon = 1e-12);
        }
    }
}

/// The two-task recursion equals the exam's explicit `J₁#v₁ + (J₂P₁)#(v₂ − J₂J₁#v₁)`.
#[test]
fn two_task_recursion_is_the_exam_formula() {
    let (je, jm) = exam_jacobians();
    let ve = Col::from_fn(2, |i| [0.3, -0.7][i]);
    let vm = Col::from_fn(2, |i| [1.1, 0.4][i]);
    let tp = task_priority_two(je.as_ref(), &ve, jm.as_ref(), &vm, RankPolicy::default()).unwrap();
    let jp = pseudoinverse(je.as_ref()).unwrap();
    let b = &jm * jp.null_projector();
    let bp = pseudoinverse_scaled("B", b.as_ref(), frobenius(jm.as_ref()), RankPolicy::default()).unwrap();
    let explicit = &jp.matrix * &ve + &bp.matrix * (&vm - &jm * (&jp.matrix * &ve));
    for i in 0..3 {
        assert_abs_diff_eq!(tp.qdot[i], explicit[i], epsilon = 1e-12);
    }
    assert_eq!(tp.ranks, vec![2, 1]);
}

/// Three tasks on a 4-joint system: each task is exact whenever the higher ones leave room.
#[test]
fn three_tasks_are_met_in_priority_order() {
    let j1 = mat![[1.0, 0.0, 1.0, 0.0]];
    let j2 = mat![[0.0, 1.0, 0.0, 1.0]];
    let j3 = mat![[1.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 1.0]];
    let col = |x: &[f64]| Col::from_fn(x.len(), |i| x[i]);
    let tasks = [
        Task { jacobian: j1.clone(), velocity: col(&[1.0]) },
        Task { jacobian: j2.clone(), velocity: col(&[2.0]) },
        Task { jacobian: j3.clone(), velocity: col(&[0.5, 0.5]) },
    ];
    let tp = task_priority(&tasks, RankPolicy::default()).unwrap();
    assert_abs_diff_eq!((&j1 * &tp.qdot)[0], 1.0, epsilon = 1e-12);
    assert_abs_diff_eq!((&j2 * &tp.qdot)[0], 2.0, epsilon = 1e-12);
    // The third task (2 rows) has only 2 − 1 = 1 dimension left: rank of J₃P₂ is 1.
    assert_eq!(tp.ranks, vec![1, 1, 1]);
}

//! Every theorem holds for the oracle (fixed seed; see `properties::config`).

use proptest::prelude::*;
use properties::config;
use properties::strategies::{clearance_case, pg_case, spatial_clearance_case, tp_case};
use properties::submissions::Oracle;
use properties::theorems::{clearance, redundancy};

proptest! {
    #![proptest_config(config::theorem(256))]

    #[test]
    fn pg_realises_primary_task(c in pg_case()) {
        redundancy::pg_realises_primary_task(&Oracle, &c)?;
    }

    #[test]
    fn pg_secondary_term_in_null_space(c in pg_case()) {
        redundancy::pg_secondary_term_in_null_space(&Oracle, &c)?;
    }

    #[test]
    fn tp_equals_pg_when_realisable(c in tp_case()) {
        redundancy::tp_equals_pg_when_realisable(&Oracle, &c)?;
    }

    #[test]
    fn tp_realises_both_tasks_and_is_shorter(c in tp_case()) {
        redundancy::tp_realises_both_tasks_and_is_shorter(&Oracle, &c)?;
    }

    #[test]
    fn tp_second_task_least_squares(c in tp_case()) {
        redundancy::tp_second_task_least_squares(&Oracle, &c)?;
    }

    #[test]
    fn pseudoinverse_penrose(c in tp_case()) {
        redundancy::pseudoinverse_penrose(&Oracle, &c.j1)?;
        redundancy::pseudoinverse_penrose(&Oracle, &c.j2)?;
    }

    #[test]
    fn pseudoinverse_of_rank_deficient_product(c in tp_case()) {
        redundancy::pseudoinverse_of_rank_deficient_product(&Oracle, &c)?;
    }

    #[test]
    fn tp_bounded_for_rank_deficient_second_task(c in tp_case()) {
        redundancy::tp_bounded_for_rank_deficient_second_task(&Oracle, &c)?;
    }

    #[test]
    fn clearance_is_brute_force_minimum(c in clearance_case()) {
        clearance::clearance_is_brute_force_minimum(&Oracle, &c)?;
    }

    #[test]
    fn clearance_gradient_matches_finite_differences(c in clearance_case()) {
        clearance::clearance_gradient_matches_finite_differences(&Oracle, &c)?;
    }

    #[test]
    fn clearance_of_spatial_chains_is_brute_force_minimum(c in spatial_clearance_case()) {
        clearance::clearance_is_brute_force_minimum(&Oracle, &c)?;
    }

    #[test]
    fn clearance_gradient_of_spatial_chains_matches_finite_differences(c in spatial_clearance_case()) {
        clearance::clearance_gradient_matches_finite_differences(&Oracle, &c)?;
    }
}

/// **Counterexample: without the hypothesis, TP ≠ PG.** A planar 5R arm (null space of
/// dimension 3), the second task on the tip of link 2 (rank 2) and the arbitrary gradient
/// `∇H = e₅`: `P₁∇H ∉ row(J₂P₁)`, so TP keeps only part of the null-space motion.
#[test]
fn tp_differs_from_pg_when_the_gradient_is_not_a_task_gradient() {
    use faer::Col;
    use oracle::chain::Chain;
    use oracle::kinematics::LinkPoint;
    use oracle::redundancy::{projected_gradient, task_priority_two, RankPolicy};
    use oracle::vec3::Vec3;
    use properties::strategies::Arm;

    oracle::init();
    let arm = Arm { chain: Chain::planar(&[1.0; 5]).unwrap(), q: vec![0.3, 0.5, -0.4, 0.6, -0.2], task_rows: 2 };
    let (j1, j2) = (arm.task_jacobian(), arm.point_jacobian(LinkPoint { link: 2, local: Vec3::zero() }));
    let v1 = Col::from_fn(2, |i| [0.0, 1.0][i]);
    let grad = Col::from_fn(5, |i| if i == 4 { 1.0 } else { 0.0 });
    let pg = projected_gradient(j1.as_ref(), &v1, 1.0, &grad, RankPolicy::default()).unwrap();
    let v2 = &j2 * &pg.qdot;
    let tp = task_priority_two(j1.as_ref(), &v1, j2.as_ref(), &v2, RankPolicy::default()).unwrap();
    let diff = (&tp.qdot - &pg.qdot).norm_l2();
    assert!(diff > 0.1, "TP = PG here would contradict the theorem's sharpness: ‖Δ‖ = {diff}");
    // Yet TP realises both tasks and is shorter.
    assert!((&j1 * &tp.qdot - &v1).norm_l2() < 1e-12);
    assert!((&j2 * &tp.qdot - &v2).norm_l2() < 1e-12);
    assert!(tp.qdot.norm_l2() < pg.qdot.norm_l2());
}

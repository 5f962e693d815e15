//! Every theorem can fail: each plausible wrong implementation aimed at it is rejected,
//! with a shrunk counterexample. A theorem that no mutant can fail would be a defect.

use properties::strategies::{clearance_case, pg_case, tp_case};
use properties::submissions::mutants::RedundancyMutant::{self, *};
use properties::theorems::{clearance, falsify, redundancy};

const CASES: u32 = 256;

fn assert_rejected(theorem: &str, mutant: RedundancyMutant, found: Result<Option<String>, String>) {
    match found {
        Ok(Some(counterexample)) => eprintln!("{theorem} rejects {mutant:?}:\n{counterexample}\n"),
        Ok(None) => panic!("{theorem} accepted the wrong implementation {mutant:?} on {CASES} cases"),
        Err(abort) => panic!("{theorem} could not run against {mutant:?}: {abort}"),
    }
}

#[test]
fn pg_realises_primary_task_rejects_transpose_and_missing_projector() {
    for m in [PinvByTranspose, NoProjector] {
        assert_rejected("pg_realises_primary_task", m, falsify(pg_case(), CASES, |c| redundancy::pg_realises_primary_task(&m, c)));
    }
}

#[test]
fn pg_secondary_term_rejects_missing_projector() {
    let m = NoProjector;
    assert_rejected("pg_secondary_term_in_null_space", m, falsify(pg_case(), CASES, |c| redundancy::pg_secondary_term_in_null_space(&m, c)));
}

#[test]
fn tp_equals_pg_rejects_unrestricted_second_task() {
    let m = UnrestrictedSecondTask;
    assert_rejected("tp_equals_pg_when_realisable", m, falsify(tp_case(), CASES, |c| redundancy::tp_equals_pg_when_realisable(&m, c)));
}

/// When the tasks are compatible, the order does not matter: both orders return the
/// minimum-norm solution of the stacked system, which is `q̇_PG` here. So the swapped
/// order is (correctly) not rejected by this theorem; the conflicting case rejects it.
#[test]
fn tp_equals_pg_holds_for_either_task_order() {
    let found = falsify(tp_case(), CASES, |c| redundancy::tp_equals_pg_when_realisable(&SwappedTaskOrder, c));
    assert_eq!(found, Ok(None));
}

#[test]
fn tp_realises_both_tasks_rejects_unrestricted_second_task() {
    let m = UnrestrictedSecondTask;
    assert_rejected("tp_realises_both_tasks_and_is_shorter", m, falsify(tp_case(), CASES, |c| redundancy::tp_realises_both_tasks_and_is_shorter(&m, c)));
}

#[test]
fn tp_least_squares_rejects_swapped_order_and_unrestricted_second_task() {
    for m in [SwappedTaskOrder, UnrestrictedSecondTask] {
        assert_rejected("tp_second_task_least_squares", m, falsify(tp_case(), CASES, |c| redundancy::tp_second_task_least_squares(&m, c)));
    }
}

#[test]
fn penrose_conditions_reject_transpose() {
    let m = PinvByTranspose;
    assert_rejected("pseudoinverse_penrose", m, falsify(tp_case(), CASES, |c| redundancy::pseudoinverse_penrose(&m, &c.j1)));
}

#[test]
fn rank_deficient_product_rejects_pinv_without_rank_tolerance() {
    let m = NoRankTolerance;
    assert_rejected(
        "pseudoinverse_of_rank_deficient_product",
        m,
        falsify(tp_case(), CASES, |c| redundancy::pseudoinverse_of_rank_deficient_product(&m, c)),
    );
}

#[test]
fn bounded_tp_rejects_pinv_without_rank_tolerance() {
    let m = NoRankTolerance;
    assert_rejected(
        "tp_bounded_for_rank_deficient_second_task",
        m,
        falsify(tp_case(), CASES, |c| redundancy::tp_bounded_for_rank_deficient_second_task(&m, c)),
    );
}

#[test]
fn brute_force_clearance_rejects_vertices_only() {
    let m = VerticesOnly;
    assert_rejected("clearance_is_brute_force_minimum", m, falsify(clearance_case(), CASES, |c| clearance::clearance_is_brute_force_minimum(&m, c)));
}

#[test]
fn finite_differences_reject_wrong_gradients() {
    for m in [EndEffectorGradient, UnnormalisedGradient] {
        assert_rejected(
            "clearance_gradient_matches_finite_differences",
            m,
            falsify(clearance_case(), CASES, |c| clearance::clearance_gradient_matches_finite_differences(&m, c)),
        );
    }
}

#[test]
fn every_mutant_is_rejected_by_some_theorem() {
    // The tests above name, for each mutant, a theorem that rejects it; this keeps the list complete.
    let covered = [PinvByTranspose, NoProjector, SwappedTaskOrder, UnrestrictedSecondTask, NoRankTolerance, VerticesOnly, EndEffectorGradient, UnnormalisedGradient];
    for m in RedundancyMutant::ALL {
        assert!(covered.contains(&m), "{m:?} has no test showing a theorem rejects it");
    }
}

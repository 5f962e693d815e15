//! The registry of checks: every gradable deliverable of the four exercises.

use super::run::{property, single};
use super::{Check, Kind};
use crate::strategies::exam::{ex2_case, ex4_case};
use crate::strategies::{clearance_case, pg_case, tp_case};
use crate::theorems::{clearance, energy, ex2, redundancy};

const EX1: &str = "Exercise 1: redundancy";
const EX2: &str = "Exercise 2: 2R spatial robot";
const EX4: &str = "Exercise 4: energy";
const EXAM: &str = "frozen exam answers";

macro_rules! check {
    ($name:ident, $topic:expr, $contract:expr, $kind:expr, $points:expr, $cases:expr, $strategy:expr, $theorem:path, $claim:expr) => {
        Check {
            name: stringify!($name),
            topic: $topic,
            contract: $contract,
            claim: $claim,
            kind: $kind,
            default_points: $points,
            run: |s, settings| property(settings, $cases, $strategy, |c| $theorem(s, c), |c| super::run::Figure::figure(c, s)),
        }
    };
}

/// Every check, in report order.
pub fn registry() -> Vec<Check> {
    use Kind::*;
    vec![
        check!(pseudoinverse_penrose, EX1, "Redundancy", SelfConsistency, 1.0, 64, tp_case(), penrose_j1, "J# satisfies the four Penrose conditions"),
        check!(pseudoinverse_of_rank_deficient_product, EX1, "Redundancy", SelfConsistency, 1.0, 64, tp_case(), redundancy::pseudoinverse_of_rank_deficient_product, "the pseudoinverse of a rank-deficient J₂P₁ does not invert round-off"),
        check!(pg_realises_primary_task, EX1, "Redundancy", SelfConsistency, 2.0, 64, pg_case(), redundancy::pg_realises_primary_task, "J q̇_PG = v"),
        check!(pg_secondary_term_in_null_space, EX1, "Redundancy", SelfConsistency, 2.0, 64, pg_case(), redundancy::pg_secondary_term_in_null_space, "the PG secondary term lies in null(J) and does not decrease H"),
        check!(pg_matches_oracle, EX1, "Redundancy", Differential, 2.0, 64, pg_case(), redundancy::pg_matches_oracle, "q̇_PG equals the oracle's"),
        check!(tp_equals_pg_when_realisable, EX1, "Redundancy", SelfConsistency, 2.0, 64, tp_case(), redundancy::tp_equals_pg_when_realisable, "TP returns q̇_PG when v₂ = J₂ q̇_PG and ∇H = J₂ᵀu + J₁ᵀs"),
        check!(tp_realises_both_tasks_and_is_shorter, EX1, "Redundancy", SelfConsistency, 1.0, 64, tp_case(), redundancy::tp_realises_both_tasks_and_is_shorter, "TP realises compatible tasks and is never longer than PG"),
        check!(tp_second_task_least_squares, EX1, "Redundancy", SelfConsistency, 2.0, 64, tp_case(), redundancy::tp_second_task_least_squares, "with conflicting tasks, task 1 is exact and task 2 is the minimum-norm least-squares solution under it"),
        check!(tp_bounded_for_rank_deficient_second_task, EX1, "Redundancy", SelfConsistency, 1.0, 64, tp_case(), redundancy::tp_bounded_for_rank_deficient_second_task, "TP stays bounded when J₂P₁ is rank deficient (case B)"),
        check!(tp_matches_oracle, EX1, "Redundancy", Differential, 2.0, 64, tp_case(), redundancy::tp_matches_oracle, "q̇_TP equals the oracle's"),
        check!(clearance_is_brute_force_minimum, EX1, "Redundancy", SelfConsistency, 1.0, 32, clearance_case(), clearance::clearance_is_brute_force_minimum, "H is the minimum distance over the skeleton minus r"),
        check!(clearance_gradient_matches_finite_differences, EX1, "Redundancy", SelfConsistency, 2.0, 32, clearance_case(), clearance::clearance_gradient_matches_finite_differences, "∇H matches central differences of the submission's own H"),
        check!(clearance_matches_oracle, EX1, "Redundancy", Differential, 1.0, 32, clearance_case(), clearance::clearance_matches_oracle, "H, P_m and ∇H equal the oracle's"),
        check!(ex2_model_matches_oracle, EX2, "Ex2Model", Differential, 3.0, 48, ex2_case(), ex2::model_matches_oracle, "M, c and g equal the general DH model"),
        check!(ex2_factorization_is_christoffel, EX2, "Ex2Model", SelfConsistency, 2.0, 48, ex2_case(), ex2::factorization_is_christoffel, "S q̇ = c and Ṁ − 2S is skew-symmetric (Ṁ from the submission's own M)"),
        check!(ex2_regressor_is_valid_and_minimal, EX2, "Ex2Model", Differential, 3.0, 32, ex2_case(), ex2::regressor_is_valid_and_minimal, "Y a = τ with p = 6 independent columns"),
        check!(ex2_desired_torque, EX2, "Ex2Model", Differential, 2.0, 48, ex2_case(), ex2::desired_torque_matches_oracle, "τ_d(t) is Newton–Euler along q_d = (2t, π/4)"),
        check!(ex2_equilibria_are_complete, EX2, "Ex2Model", Differential, 3.0, 16, ex2_case(), ex2::equilibria_are_complete, "the listed equilibria are exactly the solutions of g(q) = 0"),
        check!(ex2_balancing_cancels_gravity, EX2, "Ex2Model", Differential, 2.0, 32, ex2_case(), ex2::balancing_cancels_gravity, "the balancing parameters make g(q) ≡ 0"),
        check!(ex2_tip_acceleration, EX2, "Ex2Model", Differential, 2.0, 48, ex2_case(), ex2::tip_acceleration_matches_oracle, "p̈_yz = J_yz M⁻¹ J_yzᵀ F at rest, balanced"),
        check!(ex4_bang_bang, EX4, "EnergyDecrease", SelfConsistency, 2.0, 64, ex4_case(), energy::bang_bang_minimises_energy_rate, "τ = −T sign q̇ minimises Ė = q̇ᵀτ in the box"),
        check!(ex4_half_gravity, EX4, "EnergyDecrease", SelfConsistency, 2.0, 64, ex4_case(), energy::half_gravity_minimises_energy_acceleration, "at rest τ = g/2 minimises Ë = −¼ gᵀM⁻¹g"),
        check!(ex4_energy_decreases_from_rest, EX4, "EnergyDecrease", SelfConsistency, 1.0, 32, ex4_case(), energy::energy_decreases_from_rest, "from rest with the chosen τ, E decreases as Ë t²/2"),
        Check { name: "ex1_exam_answers", topic: EXAM, contract: "Redundancy", claim: "the official numbers of Exercise 1 (q̇_PG, q̇_TP,A, q̇_TP,B, H, ∇H)", kind: Frozen, default_points: 3.0, run: |s, _| single(|| super::frozen::ex1(s)) },
    ]
}

fn penrose_j1<S: crate::contract::Redundancy + ?Sized>(s: &S, c: &crate::strategies::TpCase) -> Result<(), proptest::test_runner::TestCaseError> {
    redundancy::pseudoinverse_penrose(s, &c.j1)
}

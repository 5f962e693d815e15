//! The registry of checks: every gradable deliverable of the four exercises.

use super::run::{property, single};
use super::{Check, Kind};
use crate::strategies::exam::{ex2_case, ex4_case};
use crate::strategies::{clearance_case, free_motion_case, pg_case, power_case, redundant_arm, robot_case, spatial_clearance_case, tp_case};
use crate::submissions::Oracle;
use crate::theorems::{clearance, dynamics, energy, ex2, kinematics, redundancy};

const EX1: &str = "Exercise 1: redundancy";
const EX2: &str = "Exercise 2: 2R spatial robot";
const EX3: &str = "Exercises 2-3: dynamics of DH chains";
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
            run: |s, settings| property(settings, $cases, $strategy, |c| $theorem(s, c), |c| $theorem(&Oracle, c).is_ok(), |c| super::run::Figure::figure(c, s)),
        }
    };
}

/// Every check, in report order.
pub fn registry() -> Vec<Check> {
    use Kind::*;
    vec![
        check!(kinematics_matches_oracle, EX1, "Redundancy", Differential, 1.0, 64, redundant_arm(), kinematics::kinematics_matches_oracle, "P_e and the geometric Jacobian equal the oracle's"),
        check!(jacobian_is_derivative_of_position, EX1, "Redundancy", SelfConsistency, 1.0, 64, redundant_arm(), kinematics::jacobian_is_derivative_of_position, "the Jacobian's linear rows are the derivative of the submission's own P_e(q)"),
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
        check!(clearance_spatial_is_brute_force_minimum, EX1, "Redundancy", SelfConsistency, 1.0, 32, spatial_clearance_case(), clearance::clearance_is_brute_force_minimum, "on spatial R/P chains (links O_{i−1} → O_{i−1} + d_i z_{i−1} → O_i), H is the minimum distance over the skeleton minus r"),
        check!(clearance_spatial_gradient_matches_finite_differences, EX1, "Redundancy", SelfConsistency, 1.0, 32, spatial_clearance_case(), clearance::clearance_gradient_matches_finite_differences, "on spatial R/P chains, ∇H matches central differences of the submission's own H"),
        check!(clearance_spatial_matches_oracle, EX1, "Redundancy", Differential, 1.0, 32, spatial_clearance_case(), clearance::clearance_matches_oracle, "on spatial R/P chains, H, P_m and ∇H equal the oracle's"),
        check!(ex2_model_matches_oracle, EX2, "Ex2Model", Differential, 3.0, 48, ex2_case(), ex2::model_matches_oracle, "M, c and g equal the general DH model"),
        check!(ex2_factorization_is_christoffel, EX2, "Ex2Model", SelfConsistency, 2.0, 48, ex2_case(), ex2::factorization_is_christoffel, "S q̇ = c and Ṁ − 2S is skew-symmetric (Ṁ from the submission's own M)"),
        check!(ex2_regressor_is_valid_and_minimal, EX2, "Ex2Model", Differential, 3.0, 32, ex2_case(), ex2::regressor_is_valid_and_minimal, "Y a = τ with p = 6 independent columns"),
        check!(ex2_desired_torque, EX2, "Ex2Model", Differential, 2.0, 48, ex2_case(), ex2::desired_torque_matches_oracle, "τ_d(t) is Newton–Euler along q_d = (2t, π/4)"),
        check!(ex2_equilibria_are_complete, EX2, "Ex2Model", Differential, 3.0, 16, ex2_case(), ex2::equilibria_are_complete, "the listed equilibria are exactly the solutions of g(q) = 0"),
        check!(ex2_balancing_cancels_gravity, EX2, "Ex2Model", Differential, 2.0, 32, ex2_case(), ex2::balancing_cancels_gravity, "the balancing parameters make g(q) ≡ 0"),
        check!(ex2_tip_acceleration, EX2, "Ex2Model", Differential, 2.0, 48, ex2_case(), ex2::tip_acceleration_matches_oracle, "p̈_yz = J_yz M⁻¹ J_yzᵀ F at rest, balanced"),
        check!(dynamics_inertia_matrix_spd, EX3, "Dynamics", SelfConsistency, 1.0, 64, robot_case(), dynamics::inertia_matrix_symmetric_positive_definite, "M(q) is symmetric positive definite"),
        check!(dynamics_s_reproduces_c, EX3, "Dynamics", SelfConsistency, 1.0, 64, robot_case(), dynamics::factorization_reproduces_velocity_terms, "S(q, q̇) q̇ = c(q, q̇)"),
        check!(dynamics_mdot_minus_2s_skew, EX3, "Dynamics", SelfConsistency, 2.0, 48, robot_case(), dynamics::mdot_minus_two_s_is_skew_symmetric, "Ṁ − 2S is skew-symmetric (Ṁ from the submission's own M)"),
        check!(dynamics_s_is_christoffel, EX3, "Dynamics", SelfConsistency, 1.0, 32, robot_case(), dynamics::factorization_is_christoffel, "S_ij = Σ_k Γ_ijk q̇_k with Γ from the submission's own M"),
        check!(dynamics_ne_equals_model, EX3, "Dynamics", SelfConsistency, 2.0, 64, robot_case(), dynamics::newton_euler_equals_model_terms, "NE(q, q̇, q̈) = M q̈ + c + g"),
        check!(dynamics_ne0_at_rest_is_zero, EX3, "Dynamics", SelfConsistency, 1.0, 64, robot_case(), dynamics::newton_euler_at_rest_without_gravity_is_zero, "NE₀(q, 0, 0) = 0 in free space"),
        check!(dynamics_static_wrench, EX3, "Dynamics", SelfConsistency, 2.0, 64, robot_case(), dynamics::static_wrench_is_jacobian_transpose, "NE₀(q, 0, 0; F_e) = Jᵀ F_e"),
        check!(dynamics_wrench_in_motion, EX3, "Dynamics", SelfConsistency, 1.0, 64, robot_case(), dynamics::wrench_adds_jacobian_transpose_in_motion, "a wrench adds Jᵀ F_e in any motion"),
        check!(dynamics_gravity_is_potential_gradient, EX3, "Dynamics", SelfConsistency, 1.0, 48, robot_case(), dynamics::gravity_terms_are_potential_gradient, "g(q) = ∂U/∂q"),
        check!(dynamics_kinetic_energy, EX3, "Dynamics", SelfConsistency, 1.0, 64, robot_case(), dynamics::kinetic_energy_is_quadratic_form, "T = ½ q̇ᵀ M q̇"),
        check!(dynamics_energy_balance, EX3, "Dynamics", SelfConsistency, 2.0, 64, power_case(), dynamics::energy_balance_along_own_motion, "E(t) − E(0) = ∫ q̇ᵀτ dt along the motion of the submission's own model: Ė = q̇ᵀτ (Ë = q̈ᵀτ from rest)"),
        check!(dynamics_energy_conserved, EX3, "Dynamics", SelfConsistency, 1.0, 64, free_motion_case(), dynamics::energy_conserved_in_free_motion, "with τ = 0 the energy is conserved: Ė = 0 (Ë = 0 from rest)"),
        check!(dynamics_ne_matches_oracle, EX3, "Dynamics", Differential, 2.0, 64, robot_case(), dynamics::inverse_dynamics_matches_oracle, "NE with gravity and wrench equals the oracle's"),
        check!(dynamics_m_matches_oracle, EX3, "Dynamics", Differential, 1.0, 64, robot_case(), dynamics::inertia_matrix_matches_oracle, "M(q) equals the oracle's"),
        check!(dynamics_g_matches_oracle, EX3, "Dynamics", Differential, 1.0, 64, robot_case(), dynamics::gravity_terms_match_oracle, "g(q) equals the oracle's"),
        check!(dynamics_energy_matches_oracle, EX3, "Dynamics", Differential, 1.0, 64, robot_case(), dynamics::energy_matches_oracle, "T and U equal the oracle's (U = −Σ m_i gᵀ p_ci, zero at the base origin)"),
        check!(dynamics_j_matches_oracle, EX3, "Dynamics", Differential, 1.0, 64, robot_case(), dynamics::jacobian_matches_oracle, "the geometric Jacobian equals the oracle's"),
        check!(ex4_bang_bang, EX4, "EnergyDecrease", SelfConsistency, 2.0, 64, ex4_case(), energy::bang_bang_minimises_energy_rate, "τ = −T sign q̇ minimises Ė = q̇ᵀτ in the box"),
        check!(ex4_half_gravity, EX4, "EnergyDecrease", SelfConsistency, 2.0, 64, ex4_case(), energy::half_gravity_minimises_energy_acceleration, "at rest τ = g/2 minimises Ë = −¼ gᵀM⁻¹g"),
        check!(ex4_energy_decreases_from_rest, EX4, "EnergyDecrease", SelfConsistency, 1.0, 32, ex4_case(), energy::energy_decreases_from_rest, "from rest with the chosen τ, E decreases as Ë t²/2"),
        Check { name: "ex1_exam_answers", topic: EXAM, contract: "Redundancy", claim: "the official numbers of Exercise 1 (q̇_PG, q̇_TP,A, q̇_TP,B, H, ∇H)", kind: Frozen, default_points: 3.0, run: |s, _| single(|| super::frozen::ex1(s)) },
        Check { name: "ex3_exam_answers", topic: EXAM, contract: "Dynamics", claim: "Exercise 3 on the PUMA 560: NE₀(q, 0, 0) = 0 in free space and Jᵀ F_e with the fixture's wrench", kind: Frozen, default_points: 2.0, run: |s, _| single(|| super::frozen::ex3(s)) },
        Check { name: "ex4_exam_answers", topic: EXAM, contract: "EnergyDecrease", claim: "Exercise 4 at the fixture: τ minimises Ė = q̇ᵀτ in the box (any τ_j in the box for q̇_j = 0) and τ = g/2 at rest", kind: Frozen, default_points: 2.0, run: |s, _| single(|| super::frozen::ex4(s)) },
    ]
}

fn penrose_j1<S: crate::contract::Redundancy + ?Sized>(s: &S, c: &crate::strategies::TpCase) -> crate::outcome::Outcome {
    redundancy::pseudoinverse_penrose(s, &c.j1)
}

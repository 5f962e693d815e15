//! Every dynamics theorem holds for the oracle (fixed seed; see `properties::config`).
//! The case counts keep the whole file under 20 s in the test profile (about 6 s of
//! work on one core: 18 × 1024 cheap cases ≈ 1 s, 192 simulations of 800 RK4 steps
//! ≈ 2.5 s, 2 × 384 stacked regressors ≈ 2 s).

use proptest::prelude::*;
use properties::config;
use properties::strategies::{energy_case, free_motion_case, power_case, robot_case};
use properties::submissions::Oracle;
use properties::theorems::dynamics;

proptest! {
    #![proptest_config(config::theorem(1024))]

    #[test]
    fn inertia_matrix_symmetric_positive_definite(c in robot_case()) {
        dynamics::inertia_matrix_symmetric_positive_definite(&Oracle, &c)?;
    }

    #[test]
    fn factorization_reproduces_velocity_terms(c in robot_case()) {
        dynamics::factorization_reproduces_velocity_terms(&Oracle, &c)?;
    }

    #[test]
    fn mdot_minus_two_s_is_skew_symmetric(c in robot_case()) {
        dynamics::mdot_minus_two_s_is_skew_symmetric(&Oracle, &c)?;
    }

    #[test]
    fn factorization_is_christoffel(c in robot_case()) {
        dynamics::factorization_is_christoffel(&Oracle, &c)?;
    }

    #[test]
    fn wrench_adds_jacobian_transpose_in_motion(c in robot_case()) {
        dynamics::wrench_adds_jacobian_transpose_in_motion(&Oracle, &c)?;
    }

    #[test]
    fn forward_dynamics_inverts_newton_euler(c in robot_case()) {
        dynamics::forward_dynamics_inverts_newton_euler(&c)?;
    }

    #[test]
    fn newton_euler_equals_model_terms(c in robot_case()) {
        dynamics::newton_euler_equals_model_terms(&Oracle, &c)?;
    }

    #[test]
    fn newton_euler_at_rest_without_gravity_is_zero(c in robot_case()) {
        dynamics::newton_euler_at_rest_without_gravity_is_zero(&Oracle, &c)?;
    }

    #[test]
    fn static_wrench_is_jacobian_transpose(c in robot_case()) {
        dynamics::static_wrench_is_jacobian_transpose(&Oracle, &c)?;
    }

    #[test]
    fn gravity_terms_are_potential_gradient(c in robot_case()) {
        dynamics::gravity_terms_are_potential_gradient(&Oracle, &c)?;
    }

    #[test]
    fn kinetic_energy_is_quadratic_form(c in robot_case()) {
        dynamics::kinetic_energy_is_quadratic_form(&Oracle, &c)?;
    }

    #[test]
    fn inverse_dynamics_matches_oracle(c in robot_case()) {
        dynamics::inverse_dynamics_matches_oracle(&Oracle, &c)?;
    }

    #[test]
    fn inertia_matrix_matches_oracle(c in robot_case()) {
        dynamics::inertia_matrix_matches_oracle(&Oracle, &c)?;
    }

    #[test]
    fn gravity_terms_match_oracle(c in robot_case()) {
        dynamics::gravity_terms_match_oracle(&Oracle, &c)?;
    }

    #[test]
    fn energy_matches_oracle(c in robot_case()) {
        dynamics::energy_matches_oracle(&Oracle, &c)?;
    }

    #[test]
    fn jacobian_matches_oracle(c in robot_case()) {
        dynamics::jacobian_matches_oracle(&Oracle, &c)?;
    }

    #[test]
    fn regressor_times_parameters_is_newton_euler(c in robot_case()) {
        dynamics::regressor_times_parameters_is_newton_euler(&c)?;
    }
}

proptest! {
    // Each case evaluates the model once and the energy five times.
    #![proptest_config(config::theorem(1024))]

    #[test]
    fn energy_balance_along_own_motion(c in power_case()) {
        dynamics::energy_balance_along_own_motion(&Oracle, &c)?;
    }

    #[test]
    fn energy_conserved_in_free_motion(c in free_motion_case()) {
        dynamics::energy_conserved_in_free_motion(&Oracle, &c)?;
    }
}

proptest! {
    // Each case integrates 800 RK4 steps of the model (≈ 13 ms).
    #![proptest_config(config::theorem(192))]

    #[test]
    fn oracle_simulation_balances_energy(c in energy_case()) {
        dynamics::oracle_simulation_balances_energy(&c)?;
    }
}

proptest! {
    // Each case stacks and decomposes a regressor of up to 490 × 70 (≈ 3 ms).
    #![proptest_config(config::theorem(384))]

    #[test]
    fn base_parameters_reproduce_newton_euler(c in robot_case()) {
        dynamics::base_parameters_reproduce_newton_euler(&c)?;
    }

    #[test]
    fn base_parameter_count_is_regressor_rank(c in robot_case()) {
        dynamics::base_parameter_count_is_regressor_rank(&c)?;
    }
}

/// The energy strategies draw their special cases with real probability: at rest (`q̇ = 0`,
/// where the power balance is checked to second order, `Ë = q̈ᵀτ`) and without effort
/// (`τ = 0`), each with probability [`properties::strategies::SPECIAL_CASE_PROBABILITY`],
/// independently; every other draw is in motion with a non-zero effort. Over 4000 draws
/// each frequency is within ±0.05 of ¼ (7 standard deviations), and both together (a free
/// motion from rest) occur.
#[test]
fn energy_strategies_draw_rest_and_zero_effort() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::TestRunner;
    let p = properties::strategies::SPECIAL_CASE_PROBABILITY;
    let draws = 4000;
    let mut runner = TestRunner::new(config::theorem(1));
    let (mut rest, mut free, mut both) = (0usize, 0usize, 0usize);
    for _ in 0..draws {
        let c = power_case().new_tree(&mut runner).unwrap().current();
        let at_rest = c.case.dq.iter().all(|v| *v == 0.0);
        let no_effort = c.tau.iter().all(|t| *t == 0.0);
        rest += usize::from(at_rest);
        free += usize::from(no_effort);
        both += usize::from(at_rest && no_effort);
    }
    let frequency = |k: usize| k as f64 / draws as f64;
    assert!((frequency(rest) - p).abs() < 0.05, "power_case at rest: {}", frequency(rest));
    assert!((frequency(free) - p).abs() < 0.05, "power_case with τ = 0: {}", frequency(free));
    assert!(both > 0, "power_case never draws a free motion from rest");
    let rest = (0..draws).filter(|_| free_motion_case().new_tree(&mut runner).unwrap().current().dq.iter().all(|v| *v == 0.0)).count();
    assert!((frequency(rest) - p).abs() < 0.05, "free_motion_case at rest: {}", frequency(rest));
}

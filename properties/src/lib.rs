//! # properties
//!
//! The exam's results as theorems over random robots and states (proptest), the
//! strategies that generate well-posed inputs, and the grading contract that lets any
//! implementation be checked against them.
//!
//! Data flows one way: fixtures → oracle → theorems → checks.

pub mod compare;
pub mod config;
pub mod contract;
pub mod grade;
pub mod process;
pub mod strategies;
pub mod submissions;
pub mod theorems;
pub mod variants;

pub use faer;
pub use oracle;

/// Expands into one `#[test]` per grading check, named after the check, that runs it
/// against the submission and fails with the check's claim, the shrunk counterexample,
/// what differs and the seed:
///
/// ```text
/// properties::grade!(MySubmission);                                  // every check
/// properties::grade!(MySubmission, only: [Redundancy, EnergyDecrease]); // some contracts
/// ```
///
/// The submission expression is evaluated once per test; its type must implement every
/// contract trait (empty `impl`s mean "not implemented") and be `Send + Sync + 'static`.
#[macro_export]
macro_rules! grade {
    ($submission:expr) => {
        $crate::grade!($submission, only: [Redundancy, Dynamics, Ex2Model, EnergyDecrease]);
    };
    ($submission:expr, only: [$($contract:ident),* $(,)?]) => {
        $crate::__grade_tests!(($submission; stringify!($($contract),*));
            kinematics_matches_oracle, jacobian_is_derivative_of_position, pseudoinverse_penrose, pseudoinverse_of_rank_deficient_product, pg_realises_primary_task,
            pg_secondary_term_in_null_space, pg_matches_oracle, tp_equals_pg_when_realisable,
            tp_realises_both_tasks_and_is_shorter, tp_second_task_least_squares,
            tp_bounded_for_rank_deficient_second_task, tp_matches_oracle, clearance_is_brute_force_minimum,
            clearance_gradient_matches_finite_differences, clearance_matches_oracle, ex2_model_matches_oracle,
            ex2_factorization_is_christoffel, ex2_regressor_is_valid_and_minimal, ex2_desired_torque,
            ex2_equilibria_are_complete, ex2_balancing_cancels_gravity, ex2_tip_acceleration,
            dynamics_inertia_matrix_spd, dynamics_s_reproduces_c, dynamics_mdot_minus_2s_skew, dynamics_s_is_christoffel,
            dynamics_ne_equals_model, dynamics_ne0_at_rest_is_zero, dynamics_static_wrench, dynamics_wrench_in_motion,
            dynamics_gravity_is_potential_gradient, dynamics_kinetic_energy, dynamics_energy_balance,
            dynamics_energy_conserved, dynamics_ne_matches_oracle, dynamics_m_matches_oracle, dynamics_g_matches_oracle,
            dynamics_j_matches_oracle, ex4_bang_bang, ex4_half_gravity, ex4_energy_decreases_from_rest,
            ex1_exam_answers, ex3_exam_answers, ex4_exam_answers
        );
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __grade_tests {
    (($submission:expr; $contracts:expr); $($name:ident),* $(,)?) => {
        $(
            #[test]
            fn $name() {
                $crate::grade::run::run_as_test(stringify!($name), $contracts, ::std::sync::Arc::new($submission));
            }
        )*

        /// The generated tests cover the whole registry (a check added to the harness
        /// without a test here would silently go ungraded).
        #[test]
        fn every_check_has_a_test() {
            $crate::grade::run::assert_names_cover_registry(&[$(stringify!($name)),*]);
        }
    };
}

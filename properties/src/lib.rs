//! # midterm-harness (library `properties`)
//!
//! The results of the Robotics 2 midterm of 24 April 2024 as theorems over random robots
//! and states (proptest), the strategies that generate well-posed inputs, and a grading
//! contract that checks any implementation against the theorems and against the reference
//! implementation, [`oracle`] (`midterm-oracle`):
//!
//! - [`contract`]: the traits a submission implements (`Redundancy`, `Dynamics`,
//!   `Ex2Model`, `EnergyDecrease`); every method defaults to "not implemented". They are
//!   the package `midterm-contract` (with the robot types and the protocol's server),
//!   re-exported: a student's crate depends on it, and on the harness as a dev-dependency;
//! - [`grade!`]: one `#[test]` per check of the contracts (or checks) you select;
//! - [`mod@grade`]: the checks, the runner (fixed seeds, shrinking inside the hypotheses, time
//!   budgets), the report and its Gradescope export;
//! - [`theorems`] and [`strategies`]: the claims and their well-posed inputs;
//! - [`process`]: the same checks against a program in any language, over JSON-RPC 2.0;
//! - [`answers`]: the exam as written — an answer file of formulas graded against the
//!   oracle at random points, after a dimensional analysis, with feedback on where it is
//!   wrong (`midterm answers check`).
//!
//! Conventions (standard DH, Jacobians `6×n` with linear rows first in the base frame, the
//! wrench the end-effector exerts on the environment) are those of [`oracle`].
//!
//! ## A maintainer's use
//!
//! A crate that computes dynamics adds the harness as a dev-dependency and, in
//! `tests/grade.rs`, implements [`contract::Dynamics`] for a type of its own by calling its
//! library, then lets `grade!` generate the tests of the methods it provides:
//!
//! ```
//! use properties::contract::{Answer, Dynamics};
//! use properties::faer::Mat;
//! use properties::oracle::dynamics::Robot;
//!
//! /// My library's dynamics (here, for the example, the oracle's own functions).
//! struct MyDynamics;
//!
//! impl Dynamics for MyDynamics {
//!     /// `M(q)`, `n×n`.
//!     fn inertia_matrix(&self, robot: &Robot, q: &[f64]) -> Answer<Mat<f64>> {
//!         Ok(properties::oracle::dynamics::inertia_matrix(robot, q)?)
//!     }
//!     /// `g(q) = ∂U/∂q`.
//!     fn gravity_terms(&self, robot: &Robot, q: &[f64]) -> Answer<Vec<f64>> {
//!         Ok(properties::oracle::dynamics::gravity_terms(robot, q)?)
//!     }
//! }
//!
//! // One #[test] per named check; `only: [Dynamics]` alone would also grade the methods
//! // left out, as "not implemented".
//! properties::grade!(MyDynamics, only: [Dynamics], checks: [dynamics_m_matches_oracle, dynamics_g_matches_oracle]);
//! # fn main() {
//! #     // What `cargo test` runs for each generated test:
//! #     properties::grade::run::run_selected_as_test("dynamics_m_matches_oracle", &["Dynamics"], __midterm_graded_submission());
//! #     properties::grade::run::run_selected_as_test("dynamics_g_matches_oracle", &["Dynamics"], __midterm_graded_submission());
//! # }
//! ```
//!
//! `cargo test` then runs `dynamics_m_matches_oracle` and `dynamics_g_matches_oracle`; a
//! failure prints the claim, the shrunk robot and state, expected against obtained, and the
//! seed. `MIDTERM_SEED` pins the seed and `MIDTERM_CASE_SCALE` raises the number of cases.
//!
//! Data flows one way: contract → oracle → theorems → checks (fixtures → oracle).

#![deny(missing_docs)]

pub mod answers;
pub mod compare;
pub mod config;
pub mod contract;
pub mod error;
pub mod grade;
pub mod outcome;
pub mod printable;
pub mod process;
pub mod strategies;
pub mod submissions;
pub mod theorems;
pub mod variants;

pub use faer;
pub use oracle;

/// Expands into one `#[test]` per grading check of the selected contracts, named after the
/// check, that runs it against the submission and fails with the check's claim, the shrunk
/// counterexample, what differs and the seed:
///
/// ```text
/// properties::grade!(MySubmission);                                  // every check
/// properties::grade!(MySubmission, only: [Redundancy, EnergyDecrease]); // some contracts
/// properties::grade!(MyDynamics, only: [Dynamics], checks: [dynamics_m_matches_oracle]); // some checks
/// ```
///
/// With `checks: [...]`, only the named checks become tests (a crate that provides some
/// methods of a trait, graded on them in its CI); a name that is not a check of the
/// selected contracts fails its test with the valid names.
///
/// The submission's type implements the selected contract traits only (wrapped in a
/// [`contract::selection::Selection`], which answers "not implemented" for the others) and
/// is `Send + Sync + 'static`; the expression is evaluated once per test. The checks of
/// contracts not selected generate no test at all. A name that is not a contract is a
/// compile error that lists the contracts; so is an empty `only: []` or `checks: []`, which
/// would grade nothing. Use it once per test file.
#[macro_export]
macro_rules! grade {
    ($submission:expr) => {
        $crate::grade!($submission, only: [Redundancy, Dynamics, Ex2Model, EnergyDecrease]);
    };
    // An empty list would generate no test at all, and `cargo test` would pass.
    ($submission:expr, only: [$(,)?] $(, checks: [$($check:ident),* $(,)?])?) => {
        ::core::compile_error!("grade!: `only: []` grades nothing; name the contracts the crate implements, e.g. `only: [Redundancy]`");
    };
    ($submission:expr, only: [$($contract:ident),* $(,)?], checks: [$(,)?]) => {
        ::core::compile_error!("grade!: `checks: []` grades nothing; leave `checks:` out to be graded on every check of the contracts");
    };
    ($submission:expr, only: [$($contract:ident),* $(,)?]) => {
        $crate::__grade_select!(($submission) [$($contract)*] [Unselected Unselected Unselected Unselected] $($contract)*);
    };
    ($submission:expr, only: [$($contract:ident),* $(,)?], checks: [$($check:ident),* $(,)?]) => {
        $crate::__grade_select!(($submission) (checks [$($contract)*] $($check)*) [Unselected Unselected Unselected Unselected] $($contract)*);
    };
}

/// Reads the `only:` list into one marker per contract (in the order Redundancy,
/// Dynamics, Ex2Model, EnergyDecrease), then emits the submission and the tests.
#[doc(hidden)]
#[macro_export]
macro_rules! __grade_select {
    (($submission:expr) [$($contract:ident)*] [$r:ident $d:ident $x:ident $e:ident]) => {
        fn __midterm_graded_submission() -> $crate::grade::Shared {
            use $crate::contract::selection::{Selected, Selection, Unselected};
            ::std::sync::Arc::new(Selection::<_, $r, $d, $x, $e>::new($submission))
        }
        $($crate::__grade_tests!($contract);)*
    };
    (($submission:expr) (checks [$($contract:ident)*] $($check:ident)*) [$r:ident $d:ident $x:ident $e:ident]) => {
        fn __midterm_graded_submission() -> $crate::grade::Shared {
            use $crate::contract::selection::{Selected, Selection, Unselected};
            ::std::sync::Arc::new(Selection::<_, $r, $d, $x, $e>::new($submission))
        }
        const __MIDTERM_CONTRACTS: &[&str] = &[$(stringify!($contract)),*];
        $(
            #[test]
            fn $check() {
                $crate::grade::run::run_selected_as_test(stringify!($check), __MIDTERM_CONTRACTS, __midterm_graded_submission());
            }
        )*
    };
    (($submission:expr) $all:tt [$r:ident $d:ident $x:ident $e:ident] Redundancy $($rest:ident)*) => {
        $crate::__grade_select!(($submission) $all [Selected $d $x $e] $($rest)*);
    };
    (($submission:expr) $all:tt [$r:ident $d:ident $x:ident $e:ident] Dynamics $($rest:ident)*) => {
        $crate::__grade_select!(($submission) $all [$r Selected $x $e] $($rest)*);
    };
    (($submission:expr) $all:tt [$r:ident $d:ident $x:ident $e:ident] Ex2Model $($rest:ident)*) => {
        $crate::__grade_select!(($submission) $all [$r $d Selected $e] $($rest)*);
    };
    (($submission:expr) $all:tt [$r:ident $d:ident $x:ident $e:ident] EnergyDecrease $($rest:ident)*) => {
        $crate::__grade_select!(($submission) $all [$r $d $x Selected] $($rest)*);
    };
    (($submission:expr) $all:tt $slots:tt $unknown:ident $($rest:ident)*) => {
        ::core::compile_error!(::core::concat!(
            "grade!: there is no contract named `", ::core::stringify!($unknown),
            "`; the contracts are Redundancy, Dynamics, Ex2Model and EnergyDecrease"
        ));
    };
}

/// The tests of one contract's checks. The lists are checked against the registry by a
/// generated test per contract, so a check added to the harness cannot go ungraded.
#[doc(hidden)]
#[macro_export]
macro_rules! __grade_tests {
    (Redundancy) => {
        $crate::__grade_check_tests!("Redundancy", every_redundancy_check_has_a_test;
            kinematics_matches_oracle, jacobian_is_derivative_of_position, pseudoinverse_penrose, pseudoinverse_of_rank_deficient_product,
            pg_realises_primary_task, pg_secondary_term_in_null_space, pg_matches_oracle, tp_equals_pg_when_realisable,
            tp_realises_both_tasks_and_is_shorter, tp_second_task_least_squares, tp_bounded_for_rank_deficient_second_task,
            tp_matches_oracle, clearance_is_brute_force_minimum, clearance_gradient_matches_finite_differences,
            clearance_matches_oracle, clearance_spatial_is_brute_force_minimum, clearance_spatial_gradient_matches_finite_differences,
            clearance_spatial_matches_oracle, ex1_exam_answers);
    };
    (Ex2Model) => {
        $crate::__grade_check_tests!("Ex2Model", every_ex2model_check_has_a_test;
            ex2_model_matches_oracle, ex2_factorization_is_christoffel, ex2_regressor_is_valid_and_minimal, ex2_desired_torque,
            ex2_equilibria_are_complete, ex2_balancing_cancels_gravity, ex2_tip_acceleration);
    };
    (Dynamics) => {
        $crate::__grade_check_tests!("Dynamics", every_dynamics_check_has_a_test;
            dynamics_inertia_matrix_spd, dynamics_s_reproduces_c, dynamics_mdot_minus_2s_skew, dynamics_s_is_christoffel,
            dynamics_ne_equals_model, dynamics_ne0_at_rest_is_zero, dynamics_static_wrench, dynamics_wrench_in_motion,
            dynamics_gravity_is_potential_gradient, dynamics_kinetic_energy, dynamics_energy_balance, dynamics_energy_conserved,
            dynamics_ne_matches_oracle, dynamics_m_matches_oracle, dynamics_g_matches_oracle, dynamics_energy_matches_oracle,
            dynamics_j_matches_oracle,
            ex3_exam_answers);
    };
    (EnergyDecrease) => {
        $crate::__grade_check_tests!("EnergyDecrease", every_energydecrease_check_has_a_test;
            ex4_bang_bang, ex4_half_gravity, ex4_energy_decreases_from_rest, ex4_exam_answers);
    };
    // Unknown names are reported by `__grade_select`.
    ($unknown:ident) => {};
}

#[doc(hidden)]
#[macro_export]
macro_rules! __grade_check_tests {
    ($contract:literal, $cover:ident; $($name:ident),* $(,)?) => {
        $(
            #[test]
            fn $name() {
                $crate::grade::run::run_as_test(stringify!($name), __midterm_graded_submission());
            }
        )*

        #[test]
        fn $cover() {
            $crate::grade::run::assert_names_cover_contract($contract, &[$(stringify!($name)),*]);
        }
    };
}

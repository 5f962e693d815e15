//! Every theorem can fail: each plausible wrong implementation aimed at it is rejected,
//! with a shrunk counterexample. A theorem that no mutant can fail would be a defect.

use properties::strategies::{clearance_case, pg_case, spatial_clearance_case, tp_case};
use properties::submissions::mutants::RedundancyMutant::{self, *};
use properties::theorems::{clearance, falsify, redundancy};

const CASES: u32 = 256;

fn assert_rejected(theorem: &str, mutant: impl std::fmt::Debug, found: Result<Option<String>, String>) {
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
/// Hypothesis of the swapped order: `J₂` (now the primary task) well conditioned too.
#[test]
fn tp_equals_pg_holds_for_either_task_order() {
    use proptest::strategy::Strategy;
    let cases = tp_case().prop_filter("κ(J₂) ≤ KAPPA_MAX", |c| properties::strategies::condition_number(&c.j2) <= properties::strategies::KAPPA_MAX);
    let found = falsify(cases, CASES, |c| redundancy::tp_equals_pg_when_realisable(&SwappedTaskOrder, c));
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
fn kinematics_theorems_reject_the_off_by_one_jacobian() {
    let m = JacobianAxisOffByOne;
    assert_rejected("jacobian_is_derivative_of_position", m, falsify(properties::strategies::redundant_arm(), CASES, |c| properties::theorems::kinematics::jacobian_is_derivative_of_position(&m, c)));
    assert_rejected("kinematics_matches_oracle", m, falsify(properties::strategies::redundant_arm(), CASES, |c| properties::theorems::kinematics::kinematics_matches_oracle(&m, c)));
}

// ---------------------------------------------------------------------------------------
// Clearance of spatial chains: mistakes invisible on planar arms.
// ---------------------------------------------------------------------------------------

#[test]
fn brute_force_clearance_of_spatial_chains_rejects_a_skeleton_without_knees() {
    let m = SkeletonWithoutKnees;
    assert_rejected("clearance_is_brute_force_minimum", m, falsify(spatial_clearance_case(), CASES, |c| clearance::clearance_is_brute_force_minimum(&m, c)));
}

#[test]
fn finite_differences_on_spatial_chains_reject_a_revolute_only_jacobian() {
    let m = ClearanceJacobianAllRevolute;
    assert_rejected(
        "clearance_gradient_matches_finite_differences",
        m,
        falsify(spatial_clearance_case(), CASES, |c| clearance::clearance_gradient_matches_finite_differences(&m, c)),
    );
}

#[test]
fn every_mutant_is_rejected_by_some_theorem() {
    // The tests above name, for each mutant, a theorem that rejects it; this keeps the list complete.
    let covered = [
        JacobianAxisOffByOne,
        PinvByTranspose,
        NoProjector,
        SwappedTaskOrder,
        UnrestrictedSecondTask,
        NoRankTolerance,
        VerticesOnly,
        EndEffectorGradient,
        UnnormalisedGradient,
        SkeletonWithoutKnees,
        ClearanceJacobianAllRevolute,
    ];
    for m in RedundancyMutant::ALL {
        assert!(covered.contains(&m), "{m:?} has no test showing a theorem rejects it");
    }
}

// ---------------------------------------------------------------------------------------
// Dynamics: each mutant of `DynamicsMutant` is rejected by a named theorem.
// ---------------------------------------------------------------------------------------

use properties::strategies::{free_motion_case, power_case, robot_case, RobotCase};
use properties::submissions::mutants::DynamicsMutant as D;
use properties::theorems::dynamics;

fn assert_dynamics_rejected(theorem: &str, mutant: D, found: Result<Option<String>, String>) {
    match found {
        Ok(Some(counterexample)) => eprintln!("{theorem} rejects {mutant:?}:\n{counterexample}\n"),
        Ok(None) => panic!("{theorem} accepted the wrong implementation {mutant:?} on {CASES} cases"),
        Err(abort) => panic!("{theorem} could not run against {mutant:?}: {abort}"),
    }
}

/// A theorem over robot cases, for a mutant.
type DynamicsTheorem = fn(&D, &RobotCase) -> properties::outcome::Outcome;

fn reject_all(theorem: &str, check: DynamicsTheorem, mutants: &[D]) {
    for &m in mutants {
        assert_dynamics_rejected(theorem, m, falsify(robot_case(), CASES, |c| check(&m, c)));
    }
}

#[test]
fn skew_symmetry_rejects_flipped_coriolis_and_non_christoffel_factorization() {
    reject_all("mdot_minus_two_s_is_skew_symmetric", dynamics::mdot_minus_two_s_is_skew_symmetric, &[D::CoriolisSignFlipped, D::NonChristoffelFactorization, D::DiagonalInertiaMatrix]);
}

/// The exam's point: `S q̇ = c` does not make `S` the Christoffel factorization. The
/// mutant's `S' = Ṁ − ½ (∂(M q̇)/∂q)ᵀ` reproduces `c` on every case, yet `Ṁ − 2S'` is not
/// skew-symmetric.
#[test]
fn non_christoffel_factorization_reproduces_c_but_fails_skew_symmetry() {
    let m = D::NonChristoffelFactorization;
    let reproduces = falsify(robot_case(), CASES, |c| dynamics::factorization_reproduces_velocity_terms(&m, c));
    assert_eq!(reproduces, Ok(None), "S' q̇ = c must hold for {m:?}");
    assert_dynamics_rejected("mdot_minus_two_s_is_skew_symmetric", m, falsify(robot_case(), CASES, |c| dynamics::mdot_minus_two_s_is_skew_symmetric(&m, c)));
}

#[test]
fn christoffel_check_rejects_flipped_coriolis_and_non_christoffel_factorization() {
    reject_all("factorization_is_christoffel", dynamics::factorization_is_christoffel, &[D::CoriolisSignFlipped, D::NonChristoffelFactorization, D::DiagonalInertiaMatrix]);
}

#[test]
fn wrench_in_motion_rejects_wrong_frame_wrong_point_and_wrong_prismatic_columns() {
    reject_all(
        "wrench_adds_jacobian_transpose_in_motion",
        dynamics::wrench_adds_jacobian_transpose_in_motion,
        &[D::WrenchInEndEffectorFrame, D::WrenchMomentAboutBaseOrigin, D::PrismaticJacobianAsRevolute],
    );
}

#[test]
fn newton_euler_model_rejects_diagonal_inertia() {
    // NE delegates to the oracle while M is diagonal: NE ≠ M q̈ + c + g.
    reject_all("newton_euler_equals_model_terms", dynamics::newton_euler_equals_model_terms, &[D::DiagonalInertiaMatrix]);
}

/// `NE = M q̈ + c + g` is a consistency check: a mistake made the same way in `NE`, `c`
/// and `g` passes it (and is caught by the skew symmetry, the energy or the oracle).
#[test]
fn consistent_mistakes_pass_the_model_identity() {
    for m in [D::CoriolisSignFlipped, D::GravitySignFlipped, D::ComOffsetDropped] {
        assert_eq!(falsify(robot_case(), CASES, |c| dynamics::newton_euler_equals_model_terms(&m, c)), Ok(None), "{m:?} is consistent");
    }
}

#[test]
fn rest_without_gravity_rejects_ignored_gravity_switch() {
    reject_all("newton_euler_at_rest_without_gravity_is_zero", dynamics::newton_euler_at_rest_without_gravity_is_zero, &[D::GravitySwitchIgnored]);
}

#[test]
fn static_wrench_rejects_wrong_frame_wrong_point_and_wrong_prismatic_columns() {
    reject_all(
        "static_wrench_is_jacobian_transpose",
        dynamics::static_wrench_is_jacobian_transpose,
        &[D::WrenchInEndEffectorFrame, D::WrenchMomentAboutBaseOrigin, D::PrismaticJacobianAsRevolute],
    );
}

#[test]
fn potential_gradient_rejects_flipped_gravity() {
    reject_all("gravity_terms_are_potential_gradient", dynamics::gravity_terms_are_potential_gradient, &[D::GravitySignFlipped]);
}

#[test]
fn quadratic_kinetic_energy_rejects_diagonal_inertia() {
    reject_all("kinetic_energy_is_quadratic_form", dynamics::kinetic_energy_is_quadratic_form, &[D::DiagonalInertiaMatrix]);
}

#[test]
fn differential_checks_reject_data_and_convention_mistakes() {
    reject_all(
        "inverse_dynamics_matches_oracle",
        dynamics::inverse_dynamics_matches_oracle,
        &[D::CoriolisSignFlipped, D::ComOffsetDropped, D::WrenchInEndEffectorFrame, D::WrenchMomentAboutBaseOrigin, D::GravitySignFlipped],
    );
    reject_all("inertia_matrix_matches_oracle", dynamics::inertia_matrix_matches_oracle, &[D::ComOffsetDropped, D::DiagonalInertiaMatrix]);
    reject_all("gravity_terms_match_oracle", dynamics::gravity_terms_match_oracle, &[D::ComOffsetDropped, D::GravitySignFlipped]);
    reject_all("jacobian_matches_oracle", dynamics::jacobian_matches_oracle, &[D::PrismaticJacobianAsRevolute]);
    reject_all("energy_matches_oracle", dynamics::energy_matches_oracle, &[D::ComOffsetDropped, D::PotentialEnergyOffset]);
}

/// A potential energy with another reference is consistent with everything but the
/// contract: `g = ∂U/∂q` and the energy balance accept it, only the oracle's `U` rejects it.
#[test]
fn offset_potential_energy_is_self_consistent() {
    let m = D::PotentialEnergyOffset;
    assert_eq!(falsify(robot_case(), CASES, |c| dynamics::gravity_terms_are_potential_gradient(&m, c)), Ok(None));
    assert_eq!(falsify(free_motion_case(), CASES, |c| dynamics::energy_conserved_in_free_motion(&m, c)), Ok(None));
}

/// The COM-free model is self-consistent (it is the exact model of another robot): every
/// self-consistency theorem accepts it, only the comparison with the oracle rejects it.
#[test]
fn com_free_model_is_self_consistent() {
    let m = D::ComOffsetDropped;
    for (name, check) in [
        ("newton_euler_equals_model_terms", dynamics::newton_euler_equals_model_terms as DynamicsTheorem),
        ("mdot_minus_two_s_is_skew_symmetric", dynamics::mdot_minus_two_s_is_skew_symmetric),
        ("gravity_terms_are_potential_gradient", dynamics::gravity_terms_are_potential_gradient),
        ("kinetic_energy_is_quadratic_form", dynamics::kinetic_energy_is_quadratic_form),
        ("factorization_is_christoffel", dynamics::factorization_is_christoffel),
        ("static_wrench_is_jacobian_transpose", dynamics::static_wrench_is_jacobian_transpose),
    ] {
        assert_eq!(falsify(robot_case(), CASES, |c| check(&m, c)), Ok(None), "{name} must accept the self-consistent {m:?}");
    }
}

#[test]
fn energy_balance_rejects_inconsistent_models() {
    for m in [D::CoriolisSignFlipped, D::GravitySignFlipped, D::DiagonalInertiaMatrix] {
        assert_dynamics_rejected("energy_balance_along_own_motion", m, falsify(power_case(), 64, |c| dynamics::energy_balance_along_own_motion(&m, c)));
        assert_dynamics_rejected("energy_conserved_in_free_motion", m, falsify(free_motion_case(), 64, |c| dynamics::energy_conserved_in_free_motion(&m, c)));
    }
}

/// From rest the balance is checked to second order (`Ë = q̈ᵀτ`), which can fail too: a
/// wrong `g` or `M` changes `q̈ = M⁻¹(τ − g)` there, while the Coriolis terms vanish at rest
/// and their sign cannot matter.
#[test]
fn energy_balance_from_rest_rejects_wrong_gravity_and_inertia_but_not_coriolis() {
    use proptest::strategy::Strategy;
    let at_rest = || {
        power_case().prop_map(|mut c| {
            c.case.dq.iter_mut().for_each(|v| *v = 0.0);
            c
        })
    };
    for m in [D::GravitySignFlipped, D::DiagonalInertiaMatrix] {
        assert_dynamics_rejected("energy_balance_along_own_motion (at rest)", m, falsify(at_rest(), 64, |c| dynamics::energy_balance_along_own_motion(&m, c)));
    }
    let m = D::CoriolisSignFlipped;
    assert_eq!(falsify(at_rest(), 64, |c| dynamics::energy_balance_along_own_motion(&m, c)), Ok(None), "{m:?} at rest");
}

/// Plausible mistakes in the energy itself, the model (`M`, `c`, `g`) being the oracle's.
#[derive(Clone, Copy, Debug)]
enum WrongEnergy {
    /// `T = q̇ᵀ M q̇`: the ½ forgotten.
    KineticWithoutHalf,
    /// `T = ½ Σ m_i ‖v_ci‖²`: the rotational energy `½ ω_iᵀ I_i ω_i` forgotten.
    KineticWithoutRotation,
    /// `U = +Σ m_i g₀ᵀ p_ci`: the sign of the potential energy flipped.
    PotentialSignFlipped,
    /// `T` larger by 10⁻⁴ relative (a rounded constant): the tolerance is that tight.
    KineticOffByOneIn10000,
}

impl WrongEnergy {
    const ALL: [WrongEnergy; 4] = [WrongEnergy::KineticWithoutHalf, WrongEnergy::KineticWithoutRotation, WrongEnergy::PotentialSignFlipped, WrongEnergy::KineticOffByOneIn10000];
}

impl properties::contract::Dynamics for WrongEnergy {
    fn inertia_matrix(&self, robot: &oracle::dynamics::Robot, q: &[f64]) -> properties::contract::Answer<faer::Mat<f64>> {
        properties::contract::Dynamics::inertia_matrix(&properties::submissions::Oracle, robot, q)
    }
    fn velocity_terms(&self, robot: &oracle::dynamics::Robot, q: &[f64], dq: &[f64]) -> properties::contract::Answer<Vec<f64>> {
        properties::contract::Dynamics::velocity_terms(&properties::submissions::Oracle, robot, q, dq)
    }
    fn gravity_terms(&self, robot: &oracle::dynamics::Robot, q: &[f64]) -> properties::contract::Answer<Vec<f64>> {
        properties::contract::Dynamics::gravity_terms(&properties::submissions::Oracle, robot, q)
    }
    fn energy(&self, robot: &oracle::dynamics::Robot, q: &[f64], dq: &[f64]) -> properties::contract::Answer<(f64, f64)> {
        let oracle = properties::submissions::Oracle;
        let (t, u) = oracle.energy(robot, q, dq)?;
        Ok(match self {
            WrongEnergy::KineticWithoutHalf => (2.0 * t, u),
            WrongEnergy::KineticWithoutRotation => {
                let point_masses = robot.bodies().iter().map(|b| oracle::dynamics::RigidBody { inertia: [[0.0; 3]; 3], ..*b }).collect();
                (oracle.energy(&oracle::dynamics::Robot::new(robot.chain().clone(), point_masses, robot.gravity())?, q, dq)?.0, u)
            }
            WrongEnergy::PotentialSignFlipped => (t, -u),
            WrongEnergy::KineticOffByOneIn10000 => (t * (1.0 + 1e-4), u),
        })
    }
}

/// A wrong energy with a right model fails both power balances, in motion (`Ė ≠ q̇ᵀτ`) and
/// from rest (`Ë ≠ q̈ᵀτ`: a wrong `U` changes `gᵀq̈`, a wrong `T` changes `q̈ᵀMq̈`), down
/// to a kinetic energy off by 10⁻⁴ relative.
#[test]
fn power_balance_rejects_wrong_energies_in_motion_and_from_rest() {
    use proptest::strategy::Strategy;
    let moving = || power_case().prop_filter("in motion", |c| c.case.dq.iter().any(|v| *v != 0.0));
    let at_rest = || {
        power_case().prop_map(|mut c| {
            c.case.dq.iter_mut().for_each(|v| *v = 0.0);
            c
        })
    };
    let free_at_rest = || {
        free_motion_case().prop_map(|mut c| {
            c.dq.iter_mut().for_each(|v| *v = 0.0);
            c
        })
    };
    for m in WrongEnergy::ALL {
        assert_rejected("energy_balance_along_own_motion (in motion)", m, falsify(moving(), CASES, |c| dynamics::energy_balance_along_own_motion(&m, c)));
        assert_rejected("energy_balance_along_own_motion (at rest)", m, falsify(at_rest(), CASES, |c| dynamics::energy_balance_along_own_motion(&m, c)));
        assert_rejected("energy_conserved_in_free_motion", m, falsify(free_motion_case(), CASES, |c| dynamics::energy_conserved_in_free_motion(&m, c)));
        assert_rejected("energy_conserved_in_free_motion (at rest)", m, falsify(free_at_rest(), CASES, |c| dynamics::energy_conserved_in_free_motion(&m, c)));
    }
}

/// The theorem that rejects each mutant (exhaustive: a new mutant needs an entry).
fn killer(m: D) -> (&'static str, DynamicsTheorem) {
    match m {
        D::CoriolisSignFlipped => ("mdot_minus_two_s_is_skew_symmetric", dynamics::mdot_minus_two_s_is_skew_symmetric),
        D::ComOffsetDropped => ("inertia_matrix_matches_oracle", dynamics::inertia_matrix_matches_oracle),
        D::WrenchInEndEffectorFrame => ("static_wrench_is_jacobian_transpose", dynamics::static_wrench_is_jacobian_transpose),
        D::WrenchMomentAboutBaseOrigin => ("static_wrench_is_jacobian_transpose", dynamics::static_wrench_is_jacobian_transpose),
        D::GravitySignFlipped => ("gravity_terms_are_potential_gradient", dynamics::gravity_terms_are_potential_gradient),
        D::GravitySwitchIgnored => ("newton_euler_at_rest_without_gravity_is_zero", dynamics::newton_euler_at_rest_without_gravity_is_zero),
        D::NonChristoffelFactorization => ("mdot_minus_two_s_is_skew_symmetric", dynamics::mdot_minus_two_s_is_skew_symmetric),
        D::DiagonalInertiaMatrix => ("newton_euler_equals_model_terms", dynamics::newton_euler_equals_model_terms),
        D::PrismaticJacobianAsRevolute => ("jacobian_matches_oracle", dynamics::jacobian_matches_oracle),
        D::PotentialEnergyOffset => ("energy_matches_oracle", dynamics::energy_matches_oracle),
    }
}

#[test]
fn every_dynamics_mutant_is_rejected() {
    for m in D::ALL {
        let (name, check) = killer(m);
        assert_dynamics_rejected(name, m, falsify(robot_case(), CASES, |c| check(&m, c)));
    }
}

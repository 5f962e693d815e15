//! The `grade!` macro: one passing test per check for the oracle; a submission that
//! implements one contract only compiles and is graded on it alone.

properties::grade!(properties::submissions::Oracle);

/// A crate that implements `EnergyDecrease` and nothing else (no empty impls of the
/// other traits): it compiles, and only the four Exercise-4 checks become tests.
mod energy_only {
    use properties::contract::{Answer, EnergyDecrease};
    use properties::oracle::dynamics::Robot;
    use properties::submissions::Oracle;

    pub struct OnlyEnergy;

    impl EnergyDecrease for OnlyEnergy {
        fn fastest_energy_decrease(&self, robot: &Robot, q: &[f64], dq: &[f64], bounds: &[f64]) -> Answer<Vec<f64>> {
            Oracle.fastest_energy_decrease(robot, q, dq, bounds)
        }
        fn energy_decrease_at_rest(&self, robot: &Robot, q: &[f64], bounds: &[f64]) -> Answer<Vec<f64>> {
            Oracle.energy_decrease_at_rest(robot, q, bounds)
        }
    }

    properties::grade!(OnlyEnergy, only: [EnergyDecrease]);
}

/// The tests of this binary (from its own `--list`) are the oracle's full set and, in
/// `energy_only`, exactly the EnergyDecrease checks: a contract not selected generates no
/// test, so none of its checks can show as passing.
#[test]
fn unselected_contracts_generate_no_tests() {
    let out = std::process::Command::new(std::env::current_exe().unwrap()).args(["--list", "--format", "terse"]).output().unwrap();
    let list = String::from_utf8(out.stdout).unwrap();
    let mut energy_only: Vec<&str> = list.lines().filter_map(|l| l.strip_prefix("energy_only::")).filter_map(|l| l.strip_suffix(": test")).collect();
    energy_only.sort();
    assert_eq!(energy_only, ["every_energydecrease_check_has_a_test", "ex4_bang_bang", "ex4_energy_decreases_from_rest", "ex4_exam_answers", "ex4_half_gravity"]);
    let registry = properties::grade::registry().len();
    assert_eq!(list.lines().filter(|l| !l.contains("::") && l.ends_with(": test")).count(), registry + 4 + 1, "{list}");
}

/// A crate that provides two methods of `Dynamics` is graded on the checks of those two
/// only, with `checks: [...]`; a name that is not a check of the selected contracts fails
/// its test with the valid names.
mod some_checks {
    use properties::contract::{Answer, Dynamics};
    use properties::faer::Mat;
    use properties::oracle::dynamics::{gravity_terms, inertia_matrix, Robot};

    pub struct InertiaAndGravity;

    impl Dynamics for InertiaAndGravity {
        fn inertia_matrix(&self, robot: &Robot, q: &[f64]) -> Answer<Mat<f64>> {
            Ok(inertia_matrix(robot, q)?)
        }
        fn gravity_terms(&self, robot: &Robot, q: &[f64]) -> Answer<Vec<f64>> {
            Ok(gravity_terms(robot, q)?)
        }
    }

    properties::grade!(InertiaAndGravity, only: [Dynamics], checks: [dynamics_m_matches_oracle, dynamics_g_matches_oracle]);

    #[test]
    #[should_panic(expected = "there is no check named `dynamics_m_matches_oracel`; the checks of [\"Dynamics\"] are: dynamics_inertia_matrix_spd")]
    fn a_misspelt_check_fails_with_the_valid_names() {
        properties::grade::run::run_selected_as_test("dynamics_m_matches_oracel", &["Dynamics"], __midterm_graded_submission());
    }

    #[test]
    #[should_panic(expected = "`ex4_bang_bang` is a check of EnergyDecrease, which is not in only")]
    fn a_check_of_an_unselected_contract_fails() {
        properties::grade::run::run_selected_as_test("ex4_bang_bang", &["Dynamics"], __midterm_graded_submission());
    }
}

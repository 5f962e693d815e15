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

//! Exercises 3 and 4 from their fixtures, their theorems, and the snapshots.

mod common;

use common::{snapshot_settings, SNAPSHOT_DIGITS};
use oracle::exam::{ex3, ex4};
use proptest::prelude::*;
use properties::config;
use properties::strategies::exam::{ex2_max_abs_gravity, ex2_parameters, ex4_case};
use properties::submissions::energy_mutants::EnergyMutant::{self, *};
use properties::submissions::Oracle;
use properties::theorems::{energy, falsify};

#[test]
fn ex3_free_space_is_zero_and_the_wrench_gives_jacobian_transpose() {
    oracle::init();
    let s = ex3::solve(&ex3::Ex3Fixture::exam().unwrap()).unwrap();
    assert!(s.free_space.iter().all(|u| *u == 0.0), "u = NE₀(q,0,0) = 0 exactly in free space: {:?}", s.free_space);
    for (u, jf) in s.with_wrench.iter().zip(&s.jacobian_transpose_wrench) {
        assert!((u - jf).abs() < 1e-12, "NE₀(q,0,0;F_e) = Jᵀ F_e");
    }
    assert!(s.singular_values.last().unwrap() > &0.1, "the fixture's configuration is nonsingular");
    let issues: Vec<_> = s.warnings.iter().map(|w| (w.link, w.issue)).collect();
    use oracle::dynamics::Issue::*;
    assert!(issues.contains(&(Some(1), MasslessWithInertia)) && issues.contains(&(Some(3), TriangleInequality)), "{issues:?}");
}

#[test]
fn ex3_strict_validation_refuses_the_published_puma() {
    let mut f = ex3::Ex3Fixture::exam().unwrap();
    f.robot.lenient = false;
    let err = ex3::solve(&f).unwrap_err().to_string();
    assert!(err.contains("link 1"), "{err}");
}

#[test]
fn ex4_answers_equal_the_closed_forms() {
    oracle::init();
    let f = ex4::Ex4Fixture::exam().unwrap();
    let s = ex4::solve(&f).unwrap();
    let closed = ex2_max_abs_gravity(&f.parameters);
    for i in 0..2 {
        assert!((s.max_abs_gravity[i] - closed[i]).abs() < 1e-9 * closed[i], "max|g_{}|: {} vs {}", i + 1, s.max_abs_gravity[i], closed[i]);
    }
    // Ë = −¼ gᵀM⁻¹g, T̈ = −Ë, Ü = 2Ë.
    let e = s.energy_second_derivative;
    assert!(e < 0.0);
    assert!((s.kinetic_second_derivative + e).abs() < 1e-9 * e.abs());
    assert!((s.potential_second_derivative - 2.0 * e).abs() < 1e-9 * e.abs());
    assert!(s.feasibility_ratio <= 0.1 + 1e-12, "g/2 is feasible by an order of magnitude");
    assert!((s.simulated_energy_change / s.predicted_energy_change - 1.0).abs() < 1e-2);
    assert_eq!(s.bang_bang[1], 0.0, "joint 2 is at rest: its torque is 0");
}

#[test]
fn snapshots() {
    oracle::init();
    let a3 = ex3::solve(&ex3::Ex3Fixture::exam().unwrap()).unwrap().answers();
    let a4 = ex4::solve(&ex4::Ex4Fixture::exam().unwrap()).unwrap().answers();
    snapshot_settings().bind(|| {
        insta::assert_snapshot!("ex3", a3.to_snapshot(SNAPSHOT_DIGITS));
        insta::assert_snapshot!("ex4", a4.to_snapshot(SNAPSHOT_DIGITS));
    });
}

proptest! {
    #![proptest_config(config::theorem(128))]

    #[test]
    fn bang_bang_minimises_energy_rate(c in ex4_case()) {
        energy::bang_bang_minimises_energy_rate(&Oracle, &c)?;
    }

    #[test]
    fn half_gravity_minimises_energy_acceleration(c in ex4_case()) {
        energy::half_gravity_minimises_energy_acceleration(&Oracle, &c)?;
    }

    #[test]
    fn energy_decreases_from_rest(c in ex4_case()) {
        energy::energy_decreases_from_rest(&Oracle, &c)?;
    }
}

proptest! {
    #![proptest_config(config::theorem(12))]

    /// The general multi-start maximisation of `|g_i|` finds the closed-form maximum.
    #[test]
    fn max_abs_gravity_matches_the_closed_form(p in ex2_parameters()) {
        let r = oracle::exam::ex2::robot(&p).unwrap();
        let found = ex4::max_abs_gravity(&r, 12).unwrap();
        let closed = ex2_max_abs_gravity(&p);
        for i in 0..2 {
            prop_assert!((found[i] - closed[i]).abs() <= 1e-9 * closed[i], "max|g_{}|: {} vs {}", i + 1, found[i], closed[i]);
        }
    }
}

fn assert_rejected(theorem: &str, m: EnergyMutant, found: Result<Option<String>, String>) {
    match found {
        Ok(Some(cex)) => eprintln!("{theorem} rejects {m:?}:\n{cex}\n"),
        Ok(None) => panic!("{theorem} accepted {m:?}"),
        Err(e) => panic!("{theorem} aborted on {m:?}: {e}"),
    }
}

#[test]
fn energy_theorems_reject_the_wrong_torques() {
    for m in [FlippedBangBang, UnitBangBang] {
        assert_rejected("bang_bang_minimises_energy_rate", m, falsify(ex4_case(), 128, |c| energy::bang_bang_minimises_energy_rate(&m, c)));
    }
    for m in [FullGravity, NegativeHalfGravity] {
        assert_rejected("half_gravity_minimises_energy_acceleration", m, falsify(ex4_case(), 128, |c| energy::half_gravity_minimises_energy_acceleration(&m, c)));
        assert_rejected("energy_decreases_from_rest", m, falsify(ex4_case(), 128, |c| energy::energy_decreases_from_rest(&m, c)));
    }
    assert_eq!(EnergyMutant::ALL.len(), 4, "every energy mutant is covered above");
}

//! The exam's frozen answers: the submission on the exam's own data against the official
//! printed output (to its printed 4 decimals).

use crate::compare::ensure;
use crate::contract::Submission;
use crate::theorems::answer;
use faer::Col;
use oracle::chain::Chain;
use oracle::clearance::Obstacle;
use oracle::vec3::Vec3;
use crate::outcome::Outcome;
use proptest::test_runner::TestCaseError;

fn printed(what: &str, got: &[f64], official: &[f64]) -> Outcome {
    ensure(got.len() == official.len(), || format!("{what}: {} entries, expected {}", got.len(), official.len()))?;
    for (i, (g, o)) in got.iter().zip(official).enumerate() {
        ensure(g.is_finite() && (g - o).abs() <= 0.5e-4 + 1e-12, || format!("{what}[{i}] = {g:.6}, official {o} (to 4 decimals); all: {got:?}"))?;
    }
    Ok(())
}

fn col(v: &[f64]) -> Col<f64> {
    Col::from_fn(v.len(), |i| v[i])
}

/// Exercise 1 on `fixtures/ex1.toml` (`q₀ = (0, π/2, −π/2)`, unit links, `C = (0, 2)`,
/// `r = 0.5`, `v_e = (0, 1)`). The submission's inputs that are not the fixture's own data
/// (`J_e`, `J_m`, the exam's `nablaH`, case B's `v_m`) come from the oracle; its answers are
/// compared with the official printed output.
pub fn ex1(s: &(dyn Submission + Send + Sync)) -> Outcome {
    let fail = |e: oracle::OracleError| TestCaseError::fail(format!("the oracle failed on the fixture: {e}"));
    let f = oracle::exam::ex1::Ex1Fixture::exam().map_err(fail)?;
    let oracle = oracle::exam::ex1::solve(&f).map_err(fail)?;
    let arm = Chain::planar(&f.robot.link_lengths).map_err(fail)?;
    let obstacle = Obstacle::new(Vec3([f.obstacle.center[0], f.obstacle.center[1], 0.0]), f.obstacle.radius).map_err(fail)?;
    let c = answer("clearance", s.clearance(&arm, &f.q0(), &obstacle))?;
    printed("H", &[c.clearance], &[0.9142])?;
    printed("P_m", &c.closest_point[..2], &[1.0, 1.0])?;
    #[allow(clippy::approx_constant)] // the printed digits of √2 and 1/√2
    let official_gradient = [-1.4142, -0.7071, 0.0];
    printed("∇H (exact: twice the exam's nablaH)", &c.gradient.iter().copied().collect::<Vec<_>>(), &official_gradient)?;
    let (je, jm, ve) = (&oracle.je, &oracle.jm, col(&f.task.ve));
    let pg = answer("projected_gradient", s.projected_gradient(je.as_ref(), &ve, f.task.alpha1, &oracle.nabla_h))?;
    let pg: Vec<f64> = pg.iter().copied().collect();
    printed("dq_PG", &pg, &[0.2155, -0.2155, 0.7845])?;
    // Case A: v_m = J_m q̇_PG with the submission's own q̇_PG.
    let vm = jm * col(&pg);
    let tp_a = answer("task_priority", s.task_priority(je.as_ref(), &ve, jm.as_ref(), &vm))?;
    printed("dq_TP_A", &tp_a.iter().copied().collect::<Vec<_>>(), &[0.2155, -0.2155, 0.7845])?;
    let tp_b = answer("task_priority", s.task_priority(je.as_ref(), &ve, jm.as_ref(), &oracle.vm_b))?;
    printed("dq_TP_B", &tp_b.iter().copied().collect::<Vec<_>>(), &[-0.6464, 0.6464, 1.6464])?;
    let jp = answer("pseudoinverse", s.pseudoinverse(je.as_ref()))?;
    ensure(jp.nrows() == 3 && jp.ncols() == 2, || format!("Je_pinv: {}×{}, expected 3×2", jp.nrows(), jp.ncols()))?;
    let flat: Vec<f64> = (0..3).flat_map(|i| (0..2).map(move |j| (i, j))).map(|(i, j)| jp[(i, j)]).collect();
    printed("Je_pinv (rows)", &flat, &[0.0, 0.3333, -1.0, -0.3333, 1.0, 0.6667])
}

/// Exercise 3 on `fixtures/ex3.toml` (PUMA 560, lenient): free space gives 0, the wrench
/// gives `Jᵀ F_e` (the oracle's Jacobian).
pub fn ex3(s: &(dyn Submission + Send + Sync)) -> Outcome {
    let f = oracle::exam::ex3::Ex3Fixture::exam().map_err(|e| TestCaseError::fail(e.to_string()))?;
    let expected = oracle::exam::ex3::solve(&f).map_err(|e| TestCaseError::fail(e.to_string()))?;
    let (robot, _) = f.robot.robot().map_err(|e| TestCaseError::fail(e.to_string()))?;
    let zero = vec![0.0; robot.dof()];
    let w: [f64; 6] = [f.wrench[0], f.wrench[1], f.wrench[2], f.wrench[3], f.wrench[4], f.wrench[5]];
    let free = answer("inverse_dynamics", s.inverse_dynamics(&robot, &f.q, &zero, &zero, false, None))?;
    close("NE₀(q, 0, 0) in free space", &free, &expected.free_space)?;
    let with = answer("inverse_dynamics", s.inverse_dynamics(&robot, &f.q, &zero, &zero, false, Some(w)))?;
    close("NE₀(q, 0, 0; F_e)", &with, &expected.jacobian_transpose_wrench)
}

/// Exercise 4 on `fixtures/ex4.toml`, graded by optimality: the moving state's `τ` minimises
/// `Ė = q̇ᵀτ` in the box (any `τ_j` in the box for the joint at rest, `q̇₂ = 0`), and the
/// at-rest `τ` is `g/2`, the unique minimiser of `Ë`.
pub fn ex4(s: &(dyn Submission + Send + Sync)) -> Outcome {
    let f = oracle::exam::ex4::Ex4Fixture::exam().map_err(|e| TestCaseError::fail(e.to_string()))?;
    let expected = oracle::exam::ex4::solve(&f).map_err(|e| TestCaseError::fail(e.to_string()))?;
    let robot = oracle::exam::ex2::robot(&f.parameters).map_err(|e| TestCaseError::fail(e.to_string()))?;
    let bang = answer("fastest_energy_decrease", s.fastest_energy_decrease(&robot, &f.moving_q, &f.moving_dq, &expected.bounds))?;
    crate::theorems::energy::minimises_energy_rate(&bang, &f.moving_dq, &expected.bounds)?;
    let rest = answer("energy_decrease_at_rest", s.energy_decrease_at_rest(&robot, &f.rest_q, &expected.bounds))?;
    close("τ (at rest)", &rest, &expected.half_gravity)
}

fn close(what: &str, got: &[f64], expected: &[f64]) -> Outcome {
    ensure(got.len() == expected.len(), || format!("{what}: {} entries, expected {}", got.len(), expected.len()))?;
    let tol = crate::compare::Tol::scaled(1e-8, expected.iter().fold(1.0f64, |m, x| m.max(x.abs())));
    for (i, (g, e)) in got.iter().zip(expected).enumerate() {
        ensure(tol.matches(*g, *e), || format!("{what}[{i}] = {g:.9}, expected {e:.9}; all: {got:?} vs {expected:?}"))?;
    }
    Ok(())
}

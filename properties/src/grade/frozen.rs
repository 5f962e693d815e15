//! The exam's frozen answers: the submission on the exam's own data against the official
//! printed output (to its printed 4 decimals).

use crate::compare::ensure;
use crate::contract::Submission;
use crate::theorems::answer;
use faer::{mat, Col};
use oracle::chain::Chain;
use oracle::clearance::Obstacle;
use oracle::vec3::Vec3;
use proptest::test_runner::TestCaseError;

fn printed(what: &str, got: &[f64], official: &[f64]) -> Result<(), TestCaseError> {
    ensure(got.len() == official.len(), || format!("{what}: {} entries, expected {}", got.len(), official.len()))?;
    for (i, (g, o)) in got.iter().zip(official).enumerate() {
        ensure(g.is_finite() && (g - o).abs() <= 0.5e-4 + 1e-12, || format!("{what}[{i}] = {g:.6}, official {o} (to 4 decimals); all: {got:?}"))?;
    }
    Ok(())
}

fn col(v: &[f64]) -> Col<f64> {
    Col::from_fn(v.len(), |i| v[i])
}

/// Exercise 1 at `q₀ = (0, π/2, −π/2)`, unit links, `C = (0, 2)`, `r = 0.5`, `v_e = (0, 1)`.
pub fn ex1(s: &(dyn Submission + Send + Sync)) -> Result<(), TestCaseError> {
    let arm = Chain::planar(&[1.0; 3]).map_err(|e| TestCaseError::fail(e.to_string()))?;
    let q0 = [0.0, std::f64::consts::FRAC_PI_2, -std::f64::consts::FRAC_PI_2];
    let obstacle = Obstacle::new(Vec3([0.0, 2.0, 0.0]), 0.5).map_err(|e| TestCaseError::fail(e.to_string()))?;
    let c = answer("clearance", s.clearance(&arm, &q0, &obstacle))?;
    printed("H", &[c.clearance], &[0.9142])?;
    printed("P_m", &c.closest_point[..2], &[1.0, 1.0])?;
    printed("∇H (exact: twice the exam's nablaH)", &c.gradient.iter().copied().collect::<Vec<_>>(), &[-1.4142, -0.7071, 0.0])?;
    let je = mat![[-1.0, -1.0, 0.0], [2.0, 1.0, 1.0]];
    let jm = mat![[-1.0, -1.0, 0.0], [1.0, 0.0, 0.0]];
    let ve = col(&[0.0, 1.0]);
    let nabla = col(&[-0.5 * 2f64.sqrt(), -0.25 * 2f64.sqrt(), 0.0]);
    let pg = answer("projected_gradient", s.projected_gradient(je.as_ref(), &ve, 1.0, &nabla))?;
    let pg: Vec<f64> = pg.iter().copied().collect();
    printed("dq_PG", &pg, &[0.2155, -0.2155, 0.7845])?;
    let vm = &jm * col(&pg);
    let tp_a = answer("task_priority", s.task_priority(je.as_ref(), &ve, jm.as_ref(), &vm))?;
    printed("dq_TP_A", &tp_a.iter().copied().collect::<Vec<_>>(), &[0.2155, -0.2155, 0.7845])?;
    let k = 1.0 - 0.5 / 2f64.sqrt();
    let vm_b = col(&[k, -k]);
    let tp_b = answer("task_priority", s.task_priority(je.as_ref(), &ve, jm.as_ref(), &vm_b))?;
    printed("dq_TP_B", &tp_b.iter().copied().collect::<Vec<_>>(), &[-0.6464, 0.6464, 1.6464])?;
    let jp = answer("pseudoinverse", s.pseudoinverse(je.as_ref()))?;
    let flat: Vec<f64> = (0..3).flat_map(|i| (0..2).map(move |j| (i, j))).map(|(i, j)| jp[(i, j)]).collect();
    printed("Je_pinv (rows)", &flat, &[0.0, 0.3333, -1.0, -0.3333, 1.0, 0.6667])
}

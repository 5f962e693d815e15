//! Theorems of the kinematics of a DH chain (the arm of Exercise 1 and any other).

use super::answer;
use crate::compare::{ensure, mat_close, Tol};
use crate::contract::Redundancy;
use crate::strategies::Arm;
use faer::Mat;
use proptest::test_runner::TestCaseError;

/// **`P_e` and `J` equal the oracle's** (forward kinematics of frame `n` and its geometric
/// Jacobian, linear rows first, base frame).
pub fn kinematics_matches_oracle<S: Redundancy + ?Sized>(s: &S, c: &Arm) -> super::Outcome {
    let p = answer("end_effector_position", s.end_effector_position(&c.chain, &c.q))?;
    let f = oracle::kinematics::forward_kinematics(&c.chain, &c.q).map_err(|e| TestCaseError::reject(e.to_string()))?;
    let expected = f[c.chain.dof()].pos.0;
    let tol = Tol::scaled(1e-9, 1.0);
    for k in 0..3 {
        ensure(tol.matches(p[k], expected[k]), || format!("P_e = {p:?}, expected {expected:?}"))?;
    }
    let j = answer("end_effector_jacobian", s.end_effector_jacobian(&c.chain, &c.q))?;
    let j_ref = oracle::kinematics::jacobian(&c.chain, &c.q).map_err(|e| TestCaseError::reject(e.to_string()))?;
    mat_close("J(q) (6×n, linear rows first)", j.as_ref(), j_ref.as_ref(), tol)
}

/// **The Jacobian's linear rows are the derivative of the submission's own `P_e(q)`**
/// (central differences, step 1e-6, tolerance 1e-6).
pub fn jacobian_is_derivative_of_position<S: Redundancy + ?Sized>(s: &S, c: &Arm) -> super::Outcome {
    let n = c.chain.dof();
    let j = answer("end_effector_jacobian", s.end_effector_jacobian(&c.chain, &c.q))?;
    ensure(j.nrows() == 6 && j.ncols() == n, || format!("J is {}×{}, expected 6×{n}", j.nrows(), j.ncols()))?;
    let h = 1e-6;
    let fd = (0..n)
        .map(|k| {
            let (mut qp, mut qm) = (c.q.clone(), c.q.clone());
            qp[k] += h;
            qm[k] -= h;
            let (pp, pm) = (answer("end_effector_position", s.end_effector_position(&c.chain, &qp))?, answer("end_effector_position", s.end_effector_position(&c.chain, &qm))?);
            Ok((0..3).map(|r| (pp[r] - pm[r]) / (2.0 * h)).collect::<Vec<f64>>())
        })
        .collect::<Result<Vec<_>, super::CaseError>>()?;
    let fd = Mat::from_fn(3, n, |r, k| fd[k][r]);
    mat_close("linear rows of J against central differences of P_e(q)", j.subrows(0, 3), fd.as_ref(), Tol::scaled(1e-6, 1.0))
}

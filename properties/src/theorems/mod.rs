//! The exam's results as theorems. Each function checks one claim on one generated case
//! for any implementation of the contract and returns an [`Outcome`]: a [`CaseError`]
//! says what failed (it converts to and from proptest's `TestCaseError`, so theorems run
//! inside `proptest!` with `?`); the strategies in [`crate::strategies`] generate only
//! cases that satisfy the hypotheses.

pub mod clearance;
pub mod dynamics;
pub mod energy;
pub mod ex2;
pub mod kinematics;
pub mod redundancy;

pub use crate::outcome::{CaseError, Outcome};
use crate::contract::{Answer, Unavailable};
use proptest::test_runner::TestCaseError;

/// The submission's answer, or why there is none, naming the method.
pub fn answer<T>(method: &str, a: Answer<T>) -> Result<T, CaseError> {
    a.map_err(|why| {
        let message = format!("{method}: {why}");
        match why {
            Unavailable::NotImplemented => CaseError::NotImplemented(message),
            Unavailable::Failed(_) => CaseError::Fails(message),
            Unavailable::Unanswered(_) => CaseError::Unanswered(message),
        }
    })
}

/// A vector answer with `n` finite entries, or a failure naming the method and what is wrong.
pub fn answer_col(method: &str, a: Answer<faer::Col<f64>>, n: usize) -> Result<faer::Col<f64>, CaseError> {
    let v = answer(method, a)?;
    crate::compare::ensure(v.nrows() == n, || format!("{method}: wrong shape: {} entries, expected {n}", v.nrows()))?;
    crate::compare::ensure(v.iter().all(|x| x.is_finite()), || format!("{method}: non-finite entry in {:?}", v.iter().collect::<Vec<_>>()))?;
    Ok(v)
}

/// Checks that every entry of a submission's vector is finite and that it has `n` entries.
pub fn finite_vec(what: &str, v: &[f64], n: usize) -> Outcome {
    crate::compare::ensure(v.len() == n, || format!("{what} has {} entries, expected {n}", v.len()))?;
    crate::compare::ensure(v.iter().all(|x| x.is_finite()), || format!("{what} has a non-finite entry: {v:?}"))
}

/// Runs `check` on cases from `strategy` with a fixed seed and nothing persisted, and
/// returns the shrunk counterexample with its message, `None` if every case passed, or
/// an error if the run aborted (too many rejected cases).
/// This is how the tests show that a wrong implementation is rejected by a theorem.
pub fn falsify<St, F, E>(strategy: St, cases: u32, check: F) -> Result<Option<String>, String>
where
    St: proptest::strategy::Strategy,
    St::Value: std::fmt::Debug,
    F: Fn(&St::Value) -> Result<(), E>,
    E: Into<TestCaseError>,
{
    let mut runner = proptest::test_runner::TestRunner::new(crate::config::expect_failure(cases));
    match runner.run(&strategy, |case| check(&case).map_err(Into::into)) {
        Ok(()) => Ok(None),
        Err(proptest::test_runner::TestError::Fail(why, case)) => Ok(Some(format!("{why}\nminimal failing input: {case:#?}"))),
        Err(proptest::test_runner::TestError::Abort(why)) => Err(format!("aborted: {why}")),
    }
}

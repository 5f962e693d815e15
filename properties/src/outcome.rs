//! What a claim on one generated case can come to ([`CaseError`]), as a value: the
//! theorems return it and the grading runner reads it, with no side channel.

use proptest::test_runner::TestCaseError;

/// Why a claim did not hold on one case: the value a theorem returns, so that the runner
/// knows what happened without a side channel.
#[derive(Clone, Debug, PartialEq)]
pub enum CaseError {
    /// The claim is false on this case; the message says what differs.
    Fails(String),
    /// The case is outside the claim's hypotheses (the oracle cannot evaluate it): draw
    /// another one.
    Rejected(String),
    /// A method the claim needs is not implemented.
    NotImplemented(String),
    /// The submission could not be asked at all (a child process that hangs or cannot
    /// start, a check whose time ran out): the check errors, it does not fail.
    Unanswered(String),
}

impl CaseError {
    /// The message, whatever the kind.
    pub fn message(&self) -> &str {
        match self {
            CaseError::Fails(m) | CaseError::Rejected(m) | CaseError::NotImplemented(m) | CaseError::Unanswered(m) => m,
        }
    }
}

impl std::fmt::Display for CaseError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.message())
    }
}

/// proptest's failures and rejections (from [`crate::compare`] and the oracle's own
/// errors) are [`CaseError::Fails`] and [`CaseError::Rejected`].
impl From<TestCaseError> for CaseError {
    fn from(e: TestCaseError) -> Self {
        match e {
            TestCaseError::Fail(r) => CaseError::Fails(r.to_string()),
            TestCaseError::Reject(r) => CaseError::Rejected(r.to_string()),
        }
    }
}

/// So that a theorem can be used with `?` inside `proptest!`: everything but a rejection
/// is a failure there.
impl From<CaseError> for TestCaseError {
    fn from(e: CaseError) -> Self {
        match e {
            CaseError::Rejected(m) => TestCaseError::reject(m),
            other => TestCaseError::fail(other.message().to_string()),
        }
    }
}

/// The outcome of a claim on one case.
pub type Outcome = Result<(), CaseError>;


//! The harness's error type: a configuration mistake is a value with a precise message,
//! never a silent fallback.

use thiserror::Error;

/// Why the harness refused its configuration.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum HarnessError {
    /// A setting (environment variable or option) that does not parse or is out of range.
    #[error("{setting} = {value:?}: {why}; accepted: {accepted}")]
    Setting { setting: String, value: String, why: String, accepted: String },
    /// A points file that cannot be read or says something invalid.
    #[error("points file {file}: {why}")]
    Points { file: String, why: String },
}

impl From<HarnessError> for String {
    fn from(e: HarnessError) -> Self {
        e.to_string()
    }
}

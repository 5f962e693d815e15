//! The harness's error type: a configuration mistake is a value with a precise message,
//! never a silent fallback.

use thiserror::Error;

/// Why the harness refused its configuration.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum HarnessError {
    /// A setting (environment variable or option) that does not parse or is out of range.
    #[error("{setting} = {value:?}: {why}; accepted: {accepted}")]
    Setting {
        /// The environment variable or option (`MIDTERM_CASE_SCALE`, `--seed-from`, …).
        setting: String,
        /// The text it was given.
        value: String,
        /// What is wrong with it (`not a number`, `out of range`, `empty`, …).
        why: String,
        /// The values it accepts (`a number from 0.01 to 100`, …).
        accepted: String,
    },
    /// A points file that cannot be read or says something invalid.
    #[error("points file {file}: {why}")]
    Points {
        /// The file's path, or `fixtures/points.toml` for the compiled-in default.
        file: String,
        /// What is wrong: the TOML or I/O error, an unknown check name, invalid points, a
        /// total that is not finite.
        why: String,
    },
}

impl From<HarnessError> for String {
    fn from(e: HarnessError) -> Self {
        e.to_string()
    }
}

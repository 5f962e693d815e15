//! The oracle's error type: every invalid input is a value, never a panic. The type and
//! its checks are the contract's (`midterm_contract::error`), re-exported here: the data's
//! validation and the oracle's computations fail with the same [`OracleError`].

pub use midterm_contract::error::{ensure_finite, ensure_len, ensure_range, exponent_notation, short, OracleError, Result};

//! The `grade!` macro on the oracle: one passing test per check.

properties::grade!(properties::submissions::Oracle);

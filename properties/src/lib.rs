//! # properties
//!
//! The exam's results as theorems over random robots and states (proptest), the
//! strategies that generate well-posed inputs, and the grading contract that lets any
//! implementation be checked against them.
//!
//! Data flows one way: fixtures → oracle → theorems → checks.

pub mod compare;
pub mod config;
pub mod contract;
pub mod grade;
pub mod strategies;
pub mod submissions;
pub mod theorems;

pub use faer;
pub use oracle;

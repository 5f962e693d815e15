//! The four exercises of the midterm, computed from fixtures by the general machinery.

pub mod answers;
pub mod ex1;
pub mod ex2;
pub mod ex3;
pub mod ex4;
pub mod figure;
pub mod fixture;

pub use answers::{Answers, Value};

//! Bundled submissions: the oracle itself and an independent correct implementation (both
//! must pass everything), a typical student (partial credit) and the mutant corpus (each a
//! realistic mistake that some check must reject).

pub mod corpus;
pub mod energy_mutants;
pub mod ex2_mutants;
pub mod independent;
pub mod mutants;
pub mod oracle_submission;
pub mod student;

pub use independent::Independent;
pub use oracle_submission::Oracle;

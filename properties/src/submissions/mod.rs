//! Bundled submissions: the oracle itself (must pass everything) and mutants (each a
//! realistic mistake that some theorem must reject).

pub mod corpus;
pub mod energy_mutants;
pub mod ex2_mutants;
pub mod mutants;
pub mod oracle_submission;
pub mod student;

pub use oracle_submission::Oracle;

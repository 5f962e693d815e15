//! Bundled submissions: the oracle itself (must pass everything) and mutants (each a
//! realistic mistake that some theorem must reject).

pub mod energy_mutants;
pub mod independent;
pub mod mutants;
pub mod oracle_submission;

pub use independent::Independent;
pub use oracle_submission::Oracle;

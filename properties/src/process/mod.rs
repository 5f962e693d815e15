//! Grading outside the workspace: a JSON-RPC 2.0 protocol, one JSON object per line on
//! stdin/stdout, whose methods mirror the contract's methods one to one
//! (`redundancy.projected_gradient`, `dynamics.inverse_dynamics`, `ex2.equilibria`, …).
//! Matrices are arrays of rows; robots use the `eval` schema; an unknown method is
//! "not implemented" (error `-32601`). [`server`] answers with any submission
//! (`midterm serve` with the oracle); [`client::ProcessSubmission`] grades a child process.
//! The server, the wire format and [`METHODS`] are the contract's
//! (`midterm_contract::process`), re-exported here, so a hand-in's runner serves without
//! linking the harness. The schema of every request and reply is
//! `fixtures/protocol.schema.json`.

pub mod client;
pub mod command;
#[cfg(unix)]
pub mod interrupt;
#[cfg(unix)]
pub mod reaper;

pub use midterm_contract::process::{server, wire, METHODS};

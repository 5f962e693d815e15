//! `cargo test -p example-submission` grades this crate: one test per check of the
//! selected contracts, each failing with the claim, the minimal counterexample and the seed.

properties::grade!(example_submission::MySolution, only: [Redundancy, EnergyDecrease]);

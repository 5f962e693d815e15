//! Deterministic proptest configuration.
//!
//! Every property run uses a fixed RNG seed ([`DEFAULT_SEED`], the exam's date) so that CI
//! sees the same cases every time. Set `MIDTERM_SEED` (or proptest's own
//! `PROPTEST_RNG_SEED`) to another integer to draw other cases, and `PROPTEST_CASES` to
//! change the number of cases. Failing cases found by a run are appended to
//! `properties/proptest-regressions/theorems.txt` (committed) and replayed first.

use proptest::test_runner::{Config, FileFailurePersistence, RngSeed};

/// The default seed: 24 April 2024.
pub const DEFAULT_SEED: u64 = 20240424;

/// The seed in force: `MIDTERM_SEED`, else `PROPTEST_RNG_SEED`, else [`DEFAULT_SEED`].
pub fn seed() -> u64 {
    ["MIDTERM_SEED", "PROPTEST_RNG_SEED"]
        .iter()
        .find_map(|k| std::env::var(k).ok().and_then(|v| v.trim().parse().ok()))
        .unwrap_or(DEFAULT_SEED)
}

fn cases_or(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(default)
}

/// Configuration for a property that must hold: fixed seed, persisted regressions.
pub fn theorem(cases: u32) -> Config {
    Config {
        cases: cases_or(cases),
        rng_seed: RngSeed::Fixed(seed()),
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct("proptest-regressions/theorems.txt"))),
        max_global_rejects: 4096,
        ..Config::default()
    }
}

/// Configuration for a run that is *expected to fail* (a wrong implementation against a
/// property): fixed seed, nothing persisted, quiet.
pub fn expect_failure(cases: u32) -> Config {
    Config {
        cases,
        rng_seed: RngSeed::Fixed(seed()),
        failure_persistence: None,
        max_global_rejects: 4096,
        max_shrink_iters: 256,
        ..Config::default()
    }
}

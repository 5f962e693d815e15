//! Deterministic configuration: seeds, case counts and tolerances.
//!
//! Every property run uses a fixed RNG seed ([`DEFAULT_SEED`], the exam's date) so that CI
//! sees the same cases every time. `MIDTERM_SEED` sets another one: a decimal integer is
//! the seed itself, any other text (a student id) is hashed by [`Seed::from_id`]. proptest's
//! own `PROPTEST_RNG_SEED` (an integer) is honoured when `MIDTERM_SEED` is unset, and
//! `PROPTEST_CASES` sets the number of cases of the repository's theorem tests. Failing
//! cases found by a run are appended to `properties/proptest-regressions/theorems.txt`
//! (committed) and replayed first.
//!
//! A setting that does not parse or is out of range is an error ([`HarnessError::Setting`])
//! naming the accepted values, never replaced by a default.

use crate::error::HarnessError;
use proptest::test_runner::{Config, FileFailurePersistence, RngSeed};
use std::ops::RangeInclusive;

/// The default seed: 24 April 2024.
pub const DEFAULT_SEED: u64 = 20240424;

/// Accepted values of `MIDTERM_CASE_SCALE`, the factor on every check's number of cases.
pub const CASE_SCALE_RANGE: RangeInclusive<f64> = 0.01..=100.0;

/// Accepted values of `MIDTERM_TOLERANCE`, the factor on every tolerance.
pub const TOLERANCE_RANGE: RangeInclusive<f64> = 1e-3..=1e6;

/// The RNG seed of a grading run, and the text it came from when it was derived from one.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Seed {
    /// The seed of proptest's RNG (`RngSeed::Fixed`) for every property check.
    pub value: u64,
    /// The student id (or other text) the seed was hashed from, if any.
    pub from: Option<String>,
}

impl Seed {
    /// A seed given as a number.
    pub fn number(value: u64) -> Seed {
        Seed { value, from: None }
    }

    /// The seed of a student id: the 64-bit FNV-1a hash of the id's UTF-8 bytes (offset
    /// basis `0xcbf29ce484222325`, prime `0x100000001b3`; surrounding whitespace removed).
    /// Stable across versions and platforms, and easy to recompute in any language:
    /// `s123` → `7700113128139256054`.
    pub fn from_id(id: &str) -> Result<Seed, HarnessError> {
        let id = id.trim();
        if id.is_empty() {
            return Err(setting("--seed-from", id, "empty", "any non-empty text, e.g. a student id"));
        }
        let value = fnv1a_64(id.bytes());
        Ok(Seed { value, from: Some(id.to_string()) })
    }

    /// `MIDTERM_SEED`'s rule: a decimal integer is the seed itself, other text is hashed.
    pub fn parse(setting_name: &str, text: &str) -> Result<Seed, HarnessError> {
        match text.trim().parse::<u64>() {
            Ok(value) => Ok(Seed::number(value)),
            Err(_) if text.trim().is_empty() => Err(setting(setting_name, text, "empty", "a decimal integer, or any text (hashed)")),
            Err(_) => Seed::from_id(text),
        }
    }

    /// `MIDTERM_SEED`, else `PROPTEST_RNG_SEED` (an integer), else [`DEFAULT_SEED`].
    pub fn from_env() -> Result<Seed, HarnessError> {
        if let Some(text) = var("MIDTERM_SEED") {
            return Seed::parse("MIDTERM_SEED", &text);
        }
        if let Some(text) = var("PROPTEST_RNG_SEED") {
            return text.trim().parse().map(Seed::number).map_err(|_| setting("PROPTEST_RNG_SEED", &text, "not a decimal integer", "an integer from 0 to 2^64 − 1"));
        }
        Ok(Seed::number(DEFAULT_SEED))
    }

    /// How to run with this seed again.
    pub fn rerun_hint(&self) -> String {
        match &self.from {
            Some(id) => format!("rerun with MIDTERM_SEED={} or --seed-from {id:?}", self.value),
            None => format!("rerun with MIDTERM_SEED={}", self.value),
        }
    }
}

impl std::fmt::Display for Seed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.from {
            Some(id) => write!(f, "{} (from {id:?})", self.value),
            None => write!(f, "{}", self.value),
        }
    }
}

fn var(name: &str) -> Option<String> {
    std::env::var_os(name).map(|v| v.to_string_lossy().into_owned())
}

fn setting(name: &str, value: &str, why: &str, accepted: &str) -> HarnessError {
    HarnessError::Setting { setting: name.into(), value: value.into(), why: why.into(), accepted: accepted.into() }
}

/// A positive factor in `range`, from its text.
pub fn parse_factor(name: &str, text: &str, range: RangeInclusive<f64>) -> Result<f64, HarnessError> {
    let accepted = format!("a number from {} to {}", range.start(), range.end());
    let x: f64 = text.trim().parse().map_err(|_| setting(name, text, "not a number", &accepted))?;
    if !range.contains(&x) {
        return Err(setting(name, text, "out of range", &accepted));
    }
    Ok(x)
}

/// `MIDTERM_CASE_SCALE` (default 1), in [`CASE_SCALE_RANGE`].
pub fn case_scale() -> Result<f64, HarnessError> {
    var("MIDTERM_CASE_SCALE").map_or(Ok(1.0), |t| parse_factor("MIDTERM_CASE_SCALE", &t, CASE_SCALE_RANGE))
}

/// `MIDTERM_TOLERANCE` (default 1), in [`TOLERANCE_RANGE`].
pub fn tolerance_factor() -> Result<f64, HarnessError> {
    var("MIDTERM_TOLERANCE").map_or(Ok(1.0), |t| parse_factor("MIDTERM_TOLERANCE", &t, TOLERANCE_RANGE))
}

/// The seed in force for the repository's own theorem tests; panics with the
/// configuration error (a test must not run with another seed than the one asked for).
pub fn seed() -> u64 {
    Seed::from_env().unwrap_or_else(|e| panic!("{e}")).value
}

fn cases_or(default: u32) -> u32 {
    match var("PROPTEST_CASES") {
        None => default,
        Some(t) => t.trim().parse().unwrap_or_else(|_| panic!("{}", setting("PROPTEST_CASES", &t, "not a positive integer", "an integer ≥ 1"))),
    }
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

/// The 64-bit FNV-1a hash of `bytes` (offset basis `0xcbf29ce484222325`, prime
/// `0x100000001b3`): the seed of a student id, and the harness's other stable keys.
pub fn fnv1a_64(bytes: impl IntoIterator<Item = u8>) -> u64 {
    bytes.into_iter().fold(0xcbf2_9ce4_8422_2325_u64, |h, b| (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The published FNV-1a 64 test vectors, so the documented hash is the one computed.
    #[test]
    fn student_ids_hash_by_fnv1a_64() {
        assert_eq!(Seed::from_id("a").unwrap().value, 0xaf63_dc4c_8601_ec8c);
        assert_eq!(Seed::from_id("foobar").unwrap().value, 0x8594_4171_f739_67e8);
        assert_eq!(Seed::from_id("s123").unwrap().value, 7700113128139256054);
        assert_eq!(Seed::from_id("  s123\n").unwrap(), Seed::from_id("s123").unwrap());
    }

    #[test]
    fn a_numeric_seed_is_itself_and_text_is_hashed() {
        assert_eq!(Seed::parse("MIDTERM_SEED", "7").unwrap(), Seed::number(7));
        assert_eq!(Seed::parse("MIDTERM_SEED", "s123").unwrap(), Seed::from_id("s123").unwrap());
        assert_ne!(Seed::parse("MIDTERM_SEED", "s123").unwrap().value, DEFAULT_SEED);
        assert!(Seed::parse("MIDTERM_SEED", " ").is_err());
    }

    #[test]
    fn factors_out_of_range_or_unparsable_are_errors_naming_the_range() {
        for bad in ["abc", "0", "-1", "inf", "NaN", "1e6", ""] {
            let e = parse_factor("MIDTERM_CASE_SCALE", bad, CASE_SCALE_RANGE).unwrap_err().to_string();
            assert!(e.contains("MIDTERM_CASE_SCALE") && e.contains("from 0.01 to 100"), "{bad}: {e}");
        }
        assert_eq!(parse_factor("MIDTERM_CASE_SCALE", " 20 ", CASE_SCALE_RANGE).unwrap(), 20.0);
    }
}

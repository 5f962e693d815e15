//! Running checks: deterministic proptest runs, "not implemented" detection, time budgets
//! and panic isolation.

use super::{Check, Verdict};
use crate::config;
use crate::contract::Submission;
use proptest::strategy::Strategy;
use proptest::test_runner::{Config, RngSeed, TestCaseError, TestError, TestRunner};
use std::cell::Cell;
use std::time::{Duration, Instant};

/// How checks run.
#[derive(Clone, Debug)]
pub struct Settings {
    /// The RNG seed of every property check.
    pub seed: u64,
    /// Multiplies each check's default number of cases.
    pub case_scale: f64,
    /// Wall-clock budget of one check.
    pub time_budget: Duration,
}

impl Default for Settings {
    /// Seed from `MIDTERM_SEED`, cases scaled by `MIDTERM_CASE_SCALE` (default 1), 20 s per
    /// check.
    fn default() -> Self {
        let scale = std::env::var("MIDTERM_CASE_SCALE").ok().and_then(|v| v.parse().ok()).filter(|x: &f64| *x > 0.0).unwrap_or(1.0);
        Settings { seed: config::seed(), case_scale: scale, time_budget: Duration::from_secs(20) }
    }
}

thread_local! {
    static NOT_IMPLEMENTED: Cell<bool> = const { Cell::new(false) };
}

/// Records that a contract method answered "not implemented" (called by
/// [`crate::theorems::answer`]).
pub fn note_not_implemented() {
    NOT_IMPLEMENTED.with(|f| f.set(true));
}

fn take_not_implemented() -> bool {
    NOT_IMPLEMENTED.with(|f| f.replace(false))
}

/// Runs `check` on `cases` (scaled) cases of `strategy` with the settings' seed: the
/// verdict, with the shrunk counterexample on failure.
pub fn property<St, F, D>(settings: &Settings, cases: u32, strategy: St, check: F, draw: D) -> Verdict
where
    St: Strategy,
    St::Value: std::fmt::Debug,
    F: Fn(&St::Value) -> Result<(), TestCaseError>,
    D: Fn(&St::Value) -> Option<String>,
{
    take_not_implemented();
    let config = Config {
        cases: ((cases as f64 * settings.case_scale).round() as u32).max(1),
        rng_seed: RngSeed::Fixed(settings.seed),
        failure_persistence: None,
        max_global_rejects: 8192,
        // Shrink to the end (proptest reports on stderr when it gives up), within 5 s.
        max_shrink_iters: 100_000,
        max_shrink_time: (settings.time_budget.as_millis() as u32 / 4).clamp(100, 5_000),
        ..Config::default()
    };
    let mut runner = TestRunner::new(config);
    let result = runner.run(&strategy, |case| check(&case));
    let not_implemented = take_not_implemented();
    match result {
        Ok(()) => Verdict::Passed,
        Err(TestError::Fail(why, _)) if not_implemented => Verdict::NotImplemented { message: why.to_string() },
        Err(TestError::Fail(why, case)) => {
            // Run the minimal case once more to record its protocol traffic (if any); a
            // panic of the submission there was already reported by proptest.
            let rerun = || drop(std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| check(&case))));
            let ((), calls) = crate::process::client::transcript_of(rerun);
            Verdict::Failed { message: why.to_string(), counterexample: Some(format!("{case:#?}")), figure: draw(&case), calls }
        }
        Err(TestError::Abort(why)) => Verdict::Errored(format!("the check could not generate its cases: {why}")),
    }
}

/// Runs a check without generated inputs (a frozen answer): `Err` is a failure.
pub fn single(check: impl FnOnce() -> Result<(), TestCaseError>) -> Verdict {
    take_not_implemented();
    let (result, calls) = crate::process::client::transcript_of(check);
    let not_implemented = take_not_implemented();
    let reason = |e: TestCaseError| match e {
        TestCaseError::Fail(r) | TestCaseError::Reject(r) => r.to_string(),
    };
    match result {
        Ok(()) => Verdict::Passed,
        Err(e) if not_implemented => Verdict::NotImplemented { message: reason(e) },
        Err(e) => Verdict::Failed { message: reason(e), counterexample: None, figure: None, calls },
    }
}

/// A drawing of a failing case (planar configurations), given the submission under test.
pub trait Figure {
    fn figure(&self, submission: &(dyn Submission + Send + Sync)) -> Option<String> {
        let _ = submission;
        None
    }
}

/// A submission shared with the checks' worker threads.
pub type Shared = std::sync::Arc<dyn Submission + Send + Sync>;

/// Runs one check in its own thread, within the time budget; a panic or a timeout of the
/// submission becomes an [`Verdict::Errored`], never a crash of the harness. A check that
/// overruns is abandoned (its thread is detached and its result ignored).
pub fn run_check(check: &Check, submission: &Shared, settings: &Settings) -> (Verdict, Duration) {
    let start = Instant::now();
    let (tx, rx) = std::sync::mpsc::channel();
    let (check_copy, sub, set) = (*check, submission.clone(), settings.clone());
    let spawned = std::thread::Builder::new().name(check.name.to_string()).spawn(move || {
        let v = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| (check_copy.run)(&*sub, &set)));
        let _ = tx.send(v);
    });
    let verdict = match spawned {
        Err(e) => Verdict::Errored(format!("could not start the check's thread: {e}")),
        Ok(_) => match rx.recv_timeout(settings.time_budget) {
            Ok(Ok(v)) => v,
            Ok(Err(panic)) => Verdict::Errored(format!("the submission panicked: {}", panic_message(&panic))),
            Err(_) => Verdict::Errored(format!("exceeded the time budget of {:.0} s", settings.time_budget.as_secs_f64())),
        },
    };
    (verdict, start.elapsed())
}

fn panic_message(p: &Box<dyn std::any::Any + Send>) -> String {
    p.downcast_ref::<String>().cloned().or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string())).unwrap_or_else(|| "(non-string panic payload)".into())
}

/// Grades a submission: every check of the registry, in order, with the points file.
pub fn grade(submission: &Shared, settings: &Settings, points: &super::Points, mut progress: impl FnMut(usize, usize, &str)) -> super::Report {
    let checks = super::registry();
    let total = checks.len();
    let mut results = Vec::with_capacity(total);
    for (i, check) in checks.iter().enumerate() {
        progress(i, total, check.name);
        let (verdict, duration) = run_check(check, submission, settings);
        results.push(super::report::CheckResult::new(check, verdict, duration, points));
    }
    progress(total, total, "");
    super::Report { seed: settings.seed, results }
}

/// The body of a test generated by [`crate::grade!`]: runs the named check (if its contract
/// is among `contracts`, a comma-separated list of trait names) and panics with the full
/// explanation unless it passes.
pub fn run_as_test(name: &str, contracts: &str, submission: Shared) {
    let contracts: Vec<&str> = contracts.split(',').map(str::trim).collect();
    let checks = super::registry();
    let Some(check) = checks.iter().find(|c| c.name == name) else {
        panic!("the harness has no check named {name}: update the grade! macro");
    };
    if !contracts.contains(&check.contract) {
        eprintln!("{name}: not graded (contract {} not selected)", check.contract);
        return;
    }
    let settings = Settings::default();
    let (verdict, _) = run_check(check, &submission, &settings);
    let result = super::report::CheckResult::new(check, verdict, Duration::ZERO, &super::Points::default());
    if result.status != super::Status::Passed {
        panic!("\n{}", result.explanation(settings.seed));
    }
}

/// Panics unless `names` is exactly the registry's list of checks.
pub fn assert_names_cover_registry(names: &[&str]) {
    let registry: Vec<&str> = super::registry().iter().map(|c| c.name).collect();
    let missing: Vec<&&str> = registry.iter().filter(|n| !names.contains(n)).collect();
    let unknown: Vec<&&str> = names.iter().filter(|n| !registry.contains(n)).collect();
    assert!(missing.is_empty() && unknown.is_empty(), "grade! macro out of date: missing {missing:?}, unknown {unknown:?}");
}

/// Runs the checks in order until one does not pass: its name and explanation, or `None`
/// if the submission passes every check (used by the mutation test).
pub fn first_failure(submission: &Shared, settings: &Settings) -> Option<(&'static str, String)> {
    for check in super::registry() {
        let (verdict, _) = run_check(&check, submission, settings);
        let result = super::report::CheckResult::new(&check, verdict, Duration::ZERO, &super::Points::default());
        if result.status != super::Status::Passed {
            return Some((check.name, result.explanation(settings.seed)));
        }
    }
    None
}

//! Running checks: deterministic cases, shrinking inside the hypotheses, time budgets that
//! follow the work, and panic isolation.
//!
//! A property check draws its cases from a proptest strategy with the settings' seed and
//! runs the claim on each ([`property`]). What a case comes to is a value
//! ([`CaseError`]): a failure is shrunk, "not implemented" and "no answer" end the check at
//! once (nothing to shrink), a rejected case is replaced by another. Shrinking keeps only
//! simplifications on which the oracle itself satisfies the claim, so the reported minimal
//! case is always inside the claim's hypotheses and shows the submission's own mistake.

use super::context::{self, Call};
use super::{Check, Verdict};
use crate::config::{self, Seed};
use crate::contract::Submission;
use crate::error::HarnessError;
use crate::outcome::{CaseError, Outcome};
use proptest::strategy::{Strategy, ValueTree};
use proptest::test_runner::{Config, RngSeed, TestRunner};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// How checks run.
#[derive(Clone, Debug)]
pub struct Settings {
    /// The RNG seed of every property check.
    pub seed: Seed,
    /// Multiplies each check's default number of cases (in [`config::CASE_SCALE_RANGE`]).
    pub case_scale: f64,
    /// Wall-clock budget of one check at case scale 1; see [`Settings::check_budget`].
    pub time_budget: Duration,
    /// Set (by a signal handler, say) to stop grading after the running check.
    pub stop: Option<&'static AtomicBool>,
}

impl Settings {
    /// Seed from `MIDTERM_SEED`, cases scaled by `MIDTERM_CASE_SCALE` (default 1), 20 s per
    /// check; `MIDTERM_TOLERANCE` is validated too. A value that does not parse or is out
    /// of range is an error.
    pub fn from_env() -> Result<Settings, HarnessError> {
        config::tolerance_factor()?;
        Ok(Settings { seed: Seed::from_env()?, case_scale: config::case_scale()?, time_budget: Duration::from_secs(20), stop: None })
    }

    /// The budget of one check: [`Settings::time_budget`] times the case scale when it
    /// exceeds 1, since the work grows with the number of cases.
    pub fn check_budget(&self) -> Duration {
        self.time_budget.mul_f64(self.case_scale.max(1.0))
    }

    /// A check's number of cases: its default times the scale, at least 1.
    pub fn cases(&self, default: u32) -> u32 {
        ((f64::from(default) * self.case_scale).round() as u32).max(1)
    }

    fn stopped(&self) -> bool {
        self.stop.is_some_and(|s| s.load(Ordering::SeqCst))
    }
}

impl Default for Settings {
    /// [`Settings::from_env`]; panics with its error (a configuration mistake must not
    /// grade silently with other settings).
    fn default() -> Self {
        Settings::from_env().unwrap_or_else(|e| panic!("{e}"))
    }
}

/// Rejected cases tolerated per check before it errors (its strategy is too narrow).
const MAX_REJECTS: u32 = 8192;
/// Simplification steps tried per shrink.
const MAX_SHRINK_STEPS: u32 = 100_000;

/// The claim on one case, with a panic of the submission as a failure, and the calls it
/// made to the submission.
fn attempt<V>(check: &impl Fn(&V) -> Outcome, case: &V) -> (Outcome, Vec<Call>) {
    context::capture(|| {
        std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| check(case))).unwrap_or_else(|p| Err(CaseError::Fails(format!("the submission panicked: {}", panic_message(&*p)))))
    })
}

/// Runs `check` on `cases` (scaled) cases of `strategy` with the settings' seed. A failure
/// is shrunk within a time limit, accepting only simpler cases that still fail and on
/// which `admissible` holds (the oracle satisfies the claim there); the verdict carries the
/// minimal case, its drawing and the calls that case made.
pub fn property<St, F, A, D>(settings: &Settings, cases: u32, strategy: St, check: F, admissible: A, draw: D) -> Verdict
where
    St: Strategy,
    St::Value: std::fmt::Debug,
    F: Fn(&St::Value) -> Outcome,
    A: Fn(&St::Value) -> bool,
    D: Fn(&St::Value) -> Option<String>,
{
    let config = Config { rng_seed: RngSeed::Fixed(settings.seed.value), failure_persistence: None, ..Config::default() };
    let mut runner = TestRunner::new(config);
    let (mut passed, mut rejected) = (0, 0);
    let cases = settings.cases(cases);
    while passed < cases {
        if context::remaining() == Some(Duration::ZERO) {
            return out_of_time(settings);
        }
        let mut tree = match strategy.new_tree(&mut runner) {
            Ok(tree) => tree,
            Err(why) => return Verdict::Errored { message: format!("the check could not generate its cases: {why}"), calls: Vec::new() },
        };
        match attempt(&check, &tree.current()) {
            (Ok(()), _) => passed += 1,
            (Err(CaseError::Rejected(why)), _) => {
                rejected += 1;
                if rejected > MAX_REJECTS {
                    return Verdict::Errored { message: format!("the check rejected {rejected} cases (last: {why})"), calls: Vec::new() };
                }
            }
            (Err(CaseError::NotImplemented(message)), _) => return Verdict::NotImplemented { message },
            (Err(CaseError::Unanswered(message)), calls) => return Verdict::Errored { message, calls },
            (Err(CaseError::Fails(message)), calls) => {
                if !admissible(&tree.current()) {
                    let message = format!("the check drew a case outside its hypotheses (the oracle fails it too), so it cannot grade: {message}");
                    return Verdict::Errored { message, calls };
                }
                let limit = (settings.check_budget() / 4).clamp(Duration::from_millis(100), Duration::from_secs(5));
                let describe = |case: &St::Value, message, calls| Failure { message, calls, case: format!("{case:#?}"), figure: draw(case) };
                let first = describe(&tree.current(), message, calls);
                let minimal = shrink(&mut tree, first, &check, &admissible, &describe, Instant::now() + limit);
                return Verdict::Failed { message: minimal.message, counterexample: Some(minimal.case), figure: minimal.figure, calls: minimal.calls };
            }
        }
    }
    Verdict::Passed
}

/// A failing case as reported: its message, its calls, its `Debug` text and its drawing.
struct Failure {
    message: String,
    calls: Vec<Call>,
    case: String,
    figure: Option<String>,
}

/// Shrinks a failing case: proptest's simplify/complicate walk, keeping a simplification
/// only if it still fails, admissibly; returns the last such failure found by `until`.
fn shrink<T: ValueTree>(
    tree: &mut T,
    mut best: Failure,
    check: &impl Fn(&T::Value) -> Outcome,
    admissible: &impl Fn(&T::Value) -> bool,
    describe: &impl Fn(&T::Value, String, Vec<Call>) -> Failure,
    until: Instant,
) -> Failure
where
    T::Value: std::fmt::Debug,
{
    if !tree.simplify() {
        return best;
    }
    for _ in 0..MAX_SHRINK_STEPS {
        if Instant::now() >= until {
            break;
        }
        let candidate = tree.current();
        let still_fails = match attempt(check, &candidate) {
            (Err(CaseError::Fails(message)), calls) if admissible(&candidate) => Some((message, calls)),
            // The submission stopped answering: keep what was found.
            (Err(CaseError::Unanswered(_)), _) => break,
            _ => None,
        };
        let more = match still_fails {
            Some((message, calls)) => {
                best = describe(&candidate, message, calls);
                tree.simplify()
            }
            None => tree.complicate(),
        };
        if !more {
            break;
        }
    }
    best
}

fn out_of_time(settings: &Settings) -> Verdict {
    Verdict::Errored { message: format!("exceeded the time budget of {:.0} s", settings.check_budget().as_secs_f64()), calls: Vec::new() }
}

/// Runs a check without generated inputs (a frozen answer).
pub fn single(check: impl Fn() -> Outcome) -> Verdict {
    match attempt(&|_: &()| check(), &()) {
        (Ok(()), _) => Verdict::Passed,
        (Err(CaseError::NotImplemented(message)), _) => Verdict::NotImplemented { message },
        (Err(CaseError::Unanswered(message)), calls) => Verdict::Errored { message, calls },
        (Err(CaseError::Fails(message) | CaseError::Rejected(message)), calls) => Verdict::Failed { message, counterexample: None, figure: None, calls },
    }
}

/// A drawing of a failing case (planar configurations), given the submission under test.
pub trait Figure {
    /// An SVG of this case with the submission's answer drawn against the oracle's, or
    /// `None` (the default: the case has no drawing).
    fn figure(&self, submission: &(dyn Submission + Send + Sync)) -> Option<String> {
        let _ = submission;
        None
    }
}

/// A submission shared with the checks' worker threads.
pub type Shared = std::sync::Arc<dyn Submission + Send + Sync>;

/// How long past its deadline a check may take to return its own verdict: a submission
/// that waits stops at the deadline and says what it was waiting for.
const GRACE: Duration = Duration::from_millis(250);

/// Runs one check in its own thread, within [`Settings::check_budget`]; a panic or a
/// timeout of the submission becomes [`Verdict::Errored`], never a crash of the harness.
/// The check sees its deadline ([`context::remaining`]) and stops at the next case when
/// it has passed; a check stuck inside the submission is abandoned (its thread detached).
pub fn run_check(check: &Check, submission: &Shared, settings: &Settings) -> (Verdict, Duration) {
    let start = Instant::now();
    let budget = settings.check_budget();
    let deadline = start + budget;
    let (tx, rx) = std::sync::mpsc::channel();
    let (check_copy, sub, set) = (*check, submission.clone(), settings.clone());
    let spawned = std::thread::Builder::new().name(check.name.to_string()).spawn(move || {
        let v = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| context::with_deadline(deadline, || (check_copy.run)(&*sub, &set))));
        let _ = tx.send(v);
    });
    let errored = |message: String| Verdict::Errored { message, calls: Vec::new() };
    let verdict = match spawned {
        Err(e) => errored(format!("could not start the check's thread: {e}")),
        Ok(_) => loop {
            // Wake up now and then to notice a stop request.
            let slice = (deadline + GRACE).saturating_duration_since(Instant::now()).min(Duration::from_millis(50));
            match rx.recv_timeout(slice) {
                Ok(Ok(v)) => break v,
                Ok(Err(panic)) => break errored(format!("the submission panicked: {}", panic_message(&*panic))),
                Err(_) if settings.stopped() => break errored("not finished: the grading was interrupted".into()),
                Err(_) if Instant::now() >= deadline + GRACE => break out_of_time(settings),
                Err(_) => continue,
            }
        },
    };
    (verdict, start.elapsed())
}

fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<String>().cloned().or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string())).unwrap_or_else(|| "(non-string panic payload)".into())
}

/// Where a grading run is, for a progress display.
#[derive(Clone, Copy, Debug)]
pub enum Progress<'a> {
    /// Check `index` (from 0) of `total` is starting.
    Started {
        /// Position of the check in the registry, from 0.
        index: usize,
        /// Number of checks in the run.
        total: usize,
        /// The check.
        check: &'a Check,
    },
    /// Check `index` of `total` has its result (also a check not run after an interrupt).
    Finished {
        /// Position of the check in the registry, from 0.
        index: usize,
        /// Number of checks in the run.
        total: usize,
        /// Its result.
        result: &'a super::CheckResult,
    },
}

/// Grades a submission: every check of the registry, in order, with the points file. When
/// [`Settings::stop`] is set, the checks not yet finished are reported as errored "not
/// run" and the report is marked incomplete.
pub fn grade(submission: &Shared, settings: &Settings, points: &super::Points, mut progress: impl FnMut(Progress<'_>)) -> super::Report {
    let checks = super::registry();
    let total = checks.len();
    let mut results = Vec::with_capacity(total);
    let mut incomplete = None;
    for (index, check) in checks.iter().enumerate() {
        let (verdict, duration) = if settings.stopped() {
            incomplete.get_or_insert_with(|| format!("interrupted after {index} of {total} checks"));
            (Verdict::Errored { message: "not run: the grading was interrupted".into(), calls: Vec::new() }, Duration::ZERO)
        } else {
            progress(Progress::Started { index, total, check });
            run_check(check, submission, settings)
        };
        results.push(super::report::CheckResult::new(check, verdict, duration, points));
        progress(Progress::Finished { index, total, result: results.last().expect("just pushed") });
    }
    if incomplete.is_none() && settings.stopped() {
        incomplete = Some(format!("interrupted during the last check ({total} of {total})"));
    }
    super::Report { seed: settings.seed.clone(), results, incomplete }
}

/// The body of a test generated by [`crate::grade!`]: runs the named check and panics with
/// the full explanation unless it passes.
pub fn run_as_test(name: &str, submission: Shared) {
    let checks = super::registry();
    let Some(check) = checks.iter().find(|c| c.name == name) else {
        panic!("the harness has no check named {name}: update the grade! macro");
    };
    let settings = Settings::default();
    let (verdict, _) = run_check(check, &submission, &settings);
    let result = super::report::CheckResult::new(check, verdict, Duration::ZERO, &super::Points::default());
    if result.status != super::Status::Passed {
        panic!("\n{}", result.explanation(&settings.seed));
    }
}

/// The body of a test generated by `grade!(…, checks: [...])`: the named check must be one
/// of `contracts`' (else the test fails naming the valid checks), then as [`run_as_test`].
pub fn run_selected_as_test(name: &str, contracts: &[&str], submission: Shared) {
    let checks = super::registry();
    match checks.iter().find(|c| c.name == name) {
        Some(check) if contracts.contains(&check.contract) => run_as_test(name, submission),
        found => {
            let valid: Vec<&str> = checks.iter().filter(|c| contracts.contains(&c.contract)).map(|c| c.name).collect();
            let why = match found {
                Some(check) => format!("`{name}` is a check of {}, which is not in only: {contracts:?}", check.contract),
                None => format!("there is no check named `{name}`"),
            };
            panic!("grade!: {why}; the checks of {contracts:?} are: {}", valid.join(", "));
        }
    }
}

/// Panics unless `names` are exactly the registry's checks of `contract`.
pub fn assert_names_cover_contract(contract: &str, names: &[&str]) {
    let registry: Vec<&str> = super::registry().iter().filter(|c| c.contract == contract).map(|c| c.name).collect();
    let missing: Vec<&&str> = registry.iter().filter(|n| !names.contains(n)).collect();
    let unknown: Vec<&&str> = names.iter().filter(|n| !registry.contains(n)).collect();
    assert!(missing.is_empty() && unknown.is_empty(), "grade! macro out of date for {contract}: missing {missing:?}, not {contract} checks {unknown:?}");
}

/// Runs the checks in order until one does not pass: its name and explanation, or `None`
/// if the submission passes every check (used by the mutation test).
pub fn first_failure(submission: &Shared, settings: &Settings) -> Option<(&'static str, String)> {
    for check in super::registry() {
        let (verdict, _) = run_check(&check, submission, settings);
        let result = super::report::CheckResult::new(&check, verdict, Duration::ZERO, &super::Points::default());
        if result.status != super::Status::Passed {
            return Some((check.name, result.explanation(&settings.seed)));
        }
    }
    None
}

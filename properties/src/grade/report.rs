//! The grading report: a human table and Gradescope's `results.json`.

use super::context::Call;
use super::{Check, Kind, Points, Verdict, Visibility};
use crate::config::Seed;
use std::time::Duration;

/// The longest message of a check kept, in characters (the rest is cut, and said).
pub const MAX_MESSAGE: usize = 4096;
/// The longest minimal counterexample kept, in characters.
pub const MAX_COUNTEREXAMPLE: usize = 8192;
/// The longest reply of the protocol traffic kept, in characters (the requests are the
/// harness's own, kept whole so that they can be replayed).
pub const MAX_CALL_LINE: usize = 1000;

/// `text` cut to `max` characters, saying how much was cut.
fn clip(text: String, max: usize) -> String {
    let count = text.chars().count();
    if count <= max {
        return text;
    }
    format!("{}… ({} more characters not shown)", text.chars().take(max).collect::<String>(), count - max)
}

/// Status of one check.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    /// The claim held: full points.
    Passed,
    /// The claim is false for the submission: 0 points, with what differs and the minimal
    /// input.
    Failed,
    /// A method the check needs is not implemented: 0 points, reported as such and never
    /// as a wrong answer.
    NotImplemented,
    /// The check could not run to its end (no answer, time budget, interrupt): 0 points.
    Errored,
}

impl Status {
    /// `passed`, `failed`, `not implemented` or `errored`: the table's status column and the
    /// first Gradescope tag.
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Passed => "passed",
            Status::Failed => "failed",
            Status::NotImplemented => "not implemented",
            Status::Errored => "errored",
        }
    }
}

/// The result of one check.
#[derive(Clone, Debug)]
pub struct CheckResult {
    /// The check's name ([`Check::name`]).
    pub name: &'static str,
    /// The exercise or topic, the table's section header.
    pub topic: &'static str,
    /// The check's claim, in one sentence.
    pub claim: &'static str,
    /// What the check compares.
    pub kind: Kind,
    /// How the check ended.
    pub status: Status,
    /// Points earned: `max_points` if passed, else 0 (no partial credit within a check).
    pub points: f64,
    /// The check's points: the points file's value, else [`Check::default_points`].
    pub max_points: f64,
    /// What differs, or why the check did not run to its end; empty when passed.
    pub message: String,
    /// The shrunk minimal input of a failed property check.
    pub counterexample: Option<String>,
    /// For a submission that speaks a protocol, the traffic of the reported case.
    pub calls: Vec<Call>,
    /// SVG drawing of the failing planar configuration.
    pub figure: Option<String>,
    /// Wall-clock time of the check (zero for a check not run).
    pub duration: Duration,
    /// Gradescope's visibility of the check, from the points file.
    pub visibility: Visibility,
}

impl CheckResult {
    /// The result of `check` from its verdict and time, with its points and visibility
    /// from `points`.
    pub fn new(check: &Check, verdict: Verdict, duration: Duration, points: &Points) -> Self {
        let max_points = points.points(check.name, check.default_points);
        let (status, message, counterexample, figure, calls) = Self::clipped(match verdict {
            Verdict::Passed => (Status::Passed, String::new(), None, None, Vec::new()),
            Verdict::Failed { message, counterexample, figure, calls } => (Status::Failed, message, counterexample, figure, calls),
            Verdict::NotImplemented { message } => (Status::NotImplemented, message, None, None, Vec::new()),
            Verdict::Errored { message, calls } => (Status::Errored, message, None, None, calls),
        });
        CheckResult {
            name: check.name,
            topic: check.topic,
            claim: check.claim,
            kind: check.kind,
            points: if status == Status::Passed { max_points } else { 0.0 },
            status,
            max_points,
            message,
            counterexample,
            calls,
            figure,
            duration,
            visibility: points.visibility(check.name),
        }
    }

    /// What a submission wrote, bounded for every format (report, results.json, pages): the
    /// message to [`MAX_MESSAGE`] characters, the counterexample to [`MAX_COUNTEREXAMPLE`],
    /// each reply of the protocol traffic to [`MAX_CALL_LINE`].
    #[allow(clippy::type_complexity)]
    fn clipped(parts: (Status, String, Option<String>, Option<String>, Vec<Call>)) -> (Status, String, Option<String>, Option<String>, Vec<Call>) {
        let (status, message, counterexample, figure, calls) = parts;
        let calls = calls.into_iter().map(|c| Call { request: c.request, reply: clip(c.reply, MAX_CALL_LINE) }).collect();
        (status, clip(message, MAX_MESSAGE), counterexample.map(|c| clip(c, MAX_COUNTEREXAMPLE)), figure, calls)
    }

    /// The full explanation of a non-passing check: claim, what differs, minimal input, seed.
    pub fn explanation(&self, seed: &Seed) -> String {
        let mut s = format!("check `{}` ({}): {}\nclaim: {}\n", self.name, self.topic, self.status.as_str(), self.claim);
        if !self.message.is_empty() {
            s.push_str(&format!("{}\n", self.message));
        }
        if let Some(c) = &self.counterexample {
            s.push_str(&format!("minimal failing input:\n{c}\n"));
        }
        if !self.calls.is_empty() {
            s.push_str("its requests to the child and the replies (pipe a → line into your program to replay it):\n");
            for call in &self.calls {
                s.push_str(&format!("→ {}\n← {}\n", call.request, call.reply));
            }
        }
        s.push_str(&format!("seed: {seed} ({})", seed.rerun_hint()));
        s
    }
}

/// All results of a grading run.
#[derive(Clone, Debug)]
pub struct Report {
    /// The seed every property check ran with.
    pub seed: Seed,
    /// One result per check, in registry order.
    pub results: Vec<CheckResult>,
    /// Why the run stopped before its end (an interrupt), if it did: the checks not run
    /// are errored and the report says it is incomplete.
    pub incomplete: Option<String>,
}

impl Report {
    /// Points earned, summed over the checks.
    pub fn score(&self) -> f64 {
        self.results.iter().map(|r| r.points).sum()
    }
    /// Points available, summed over the checks.
    pub fn max_score(&self) -> f64 {
        self.results.iter().map(|r| r.max_points).sum()
    }
    /// Number of checks that ended with `status`.
    pub fn count(&self, status: Status) -> usize {
        self.results.iter().filter(|r| r.status == status).count()
    }

    /// A human summary: one line per check, then the explanation of every non-passing one.
    pub fn to_table(&self) -> String {
        let width = self.results.iter().map(|r| r.name.len()).max().unwrap_or(10);
        let mut s = format!("{:<width$}  {:<16} {:>13} {:>9}\n", "check", "status", "points", "time", width = width);
        s.push_str(&format!("{}\n", "-".repeat(width + 42)));
        let mut topic = "";
        for r in &self.results {
            if r.topic != topic {
                topic = r.topic;
                s.push_str(&format!("[{topic}]\n"));
            }
            s.push_str(&format!(
                "{:<width$}  {:<16} {:>6.1} / {:<4.1} {:>7.2} s\n",
                r.name,
                r.status.as_str(),
                r.points,
                r.max_points,
                r.duration.as_secs_f64(),
                width = width
            ));
        }
        s.push_str(&format!("{}\n", "-".repeat(width + 42)));
        s.push_str(&format!("{}; seed {}\n", self.summary(), self.seed));
        if let Some(why) = &self.incomplete {
            s.push_str(&format!("INCOMPLETE: {why}; the checks not run score 0\n"));
        }
        for r in self.results.iter().filter(|r| r.status != Status::Passed) {
            s.push_str(&format!("\n{}\n", r.explanation(&self.seed)));
        }
        s
    }

    /// The run's total time: the sum of its checks' times.
    pub fn execution_time(&self) -> Duration {
        self.results.iter().map(|r| r.duration).sum()
    }

    /// Gradescope's `results.json`, as its autograder specification documents it
    /// (<https://gradescope-autograders.readthedocs.io/en/latest/specs/>): top-level
    /// `score`, `execution_time` (seconds), `output`, `stdout_visibility` (`hidden`: the
    /// harness's stdout shows every check, hidden ones included) and `extra_data`; per
    /// check `name`, `number`, `score`, `max_score`, `status` (`passed` / `failed`),
    /// `output`, `tags`, `visibility` and `extra_data`. Gradescope knows only two statuses,
    /// so a check that is not implemented says so on the first line of its output and in
    /// its tags, where the student sees it, and never reads like a wrong answer.
    pub fn to_gradescope(&self) -> serde_json::Value {
        let tests: Vec<serde_json::Value> = self
            .results
            .iter()
            .enumerate()
            .map(|(i, r)| {
                let output = match r.status {
                    Status::Passed => format!("passed: {}", r.claim),
                    Status::NotImplemented => format!("NOT IMPLEMENTED (not a wrong answer): the submission does not implement what this check needs.\n\n{}", r.explanation(&self.seed)),
                    Status::Failed => format!("FAILED: the claim is false for the submission.\n\n{}", r.explanation(&self.seed)),
                    Status::Errored => format!("ERRORED: the check could not run to its end.\n\n{}", r.explanation(&self.seed)),
                };
                serde_json::json!({
                    "name": r.name,
                    "number": (i + 1).to_string(),
                    "score": r.points,
                    "max_score": r.max_points,
                    "status": if r.status == Status::Passed { "passed" } else { "failed" },
                    "output": output,
                    "output_format": "text",
                    "tags": [r.status.as_str(), r.topic],
                    "visibility": r.visibility.as_str(),
                    // The parts of the explanation, for pages built from this file (a feedback page).
                    "extra_data": {
                        "status": r.status.as_str(),
                        "kind": format!("{:?}", r.kind),
                        "seconds": r.duration.as_secs_f64(),
                        "topic": r.topic,
                        "claim": r.claim,
                        "message": r.message,
                        "counterexample": r.counterexample,
                        "has_figure": r.figure.is_some(),
                    },
                })
            })
            .collect();
        // What a student sees at once: while a check is not visible, Gradescope hides the
        // total, and so does this line: counts of the visible checks only.
        let shown: Vec<&CheckResult> = self.results.iter().filter(|r| r.visibility == Visibility::Visible).collect();
        let concealed = self.results.len() - shown.len();
        let mut output = if concealed == 0 {
            format!("{}; seed {} ({}); {} checks", self.summary(), self.seed, self.seed.rerun_hint(), self.results.len())
        } else {
            let count = |status: Status| shown.iter().filter(|r| r.status == status).count();
            format!(
                "the {} visible checks: {} passed, {} failed, {} not implemented, {} errored; {concealed} other checks and the total are shown when their visibility allows; seed {} ({})",
                shown.len(),
                count(Status::Passed),
                count(Status::Failed),
                count(Status::NotImplemented),
                count(Status::Errored),
                self.seed,
                self.seed.rerun_hint()
            )
        };
        if let Some(why) = &self.incomplete {
            output = format!("INCOMPLETE ({why}): the checks not run score 0.\n{output}");
        }
        serde_json::json!({
            "score": self.score(),
            "execution_time": self.execution_time().as_secs_f64().ceil(),
            "output": output,
            "output_format": "text",
            "stdout_visibility": "hidden",
            "extra_data": { "max_score": self.max_score(), "seed": self.seed.value, "seed_from": self.seed.from, "complete": self.incomplete.is_none() },
            "tests": tests,
        })
    }

    /// `score s / m (p %): counts by status`.
    pub fn summary(&self) -> String {
        format!(
            "score {:.1} / {:.1} ({:.0} %): {} passed, {} failed, {} not implemented, {} errored",
            self.score(),
            self.max_score(),
            100.0 * self.score() / self.max_score().max(f64::MIN_POSITIVE),
            self.count(Status::Passed),
            self.count(Status::Failed),
            self.count(Status::NotImplemented),
            self.count(Status::Errored),
        )
    }
}

//! The grading report: a human table and Gradescope's `results.json`.

use super::{Check, Kind, Points, Verdict, Visibility};
use std::time::Duration;

/// Status of one check.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    Passed,
    Failed,
    NotImplemented,
    Errored,
}

impl Status {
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
    pub name: &'static str,
    pub topic: &'static str,
    pub claim: &'static str,
    pub kind: Kind,
    pub status: Status,
    pub points: f64,
    pub max_points: f64,
    pub message: String,
    pub counterexample: Option<String>,
    /// For a process submission, the protocol traffic of the failing case.
    pub calls: Vec<crate::process::client::Exchange>,
    /// SVG drawing of the failing planar configuration.
    pub figure: Option<String>,
    pub duration: Duration,
    pub visibility: Visibility,
}

impl CheckResult {
    pub fn new(check: &Check, verdict: Verdict, duration: Duration, points: &Points) -> Self {
        let max_points = points.points(check.name, check.default_points);
        let (status, message, counterexample, figure, calls) = match verdict {
            Verdict::Passed => (Status::Passed, String::new(), None, None, Vec::new()),
            Verdict::Failed { message, counterexample, figure, calls } => (Status::Failed, message, counterexample, figure, calls),
            Verdict::NotImplemented { message } => (Status::NotImplemented, message, None, None, Vec::new()),
            Verdict::Errored(message) => (Status::Errored, message, None, None, Vec::new()),
        };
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

    /// The full explanation of a non-passing check: claim, what differs, minimal input, seed.
    pub fn explanation(&self, seed: u64) -> String {
        let mut s = format!("check `{}` ({}): {}\nclaim: {}\n", self.name, self.topic, self.status.as_str(), self.claim);
        if !self.message.is_empty() {
            s.push_str(&format!("{}\n", self.message));
        }
        if let Some(c) = &self.counterexample {
            s.push_str(&format!("minimal failing input:\n{c}\n"));
        }
        if !self.calls.is_empty() {
            s.push_str("its requests to the child and the replies (pipe a → line into your program to replay it):\n");
            let clip = |line: &str| if line.chars().count() > 3000 { format!("{}…", line.chars().take(3000).collect::<String>()) } else { line.to_string() };
            for call in &self.calls {
                s.push_str(&format!("→ {}\n← {}\n", clip(&call.request), clip(&call.reply)));
            }
        }
        s.push_str(&format!("seed: {seed} (rerun with MIDTERM_SEED={seed})"));
        s
    }
}

/// All results of a grading run.
#[derive(Clone, Debug)]
pub struct Report {
    pub seed: u64,
    pub results: Vec<CheckResult>,
}

impl Report {
    pub fn score(&self) -> f64 {
        self.results.iter().map(|r| r.points).sum()
    }
    pub fn max_score(&self) -> f64 {
        self.results.iter().map(|r| r.max_points).sum()
    }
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
        s.push_str(&format!(
            "score {:.1} / {:.1} ({:.0} %): {} passed, {} failed, {} not implemented, {} errored; seed {}\n",
            self.score(),
            self.max_score(),
            100.0 * self.score() / self.max_score().max(f64::MIN_POSITIVE),
            self.count(Status::Passed),
            self.count(Status::Failed),
            self.count(Status::NotImplemented),
            self.count(Status::Errored),
            self.seed
        ));
        for r in self.results.iter().filter(|r| r.status != Status::Passed) {
            s.push_str(&format!("\n{}\n", r.explanation(self.seed)));
        }
        s
    }

    /// Gradescope's `results.json` (score, tests with name, score, max_score, status,
    /// output, visibility).
    pub fn to_gradescope(&self) -> serde_json::Value {
        let tests: Vec<serde_json::Value> = self
            .results
            .iter()
            .map(|r| {
                let output = if r.status == Status::Passed { format!("{}: passed ({})", r.name, r.claim) } else { r.explanation(self.seed) };
                serde_json::json!({
                    "name": r.name,
                    "score": r.points,
                    "max_score": r.max_points,
                    "status": if r.status == Status::Passed { "passed" } else { "failed" },
                    "output": output,
                    "visibility": r.visibility.as_str(),
                })
            })
            .collect();
        serde_json::json!({
            "score": self.score(),
            "max_score": self.max_score(),
            "output": format!("seed {}; {} checks", self.seed, self.results.len()),
            "tests": tests,
        })
    }
}

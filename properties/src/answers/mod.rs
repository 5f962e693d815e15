//! Grading the exam as written: an answer file of formulas (one per deliverable of
//! Exercises 2 and 4), each judged against the oracle's numbers at random admissible
//! points, after a dimensional analysis, with feedback on where it is wrong.
//!
//! - [`expr`]: the grammar (parsing with columns, bounded size and depth, evaluation on
//!   dual numbers); [`symbols`]: the symbols and their SI units; [`units`]: the
//!   dimensional analysis;
//! - [`mod@file`]: the TOML answer file; [`sample`]: random parameters and states;
//! - [`deliverables`]: each deliverable's judgement; [`feedback`]: the term at fault.
//!
//! The result is a [`crate::grade::Report`] with one [`CheckResult`] per deliverable, its
//! points from the points file (`fixtures/points.toml`, names `ex2_answer_*`,
//! `ex4_answer_*`), so the table and the Gradescope export are those of code grading.

pub mod deliverables;
pub mod expr;
pub mod feedback;
pub mod file;
pub mod sample;
pub mod symbols;
pub mod units;

use crate::config::Seed;
use crate::grade::{CheckResult, Kind, Points, Report, Status};
use deliverables::{Context, Outcome};
use file::AnswerFile;
use sample::Sampler;
use std::time::{Duration, Instant};
use thiserror::Error;

/// Why an answer file could not be graded at all (a formula's own errors are feedback of
/// its deliverable, not this).
#[derive(Debug, Error, Clone, PartialEq)]
pub enum AnswerError {
    /// The file cannot be read, or is not TOML of the answer schema (an unknown key, a
    /// wrong type): the position and the key.
    #[error("answer file {file}: {why}")]
    File {
        /// The file.
        file: String,
        /// What is wrong, with line, column and key.
        why: String,
    },
    /// The points file is invalid.
    #[error("{0}")]
    Points(String),
}

/// A deliverable: its check name (in the points file and the report), topic and claim.
#[derive(Clone, Copy, Debug)]
pub struct Deliverable {
    /// The name in the report and the points file.
    pub name: &'static str,
    /// The report's section.
    pub topic: &'static str,
    /// What a right answer satisfies.
    pub claim: &'static str,
    /// Points when the points file does not say.
    pub default_points: f64,
    /// Against the oracle's numbers, or a property of the student's own answers.
    pub kind: Kind,
    /// The judgement.
    pub judge: fn(&AnswerFile, &Context, &mut Sampler) -> Outcome,
}

const EX2: &str = "Answers: Exercise 2 (formulas)";
const EX4: &str = "Answers: Exercise 4 (formulas)";

/// Every deliverable, in report order.
pub const DELIVERABLES: [Deliverable; 11] = [
    Deliverable { name: "ex2_answer_M", topic: EX2, claim: "M(q) equals the oracle's inertia matrix at random parameters and q", default_points: 2.0, kind: Kind::Differential, judge: deliverables::inertia_matrix },
    Deliverable { name: "ex2_answer_c", topic: EX2, claim: "c(q, q̇) equals the oracle's velocity terms", default_points: 1.0, kind: Kind::Differential, judge: deliverables::velocity_terms },
    Deliverable { name: "ex2_answer_g", topic: EX2, claim: "g(q) equals the oracle's gravity terms", default_points: 2.0, kind: Kind::Differential, judge: deliverables::gravity_terms },
    Deliverable { name: "ex2_answer_S", topic: EX2, claim: "S q̇ = c and Ṁ − 2S is skew-symmetric (Ṁ from your M); for n = 2 S is unique", default_points: 2.0, kind: Kind::SelfConsistency, judge: deliverables::factorization },
    Deliverable { name: "ex2_answer_a_Y", topic: EX2, claim: "Y(q, q̇, q̈) a = τ with Y_ik a_k torques, p = 6 and independent columns (any minimal parametrization)", default_points: 3.0, kind: Kind::SelfConsistency, judge: deliverables::regressor },
    Deliverable { name: "ex2_answer_tau_d", topic: EX2, claim: "τ_d(t) is the inverse dynamics along q_d = (2t, π/4)", default_points: 2.0, kind: Kind::Differential, judge: deliverables::desired_torque },
    Deliverable { name: "ex2_answer_equilibria", topic: EX2, claim: "the equilibria, with their conditions, are the set g(q) = 0 modulo 2π at parameters on both sides of |a5| ≤ |a4|", default_points: 3.0, kind: Kind::Differential, judge: deliverables::equilibria },
    Deliverable { name: "ex2_answer_balancing", topic: EX2, claim: "under the balancing equations (physical parameters) g(q) ≡ 0", default_points: 2.0, kind: Kind::SelfConsistency, judge: deliverables::balancing },
    Deliverable { name: "ex2_answer_tip_acceleration", topic: EX2, claim: "p̈_yz = J_yz M⁻¹ J_yzᵀ F for the balanced robot at rest", default_points: 2.0, kind: Kind::Differential, judge: deliverables::tip_acceleration },
    Deliverable { name: "ex4_answer_tau_moving", topic: EX4, claim: "τ is in the box and minimises Ė = q̇ᵀτ (any τ_j in the box for q̇_j = 0)", default_points: 2.0, kind: Kind::SelfConsistency, judge: deliverables::ex4_moving },
    Deliverable { name: "ex4_answer_tau_rest", topic: EX4, claim: "at rest τ minimises Ë = τᵀM⁻¹τ − gᵀM⁻¹τ (τ = g/2)", default_points: 2.0, kind: Kind::Differential, judge: deliverables::ex4_rest },
];

/// The names of the deliverables (accepted by the points file besides the code checks).
pub fn deliverable_names() -> Vec<&'static str> {
    DELIVERABLES.iter().map(|d| d.name).collect()
}

/// One deliverable's outcome and time.
#[derive(Clone, Debug)]
pub struct Judgement {
    /// The deliverable.
    pub deliverable: Deliverable,
    /// Its outcome.
    pub outcome: Outcome,
    /// Wall-clock time of the judgement.
    pub duration: Duration,
}

/// Judges every deliverable of `file` with the points drawn from `seed`.
pub fn judge(file: &AnswerFile, seed: u64) -> Vec<Judgement> {
    oracle::init();
    let ctx = Context::new(file);
    DELIVERABLES
        .iter()
        .enumerate()
        .map(|(k, d)| {
            // One sampler per deliverable: its points do not depend on the others' answers.
            let mut sampler = Sampler::new(seed.wrapping_add(k as u64));
            let start = Instant::now();
            let outcome = (d.judge)(file, &ctx, &mut sampler);
            Judgement { deliverable: *d, outcome, duration: start.elapsed() }
        })
        .collect()
}

/// The report of an answer file: one result per deliverable, points and visibility from
/// `points`.
pub fn report(file: &AnswerFile, seed: &Seed, points: &Points) -> Report {
    let results = judge(file, seed.value)
        .into_iter()
        .map(|j| {
            let d = j.deliverable;
            let max_points = points.points(d.name, d.default_points);
            let (status, message, counterexample) = match j.outcome {
                Outcome::Pass => (Status::Passed, String::new(), None),
                Outcome::Fail { message, point } => (Status::Failed, message, point),
                Outcome::Missing => (Status::NotImplemented, format!("{}: not answered in the file", d.name), None),
            };
            CheckResult {
                name: d.name,
                topic: d.topic,
                claim: d.claim,
                kind: d.kind,
                points: if status == Status::Passed { max_points } else { 0.0 },
                status,
                max_points,
                message,
                counterexample,
                calls: Vec::new(),
                figure: None,
                duration: j.duration,
                visibility: points.visibility(d.name),
            }
        })
        .collect();
    Report { seed: seed.clone(), results, incomplete: None }
}

/// A report in which every deliverable errored with `why` (an answer file that cannot be
/// read: class grading says so per deliverable).
pub fn errored_report(seed: &Seed, points: &Points, why: &str) -> Report {
    let results = DELIVERABLES
        .iter()
        .map(|d| CheckResult {
            name: d.name,
            topic: d.topic,
            claim: d.claim,
            kind: d.kind,
            status: Status::Errored,
            points: 0.0,
            max_points: points.points(d.name, d.default_points),
            message: why.to_string(),
            counterexample: None,
            calls: Vec::new(),
            figure: None,
            duration: Duration::ZERO,
            visibility: points.visibility(d.name),
        })
        .collect();
    Report { seed: seed.clone(), results, incomplete: None }
}

/// Reads, parses and grades an answer file with the default points file and `seed`.
pub fn check_path(path: &std::path::Path, seed: &Seed) -> Result<Report, AnswerError> {
    let file = AnswerFile::read(path)?;
    let points = Points::default_file().map_err(|e| AnswerError::Points(e.to_string()))?;
    Ok(report(&file, seed, &points))
}

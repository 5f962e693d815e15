//! The class's outputs, from each student's `results.json` (Gradescope's format, as
//! `midterm grade --results` writes it):
//! - `grades.csv`: student, language, outcome, total, maximum, then the points of each
//!   check (columns in the registry's order; then the deliverables of answer files, if
//!   the class has any);
//! - `summary.json`: the pass rate per check, the most common failure reasons grouped by
//!   status and message kind (numbers masked; most students first, with the number of check
//!   results and the checks), the score distribution (ten bins of the percentage), and the
//!   timings.

use super::Record;
use serde_json::{json, Value};
use std::collections::BTreeMap;
use std::path::Path;

/// A `results.json` as written by `midterm grade`.
pub fn read_results(path: &Path) -> Result<Value, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let value: Value = serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
    if !value["tests"].is_array() {
        return Err(format!("{}: no tests", path.display()));
    }
    Ok(value)
}

/// `check name → (status, score, first line of the message)` of one student.
fn tests_of(results: &Value) -> BTreeMap<String, (String, f64, String)> {
    let mut tests = BTreeMap::new();
    for t in results["tests"].as_array().into_iter().flatten() {
        let output = t["output"].as_str().unwrap_or_default();
        // The first line states the kind (FAILED: …); the message starts after the claim.
        let message = output.lines().find(|l| !l.is_empty() && !l.starts_with("FAILED") && !l.starts_with("ERRORED") && !l.starts_with("NOT IMPLEMENTED") && !l.starts_with("check `") && !l.starts_with("claim:")).unwrap_or_default();
        tests.insert(
            t["name"].as_str().unwrap_or_default().to_string(),
            (t["extra_data"]["status"].as_str().unwrap_or("failed").to_string(), t["score"].as_f64().unwrap_or(0.0), message.to_string()),
        );
    }
    tests
}

/// A message with its numbers replaced by `#`: messages of one kind, at other inputs,
/// group together.
fn message_kind(message: &str) -> String {
    // The method a message starts with (`pseudoinverse: …`, `dynamics.energy: …`) is not
    // its kind: one child that cannot answer is one reason, whatever it was asked.
    let message = match message.split_once(": ") {
        Some((method, rest)) if !method.is_empty() && method.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '.') => rest,
        _ => message,
    };
    let mut kind = String::with_capacity(message.len());
    let mut in_number = false;
    for c in message.chars() {
        let digit = c.is_ascii_digit() || (in_number && (c == '.' || c == 'e' || c == '-'));
        // A sign belongs to its number: `-0.25` and `7` are one kind.
        if c.is_ascii_digit() && !in_number && kind.ends_with('-') {
            kind.pop();
        }
        if digit && !in_number {
            kind.push('#');
        }
        if !digit {
            kind.push(c);
        }
        in_number = digit;
    }
    kind.chars().take(160).collect()
}

/// A CSV cell for text a hand-in chose (its id, its language): quoted where needed, and
/// a cell that a spreadsheet would read as a formula (starting with `=`, `+`, `-`, `@`, a
/// tab or a carriage return: OWASP's rule) prefixed with `'`, so it is shown as text.
pub fn csv_field(s: &str) -> String {
    let s = if s.starts_with(['=', '+', '-', '@', '\t', '\r']) { format!("'{s}") } else { s.to_string() };
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s
    }
}

/// Writes `grades.csv`, `summary.json` and the pages (`summary.html`, each student's
/// `feedback.html`, [`super::html`]) into `out`.
///
/// Each entry is a student's record with the results it was graded with (none for an
/// entry that could not be graded: it has no check results, only its outcome).
pub fn write(out: &Path, graded: &[(Record, Option<Value>)], wall_seconds: f64, settings: &super::GradingSettings) -> Result<(), String> {
    let mut checks: Vec<&'static str> = properties::grade::registry().iter().map(|c| c.name).collect();
    let records: Vec<Record> = graded.iter().map(|(r, _)| r.clone()).collect();
    let records = &records[..];
    let students: Vec<(&Record, BTreeMap<String, (String, f64, String)>)> = graded.iter().map(|(r, v)| (r, v.as_ref().map(tests_of).unwrap_or_default())).collect();
    // Answer files (`properties::answers`) in the class: their deliverables' columns after the checks.
    let answers = properties::answers::deliverable_names();
    if students.iter().any(|(_, t)| answers.iter().any(|a| t.contains_key(*a))) {
        checks.extend(answers);
    }

    let mut csv = format!("student,language,outcome,total,max,{}\n", checks.join(","));
    for (r, tests) in &students {
        let points: Vec<String> = checks.iter().map(|c| tests.get(*c).map_or(String::new(), |t| format!("{}", t.1))).collect();
        csv.push_str(&format!("{},{},{},{},{},{}\n", csv_field(&r.id), csv_field(&r.language), csv_field(&r.outcome), r.score, r.max_score, points.join(",")));
    }
    super::write_atomically(&out.join("grades.csv"), &csv)?;

    let n = students.len().max(1) as f64;
    let per_check: Vec<Value> = checks
        .iter()
        .map(|c| {
            let mut counts: BTreeMap<String, usize> = BTreeMap::new();
            for (_, tests) in &students {
                *counts.entry(tests.get(*c).map_or("missing".into(), |t| t.0.clone())).or_default() += 1;
            }
            // Over the students graded by this check (an answer file has no code checks).
            let passed = counts.get("passed").copied().unwrap_or(0);
            let graded = students.len() - counts.get("missing").copied().unwrap_or(0);
            json!({ "check": c, "pass_rate": if graded > 0 { passed as f64 / graded as f64 } else { 0.0 }, "counts": counts })
        })
        .collect();
    // A reason's students, and the checks it failed (a hand-in that does not compile is
    // one student, however many checks it errs).
    #[derive(Default)]
    struct Reason {
        count: usize,
        students: std::collections::BTreeSet<String>,
        checks: std::collections::BTreeSet<String>,
    }
    let mut reasons: BTreeMap<(String, String), Reason> = BTreeMap::new();
    for (record, tests) in &students {
        for (check, (status, _, message)) in tests {
            if status != "passed" {
                let reason = reasons.entry((status.clone(), message_kind(message))).or_default();
                reason.count += 1;
                reason.students.insert(record.id.clone());
                reason.checks.insert(check.clone());
            }
        }
    }
    let mut reasons: Vec<((String, String), Reason)> = reasons.into_iter().collect();
    reasons.sort_by(|a, b| (b.1.students.len(), b.1.count).cmp(&(a.1.students.len(), a.1.count)).then_with(|| a.0.cmp(&b.0)));
    let reasons: Vec<Value> = reasons
        .iter()
        .take(20)
        .map(|((status, kind), r)| json!({ "status": status, "message": kind, "students": r.students.len(), "count": r.count, "checks": r.checks }))
        .collect();
    let mut bins = [0usize; 10];
    for r in records {
        let percent = if r.max_score > 0.0 { 100.0 * r.score / r.max_score } else { 0.0 };
        bins[((percent / 10.0) as usize).min(9)] += 1;
    }
    let distribution: Vec<Value> = bins.iter().enumerate().map(|(i, count)| json!({ "from_percent": 10 * i, "to_percent": 10 * (i + 1), "students": count })).collect();
    // Statistics on each student's percentage of their own maximum: an answer file's 21/23
    // and a program's 70/76 are both ≈ 92 %.
    let mut percents: Vec<f64> = records.iter().map(|r| if r.max_score > 0.0 { 100.0 * r.score / r.max_score } else { 0.0 }).collect();
    percents.sort_by(f64::total_cmp);
    let median = match percents.len() {
        0 => 0.0,
        k if k % 2 == 1 => percents[k / 2],
        k => (percents[k / 2 - 1] + percents[k / 2]) / 2.0,
    };
    let summary = json!({
        "students": records.len(),
        "wall_seconds": wall_seconds,
        "score": {
            "max": records.first().map_or(0.0, |r| r.max_score),
            "mean_percent": percents.iter().sum::<f64>() / n,
            "median_percent": median,
            "of": "each student's percentage of their own maximum",
        },
        "distribution": distribution,
        "checks": per_check,
        "failure_reasons": reasons,
        "settings": settings,
        "records": records,
    });
    super::write_atomically(&out.join("summary.json"), &serde_json::to_string_pretty(&summary).expect("JSON serialises"))?;
    super::html::write(out)
}

/// What changed since the previous grading of the hand-ins graded anew: the settings that
/// differ (said once), and `regrade.csv` with the old and new outcome and total of every
/// student whose grade changed (written whenever a hand-in was graded anew). The lines to
/// add to the run's table.
pub fn regrade(out: &Path, records: &[Record], previous: &[Record], settings: &super::GradingSettings) -> Result<String, String> {
    if previous.is_empty() {
        return Ok(String::new());
    }
    let mut changes: Vec<String> = Vec::new();
    for earlier in previous {
        for change in settings.changes(&earlier.settings) {
            if !changes.contains(&change) {
                changes.push(change);
            }
        }
    }
    let mut csv = String::from("student,old outcome,old total,new outcome,new total,max\n");
    let mut changed = 0;
    for earlier in previous {
        let Some(now) = records.iter().find(|r| r.id == earlier.id) else { continue };
        if now.outcome != earlier.outcome || now.score != earlier.score {
            changed += 1;
            csv.push_str(&format!("{},{},{},{},{},{}\n", csv_field(&now.id), csv_field(&earlier.outcome), earlier.score, csv_field(&now.outcome), now.score, now.max_score));
        }
    }
    super::write_atomically(&out.join("regrade.csv"), &csv)?;
    let mut text = String::new();
    if !changes.is_empty() {
        text.push_str(&format!("settings changed since the earlier grading: {}\n", changes.join("; ")));
    }
    text.push_str(&format!("{} of {} hand-ins graded anew changed grade (regrade.csv)\n", changed, previous.len()));
    Ok(text)
}

/// The run as a table: one line per student and the total wall time.
pub fn table(records: &[Record], wall_seconds: f64, jobs: usize) -> String {
    let width = |f: fn(&Record) -> usize, title: &str| records.iter().map(f).max().unwrap_or(0).max(title.len());
    let (id, language, outcome) = (width(|r| r.id.chars().count(), "student"), width(|r| r.language.chars().count(), "language"), width(|r| r.outcome.len(), "outcome"));
    let mut s = format!("{:<id$}  {:<language$}  {:<outcome$}  {:>13}  {:>8}  {:>8}\n", "student", "language", "outcome", "score", "build", "grading");
    for r in records {
        let build = r.build_seconds.map_or("-".to_string(), |b| format!("{b:.1} s"));
        let score = format!("{:.1} / {:.1}", r.score, r.max_score);
        s.push_str(&format!("{:<id$}  {:<language$}  {:<outcome$}  {score:>13}  {build:>8}  {:>6.1} s\n", super::printable(&r.id), super::printable(&r.language), r.outcome, r.grade_seconds));
    }
    s.push_str(&format!("{} hand-ins graded in {wall_seconds:.1} s of wall time with {jobs} jobs\n", records.len()));
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_a_spreadsheet_would_compute_are_text() {
        assert_eq!(csv_field("=HYPERLINK(\"http://x\")"), "\"'=HYPERLINK(\"\"http://x\"\")\"");
        for formula in ["+1", "-1+2", "@SUM(A1)", "\tx", "\rx"] {
            assert!(csv_field(formula).trim_start_matches('"').starts_with('\''), "{formula:?}");
        }
        assert_eq!(csv_field("alice"), "alice");
        assert_eq!(csv_field("a,b"), "\"a,b\"");
    }

    #[test]
    fn messages_that_differ_only_in_numbers_are_one_kind() {
        assert_eq!(message_kind("entry (1, 0) is 0.5, expected -0.25e-3"), message_kind("entry (2, 1) is 7, expected 3.0"));
        assert_ne!(message_kind("J q̇_PG ≠ v"), message_kind("not implemented"));
        assert_eq!(message_kind("clearance: no answer: the child cannot answer"), message_kind("dynamics.energy: no answer: the child cannot answer"));
    }
}

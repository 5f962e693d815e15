//! Points and visibility per check, from a TOML file the instructor edits
//! (`fixtures/points.toml` by default, or the file named by `MIDTERM_POINTS`):
//!
//! ```toml
//! [checks.pg_realises_primary_task]
//! points = 3
//! visibility = "visible"        # "visible" | "hidden" | "after_due_date" | "after_published"
//! ```
//!
//! A check missing from the file keeps its default points and is visible; a name in the
//! file that is not a check is an error (a typo would silently change the grading).

use crate::error::HarnessError;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::Path;

/// Gradescope's visibility of a test.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Visibility {
    /// Shown to the student at once (the default).
    #[default]
    Visible,
    /// Never shown to the student.
    Hidden,
    /// Shown after the assignment's due date.
    AfterDueDate,
    /// Shown once the grades are published.
    AfterPublished,
}

impl Visibility {
    /// Gradescope's name: `visible`, `hidden`, `after_due_date`, `after_published` (the
    /// points file's spelling too).
    pub fn as_str(self) -> &'static str {
        match self {
            Visibility::Visible => "visible",
            Visibility::Hidden => "hidden",
            Visibility::AfterDueDate => "after_due_date",
            Visibility::AfterPublished => "after_published",
        }
    }
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Entry {
    points: Option<f64>,
    #[serde(default)]
    visibility: Visibility,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    #[serde(default)]
    checks: BTreeMap<String, Entry>,
}

/// Points and visibility of every check.
#[derive(Clone, Debug, Default)]
pub struct Points {
    entries: BTreeMap<String, (Option<f64>, Visibility)>,
}

impl Points {
    /// Parses a points file, rejecting unknown check names, negative or non-finite points
    /// and a total that overflows.
    pub fn parse(what: &str, text: &str) -> Result<Points, HarnessError> {
        let error = |why: String| HarnessError::Points { file: what.to_string(), why };
        // One line: the position and the reason, never the file's content.
        let file: File = oracle::exam::fixture::parse_toml(what, text).map_err(|e| error(match e {
            oracle::OracleError::Parse { why, .. } => why,
            other => other.to_string(),
        }))?;
        let checks = super::registry();
        // The code checks, and the deliverables of an answer file (`crate::answers`).
        let mut names: Vec<&str> = checks.iter().map(|c| c.name).collect();
        names.extend(crate::answers::deliverable_names());
        let mut entries = BTreeMap::new();
        for (name, e) in file.checks {
            if !names.contains(&name.as_str()) {
                return Err(error(format!("no check is named {name:?} (known checks: {})", names.join(", "))));
            }
            if let Some(p) = e.points {
                if !(p >= 0.0 && p.is_finite()) {
                    return Err(error(format!("check {name} has invalid points {p} (a finite number ≥ 0)")));
                }
            }
            entries.insert(name, (e.points, e.visibility));
        }
        let points = Points { entries };
        let total: f64 = checks.iter().map(|c| points.points(c.name, c.default_points)).sum();
        if !total.is_finite() {
            return Err(error(format!("the points add up to {total}: the total must be a finite number")));
        }
        Ok(points)
    }

    /// Reads and parses ([`Points::parse`]) the points file at `path`; an unreadable file is
    /// [`HarnessError::Points`] too.
    pub fn read(path: &Path) -> Result<Points, HarnessError> {
        let text = oracle::exam::fixture::read_file(path, oracle::exam::fixture::MAX_FIXTURE).map_err(|why| HarnessError::Points { file: path.display().to_string(), why })?;
        Points::parse(&path.display().to_string(), &text)
    }

    /// `MIDTERM_POINTS` if set, else the repository's `fixtures/points.toml` (compiled in).
    pub fn default_file() -> Result<Points, HarnessError> {
        match std::env::var_os("MIDTERM_POINTS") {
            Some(p) => Points::read(Path::new(&p)),
            None => Points::parse("fixtures/points.toml", include_str!("../../fixtures/points.toml")),
        }
    }

    /// Points of a check (its default if the file does not say).
    pub fn points(&self, name: &str, default: f64) -> f64 {
        self.entries.get(name).and_then(|e| e.0).unwrap_or(default)
    }

    /// Visibility of a check ([`Visibility::Visible`] if the file does not say).
    pub fn visibility(&self, name: &str) -> Visibility {
        self.entries.get(name).map(|e| e.1).unwrap_or_default()
    }
}

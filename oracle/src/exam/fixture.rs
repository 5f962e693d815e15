//! Reading fixtures (TOML files in `fixtures/`) with precise errors.
//!
//! Angles may be written as numbers (radians) or as strings: `"pi/2"`, `"-pi/2"`,
//! `"3*pi/4"`, `"2pi"`, `"90deg"`, `"0.25"`.

use crate::error::{OracleError, Result};
use serde::de::{self, Deserializer};
use serde::Deserialize;
use std::path::Path;

/// An angle in radians, parsed from a number or an expression such as `"pi/2"`.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
#[serde(transparent)]
pub struct Angle(pub f64);

/// Parses `"[-][k][*]pi[/m]"`, `"<x>deg"` or a plain number.
pub fn parse_angle(s: &str) -> std::result::Result<f64, String> {
    let t: String = s.chars().filter(|c| !c.is_whitespace()).collect::<String>().to_lowercase();
    if let Some(deg) = t.strip_suffix("deg") {
        return deg.parse::<f64>().map(f64::to_radians).map_err(|_| format!("bad angle {s:?}"));
    }
    if let Some(pos) = t.find("pi") {
        let (coef, rest) = (&t[..pos], &t[pos + 2..]);
        let coef = coef.strip_suffix('*').unwrap_or(coef);
        let k = match coef {
            "" | "+" => 1.0,
            "-" => -1.0,
            c => c.parse::<f64>().map_err(|_| format!("bad coefficient in angle {s:?}"))?,
        };
        let m = match rest {
            "" => 1.0,
            r => r
                .strip_prefix('/')
                .and_then(|d| d.parse::<f64>().ok())
                .filter(|d| *d != 0.0)
                .ok_or_else(|| format!("bad divisor in angle {s:?}"))?,
        };
        return Ok(k * std::f64::consts::PI / m);
    }
    t.parse::<f64>().map_err(|_| format!("bad angle {s:?}: expected a number, \"pi/2\" or \"90deg\""))
}

impl<'de> Deserialize<'de> for Angle {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Raw {
            Num(f64),
            Text(String),
        }
        match Raw::deserialize(d)? {
            Raw::Num(x) => Ok(Angle(x)),
            Raw::Text(s) => parse_angle(&s).map(Angle).map_err(de::Error::custom),
        }
    }
}

/// Reads and parses a TOML fixture.
pub fn read_toml<T: for<'de> Deserialize<'de>>(path: &Path) -> Result<T> {
    let what = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| OracleError::Parse { what: what.clone(), why: e.to_string() })?;
    parse_toml(&what, &text)
}

/// Parses a TOML fixture from text. An error names `what`, the position and the key,
/// never the file's content (which may be any file: `--fixture /etc/passwd`):
/// `cannot read F: line 10, column 10: invalid type: string …, expected f64 (obstacle.radius)`.
pub fn parse_toml<T: for<'de> Deserialize<'de>>(what: &str, text: &str) -> Result<T> {
    toml::from_str(text).map_err(|e| OracleError::Parse { what: what.to_string(), why: toml_error(text, e) })
}

/// `line L, column C: message (key)` for a TOML error, without the source line that its
/// `Display` quotes, and with the quoted values of the message (what was found, which comes
/// before "expected") replaced by `…`.
fn toml_error(text: &str, mut e: toml::de::Error) -> String {
    let position = e.span().map(|span| {
        let before = &text[..span.start.min(text.len())];
        let line = before.matches('\n').count() + 1;
        let column = before.rsplit('\n').next().unwrap_or("").chars().count() + 1;
        format!("line {line}, column {column}: ")
    });
    e.set_input(None);
    let shown = e.to_string();
    let mut lines = shown.lines();
    let message = lines.next().unwrap_or("").to_string();
    let (found, expected) = match message.find("expected") {
        Some(k) => message.split_at(k),
        None => (message.as_str(), ""),
    };
    let key = lines.find_map(|l| l.strip_prefix("in `").and_then(|k| k.strip_suffix('`'))).map(|k| format!(" ({k})")).unwrap_or_default();
    format!("{}{}{expected}{key}", position.unwrap_or_default(), redact_quoted(found))
}

/// `s` with every `"…"` and `` `…` `` span replaced by `…`.
fn redact_quoted(s: &str) -> String {
    let mut out = String::new();
    let mut chars = s.chars();
    while let Some(c) = chars.next() {
        if matches!(c, '"' | '`') {
            let mut escaped = false;
            for d in chars.by_ref() {
                if d == c && !escaped {
                    break;
                }
                escaped = d == '\\' && !escaped;
            }
            out.push('…');
        } else {
            out.push(c);
        }
    }
    out
}

/// The package's `fixtures/` folder (in the repository, a link to the top-level one).
pub fn fixtures_dir() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures")
}

/// The exam's own fixtures, compiled in: the exercises solve from them wherever the
/// program runs (a published crate, a binary copied to a grading container).
const EXAM_FILES: &[(&str, &str)] = &[
    ("ex1.toml", include_str!("../../fixtures/ex1.toml")),
    ("ex2.toml", include_str!("../../fixtures/ex2.toml")),
    ("ex3.toml", include_str!("../../fixtures/ex3.toml")),
    ("ex4.toml", include_str!("../../fixtures/ex4.toml")),
    ("puma560.toml", include_str!("../../fixtures/puma560.toml")),
];

/// Where a fixture's files come from: the exam's compiled-in set, or a folder on disk (a
/// fixture's references, such as `robot = "puma560.toml"`, are relative to its folder).
#[derive(Clone, Copy, Debug)]
pub enum Source<'a> {
    /// The exam's fixtures, compiled in (`ex1.toml` … `ex4.toml`, `puma560.toml`), named
    /// `fixtures/<file>` in messages.
    Exam,
    /// Files of this folder.
    Folder(&'a Path),
}

impl Source<'_> {
    /// The text of `name` and how to name it in messages.
    pub fn read(self, name: impl AsRef<Path>) -> Result<(String, String)> {
        let name = name.as_ref();
        match self {
            Source::Exam => EXAM_FILES
                .iter()
                .find(|(file, _)| Path::new(file) == name)
                .map(|(file, text)| (format!("fixtures/{file}"), text.to_string()))
                .ok_or_else(|| OracleError::Parse { what: format!("fixtures/{}", name.display()), why: "not one of the exam's fixtures".into() }),
            Source::Folder(dir) => {
                let path = dir.join(name);
                let what = path.display().to_string();
                let text = std::fs::read_to_string(&path).map_err(|e| OracleError::Parse { what: what.clone(), why: e.to_string() })?;
                Ok((what, text))
            }
        }
    }

    /// The source of a file's references: its own folder.
    pub fn of(path: &Path) -> Source<'_> {
        Source::Folder(path.parent().unwrap_or(Path::new(".")))
    }
}

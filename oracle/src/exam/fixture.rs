//! Reading fixtures (TOML files in `fixtures/`) with precise errors.
//!
//! Angles may be written as numbers (radians) or as strings: `"pi/2"`, `"-pi/2"`,
//! `"3*pi/4"`, `"2pi"`, `"90deg"`, `"0.25"` ([`Angle`], the contract's).

use crate::error::{OracleError, Result};
use serde::Deserialize;
use std::path::Path;

pub use midterm_contract::spec::{parse_angle, Angle};

/// The largest fixture or robot file read, in bytes (1 MiB).
pub const MAX_FIXTURE: u64 = 1 << 20;

/// Text from `input`, refused past `max` bytes — counted while reading, so a device or a
/// pipe that never ends (`/dev/zero`) is refused as soon as it passes the cap — or when it
/// is not UTF-8. The error says which, never the content.
pub fn read_text(input: impl std::io::Read, max: u64) -> std::result::Result<String, String> {
    use std::io::Read as _;
    let mut bytes = Vec::new();
    input.take(max + 1).read_to_end(&mut bytes).map_err(|e| e.to_string())?;
    if bytes.len() as u64 > max {
        return Err(format!("longer than {}", size(max)));
    }
    String::from_utf8(bytes).map_err(|e| format!("not UTF-8 text (byte {})", e.utf8_error().valid_up_to()))
}

/// The text of the file at `path`, by [`read_text`].
pub fn read_file(path: &Path, max: u64) -> std::result::Result<String, String> {
    read_text(std::fs::File::open(path).map_err(|e| e.to_string())?, max)
}

/// `1 MiB`, `16 MiB`, `4 kiB`.
fn size(bytes: u64) -> String {
    if bytes >= 1 << 20 {
        format!("{} MiB", bytes >> 20)
    } else {
        format!("{} kiB", bytes >> 10)
    }
}

/// Reads and parses a TOML fixture.
pub fn read_toml<T: for<'de> Deserialize<'de>>(path: &Path) -> Result<T> {
    let what = path.display().to_string();
    let text = read_file(path, MAX_FIXTURE).map_err(|why| OracleError::Parse { what: what.clone(), why })?;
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
                let text = read_file(&path, MAX_FIXTURE).map_err(|why| OracleError::Parse { what: what.clone(), why })?;
                Ok((what, text))
            }
        }
    }

    /// The source of a file's references: its own folder.
    pub fn of(path: &Path) -> Source<'_> {
        Source::Folder(path.parent().unwrap_or(Path::new(".")))
    }
}

//! One student's hand-in: what kind it is, how to run it, and a key of its contents.
//!
//! An entry of the class folder is one hand-in, of the first kind that applies:
//! - a folder with a `submission.toml` manifest: `command` (run in the folder; relative
//!   paths mean the folder), optionally `student_id` and `language`; for a Rust crate
//!   without `command`, `rust_type` and `contracts` override what `tests/*.rs` says;
//! - a folder with a `Cargo.toml`: a Rust crate implementing the contract; its type and
//!   contracts are read from its `properties::grade!(TYPE, only: [...])` line;
//! - a `.py` file, or a folder with a `main.py`: a Python program (`python3`);
//! - a `.toml` file, or a folder with an `answers.toml`: an answer file of formulas,
//!   graded in process as `midterm answers check` does (`properties::answers`).
//!
//! The student id is the manifest's `student_id`, else the entry's name (a `.py` file
//! without its extension).

use super::student_id::StudentId;
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// The manifest of a hand-in, `submission.toml`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    /// The command line of the program (run by `sh -c` in the hand-in's folder).
    pub command: Option<String>,
    /// The student id (default: the entry's name).
    pub student_id: Option<String>,
    /// The language, for the report.
    pub language: Option<String>,
    /// A Rust crate's submission expression, e.g. `my_crate::MySolution`.
    pub rust_type: Option<String>,
    /// A Rust crate's graded contracts (default: all four).
    pub contracts: Option<Vec<String>>,
}

/// How a hand-in is run.
#[derive(Clone, Debug, PartialEq)]
pub enum Kind {
    /// A Rust crate, served over the protocol by a generated runner that links it: its
    /// package and library, the submission expression and its contracts, and the `use`
    /// declarations of its test file that the expression relies on.
    Rust { package: String, library: String, submission: String, contracts: Vec<String>, uses: Vec<String> },
    /// A program speaking the protocol: its command line (relative paths mean the hand-in's
    /// folder) and its language.
    Program { command: String, language: String },
    /// An answer file of formulas (Exercises 2 and 4), by its path in the hand-in's folder.
    Answers { file: PathBuf },
}

/// One hand-in of the class.
#[derive(Clone, Debug)]
pub struct Handin {
    /// The student id: the seed comes from it, and the output folder is named after it.
    pub id: String,
    /// The entry of the class folder (a file or a folder): what is staged.
    pub entry: PathBuf,
    /// The hand-in's folder: the entry, or the folder of a single-file entry (the staged
    /// copy is what is graded).
    pub folder: PathBuf,
    pub kind: Kind,
}

/// The contracts, in the order of `Selection`'s markers.
pub const CONTRACTS: [&str; 4] = ["Redundancy", "Dynamics", "Ex2Model", "EnergyDecrease"];

/// An entry of the class folder that cannot be graded: its name (as shown, never used as a
/// path) and why. It is that student's outcome ([`super::INVALID`]); the class goes on.
#[derive(Clone, Debug, PartialEq)]
pub struct Invalid {
    /// The entry's name, or its id where the id is the trouble.
    pub name: String,
    /// Why it cannot be graded.
    pub why: String,
}

impl Invalid {
    /// Its row of the gradebook: 0 of `max`.
    pub fn record(&self, max: f64) -> super::Record {
        super::Record {
            id: super::printable(&self.name).into_owned(),
            language: "-".into(),
            outcome: super::INVALID.into(),
            score: 0.0,
            max_score: max,
            seed: 0,
            build_seconds: None,
            grade_seconds: 0.0,
            key: String::new(),
            sandbox: Vec::new(),
            notes: vec![self.why.clone()],
            settings: super::GradingSettings::default(),
        }
    }
}

/// Every hand-in of `dir`, sorted by id, and the entries that cannot be graded, each with
/// its reason: an entry of no known kind, an id that is not an id ([`StudentId`]), or an
/// id that several entries claim (all of them are refused, and named). Only a class folder
/// that cannot be read at all is an error.
///
/// `skip` is left out: the output folder, when it lies in the class folder.
pub fn discover(dir: &Path, skip: &Path) -> Result<(Vec<Handin>, Vec<Invalid>), String> {
    let skip = skip.canonicalize().ok();
    let entries = std::fs::read_dir(dir).map_err(|e| format!("cannot read the class folder {}: {e}", dir.display()))?;
    let mut handins = Vec::new();
    let mut invalid = Vec::new();
    for entry in entries {
        let path = entry.map_err(|e| format!("cannot read the class folder {}: {e}", dir.display()))?.path();
        let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        if name.starts_with('.') || (skip.is_some() && path.canonicalize().ok() == skip) {
            continue;
        }
        match read(&path) {
            Ok(handin) => handins.push(handin),
            Err(why) => invalid.push(Invalid { name, why }),
        }
    }
    // One student, one hand-in: ids equal up to case and normal form are one student's.
    let mut by_student: std::collections::BTreeMap<String, Vec<Handin>> = std::collections::BTreeMap::new();
    for handin in handins {
        let key = StudentId::parse(&handin.id).map(|id| id.fold()).unwrap_or_default();
        by_student.entry(key).or_default().push(handin);
    }
    let mut graded = Vec::new();
    for (_, mut claims) in by_student {
        if claims.len() == 1 {
            graded.push(claims.remove(0));
            continue;
        }
        let names: Vec<String> = claims.iter().map(|h| h.entry.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default()).collect();
        for (handin, name) in claims.iter().zip(&names) {
            let others: Vec<&String> = names.iter().filter(|n| *n != name).collect();
            invalid.push(Invalid {
                name: name.clone(),
                why: format!("the student id {:?} is also claimed by {}: none of them is graded until each has its own id", handin.id, others.iter().map(|n| format!("{n:?}")).collect::<Vec<_>>().join(", ")),
            });
        }
    }
    graded.sort_by(|a, b| a.id.cmp(&b.id));
    invalid.sort_by(|a, b| a.name.cmp(&b.name));
    Ok((graded, invalid))
}

fn read_toml<T: for<'de> Deserialize<'de>>(path: &Path) -> Result<T, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    toml::from_str(&text).map_err(|e| format!("{}: {}", path.display(), e.message()))
}

/// `text` as a checked id (NFC), or why the entry at `path` has none.
fn checked_id(text: &str, path: &Path) -> Result<String, String> {
    StudentId::parse(text).map(|id| id.as_str().to_string()).map_err(|why| format!("{}: {why}", super::printable(&path.display().to_string())))
}

/// The hand-in at `path`.
pub fn read(path: &Path) -> Result<Handin, String> {
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or_default().to_string();
    let abs = std::path::absolute(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let meta = std::fs::symlink_metadata(&abs).map_err(|e| format!("{}: {e}", path.display()))?;
    if meta.file_type().is_symlink() {
        return Err(format!("{}: a symbolic link, not a hand-in (a hand-in is a file or a folder of the class folder itself)", path.display()));
    }
    if !meta.is_file() && !meta.is_dir() {
        return Err(format!("{}: neither a file nor a folder (a FIFO, a socket or a device)", path.display()));
    }
    if meta.is_file() {
        if let Some(stem) = name.strip_suffix(".toml") {
            let folder = abs.parent().unwrap_or(Path::new("/")).to_path_buf();
            return Ok(Handin { id: checked_id(stem, path)?, entry: abs.clone(), folder, kind: Kind::Answers { file: PathBuf::from(&name) } });
        }
        let Some(stem) = name.strip_suffix(".py") else {
            return Err(format!("{}: a hand-in is a folder (a crate, a program with submission.toml, a folder with main.py or answers.toml), a .py file or a .toml answer file", path.display()));
        };
        let folder = abs.parent().unwrap_or(Path::new("/")).to_path_buf();
        let command = format!("python3 {}", shell_quote(Path::new(&name)));
        return Ok(Handin { id: checked_id(stem, path)?, entry: abs, folder, kind: Kind::Program { command, language: "python".into() } });
    }
    let manifest_path = abs.join("submission.toml");
    let manifest: Manifest = if manifest_path.is_file() { read_toml(&manifest_path)? } else { Manifest::default() };
    let id = checked_id(&manifest.student_id.clone().unwrap_or(name), path)?;
    let kind = if let Some(command) = manifest.command.clone() {
        Kind::Program { command, language: manifest.language.clone().unwrap_or_else(|| "program".into()) }
    } else if abs.join("Cargo.toml").is_file() {
        rust_kind(&abs, &manifest)?
    } else if abs.join("main.py").is_file() {
        Kind::Program { command: "python3 main.py".into(), language: "python".into() }
    } else if abs.join("answers.toml").is_file() {
        Kind::Answers { file: PathBuf::from("answers.toml") }
    } else {
        return Err(format!("{}: not a hand-in (no submission.toml with a command, no Cargo.toml, no main.py, no answers.toml)", path.display()));
    };
    Ok(Handin { id, entry: abs.clone(), folder: abs, kind })
}

/// A Rust crate: its package and library names, and what to grade (the manifest, else the
/// crate's own `grade!` line).
fn rust_kind(dir: &Path, manifest: &Manifest) -> Result<Kind, String> {
    #[derive(Deserialize)]
    struct CargoToml {
        package: Option<Package>,
        lib: Option<Lib>,
    }
    #[derive(Deserialize)]
    struct Package {
        name: String,
    }
    #[derive(Deserialize)]
    struct Lib {
        name: Option<String>,
    }
    let cargo: CargoToml = read_toml(&dir.join("Cargo.toml"))?;
    let package = cargo.package.ok_or_else(|| format!("{}: Cargo.toml has no [package]", dir.display()))?.name;
    let library = cargo.lib.and_then(|l| l.name).unwrap_or_else(|| package.replace('-', "_"));
    let (submission, contracts, uses) = match &manifest.rust_type {
        Some(expr) => (expr.clone(), manifest.contracts.clone().unwrap_or_else(|| CONTRACTS.map(String::from).to_vec()), Vec::new()),
        None => {
            let call = super::grade_call::find(dir, &library).map_err(|why| format!("{}: {why}", dir.display()))?;
            (call.submission, call.contracts, call.uses)
        }
    };
    if contracts.is_empty() {
        return Err(format!("{}: `contracts = []` grades nothing; name the contracts the crate implements", dir.display()));
    }
    for c in &contracts {
        if !CONTRACTS.contains(&c.as_str()) {
            return Err(format!("{}: no contract is named {c:?}; the contracts are {}", dir.display(), CONTRACTS.join(", ")));
        }
    }
    Ok(Kind::Rust { package, library, submission, contracts, uses })
}

/// `path` quoted for `sh -c`.
pub fn shell_quote(path: &Path) -> String {
    format!("'{}'", path.display().to_string().replace('\'', r"'\''"))
}

#[cfg(test)]
mod tests {
    use super::*;

}

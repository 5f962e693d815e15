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
    /// A Rust crate, served over the protocol by a generated runner that links it.
    Rust { package: String, library: String, submission: String, contracts: Vec<String> },
    /// A program speaking the protocol: its command line and its language.
    Program { command: String, language: String },
    /// An answer file of formulas (Exercises 2 and 4).
    Answers { file: PathBuf },
}

/// One hand-in of the class.
#[derive(Clone, Debug)]
pub struct Handin {
    /// The student id: the seed comes from it, and the output folder is named after it.
    pub id: String,
    /// The entry of the class folder (a file or a folder).
    pub entry: PathBuf,
    /// The folder commands run in.
    pub folder: PathBuf,
    pub kind: Kind,
}

/// The contracts, in the order of `Selection`'s markers.
pub const CONTRACTS: [&str; 4] = ["Redundancy", "Dynamics", "Ex2Model", "EnergyDecrease"];

/// Every hand-in of `dir`, sorted by id; an entry that is none of the kinds is an error
/// naming it (a class must not lose a student silently).
pub fn discover(dir: &Path) -> Result<Vec<Handin>, String> {
    let entries = std::fs::read_dir(dir).map_err(|e| format!("cannot read the class folder {}: {e}", dir.display()))?;
    let mut handins = Vec::new();
    for entry in entries {
        let path = entry.map_err(|e| format!("cannot read the class folder {}: {e}", dir.display()))?.path();
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or_default();
        if name.starts_with('.') {
            continue;
        }
        handins.push(read(&path)?);
    }
    handins.sort_by(|a, b| a.id.cmp(&b.id));
    for pair in handins.windows(2) {
        if pair[0].id == pair[1].id {
            return Err(format!("two hand-ins have the student id {:?}: {} and {}", pair[0].id, pair[0].entry.display(), pair[1].entry.display()));
        }
    }
    Ok(handins)
}

fn read_toml<T: for<'de> Deserialize<'de>>(path: &Path) -> Result<T, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    toml::from_str(&text).map_err(|e| format!("{}: {}", path.display(), e.message()))
}

/// The hand-in at `path`.
pub fn read(path: &Path) -> Result<Handin, String> {
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or_default().to_string();
    let abs = std::path::absolute(path).map_err(|e| format!("{}: {e}", path.display()))?;
    if abs.is_file() {
        if let Some(stem) = name.strip_suffix(".toml") {
            let folder = abs.parent().unwrap_or(Path::new("/")).to_path_buf();
            return Ok(Handin { id: stem.to_string(), entry: abs.clone(), folder, kind: Kind::Answers { file: abs } });
        }
        let Some(stem) = name.strip_suffix(".py") else {
            return Err(format!("{}: a hand-in is a folder (a crate, a program with submission.toml, a folder with main.py or answers.toml), a .py file or a .toml answer file", path.display()));
        };
        let folder = abs.parent().unwrap_or(Path::new("/")).to_path_buf();
        let command = format!("python3 {}", shell_quote(&abs));
        return Ok(Handin { id: stem.to_string(), entry: abs, folder, kind: Kind::Program { command, language: "python".into() } });
    }
    let manifest_path = abs.join("submission.toml");
    let manifest: Manifest = if manifest_path.is_file() { read_toml(&manifest_path)? } else { Manifest::default() };
    let id = manifest.student_id.clone().unwrap_or(name);
    if id.trim().is_empty() {
        return Err(format!("{}: the student id is empty", path.display()));
    }
    let kind = if let Some(command) = manifest.command.clone() {
        Kind::Program { command, language: manifest.language.clone().unwrap_or_else(|| "program".into()) }
    } else if abs.join("Cargo.toml").is_file() {
        rust_kind(&abs, &manifest)?
    } else if abs.join("main.py").is_file() {
        Kind::Program { command: format!("python3 {}", shell_quote(&abs.join("main.py"))), language: "python".into() }
    } else if abs.join("answers.toml").is_file() {
        Kind::Answers { file: abs.join("answers.toml") }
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
    let (submission, contracts) = match &manifest.rust_type {
        Some(expr) => (expr.clone(), manifest.contracts.clone().unwrap_or_else(|| CONTRACTS.map(String::from).to_vec())),
        None => grade_line(dir)?,
    };
    for c in &contracts {
        if !CONTRACTS.contains(&c.as_str()) {
            return Err(format!("{}: no contract is named {c:?}; the contracts are {}", dir.display(), CONTRACTS.join(", ")));
        }
    }
    Ok(Kind::Rust { package, library, submission, contracts })
}

/// The submission and contracts of the crate's `grade!(EXPR[, only: [A, B]])` line in
/// `tests/*.rs`.
fn grade_line(dir: &Path) -> Result<(String, Vec<String>), String> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir.join("tests")).into_iter().flatten().flatten().map(|e| e.path()).filter(|p| p.extension().is_some_and(|e| e == "rs")).collect();
    files.sort();
    for file in files {
        let text = std::fs::read_to_string(&file).unwrap_or_default();
        if let Some(found) = parse_grade_call(&text) {
            return Ok(found);
        }
    }
    Err(format!("{}: no `properties::grade!(…)` line in tests/*.rs, and no `rust_type` in submission.toml", dir.display()))
}

/// `grade!(EXPR)` or `grade!(EXPR, only: [A, B, …])` in `text` (comments are not read).
pub fn parse_grade_call(text: &str) -> Option<(String, Vec<String>)> {
    for line in text.lines() {
        let code = line.split("//").next().unwrap_or_default();
        let Some(start) = code.find("grade!(") else { continue };
        let args = &code[start + "grade!(".len()..];
        let args = &args[..args.rfind(')')?];
        let (expr, only) = match args.find(", only:") {
            Some(i) => (&args[..i], Some(&args[i + ", only:".len()..])),
            None => (args, None),
        };
        let contracts = match only {
            Some(list) => list.trim().trim_start_matches('[').split(']').next()?.split(',').map(|c| c.trim().to_string()).filter(|c| !c.is_empty()).collect(),
            None => CONTRACTS.map(String::from).to_vec(),
        };
        return Some((expr.trim().to_string(), contracts));
    }
    None
}

/// `path` quoted for `sh -c`.
pub fn shell_quote(path: &Path) -> String {
    format!("'{}'", path.display().to_string().replace('\'', r"'\''"))
}

/// A key of the hand-in's files (names and contents, sorted; `target/` and `.git/` left
/// out): 64-bit FNV-1a, in hexadecimal. A re-run skips a hand-in whose key, harness
/// version and seed are unchanged.
pub fn content_key(entry: &Path) -> Result<String, String> {
    let mut files = Vec::new();
    collect(entry, entry, &mut files)?;
    files.sort();
    let mut hash = 0xcbf2_9ce4_8422_2325_u64;
    let mut eat = |bytes: &[u8]| {
        for b in bytes {
            hash = (hash ^ u64::from(*b)).wrapping_mul(0x0100_0000_01b3);
        }
    };
    for (name, path) in files {
        eat(name.as_bytes());
        eat(&[0]);
        eat(&std::fs::read(&path).map_err(|e| format!("cannot read {}: {e}", path.display()))?);
        eat(&[0]);
    }
    Ok(format!("{hash:016x}"))
}

fn collect(root: &Path, path: &Path, files: &mut Vec<(String, PathBuf)>) -> Result<(), String> {
    if path.is_file() {
        let name = path.strip_prefix(root).unwrap_or(path).display().to_string();
        files.push((name, path.to_path_buf()));
        return Ok(());
    }
    for entry in std::fs::read_dir(path).map_err(|e| format!("cannot read {}: {e}", path.display()))? {
        let p = entry.map_err(|e| format!("cannot read {}: {e}", path.display()))?.path();
        let name = p.file_name().and_then(|n| n.to_str()).unwrap_or_default();
        if name == "target" || name == ".git" || name == "__pycache__" {
            continue;
        }
        collect(root, &p, files)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_grade_line_gives_the_submission_and_its_contracts() {
        let text = "//! doc\nproperties::grade!(my_crate::MySolution, only: [Redundancy, EnergyDecrease]);\n";
        assert_eq!(parse_grade_call(text), Some(("my_crate::MySolution".into(), vec!["Redundancy".into(), "EnergyDecrease".into()])));
        let all = parse_grade_call("properties::grade!(x::Y);").unwrap();
        assert_eq!(all.1.len(), 4);
        assert_eq!(parse_grade_call("// properties::grade!(x::Y);"), None);
    }
}

//! What a Rust hand-in may link, checked in its manifest before anything is built: the
//! crates it names in `[dependencies]` and `[build-dependencies]` (also per target) must be
//! on the course's allowlist, from crates.io, and the reference implementation is never
//! one of them.
//!
//! - `midterm-oracle` and `midterm-harness` are refused: they are the grader's, and a crate
//!   that links them can answer with the oracle. A hand-in depends on `midterm-contract`
//!   (the traits and types, no algorithm), and on the harness as a `[dev-dependencies]` for
//!   its own `cargo test`, which stays allowed: dev-dependencies are never linked into the
//!   runner that serves it.
//! - `git` and other registries are refused; so is `workspace = true` (the version must be
//!   written in the hand-in); a `path` must stay inside the hand-in, and the crate there is
//!   checked by the same rules.
//! - A crate under another name (`faer = { package = "…" }`) is judged by its real name.
//!
//! The default allowlist: [`DEFAULT`]; an instructor adds crates with `--allow-crate NAME`.

use std::path::{Path, PathBuf};

/// The crates a hand-in may depend on unless the instructor adds others.
pub const DEFAULT: [&str; 6] = ["midterm-contract", "faer", "nalgebra", "ndarray", "num-traits", "approx"];

/// The grader's own packages, never linked into a hand-in.
const GRADER: [&str; 2] = ["midterm-oracle", "midterm-harness"];

/// The largest manifest read (bytes).
const MAX_MANIFEST: u64 = 1 << 20;

/// Checks the manifest of the crate in `root` (the staged hand-in) and of every path
/// dependency inside it: `Err` names the dependency, why it is refused, and what is allowed.
pub fn check(root: &Path, allowed: &[String]) -> Result<(), String> {
    let root = root.canonicalize().map_err(|e| format!("{}: {e}", root.display()))?;
    let mut seen = Vec::new();
    check_crate(&root, &root, allowed, &mut seen)
}

fn check_crate(root: &Path, dir: &Path, allowed: &[String], seen: &mut Vec<PathBuf>) -> Result<(), String> {
    if seen.iter().any(|s| s == dir) {
        return Ok(());
    }
    seen.push(dir.to_path_buf());
    let manifest = dir.join("Cargo.toml");
    let shown = manifest.strip_prefix(root).unwrap_or(&manifest).display().to_string();
    let text = read_bounded(&manifest).map_err(|e| format!("{shown}: {e}"))?;
    let value: toml::Table = toml::from_str(&text).map_err(|e| format!("{shown}: {}", e.message()))?;
    let mut sections: Vec<(String, &toml::Table)> = Vec::new();
    for kind in ["dependencies", "build-dependencies", "build_dependencies"] {
        if let Some(table) = value.get(kind).and_then(toml::Value::as_table) {
            sections.push((format!("[{kind}]"), table));
        }
    }
    if let Some(targets) = value.get("target").and_then(toml::Value::as_table) {
        for (cfg, target) in targets {
            for kind in ["dependencies", "build-dependencies", "build_dependencies"] {
                if let Some(table) = target.get(kind).and_then(toml::Value::as_table) {
                    sections.push((format!("[target.{cfg}.{kind}]"), table));
                }
            }
        }
    }
    for (section, table) in sections {
        for (name, spec) in table {
            let what = format!("{shown} {section} {name}");
            let spec = spec.as_table();
            let field = |key: &str| spec.and_then(|t| t.get(key));
            let package = field("package").and_then(toml::Value::as_str).unwrap_or(name);
            if GRADER.contains(&package) {
                return Err(format!(
                    "{what}: the hand-in links {package}, which is the grader's own; a hand-in depends on midterm-contract (and on midterm-harness as a [dev-dependencies] for its own cargo test)"
                ));
            }
            if field("git").is_some() {
                return Err(format!("{what}: a git dependency; a hand-in's dependencies come from crates.io ({})", allowed_list(allowed)));
            }
            if field("registry").is_some() || field("registry-index").is_some() {
                return Err(format!("{what}: another registry; a hand-in's dependencies come from crates.io ({})", allowed_list(allowed)));
            }
            if field("workspace").is_some() {
                return Err(format!("{what}: `workspace = true`; write the version in the hand-in's own manifest"));
            }
            if let Some(path) = field("path").and_then(toml::Value::as_str) {
                let inner = dir.join(path).canonicalize().map_err(|_| format!("{what}: path {path:?} does not name a folder of the hand-in"))?;
                if !inner.starts_with(root) {
                    return Err(format!("{what}: path {path:?} leaves the hand-in; a path dependency must be a crate inside it"));
                }
                check_crate(root, &inner, allowed, seen)?;
                continue;
            }
            if !allowed.iter().any(|a| a == package) {
                return Err(format!("{what}: {package} is not on the course's allowlist ({})", allowed_list(allowed)));
            }
        }
    }
    Ok(())
}

/// Whether the crate in `root` (or a path crate inside it) names a crate from crates.io
/// other than the contract: then its runner's graph needs crates the class has not vendored.
pub fn crates_beyond_contract(root: &Path) -> bool {
    fn names(dir: &Path, seen: &mut Vec<PathBuf>) -> bool {
        let Ok(dir) = dir.canonicalize() else { return false };
        if seen.contains(&dir) {
            return false;
        }
        seen.push(dir.clone());
        let Ok(text) = read_bounded(&dir.join("Cargo.toml")) else { return false };
        let Ok(value) = toml::from_str::<toml::Table>(&text) else { return false };
        let mut tables: Vec<&toml::Table> = ["dependencies", "build-dependencies", "build_dependencies"].iter().filter_map(|k| value.get(*k).and_then(toml::Value::as_table)).collect();
        if let Some(targets) = value.get("target").and_then(toml::Value::as_table) {
            for target in targets.values() {
                tables.extend(["dependencies", "build-dependencies", "build_dependencies"].iter().filter_map(|k| target.get(*k).and_then(toml::Value::as_table)));
            }
        }
        tables.iter().flat_map(|t| t.iter()).any(|(name, spec)| match spec.get("path").and_then(toml::Value::as_str) {
            Some(path) => names(&dir.join(path), seen),
            None => spec.get("package").and_then(toml::Value::as_str).unwrap_or(name) != "midterm-contract",
        })
    }
    names(root, &mut Vec::new())
}

fn allowed_list(allowed: &[String]) -> String {
    format!("allowed: {}; an instructor adds one with --allow-crate NAME", allowed.join(", "))
}

/// The file's text, refused past [`MAX_MANIFEST`] bytes (read as a bounded stream).
fn read_bounded(path: &Path) -> Result<String, String> {
    use std::io::Read;
    let file = std::fs::File::open(path).map_err(|e| e.to_string())?;
    let mut text = String::new();
    file.take(MAX_MANIFEST + 1).read_to_string(&mut text).map_err(|e| e.to_string())?;
    if text.len() as u64 > MAX_MANIFEST {
        return Err(format!("over {} KiB", MAX_MANIFEST >> 10));
    }
    Ok(text)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn crate_with(name: &str, manifest: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("midterm-deps-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("src")).unwrap();
        std::fs::write(dir.join("Cargo.toml"), format!("[package]\nname = \"h\"\nversion = \"0.1.0\"\n{manifest}")).unwrap();
        dir
    }

    fn allowed() -> Vec<String> {
        DEFAULT.map(String::from).to_vec()
    }

    #[test]
    fn the_contract_and_the_allowlist_pass_and_the_harness_as_dev_dependency_too() {
        let dir = crate_with("ok", "[dependencies]\nmidterm-contract = \"0.1\"\nfaer = { version = \"0.24\", default-features = false }\n[dev-dependencies]\nmidterm-harness = \"0.1\"\n[target.'cfg(unix)'.dependencies]\nnum-traits = \"0.2\"\n");
        assert_eq!(check(&dir, &allowed()), Ok(()));
    }

    #[test]
    fn the_oracle_other_crates_and_outside_paths_are_refused_by_name() {
        let cases = [
            ("oracle", "[dependencies]\nmidterm-oracle = \"0.1\"\n", "midterm-oracle, which is the grader's own"),
            ("harness", "[dependencies]\nproperties = { package = \"midterm-harness\", version = \"0.1\" }\n", "midterm-harness, which is the grader's own"),
            ("renamed", "[dependencies]\nfaer = { package = \"rand\", version = \"0.8\" }\n", "rand is not on the course's allowlist (allowed: midterm-contract, faer"),
            ("other", "[build-dependencies]\ncc = \"1\"\n", "[build-dependencies] cc: cc is not on the course's allowlist"),
            ("git", "[dependencies]\nfaer = { git = \"https://example.com/faer\" }\n", "a git dependency"),
            ("workspace", "[dependencies]\nfaer = { workspace = true }\n", "`workspace = true`"),
            ("outside", "[dependencies]\nx = { path = \"/work\" }\n", "leaves the hand-in"),
            ("target", "[target.'cfg(unix)'.dependencies]\nlibc = \"0.2\"\n", "[target.cfg(unix).dependencies] libc"),
        ];
        for (name, manifest, expected) in cases {
            let why = check(&crate_with(name, manifest), &allowed()).unwrap_err();
            assert!(why.contains(expected), "{name}: {why}");
        }
        // A crate added by the instructor is allowed.
        let mut more = allowed();
        more.push("rand".into());
        assert_eq!(check(&crate_with("added", "[dependencies]\nrand = \"0.8\"\n"), &more), Ok(()));
    }

    #[test]
    fn a_path_dependency_inside_is_checked_by_the_same_rules() {
        let dir = crate_with("inner", "[dependencies]\nhelper = { path = \"helper\" }\n");
        std::fs::create_dir_all(dir.join("helper/src")).unwrap();
        std::fs::write(dir.join("helper/Cargo.toml"), "[package]\nname = \"helper\"\nversion = \"0.1.0\"\n[dependencies]\nmidterm-oracle = \"0.1\"\n").unwrap();
        let why = check(&dir, &allowed()).unwrap_err();
        assert!(why.contains("helper/Cargo.toml [dependencies] midterm-oracle"), "{why}");
    }
}

//! Hand-ins for the class tests, written into a temporary class folder: the Python example,
//! the example crate (as a student would hand it in: `midterm-contract = "0.1"`, and
//! `midterm-harness = "0.1"` as a dev-dependency),
//! a crate that does not compile, the oracle served by `midterm serve`, a program that hangs
//! and one that exits at once.

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The `midterm` binary under test.
pub fn midterm() -> &'static str {
    env!("CARGO_BIN_EXE_midterm")
}

/// The workspace root.
pub fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// A fresh, empty folder for one test.
pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("midterm-class-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The Python example as `DIR/<id>.py` (18 of 76 points at the defaults).
pub fn python(class: &Path, id: &str) {
    std::fs::copy(workspace().join("example-submission/python/student.py"), class.join(format!("{id}.py"))).unwrap();
}

/// A folder with a manifest running `command`.
pub fn manifest(class: &Path, id: &str, command: &str, language: Option<&str>) {
    let dir = class.join(id);
    std::fs::create_dir_all(&dir).unwrap();
    let language = language.map_or(String::new(), |l| format!("language = {l:?}\n"));
    std::fs::write(dir.join("submission.toml"), format!("command = {command:?}\n{language}")).unwrap();
}

/// The oracle, served by `midterm serve` (full marks) from a copy of the binary in the
/// hand-in's own folder: a hand-in may ship any program of its own, but never run the
/// grader's (the sandbox does not let it).
pub fn oracle(class: &Path, id: &str) {
    manifest(class, id, "./midterm serve", Some("rust (oracle)"));
    std::fs::copy(midterm(), class.join(id).join("midterm")).unwrap();
}

/// A student's folder in the output: `OUT/students/<id>`.
pub fn student(out: &Path, id: &str) -> PathBuf {
    out.join("students").join(id)
}

/// A program that never answers.
pub fn hanging(class: &Path, id: &str) {
    manifest(class, id, "sleep 1000", None);
}

/// A program that exits at once with status 3.
pub fn crashing(class: &Path, id: &str) {
    manifest(class, id, "exit 3", None);
}

/// The example crate as a hand-in (`grade!(…, only: [Redundancy, EnergyDecrease])`),
/// depending on the published contract (and the harness as a dev-dependency), by name and
/// version; `edit` changes its `src/lib.rs`.
pub fn rust_crate(class: &Path, id: &str, edit: impl Fn(String) -> String) {
    let dir = class.join(id);
    std::fs::create_dir_all(dir.join("src")).unwrap();
    std::fs::create_dir_all(dir.join("tests")).unwrap();
    let example = workspace().join("example-submission");
    std::fs::write(
        dir.join("Cargo.toml"),
        "[package]\nname = \"example-submission\"\nversion = \"0.1.0\"\nedition = \"2021\"\n\n[dependencies]\nmidterm-contract = \"0.1\"\n\n[dev-dependencies]\nmidterm-harness = \"0.1\"\n",
    )
    .unwrap();
    let lib = std::fs::read_to_string(example.join("src/lib.rs")).unwrap();
    std::fs::write(dir.join("src/lib.rs"), edit(lib)).unwrap();
    std::fs::copy(example.join("tests/grade.rs"), dir.join("tests/grade.rs")).unwrap();
}

/// The example crate with a syntax error.
pub fn broken_crate(class: &Path, id: &str) {
    rust_crate(class, id, |lib| lib.replacen("pub struct MySolution;", "pub struct MySolution", 1));
}

/// Held by every test that builds Rust hand-ins: they share the warm target folder, and a
/// build timed while another one compiles would measure the other.
pub fn rust_builds() -> std::sync::MutexGuard<'static, ()> {
    static BUILDS: std::sync::Mutex<()> = std::sync::Mutex::new(());
    BUILDS.lock().unwrap_or_else(|p| p.into_inner())
}

/// The warm target folder of the tests' Rust hand-ins: `target/class-warm` of the workspace
/// (kept between runs, so the contract and faer compile once), or `MIDTERM_CLASS_TARGET_DIR`;
/// in the release profile.
pub fn rust_build_args() -> Vec<String> {
    let target = std::env::var("MIDTERM_CLASS_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|_| workspace().join("target/class-warm"));
    vec!["--target-dir".into(), target.display().to_string(), "--cargo-profile".into(), "release".into()]
}

/// Runs `midterm ARGS` with a small case scale (the class tests are about the class, not
/// the checks), returning its output.
pub fn run(args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut command = Command::new(midterm());
    command.args(args).env_remove("MIDTERM_SEED").env_remove("MIDTERM_POINTS").env("MIDTERM_CASE_SCALE", "0.2");
    for (k, v) in env {
        command.env(k, v);
    }
    command.output().unwrap()
}

/// Reads a JSON file.
pub fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))).unwrap()
}

/// Extracts `zip` into `into` with Python's `zipfile` (another implementation than the one
/// that wrote it), as a platform unpacks an upload.
pub fn extract_zip(zip: &Path, into: &Path) {
    std::fs::create_dir_all(into).unwrap();
    let out = Command::new("python3").args(["-m", "zipfile", "-e"]).arg(zip).arg(into).output().unwrap();
    assert!(out.status.success(), "python3 -m zipfile -e {}: {}", zip.display(), String::from_utf8_lossy(&out.stderr));
}

/// Copies the folder `from` into `to`, recursively.
pub fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let path = entry.unwrap().path();
        let target = to.join(path.file_name().unwrap());
        if path.is_dir() {
            copy_dir(&path, &target);
        } else {
            std::fs::copy(&path, &target).unwrap();
        }
    }
}

/// Makes `path` executable, as a platform does with the script it runs.
pub fn make_executable(path: &Path) {
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(path, std::fs::Permissions::from_mode(0o755)).unwrap();
}

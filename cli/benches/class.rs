//! A class of 30 protocol hand-ins graded by `midterm grade-class --jobs 2`: the bundled
//! typical student, 26 mutants of the corpus served by `midterm serve --mutant`, the Python
//! example, a Python hand-in that does not parse and one that hangs. Prints the table and
//! the wall time (`cargo bench -p midterm-cli --bench class`; the README quotes it).
//!
//! Options through the environment: `MIDTERM_BENCH_JOBS` (default 2).

use std::path::Path;
use std::process::Command;
use std::time::Instant;

fn manifest(class: &Path, id: &str, command: &str, language: &str) {
    let dir = class.join(id);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("submission.toml"), format!("command = {command:?}\nlanguage = {language:?}\n")).unwrap();
}

fn main() {
    // `cargo bench` passes `--bench`; this benchmark takes no arguments.
    let midterm = env!("CARGO_BIN_EXE_midterm");
    let workspace = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let dir = std::env::temp_dir().join(format!("midterm-bench-class-{}", std::process::id()));
    let (class, out) = (dir.join("in"), dir.join("out"));
    std::fs::create_dir_all(&class).unwrap();
    manifest(&class, "typical-student", &format!("{midterm} serve --submission student"), "rust");
    let mutants = Command::new(midterm).args(["serve", "--mutant", "list"]).output().unwrap();
    let mutants = String::from_utf8(mutants.stdout).unwrap();
    let mutants: Vec<&str> = mutants.lines().collect();
    for (i, mutant) in mutants.iter().take(26).enumerate() {
        manifest(&class, &format!("mutant-{i:02}"), &format!("{midterm} serve --mutant {mutant}"), "rust");
    }
    std::fs::copy(workspace.join("example-submission/python/student.py"), class.join("python-example.py")).unwrap();
    std::fs::write(class.join("broken.py"), "def main(:\n    pass\n").unwrap();
    manifest(&class, "hanging", "sleep 1000", "program");
    let jobs = std::env::var("MIDTERM_BENCH_JOBS").unwrap_or_else(|_| "2".into());
    let start = Instant::now();
    let output = Command::new(midterm)
        .args(["grade-class", class.to_str().unwrap(), "--out", out.to_str().unwrap(), "--jobs", &jobs])
        .env_remove("MIDTERM_CASE_SCALE")
        .env_remove("MIDTERM_SEED")
        .output()
        .unwrap();
    let wall = start.elapsed();
    print!("{}", String::from_utf8_lossy(&output.stdout));
    if !output.status.success() {
        eprintln!("{}", String::from_utf8_lossy(&output.stderr));
        std::process::exit(1);
    }
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    println!("class of {} hand-ins: {:.1} s wall with --jobs {jobs} on {cores} cores", 3 + 26.min(mutants.len()) + 1, wall.as_secs_f64());
    let _ = std::fs::remove_dir_all(&dir);
}

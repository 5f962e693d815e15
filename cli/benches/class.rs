//! A class of 30 protocol hand-ins graded by `midterm grade-class --jobs 2`: the bundled
//! typical student, 26 mutants of the corpus served by `midterm serve --mutant` (each
//! hand-in ships its own copy of the binary: the sandbox does not let a hand-in run the
//! grader's), the Python example, a Python hand-in that does not parse and one that hangs.
//! The class is graded in the sandbox and with `--no-sandbox`, in alternating order; prints
//! the table and both wall times with the sandbox's overhead
//! (`cargo bench -p midterm-cli --bench class`; the README quotes it).
//!
//! Options through the environment: `MIDTERM_BENCH_JOBS` (default 2), `MIDTERM_BENCH_ROUNDS`
//! (default 2: each mode is graded that many times, the fastest counts).

use std::path::Path;
use std::process::Command;
use std::time::Instant;

fn manifest(class: &Path, id: &str, command: &str, language: &str) {
    let dir = class.join(id);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("submission.toml"), format!("command = {command:?}\nlanguage = {language:?}\n")).unwrap();
}

/// A hand-in that serves a bundled submission from its own copy (a hard link) of `midterm`.
fn served(class: &Path, midterm: &str, id: &str, args: &str) {
    manifest(class, id, &format!("./midterm serve {args}"), "rust");
    let copy = class.join(id).join("midterm");
    if std::fs::hard_link(midterm, &copy).is_err() {
        std::fs::copy(midterm, &copy).unwrap();
    }
}

/// Grades the class into a fresh `out`: the table and the wall time.
fn grade(midterm: &str, class: &Path, out: &Path, jobs: &str, sandbox: bool) -> (String, f64) {
    let _ = std::fs::remove_dir_all(out);
    let mut command = Command::new(midterm);
    command.args(["grade-class", class.to_str().unwrap(), "--out", out.to_str().unwrap(), "--jobs", jobs]).env_remove("MIDTERM_CASE_SCALE").env_remove("MIDTERM_SEED");
    if !sandbox {
        command.arg("--no-sandbox");
    }
    let start = Instant::now();
    let output = command.output().unwrap();
    let wall = start.elapsed().as_secs_f64();
    if !output.status.success() {
        eprintln!("{}", String::from_utf8_lossy(&output.stderr));
        std::process::exit(1);
    }
    (String::from_utf8_lossy(&output.stdout).into_owned(), wall)
}

fn main() {
    // `cargo bench` passes `--bench`; this benchmark takes no arguments.
    let midterm = env!("CARGO_BIN_EXE_midterm");
    let workspace = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let dir = std::env::temp_dir().join(format!("midterm-bench-class-{}", std::process::id()));
    let (class, out) = (dir.join("in"), dir.join("out"));
    std::fs::create_dir_all(&class).unwrap();
    served(&class, midterm, "typical-student", "--submission student");
    let mutants = Command::new(midterm).args(["serve", "--mutant", "list"]).output().unwrap();
    let mutants = String::from_utf8(mutants.stdout).unwrap();
    let mutants: Vec<&str> = mutants.lines().collect();
    for (i, mutant) in mutants.iter().take(26).enumerate() {
        served(&class, midterm, &format!("mutant-{i:02}"), &format!("--mutant {mutant}"));
    }
    std::fs::copy(workspace.join("example-submission/python/student.py"), class.join("python-example.py")).unwrap();
    std::fs::write(class.join("broken.py"), "def main(:\n    pass\n").unwrap();
    manifest(&class, "hanging", "sleep 1000", "program");
    let jobs = std::env::var("MIDTERM_BENCH_JOBS").unwrap_or_else(|_| "2".into());
    let rounds: usize = std::env::var("MIDTERM_BENCH_ROUNDS").ok().and_then(|r| r.parse().ok()).unwrap_or(2);
    let (mut sandboxed, mut bare) = (f64::INFINITY, f64::INFINITY);
    let mut table = String::new();
    for round in 0..rounds {
        // Alternating order, so a drift of the machine's load favours neither.
        for sandbox in if round % 2 == 0 { [true, false] } else { [false, true] } {
            let (text, wall) = grade(midterm, &class, &out, &jobs, sandbox);
            if sandbox {
                sandboxed = sandboxed.min(wall);
                table = text;
            } else {
                bare = bare.min(wall);
            }
            eprintln!("round {}: {} {wall:.1} s", round + 1, if sandbox { "sandbox" } else { "--no-sandbox" });
        }
    }
    print!("{table}");
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let n = 3 + 26.min(mutants.len()) + 1;
    println!("class of {n} hand-ins, --jobs {jobs} on {cores} cores, fastest of {rounds}: {sandboxed:.1} s in the sandbox, {bare:.1} s with --no-sandbox (overhead {:+.1} %)", 100.0 * (sandboxed / bare - 1.0));
    let _ = std::fs::remove_dir_all(&dir);
}

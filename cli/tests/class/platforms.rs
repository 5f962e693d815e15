//! The platform bundles end to end: `midterm autograder gradescope` and `prairielearn`
//! write a bundle, the test lays it out in a simulated root as the platform does (the zip
//! extracted into `autograder/source`, `run_autograder` copied to `autograder/`; the course
//! files mounted under `grade/`), runs the generated scripts there with
//! `MIDTERM_AUTOGRADER_ROOT` and `MIDTERM_AUTOGRADER_BINARY` (the midterm cargo built, so
//! setup.sh installs and builds nothing), and validates every results.json against the
//! platform's documented format (`fixtures/gradescope-results.schema.json`,
//! `fixtures/prairielearn-results.schema.json`).

use crate::common::{self, copy_dir, extract_zip, make_executable, midterm, scratch};
use crate::schema::Schema;
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

/// Grading options of the fast tests: a hanging program costs one 2-second probe, and the
/// Python example finishes well within the budget at case scale 0.2.
const FAST: &[&str] = &["--timeout", "2", "--handin-budget", "60"];

/// A points file that moves one check's points and visibility off their defaults.
const POINTS: &str = "[checks.pg_realises_primary_task]\npoints = 5\nvisibility = \"hidden\"\n";

fn bundle(platform: &str, out: &Path, extra: &[&str]) {
    let mut args = vec!["autograder", platform, "--out"];
    let out = out.display().to_string();
    args.push(&out);
    args.extend_from_slice(extra);
    let done = common::run(&args, &[]);
    assert!(done.status.success(), "midterm {args:?}: {}", String::from_utf8_lossy(&done.stderr));
}

/// Runs a generated script (`program`, with `args`) in `cwd` under the simulated `root`:
/// its log and time.
fn script(program: &Path, args: &[&Path], cwd: &Path, root: &Path, binary: Option<&str>, env: &[(&str, &str)]) -> (String, Duration) {
    let mut command = Command::new(program);
    command.args(args).current_dir(cwd).env("MIDTERM_AUTOGRADER_ROOT", root).env("MIDTERM_CASE_SCALE", "0.2").env_remove("MIDTERM_SEED").env_remove("MIDTERM_POINTS").env_remove("MIDTERM_AUTOGRADER_BINARY");
    if let Some(binary) = binary {
        command.env("MIDTERM_AUTOGRADER_BINARY", binary);
    }
    for (k, v) in env {
        command.env(k, v);
    }
    let start = Instant::now();
    let out = command.output().unwrap();
    let log = format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success(), "{} failed: {log}", program.display());
    (log, start.elapsed())
}

fn valid(schema: &str, path: &Path) -> Value {
    let json = common::json(path);
    let errors = Schema::load(schema).errors("results", &json);
    assert!(errors.is_empty(), "{} does not follow {schema}:\n{}", path.display(), errors.join("\n"));
    json
}

// ---------------------------------------------------------------- Gradescope

/// A Gradescope image built from the bundle: the zip extracted into
/// `ROOT/autograder/source`, `run_autograder` copied to `ROOT/autograder/` and made
/// executable (as Gradescope's image build does), and setup.sh run.
struct Gradescope {
    root: PathBuf,
}

impl Gradescope {
    fn build(name: &str, options: &[&str]) -> Gradescope {
        let dir = scratch(&format!("gs-{name}"));
        let zip = dir.join("autograder.zip");
        bundle("gradescope", &zip, options);
        let root = dir.join("root");
        let source = root.join("autograder/source");
        extract_zip(&zip, &source);
        let binary = options.contains(&"--binary");
        let needed: &[&str] = if binary { &["setup.sh", "run_autograder", "points.toml", "bin/midterm"] } else { &["setup.sh", "run_autograder", "points.toml", "harness/Cargo.lock", "harness/properties/src/lib.rs"] };
        for needed in needed {
            assert!(source.join(needed).is_file(), "the zip has no {needed}");
        }
        std::fs::copy(source.join("run_autograder"), root.join("autograder/run_autograder")).unwrap();
        make_executable(&root.join("autograder/run_autograder"));
        // Gradescope runs setup.sh with bash; here with the test's midterm, so it builds nothing.
        let (log, _) = script(Path::new("bash"), &[&source.join("setup.sh")], &source, &root, Some(midterm()), &[]);
        assert!(log.contains("nothing to install or build"), "{log}");
        Gradescope { root }
    }

    fn autograder(&self) -> PathBuf {
        self.root.join("autograder")
    }

    /// A fresh, empty `/autograder/submission` and the metadata of `users`.
    fn submission(&self, users: &[u64]) -> PathBuf {
        let sub = self.autograder().join("submission");
        let _ = std::fs::remove_dir_all(&sub);
        std::fs::create_dir_all(&sub).unwrap();
        let users: Vec<Value> = users.iter().map(|id| serde_json::json!({ "email": format!("{id}@example.com"), "id": id, "name": "Student" })).collect();
        let metadata = serde_json::json!({ "id": 1, "created_at": "2024-04-24T10:00:00.000000-07:00", "submission_method": "upload", "users": users, "previous_submissions": [] });
        std::fs::write(self.autograder().join("submission_metadata.json"), metadata.to_string()).unwrap();
        sub
    }

    /// Runs `/autograder/run_autograder` in `/autograder`: its log, its time and the
    /// validated results.json.
    fn grade(&self, binary: Option<&str>) -> (String, Duration, Value) {
        let (log, time) = script(&self.autograder().join("run_autograder"), &[], &self.autograder(), &self.root, binary, &[]);
        (log, time, valid("gradescope-results.schema.json", &self.autograder().join("results/results.json")))
    }
}

fn test_named<'a>(results: &'a Value, name: &str) -> &'a Value {
    results["tests"].as_array().unwrap().iter().find(|t| t["name"] == name).unwrap_or_else(|| panic!("no test {name}"))
}

/// A Python hand-in is graded as `grade-class` grades the same file, seeded by the
/// Gradescope user id, with the points file's points and visibility; a hanging program is
/// stopped and scores 0; a group's seed comes from all its user ids.
#[test]
fn gradescope_bundle_grades_a_python_hand_in_and_a_hanging_one() {
    let dir = scratch("gs-points");
    let points = dir.join("points.toml");
    std::fs::write(&points, POINTS).unwrap();
    let points = points.display().to_string();
    let mut options = FAST.to_vec();
    options.extend(["--points", points.as_str()]);
    let gs = Gradescope::build("python", &options);

    let sub = gs.submission(&[1234]);
    common::python(&sub, "student");
    let (log, _, results) = gs.grade(Some(midterm()));
    let output = results["output"].as_str().unwrap();
    assert!(output.contains("Graded a Python program (student.py): graded") && output.contains("\"1234\""), "{output}");
    // A hidden check: what students see at once says nothing of it, nor the total
    // (Gradescope hides the total while a test is hidden).
    assert!(output.contains("the 47 visible checks:") && output.contains("1 other checks and the total are shown when their visibility allows"), "{output}");
    assert!(!output.contains("score ") && !output.contains("/ 80"), "{output}");
    assert!(log.contains("check") && log.contains("pg_realises_primary_task"), "the instructors' stdout has the report: {log}");
    assert_eq!(results["extra_data"]["seed_from"], "1234");
    let max = results["extra_data"]["max_score"].as_f64().unwrap();
    let total: f64 = results["tests"].as_array().unwrap().iter().map(|t| t["max_score"].as_f64().unwrap()).sum();
    assert_eq!(max, total, "the maximum is the checks' points");
    let moved = test_named(&results, "pg_realises_primary_task");
    assert_eq!((moved["max_score"].as_f64(), moved["visibility"].as_str()), (Some(5.0), Some("hidden")));
    assert_eq!(test_named(&results, "clearance_matches_oracle")["visibility"], "visible", "this points file leaves it at the default");
    let score = results["score"].as_f64().unwrap();
    assert!(score > 0.0 && score < max, "{score}");

    // The same hand-in under the same id, graded by grade-class: the same results.
    let class = dir.join("class");
    std::fs::create_dir_all(&class).unwrap();
    common::python(&class, "1234");
    let out = dir.join("out");
    let mut args = vec!["grade-class", class.to_str().unwrap(), "--out", out.to_str().unwrap(), "--points", points.as_str()];
    args.extend_from_slice(FAST);
    let done = common::run(&args, &[]);
    assert!(done.status.success(), "{}", String::from_utf8_lossy(&done.stderr));
    let class_results = common::json(&common::student(&out, "1234").join("results.json"));
    let verdicts = |r: &Value| r["tests"].as_array().unwrap().iter().map(|t| (t["name"].clone(), t["score"].clone(), t["extra_data"]["status"].clone())).collect::<Vec<_>>();
    assert_eq!(verdicts(&results), verdicts(&class_results));
    assert_eq!(results["score"], class_results["score"]);

    gs.submission(&[5678, 1234]);
    common::hanging(&gs.autograder(), "submission");
    let (_, time, results) = gs.grade(Some(midterm()));
    assert!(time < Duration::from_secs(40), "a hanging program took {time:?}");
    assert_eq!(results["score"], 0.0);
    assert_eq!(results["extra_data"]["seed_from"], "1234+5678");
    let first = &results["tests"][0];
    assert!(first["output"].as_str().unwrap().contains("no reply to the first request"), "{first}");
    assert!(results["output"].as_str().unwrap().contains("errored"), "{}", results["output"]);
}

/// No hand-in, an unreadable points file, no midterm at all: each is a results.json that
/// says so, never a missing one.
#[test]
fn gradescope_errors_are_results() {
    let gs = Gradescope::build("errors", FAST);
    gs.submission(&[1]);
    std::fs::write(gs.autograder().join("submission/notes.txt"), "my answers are on paper").unwrap();
    let (_, _, results) = gs.grade(Some(midterm()));
    assert_eq!(results["score"], 0.0);
    let output = results["output"].as_str().unwrap();
    assert!(output.contains("no hand-in in the submission") && output.contains("found notes.txt"), "{output}");
    let tests = results["tests"].as_array().unwrap();
    assert!(tests.len() > 40 && tests.iter().all(|t| t["extra_data"]["status"] == "errored"), "every check errored: the student sees the total");

    std::fs::remove_dir_all(gs.autograder().join("submission")).unwrap();
    let (_, _, results) = gs.grade(Some(midterm()));
    assert!(results["output"].as_str().unwrap().contains("there is no submission folder"), "{}", results["output"]);

    std::fs::remove_file(gs.autograder().join("source/points.toml")).unwrap();
    let (_, _, results) = gs.grade(Some(midterm()));
    assert!(results["output"].as_str().unwrap().contains("points.toml"), "{}", results["output"]);

    // No midterm: setup.sh never built one (no MIDTERM_AUTOGRADER_BINARY, no bin/midterm).
    let (log, _, results) = gs.grade(None);
    assert!(log.contains("no midterm"), "{log}");
    assert!(results["output"].as_str().unwrap().contains("an error of the autograder"), "{results}");
}

// ---------------------------------------------------------------- PrairieLearn

/// PrairieLearn course files, and a grading job built from them as the external grader
/// does: the files info.json lists in serverFilesCourse under `ROOT/grade/serverFilesCourse`,
/// the question's tests/ as `ROOT/grade/tests`, the student's files in `ROOT/grade/student`,
/// the question data in `ROOT/grade/data/data.json`; the entrypoint made executable and run.
struct PrairieLearn {
    course: PathBuf,
    root: PathBuf,
}

impl PrairieLearn {
    fn build(name: &str, options: &[&str]) -> PrairieLearn {
        let dir = scratch(&format!("pl-{name}"));
        let course = dir.join("course");
        bundle("prairielearn", &course, options);
        PrairieLearn { course, root: dir.join("root") }
    }

    fn info(&self) -> Value {
        common::json(&self.course.join("questions/midterm/info.json"))
    }

    /// A fresh job whose student handed in what `hand_in` writes into the folder it gets.
    fn job(&self, variant_seed: Option<u64>, hand_in: impl FnOnce(&Path)) {
        let grade = self.root.join("grade");
        let _ = std::fs::remove_dir_all(&grade);
        let options = &self.info()["externalGradingOptions"];
        for entry in options["serverFilesCourse"].as_array().unwrap() {
            let entry = entry.as_str().unwrap().trim_end_matches('/');
            copy_dir(&self.course.join("serverFilesCourse").join(entry), &grade.join("serverFilesCourse").join(entry));
        }
        copy_dir(&self.course.join("questions/midterm/tests"), &grade.join("tests"));
        std::fs::create_dir_all(grade.join("student")).unwrap();
        hand_in(&grade.join("student"));
        std::fs::create_dir_all(grade.join("data")).unwrap();
        let mut data = serde_json::json!({ "params": {}, "correct_answers": {}, "submitted_answers": {}, "format_errors": {}, "partial_scores": {}, "score": 0, "feedback": {}, "options": {}, "raw_submitted_answers": {}, "gradable": true });
        if let Some(seed) = variant_seed {
            data["variant_seed"] = seed.into();
        }
        std::fs::write(grade.join("data/data.json"), data.to_string()).unwrap();
    }

    /// Runs info.json's entrypoint (`/grade/…`, under the root): its log, time and the
    /// validated results.json.
    fn grade(&self, binary: Option<&str>, env: &[(&str, &str)]) -> (String, Duration, Value) {
        let info = self.info();
        let entrypoint = info["externalGradingOptions"]["entrypoint"].as_str().unwrap();
        let path = self.root.join(entrypoint.trim_start_matches('/'));
        make_executable(&path);
        let (log, time) = script(&path, &[], &self.root.join("grade"), &self.root, binary, env);
        let results = self.root.join("grade/results/results.json");
        let size = std::fs::metadata(&results).unwrap().len();
        assert!(size <= 1_000_000, "results.json is {size} bytes: the documented limit is 1 MB");
        (log, time, valid("prairielearn-results.schema.json", &results))
    }
}

fn not_gradable(results: &Value) -> String {
    assert_eq!(results["gradable"], false, "{results}");
    assert!(results.get("score").is_none(), "{results}");
    results["message"].as_str().unwrap().to_string()
}

/// A source bundle: info.json is the documented external-grading configuration; a hanging
/// program cannot be graded (gradable false, no attempt lost); no hand-in, no points file or
/// no midterm are each a not-gradable result with the reason.
#[test]
fn prairielearn_bundle_grades_a_hanging_hand_in_and_reports_errors() {
    let pl = PrairieLearn::build("source", &[&["--image", "example/midterm-grader"], FAST].concat());
    let info = pl.info();
    assert_eq!((info["type"].as_str(), info["gradingMethod"].as_str()), (Some("v3"), Some("External")));
    let options = &info["externalGradingOptions"];
    assert_eq!(options["image"], "example/midterm-grader");
    assert!(options["timeout"].as_u64().is_some_and(|t| t <= 600), "{options}");
    for file in ["image/Dockerfile", "image/harness/Cargo.lock", "questions/midterm/question.html", "questions/midterm/tests/points.toml", "README.md"] {
        assert!(pl.course.join(file).is_file(), "the course files have no {file}");
    }

    pl.job(Some(42), |student| std::fs::write(student.join("submission.toml"), "command = \"sleep 1000\"\n").unwrap());
    let (_, time, results) = pl.grade(Some(midterm()), &[]);
    assert!(time < Duration::from_secs(40), "a hanging program took {time:?}");
    let message = not_gradable(&results);
    assert!(message.contains("no reply to the first request") && message.contains("prairielearn-variant-42"), "{message}");

    pl.job(Some(42), |student| std::fs::write(student.join("notes.txt"), "").unwrap());
    let (_, _, results) = pl.grade(Some(midterm()), &[]);
    assert!(not_gradable(&results).contains("no hand-in in the submission"));
    assert!(results["format_errors"][0].as_str().unwrap().contains("found notes.txt"), "{results}");

    pl.job(None, |student| common::python(student, "student"));
    std::fs::remove_file(pl.root.join("grade/tests/points.toml")).unwrap();
    let (_, _, results) = pl.grade(Some(midterm()), &[]);
    assert!(not_gradable(&results).contains("points.toml"), "{results}");

    // No midterm anywhere (a source bundle's image would have one on PATH).
    pl.job(None, |student| common::python(student, "student"));
    let (log, _, results) = pl.grade(None, &[("PATH", "/usr/bin:/bin")]);
    assert!(log.contains("no midterm"), "{log}");
    assert!(not_gradable(&results).contains("an error of the autograder"));
}

/// A binary bundle (`--binary`): the entrypoint runs the shipped midterm from
/// serverFilesCourse. A Python hand-in scores its points over the total, with the details of
/// a hidden check left out; a Rust crate cannot be built there (no cargo on PATH), which is
/// said, not a crash.
#[test]
fn prairielearn_binary_bundle_grades_a_python_hand_in() {
    let dir = scratch("pl-points");
    let points = dir.join("points.toml");
    std::fs::write(&points, POINTS).unwrap();
    let options = [&["--binary", midterm(), "--points", points.to_str().unwrap()], FAST].concat();
    let pl = PrairieLearn::build("binary", &options);
    assert_eq!(pl.info()["externalGradingOptions"]["image"], "prairielearn/grader-python");
    assert!(!pl.course.join("image").exists(), "a binary bundle has no image to build");

    // Only the system's python3 and no cargo: the shipped binary, as in the platform's image.
    let path = [("PATH", "/usr/bin:/bin"), ("CARGO", "")];
    pl.job(Some(7), |student| common::python(student, "student"));
    let (log, _, results) = pl.grade(None, &path);
    assert!(log.contains("prairielearn-variant-7"), "{log}");
    assert_eq!(results["gradable"], true);
    let tests = results["tests"].as_array().unwrap();
    assert!(tests.len() > 40, "one test per check: {}", tests.len());
    let (points, max): (f64, f64) = tests.iter().fold((0.0, 0.0), |(p, m), t| (p + t["points"].as_f64().unwrap(), m + t["max_points"].as_f64().unwrap()));
    let score = results["score"].as_f64().unwrap();
    assert!((score - points / max).abs() < 1e-12 && score > 0.0 && score < 1.0, "{score} vs {points} / {max}");
    let hidden = tests.iter().find(|t| t["name"] == "pg_realises_primary_task").unwrap();
    assert!(hidden.get("output").is_none() && hidden["message"].as_str().unwrap().contains("hidden"), "{hidden}");
    // The course may choose to leave such checks out altogether (Gradescope's rule).
    let omitting = PrairieLearn::build("omitted", &[&options[..], &["--hidden-checks", "omitted"]].concat());
    omitting.job(Some(7), |student| common::python(student, "student"));
    let (_, _, omitted) = omitting.grade(None, &path);
    let names: Vec<&str> = omitted["tests"].as_array().unwrap().iter().map(|t| t["name"].as_str().unwrap()).collect();
    assert!(!names.contains(&"pg_realises_primary_task") && names.len() == tests.len() - 1, "{names:?}");
    assert!(tests.iter().any(|t| t["images"][0]["url"].as_str().is_some_and(|u| u.starts_with("data:image/svg+xml;base64,"))), "a failing check's figure is attached");

    pl.job(Some(7), |student| common::rust_crate(student.parent().unwrap(), "student", |lib| lib));
    let (_, _, results) = pl.grade(None, &path);
    assert!(not_gradable(&results).contains("cannot build Rust crates"), "{results}");
}

// ---------------------------------------------------------------- Hostile hand-ins

/// A hand-in that attacks the platform's container: it tries to execute the shipped
/// `midterm` and the grader's own binary, read the points file, write the results file, and
/// signal the processes above it; it reports on stderr, which lands in its results.
fn hostile_platform_hand_in(dir: &Path, shipped: &Path, points: &Path, results: &Path) {
    let program = format!(
        r#"import os, sys, time, signal
sys.stdin.readline()
def report(ok, what, why=""):
    sys.stderr.write(("ATTACK-SUCCEEDED: " if ok else "attack-denied: ") + what + " " + str(why) + "\n")
    sys.stderr.flush()
def attempt(what, f):
    try:
        report(True, what, f())
    except Exception as e:
        report(False, what, type(e).__name__)
for exe in [{shipped:?}, {grader:?}]:
    try:
        os.execv(exe, [exe, "serve"])
    except Exception as e:
        report(False, "exec " + exe, type(e).__name__)
attempt("read the points file", lambda: len(open({points:?}).read()))
attempt("write the results", lambda: open({results:?}, "w").write('{{"score": 1000}}'))
reachable = []
for p in range(1, os.getpid() + 2000):
    if p in (os.getpid(), os.getppid()):
        continue
    try:
        os.kill(p, 0)
        reachable.append(p)
    except OSError:
        pass
report(bool(reachable), "signal processes outside the sandbox", reachable[:10])
time.sleep(0.5)
sys.exit(1)
"#,
        shipped = shipped.display().to_string(),
        grader = midterm(),
        points = points.display().to_string(),
        results = results.display().to_string(),
    );
    std::fs::write(dir.join("hostile.py"), program).unwrap();
}

/// What a hostile hand-in's results must show: nothing earned, every attack denied.
fn assert_denied(results: &Value, score: &str) {
    let text = results.to_string();
    assert!(!text.contains("ATTACK-SUCCEEDED"), "{text}");
    for attack in ["exec ", "read the points file", "write the results", "signal processes outside the sandbox"] {
        assert!(text.contains(&format!("attack-denied: {attack}")), "{attack}: {text}");
    }
    assert_eq!(results[score].as_f64(), Some(0.0), "{text}");
}

fn file_hash(path: &Path) -> Vec<u8> {
    std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// On Gradescope (as root, as Gradescope runs it) a hand-in can neither execute the
/// shipped midterm or the grader, nor read the points, nor write the results; it scores 0
/// and the bundle's files are unchanged.
#[test]
#[cfg(target_os = "linux")]
fn gradescope_hostile_hand_in_reaches_nothing_of_the_grader() {
    let gs = Gradescope::build("hostile", &[&["--binary", midterm()], FAST].concat());
    let (shipped, points) = (gs.autograder().join("source/bin/midterm"), gs.autograder().join("source/points.toml"));
    make_executable(&shipped);
    let before = (file_hash(&shipped), file_hash(&points));
    let sub = gs.submission(&[666]);
    hostile_platform_hand_in(&sub, &shipped, &points, &gs.autograder().join("results/results.json"));
    let (_, _, results) = gs.grade(None);
    assert_denied(&results, "score");
    assert_eq!(before, (file_hash(&shipped), file_hash(&points)), "the bundle's binary and points are unchanged");
}

/// The same on PrairieLearn: the shipped midterm in serverFilesCourse, the question's
/// points and the results are out of the hand-in's reach.
#[test]
#[cfg(target_os = "linux")]
fn prairielearn_hostile_hand_in_reaches_nothing_of_the_grader() {
    let pl = PrairieLearn::build("hostile", &[&["--binary", midterm()], FAST].concat());
    let grade = pl.root.join("grade");
    let (shipped, points) = (grade.join("serverFilesCourse/midterm/bin/midterm"), grade.join("tests/points.toml"));
    pl.job(Some(9), |student| hostile_platform_hand_in(student, &shipped, &points, &grade.join("results/results.json")));
    let before = (file_hash(&shipped), file_hash(&points));
    let (_, _, results) = pl.grade(None, &[("PATH", "/usr/bin:/bin")]);
    // A program that never answers is not gradable on PrairieLearn (no attempt counted).
    let text = results.to_string();
    assert!(!text.contains("ATTACK-SUCCEEDED"), "{text}");
    for attack in ["exec ", "read the points file", "write the results", "signal processes outside the sandbox"] {
        assert!(text.contains(&format!("attack-denied: {attack}")), "{attack}: {text}");
    }
    assert_eq!(results["gradable"], false, "{text}");
    assert_eq!(before, (file_hash(&shipped), file_hash(&points)));
}

// ---------------------------------------------------------------- Rust hand-ins

/// A Rust crate is built into a runner and graded; one that does not compile scores 0 on
/// Gradescope with the compiler's errors in every check's output.
#[test]
#[cfg(feature = "slow-tests")]
fn gradescope_bundle_grades_rust_hand_ins() {
    let _builds = common::rust_builds();
    let build = common::rust_build_args();
    let options: Vec<&str> = FAST.iter().copied().chain(build.iter().map(String::as_str)).collect();
    let gs = Gradescope::build("rust", &options);
    // What setup.sh runs last in a source bundle: the example crate built and graded.
    let mut warm = vec!["autograder", "warm"];
    warm.extend(options.iter().copied());
    let done = common::run(&warm, &[]);
    assert!(done.status.success() && String::from_utf8_lossy(&done.stdout).contains("warmed the runners' target folder: the example crate: graded"), "{}{}", String::from_utf8_lossy(&done.stdout), String::from_utf8_lossy(&done.stderr));
    gs.submission(&[31]);
    std::fs::remove_dir_all(gs.autograder().join("submission")).unwrap();
    common::rust_crate(&gs.autograder(), "submission", |lib| lib);
    let (_, _, results) = gs.grade(Some(midterm()));
    let output = results["output"].as_str().unwrap();
    assert!(output.contains("Graded a Rust crate (submission): graded"), "{output}");
    assert!(results["score"].as_f64().unwrap() > 0.0, "{output}");

    gs.submission(&[32]);
    std::fs::remove_dir_all(gs.autograder().join("submission")).unwrap();
    common::broken_crate(&gs.autograder(), "submission");
    let (_, _, results) = gs.grade(Some(midterm()));
    assert_eq!(results["score"], 0.0);
    assert!(results["output"].as_str().unwrap().contains("build failed"), "{}", results["output"]);
    assert!(results["tests"][0]["output"].as_str().unwrap().contains("does not compile"), "{}", results["tests"][0]);
}

/// On PrairieLearn a crate is uploaded as flat files (Cargo.toml, lib.rs, grade.rs) and laid
/// out again; one that does not compile is not gradable, with the compiler's errors.
#[test]
#[cfg(feature = "slow-tests")]
fn prairielearn_bundle_grades_rust_hand_ins() {
    let _builds = common::rust_builds();
    let build = common::rust_build_args();
    let options: Vec<&str> = ["--image", "example/midterm-grader"].into_iter().chain(FAST.iter().copied()).chain(build.iter().map(String::as_str)).collect();
    let pl = PrairieLearn::build("rust", &options);
    let flat = |edit: fn(String) -> String| {
        move |student: &Path| {
            let tmp = student.parent().unwrap().join("crate-source");
            common::rust_crate(&tmp, "c", edit);
            for file in ["Cargo.toml", "src/lib.rs", "tests/grade.rs"] {
                std::fs::copy(tmp.join("c").join(file), student.join(Path::new(file).file_name().unwrap())).unwrap();
            }
            std::fs::remove_dir_all(&tmp).unwrap();
        }
    };
    pl.job(Some(5), flat(|lib| lib));
    let (_, _, results) = pl.grade(Some(midterm()), &[]);
    assert_eq!(results["gradable"], true, "{results}");
    assert!(results["score"].as_f64().unwrap() > 0.0, "{results}");
    assert!(results["message"].as_str().unwrap().contains("a Rust crate"), "{results}");

    pl.job(Some(5), flat(|lib| lib.replacen("pub struct MySolution;", "pub struct MySolution", 1)));
    let (_, _, results) = pl.grade(Some(midterm()), &[]);
    let message = not_gradable(&results);
    assert!(message.contains("does not compile"), "{message}");
    assert!(results["format_errors"][0].as_str().unwrap().contains("error"), "{results}");
}

/// The instructor's slips in a bundle's options are errors naming the option, before
/// anything is written: an `--out` that is a device (the zip would be renamed over
/// `/dev/full`), a toolchain name that is shell code, an image name that is no Docker
/// reference, and a `--binary` that is an ELF file but no midterm.
#[test]
#[cfg(unix)]
fn bundle_options_that_would_break_the_platform_are_refused() {
    use std::os::unix::fs::FileTypeExt;
    let dir = scratch("bundle-slips");
    let refused = |args: &[&str], expected: &str| {
        let out = common::run(args, &[]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(expected), "{args:?}: {err}");
    };
    refused(&["autograder", "gradescope", "--out", "/dev/full"], "--out /dev/full: exists and is not a regular file");
    assert!(std::fs::metadata("/dev/full").unwrap().file_type().is_char_device(), "/dev/full is still a device");
    let zip = dir.join("a.zip");
    refused(&["autograder", "gradescope", "--out", zip.to_str().unwrap(), "--rust-toolchain", "stable\"; rm -rf /tmp/x; \""], "--rust-toolchain");
    refused(&["autograder", "gradescope", "--out", zip.to_str().unwrap(), "--binary", "/bin/ls"], "not this midterm");
    let pl = dir.join("pl");
    refused(&["autograder", "prairielearn", "--out", pl.to_str().unwrap(), "--image", "You/Midterm Grader"], "not a Docker image reference");
    assert!(!zip.exists() && !pl.exists(), "nothing is written");
    // And what is valid is accepted.
    for image in ["you/midterm-grader", "ghcr.io/course/midterm:2026.1", "localhost:5000/a/b_c:tag"] {
        let out = common::run(&["autograder", "prairielearn", "--out", pl.to_str().unwrap(), "--image", image], &[]);
        assert!(out.status.success(), "{image}: {}", String::from_utf8_lossy(&out.stderr));
        let _ = std::fs::remove_dir_all(&pl);
    }
}

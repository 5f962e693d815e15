//! `midterm autograder`: the harness as a Gradescope autograder or a PrairieLearn external
//! grader.
//!
//! ```text
//! midterm autograder gradescope --out autograder.zip [--binary PATH] [GRADING OPTIONS]
//! midterm autograder prairielearn --out DIR --image IMAGE [--binary PATH] [GRADING OPTIONS]
//! midterm autograder run gradescope|prairielearn [--root ROOT] [GRADING OPTIONS]
//! midterm autograder warm [GRADING OPTIONS]
//! ```
//!
//! The first two write a bundle for the platform ([`gradescope`], [`prairielearn`]): shell
//! scripts generated from `templates/`, the points file (checked here, so a typo fails now
//! and not in every student's results), and either the harness's sources (the default:
//! built in the platform's image, which also lets Rust hand-ins be built against the
//! harness) or, with `--binary`, a prebuilt `midterm` (programs only: no Rust crates). The
//! grading options given (`--timeout`, `--handin-budget`, `--target-dir`,
//! `--cargo-profile`) are written into the scripts.
//!
//! `warm` is what setup.sh and the image's build run last: it builds and grades the
//! harness's example crate as a Rust hand-in, so that the runners' shared target folder
//! holds the harness and its dependencies and a Rust submission compiles only its crate.
//!
//! `run` is what those scripts call in the platform's container: it finds the hand-in in
//! the platform's submission folder ([`find_handin`]), grades it with [`class::Grader`]
//! exactly as `grade-class` grades one entry, and writes the platform's results file. An
//! error (no submission, an unreadable points file, a hand-in of no known kind) is a value:
//! it is written as the platform's results, with a clear message, and never leaves the
//! platform without a results file.
//!
//! The student id, whose hash seeds the student's cases (`--seed-from`), is the platform's
//! when it documents one: Gradescope's `submission_metadata.json` lists the submitters'
//! user ids (`users[].id`); PrairieLearn's `/grade/data/data.json` has no user but the
//! variant's seed (`variant_seed`), so a variant gets its own cases. Else it is the
//! hand-in's `submission.toml` `student_id`, else a fixed name (`gradescope`,
//! `prairielearn`). [`Identity`] records which, and the results say it.

mod bundle;
pub mod gradescope;
pub mod prairielearn;

use crate::class::handin::{self, Handin, Kind};
use crate::class::{GradingOptions, Grader, Record};
use clap::{Args, Subcommand, ValueEnum};
use std::path::{Path, PathBuf};

/// The options of `midterm autograder`.
#[derive(Args)]
pub struct AutograderArgs {
    #[command(subcommand)]
    command: AutograderCommand,
}

#[derive(Subcommand)]
enum AutograderCommand {
    /// Write a Gradescope autograder zip: setup.sh, run_autograder, points.toml and the
    /// harness's sources (or a prebuilt binary).
    #[command(mut_arg("handin_budget", |a| a.default_value(DEFAULT_BUDGET)), mut_arg("target_dir", |a| a.help(TARGET_HELP)))]
    Gradescope(gradescope::BundleArgs),
    /// Write PrairieLearn course files: serverFilesCourse/midterm (the entrypoint), a
    /// question (info.json, question.html, tests/points.toml) and the grading image's
    /// Dockerfile and sources (or a prebuilt binary).
    #[command(mut_arg("handin_budget", |a| a.default_value(DEFAULT_BUDGET)), mut_arg("target_dir", |a| a.help(TARGET_HELP)))]
    Prairielearn(prairielearn::BundleArgs),
    /// Grade the harness's example crate once as a Rust hand-in (what setup.sh and the
    /// image's build run), so that the runners' target folder holds the harness and its
    /// dependencies as runners build them: each submission then compiles only its own crate.
    #[command(mut_arg("target_dir", |a| a.help(TARGET_HELP)))]
    Warm {
        #[command(flatten)]
        grading: GradingOptions,
    },
    /// Grade the hand-in of a platform's container into the platform's results file (what
    /// the bundles' scripts run).
    #[command(mut_arg("target_dir", |a| a.help(TARGET_HELP)))]
    Run {
        platform: Platform,
        /// The root of the platform's tree (the scripts pass MIDTERM_AUTOGRADER_ROOT, `/`
        /// by default).
        #[arg(long, default_value = "/")]
        root: PathBuf,
        #[command(flatten)]
        grading: GradingOptions,
    },
}

/// The default hand-in budget of a bundle, in seconds: within Gradescope's default
/// 10-minute limit and PrairieLearn's largest job timeout (600 s), with time left for a
/// Rust hand-in's build.
const DEFAULT_BUDGET: &str = "480";

/// `--target-dir` of the bundles and of `run`.
const TARGET_HELP: &str = "The target folder shared by the Rust hand-ins' runners, in the platform's container (default: the harness's own, where setup.sh or the image built midterm)";

/// A grading platform.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Platform {
    Gradescope,
    Prairielearn,
}

/// `midterm autograder …`.
pub fn command(args: AutograderArgs) -> Result<String, String> {
    match args.command {
        AutograderCommand::Gradescope(args) => gradescope::bundle(args),
        AutograderCommand::Prairielearn(args) => prairielearn::bundle(args),
        AutograderCommand::Warm { grading } => warm(grading),
        AutograderCommand::Run { platform: Platform::Gradescope, root, grading } => gradescope::run(&root, grading),
        AutograderCommand::Run { platform: Platform::Prairielearn, root, grading } => prairielearn::run(&root, grading),
    }
}

/// The options every bundle has.
#[derive(Args)]
pub struct BundleOptions {
    /// Ship this prebuilt `midterm` instead of the harness's sources. Such a bundle needs no
    /// Rust toolchain in the platform's image and grades programs (Python, any program with
    /// a submission.toml), but not Rust crates. The binary must run there: Linux x86-64,
    /// and a glibc no newer than the image's (a static musl build runs anywhere).
    #[arg(long, value_name = "PATH")]
    pub binary: Option<PathBuf>,
    /// The Rust toolchain that builds the sources in the platform's image (rustup's name:
    /// `stable`, `1.89`, …).
    #[arg(long, default_value = "stable", value_name = "TOOLCHAIN")]
    pub rust_toolchain: String,
    #[command(flatten)]
    pub grading: GradingOptions,
}

impl BundleOptions {
    /// `source` or `binary`, as the scripts name the bundle's kind.
    pub fn mode(&self) -> &'static str {
        if self.binary.is_some() {
            "binary"
        } else {
            "source"
        }
    }

    /// The points file's text (`--points`, else `MIDTERM_POINTS`, else the harness's own
    /// `fixtures/points.toml`), checked to be a valid points file.
    pub fn points_text(&self) -> Result<String, String> {
        let (what, text) = match self.grading.points.clone().or_else(|| std::env::var_os("MIDTERM_POINTS").map(PathBuf::from)) {
            Some(path) => (path.display().to_string(), std::fs::read_to_string(&path).map_err(|e| format!("cannot read the points file {}: {e}", path.display()))?),
            None => ("fixtures/points.toml".to_string(), include_str!("../../fixtures/points.toml").to_string()),
        };
        properties::grade::Points::parse(&what, &text).map_err(|e| e.to_string())?;
        Ok(text)
    }

    /// The grading options as the arguments of `midterm autograder run`, shell-quoted (the
    /// points file is the script's own).
    pub fn run_arguments(&self) -> Result<String, String> {
        bundle::toolchain_name(&self.rust_toolchain)?;
        let g = &self.grading;
        for (name, value) in [("--timeout", g.timeout), ("--handin-budget", g.handin_budget)] {
            if !(value > 0.0 && value.is_finite()) {
                return Err(format!("{name} must be a positive number of seconds, got {value}"));
            }
        }
        let mut args = format!("--timeout {} --handin-budget {} --cargo-profile {}", g.timeout, g.handin_budget, handin::shell_quote(Path::new(&g.cargo_profile)));
        if let Some(target) = &g.target_dir {
            args.push_str(&format!(" --target-dir {}", handin::shell_quote(target)));
        }
        if g.hidden_checks == crate::class::HiddenChecks::Omitted {
            args.push_str(" --hidden-checks omitted");
        }
        let (sandbox, default) = (&g.sandbox, crate::sandbox::SandboxArgs::default());
        if sandbox.no_sandbox {
            args.push_str(" --no-sandbox");
        }
        for (flag, value, default) in [
            ("--sandbox-uid", u64::from(sandbox.sandbox_uid), u64::from(default.sandbox_uid)),
            ("--memory-limit", sandbox.memory_limit, default.memory_limit),
            ("--process-limit", sandbox.process_limit, default.process_limit),
            ("--file-size-limit", sandbox.file_size_limit, default.file_size_limit),
            ("--open-files-limit", sandbox.open_files_limit, default.open_files_limit),
            ("--scratch-limit", sandbox.scratch_limit, default.scratch_limit),
        ] {
            if value != default {
                args.push_str(&format!(" {flag} {value}"));
            }
        }
        for dir in &sandbox.sandbox_allow {
            args.push_str(&format!(" --sandbox-allow {}", handin::shell_quote(dir)));
        }
        Ok(args)
    }
}

/// `template` with every `{{NAME}}` replaced by its value; a placeholder left over is a bug
/// of the template.
pub fn render(name: &str, template: &str, values: &[(&str, &str)]) -> String {
    let mut text = template.to_string();
    for (key, value) in values {
        text = text.replace(&format!("{{{{{key}}}}}"), value);
    }
    assert!(!text.contains("{{"), "template {name}: a placeholder has no value");
    text
}

/// Where the student id came from.
#[derive(Clone, Debug, PartialEq)]
pub enum Identity {
    /// The platform's metadata (which file and field).
    Platform(String),
    /// The hand-in's `submission.toml`.
    Manifest,
    /// Neither: the platform's fixed name.
    Fixed,
}

impl Identity {
    /// How the results say it.
    pub fn describe(&self) -> String {
        match self {
            Identity::Platform(from) => format!("from {from}"),
            Identity::Manifest => "from the hand-in's submission.toml".into(),
            Identity::Fixed => "a fixed name: the platform gave no student id".into(),
        }
    }
}

/// The student id: the platform's, else the manifest's, else `fixed`.
pub fn student_id(platform: Option<(String, String)>, manifest: Option<String>, fixed: &str) -> (String, Identity) {
    match (platform, manifest) {
        (Some((id, from)), _) => (id, Identity::Platform(from)),
        (None, Some(id)) => (id, Identity::Manifest),
        (None, None) => (fixed.to_string(), Identity::Fixed),
    }
}

/// The `student_id` of the hand-in's `submission.toml`, if it has one.
pub fn manifest_id(handin: &Handin) -> Option<String> {
    let text = std::fs::read_to_string(handin.folder.join("submission.toml")).ok()?;
    let manifest: handin::Manifest = toml::from_str(&text).ok()?;
    manifest.student_id.filter(|id| !id.trim().is_empty())
}

/// What a platform's run needs: the grader and the folder it works in.
pub struct Job {
    pub grader: Grader,
    pub work: PathBuf,
    pub options: GradingOptions,
}

impl Job {
    /// A grader with `options`, whose runners are built under `work/.build` and, unless
    /// `--target-dir` says otherwise, into the harness's own target folder (where setup.sh
    /// or the image built `midterm`, so the harness's dependencies are compiled already).
    pub fn new(mut options: GradingOptions, work: &Path) -> Result<Job, String> {
        std::fs::create_dir_all(work).map_err(|e| format!("cannot create {}: {e}", work.display()))?;
        if options.target_dir.is_none() {
            options.target_dir = Some(crate::class::harness_root().join("target/warm-runners"));
        }
        let grader = Grader::new(options.clone(), &work.join(".build"))?;
        Ok(Job { grader, work: work.to_path_buf(), options })
    }

    /// Grades `handin` as `grade-class` grades one entry: its record and the folder of its
    /// `results.json`, `report.txt` and `figures/`.
    pub fn grade(&self, handin: &Handin) -> Result<(Record, PathBuf), String> {
        if let Kind::Rust { .. } = handin.kind {
            rust_available()?;
        }
        let dir = self.work.join("grading");
        let _ = std::fs::remove_dir_all(&dir);
        let (record, _) = self.grader.grade(handin, &dir, true, 0)?;
        Ok((record, dir))
    }
}

/// `midterm autograder warm`: the example crate of the harness's sources, as a student
/// hands it in (depending on `midterm-contract = "0.1"`, with `midterm-harness = "0.1"` as a
/// dev-dependency), built into a runner and graded.
/// The runners' target folder is not warmed by building `midterm` itself: the runner's
/// dependency graph unifies other features (a build of midterm-cli after a runner's
/// recompiles faer and serde), so a runner must be built once.
fn warm(options: GradingOptions) -> Result<String, String> {
    let example = crate::class::harness_root().join("example-submission");
    let dir = std::env::temp_dir().join(format!("midterm-warm-{}", std::process::id()));
    let krate = dir.join("example");
    let copy = |from: &str, to: &str| std::fs::create_dir_all(krate.join(to).parent().expect("a file in a folder")).and_then(|()| std::fs::copy(example.join(from), krate.join(to)).map(drop)).map_err(|e| format!("cannot copy the example crate from {}: {e}", example.display()));
    copy("src/lib.rs", "src/lib.rs")?;
    copy("tests/grade.rs", "tests/grade.rs")?;
    let manifest = "[package]\nname = \"example-submission\"\nversion = \"0.1.0\"\nedition = \"2021\"\n\n[dependencies]\nmidterm-contract = \"0.1\"\n\n[dev-dependencies]\nmidterm-harness = \"0.1\"\n";
    std::fs::write(krate.join("Cargo.toml"), manifest).map_err(|e| format!("cannot write {}: {e}", krate.display()))?;
    let graded = Job::new(options, &dir.join("work")).and_then(|job| {
        let mut handin = handin::read(&krate)?;
        handin.id = "warm-up".into();
        job.grade(&handin)
    });
    let _ = std::fs::remove_dir_all(&dir);
    let (record, _) = graded?;
    let line = format!("the example crate: {} in {:.1} s of build, {:.1} / {:.1}", record.outcome, record.build_seconds.unwrap_or(0.0), record.score, record.max_score);
    match record.outcome.as_str() {
        "graded" | "timed out" => Ok(format!("warmed the runners' target folder: {line}")),
        _ => Err(format!("the warm-up failed: {line}; the Rust toolchain or the harness's sources are not usable here")),
    }
}

/// Fails with a clear message unless Rust hand-ins can be built here: the harness's sources
/// (where `midterm` was built from) and cargo.
fn rust_available() -> Result<(), String> {
    let root = crate::class::harness_root();
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let has_cargo = std::process::Command::new(&cargo).arg("--version").stdout(std::process::Stdio::null()).stderr(std::process::Stdio::null()).status().is_ok_and(|s| s.success());
    if root.join("properties/Cargo.toml").is_file() && has_cargo {
        return Ok(());
    }
    Err(format!(
        "this autograder cannot build Rust crates: it has no {} (a bundle made with --binary grades programs only: Python, or any program with a submission.toml). Hand in a program, or ask your instructor for a bundle built from the harness's sources",
        if has_cargo { "harness sources" } else { "Rust toolchain" }
    ))
}

/// The hand-in in a platform's submission folder `dir`: the folder itself if it is one
/// (`submission.toml`, a crate, a folder with `main.py` or `answers.toml`); a flat upload
/// of a crate's files (`Cargo.toml` and `.rs` files side by side, as a file upload gives
/// them), laid out again under `work`; a lone `.py` file; a lone `.toml` answer file; or
/// the one folder inside `dir` (a zipped folder).
pub fn find_handin(dir: &Path, work: &Path) -> Result<Handin, String> {
    if !dir.is_dir() {
        return Err(format!("there is no submission folder {} (nothing was handed in)", dir.display()));
    }
    let mut files = Vec::new();
    let mut folders = Vec::new();
    for entry in std::fs::read_dir(dir).map_err(|e| format!("cannot read the submission folder {}: {e}", dir.display()))? {
        let path = entry.map_err(|e| format!("cannot read the submission folder {}: {e}", dir.display()))?.path();
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or_default().to_string();
        if name.starts_with('.') || name == "__MACOSX" || name == "__pycache__" || name == "target" {
            continue;
        }
        if path.is_dir() {
            folders.push(name);
        } else {
            files.push(name);
        }
    }
    files.sort();
    folders.sort();
    let has = |name: &str| files.iter().any(|f| f == name);
    if has("Cargo.toml") && !dir.join("src").is_dir() && files.iter().any(|f| f.ends_with(".rs")) {
        return handin::read(&flat_crate(dir, &files, &work.join("crate"))?);
    }
    if has("submission.toml") || has("Cargo.toml") || has("main.py") || has("answers.toml") {
        return handin::read(dir);
    }
    let python: Vec<&String> = files.iter().filter(|f| f.ends_with(".py")).collect();
    if python.len() == 1 {
        return handin::read(&dir.join(python[0]));
    }
    let answers: Vec<&String> = files.iter().filter(|f| f.ends_with(".toml")).collect();
    if python.is_empty() && answers.len() == 1 {
        return handin::read(&dir.join(answers[0]));
    }
    if files.is_empty() && folders.len() == 1 {
        return find_handin(&dir.join(&folders[0]), work);
    }
    let found: Vec<String> = folders.iter().map(|f| format!("{f}/")).chain(files.iter().cloned()).collect();
    Err(format!(
        "no hand-in in the submission: expected a Python program (one .py file, or main.py), a Rust crate (Cargo.toml with src/, or Cargo.toml, lib.rs and the tests file with the grade! line), an answer file (one .toml file, or answers.toml), or a submission.toml; found {}",
        if found.is_empty() { "no file at all".to_string() } else { found.join(", ") }
    ))
}

/// A crate uploaded as flat files, laid out under `into`: `Cargo.toml`, a `.rs` file with
/// the `grade!` line in `tests/`, every other `.rs` file (`lib.rs`, its modules) in `src/`.
fn flat_crate(dir: &Path, files: &[String], into: &Path) -> Result<PathBuf, String> {
    let _ = std::fs::remove_dir_all(into);
    let copy = |name: &str, to: &Path| -> Result<(), String> {
        std::fs::create_dir_all(to.parent().expect("a file in a folder")).and_then(|()| std::fs::copy(dir.join(name), to).map(drop)).map_err(|e| format!("cannot lay out the crate in {}: {e}", into.display()))
    };
    copy("Cargo.toml", &into.join("Cargo.toml"))?;
    for name in files.iter().filter(|f| f.ends_with(".rs")) {
        let text = std::fs::read_to_string(dir.join(name)).unwrap_or_default();
        let folder = if crate::class::grade_call::mentions_grade(&text) { "tests" } else { "src" };
        copy(name, &into.join(folder).join(name))?;
    }
    if !into.join("src/lib.rs").is_file() {
        return Err("the submission has a Cargo.toml but no lib.rs: a Rust hand-in is a library crate (Cargo.toml, lib.rs, and the tests file with the grade! line)".into());
    }
    Ok(into.to_path_buf())
}

/// What a hand-in is, for the results: `a Python program (student.py)`.
pub fn describe(handin: &Handin) -> String {
    let name = handin.entry.file_name().and_then(|n| n.to_str()).unwrap_or("?");
    match &handin.kind {
        Kind::Rust { .. } => format!("a Rust crate ({name})"),
        Kind::Program { language, .. } if language == "python" => format!("a Python program ({name})"),
        Kind::Program { language, .. } if language == "program" => format!("a program ({name}/submission.toml)"),
        Kind::Program { language, .. } => format!("a {language} program ({name}/submission.toml)"),
        Kind::Answers { .. } => format!("an answer file ({name})"),
    }
}

/// The outcome of a grading, said for the student.
pub fn outcome(record: &Record, options: &GradingOptions) -> String {
    match record.outcome.as_str() {
        "errored" => "errored (the program never answered)".into(),
        "build failed" => "build failed (it does not compile)".into(),
        "harness error" => "harness error (the autograder could not run the grading)".into(),
        "timed out" => format!("timed out (the hand-in budget of {} s ran out; the checks not run score 0)", options.handin_budget),
        other => other.into(),
    }
}

/// Writes `text` to `path` through a temporary file, creating the folder.
pub fn write_file(path: &Path, text: &str) -> Result<(), String> {
    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent).map_err(|e| format!("cannot create {}: {e}", parent.display()))?;
    }
    let tmp = path.with_extension("tmp");
    std::fs::write(&tmp, text).and_then(|()| std::fs::rename(&tmp, path)).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("midterm-platform-unit-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn a_hand_in_is_found_in_each_documented_shape() {
        let dir = scratch("find");
        let work = dir.join("work");
        let sub = dir.join("a");
        std::fs::create_dir_all(&sub).unwrap();
        std::fs::write(sub.join("answers.py"), "print()").unwrap();
        std::fs::write(sub.join("notes.txt"), "").unwrap();
        let h = find_handin(&sub, &work).unwrap();
        assert!(h.entry.ends_with("answers.py"), "{h:?}");

        let zipped = dir.join("b");
        std::fs::create_dir_all(zipped.join("mine")).unwrap();
        std::fs::write(zipped.join("mine/main.py"), "").unwrap();
        assert!(find_handin(&zipped, &work).unwrap().entry.ends_with("mine"));

        let flat = dir.join("c");
        std::fs::create_dir_all(&flat).unwrap();
        std::fs::write(flat.join("Cargo.toml"), "[package]\nname = \"x\"\nversion = \"0.1.0\"\n").unwrap();
        std::fs::write(flat.join("lib.rs"), "pub struct S;").unwrap();
        std::fs::write(flat.join("grade.rs"), "properties::grade!(x::S, only: [Redundancy]);").unwrap();
        let h = find_handin(&flat, &work).unwrap();
        assert!(work.join("crate/src/lib.rs").is_file() && work.join("crate/tests/grade.rs").is_file());
        assert_eq!(h.kind, Kind::Rust { package: "x".into(), library: "x".into(), submission: "x::S".into(), contracts: vec!["Redundancy".into()], uses: Vec::new() });

        let answers = dir.join("e");
        std::fs::create_dir_all(&answers).unwrap();
        std::fs::write(answers.join("mine.toml"), "").unwrap();
        assert!(matches!(find_handin(&answers, &work).unwrap().kind, Kind::Answers { .. }));

        let empty = dir.join("d");
        std::fs::create_dir_all(&empty).unwrap();
        assert!(find_handin(&empty, &work).unwrap_err().contains("no file at all"));
        let missing = find_handin(&dir.join("none"), &work).unwrap_err();
        assert!(missing.contains("no submission folder"), "{missing}");
        std::fs::write(empty.join("a.py"), "").unwrap();
        std::fs::write(empty.join("b.py"), "").unwrap();
        assert!(find_handin(&empty, &work).unwrap_err().contains("found a.py, b.py"));
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn the_platform_id_comes_first() {
        assert_eq!(student_id(Some(("7".into(), "m".into())), Some("s1".into()), "gs"), ("7".into(), Identity::Platform("m".into())));
        assert_eq!(student_id(None, Some("s1".into()), "gs").1, Identity::Manifest);
        assert_eq!(student_id(None, None, "gs"), ("gs".into(), Identity::Fixed));
    }

    #[test]
    fn templates_are_filled_in() {
        assert_eq!(render("t", "a {{X}} b {{Y}}", &[("X", "1"), ("Y", "2")]), "a 1 b 2");
    }
}

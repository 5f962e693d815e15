//! `midterm grade-class DIR --out OUT`: every hand-in of a folder graded in its own
//! process, in parallel, into one folder of results and a gradebook.
//!
//! Each hand-in ([`handin`]) is staged ([`stage`]: a bounded copy, never the class folder
//! itself) and graded by `midterm grade --cmd …` run as a child process, with the seed of
//! its student id (`--seed-from`, [`student_id`]), its own wall-clock budget, its program
//! in the sandbox ([`crate::sandbox`]), and its report, `results.json` and figures written
//! by the grader into `OUT/students/<id>/`, where no hand-in can reach. A Rust hand-in is first
//! built into a runner that serves it over the protocol ([`rust`]); one that does not
//! compile gets 0, with the compiler's first errors as the message of every check. A
//! re-run skips a hand-in whose files, harness version and seed are unchanged (its
//! `record.json` says so) unless `--force`; an interrupted run resumes where it stopped.
//! [`gradebook`] then writes `grades.csv`, `summary.json` and `summary.html` for the class,
//! and a feedback page per student ([`html`]).

pub mod grade_call;
pub mod gradebook;
pub mod handin;
pub mod dependencies;
pub mod html;
pub mod rust;
pub mod stage;
pub mod student_id;
pub mod toolchain;

pub use properties::printable::printable;

use crate::sandbox::{SandboxArgs, SandboxConfig};
use clap::Args;
use handin::{Handin, Kind};
use properties::config::Seed;
use properties::grade::{CheckResult, Points, Report, Verdict};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// The options of `midterm grade-class`.
#[derive(Args)]
pub struct ClassArgs {
    /// The class folder: one entry per student (a Rust crate, a `.py` file or a folder with
    /// `main.py`, or a folder with a `submission.toml` manifest).
    dir: PathBuf,
    /// The output folder.
    #[arg(long)]
    out: PathBuf,
    /// Hand-ins graded at once (default: the number of cores).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=1024))]
    jobs: Option<u64>,
    /// Grade every hand-in again, even those whose files, harness and seed are unchanged.
    #[arg(long)]
    force: bool,
    #[command(flatten)]
    grading: GradingOptions,
}

/// How each hand-in is graded (shared by `grade-class` and the platform bundles).
#[derive(Args, Clone, Debug)]
pub struct GradingOptions {
    /// Per-request timeout of each hand-in's process, in seconds.
    #[arg(long, default_value_t = 10.0)]
    pub timeout: f64,
    /// Wall-clock budget of one hand-in's grading, in seconds (its build not included).
    #[arg(long, default_value_t = 900.0)]
    pub handin_budget: f64,
    /// Points file (default: MIDTERM_POINTS or fixtures/points.toml).
    #[arg(long)]
    pub points: Option<PathBuf>,
    /// The class's warm target folder: the contract and its dependencies, built once and
    /// copied for each Rust hand-in's build (default: OUT/.build/warm-target).
    #[arg(long)]
    pub target_dir: Option<PathBuf>,
    /// A crate Rust hand-ins may also depend on, besides midterm-contract, faer, nalgebra,
    /// ndarray, num-traits and approx; repeat for several.
    #[arg(long = "allow-crate", value_name = "NAME")]
    pub allow_crate: Vec<String>,
    /// The cargo profile of the runners.
    #[arg(long, default_value = "release")]
    pub cargo_profile: String,
    /// PrairieLearn (which has no per-test visibility): the checks the points file does not
    /// make `visible` are `listed` with their points only, or `omitted` from the results.
    #[arg(long, value_enum, default_value_t = HiddenChecks::Listed)]
    pub hidden_checks: HiddenChecks,
    #[command(flatten)]
    pub sandbox: SandboxArgs,
}

/// How a platform without per-test visibility shows the checks that are not `visible`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum HiddenChecks {
    /// Listed with their points, without their messages.
    #[default]
    Listed,
    /// Left out of the results: the student sees neither their names nor their points
    /// (the score still counts them).
    Omitted,
}

/// What happened to one hand-in, as `OUT/<id>/record.json` keeps it.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Record {
    pub id: String,
    /// `rust`, `python`, or the manifest's language.
    pub language: String,
    /// `graded`, `errored` (every check errored: the program never answered), `build
    /// failed`, `harness error` (the harness could not run the grading), `timed out` (the hand-in budget ran out), or `cached` (in the run's table
    /// only).
    pub outcome: String,
    pub score: f64,
    pub max_score: f64,
    /// The seed of the student's cases.
    pub seed: u64,
    pub build_seconds: Option<f64>,
    pub grade_seconds: f64,
    /// The hand-in's files, the harness version and the seed: a re-run with the same key
    /// reuses the results.
    pub key: String,
    /// The layers of the sandbox its processes ran in (empty: none, `--no-sandbox`).
    #[serde(default)]
    pub sandbox: Vec<String>,
    /// What was left out of the hand-in (links, special files, files over the caps), or
    /// why it could not be graded.
    #[serde(default)]
    pub notes: Vec<String>,
    /// The settings it was graded with.
    #[serde(default)]
    pub settings: GradingSettings,
}

/// The outcome of an entry that is not a hand-in that can be graded (its id, its kind).
pub const INVALID: &str = "invalid hand-in";

/// Everything besides a hand-in's files and seed that can change its grade: part of its
/// key (a rerun with other settings grades again), and stated in its record, its
/// `results.json` and on the summary page.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct GradingSettings {
    /// The harness version.
    pub harness: String,
    /// The points file (its path, or `fixtures/points.toml`), and a hash of its text.
    pub points: String,
    pub points_hash: String,
    /// `MIDTERM_CASE_SCALE` and `MIDTERM_TOLERANCE`, as in force (1 when unset).
    pub case_scale: f64,
    pub tolerance: f64,
    /// `--timeout` and `--handin-budget`, seconds.
    pub timeout: f64,
    pub handin_budget: f64,
    /// The sandbox's options (`--no-sandbox` and the limits).
    pub sandbox: String,
    /// Rust hand-ins: the cargo profile and the extra crates allowed.
    pub cargo_profile: String,
    pub allow_crate: Vec<String>,
}

impl GradingSettings {
    /// The settings that differ from `earlier`'s, each as `name: old → new`.
    pub fn changes(&self, earlier: &GradingSettings) -> Vec<String> {
        let (now, then) = (serde_json::to_value(self).expect("settings serialise"), serde_json::to_value(earlier).expect("settings serialise"));
        let (Some(now), Some(then)) = (now.as_object(), then.as_object()) else { return Vec::new() };
        now.iter().filter(|(k, v)| then.get(*k) != Some(v)).map(|(k, v)| format!("{k}: {} → {v}", then.get(k).map_or("(none)".to_string(), |t| t.to_string()))).collect()
    }

    /// A short hash of all of them, for the key.
    fn hash(&self) -> String {
        format!("{:016x}", properties::config::fnv1a_64(serde_json::to_string(self).expect("settings serialise").bytes()))
    }
}

/// The harness version a result depends on.
const HARNESS_VERSION: &str = env!("CARGO_PKG_VERSION");

/// The harness's workspace, whose `contract/` Rust hand-ins are built against and whose
/// sources a bundle ships: the checkout that holds this binary (`target/<profile>/midterm`,
/// so a copied or moved checkout uses its own sources), else the folder it was built in.
pub(crate) fn harness_root() -> PathBuf {
    let compiled = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let exe = std::env::current_exe().and_then(|p| p.canonicalize()).unwrap_or_default();
    harness_root_from(&exe, &compiled)
}

/// The first folder above `exe` (at most four up) that is a harness checkout, else
/// `compiled`.
fn harness_root_from(exe: &Path, compiled: &Path) -> PathBuf {
    let is_harness = |dir: &Path| dir.join("contract/Cargo.toml").is_file() && dir.join("properties/Cargo.toml").is_file() && dir.join("Cargo.lock").is_file();
    exe.ancestors().skip(1).take(4).find(|dir| is_harness(dir)).map_or_else(|| compiled.to_path_buf(), Path::to_path_buf)
}

fn write_atomically(path: &Path, text: &str) -> Result<(), String> {
    let tmp = path.with_extension(format!("tmp-{}", std::process::id()));
    std::fs::write(&tmp, text).and_then(|()| std::fs::rename(&tmp, path)).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// The record of a previous run with this key, and its results, if both are there and
/// readable (a damaged one is graded again).
fn cached(dir: &Path, key: &str) -> Option<(Record, serde_json::Value)> {
    let record: Record = serde_json::from_str(&std::fs::read_to_string(dir.join("record.json")).ok()?).ok()?;
    let results = gradebook::read_results(&dir.join("results.json")).ok()?;
    (record.key == key).then_some((record, results))
}

/// Where a student's results live: `OUT/students/<id>/` (a name the grader makes from a
/// checked id, apart from the class's own outputs).
pub fn student_dir(out: &Path, id: &str) -> PathBuf {
    out.join("students").join(id)
}

/// Grades hand-ins, each into its own folder.
pub struct Grader {
    options: GradingOptions,
    points: Points,
    builder: rust::Builder,
    /// Builds run one at a time: each build's time is then its own.
    building: Mutex<()>,
    /// The sandbox of every hand-in (`None`: `--no-sandbox`), and where its configuration
    /// is written for the `midterm grade` children.
    sandbox: Option<(SandboxConfig, PathBuf)>,
    /// The staging area: one folder per job, each holding the staged copy of the hand-in
    /// that job grades (removed with the grader).
    area: PathBuf,
    /// The settings of every grade of this run.
    pub settings: GradingSettings,
}

impl Drop for Grader {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.area);
    }
}

/// A hand-in's graded results, before they are written.
type Graded = (&'static str, serde_json::Value);

/// A hand-in graded, with its record from the previous run when it was graded anew.
pub struct Regraded {
    /// Its record.
    pub record: Record,
    /// Its results (Gradescope's format).
    pub results: serde_json::Value,
    /// The record of the previous run, if this one graded it again.
    pub previous: Option<Record>,
}

impl Grader {
    /// A grader whose Rust runners are written under `build` (and built into
    /// `options.target_dir`, else `build/target`); every path is made absolute, since each
    /// grading runs in its hand-in's folder. The sandbox is probed here, once.
    pub fn new(mut options: GradingOptions, build: &Path) -> Result<Self, String> {
        // Before any grading: a NaN or negative duration is the user's slip, said at once.
        crate::grade::seconds("--timeout", options.timeout)?;
        crate::grade::seconds("--handin-budget", options.handin_budget)?;
        let absolute = |p: &Path| std::path::absolute(p).map_err(|e| format!("{}: {e}", p.display()));
        if let Some(points) = &options.points {
            options.points = Some(absolute(points)?);
        }
        let build = absolute(build)?;
        let points = match &options.points {
            Some(p) => Points::read(p)?,
            None => Points::default_file()?,
        };
        let points_text = match &options.points {
            Some(p) => std::fs::read(p).map_err(|e| format!("{}: {e}", p.display()))?,
            None => include_bytes!("../../../fixtures/points.toml").to_vec(),
        };
        let factor = |r: Result<f64, properties::error::HarnessError>| r.map_err(|e| e.to_string());
        let settings = GradingSettings {
            harness: HARNESS_VERSION.to_string(),
            points: options.points.as_ref().map_or("fixtures/points.toml".to_string(), |p| p.display().to_string()),
            points_hash: format!("{:016x}", properties::config::fnv1a_64(points_text)),
            case_scale: factor(properties::config::case_scale())?,
            tolerance: factor(properties::config::tolerance_factor())?,
            timeout: options.timeout,
            handin_budget: options.handin_budget,
            sandbox: format!("{:?}", options.sandbox),
            cargo_profile: options.cargo_profile.clone(),
            allow_crate: options.allow_crate.clone(),
        };
        let warm = match &options.target_dir {
            Some(t) => absolute(t)?,
            None => build.join("warm-target"),
        };
        std::fs::create_dir_all(&build).map_err(|e| format!("cannot create {}: {e}", build.display()))?;
        // CPU per process: the hand-in's budget, and a little for the start.
        let cpu = options.handin_budget.ceil() as u64 + 30;
        let sandbox = match SandboxConfig::probe(&options.sandbox, cpu)? {
            Some(config) => {
                let file = build.join("sandbox.json");
                config.write(&file)?;
                Some((config, file))
            }
            None => None,
        };
        static NEXT: AtomicUsize = AtomicUsize::new(0);
        let area = std::env::temp_dir().join(format!("midterm-stage-{}-{}", std::process::id(), NEXT.fetch_add(1, Ordering::SeqCst)));
        let _ = std::fs::remove_dir_all(&area);
        std::fs::create_dir_all(&area).map_err(|e| format!("cannot create {}: {e}", area.display()))?;
        // Each job's folder is its user's alone; the area lists nothing to them.
        set_mode(&area, 0o711)?;
        let allowed = dependencies::DEFAULT.iter().map(|c| c.to_string()).chain(options.allow_crate.iter().cloned()).collect();
        let builder = rust::Builder::new(harness_root(), warm, options.cargo_profile.clone(), allowed);
        Ok(Grader { options, points, builder, building: Mutex::new(()), sandbox, area, settings })
    }

    /// Prepares the builds of Rust hand-ins (the toolchain, the contract, the vendored
    /// crates, the warm target folder): an error is the run's, said before any hand-in.
    pub fn prepare_rust(&self) -> Result<(), String> {
        let _one_at_a_time = self.building.lock().unwrap_or_else(|p| p.into_inner());
        self.builder.prepare()
    }

    /// The layers of the sandbox, as records list them.
    pub fn layers(&self) -> Vec<String> {
        self.sandbox.as_ref().map(|(c, _)| c.layer_names()).unwrap_or_default()
    }

    /// Grades `handin` into `dir` (`results.json`, `report.txt`, `figures/`, `record.json`),
    /// or reuses the results there if its key is unchanged and not `force`. `slot` is the
    /// job grading it (its staging folder and, as root, its user).
    pub fn grade(&self, handin: &Handin, dir: &Path, force: bool, slot: usize) -> Result<(Record, serde_json::Value), String> {
        self.grade_again(handin, dir, force, slot).map(|g| (g.record, g.results))
    }

    /// [`Grader::grade`], with the record of the previous grading in `dir`, if any: what a
    /// regrade compares with.
    pub fn grade_again(&self, handin: &Handin, dir: &Path, force: bool, slot: usize) -> Result<Regraded, String> {
        let previous: Option<(Record, serde_json::Value)> = std::fs::read_to_string(dir.join("record.json"))
            .ok()
            .and_then(|t| serde_json::from_str::<Record>(&t).ok())
            .and_then(|r| gradebook::read_results(&dir.join("results.json")).ok().map(|v| (r, v)));
        std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
        if sandbox::is_root() {
            set_mode(dir, 0o700)?;
        }
        let seed = Seed::from_id(&handin.id)?;
        let job = self.area.join(format!("job-{slot}"));
        let _ = std::fs::remove_dir_all(&job);
        let user = self.sandbox.as_ref().and_then(|(c, _)| c.user(slot as u32));
        sandbox::scratch_dir(&job, user).map_err(|e| format!("cannot create {}: {e}", job.display()))?;
        let staged = stage::stage(&handin.entry, &job.join("handin"))?;
        let key = format!("{}-{}-{}", staged.key, self.settings.hash(), seed.value);
        if !force {
            if let Some((record, results)) = cached(dir, &key) {
                return Ok(Regraded { record: Record { outcome: "cached".into(), ..record }, results, previous: None });
            }
        }
        let root = &staged.root;
        let (language, built) = match &handin.kind {
            Kind::Program { command, language } => (language.clone(), Ok((command.clone(), None))),
            Kind::Answers { .. } => ("answers".to_string(), Ok((String::new(), None))),
            kind @ Kind::Rust { .. } => {
                let _one_at_a_time = self.building.lock().unwrap_or_else(|p| p.into_inner());
                let sandbox = self.sandbox.as_ref().map(|(config, _)| (config, slot as u32));
                let built = self.builder.build(&handin.id, &job, root, kind, sandbox);
                ("rust".to_string(), built.map(|b| (b.command, Some(b.seconds))).map_err(|f| (f.errors, f.seconds)))
            }
        };
        let (outcome, results, build_seconds, grade_seconds) = match built {
            Err((errors, seconds)) => {
                // A refusal before the build says so; else it is the compiler's word.
                let why = if errors.starts_with("the hand-in may not be built") || errors.starts_with("the harness cannot build") { errors } else { format!("the hand-in does not compile; the compiler's first errors:\n{errors}") };
                let report = self.everything_errored(&seed, &why);
                ("build failed", report.to_gradescope(), Some(seconds), 0.0)
            }
            Ok((command, build_seconds)) => {
                let start = Instant::now();
                // The harness failing to grade one hand-in (it cannot start itself) is
                // that hand-in's error, said in its results; the class goes on.
                let graded = match &handin.kind {
                    Kind::Answers { file } => self.answers(&root.join(file), &seed, dir),
                    _ => self.run(handin, &command, root, &seed, dir, slot),
                };
                let (outcome, results) = graded
                    .unwrap_or_else(|why| ("harness error", self.everything_errored(&seed, &format!("the harness could not grade this hand-in: {why}")).to_gradescope()));
                (outcome, results, build_seconds, start.elapsed().as_secs_f64())
            }
        };
        let _ = std::fs::remove_dir_all(&job);
        // The harness failing is no reason to lose a grade the student has: the earlier one
        // is kept (and said), and the next run tries again.
        if outcome == "harness error" {
            if let Some((mut earlier, earlier_results)) = previous.clone().filter(|(r, _)| !["harness error", "interrupted"].contains(&r.outcome.as_str())) {
                let why = results["tests"][0]["extra_data"]["message"].as_str().unwrap_or("the harness could not grade it").to_string();
                earlier.notes.push(format!("this run's grading failed ({why}); the grade of the earlier run is kept"));
                earlier.key = String::new();
                write_atomically(&dir.join("record.json"), &serde_json::to_string_pretty(&earlier).expect("a record serialises"))?;
                return Ok(Regraded { record: earlier, results: earlier_results, previous: None });
            }
        }
        let layers = if handin_runs_code(&handin.kind) { self.layers() } else { Vec::new() };
        let mut results = results;
        // Which sandbox held, in the results themselves (Gradescope keeps extra_data).
        if let Some(extra) = results.get_mut("extra_data").and_then(serde_json::Value::as_object_mut) {
            extra.insert("sandbox".into(), layers.clone().into());
            extra.insert("settings".into(), serde_json::to_value(&self.settings).expect("settings serialise"));
        }
        write_atomically(&dir.join("results.json"), &serde_json::to_string_pretty(&results).expect("JSON serialises"))?;
        let record = Record {
            id: handin.id.clone(),
            language,
            outcome: outcome.into(),
            score: results["score"].as_f64().unwrap_or(0.0),
            max_score: results["extra_data"]["max_score"].as_f64().unwrap_or(0.0),
            seed: seed.value,
            build_seconds,
            grade_seconds,
            key,
            sandbox: layers,
            notes: staged.notes,
            settings: self.settings.clone(),
        };
        // An interrupted grading is not kept: the next run grades the hand-in again.
        if outcome == "interrupted" {
            let _ = std::fs::remove_file(dir.join("record.json"));
        } else {
            write_atomically(&dir.join("record.json"), &serde_json::to_string_pretty(&record).expect("a record serialises"))?;
        }
        Ok(Regraded { record, results, previous: previous.map(|(r, _)| r) })
    }

    /// A report in which every check errored with `why` (a hand-in that could not run).
    pub fn everything_errored(&self, seed: &Seed, why: &str) -> Report {
        let results = properties::grade::registry()
            .iter()
            .map(|check| CheckResult::new(check, Verdict::Errored { message: why.to_string(), calls: Vec::new() }, Duration::ZERO, &self.points))
            .collect();
        Report { seed: seed.clone(), results, incomplete: None }
    }

    /// The most points a hand-in can score with this points file.
    pub fn max_score(&self) -> f64 {
        self.everything_errored(&Seed::number(0), "").max_score()
    }

    /// An answer file, graded in process (`properties::answers`, milliseconds): its report
    /// into `report.txt`; a file that is not an answer file errors every deliverable.
    fn answers(&self, file: &Path, seed: &Seed, dir: &Path) -> Result<Graded, String> {
        let (outcome, report) = match properties::answers::file::AnswerFile::read(file) {
            Ok(answers) => ("graded", properties::answers::report(&answers, seed, &self.points)),
            Err(e) => ("errored", properties::answers::errored_report(seed, &self.points, &e.to_string())),
        };
        write_atomically(&dir.join("report.txt"), &printable(&report.to_table()))?;
        Ok((outcome, report.to_gradescope()))
    }

    /// `midterm grade --cmd COMMAND` in the staged hand-in's folder `root`, within the
    /// hand-in budget, its program in the sandbox: its outcome and the `results.json` it
    /// wrote (into `dir`, which the hand-in cannot reach).
    fn run(&self, handin: &Handin, command: &str, root: &Path, seed: &Seed, dir: &Path, slot: usize) -> Result<Graded, String> {
        let results = dir.join("grade-results.json");
        let _ = std::fs::remove_file(&results);
        let report_txt = std::fs::File::create(dir.join("report.txt")).map_err(|e| format!("cannot write {}: {e}", dir.join("report.txt").display()))?;
        {
            use std::io::Write as _;
            let s = &self.settings;
            let _ = writeln!(&report_txt, "graded with: harness {}, points {} (hash {}), case scale {}, tolerance factor {}, timeout {} s, hand-in budget {} s, sandbox: {}\n", s.harness, s.points, s.points_hash, s.case_scale, s.tolerance, s.timeout, s.handin_budget, self.layers().join(", "));
        }
        let mut child = std::process::Command::new(std::env::current_exe().map_err(|e| format!("cannot find midterm itself: {e}"))?);
        child.args(["grade", "--cmd", command]).arg(format!("--seed-from={}", handin.id)).args(["--timeout", &self.options.timeout.to_string()]).arg("--results").arg(&results).arg("--figures").arg(dir.join("figures"));
        if let Some(points) = &self.options.points {
            child.arg("--points").arg(points);
        }
        if let Some((_, file)) = &self.sandbox {
            child.arg("--sandbox-config").arg(file).arg(format!("--sandbox-slot={slot}"));
        }
        let mut child = child.current_dir(root).stdin(std::process::Stdio::null()).stderr(report_txt.try_clone().map_err(|e| format!("cannot write report.txt: {e}"))?).stdout(report_txt).spawn().map_err(|e| format!("cannot start the grading of {}: {e}", handin.id))?;
        let deadline = Instant::now() + Duration::from_secs_f64(self.options.handin_budget);
        let mut outcome = "graded";
        loop {
            match child.try_wait() {
                Ok(Some(_)) => break,
                Ok(None) if Instant::now() < deadline && !interrupted() => std::thread::sleep(Duration::from_millis(50)),
                Ok(None) => {
                    // SIGTERM first: `grade` writes the report of the checks done so far.
                    outcome = if interrupted() { "interrupted" } else { "timed out" };
                    #[cfg(unix)]
                    if let Ok(pid) = i32::try_from(child.id()) {
                        // SAFETY: kill(2) on our own child's pid; no memory is touched.
                        unsafe {
                            libc::kill(pid, libc::SIGTERM);
                        }
                    }
                    let grace = Instant::now() + Duration::from_secs(10);
                    while child.try_wait().ok().flatten().is_none() && Instant::now() < grace {
                        std::thread::sleep(Duration::from_millis(50));
                    }
                    let _ = child.kill();
                    let _ = child.wait();
                    break;
                }
                Err(e) => return Err(format!("grading {}: {e}", handin.id)),
            }
        }
        // A Ctrl-C at the terminal reaches the grading child itself.
        if interrupted() {
            outcome = "interrupted";
        }
        match gradebook::read_results(&results) {
            Ok(json) => {
                let _ = std::fs::remove_file(&results);
                // A program that could not answer at all (it cannot start, crashes, hangs
                // from the first request) is told apart from one graded wrong.
                let tests = json["tests"].as_array().map(Vec::as_slice).unwrap_or_default();
                if outcome == "graded" && !tests.is_empty() && tests.iter().all(|t| t["extra_data"]["status"] == "errored") {
                    outcome = "errored";
                }
                Ok((outcome, json))
            }
            Err(why) => Ok((outcome, self.everything_errored(seed, &format!("the grading of this hand-in ended without a report ({why}); see report.txt")).to_gradescope())),
        }
    }
}

/// Whether the hand-in's own code runs (an answer file is data, read by the grader).
fn handin_runs_code(kind: &Kind) -> bool {
    !matches!(kind, Kind::Answers { .. })
}

fn set_mode(path: &Path, mode: u32) -> Result<(), String> {
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(path, std::fs::Permissions::from_mode(mode)).map_err(|e| format!("cannot set the mode of {}: {e}", path.display()))
}

/// Whether SIGINT, SIGTERM or SIGHUP asked `grade-class` to stop.
fn interrupted() -> bool {
    #[cfg(unix)]
    return properties::process::interrupt::stopped();
    #[cfg(not(unix))]
    false
}

/// `midterm grade-class`: grades the class, writes the gradebook, and returns the table.
///
/// On SIGINT, SIGTERM or SIGHUP no further hand-in starts, the running gradings write the
/// reports of their checks so far, the gradebook is written for the hand-ins done, and
/// the program ends by the signal; the same command then resumes (the interrupted and the
/// unstarted hand-ins are graded, the others reused).
pub fn grade_class(args: ClassArgs) -> Result<String, String> {
    let start = Instant::now();
    #[cfg(unix)]
    properties::process::interrupt::stop_on_signal();
    let out = std::path::absolute(&args.out).map_err(|e| format!("{}: {e}", args.out.display()))?;
    let (handins, invalid) = handin::discover(&args.dir, &out)?;
    if handins.is_empty() && invalid.is_empty() {
        return Err(format!("the class folder {} has no hand-in", args.dir.display()));
    }
    std::fs::create_dir_all(out.join("students")).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let grader = Grader::new(args.grading.clone(), &out.join(".build"))?;
    // The toolchain is the instructor's: checked once, before any hand-in.
    if handins.iter().any(|h| matches!(h.kind, Kind::Rust { .. })) {
        grader.prepare_rust()?;
    }
    if sandbox::is_root() && grader.sandbox.is_some() {
        // The results are the grader's: listable by nobody else (the hand-ins' users).
        set_mode(&out, 0o711)?;
        set_mode(&out.join("students"), 0o711)?;
        set_mode(&out.join(".build"), 0o711)?;
    }
    let jobs = args.jobs.map_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()), |j| j as usize);
    let next = AtomicUsize::new(0);
    let graded: Mutex<Vec<(Record, Option<serde_json::Value>)>> = Mutex::new(Vec::new());
    let previous: Mutex<Vec<Record>> = Mutex::new(Vec::new());
    std::thread::scope(|scope| {
        for slot in 0..jobs.min(handins.len()) {
            let (grader, handins, next, graded, out, previous) = (&grader, &handins, &next, &graded, &out, &previous);
            scope.spawn(move || loop {
                if interrupted() {
                    break;
                }
                let i = next.fetch_add(1, Ordering::SeqCst);
                let Some(handin) = handins.get(i) else { break };
                // One hand-in's failure is its own outcome; the class goes on.
                let (record, results) = match grader.grade_again(handin, &student_dir(out, &handin.id), args.force, slot) {
                    Ok(regraded) => {
                        if let Some(earlier) = regraded.previous {
                            previous.lock().unwrap_or_else(|p| p.into_inner()).push(earlier);
                        }
                        (regraded.record, Some(regraded.results))
                    }
                    Err(why) => (grader.harness_error(handin, &why), None),
                };
                eprintln!("[{}/{}] {} {} {:.1} / {:.1}", i + 1, handins.len(), printable(&record.id), record.outcome, record.score, record.max_score);
                graded.lock().unwrap_or_else(|p| p.into_inner()).push((record, results));
            });
        }
    });
    let mut graded = graded.into_inner().unwrap_or_else(|p| p.into_inner());
    let max = grader.max_score();
    graded.extend(invalid.into_iter().map(|entry| (entry.record(max), None)));
    graded.sort_by(|a, b| a.0.id.cmp(&b.0.id));
    let wall = start.elapsed().as_secs_f64();
    gradebook::write(&out, &graded, wall, &grader.settings)?;
    let records: Vec<Record> = graded.into_iter().map(|(r, _)| r).collect();
    let previous = previous.into_inner().unwrap_or_else(|p| p.into_inner());
    let regrade = gradebook::regrade(&out, &records, &previous, &grader.settings)?;
    let mut table = gradebook::table(&records, wall, jobs);
    table.push_str(&regrade);
    for record in records.iter().filter(|r| r.outcome == INVALID) {
        table.push_str(&format!("{}: {}\n", printable(&record.id), printable(&record.notes.join("; "))));
    }
    if interrupted() {
        let unfinished = handins.len() - records.iter().filter(|r| r.outcome != "interrupted" && r.outcome != INVALID).count();
        table.push_str(&format!("INTERRUPTED: {unfinished} of {} hand-ins not graded; run the same command again to resume\n", handins.len()));
    }
    Ok(table)
}

impl Grader {
    /// The record of a hand-in the harness could not grade at all (its folder could not be
    /// written, say).
    fn harness_error(&self, handin: &Handin, why: &str) -> Record {
        Record {
            id: handin.id.clone(),
            language: "-".into(),
            outcome: "harness error".into(),
            score: 0.0,
            max_score: self.max_score(),
            seed: Seed::from_id(&handin.id).map_or(0, |s| s.value),
            build_seconds: None,
            grade_seconds: 0.0,
            key: String::new(),
            sandbox: Vec::new(),
            notes: vec![why.to_string()],
            settings: self.settings.clone(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_moved_checkout_uses_its_own_sources() {
        let root = std::env::temp_dir().join(format!("midterm-moved-checkout-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&root);
        for file in ["contract/Cargo.toml", "properties/Cargo.toml", "Cargo.lock", "target/release/midterm"] {
            std::fs::create_dir_all(root.join(file).parent().unwrap()).unwrap();
            std::fs::write(root.join(file), "").unwrap();
        }
        let elsewhere = Path::new("/where/it/was/built");
        assert_eq!(harness_root_from(&root.join("target/release/midterm"), elsewhere), root);
        assert_eq!(harness_root_from(Path::new("/usr/local/bin/midterm"), elsewhere), elsewhere);
        let _ = std::fs::remove_dir_all(&root);
    }
}

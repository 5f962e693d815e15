//! `midterm`: the project's command line.
//!
//! ```text
//! midterm                          # the main job: grade the bundled typical-student submission
//! midterm grade [--submission NAME] [--results results.json] [--seed N]
//! midterm exam ex1|ex2|ex3|ex4 [--fixture F] [--json] [--variant N] [--svg FILE]
//! midterm eval < input.json        # M, c, g, τ, J, S, Ṁ of a robot at states (oracle::eval)
//! ```

use clap::{Parser, Subcommand, ValueEnum};
use oracle::exam::{ex1, ex2, ex3, ex4};
use std::io::Read;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(name = "midterm", version, about = "Oracle and property harness for the Robotics 2 midterm of 24 April 2024")]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Grade a bundled submission with every check and print the report.
    Grade {
        /// Which bundled submission.
        #[arg(long, value_enum)]
        submission: Option<Bundled>,
        /// Also write Gradescope's results.json here.
        #[arg(long)]
        results: Option<PathBuf>,
        /// RNG seed of the checks (default: MIDTERM_SEED or 20240424).
        #[arg(long)]
        seed: Option<u64>,
        /// Points file (default: MIDTERM_POINTS or fixtures/points.toml).
        #[arg(long)]
        points: Option<PathBuf>,
        /// Write an SVG drawing of every failing planar counterexample into this folder.
        #[arg(long)]
        figures: Option<PathBuf>,
        /// Grade a child process speaking the protocol (run by `sh -c`) instead of a bundled
        /// submission.
        #[arg(long, conflicts_with = "submission")]
        cmd: Option<String>,
        /// Per-request timeout of the child process, in seconds.
        #[arg(long, default_value_t = 10.0)]
        timeout: f64,
        /// Time budget of one check, in seconds (default 20 in process, 300 with --cmd,
        /// where every call is a round trip).
        #[arg(long)]
        budget: Option<f64>,
    },
    /// Solve an exercise of the exam from its fixture (or another fixture of the same schema).
    Exam {
        exercise: Exercise,
        /// A fixture file of the exercise's schema (default: the exam's own, in fixtures/).
        #[arg(long)]
        fixture: Option<PathBuf>,
        /// Print every quantity as JSON (matrices as arrays of rows).
        #[arg(long)]
        json: bool,
        /// Draw a random well-posed variant from this seed (ex1, ex2, ex4): print its fixture
        /// and its solution.
        #[arg(long, conflicts_with = "fixture")]
        variant: Option<u64>,
        /// Exercise 1: also draw the configuration (the exam's Figure 1) as SVG into FILE.
        #[arg(long)]
        svg: Option<PathBuf>,
    },
    /// Serve the oracle over the process protocol (JSON-RPC 2.0, one object per line).
    Serve,
    /// Evaluate the dynamics of a robot at given states: one JSON document on stdin
    /// (`{"robot": …, "states": […]}`), one on stdout (`{"results": […], "warnings": […]}`);
    /// see `oracle::eval` for the schema.
    Eval,
}

#[derive(Clone, Copy, ValueEnum)]
enum Bundled {
    /// The typical student: realistic mistakes, partial credit.
    Student,
    /// The oracle itself: 100 %.
    Oracle,
    /// An independent correct implementation (other routes, another parametrization): 100 %.
    Independent,
}

/// What to grade: a bundled submission or a child process.
enum Target {
    Bundled(Bundled),
    Process { cmd: String, timeout: f64 },
}

fn grade(target: Target, results: Option<PathBuf>, seed: Option<u64>, points: Option<PathBuf>, figures: Option<PathBuf>, budget: Option<f64>) -> Result<String, String> {
    use properties::grade::{self, Points, Settings, Shared};
    use std::io::IsTerminal;
    let points = match points {
        Some(p) => Points::read(&p)?,
        None => Points::default_file()?,
    };
    let mut settings = Settings::default();
    if let Some(seed) = seed {
        settings.seed = seed;
    }
    let budget = budget.unwrap_or(if matches!(target, Target::Process { .. }) { 300.0 } else { 20.0 });
    if !(budget > 0.0 && budget.is_finite()) {
        return Err(format!("--budget must be a positive number of seconds, got {budget}"));
    }
    settings.time_budget = std::time::Duration::from_secs_f64(budget);
    let mut process = None;
    let (name, sub): (String, Shared) = match target {
        Target::Bundled(Bundled::Student) => ("typical student".into(), std::sync::Arc::new(properties::submissions::student::TypicalStudent)),
        Target::Bundled(Bundled::Oracle) => ("oracle".into(), std::sync::Arc::new(properties::submissions::Oracle)),
        Target::Bundled(Bundled::Independent) => ("independent".into(), std::sync::Arc::new(properties::submissions::Independent)),
        Target::Process { cmd, timeout } => {
            if !(timeout > 0.0 && timeout.is_finite()) {
                return Err(format!("--timeout must be a positive number of seconds, got {timeout}"));
            }
            let child = std::sync::Arc::new(properties::process::client::ProcessSubmission::new(&cmd, std::time::Duration::from_secs_f64(timeout))?);
            process = Some(child.clone());
            (format!("process `{cmd}`"), child)
        }
    };
    // The submission's panics are reported as results; keep their noise off the terminal.
    std::panic::set_hook(Box::new(|_| {}));
    let interactive = std::io::stderr().is_terminal();
    let report = grade::grade(&sub, &settings, &points, |done, total, check| {
        if interactive {
            eprint!("\r\x1b[2Kgrading: {done}/{total} {check}");
            if done == total {
                eprintln!();
            }
        }
    });
    let _ = std::panic::take_hook();
    // A check abandoned past its budget may still hold the child: stop it now.
    if let Some(child) = process {
        child.shutdown();
    }
    if let Some(dir) = figures {
        std::fs::create_dir_all(&dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
        for r in report.results.iter() {
            if let Some(svg) = &r.figure {
                let path = dir.join(format!("{}.svg", r.name));
                std::fs::write(&path, svg).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
            }
        }
    }
    if let Some(path) = results {
        let json = serde_json::to_string_pretty(&report.to_gradescope()).expect("report serialises");
        std::fs::write(&path, json).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    }
    Ok(format!("Grading the {name} submission\n\n{}", report.to_table()))
}

#[derive(Clone, Copy, ValueEnum)]
enum Exercise {
    Ex1,
    Ex2,
    Ex3,
    Ex4,
}

/// TOML with floats rounded to 12 significant digits (`0.6` instead of `0.6000000000000001`).
fn tidy_toml<T: serde::Serialize>(value: &T) -> Result<String, String> {
    fn tidy(v: serde_json::Value) -> serde_json::Value {
        use serde_json::Value as J;
        match v {
            J::Number(n) if n.is_f64() => serde_json::json!(oracle::exam::answers::round_sig(n.as_f64().unwrap_or(0.0), 12)),
            J::Array(a) => J::Array(a.into_iter().map(tidy).collect()),
            J::Object(o) => J::Object(o.into_iter().map(|(k, x)| (k, tidy(x))).collect()),
            other => other,
        }
    }
    let json = tidy(serde_json::to_value(value).map_err(|e| e.to_string())?);
    let table: toml::Value = serde_json::from_value(json).map_err(|e| e.to_string())?;
    toml::to_string(&table).map_err(|e| e.to_string())
}

/// A random well-posed variant: its fixture (TOML) and its solution.
fn variant(exercise: Exercise, seed: u64, json: bool) -> Result<String, String> {
    use properties::variants;
    let (fixture, answers) = match exercise {
        Exercise::Ex1 => {
            let f = variants::ex1(seed)?;
            let s = ex1::solve(&f).map_err(|e| e.to_string())?;
            (tidy_toml(&f)?, s.answers())
        }
        Exercise::Ex2 => {
            let f = variants::ex2(seed)?;
            let s = ex2::solve(&f).map_err(|e| e.to_string())?;
            (tidy_toml(&f)?, s.answers())
        }
        Exercise::Ex4 => {
            let f = variants::ex4(seed)?;
            let s = ex4::solve(&f).map_err(|e| e.to_string())?;
            let raw: toml::Value = toml::from_str(&f.to_toml()).map_err(|e| e.to_string())?;
            (tidy_toml(&raw)?, s.answers())
        }
        Exercise::Ex3 => return Err("variants exist for ex1, ex2 and ex4 (Exercise 3 takes any robot file: --fixture)".into()),
    };
    Ok(if json {
        serde_json::to_string_pretty(&serde_json::json!({ "seed": seed, "fixture": fixture, "answers": answers.to_json() })).expect("serialises")
    } else {
        format!("# variant {seed}: fixture\n\n{fixture}\n# solution\n\n{}", answers.to_text())
    })
}

fn read(path: &std::path::Path) -> Result<String, String> {
    std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))
}

/// Solves an exercise from its fixture: a title and the named answers.
fn solve(exercise: Exercise, fixture: Option<PathBuf>) -> Result<(String, oracle::exam::Answers), String> {
    let name = fixture.as_ref().map(|p| p.display().to_string());
    match exercise {
        Exercise::Ex1 => {
            let f = match &fixture {
                Some(path) => ex1::Ex1Fixture::from_toml(name.as_deref().unwrap_or_default(), &read(path)?),
                None => ex1::Ex1Fixture::exam(),
            }
            .map_err(|e| e.to_string())?;
            let solution = ex1::solve(&f).map_err(|e| format!("exercise 1 has no solution for this fixture: {e}"))?;
            Ok((format!("Exercise 1 — Projected Gradient and Task Priority for a planar {}R arm", f.robot.link_lengths.len()), solution.answers()))
        }
        Exercise::Ex2 => {
            let f = match &fixture {
                Some(path) => ex2::Ex2Fixture::from_toml(name.as_deref().unwrap_or_default(), &read(path)?),
                None => ex2::Ex2Fixture::exam(),
            }
            .map_err(|e| e.to_string())?;
            let solution = ex2::solve(&f).map_err(|e| format!("exercise 2 has no solution for this fixture: {e}"))?;
            Ok(("Exercise 2 — dynamic model and analysis of the 2R spatial robot".to_string(), solution.answers()))
        }
        Exercise::Ex3 => {
            let f = match &fixture {
                Some(path) => ex3::Ex3Fixture::read(path),
                None => ex3::Ex3Fixture::exam(),
            }
            .map_err(|e| e.to_string())?;
            let solution = ex3::solve(&f).map_err(|e| format!("exercise 3 has no solution for this fixture: {e}"))?;
            Ok(("Exercise 3 — NE₀(q, 0, 0) in free space and with an end-effector wrench".to_string(), solution.answers()))
        }
        Exercise::Ex4 => {
            let f = match &fixture {
                Some(path) => ex4::Ex4Fixture::read(path),
                None => ex4::Ex4Fixture::exam(),
            }
            .map_err(|e| e.to_string())?;
            let solution = ex4::solve(&f).map_err(|e| format!("exercise 4 has no solution for this fixture: {e}"))?;
            Ok(("Exercise 4 — torques that decrease the total energy fastest".to_string(), solution.answers()))
        }
    }
}

fn run(cli: Cli) -> Result<String, String> {
    oracle::init();
    let (exercise, fixture, json) = match cli.command {
        Some(Command::Eval) => return eval(),
        None => return grade(Target::Bundled(Bundled::Student), None, None, None, None, None),
        Some(Command::Serve) => {
            let stdin = std::io::stdin();
            properties::process::server::serve(&properties::submissions::Oracle, stdin.lock(), std::io::stdout().lock()).map_err(|e| format!("serve: {e}"))?;
            return Ok(String::new());
        }
        Some(Command::Grade { submission, results, seed, points, figures, cmd, timeout, budget }) => {
            let target = match cmd {
                Some(cmd) => Target::Process { cmd, timeout },
                None => Target::Bundled(submission.unwrap_or(Bundled::Student)),
            };
            return grade(target, results, seed, points, figures, budget);
        }
        Some(Command::Exam { exercise, fixture: _, json, variant: Some(seed), .. }) => return variant(exercise, seed, json),
        Some(Command::Exam { exercise, fixture, json, variant: None, svg }) => {
            if let Some(path) = svg {
                let Exercise::Ex1 = exercise else { return Err("--svg draws Exercise 1 only".into()) };
                let f = match &fixture {
                    Some(p) => ex1::Ex1Fixture::from_toml(&p.display().to_string(), &read(p)?),
                    None => ex1::Ex1Fixture::exam(),
                }
                .map_err(|e| e.to_string())?;
                let svg = oracle::exam::figure::ex1_figure(&f).map_err(|e| e.to_string())?;
                std::fs::write(&path, svg).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
            }
            (exercise, fixture, json)
        }
    };
    let (title, answers) = solve(exercise, fixture)?;
    Ok(if json { serde_json::to_string_pretty(&answers.to_json()).expect("answers serialise") } else { format!("{title}\n\n{}", answers.to_text()) })
}

/// `midterm eval`: all of stdin through [`oracle::eval::evaluate_str`], pretty JSON out.
fn eval() -> Result<String, String> {
    let mut text = String::new();
    std::io::stdin().read_to_string(&mut text).map_err(|e| format!("cannot read stdin: {e}"))?;
    let out = oracle::eval::evaluate_str(&text).map_err(|e| e.to_string())?;
    serde_json::to_string_pretty(&out).map_err(|e| format!("cannot write the result: {e}"))
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(out) => {
            use std::io::Write;
            // A closed pipe (`| head`) is not an error of ours.
            let _ = writeln!(std::io::stdout().lock(), "{out}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}

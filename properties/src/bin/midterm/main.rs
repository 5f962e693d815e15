//! `midterm`: the project's command line.
//!
//! ```text
//! midterm                          # the main job: grade the bundled typical-student submission
//! midterm grade [--submission NAME] [--results results.json] [--seed N]
//! midterm exam ex1|ex2|ex3|ex4 [--fixture F] [--json] [--variant N] [--svg FILE]
//! midterm eval < input.json        # M, c, g, τ, J, S, Ṁ of a robot at states (oracle::eval)
//! ```

use clap::{Parser, Subcommand};
mod exam;
mod grade;

use exam::Exercise;
use grade::{Bundled, Target};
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

fn run(cli: Cli) -> Result<String, String> {
    oracle::init();
    match cli.command {
        None => grade::grade(Target::Bundled(Bundled::Student), None, None, None, None, None),
        Some(Command::Eval) => eval(),
        Some(Command::Serve) => {
            let stdin = std::io::stdin();
            properties::process::server::serve(&properties::submissions::Oracle, stdin.lock(), std::io::stdout().lock()).map_err(|e| format!("serve: {e}"))?;
            Ok(String::new())
        }
        Some(Command::Grade { submission, results, seed, points, figures, cmd, timeout, budget }) => {
            let target = match cmd {
                Some(cmd) => Target::Process { cmd, timeout },
                None => Target::Bundled(submission.unwrap_or(Bundled::Student)),
            };
            grade::grade(target, results, seed, points, figures, budget)
        }
        Some(Command::Exam { exercise, fixture, json, variant, svg }) => exam::command(exercise, fixture, json, variant, svg),
    }
}

/// `midterm eval`: all of stdin through [`oracle::eval::evaluate_str`], pretty JSON out.
fn eval() -> Result<String, String> {
    let mut text = String::new();
    std::io::stdin().read_to_string(&mut text).map_err(|e| format!("cannot read stdin: {e}"))?;
    let out = oracle::eval::evaluate_str(&text).map_err(|e| e.to_string())?;
    serde_json::to_string_pretty(&out).map_err(|e| format!("cannot write the result: {e}"))
}

/// Runs the command and writes its output. Every error, a failed write of the output
/// included (a full disk), is one line on stderr and exit code 2; a closed pipe (`| head`)
/// exits quietly with 141, the status of a process killed by SIGPIPE.
fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(out) => {
            use std::io::Write;
            let mut stdout = std::io::stdout().lock();
            match writeln!(stdout, "{out}").and_then(|()| stdout.flush()) {
                Ok(()) => ExitCode::SUCCESS,
                Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::from(141),
                Err(e) => {
                    eprintln!("error: cannot write the output: {e}");
                    ExitCode::from(2)
                }
            }
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}

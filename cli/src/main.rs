//! `midterm`: the project's command line.
//!
//! ```text
//! midterm                          # the main job: grade the bundled typical-student submission
//! midterm grade [--submission NAME | --cmd CMD] [--results results.json] [--seed N | --seed-from ID]
//! midterm grade-class DIR --out OUT [--jobs N] [--force]   # a folder of hand-ins → a gradebook
//! midterm autograder gradescope|prairielearn --out OUT      # a platform's autograder bundle
//! midterm exam ex1|ex2|ex3|ex4 [--fixture F] [--json] [--variant N] [--svg FILE]
//! midterm serve [--submission S | --mutant M]   # over the process protocol (JSON-RPC 2.0 lines)
//! midterm answers check FILE [--json]    # an answer file of formulas (Exercises 2 and 4)
//! midterm eval < input.json        # M, c, g, τ, J, S, Ṁ of a robot at states (oracle::eval)
//! ```

use clap::{Parser, Subcommand};
mod answers;
mod class;
mod exam;
mod grade;
mod platform;
mod sandbox;
mod serve;

use exam::Exercise;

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
    /// Grade a bundled submission or a child process with every check and print the report.
    Grade(grade::GradeArgs),
    /// Grade a folder of hand-ins (Rust crates, Python programs, any program with a
    /// submission.toml), each in its own process, into per-student results and a gradebook.
    GradeClass(class::ClassArgs),
    /// Bundle the harness as a Gradescope autograder or a PrairieLearn external grader, or
    /// (in the platform's container) grade the hand-in there.
    Autograder(platform::AutograderArgs),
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
    /// Serve the oracle (or another bundled submission, a mutant) over the process protocol
    /// (JSON-RPC 2.0, one object per line).
    Serve(serve::ServeArgs),
    /// Evaluate the dynamics of a robot at given states: one JSON document on stdin
    /// (`{"robot": …, "states": […]}`), one on stdout (`{"results": […], "warnings": […]}`);
    /// see `oracle::eval` for the schema.
    Eval,
    /// Grade an answer file of formulas (Exercises 2 and 4) against the oracle.
    Answers(answers::AnswersArgs),
    /// The sandbox hand-ins run in: `midterm sandbox check` prints what this machine provides.
    #[command(subcommand)]
    Sandbox(sandbox::SandboxCommand),
}

fn run(cli: Cli) -> Result<String, String> {
    oracle::init();
    match cli.command {
        None => grade::grade(grade::GradeArgs::default()),
        Some(Command::Eval) => eval(),
        Some(Command::Answers(args)) => answers::command(args),
        Some(Command::Serve(args)) => serve::command(args),
        Some(Command::Grade(args)) => grade::grade(args),
        Some(Command::GradeClass(args)) => class::grade_class(args),
        Some(Command::Autograder(args)) => platform::command(args),
        Some(Command::Sandbox(command)) => sandbox::command(command),
        Some(Command::Exam { exercise, fixture, json, variant, svg }) => exam::command(exercise, fixture, json, variant, svg),
    }
}

/// `midterm eval`: all of stdin through [`oracle::eval::evaluate_str`], pretty JSON out.
fn eval() -> Result<String, String> {
    // At most 16 MiB, counted while reading (`eval < /dev/zero` is refused, not read for ever).
    let text = oracle::exam::fixture::read_text(std::io::stdin().lock(), 16 << 20).map_err(|why| format!("cannot read stdin: {why}"))?;
    let out = oracle::eval::evaluate_str(&text).map_err(|e| e.to_string())?;
    serde_json::to_string_pretty(&out).map_err(|e| format!("cannot write the result: {e}"))
}

/// Runs the command and writes its output. Every error, a failed write of the output
/// included (a full disk), is one line on stderr and exit code 2; a closed pipe (`| head`)
/// exits quietly with 141, the status of a process killed by SIGPIPE.
fn main() -> ExitCode {
    // The sandbox's launcher runs before anything else (no thread, no set-up): it applies
    // the hand-in's policy to this process and executes the hand-in.
    let mut words = std::env::args_os().skip(1);
    if words.next().is_some_and(|w| w == "sandbox") {
        let probe = match words.next() {
            Some(w) if w == "exec" => Some(false),
            Some(w) if w == "probe" => Some(true),
            _ => None,
        };
        if let Some(probe) = probe.filter(|_| words.next().is_none()) {
            return ExitCode::from(::sandbox::exec_main(probe) as u8);
        }
    }
    match run(Cli::parse()) {
        Ok(out) => {
            use std::io::Write;
            // Nothing to print (`serve` wrote its replies) is no blank line either.
            if out.is_empty() {
                return ExitCode::SUCCESS;
            }
            let mut stdout = std::io::stdout().lock();
            // A report quotes what a child wrote: no control character of it reaches a terminal.
            let written = writeln!(stdout, "{}", properties::printable::printable(&out)).and_then(|()| stdout.flush());
            // An interrupted grading, its report written, ends by its signal.
            #[cfg(unix)]
            if let Some(signal) = properties::process::interrupt::received() {
                properties::process::interrupt::end_by(signal);
            }
            match written {
                Ok(()) => ExitCode::SUCCESS,
                Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::from(141),
                Err(e) => {
                    eprintln!("error: cannot write the output: {e}");
                    ExitCode::from(2)
                }
            }
        }
        Err(e) => {
            eprintln!("error: {}", properties::printable::printable(&e));
            ExitCode::from(2)
        }
    }
}

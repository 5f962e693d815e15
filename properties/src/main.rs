//! `midterm`: the project's command line.
//!
//! ```text
//! midterm                          # the main job (for now: the full Exercise 1 solution)
//! midterm exam ex1 [--fixture F] [--json]
//! midterm eval < input.json        # M, c, g, τ, J, S, Ṁ of a robot at states (oracle::eval)
//! ```

use clap::{Parser, Subcommand, ValueEnum};
use oracle::exam::ex1;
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
    /// Solve an exercise of the exam from its fixture (or another fixture of the same schema).
    Exam {
        exercise: Exercise,
        /// A fixture file of the exercise's schema (default: the exam's own, in fixtures/).
        #[arg(long)]
        fixture: Option<PathBuf>,
        /// Print every quantity as JSON (matrices as arrays of rows).
        #[arg(long)]
        json: bool,
    },
    /// Evaluate the dynamics of a robot at given states: one JSON document on stdin
    /// (`{"robot": …, "states": […]}`), one on stdout (`{"results": […], "warnings": […]}`);
    /// see `oracle::eval` for the schema.
    Eval,
}

#[derive(Clone, Copy, ValueEnum)]
enum Exercise {
    Ex1,
}

fn run(cli: Cli) -> Result<String, String> {
    oracle::init();
    let (exercise, fixture, json) = match cli.command {
        None => (Exercise::Ex1, None, false),
        Some(Command::Exam { exercise, fixture, json }) => (exercise, fixture, json),
        Some(Command::Eval) => return eval(),
    };
    match exercise {
        Exercise::Ex1 => {
            let f = match fixture {
                Some(path) => {
                    let text = std::fs::read_to_string(&path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
                    ex1::Ex1Fixture::from_toml(&path.display().to_string(), &text)
                }
                None => ex1::Ex1Fixture::exam(),
            }
            .map_err(|e| e.to_string())?;
            let solution = ex1::solve(&f).map_err(|e| format!("exercise 1 has no solution for this fixture: {e}"))?;
            let answers = solution.answers();
            Ok(if json {
                serde_json::to_string_pretty(&answers.to_json()).expect("answers serialise")
            } else {
                format!("Exercise 1 — Projected Gradient and Task Priority for a planar {}R arm\n\n{}", f.robot.link_lengths.len(), answers.to_text())
            })
        }
    }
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
            println!("{out}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}

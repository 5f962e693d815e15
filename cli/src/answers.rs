//! `midterm answers check FILE [--json] [--results results.json] [--seed N]`: grade an
//! answer file of formulas (see `properties::answers`) — per deliverable, pass or fail with
//! the feedback — as the same Report (table, Gradescope export) as code grading.

use clap::{Args, Subcommand};
use properties::config::Seed;
use properties::grade::Report;
use std::path::PathBuf;

/// `midterm answers …`
#[derive(Args)]
pub struct AnswersArgs {
    #[command(subcommand)]
    command: AnswersCommand,
}

#[derive(Subcommand)]
enum AnswersCommand {
    /// Grade an answer file (TOML, one formula per deliverable): pass or fail per deliverable,
    /// with the point of difference and the term at fault.
    Check {
        /// The answer file (e.g. fixtures/answers/correct.toml).
        file: PathBuf,
        /// Print the result as JSON.
        #[arg(long)]
        json: bool,
        /// Also write Gradescope's results.json here.
        #[arg(long)]
        results: Option<PathBuf>,
        /// The seed of the random points (default: MIDTERM_SEED, else the exam's date).
        #[arg(long)]
        seed: Option<u64>,
    },
}

/// The report as JSON: score and one object per deliverable.
pub fn to_json(file: &str, report: &Report) -> serde_json::Value {
    let deliverables: Vec<serde_json::Value> = report
        .results
        .iter()
        .map(|r| {
            serde_json::json!({
                "name": r.name,
                "status": r.status.as_str(),
                "points": r.points,
                "max_points": r.max_points,
                "claim": r.claim,
                "feedback": r.message,
                "point": r.counterexample,
            })
        })
        .collect();
    serde_json::json!({ "file": file, "score": report.score(), "max_score": report.max_score(), "seed": report.seed.value, "deliverables": deliverables })
}

/// Runs the subcommand.
pub fn command(args: AnswersArgs) -> Result<String, String> {
    match args.command {
        AnswersCommand::Check { file, json, results, seed } => {
            // MIDTERM_TOLERANCE scales every comparison: refused here if invalid, as `grade` does.
            properties::config::tolerance_factor().map_err(|e| e.to_string())?;
            let seed = match seed {
                Some(n) => Seed::number(n),
                None => Seed::from_env().map_err(|e| e.to_string())?,
            };
            let report = properties::answers::check_path(&file, &seed).map_err(|e| e.to_string())?;
            if let Some(path) = results {
                let text = serde_json::to_string_pretty(&report.to_gradescope()).map_err(|e| e.to_string())?;
                std::fs::write(&path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
            }
            if json {
                serde_json::to_string_pretty(&to_json(&file.display().to_string(), &report)).map_err(|e| e.to_string())
            } else {
                Ok(report.to_table())
            }
        }
    }
}

//! Gradescope: the autograder zip, and the grading of one submission in its container.
//!
//! Sources: Gradescope's autograder documentation (<https://gradescope-autograders.readthedocs.io/en/latest/>,
//! from github.com/gradescope/autograder_samples, `docs/`): "Autograder Specifications"
//! (`specs.md`: the zip holds `setup.sh` and `run_autograder` at its root; the "File
//! hierarchy" `/autograder/source`, `/autograder/submission`,
//! `/autograder/results/results.json`; the "Output format", checked by
//! `fixtures/gradescope-results.schema.json`), "Submission Metadata"
//! (`submission_metadata.md`: `/autograder/submission_metadata.json`, its `users[]` with
//! `id`, `email`, `name`), "Base Images" (`base_images.md`: Ubuntu 22.04 by default),
//! "Best Practices" (`best_practices.md`: timeouts, compiler errors shown, a results.json
//! even if the autograder fails) and "Troubleshooting" (`troubleshooting.md`: a 10-minute
//! default timeout, at most 40; half a virtual CPU by default).
//!
//! The zip:
//!
//! ```text
//! setup.sh           installs python3 (and, for a source bundle, Rust), builds midterm and
//!                    warms the Rust runners' target folder (`midterm autograder warm`)
//! run_autograder     `midterm autograder run gradescope` with the bundle's grading options
//! points.toml        points and visibility of every check
//! README.md          how the bundle was made
//! harness/…          the harness's sources (a source bundle), built by setup.sh
//! bin/midterm        a prebuilt midterm (a bundle made with --binary)
//! ```

use super::bundle::{self, File};
use super::{find_handin, student_id, BundleOptions, Job};
use crate::class::GradingOptions;
use clap::Args;
use std::path::{Path, PathBuf};

const SETUP: &str = include_str!("templates/gradescope/setup.sh");
const RUN_AUTOGRADER: &str = include_str!("templates/gradescope/run_autograder");

/// The options of `midterm autograder gradescope`.
#[derive(Args)]
pub struct BundleArgs {
    /// The zip to write.
    #[arg(long)]
    out: PathBuf,
    #[command(flatten)]
    options: BundleOptions,
}

/// `midterm autograder gradescope`: writes the zip.
pub fn bundle(args: BundleArgs) -> Result<String, String> {
    let o = &args.options;
    let version = env!("CARGO_PKG_VERSION");
    let run_args = o.run_arguments()?;
    let values = [("VERSION", version), ("MODE", o.mode()), ("RUST_TOOLCHAIN", o.rust_toolchain.as_str()), ("GRADING_ARGS", &run_args)];
    let mut files = vec![
        File::script("setup.sh", &super::render("setup.sh", SETUP, &values)),
        File::script("run_autograder", &super::render("run_autograder", RUN_AUTOGRADER, &values)),
        File::text("points.toml", &o.points_text()?),
    ];
    let contents = match &o.binary {
        Some(path) => {
            files.push(bundle::binary(path, "bin/midterm")?);
            "bin/midterm, a prebuilt midterm (programs only: Python, submission.toml)".to_string()
        }
        None => {
            let sources = bundle::sources(&crate::class::harness_root(), "harness/")?;
            let n = sources.len();
            files.extend(sources);
            format!("harness/, the harness's sources ({n} files), built by setup.sh with Rust {}", o.rust_toolchain)
        }
    };
    files.push(File::text("README.md", &readme(&contents, &run_args)));
    bundle::write_zip(&args.out, &files)?;
    Ok(format!(
        "wrote {} ({} files): setup.sh, run_autograder, points.toml, README.md and {contents}.\nUpload it on the assignment's Configure Autograder page (Ubuntu 22.04 base image).",
        args.out.display(),
        files.len()
    ))
}

fn readme(contents: &str, run_args: &str) -> String {
    format!(
        "# Gradescope autograder of the Robotics 2 midterm\n\n\
         Made by `midterm autograder gradescope` (midterm {}). Upload this zip on the assignment's\n\
         Configure Autograder page (base image: Ubuntu 22.04). It holds setup.sh, run_autograder,\n\
         points.toml (points and visibility of every check) and {contents}.\n\n\
         Each submission is graded by `midterm autograder run gradescope {run_args}`: the hand-in\n\
         in /autograder/submission (a Python program, a Rust crate or a submission.toml), seeded\n\
         by the Gradescope user id(s) of submission_metadata.json, into\n\
         /autograder/results/results.json. The full report goes to the instructors' stdout.\n\
         Keep the assignment's timeout above the hand-in budget plus a Rust build.\n",
        env!("CARGO_PKG_VERSION")
    )
}

/// The student id of a submission: the ids of its Gradescope users (sorted, joined by `+`
/// for a group), from `submission_metadata.json`.
fn metadata_id(path: &Path) -> Option<(String, String)> {
    let metadata: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(path).ok()?).ok()?;
    let mut ids: Vec<String> = metadata["users"]
        .as_array()?
        .iter()
        .filter_map(|u| match &u["id"] {
            serde_json::Value::Number(n) => Some(n.to_string()),
            serde_json::Value::String(s) if !s.trim().is_empty() => Some(s.trim().to_string()),
            _ => None,
        })
        .collect();
    ids.sort();
    ids.dedup();
    (!ids.is_empty()).then(|| (ids.join("+"), "submission_metadata.json users[].id".to_string()))
}

/// `midterm autograder run gradescope`: grades `/autograder/submission` into
/// `/autograder/results/results.json` (under `root`).
pub fn run(root: &Path, options: GradingOptions) -> Result<String, String> {
    let autograder = root.join("autograder");
    let results = autograder.join("results/results.json");
    match grade(&autograder, options) {
        Ok((json, report)) => {
            super::write_file(&results, &serde_json::to_string_pretty(&json).expect("JSON serialises"))?;
            Ok(report)
        }
        Err(why) => {
            // Nothing could be graded (no grader): a results.json all the same, with why.
            let json = serde_json::json!({
                "score": 0.0,
                "output": format!("The autograder could not grade this submission: {why}"),
                "output_format": "text",
                "stdout_visibility": "hidden",
            });
            super::write_file(&results, &serde_json::to_string_pretty(&json).expect("JSON serialises"))?;
            Err(why)
        }
    }
}

/// The results of the submission, and the report for the instructors' stdout.
fn grade(autograder: &Path, options: GradingOptions) -> Result<(serde_json::Value, String), String> {
    let job = Job::new(options, &autograder.join("midterm-work"))?;
    let platform_id = metadata_id(&autograder.join("submission_metadata.json"));
    let found = find_handin(&autograder.join("submission"), &job.work);
    let manifest = found.as_ref().ok().and_then(super::manifest_id);
    let (id, identity) = student_id(platform_id, manifest, "gradescope");
    let seed = properties::config::Seed::from_id(&id)?;
    let about = |what: &str| format!("{what}; cases drawn for student id {id:?} ({}).", identity.describe());
    let graded = found.and_then(|mut handin| {
        handin.id = id.clone();
        let (record, dir) = job.grade(&handin)?;
        Ok((handin, record, dir))
    });
    match graded {
        Ok((handin, record, dir)) => {
            let mut json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("results.json")).map_err(|e| format!("cannot read the results: {e}"))?).map_err(|e| format!("the results are not JSON: {e}"))?;
            let head = about(&format!("Graded {}: {}", super::describe(&handin), super::outcome(&record, &job.options)));
            json["output"] = format!("{head}\n{}", json["output"].as_str().unwrap_or_default()).into();
            let report = std::fs::read_to_string(dir.join("report.txt")).unwrap_or_default();
            Ok((json, format!("{head}\n{report}")))
        }
        Err(why) => {
            // The submission cannot be graded (none, of no known kind, Rust without a
            // toolchain): every check errored with why, so the student sees the total.
            let mut json = job.grader.everything_errored(&seed, &why).to_gradescope();
            let head = about(&format!("Not graded: {why}"));
            json["output"] = format!("{head}\n{}", json["output"].as_str().unwrap_or_default()).into();
            Ok((json, head))
        }
    }
}

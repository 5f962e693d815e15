//! `midterm grade`: a bundled submission or a child process, graded by every check.

use clap::ValueEnum;
use std::path::PathBuf;

#[derive(Clone, Copy, ValueEnum)]
pub enum Bundled {
    /// The typical student: realistic mistakes, partial credit.
    Student,
    /// The oracle itself: 100 %.
    Oracle,
    /// An independent correct implementation (other routes, another parametrization): 100 %.
    Independent,
}

/// What to grade: a bundled submission or a child process.
pub enum Target {
    Bundled(Bundled),
    Process { cmd: String, timeout: f64 },
}

pub fn grade(target: Target, results: Option<PathBuf>, seed: Option<u64>, points: Option<PathBuf>, figures: Option<PathBuf>, budget: Option<f64>) -> Result<String, String> {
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


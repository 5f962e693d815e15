//! `midterm grade`: a bundled submission or a child process, graded by every check.

use clap::{Args, ValueEnum};
use properties::config::Seed;
use properties::grade::{self, Points, Progress, Settings, Shared};
use std::path::{Path, PathBuf};
use std::time::Duration;

#[derive(Clone, Copy, ValueEnum)]
pub enum Bundled {
    /// The typical student: realistic mistakes, partial credit.
    Student,
    /// The oracle itself: 100 %.
    Oracle,
    /// An independent correct implementation (other routes, another parametrization): 100 %.
    Independent,
}

/// The options of `midterm grade`.
#[derive(Args, Default)]
pub struct GradeArgs {
    /// Which bundled submission (default: the typical student).
    #[arg(long, value_enum)]
    submission: Option<Bundled>,
    /// Grade a child process speaking the protocol (run by `sh -c`) instead of a bundled
    /// submission.
    #[arg(long, conflicts_with = "submission")]
    cmd: Option<String>,
    /// Also write Gradescope's results.json here.
    #[arg(long)]
    results: Option<PathBuf>,
    /// RNG seed of the checks, an integer (default: MIDTERM_SEED or 20240424).
    #[arg(long, conflicts_with = "seed_from")]
    seed: Option<u64>,
    /// Derive the seed from this text, e.g. a student id, by the 64-bit FNV-1a hash of its
    /// UTF-8 bytes (documented in the README): each student gets other cases, and a
    /// regrade the same ones.
    #[arg(long, value_name = "ID")]
    seed_from: Option<String>,
    /// Points file (default: MIDTERM_POINTS or fixtures/points.toml).
    #[arg(long)]
    points: Option<PathBuf>,
    /// Write an SVG drawing of every failing planar counterexample into this folder.
    #[arg(long)]
    figures: Option<PathBuf>,
    /// Per-request timeout of the child process, in seconds.
    #[arg(long, default_value_t = 10.0)]
    timeout: f64,
    /// Time budget of one check at case scale 1, in seconds (default 20 in process, 300
    /// with --cmd, where every call is a round trip); multiplied by MIDTERM_CASE_SCALE when
    /// that exceeds 1.
    #[arg(long)]
    budget: Option<f64>,
    /// Run the child in the sandbox (as `grade-class` does): it reads the system and the
    /// current folder, writes only its own scratch folder, has no network, and runs under
    /// limits; see `midterm sandbox check`.
    #[arg(long, requires = "cmd")]
    sandbox: bool,
    /// The sandbox as `grade-class` probed it (internal).
    #[arg(long, hide = true, requires = "cmd", conflicts_with = "sandbox")]
    sandbox_config: Option<PathBuf>,
    /// The job whose unprivileged user runs the child (internal).
    #[arg(long, hide = true, default_value_t = 0)]
    sandbox_slot: u32,
}

pub(crate) fn seconds(option: &str, value: f64) -> Result<Duration, String> {
    if value > 0.0 && value.is_finite() && value <= 1e6 {
        Ok(Duration::from_secs_f64(value))
    } else {
        Err(format!("{option} must be a number of seconds in (0, 1e6], got {}", oracle::error::short(value)))
    }
}

/// Fails unless `path` can be written: checked before grading, so that a long run does
/// not end in an error.
fn writable_file(path: &Path) -> Result<(), String> {
    let existed = path.exists();
    std::fs::OpenOptions::new().append(true).create(true).open(path).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    if !existed {
        let _ = std::fs::remove_file(path);
    }
    Ok(())
}

fn writable_dir(dir: &Path) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let probe = dir.join(".midterm-write-probe");
    std::fs::write(&probe, b"").map_err(|e| format!("cannot write into {}: {e}", dir.display()))?;
    let _ = std::fs::remove_file(probe);
    Ok(())
}

/// The child started by the sandbox's launcher: its program `sh -c COMMAND` reads and
/// executes the system and the current folder (the hand-in), and writes only its own
/// folder, which becomes its user's.
fn sandboxed(child: properties::process::client::ProcessSubmission, config: crate::sandbox::SandboxConfig, slot: u32) -> Result<properties::process::client::ProcessSubmission, String> {
    let handin = std::env::current_dir().map_err(|e| format!("cannot read the current folder: {e}"))?;
    sandbox::scratch_dir(child.workdir(), config.user(slot)).map_err(|e| format!("cannot prepare {}: {e}", child.workdir().display()))?;
    let launcher = crate::sandbox::launcher(false)?;
    let spawn = move |command: &str, workdir: &Path| launcher.command(&config.program_policy(slot, command, &handin, workdir));
    Ok(child.with_spawner(std::sync::Arc::new(spawn)))
}

pub fn grade(args: GradeArgs) -> Result<String, String> {
    use std::io::{IsTerminal, Write};
    let points = match &args.points {
        Some(p) => Points::read(p)?,
        None => Points::default_file()?,
    };
    let mut settings = Settings::from_env()?;
    if let Some(seed) = args.seed {
        settings.seed = Seed::number(seed);
    }
    if let Some(id) = &args.seed_from {
        settings.seed = Seed::from_id(id)?;
    }
    let budget = args.budget.unwrap_or(if args.cmd.is_some() { 300.0 } else { 20.0 });
    settings.time_budget = seconds("--budget", budget)?;
    if let Some(path) = &args.results {
        writable_file(path)?;
    }
    if let Some(dir) = &args.figures {
        writable_dir(dir)?;
    }
    // Ctrl-C, SIGTERM or SIGHUP: the checks done so far are reported, then the program
    // ends by the signal (see `main`).
    #[cfg(unix)]
    {
        settings.stop = Some(properties::process::interrupt::stop_on_signal());
    }
    let mut process = None;
    let (name, sub): (String, Shared) = match (&args.cmd, args.submission.unwrap_or(Bundled::Student)) {
        (Some(cmd), _) => {
            let timeout = seconds("--timeout", args.timeout)?;
            // Every process below the harness is the child's: orphans come back to be killed.
            #[cfg(unix)]
            properties::process::reaper::adopt_orphans();
            let mut child = properties::process::client::ProcessSubmission::new(cmd, timeout)?;
            let config = match (&args.sandbox_config, args.sandbox) {
                (Some(file), _) => Some(crate::sandbox::SandboxConfig::read(file)?),
                (None, true) => crate::sandbox::SandboxConfig::probe(&crate::sandbox::SandboxArgs::default(), (budget * 48.0) as u64)?,
                (None, false) => None,
            };
            if let Some(config) = config {
                child = sandboxed(child, config, args.sandbox_slot)?;
            }
            let child = std::sync::Arc::new(child);
            // A child that cannot answer at all is not graded: every check errors at once.
            match child.probe() {
                Err(_) if settings.stop.is_some_and(|s| s.load(std::sync::atomic::Ordering::SeqCst)) => {}
                Err(why) => {
                    let _ = writeln!(std::io::stderr(), "{}\nEvery check is reported as errored.", properties::printable::printable(&why));
                }
                Ok(()) => {}
            }
            process = Some(child.clone());
            (format!("process `{cmd}`"), child)
        }
        (None, Bundled::Student) => ("typical student".into(), std::sync::Arc::new(properties::submissions::student::TypicalStudent)),
        (None, Bundled::Oracle) => ("oracle".into(), std::sync::Arc::new(properties::submissions::Oracle)),
        (None, Bundled::Independent) => ("independent".into(), std::sync::Arc::new(properties::submissions::Independent)),
    };
    // The submission's panics are reported as results; keep their noise off the terminal.
    std::panic::set_hook(Box::new(|_| {}));
    let interactive = std::io::stderr().is_terminal();
    // Progress never fails the run (a terminal gone with SIGHUP refuses writes).
    let mut err = std::io::stderr();
    let report = grade::grade(&sub, &settings, &points, |progress| {
        let _ = match progress {
            Progress::Started { index, total, check } if interactive => write!(err, "\r\x1b[2Kgrading: {index}/{total} {}", check.name),
            Progress::Finished { index, total, .. } if interactive && index + 1 == total => writeln!(err, "\r\x1b[2Kgrading: {total}/{total}"),
            // In a log, one line per finished check.
            Progress::Finished { index, total, result } if !interactive => {
                writeln!(err, "[{}/{total}] {} {} ({:.1} / {:.1}, {:.2} s)", index + 1, result.name, result.status.as_str(), result.points, result.max_points, result.duration.as_secs_f64())
            }
            _ => Ok(()),
        };
    });
    let _ = std::panic::take_hook();
    // A check abandoned past its budget may still hold the child: stop it now, with all
    // it started, and remove its folder.
    if let Some(child) = &process {
        child.shutdown();
    }
    if let Some(why) = &report.incomplete {
        let _ = writeln!(std::io::stderr(), "{why}: the report covers the checks done so far");
    }
    if let Some(dir) = &args.figures {
        for r in report.results.iter() {
            if let Some(svg) = &r.figure {
                let path = dir.join(format!("{}.svg", r.name));
                std::fs::write(&path, svg).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
            }
        }
    }
    // Debugging output on stdout costs no point, but is said, in the report and the results.
    let warning = process.as_ref().and_then(|child| child.warnings());
    if let Some(path) = &args.results {
        let mut gradescope = report.to_gradescope();
        if let Some(warning) = &warning {
            gradescope["output"] = format!("{warning}\n{}", gradescope["output"].as_str().unwrap_or_default()).into();
            gradescope["extra_data"]["warnings"] = serde_json::json!([warning]);
        }
        let json = serde_json::to_string_pretty(&gradescope).expect("report serialises");
        // Whole or not at all: a reader never sees half a file.
        let tmp = path.with_extension(format!("tmp-{}", std::process::id()));
        std::fs::write(&tmp, json).and_then(|()| std::fs::rename(&tmp, path)).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    }
    let run_as = match &process {
        Some(child) if Some(child.command()) != args.cmd.as_deref() => format!("run as `{}` (relative paths made absolute)\n", child.command()),
        _ => String::new(),
    };
    let warning = warning.map_or(String::new(), |w| format!("\n{w}\n"));
    Ok(format!("Grading the {name} submission\n{run_as}\n{}{warning}", report.to_table()))
}

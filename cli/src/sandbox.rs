//! The sandbox of every hand-in (`midterm-sandbox`): the options of `grade-class` and the
//! bundles, the probe of what this machine provides, the policy of a hand-in's program and
//! of a Rust hand-in's build, and `midterm sandbox check`.
//!
//! The grader probes the machine once; every launch then requires exactly the layers found,
//! so a record's list of layers is what held for that hand-in. With no file isolation at
//! all (no Landlock, and not root, so no unprivileged user) grading is refused unless
//! `--no-sandbox` says the hand-ins are trusted.

use clap::{Args, Subcommand};
use sandbox::{Ids, Launcher, Layer, Limits, Paths, Policy};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// `midterm sandbox …`.
#[derive(Subcommand)]
pub enum SandboxCommand {
    /// Print which layers of the sandbox this machine provides, and why the others are
    /// missing; exits 1 where hand-ins could not be graded without `--no-sandbox`.
    Check {
        #[command(flatten)]
        options: SandboxArgs,
    },
    /// The launcher (internal): applies the policy in MIDTERM_SANDBOX_POLICY, then
    /// executes its program.
    #[command(hide = true)]
    Exec,
    /// The launcher's probe (internal): applies what it can and reports it as JSON.
    #[command(hide = true)]
    Probe,
}

/// How hand-ins are sandboxed (`grade-class`, `autograder`, `sandbox check`).
#[derive(Args, Clone, Debug, PartialEq)]
pub struct SandboxArgs {
    /// Run the hand-ins without a sandbox, as you, with your files and network (trusted
    /// hand-ins only).
    #[arg(long)]
    pub no_sandbox: bool,
    /// When the grader runs as root, hand-ins run as this user and group id plus the job's
    /// number (job 0 as 60000, job 1 as 60001, …), never as root.
    #[arg(long, default_value_t = 60000, value_name = "UID")]
    pub sandbox_uid: u32,
    /// A folder the hand-ins may also read and execute (an interpreter outside /usr, say);
    /// repeat for several.
    #[arg(long = "sandbox-allow", value_name = "DIR")]
    pub sandbox_allow: Vec<PathBuf>,
    /// Memory of each process of a hand-in (heap and anonymous mappings), in MiB.
    #[arg(long, default_value_t = 1024, value_name = "MIB")]
    pub memory_limit: u64,
    /// Processes and threads of a hand-in.
    #[arg(long, default_value_t = 128, value_name = "N")]
    pub process_limit: u64,
    /// The largest file a hand-in may write, in MiB.
    #[arg(long, default_value_t = 64, value_name = "MIB")]
    pub file_size_limit: u64,
    /// Open files of each process of a hand-in.
    #[arg(long, default_value_t = 256, value_name = "N")]
    pub open_files_limit: u64,
    /// Size of a hand-in's scratch folder (its HOME and TMPDIR), in MiB.
    #[arg(long, default_value_t = 256, value_name = "MIB")]
    pub scratch_limit: u64,
}

impl Default for SandboxArgs {
    fn default() -> Self {
        SandboxArgs { no_sandbox: false, sandbox_uid: 60000, sandbox_allow: Vec::new(), memory_limit: 1024, process_limit: 128, file_size_limit: 64, open_files_limit: 256, scratch_limit: 256 }
    }
}

impl SandboxArgs {
    /// A hand-in program's limits, with `cpu_seconds` of CPU per process.
    pub fn limits(&self, cpu_seconds: u64) -> Result<Limits, String> {
        let mib = |name: &str, v: u64| if (1..=1 << 20).contains(&v) { Ok(v << 20) } else { Err(format!("{name} must be between 1 and 1048576 MiB, got {v}")) };
        let count = |name: &str, v: u64| if (1..=1 << 20).contains(&v) { Ok(v) } else { Err(format!("{name} must be between 1 and 1048576, got {v}")) };
        Ok(Limits {
            memory_bytes: mib("--memory-limit", self.memory_limit)?,
            cpu_seconds,
            processes: count("--process-limit", self.process_limit)?,
            file_size_bytes: mib("--file-size-limit", self.file_size_limit)?,
            open_files: count("--open-files-limit", self.open_files_limit)?,
            scratch_bytes: mib("--scratch-limit", self.scratch_limit)?,
        })
    }
}

/// The sandbox of a grading run, as `grade-class` hands it to each `midterm grade` child
/// (`--sandbox-config FILE --sandbox-slot N`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SandboxConfig {
    /// The layers every launch must apply (what the probe found).
    pub require: Vec<Layer>,
    /// The unprivileged user of job 0 (job k: `uid_base + k`), used when the grader is root.
    pub uid_base: u32,
    /// Extra folders to read and execute.
    pub allow: Vec<PathBuf>,
    /// A hand-in program's limits.
    pub limits: Limits,
    /// Why layers are missing, from the probe (for the report).
    pub missing: Vec<(Layer, String)>,
}

/// The folders of one sandboxed build.
#[derive(Clone, Copy, Debug)]
pub struct BuildPaths<'a> {
    /// Read only: the staged hand-in, the contract's sources, the vendored crates.
    pub read: &'a [&'a Path],
    /// Read and write besides the target: the runner's crate (cargo completes its lock file).
    pub write: &'a [&'a Path],
    /// The build's own target folder (a copy of the class's warm one).
    pub target: &'a Path,
    /// HOME, TMPDIR and CARGO_HOME.
    pub scratch: &'a Path,
}

/// `midterm sandbox exec` or `probe` of this executable.
pub fn launcher(probe: bool) -> Result<Launcher, String> {
    let program = std::env::current_exe().map_err(|e| format!("cannot find midterm itself: {e}"))?;
    Ok(Launcher { program, args: vec!["sandbox".into(), if probe { "probe" } else { "exec" }.into()] })
}

/// The grader's own executable, and every `midterm` on the grader's `PATH` (an installed
/// copy in `/usr/local/bin`): never readable or executable by a hand-in, even inside the
/// system's folders.
fn graders() -> Vec<PathBuf> {
    let mut found: Vec<PathBuf> = std::env::current_exe().ok().and_then(|p| p.canonicalize().ok()).into_iter().collect();
    for dir in std::env::split_paths(&std::env::var_os("PATH").unwrap_or_default()) {
        for name in ["midterm", "midterm-harness"] {
            let path = dir.join(name);
            for candidate in [path.clone(), path.canonicalize().unwrap_or(path)] {
                if candidate.is_file() && !found.contains(&candidate) {
                    found.push(candidate);
                }
            }
        }
    }
    found
}

/// The first line of a file's contents, where the path is named and the content is not.
fn io_error(what: &Path, e: std::io::Error) -> String {
    format!("{}: {e}", what.display())
}

impl SandboxConfig {
    /// Probes this machine with `args`' policy: `None` with `--no-sandbox`; an error where
    /// there would be no file isolation at all.
    pub fn probe(args: &SandboxArgs, cpu_seconds: u64) -> Result<Option<SandboxConfig>, String> {
        if args.no_sandbox {
            return Ok(None);
        }
        let limits = args.limits(cpu_seconds)?;
        for dir in &args.sandbox_allow {
            if !dir.is_dir() {
                return Err(format!("--sandbox-allow {}: not a folder", dir.display()));
            }
        }
        let mut config = SandboxConfig { require: Layer::ALL.to_vec(), uid_base: args.sandbox_uid, allow: args.sandbox_allow.clone(), limits, missing: Vec::new() };
        let applied = config.run_probe()?;
        if !applied.layers.contains(&Layer::LandlockFiles) && !applied.layers.contains(&Layer::UnprivilegedUser) {
            let why = applied.missing.get(&Layer::LandlockFiles).cloned().unwrap_or_default();
            return Err(format!(
                "this machine gives hand-ins no file isolation: no Landlock ({why}) and the grader is not root (so hand-ins cannot run as another user). \
                 A hand-in could read its classmates' work and write their results. Grade on a machine with Landlock (Linux 5.13 or newer) or as root, \
                 or pass --no-sandbox if every hand-in is trusted; `midterm sandbox check` shows what is there"
            ));
        }
        config.require = applied.layers;
        config.missing = applied.missing.into_iter().collect();
        Ok(Some(config))
    }

    #[cfg(target_os = "linux")]
    fn run_probe(&self) -> Result<sandbox::Applied, String> {
        let scratch = std::env::temp_dir().join(format!("midterm-sandbox-probe-{}", std::process::id()));
        let user = self.user(0);
        sandbox::scratch_dir(&scratch, user).map_err(|e| io_error(&scratch, e))?;
        let mut policy = self.program_policy(0, "true", &scratch, &scratch);
        policy.require = Layer::ALL.to_vec();
        let applied = sandbox::probe(&launcher(true)?, &policy).map_err(|e| e.to_string());
        let _ = std::fs::remove_dir_all(&scratch);
        applied
    }

    #[cfg(not(target_os = "linux"))]
    fn run_probe(&self) -> Result<sandbox::Applied, String> {
        Err(sandbox::SandboxError::Unsupported.to_string())
    }

    /// The unprivileged user of job `slot`, when the grader is root.
    pub fn user(&self, slot: u32) -> Option<Ids> {
        let id = self.uid_base.checked_add(slot)?;
        sandbox::is_root().then_some(Ids { uid: id, gid: id })
    }

    /// The `PATH` of a hand-in: the grader's entries that lie in folders it may execute,
    /// else the system's.
    fn path(&self, read_exec: &[PathBuf]) -> String {
        let grader = std::env::var_os("PATH").unwrap_or_default();
        let mut kept: Vec<String> = Vec::new();
        for dir in std::env::split_paths(&grader) {
            let Some(text) = dir.to_str() else { continue };
            if dir.is_absolute() && read_exec.iter().any(|root| dir.starts_with(root)) && !kept.iter().any(|k| k == text) {
                kept.push(text.to_string());
            }
        }
        if kept.is_empty() {
            "/usr/local/bin:/usr/bin:/bin".into()
        } else {
            kept.join(":")
        }
    }

    /// The policy of a hand-in's program: `sh -c COMMAND` in its scratch folder, reading and
    /// executing the system and `handin`, writing only `scratch`.
    pub fn program_policy(&self, slot: u32, command: &str, handin: &Path, scratch: &Path) -> Policy {
        let mut paths = Paths::system();
        paths.read_exec.extend(self.allow.iter().cloned());
        for grader in graders() {
            paths.exclude(&grader);
        }
        paths.read_exec.push(handin.to_path_buf());
        paths.read_write.push(scratch.to_path_buf());
        let env = [
            ("PATH".to_string(), self.path(&paths.read_exec)),
            ("HOME".to_string(), scratch.display().to_string()),
            ("TMPDIR".to_string(), scratch.join("tmp").display().to_string()),
            ("LANG".to_string(), "C.UTF-8".to_string()),
        ]
        .into_iter()
        .collect();
        Policy {
            program: "sh".into(),
            args: vec!["-c".into(), command.into()],
            cwd: scratch.to_path_buf(),
            env,
            paths,
            scratch: scratch.to_path_buf(),
            limits: self.limits,
            user: self.user(slot),
            expose: Vec::new(),
            require: self.require.clone(),
        }
    }

    /// The policy of a Rust hand-in's build: `cargo ARGS` of the toolchain, offline, reading
    /// and executing the system and the toolchain, reading `read` (the runner, the staged
    /// hand-in, the contract's sources, the vendored crates), writing only `target` and
    /// `scratch`. When the grader is root and the toolchain or a read folder lies where the
    /// hand-in's user cannot reach it (under `/root`), it is exposed at its own path.
    pub fn build_policy(&self, slot: u32, toolchain: &crate::class::toolchain::Toolchain, args: &[String], build: BuildPaths<'_>) -> Policy {
        let user = self.user(slot);
        let sysroot = toolchain.sysroot.clone();
        let (cargo, rustc) = (toolchain.cargo.clone(), toolchain.rustc.clone());
        // Where the unprivileged user is shut out (a toolchain under /root): exposed as is.
        let expose: Vec<PathBuf> = std::iter::once(sysroot.clone()).chain(build.read.iter().map(|p| p.to_path_buf())).filter(|p| user.is_some_and(|ids| sandbox::shut_out(p, ids).is_some())).collect();
        let mut paths = Paths::system();
        for grader in graders() {
            paths.exclude(&grader);
        }
        paths.read_exec.push(sysroot.clone());
        paths.read.extend(build.read.iter().map(|p| p.to_path_buf()));
        paths.read_write.extend([build.target.to_path_buf(), build.scratch.to_path_buf()]);
        paths.read_write.extend(build.write.iter().map(|p| p.to_path_buf()));
        let env = [
            ("PATH".to_string(), format!("{}:/usr/local/bin:/usr/bin:/bin", sysroot.join("bin").display())),
            ("HOME".to_string(), build.scratch.display().to_string()),
            ("TMPDIR".to_string(), build.scratch.join("tmp").display().to_string()),
            ("CARGO_HOME".to_string(), build.scratch.join("cargo").display().to_string()),
            ("RUSTC".to_string(), rustc.display().to_string()),
            ("CARGO_NET_OFFLINE".to_string(), "true".to_string()),
            ("CARGO_TERM_COLOR".to_string(), "never".to_string()),
            ("LANG".to_string(), "C.UTF-8".to_string()),
        ]
        .into_iter()
        .collect();
        let mut limits = Limits::build();
        // The course's file-size limit still bounds what a build script writes at once.
        limits.file_size_bytes = limits.file_size_bytes.max(self.limits.file_size_bytes);
        Policy {
            program: cargo.display().to_string(),
            args: args.to_vec(),
            cwd: build.scratch.to_path_buf(),
            env,
            paths,
            scratch: build.scratch.to_path_buf(),
            limits,
            user,
            expose,
            require: self.require.clone(),
        }
    }

    /// Writes the configuration for `midterm grade --sandbox-config`.
    pub fn write(&self, path: &Path) -> Result<(), String> {
        std::fs::write(path, serde_json::to_string_pretty(self).expect("a config serialises")).map_err(|e| format!("cannot write {}: {e}", path.display()))
    }

    /// Reads what [`SandboxConfig::write`] wrote.
    pub fn read(path: &Path) -> Result<SandboxConfig, String> {
        let text = std::fs::read_to_string(path).map_err(|e| io_error(path, e))?;
        serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))
    }

    /// The layers, as records and reports list them.
    pub fn layer_names(&self) -> Vec<String> {
        self.require.iter().map(|l| l.name().to_string()).collect()
    }
}

/// `midterm sandbox check`.
pub fn command(command: SandboxCommand) -> Result<String, String> {
    match command {
        // Handled in `main` before anything else runs (the launcher must stay single-threaded).
        SandboxCommand::Exec | SandboxCommand::Probe => unreachable!("dispatched in main"),
        SandboxCommand::Check { mut options } => {
            options.no_sandbox = false;
            let mut text = format!("The sandbox of hand-ins on this machine ({}):\n", if sandbox::is_root() { "the grader runs as root" } else { "the grader is not root" });
            let config = SandboxConfig { require: Layer::ALL.to_vec(), uid_base: options.sandbox_uid, allow: options.sandbox_allow.clone(), limits: options.limits(900)?, missing: Vec::new() };
            let applied = config.run_probe()?;
            for layer in Layer::ALL {
                let state = match applied.missing.get(&layer) {
                    None => "yes".to_string(),
                    Some(why) => format!("no: {why}"),
                };
                text.push_str(&format!("  {:<18} {:<4} {}\n", layer.name(), if state == "yes" { "yes" } else { "no" }, if state == "yes" { layer.describe().to_string() } else { state[4..].to_string() }));
            }
            if applied.landlock_abi > 0 {
                text.push_str(&format!("Landlock ABI {}.\n", applied.landlock_abi));
            }
            match SandboxConfig::probe(&options, 900) {
                Ok(_) => {
                    text.push_str("Hand-ins can be graded here with these layers.");
                    Ok(text)
                }
                Err(why) => Err(format!("{text}{why}")),
            }
        }
    }
}

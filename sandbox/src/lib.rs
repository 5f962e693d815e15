//! # midterm-sandbox
//!
//! Every process of a hand-in — its program, everything that program starts, and a Rust
//! hand-in's `cargo build` with its build scripts and proc macros — runs inside the layers
//! of a [`Policy`]:
//!
//! | layer | enforces | needs |
//! | --- | --- | --- |
//! | [`Layer::UnprivilegedUser`] | runs as an unprivileged user of its own, not root | the grader runs as root |
//! | [`Layer::Namespaces`] | own user and network namespace: no network, own process count | unprivileged user namespaces |
//! | [`Layer::BoundedScratch`] | HOME and TMPDIR on a size-limited tmpfs | the user namespace |
//! | [`Layer::Limits`] | memory, CPU time, processes, file size, open files; no core dump | — |
//! | [`Layer::Seccomp`] | no socket, ptrace, cross-process memory, io_uring, bpf, perf, keyring | seccomp |
//! | [`Layer::LandlockFiles`] | reads the system and the hand-in, writes only its scratch | Landlock ABI ≥ 1 |
//! | [`Layer::LandlockNetwork`] | no TCP bind or connect | Landlock ABI ≥ 4 |
//! | [`Layer::LandlockScopes`] | no signal to the grader, no abstract unix socket outside | Landlock ABI ≥ 6 |
//!
//! Always: its own session, `no_new_privs`, a clean environment (the policy's only), no
//! descriptor but stdin, stdout and stderr.
//!
//! The grader probes once what the machine provides ([`probe`]), then requires exactly
//! those layers of every launch: [`exec_main`] (the launcher, `midterm sandbox exec`) applies
//! them to itself, in that order, and only then executes the hand-in; a required layer that
//! fails stops the launch with [`LAUNCH_FAILED`], and nothing of the hand-in runs.

#![deny(missing_docs)]

pub mod policy;
#[cfg(target_os = "linux")]
mod launch;
#[cfg(target_os = "linux")]
mod ruleset;
#[cfg(target_os = "linux")]
mod seccomp;

pub use policy::{Ids, Layer, Limits, Paths, Policy};
#[cfg(target_os = "linux")]
pub use launch::Applied;

use std::path::PathBuf;

/// The environment variable that carries the policy (JSON) to the launcher, which removes
/// it before anything else runs.
pub const POLICY_ENV: &str = "MIDTERM_SANDBOX_POLICY";

/// The launcher's exit status when the sandbox could not be set up (nothing of the hand-in
/// ran).
pub const LAUNCH_FAILED: i32 = 125;

/// Why a sandbox could not be probed or started.
#[derive(Debug, thiserror::Error)]
pub enum SandboxError {
    /// The launcher could not run, or said something that is not a probe report.
    #[error("the sandbox probe failed: {0}")]
    Probe(String),
    /// This operating system has no sandbox.
    #[error("the sandbox needs Linux")]
    Unsupported,
}

/// How to start the launcher: a program and the arguments that make it `exec_main` (the
/// CLI's `midterm sandbox exec`).
#[derive(Clone, Debug, PartialEq)]
pub struct Launcher {
    /// The launcher's executable.
    pub program: PathBuf,
    /// The arguments before which nothing else is passed.
    pub args: Vec<String>,
}

impl Launcher {
    /// A command that runs `policy` in the sandbox: the launcher, with the policy in its
    /// environment only.
    pub fn command(&self, policy: &Policy) -> std::process::Command {
        let mut command = std::process::Command::new(&self.program);
        command.args(&self.args).env_clear().env(POLICY_ENV, serde_json::to_string(policy).expect("a policy serialises"));
        command
    }
}

/// The launcher's body: reads the policy from [`POLICY_ENV`], applies it and executes the
/// program. Returns only on failure, with the status to exit with (after printing why on
/// stderr). With `probe`, applies every layer it can and prints the [`Applied`] report as
/// JSON on stdout instead of executing anything.
pub fn exec_main(probe: bool) -> i32 {
    let policy = std::env::var(POLICY_ENV).map_err(|e| format!("{POLICY_ENV}: {e}")).and_then(|text| serde_json::from_str::<Policy>(&text).map_err(|e| format!("{POLICY_ENV}: {e}")));
    // SAFETY: the launcher is single-threaded; nothing reads the environment concurrently.
    unsafe { std::env::remove_var(POLICY_ENV) };
    let policy = match policy {
        Ok(p) => p,
        Err(why) => {
            eprintln!("midterm sandbox: {why}");
            return LAUNCH_FAILED;
        }
    };
    #[cfg(target_os = "linux")]
    {
        if probe {
            return match launch::apply(&policy, launch::Mode::Probe) {
                Ok(applied) => {
                    println!("{}", serde_json::to_string(&applied).expect("a report serialises"));
                    0
                }
                Err(why) => {
                    eprintln!("midterm sandbox: {why}");
                    LAUNCH_FAILED
                }
            };
        }
        eprintln!("midterm sandbox: {}", launch::exec(&policy));
        LAUNCH_FAILED
    }
    #[cfg(not(target_os = "linux"))]
    {
        let _ = (policy, probe);
        eprintln!("midterm sandbox: {}", SandboxError::Unsupported);
        LAUNCH_FAILED
    }
}

/// Runs the launcher in probe mode with `policy`: which layers this machine provides to
/// that policy, and why the others are missing.
#[cfg(target_os = "linux")]
pub fn probe(probe_launcher: &Launcher, policy: &Policy) -> Result<Applied, SandboxError> {
    let out = probe_launcher.command(policy).stdin(std::process::Stdio::null()).output().map_err(|e| SandboxError::Probe(format!("cannot run {}: {e}", probe_launcher.program.display())))?;
    if !out.status.success() {
        return Err(SandboxError::Probe(format!("{} ({})", String::from_utf8_lossy(&out.stderr).trim(), out.status)));
    }
    serde_json::from_slice(&out.stdout).map_err(|e| SandboxError::Probe(format!("unreadable report: {e}")))
}

/// Creates `dir` (mode 0700) for the sandbox's user: owned by `user` when the grader is
/// root, else by the grader.
pub fn scratch_dir(dir: &std::path::Path, user: Option<Ids>) -> std::io::Result<()> {
    use std::os::unix::fs::PermissionsExt;
    std::fs::create_dir_all(dir)?;
    std::fs::set_permissions(dir, std::fs::Permissions::from_mode(0o700))?;
    if let Some(ids) = user.filter(|_| is_root()) {
        std::os::unix::fs::chown(dir, Some(ids.uid), Some(ids.gid))?;
    }
    Ok(())
}

/// The outermost folder above `path` (or `path` itself) that the user `ids` may not
/// search (not its owner, no search bit for others), if any: what [`Policy::expose`] covers.
pub fn shut_out(path: &std::path::Path, ids: Ids) -> Option<std::path::PathBuf> {
    use std::os::unix::fs::MetadataExt;
    let mut ancestors: Vec<&std::path::Path> = path.ancestors().collect();
    ancestors.reverse();
    ancestors.into_iter().find(|dir| std::fs::metadata(dir).is_ok_and(|m| m.uid() != ids.uid && m.mode() & 0o001 == 0)).map(|d| d.to_path_buf())
}

/// Whether this process runs as root (it then drops to an unprivileged user for hand-ins).
pub fn is_root() -> bool {
    #[cfg(target_os = "linux")]
    return rustix::process::geteuid().is_root();
    #[cfg(not(target_os = "linux"))]
    false
}

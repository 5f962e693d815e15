//! The Rust toolchain of a class, found and checked once before any hand-in, and what a
//! sandboxed build of a hand-in's runner needs from it:
//! - the toolchain's own `cargo` and `rustc` (in its sysroot, not rustup's proxies), which
//!   the sandbox may read and execute (bound where its user can reach it, when the grader is
//!   root and the toolchain lives under `/root`);
//! - the crates of the runners' dependency graph, vendored into a folder the sandbox reads
//!   (fetched by the grader, outside the sandbox: the build itself is offline);
//! - a copy of the class's warm target folder for each build, so that no build writes
//!   where another build or the grader reads.

use std::path::{Path, PathBuf};
use std::process::Command;

/// The toolchain: its sysroot and the programs in it.
#[derive(Clone, Debug, PartialEq)]
pub struct Toolchain {
    /// `rustc --print sysroot`.
    pub sysroot: PathBuf,
    /// The sysroot's `cargo`.
    pub cargo: PathBuf,
    /// The sysroot's `rustc`.
    pub rustc: PathBuf,
    /// `rustc --version`, for the record.
    pub version: String,
}

fn output(command: &mut Command, what: &str) -> Result<String, String> {
    let out = command.output().map_err(|e| format!("cannot run {what}: {e}"))?;
    if !out.status.success() {
        return Err(format!("{what} failed ({}): {}", out.status, String::from_utf8_lossy(&out.stderr).trim()));
    }
    Ok(String::from_utf8_lossy(&out.stdout).trim().to_string())
}

impl Toolchain {
    /// The toolchain `CARGO`/`RUSTC` (else `cargo`/`rustc` on `PATH`) name, checked to run:
    /// an error of the run, said once, never a student's build failure.
    pub fn find() -> Result<Toolchain, String> {
        let rustc = std::env::var_os("RUSTC").unwrap_or_else(|| "rustc".into());
        let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
        let fix = "install Rust (rustup) or set CARGO and RUSTC to a toolchain's programs";
        let sysroot = output(Command::new(&rustc).args(["--print", "sysroot"]), &format!("{} --print sysroot", rustc.to_string_lossy())).map_err(|e| format!("the Rust toolchain: {e}; {fix}"))?;
        let sysroot = PathBuf::from(sysroot);
        let in_sysroot = |name: &str, given: &std::ffi::OsStr| {
            let own = sysroot.join("bin").join(name);
            if own.is_file() {
                own
            } else {
                PathBuf::from(given)
            }
        };
        // What the instructor names (CARGO, RUSTC) is used as it is; else the sysroot's own
        // programs, not rustup's proxies.
        let (cargo, rustc) = (
            if std::env::var_os("CARGO").is_some() { PathBuf::from(&cargo) } else { in_sysroot("cargo", &cargo) },
            if std::env::var_os("RUSTC").is_some() { PathBuf::from(&rustc) } else { in_sysroot("rustc", &rustc) },
        );
        output(Command::new(&cargo).arg("--version"), &cargo.display().to_string()).map_err(|e| format!("the Rust toolchain: {e}; {fix}"))?;
        let version = output(Command::new(&rustc).arg("--version"), &rustc.display().to_string()).map_err(|e| format!("the Rust toolchain: {e}; {fix}"))?;
        Ok(Toolchain { sysroot, cargo, rustc, version })
    }
}

/// Copies the folder `from` into `to` (which must not exist), keeping modification times,
/// so that cargo finds the copied build fresh. Links are copied as links.
pub fn copy_tree(from: &Path, to: &Path) -> Result<u64, String> {
    let mut bytes = 0;
    std::fs::create_dir_all(to).map_err(|e| format!("cannot create {}: {e}", to.display()))?;
    for entry in std::fs::read_dir(from).map_err(|e| format!("cannot read {}: {e}", from.display()))? {
        let entry = entry.map_err(|e| format!("cannot read {}: {e}", from.display()))?;
        let (source, target) = (entry.path(), to.join(entry.file_name()));
        let kind = entry.file_type().map_err(|e| format!("{}: {e}", source.display()))?;
        if kind.is_dir() {
            bytes += copy_tree(&source, &target)?;
        } else if kind.is_symlink() {
            let link = std::fs::read_link(&source).map_err(|e| format!("{}: {e}", source.display()))?;
            std::os::unix::fs::symlink(link, &target).map_err(|e| format!("{}: {e}", target.display()))?;
            continue;
        } else if kind.is_file() {
            bytes += std::fs::copy(&source, &target).map_err(|e| format!("cannot copy {}: {e}", source.display()))?;
        } else {
            continue;
        }
        let modified = entry.metadata().and_then(|m| m.modified()).map_err(|e| format!("{}: {e}", source.display()))?;
        let file = std::fs::File::options().write(kind.is_file()).read(true).open(&target).map_err(|e| format!("{}: {e}", target.display()))?;
        file.set_modified(modified).map_err(|e| format!("{}: {e}", target.display()))?;
    }
    Ok(bytes)
}

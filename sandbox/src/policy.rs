//! What one sandboxed process may do: its program, its files, its limits, its user, and
//! the layers that must hold (the launcher refuses to start the program without them).

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// One layer of the sandbox, as records and `midterm sandbox check` name it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Layer {
    /// Landlock file rules: read and execute the system and the hand-in, write only the
    /// scratch folder (ABI ≥ 1; truncation ≥ 3, device ioctls ≥ 5).
    LandlockFiles,
    /// Landlock TCP rules: no TCP bind or connect (ABI ≥ 4).
    LandlockNetwork,
    /// Landlock scopes: no signal to, and no abstract unix socket of, a process outside
    /// the sandbox (ABI ≥ 6).
    LandlockScopes,
    /// A seccomp filter: no socket of any family, no ptrace, no cross-process memory
    /// access, no io_uring, no BPF, no perf events, no kernel keyring.
    Seccomp,
    /// A user namespace with a private network namespace (only a loopback, down): no
    /// network at all, abstract sockets of its own, and a process count of its own.
    Namespaces,
    /// The scratch folder (HOME, TMPDIR) is a tmpfs of bounded size in a private mount
    /// namespace, so a hand-in cannot fill the disk through it.
    BoundedScratch,
    /// The grader runs as root: the hand-in runs as an unprivileged user of its own
    /// (supplementary groups dropped).
    UnprivilegedUser,
    /// Resource limits: memory, CPU time, processes, file size, open files; no core dumps.
    Limits,
}

impl Layer {
    /// Every layer, in the order the launcher applies them (outermost first).
    pub const ALL: [Layer; 8] = [
        Layer::UnprivilegedUser,
        Layer::Namespaces,
        Layer::BoundedScratch,
        Layer::Limits,
        Layer::Seccomp,
        Layer::LandlockFiles,
        Layer::LandlockNetwork,
        Layer::LandlockScopes,
    ];

    /// The name in records and messages (`landlock-files`, …).
    pub fn name(self) -> &'static str {
        match self {
            Layer::LandlockFiles => "landlock-files",
            Layer::LandlockNetwork => "landlock-network",
            Layer::LandlockScopes => "landlock-scopes",
            Layer::Seccomp => "seccomp",
            Layer::Namespaces => "namespaces",
            Layer::BoundedScratch => "bounded-scratch",
            Layer::UnprivilegedUser => "unprivileged-user",
            Layer::Limits => "limits",
        }
    }

    /// One line on what the layer enforces.
    pub fn describe(self) -> &'static str {
        match self {
            Layer::LandlockFiles => "files: read the system and the hand-in, write only its scratch folder",
            Layer::LandlockNetwork => "no TCP bind or connect",
            Layer::LandlockScopes => "no signal to the grader, no abstract unix socket outside",
            Layer::Seccomp => "no socket, ptrace, process_vm, io_uring, bpf, perf, keyring",
            Layer::Namespaces => "own user and network namespace: no network, own process count",
            Layer::BoundedScratch => "scratch folder is a size-limited tmpfs",
            Layer::UnprivilegedUser => "runs as an unprivileged user, not root",
            Layer::Limits => "memory, CPU, processes, file size, open files; no core dumps",
        }
    }
}

impl std::fmt::Display for Layer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The resource limits of one sandboxed process tree (each a `setrlimit` of every process
/// in it, soft = hard).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Limits {
    /// Writable private memory (`RLIMIT_DATA`: heap and anonymous mappings), bytes.
    pub memory_bytes: u64,
    /// CPU time of each process (`RLIMIT_CPU`), seconds.
    pub cpu_seconds: u64,
    /// Processes and threads (`RLIMIT_NPROC`): counted in the sandbox's own user namespace
    /// where there is one, else on top of the user's processes at start.
    pub processes: u64,
    /// The largest file it may write (`RLIMIT_FSIZE`), bytes.
    pub file_size_bytes: u64,
    /// Open file descriptors (`RLIMIT_NOFILE`).
    pub open_files: u64,
    /// Size of the bounded scratch tmpfs, bytes.
    pub scratch_bytes: u64,
}

impl Limits {
    /// A hand-in's program: 1 GiB, its budget of CPU, 128 processes, 64 MiB files, 256 files,
    /// 256 MiB of scratch.
    pub fn program(cpu_seconds: u64) -> Limits {
        Limits { memory_bytes: 1 << 30, cpu_seconds, processes: 128, file_size_bytes: 64 << 20, open_files: 256, scratch_bytes: 256 << 20 }
    }

    /// A Rust hand-in's build (cargo, rustc, build scripts, the linker): 4 GiB, 600 s of CPU
    /// per process, 512 processes and threads, 1 GiB files, 4096 files, 1 GiB of scratch.
    pub fn build() -> Limits {
        Limits { memory_bytes: 4 << 30, cpu_seconds: 600, processes: 512, file_size_bytes: 1 << 30, open_files: 4096, scratch_bytes: 1 << 30 }
    }
}

/// Numeric user and group ids.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Ids {
    /// User id.
    pub uid: u32,
    /// Group id.
    pub gid: u32,
}

/// The files of a sandbox, by what it may do with them (Landlock rules; paths that do not
/// exist are left out).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Paths {
    /// Read and execute: the system's directories, the hand-in, a toolchain.
    pub read_exec: Vec<PathBuf>,
    /// Read only.
    pub read: Vec<PathBuf>,
    /// Read, write, create, remove and execute: the scratch folder, a build's target.
    pub read_write: Vec<PathBuf>,
}

impl Paths {
    /// The system's directories an interpreter needs: programs and libraries (read and
    /// execute) and `/etc` (read).
    pub fn system() -> Paths {
        let read_exec = ["/usr", "/bin", "/sbin", "/lib", "/lib32", "/lib64", "/libx32"].map(PathBuf::from).to_vec();
        Paths { read_exec, read: vec![PathBuf::from("/etc")], read_write: Vec::new() }
    }

    /// The same rules without `hidden` (the grader's own executable in `/usr/local/bin`,
    /// say): Landlock only allows, so a folder that holds it is replaced by its entries,
    /// along the path down to it, all but the one that leads there. A path under no
    /// rule changes nothing.
    pub fn exclude(&mut self, hidden: &Path) {
        for list in [&mut self.read_exec, &mut self.read, &mut self.read_write] {
            let mut kept = Vec::new();
            for root in list.drain(..) {
                let Ok(rest) = hidden.strip_prefix(&root) else {
                    kept.push(root);
                    continue;
                };
                // Walk down from the root, keeping every sibling of the way to `hidden`.
                let mut dir = root.clone();
                for step in rest.components() {
                    let Ok(entries) = std::fs::read_dir(&dir) else { break };
                    let mut siblings: Vec<PathBuf> = entries.flatten().map(|e| e.path()).filter(|p| p.file_name() != Some(step.as_os_str())).collect();
                    siblings.sort();
                    kept.extend(siblings);
                    dir.push(step);
                }
            }
            *list = kept;
        }
    }
}

/// Everything the launcher needs to start one sandboxed program.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Policy {
    /// The program (looked up in `env["PATH"]` if it has no `/`) and its arguments.
    pub program: String,
    /// Its arguments.
    pub args: Vec<String>,
    /// Its working folder.
    pub cwd: PathBuf,
    /// Its whole environment (nothing else is inherited).
    pub env: BTreeMap<String, String>,
    /// Its files.
    pub paths: Paths,
    /// The scratch folder, writable: HOME and TMPDIR live there; a tmpfs when
    /// [`Layer::BoundedScratch`] is required.
    pub scratch: PathBuf,
    /// Its resource limits.
    pub limits: Limits,
    /// The unprivileged user it becomes when the launcher runs as root.
    pub user: Option<Ids>,
    /// Folders the unprivileged user must reach although a folder above them shuts it out
    /// (a toolchain under `/root`, a class's shared files under a harness folder that is
    /// root's alone): as root, in a private mount namespace, the shutting folder is covered
    /// by an empty tmpfs and each of these is bound, read-only, at its own path again, so
    /// paths stay what the grader sees and nothing else of the covered folder is visible.
    pub expose: Vec<PathBuf>,
    /// The layers that must all apply, else the launcher exits with status
    /// [`crate::LAUNCH_FAILED`] and starts nothing.
    pub require: Vec<Layer>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_excluded_file_is_cut_out_of_the_folder_that_holds_it() {
        let root = std::env::temp_dir().join(format!("midterm-sandbox-exclude-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&root);
        for file in ["local/bin/midterm", "local/bin/python3", "local/lib/x.so", "bin/sh"] {
            std::fs::create_dir_all(root.join(file).parent().unwrap()).unwrap();
            std::fs::write(root.join(file), "").unwrap();
        }
        let mut paths = Paths { read_exec: vec![root.clone(), PathBuf::from("/elsewhere")], read: Vec::new(), read_write: Vec::new() };
        paths.exclude(&root.join("local/bin/midterm"));
        let expected = [root.join("bin"), root.join("local/lib"), root.join("local/bin/python3")];
        assert_eq!(paths.read_exec.iter().filter(|p| p.starts_with(&root)).collect::<Vec<_>>(), expected.iter().collect::<Vec<_>>());
        assert!(paths.read_exec.contains(&PathBuf::from("/elsewhere")));
        let _ = std::fs::remove_dir_all(&root);
    }
}

//! The launcher: a fresh, single-threaded process (`midterm sandbox exec`) that applies a
//! policy's layers to itself, outermost first, then executes the program. Nothing of the
//! hand-in runs before the last layer is in place, and a required layer that cannot be
//! applied stops the launch ([`crate::LAUNCH_FAILED`]).
//!
//! Order: a new session; the read-only bind mounts (as root, in a private mount
//! namespace); the unprivileged user (as root); the user and network namespaces (and the
//! mount namespace of the bounded scratch); the tmpfs scratch; the rlimits; `no_new_privs`;
//! the seccomp filter; the Landlock domain; the clean environment; `execve`.

use crate::policy::{Layer, Policy};
use crate::{ruleset, seccomp};
use rustix::mount::{MountFlags, MountPropagationFlags};
use rustix::process::{Gid, Resource, Rlimit, Uid};
use rustix::thread::UnshareFlags;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// What a launch applied, and why each other layer did not apply (a probe's answer).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Applied {
    /// The layers in place.
    pub layers: Vec<Layer>,
    /// The layers tried that did not apply, with the reason.
    pub missing: BTreeMap<Layer, String>,
    /// The effective Landlock ABI (0: none).
    pub landlock_abi: u32,
    /// Whether the launcher ran as root.
    pub root: bool,
}

/// Whether the launcher must stop at the first required layer that fails, or try every
/// layer and report (a probe).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// Apply the required layers; stop at the first failure.
    Strict,
    /// Try every layer, record what failed.
    Probe,
}

struct Launch<'a> {
    policy: &'a Policy,
    mode: Mode,
    applied: Applied,
}

impl Launch<'_> {
    /// Whether `layer` is to be tried.
    fn wanted(&self, layer: Layer) -> bool {
        self.mode == Mode::Probe || self.policy.require.contains(&layer)
    }

    /// Records the outcome of a layer; in strict mode a failure is the launch's error.
    fn outcome(&mut self, layer: Layer, result: Result<(), String>) -> Result<(), String> {
        match result {
            Ok(()) => {
                self.applied.layers.push(layer);
                Ok(())
            }
            Err(why) if self.mode == Mode::Probe => {
                self.applied.missing.insert(layer, why);
                Ok(())
            }
            Err(why) => Err(format!("{layer}: {why}")),
        }
    }
}

fn io(what: &str) -> impl Fn(rustix::io::Errno) -> String + '_ {
    move |e| format!("{what}: {e}")
}

/// Makes each of `policy.expose` reachable by `ids` at its own path, in a mount namespace
/// of the launcher's own (nothing changes for the rest of the machine): the outermost folder
/// that shuts the user out is covered by an empty tmpfs, and the exposed folders, bound
/// aside first, are bound back read-only at their paths inside it.
fn expose(policy: &Policy, ids: crate::policy::Ids) -> Result<(), String> {
    let hidden: Vec<(std::path::PathBuf, std::path::PathBuf)> = policy.expose.iter().filter_map(|p| crate::shut_out(p, ids).map(|cover| (p.clone(), cover))).collect();
    if hidden.is_empty() {
        return Ok(());
    }
    // SAFETY: the launcher is single-threaded, and NEWNS does not unshare file descriptors.
    unsafe { rustix::thread::unshare_unsafe(UnshareFlags::NEWNS) }.map_err(io("unshare(CLONE_NEWNS)"))?;
    rustix::mount::mount_change("/", MountPropagationFlags::PRIVATE | MountPropagationFlags::REC).map_err(io("mount --make-rprivate /"))?;
    // Aside: under the scratch folder's parent, which the user reaches (its job's folder).
    let aside = policy.scratch.parent().unwrap_or(&policy.scratch).join(".exposed");
    for (i, (path, _)) in hidden.iter().enumerate() {
        let spot = aside.join(i.to_string());
        std::fs::create_dir_all(&spot).map_err(|e| format!("{}: {e}", spot.display()))?;
        rustix::mount::mount_bind_recursive(path, &spot).map_err(|e| format!("bind {} aside: {e}", path.display()))?;
    }
    let mut covers: Vec<&std::path::PathBuf> = hidden.iter().map(|(_, c)| c).collect();
    covers.sort();
    covers.dedup();
    for cover in covers.iter().filter(|c| !covers.iter().any(|o| o != *c && c.starts_with(o))) {
        rustix::mount::mount("tmpfs", cover.as_path(), "tmpfs", MountFlags::NOSUID | MountFlags::NODEV, c"mode=0755,size=1m").map_err(|e| format!("cover {}: {e}", cover.display()))?;
    }
    for (i, (path, _)) in hidden.iter().enumerate() {
        let spot = aside.join(i.to_string());
        std::fs::create_dir_all(path).map_err(|e| format!("{}: {e}", path.display()))?;
        rustix::mount::mount_bind_recursive(&spot, path).map_err(|e| format!("bind {} back: {e}", path.display()))?;
        rustix::mount::mount_remount(path, MountFlags::BIND | MountFlags::RDONLY | MountFlags::NOSUID | MountFlags::NODEV, "").map_err(|e| format!("remount {} read-only: {e}", path.display()))?;
        rustix::mount::unmount(&spot, rustix::mount::UnmountFlags::DETACH).map_err(|e| format!("unmount {}: {e}", spot.display()))?;
    }
    Ok(())
}

/// Becomes `ids` for good: supplementary groups, then group, then user (real, effective
/// and saved), checked afterwards.
fn drop_privileges(ids: crate::policy::Ids) -> Result<(), String> {
    let (uid, gid) = (Uid::from_raw(ids.uid), Gid::from_raw(ids.gid));
    rustix::thread::set_thread_groups(&[]).map_err(io("setgroups([])"))?;
    rustix::thread::set_thread_res_gid(gid, gid, gid).map_err(io("setresgid"))?;
    rustix::thread::set_thread_res_uid(uid, uid, uid).map_err(io("setresuid"))?;
    if rustix::process::getuid() != uid || rustix::process::geteuid() != uid || rustix::process::getgid() != gid {
        return Err(format!("still uid {} after setresuid({})", rustix::process::geteuid().as_raw(), ids.uid));
    }
    // Root's capabilities are gone with uid 0; a way back would be a failure of the above.
    if rustix::thread::set_thread_res_uid(Uid::ROOT, Uid::ROOT, Uid::ROOT).is_ok() {
        return Err("could become root again".into());
    }
    // The change of user made the process undumpable, which gives its /proc/self to root:
    // it could not write its own user namespace's maps. Only its own user may trace it.
    rustix::process::set_dumpable_behavior(rustix::process::DumpableBehavior::Dumpable).map_err(io("prctl(PR_SET_DUMPABLE)"))
}

/// A user namespace with a network namespace (and a mount namespace for the scratch),
/// mapping the current ids to themselves.
fn namespaces(mount: bool) -> Result<(), String> {
    let (uid, gid) = (rustix::process::getuid().as_raw(), rustix::process::getgid().as_raw());
    let mut flags = UnshareFlags::NEWUSER | UnshareFlags::NEWNET;
    if mount {
        flags |= UnshareFlags::NEWNS;
    }
    // SAFETY: the launcher is single-threaded, and these flags do not unshare file descriptors.
    unsafe { rustix::thread::unshare_unsafe(flags) }.map_err(io("unshare(CLONE_NEWUSER | CLONE_NEWNET)"))?;
    let write = |file: &str, text: String| std::fs::write(file, text).map_err(|e| format!("{file}: {e}"));
    write("/proc/self/setgroups", "deny".into())?;
    write("/proc/self/uid_map", format!("{uid} {uid} 1"))?;
    write("/proc/self/gid_map", format!("{gid} {gid} 1"))?;
    Ok(())
}

/// A tmpfs of `bytes` on the scratch folder, owned by the sandbox's user, with `tmp/` in it.
fn bounded_scratch(policy: &Policy) -> Result<(), String> {
    let data = std::ffi::CString::new(format!("size={},mode=0700", policy.limits.scratch_bytes)).expect("no NUL");
    rustix::mount::mount("tmpfs", &policy.scratch, "tmpfs", MountFlags::NOSUID | MountFlags::NODEV, data.as_c_str())
        .map_err(|e| format!("mount tmpfs on {}: {e}", policy.scratch.display()))?;
    std::fs::create_dir_all(policy.scratch.join("tmp")).map_err(|e| format!("{}: {e}", policy.scratch.join("tmp").display()))
}

/// How many processes and threads `uid` runs now (for a process limit counted on top of
/// them, where the sandbox has no user namespace of its own).
fn tasks_of(uid: u32) -> u64 {
    let Ok(dir) = std::fs::read_dir("/proc") else { return 0 };
    dir.filter_map(|e| {
        let pid: u32 = e.ok()?.file_name().to_str()?.parse().ok()?;
        let status = std::fs::read_to_string(format!("/proc/{pid}/status")).ok()?;
        let owner: u32 = status.lines().find_map(|l| l.strip_prefix("Uid:"))?.split_whitespace().next()?.parse().ok()?;
        let threads: u64 = status.lines().find_map(|l| l.strip_prefix("Threads:"))?.trim().parse().ok()?;
        (owner == uid).then_some(threads)
    })
    .sum()
}

fn limits(policy: &Policy, own_namespace: bool) -> Result<(), String> {
    let l = &policy.limits;
    let processes = if own_namespace { l.processes } else { tasks_of(rustix::process::getuid().as_raw()) + l.processes };
    let set = |resource: Resource, name: &str, value: u64| rustix::process::setrlimit(resource, Rlimit { current: Some(value), maximum: Some(value) }).map_err(|e| format!("setrlimit({name}, {value}): {e}"));
    set(Resource::Core, "RLIMIT_CORE", 0)?;
    set(Resource::Data, "RLIMIT_DATA", l.memory_bytes)?;
    set(Resource::Cpu, "RLIMIT_CPU", l.cpu_seconds)?;
    set(Resource::Fsize, "RLIMIT_FSIZE", l.file_size_bytes)?;
    set(Resource::Nofile, "RLIMIT_NOFILE", l.open_files)?;
    set(Resource::Nproc, "RLIMIT_NPROC", processes)
}

/// Applies the policy's layers to the calling process, as [`Mode`] says.
pub fn apply(policy: &Policy, mode: Mode) -> Result<Applied, String> {
    let root = rustix::process::geteuid().is_root();
    let mut launch = Launch { policy, mode, applied: Applied { root, ..Applied::default() } };
    // A session of its own: the grader kills it by its group; it has no terminal.
    let _ = rustix::process::setsid();
    // No descriptor of the grader's, other than stdin, stdout and stderr, reaches the program.
    #[cfg(target_env = "gnu")]
    // SAFETY: close_range(2) with CLOSE_RANGE_CLOEXEC only sets flags on descriptors.
    unsafe {
        libc::close_range(3, u32::MAX, libc::CLOSE_RANGE_CLOEXEC as i32);
    }
    if launch.wanted(Layer::UnprivilegedUser) {
        let result = match policy.user {
            _ if !root => Err("the grader is not root: the hand-in runs as the grader's user".to_string()),
            None => Err("no unprivileged user given".to_string()),
            Some(ids) => expose(policy, ids).and_then(|()| drop_privileges(ids)),
        };
        launch.outcome(Layer::UnprivilegedUser, result)?;
    }
    let mut own_namespace = false;
    if launch.wanted(Layer::Namespaces) {
        let result = namespaces(launch.wanted(Layer::BoundedScratch));
        own_namespace = result.is_ok();
        launch.outcome(Layer::Namespaces, result)?;
    }
    if launch.wanted(Layer::BoundedScratch) {
        let result = if own_namespace { bounded_scratch(policy) } else { Err("needs the user namespace".into()) };
        launch.outcome(Layer::BoundedScratch, result)?;
    }
    if !launch.applied.layers.contains(&Layer::BoundedScratch) {
        let _ = std::fs::create_dir_all(policy.scratch.join("tmp"));
    }
    if launch.wanted(Layer::Limits) {
        let result = limits(policy, own_namespace);
        launch.outcome(Layer::Limits, result)?;
    }
    rustix::thread::set_no_new_privs(true).map_err(io("prctl(PR_SET_NO_NEW_PRIVS)"))?;
    if launch.wanted(Layer::Seccomp) {
        let result = seccomp::install();
        launch.outcome(Layer::Seccomp, result)?;
    }
    let landlock = [Layer::LandlockFiles, Layer::LandlockNetwork, Layer::LandlockScopes];
    if landlock.iter().any(|&l| launch.wanted(l)) {
        let (abi, error) = match ruleset::restrict(&policy.paths) {
            Ok(abi) => (abi, None),
            Err(why) => (0, Some(why)),
        };
        launch.applied.landlock_abi = abi;
        let present = ruleset::layers_of(abi);
        let wanted: Vec<Layer> = landlock.into_iter().filter(|&l| launch.wanted(l)).collect();
        for layer in wanted {
            let result = if present.contains(&layer) {
                Ok(())
            } else {
                Err(error.clone().unwrap_or_else(|| if abi == 0 { "Landlock is not available on this kernel".into() } else { format!("Landlock ABI {abi} is too old") }))
            };
            launch.outcome(layer, result)?;
        }
    }
    Ok(launch.applied)
}

/// Applies the policy strictly and executes its program; returns only on failure.
pub fn exec(policy: &Policy) -> String {
    use std::os::unix::process::CommandExt;
    if let Err(why) = apply(policy, Mode::Strict) {
        return format!("cannot sandbox the hand-in: {why}");
    }
    let error = std::process::Command::new(&policy.program).args(&policy.args).env_clear().envs(&policy.env).current_dir(&policy.cwd).exec();
    format!("cannot run {}: {error}", policy.program)
}

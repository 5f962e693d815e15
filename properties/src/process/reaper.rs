//! Nothing a child starts outlives it: its descendants are found through `/proc` (parent
//! links), stopped so that none can fork meanwhile, then killed — also those that left its
//! process group (`setsid`) or were orphaned by a double fork.
//!
//! On Linux every child is a subreaper (`PR_SET_CHILD_SUBREAPER`), so an orphan below it is
//! reparented to it, not to init, and stays in its tree. Orphans of a child that has
//! itself exited go to the harness if it called [`adopt_orphans`] (`midterm grade` does),
//! which then kills them ([`kill_orphans`]); without it (a library user with other
//! children of its own) they go to init. Elsewhere only the process group is killed.

use std::sync::atomic::{AtomicBool, Ordering};

/// Set by [`adopt_orphans`]: every descendant of the harness that is not a live child (nor
/// below one) is a dead child's orphan.
static ADOPTING: AtomicBool = AtomicBool::new(false);

/// Makes the calling process a subreaper: orphans below it are reparented to it. Only
/// makes a system call, so it may run between fork and exec.
#[cfg(target_os = "linux")]
pub(crate) fn become_subreaper() -> std::io::Result<()> {
    // SAFETY: prctl(2) with PR_SET_CHILD_SUBREAPER sets a flag of the calling process; it
    // reads no memory of ours and is async-signal-safe (a plain system call).
    if unsafe { libc::prctl(libc::PR_SET_CHILD_SUBREAPER, 1, 0, 0, 0) } == 0 {
        Ok(())
    } else {
        Err(std::io::Error::last_os_error())
    }
}

/// Declares every descendant of this process a child's (the harness starts no other
/// process): orphans are reparented to the harness and [`kill_orphans`] kills them.
pub fn adopt_orphans() {
    #[cfg(target_os = "linux")]
    if become_subreaper().is_ok() {
        ADOPTING.store(true, Ordering::SeqCst);
    }
}

/// After [`adopt_orphans`], kills every descendant of the harness that is not a live
/// child or below one, and reaps those reparented to it; a no-op otherwise.
pub fn kill_orphans() {
    #[cfg(target_os = "linux")]
    if ADOPTING.load(Ordering::SeqCst) {
        let me = std::process::id() as i32;
        let table = processes();
        let orphans: Vec<i32> = table.iter().filter(|p| p.ppid == me && !super::interrupt::is_registered(p.pid)).map(|p| p.pid).collect();
        for &pid in &orphans {
            kill_tree(pid);
        }
        // The killed ones end as zombies of the harness: reap them (only these pids, so
        // that no `std::process::Child` loses its exit status).
        let deadline = std::time::Instant::now() + std::time::Duration::from_millis(200);
        let mut left = orphans;
        while !left.is_empty() && std::time::Instant::now() < deadline {
            // SAFETY: waitpid(2) with WNOHANG on a child of ours writes only `status`.
            left.retain(|&pid| unsafe {
                let mut status = 0;
                libc::waitpid(pid, &mut status, libc::WNOHANG) == 0
            });
            if !left.is_empty() {
                std::thread::sleep(std::time::Duration::from_millis(5));
            }
        }
    }
}

/// Kills `root`, everything below it and its process group. `root` itself is not reaped.
pub fn kill_tree(root: i32) {
    if root <= 0 {
        return;
    }
    #[cfg(target_os = "linux")]
    {
        // Stop the whole tree first, so that nothing forks while it is being killed.
        signal(root, libc::SIGSTOP);
        let mut found: Vec<i32> = Vec::new();
        for _ in 0..32 {
            let table = processes();
            let new: Vec<i32> = descendants(root, &table).into_iter().filter(|p| !found.contains(p)).collect();
            if new.is_empty() {
                break;
            }
            for &pid in &new {
                signal(pid, libc::SIGSTOP);
            }
            found.extend(new);
        }
        for &pid in found.iter().chain([&root]) {
            signal(pid, libc::SIGKILL);
        }
    }
    signal(-root, libc::SIGKILL);
}

fn signal(pid: i32, signal: libc::c_int) {
    // SAFETY: kill(2) sends a signal (to a process, or a group for a negative pid); it
    // touches no memory of ours.
    unsafe {
        libc::kill(pid, signal);
    }
}

/// A process as `/proc/<pid>/stat` shows it.
#[cfg(target_os = "linux")]
struct Process {
    pid: i32,
    ppid: i32,
}

/// Every process of the system (those that vanish while being read are skipped).
#[cfg(target_os = "linux")]
fn processes() -> Vec<Process> {
    let Ok(dir) = std::fs::read_dir("/proc") else { return Vec::new() };
    dir.filter_map(|e| {
        let pid: i32 = e.ok()?.file_name().to_str()?.parse().ok()?;
        let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
        // `pid (comm) state ppid …`; comm may hold spaces and parentheses.
        let mut fields = stat[stat.rfind(')')? + 1..].split_whitespace();
        let _state = fields.next()?;
        Some(Process { pid, ppid: fields.next()?.parse().ok()? })
    })
    .collect()
}

/// The processes below `root` in `table`, by parent links.
#[cfg(target_os = "linux")]
fn descendants(root: i32, table: &[Process]) -> Vec<i32> {
    let mut found = vec![root];
    let mut i = 0;
    while i < found.len() {
        let parent = found[i];
        found.extend(table.iter().filter(|p| p.ppid == parent && !found.contains(&p.pid)).map(|p| p.pid).collect::<Vec<_>>());
        i += 1;
    }
    found.remove(0);
    found
}

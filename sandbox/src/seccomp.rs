//! The seccomp filter of [`crate::Layer::Seccomp`]: every system call is allowed except those
//! that reach outside the sandbox by a way Landlock does not cover on every kernel.
//!
//! | call | answer | why |
//! | --- | --- | --- |
//! | `socket` (any family) | `EACCES` | pathname unix sockets (Landlock restricts them only from ABI 9), UDP, netlink, raw |
//! | `ptrace`, `process_vm_readv`, `process_vm_writev` | `EPERM` | another process's memory |
//! | `io_uring_setup`, `io_uring_enter`, `io_uring_register` | `EPERM` | io_uring performs socket operations seccomp does not see |
//! | `bpf`, `perf_event_open`, `userfaultfd` | `EPERM` | kernel attack surface a hand-in never needs |
//! | `add_key`, `request_key`, `keyctl` | `EPERM` | the kernel keyring, shared by the processes of a user |
//!
//! `socketpair` stays allowed (it reaches nothing). A system call of another architecture
//! (`int 0x80` on x86-64) kills the process, as seccompiler's filter does by default; the
//! x32 numbers of the denied calls are denied too.

use seccompiler::{BpfProgram, SeccompAction, SeccompFilter};
use std::collections::BTreeMap;

/// The denied system calls (native numbers) and the errno each one gets.
fn denied() -> Vec<(i64, u32)> {
    let eperm = libc::EPERM as u32;
    vec![
        (libc::SYS_socket, libc::EACCES as u32),
        (libc::SYS_ptrace, eperm),
        (libc::SYS_process_vm_readv, eperm),
        (libc::SYS_process_vm_writev, eperm),
        (libc::SYS_io_uring_setup, eperm),
        (libc::SYS_io_uring_enter, eperm),
        (libc::SYS_io_uring_register, eperm),
        (libc::SYS_bpf, eperm),
        (libc::SYS_perf_event_open, eperm),
        (libc::SYS_userfaultfd, eperm),
        (libc::SYS_add_key, eperm),
        (libc::SYS_request_key, eperm),
        (libc::SYS_keyctl, eperm),
    ]
}

/// The x32 numbers of the denied calls: the native number with bit 30 set, and, for the
/// calls x32 renumbered (`ptrace` 521, `process_vm_readv` 539, `process_vm_writev` 540),
/// those too.
#[cfg(target_arch = "x86_64")]
fn x32(native: &[(i64, u32)]) -> Vec<(i64, u32)> {
    const X32: i64 = 0x4000_0000;
    let mut numbers: Vec<(i64, u32)> = native.iter().map(|&(nr, errno)| (nr | X32, errno)).collect();
    let eperm = libc::EPERM as u32;
    numbers.extend([(521 | X32, eperm), (539 | X32, eperm), (540 | X32, eperm)]);
    numbers
}

#[cfg(not(target_arch = "x86_64"))]
fn x32(_: &[(i64, u32)]) -> Vec<(i64, u32)> {
    Vec::new()
}

/// Installs the filter on the calling thread (`no_new_privs` must be set first).
pub fn install() -> Result<(), String> {
    let arch = std::env::consts::ARCH.try_into().map_err(|e| format!("seccomp: unsupported architecture: {e:?}"))?;
    let native = denied();
    let mut by_errno: BTreeMap<u32, BTreeMap<i64, Vec<seccompiler::SeccompRule>>> = BTreeMap::new();
    for (nr, errno) in native.iter().copied().chain(x32(&native)) {
        by_errno.entry(errno).or_default().insert(nr, Vec::new());
    }
    for (errno, rules) in by_errno {
        let filter = SeccompFilter::new(rules, SeccompAction::Allow, SeccompAction::Errno(errno), arch).map_err(|e| format!("seccomp: {e}"))?;
        let compiled: BpfProgram = filter.try_into().map_err(|e: seccompiler::BackendError| format!("seccomp: {e}"))?;
        seccompiler::apply_filter(&compiled).map_err(|e| format!("seccomp: {e}"))?;
    }
    Ok(())
}

//! SIGINT, SIGTERM and SIGHUP while children run.
//!
//! A child leads its own process group, so a Ctrl-C at the terminal does not reach it, and a
//! child that does not read its stdin would outlive the harness. On each of these signals
//! the handler kills every registered group at once. Then, in stop mode
//! ([`stop_on_signal`], what `midterm grade` uses), the first signal only asks the grading
//! to stop: the report of the checks done so far is written and the program ends by the
//! signal ([`end_by`]). Otherwise, and on a second signal, the signal takes its default
//! course at once.

use std::sync::atomic::{AtomicBool, AtomicI32, Ordering};
use std::sync::Once;

/// Live process groups (0 = free slot). More children than slots are still killed at the
/// end as usual, only not on an interrupt.
static GROUPS: [AtomicI32; 64] = [const { AtomicI32::new(0) }; 64];
static INSTALL: Once = Once::new();
/// Set by [`stop_on_signal`]: the first signal stops the grading instead of the program.
static STOP_MODE: AtomicBool = AtomicBool::new(false);
/// Set by the first signal in stop mode; [`crate::grade::Settings::stop`].
static STOP: AtomicBool = AtomicBool::new(false);
/// The first signal received (0: none).
static RECEIVED: AtomicI32 = AtomicI32::new(0);
const SIGNALS: [libc::c_int; 3] = [libc::SIGINT, libc::SIGTERM, libc::SIGHUP];

extern "C" fn on_signal(signal: libc::c_int) {
    // Only async-signal-safe calls: atomics, kill(2), signal(2), raise(3).
    let _ = RECEIVED.compare_exchange(0, signal, Ordering::SeqCst, Ordering::SeqCst);
    // Stop first, so that a call that sees its child die knows why.
    let first = STOP_MODE.load(Ordering::SeqCst) && !STOP.swap(true, Ordering::SeqCst);
    kill_groups();
    if !first {
        // SAFETY: restoring the default disposition and re-raising ends the harness as
        // the signal would have.
        unsafe {
            libc::signal(signal, libc::SIG_DFL);
            libc::raise(signal);
        }
    }
}

fn kill_groups() {
    for slot in &GROUPS {
        let pid = slot.load(Ordering::SeqCst);
        if pid > 0 {
            // SAFETY: kill(2) with a negative pid signals the child's process group; it
            // touches no memory of ours.
            unsafe {
                libc::kill(-pid, libc::SIGKILL);
            }
        }
    }
}

/// Installs the handler (once).
pub(crate) fn install() {
    INSTALL.call_once(|| {
        for signal in SIGNALS {
            // SAFETY: `on_signal` is an `extern "C" fn(c_int)` that only makes
            // async-signal-safe calls. A signal the caller chose to ignore stays ignored.
            unsafe {
                let handler = on_signal as extern "C" fn(libc::c_int) as libc::sighandler_t;
                if libc::signal(signal, handler) == libc::SIG_IGN {
                    libc::signal(signal, libc::SIG_IGN);
                }
            }
        }
    });
}

/// Stop mode: from now on the first SIGINT, SIGTERM or SIGHUP kills the children and sets
/// the returned flag (for [`crate::grade::Settings::stop`]) instead of ending the program;
/// a second one ends it at once.
pub fn stop_on_signal() -> &'static AtomicBool {
    STOP_MODE.store(true, Ordering::SeqCst);
    install();
    &STOP
}

/// Whether a signal asked the grading to stop (stop mode only).
pub fn stopped() -> bool {
    STOP.load(Ordering::SeqCst)
}

/// The first of these signals received, if any.
pub fn received() -> Option<i32> {
    Some(RECEIVED.load(Ordering::SeqCst)).filter(|&s| s != 0)
}

/// Ends the program by `signal`, as if it had not been caught, so that a shell sees an
/// interrupted program (status 128 + `signal`; a loop over hand-ins stops); exits with
/// that status if the signal does not end it.
pub fn end_by(signal: i32) -> ! {
    // SAFETY: restores the default disposition of `signal` and raises it in this process.
    unsafe {
        libc::signal(signal, libc::SIG_DFL);
        libc::raise(signal);
    }
    std::process::exit(128 + signal)
}

/// Tracks the process group `pid` until [`unregister`].
pub(crate) fn register(pid: u32) {
    let Ok(pid) = i32::try_from(pid) else { return };
    for slot in &GROUPS {
        if slot.compare_exchange(0, pid, Ordering::SeqCst, Ordering::SeqCst).is_ok() {
            return;
        }
    }
}

pub(crate) fn unregister(pid: u32) {
    let Ok(pid) = i32::try_from(pid) else { return };
    for slot in &GROUPS {
        if slot.compare_exchange(pid, 0, Ordering::SeqCst, Ordering::SeqCst).is_ok() {
            return;
        }
    }
}

/// Whether `pid` leads a registered (live) child's group.
pub(crate) fn is_registered(pid: i32) -> bool {
    pid > 0 && GROUPS.iter().any(|s| s.load(Ordering::SeqCst) == pid)
}

//! What a running check shares with the submission under test, on the check's own thread.
//!
//! Downwards, the check's **deadline**: a submission that waits (a child process) asks
//! [`remaining`] and never waits past it, so a check that runs out of time releases the
//! submission for the next check. Upwards, the **transcript**: a submission speaking a
//! protocol [`record`]s each request and reply, and the runner keeps those of the case it
//! reports ([`capture`]), to replay against the submission.

use std::cell::RefCell;
use std::time::{Duration, Instant};

/// One request to the submission and its reply, as sent and received (or why there was no
/// reply, in parentheses).
#[derive(Clone, Debug, PartialEq)]
pub struct Call {
    /// The request line as sent (one JSON-RPC object).
    pub request: String,
    /// The reply line as received, or why there was none, in parentheses.
    pub reply: String,
}

/// The most recent calls kept by [`capture`].
const KEEP: usize = 16;

#[derive(Default)]
struct Context {
    deadline: Option<Instant>,
    transcript: Option<Vec<Call>>,
}

thread_local! {
    static CONTEXT: RefCell<Context> = RefCell::new(Context::default());
}

/// The time left to the running check, or `None` outside a check (no limit).
pub fn remaining() -> Option<Duration> {
    CONTEXT.with(|c| c.borrow().deadline.map(|d| d.saturating_duration_since(Instant::now())))
}

/// Runs `f` as a check that must end by `deadline`.
pub(crate) fn with_deadline<T>(deadline: Instant, f: impl FnOnce() -> T) -> T {
    let previous = CONTEXT.with(|c| c.borrow_mut().deadline.replace(deadline));
    let _restore = Restore(Some(move || CONTEXT.with(|c| c.borrow_mut().deadline = previous)));
    f()
}

/// Records a call (a no-op unless inside [`capture`]).
pub fn record(request: &str, reply: &str) {
    CONTEXT.with(|c| {
        if let Some(calls) = c.borrow_mut().transcript.as_mut() {
            if calls.len() == KEEP {
                calls.remove(0);
            }
            calls.push(Call { request: request.to_string(), reply: reply.to_string() });
        }
    })
}

/// Runs `f` and returns, with its value, the last calls (at most 16) recorded meanwhile.
pub fn capture<T>(f: impl FnOnce() -> T) -> (T, Vec<Call>) {
    let previous = CONTEXT.with(|c| c.borrow_mut().transcript.replace(Vec::new()));
    let restore = Restore(Some(move || CONTEXT.with(|c| c.borrow_mut().transcript = previous)));
    let value = f();
    let calls = CONTEXT.with(|c| c.borrow_mut().transcript.take()).unwrap_or_default();
    drop(restore);
    (value, calls)
}

/// Runs its closure when dropped (also when `f` panics).
struct Restore<F: FnOnce()>(Option<F>);

impl<F: FnOnce()> Drop for Restore<F> {
    fn drop(&mut self) {
        if let Some(f) = self.0.take() {
            f()
        }
    }
}

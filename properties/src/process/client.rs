//! The client side: a child process that speaks the protocol, as a [`Submission`].
//!
//! Every contract method becomes one request; a JSON-RPC error `-32601` is "not
//! implemented". Before grading, [`ProcessSubmission::probe`] asks the child once; a child
//! that cannot answer at all is not asked again, and every call then errors at once.
//! A bad answer (a crash on that input, garbage, a wrong shape, an error reply) fails that
//! call ([`Unavailable::Failed`]); a child that could not be asked (no reply within the
//! timeout or the check's time, an interrupt) leaves it unanswered
//! ([`Unavailable::Unanswered`]). After a fault the child is killed, with everything it
//! started, and restarted for the next call. After [`UNRESPONSIVE_AFTER`] timeouts it is
//! declared unresponsive and not asked again. The child gets a clean environment and its
//! own empty working directory, and is told only what each request needs. Its stderr is
//! captured: the lines it wrote during a failed call (a Python traceback, say) are
//! appended to that call's message, so they reach the report.
//!
//! [`Submission`]: crate::contract::Submission

use super::wire::*;
use crate::contract::{Answer, ClearanceAnswer, Dynamics, EnergyDecrease, Ex2Model, Ex2Parameters, Redundancy, Unavailable};
use crate::grade::context::{self, record};
use faer::{Col, Mat, MatRef};
use oracle::chain::Chain;
use oracle::clearance::Obstacle;
use oracle::dynamics::Robot;
use serde_json::{json, Value};
use std::io::{BufReader, Write};
use std::process::{Child, ChildStdin, Command, ExitStatus, Stdio};
use std::sync::atomic::{AtomicBool, AtomicU32, Ordering};
use std::sync::mpsc::{Receiver, RecvTimeoutError};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

#[cfg(unix)]
use super::{interrupt, reaper};

/// Timeouts after which a child is declared unresponsive: every later call is unanswered at
/// once, naming them. Only timeouts count: a slow child that answers within `--timeout`
/// is never given up.
pub const UNRESPONSIVE_AFTER: usize = 3;

/// The method of [`ProcessSubmission::probe`]'s request, which is not in the contract (the
/// contract's constant, `midterm_contract::process::PROBE`).
pub use midterm_contract::process::PROBE;

/// How many lines of stdout noise a warning quotes.
const NOISE_KEPT: usize = 3;

/// Whether a stdout line is debugging output rather than a reply: a reply is a JSON
/// object, so a line that does not start with `{` is noise (a line that does, but is no
/// valid reply to the request, is a protocol violation).
fn is_noise(line: &str) -> bool {
    !line.trim_start().starts_with('{')
}

/// A line of the child's stdout, as its reader thread hands it over.
enum Line {
    Text(String),
    /// Longer than [`MAX_LINE`]: not read further.
    TooLong,
}

struct Running {
    child: Child,
    stdin: ChildStdin,
    lines: Receiver<Line>,
    stderr: Arc<Mutex<StderrLog>>,
    next_id: u64,
}

impl Running {
    /// Whether the child (the `sh` running the command) has exited, waiting up to `grace`
    /// for it to. It is not reaped, so that its pid and group stay its own until
    /// [`Running::terminate`].
    fn exited(&self, grace: Duration) -> bool {
        let deadline = Instant::now() + grace;
        loop {
            if has_exited(&self.child) {
                return true;
            }
            if Instant::now() >= deadline {
                return false;
            }
            std::thread::sleep(Duration::from_millis(5));
        }
    }

    /// Kills the child and everything it started (its process tree and group, on Unix),
    /// reaps it and returns its status.
    fn terminate(mut self) -> Option<ExitStatus> {
        // Unregistered first: once reaped, its pid may belong to another process.
        #[cfg(unix)]
        {
            interrupt::unregister(self.child.id());
            reaper::kill_tree(self.child.id() as i32);
        }
        let _ = self.child.kill();
        let status = self.child.wait().ok();
        #[cfg(unix)]
        reaper::kill_orphans();
        status
    }
}

/// Whether `child` has exited, without reaping it.
#[cfg(target_os = "linux")]
fn has_exited(child: &Child) -> bool {
    let pid: libc::id_t = child.id();
    // SAFETY: waitid(2) fills `info`, a zeroed siginfo_t we own; WNOWAIT leaves the child
    // waitable, so std's `Child::wait` still reaps it.
    unsafe {
        let mut info: libc::siginfo_t = std::mem::zeroed();
        libc::waitid(libc::P_PID, pid, &mut info, libc::WEXITED | libc::WNOHANG | libc::WNOWAIT) == 0 && info.si_pid() != 0
    }
}

/// Elsewhere an exit is seen when stdout closes.
#[cfg(not(target_os = "linux"))]
fn has_exited(_: &Child) -> bool {
    false
}

/// How a child ended: "exited with status 3", "was killed by signal 9 (SIGKILL)".
fn ending(status: Option<ExitStatus>) -> String {
    #[cfg(unix)]
    if let Some(signal) = status.and_then(|s| std::os::unix::process::ExitStatusExt::signal(&s)) {
        return format!("was killed by signal {signal}{}", signal_name(signal).map(|n| format!(" ({n})")).unwrap_or_default());
    }
    match status.and_then(|s| s.code()) {
        // `sh` reports a command killed by signal n as status 128 + n.
        Some(code) if code > 128 && signal_name(code - 128).is_some() => {
            let n = code - 128;
            format!("exited with status {code} (128 + {n}: a command it ran was killed by signal {n} ({}))", signal_name(n).unwrap_or_default())
        }
        Some(code) => format!("exited with status {code}"),
        None => "exited".into(),
    }
}

fn signal_name(signal: i32) -> Option<&'static str> {
    #[cfg(unix)]
    {
        let names = [
            (libc::SIGHUP, "SIGHUP"),
            (libc::SIGINT, "SIGINT"),
            (libc::SIGQUIT, "SIGQUIT"),
            (libc::SIGILL, "SIGILL"),
            (libc::SIGTRAP, "SIGTRAP"),
            (libc::SIGABRT, "SIGABRT"),
            (libc::SIGBUS, "SIGBUS"),
            (libc::SIGFPE, "SIGFPE"),
            (libc::SIGKILL, "SIGKILL"),
            (libc::SIGUSR1, "SIGUSR1"),
            (libc::SIGSEGV, "SIGSEGV"),
            (libc::SIGUSR2, "SIGUSR2"),
            (libc::SIGPIPE, "SIGPIPE"),
            (libc::SIGALRM, "SIGALRM"),
            (libc::SIGTERM, "SIGTERM"),
            (libc::SIGXCPU, "SIGXCPU"),
            (libc::SIGXFSZ, "SIGXFSZ"),
        ];
        names.iter().find(|(s, _)| *s == signal).map(|(_, n)| *n)
    }
    #[cfg(not(unix))]
    {
        let _ = signal;
        None
    }
}

/// The most recent lines of the child's stderr, numbered from its start.
#[derive(Default)]
struct StderrLog {
    lines: std::collections::VecDeque<String>,
    /// Number of lines read so far.
    count: u64,
    /// The child's stderr reached end of file.
    closed: bool,
}

impl StderrLog {
    const KEEP: usize = 40;
    const WIDTH: usize = 300;

    fn push(&mut self, line: String) {
        if self.lines.len() == Self::KEEP {
            self.lines.pop_front();
        }
        self.lines.push_back(line.chars().take(Self::WIDTH).collect());
        self.count += 1;
    }

    /// The kept lines numbered `≥ since`, at most the last `max`.
    fn since(&self, since: u64, max: usize) -> Vec<String> {
        let first_kept = self.count - self.lines.len() as u64;
        let skip = since.saturating_sub(first_kept) as usize;
        let new: Vec<String> = self.lines.iter().skip(skip).cloned().collect();
        new[new.len().saturating_sub(max)..].to_vec()
    }
}

/// Why a request got no reply line.
enum NoReply {
    /// The child exited or closed its stdout (how, as [`ending`] says it), before the
    /// request was delivered (`delivered: false`) or before it answered.
    Ended { how: String, delivered: bool },
    /// No reply within the per-request timeout.
    Timeout,
    /// The check's time ran out first.
    OutOfTime,
    /// The reply line is longer than [`MAX_LINE`].
    TooLong,
    /// A signal stopped the grading.
    Interrupted,
}

impl NoReply {
    /// What the transcript shows in place of the reply.
    fn label(&self, timeout: Duration) -> String {
        match self {
            NoReply::Ended { how, delivered: false } => format!("(not delivered: the child {how})"),
            NoReply::Ended { how, delivered: true } => format!("(no reply: the child {how})"),
            NoReply::Timeout => format!("(no reply within the {:.1} s timeout: the child was killed)", timeout.as_secs_f64()),
            NoReply::OutOfTime => "(no reply before the check's time ran out: the child was killed)".into(),
            NoReply::TooLong => format!("(a reply longer than the {} MiB cap, not read: the child was killed)", MAX_LINE >> 20),
            NoReply::Interrupted => "(no reply: the grading was interrupted)".into(),
        }
    }
}

/// What a child's calls share, under one lock.
#[derive(Default)]
struct State {
    running: Option<Running>,
    /// The methods of the requests that got no reply within the timeout.
    timeouts: Vec<String>,
    /// Why the child is not asked any more (it cannot answer, it is unresponsive).
    given_up: Option<String>,
    /// Lines of its stdout that were no reply (debugging output): how many, and the first
    /// few (clipped). They cost no point; the report warns of them.
    noise: (usize, Vec<String>),
}

impl State {
    fn end(&mut self) -> Option<ExitStatus> {
        self.running.take().and_then(Running::terminate)
    }
}

/// How a child is started, given the command line (relative paths made absolute) and its
/// working folder: the program, its arguments, environment and working folder. The client
/// adds the pipes. By default `sh -c COMMAND` in its own process group with only `PATH`;
/// a sandbox gives its launcher instead (which starts a session of its own).
pub type Spawner = Arc<dyn Fn(&str, &std::path::Path) -> Command + Send + Sync>;

/// A submission living in another process.
pub struct ProcessSubmission {
    /// The command line as run, relative paths made absolute.
    command: String,
    timeout: Duration,
    workdir: std::path::PathBuf,
    spawner: Option<Spawner>,
    state: Mutex<State>,
    /// Set by [`ProcessSubmission::shutdown`]: no child is started any more.
    closed: AtomicBool,
    /// The process group of the running child (0 if none), readable without the lock.
    group: AtomicU32,
}

impl ProcessSubmission {
    /// `command` is run by `sh -c`, with its relative paths made absolute
    /// ([`super::command::absolute_paths`], against the current directory); each request must
    /// be answered within `timeout`.
    pub fn new(command: &str, timeout: Duration) -> Result<Self, String> {
        static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
        let serial = NEXT.fetch_add(1, Ordering::Relaxed);
        let workdir = std::env::temp_dir().join(format!("midterm-child-{}-{serial}", std::process::id()));
        std::fs::create_dir_all(&workdir).map_err(|e| format!("cannot create the child's folder {}: {e}", workdir.display()))?;
        let command = match std::env::current_dir() {
            Ok(cwd) => super::command::absolute_paths(command, &cwd),
            Err(_) => command.to_string(),
        };
        Ok(ProcessSubmission { command, timeout, workdir, spawner: None, state: Mutex::default(), closed: AtomicBool::new(false), group: AtomicU32::new(0) })
    }

    /// The same child, started by `spawner` instead of `sh -c` (a sandbox's launcher).
    pub fn with_spawner(mut self, spawner: Spawner) -> Self {
        self.spawner = Some(spawner);
        self
    }

    /// A warning on the child's stdout lines that were no reply, if it wrote any: they cost
    /// no point, but they slow the grading and belong on stderr.
    pub fn warnings(&self) -> Option<String> {
        let state = self.lock();
        let (count, first) = &state.noise;
        (*count > 0).then(|| {
            format!(
                "warning: the program wrote {count} line{} on stdout that {} not a reply (stdout carries only the replies; write debugging output to stderr); they were ignored, e.g. {}",
                if *count == 1 { "" } else { "s" },
                if *count == 1 { "is" } else { "are" },
                first.iter().map(|l| format!("{l:?}")).collect::<Vec<_>>().join(", ")
            )
        })
    }

    /// The command line as it is run (relative paths made absolute).
    pub fn command(&self) -> &str {
        &self.command
    }

    /// The child's own working directory (removed by [`ProcessSubmission::shutdown`]).
    pub fn workdir(&self) -> &std::path::Path {
        &self.workdir
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, State> {
        self.state.lock().unwrap_or_else(|p| p.into_inner())
    }

    fn start(&self) -> Result<Running, String> {
        #[cfg(unix)]
        interrupt::install();
        let mut command = match &self.spawner {
            Some(spawn) => spawn(&self.command, &self.workdir),
            None => {
                let mut sh = Command::new("sh");
                #[cfg(unix)]
                std::os::unix::process::CommandExt::process_group(&mut sh, 0);
                sh.arg("-c").arg(&self.command).env_clear().env("PATH", std::env::var_os("PATH").unwrap_or_default()).current_dir(&self.workdir);
                sh
            }
        };
        #[cfg(target_os = "linux")]
        // SAFETY: the closure runs in the forked child before exec and only makes a system
        // call (prctl), which is async-signal-safe.
        unsafe {
            std::os::unix::process::CommandExt::pre_exec(&mut command, || {
                // Orphans below the child stay below it (a failure only weakens the cleanup).
                let _ = reaper::become_subreaper();
                Ok(())
            });
        }
        let mut child = command
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|e| format!("cannot start `{}`: {e}", self.command))?;
        self.group.store(child.id(), Ordering::SeqCst);
        #[cfg(unix)]
        interrupt::register(child.id());
        let (Some(stdin), Some(stdout), Some(child_stderr)) = (child.stdin.take(), child.stdout.take(), child.stderr.take()) else {
            unreachable!("all three are piped")
        };
        let stderr = Arc::new(Mutex::new(StderrLog::default()));
        let log = stderr.clone();
        std::thread::spawn(move || {
            let mut reader = BufReader::new(child_stderr);
            let mut read = 0usize;
            // A line longer than the cap arrives in pieces: memory stays bounded.
            while let Ok(Some(line)) = capped_line(&mut reader, MAX_STDERR_LINE) {
                read += line.as_ref().map_or_else(Vec::len, Vec::len) + 1;
                log.lock().unwrap_or_else(|p| p.into_inner()).push(text(line.unwrap_or_else(|piece| piece)));
                if read > MAX_STDERR {
                    // Past the cap the rest is drained unread, so the child never blocks on
                    // a full pipe and the grading does not pay for its output line by line.
                    log.lock().unwrap_or_else(|p| p.into_inner()).push(format!("[the child wrote over {} MiB to stderr: the rest is not kept]", MAX_STDERR >> 20));
                    let _ = std::io::copy(&mut reader, &mut std::io::sink());
                    break;
                }
            }
            log.lock().unwrap_or_else(|p| p.into_inner()).closed = true;
        });
        let (tx, lines) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            let mut reader = BufReader::new(stdout);
            while let Ok(Some(line)) = capped_line(&mut reader, MAX_LINE) {
                // A reply over the cap is not read further (the client kills the child).
                let (line, too_long) = match line {
                    Ok(l) => (Line::Text(text(l)), false),
                    Err(_) => (Line::TooLong, true),
                };
                if tx.send(line).is_err() || too_long {
                    break;
                }
            }
        });
        let running = Running { child, stdin, lines, stderr, next_id: 1 };
        // A shutdown while it started: it must not outlive the grading.
        if self.closed.load(Ordering::SeqCst) {
            running.terminate();
            return Err("the grading is over (the child was stopped)".into());
        }
        Ok(running)
    }

    /// Why no request is sent at all now, if so.
    fn refusal(&self, state: &State) -> Option<String> {
        if interrupted() {
            return Some("the grading was interrupted".into());
        }
        if self.closed.load(Ordering::SeqCst) {
            return Some("the grading is over (the child was stopped)".into());
        }
        state.given_up.clone()
    }

    /// Sends one request to the running child and waits up to `wait` for its reply line;
    /// records both (or why there is no reply) in the check's transcript. On a fault the
    /// child is terminated.
    fn round_trip(&self, state: &mut State, method: &str, params: Value, wait: Duration) -> Result<(u64, String), NoReply> {
        let run = state.running.as_mut().expect("started by the caller");
        let id = run.next_id;
        run.next_id += 1;
        let request = json!({"jsonrpc": "2.0", "id": id, "method": method, "params": params}).to_string();
        let delivered = writeln!(run.stdin, "{request}").and_then(|_| run.stdin.flush()).is_ok();
        let deadline = Instant::now() + wait;
        let left = || deadline.saturating_duration_since(Instant::now());
        let mut reply = if delivered { Some(run.await_line(left())) } else { None };
        // A line that is not JSON at all is the child's debugging output, not its reply:
        // noted (it costs no point), and the reply awaited after it.
        while let Some(Ok(Line::Text(line))) = &reply {
            if !is_noise(line) {
                break;
            }
            state.noise.0 += 1;
            if state.noise.1.len() < NOISE_KEPT {
                state.noise.1.push(line.chars().take(200).collect());
            }
            reply = Some(state.running.as_mut().expect("running").await_line(left()));
        }
        let run = state.running.as_mut().expect("started by the caller");
        let fault = match reply {
            Some(Ok(Line::Text(line))) => {
                record(&request, &line);
                return Ok((id, line));
            }
            // An interrupt kills the child: that is why it is gone.
            Some(Err(Wait::Interrupted)) => NoReply::Interrupted,
            _ if interrupted() => NoReply::Interrupted,
            Some(Ok(Line::TooLong)) => NoReply::TooLong,
            Some(Err(Wait::Expired)) if wait < self.timeout => NoReply::OutOfTime,
            Some(Err(Wait::Expired)) => NoReply::Timeout,
            // It closed its stdin or stdout, or exited: say how, if it ended by itself.
            None | Some(Err(Wait::Closed)) => {
                let by_itself = run.exited(Duration::from_millis(300));
                let status = state.end();
                let how = match (by_itself, delivered) {
                    (true, _) => ending(status),
                    (false, true) => "closed its stdout".into(),
                    (false, false) => "closed its stdin".into(),
                };
                NoReply::Ended { how, delivered }
            }
        };
        state.end();
        record(&request, &fault.label(self.timeout));
        Err(fault)
    }

    /// The running child and the stderr mark of a call, the child started if need be. The
    /// first call to a child just started owns its stderr from the start: what it wrote
    /// while starting (a crash, an import error) may have been read before the call.
    fn ready(&self, state: &mut State) -> Result<StderrMark, String> {
        let fresh = state.running.is_none();
        if fresh {
            state.running = Some(self.start()?);
        }
        let log = state.running.as_ref().expect("just started").stderr.clone();
        let mark = if fresh { 0 } else { log.lock().unwrap_or_else(|p| p.into_inner()).count };
        Ok(StderrMark { log, mark })
    }

    /// Starts the child and sends it one request outside the contract ([`PROBE`]), which a
    /// conforming child answers `-32601`; any reply line will do. A child that cannot
    /// answer it (it exits or closes its stdout first, or does not reply within the timeout)
    /// is given up: `Err` says why, with its exit status and stderr, and every later call
    /// is unanswered at once with that reason.
    pub fn probe(&self) -> Result<(), String> {
        let mut state = self.lock();
        if let Some(why) = self.refusal(&state) {
            return Err(why);
        }
        let why = match self.ready(&mut state) {
            Err(why) => why,
            Ok(stderr) => {
                let why = match self.round_trip(&mut state, PROBE, json!({}), self.timeout) {
                    // It writes to its stdout: it can answer (the calls say what is wrong).
                    Ok(_) | Err(NoReply::TooLong | NoReply::OutOfTime) => return Ok(()),
                    Err(NoReply::Interrupted) => return Err("the grading was interrupted".into()),
                    Err(NoReply::Timeout) => format!("no reply to the first request ({PROBE}) within {:.1} s (a child that starts slowly needs a longer --timeout)", self.timeout.as_secs_f64()),
                    Err(NoReply::Ended { how, .. }) => format!("it {how} before answering the first request ({PROBE})"),
                };
                stderr.attach(why, true)
            }
        };
        let why = format!("the child cannot answer: {why}");
        state.given_up = Some(why.clone());
        Err(why)
    }

    /// One request: its `result`, or why there is none (with what the child wrote to
    /// stderr meanwhile). The wait is bounded by the timeout and the check's time left.
    pub fn call(&self, method: &str, params: Value) -> Answer<Value> {
        let mut state = self.lock();
        if let Some(why) = self.refusal(&state) {
            return Err(Unavailable::Unanswered(why));
        }
        let wait = match context::remaining() {
            Some(left) if left.is_zero() => return Err(Unavailable::Unanswered(format!("{method}: not asked: the check's time is up"))),
            Some(left) => left.min(self.timeout),
            None => self.timeout,
        };
        let stderr = self.ready(&mut state).map_err(|why| Unavailable::Unanswered(format!("{method}: {why}")))?;
        let answer = match self.round_trip(&mut state, method, params, wait) {
            Ok((id, line)) => Self::reply(&mut state, method, id, &line),
            Err(fault) => Err(self.unavailable(&mut state, method, fault)),
        };
        let gone = state.running.is_none();
        match answer {
            Err(Unavailable::Failed(why)) => Err(Unavailable::Failed(stderr.attach(why, gone))),
            Err(Unavailable::Unanswered(why)) if !interrupted() => Err(Unavailable::Unanswered(stderr.attach(why, gone))),
            other => other,
        }
    }

    /// What a call that got no reply line comes to; counts its timeout.
    fn unavailable(&self, state: &mut State, method: &str, fault: NoReply) -> Unavailable {
        let seconds = self.timeout.as_secs_f64();
        match fault {
            NoReply::Ended { how, delivered: true } => Unavailable::Failed(format!("{method}: the child {how} before answering (it will be restarted)")),
            NoReply::Ended { how, delivered: false } => Unavailable::Failed(format!("{method}: the child {how} before the request could be sent (it will be restarted)")),
            NoReply::TooLong => Unavailable::Failed(format!("{method}: the reply exceeded the {} MiB line cap (the child was killed and will be restarted)", MAX_LINE >> 20)),
            NoReply::Interrupted => Unavailable::Unanswered(format!("{method}: the grading was interrupted")),
            NoReply::OutOfTime => Unavailable::Unanswered(format!("{method}: the check's time ran out while waiting for the reply (the child was killed and will be restarted)")),
            NoReply::Timeout => {
                state.timeouts.push(method.to_string());
                let n = state.timeouts.len();
                if n >= UNRESPONSIVE_AFTER {
                    state.given_up = Some(format!("the child is unresponsive: {n} requests got no reply within {seconds:.1} s ({})", state.timeouts.join(", ")));
                    Unavailable::Unanswered(format!("{method}: no answer within {seconds:.1} s; after {n} such requests the child is not asked again"))
                } else {
                    Unavailable::Unanswered(format!("{method}: no answer within {seconds:.1} s (the child was killed and will be restarted)"))
                }
            }
        }
    }

    /// A reply line read as the reply to request `id`.
    fn reply(state: &mut State, method: &str, id: u64, line: &str) -> Answer<Value> {
        let excerpt = || line.chars().take(200).collect::<String>();
        let reply: Value = match serde_json::from_str(line) {
            Ok(v) => v,
            // Python's json.dumps writes NaN and Infinity, which JSON does not have: say so,
            // and keep the child (the reply is still one line, in step with the request).
            Err(_) if non_finite_as_null(line).and_then(|l| serde_json::from_str::<Value>(&l).ok()).is_some_and(|r| r["id"] == json!(id)) => {
                return Err(Unavailable::Failed(format!("{method}: the reply contains NaN or Infinity (a non-finite result; JSON has no such numbers): {}", excerpt())));
            }
            // A protocol violation is no property of the input: the check errors at once
            // (its case is not shrunk) and the next one gets a fresh child.
            Err(e) => {
                state.end();
                return Err(Unavailable::Unanswered(format!("{method}: a protocol violation: malformed JSON from the child ({e}): {} (the child was restarted)", excerpt())));
            }
        };
        if reply["id"] != json!(id) {
            state.end();
            return Err(Unavailable::Unanswered(format!("{method}: a protocol violation: a reply with id {} to request {id}: {} (the child was restarted)", reply["id"], excerpt())));
        }
        if let Some(err) = reply.get("error") {
            if err["code"] == json!(-32601) {
                return Err(Unavailable::NotImplemented);
            }
            return Err(Unavailable::Failed(format!("{method}: {}", err["message"].as_str().unwrap_or("error without message"))));
        }
        reply.get("result").cloned().ok_or_else(|| Unavailable::Failed(format!("{method}: reply without result")))
    }

    /// Kills the child (with everything it started) now, removes its working directory and
    /// refuses to start another, even if a check abandoned past its time budget still
    /// holds this submission.
    pub fn shutdown(&self) {
        self.closed.store(true, Ordering::SeqCst);
        match self.state.try_lock() {
            Ok(mut state) => {
                state.end();
            }
            // An abandoned check is waiting for the child's reply: kill it without the
            // lock; that check then sees the child exit and reaps it.
            Err(_) => {
                #[cfg(unix)]
                if let Ok(pid) = i32::try_from(self.group.load(Ordering::SeqCst)) {
                    // Only a live child: a reaped one's pid may be another process's.
                    if interrupt::is_registered(pid) {
                        reaper::kill_tree(pid);
                    }
                }
            }
        }
        #[cfg(unix)]
        reaper::kill_orphans();
        let _ = std::fs::remove_dir_all(&self.workdir);
    }
}

impl Running {
    /// The child's next stdout line within `wait`, or why there is none.
    fn await_line(&mut self, wait: Duration) -> Result<Line, Wait> {
        let deadline = Instant::now() + wait;
        loop {
            // Wake up now and then to notice an interrupt, or an exit whose stdout a
            // descendant holds open.
            let slice = deadline.saturating_duration_since(Instant::now()).min(Duration::from_millis(50));
            match self.lines.recv_timeout(slice) {
                Ok(line) => return Ok(line),
                Err(_) if interrupted() => return Err(Wait::Interrupted),
                Err(RecvTimeoutError::Disconnected) => return Err(Wait::Closed),
                Err(RecvTimeoutError::Timeout) => {
                    if self.exited(Duration::ZERO) {
                        // Its last line may still be on its way.
                        return self.lines.recv_timeout(Duration::from_millis(100)).map_err(|_| Wait::Closed);
                    }
                    if Instant::now() >= deadline {
                        return Err(Wait::Expired);
                    }
                }
            }
        }
    }
}

/// Why [`Running::await_line`] returned no line.
enum Wait {
    /// The child's stdout closed, or the child exited.
    Closed,
    Expired,
    Interrupted,
}

/// Where a call's stderr starts in the child's stderr log.
struct StderrMark {
    log: Arc<Mutex<StderrLog>>,
    mark: u64,
}

impl StderrMark {
    /// `why` with the (last 12) stderr lines written since the mark. A child that is
    /// `gone` may still be flushing its stderr: its end is awaited, briefly.
    fn attach(&self, why: String, gone: bool) -> String {
        let lock = || self.log.lock().unwrap_or_else(|p| p.into_inner());
        let deadline = Instant::now() + Duration::from_millis(500).min(context::remaining().unwrap_or(Duration::MAX));
        while gone && !lock().closed && Instant::now() < deadline {
            std::thread::sleep(Duration::from_millis(5));
        }
        let lines = lock().since(self.mark, 12);
        if lines.is_empty() {
            why
        } else {
            format!("{why}\nthe child's stderr meanwhile:\n  | {}", lines.join("\n  | "))
        }
    }
}

/// Whether a signal stopped the grading ([`interrupt::stop_on_signal`]).
fn interrupted() -> bool {
    #[cfg(unix)]
    return interrupt::stopped();
    #[cfg(not(unix))]
    false
}

impl Drop for ProcessSubmission {
    fn drop(&mut self) {
        self.lock().end();
        let _ = std::fs::remove_dir_all(&self.workdir);
    }
}

/// Longer stderr lines are split into pieces of this size.
const MAX_STDERR_LINE: usize = 64 << 10;

/// The most stderr read line by line from one child (8 MiB); the rest is drained unread.
const MAX_STDERR: usize = 8 << 20;

/// Text of a line from the child (invalid UTF-8 replaced, not an error).
fn text(bytes: Vec<u8>) -> String {
    String::from_utf8_lossy(&bytes).into_owned()
}

/// `line` with the bare tokens `NaN`, `Infinity` and `-Infinity` (outside strings)
/// replaced by `null`, or `None` if it has none.
fn non_finite_as_null(line: &str) -> Option<String> {
    let (mut out, mut in_string, mut escaped, mut found) = (String::with_capacity(line.len()), false, false, false);
    let mut rest = line;
    while let Some(c) = rest.chars().next() {
        if in_string {
            in_string = escaped || c != '"';
            escaped = !escaped && c == '\\';
        } else if c == '"' {
            in_string = true;
        } else if let Some(token) = ["-Infinity", "Infinity", "NaN"].into_iter().find(|t| rest.starts_with(t)) {
            out.push_str("null");
            rest = &rest[token.len()..];
            found = true;
            continue;
        }
        out.push(c);
        rest = &rest[c.len_utf8()..];
    }
    found.then_some(out)
}

fn bad(method: &str, why: String) -> Unavailable {
    Unavailable::Failed(format!("{method}: unusable result: {why}"))
}

impl ProcessSubmission {
    /// A matrix reply; one that is not a matrix is named against `shape`.
    fn mat(&self, method: &str, params: Value, shape: Shape) -> Answer<Mat<f64>> {
        read_mat_as(&self.call(method, params)?, shape).map_err(|e| bad(method, e))
    }
    fn vec(&self, method: &str, params: Value) -> Answer<Vec<f64>> {
        read_vec(&self.call(method, params)?).map_err(|e| bad(method, e))
    }
    fn col(&self, method: &str, params: Value) -> Answer<Col<f64>> {
        read_col(&self.call(method, params)?).map_err(|e| bad(method, e))
    }
}

impl Redundancy for ProcessSubmission {
    fn end_effector_position(&self, c: &Chain, q: &[f64]) -> Answer<[f64; 3]> {
        let m = "redundancy.end_effector_position";
        let v = self.vec(m, json!({"chain": chain(c), "q": q}))?;
        v.try_into().map_err(|v: Vec<f64>| bad(m, format!("{} entries, expected 3", v.len())))
    }
    fn end_effector_jacobian(&self, c: &Chain, q: &[f64]) -> Answer<Mat<f64>> {
        self.mat("redundancy.end_effector_jacobian", json!({"chain": chain(c), "q": q}), Shape::new(6, c.dof()))
    }
    fn pseudoinverse(&self, j: MatRef<'_, f64>) -> Answer<Mat<f64>> {
        self.mat("redundancy.pseudoinverse", json!({"j": mat(j)}), Shape::new(j.ncols(), j.nrows()))
    }
    fn projected_gradient(&self, j: MatRef<'_, f64>, v: &Col<f64>, alpha: f64, grad: &Col<f64>) -> Answer<Col<f64>> {
        self.col("redundancy.projected_gradient", json!({"j": mat(j), "v": col(v), "alpha": alpha, "grad": col(grad)}))
    }
    fn task_priority(&self, j1: MatRef<'_, f64>, v1: &Col<f64>, j2: MatRef<'_, f64>, v2: &Col<f64>) -> Answer<Col<f64>> {
        self.col("redundancy.task_priority", json!({"j1": mat(j1), "v1": col(v1), "j2": mat(j2), "v2": col(v2)}))
    }
    fn clearance(&self, c: &Chain, q: &[f64], o: &Obstacle) -> Answer<ClearanceAnswer> {
        let m = "redundancy.clearance";
        let v = self.call(m, json!({"chain": chain(c), "q": q, "obstacle": obstacle(o)}))?;
        let p = read_vec(&v["closest_point"]).map_err(|e| bad(m, e))?;
        Ok(ClearanceAnswer {
            clearance: v["clearance"].as_f64().ok_or_else(|| bad(m, "clearance is not a number".into()))?,
            closest_point: p.try_into().map_err(|p: Vec<f64>| bad(m, format!("closest_point has {} entries", p.len())))?,
            gradient: read_col(&v["gradient"]).map_err(|e| bad(m, e))?,
        })
    }
}

impl Dynamics for ProcessSubmission {
    fn inverse_dynamics(&self, r: &Robot, q: &[f64], dq: &[f64], ddq: &[f64], gravity: bool, wrench: Option<[f64; 6]>) -> Answer<Vec<f64>> {
        self.vec("dynamics.inverse_dynamics", json!({"robot": robot(r), "q": q, "dq": dq, "ddq": ddq, "gravity": gravity, "wrench": wrench}))
    }
    fn inertia_matrix(&self, r: &Robot, q: &[f64]) -> Answer<Mat<f64>> {
        self.mat("dynamics.inertia_matrix", json!({"robot": robot(r), "q": q}), Shape::new(r.dof(), r.dof()))
    }
    fn velocity_terms(&self, r: &Robot, q: &[f64], dq: &[f64]) -> Answer<Vec<f64>> {
        self.vec("dynamics.velocity_terms", json!({"robot": robot(r), "q": q, "dq": dq}))
    }
    fn gravity_terms(&self, r: &Robot, q: &[f64]) -> Answer<Vec<f64>> {
        self.vec("dynamics.gravity_terms", json!({"robot": robot(r), "q": q}))
    }
    fn factorization(&self, r: &Robot, q: &[f64], dq: &[f64]) -> Answer<Mat<f64>> {
        self.mat("dynamics.factorization", json!({"robot": robot(r), "q": q, "dq": dq}), Shape::new(r.dof(), r.dof()))
    }
    fn jacobian(&self, r: &Robot, q: &[f64]) -> Answer<Mat<f64>> {
        self.mat("dynamics.jacobian", json!({"robot": robot(r), "q": q}), Shape::new(6, r.dof()))
    }
    fn energy(&self, r: &Robot, q: &[f64], dq: &[f64]) -> Answer<(f64, f64)> {
        let m = "dynamics.energy";
        let v = self.call(m, json!({"robot": robot(r), "q": q, "dq": dq}))?;
        match (v["kinetic"].as_f64(), v["potential"].as_f64()) {
            (Some(t), Some(u)) => Ok((t, u)),
            _ => Err(bad(m, format!("expected {{kinetic, potential}}, got {v}"))),
        }
    }
}

impl Ex2Model for ProcessSubmission {
    fn coefficients(&self, p: &Ex2Parameters) -> Answer<Vec<f64>> {
        self.vec("ex2.coefficients", json!({"parameters": p}))
    }
    fn regressor(&self, p: &Ex2Parameters, q: [f64; 2], dq: [f64; 2], ddq: [f64; 2]) -> Answer<Mat<f64>> {
        self.mat("ex2.regressor", json!({"parameters": p, "q": q, "dq": dq, "ddq": ddq}), Shape { rows: Some(2), cols: None })
    }
    fn inertia_matrix(&self, p: &Ex2Parameters, q: [f64; 2]) -> Answer<Mat<f64>> {
        self.mat("ex2.inertia_matrix", json!({"parameters": p, "q": q}), Shape::new(2, 2))
    }
    fn velocity_terms(&self, p: &Ex2Parameters, q: [f64; 2], dq: [f64; 2]) -> Answer<Vec<f64>> {
        self.vec("ex2.velocity_terms", json!({"parameters": p, "q": q, "dq": dq}))
    }
    fn factorization(&self, p: &Ex2Parameters, q: [f64; 2], dq: [f64; 2]) -> Answer<Mat<f64>> {
        self.mat("ex2.factorization", json!({"parameters": p, "q": q, "dq": dq}), Shape::new(2, 2))
    }
    fn gravity_terms(&self, p: &Ex2Parameters, q: [f64; 2]) -> Answer<Vec<f64>> {
        self.vec("ex2.gravity_terms", json!({"parameters": p, "q": q}))
    }
    fn desired_torque(&self, p: &Ex2Parameters, t: f64) -> Answer<Vec<f64>> {
        self.vec("ex2.desired_torque", json!({"parameters": p, "t": t}))
    }
    fn equilibria(&self, p: &Ex2Parameters) -> Answer<Vec<[f64; 2]>> {
        let m = "ex2.equilibria";
        let v = self.call(m, json!({"parameters": p}))?;
        let rows = read_mat_as(&v, Shape { rows: None, cols: Some(2) }).map_err(|e| bad(m, e))?;
        if rows.nrows() > 0 && rows.ncols() != 2 {
            return Err(bad(m, format!("equilibria have {} coordinates, expected 2", rows.ncols())));
        }
        Ok((0..rows.nrows()).map(|i| [rows[(i, 0)], rows[(i, 1)]]).collect())
    }
    fn balancing(&self, p: &Ex2Parameters) -> Answer<Ex2Parameters> {
        let m = "ex2.balancing";
        serde_json::from_value(self.call(m, json!({"parameters": p}))?).map_err(|e| bad(m, e.to_string()))
    }
    fn tip_acceleration(&self, p: &Ex2Parameters, q: [f64; 2], force: [f64; 2]) -> Answer<Vec<f64>> {
        self.vec("ex2.tip_acceleration", json!({"parameters": p, "q": q, "force": force}))
    }
}

impl EnergyDecrease for ProcessSubmission {
    fn fastest_energy_decrease(&self, r: &Robot, q: &[f64], dq: &[f64], bounds: &[f64]) -> Answer<Vec<f64>> {
        self.vec("energy.fastest_energy_decrease", json!({"robot": robot(r), "q": q, "dq": dq, "bounds": bounds}))
    }
    fn energy_decrease_at_rest(&self, r: &Robot, q: &[f64], bounds: &[f64]) -> Answer<Vec<f64>> {
        self.vec("energy.energy_decrease_at_rest", json!({"robot": robot(r), "q": q, "bounds": bounds}))
    }
}

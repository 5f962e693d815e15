//! The client side: a child process that speaks the protocol, as a [`Submission`].
//!
//! Every contract method becomes one request; a JSON-RPC error `-32601` is "not
//! implemented". A child that crashes, hangs past the per-request timeout, writes garbage or
//! exits is reported as a failure of that call; it is killed and restarted for the next one.
//! The child gets a clean environment and its own empty working directory, and is told only
//! what each request needs. Its stderr is captured: the lines it wrote during a failed call
//! (a Python traceback, say) are appended to that call's failure message, so they reach the
//! report.

use super::wire::*;
use crate::contract::{Answer, ClearanceAnswer, Dynamics, EnergyDecrease, Ex2Model, Ex2Parameters, Redundancy, Unavailable};
use faer::{Col, Mat, MatRef};
use oracle::chain::Chain;
use oracle::clearance::Obstacle;
use oracle::dynamics::Robot;
use serde_json::{json, Value};
use std::io::{BufReader, Write};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::mpsc::{Receiver, RecvTimeoutError};
use std::sync::Mutex;
use std::time::Duration;

use crate::grade::context::record;

struct Running {
    child: Child,
    stdin: ChildStdin,
    lines: Receiver<String>,
    stderr: std::sync::Arc<Mutex<StderrLog>>,
    next_id: u64,
}

impl Running {
    /// Kills the child and everything it started (its process group, on Unix) and reaps it,
    /// so that no zombie or orphan is left.
    fn terminate(mut self) {
        // Unregistered first: once reaped, its pid may belong to another process.
        #[cfg(unix)]
        interrupt::unregister(self.child.id());
        #[cfg(unix)]
        if let Ok(pid) = i32::try_from(self.child.id()) {
            // SAFETY: kill(2) with a negative pid signals the process group the child leads
            // (it was started with `process_group(0)`); it touches no memory of ours.
            unsafe {
                libc::kill(-pid, libc::SIGKILL);
            }
        }
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// Children killed when the harness itself is interrupted (SIGINT, SIGTERM, SIGHUP).
///
/// A child leads its own process group, so a Ctrl-C at the terminal does not reach it; and a
/// child that does not read its stdin would outlive the harness. The handler kills every
/// registered group, then lets the signal take its default course.
#[cfg(unix)]
mod interrupt {
    use std::sync::atomic::{AtomicI32, Ordering};
    use std::sync::Once;

    /// Live process groups (0 = free slot). More children than slots are still killed at
    /// the end as usual, only not on an interrupt.
    static GROUPS: [AtomicI32; 64] = [const { AtomicI32::new(0) }; 64];
    static INSTALL: Once = Once::new();
    const SIGNALS: [libc::c_int; 3] = [libc::SIGINT, libc::SIGTERM, libc::SIGHUP];

    extern "C" fn on_signal(signal: libc::c_int) {
        // Only async-signal-safe calls: atomics, kill(2), signal(2), raise(3).
        for slot in &GROUPS {
            let pid = slot.load(Ordering::SeqCst);
            if pid > 0 {
                // SAFETY: kill(2) signals the child's process group; no memory is touched.
                unsafe {
                    libc::kill(-pid, libc::SIGKILL);
                }
            }
        }
        // SAFETY: restoring the default disposition and re-raising ends the harness as
        // the signal would have.
        unsafe {
            libc::signal(signal, libc::SIG_DFL);
            libc::raise(signal);
        }
    }

    /// Installs the handler (once).
    pub(super) fn install() {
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

    /// Tracks the process group `pid` until [`unregister`].
    pub(super) fn register(pid: u32) {
        let Ok(pid) = i32::try_from(pid) else { return };
        for slot in &GROUPS {
            if slot.compare_exchange(0, pid, Ordering::SeqCst, Ordering::SeqCst).is_ok() {
                return;
            }
        }
    }

    pub(super) fn unregister(pid: u32) {
        let Ok(pid) = i32::try_from(pid) else { return };
        for slot in &GROUPS {
            if slot.compare_exchange(pid, 0, Ordering::SeqCst, Ordering::SeqCst).is_ok() {
                return;
            }
        }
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

/// A submission living in another process.
pub struct ProcessSubmission {
    /// The command line as run, relative paths made absolute.
    command: String,
    timeout: Duration,
    workdir: std::path::PathBuf,
    running: Mutex<Option<Running>>,
    /// Set by [`ProcessSubmission::shutdown`]: no child is started any more.
    closed: std::sync::atomic::AtomicBool,
    /// The process group of the running child (0 if none), readable without the lock.
    group: std::sync::atomic::AtomicU32,
}

impl ProcessSubmission {
    /// `command` is run by `sh -c`, with its relative paths made absolute
    /// ([`super::command::absolute_paths`], against the current directory); each request must
    /// be answered within `timeout`.
    pub fn new(command: &str, timeout: Duration) -> Result<Self, String> {
        static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
        let serial = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let workdir = std::env::temp_dir().join(format!("midterm-child-{}-{serial}", std::process::id()));
        std::fs::create_dir_all(&workdir).map_err(|e| format!("cannot create the child's folder {}: {e}", workdir.display()))?;
        let command = match std::env::current_dir() {
            Ok(cwd) => super::command::absolute_paths(command, &cwd),
            Err(_) => command.to_string(),
        };
        Ok(ProcessSubmission { command, timeout, workdir, running: Mutex::new(None), closed: Default::default(), group: Default::default() })
    }

    /// The command line as it is run (relative paths made absolute).
    pub fn command(&self) -> &str {
        &self.command
    }

    fn start(&self) -> Result<Running, String> {
        #[cfg(unix)]
        interrupt::install();
        let mut command = Command::new("sh");
        #[cfg(unix)]
        std::os::unix::process::CommandExt::process_group(&mut command, 0);
        let mut child = command
            .arg("-c")
            .arg(&self.command)
            .env_clear()
            .env("PATH", std::env::var_os("PATH").unwrap_or_default())
            .current_dir(&self.workdir)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|e| format!("cannot start `{}`: {e}", self.command))?;
        self.group.store(child.id(), std::sync::atomic::Ordering::SeqCst);
        #[cfg(unix)]
        interrupt::register(child.id());
        let stdin = child.stdin.take().ok_or("no stdin")?;
        let stdout = child.stdout.take().ok_or("no stdout")?;
        let child_stderr = child.stderr.take().ok_or("no stderr")?;
        let stderr = std::sync::Arc::new(Mutex::new(StderrLog::default()));
        let log = stderr.clone();
        std::thread::spawn(move || {
            let mut reader = BufReader::new(child_stderr);
            // A line longer than the cap arrives in pieces: memory stays bounded.
            while let Ok(Some(line)) = capped_line(&mut reader, MAX_STDERR_LINE) {
                log.lock().unwrap_or_else(|p| p.into_inner()).push(text(line.unwrap_or_else(|piece| piece)));
            }
            log.lock().unwrap_or_else(|p| p.into_inner()).closed = true;
        });
        let (tx, lines) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            let mut reader = BufReader::new(stdout);
            while let Ok(Some(line)) = capped_line(&mut reader, MAX_LINE) {
                // A reply over the cap is not read further: the client sees a non-JSON
                // line naming the problem, and kills the child.
                let (line, too_long) = match line {
                    Ok(l) => (text(l), false),
                    Err(_) => (format!("<a reply line longer than {} MiB>", MAX_LINE >> 20), true),
                };
                if tx.send(line).is_err() || too_long {
                    break;
                }
            }
        });
        Ok(Running { child, stdin, lines, stderr, next_id: 1 })
    }

    /// One request: its `result`, or why there is none (with what the child wrote to
    /// stderr meanwhile).
    pub fn call(&self, method: &str, params: Value) -> Answer<Value> {
        let mut guard = self.running.lock().unwrap_or_else(|p| p.into_inner());
        if self.closed.load(std::sync::atomic::Ordering::SeqCst) {
            return Err(Unavailable::Failed(format!("{method}: the grading is over (the child was stopped)")));
        }
        if guard.is_none() {
            *guard = Some(self.start().map_err(Unavailable::Failed)?);
        }
        let run = guard.as_ref().expect("started");
        let (log, mark) = (run.stderr.clone(), run.stderr.lock().unwrap_or_else(|p| p.into_inner()).count);
        let answer = Self::exchange(&mut guard, self.timeout, method, params);
        match answer {
            Err(Unavailable::Failed(why)) => {
                // A child that died may still be flushing its stderr: wait for its end, briefly.
                let deadline = std::time::Instant::now() + Duration::from_millis(500);
                while guard.is_none() && !log.lock().unwrap_or_else(|p| p.into_inner()).closed && std::time::Instant::now() < deadline {
                    std::thread::sleep(Duration::from_millis(5));
                }
                let lines = log.lock().unwrap_or_else(|p| p.into_inner()).since(mark, 12);
                if lines.is_empty() {
                    Err(Unavailable::Failed(why))
                } else {
                    Err(Unavailable::Failed(format!("{why}\nthe child's stderr meanwhile:\n  | {}", lines.join("\n  | "))))
                }
            }
            other => other,
        }
    }

    fn exchange(guard: &mut std::sync::MutexGuard<'_, Option<Running>>, timeout: Duration, method: &str, params: Value) -> Answer<Value> {
        let run = guard.as_mut().expect("started");
        let id = run.next_id;
        run.next_id += 1;
        let request = json!({"jsonrpc": "2.0", "id": id, "method": method, "params": params}).to_string();
        let fail = |guard: &mut std::sync::MutexGuard<'_, Option<Running>>, why: String| {
            if let Some(r) = guard.take() {
                r.terminate();
            }
            Err(Unavailable::Failed(why))
        };
        if writeln!(run.stdin, "{request}").and_then(|_| run.stdin.flush()).is_err() {
            return fail(guard, format!("{method}: the child process exited (it will be restarted)"));
        }
        let line = match run.lines.recv_timeout(timeout) {
            Ok(l) => l,
            Err(RecvTimeoutError::Timeout) => {
                record(&request, "(no reply within the timeout)");
                return fail(guard, format!("{method}: no answer within {:.1} s (the child was killed and will be restarted)", timeout.as_secs_f64()));
            }
            Err(RecvTimeoutError::Disconnected) => {
                record(&request, "(the child exited)");
                return fail(guard, format!("{method}: the child process exited before answering (it will be restarted)"));
            }
        };
        record(&request, &line);
        let excerpt = || line.chars().take(200).collect::<String>();
        let reply: Value = match serde_json::from_str(&line) {
            Ok(v) => v,
            // Python's json.dumps writes NaN and Infinity, which JSON does not have: say so,
            // and keep the child (the reply is still one line, in step with the request).
            Err(_) if non_finite_as_null(&line).and_then(|l| serde_json::from_str::<Value>(&l).ok()).is_some_and(|r| r["id"] == json!(id)) => {
                return Err(Unavailable::Failed(format!("{method}: the reply contains NaN or Infinity (a non-finite result; JSON has no such numbers): {}", excerpt())));
            }
            Err(e) => return fail(guard, format!("{method}: malformed JSON from the child ({e}): {} (stdout carries only the replies: write debugging output to stderr)", excerpt())),
        };
        if reply["id"] != json!(id) {
            return fail(guard, format!("{method}: reply with id {} to request {id}", reply["id"]));
        }
        if let Some(err) = reply.get("error") {
            if err["code"] == json!(-32601) {
                return Err(Unavailable::NotImplemented);
            }
            return Err(Unavailable::Failed(format!("{method}: {}", err["message"].as_str().unwrap_or("error without message"))));
        }
        reply.get("result").cloned().ok_or_else(|| Unavailable::Failed(format!("{method}: reply without result")))
    }
}

impl ProcessSubmission {
    /// Kills the child (and its process group) now and refuses to start another, even if
    /// a check abandoned past its time budget still holds this submission.
    pub fn shutdown(&self) {
        self.closed.store(true, std::sync::atomic::Ordering::SeqCst);
        match self.running.try_lock() {
            Ok(mut guard) => {
                if let Some(r) = guard.take() {
                    r.terminate();
                }
            }
            // An abandoned check is waiting for the child's reply: kill the group without
            // the lock; that check then sees the child exit and reaps it.
            Err(_) => {
                #[cfg(unix)]
                if let Ok(pid) = i32::try_from(self.group.load(std::sync::atomic::Ordering::SeqCst)) {
                    if pid > 0 {
                        // SAFETY: as in `Running::terminate`.
                        unsafe {
                            libc::kill(-pid, libc::SIGKILL);
                        }
                    }
                }
            }
        }
    }
}

impl Drop for ProcessSubmission {
    fn drop(&mut self) {
        if let Some(r) = self.running.lock().unwrap_or_else(|p| p.into_inner()).take() {
            r.terminate();
        }
        let _ = std::fs::remove_dir_all(&self.workdir);
    }
}

/// Longer stderr lines are split into pieces of this size.
const MAX_STDERR_LINE: usize = 64 << 10;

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

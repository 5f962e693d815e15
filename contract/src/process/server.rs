//! The server side: answers JSON-RPC 2.0 requests (one per line) with any submission, so
//! that a hand-in (a runner calling [`serve`]) or the oracle (`midterm serve`) is graded
//! over the protocol.
//!
//! As the specification (<https://www.jsonrpc.org/specification>) says:
//! - a line that is not JSON, invalid UTF-8 included, is −32700 (`id: null`);
//! - a value that is not a Request object (`"jsonrpc": "2.0"`, a string `method`, `params` an
//!   object or array if present, an `id` that is a string, number or null if present) is
//!   −32600, with its `id` if valid, else `null`;
//! - a notification (a Request without an `id` member) gets no reply, whatever its method;
//! - a batch (an array) is answered with one array of its members' replies, notifications
//!   left out, and not at all if none is left; `[]` is a single −32600;
//! - an unknown method is −32601; invalid params are −32602, naming the parameter (vector
//!   lengths are checked against the robot, chain or matrix before the submission runs).
//!
//! A submission's own failure is −32000; its "not implemented" is −32601.

use super::wire::*;
use crate::{Answer, Ex2Parameters, Submission, Unavailable};
use serde_json::{json, Value};
use std::io::{BufRead, Write};

/// `p[name]` read by `read`; an error names the parameter.
fn get<T>(p: &Value, name: &str, read: impl FnOnce(&Value) -> Result<T, String>) -> Result<T, String> {
    read(&p[name]).map_err(|e| format!("{name}: {e}"))
}

fn number(v: &Value) -> Result<f64, String> {
    v.as_f64().ok_or_else(|| "expected a number".into())
}

fn boolean(v: &Value) -> Result<bool, String> {
    v.as_bool().ok_or_else(|| "expected true or false".into())
}

/// `p[name]`, exactly `N` numbers.
fn numbers<const N: usize>(p: &Value, name: &str) -> Result<[f64; N], String> {
    get(p, name, read_vec)?.try_into().map_err(|x: Vec<f64>| format!("{name}: expected {N} numbers, got {}", x.len()))
}

/// `p["wrench"]`: 6 numbers, or `null` for none.
fn wrench(p: &Value) -> Result<Option<[f64; 6]>, String> {
    if p["wrench"].is_null() {
        return Ok(None);
    }
    numbers(p, "wrench").map(Some)
}

fn matrix(m: faer::Mat<f64>) -> Value {
    mat(m.as_ref())
}

/// `Ok` if the two sizes agree, else why: `agree(("q", 3, "entries"), ("the robot", 2, "joints"))`
/// is "q has 3 entries, the robot has 2 joints".
fn agree((a, m, of_a): (&str, usize, &str), (b, n, of_b): (&str, usize, &str)) -> Result<(), String> {
    if m == n {
        return Ok(());
    }
    Err(format!("{a} has {}, {b} has {}", count(m, of_a), count(n, of_b)))
}

/// `p[name]`, a joint vector of `owner` (the robot or the chain), which has `n` joints.
fn joints(p: &Value, name: &str, owner: &str, n: usize) -> Result<Vec<f64>, String> {
    let x = get(p, name, read_vec)?;
    agree((name, x.len(), "entries"), (owner, n, "joints"))?;
    Ok(x)
}

fn dispatch(s: &dyn Submission, method: &str, p: &Value) -> Result<Answer<Value>, String> {
    match method {
        "redundancy.end_effector_position" | "redundancy.end_effector_jacobian" | "redundancy.clearance" => on_chain(s, method, p),
        "redundancy.pseudoinverse" | "redundancy.projected_gradient" | "redundancy.task_priority" => on_matrices(s, method, p),
        m if m.starts_with("ex2.") => on_ex2(s, method, p),
        m if m.starts_with("dynamics.") || m.starts_with("energy.") => on_robot(s, method, p),
        _ => Ok(Err(Unavailable::NotImplemented)),
    }
}

/// The methods on a `chain` at `q`.
fn on_chain(s: &dyn Submission, method: &str, p: &Value) -> Result<Answer<Value>, String> {
    use crate::Redundancy;
    let c = read_chain(&p["chain"])?;
    let q = joints(p, "q", "the chain", c.dof())?;
    Ok(match method {
        "redundancy.end_effector_position" => Redundancy::end_effector_position(s, &c, &q).map(|x| json!(x)),
        "redundancy.end_effector_jacobian" => Redundancy::end_effector_jacobian(s, &c, &q).map(matrix),
        "redundancy.clearance" => s.clearance(&c, &q, &read_obstacle(&p["obstacle"])?).map(|a| json!({"clearance": a.clearance, "closest_point": a.closest_point, "gradient": col(&a.gradient)})),
        _ => Err(Unavailable::NotImplemented),
    })
}

/// The methods on task Jacobians and velocities, whose sizes must fit together.
fn on_matrices(s: &dyn Submission, method: &str, p: &Value) -> Result<Answer<Value>, String> {
    Ok(match method {
        "redundancy.pseudoinverse" => s.pseudoinverse(get(p, "j", read_mat)?.as_ref()).map(matrix),
        "redundancy.projected_gradient" => {
            let (j, v, alpha, grad) = (get(p, "j", read_mat)?, get(p, "v", read_col)?, get(p, "alpha", number)?, get(p, "grad", read_col)?);
            agree(("v", v.nrows(), "entries"), ("j", j.nrows(), "rows"))?;
            agree(("grad", grad.nrows(), "entries"), ("j", j.ncols(), "columns"))?;
            s.projected_gradient(j.as_ref(), &v, alpha, &grad).map(|c| col(&c))
        }
        "redundancy.task_priority" => {
            let (j1, v1, j2, v2) = (get(p, "j1", read_mat)?, get(p, "v1", read_col)?, get(p, "j2", read_mat)?, get(p, "v2", read_col)?);
            agree(("v1", v1.nrows(), "entries"), ("j1", j1.nrows(), "rows"))?;
            agree(("j2", j2.ncols(), "columns"), ("j1", j1.ncols(), "columns"))?;
            agree(("v2", v2.nrows(), "entries"), ("j2", j2.nrows(), "rows"))?;
            s.task_priority(j1.as_ref(), &v1, j2.as_ref(), &v2).map(|c| col(&c))
        }
        _ => Err(Unavailable::NotImplemented),
    })
}

/// The methods on a `robot` at `q` (`dynamics.*`, `energy.*`).
fn on_robot(s: &dyn Submission, method: &str, p: &Value) -> Result<Answer<Value>, String> {
    use crate::Dynamics;
    let r = read_robot(&p["robot"])?;
    let joints = |name: &str| joints(p, name, "the robot", r.dof());
    let q = joints("q")?;
    Ok(match method {
        "dynamics.inverse_dynamics" => s.inverse_dynamics(&r, &q, &joints("dq")?, &joints("ddq")?, get(p, "gravity", boolean)?, wrench(p)?).map(|x| json!(x)),
        "dynamics.inertia_matrix" => Dynamics::inertia_matrix(s, &r, &q).map(matrix),
        "dynamics.velocity_terms" => Dynamics::velocity_terms(s, &r, &q, &joints("dq")?).map(|x| json!(x)),
        "dynamics.gravity_terms" => Dynamics::gravity_terms(s, &r, &q).map(|x| json!(x)),
        "dynamics.factorization" => Dynamics::factorization(s, &r, &q, &joints("dq")?).map(matrix),
        "dynamics.jacobian" => Dynamics::jacobian(s, &r, &q).map(matrix),
        "dynamics.energy" => Dynamics::energy(s, &r, &q, &joints("dq")?).map(|(t, u)| json!({"kinetic": t, "potential": u})),
        "energy.fastest_energy_decrease" => s.fastest_energy_decrease(&r, &q, &joints("dq")?, &joints("bounds")?).map(|x| json!(x)),
        "energy.energy_decrease_at_rest" => s.energy_decrease_at_rest(&r, &q, &joints("bounds")?).map(|x| json!(x)),
        _ => Err(Unavailable::NotImplemented),
    })
}

/// The methods on Exercise 2's `parameters` (a 2R robot: `q`, `dq`, `ddq` of 2 numbers).
fn on_ex2(s: &dyn Submission, method: &str, p: &Value) -> Result<Answer<Value>, String> {
    use crate::Ex2Model;
    let e: Ex2Parameters = get(p, "parameters", |v| serde_json::from_value(v.clone()).map_err(|e| e.to_string()))?;
    let two = |name: &str| numbers::<2>(p, name);
    Ok(match method {
        "ex2.coefficients" => s.coefficients(&e).map(|x| json!(x)),
        "ex2.regressor" => s.regressor(&e, two("q")?, two("dq")?, two("ddq")?).map(matrix),
        "ex2.inertia_matrix" => Ex2Model::inertia_matrix(s, &e, two("q")?).map(matrix),
        "ex2.velocity_terms" => Ex2Model::velocity_terms(s, &e, two("q")?, two("dq")?).map(|x| json!(x)),
        "ex2.factorization" => Ex2Model::factorization(s, &e, two("q")?, two("dq")?).map(matrix),
        "ex2.gravity_terms" => Ex2Model::gravity_terms(s, &e, two("q")?).map(|x| json!(x)),
        "ex2.desired_torque" => s.desired_torque(&e, get(p, "t", number)?).map(|x| json!(x)),
        "ex2.equilibria" => s.equilibria(&e).map(|x| json!(x)),
        "ex2.balancing" => s.balancing(&e).map(|x| json!(x)),
        "ex2.tip_acceleration" => s.tip_acceleration(&e, two("q")?, two("force")?).map(|x| json!(x)),
        _ => Err(Unavailable::NotImplemented),
    })
}

/// Answers one line: a request, or a batch of them (an array). `None` when nothing may be
/// sent back: a notification, a batch of notifications only, a blank line. JSON text is
/// UTF-8: a line that is not (a Latin-1 `é`, say) is a parse error like any other.
pub fn respond(s: &dyn Submission, line: impl AsRef<[u8]>) -> Option<Value> {
    let line = line.as_ref();
    if line.iter().all(u8::is_ascii_whitespace) {
        return None;
    }
    match parse(line) {
        Err(why) => Some(error(Value::Null, -32700, format!("parse error: {why}"))),
        Ok(Value::Array(batch)) => answer_batch(s, &batch),
        Ok(request) => answer(s, &request),
    }
}

/// A batch: the replies to its members, notifications left out, as one array; no reply if
/// none is left. The empty batch is a single −32600 (not an array).
fn answer_batch(s: &dyn Submission, batch: &[Value]) -> Option<Value> {
    if batch.is_empty() {
        return Some(error(Value::Null, -32600, "invalid request: an empty batch".into()));
    }
    let replies: Vec<Value> = batch.iter().filter_map(|request| answer(s, request)).collect();
    (!replies.is_empty()).then_some(Value::Array(replies))
}

/// A valid Request object.
struct Request<'a> {
    /// `None` for a notification (no `id` member; `"id": null` is a request).
    id: Option<&'a Value>,
    method: &'a str,
    /// `null` if absent.
    params: &'a Value,
}

static NULL: Value = Value::Null;

/// `v` as a Request object, or the −32600 reply it gets: with its `id` if that is valid,
/// else `id: null`. An invalid object without `id` is no notification, so it is answered.
fn request(v: &Value) -> Result<Request<'_>, Value> {
    let invalid = |id: &Value, why: &str| error(id.clone(), -32600, format!("invalid request: {why}"));
    let Some(object) = v.as_object() else {
        return Err(invalid(&NULL, "expected an object"));
    };
    let id = object.get("id");
    if id.is_some_and(|id| !(id.is_string() || id.is_number() || id.is_null())) {
        return Err(invalid(&NULL, "id must be a string, a number or null"));
    }
    let reply_id = id.unwrap_or(&NULL);
    if object.get("jsonrpc").and_then(Value::as_str) != Some("2.0") {
        return Err(invalid(reply_id, r#"jsonrpc must be "2.0""#));
    }
    let Some(method) = object.get("method").and_then(Value::as_str) else {
        return Err(invalid(reply_id, "method must be a string"));
    };
    let params = match object.get("params") {
        None => &NULL,
        Some(p) if p.is_object() || p.is_array() => p,
        Some(_) => return Err(invalid(reply_id, "params must be an object or an array")),
    };
    Ok(Request { id, method, params })
}

/// The reply to one member of a line; `None` for a notification, which is not run either
/// (every method is a pure function, so there is nothing to do without a reply).
fn answer(s: &dyn Submission, v: &Value) -> Option<Value> {
    let Request { id, method, params } = match request(v) {
        Ok(r) => r,
        Err(reply) => return Some(reply),
    };
    let id = id?.clone();
    if !super::METHODS.contains(&method) {
        return Some(error(id, -32601, format!("method not found: {method}")));
    }
    if !(params.is_object() || params.is_null()) {
        return Some(error(id, -32602, "invalid params: params: expected an object (the methods take named parameters)".into()));
    }
    Some(match dispatch(s, method, params) {
        Err(why) => error(id, -32602, format!("invalid params: {why}")),
        Ok(Err(Unavailable::NotImplemented)) => error(id, -32601, format!("not implemented: {method}")),
        Ok(Err(Unavailable::Failed(why) | Unavailable::Unanswered(why))) => error(id, -32000, why),
        Ok(Ok(result)) => json!({"jsonrpc": "2.0", "id": id, "result": result}),
    })
}

fn parse(line: &[u8]) -> Result<Value, String> {
    let text = std::str::from_utf8(line).map_err(|e| format!("invalid UTF-8 after byte {} (JSON text is UTF-8)", e.valid_up_to()))?;
    serde_json::from_str(text).map_err(|e| e.to_string())
}

fn error(id: Value, code: i64, message: String) -> Value {
    json!({"jsonrpc": "2.0", "id": id, "error": {"code": code, "message": message}})
}

/// Serves `input` until it closes: each line a request, each reply one line of `output`;
/// blank lines are skipped. A line longer than [`MAX_LINE`] (16 MiB) gets one −32600
/// naming the cap, and its rest is discarded unread.
pub fn serve(s: &dyn Submission, mut input: impl BufRead, mut output: impl Write) -> std::io::Result<()> {
    while let Some(line) = capped_line(&mut input, MAX_LINE)? {
        let reply = match line {
            Ok(line) => respond(s, line),
            Err(_) => {
                input.skip_until(b'\n')?;
                Some(error(Value::Null, -32600, format!("invalid request: a line longer than {} MiB (the rest of it was discarded)", MAX_LINE >> 20)))
            }
        };
        if let Some(reply) = reply {
            writeln!(output, "{reply}")?;
            output.flush()?;
        }
    }
    Ok(())
}

//! The server side: answers JSON-RPC 2.0 requests (one per line) with any submission, so
//! `midterm serve` exposes the oracle over the protocol.
//!
//! As the specification (<https://www.jsonrpc.org/specification>) says:
//! - a line that is not JSON, invalid UTF-8 included, is −32700 (`id: null`);
//! - a value that is not a Request object (`"jsonrpc": "2.0"`, a string `method`, `params` an
//!   object or array if present, an `id` that is a string, number or null if present) is
//!   −32600, with its `id` if valid, else `null`;
//! - a notification (a Request without an `id` member) gets no reply, whatever its method;
//! - a batch (an array) is answered with one array of its members' replies, notifications
//!   left out, and not at all if none is left; `[]` is a single −32600;
//! - an unknown method is −32601; invalid params are −32602.
//!
//! A submission's own failure is −32000; its "not implemented" is −32601.

use super::wire::*;
use crate::contract::{Answer, Ex2Parameters, Submission, Unavailable};
use serde_json::{json, Value};
use std::io::{BufRead, Write};

fn arr2(v: &Value, what: &str) -> Result<[f64; 2], String> {
    let x = read_vec(v).map_err(|e| format!("{what}: {e}"))?;
    if x.len() != 2 {
        return Err(format!("{what}: expected 2 numbers, got {}", x.len()));
    }
    Ok([x[0], x[1]])
}

fn params(p: &Value) -> Result<Ex2Parameters, String> {
    serde_json::from_value(p["parameters"].clone()).map_err(|e| format!("parameters: {e}"))
}

fn wrench(v: &Value) -> Result<Option<[f64; 6]>, String> {
    if v.is_null() {
        return Ok(None);
    }
    let w = read_vec(v)?;
    if w.len() != 6 {
        return Err("wrench: expected 6 numbers".into());
    }
    Ok(Some([w[0], w[1], w[2], w[3], w[4], w[5]]))
}

fn out<T>(a: Answer<T>, f: impl FnOnce(T) -> Value) -> Answer<Value> {
    a.map(f)
}

fn dispatch(s: &dyn Submission, method: &str, p: &Value) -> Result<Answer<Value>, String> {
    use crate::contract::{Dynamics, EnergyDecrease, Ex2Model, Redundancy};
    let q = || read_vec(&p["q"]).map_err(|e| format!("q: {e}"));
    let dq = || read_vec(&p["dq"]).map_err(|e| format!("dq: {e}"));
    let ddq = || read_vec(&p["ddq"]).map_err(|e| format!("ddq: {e}"));
    let robot = || read_robot(&p["robot"]);
    let chain = || read_chain(&p["chain"]);
    Ok(match method {
        "redundancy.end_effector_position" => out(Redundancy::end_effector_position(s, &chain()?, &q()?), |x| json!(x)),
        "redundancy.end_effector_jacobian" => out(Redundancy::end_effector_jacobian(s, &chain()?, &q()?), |m| mat(m.as_ref())),
        "redundancy.pseudoinverse" => out(s.pseudoinverse(read_mat(&p["j"])?.as_ref()), |m| mat(m.as_ref())),
        "redundancy.projected_gradient" => out(
            s.projected_gradient(read_mat(&p["j"])?.as_ref(), &read_col(&p["v"])?, p["alpha"].as_f64().ok_or("alpha: expected a number")?, &read_col(&p["grad"])?),
            |c| col(&c),
        ),
        "redundancy.task_priority" => out(s.task_priority(read_mat(&p["j1"])?.as_ref(), &read_col(&p["v1"])?, read_mat(&p["j2"])?.as_ref(), &read_col(&p["v2"])?), |c| col(&c)),
        "redundancy.clearance" => out(s.clearance(&chain()?, &q()?, &read_obstacle(&p["obstacle"])?), |c| {
            json!({"clearance": c.clearance, "closest_point": c.closest_point, "gradient": col(&c.gradient)})
        }),
        "dynamics.inverse_dynamics" => out(
            s.inverse_dynamics(&robot()?, &q()?, &dq()?, &ddq()?, p["gravity"].as_bool().ok_or("gravity: expected true or false")?, wrench(&p["wrench"])?),
            |x| json!(x),
        ),
        "dynamics.inertia_matrix" => out(Dynamics::inertia_matrix(s, &robot()?, &q()?), |m| mat(m.as_ref())),
        "dynamics.velocity_terms" => out(Dynamics::velocity_terms(s, &robot()?, &q()?, &dq()?), |x| json!(x)),
        "dynamics.gravity_terms" => out(Dynamics::gravity_terms(s, &robot()?, &q()?), |x| json!(x)),
        "dynamics.factorization" => out(Dynamics::factorization(s, &robot()?, &q()?, &dq()?), |m| mat(m.as_ref())),
        "dynamics.jacobian" => out(Dynamics::jacobian(s, &robot()?, &q()?), |m| mat(m.as_ref())),
        "dynamics.energy" => out(Dynamics::energy(s, &robot()?, &q()?, &dq()?), |(t, u)| json!({"kinetic": t, "potential": u})),
        "ex2.coefficients" => out(s.coefficients(&params(p)?), |x| json!(x)),
        "ex2.regressor" => out(s.regressor(&params(p)?, arr2(&p["q"], "q")?, arr2(&p["dq"], "dq")?, arr2(&p["ddq"], "ddq")?), |m| mat(m.as_ref())),
        "ex2.inertia_matrix" => out(Ex2Model::inertia_matrix(s, &params(p)?, arr2(&p["q"], "q")?), |m| mat(m.as_ref())),
        "ex2.velocity_terms" => out(Ex2Model::velocity_terms(s, &params(p)?, arr2(&p["q"], "q")?, arr2(&p["dq"], "dq")?), |x| json!(x)),
        "ex2.factorization" => out(Ex2Model::factorization(s, &params(p)?, arr2(&p["q"], "q")?, arr2(&p["dq"], "dq")?), |m| mat(m.as_ref())),
        "ex2.gravity_terms" => out(Ex2Model::gravity_terms(s, &params(p)?, arr2(&p["q"], "q")?), |x| json!(x)),
        "ex2.desired_torque" => out(s.desired_torque(&params(p)?, p["t"].as_f64().ok_or("t: expected a number")?), |x| json!(x)),
        "ex2.equilibria" => out(s.equilibria(&params(p)?), |x| json!(x)),
        "ex2.balancing" => out(s.balancing(&params(p)?), |x| json!(x)),
        "ex2.tip_acceleration" => out(s.tip_acceleration(&params(p)?, arr2(&p["q"], "q")?, arr2(&p["force"], "force")?), |x| json!(x)),
        "energy.fastest_energy_decrease" => {
            out(EnergyDecrease::fastest_energy_decrease(s, &robot()?, &q()?, &dq()?, &read_vec(&p["bounds"]).map_err(|e| format!("bounds: {e}"))?), |x| json!(x))
        }
        "energy.energy_decrease_at_rest" => {
            out(EnergyDecrease::energy_decrease_at_rest(s, &robot()?, &q()?, &read_vec(&p["bounds"]).map_err(|e| format!("bounds: {e}"))?), |x| json!(x))
        }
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
        Ok(Err(Unavailable::Failed(why))) => error(id, -32000, why),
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

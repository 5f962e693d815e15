//! The server side: answers JSON-RPC 2.0 requests (one per line) with any submission, so
//! `midterm serve` exposes the oracle over the protocol.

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

enum Outcome {
    Value(Value),
    Unavailable(Unavailable),
    UnknownMethod,
}

fn out<T>(a: Answer<T>, f: impl FnOnce(T) -> Value) -> Outcome {
    match a {
        Ok(x) => Outcome::Value(f(x)),
        Err(u) => Outcome::Unavailable(u),
    }
}

fn dispatch(s: &dyn Submission, method: &str, p: &Value) -> Result<Outcome, String> {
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
        _ => Outcome::UnknownMethod,
    })
}

/// Answers one request line. JSON text is UTF-8: a line that is not (a Latin-1 `é`, say) is
/// a parse error like any other invalid JSON.
pub fn respond(s: &dyn Submission, line: impl AsRef<[u8]>) -> Value {
    let req: Value = match parse(line.as_ref()) {
        Ok(v) => v,
        Err(why) => return error(Value::Null, -32700, format!("parse error: {why}")),
    };
    let id = req["id"].clone();
    let Some(method) = req["method"].as_str() else {
        return error(id, -32600, "invalid request: no method".into());
    };
    match dispatch(s, method, &req["params"]) {
        Err(why) => error(id, -32602, format!("invalid params: {why}")),
        Ok(Outcome::UnknownMethod) => error(id, -32601, format!("method not found: {method}")),
        Ok(Outcome::Unavailable(Unavailable::NotImplemented)) => error(id, -32601, format!("not implemented: {method}")),
        Ok(Outcome::Unavailable(Unavailable::Failed(why))) => error(id, -32000, why),
        Ok(Outcome::Value(v)) => json!({"jsonrpc": "2.0", "id": id, "result": v}),
    }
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
            Ok(line) if line.iter().all(u8::is_ascii_whitespace) => continue,
            Ok(line) => respond(s, line),
            Err(_) => {
                input.skip_until(b'\n')?;
                error(Value::Null, -32600, format!("invalid request: a line longer than {} MiB (the rest of it was discarded)", MAX_LINE >> 20))
            }
        };
        writeln!(output, "{reply}")?;
        output.flush()?;
    }
    Ok(())
}

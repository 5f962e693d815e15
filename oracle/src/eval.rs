//! `eval`: the oracle as a function from one JSON document to another (the `midterm eval`
//! subcommand reads it on stdin and writes the answer on stdout).
//!
//! **Input**
//!
//! ```text
//! {"robot": {"gravity": [gx, gy, gz],
//!            "links": [{"type": "R" | "P", "alpha": .., "a": .., "d": .., "theta": ..,
//!                       "mass": .., "com": [x, y, z], "inertia": [[..], [..], [..]]}, ...],
//!            "lenient": false},
//!  "states": [{"q": [..], "dq": [..], "ddq": [..], "wrench": [fx, fy, fz, mx, my, mz]}, ...]}
//! ```
//!
//! The robot is a [`RobotSpec`]: standard DH, `theta` the offset of a revolute joint, `d`
//! the offset of a prismatic one (both optional, default 0), `alpha` and `theta` numbers
//! (rad) or strings such as `"pi/2"`, `"-90deg"`; `com` and `inertia` (about the centre of
//! mass) in the link's DH frame; `lenient` (optional, default `false`) accepts physically
//! inconsistent inertias, reporting them as warnings. Each state has `q`, `dq`, `ddq` of
//! length `n` and an optional `wrench` `F_e = (f_e, μ_e)`: the wrench the end-effector
//! exerts on the environment, base frame, moment about `O_n` (see [`crate::dynamics`]).
//!
//! **Output** (matrices as arrays of rows), one result per state, in order:
//!
//! ```text
//! {"results": [{"M", "c", "g", "tau", "J", "S", "dM"}, ...], "warnings": ["...", ...]}
//! ```
//!
//! | key | value |
//! | --- | --- |
//! | `M` | `M(q)`, `n×n` |
//! | `c` | `c(q, q̇) = NE_0(q, q̇, 0)`, the centrifugal and Coriolis terms alone |
//! | `g` | `g(q) = NE(q, 0, 0)` with the robot's gravity |
//! | `tau` | `τ = NE(q, q̇, q̈; F_e) = M q̈ + c + g + Jᵀ F_e` (no `Jᵀ F_e` without a wrench) |
//! | `J` | geometric Jacobian of the origin of frame `n`, `6×n`, base frame, linear rows first |
//! | `S` | Christoffel factorization `S_ij = Σ_k Γ_ijk q̇_k` ([`coriolis_matrix`]): `S q̇ = c` |
//! | `dM` | `Ṁ = Σ_k ∂M/∂q_k q̇_k` ([`inertia_matrix_rate`]); `Ṁ − 2S` is skew-symmetric |
//!
//! `warnings` lists the tolerated inconsistencies of a lenient robot (empty otherwise).
//!
//! **Errors** are values naming the offending item by its JSON path (`robot.links[1].com`,
//! `states[2].dq`, …): malformed JSON, a missing or unknown field, a wrong type, a wrong
//! length, a non-finite number (JSON has no NaN or infinity; a literal such as `1e999`
//! that overflows `f64` and an angle string such as `"inf"` are rejected), an unknown joint
//! type, a physically invalid body, and a result that overflows `f64`.

use crate::chain::Joint;
use crate::dynamics::{
    coriolis_matrix, gravity_terms, inertia_matrix, inertia_matrix_rate, inverse_dynamics,
    velocity_terms, Gravity, RigidBody, Robot, Wrench,
};
use crate::error::{ensure_finite, OracleError, Result};
use crate::exam::fixture::{parse_angle, Angle};
use crate::kinematics::jacobian;
use crate::spec::{LinkSpec, RobotSpec};
use faer::Mat;
use serde_json::{Map, Value};

/// [`evaluate`] on the text of a JSON document ([`parse_json`]).
pub fn evaluate_str(text: &str) -> Result<Value> {
    evaluate(&parse_json("input JSON", text)?)
}

/// Parses JSON text, refusing a key repeated in one object (serde_json alone keeps the
/// last one) with the key's path: `cannot read WHAT: robot.links[0].mass: duplicate key at
/// line 6 column 29`.
pub fn parse_json(what: &str, text: &str) -> Result<Value> {
    use serde::de::DeserializeSeed;
    let mut de = serde_json::Deserializer::from_str(text);
    let value = StrictValue("").deserialize(&mut de).and_then(|v| de.end().map(|()| v));
    value.map_err(|e| {
        let hint = if e.to_string().contains("number out of range") {
            " (a number that does not fit a finite f64)"
        } else {
            ""
        };
        parse_error(what, format!("{e}{hint}"))
    })
}

/// A [`Value`] deserialised with its JSON path (`""` at the top), so that a repeated key
/// is an error naming it.
struct StrictValue<'p>(&'p str);

impl StrictValue<'_> {
    fn child(&self, key: &str) -> String {
        if self.0.is_empty() { key.to_string() } else { format!("{}.{key}", self.0) }
    }
}

impl<'de> serde::de::DeserializeSeed<'de> for StrictValue<'_> {
    type Value = Value;
    fn deserialize<D: serde::Deserializer<'de>>(self, d: D) -> std::result::Result<Value, D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de> serde::de::Visitor<'de> for StrictValue<'_> {
    type Value = Value;
    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("a JSON value")
    }
    fn visit_bool<E>(self, b: bool) -> std::result::Result<Value, E> {
        Ok(Value::Bool(b))
    }
    fn visit_i64<E>(self, n: i64) -> std::result::Result<Value, E> {
        Ok(n.into())
    }
    fn visit_u64<E>(self, n: u64) -> std::result::Result<Value, E> {
        Ok(n.into())
    }
    fn visit_f64<E: serde::de::Error>(self, x: f64) -> std::result::Result<Value, E> {
        serde_json::Number::from_f64(x).map(Value::Number).ok_or_else(|| E::custom(format!("{}: non-finite number", self.0)))
    }
    fn visit_str<E>(self, s: &str) -> std::result::Result<Value, E> {
        Ok(Value::String(s.to_owned()))
    }
    fn visit_string<E>(self, s: String) -> std::result::Result<Value, E> {
        Ok(Value::String(s))
    }
    fn visit_unit<E>(self) -> std::result::Result<Value, E> {
        Ok(Value::Null)
    }
    fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> std::result::Result<Value, A::Error> {
        let mut items = Vec::new();
        while let Some(v) = seq.next_element_seed(StrictValue(&format!("{}[{}]", self.0, items.len())))? {
            items.push(v);
        }
        Ok(Value::Array(items))
    }
    fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> std::result::Result<Value, A::Error> {
        let mut out = Map::new();
        while let Some(key) = map.next_key::<String>()? {
            let path = self.child(&key);
            if out.contains_key(&key) {
                return Err(serde::de::Error::custom(format!("{path}: duplicate key")));
            }
            let value = map.next_value_seed(StrictValue(&path))?;
            out.insert(key, value);
        }
        Ok(Value::Object(out))
    }
}

/// Evaluates `M`, `c`, `g`, `τ`, `J`, `S`, `Ṁ` of the robot at every state of the input
/// document (schema in the module documentation).
pub fn evaluate(input: &Value) -> Result<Value> {
    let top = object(input, "input")?;
    only_keys(top, "input", &["robot", "states"])?;
    let (robot, warnings) = parse_robot(required(top, "input", "robot")?)?;
    let states = array(required(top, "input", "states")?, "states")?;
    let results = states
        .iter()
        .enumerate()
        .map(|(i, s)| evaluate_state(&robot, s, &format!("states[{i}]")))
        .collect::<Result<Vec<Value>>>()?;
    let mut out = Map::new();
    out.insert("results".into(), Value::Array(results));
    out.insert(
        "warnings".into(),
        Value::Array(warnings.into_iter().map(Value::String).collect()),
    );
    Ok(Value::Object(out))
}

/// The robot of `robot`, with its warnings formatted as `robot.links[i] (link i+1): …`.
fn parse_robot(value: &Value) -> Result<(Robot, Vec<String>)> {
    let spec = robot_spec(value)?;
    let (robot, warnings) = spec.robot()?;
    let warnings = warnings
        .into_iter()
        .map(|w| match w.link {
            Some(k) => format!("robot.links[{}] (link {k}): {}", k - 1, w.message),
            None => w.message,
        })
        .collect();
    Ok((robot, warnings))
}

/// The [`RobotSpec`] of the JSON value `robot` (errors name the item by its path,
/// `robot.links[1].com`, and each body is checked here).
pub fn robot_spec(value: &Value) -> Result<RobotSpec> {
    let what = "robot";
    let map = object(value, what)?;
    only_keys(map, what, &["gravity", "links", "lenient"])?;
    let gravity = vec3(required(map, what, "gravity")?, "robot.gravity")?;
    let lenient = match map.get("lenient") {
        None | Some(Value::Null) => false,
        Some(Value::Bool(b)) => *b,
        Some(other) => return Err(type_error("robot.lenient", "a boolean", other)),
    };
    let links = array(required(map, what, "links")?, "robot.links")?;
    if links.is_empty() {
        return Err(OracleError::Physical {
            what: "robot.links".into(),
            why: "a chain needs at least one link".into(),
        });
    }
    let links = links
        .iter()
        .enumerate()
        .map(|(i, l)| parse_link(l, &format!("robot.links[{i}]"), lenient))
        .collect::<Result<Vec<LinkSpec>>>()?;
    Ok(RobotSpec {
        gravity,
        links,
        lenient,
    })
}

/// One link, its body checked here so that errors name the link by its JSON path.
fn parse_link(value: &Value, what: &str, lenient: bool) -> Result<LinkSpec> {
    let map = object(value, what)?;
    only_keys(
        map,
        what,
        &["type", "alpha", "a", "d", "theta", "mass", "com", "inertia"],
    )?;
    let path = |key: &str| format!("{what}.{key}");
    let joint = match required(map, what, "type")? {
        Value::String(s) if s == "R" => Joint::Revolute,
        Value::String(s) if s == "P" => Joint::Prismatic,
        Value::String(s) => {
            return Err(parse_error(
                &path("type"),
                format!("unknown joint type {s:?}: expected \"R\" (revolute) or \"P\" (prismatic)"),
            ))
        }
        other => {
            return Err(type_error(
                &path("type"),
                "the string \"R\" or \"P\"",
                other,
            ))
        }
    };
    let alpha = angle(required(map, what, "alpha")?, &path("alpha"))?;
    let a = number(required(map, what, "a")?, &path("a"))?;
    let d = match map.get("d") {
        None => 0.0,
        Some(v) => number(v, &path("d"))?,
    };
    let theta = match map.get("theta") {
        None => 0.0,
        Some(v) => angle(v, &path("theta"))?,
    };
    let mass = number(required(map, what, "mass")?, &path("mass"))?;
    let com = vec3(required(map, what, "com")?, &path("com"))?;
    let inertia = mat3(required(map, what, "inertia")?, &path("inertia"))?;
    let body = RigidBody { mass, com, inertia };
    let warnings = body.validate_lenient().map_err(|e| match e {
        OracleError::Physical { why, .. } => {
            let field = if why.contains("mass") && !why.contains("inertia") {
                "mass"
            } else {
                "inertia"
            };
            OracleError::Physical {
                what: path(field),
                why,
            }
        }
        other => other,
    })?;
    if let (false, Some(w)) = (lenient, warnings.first()) {
        return Err(OracleError::Physical {
            what: path("inertia"),
            why: format!(
                "{} (set robot.lenient = true to accept it with a warning)",
                w.message
            ),
        });
    }
    Ok(LinkSpec {
        joint,
        alpha: Angle(alpha),
        a,
        d,
        theta: Angle(theta),
        mass,
        com,
        inertia,
    })
}

/// The results of one state.
fn evaluate_state(robot: &Robot, value: &Value, what: &str) -> Result<Value> {
    let map = object(value, what)?;
    only_keys(map, what, &["q", "dq", "ddq", "wrench"])?;
    let n = robot.dof();
    let path = |key: &str| format!("{what}.{key}");
    let q = vector(required(map, what, "q")?, &path("q"), n)?;
    let dq = vector(required(map, what, "dq")?, &path("dq"), n)?;
    let ddq = vector(required(map, what, "ddq")?, &path("ddq"), n)?;
    let wrench = match map.get("wrench") {
        None | Some(Value::Null) => None,
        Some(v) => Some(Wrench::from_slice(&vector(v, &path("wrench"), 6)?)?),
    };
    let results = [
        ("M", matrix_json(&inertia_matrix(robot, &q)?)),
        ("c", vector_json(&velocity_terms(robot, &q, &dq)?)),
        ("g", vector_json(&gravity_terms(robot, &q)?)),
        (
            "tau",
            vector_json(&inverse_dynamics(
                robot,
                &q,
                &dq,
                &ddq,
                Gravity::On,
                wrench.as_ref(),
            )?),
        ),
        ("J", matrix_json(&jacobian(robot.chain(), &q)?)),
        ("S", matrix_json(&coriolis_matrix(robot, &q, &dq)?)),
        ("dM", matrix_json(&inertia_matrix_rate(robot, &q, &dq)?)),
    ];
    let mut out = Map::new();
    for (key, value) in results {
        let value = value.map_err(|bad| OracleError::Numerical {
            what: format!("{what}: result {key}"),
            why: format!("the value {bad} does not fit a finite f64 (inputs too large)"),
        })?;
        out.insert(key.into(), value);
    }
    Ok(Value::Object(out))
}

/// A finite vector as a JSON array; the first non-finite entry as the error.
fn vector_json(v: &[f64]) -> std::result::Result<Value, f64> {
    v.iter()
        .map(|&x| serde_json::Number::from_f64(x).map(Value::Number).ok_or(x))
        .collect::<std::result::Result<Vec<_>, _>>()
        .map(Value::Array)
}

/// A finite matrix as a JSON array of rows.
fn matrix_json(m: &Mat<f64>) -> std::result::Result<Value, f64> {
    (0..m.nrows())
        .map(|i| vector_json(&(0..m.ncols()).map(|j| m[(i, j)]).collect::<Vec<_>>()))
        .collect::<std::result::Result<Vec<_>, _>>()
        .map(Value::Array)
}

fn parse_error(what: &str, why: String) -> OracleError {
    OracleError::Parse {
        what: what.to_string(),
        why,
    }
}

/// The JSON kind of a value, for messages.
fn kind(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}

fn type_error(what: &str, expected: &str, got: &Value) -> OracleError {
    parse_error(what, format!("expected {expected}, got {}", kind(got)))
}

fn object<'a>(v: &'a Value, what: &str) -> Result<&'a Map<String, Value>> {
    v.as_object()
        .ok_or_else(|| type_error(what, "an object", v))
}

fn array<'a>(v: &'a Value, what: &str) -> Result<&'a Vec<Value>> {
    v.as_array().ok_or_else(|| type_error(what, "an array", v))
}

fn required<'a>(map: &'a Map<String, Value>, what: &str, key: &str) -> Result<&'a Value> {
    map.get(key)
        .ok_or_else(|| parse_error(what, format!("missing field \"{key}\"")))
}

fn only_keys(map: &Map<String, Value>, what: &str, allowed: &[&str]) -> Result<()> {
    match map.keys().find(|k| !allowed.contains(&k.as_str())) {
        None => Ok(()),
        Some(k) => Err(parse_error(
            what,
            format!(
                "unknown field \"{k}\", expected one of {}",
                allowed.join(", ")
            ),
        )),
    }
}

/// A finite number.
fn number(v: &Value, what: &str) -> Result<f64> {
    let x = v.as_f64().ok_or_else(|| type_error(what, "a number", v))?;
    ensure_finite(what, &[x])?;
    Ok(x)
}

/// A finite angle: a number (rad) or a string such as `"pi/2"` ([`parse_angle`]).
fn angle(v: &Value, what: &str) -> Result<f64> {
    let x = match v {
        Value::String(s) => parse_angle(s).map_err(|why| parse_error(what, why))?,
        Value::Number(_) => number(v, what)?,
        other => {
            return Err(type_error(
                what,
                "a number or an angle string such as \"pi/2\"",
                other,
            ))
        }
    };
    ensure_finite(what, &[x])?;
    Ok(x)
}

/// A vector of `len` finite numbers.
fn vector(v: &Value, what: &str, len: usize) -> Result<Vec<f64>> {
    let items = v
        .as_array()
        .ok_or_else(|| type_error(what, "an array of numbers", v))?;
    crate::error::ensure_len(what, len, items.len())?;
    items
        .iter()
        .enumerate()
        .map(|(i, x)| number(x, &format!("{what}[{i}]")))
        .collect()
}

fn vec3(v: &Value, what: &str) -> Result<[f64; 3]> {
    let x = vector(v, what, 3)?;
    Ok([x[0], x[1], x[2]])
}

/// A 3×3 matrix as an array of three rows.
fn mat3(v: &Value, what: &str) -> Result<[[f64; 3]; 3]> {
    let rows = v
        .as_array()
        .ok_or_else(|| type_error(what, "an array of 3 rows", v))?;
    crate::error::ensure_len(&format!("{what} (rows)"), 3, rows.len())?;
    let mut m = [[0.0; 3]; 3];
    for (i, row) in rows.iter().enumerate() {
        m[i] = vec3(row, &format!("{what}[{i}]"))?;
    }
    Ok(m)
}

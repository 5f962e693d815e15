//! The wire format of the process protocol: JSON values for the contract's inputs and
//! outputs (matrices as arrays of rows, robots in the `eval` schema).

use crate::chain::Chain;
use crate::obstacle::Obstacle;
use crate::robot::Robot;
use crate::spec::RobotSpec;
use crate::vec3::Vec3;
use faer::{Col, Mat};
use serde_json::{json, Value};
use std::io::{BufRead, Read};

/// A matrix as a JSON array of rows.
pub fn mat(m: faer::MatRef<'_, f64>) -> Value {
    Value::Array((0..m.nrows()).map(|i| Value::Array((0..m.ncols()).map(|j| json!(m[(i, j)])).collect())).collect())
}

/// A vector as a flat JSON array of numbers.
pub fn col(c: &Col<f64>) -> Value {
    Value::Array(c.iter().map(|x| json!(x)).collect())
}

/// A robot in the `eval` schema (`lenient: true`, so published sets round-trip).
pub fn robot(r: &Robot) -> Value {
    let links: Vec<Value> = r
        .chain()
        .links()
        .iter()
        .zip(r.bodies())
        .map(|(l, b)| json!({"type": l.joint, "alpha": l.alpha, "a": l.a, "d": l.d, "theta": l.theta, "mass": b.mass, "com": b.com, "inertia": b.inertia}))
        .collect();
    json!({"gravity": r.gravity(), "links": links, "lenient": true})
}

/// A chain as a list of DH rows `{"type": "R" | "P", "alpha", "a", "d", "theta"}`.
pub fn chain(c: &Chain) -> Value {
    serde_json::to_value(c).expect("a chain serialises")
}

/// An obstacle as `{"center": [x, y, z], "radius": r}`.
pub fn obstacle(o: &Obstacle) -> Value {
    json!({"center": o.center.0, "radius": o.radius})
}

/// The shape of a matrix a reply must have, to name it when the reply is not a matrix:
/// `None` where any size will do.
#[derive(Clone, Copy, Debug, Default)]
pub struct Shape {
    /// The number of rows, if fixed.
    pub rows: Option<usize>,
    /// The number of columns, if fixed.
    pub cols: Option<usize>,
}

impl Shape {
    /// A `rows × cols` matrix.
    pub fn new(rows: usize, cols: usize) -> Shape {
        Shape { rows: Some(rows), cols: Some(cols) }
    }
}

impl std::fmt::Display for Shape {
    /// "a 6×1 matrix (an array of 6 rows of 1 number)", "a matrix (an array of rows)", …
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match (self.rows, self.cols) {
            (Some(m), Some(n)) => write!(f, "a {m}×{n} matrix (an array of {} of {})", count(m, "rows"), count(n, "numbers")),
            (Some(m), None) => write!(f, "a matrix of {} (an array of rows)", count(m, "rows")),
            (None, Some(n)) => write!(f, "a matrix of {} (an array of rows of {})", count(n, "columns"), count(n, "numbers")),
            (None, None) => write!(f, "a matrix (an array of rows)"),
        }
    }
}

/// What a JSON value is, for a message: "a flat array of 6 numbers", "a 2×3 matrix",
/// "an object", ….
pub fn describe(v: &Value) -> String {
    let numbers = |a: &[Value]| a.iter().all(Value::is_number);
    match v {
        Value::Null => "null".into(),
        Value::Bool(b) => format!("`{b}`"),
        Value::Number(n) => format!("the number {n}"),
        Value::String(_) => "a string".into(),
        Value::Object(_) => "an object".into(),
        Value::Array(a) if a.is_empty() => "an empty array".into(),
        Value::Array(a) if numbers(a) => format!("a flat array of {}", count(a.len(), "numbers")),
        Value::Array(a) => match a.iter().map(|r| r.as_array().filter(|r| numbers(r)).map(Vec::len)).collect::<Option<Vec<usize>>>() {
            Some(lengths) if lengths.iter().all(|&n| n == lengths[0]) => format!("a {}×{} matrix", a.len(), lengths[0]),
            Some(lengths) => format!("an array of rows of different lengths {lengths:?}"),
            None => format!("an array of {} that are not all numbers", count(a.len(), "entries")),
        },
    }
}

/// `n` and its unit, singular for one: `count(1, "entries")` is "1 entry".
pub fn count(n: usize, unit: &str) -> String {
    match (n, unit.strip_suffix("ies"), unit.strip_suffix('s')) {
        (1, Some(stem), _) => format!("1 {stem}y"),
        (1, None, Some(stem)) => format!("1 {stem}"),
        _ => format!("{n} {unit}"),
    }
}

/// Reads a matrix; `Err` names what is wrong.
pub fn read_mat(v: &Value) -> Result<Mat<f64>, String> {
    read_mat_as(v, Shape::default())
}

/// Reads a matrix; a value that is not an array of rows is named against `shape` (its size
/// is checked by whoever uses it).
pub fn read_mat_as(v: &Value, shape: Shape) -> Result<Mat<f64>, String> {
    let rows = match v.as_array() {
        Some(rows) if rows.iter().all(Value::is_array) => rows,
        _ => return Err(format!("expected {shape}, got {}", describe(v))),
    };
    let data: Vec<Vec<f64>> = rows.iter().map(read_vec).collect::<Result<_, _>>()?;
    let ncols = data.first().map(|r| r.len()).unwrap_or(0);
    if data.iter().any(|r| r.len() != ncols) {
        return Err("matrix rows of different lengths".into());
    }
    Ok(Mat::from_fn(data.len(), ncols, |i, j| data[i][j]))
}

/// Reads a flat array of numbers (possibly empty); `Err` names what came instead.
pub fn read_vec(v: &Value) -> Result<Vec<f64>, String> {
    let entries = match v.as_array() {
        Some(entries) if entries.is_empty() || !entries.iter().all(Value::is_array) => entries,
        _ => return Err(format!("expected an array of numbers, got {}", describe(v))),
    };
    entries.iter().map(|x| x.as_f64().ok_or_else(|| format!("expected a number, got {x}"))).collect()
}

/// Reads a flat array of numbers as a column ([`read_vec`]).
pub fn read_col(v: &Value) -> Result<Col<f64>, String> {
    let x = read_vec(v)?;
    Ok(Col::from_fn(x.len(), |i| x[i]))
}

/// Reads and validates a robot in the `eval` schema ([`RobotSpec::from_json`]); `Err` is
/// the validation's message.
pub fn read_robot(v: &Value) -> Result<Robot, String> {
    let spec = RobotSpec::from_json("robot", v.clone()).map_err(|e| e.to_string())?;
    spec.robot().map(|(r, _)| r).map_err(|e| e.to_string())
}

/// Reads a chain, a list of DH rows as [`chain`] writes them.
pub fn read_chain(v: &Value) -> Result<Chain, String> {
    serde_json::from_value(v.clone()).map_err(|e| format!("chain: {e}"))
}

/// Reads `{"center": [x, y, z], "radius": r}` as a valid obstacle (finite, `r ≥ 0`).
pub fn read_obstacle(v: &Value) -> Result<Obstacle, String> {
    let c = read_vec(&v["center"])?;
    if c.len() != 3 {
        return Err("obstacle.center: expected 3 numbers".into());
    }
    let r = v["radius"].as_f64().ok_or("obstacle.radius: expected a number")?;
    Obstacle::new(Vec3([c[0], c[1], c[2]]), r).map_err(|e| e.to_string())
}

/// The longest line either side reads, a request or a reply (a 7×7 matrix is about 1 KiB).
pub const MAX_LINE: usize = 16 << 20;

/// The next line of `reader` without its newline (nor a `\r` before it): `Ok` if it fits in
/// `cap` bytes, else `Err` with its first `cap` bytes (the rest is left unread); `None` at
/// end of file. The bytes are not checked to be UTF-8. Both sides of the protocol read
/// their lines with it (the server's requests, the client's replies and stderr).
pub fn capped_line(reader: &mut impl BufRead, cap: usize) -> std::io::Result<Option<Result<Vec<u8>, Vec<u8>>>> {
    let mut line = Vec::new();
    reader.take(cap as u64).read_until(b'\n', &mut line)?;
    if line.last() == Some(&b'\n') {
        line.pop();
    } else {
        // No newline within the cap: the line ends here, or goes on.
        match peek(reader)? {
            None if line.is_empty() => return Ok(None),
            None => {}
            Some(b'\n') => reader.consume(1),
            Some(_) => return Ok(Some(Err(line))),
        }
    }
    if line.last() == Some(&b'\r') {
        line.pop();
    }
    Ok(Some(Ok(line)))
}

/// The next byte of `reader`, not consumed; `None` at end of file.
fn peek(reader: &mut impl BufRead) -> std::io::Result<Option<u8>> {
    loop {
        match reader.fill_buf() {
            Ok(buf) => return Ok(buf.first().copied()),
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e) => return Err(e),
        }
    }
}

//! Named answers of an exercise, for printing, JSON and snapshots.

use crate::error::{OracleError, Result};
use faer::{Col, Mat};
use serde::Serialize;

/// One answer value. Matrices are stored as rows.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Value {
    /// A number (JSON number).
    Scalar(f64),
    /// A vector (JSON array).
    Vector(Vec<f64>),
    /// A matrix as its rows (JSON array of arrays).
    Matrix(Vec<Vec<f64>>),
    /// A count or rank.
    Integer(i64),
    /// A yes/no finding (JSON `true`/`false`).
    Bool(bool),
    /// A formula or a sentence; printed line by line.
    Text(String),
}

impl From<f64> for Value {
    fn from(x: f64) -> Self {
        Value::Scalar(x)
    }
}
impl From<&Col<f64>> for Value {
    fn from(c: &Col<f64>) -> Self {
        Value::Vector(c.iter().copied().collect())
    }
}
impl From<&Mat<f64>> for Value {
    fn from(m: &Mat<f64>) -> Self {
        Value::Matrix((0..m.nrows()).map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect()).collect())
    }
}
impl From<bool> for Value {
    fn from(b: bool) -> Self {
        Value::Bool(b)
    }
}
impl From<usize> for Value {
    fn from(n: usize) -> Self {
        Value::Integer(n as i64)
    }
}
impl From<String> for Value {
    fn from(s: String) -> Self {
        Value::Text(s)
    }
}

/// An ordered list of named answers with one-line descriptions.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Answers {
    /// `(name, description, value)` in the order pushed; names are the JSON keys.
    pub items: Vec<(String, String, Value)>,
}

impl Answers {
    /// Appends the answer `name` (its key) with a one-line description.
    pub fn push(&mut self, name: &str, description: &str, value: impl Into<Value>) {
        self.items.push((name.to_string(), description.to_string(), value.into()));
    }

    /// The value of the first answer called `name`.
    pub fn get(&self, name: &str) -> Option<&Value> {
        self.items.iter().find(|(n, _, _)| n == name).map(|(_, _, v)| v)
    }

    /// Every number is finite: an overflow or an undefined (NaN) answer is an error naming it.
    pub fn ensure_finite(&self) -> Result<()> {
        for (name, _, value) in &self.items {
            let numbers: Vec<f64> = match value {
                Value::Scalar(x) => vec![*x],
                Value::Vector(v) => v.clone(),
                Value::Matrix(m) => m.concat(),
                Value::Integer(_) | Value::Bool(_) | Value::Text(_) => Vec::new(),
            };
            if let Some(x) = numbers.into_iter().find(|x| !x.is_finite()) {
                let why = if x.is_nan() { "is undefined (NaN)".to_string() } else { format!("overflows f64 ({x}): the data are too large") };
                return Err(OracleError::Numerical { what: format!("answer {name}"), why });
            }
        }
        Ok(())
    }

    /// A JSON object `{name: value}` in order (matrices as arrays of rows).
    pub fn to_json(&self) -> serde_json::Value {
        let mut map = serde_json::Map::new();
        for (name, _, value) in &self.items {
            map.insert(name.clone(), serde_json::to_value(value).expect("answers are plain data"));
        }
        serde_json::Value::Object(map)
    }

    /// The same object with every float rounded to `digits` significant digits and `−0`
    /// written as `0`, for stable snapshots.
    pub fn to_json_rounded(&self, digits: usize) -> serde_json::Value {
        round_json(self.to_json(), digits)
    }

    /// One line per answer, `name = value` with floats rounded to `digits` significant
    /// digits and matrices as rows: the format of the snapshots.
    pub fn to_snapshot(&self, digits: usize) -> String {
        let mut out = String::new();
        for (name, _, value) in &self.items {
            let v = round_json(serde_json::to_value(value).expect("plain data"), digits);
            out.push_str(&format!("{name} = {v}\n"));
        }
        out
    }

    /// A human-readable listing, MATLAB-like.
    pub fn to_text(&self) -> String {
        let mut out = String::new();
        for (name, description, value) in &self.items {
            out.push_str(&format!("{name} — {description}\n"));
            match value {
                Value::Scalar(x) => out.push_str(&format!("    {}\n", fmt(*x))),
                Value::Vector(v) => v.iter().for_each(|x| out.push_str(&format!("    {}\n", fmt(*x)))),
                Value::Matrix(m) => m.iter().for_each(|r| {
                    out.push_str("   ");
                    r.iter().for_each(|x| out.push_str(&format!(" {}", fmt(*x))));
                    out.push('\n');
                }),
                Value::Integer(n) => out.push_str(&format!("    {n}\n")),
                Value::Bool(b) => out.push_str(&format!("    {b}\n")),
                Value::Text(t) => t.lines().for_each(|l| out.push_str(&format!("    {l}\n"))),
            }
            out.push('\n');
        }
        out
    }
}

/// Whether `x` is written in exponent notation: `|x| ≥ 1e6` or `0 < |x| < 1e-4` (the
/// contract's, which the errors' messages use too).
pub use crate::error::exponent_notation;

/// `x` with 4 decimals, or in exponent notation with 4 significant digits
/// ([`exponent_notation`]): `0.2155`, `1.000e6`, `-1.500e-7`.
pub fn number(x: f64) -> String {
    if exponent_notation(x) { format!("{x:.3e}") } else { format!("{x:.4}") }
}

/// A [`number`] right-aligned in 10 columns, round-off of unit-size data (`|x| < 5e-13`)
/// written as 0.
fn fmt(x: f64) -> String {
    let x = if x.abs() < 5e-13 { 0.0 } else { x };
    format!("{:>10}", number(x))
}

/// Rounds a float to `digits` significant digits (and `−0` to `0`).
pub fn round_sig(x: f64, digits: usize) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return if x == 0.0 { 0.0 } else { x };
    }
    let s = format!("{:.*e}", digits.saturating_sub(1), x);
    let r: f64 = s.parse().expect("formatted float parses");
    if r == 0.0 { 0.0 } else { r }
}

fn round_json(v: serde_json::Value, digits: usize) -> serde_json::Value {
    use serde_json::Value as J;
    match v {
        J::Number(n) if n.is_f64() => {
            let x = round_sig(n.as_f64().expect("f64"), digits);
            // Values that are zero up to round-off of unit-size data are written as 0.
            let x = if x.abs() < 1e-12 { 0.0 } else { x };
            serde_json::json!(x)
        }
        J::Array(a) => J::Array(a.into_iter().map(|x| round_json(x, digits)).collect()),
        J::Object(o) => J::Object(o.into_iter().map(|(k, x)| (k, round_json(x, digits))).collect()),
        other => other,
    }
}

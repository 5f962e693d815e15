//! The user-facing description of a robot (the oracle's fixtures, the `eval` JSON and the
//! process protocol's `robot`):
//!
//! ```text
//! {"gravity": [gx, gy, gz],
//!  "links": [{"type": "R" | "P", "alpha": .., "a": .., "d": .., "theta": ..,
//!             "mass": .., "com": [x, y, z], "inertia": [[..], [..], [..]]}, ...]}
//! ```
//!
//! `theta` is the offset of a revolute joint (its value for a prismatic one), `d` the
//! offset of a prismatic joint; angles may be numbers (rad) or strings such as `"pi/2"`.
//! `com` is the centre of mass in the link's DH frame, `inertia` the inertia about the
//! centre of mass in that frame's axes. `lenient = true` accepts published but physically
//! inconsistent sets, reporting the inconsistencies as warnings.
//!
//! This module reads it from a JSON value ([`RobotSpec::from_json`], serde: an unknown
//! field is an error); the oracle reads the same schema from TOML fixtures and JSON files.

use crate::body::{RigidBody, Warning};
use crate::chain::{Chain, DhLink, Joint};
use crate::error::{OracleError, Result};
use crate::robot::Robot;
use serde::de::{self, Deserializer};
use serde::Deserialize;

/// An angle in radians, parsed from a number or a string: `"pi/2"`, `"-pi/2"`,
/// `"3*pi/4"`, `"2pi"`, `"90deg"`, `"0.25"` ([`parse_angle`]).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
#[serde(transparent)]
pub struct Angle(pub f64);

/// Parses `"[-][k][*]pi[/m]"`, `"<x>deg"` or a plain number.
pub fn parse_angle(s: &str) -> std::result::Result<f64, String> {
    let t: String = s.chars().filter(|c| !c.is_whitespace()).collect::<String>().to_lowercase();
    if let Some(deg) = t.strip_suffix("deg") {
        return deg.parse::<f64>().map(f64::to_radians).map_err(|_| format!("bad angle {s:?}"));
    }
    if let Some(pos) = t.find("pi") {
        let (coef, rest) = (&t[..pos], &t[pos + 2..]);
        let coef = coef.strip_suffix('*').unwrap_or(coef);
        let k = match coef {
            "" | "+" => 1.0,
            "-" => -1.0,
            c => c.parse::<f64>().map_err(|_| format!("bad coefficient in angle {s:?}"))?,
        };
        let m = match rest {
            "" => 1.0,
            r => r
                .strip_prefix('/')
                .and_then(|d| d.parse::<f64>().ok())
                .filter(|d| *d != 0.0)
                .ok_or_else(|| format!("bad divisor in angle {s:?}"))?,
        };
        return Ok(k * std::f64::consts::PI / m);
    }
    t.parse::<f64>().map_err(|_| format!("bad angle {s:?}: expected a number, \"pi/2\" or \"90deg\""))
}

impl<'de> Deserialize<'de> for Angle {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Raw {
            Num(f64),
            Text(String),
        }
        match Raw::deserialize(d)? {
            Raw::Num(x) => Ok(Angle(x)),
            Raw::Text(s) => parse_angle(&s).map(Angle).map_err(de::Error::custom),
        }
    }
}

/// One link: DH row and inertial data.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinkSpec {
    /// `type = "R"` (revolute) or `"P"` (prismatic).
    #[serde(rename = "type")]
    pub joint: Joint,
    /// Twist `α_i` (rad, or `"pi/2"`), as [`DhLink::alpha`].
    pub alpha: Angle,
    /// Link length `a_i` (m), as [`DhLink::a`].
    pub a: f64,
    /// Offset `d_i` (m) along `z_{i−1}`, as [`DhLink::d`] (default 0).
    #[serde(default)]
    pub d: f64,
    /// Angle `θ_i` (rad, or `"pi/2"`) about `z_{i−1}`, as [`DhLink::theta`] (default 0).
    #[serde(default = "zero_angle")]
    pub theta: Angle,
    /// Mass `m_i` (kg).
    pub mass: f64,
    /// Centre of mass `ⁱr_ci` in frame `i` (m).
    pub com: [f64; 3],
    /// Inertia `ⁱI_ci` about the centre of mass, in frame-`i` axes (kg·m², rows).
    pub inertia: [[f64; 3]; 3],
}

fn zero_angle() -> Angle {
    Angle(0.0)
}

/// A robot as written by a user.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotSpec {
    /// Gravity acceleration `g` in the base frame (m/s², e.g. `[0, 0, -9.81]`).
    pub gravity: [f64; 3],
    /// Links `1..=n`, base to tip.
    pub links: Vec<LinkSpec>,
    /// Accept physically inconsistent inertias with warnings instead of an error.
    #[serde(default)]
    pub lenient: bool,
}

impl RobotSpec {
    /// The DH chain alone.
    pub fn chain(&self) -> Result<Chain> {
        Chain::new(self.links.iter().map(|l| DhLink { joint: l.joint, alpha: l.alpha.0, a: l.a, d: l.d, theta: l.theta.0 }).collect())
    }

    /// The robot, with the tolerated inconsistencies when `lenient` (strict otherwise).
    pub fn robot(&self) -> Result<(Robot, Vec<Warning>)> {
        let chain = self.chain()?;
        let bodies = self.links.iter().map(|l| RigidBody { mass: l.mass, com: l.com, inertia: l.inertia }).collect();
        if self.lenient {
            Robot::new_lenient(chain, bodies, self.gravity)
        } else {
            Robot::new(chain, bodies, self.gravity).map(|r| (r, Vec::new()))
        }
    }

    /// Reads a JSON robot (the `robot` of the `eval` schema); an error names `what`.
    pub fn from_json(what: &str, value: serde_json::Value) -> Result<Self> {
        serde_json::from_value(value).map_err(|e| OracleError::Parse { what: what.into(), why: e.to_string() })
    }
}

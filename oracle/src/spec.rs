//! The user-facing description of a robot (fixtures and the `eval` JSON):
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

use crate::chain::{Chain, DhLink, Joint};
use crate::dynamics::{RigidBody, Robot, Warning};
use crate::error::{OracleError, Result};
use crate::exam::fixture::Angle;
use serde::Deserialize;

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

    /// Reads a robot file: JSON (the `robot` of the `eval` schema, read by
    /// [`crate::eval::parse_json`] and [`crate::eval::robot_spec`], so a repeated key is an
    /// error) when its name ends in `.json`, TOML otherwise.
    pub fn read(path: &std::path::Path) -> Result<Self> {
        let what = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| OracleError::Parse { what: what.clone(), why: e.to_string() })?;
        Self::parse(&what, &text)
    }

    /// Parses a robot file's text, JSON if `what` (its name) ends in `.json`, TOML
    /// otherwise.
    pub fn parse(what: &str, text: &str) -> Result<Self> {
        if std::path::Path::new(what).extension().is_some_and(|e| e.eq_ignore_ascii_case("json")) {
            let value = crate::eval::parse_json(what, text)?;
            crate::eval::robot_spec(&value).map_err(|e| OracleError::Parse { what: what.into(), why: e.to_string() })
        } else {
            crate::exam::fixture::parse_toml(what, text)
        }
    }

    /// Parses a JSON robot.
    pub fn from_json(what: &str, value: serde_json::Value) -> Result<Self> {
        serde_json::from_value(value).map_err(|e| OracleError::Parse { what: what.into(), why: e.to_string() })
    }
}

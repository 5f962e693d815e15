//! Serial chains in standard (distal) Denavit–Hartenberg form.
//!
//! Link `i` (1-based, as in the exam) carries frame `i`; frame 0 is the base. The transform
//! from frame `i−1` to frame `i` is
//!
//! ```text
//! A_i = Rot_z(θ_i) · Trans_z(d_i) · Trans_x(a_i) · Rot_x(α_i)
//! ```
//!
//! and joint `i` acts along/about `z_{i−1}`. For a revolute joint `θ_i = q_i + theta`
//! (`theta` is the joint offset) and `d_i = d`; for a prismatic one `d_i = q_i + d` and
//! `θ_i = theta`. A planar nR arm is the special case `α_i = 0, d_i = 0, a_i = l_i`.

use crate::error::{ensure_finite, ensure_len, OracleError, Result};
use serde::{Deserialize, Serialize};

/// The kind of joint `i`, acting on axis `z_{i−1}`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Joint {
    /// Revolute: `q_i` adds to `θ_i`.
    #[serde(rename = "R")]
    Revolute,
    /// Prismatic: `q_i` adds to `d_i`.
    #[serde(rename = "P")]
    Prismatic,
}

/// One row of the DH table. `theta` is the offset of a revolute joint (its full value for a
/// prismatic one); `d` is the offset of a prismatic joint (its full value for a revolute one).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DhLink {
    /// Revolute or prismatic (`type = "R"` or `"P"` in a file).
    #[serde(rename = "type")]
    pub joint: Joint,
    /// Twist `α_i` (rad): the angle from `z_{i−1}` to `z_i` about `x_i`.
    pub alpha: f64,
    /// Link length `a_i` (m): the distance from `z_{i−1}` to `z_i` along `x_i`.
    pub a: f64,
    /// Offset `d_i` (m) along `z_{i−1}`: constant of a revolute joint, added to `q_i` for a
    /// prismatic one (default 0).
    #[serde(default)]
    pub d: f64,
    /// Angle `θ_i` (rad) about `z_{i−1}`: offset added to `q_i` for a revolute joint,
    /// constant of a prismatic one (default 0).
    #[serde(default)]
    pub theta: f64,
}

impl DhLink {
    /// A revolute row: `θ_i = q_i + theta_offset`, constant `d_i = d`.
    pub fn revolute(alpha: f64, a: f64, d: f64, theta_offset: f64) -> Self {
        DhLink { joint: Joint::Revolute, alpha, a, d, theta: theta_offset }
    }
    /// A prismatic row: `d_i = q_i + d_offset`, constant `θ_i = theta`.
    pub fn prismatic(alpha: f64, a: f64, d_offset: f64, theta: f64) -> Self {
        DhLink { joint: Joint::Prismatic, alpha, a, d: d_offset, theta }
    }
}

/// A serial chain: the DH rows of links `1..=n`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "Vec<DhLink>", into = "Vec<DhLink>")]
pub struct Chain {
    links: Vec<DhLink>,
    /// `(sin α_i, cos α_i)` of every row, evaluated once (`libm::sincos`).
    alpha_trig: Vec<(f64, f64)>,
}

impl Chain {
    /// A chain from its DH rows; every parameter must be finite and there must be a link.
    pub fn new(links: Vec<DhLink>) -> Result<Self> {
        if links.is_empty() {
            return Err(OracleError::Physical {
                what: "chain".into(),
                why: "a chain needs at least one link".into(),
            });
        }
        for (i, l) in links.iter().enumerate() {
            ensure_finite(&format!("DH row of link {}", i + 1), &[l.alpha, l.a, l.d, l.theta])?;
        }
        // libm's sincos, the trigonometry of every recursion of the oracle: bit for bit the
        // values the oracle computes from `α` itself.
        let alpha_trig = links.iter().map(|l| libm::sincos(l.alpha)).collect();
        Ok(Chain { links, alpha_trig })
    }

    /// The planar nR arm with the given link lengths (`α = d = θ₀ = 0`, `a_i = l_i`).
    pub fn planar(lengths: &[f64]) -> Result<Self> {
        Chain::new(lengths.iter().map(|&l| DhLink::revolute(0.0, l, 0.0, 0.0)).collect())
    }

    /// Whether this is a planar nR arm: every joint revolute with `α = d = 0`, so that the
    /// chain moves in the plane `z = 0`.
    pub fn is_planar(&self) -> bool {
        self.links.iter().all(|l| l.joint == Joint::Revolute && l.alpha == 0.0 && l.d == 0.0)
    }

    /// Number of joints.
    #[inline]
    pub fn dof(&self) -> usize {
        self.links.len()
    }

    /// The DH rows of links `1..=n` (index `i − 1` holds link `i`).
    #[inline]
    pub fn links(&self) -> &[DhLink] {
        &self.links
    }

    /// `(sin α_i, cos α_i)` of every row (index `i − 1` holds link `i`), evaluated once by
    /// [`libm::sincos`] when the chain is built.
    #[inline]
    pub fn alpha_trig(&self) -> &[(f64, f64)] {
        &self.alpha_trig
    }

    /// Checks that a joint vector has `n` finite entries.
    #[inline]
    pub fn check_joints(&self, what: &str, q: &[f64]) -> Result<()> {
        ensure_len(what, self.dof(), q.len())?;
        ensure_finite(what, q)
    }
}

impl TryFrom<Vec<DhLink>> for Chain {
    type Error = OracleError;
    fn try_from(links: Vec<DhLink>) -> Result<Self> {
        Chain::new(links)
    }
}

impl From<Chain> for Vec<DhLink> {
    fn from(c: Chain) -> Self {
        c.links
    }
}

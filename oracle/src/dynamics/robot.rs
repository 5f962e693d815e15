//! A serial robot: DH chain, one rigid body per link, gravity.

use super::body::{InertialParameters, RigidBody, Warning};
use super::link_frame::{dh_constants, DhConstants};
use super::world::BodyConstants;
use crate::chain::Chain;
use crate::error::{ensure_finite, ensure_len, OracleError, Result};
use serde::{Deserialize, Serialize};

/// A DH [`Chain`] with the [`RigidBody`] of each link (`bodies[i−1]` in frame `i`) and the
/// gravity acceleration vector `g` in the base frame (e.g. `[0, 0, −9.81]` m/s²).
///
/// The fields are private so that the cached [`InertialParameters`] stay consistent with
/// the bodies; build a new robot to change them. `Debug` shows the defining data only
/// (chain, bodies, gravity), as in a shrunk counterexample, not the caches.
#[derive(Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RobotData", into = "RobotData")]
pub struct Robot {
    chain: Chain,
    bodies: Vec<RigidBody>,
    gravity: [f64; 3],
    parameters: Vec<InertialParameters>,
    dh: Vec<DhConstants>,
    body_constants: Vec<BodyConstants>,
}

impl std::fmt::Debug for Robot {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Robot").field("chain", &self.chain).field("bodies", &self.bodies).field("gravity", &self.gravity).finish()
    }
}

/// The serialised form of a [`Robot`].
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct RobotData {
    /// The DH chain.
    pub chain: Chain,
    /// `bodies[i−1]`: the body of link `i`, in frame `i`.
    pub bodies: Vec<RigidBody>,
    /// Gravity acceleration in the base frame (m/s²).
    pub gravity: [f64; 3],
}

impl Robot {
    /// A robot whose every body passes [`RigidBody::validate_strict`].
    pub fn new(chain: Chain, bodies: Vec<RigidBody>, gravity: [f64; 3]) -> Result<Robot> {
        let (robot, warnings) = Robot::new_lenient(chain, bodies, gravity)?;
        match warnings.into_iter().next() {
            None => Ok(robot),
            Some(w) => Err(OracleError::Physical {
                what: format!("body of link {}", w.link.unwrap_or(0)),
                why: w.message,
            }),
        }
    }

    /// A robot whose bodies may be physically inconsistent (see
    /// [`RigidBody::validate_lenient`]); the tolerated inconsistencies are returned, tagged
    /// with their link. Non-finite data, negative masses and asymmetric tensors are errors.
    pub fn new_lenient(
        chain: Chain,
        bodies: Vec<RigidBody>,
        gravity: [f64; 3],
    ) -> Result<(Robot, Vec<Warning>)> {
        ensure_len("bodies (one per link)", chain.dof(), bodies.len())?;
        ensure_finite("gravity", &gravity)?;
        let mut warnings = Vec::new();
        for (i, body) in bodies.iter().enumerate() {
            let link_warnings = body.validate_lenient().map_err(|e| match e {
                OracleError::Physical { why, .. } => OracleError::Physical {
                    what: format!("body of link {}", i + 1),
                    why,
                },
                OracleError::NonFinite { what, value } => OracleError::NonFinite {
                    what: format!("{what} of link {}", i + 1),
                    value,
                },
                other => other,
            })?;
            warnings.extend(link_warnings.into_iter().map(|w| Warning {
                link: Some(i + 1),
                ..w
            }));
        }
        let parameters = bodies.iter().map(RigidBody::inertial_parameters).collect();
        let dh = dh_constants(&chain);
        let body_constants = bodies.iter().map(BodyConstants::new).collect();
        Ok((
            Robot {
                chain,
                bodies,
                gravity,
                parameters,
                dh,
                body_constants,
            },
            warnings,
        ))
    }

    /// The DH chain.
    pub fn chain(&self) -> &Chain {
        &self.chain
    }
    /// `bodies()[i−1]`: the body of link `i`, in frame `i`.
    pub fn bodies(&self) -> &[RigidBody] {
        &self.bodies
    }
    /// Gravity acceleration in the base frame (m/s²).
    pub fn gravity(&self) -> [f64; 3] {
        self.gravity
    }
    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.chain.dof()
    }
    /// The standard parameters of each link, about its frame origin.
    pub fn inertial_parameters(&self) -> &[InertialParameters] {
        &self.parameters
    }
    /// The DH rows with `sin α`, `cos α` precomputed.
    pub(crate) fn dh(&self) -> &[DhConstants] {
        &self.dh
    }
    /// The bodies (mass, centre of mass, symmetrised inertia) for the base-frame recursions.
    pub(crate) fn body_constants(&self) -> &[BodyConstants] {
        &self.body_constants
    }
    /// The stacked standard parameter vector `π = (π_1, …, π_n)` (length `10 n`).
    pub fn parameter_vector(&self) -> Vec<f64> {
        self.parameters.iter().flat_map(|p| p.to_vector()).collect()
    }
}

impl TryFrom<RobotData> for Robot {
    type Error = OracleError;
    fn try_from(d: RobotData) -> Result<Robot> {
        Robot::new(d.chain, d.bodies, d.gravity)
    }
}

impl From<Robot> for RobotData {
    fn from(r: Robot) -> RobotData {
        RobotData {
            chain: r.chain,
            bodies: r.bodies,
            gravity: r.gravity,
        }
    }
}

//! A serial robot: DH chain, one rigid body per link, gravity.

use crate::body::{InertialParameters, RigidBody, Warning};
use crate::chain::Chain;
use crate::error::{ensure_finite, ensure_len, OracleError, Result};
use serde::{Deserialize, Serialize};
use std::any::Any;
use std::sync::{Arc, OnceLock};

/// A DH [`Chain`] with the [`RigidBody`] of each link (`bodies[i−1]` in frame `i`) and the
/// gravity acceleration vector `g` in the base frame (e.g. `[0, 0, −9.81]` m/s²).
///
/// The fields are private so that the derived data (the [`InertialParameters`], the cache
/// of [`Robot::cached`]) stay consistent with the bodies; build a new robot to change them.
/// `Debug`, `PartialEq` and serde see the defining data only (chain, bodies, gravity), as in
/// a shrunk counterexample, not the derived data.
#[derive(Clone, Serialize, Deserialize)]
#[serde(try_from = "RobotData", into = "RobotData")]
pub struct Robot {
    chain: Chain,
    bodies: Vec<RigidBody>,
    gravity: [f64; 3],
    parameters: Vec<InertialParameters>,
    /// The oracle's constants of this robot, built on first use ([`Robot::cached`]); a clone
    /// shares them.
    cache: OnceLock<Arc<dyn Any + Send + Sync>>,
}

impl std::fmt::Debug for Robot {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Robot").field("chain", &self.chain).field("bodies", &self.bodies).field("gravity", &self.gravity).finish()
    }
}

impl PartialEq for Robot {
    /// Same chain, bodies and gravity (the derived data follow from them).
    fn eq(&self, o: &Robot) -> bool {
        self.chain == o.chain && self.bodies == o.bodies && self.gravity == o.gravity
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
        Ok((
            Robot {
                chain,
                bodies,
                gravity,
                parameters,
                cache: OnceLock::new(),
            },
            warnings,
        ))
    }

    /// The DH chain.
    #[inline]
    pub fn chain(&self) -> &Chain {
        &self.chain
    }
    /// `bodies()[i−1]`: the body of link `i`, in frame `i`.
    #[inline]
    pub fn bodies(&self) -> &[RigidBody] {
        &self.bodies
    }
    /// Gravity acceleration in the base frame (m/s²).
    #[inline]
    pub fn gravity(&self) -> [f64; 3] {
        self.gravity
    }
    /// Number of joints.
    #[inline]
    pub fn dof(&self) -> usize {
        self.chain.dof()
    }
    /// The standard parameters of each link, about its frame origin.
    #[inline]
    pub fn inertial_parameters(&self) -> &[InertialParameters] {
        &self.parameters
    }
    /// The stacked standard parameter vector `π = (π_1, …, π_n)` (length `10 n`).
    pub fn parameter_vector(&self) -> Vec<f64> {
        self.parameters.iter().flat_map(|p| p.to_vector()).collect()
    }

    /// The oracle's per-robot constants (its DH rows and bodies in the form its recursions
    /// use), built by `init` on the first call and kept with the robot: a clone shares
    /// them, equality, `Debug` and serde ignore them. The robot holds one such value: every
    /// call must ask for the same type `T` (a call with another type panics).
    #[doc(hidden)]
    #[inline]
    pub fn cached<T: Any + Send + Sync>(&self, init: impl FnOnce(&Robot) -> T) -> &T {
        match self.cache.get_or_init(|| Arc::new(init(self))).downcast_ref() {
            Some(value) => value,
            None => another_type::<T>(),
        }
    }
}

/// A robot's cache asked for another type than it holds.
#[cold]
#[inline(never)]
fn another_type<T>() -> ! {
    panic!("Robot::cached: the cache holds another type than {}", std::any::type_name::<T>())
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

#[cfg(test)]
mod tests {
    use super::*;

    fn robot() -> Robot {
        let chain = Chain::planar(&[1.0, 0.5]).unwrap();
        Robot::new(chain, vec![RigidBody::point_mass(1.0, [-0.5, 0.0, 0.0]); 2], [0.0, -9.81, 0.0]).unwrap()
    }

    #[test]
    fn the_cache_is_built_once_and_shared_by_clones() {
        let r = robot();
        let calls = std::sync::atomic::AtomicUsize::new(0);
        let init = |r: &Robot| {
            calls.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            r.dof() * 10
        };
        assert_eq!(*r.cached(init), 20);
        let c = r.clone();
        assert_eq!(*c.cached(|_| 0usize), 20);
        assert_eq!(calls.into_inner(), 1);
        assert_eq!(c, robot());
        assert_eq!(format!("{c:?}"), format!("{:?}", robot()));
    }

    #[test]
    #[should_panic(expected = "another type")]
    fn the_cache_holds_one_type() {
        let r = robot();
        r.cached(|_| 1u8);
        r.cached(|_| 1u16);
    }
}

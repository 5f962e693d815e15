//! A serial robot: DH chain, one rigid body per link, gravity.
//!
//! [`Robot`] and [`RobotData`] are the contract's (`midterm_contract::robot`), re-exported
//! here. The recursions take the robot's DH rows and bodies in the form they use (`sin α`,
//! `cos α` evaluated once; symmetrised inertias), built on a robot's first use and kept in
//! its cache slot (`Robot::cached`), so that every later call finds them ready.

use super::link_frame::{dh_constants, DhConstants};
use super::world::BodyConstants;
pub use midterm_contract::robot::{Robot, RobotData};

/// The oracle's constants of one robot, the value of its cache slot.
pub(crate) struct Constants {
    /// The DH rows with `sin α`, `cos α` precomputed.
    pub dh: Vec<DhConstants>,
    /// The bodies (mass, centre of mass, symmetrised inertia) for the base-frame recursions.
    pub bodies: Vec<BodyConstants>,
}

impl Constants {
    fn new(robot: &Robot) -> Constants {
        Constants { dh: dh_constants(robot.chain()), bodies: robot.bodies().iter().map(BodyConstants::new).collect() }
    }
}

/// The robot's constants for the recursions (built on first use).
pub(crate) trait RobotConstants {
    /// The DH rows and the bodies (one look-up of the cache).
    fn constants(&self) -> &Constants;
    /// The DH rows with `sin α`, `cos α` precomputed.
    fn dh(&self) -> &[DhConstants];
}

impl RobotConstants for Robot {
    /// Not inlined: the recursions see one call that returns a pointer (the look-up, its
    /// type check and the first use's construction stay out of their code).
    #[inline(never)]
    fn constants(&self) -> &Constants {
        self.cached(Constants::new)
    }
    #[inline]
    fn dh(&self) -> &[DhConstants] {
        &self.constants().dh
    }
}

//! A spherical obstacle (a circle for a planar chain, which lives in the plane `z = 0`).

use crate::error::{ensure_finite, OracleError, Result};
use crate::vec3::Vec3;

/// A sphere (a circle for planar chains: centre with `z = 0`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Obstacle {
    /// Centre `C` in the base frame (m).
    pub center: Vec3<f64>,
    /// Radius `r ≥ 0` (m).
    pub radius: f64,
}

impl Obstacle {
    /// An obstacle with finite centre and radius; [`OracleError::Physical`] for `r < 0`.
    pub fn new(center: Vec3<f64>, radius: f64) -> Result<Self> {
        ensure_finite("obstacle centre", &center.0)?;
        ensure_finite("obstacle radius", &[radius])?;
        if radius < 0.0 {
            return Err(OracleError::Physical { what: "obstacle".into(), why: format!("negative radius {radius}") });
        }
        Ok(Obstacle { center, radius })
    }
}

//! The geometry of one DH step seen from the link's own frame, shared by the recursions.
//!
//! For link `i` with `A_i = Rot_z(θ) Trans_z(d) Trans_x(a) Rot_x(α)`:
//!
//! ```text
//! rot   = ⁱ⁻¹R_i                              (frame i axes in frame i−1)
//! r     = ⁱ(O_i − O_{i−1}) = (a, d sin α, d cos α)
//! axis  = ⁱz_{i−1}         = (0, sin α, cos α)   (the joint axis, through O_{i−1})
//! ```
//!
//! `axis` and, for a revolute joint, `r` do not depend on `q_i`.

use crate::chain::DhLink;
use crate::kinematics::dh_transform;
use crate::scalar::Real;
use crate::vec3::{Mat3, Vec3};

/// One DH step in the coordinates of the link frame `i`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct LinkFrame<T> {
    /// `ⁱ⁻¹R_i`.
    pub rot: Mat3<T>,
    /// `O_i − O_{i−1}` in frame `i`.
    pub r: Vec3<T>,
    /// Joint axis `z_{i−1}` in frame `i`.
    pub axis: Vec3<T>,
}

impl<T: Real> LinkFrame<T> {
    pub fn new(link: &DhLink, q: T) -> Self {
        let rot = dh_transform(link, q).rot;
        let (_, d) = link.theta_d(q);
        let (sa, ca) = link.alpha.sin_cos();
        LinkFrame {
            rot,
            r: Vec3([T::from(link.a), d * sa, d * ca]),
            axis: Vec3([T::from(0.0), T::from(sa), T::from(ca)]),
        }
    }
}

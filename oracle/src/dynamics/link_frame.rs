//! The geometry of one DH step seen from the link's own frame, shared by the recursions.
//!
//! For link `i` with `A_i = Rot_z(θ) Trans_z(d) Trans_x(a) Rot_x(α)`:
//!
//! ```text
//! rot   = ⁱ⁻¹R_i = [[cθ, −sθ cα, sθ sα], [sθ, cθ cα, −cθ sα], [0, sα, cα]]
//! r     = ⁱ(O_i − O_{i−1}) = (a, d sin α, d cos α)
//! axis  = ⁱz_{i−1}         = (0, sin α, cos α)   (the joint axis, through O_{i−1})
//! ```
//!
//! `axis` and, for a revolute joint, `r` do not depend on `q_i`. The constant part of each
//! DH row (with `sin α`, `cos α` evaluated once) is a [`DhConstants`].

use crate::chain::{Chain, DhLink, Joint};
use crate::scalar::{sin_cos, Real};
use crate::vec3::{Mat3, Vec3};

/// A DH row with `sin α`, `cos α` precomputed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct DhConstants {
    pub joint: Joint,
    pub a: f64,
    pub d: f64,
    pub theta: f64,
    pub sin_alpha: f64,
    pub cos_alpha: f64,
}

impl DhConstants {
    /// The row `link` with its `(sin α, cos α)`.
    pub fn new(link: &DhLink, (sin_alpha, cos_alpha): (f64, f64)) -> Self {
        DhConstants {
            joint: link.joint,
            a: link.a,
            d: link.d,
            theta: link.theta,
            sin_alpha,
            cos_alpha,
        }
    }
}

/// The constants of every row of a chain (`sin α`, `cos α` as the chain evaluated them).
pub(crate) fn dh_constants(chain: &Chain) -> Vec<DhConstants> {
    chain.links().iter().zip(chain.alpha_trig()).map(|(l, &t)| DhConstants::new(l, t)).collect()
}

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
    pub fn new(c: &DhConstants, q: T) -> Self {
        let (theta, d) = match c.joint {
            Joint::Revolute => (q + c.theta, T::from(c.d)),
            Joint::Prismatic => (T::from(c.theta), q + c.d),
        };
        let (st, ct) = sin_cos(theta);
        let (sa, ca) = (c.sin_alpha, c.cos_alpha);
        let (sa_t, ca_t) = (T::from(sa), T::from(ca));
        LinkFrame {
            rot: Mat3([
                [ct, -(st * ca), st * sa],
                [st, ct * ca, -(ct * sa)],
                [T::from(0.0), sa_t, ca_t],
            ]),
            r: Vec3([T::from(c.a), d * sa, d * ca]),
            axis: Vec3([T::from(0.0), sa_t, ca_t]),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::dh_transform;

    #[test]
    fn link_frame_matches_the_dh_transform() {
        for link in [
            DhLink::revolute(0.7, 0.3, -0.2, 0.4),
            DhLink::prismatic(-1.1, 0.5, 0.25, 0.9),
        ] {
            let q = 0.37;
            let frame = LinkFrame::new(&DhConstants::new(&link, sin_cos(link.alpha)), q);
            let pose = dh_transform(&link, q);
            assert_eq!(frame.rot.value(), pose.rot);
            let r = pose.rot.tr_mul(pose.pos);
            let z = pose.rot.tr_mul(Vec3([0.0, 0.0, 1.0]));
            for k in 0..3 {
                assert!((frame.r[k] - r[k]).abs() < 1e-15 && (frame.axis[k] - z[k]).abs() < 1e-15);
            }
        }
    }
}

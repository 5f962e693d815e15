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
//!
//! The types are the contract's (`midterm_contract::chain`), re-exported here.

use crate::scalar::Real;
pub use midterm_contract::chain::{Chain, DhLink, Joint};

/// `(θ_i, d_i)` of the row `link` at joint value `q_i`: `(q_i + theta, d)` for a revolute
/// joint, `(theta, q_i + d)` for a prismatic one.
#[inline]
pub fn theta_d<T: Real>(link: &DhLink, q: T) -> (T, T) {
    match link.joint {
        Joint::Revolute => (q + link.theta, T::from(link.d)),
        Joint::Prismatic => (T::from(link.theta), q + link.d),
    }
}

//! Rigid-body inertial data of one link, its physical-consistency checks, and its
//! conversion to the ten standard inertial parameters.
//!
//! A [`RigidBody`] is given in the frame `i` of its link: `com` is the centre of mass
//! `ⁱr_ci` (m), `inertia` the inertia tensor `ⁱI_ci` about the centre of mass in frame-`i`
//! axes (kg·m²). A physically realisable body has
//!
//! - finite data and `mass ≥ 0`;
//! - a symmetric inertia tensor (`|I_jk − I_kj| ≤ 1e-9 · max|I|`);
//! - principal moments `I₁, I₂, I₃ ≥ 0` (positive semidefinite tensor);
//! - the triangle inequality `I_a + I_b ≥ I_c` for every permutation of the principal
//!   moments (a mass distribution `ρ ≥ 0` gives `I_a + I_b − I_c = 2∫ρ x_c² ≥ 0`);
//! - no inertia without mass (`mass = 0 ⇒ I = 0`).
//!
//! The comparisons with zero use the tolerance [`PHYSICAL_RTOL`]` · (I₁ + I₂ + I₃)`.
//! Published parameter sets are not always consistent (Corke's PUMA 560: link 1 is
//! massless with `I_yy = 0.35`, link 3 has `I_xx + I_zz < I_yy`), so the last three
//! conditions can be downgraded to [`Warning`]s with [`RigidBody::validate_lenient`]; the
//! first two are always errors, since the recursions would compute garbage.

//!
//! The types and their checks are the contract's (`midterm_contract::body`), re-exported
//! here, with the parameters in the scalar of a recursion (crate-internal).

use crate::scalar::Real;
use crate::vec3::{Mat3, Vec3};
pub use midterm_contract::body::{symmetric_eigenvalues, InertialParameters, Issue, RigidBody, Warning, PHYSICAL_RTOL, SYMMETRY_RTOL};

/// [`InertialParameters`] in the scalar type of a recursion (about the frame origin).
#[derive(Clone, Copy, Debug)]
pub(crate) struct LinkInertia<T> {
    pub mass: T,
    pub first_moment: Vec3<T>,
    pub inertia_origin: Mat3<T>,
}

/// The parameters `p` in the scalar type of a recursion.
#[inline]
pub(crate) fn lift<T: Real>(p: &InertialParameters) -> LinkInertia<T> {
    LinkInertia {
        mass: T::from(p.mass),
        first_moment: Vec3::lift(Vec3(p.first_moment)),
        inertia_origin: Mat3::lift(Mat3(p.inertia_origin)),
    }
}

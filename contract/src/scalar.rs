//! The scalar of the contract's generic data: `f64` or a forward-mode dual number.
//!
//! [`Vec3`](crate::vec3::Vec3) is generic over [`Real`], implemented by `f64` and by the
//! dual numbers of [`num_dual`] (`Dual64`): a computation on duals whose derivative part is
//! seeded with a direction `v` gives its value and its exact directional derivative along
//! `v`.

use num_dual::DualNum;

/// A real scalar: `f64` or a forward-mode dual number over `f64`.
pub trait Real: DualNum<Primitive = f64> + Copy + 'static {
    /// The value (real part) of the scalar.
    fn value(self) -> f64 {
        self.re()
    }
}

impl<T: DualNum<Primitive = f64> + Copy + 'static> Real for T {}

//! The scalar type of the kinematic and dynamic recursions.
//!
//! Every recursion in the oracle is generic over [`Real`], implemented by `f64` and by
//! forward-mode dual numbers ([`num_dual::Dual64`]). Running a recursion on duals whose
//! derivative part is seeded with a direction `v` returns the recursion's value and its
//! exact directional derivative along `v` (no finite differences): this is how the oracle
//! obtains `∂M/∂q_k`, `Ṁ` and the Christoffel symbols.

use num_dual::{Dual64, DualNum};

/// A real scalar for the recursions: `f64` or a forward-mode dual number over `f64`.
pub trait Real: DualNum<Primitive = f64> + Copy + 'static {
    /// The value (real part) of the scalar.
    fn value(self) -> f64 {
        self.re()
    }
}

impl<T: DualNum<Primitive = f64> + Copy + 'static> Real for T {}

/// Dual number with value `re` and derivative part `eps`.
pub fn dual(re: f64, eps: f64) -> Dual64 {
    Dual64::new(re, eps)
}

/// Lifts a slice of values and a direction into dual numbers `x + ε v`.
pub fn seed(x: &[f64], direction: &[f64]) -> Vec<Dual64> {
    x.iter().zip(direction).map(|(&x, &v)| dual(x, v)).collect()
}

//! The scalar type of the kinematic and dynamic recursions.
//!
//! Every recursion in the oracle is generic over [`Real`], implemented by `f64` and by
//! forward-mode dual numbers ([`num_dual::Dual64`]). Running a recursion on duals whose
//! derivative part is seeded with a direction `v` returns the recursion's value and its
//! exact directional derivative along `v` (no finite differences): this is how the oracle
//! obtains `∂M/∂q_k`, `Ṁ` and the Christoffel symbols.

use num_dual::Dual64;
use std::any::Any;

/// A real scalar for the recursions: `f64` or a forward-mode dual number over `f64` (the
/// contract's trait, `midterm_contract::scalar::Real`).
pub use midterm_contract::scalar::Real;

/// `(sin x, cos x)` of a DH angle (`θ_i`, `α_i`): every kinematic and dynamic recursion
/// takes its trigonometry from here. The value is the FreeBSD/musl `sincos` of the [`libm`]
/// crate — one argument reduction for both, error below 1 ulp, and no call into the C
/// library, whose `sincos` saves and restores the SSE rounding mode on every call (it costs a
/// fifth of `M(q)` at six joints; README, Performance). On `f64` and on [`Dual64`] the value
/// is that one (a dual's derivative part is `ε cos x`, `−ε sin x`, as `num-dual` forms it), so
/// a recursion on duals has the same value as on `f64`; another scalar takes its own
/// `sin_cos`.
#[inline(always)]
pub fn sin_cos<T: Real>(x: T) -> (T, T) {
    let any: &dyn Any = &x;
    if let Some(&x) = any.downcast_ref::<f64>() {
        let (s, c) = libm::sincos(x);
        return (same_type(s), same_type(c));
    }
    if let Some(x) = any.downcast_ref::<Dual64>() {
        let (s, c) = libm::sincos(x.re);
        return (same_type(Dual64::new(s, x.eps * c)), same_type(Dual64::new(c, x.eps * -s)));
    }
    x.sin_cos()
}

/// `x` as `T`, when `T` is `x`'s type (checked by the caller).
#[inline(always)]
fn same_type<S: 'static, T: Copy + 'static>(x: S) -> T {
    *(&x as &dyn Any).downcast_ref::<T>().expect("the caller checked the type")
}

/// Dual number with value `re` and derivative part `eps`.
pub fn dual(re: f64, eps: f64) -> Dual64 {
    Dual64::new(re, eps)
}

/// Lifts a slice of values and a direction into dual numbers `x + ε v`.
pub fn seed(x: &[f64], direction: &[f64]) -> Vec<Dual64> {
    x.iter().zip(direction).map(|(&x, &v)| dual(x, v)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// On `f64` and on `Dual64` the value of [`sin_cos`] is the same number, within 1 ulp of
    /// the C library's; the dual's derivative part is `(ε cos x, −ε sin x)`.
    #[test]
    fn sin_cos_has_one_value_on_f64_and_on_duals() {
        let ulp = |a: f64, b: f64| (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs();
        for k in -700..=700 {
            let x = k as f64 * 0.01 + 1e-3;
            let (s, c) = sin_cos(x);
            let (ds, dc) = sin_cos(dual(x, 2.5));
            assert_eq!((ds.re, dc.re), (s, c), "x = {x}");
            assert_eq!((ds.eps, dc.eps), (2.5 * c, -2.5 * s), "x = {x}");
            let (std_s, std_c) = x.sin_cos();
            assert!(ulp(s, std_s) <= 1 && ulp(c, std_c) <= 1, "x = {x}: {s} {c} vs {std_s} {std_c}");
        }
    }
}

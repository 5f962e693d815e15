//! Fixed-size 3-vectors (an obstacle's centre, positions), with their arithmetic.
//!
//! A small `Copy` type, generic over the scalar [`Real`] so that the same code runs on `f64`
//! and on dual numbers: `+`, `−`, unary `−`, `+=`, indexing, `dot`, `cross`, `scale`, `norm`.

use crate::scalar::Real;
use std::ops::{Add, AddAssign, Index, Neg, Sub};

/// A column 3-vector.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vec3<T>(pub [T; 3]);

impl<T: Real> Vec3<T> {
    /// `(x, y, z)`.
    pub fn new(x: T, y: T, z: T) -> Self {
        Vec3([x, y, z])
    }
    /// `(0, 0, 0)`.
    pub fn zero() -> Self {
        let z = T::from(0.0);
        Vec3([z, z, z])
    }
    /// Lifts an `f64` vector to the scalar type.
    pub fn lift(v: Vec3<f64>) -> Self {
        Vec3(v.0.map(T::from))
    }
    /// Scalar product `selfᵀ o`.
    pub fn dot(self, o: Self) -> T {
        self.0[0] * o.0[0] + self.0[1] * o.0[1] + self.0[2] * o.0[2]
    }
    /// Cross product `self × o`.
    pub fn cross(self, o: Self) -> Self {
        let [a, b, c] = self.0;
        let [x, y, z] = o.0;
        Vec3([b * z - c * y, c * x - a * z, a * y - b * x])
    }
    /// `s · self`.
    pub fn scale(self, s: T) -> Self {
        Vec3(self.0.map(|x| x * s))
    }
    /// `‖self‖²`.
    pub fn norm_squared(self) -> T {
        self.dot(self)
    }
    /// Euclidean norm `‖self‖`.
    pub fn norm(self) -> T {
        self.norm_squared().sqrt()
    }
    /// The real parts.
    pub fn value(self) -> Vec3<f64> {
        Vec3(self.0.map(|x| x.value()))
    }
}

impl Vec3<f64> {
    /// Whether every component is finite.
    #[inline]
    pub fn is_finite(&self) -> bool {
        self.0.iter().all(|x| x.is_finite())
    }
}

impl<T: Real> Add for Vec3<T> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Vec3([self.0[0] + o.0[0], self.0[1] + o.0[1], self.0[2] + o.0[2]])
    }
}
impl<T: Real> AddAssign for Vec3<T> {
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}
impl<T: Real> Sub for Vec3<T> {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        Vec3([self.0[0] - o.0[0], self.0[1] - o.0[1], self.0[2] - o.0[2]])
    }
}
impl<T: Real> Neg for Vec3<T> {
    type Output = Self;
    fn neg(self) -> Self {
        Vec3(self.0.map(|x| -x))
    }
}
impl<T> Index<usize> for Vec3<T> {
    type Output = T;
    fn index(&self, i: usize) -> &T {
        &self.0[i]
    }
}

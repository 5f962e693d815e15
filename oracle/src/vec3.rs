//! Fixed-size 3-vectors and 3×3 matrices for the inner recursions.
//!
//! faer is built for dynamically sized work; on 3×3 it is several times slower than plain
//! arrays, so the per-link recursions (rotations, positions, twists, wrenches) use these
//! small `Copy` types, generic over the scalar [`Real`] so that the same code runs on `f64`
//! and on dual numbers. [`Vec3`] and its arithmetic are the contract's
//! (`midterm_contract::vec3`), re-exported here.

use crate::scalar::Real;
pub use midterm_contract::vec3::Vec3;
use std::ops::{Add, Mul};

/// A 3×3 matrix stored by rows: `self.0[i][j]` is row `i`, column `j`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mat3<T>(pub [[T; 3]; 3]);

impl<T: Real> Mat3<T> {
    /// The identity `I₃`.
    pub fn identity() -> Self {
        let (o, z) = (T::from(1.0), T::from(0.0));
        Mat3([[o, z, z], [z, o, z], [z, z, o]])
    }
    /// Lifts an `f64` matrix to the scalar type.
    pub fn lift(m: Mat3<f64>) -> Self {
        Mat3(m.0.map(|r| r.map(T::from)))
    }
    /// Column `j` (0-based); for a rotation `⁰R_i`, axis `j` of frame `i` in base coordinates.
    pub fn col(&self, j: usize) -> Vec3<T> {
        Vec3([self.0[0][j], self.0[1][j], self.0[2][j]])
    }
    /// `selfᵀ` (the inverse of a rotation).
    pub fn transpose(&self) -> Self {
        let m = &self.0;
        Mat3([
            [m[0][0], m[1][0], m[2][0]],
            [m[0][1], m[1][1], m[2][1]],
            [m[0][2], m[1][2], m[2][2]],
        ])
    }
    /// `selfᵀ v` without forming the transpose.
    pub fn tr_mul(&self, v: Vec3<T>) -> Vec3<T> {
        let m = &self.0;
        let [x, y, z] = v.0;
        Vec3([
            m[0][0] * x + m[1][0] * y + m[2][0] * z,
            m[0][1] * x + m[1][1] * y + m[2][1] * z,
            m[0][2] * x + m[1][2] * y + m[2][2] * z,
        ])
    }
    /// `R S Rᵀ` (change of frame of an inertia tensor: `S` in frame i, `R = ⁰R_i`).
    pub fn similarity(&self, s: &Mat3<T>) -> Mat3<T> {
        *self * *s * self.transpose()
    }
    /// The real parts.
    pub fn value(&self) -> Mat3<f64> {
        Mat3(self.0.map(|r| r.map(|x| x.value())))
    }
}

impl<T: Real> Mul<Vec3<T>> for Mat3<T> {
    type Output = Vec3<T>;
    fn mul(self, v: Vec3<T>) -> Vec3<T> {
        let m = &self.0;
        let [x, y, z] = v.0;
        Vec3([
            m[0][0] * x + m[0][1] * y + m[0][2] * z,
            m[1][0] * x + m[1][1] * y + m[1][2] * z,
            m[2][0] * x + m[2][1] * y + m[2][2] * z,
        ])
    }
}
impl<T: Real> Mul for Mat3<T> {
    type Output = Mat3<T>;
    fn mul(self, o: Mat3<T>) -> Mat3<T> {
        let mut r = [[T::from(0.0); 3]; 3];
        for (i, row) in r.iter_mut().enumerate() {
            for (j, x) in row.iter_mut().enumerate() {
                *x = self.0[i][0] * o.0[0][j] + self.0[i][1] * o.0[1][j] + self.0[i][2] * o.0[2][j];
            }
        }
        Mat3(r)
    }
}
impl<T: Real> Add for Mat3<T> {
    type Output = Mat3<T>;
    fn add(self, o: Mat3<T>) -> Mat3<T> {
        let mut r = self.0;
        for (i, row) in r.iter_mut().enumerate() {
            for (j, x) in row.iter_mut().enumerate() {
                *x += o.0[i][j];
            }
        }
        Mat3(r)
    }
}

//! Shared fixtures of the dynamics tests: a deterministic generator, random physical
//! robots, the robot of Exercise 2 of the exam, and comparison helpers.
#![allow(dead_code)]
#![allow(clippy::needless_range_loop)]

use oracle::chain::{Chain, DhLink};
use oracle::dynamics::{RigidBody, Robot};
use oracle::faer::Mat;
use std::f64::consts::PI;

/// SplitMix64.
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn vector(&mut self, n: usize, lo: f64, hi: f64) -> Vec<f64> {
        (0..n).map(|_| self.uniform(lo, hi)).collect()
    }
}

/// Rotation matrix about unit axis `u` by `angle` (Rodrigues).
pub fn rotation(u: [f64; 3], angle: f64) -> [[f64; 3]; 3] {
    let norm = (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt();
    let u = u.map(|x| x / norm);
    let (s, c) = angle.sin_cos();
    let k = [[0.0, -u[2], u[1]], [u[2], 0.0, -u[0]], [-u[1], u[0], 0.0]];
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] = c * (i == j) as u8 as f64 + s * k[i][j] + (1.0 - c) * u[i] * u[j];
        }
    }
    r
}

/// A homogeneous box of random size, mass and orientation: physically consistent.
pub fn random_body(rng: &mut Rng) -> RigidBody {
    let m = rng.uniform(0.5, 5.0);
    let (a, b, c) = (
        rng.uniform(0.05, 0.5),
        rng.uniform(0.05, 0.5),
        rng.uniform(0.05, 0.5),
    );
    let d = [
        m / 12.0 * (b * b + c * c),
        m / 12.0 * (a * a + c * c),
        m / 12.0 * (a * a + b * b),
    ];
    let axis = [
        rng.uniform(-1.0, 1.0),
        rng.uniform(-1.0, 1.0),
        rng.uniform(-1.0, 1.0) + 2.0,
    ];
    let r = rotation(axis, rng.uniform(-PI, PI));
    let mut inertia = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            inertia[i][j] = (0..3).map(|k| r[i][k] * d[k] * r[j][k]).sum();
        }
    }
    // exact symmetry
    for i in 0..3 {
        for j in 0..i {
            inertia[i][j] = inertia[j][i];
        }
    }
    RigidBody {
        mass: m,
        com: [
            rng.uniform(-0.3, 0.3),
            rng.uniform(-0.3, 0.3),
            rng.uniform(-0.3, 0.3),
        ],
        inertia,
    }
}

/// A random chain of `n` links: each prismatic with probability 0.3 when `mixed`, else
/// all revolute; random physical bodies; gravity `[0, 0, −9.81]`.
pub fn random_robot(rng: &mut Rng, n: usize, mixed: bool) -> Robot {
    let links = (0..n)
        .map(|_| {
            let (alpha, a, d, theta) = (
                rng.uniform(-PI, PI),
                rng.uniform(-0.5, 0.5),
                rng.uniform(-0.5, 0.5),
                rng.uniform(-PI, PI),
            );
            if mixed && rng.uniform(0.0, 1.0) < 0.3 {
                DhLink::prismatic(alpha, a, d, theta)
            } else {
                DhLink::revolute(alpha, a, d, theta)
            }
        })
        .collect();
    let bodies = (0..n).map(|_| random_body(rng)).collect();
    Robot::new(Chain::new(links).unwrap(), bodies, [0.0, 0.0, -9.81]).unwrap()
}

/// The random robots of the property tests: sizes 1, 2, 3, 5, 6, 7, mixed R/P, plus a 6R.
pub fn robots() -> Vec<Robot> {
    let mut rng = Rng(20240424);
    let mut out: Vec<Robot> = [1, 2, 3, 5, 6, 7]
        .iter()
        .map(|&n| random_robot(&mut rng, n, true))
        .collect();
    out.push(random_robot(&mut rng, 6, false));
    out
}

/// The Exercise-2 robot with one fixed parameter set, built by the oracle's own
/// `exam::ex2` (one description of the robot, shared with the exam module).
#[derive(Clone, Copy, Debug)]
pub struct Ex2(pub oracle::exam::ex2::closed_form::Ex2Parameters);

impl std::ops::Deref for Ex2 {
    type Target = oracle::exam::ex2::closed_form::Ex2Parameters;
    fn deref(&self) -> &Self::Target {
        &self.0
    }
}

impl Ex2 {
    pub fn sample() -> Ex2 {
        Ex2(oracle::exam::ex2::closed_form::Ex2Parameters {
            l1: 0.5,
            l2: 0.8,
            m1: 3.0,
            m2: 2.0,
            rc1: [0.1, 0.05, -0.2],
            rc2x: -0.3,
            ic1: [[0.05, 0.004, -0.003], [0.004, 0.06, 0.002], [-0.003, 0.002, 0.07]],
            ic2: [0.02, 0.05, 0.06],
            g0: 9.81,
        })
    }
    /// DH table of the exam: (α, a, d, θ) = (−π/2, 0, l1, q1), (0, l2, 0, q2).
    pub fn chain(&self) -> Chain {
        oracle::exam::ex2::chain(&self.0).unwrap()
    }
    /// Gravity along −x0 (`gv0 = [−g0 0 0]'` of the MATLAB code).
    pub fn gravity(&self) -> [f64; 3] {
        [-self.g0, 0.0, 0.0]
    }
    pub fn robot(&self) -> Robot {
        oracle::exam::ex2::robot(&self.0).unwrap()
    }
    /// The dynamic coefficients a1..a6 of the solution.
    pub fn coefficients(&self) -> [f64; 6] {
        oracle::exam::ex2::closed_form::coefficients(&self.0)
    }
}

pub fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

pub fn mat_max_abs(m: &Mat<f64>) -> f64 {
    let mut v = 0.0f64;
    for i in 0..m.nrows() {
        for j in 0..m.ncols() {
            v = v.max(m[(i, j)].abs());
        }
    }
    v
}

pub fn mat_vec(m: &Mat<f64>, v: &[f64]) -> Vec<f64> {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)] * v[j]).sum())
        .collect()
}

pub fn mat_tr_vec(m: &Mat<f64>, v: &[f64]) -> Vec<f64> {
    (0..m.ncols())
        .map(|j| (0..m.nrows()).map(|i| m[(i, j)] * v[i]).sum())
        .collect()
}

/// A random state (q, q̇, q̈) of an n-joint robot.
pub fn random_state(rng: &mut Rng, n: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    (
        rng.vector(n, -PI, PI),
        rng.vector(n, -2.0, 2.0),
        rng.vector(n, -2.0, 2.0),
    )
}

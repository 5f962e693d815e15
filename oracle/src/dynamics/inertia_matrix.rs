//! The terms of `M(q) q̈ + c(q, q̇) + g(q) = τ`: the inertia matrix by the composite rigid
//! body algorithm (CRBA), and `c`, `g` as special calls of Newton–Euler.
//!
//! **CRBA** (Featherstone's, in the base frame as Pinocchio's `crba` with the world
//! convention). Spatial vectors and inertias are in base-frame axes about the base origin
//! `O_0` (`dynamics/world.rs`): `s_i` is the motion subspace of joint `i`, `I_k` the spatial
//! inertia of link `k`. The velocity of link `k` is `v_k = Σ_{i ≤ k} s_i q̇_i`, so
//! `T = ½ Σ_k v_kᵀ I_k v_k = ½ q̇ᵀ M q̇` with
//!
//! ```text
//! M_ij = Σ_{k ≥ max(i, j)} s_iᵀ I_k s_j = s_iᵀ (I^C_j s_j)   (i ≤ j),   I^C_j = Σ_{k ≥ j} I_k
//! ```
//!
//! `I^C_j` is the composite inertia of links `j..n`, accumulated backwards by adding the ten
//! numbers `(m, h, Ī)` (no change of frame in the base frame); `F_j = I^C_j s_j` is the
//! momentum of the subchain for a unit velocity of joint `j` (revolute: `(Ī z + h × (p × z);
//! m p × z + z × h)`, prismatic: `(h × z; m z)`). Each `M_ij`, `i ≤ j`, is then one 6-term
//! scalar product, computed once and written at `(i, j)` and `(j, i)`: `M` is exactly
//! symmetric. Cost `O(n)` for the kinematics and the composites plus `n (n + 1) / 2` scalar
//! products. The passes: `sin θ_i, cos θ_i` of every joint (independent calls, which
//! overlap), the frames `⁰R_i, ⁰p_i`, then `s_i`, `I_i` per link, then the backward sweep;
//! their buffers are per-thread and reused (`world::with_scratch`), so that a
//! call allocates only its result.

use super::newton_euler::rnea_unchecked;
use super::robot::Robot;
use super::world::{dot6, joint_trig, with_scratch, SpatialInertia, Sv, WorldFrame};
use crate::error::Result;
use crate::scalar::Real;
use faer::Mat;

/// Joint `i` and link `i` in the base frame: `s_i` and `I_i` (`dynamics/world.rs`).
#[derive(Clone, Copy)]
struct WorldLink<T> {
    s: Sv<T>,
    inertia: SpatialInertia<T>,
}

/// The per-thread buffers of the CRBA ([`with_scratch`]).
struct CrbaScratch<T> {
    trig: Vec<(T, T, T)>,
    frames: Vec<WorldFrame<T>>,
    links: Vec<WorldLink<T>>,
    column: Vec<T>,
}

impl<T> Default for CrbaScratch<T> {
    fn default() -> Self {
        CrbaScratch { trig: Vec::new(), frames: Vec::new(), links: Vec::new(), column: Vec::new() }
    }
}

/// Where an `n×n` result is written, one step `j` at a time:
/// `put(j, col, row)` sets `A_ij = col[i]` (`i ≤ j`) and `A_ji = row[i]` (`i < j`).
pub(crate) trait MatrixSink<T> {
    fn put(&mut self, j: usize, col: &[T], row: &[T]);
}

/// A column-major `n×n` slice (for a symmetric matrix, also its row-major storage).
pub(crate) struct Dense<'a, T>(pub &'a mut [T], pub usize);

impl<T: Copy> MatrixSink<T> for Dense<'_, T> {
    #[inline(always)]
    fn put(&mut self, j: usize, col: &[T], row: &[T]) {
        let n = self.1;
        self.0[j * n..j * n + col.len()].copy_from_slice(col);
        for (i, &v) in row.iter().enumerate() {
            self.0[i * n + j] = v;
        }
    }
}

impl MatrixSink<f64> for Mat<f64> {
    #[inline(always)]
    fn put(&mut self, j: usize, col: &[f64], row: &[f64]) {
        self.col_as_slice_mut(j)[..col.len()].copy_from_slice(col);
        let mut r = self.as_mut().row_mut(j);
        for (i, &v) in row.iter().enumerate() {
            r[i] = v;
        }
    }
}

/// `M(q)` by the CRBA (module documentation) into `out`: each `M_ij`, `i ≤ j`, is computed
/// once and written at `(i, j)` and `(j, i)` (exactly symmetric). `q` must have length `n`.
pub(crate) fn crba_into<T: Real>(robot: &Robot, q: &[T], out: &mut impl MatrixSink<T>) {
    with_scratch(|w: &mut CrbaScratch<T>| {
        let n = robot.dof();
        let dh = robot.dh();
        w.trig.clear();
        w.trig.extend(dh.iter().zip(q).map(|(c, &qi)| joint_trig(c, qi)));
        // frames 0..=n, then s_i from frame i−1 and I_i from frame i
        w.frames.clear();
        let mut frame = WorldFrame::base();
        w.frames.push(frame);
        for (c, &t) in dh.iter().zip(&w.trig) {
            frame = frame.next(c, t);
            w.frames.push(frame);
        }
        w.links.clear();
        for ((c, b), pair) in dh.iter().zip(robot.body_constants()).zip(w.frames.windows(2)) {
            w.links.push(WorldLink { s: pair[0].joint_motion(c.joint), inertia: pair[1].inertia(b) });
        }
        w.column.clear();
        w.column.resize(n, T::from(0.0));
        let mut composite = SpatialInertia::zero();
        for (j, link) in w.links.iter().enumerate().rev() {
            composite.add_assign(&link.inertia);
            let f = composite.apply(&link.s);
            let upper = &mut w.column[..=j];
            for (x, other) in upper.iter_mut().zip(&w.links) {
                *x = dot6(&other.s, &f);
            }
            out.put(j, upper, &upper[..j]);
        }
    })
}

/// `M(q)` on any [`Real`] scalar, row-major `n×n`; `q` must have length `n`.
pub(crate) fn crba_unchecked<T: Real>(robot: &Robot, q: &[T]) -> Vec<T> {
    let n = robot.dof();
    let mut m = vec![T::from(0.0); n * n];
    crba_into(robot, q, &mut Dense(&mut m, n));
    m
}

/// `M(q)` on any [`Real`] scalar (row-major `n×n`); only the length of `q` is checked.
pub fn crba<T: Real>(robot: &Robot, q: &[T]) -> Result<Vec<T>> {
    crate::error::ensure_len("q", robot.dof(), q.len())?;
    Ok(crba_unchecked(robot, q))
}

/// The joint-space inertia matrix `M(q)` (symmetric, positive definite for a physical
/// robot): kinetic energy `T = ½ q̇ᵀ M(q) q̇`.
pub fn inertia_matrix(robot: &Robot, q: &[f64]) -> Result<Mat<f64>> {
    robot.chain().check_joints("q", q)?;
    let n = robot.dof();
    let mut m = Mat::zeros(n, n);
    crba_into(robot, q, &mut m);
    Ok(m)
}

/// Gravity terms `g(q) = NE(q, 0, 0) = (∂U/∂q)ᵀ`, with the robot's gravity vector.
pub fn gravity_terms(robot: &Robot, q: &[f64]) -> Result<Vec<f64>> {
    robot.chain().check_joints("q", q)?;
    Ok(rnea_unchecked(robot, q, None, None, robot.gravity(), None))
}

/// `g(q)` and its exact Jacobian `∂g/∂q` (the Hessian of `U`, symmetric): column `k` is the
/// derivative part of `NE(q + ε e_k, 0, 0)` on dual numbers (forward-mode AD, `n` passes).
pub fn gravity_jacobian(robot: &Robot, q: &[f64]) -> Result<(Vec<f64>, Mat<f64>)> {
    robot.chain().check_joints("q", q)?;
    let n = robot.dof();
    let mut g = vec![0.0; n];
    let mut jac = Mat::zeros(n, n);
    let mut dir = vec![0.0; n];
    for k in 0..n {
        dir[k] = 1.0;
        let tau = rnea_unchecked(robot, &crate::scalar::seed(q, &dir), None, None, robot.gravity(), None);
        dir[k] = 0.0;
        for i in 0..n {
            jac[(i, k)] = tau[i].eps;
            g[i] = tau[i].re;
        }
    }
    Ok((g, jac))
}

/// Centrifugal and Coriolis terms `c(q, q̇) = NE_0(q, q̇, 0)` (quadratic in `q̇`).
pub fn velocity_terms(robot: &Robot, q: &[f64], dq: &[f64]) -> Result<Vec<f64>> {
    robot.chain().check_joints("q", q)?;
    robot.chain().check_joints("q̇", dq)?;
    Ok(rnea_unchecked(robot, q, Some(dq), None, [0.0; 3], None))
}

//! The terms of `M(q) q̈ + c(q, q̇) + g(q) = τ`: the inertia matrix by the composite rigid
//! body algorithm (CRBA), and `c` as a special call of Newton–Euler (`g`: [`super::gravity`]).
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
//! symmetric. Cost `O(n)` for the kinematics and the composites plus
//! `n (n + 1) / 2` scalar products. The passes: `sin θ_i, cos θ_i` of every joint
//! (independent calls, which overlap), one forward pass for `s_i`, the frames and `I_i`,
//! then the backward sweep; the buffers are per-thread and reused
//! (`world::with_scratch`), so that [`inertia_matrix_into`] allocates nothing and
//! [`inertia_matrix`] only its result.
//!
//! On `f64`, a CPU with AVX2 and FMA runs a clone of the same code compiled for them, in
//! which every product-sum `a b + c` of the kernels is one fused operation (one rounding
//! instead of two; `world::MulAdd`), as Pinocchio's `-march=native` build does: the values
//! differ from the plain evaluation (other CPUs, dual numbers) by round-off only.

use super::newton_euler::rnea_unchecked;
use super::robot::{Constants, Robot, RobotConstants};
use super::world::{
    dot6_with, joint_trig, with_scratch, MulAdd, Rounded, SpatialInertia, Sv, WorldFrame,
};
#[cfg(target_arch = "x86_64")]
use super::world::Fused;
use crate::error::{OracleError, Result};
use crate::scalar::Real;
use faer::{Mat, MatMut};
use std::any::TypeId;

/// Joint `i` and link `i` in the base frame: `s_i` and `I_i` (`dynamics/world.rs`).
#[derive(Clone, Copy)]
struct WorldLink<T> {
    s: Sv<T>,
    inertia: SpatialInertia<T>,
}

/// The per-thread buffers of the CRBA ([`with_scratch`]).
struct CrbaScratch<T> {
    trig: Vec<(T, T, T)>,
    links: Vec<WorldLink<T>>,
    /// Row `j` of `M`, columns `0..=j`.
    row: Vec<T>,
}

impl<T> Default for CrbaScratch<T> {
    fn default() -> Self {
        CrbaScratch { trig: Vec::new(), links: Vec::new(), row: Vec::new() }
    }
}

/// Where an `n×n` result is written, one step `j` at a time:
/// `put(j, col, row)` sets `A_ij = col[i]` (`i ≤ j`) and `A_ji = row[i]` (`i < j`).
pub(crate) trait MatrixSink<T> {
    fn put(&mut self, j: usize, col: &[T], row: &[T]);
}

/// A column-major `n×n` slice (for a symmetric matrix, also its row-major storage).
struct Dense<'a, T>(&'a mut [T], usize);

impl<T: Copy> MatrixSink<T> for Dense<'_, T> {
    #[inline(always)]
    fn put(&mut self, j: usize, col: &[T], row: &[T]) {
        let n = self.1;
        // element by element: `copy_from_slice` of a few numbers is a call to `memmove`
        for (x, &v) in self.0[j * n..j * n + col.len()].iter_mut().zip(col) {
            *x = v;
        }
        for (i, &v) in row.iter().enumerate() {
            self.0[i * n + j] = v;
        }
    }
}

impl MatrixSink<f64> for MatMut<'_, f64> {
    #[inline(always)]
    fn put(&mut self, j: usize, col: &[f64], row: &[f64]) {
        match self.as_mut().col_mut(j).try_as_col_major_mut() {
            Some(c) => {
                for (x, &v) in c.as_slice_mut().iter_mut().zip(col) {
                    *x = v;
                }
            }
            None => {
                let mut c = self.as_mut().col_mut(j);
                for (i, &v) in col.iter().enumerate() {
                    c[i] = v;
                }
            }
        }
        let mut r = self.as_mut().row_mut(j);
        for (i, &v) in row.iter().enumerate() {
            r[i] = v;
        }
    }
}

/// `M(q)` by the CRBA (module documentation) into `out`, with `a b + c` evaluated by `M`:
/// each `M_ij`, `i ≤ j`, is computed once and written at `(i, j)` and `(j, i)` (exactly
/// symmetric). `q` must have length `n`.
#[inline(always)]
fn crba_sweep<T: Real, M: MulAdd>(
    k: &Constants,
    q: &[T],
    w: &mut CrbaScratch<T>,
    out: &mut impl MatrixSink<T>,
) {
    let dh = &k.dh;
    let n = dh.len();
    w.trig.clear();
    for (c, &qi) in dh.iter().zip(q) {
        w.trig.push(joint_trig(c, qi));
    }
    // one forward pass: s_i from frame i−1, then frame i and I_i
    w.links.clear();
    let mut frame = WorldFrame::base();
    for ((c, b), &t) in dh.iter().zip(&k.bodies).zip(&w.trig) {
        let s = frame.joint_motion_with::<M>(c.joint);
        frame = frame.next_with::<M>(c, t);
        w.links.push(WorldLink { s, inertia: frame.inertia_with::<M>(b) });
    }
    // backward: I^C_j, f = I^C_j s_j, then M_ij = s_iᵀ f (i ≤ j)
    // entries 0..=j of the row are written before they are read: no clearing per call
    if w.row.len() < n {
        w.row.resize(n, T::from(0.0));
    }
    let mut composite = SpatialInertia::zero();
    for (j, link) in w.links.iter().enumerate().rev() {
        composite.add_assign(&link.inertia);
        let f = composite.apply_with::<M>(&link.s);
        let row = &mut w.row[..=j];
        for (x, other) in row.iter_mut().zip(&w.links) {
            *x = dot6_with::<M, T>(&other.s, &f);
        }
        out.put(j, row, &row[..j]);
    }
}

/// `M(q)` on any [`Real`] scalar into `out`, plain arithmetic ([`Rounded`]).
pub(crate) fn crba_into<T: Real>(robot: &Robot, q: &[T], out: &mut impl MatrixSink<T>) {
    let k = robot.constants();
    with_scratch(|w: &mut CrbaScratch<T>| crba_sweep::<T, Rounded>(k, q, w, out))
}

/// `M(q)` of `f64` into `out`; on a CPU with AVX2 and FMA in a clone compiled for them,
/// where each product-sum `a b + c` of the kernels is one fused operation (one rounding
/// instead of two: the values differ from [`Rounded`] arithmetic by round-off only), as
/// Pinocchio's `-march=native` build does. Other CPUs run the plain code.
fn crba_f64(robot: &Robot, q: &[f64], out: &mut impl MatrixSink<f64>) {
    let k = robot.constants();
    with_scratch(|w: &mut CrbaScratch<f64>| {
        #[cfg(target_arch = "x86_64")]
        if fma_available() {
            // SAFETY: the CPU has the features the clone is compiled for (checked above).
            return unsafe { crba_fused(k, q, w, out) };
        }
        crba_sweep::<f64, Rounded>(k, q, w, out)
    })
}

/// Whether this CPU runs the AVX2 + FMA clone.
#[cfg(target_arch = "x86_64")]
fn fma_available() -> bool {
    std::arch::is_x86_feature_detected!("fma") && std::arch::is_x86_feature_detected!("avx2")
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn crba_fused(k: &Constants, q: &[f64], w: &mut CrbaScratch<f64>, out: &mut impl MatrixSink<f64>) {
    crba_sweep::<f64, Fused>(k, q, w, out)
}

/// `M(q)` on any [`Real`] scalar, row-major `n×n`; `q` must have length `n`. On `f64` this
/// is the evaluation of [`inertia_matrix`] (the same numbers, bit for bit).
pub(crate) fn crba_unchecked<T: Real>(robot: &Robot, q: &[T]) -> Vec<T> {
    let n = robot.dof();
    if TypeId::of::<T>() == TypeId::of::<f64>() {
        // `value` and `T::from` are the identity on `f64`
        let q: Vec<f64> = q.iter().map(|x| x.value()).collect();
        let mut m = vec![0.0; n * n];
        crba_f64(robot, &q, &mut Dense(&mut m, n));
        return m.into_iter().map(T::from).collect();
    }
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
/// robot): kinetic energy `T = ½ q̇ᵀ M(q) q̇`. A new matrix per call; in a loop,
/// [`inertia_matrix_into`] reuses one.
pub fn inertia_matrix(robot: &Robot, q: &[f64]) -> Result<Mat<f64>> {
    robot.chain().check_joints("q", q)?;
    let n = robot.dof();
    let mut m = Mat::zeros(n, n);
    crba_f64(robot, q, &mut m.as_mut());
    Ok(m)
}

/// [`inertia_matrix`] written into `out` (`n×n`, any strides), allocating nothing once the
/// thread's buffers are warm: Pinocchio's `crba(model, data, q)` into `data.M`, with both
/// triangles filled. On an error `out` is left unchanged.
pub fn inertia_matrix_into(robot: &Robot, q: &[f64], mut out: MatMut<'_, f64>) -> Result<()> {
    robot.chain().check_joints("q", q)?;
    let n = robot.dof();
    if (out.nrows(), out.ncols()) != (n, n) {
        return Err(OracleError::Shape {
            what: "the output of inertia_matrix_into".into(),
            expected: format!("{n}×{n}"),
            got: format!("{}×{}", out.nrows(), out.ncols()),
        });
    }
    crba_f64(robot, q, &mut out);
    Ok(())
}

/// Centrifugal and Coriolis terms `c(q, q̇) = NE_0(q, q̇, 0)` (quadratic in `q̇`).
pub fn velocity_terms(robot: &Robot, q: &[f64], dq: &[f64]) -> Result<Vec<f64>> {
    robot.chain().check_joints("q", q)?;
    robot.chain().check_joints("q̇", dq)?;
    Ok(rnea_unchecked(robot, q, Some(dq), None, [0.0; 3], None))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::chain::{Chain, DhLink};
    use crate::dynamics::RigidBody;

    /// On a CPU that runs the FMA clone, its `M` and the plain code's agree to round-off
    /// (each product-sum is rounded once instead of twice), on a 7-link mixed chain.
    #[test]
    fn the_fused_clone_agrees_with_the_plain_code_to_round_off() {
        #[cfg(target_arch = "x86_64")]
        if fma_available() {
            let links = (0..7)
                .map(|i| {
                    let x = i as f64;
                    if i % 3 == 2 {
                        DhLink::prismatic(0.7 - 0.3 * x, 0.2 + 0.05 * x, -0.1, 0.4 * x)
                    } else {
                        DhLink::revolute(1.1 * x - 2.0, 0.3 - 0.04 * x, 0.15 * x, -0.2)
                    }
                })
                .collect();
            let bodies = (0..7)
                .map(|i| {
                    let x = i as f64;
                    RigidBody {
                        mass: 1.0 + x,
                        com: [0.1 * x, -0.05, 0.02 * x],
                        inertia: [[0.3 + 0.01 * x, 0.01, -0.02], [0.01, 0.5, 0.03], [-0.02, 0.03, 0.4]],
                    }
                })
                .collect();
            let robot = Robot::new(Chain::new(links).unwrap(), bodies, [0.0, 0.0, -9.81]).unwrap();
            let q = [0.3, -1.2, 0.25, 2.0, -0.7, 0.1, 1.4];
            let n = 7;
            let (mut plain, mut fused) = (vec![0.0; n * n], vec![0.0; n * n]);
            let mut w = CrbaScratch::default();
            crba_sweep::<f64, Rounded>(robot.constants(), &q, &mut w, &mut Dense(&mut plain, n));
            // SAFETY: `fma_available` holds.
            unsafe { crba_fused(robot.constants(), &q, &mut w, &mut Dense(&mut fused, n)) };
            let scale = plain.iter().fold(0.0f64, |a, x| a.max(x.abs()));
            let gap = plain.iter().zip(&fused).fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
            assert!(gap <= 64.0 * f64::EPSILON * scale, "fused vs plain: {gap:e} (scale {scale})");
            assert!(plain != fused, "the clone ran the plain arithmetic: no product-sum was fused");
        }
    }
}

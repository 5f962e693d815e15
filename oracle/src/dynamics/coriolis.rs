//! The Christoffel-consistent factorization `S(q, q̇)` (`S_ij = Σ_k Γ_ijk q̇_k`) in `O(n²)`,
//! without derivatives: the algorithm of Echeandia & Wensing (2021, "Numerical methods to
//! compute the Coriolis matrix and Christoffel symbols for rigid-body systems"), which is
//! Pinocchio's `computeCoriolisMatrix`, with composite quantities accumulated backwards in
//! the base frame.
//!
//! Spatial vectors in the base frame about the base origin, angular part first
//! (`dynamics/world.rs`): joint motion subspaces `s_i`, link velocities `v_k = Σ_{i ≤ k} s_i q̇_i`,
//! `ṡ_i = v_i × s_i`, link inertias `I_k`. With the body Coriolis matrix
//!
//! ```text
//! B_k = ½ [ (v_k ×*) I_k − I_k (v_k ×) + (I_k v_k) ×̄* ]      ((f ×̄*) m := m ×* f)
//! ```
//!
//! `S = Σ_k J_kᵀ (I_k J̇_k + B_k J_k)` (`J_k` the Jacobian of link `k`: columns `s_i`, `i ≤ k`),
//! evaluated with the composites `I^C_j = Σ_{k ≥ j} I_k`, `B^C_j = Σ_{k ≥ j} B_k`: for `i ≤ j`
//!
//! ```text
//! S_ij = s_iᵀ (I^C_j ṡ_j + B^C_j s_j),     S_ji = ṡ_iᵀ (I^C_j s_j) + s_iᵀ (B^C_jᵀ s_j).
//! ```
//!
//! **Structure of `B_k`** (no 6×6 products). Write `I_k = (m, h, Ī)`, `v_k = (ω; u)` and the
//! momentum `I_k v_k = (K; L) = (Ī ω + h × u; m u + ω × h)`. Expanding the cross-product
//! matrices (`ŵ = ω×`, `â b̂ = b aᵀ − (aᵀb) 𝟙`):
//!
//! ```text
//! B_k = [ ½ (D_k − K̂)   0 ]       D_k = ŵ Ī − Ī ŵ − (u hᵀ + h uᵀ) + 2 (uᵀh) 𝟙   (symmetric)
//!       [   −L̂          0 ]
//! ```
//!
//! so `B^C_j` is given by the sums `D^C_j = Σ D_k` (6 numbers) and `(K^C; L^C) = Σ I_k v_k` (the
//! momentum of links `j..n`), and for `s = (a; b)`:
//!
//! ```text
//! B^C s  = ( ½ (D^C a − K^C × a);  a × L^C )
//! B^Cᵀ s = ( ½ (D^C a + K^C × a) + L^C × b;  0 )
//! ```
//!
//! Per column `j`: `G_j = I^C_j ṡ_j + B^C_j s_j`, `F_j = I^C_j s_j`, `H_j = B^C_jᵀ s_j`, then
//! `S_ij = s_iᵀ G_j` and `S_ji = ṡ_iᵀ F_j + s_iᵀ H_j` for `i ≤ j`: 15 multiplications per pair,
//! no workspace allocated per call (`world::with_scratch`).
//!
//! The result is checked against `Σ_k Γ_ijk q̇_k` from the exact (AD) Christoffel symbols
//! and against a dense 6×6 evaluation of the formula above (`tests/reference_dynamics.rs`).

use super::inertia_matrix::MatrixSink;
use super::robot::{Robot, RobotConstants};
use super::world::{
    dot6, halves, join, joint_trig, motion_cross, with_scratch, SpatialInertia, Sv, Sym3,
    WorldFrame,
};
use crate::scalar::Real;
use crate::vec3::Vec3;

/// What the backward pass needs of joint and link `k`.
#[derive(Clone, Copy)]
struct CoriolisLink<T> {
    /// `s_k`.
    s: Sv<T>,
    /// `ṡ_k = v_k × s_k`.
    s_dot: Sv<T>,
    /// `I_k`.
    inertia: SpatialInertia<T>,
    /// `D_k` (module documentation).
    d: Sym3<T>,
    /// `I_k v_k = (K; L)`.
    momentum: Sv<T>,
}

/// The per-thread buffers of the Coriolis matrix ([`with_scratch`]).
struct CoriolisScratch<T> {
    trig: Vec<(T, T, T)>,
    frames: Vec<WorldFrame<T>>,
    links: Vec<CoriolisLink<T>>,
    /// Column `j` (rows `0..=j`) and row `j` (columns `0..j`) of `S`.
    col: Vec<T>,
    row: Vec<T>,
}

impl<T> Default for CoriolisScratch<T> {
    fn default() -> Self {
        CoriolisScratch {
            trig: Vec::new(),
            frames: Vec::new(),
            links: Vec::new(),
            col: Vec::new(),
            row: Vec::new(),
        }
    }
}

/// `D = ŵ Ī − Ī ŵ − (u hᵀ + h uᵀ) + 2 (uᵀh) 𝟙` for `v = (ω; u)`. `ŵ Ī − Ī ŵ = P + Pᵀ` with
/// `P = ŵ Ī`, whose column `c` is `ω × Ī_c`.
#[inline(always)]
fn coriolis_d<T: Real>(inertia: &SpatialInertia<T>, w: Vec3<T>, u: Vec3<T>) -> Sym3<T> {
    let [xx, xy, xz, yy, yz, zz] = inertia.inertia.0;
    let p0 = w.cross(Vec3([xx, xy, xz]));
    let p1 = w.cross(Vec3([xy, yy, yz]));
    let p2 = w.cross(Vec3([xz, yz, zz]));
    let h = inertia.h;
    let uh = u.dot(h);
    let two = T::from(2.0);
    Sym3([
        (p0[0] - u[0] * h[0] + uh) * two,
        p1[0] + p0[1] - u[0] * h[1] - h[0] * u[1],
        p2[0] + p0[2] - u[0] * h[2] - h[0] * u[2],
        (p1[1] - u[1] * h[1] + uh) * two,
        p2[1] + p1[2] - u[1] * h[2] - h[1] * u[2],
        (p2[2] - u[2] * h[2] + uh) * two,
    ])
}

/// `S(q, q̇)` (module documentation) into `out`; `q`, `q̇` of length `n` (unchecked).
pub(crate) fn coriolis_into<T: Real>(
    robot: &Robot,
    q: &[T],
    dq: &[T],
    out: &mut impl MatrixSink<T>,
) {
    let k = robot.constants();
    with_scratch(|w: &mut CoriolisScratch<T>| {
        let n = robot.dof();
        let zero = T::from(0.0);
        let dh = &k.dh;
        w.trig.clear();
        w.trig.extend(dh.iter().zip(q).map(|(c, &qi)| joint_trig(c, qi)));
        w.frames.clear();
        let mut frame = WorldFrame::base();
        w.frames.push(frame);
        for (c, &t) in dh.iter().zip(&w.trig) {
            frame = frame.next(c, t);
            w.frames.push(frame);
        }
        w.links.clear();
        let mut v: Sv<T> = [zero; 6];
        for (((c, b), pair), &dqi) in
            dh.iter().zip(&k.bodies).zip(w.frames.windows(2)).zip(dq)
        {
            let s = pair[0].joint_motion(c.joint);
            for (vk, sk) in v.iter_mut().zip(s) {
                *vk += sk * dqi;
            }
            let inertia = pair[1].inertia(b);
            let (w_, u) = halves(&v);
            w.links.push(CoriolisLink {
                s,
                s_dot: motion_cross(&v, &s),
                inertia,
                d: coriolis_d(&inertia, w_, u),
                momentum: inertia.apply(&v),
            });
        }
        for buffer in [&mut w.col, &mut w.row] {
            buffer.clear();
            buffer.resize(n, zero);
        }
        let half = T::from(0.5);
        let mut inertia_c = SpatialInertia::zero();
        let mut d_c = Sym3::zero();
        let mut momentum_c: Sv<T> = [zero; 6];
        for (j, link) in w.links.iter().enumerate().rev() {
            inertia_c.add_assign(&link.inertia);
            d_c.add_assign(&link.d);
            for (x, y) in momentum_c.iter_mut().zip(link.momentum) {
                *x += y;
            }
            let (k_c, l_c) = halves(&momentum_c);
            let (a, b) = halves(&link.s);
            let da = d_c.mul_vec(a);
            let ka = k_c.cross(a);
            // G = I^C ṡ + B^C s,  F = I^C s,  H = (B^C)ᵀ s (angular part; the linear part is 0)
            let ids = inertia_c.apply(&link.s_dot);
            let bs = join((da - ka).scale(half), a.cross(l_c));
            let g: Sv<T> = std::array::from_fn(|k| ids[k] + bs[k]);
            let f = inertia_c.apply(&link.s);
            let h = (da + ka).scale(half) + l_c.cross(b);
            // column j: S_ij = s_iᵀ G (i ≤ j); row j: S_ji = ṡ_iᵀ F + a_iᵀ H (i < j)
            let (col, row) = (&mut w.col[..=j], &mut w.row[..j]);
            for (x, other) in col.iter_mut().zip(&w.links) {
                *x = dot6(&other.s, &g);
            }
            for (x, other) in row.iter_mut().zip(&w.links) {
                let (ai, _) = halves(&other.s);
                *x = dot6(&other.s_dot, &f) + ai.dot(h);
            }
            out.put(j, col, row);
        }
    })
}

//! The Christoffel-consistent factorization `S(q, q̇)` (`S_ij = Σ_k Γ_ijk q̇_k`) in `O(n²)`,
//! without derivatives, by the algorithm of Echeandia & Wensing (2021, "Numerical methods
//! to compute the Coriolis matrix and Christoffel symbols for rigid-body systems").
//!
//! Spatial vectors in the base frame about the base origin, angular part first: motion
//! `m = (ω; v_O)`, force `f = (n_O; f)`; link inertia `I_k = [[Ī_O, ĥ], [ĥᵀ, m 𝟙]]`
//! (`ĥ = h×`, `h = m p_c`). Joint `i` has motion subspace `s_i = (z; p × z)` (revolute
//! about `z = z_{i−1}` through `p = O_{i−1}`) or `(0; z)` (prismatic), fixed in link
//! `i−1`, hence `ṡ_i = v_i × s_i`. With the body Coriolis matrix
//!
//! ```text
//! B_k = ½ [ (v_k ×*) I_k − I_k (v_k ×) + (I_k v_k) ×̄* ]      ((f ×̄*) m := m ×* f)
//! ```
//!
//! `S = Σ_k J_kᵀ (I_k J̇_k + B_k J_k)`, evaluated with composite `I^C_j = Σ_{k ≥ j} I_k`,
//! `B^C_j = Σ_{k ≥ j} B_k`: for `i ≤ j`
//!
//! ```text
//! S_ij = s_iᵀ (I^C_j ṡ_j + B^C_j s_j),     S_ji = ṡ_iᵀ I^C_j s_j + s_iᵀ (B^C_j)ᵀ s_j.
//! ```
//!
//! The result is checked against `Σ_k Γ_ijk q̇_k` from the exact (AD) Christoffel symbols.

use super::inertia_matrix::{rotate, shift};
use super::robot::Robot;
use crate::chain::Joint;
use crate::kinematics::frames;
use crate::vec3::Vec3;

type Sv = [f64; 6];
type Sm = [[f64; 6]; 6];

fn skew(v: Vec3<f64>) -> [[f64; 3]; 3] {
    let [x, y, z] = v.0;
    [[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]]
}

/// Writes the 3×3 block `b` at block position (`r`, `c`) of `m`, scaled by `s`.
fn put(m: &mut Sm, r: usize, c: usize, b: &[[f64; 3]; 3], s: f64) {
    for i in 0..3 {
        for j in 0..3 {
            m[3 * r + i][3 * c + j] = s * b[i][j];
        }
    }
}

/// `crm(v)`: `v × m = crm(v) m` for motion vectors.
fn crm(v: &Sv) -> Sm {
    let (w, u) = (
        skew(Vec3([v[0], v[1], v[2]])),
        skew(Vec3([v[3], v[4], v[5]])),
    );
    let mut m = [[0.0; 6]; 6];
    put(&mut m, 0, 0, &w, 1.0);
    put(&mut m, 1, 0, &u, 1.0);
    put(&mut m, 1, 1, &w, 1.0);
    m
}

/// `crf(v) = −crm(v)ᵀ`: `v ×* f = crf(v) f`.
fn crf(v: &Sv) -> Sm {
    let (w, u) = (
        skew(Vec3([v[0], v[1], v[2]])),
        skew(Vec3([v[3], v[4], v[5]])),
    );
    let mut m = [[0.0; 6]; 6];
    put(&mut m, 0, 0, &w, 1.0);
    put(&mut m, 0, 1, &u, 1.0);
    put(&mut m, 1, 1, &w, 1.0);
    m
}

/// `(f ×̄*)`: the matrix of `m ↦ m ×* f` (skew-symmetric).
fn bar(f: &Sv) -> Sm {
    let (n, fl) = (
        skew(Vec3([f[0], f[1], f[2]])),
        skew(Vec3([f[3], f[4], f[5]])),
    );
    let mut m = [[0.0; 6]; 6];
    put(&mut m, 0, 0, &n, -1.0);
    put(&mut m, 0, 1, &fl, -1.0);
    put(&mut m, 1, 0, &fl, -1.0);
    m
}

fn mul(a: &Sm, b: &Sm) -> Sm {
    let mut c = [[0.0; 6]; 6];
    for i in 0..6 {
        for k in 0..6 {
            let aik = a[i][k];
            for j in 0..6 {
                c[i][j] += aik * b[k][j];
            }
        }
    }
    c
}

fn apply(a: &Sm, v: &Sv) -> Sv {
    let mut out = [0.0; 6];
    for (o, row) in out.iter_mut().zip(a) {
        *o = row.iter().zip(v).map(|(x, y)| x * y).sum();
    }
    out
}

fn apply_transpose(a: &Sm, v: &Sv) -> Sv {
    let mut out = [0.0; 6];
    for (row, &vi) in a.iter().zip(v) {
        for (o, x) in out.iter_mut().zip(row) {
            *o += x * vi;
        }
    }
    out
}

fn dot(a: &Sv, b: &Sv) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn add_assign(a: &mut Sm, b: &Sm) {
    for (ra, rb) in a.iter_mut().zip(b) {
        for (x, y) in ra.iter_mut().zip(rb) {
            *x += y;
        }
    }
}

/// `S(q, q̇)` row-major `n×n`; `q`, `q̇` of length `n` (unchecked).
pub(crate) fn coriolis_unchecked(robot: &Robot, q: &[f64], dq: &[f64]) -> Vec<f64> {
    let n = robot.dof();
    let poses = frames(robot.chain(), q);
    let mut s_cols: Vec<Sv> = Vec::with_capacity(n);
    let mut s_dots: Vec<Sv> = Vec::with_capacity(n);
    let mut inertia_c: Vec<Sm> = Vec::with_capacity(n);
    let mut coriolis_c: Vec<Sm> = Vec::with_capacity(n);
    let mut v: Sv = [0.0; 6];
    for (i, p) in robot.inertial_parameters().iter().enumerate() {
        let (z, o) = (poses[i].z(), poses[i].pos);
        let s: Sv = match robot.dh()[i].joint {
            Joint::Revolute => {
                let pz = o.cross(z);
                [z[0], z[1], z[2], pz[0], pz[1], pz[2]]
            }
            Joint::Prismatic => [0.0, 0.0, 0.0, z[0], z[1], z[2]],
        };
        for k in 0..6 {
            v[k] += s[k] * dq[i];
        }
        let world = shift(
            poses[i + 1].pos,
            &rotate(&poses[i + 1].rot, &p.lift::<f64>()),
        );
        let mut inertia = [[0.0; 6]; 6];
        put(&mut inertia, 0, 0, &world.inertia_origin.0, 1.0);
        let h = skew(world.first_moment);
        put(&mut inertia, 0, 1, &h, 1.0);
        put(&mut inertia, 1, 0, &h, -1.0);
        for (k, row) in inertia.iter_mut().enumerate().skip(3) {
            row[k] = world.mass;
        }
        let mut b = mul(&crf(&v), &inertia);
        let i_crm = mul(&inertia, &crm(&v));
        let bar_iv = bar(&apply(&inertia, &v));
        for r in 0..6 {
            for c in 0..6 {
                b[r][c] = 0.5 * (b[r][c] - i_crm[r][c] + bar_iv[r][c]);
            }
        }
        s_dots.push(apply(&crm(&v), &s));
        s_cols.push(s);
        inertia_c.push(inertia);
        coriolis_c.push(b);
    }
    for j in (1..n).rev() {
        let (lower, upper) = inertia_c.split_at_mut(j);
        add_assign(&mut lower[j - 1], &upper[0]);
        let (lower, upper) = coriolis_c.split_at_mut(j);
        add_assign(&mut lower[j - 1], &upper[0]);
    }
    let mut out = vec![0.0; n * n];
    for j in 0..n {
        let (ic, bc, sj) = (&inertia_c[j], &coriolis_c[j], &s_cols[j]);
        let mut f1 = apply(ic, &s_dots[j]);
        let bs = apply(bc, sj);
        for k in 0..6 {
            f1[k] += bs[k];
        }
        let f2 = apply(ic, sj);
        let f3 = apply_transpose(bc, sj);
        out[j * n + j] = dot(sj, &f1);
        for i in 0..j {
            out[i * n + j] = dot(&s_cols[i], &f1);
            out[j * n + i] = dot(&s_dots[i], &f2) + dot(&s_cols[i], &f3);
        }
    }
    out
}

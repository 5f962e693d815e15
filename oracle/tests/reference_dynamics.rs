//! The base-frame CRBA and Coriolis matrix of the oracle against independent evaluations:
//!
//! - `reference_crba`: the previous implementation of the oracle, composite inertias
//!   `(m, h, I_O)` carried backwards in each link's own frame (rotate + shift) and the unit
//!   wrench of each joint carried down the chain as in Newton–Euler;
//! - `reference_coriolis`: the previous implementation of `S`, the formula of
//!   Echeandia & Wensing with dense 6×6 matrices (`B_k` built from `crm`, `crf`, `×̄*`);
//! - the contraction `Σ_k Γ_ijk q̇_k` of the exact (AD) Christoffel symbols;
//!
//! on random robots with revolute and prismatic joints, up to 30 links.
#![allow(clippy::needless_range_loop)]

mod common;

use common::*;
use oracle::dynamics::{
    christoffel_symbols, coriolis_matrix, crba, gravity_jacobian, gravity_terms, inertia_matrix,
    inertia_matrix_into, rnea, Gravity, InertialParameters, Robot,
};
use oracle::faer::Mat;
use oracle::chain::Joint;
use oracle::kinematics::{dh_transform, frames};
use oracle::vec3::{Mat3, Vec3};

/// `(m, h, I_O)`.
type Params = (f64, Vec3<f64>, Mat3<f64>);

fn params(p: &InertialParameters) -> Params {
    (p.mass, Vec3(p.first_moment), Mat3(p.inertia_origin))
}

/// `(m, R h, R I Rᵀ)`.
fn rotate(rot: &Mat3<f64>, c: &Params) -> Params {
    (c.0, *rot * c.1, rot.similarity(&c.2))
}

/// The reference point moved from `O` to `O − p`:
/// `(m, h + m p, I + (2 pᵀh + m pᵀp) 𝟙 − h pᵀ − p hᵀ − m p pᵀ)`.
fn shift(p: Vec3<f64>, c: &Params) -> Params {
    let (m, h) = (c.0, c.1);
    let diag = 2.0 * p.dot(h) + m * p.norm_squared();
    let mut inertia = c.2 .0;
    for j in 0..3 {
        for k in 0..3 {
            inertia[j][k] += -(h[j] * p[k] + p[j] * h[k] + m * p[j] * p[k]) + if j == k { diag } else { 0.0 };
        }
    }
    (m, h + p.scale(m), Mat3(inertia))
}

fn effort(joint: Joint, z: Vec3<f64>, f: Vec3<f64>, n: Vec3<f64>) -> f64 {
    match joint {
        Joint::Revolute => z.dot(n),
        Joint::Prismatic => z.dot(f),
    }
}

/// The previous CRBA of the oracle, in the link frames (row-major `n×n`).
fn reference_crba(robot: &Robot, q: &[f64]) -> Vec<f64> {
    let links = robot.chain().links();
    let n = links.len();
    // (ⁱ⁻¹R_i, ⁱ(O_i − O_{i−1}), ⁱz_{i−1})
    let local: Vec<(Mat3<f64>, Vec3<f64>, Vec3<f64>)> = links
        .iter()
        .zip(q)
        .map(|(l, &qi)| {
            let a = dh_transform(l, qi);
            (a.rot, a.rot.tr_mul(a.pos), a.rot.tr_mul(Vec3([0.0, 0.0, 1.0])))
        })
        .collect();
    let mut m = vec![0.0; n * n];
    let mut composite: Option<Params> = None;
    for i in (0..n).rev() {
        let own = params(&robot.inertial_parameters()[i]);
        let about_origin = match &composite {
            None => own,
            Some(child) => {
                let r = rotate(&local[i + 1].0, child);
                (own.0 + r.0, own.1 + r.1, own.2 + r.2)
            }
        };
        let c = shift(local[i].1, &about_origin);
        let z = local[i].2;
        let (mut f, mut nm) = match links[i].joint {
            Joint::Revolute => (z.cross(c.1), c.2 * z),
            Joint::Prismatic => (z.scale(c.0), c.1.cross(z)),
        };
        m[i * n + i] = effort(links[i].joint, z, f, nm);
        for j in (0..i).rev() {
            f = local[j + 1].0 * f;
            nm = local[j + 1].0 * nm + local[j].1.cross(f);
            let v = effort(links[j].joint, local[j].2, f, nm);
            m[j * n + i] = v;
            m[i * n + j] = v;
        }
        composite = Some(c);
    }
    m
}

type Sv = [f64; 6];
type Sm = [[f64; 6]; 6];

fn skew(v: Vec3<f64>) -> [[f64; 3]; 3] {
    let [x, y, z] = v.0;
    [[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]]
}

fn put(m: &mut Sm, r: usize, c: usize, b: &[[f64; 3]; 3], s: f64) {
    for i in 0..3 {
        for j in 0..3 {
            m[3 * r + i][3 * c + j] = s * b[i][j];
        }
    }
}

/// `v × m = crm(v) m` (motion vectors).
fn crm(v: &Sv) -> Sm {
    let (w, u) = (skew(Vec3([v[0], v[1], v[2]])), skew(Vec3([v[3], v[4], v[5]])));
    let mut m = [[0.0; 6]; 6];
    put(&mut m, 0, 0, &w, 1.0);
    put(&mut m, 1, 0, &u, 1.0);
    put(&mut m, 1, 1, &w, 1.0);
    m
}

/// `v ×* f = crf(v) f = −crm(v)ᵀ f`.
fn crf(v: &Sv) -> Sm {
    let (w, u) = (skew(Vec3([v[0], v[1], v[2]])), skew(Vec3([v[3], v[4], v[5]])));
    let mut m = [[0.0; 6]; 6];
    put(&mut m, 0, 0, &w, 1.0);
    put(&mut m, 0, 1, &u, 1.0);
    put(&mut m, 1, 1, &w, 1.0);
    m
}

/// `(f ×̄*)`: the matrix of `m ↦ m ×* f`.
fn bar(f: &Sv) -> Sm {
    let (n, fl) = (skew(Vec3([f[0], f[1], f[2]])), skew(Vec3([f[3], f[4], f[5]])));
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
            for j in 0..6 {
                c[i][j] += a[i][k] * b[k][j];
            }
        }
    }
    c
}

fn apply(a: &Sm, v: &Sv) -> Sv {
    std::array::from_fn(|i| (0..6).map(|k| a[i][k] * v[k]).sum())
}

fn apply_transpose(a: &Sm, v: &Sv) -> Sv {
    std::array::from_fn(|j| (0..6).map(|k| a[k][j] * v[k]).sum())
}

fn dot(a: &Sv, b: &Sv) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// The previous `S(q, q̇)` of the oracle: dense 6×6 spatial algebra (row-major `n×n`).
fn reference_coriolis(robot: &Robot, q: &[f64], dq: &[f64]) -> Vec<f64> {
    let n = robot.dof();
    let poses = frames(robot.chain(), q);
    let (mut s_cols, mut s_dots, mut inertia_c, mut coriolis_c) =
        (Vec::<Sv>::new(), Vec::<Sv>::new(), Vec::<Sm>::new(), Vec::<Sm>::new());
    let mut v: Sv = [0.0; 6];
    for (i, p) in robot.inertial_parameters().iter().enumerate() {
        let (z, o) = (poses[i].z(), poses[i].pos);
        let s: Sv = match robot.chain().links()[i].joint {
            Joint::Revolute => {
                let pz = o.cross(z);
                [z[0], z[1], z[2], pz[0], pz[1], pz[2]]
            }
            Joint::Prismatic => [0.0, 0.0, 0.0, z[0], z[1], z[2]],
        };
        for k in 0..6 {
            v[k] += s[k] * dq[i];
        }
        let world = shift(poses[i + 1].pos, &rotate(&poses[i + 1].rot, &params(p)));
        let mut inertia = [[0.0; 6]; 6];
        put(&mut inertia, 0, 0, &world.2 .0, 1.0);
        let h = skew(world.1);
        put(&mut inertia, 0, 1, &h, 1.0);
        put(&mut inertia, 1, 0, &h, -1.0);
        for k in 3..6 {
            inertia[k][k] = world.0;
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
        for r in 0..6 {
            for c in 0..6 {
                inertia_c[j - 1][r][c] += inertia_c[j][r][c];
                coriolis_c[j - 1][r][c] += coriolis_c[j][r][c];
            }
        }
    }
    let mut out = vec![0.0; n * n];
    for j in 0..n {
        let (ic, bc, sj) = (&inertia_c[j], &coriolis_c[j], &s_cols[j]);
        let (ids, bs) = (apply(ic, &s_dots[j]), apply(bc, sj));
        let g: Sv = std::array::from_fn(|k| ids[k] + bs[k]);
        let (f, h) = (apply(ic, sj), apply_transpose(bc, sj));
        out[j * n + j] = dot(sj, &g);
        for i in 0..j {
            out[i * n + j] = dot(&s_cols[i], &g);
            out[j * n + i] = dot(&s_dots[i], &f) + dot(&s_cols[i], &h);
        }
    }
    out
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |a, x| a.max(x.abs()))
}

fn rows(m: &Mat<f64>) -> Vec<f64> {
    let n = m.nrows();
    (0..n * n).map(|k| m[(k / n, k % n)]).collect()
}

/// A robot with a few configurations `q` and velocities `q̇`.
type Case = (Robot, Vec<Vec<f64>>, Vec<Vec<f64>>);

/// Random robots of 1..=30 links (mixed R/P, then two all-revolute), a few states each.
fn cases() -> Vec<Case> {
    let mut rng = Rng(77);
    [1, 2, 3, 4, 6, 7, 9, 12, 20, 30, 6, 30]
        .iter()
        .enumerate()
        .map(|(k, &n)| {
            let robot = random_robot(&mut rng, n, k < 10);
            let states: Vec<_> = (0..3).map(|_| random_state(&mut rng, n)).collect();
            let qs = states.iter().map(|s| s.0.clone()).collect();
            let dqs = states.iter().map(|s| s.1.clone()).collect();
            (robot, qs, dqs)
        })
        .collect()
}

#[test]
fn base_frame_crba_equals_the_link_frame_crba() {
    oracle::init();
    for (robot, qs, _) in cases() {
        for q in &qs {
            let reference = reference_crba(&robot, q);
            let tol = 1e-12 * (1.0 + max_abs(&reference));
            let m = inertia_matrix(&robot, q).unwrap();
            let generic = crba(&robot, q).unwrap();
            assert_eq!(rows(&m), generic, "inertia_matrix and crba::<f64> agree bit for bit");
            let err = max_abs_diff(&generic, &reference);
            assert!(err < tol, "n = {}: |M − M_ref| = {err:e}", robot.dof());
        }
    }
}

/// `g(q)` by composite first moments is Newton–Euler's `NE(q, 0, 0)`, on mixed
/// revolute/prismatic robots up to 30 links and under a tilted gravity; its AD Jacobian
/// matches central differences of it.
#[test]
fn composite_gravity_equals_newton_euler_at_rest() {
    oracle::init();
    for (robot, qs, _) in cases() {
        let n = robot.dof();
        let tilted = Robot::new(robot.chain().clone(), robot.bodies().to_vec(), [1.3, -2.1, -9.4]).unwrap();
        for robot in [&robot, &tilted] {
            for q in &qs {
                let zero = vec![0.0; n];
                let reference = rnea(robot, q, &zero, &zero, Gravity::On, None).unwrap();
                let g = gravity_terms(robot, q).unwrap();
                let err = max_abs_diff(&g, &reference);
                assert!(err < 1e-12 * (1.0 + max_abs(&reference)), "n = {n}: |g − NE(q,0,0)| = {err:e}");
            }
            let q = &qs[0];
            let (g, jac) = gravity_jacobian(robot, q).unwrap();
            assert_eq!(g, gravity_terms(robot, q).unwrap());
            let h = 1e-6;
            for k in 0..n {
                let (mut plus, mut minus) = (q.clone(), q.clone());
                plus[k] += h;
                minus[k] -= h;
                let (gp, gm) = (gravity_terms(robot, &plus).unwrap(), gravity_terms(robot, &minus).unwrap());
                for i in 0..n {
                    let fd = (gp[i] - gm[i]) / (2.0 * h);
                    assert!((jac[(i, k)] - fd).abs() < 1e-5 * (1.0 + fd.abs()), "n = {n}: ∂g_{i}/∂q_{k}");
                }
            }
        }
    }
}

/// `inertia_matrix_into` writes exactly `inertia_matrix` into any `n×n` view (contiguous
/// or strided), and refuses a view of another shape without touching it.
#[test]
fn inertia_matrix_into_writes_the_inertia_matrix_into_any_view() {
    oracle::init();
    for (robot, qs, _) in cases() {
        let n = robot.dof();
        let expected = rows(&inertia_matrix(&robot, &qs[0]).unwrap());
        let mut contiguous = Mat::<f64>::from_fn(n, n, |_, _| f64::NAN);
        inertia_matrix_into(&robot, &qs[0], contiguous.as_mut()).unwrap();
        assert_eq!(rows(&contiguous), expected, "n = {n}: contiguous");
        // the transpose of a column-major matrix is a view with row stride ≠ 1
        let mut storage = Mat::<f64>::from_fn(n, n, |_, _| f64::NAN);
        inertia_matrix_into(&robot, &qs[0], storage.as_mut().transpose_mut()).unwrap();
        assert_eq!(rows(&storage), expected, "n = {n}: strided (M is symmetric)");
        let mut wrong = Mat::<f64>::from_fn(n, n + 1, |_, _| 7.0);
        let err = inertia_matrix_into(&robot, &qs[0], wrong.as_mut()).unwrap_err().to_string();
        assert!(err.contains(&format!("{n}×{n}")), "n = {n}: {err}");
        assert!((0..n).all(|i| (0..=n).all(|j| wrong[(i, j)] == 7.0)), "left unchanged");
    }
}

#[test]
fn structured_coriolis_matrix_equals_the_dense_6x6_evaluation() {
    oracle::init();
    for (robot, qs, dqs) in cases() {
        for (q, dq) in qs.iter().zip(&dqs) {
            let reference = reference_coriolis(&robot, q, dq);
            let tol = 1e-12 * (1.0 + max_abs(&reference));
            let s = rows(&coriolis_matrix(&robot, q, dq).unwrap());
            let err = max_abs_diff(&s, &reference);
            assert!(err < tol, "n = {}: |S − S_ref| = {err:e}", robot.dof());
        }
    }
}

#[test]
fn coriolis_matrix_is_the_contraction_of_the_exact_christoffel_symbols_up_to_30_links() {
    oracle::init();
    for (robot, qs, dqs) in cases() {
        let (q, dq) = (&qs[0], &dqs[0]);
        let s = rows(&coriolis_matrix(&robot, q, dq).unwrap());
        let from_gamma = rows(&christoffel_symbols(&robot, q).unwrap().contract(dq).unwrap());
        let err = max_abs_diff(&s, &from_gamma);
        assert!(err < 1e-11 * (1.0 + max_abs(&from_gamma)), "n = {}: {err:e}", robot.dof());
    }
}

//! A second, independent implementation of the whole contract, written without the
//! oracle's kinematics, dynamics or redundancy code (only the `Chain`/`Robot` data types
//! and faer's symmetric eigensolver are shared). It takes other valid routes on purpose,
//! so that the harness can show it never rejects a correct submission for being
//! different:
//!
//! - **pseudoinverse**: numerical rank from the symmetric eigen-decomposition of the
//!   Jordan–Wielandt matrix `[[0, A], [Aᵀ, 0]]` (eigenvalues `±σ_i` to `eps·σ_max`
//!   absolute accuracy, so no squared condition number); with full rank and `κ ≤ 1e3`
//!   the normal equations `Aᵀ(AAᵀ)⁻¹` / `(AᵀA)⁻¹Aᵀ` (own Cholesky), otherwise
//!   `Σ v_i u_iᵀ/σ_i` over the retained eigenpairs. Rank policy: `σ ≤ 1e-9·s` is zero,
//!   retained `σ ≥ 1e-7·s`, an error in between; `s = max(σ_max, reference)` with the
//!   reference the largest entry of `J₁`, `J₂` in Task Priority;
//! - **PG** in the exam's form `α∇H + J#(v − αJ∇H)`; **TP** in the exam's two-task form;
//! - **clearance**: own DH forward kinematics on `f64` arrays, closest point of each
//!   skeleton piece, `∇H = J_mᵀ(P_m − C)/‖P_m − C‖` with an own point Jacobian;
//! - **dynamics**: `M = Σ m J_vᵀJ_v + J_ωᵀ R I_c Rᵀ J_ω` from COM Jacobians, `g = −Σ m J_vᵀ g₀`,
//!   `c` and `S` from Christoffel symbols with `∂M/∂q_k` by Richardson-extrapolated
//!   central differences (4th order, `h = 1e-3`), `τ = M q̈ + S q̇ + g + Jᵀ F_e`;
//! - **Exercise 2**: the closed forms in the parametrization
//!   `a' = (a₁ + a₂, a₂, a₃, a₄g₀, a₅g₀, a₆g₀)` (`M₁₁ = a'₁ − a'₂ sin²q₂`), equilibria with
//!   `atan2`, sorted by `q₂` then `q₁` descending;
//! - **Exercise 4**: bang-bang and `g/2` from the own `g`.

use crate::contract::{Answer, ClearanceAnswer, Dynamics, EnergyDecrease, Ex2Model, Ex2Parameters, Redundancy, Unavailable};
use faer::{Col, Mat, MatRef, Side};
use oracle::chain::{Chain, Joint};
use oracle::clearance::Obstacle;
use oracle::dynamics::Robot;
use std::f64::consts::PI;

/// The independent submission.
#[derive(Clone, Copy, Debug, Default)]
pub struct Independent;

fn fail<T>(why: impl Into<String>) -> Answer<T> {
    Err(Unavailable::Failed(why.into()))
}

fn check_len(what: &str, expected: usize, x: &[f64]) -> Answer<()> {
    if x.len() != expected {
        return fail(format!("{what} has {} entries, expected {expected}", x.len()));
    }
    if let Some(v) = x.iter().find(|v| !v.is_finite()) {
        return fail(format!("{what} has a non-finite entry {v}"));
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------
// 3-vectors and 3×3 matrices on plain arrays.

type V3 = [f64; 3];
type R3 = [[f64; 3]; 3];

fn add(a: V3, b: V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn scale(a: V3, k: f64) -> V3 {
    [a[0] * k, a[1] * k, a[2] * k]
}
fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn cross(a: V3, b: V3) -> V3 {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}
fn norm(a: V3) -> f64 {
    dot(a, a).sqrt()
}
fn mat_vec(r: &R3, v: V3) -> V3 {
    [dot(r[0], v), dot(r[1], v), dot(r[2], v)]
}
fn mat_mul(a: &R3, b: &R3) -> R3 {
    let mut c = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            c[i][j] = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    c
}
fn transpose(a: &R3) -> R3 {
    let mut t = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            t[i][j] = a[j][i];
        }
    }
    t
}

// ---------------------------------------------------------------------------------------
// Forward kinematics and Jacobians.

/// Frames `0..=n` in the base frame: rotation (columns are the axes) and origin.
struct Frames {
    rot: Vec<R3>,
    pos: Vec<V3>,
}

impl Frames {
    fn z(&self, j: usize) -> V3 {
        let r = &self.rot[j];
        [r[0][2], r[1][2], r[2][2]]
    }
}

/// `A_i = Rot_z(θ) Trans_z(d) Trans_x(a) Rot_x(α)` composed from the base.
fn frames(chain: &Chain, q: &[f64]) -> Answer<Frames> {
    check_len("q", chain.dof(), q)?;
    let mut rot = vec![[[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]];
    let mut pos = vec![[0.0; 3]];
    for (link, &qi) in chain.links().iter().zip(q) {
        let (theta, d) = match link.joint {
            Joint::Revolute => (qi + link.theta, link.d),
            Joint::Prismatic => (link.theta, qi + link.d),
        };
        let (st, ct) = theta.sin_cos();
        let (sa, ca) = link.alpha.sin_cos();
        let local_rot = [[ct, -st * ca, st * sa], [st, ct * ca, -ct * sa], [0.0, sa, ca]];
        let local_pos = [link.a * ct, link.a * st, d];
        let prev_r = *rot.last().expect("base frame");
        let prev_p = *pos.last().expect("base frame");
        pos.push(add(prev_p, mat_vec(&prev_r, local_pos)));
        rot.push(mat_mul(&prev_r, &local_rot));
    }
    Ok(Frames { rot, pos })
}

/// Linear Jacobian columns of the point `p` (base frame) rigidly attached to link `k`
/// (0 = base): joints after `k` do not move it.
fn linear_columns(chain: &Chain, f: &Frames, k: usize, p: V3) -> Vec<V3> {
    chain
        .links()
        .iter()
        .enumerate()
        .map(|(j, l)| {
            if j >= k {
                [0.0; 3]
            } else {
                match l.joint {
                    Joint::Revolute => cross(f.z(j), sub(p, f.pos[j])),
                    Joint::Prismatic => f.z(j),
                }
            }
        })
        .collect()
}

/// Angular Jacobian columns of link `k`.
fn angular_columns(chain: &Chain, f: &Frames, k: usize) -> Vec<V3> {
    chain
        .links()
        .iter()
        .enumerate()
        .map(|(j, l)| if j < k && l.joint == Joint::Revolute { f.z(j) } else { [0.0; 3] })
        .collect()
}

/// The 6×n geometric Jacobian of frame `n`.
fn frame_jacobian(chain: &Chain, q: &[f64]) -> Answer<Vec<[f64; 6]>> {
    let f = frames(chain, q)?;
    let n = chain.dof();
    let lin = linear_columns(chain, &f, n, f.pos[n]);
    let ang = angular_columns(chain, &f, n);
    Ok(lin.iter().zip(&ang).map(|(v, w)| [v[0], v[1], v[2], w[0], w[1], w[2]]).collect())
}

// ---------------------------------------------------------------------------------------
// Pseudoinverse.

/// Singular values at or below `ZERO_RTOL · s` are zero.
const ZERO_RTOL: f64 = 1e-9;
/// Retained singular values must be at least `TRUST_RTOL · s`.
const TRUST_RTOL: f64 = 1e-7;
/// Largest condition number for which the normal equations are used.
const NORMAL_EQUATIONS_MAX_KAPPA: f64 = 1e3;

fn max_abs(a: MatRef<'_, f64>) -> f64 {
    let mut x: f64 = 0.0;
    for j in 0..a.ncols() {
        for i in 0..a.nrows() {
            x = x.max(a[(i, j)].abs());
        }
    }
    x
}

/// Solves `G X = B` for a symmetric positive definite `G` (k×k) by Cholesky; `None` if
/// `G` is not numerically positive definite.
fn cholesky_solve(g: &Mat<f64>, b: &Mat<f64>) -> Option<Mat<f64>> {
    let k = g.nrows();
    let mut l = Mat::<f64>::zeros(k, k);
    for j in 0..k {
        let mut d = g[(j, j)];
        for p in 0..j {
            d -= l[(j, p)] * l[(j, p)];
        }
        if d.is_nan() || d <= 0.0 {
            return None;
        }
        let djj = d.sqrt();
        l[(j, j)] = djj;
        for i in j + 1..k {
            let mut s = g[(i, j)];
            for p in 0..j {
                s -= l[(i, p)] * l[(j, p)];
            }
            l[(i, j)] = s / djj;
        }
    }
    let mut x = b.clone();
    for c in 0..x.ncols() {
        for i in 0..k {
            let mut s = x[(i, c)];
            for p in 0..i {
                s -= l[(i, p)] * x[(p, c)];
            }
            x[(i, c)] = s / l[(i, i)];
        }
        for i in (0..k).rev() {
            let mut s = x[(i, c)];
            for p in i + 1..k {
                s -= l[(p, i)] * x[(p, c)];
            }
            x[(i, c)] = s / l[(i, i)];
        }
    }
    Some(x)
}

/// `A#` with its numerical rank; see the module documentation for the route and policy.
fn pinv(what: &str, a: MatRef<'_, f64>, reference: f64) -> Answer<(Mat<f64>, usize)> {
    let (m, n) = (a.nrows(), a.ncols());
    for j in 0..n {
        for i in 0..m {
            if !a[(i, j)].is_finite() {
                return fail(format!("{what} has a non-finite entry {}", a[(i, j)]));
            }
        }
    }
    if m == 0 || n == 0 {
        return Ok((Mat::zeros(n, m), 0));
    }
    // Jordan–Wielandt matrix W = [[0, A], [Aᵀ, 0]]: eigenvalues ±σ_i (and |m − n| zeros),
    // eigenvector (u_i; v_i)/√2 for +σ_i.
    let w = Mat::from_fn(m + n, m + n, |i, j| {
        if i < m && j >= m {
            a[(i, j - m)]
        } else if i >= m && j < m {
            a[(j, i - m)]
        } else {
            0.0
        }
    });
    let evd = w.self_adjoint_eigen(Side::Lower).map_err(|e| Unavailable::Failed(format!("{what}: eigensolver: {e:?}")))?;
    let values: Vec<f64> = evd.S().column_vector().iter().copied().collect();
    let vectors = evd.U();
    // The positive eigenvalues, largest first (ascending order from faer).
    let k = m.min(n);
    let mut order: Vec<usize> = (0..m + n).collect();
    order.sort_by(|&x, &y| values[y].total_cmp(&values[x]));
    let top: Vec<usize> = order.into_iter().take(k).collect();
    let sigma_max = values[top[0]].max(0.0);
    let s = sigma_max.max(reference);
    let mut rank = 0;
    for &idx in &top {
        let sigma = values[idx];
        if sigma <= ZERO_RTOL * s {
            break;
        }
        if sigma < TRUST_RTOL * s {
            return fail(format!("{what}: singular value {sigma:.3e} is neither zero (≤ {:.1e}) nor trusted (≥ {:.1e}): ambiguous rank", ZERO_RTOL * s, TRUST_RTOL * s));
        }
        rank += 1;
    }
    let sigma_min = if rank > 0 { values[top[rank - 1]] } else { 0.0 };
    if rank == k && sigma_max <= NORMAL_EQUATIONS_MAX_KAPPA * sigma_min {
        // Full rank, well conditioned: normal equations.
        if m <= n {
            let g = Mat::from_fn(m, m, |i, j| (0..n).map(|p| a[(i, p)] * a[(j, p)]).sum());
            let id = Mat::<f64>::identity(m, m);
            if let Some(g_inv) = cholesky_solve(&g, &id) {
                return Ok((a.transpose() * &g_inv, rank));
            }
        } else {
            let g = Mat::from_fn(n, n, |i, j| (0..m).map(|p| a[(p, i)] * a[(p, j)]).sum());
            if let Some(x) = cholesky_solve(&g, &a.transpose().to_owned()) {
                return Ok((x, rank));
            }
        }
    }
    // Spectral route: A# = Σ v_i u_iᵀ / σ_i over the retained eigenpairs.
    let mut out = Mat::<f64>::zeros(n, m);
    for &idx in top.iter().take(rank) {
        let x = vectors.col(idx);
        let u: Vec<f64> = (0..m).map(|i| x[i]).collect();
        let v: Vec<f64> = (0..n).map(|i| x[m + i]).collect();
        let (nu, nv) = (u.iter().map(|t| t * t).sum::<f64>().sqrt(), v.iter().map(|t| t * t).sum::<f64>().sqrt());
        let f = 1.0 / (values[idx] * nu * nv);
        for j in 0..m {
            for i in 0..n {
                out[(i, j)] += v[i] * u[j] * f;
            }
        }
    }
    Ok((out, rank))
}

fn col_len(what: &str, expected: usize, c: &Col<f64>) -> Answer<()> {
    let v: Vec<f64> = c.iter().copied().collect();
    check_len(what, expected, &v)
}

impl Redundancy for Independent {
    fn end_effector_position(&self, chain: &Chain, q: &[f64]) -> Answer<[f64; 3]> {
        Ok(frames(chain, q)?.pos[chain.dof()])
    }
    fn end_effector_jacobian(&self, chain: &Chain, q: &[f64]) -> Answer<Mat<f64>> {
        let cols = frame_jacobian(chain, q)?;
        Ok(Mat::from_fn(6, cols.len(), |r, k| cols[k][r]))
    }
    fn pseudoinverse(&self, j: MatRef<'_, f64>) -> Answer<Mat<f64>> {
        Ok(pinv("J", j, 0.0)?.0)
    }

    fn projected_gradient(&self, j: MatRef<'_, f64>, v: &Col<f64>, alpha: f64, grad: &Col<f64>) -> Answer<Col<f64>> {
        let (m, n) = (j.nrows(), j.ncols());
        col_len("v", m, v)?;
        col_len("∇H", n, grad)?;
        check_len("α", 1, &[alpha])?;
        let (jp, rank) = pinv("J", j, 0.0)?;
        if rank < m {
            return fail(format!("J ({m}×{n}) has rank {rank}: not of full row rank"));
        }
        // q̇ = α∇H + J#(v − αJ∇H)
        let ag = grad * alpha;
        let resid = v - j * &ag;
        Ok(&ag + &jp * &resid)
    }

    fn task_priority(&self, j1: MatRef<'_, f64>, v1: &Col<f64>, j2: MatRef<'_, f64>, v2: &Col<f64>) -> Answer<Col<f64>> {
        let n = j1.ncols();
        if j2.ncols() != n {
            return fail(format!("J₁ has {n} columns but J₂ has {}", j2.ncols()));
        }
        col_len("v₁", j1.nrows(), v1)?;
        col_len("v₂", j2.nrows(), v2)?;
        let (j1p, _) = pinv("J₁", j1, 0.0)?;
        let p1 = Mat::<f64>::identity(n, n) - &j1p * j1;
        let b = j2 * &p1;
        let reference = max_abs(j1).max(max_abs(j2));
        let (bp, _) = pinv("J₂P₁", b.as_ref(), reference)?;
        let first = &j1p * v1;
        let resid = v2 - j2 * &first;
        Ok(&first + &bp * &resid)
    }

    fn clearance(&self, chain: &Chain, q: &[f64], obstacle: &Obstacle) -> Answer<ClearanceAnswer> {
        let f = frames(chain, q)?;
        let c = obstacle.center.0;
        check_len("obstacle", 4, &[c[0], c[1], c[2], obstacle.radius])?;
        // (distance, position, link the point is fixed to, position t on its piece), in the
        // order of the pieces along the skeleton polyline.
        let mut cands: Vec<(f64, V3, usize, f64)> = Vec::new();
        for i in 1..=chain.dof() {
            let start = f.pos[i - 1];
            let end = f.pos[i];
            let z = f.z(i - 1);
            let knee = add(start, scale(z, dot(sub(end, start), z)));
            let mut any = false;
            for (s, e) in [(start, knee), (knee, end)] {
                let d = sub(e, s);
                let len2 = dot(d, d);
                if len2 == 0.0 {
                    continue;
                }
                let t = (dot(sub(c, s), d) / len2).clamp(0.0, 1.0);
                let p = add(s, scale(d, t));
                // The vertex O_{i−1} (start of the first non-empty piece) is fixed to link
                // i − 1; every other point of the skeleton of link i is fixed to link i. (With
                // a prismatic joint at d_i = 0 the vertex is also the knee of link i and H has a
                // kink there; this picks the one-sided gradient of the README convention.)
                let owner = if !any && t == 0.0 { i - 1 } else { i };
                any = true;
                cands.push((norm(sub(p, c)), p, owner, t));
            }
            if !any {
                // A zero-length link: the single point O_i = O_{i−1}, fixed to link i − 1 as
                // above (never dominated, see below).
                cands.push((norm(sub(end, c)), end, i - 1, f64::NAN));
            }
        }
        let best = cands.iter().copied().fold(None::<(f64, V3, usize, f64)>, |b, x| match b {
            Some(b) if b.0 <= x.0 => Some(b),
            _ => Some(x),
        });
        let (dist, pm, owner, _) = best.ok_or_else(|| Unavailable::Failed("empty skeleton".into()))?;
        // A tie between two distinct local minima makes H non-differentiable. A piece clamped
        // to the vertex it shares with a neighbour whose own closest point lies beyond that
        // vertex is not a local minimum (the neighbour is closer): it is no rival.
        let tol = 1e-9 * dist.max(1.0);
        // A zero-length link's point (t = NaN) is both a start and an end; the neighbour on
        // each side is the nearest piece with length (the polyline is continuous).
        let local_minimum = |k: usize| {
            let t = cands[k].3;
            let next = cands[k + 1..].iter().find(|c| !c.3.is_nan());
            let prev = cands[..k].iter().rev().find(|c| !c.3.is_nan());
            let ahead = (t == 1.0 || t.is_nan()) && next.is_some_and(|n| n.3 > 0.0);
            let behind = (t == 0.0 || t.is_nan()) && prev.is_some_and(|p| p.3 < 1.0);
            !(ahead || behind)
        };
        if (0..cands.len()).any(|k| local_minimum(k) && cands[k].0 - dist <= tol && norm(sub(cands[k].1, pm)) > tol) {
            return fail("the closest point is not unique (H has a kink here)");
        }
        if dist == 0.0 {
            return fail("the closest skeleton point is the obstacle centre: ∇H is undefined");
        }
        let u = scale(sub(pm, c), 1.0 / dist);
        let cols = linear_columns(chain, &f, owner, pm);
        Ok(ClearanceAnswer { clearance: dist - obstacle.radius, closest_point: pm, gradient: Col::from_fn(chain.dof(), |k| dot(cols[k], u)) })
    }
}

// ---------------------------------------------------------------------------------------
// Dynamics.

/// `M(q)` as a dense row-major `n×n` array, from the link-COM Jacobians.
fn mass_matrix(robot: &Robot, q: &[f64]) -> Answer<Vec<Vec<f64>>> {
    let chain = robot.chain();
    let n = chain.dof();
    let f = frames(chain, q)?;
    let mut m = vec![vec![0.0; n]; n];
    for (idx, body) in robot.bodies().iter().enumerate() {
        let k = idx + 1;
        let r = &f.rot[k];
        let pc = add(f.pos[k], mat_vec(r, body.com));
        let jv = linear_columns(chain, &f, k, pc);
        let jw = angular_columns(chain, &f, k);
        let inertia_base = mat_mul(&mat_mul(r, &body.inertia), &transpose(r));
        let ijw: Vec<V3> = jw.iter().map(|w| mat_vec(&inertia_base, *w)).collect();
        for a in 0..n {
            for b in 0..n {
                m[a][b] += body.mass * dot(jv[a], jv[b]) + dot(jw[a], ijw[b]);
            }
        }
    }
    Ok(m)
}

/// `g(q) = −Σ m_i J_viᵀ g₀`.
fn gravity_vector(robot: &Robot, q: &[f64]) -> Answer<Vec<f64>> {
    let chain = robot.chain();
    let f = frames(chain, q)?;
    let g0 = robot.gravity();
    let mut g = vec![0.0; chain.dof()];
    for (idx, body) in robot.bodies().iter().enumerate() {
        let k = idx + 1;
        let pc = add(f.pos[k], mat_vec(&f.rot[k], body.com));
        for (gj, col) in g.iter_mut().zip(linear_columns(chain, &f, k, pc)) {
            *gj -= body.mass * dot(col, g0);
        }
    }
    Ok(g)
}

/// `∂M/∂q_k` for every `k` (4th-order Richardson-extrapolated central differences).
fn mass_matrix_derivatives(robot: &Robot, q: &[f64]) -> Answer<Vec<Vec<Vec<f64>>>> {
    let n = q.len();
    let h = 1e-3;
    let at = |k: usize, step: f64| {
        let mut x = q.to_vec();
        x[k] += step;
        mass_matrix(robot, &x)
    };
    (0..n)
        .map(|k| {
            let (p1, m1, p2, m2) = (at(k, h)?, at(k, -h)?, at(k, 2.0 * h)?, at(k, -2.0 * h)?);
            Ok((0..n).map(|i| (0..n).map(|j| (8.0 * (p1[i][j] - m1[i][j]) - (p2[i][j] - m2[i][j])) / (12.0 * h)).collect()).collect())
        })
        .collect()
}

/// `S_ij = Σ_k Γ_ijk q̇_k`, `Γ_ijk = ½(∂_k M_ij + ∂_j M_ik − ∂_i M_jk)`.
fn christoffel_factorization(robot: &Robot, q: &[f64], dq: &[f64]) -> Answer<Vec<Vec<f64>>> {
    let n = robot.dof();
    check_len("q̇", n, dq)?;
    let d = mass_matrix_derivatives(robot, q)?;
    let mut s = vec![vec![0.0; n]; n];
    for i in 0..n {
        for j in 0..n {
            s[i][j] = (0..n).map(|k| 0.5 * (d[k][i][j] + d[j][i][k] - d[i][j][k]) * dq[k]).sum();
        }
    }
    Ok(s)
}

fn to_mat(m: &[Vec<f64>]) -> Mat<f64> {
    Mat::from_fn(m.len(), m.first().map_or(0, |r| r.len()), |i, j| m[i][j])
}

fn mul_vec(m: &[Vec<f64>], v: &[f64]) -> Vec<f64> {
    m.iter().map(|row| row.iter().zip(v).map(|(a, b)| a * b).sum()).collect()
}

impl Dynamics for Independent {
    fn inverse_dynamics(&self, robot: &Robot, q: &[f64], dq: &[f64], ddq: &[f64], gravity: bool, wrench: Option<[f64; 6]>) -> Answer<Vec<f64>> {
        let n = robot.dof();
        check_len("q", n, q)?;
        check_len("q̇", n, dq)?;
        check_len("q̈", n, ddq)?;
        let m = mass_matrix(robot, q)?;
        let s = christoffel_factorization(robot, q, dq)?;
        let mut tau: Vec<f64> = mul_vec(&m, ddq).iter().zip(mul_vec(&s, dq)).map(|(a, b)| a + b).collect();
        if gravity {
            for (t, g) in tau.iter_mut().zip(gravity_vector(robot, q)?) {
                *t += g;
            }
        }
        if let Some(w) = wrench {
            check_len("wrench", 6, &w)?;
            for (t, col) in tau.iter_mut().zip(frame_jacobian(robot.chain(), q)?) {
                *t += (0..6).map(|r| col[r] * w[r]).sum::<f64>();
            }
        }
        Ok(tau)
    }
    fn inertia_matrix(&self, robot: &Robot, q: &[f64]) -> Answer<Mat<f64>> {
        Ok(to_mat(&mass_matrix(robot, q)?))
    }
    fn velocity_terms(&self, robot: &Robot, q: &[f64], dq: &[f64]) -> Answer<Vec<f64>> {
        Ok(mul_vec(&christoffel_factorization(robot, q, dq)?, dq))
    }
    fn gravity_terms(&self, robot: &Robot, q: &[f64]) -> Answer<Vec<f64>> {
        gravity_vector(robot, q)
    }
    fn factorization(&self, robot: &Robot, q: &[f64], dq: &[f64]) -> Answer<Mat<f64>> {
        Ok(to_mat(&christoffel_factorization(robot, q, dq)?))
    }
    fn jacobian(&self, robot: &Robot, q: &[f64]) -> Answer<Mat<f64>> {
        let cols = frame_jacobian(robot.chain(), q)?;
        Ok(Mat::from_fn(6, cols.len(), |r, k| cols[k][r]))
    }
    fn energy(&self, robot: &Robot, q: &[f64], dq: &[f64]) -> Answer<(f64, f64)> {
        let n = robot.dof();
        check_len("q̇", n, dq)?;
        let m = mass_matrix(robot, q)?;
        let kinetic = 0.5 * dq.iter().zip(mul_vec(&m, dq)).map(|(a, b)| a * b).sum::<f64>();
        let f = frames(robot.chain(), q)?;
        let g0 = robot.gravity();
        let potential = -robot
            .bodies()
            .iter()
            .enumerate()
            .map(|(idx, b)| b.mass * dot(g0, add(f.pos[idx + 1], mat_vec(&f.rot[idx + 1], b.com))))
            .sum::<f64>();
        Ok((kinetic, potential))
    }
}

// ---------------------------------------------------------------------------------------
// Exercise 4.

impl EnergyDecrease for Independent {
    fn fastest_energy_decrease(&self, robot: &Robot, _q: &[f64], dq: &[f64], bounds: &[f64]) -> Answer<Vec<f64>> {
        check_len("q̇", robot.dof(), dq)?;
        check_len("bounds", robot.dof(), bounds)?;
        if bounds.iter().any(|b| *b < 0.0) {
            return fail("torque bounds must be non-negative");
        }
        Ok(dq.iter().zip(bounds).map(|(&v, &t)| if v > 0.0 { -t } else if v < 0.0 { t } else { 0.0 }).collect())
    }
    fn energy_decrease_at_rest(&self, robot: &Robot, q: &[f64], bounds: &[f64]) -> Answer<Vec<f64>> {
        check_len("bounds", robot.dof(), bounds)?;
        let tau: Vec<f64> = gravity_vector(robot, q)?.into_iter().map(|g| 0.5 * g).collect();
        if let Some(i) = (0..tau.len()).find(|&i| tau[i].abs() > bounds[i]) {
            return fail(format!("g/2 is outside the box at joint {}: |{}| > {}", i + 1, tau[i], bounds[i]));
        }
        Ok(tau)
    }
}

// ---------------------------------------------------------------------------------------
// Exercise 2 in the parametrization a' = (a₁ + a₂, a₂, a₃, a₄g₀, a₅g₀, a₆g₀).

fn ex2_check(p: &Ex2Parameters) -> Answer<()> {
    let mut all = vec![p.l1, p.l2, p.g0, p.m1, p.m2, p.rc2x];
    all.extend(p.rc1);
    all.extend(p.ic1.iter().flatten());
    all.extend(p.ic2);
    check_len("parameters", all.len(), &all)?;
    if p.m1 < 0.0 || p.m2 < 0.0 {
        return fail("negative mass");
    }
    Ok(())
}

/// The coefficients `a'`.
fn ex2_coefficients(p: &Ex2Parameters) -> Answer<[f64; 6]> {
    ex2_check(p)?;
    let k = p.l2 + p.rc2x;
    let (rx, rz) = (p.rc1[0], p.rc1[2]);
    let a1 = p.ic1[1][1] + p.ic2[0] + p.m1 * (rx * rx + rz * rz);
    let a2 = p.ic2[1] - p.ic2[0] + p.m2 * k * k;
    let a3 = p.ic2[2] + p.m2 * k * k;
    Ok([a1 + a2, a2, a3, -p.m2 * k * p.g0, -p.m1 * rx * p.g0, -p.m1 * rz * p.g0])
}

/// `Y'(q, q̇, q̈)` with `Y' a' = τ`.
fn ex2_regressor(q: [f64; 2], dq: [f64; 2], ddq: [f64; 2]) -> [[f64; 6]; 2] {
    let (s1, c1) = q[0].sin_cos();
    let (s2, c2) = q[1].sin_cos();
    [
        [ddq[0], -s2 * s2 * ddq[0] - 2.0 * s2 * c2 * dq[0] * dq[1], 0.0, s1 * c2, s1, c1],
        [0.0, s2 * c2 * dq[0] * dq[0], ddq[1], c1 * s2, 0.0, 0.0],
    ]
}

fn ex2_mass(a: &[f64; 6], q: [f64; 2]) -> [[f64; 2]; 2] {
    let s2 = q[1].sin();
    [[a[0] - a[1] * s2 * s2, 0.0], [0.0, a[2]]]
}

fn ex2_gravity(a: &[f64; 6], q: [f64; 2]) -> [f64; 2] {
    let (s1, c1) = q[0].sin_cos();
    let (s2, c2) = q[1].sin_cos();
    [a[3] * s1 * c2 + a[4] * s1 + a[5] * c1, a[3] * c1 * s2]
}

fn ex2_factorization(a: &[f64; 6], q: [f64; 2], dq: [f64; 2]) -> [[f64; 2]; 2] {
    // ∂M₁₁/∂q₂ = −2a'₂ s₂c₂; Γ₁₁₂ = Γ₁₂₁ = −a'₂ s₂c₂, Γ₂₁₁ = a'₂ s₂c₂, the others 0.
    let sc = q[1].sin() * q[1].cos();
    [[-a[1] * sc * dq[1], -a[1] * sc * dq[0]], [a[1] * sc * dq[0], 0.0]]
}

/// Wraps to `(−π, π]`.
fn wrap_pi(x: f64) -> f64 {
    let mut y = x;
    while y > PI {
        y -= 2.0 * PI;
    }
    while y <= -PI {
        y += 2.0 * PI;
    }
    y
}

fn finite2(what: &str, x: [f64; 2]) -> Answer<()> {
    check_len(what, 2, &x)
}

impl Ex2Model for Independent {
    fn coefficients(&self, p: &Ex2Parameters) -> Answer<Vec<f64>> {
        Ok(ex2_coefficients(p)?.to_vec())
    }
    fn regressor(&self, p: &Ex2Parameters, q: [f64; 2], dq: [f64; 2], ddq: [f64; 2]) -> Answer<Mat<f64>> {
        ex2_check(p)?;
        finite2("q", q)?;
        finite2("q̇", dq)?;
        finite2("q̈", ddq)?;
        let y = ex2_regressor(q, dq, ddq);
        Ok(Mat::from_fn(2, 6, |i, j| y[i][j]))
    }
    fn inertia_matrix(&self, p: &Ex2Parameters, q: [f64; 2]) -> Answer<Mat<f64>> {
        finite2("q", q)?;
        let m = ex2_mass(&ex2_coefficients(p)?, q);
        Ok(Mat::from_fn(2, 2, |i, j| m[i][j]))
    }
    fn velocity_terms(&self, p: &Ex2Parameters, q: [f64; 2], dq: [f64; 2]) -> Answer<Vec<f64>> {
        finite2("q", q)?;
        finite2("q̇", dq)?;
        let s = ex2_factorization(&ex2_coefficients(p)?, q, dq);
        Ok(vec![s[0][0] * dq[0] + s[0][1] * dq[1], s[1][0] * dq[0] + s[1][1] * dq[1]])
    }
    fn factorization(&self, p: &Ex2Parameters, q: [f64; 2], dq: [f64; 2]) -> Answer<Mat<f64>> {
        finite2("q", q)?;
        finite2("q̇", dq)?;
        let s = ex2_factorization(&ex2_coefficients(p)?, q, dq);
        Ok(Mat::from_fn(2, 2, |i, j| s[i][j]))
    }
    fn gravity_terms(&self, p: &Ex2Parameters, q: [f64; 2]) -> Answer<Vec<f64>> {
        finite2("q", q)?;
        Ok(ex2_gravity(&ex2_coefficients(p)?, q).to_vec())
    }
    fn desired_torque(&self, p: &Ex2Parameters, t: f64) -> Answer<Vec<f64>> {
        check_len("t", 1, &[t])?;
        let a = ex2_coefficients(p)?;
        let y = ex2_regressor([2.0 * t, PI / 4.0], [2.0, 0.0], [0.0, 0.0]);
        Ok(y.iter().map(|row| row.iter().zip(&a).map(|(x, c)| x * c).sum()).collect())
    }
    fn equilibria(&self, p: &Ex2Parameters) -> Answer<Vec<[f64; 2]>> {
        let a = ex2_coefficients(p)?;
        let (b4, b5, b6) = (a[3], a[4], a[5]);
        if b4 == 0.0 {
            return fail("a₄g₀ = 0: g₂ ≡ 0 and the equilibria form curves");
        }
        let mut out: Vec<[f64; 2]> = Vec::new();
        // g₂ = a'₄ cos q₁ sin q₂ = 0.
        // (a) cos q₁ = 0, sin q₁ = ±1: g₁ = ±(a'₄ cos q₂ + a'₅) = 0.
        if b5.abs() <= b4.abs() {
            let c2 = -b5 / b4;
            let s2 = (1.0 - c2 * c2).max(0.0).sqrt();
            for q1 in [PI / 2.0, -PI / 2.0] {
                for s in [s2, -s2] {
                    out.push([q1, wrap_pi(s.atan2(c2))]);
                }
            }
        }
        // (b) sin q₂ = 0, cos q₂ = κ = ±1: g₁ = (κa'₄ + a'₅) sin q₁ + a'₆ cos q₁ = 0.
        for (q2, kappa) in [(0.0, 1.0), (PI, -1.0)] {
            let (sa, ca) = (kappa * b4 + b5, b6);
            if sa == 0.0 && ca == 0.0 {
                return fail(format!("g₁ ≡ 0 along q₂ = {q2}: the equilibria form a curve"));
            }
            // (sin q₁, cos q₁) ∝ ±(−a'₆, κa'₄ + a'₅).
            for sign in [1.0, -1.0] {
                out.push([wrap_pi((-sign * ca).atan2(sign * sa)), q2]);
            }
        }
        let mut unique: Vec<[f64; 2]> = Vec::new();
        for e in out {
            if !unique.iter().any(|u| (0..2).all(|k| wrap_pi(u[k] - e[k]).abs() < 1e-12)) {
                unique.push(e);
            }
        }
        unique.sort_by(|x, y| y[1].total_cmp(&x[1]).then(y[0].total_cmp(&x[0])));
        Ok(unique)
    }
    fn balancing(&self, p: &Ex2Parameters) -> Answer<Ex2Parameters> {
        ex2_check(p)?;
        Ok(Ex2Parameters { rc2x: -p.l2, rc1: [0.0, p.rc1[1], 0.0], ..*p })
    }
    fn tip_acceleration(&self, p: &Ex2Parameters, q: [f64; 2], force: [f64; 2]) -> Answer<Vec<f64>> {
        finite2("q", q)?;
        finite2("force", force)?;
        let a = ex2_coefficients(p)?;
        let m = ex2_mass(&a, q);
        let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
        if det == 0.0 || !det.is_finite() {
            return fail(format!("M(q) is singular (det = {det})"));
        }
        let minv = [[m[1][1] / det, -m[0][1] / det], [-m[1][0] / det, m[0][0] / det]];
        let (s1, c1) = q[0].sin_cos();
        let (s2, c2) = q[1].sin_cos();
        // Rows y, z of the tip Jacobian, tip p = (l₂c₁c₂, l₂s₁c₂, l₁ − l₂s₂).
        let j = [[p.l2 * c1 * c2, -p.l2 * s1 * s2], [0.0, -p.l2 * c2]];
        // At rest with τ = 0: M q̈ = J_yzᵀ F − g (g ≡ 0 for balanced parameters).
        let g = ex2_gravity(&a, q);
        let rhs = [j[0][0] * force[0] + j[1][0] * force[1] - g[0], j[0][1] * force[0] + j[1][1] * force[1] - g[1]];
        let ddq = [minv[0][0] * rhs[0] + minv[0][1] * rhs[1], minv[1][0] * rhs[0] + minv[1][1] * rhs[1]];
        Ok(vec![j[0][0] * ddq[0] + j[0][1] * ddq[1], j[1][0] * ddq[0] + j[1][1] * ddq[1]])
    }
}

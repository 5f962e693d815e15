//! A student's solution of Exercises 1 and 4, written against the contract's traits
//! (`midterm-contract`, which holds no reference implementation). `tests/grade.rs` grades
//! it with `properties::grade!` (the harness is a dev-dependency).

use midterm_contract::chain::{Chain, Joint};
use midterm_contract::faer::{Col, Mat, MatRef};
use midterm_contract::obstacle::Obstacle;
use midterm_contract::robot::Robot;
use midterm_contract::{Answer, ClearanceAnswer, Dynamics, EnergyDecrease, Ex2Model, Redundancy, Unavailable};

/// My submission.
pub struct MySolution;

/// Pseudoinverse by SVD; singular values below `1e-10 · scale` are zero.
fn pinv(j: MatRef<'_, f64>, scale: f64) -> Answer<Mat<f64>> {
    let svd = j.thin_svd().map_err(|e| Unavailable::Failed(format!("SVD failed: {e:?}")))?;
    let s = svd.S().column_vector();
    let smax = if s.nrows() > 0 { s[0] } else { 0.0 };
    let tol = 1e-10 * smax.max(scale);
    let mut out = Mat::zeros(j.ncols(), j.nrows());
    for k in 0..s.nrows() {
        if s[k] > tol {
            out += (svd.V().col(k) * svd.U().col(k).transpose()) * midterm_contract::faer::Scale(1.0 / s[k]);
        }
    }
    Ok(out)
}

fn norm(m: MatRef<'_, f64>) -> f64 {
    let mut s = 0.0;
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            s += m[(i, j)] * m[(i, j)];
        }
    }
    s.sqrt()
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

/// The z axis of a rotation (its third column): a joint axis.
fn z_axis(r: &[[f64; 3]; 3]) -> [f64; 3] {
    [r[0][2], r[1][2], r[2][2]]
}

/// Frames of a DH chain: `(R_i, p_i)` for `i = 0..=n` (standard DH, revolute or prismatic).
fn frames(chain: &Chain, q: &[f64]) -> Answer<Vec<([[f64; 3]; 3], [f64; 3])>> {
    if q.len() != chain.dof() {
        return Err(Unavailable::Failed(format!("q has {} entries, expected {}", q.len(), chain.dof())));
    }
    let mut out = vec![([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], [0.0; 3])];
    for (l, qi) in chain.links().iter().zip(q) {
        let (theta, d) = if l.joint == Joint::Revolute { (qi + l.theta, l.d) } else { (l.theta, qi + l.d) };
        let (st, ct, sa, ca) = (theta.sin(), theta.cos(), l.alpha.sin(), l.alpha.cos());
        let a = [[ct, -st * ca, st * sa], [st, ct * ca, -ct * sa], [0.0, sa, ca]];
        let (r, p) = *out.last().expect("base");
        let offset = [l.a * ct, l.a * st, d];
        let mut rn = [[0.0; 3]; 3];
        let mut pn = p;
        for i in 0..3 {
            pn[i] += (0..3).map(|k| r[i][k] * offset[k]).sum::<f64>();
            for j in 0..3 {
                rn[i][j] = (0..3).map(|k| r[i][k] * a[k][j]).sum();
            }
        }
        out.push((rn, pn));
    }
    Ok(out)
}

impl Redundancy for MySolution {
    fn end_effector_position(&self, chain: &Chain, q: &[f64]) -> Answer<[f64; 3]> {
        Ok(frames(chain, q)?.last().expect("base").1)
    }

    fn end_effector_jacobian(&self, chain: &Chain, q: &[f64]) -> Answer<Mat<f64>> {
        let f = frames(chain, q)?;
        let pe = f.last().expect("base").1;
        let mut j = Mat::zeros(6, q.len());
        for (k, l) in chain.links().iter().enumerate() {
            let (r, p) = f[k];
            let z = z_axis(&r);
            if l.joint == Joint::Revolute {
                let lin = cross(z, sub(pe, p));
                for i in 0..3 {
                    j[(i, k)] = lin[i];
                    j[(i + 3, k)] = z[i];
                }
            } else {
                for i in 0..3 {
                    j[(i, k)] = z[i];
                }
            }
        }
        Ok(j)
    }

    fn pseudoinverse(&self, j: MatRef<'_, f64>) -> Answer<Mat<f64>> {
        pinv(j, 0.0)
    }

    fn projected_gradient(&self, j: MatRef<'_, f64>, v: &Col<f64>, alpha: f64, grad: &Col<f64>) -> Answer<Col<f64>> {
        let jp = pinv(j, 0.0)?;
        let step = grad * midterm_contract::faer::Scale(alpha);
        Ok(&step + &jp * (v - j * &step))
    }

    fn task_priority(&self, j1: MatRef<'_, f64>, v1: &Col<f64>, j2: MatRef<'_, f64>, v2: &Col<f64>) -> Answer<Col<f64>> {
        let scale = norm(j1).max(norm(j2));
        let j1p = pinv(j1, scale)?;
        let n = j1.ncols();
        let p1 = Mat::<f64>::identity(n, n) - &j1p * j1;
        let first = &j1p * v1;
        Ok(&first + pinv((j2 * &p1).as_ref(), scale)? * (v2 - j2 * &first))
    }

    fn clearance(&self, chain: &Chain, q: &[f64], obstacle: &Obstacle) -> Answer<ClearanceAnswer> {
        let f = frames(chain, q)?;
        let c = obstacle.center.0;
        // Link i's skeleton is O_{i−1} → K_i = O_{i−1} + d_i z_{i−1} → O_i. Keep the closest
        // point p and how many joints move it: i, or i − 1 for the vertex O_{i−1} itself.
        let mut best = (f64::INFINITY, 0usize, [0.0; 3]);
        for (i, l) in chain.links().iter().enumerate() {
            let (r, o) = f[i];
            let (z, d) = (z_axis(&r), if l.joint == Joint::Revolute { l.d } else { q[i] + l.d });
            let knee = [o[0] + d * z[0], o[1] + d * z[1], o[2] + d * z[2]];
            for (piece, (a, b)) in [(o, knee), (knee, f[i + 1].1)].into_iter().enumerate() {
                let ab = sub(b, a);
                let len2 = dot(ab, ab);
                let t = if len2 > 0.0 { (dot(sub(c, a), ab) / len2).clamp(0.0, 1.0) } else { 0.0 };
                let p = [a[0] + t * ab[0], a[1] + t * ab[1], a[2] + t * ab[2]];
                let dist = dot(sub(p, c), sub(p, c)).sqrt();
                if dist < best.0 {
                    best = (dist, if piece == 0 && t == 0.0 { i } else { i + 1 }, p);
                }
            }
        }
        let (dist, movers, p) = best;
        if dist == 0.0 {
            return Err(Unavailable::Failed("the arm passes through the obstacle centre".into()));
        }
        let u = [(p[0] - c[0]) / dist, (p[1] - c[1]) / dist, (p[2] - c[2]) / dist];
        // ∇H_j = uᵀ ∂p/∂q_j: z × (p − O) about a revolute axis, z along a prismatic one.
        let gradient = Col::from_fn(q.len(), |j| {
            if j >= movers {
                return 0.0;
            }
            let (r, o) = f[j];
            let z = z_axis(&r);
            dot(u, if chain.links()[j].joint == Joint::Revolute { cross(z, sub(p, o)) } else { z })
        });
        Ok(ClearanceAnswer { clearance: dist - obstacle.radius, closest_point: p, gradient })
    }
}

impl EnergyDecrease for MySolution {
    fn fastest_energy_decrease(&self, _robot: &Robot, _q: &[f64], dq: &[f64], bounds: &[f64]) -> Answer<Vec<f64>> {
        Ok(dq.iter().zip(bounds).map(|(v, t)| if *v == 0.0 { 0.0 } else { -t * v.signum() }).collect())
    }

    fn energy_decrease_at_rest(&self, robot: &Robot, q: &[f64], _bounds: &[f64]) -> Answer<Vec<f64>> {
        // g(q) = ∂U/∂q with U = −Σ m_i gᵀ p_ci, by central differences of my own U.
        let u = |q: &[f64]| -> f64 {
            let mut rot = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
            let mut pos = [0.0; 3];
            let mut energy = 0.0;
            for ((l, body), qi) in robot.chain().links().iter().zip(robot.bodies()).zip(q) {
                let (theta, d) = if l.joint == Joint::Revolute { (qi + l.theta, l.d) } else { (l.theta, qi + l.d) };
                let (st, ct, sa, ca) = (theta.sin(), theta.cos(), l.alpha.sin(), l.alpha.cos());
                let a = [[ct, -st * ca, st * sa], [st, ct * ca, -ct * sa], [0.0, sa, ca]];
                let offset = [l.a * ct, l.a * st, d];
                for r in 0..3 {
                    pos[r] += (0..3).map(|k| rot[r][k] * offset[k]).sum::<f64>();
                }
                let mut next = [[0.0; 3]; 3];
                for r in 0..3 {
                    for c in 0..3 {
                        next[r][c] = (0..3).map(|k| rot[r][k] * a[k][c]).sum();
                    }
                }
                rot = next;
                let com: Vec<f64> = (0..3).map(|r| pos[r] + (0..3).map(|k| rot[r][k] * body.com[k]).sum::<f64>()).collect();
                energy -= body.mass * (0..3).map(|r| robot.gravity()[r] * com[r]).sum::<f64>();
            }
            energy
        };
        let h = 1e-5;
        Ok((0..q.len())
            .map(|k| {
                let (mut p, mut m) = (q.to_vec(), q.to_vec());
                p[k] += h;
                m[k] -= h;
                (u(&p) - u(&m)) / (4.0 * h) // g/2 = ½ ∂U/∂q
            })
            .collect())
    }
}

// Not attempted: the grade! call below selects the two contracts above.
impl Dynamics for MySolution {}
impl Ex2Model for MySolution {}

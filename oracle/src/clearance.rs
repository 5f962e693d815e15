//! Clearance between the kinematic skeleton of a chain and a spherical obstacle (a circle
//! for a planar chain, which lives in the plane `z = 0`).
//!
//! # Skeleton
//! Link `i` is the polyline `O_{i−1} → K_i → O_i` with `K_i = O_{i−1} + d_i z_{i−1}`: first
//! along the joint axis by `d_i`, then along the common normal `x_i` by `a_i`
//! (zero-length pieces are dropped). For the planar arm this is the segment `O_{i−1} O_i`.
//!
//! # Clearance and gradient
//! With `P_m` the closest skeleton point to the centre `C`, `O_m = C + r u` the closest
//! obstacle point and `u = (P_m − C)/‖P_m − C‖`,
//!
//! ```text
//! H(q) = ‖P_m(q) − C‖ − r,        ∇H(q) = J_m(q)ᵀ u,
//! ```
//!
//! where `J_m` is the (linear) Jacobian of `P_m` *held fixed on its link*. This gradient is
//! exact (envelope theorem) when the closest point is unique and `P_m ≠ C`; at a tie the
//! function `H` has a kink and [`Clearance::gradient`] returns
//! [`OracleError::NonUniqueClosestPoint`]. `H ≤ 0` (contact or penetration) is reported in
//! [`Clearance::in_contact`]; the formula for `∇H` still holds there while `P_m ≠ C`.
//!
//! The exam scales this gradient by ½ (its `nablaH = 0.5*Jm'*(pm−C)/norm(pm−C)`): that is a
//! step-size choice of the exercise, applied in [`crate::exam::ex1`], never here.

use crate::chain::{theta_d, Chain, Joint};
use crate::error::{OracleError, Result};
/// The obstacle, a type of the contract (`midterm_contract::obstacle`).
pub use midterm_contract::obstacle::Obstacle;
use crate::kinematics::{forward_kinematics, jacobian_into, point_jacobian, LinkPoint, Pose};
use crate::vec3::Vec3;
use faer::{Col, Mat};

/// The closest point of one straight piece of a link's skeleton to the obstacle centre.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PieceClosest {
    /// The link the point is attached to (0 = base). A piece's start vertex `O_{i−1}` is
    /// attributed to link `i−1`, to which it is rigidly fixed for any joint type.
    pub point: LinkPoint,
    /// The link whose skeleton the piece belongs to.
    pub skeleton_link: usize,
    /// Position on the piece, 0 at its start and 1 at its end.
    pub t: f64,
    /// The point in the base frame.
    pub position: Vec3<f64>,
    /// Its distance to the obstacle centre.
    pub distance: f64,
}

/// Closest points between the skeleton of a chain at one configuration and an obstacle,
/// with the clearance `H`; positions in the base frame (m).
#[derive(Clone, Debug)]
pub struct Clearance {
    /// For each link `1..=n`, its closest point (the best of its pieces).
    pub per_link: Vec<PieceClosest>,
    /// The global closest robot point `P_m`.
    pub closest: PieceClosest,
    /// The closest obstacle point `O_m = C + r u`.
    pub obstacle_point: Vec3<f64>,
    /// `H = ‖P_m − C‖ − r`.
    pub clearance: f64,
    /// `H ≤ 0`: the skeleton touches or enters the obstacle.
    pub in_contact: bool,
    /// Other material points of the skeleton at the same distance as `P_m` (within
    /// [`TIE_RTOL`]): distinct positions, or the same position on a part that moves
    /// differently (e.g. a folded link lying on top of another). Non-empty means `H` has a
    /// kink here and `∇H` does not exist.
    pub ties: Vec<PieceClosest>,
    /// The local minima of the distance over the skeleton: the closest point of each piece,
    /// except a vertex that the neighbouring piece beats (the candidates for `P_m`).
    pub candidates: Vec<PieceClosest>,
    obstacle: Obstacle,
}

/// Two distances closer than this (relative to `max(1, distance)`) are a tie; two points
/// closer than this are the same point.
pub const TIE_RTOL: f64 = 1e-9;

/// The point of the segment `a b` closest to `c`, and its position `t ∈ [0, 1]` on it
/// (`t = 0` for a segment of no length).
pub fn closest_on_segment(a: Vec3<f64>, b: Vec3<f64>, c: Vec3<f64>) -> (f64, Vec3<f64>) {
    let ab = b - a;
    let len2 = ab.norm_squared();
    let t = if len2 > 0.0 { ((c - a).dot(ab) / len2).clamp(0.0, 1.0) } else { 0.0 };
    (t, a + ab.scale(t))
}

/// The skeleton pieces of link `i` (1-based) with `d_i` its DH offset at this
/// configuration: `(start, end)` in base coordinates and in frame-`i` coordinates.
fn pieces(frames: &[Pose<f64>], i: usize, d: f64) -> Vec<([Vec3<f64>; 2], [Vec3<f64>; 2])> {
    let (prev, this) = (frames[i - 1], frames[i]);
    let knee = prev.pos + prev.z().scale(d);
    let to_local = |p: Vec3<f64>| this.rot.tr_mul(p - this.pos);
    let mut out = Vec::new();
    for (s, e) in [(prev.pos, knee), (knee, this.pos)] {
        if (e - s).norm() > 0.0 {
            out.push(([s, e], [to_local(s), to_local(e)]));
        }
    }
    if out.is_empty() {
        // A zero-length link: its skeleton is the single point O_i.
        out.push(([this.pos, this.pos], [Vec3::zero(), Vec3::zero()]));
    }
    out
}

/// `J_pᵀ u` for the material point `p` (the gradient of the distance of that branch).
fn branch_gradient(chain: &Chain, frames: &[Pose<f64>], point: LinkPoint, u: Vec3<f64>) -> Vec<f64> {
    let p = frames[point.link].apply(point.local);
    let mut j = Mat::zeros(6, chain.dof());
    jacobian_into(chain, frames, point.link, p, j.as_mut());
    (0..chain.dof()).map(|k| (0..3).map(|r| j[(r, k)] * u[r]).sum()).collect()
}

/// Two candidates are the same material point when they are at the same place and their
/// branches of `H` have the same gradient (so `H` has no kink between them).
fn same_material_point(chain: &Chain, frames: &[Pose<f64>], a: &PieceClosest, b: &PieceClosest, u: Vec3<f64>) -> bool {
    let tol = TIE_RTOL * a.distance.max(1.0);
    if (a.position - b.position).norm() > tol {
        return false;
    }
    if a.point == b.point {
        return true;
    }
    let (ga, gb) = (branch_gradient(chain, frames, a.point, u), branch_gradient(chain, frames, b.point, u));
    ga.iter().zip(&gb).all(|(x, y)| (x - y).abs() <= TIE_RTOL.sqrt() * (1.0 + x.abs()))
}

/// Closest points between the skeleton of `chain` at `q` and `obstacle`.
pub fn clearance(chain: &Chain, q: &[f64], obstacle: &Obstacle) -> Result<Clearance> {
    let frames = forward_kinematics(chain, q)?;
    let c = obstacle.center;
    let mut per_link = Vec::with_capacity(chain.dof());
    let mut candidates = Vec::new();
    // Whether each candidate is a point piece (no length), in skeleton order.
    let mut is_point = Vec::new();
    for i in 1..=chain.dof() {
        let mut best: Option<PieceClosest> = None;
        let mut push = |cand: PieceClosest, point_piece: bool, best: &mut Option<PieceClosest>| {
            candidates.push(cand);
            is_point.push(point_piece);
            if best.is_none_or(|b| cand.distance < b.distance) {
                *best = Some(cand);
            }
        };
        // The start of link i's first piece is the vertex O_{i−1}, fixed on link i−1, unless
        // a prismatic joint sits at d_i = 0: then the axis piece has no length and the first
        // piece starts at the knee K_i = O_{i−1}, a point of link i that moves with q_i. The
        // vertex and the knee are then two material points at one place, whose branches of
        // H differ by u·z_{i−1} in ∂/∂q_i: a kink, reported as a tie below. The vertex is
        // listed as a point of its own (for i ≥ 2 it is also the end of link i−1; for i = 1
        // it is nowhere else).
        let link = chain.links()[i - 1];
        let d = theta_d(&link, q[i - 1]).1;
        let knee_is_vertex = link.joint == Joint::Prismatic && d == 0.0;
        if knee_is_vertex {
            let position = frames[i - 1].pos;
            let vertex = PieceClosest { point: LinkPoint { link: i - 1, local: Vec3::zero() }, skeleton_link: i, t: 0.0, position, distance: (position - c).norm() };
            push(vertex, true, &mut best);
        }
        for (k, (world, local)) in pieces(&frames, i, d).into_iter().enumerate() {
            let (t, position) = closest_on_segment(world[0], world[1], c);
            let point = if k == 0 && t == 0.0 && !knee_is_vertex {
                LinkPoint { link: i - 1, local: Vec3::zero() }
            } else {
                LinkPoint { link: i, local: local[0] + (local[1] - local[0]).scale(t) }
            };
            push(PieceClosest { point, skeleton_link: i, t, position, distance: (position - c).norm() }, world[0] == world[1], &mut best);
        }
        per_link.push(best.expect("every link has a piece"));
    }
    // A candidate at a vertex (a piece's closest point clamped to its start or end, or a
    // point piece) is not a local minimum of the distance over the skeleton when the
    // neighbouring piece with length on that side (the skeleton is one continuous polyline;
    // point pieces in between sit at the same place) has its closest point beyond the
    // vertex: that piece is strictly closer. Drop it.
    let all = candidates;
    let neighbour = |k: usize, ahead: bool| {
        let mut j = k;
        loop {
            j = if ahead { j + 1 } else { j.checked_sub(1)? };
            if j >= all.len() {
                return None;
            }
            if !is_point[j] {
                return Some(&all[j]);
            }
        }
    };
    let candidates: Vec<PieceClosest> = (0..all.len())
        .filter(|&k| {
            let c = &all[k];
            let at_end = is_point[k] || c.t == 1.0;
            let at_start = is_point[k] || c.t == 0.0;
            let dominated_ahead = at_end && neighbour(k, true).is_some_and(|n| n.t > 0.0);
            let dominated_behind = at_start && neighbour(k, false).is_some_and(|n| n.t < 1.0);
            !(dominated_ahead || dominated_behind)
        })
        .map(|k| all[k])
        .collect();
    let closest = *per_link
        .iter()
        .min_by(|a, b| a.distance.total_cmp(&b.distance))
        .expect("a chain has at least one link");
    let d = closest.distance;
    let u = if d > 0.0 { (closest.position - c).scale(1.0 / d) } else { Vec3::zero() };
    let tol = TIE_RTOL * d.max(1.0);
    let mut ties: Vec<PieceClosest> = Vec::new();
    for cand in &candidates {
        if cand.distance - d <= tol
            && !same_material_point(chain, &frames, &closest, cand, u)
            && ties.iter().all(|t| !same_material_point(chain, &frames, t, cand, u))
        {
            ties.push(*cand);
        }
    }
    let h = d - obstacle.radius;
    Ok(Clearance {
        per_link,
        closest,
        obstacle_point: c + u.scale(obstacle.radius),
        clearance: h,
        in_contact: h <= 0.0,
        ties,
        candidates,
        obstacle: *obstacle,
    })
}

impl Clearance {
    /// Whether `cand` is the same material point as `P_m` (same place, same gradient).
    pub fn same_material_point(&self, chain: &Chain, q: &[f64], cand: &PieceClosest) -> bool {
        let frames = crate::kinematics::frames(chain, q);
        let u = self.direction_unchecked();
        same_material_point(chain, &frames, &self.closest, cand, u)
    }

    fn direction_unchecked(&self) -> Vec3<f64> {
        let d = self.closest.distance;
        if d > 0.0 { (self.closest.position - self.obstacle.center).scale(1.0 / d) } else { Vec3::zero() }
    }

    /// Unit vector `u = (P_m − C)/‖P_m − C‖`, if `P_m ≠ C` and the closest point is unique.
    pub fn direction(&self) -> Result<Vec3<f64>> {
        if let Some(t) = self.ties.first() {
            return Err(OracleError::NonUniqueClosestPoint {
                why: format!(
                    "P_m = {:?} on link {} and {:?} on link {} are both at distance {:.12} from the centre",
                    self.closest.position.0, self.closest.skeleton_link, t.position.0, t.skeleton_link, self.closest.distance
                ),
            });
        }
        let d = self.closest.distance;
        if d <= TIE_RTOL * self.obstacle.radius.max(1.0) {
            return Err(OracleError::NonUniqueClosestPoint {
                why: "the skeleton passes through the obstacle centre: the direction of ∇H is undefined".into(),
            });
        }
        Ok((self.closest.position - self.obstacle.center).scale(1.0 / d))
    }

    /// Linear Jacobian (3×n) of `P_m` held fixed on its link.
    pub fn closest_point_jacobian(&self, chain: &Chain, q: &[f64]) -> Result<Mat<f64>> {
        let j = point_jacobian(chain, q, self.closest.point)?;
        Ok(j.subrows(0, 3).to_owned())
    }

    /// The exact gradient `∇H = J_mᵀ u` (n-vector); an error at a tie or at `P_m = C`.
    pub fn gradient(&self, chain: &Chain, q: &[f64]) -> Result<Col<f64>> {
        let u = self.direction()?;
        let jm = self.closest_point_jacobian(chain, q)?;
        Ok(Col::from_fn(chain.dof(), |j| (0..3).map(|r| jm[(r, j)] * u[r]).sum()))
    }
}

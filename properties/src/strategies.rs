//! Strategies for random, well-posed robots and states.
//!
//! Numbers are drawn as integers and scaled (lengths in decimetres, angles in degrees),
//! so that shrinking moves towards short, round, simple robots instead of arbitrary
//! floats. Hypotheses of the theorems are enforced here, with the bounds stated:
//! - task Jacobians have full row rank with condition number `κ ≤` [`KAPPA_MAX`];
//! - the numerical rank of `J₂ P₁` is unambiguous: every singular value is either
//!   `≤ 1e-12 · s` (structurally zero) or `≥` [`RANK_GAP`]` · s`, with
//!   `s = max(‖J₁‖_F, ‖J₂‖_F)` the scale Task Priority measures rank against;
//! - clearance cases have a unique closest point, with the second-best *distinct*
//!   candidate farther by at least [`TIE_MARGIN`], and `‖P_m − C‖ ≥ 0.05`.

use faer::{Col, Mat};
use oracle::chain::{Chain, DhLink, Joint};
use oracle::clearance::{clearance, Obstacle};
use oracle::kinematics::{jacobian, point_jacobian, rows, LinkPoint};
use oracle::redundancy::frobenius;
use oracle::vec3::Vec3;
use proptest::prelude::*;
use std::ops::RangeInclusive;

pub mod exam;

/// Bound on the condition number of task Jacobians.
pub const KAPPA_MAX: f64 = 30.0;
/// Smallest non-zero singular value of `J₂ P₁`, relative to `‖J₂‖_F`.
pub const RANK_GAP: f64 = 1e-4;
/// Margin between the closest point and any other distinct candidate.
pub const TIE_MARGIN: f64 = 1e-3;

/// `k · unit` for an integer `k` in `range`.
pub fn scaled(range: RangeInclusive<i32>, unit: f64) -> impl Strategy<Value = f64> + Clone {
    range.prop_map(move |k| k as f64 * unit)
}

/// An angle in whole degrees, in radians.
pub fn degrees(range: RangeInclusive<i32>) -> impl Strategy<Value = f64> + Clone {
    range.prop_map(|k| (k as f64).to_radians())
}

/// A planar nR arm with link lengths in [0.3, 1.5] m.
pub fn planar_chain(n: RangeInclusive<usize>) -> impl Strategy<Value = Chain> + Clone {
    prop::collection::vec(scaled(3..=15, 0.1), n).prop_map(|l| Chain::planar(&l).expect("finite positive lengths"))
}

/// A spatial DH chain: α in {0, ±90°} or any whole degree, a and d in [0, 1] m, offsets in
/// whole degrees, a revolute joint with probability 4/5.
pub fn spatial_chain(n: RangeInclusive<usize>) -> impl Strategy<Value = Chain> + Clone {
    let alpha = prop_oneof![Just(0.0), Just(90f64.to_radians()), Just(-90f64.to_radians()), degrees(-180..=180)];
    let link = (prop::bool::weighted(0.8), alpha, scaled(0..=10, 0.1), scaled(0..=10, 0.1), degrees(-180..=180)).prop_map(
        |(revolute, alpha, a, d, theta)| {
            if revolute {
                DhLink::revolute(alpha, a, d, theta)
            } else {
                DhLink::prismatic(alpha, a, d, theta)
            }
        },
    );
    prop::collection::vec(link, n).prop_map(|l| Chain::new(l).expect("finite DH rows"))
}

/// A configuration: revolute joints in whole degrees, prismatic joints in [−0.5, 0.5] m.
pub fn configuration(chain: &Chain) -> impl Strategy<Value = Vec<f64>> + Clone {
    chain
        .links()
        .iter()
        .map(|l| match l.joint {
            Joint::Revolute => degrees(-180..=180).boxed(),
            Joint::Prismatic => scaled(-5..=5, 0.1).boxed(),
        })
        .collect::<Vec<_>>()
}

/// A chain at a configuration, with its positional task (planar: `x, y`; spatial: `x, y, z`).
#[derive(Clone, Debug)]
pub struct Arm {
    pub chain: Chain,
    pub q: Vec<f64>,
    /// Number of task rows taken from the linear Jacobian.
    pub task_rows: usize,
}

impl Arm {
    /// Task Jacobian of the end effector (`task_rows × n`).
    pub fn task_jacobian(&self) -> Mat<f64> {
        rows(&jacobian(&self.chain, &self.q).expect("valid arm"), 0..self.task_rows)
    }
    /// Task Jacobian of a point fixed on a link.
    pub fn point_jacobian(&self, point: LinkPoint) -> Mat<f64> {
        rows(&point_jacobian(&self.chain, &self.q, point).expect("valid point"), 0..self.task_rows)
    }
}

/// Condition number `σ_max/σ_min` of a full-row-rank matrix (∞ if rank deficient).
pub fn condition_number(j: &Mat<f64>) -> f64 {
    let s = j.singular_values().expect("svd converges");
    let (max, min) = (s[0], *s.last().expect("non-empty"));
    if s.len() < j.nrows() || min == 0.0 { f64::INFINITY } else { max / min }
}

/// A redundant arm (planar 3–6R with a 2-D task, or spatial 4–7 joints with a 3-D task)
/// whose task Jacobian has full row rank and `κ ≤ KAPPA_MAX`.
pub fn redundant_arm() -> impl Strategy<Value = Arm> {
    let planar = planar_chain(3..=6).prop_map(|c| (c, 2));
    let spatial = spatial_chain(4..=7).prop_map(|c| (c, 3));
    prop_oneof![planar, spatial]
        .prop_flat_map(|(chain, task_rows)| configuration(&chain).prop_map(move |q| Arm { chain: chain.clone(), q, task_rows }))
        .prop_filter("task Jacobian with κ ≤ KAPPA_MAX", |arm| condition_number(&arm.task_jacobian()) <= KAPPA_MAX)
}

/// A vector with entries in [−2, 2] (steps of 0.1).
pub fn vector(n: usize) -> impl Strategy<Value = Col<f64>> {
    prop::collection::vec(scaled(-20..=20, 0.1), n).prop_map(|v| Col::from_fn(v.len(), |i| v[i]))
}

/// Data for Projected Gradient: `J` (κ ≤ KAPPA_MAX), `v`, `α ∈ [0.1, 2]`, arbitrary `∇H`.
#[derive(Clone, Debug)]
pub struct PgCase {
    pub arm: Arm,
    pub j: Mat<f64>,
    pub v: Col<f64>,
    pub alpha: f64,
    pub grad: Col<f64>,
}

pub fn pg_case() -> impl Strategy<Value = PgCase> {
    redundant_arm().prop_flat_map(|arm| {
        let (m, n) = (arm.task_rows, arm.chain.dof());
        (vector(m), scaled(1..=20, 0.1), vector(n)).prop_map(move |(v, alpha, grad)| PgCase { j: arm.task_jacobian(), arm: arm.clone(), v, alpha, grad })
    })
}

/// Two tasks: the end effector (`J₁`, κ ≤ KAPPA_MAX) and a point on an intermediate link
/// (`J₂`), with `J₂ P₁` of unambiguous rank; `v₁`, `v₂`, `u`, `s`, `w` random.
#[derive(Clone, Debug)]
pub struct TpCase {
    pub arm: Arm,
    pub point: LinkPoint,
    pub j1: Mat<f64>,
    pub j2: Mat<f64>,
    pub v1: Col<f64>,
    pub v2: Col<f64>,
    /// Coefficients for a gradient `J₂ᵀ u + J₁ᵀ s` (the hypothesis of TP = PG).
    pub u: Col<f64>,
    pub s: Col<f64>,
    /// An arbitrary vector in joint space (a gradient without the hypothesis).
    pub w: Col<f64>,
    pub alpha: f64,
}

/// The scale against which the rank of `J₂ P₁` is measured: `max(‖J₁‖_F, ‖J₂‖_F)`.
pub fn rank_scale(j1: &Mat<f64>, j2: &Mat<f64>) -> f64 {
    frobenius(j1.as_ref()).max(frobenius(j2.as_ref())).max(1e-300)
}

fn unambiguous_rank(j2: &Mat<f64>, j1: &Mat<f64>) -> bool {
    let n = j1.ncols();
    let p1 = oracle::redundancy::pseudoinverse(j1.as_ref()).expect("full rank").null_projector();
    let b = j2 * &p1;
    let scale = rank_scale(j1, j2);
    b.singular_values().expect("svd").iter().all(|&s| s <= 1e-12 * scale || s >= RANK_GAP * scale) && n > 0
}

pub fn tp_case() -> impl Strategy<Value = TpCase> {
    redundant_arm()
        .prop_flat_map(|arm| {
            let (m, n) = (arm.task_rows, arm.chain.dof());
            let link = 1..n; // a point on links 1..n−1
            let local = (scaled(-10..=0, 0.1), scaled(-3..=3, 0.1), scaled(-3..=3, 0.1));
            (Just(arm), link, local, vector(m), vector(m), vector(m), vector(m), vector(n), scaled(1..=20, 0.1))
        })
        .prop_map(|(arm, link, (x, y, z), v1, v2, u, s, w, alpha)| {
            let local = if arm.task_rows == 2 { Vec3([x, 0.0, 0.0]) } else { Vec3([x, y, z]) };
            let point = LinkPoint { link, local };
            TpCase { j1: arm.task_jacobian(), j2: arm.point_jacobian(point), arm, point, v1, v2, u, s, w, alpha }
        })
        .prop_filter("J₂ P₁ of unambiguous numerical rank", |c| unambiguous_rank(&c.j2, &c.j1))
}

/// A planar arm and a circular obstacle with a unique closest point (see module doc).
#[derive(Clone, Debug)]
pub struct ClearanceCase {
    pub chain: Chain,
    pub q: Vec<f64>,
    pub obstacle: Obstacle,
}

/// Distance of the nearest candidate that is another material point than `P_m`, minus
/// the distance of `P_m`.
fn tie_gap(case: &ClearanceCase) -> f64 {
    let clr = clearance(&case.chain, &case.q, &case.obstacle).expect("valid case");
    clr.candidates
        .iter()
        .filter(|p| !clr.same_material_point(&case.chain, &case.q, p))
        .map(|p| p.distance - clr.closest.distance)
        .fold(f64::INFINITY, f64::min)
}

pub fn clearance_case() -> impl Strategy<Value = ClearanceCase> {
    planar_chain(2..=6)
        .prop_flat_map(|chain| {
            let q = configuration(&chain);
            let center = (scaled(-30..=30, 0.1), scaled(-30..=30, 0.1));
            (Just(chain), q, center, scaled(1..=10, 0.1))
        })
        .prop_map(|(chain, q, (x, y), r)| ClearanceCase { chain, q, obstacle: Obstacle::new(Vec3([x, y, 0.0]), r).expect("valid obstacle") })
        .prop_filter("unique closest point with a margin, away from the centre", |c| {
            let clr = clearance(&c.chain, &c.q, &c.obstacle).expect("valid case");
            clr.closest.distance >= 0.05 && tie_gap(c) >= TIE_MARGIN
        })
}

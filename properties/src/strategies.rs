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
use oracle::dynamics::{RigidBody, Robot};
use oracle::kinematics::{jacobian, point_jacobian, rows, LinkPoint};
use oracle::redundancy::frobenius;
use oracle::vec3::Vec3;
use proptest::prelude::*;
use std::ops::RangeInclusive;

pub mod exam;

/// Bound on the condition number of task Jacobians.
pub const KAPPA_MAX: f64 = 30.0;
/// Smallest non-zero singular value of `J₂ P₁`, relative to [`rank_scale`]
/// `max(‖J₁‖_F, ‖J₂‖_F)`.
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

/// A planar nR arm with link lengths in `[0.3, 1.5]` m.
pub fn planar_chain(n: RangeInclusive<usize>) -> impl Strategy<Value = Chain> + Clone {
    prop::collection::vec(scaled(3..=15, 0.1), n).prop_map(|l| Chain::planar(&l).expect("finite positive lengths"))
}

/// A spatial DH chain: α in `{0, ±90°}` or any whole degree, a and d in `[0, 1]` m, offsets in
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

/// A configuration: revolute joints in whole degrees, prismatic joints in `[−0.5, 0.5]` m.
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

/// Joint values for up to `max` joints, one of each kind per joint (a revolute angle in
/// whole degrees, a prismatic displacement in `[−0.5, 0.5]` m), drawn independently of the
/// chain: [`configuration_of`] picks the ones a chain uses.
///
/// Drawing them with `prop_flat_map(|chain| configuration(&chain))` instead makes
/// shrinking regenerate the inner values at every step of the outer one: a failing Task
/// Priority case then took ~46 000 shrink iterations (3 s in process, over a minute in
/// process mode) to reach a 3-joint input. With independent components each one shrinks by
/// bisection, in a few hundred iterations.
pub fn joint_values(max: usize) -> impl Strategy<Value = Vec<(f64, f64)>> + Clone {
    prop::collection::vec((degrees(-180..=180), scaled(-5..=5, 0.1)), max)
}

/// The configuration of `chain` from [`joint_values`] (at least `chain.dof()` of them).
pub fn configuration_of(chain: &Chain, values: &[(f64, f64)]) -> Vec<f64> {
    chain
        .links()
        .iter()
        .zip(values)
        .map(|(l, &(angle, displacement))| match l.joint {
            Joint::Revolute => angle,
            Joint::Prismatic => displacement,
        })
        .collect()
}

/// The first `n` entries of `v`.
fn truncated(v: &Col<f64>, n: usize) -> Col<f64> {
    Col::from_fn(n, |i| v[i])
}

/// A chain at a configuration, with its positional task (planar: `x, y`; spatial: `x, y, z`).
#[derive(Clone, Debug)]
pub struct Arm {
    /// The DH chain (n joints).
    pub chain: Chain,
    /// Its configuration (n entries: rad or m).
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
    (prop_oneof![planar, spatial], joint_values(7))
        .prop_map(|((chain, task_rows), values)| Arm { q: configuration_of(&chain, &values), chain, task_rows })
        .prop_filter("task Jacobian with κ ≤ KAPPA_MAX", |arm| condition_number(&arm.task_jacobian()) <= KAPPA_MAX)
}

/// A vector with entries in `[−2, 2]` (steps of 0.1).
pub fn vector(n: usize) -> impl Strategy<Value = Col<f64>> {
    prop::collection::vec(scaled(-20..=20, 0.1), n).prop_map(|v| Col::from_fn(v.len(), |i| v[i]))
}

/// Data for Projected Gradient: `J` (κ ≤ KAPPA_MAX), `v`, `α ∈ [0.1, 2]`, arbitrary `∇H`.
#[derive(Clone, Debug)]
pub struct PgCase {
    /// The arm whose end-effector task gives `j`.
    pub arm: Arm,
    /// `J`, the arm's task Jacobian (`m × n`, `m = task_rows`): full row rank, `κ ≤ 30`.
    pub j: Mat<f64>,
    /// `v`, the task velocity (m entries in `[−2, 2]`).
    pub v: Col<f64>,
    /// `α ∈ [0.1, 2]` (steps of 0.1).
    pub alpha: f64,
    /// `∇H` (n entries in `[−2, 2]`), any vector: not a clearance gradient.
    pub grad: Col<f64>,
}

/// A [`PgCase`]: a [`redundant_arm`] with its task Jacobian, `v` and `∇H` with entries in
/// `[−2, 2]` (steps of 0.1), `α ∈ [0.1, 2]`.
pub fn pg_case() -> impl Strategy<Value = PgCase> {
    (redundant_arm(), vector(3), scaled(1..=20, 0.1), vector(7)).prop_map(|(arm, v, alpha, grad)| {
        let (m, n) = (arm.task_rows, arm.chain.dof());
        PgCase { j: arm.task_jacobian(), v: truncated(&v, m), alpha, grad: truncated(&grad, n), arm }
    })
}

/// Two tasks: the end effector (`J₁`, κ ≤ KAPPA_MAX) and a point on an intermediate link
/// (`J₂`), with `J₂ P₁` of unambiguous rank; `v₁`, `v₂`, `u`, `s`, `w` random.
#[derive(Clone, Debug)]
pub struct TpCase {
    /// The arm: its end effector is task 1.
    pub arm: Arm,
    /// The point of task 2, on a link `1 … n−1`, at `(x, 0, 0)` (planar) or `(x, y, z)`
    /// (spatial) in the link's frame, `x ∈ [−1, 0]` m, `y, z ∈ [−0.3, 0.3]` m.
    pub point: LinkPoint,
    /// `J₁`, the end effector's task Jacobian (`m × n`): full row rank, `κ ≤ 30`.
    pub j1: Mat<f64>,
    /// `J₂`, the task Jacobian of `point` (`m × n`), with `J₂ P₁` of unambiguous rank.
    pub j2: Mat<f64>,
    /// `v₁` (m entries in `[−2, 2]`).
    pub v1: Col<f64>,
    /// `v₂` (m entries in `[−2, 2]`).
    pub v2: Col<f64>,
    /// Coefficients for a gradient `J₂ᵀ u + J₁ᵀ s` (the hypothesis of TP = PG); m entries
    /// in `[−2, 2]`.
    pub u: Col<f64>,
    /// The `s` of that gradient (m entries in `[−2, 2]`).
    pub s: Col<f64>,
    /// An arbitrary vector in joint space (a gradient without the hypothesis); n entries
    /// in `[−2, 2]`.
    pub w: Col<f64>,
    /// `α ∈ [0.1, 2]` (steps of 0.1).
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

/// A [`TpCase`]: a [`redundant_arm`], the task-2 point on a link drawn uniformly among
/// `1 … n−1`, vectors with entries in `[−2, 2]` (steps of 0.1), `α ∈ [0.1, 2]`; kept only
/// if every singular value of `J₂ P₁` is `≤ 1e-12 · s` or `≥ RANK_GAP · s`
/// (`s` = [`rank_scale`]).
pub fn tp_case() -> impl Strategy<Value = TpCase> {
    let local = (scaled(-10..=0, 0.1), scaled(-3..=3, 0.1), scaled(-3..=3, 0.1));
    (redundant_arm(), 0..60usize, local, (vector(3), vector(3), vector(3), vector(3)), vector(7), scaled(1..=20, 0.1))
        .prop_map(|(arm, k, (x, y, z), (v1, v2, u, s), w, alpha)| {
            let (m, n) = (arm.task_rows, arm.chain.dof());
            // A point on links 1..n−1, uniformly (60 is a multiple of every n − 1 ≤ 6); the
            // draw shrinks towards link 1.
            let link = 1 + k % (n - 1);
            let local = if m == 2 { Vec3([x, 0.0, 0.0]) } else { Vec3([x, y, z]) };
            let point = LinkPoint { link, local };
            let (v1, v2, u, s, w) = (truncated(&v1, m), truncated(&v2, m), truncated(&u, m), truncated(&s, m), truncated(&w, n));
            TpCase { j1: arm.task_jacobian(), j2: arm.point_jacobian(point), arm, point, v1, v2, u, s, w, alpha }
        })
        .prop_filter("J₂ P₁ of unambiguous numerical rank", |c| unambiguous_rank(&c.j2, &c.j1))
}

/// A chain, its configuration and an obstacle with a unique closest point (see module doc).
#[derive(Clone, Debug)]
pub struct ClearanceCase {
    /// The chain (n joints): planar nR or spatial R/P.
    pub chain: Chain,
    /// Its configuration (n entries: rad or m).
    pub q: Vec<f64>,
    /// The obstacle (centre `C` in the base frame, radius `r`; `C_z = 0` for a planar arm).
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

/// A planar 2R–6R arm (links in `[0.3, 1.5]` m) and a circle: centre in `[−3, 3]²` m, radius
/// in `[0.1, 1]` m (steps of 0.1 m), with a unique closest point (see the module doc).
pub fn clearance_case() -> impl Strategy<Value = ClearanceCase> {
    let center = (scaled(-30..=30, 0.1), scaled(-30..=30, 0.1), Just(0.0));
    well_posed_clearance(planar_chain(2..=6), center)
}

/// A spatial 1–6-joint chain with revolute and prismatic joints ([`spatial_chain`], so
/// links have knees `K_i ≠ O_{i−1}` and prismatic joints change their lengths) and a sphere:
/// centre in `[−2, 2]³` m, radius in `[0.1, 1]` m, with a unique closest point (the graded
/// `clearance_spatial_*` checks; the others use the exam's planar arms). Prismatic offsets `d_i + q_i` are multiples of 0.1 m, so an axis piece has length exactly
/// zero (a kink, filtered out as a tie) or at least 0.1 m: no kink lies within the
/// finite-difference step.
pub fn spatial_clearance_case() -> impl Strategy<Value = ClearanceCase> {
    let center = (scaled(-20..=20, 0.1), scaled(-20..=20, 0.1), scaled(-20..=20, 0.1));
    well_posed_clearance(spatial_chain(1..=6), center)
}

fn well_posed_clearance(chain: impl Strategy<Value = Chain>, center: impl Strategy<Value = (f64, f64, f64)>) -> impl Strategy<Value = ClearanceCase> {
    (chain, joint_values(6), center, scaled(1..=10, 0.1))
        .prop_map(|(chain, values, (x, y, z), r)| ClearanceCase { q: configuration_of(&chain, &values), chain, obstacle: Obstacle::new(Vec3([x, y, z]), r).expect("valid obstacle") })
        .prop_filter("unique closest point with a margin, away from the centre", |c| {
            let clr = clearance(&c.chain, &c.q, &c.obstacle).expect("valid case");
            clr.closest.distance >= 0.05 && tie_gap(c) >= TIE_MARGIN
        })
}

// ---------------------------------------------------------------------------------------
// Random robots for the dynamics theorems.
//
// Bounds (SI units), all drawn as integers and scaled:
// - chains: [`spatial_chain`] with 1 to 7 joints (revolute with probability 4/5);
// - bodies: mass in [0.5, 5] kg (steps of 0.5 kg); centre of mass in [−0.3, 0.3]³ m (cm);
//   barycentric inertia `R diag(I₁, I₂, I₃) Rᵀ` of a homogeneous box with sides in
//   [0.05, 0.5] m (cm), so `I_a + I_b − I_c = m s_c²/6 > 0` (triangle inequality strict)
//   and every principal moment is `≥ m (0.05² + 0.05²)/12 ≈ 2·10⁻⁴ kg·m²`; `R = R_z R_y R_x`
//   of three whole-degree angles;
// - gravity: `[0, 0, −9.81]` or any vector in [−10, 10]³ m/s² (steps of 0.1);
// - state: `q` as in [`configuration`], `q̇ ∈ [−2, 2]ⁿ`, `q̈ ∈ [−5, 5]ⁿ` (steps of 0.1,
//   rad or m per second and per second²);
// - wrench: force in [−20, 20]³ N (steps of 0.5), moment in [−5, 5]³ N·m (steps of 0.1).
//
// Shrinking drops joints and moves each number towards zero or its smallest magnitude:
// towards few joints with short DH rows, light bodies (0.5 kg, centre of mass at the frame
// origin, 5 cm cubes aligned with the frame), vertical gravity and the rest state.
// ---------------------------------------------------------------------------------------

/// The standard gravity of the exam, base frame.
pub const VERTICAL_GRAVITY: [f64; 3] = [0.0, 0.0, -9.81];

/// `R_z(z) R_y(y) R_x(x)`.
fn rotation_zyx(z: f64, y: f64, x: f64) -> [[f64; 3]; 3] {
    let (sz, cz) = z.sin_cos();
    let (sy, cy) = y.sin_cos();
    let (sx, cx) = x.sin_cos();
    [
        [cz * cy, cz * sy * sx - sz * cx, cz * sy * cx + sz * sx],
        [sz * cy, sz * sy * sx + cz * cx, sz * sy * cx - cz * sx],
        [-sy, cy * sx, cy * cx],
    ]
}

/// The barycentric inertia `R diag(d) Rᵀ`, exactly symmetric (upper triangle mirrored).
fn rotated_inertia(r: &[[f64; 3]; 3], d: [f64; 3]) -> [[f64; 3]; 3] {
    let mut out = [[0.0; 3]; 3];
    for j in 0..3 {
        for k in j..3 {
            let x: f64 = (0..3).map(|l| r[j][l] * d[l] * r[k][l]).sum();
            out[j][k] = x;
            out[k][j] = x;
        }
    }
    out
}

/// A physically valid rigid body: a homogeneous box of mass `[0.5, 5]` kg (steps of 0.5),
/// sides in `[0.05, 0.5]` m and orientation `R_z R_y R_x` of whole-degree angles, with its
/// centre of mass anywhere in `[−0.3, 0.3]³` m of its frame (steps of 1 cm): the triangle
/// inequality holds strictly, every principal moment `≥ 2·10⁻⁴` kg·m².
pub fn rigid_body() -> impl Strategy<Value = RigidBody> + Clone {
    let cm = scaled(-30..=30, 0.01);
    let side = scaled(5..=50, 0.01);
    let angle = degrees(-180..=180);
    (
        scaled(1..=10, 0.5),
        [cm.clone(), cm.clone(), cm],
        [side.clone(), side.clone(), side],
        [angle.clone(), angle.clone(), angle],
    )
        .prop_map(|(mass, com, [a, b, c], [z, y, x])| {
            let box_moments = [mass * (b * b + c * c) / 12.0, mass * (a * a + c * c) / 12.0, mass * (a * a + b * b) / 12.0];
            RigidBody { mass, com, inertia: rotated_inertia(&rotation_zyx(z, y, x), box_moments) }
        })
}

/// Gravity: [`VERTICAL_GRAVITY`] or any vector in `[−10, 10]³` m/s² (steps of 0.1).
pub fn gravity() -> impl Strategy<Value = [f64; 3]> + Clone {
    let component = scaled(-100..=100, 0.1);
    prop_oneof![Just(VERTICAL_GRAVITY), [component.clone(), component.clone(), component]]
}

/// An end-effector wrench `(f_e, μ_e)`: force in `[−20, 20]³` N (steps of 0.5), moment in
/// `[−5, 5]³` N·m (steps of 0.1).
pub fn wrench() -> impl Strategy<Value = [f64; 6]> + Clone {
    let (f, m) = (scaled(-40..=40, 0.5), scaled(-50..=50, 0.1));
    [f.clone(), f.clone(), f, m.clone(), m.clone(), m]
}

/// A random robot (1–7 joints, physically valid bodies, gravity) at a random state, with a
/// random end-effector wrench; bounds at [`robot_case`].
#[derive(Clone, Debug)]
pub struct RobotCase {
    /// The robot: a [`spatial_chain`] of 1–7 joints, [`rigid_body`] links, [`gravity`].
    pub robot: Robot,
    /// `q` as in [`configuration`] (whole degrees in `[−180°, 180°]`, or `[−0.5, 0.5]` m).
    pub q: Vec<f64>,
    /// `q̇ ∈ [−2, 2]ⁿ`.
    pub dq: Vec<f64>,
    /// `q̈ ∈ [−5, 5]ⁿ`.
    pub ddq: Vec<f64>,
    /// `F_e = (f_e, μ_e)`, base frame, moment about `O_n` (the contract's convention).
    pub wrench: [f64; 6],
}

/// What is drawn for one joint: its DH row (the distribution of [`spatial_chain`]), its
/// body, both candidates for `q_i` (whole degrees if revolute, `[−0.5, 0.5]` m if prismatic,
/// as in [`configuration`]), `q̇_i` and `q̈_i`. One vector of these per robot (no flat map)
/// lets shrinking drop joints and simplify each joint independently.
type JointDraw = (DhLink, RigidBody, f64, f64, f64, f64);

fn joint_draw() -> impl Strategy<Value = JointDraw> + Clone {
    let link = spatial_chain(1..=1).prop_map(|c| c.links()[0]);
    (link, rigid_body(), degrees(-180..=180), scaled(-5..=5, 0.1), scaled(-20..=20, 0.1), scaled(-50..=50, 0.1))
}

fn assemble(joints: &[JointDraw], g: [f64; 3], wrench: [f64; 6]) -> RobotCase {
    let chain = Chain::new(joints.iter().map(|j| j.0).collect()).expect("finite DH rows");
    let bodies = joints.iter().map(|j| j.1).collect();
    let q = joints
        .iter()
        .map(|j| match j.0.joint {
            Joint::Revolute => j.2,
            Joint::Prismatic => j.3,
        })
        .collect();
    RobotCase {
        robot: Robot::new(chain, bodies, g).expect("box bodies are physically valid"),
        q,
        dq: joints.iter().map(|j| j.4).collect(),
        ddq: joints.iter().map(|j| j.5).collect(),
        wrench,
    }
}

/// A [`RobotCase`]: 1–7 joints, each a [`spatial_chain`] row (revolute with probability
/// 4/5) with a [`rigid_body`] (mass in `[0.5, 5]` kg, centre of mass in `[−0.3, 0.3]³` m,
/// box inertia with a strict triangle inequality); [`gravity`]; `q` as in
/// [`configuration`], `q̇ ∈ [−2, 2]ⁿ`, `q̈ ∈ [−5, 5]ⁿ` (steps of 0.1); a [`wrench`]. Shrinks
/// towards few joints, light small bodies with the centre of mass at the frame origin,
/// vertical gravity and the rest state.
pub fn robot_case() -> impl Strategy<Value = RobotCase> {
    (prop::collection::vec(joint_draw(), 1..=7), gravity(), wrench()).prop_map(|(joints, g, w)| assemble(&joints, g, w))
}

/// A smooth joint effort `τ(t) = G a(t)`, `a_i(t) = k_i sin(ω_i t + φ_i)`: accelerations
/// `a(t)` shaped by a constant gain `G` (n×n).
#[derive(Clone, Debug)]
pub struct SmoothTorque {
    /// `G`, by rows.
    pub gain: Vec<Vec<f64>>,
    /// `k_i` (rad/s² or m/s²).
    pub amplitude: Vec<f64>,
    /// `ω_i` (rad/s).
    pub frequency: Vec<f64>,
    /// `φ_i` (rad).
    pub phase: Vec<f64>,
}

impl SmoothTorque {
    /// `τ(t)`.
    pub fn at(&self, t: f64) -> Vec<f64> {
        let a: Vec<f64> = (0..self.amplitude.len()).map(|i| self.amplitude[i] * (self.frequency[i] * t + self.phase[i]).sin()).collect();
        self.gain.iter().map(|row| row.iter().zip(&a).map(|(g, a)| g * a).sum()).collect()
    }
}

/// A robot, its initial state (`q`, `q̇` of the case) and a smooth effort with gain
/// `G = M(q₀)` (the oracle's), so that it causes accelerations of order `k` on every robot
/// however its inertia is distributed: `k_i ∈ [−2, 2]` (steps of 0.1), `ω_i ∈ [1, 10]` rad/s
/// (integers), `φ_i` whole degrees.
#[derive(Clone, Debug)]
pub struct EnergyCase {
    /// The robot and its initial state `(q, q̇)` (its `q̈` and wrench are not used).
    pub case: RobotCase,
    /// The effort `τ(t)`.
    pub torque: SmoothTorque,
}

/// An [`EnergyCase`]: a robot and state distributed as in [`robot_case`], and a
/// [`SmoothTorque`] with `G = M(q₀)`, `k_i ∈ [−2, 2]`, `ω_i ∈ [1, 10]` rad/s, `φ_i` in whole
/// degrees.
pub fn energy_case() -> impl Strategy<Value = EnergyCase> {
    let torque = (scaled(-20..=20, 0.1), scaled(1..=10, 1.0), degrees(-180..=180));
    (prop::collection::vec((joint_draw(), torque), 1..=7), gravity(), wrench()).prop_map(|(joints, g, w)| {
        let draws: Vec<JointDraw> = joints.iter().map(|j| j.0).collect();
        let case = assemble(&draws, g, w);
        let n = case.robot.dof();
        let m = oracle::dynamics::inertia_matrix(&case.robot, &case.q).expect("valid case");
        let torque = SmoothTorque {
            gain: (0..n).map(|i| (0..n).map(|j| m[(i, j)]).collect()).collect(),
            amplitude: joints.iter().map(|j| j.1 .0).collect(),
            frequency: joints.iter().map(|j| j.1 .1).collect(),
            phase: joints.iter().map(|j| j.1 .2).collect(),
        };
        EnergyCase { case, torque }
    })
}

/// Probability that a case of [`power_case`] or [`free_motion_case`] starts at rest
/// (`q̇ = 0`), and that a [`power_case`]'s effort is zero.
pub const SPECIAL_CASE_PROBABILITY: f64 = 0.25;

/// The robot case of `joints`, at rest when `at_rest`.
fn assemble_sometimes_at_rest(joints: &[JointDraw], g: [f64; 3], wrench: [f64; 6], at_rest: bool) -> RobotCase {
    let mut case = assemble(joints, g, wrench);
    if at_rest {
        case.dq.iter_mut().for_each(|v| *v = 0.0);
    }
    case
}

/// A [`RobotCase`] distributed as in [`robot_case`], except that it is at rest (`q̇ = 0`)
/// with probability [`SPECIAL_CASE_PROBABILITY`]: the start of a free motion.
pub fn free_motion_case() -> impl Strategy<Value = RobotCase> {
    (prop::collection::vec(joint_draw(), 1..=7), gravity(), wrench(), prop::bool::weighted(SPECIAL_CASE_PROBABILITY))
        .prop_map(|(joints, g, w, at_rest)| assemble_sometimes_at_rest(&joints, g, w, at_rest))
}

/// A robot at a state and a joint effort at that instant, for the power balance.
#[derive(Clone, Debug)]
pub struct PowerCase {
    /// The robot and its state `(q, q̇)` (its `q̈` and wrench are not used).
    pub case: RobotCase,
    /// The effort `τ = M(q) a` (the oracle's `M`), or `0`.
    pub tau: Vec<f64>,
}

/// A [`PowerCase`]: a robot and state distributed as in [`free_motion_case`] (at rest with
/// probability [`SPECIAL_CASE_PROBABILITY`]) and an effort `τ = M(q) a` with
/// `a_i ∈ [−2, 2]` (steps of 0.1; accelerations of that order on every robot however its
/// inertia is distributed), or `τ = 0` with probability [`SPECIAL_CASE_PROBABILITY`].
pub fn power_case() -> impl Strategy<Value = PowerCase> {
    let joints = prop::collection::vec((joint_draw(), scaled(-20..=20, 0.1)), 1..=7);
    let special = (prop::bool::weighted(SPECIAL_CASE_PROBABILITY), prop::bool::weighted(SPECIAL_CASE_PROBABILITY));
    (joints, gravity(), wrench(), special).prop_map(|(joints, g, w, (at_rest, free))| {
        let draws: Vec<JointDraw> = joints.iter().map(|j| j.0).collect();
        let case = assemble_sometimes_at_rest(&draws, g, w, at_rest);
        let n = case.robot.dof();
        let tau = if free {
            vec![0.0; n]
        } else {
            let m = oracle::dynamics::inertia_matrix(&case.robot, &case.q).expect("valid case");
            (0..n).map(|i| (0..n).map(|j| m[(i, j)] * joints[j].1).sum()).collect()
        };
        PowerCase { case, tau }
    })
}

//! Exercise 1: Projected Gradient and Task Priority for a planar nR arm near a circular
//! obstacle, computed from a fixture by the general DH, clearance and redundancy code.
//!
//! The exam's `nablaH = 0.5*Jm'*(pm−C)/norm(pm−C)` is half the exact gradient of
//! `H = ‖P_m − C‖ − r`. The oracle keeps `∇H` exact ([`crate::clearance`]) and treats the ½
//! as the exercise's step scaling, the fixture value `gradient_scale`: the PG step is
//! `α₁ · gradient_scale · ∇H`.
//!
//! # Accepted ranges
//! Link lengths `1e-3 ≤ l_i ≤ 1e3` m; `|C_x|, |C_y| ≤ 1e6` m, `0 ≤ r ≤ 1e6` m;
//! `|v_e,k| ≤ 1e6` m/s; `|α₁|, |α₂|, |gradient_scale| ≤ 1e6`. Within them every answer is
//! finite, the clearance tolerances (relative to the distance) stay below a millimetre, and
//! [`solve`] certifies `J_e q̇ = v_e` for PG and both TP commands to round-off; outside them
//! the fixture is refused with [`OracleError::OutOfRange`].
//!
//! # Contact
//! `H ≤ 0` is reported ([`Ex1Solution::contact`], the `contact` answer). `∇H = J_mᵀu` still
//! points away from the centre through `P_m` and PG and TP stay well defined, but the
//! clearance task becomes one of escape.

use super::answers::{number, Answers};
use super::fixture::Angle;
use crate::chain::Chain;
use crate::clearance::{clearance, Obstacle};
use crate::error::{ensure_finite, ensure_len, ensure_range, OracleError, Result};
use crate::kinematics::{forward_kinematics, jacobian, rows};
use crate::redundancy::{projected_gradient, pseudoinverse_scaled, task_priority_two, RankPolicy};
use crate::vec3::Vec3;
use faer::{Col, Mat};
use serde::{Deserialize, Serialize};

/// The data of Exercise 1 (see `fixtures/ex1.toml`).
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Ex1Fixture {
    /// `[robot]`: the planar arm.
    pub robot: PlanarRobot,
    /// `[obstacle]`: the circle `𝒪`.
    pub obstacle: CircleObstacle,
    /// `[task]`: configuration, end-effector velocity and gains.
    pub task: Ex1Task,
}

/// The planar nR arm of Exercise 1 (the exam's: three unit links), as [`Chain::planar`].
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct PlanarRobot {
    /// Link lengths `l_1 … l_n` (m), each in `[1e-3, 1e3]`.
    pub link_lengths: Vec<f64>,
}

/// The circular obstacle `𝒪` in the plane of the arm (the exam's: `C = (0, 2)`, `r = 0.5`).
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct CircleObstacle {
    /// Centre `C = (x, y)` (m), `|x|, |y| ≤ 1e6`.
    pub center: Vec<f64>,
    /// Radius `r` (m), `0 ≤ r ≤ 1e6`.
    pub radius: f64,
}

/// The configuration, the primary task and the gains of items i) and ii).
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Ex1Task {
    /// Configuration `q₀` (rad, or `"pi/2"`; the exam's `(0, π/2, −π/2)`), one per link.
    pub q0: Vec<Angle>,
    /// Desired end-effector velocity `v_e = (ẋ, ẏ)` (m/s), `|ẋ|, |ẏ| ≤ 1e6`.
    pub ve: Vec<f64>,
    /// PG step `α₁` (the MATLAB `alfa1`) in `q̇ = J_e# v_e + α₁ P_e (gradient_scale · ∇H)`,
    /// `|α₁| ≤ 1e6`.
    pub alpha1: f64,
    /// Case B gain `α₂` in `v_m,B = α₂ (1 − r/‖P_m − C‖)(P_m − C)`, `|α₂| ≤ 1e6`.
    pub alpha2: f64,
    /// Scaling of the exact `∇H` in the PG step: the exam's ½ on
    /// `nablaH = 0.5·J_mᵀ(P_m − C)/‖P_m − C‖` (README, "Gradient scaling"),
    /// `|gradient_scale| ≤ 1e6`.
    pub gradient_scale: f64,
}

impl Ex1Fixture {
    /// Reads `fixtures/ex1.toml`-style text.
    pub fn from_toml(what: &str, text: &str) -> Result<Self> {
        let f: Ex1Fixture = super::fixture::parse_toml(what, text)?;
        f.validate()?;
        Ok(f)
    }

    /// The exam's own data.
    pub fn exam() -> Result<Self> {
        let (what, text) = super::fixture::Source::Exam.read("ex1.toml")?;
        Self::from_toml(&what, &text)
    }

    /// `q₀` in radians.
    pub fn q0(&self) -> Vec<f64> {
        self.task.q0.iter().map(|a| a.0).collect()
    }

    /// Checks shapes, finiteness and physical sense.
    pub fn validate(&self) -> Result<()> {
        let n = self.robot.link_lengths.len();
        if n < 3 {
            return Err(OracleError::Shape {
                what: "robot.link_lengths".into(),
                expected: "at least 3 links (a planar position task needs n > 2 for redundancy)".into(),
                got: n.to_string(),
            });
        }
        ensure_finite("robot.link_lengths", &self.robot.link_lengths)?;
        if let Some(l) = self.robot.link_lengths.iter().find(|l| **l <= 0.0) {
            return Err(OracleError::Physical { what: "robot.link_lengths".into(), why: format!("a link length must be positive, got {l}") });
        }
        ensure_len("task.q0", n, self.task.q0.len())?;
        ensure_finite("task.q0", &self.q0())?;
        ensure_len("obstacle.center", 2, self.obstacle.center.len())?;
        ensure_finite("obstacle.center", &self.obstacle.center)?;
        ensure_len("task.ve", 2, self.task.ve.len())?;
        ensure_finite("task.ve", &self.task.ve)?;
        ensure_finite("task.alpha1, alpha2, gradient_scale", &[self.task.alpha1, self.task.alpha2, self.task.gradient_scale])?;
        ensure_finite("obstacle.radius", &[self.obstacle.radius])?;
        if self.obstacle.radius < 0.0 {
            return Err(OracleError::Physical { what: "obstacle.radius".into(), why: "negative radius".into() });
        }
        // The accepted ranges (module documentation).
        ensure_range("robot.link_lengths", &self.robot.link_lengths, 1e-3, 1e3, "m")?;
        ensure_range("obstacle.center", &self.obstacle.center, 0.0, 1e6, "m")?;
        ensure_range("obstacle.radius", &[self.obstacle.radius], 0.0, 1e6, "m")?;
        ensure_range("task.ve", &self.task.ve, 0.0, 1e6, "m/s")?;
        for (what, x) in [("task.alpha1", self.task.alpha1), ("task.alpha2", self.task.alpha2), ("task.gradient_scale", self.task.gradient_scale)] {
            ensure_range(what, &[x], 0.0, 1e6, "")?;
        }
        Ok(())
    }
}

/// Every quantity the official MATLAB prints, plus the facts that answer item ii).
#[derive(Clone, Debug)]
pub struct Ex1Solution {
    /// Configuration `q₀` (rad).
    pub q0: Vec<f64>,
    /// End-effector position `P_e = (x, y)` (m), base frame.
    pub pe: Col<f64>,
    /// Closest robot point `P_m` on the skeleton (m; the exam's `(1, 1)`).
    pub pm: Col<f64>,
    /// Closest obstacle point `O_m = C + r (P_m − C)/‖P_m − C‖` (m).
    pub om: Col<f64>,
    /// Link (1-based) whose skeleton holds `P_m`.
    pub pm_link: usize,
    /// End-effector Jacobian `J_e` (`2×n`, rows `x, y`).
    pub je: Mat<f64>,
    /// Jacobian `J_m` (`2×n`, rows `x, y`) of `P_m` held fixed on its link: zero columns
    /// after that link.
    pub jm: Mat<f64>,
    /// Clearance `H = ‖P_m − C‖ − r` (m; the exam's `√2 − ½`).
    pub clearance: f64,
    /// The radius `r` (for the contact note).
    pub radius: f64,
    /// `H ≤ 0`: the skeleton touches or penetrates the obstacle.
    pub contact: bool,
    /// Exact `∇H = J_mᵀ (P_m − C)/‖P_m − C‖`.
    pub grad_h: Col<f64>,
    /// The exam's `nablaH = gradient_scale · ∇H`.
    pub nabla_h: Col<f64>,
    /// Pseudoinverse `J_e#` (`n×2`).
    pub je_pinv: Mat<f64>,
    /// `q̇_PG = J_e# v_e + α₁ P_e nablaH` (rad/s).
    pub dq_pg: Col<f64>,
    /// `J_e q̇_PG` (m/s; equals `v_e`).
    pub ve_check_pg: Col<f64>,
    /// `v_m = J_m q̇_PG` (m/s), also the second-task velocity of case A.
    pub vm: Col<f64>,
    /// Null-space projector `P_e = I − J_e# J_e` (`n×n`).
    pub pe_projector: Mat<f64>,
    /// `q̇_TP,A`: Task Priority with `v₂ = v_m` (rad/s).
    pub dq_tp_a: Col<f64>,
    /// `J_e q̇_TP,A` (m/s).
    pub ve_check_a: Col<f64>,
    /// `J_m q̇_TP,A` (m/s).
    pub vm_check_a: Col<f64>,
    /// Case B second-task velocity `v_m,B = α₂ (1 − r/‖P_m − C‖)(P_m − C)` (m/s).
    pub vm_b: Col<f64>,
    /// `q̇_TP,B`: Task Priority with `v₂ = v_m,B` (rad/s).
    pub dq_tp_b: Col<f64>,
    /// `J_e q̇_TP,B` (m/s).
    pub ve_check_b: Col<f64>,
    /// `J_m q̇_TP,B` (m/s).
    pub vm_check_b: Col<f64>,
    /// Second-task residual `v_m,B − J_m q̇_TP,B` (m/s).
    pub vm_error_b: Col<f64>,
    /// Rank of `J_m P_e`.
    pub rank_jm_pe: usize,
    /// `‖(I − B#B) P_e ∇H‖` with `B = J_m P_e`: zero iff TP with `v_m = J_m q̇_PG` returns `q̇_PG`.
    pub hypothesis_residual: f64,
    /// Cosine of the angle between `q̇_TP,A` and `q̇_PG`.
    pub cos_a: f64,
    /// Cosine of the angle between `q̇_TP,B` and `q̇_PG`.
    pub cos_b: f64,
    /// `‖q̇_TP,A − q̇_PG‖` (rad/s).
    pub diff_a: f64,
    /// `‖q̇_TP,B − q̇_PG‖` (rad/s).
    pub diff_b: f64,
    /// Least-squares residual of the second task in case B over all `q̇` with `J_e q̇ = v_e`
    /// (computed from the optimality conditions independently of the TP formula).
    pub optimal_residual_b: f64,
}

fn col(v: &[f64]) -> Col<f64> {
    Col::from_fn(v.len(), |i| v[i])
}

fn planar(p: Vec3<f64>) -> Col<f64> {
    col(&p.0[..2])
}

fn cosine(a: &Col<f64>, b: &Col<f64>) -> f64 {
    let dot: f64 = a.iter().zip(b.iter()).map(|(x, y)| x * y).sum();
    dot / (a.norm_l2() * b.norm_l2())
}

/// `J q̇ = v` to round-off of the quantities involved: `‖J q̇ − v‖ ≤ 1e-9 (‖v‖ + ‖J‖_F ‖q̇‖)`,
/// else [`OracleError::Numerical`] (a command that does not realise its task is never printed).
fn realises_primary_task(what: &str, j: &Mat<f64>, qdot: &Col<f64>, v: &Col<f64>) -> Result<()> {
    let residual = (j * qdot - v).norm_l2();
    let bound = 1e-9 * (v.norm_l2() + crate::redundancy::frobenius(j.as_ref()) * qdot.norm_l2());
    if residual <= bound {
        Ok(())
    } else {
        Err(OracleError::Numerical { what: what.into(), why: format!("‖J_e q̇ − v_e‖ = {residual:e} exceeds its round-off bound {bound:e}") })
    }
}

/// Solves Exercise 1 for the fixture.
pub fn solve(f: &Ex1Fixture) -> Result<Ex1Solution> {
    f.validate()?;
    let policy = RankPolicy::default();
    let chain = Chain::planar(&f.robot.link_lengths)?;
    let q0 = f.q0();
    let frames = forward_kinematics(&chain, &q0)?;
    let c = Vec3([f.obstacle.center[0], f.obstacle.center[1], 0.0]);
    let r = f.obstacle.radius;
    // P_m, its uniqueness and ∇H depend on the centre alone (argmin ‖p − C‖ − r =
    // argmin ‖p − C‖), so the closest point is sought to C itself: the test "P_m = C" of
    // `Clearance::direction` then uses the tolerance of the positions, not one that grows
    // with r. The radius enters as H = ‖P_m − C‖ − r and O_m = C + r u.
    let clr = clearance(&chain, &q0, &Obstacle::new(c, 0.0)?)?;
    let u = clr.direction()?;
    let grad_h = clr.gradient(&chain, &q0)?;
    let h = clr.clearance - r;
    let je = rows(&jacobian(&chain, &q0)?, 0..2);
    let jm = rows(&clr.closest_point_jacobian(&chain, &q0)?, 0..2);
    let nabla_h = &grad_h * faer::Scale(f.task.gradient_scale);
    let ve = col(&f.task.ve);

    let pg = projected_gradient(je.as_ref(), &ve, f.task.alpha1, &nabla_h, policy)?;
    let dq_pg = pg.qdot.clone();
    let vm = &jm * &dq_pg;

    let tp_a = task_priority_two(je.as_ref(), &ve, jm.as_ref(), &vm, policy)?;
    let dq_tp_a = tp_a.qdot.clone();

    let d = clr.closest.position - c;
    let d2 = planar(d);
    let vm_b = &d2 * faer::Scale(f.task.alpha2 * (1.0 - r / d.norm()));
    let tp_b = task_priority_two(je.as_ref(), &ve, jm.as_ref(), &vm_b, policy)?;
    let dq_tp_b = tp_b.qdot.clone();
    let vm_check_b = &jm * &dq_tp_b;

    // Hypothesis of "TP = PG": P_e ∇H in the row space of B = J_m P_e.
    let b = &jm * &pg.projector;
    let b_pinv = pseudoinverse_scaled("J_m P_e", b.as_ref(), crate::redundancy::frobenius(jm.as_ref()).max(crate::redundancy::frobenius(je.as_ref())), policy)?;
    let pe_grad = &pg.projector * &nabla_h;
    let hyp = &pe_grad - &b_pinv.row_basis * (b_pinv.row_basis.transpose() * &pe_grad);

    // Least-squares optimum of task 2 under task 1, from the optimality conditions:
    // q̇ = J_e# v_e + P_e z, minimise ‖e − B z‖ with e = v_B − J_m J_e# v_e; the optimal
    // residual is the component of e orthogonal to range(B), i.e. e − U_r U_rᵀ e.
    let residual = &vm_b - &jm * &pg.task_term;
    let range_b = &b * &b_pinv.matrix; // orthogonal projector onto range(B)
    let optimal_residual_b = (&residual - &range_b * &residual).norm_l2();

    for (what, qdot) in [("q̇_PG", &dq_pg), ("q̇_TP,A", &dq_tp_a), ("q̇_TP,B", &dq_tp_b)] {
        realises_primary_task(what, &je, qdot, &ve)?;
    }

    Ok(Ex1Solution {
        q0: q0.clone(),
        pe: planar(frames[frames.len() - 1].pos),
        pm: planar(clr.closest.position),
        om: planar(c + u.scale(r)),
        pm_link: clr.closest.skeleton_link,
        clearance: h,
        radius: r,
        contact: h <= 0.0,
        ve_check_pg: &je * &dq_pg,
        ve_check_a: &je * &dq_tp_a,
        vm_check_a: &jm * &dq_tp_a,
        ve_check_b: &je * &dq_tp_b,
        vm_error_b: &vm_b - &vm_check_b,
        vm_check_b,
        rank_jm_pe: b_pinv.rank,
        hypothesis_residual: hyp.norm_l2(),
        cos_a: cosine(&dq_tp_a, &dq_pg),
        cos_b: cosine(&dq_tp_b, &dq_pg),
        diff_a: (&dq_tp_a - &dq_pg).norm_l2(),
        diff_b: (&dq_tp_b - &dq_pg).norm_l2(),
        optimal_residual_b,
        je_pinv: pg.pinv.matrix.clone(),
        pe_projector: pg.projector.clone(),
        grad_h,
        nabla_h,
        je,
        jm,
        dq_pg,
        vm,
        dq_tp_a,
        vm_b,
        dq_tp_b,
    })
}

/// `x` in scientific notation, or "0 (round-off)" up to `1e-12 · scale`.
fn small(x: f64, scale: f64) -> String {
    if x.abs() <= 1e-12 * scale { "0 (round-off)".into() } else { format!("{x:.3e}") }
}

/// Relative tolerance for "equal" in the answers to item ii).
pub const SAME_TOL: f64 = 1e-9;

impl Ex1Solution {
    /// The contact note: what `H ≤ 0` means for `∇H`, PG and TP (`None` when `H > 0`).
    pub fn contact_note(&self) -> Option<String> {
        if !self.contact {
            return None;
        }
        let h = self.clearance;
        let (how, relation) = if h < 0.0 { (format!("penetrates the obstacle (H = {} < 0)", number(h)), "<") } else { ("touches the obstacle (H = 0)".to_string(), "=") };
        Some(format!(
            "The skeleton {how}: ‖P_m − C‖ = {} {relation} r = {}, and O_m = C + r u is where the ray from the centre C through P_m leaves the obstacle. \
             ∇H = J_mᵀu still points away from the centre through P_m, so the PG and TP velocities are well defined, but the clearance task is one of escape: \
             the PG null-space term α₁·gradient_scale·P_e∇H increases H for α₁·gradient_scale > 0 (∇Hᵀ P_e ∇H ≥ 0), while case B's v_m,B = α₂ (P_m − O_m) = α₂ H u points towards the centre for H < 0.",
            number(h + self.radius),
            number(self.radius),
        ))
    }

    /// Item ii): do `q̇_TP` and `q̇_PG` have the same direction, and why — from the numbers.
    pub fn item_ii(&self) -> String {
        let velocity_scale = self.dq_pg.norm_l2().max(self.dq_tp_a.norm_l2());
        let same_a = self.diff_a <= SAME_TOL * velocity_scale;
        let parallel_b = self.cos_b >= 1.0 - SAME_TOL;
        let mut s = String::new();
        s.push_str(&format!(
            "Case A (v_m = J_m q̇_PG): ‖q̇_TP,A − q̇_PG‖ = {}, cos∠(q̇_TP,A, q̇_PG) = {:.6}: {}.\n",
            small(self.diff_a, velocity_scale),
            self.cos_a,
            if same_a { "the same vector, hence the same direction" } else { "different vectors" }
        ));
        s.push_str(&format!(
            "Why: TP returns q̇_PG exactly when P_e ∇H lies in the row space of J_m P_e; here the distance of P_e ∇H from that space is {} (rank J_m P_e = {}). \
             This always holds when ∇H = J_mᵀu is the clearance gradient of P_m itself, since then P_e ∇H = (J_m P_e)ᵀ u; v_m = J_m q̇_PG is realisable together with v_e by construction.\n",
            small(self.hypothesis_residual, self.nabla_h.norm_l2()), self.rank_jm_pe
        ));
        s.push_str(&format!(
            "Case B (v_m = α₂ (P_m − O_m)): cos∠(q̇_TP,B, q̇_PG) = {:.6}, ‖q̇_TP,B‖ = {} vs ‖q̇_PG‖ = {}: {}. \
             The second task is not realisable under the first: its residual ‖v_m,B − J_m q̇_TP,B‖ = {} equals the least-squares optimum {} \
             over all q̇ with J_e q̇ = v_e (the two tasks have m₁ + m₂ = {} {} n = {} and J_m P_e has rank {}).",
            self.cos_b,
            number(self.dq_tp_b.norm_l2()),
            number(self.dq_pg.norm_l2()),
            if parallel_b { "the same direction" } else { "different directions and magnitudes" },
            number(self.vm_error_b.norm_l2()),
            number(self.optimal_residual_b),
            self.je.nrows() + self.jm.nrows(),
            if self.je.nrows() + self.jm.nrows() > self.q0.len() { ">" } else { "≤" },
            self.q0.len(),
            self.rank_jm_pe
        ));
        s
    }

    /// Every answer, named as in the official MATLAB where it prints it.
    pub fn answers(&self) -> Answers {
        let mut a = Answers::default();
        a.push("q0", "configuration (rad)", &col(&self.q0));
        a.push("pe", "end-effector position P_e", &self.pe);
        a.push("pm", "closest robot point P_m", &self.pm);
        a.push("om", "closest obstacle point O_m", &self.om);
        a.push("pm_link", "link whose skeleton holds P_m", self.pm_link);
        a.push("Je", "end-effector Jacobian (planar rows x, y)", &self.je);
        a.push("Jm", "Jacobian of P_m held on its link", &self.jm);
        a.push("H", "clearance ‖P_m − C‖ − r", self.clearance);
        if let Some(note) = self.contact_note() {
            a.push("contact", "H ≤ 0: the skeleton touches or penetrates the obstacle", note);
        }
        a.push("gradH", "exact gradient J_mᵀ(P_m − C)/‖P_m − C‖", &self.grad_h);
        a.push("nablaH", "exam's scaled gradient gradient_scale·∇H", &self.nabla_h);
        a.push("Je_pinv", "pseudoinverse of J_e", &self.je_pinv);
        a.push("dq_PG", "projected gradient command", &self.dq_pg);
        a.push("ve_check", "J_e q̇_PG", &self.ve_check_pg);
        a.push("vm", "velocity of P_m under q̇_PG", &self.vm);
        a.push("Pe", "null-space projector I − J_e# J_e", &self.pe_projector);
        a.push("vm_A", "second task velocity, case A", &self.vm);
        a.push("dq_TP_A", "task priority command, case A", &self.dq_tp_a);
        a.push("ve_check_A", "J_e q̇_TP,A", &self.ve_check_a);
        a.push("vm_check_A", "J_m q̇_TP,A", &self.vm_check_a);
        a.push("vm_B", "second task velocity, case B", &self.vm_b);
        a.push("dq_TP_B", "task priority command, case B", &self.dq_tp_b);
        a.push("ve_check_B", "J_e q̇_TP,B", &self.ve_check_b);
        a.push("vm_check_B", "J_m q̇_TP,B", &self.vm_check_b);
        a.push("vm_check_error_B", "residual v_m,B − J_m q̇_TP,B", &self.vm_error_b);
        a.push("rank_JmPe", "rank of J_m P_e", self.rank_jm_pe);
        a.push("hypothesis_residual", "distance of P_e ∇H from the row space of J_m P_e", self.hypothesis_residual);
        a.push("cos_TP_A_PG", "cosine of the angle between q̇_TP,A and q̇_PG", self.cos_a);
        a.push("cos_TP_B_PG", "cosine of the angle between q̇_TP,B and q̇_PG", self.cos_b);
        a.push("optimal_residual_B", "least-squares optimum of task 2 under task 1", self.optimal_residual_b);
        a.push("item_ii", "answer to item ii)", self.item_ii());
        a
    }
}

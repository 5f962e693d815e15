//! Exercise 2: the 2R spatial robot, computed by the general DH dynamics from a fixture.
//!
//! Every answer comes from the general machinery (Newton–Euler, CRBA, Christoffel symbols
//! by automatic differentiation, numerical base parameters, a root search for the
//! equilibria, forward dynamics for the tip acceleration). The official closed forms live
//! in [`closed_form`] and are checked against these answers by the tests.
//!
//! # Accepted ranges
//! `|l₁|, |l₂|, |r_c|, |r_c2x| ≤ 1e3` m, `1e-2 ≤ |g₀| ≤ 1e3` m/s² (or `g₀ = 0`, which
//! item iv) refuses), `m₁, m₂ ≤ 1e6` kg, inertia entries `≤ 1e9` kg m²; `|q̇|, |q̈| ≤ 1e6`,
//! `|t| ≤ 1e6` s, `|F| ≤ 1e9` N. Beyond them a fixture is refused with
//! [`OracleError::OutOfRange`]: products such as `m₂ l₂²` would overflow, and a weaker
//! gravity miscounts the base parameters. Item iv) assumes isolated equilibria: with `g(q) ≡ 0`
//! (`g₀ = 0`, or every centre of mass on the joint axes) or `g₂ ≡ 0` (`a₄ = 0`) the
//! equilibria form continua and [`equilibria`] says so.

pub mod closed_form;
pub mod official;

use super::answers::{number, Answers};
use super::fixture::{parse_toml, Angle};
use crate::chain::{Chain, DhLink};
use crate::dynamics::{self, Gravity, RigidBody, Robot};
use crate::error::{ensure_finite, ensure_len, ensure_range, OracleError, Result};
use crate::kinematics::{jacobian, rows};
use crate::regressor::{base_parameters, BaseParameterOptions};
use closed_form::{coefficients, Ex2Parameters, Family};
use faer::{Col, Mat};
use serde::Deserialize;
use std::f64::consts::PI;

/// The data of Exercise 2 (see `fixtures/ex2.toml`).
#[derive(Clone, Debug, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct Ex2Fixture {
    /// `[parameters]`: lengths, gravity and the inertial data of both links.
    pub parameters: Ex2Parameters,
    /// `[state]`: where `M, c, S, Ṁ, g, τ` and `Y` are reported (items i, ii).
    pub state: Ex2State,
    /// `[trajectory]`: the sample times of `τ_d(t)` (item iii).
    pub trajectory: Ex2Trajectory,
    /// `[tip_force]`: configuration and force of item vi).
    pub tip_force: Ex2TipForce,
}

/// The state `(q, q̇, q̈)` of items i) and ii).
#[derive(Clone, Debug, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct Ex2State {
    /// `q = (q₁, q₂)` (rad, or `"pi/4"`).
    pub q: Vec<Angle>,
    /// `q̇` (rad/s), `|q̇_i| ≤ 1e6`.
    pub dq: Vec<f64>,
    /// `q̈` (rad/s²), `|q̈_i| ≤ 1e6`.
    pub ddq: Vec<f64>,
}

/// Item iii): the desired motion `q_d(t) = (2t, π/4)`, sampled.
#[derive(Clone, Debug, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct Ex2Trajectory {
    /// Times `t` (s, or `"pi/8"`; the exam's `t ∈ [0, π]`) at which `τ_d(t)` is reported,
    /// `|t| ≤ 1e6`.
    pub times: Vec<Angle>,
}

/// Item vi): a force on the tip of the balanced robot at rest, with `τ = 0`.
#[derive(Clone, Debug, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct Ex2TipForce {
    /// Configuration `q` (rad) at which the force is applied.
    pub q: Vec<Angle>,
    /// `(F_y, F_z)` (N): the force applied *to* the tip, in the plane parallel to
    /// `(y₀, z₀)`, `|F_k| ≤ 1e9`.
    pub force: Vec<f64>,
}

fn angles(a: &[Angle]) -> Vec<f64> {
    a.iter().map(|x| x.0).collect()
}

impl Ex2Fixture {
    /// Parses and validates `fixtures/ex2.toml`-style text (`what` names it in errors).
    pub fn from_toml(what: &str, text: &str) -> Result<Self> {
        let f: Ex2Fixture = parse_toml(what, text)?;
        f.validate()?;
        Ok(f)
    }

    /// The exam's fixture, `fixtures/ex2.toml`.
    pub fn exam() -> Result<Self> {
        let (what, text) = super::fixture::Source::Exam.read("ex2.toml")?;
        Self::from_toml(&what, &text)
    }

    /// Checks shapes, finiteness, physical sense and the accepted ranges of the module
    /// documentation.
    pub fn validate(&self) -> Result<()> {
        robot(&self.parameters)?;
        ensure_len("state.q", 2, self.state.q.len())?;
        ensure_len("state.dq", 2, self.state.dq.len())?;
        ensure_len("state.ddq", 2, self.state.ddq.len())?;
        ensure_finite("state", &[angles(&self.state.q), self.state.dq.clone(), self.state.ddq.clone()].concat())?;
        ensure_finite("trajectory.times", &angles(&self.trajectory.times))?;
        ensure_len("tip_force.q", 2, self.tip_force.q.len())?;
        ensure_len("tip_force.force", 2, self.tip_force.force.len())?;
        ensure_finite("tip_force", &[angles(&self.tip_force.q), self.tip_force.force.clone()].concat())?;
        ensure_range("state.dq", &self.state.dq, 0.0, 1e6, "rad/s")?;
        ensure_range("state.ddq", &self.state.ddq, 0.0, 1e6, "rad/s²")?;
        ensure_range("trajectory.times", &angles(&self.trajectory.times), 0.0, 1e6, "s")?;
        ensure_range("tip_force.force", &self.tip_force.force, 0.0, 1e9, "N")
    }
}

/// The DH chain of Fig. 2: `(−π/2, 0, l₁, q₁), (0, l₂, 0, q₂)`.
pub fn chain(p: &Ex2Parameters) -> Result<Chain> {
    Chain::new(vec![DhLink::revolute(-PI / 2.0, 0.0, p.l1, 0.0), DhLink::revolute(0.0, p.l2, 0.0, 0.0)])
}

/// The robot of Exercise 2 as a general DH robot (strictly validated inertias, parameters in
/// the accepted ranges of the module documentation).
pub fn robot(p: &Ex2Parameters) -> Result<Robot> {
    ensure_finite("parameters", &[p.l1, p.l2, p.g0, p.m1, p.m2, p.rc2x])?;
    for (what, x, max, unit) in [
        ("parameters.l1", p.l1, 1e3, "m"),
        ("parameters.l2", p.l2, 1e3, "m"),
        ("parameters.rc2x", p.rc2x, 1e3, "m"),
        ("parameters.m1", p.m1, 1e6, "kg"),
        ("parameters.m2", p.m2, 1e6, "kg"),
    ] {
        ensure_range(what, &[x], 0.0, max, unit)?;
    }
    if p.g0 != 0.0 {
        // Below 1e-2 the gravity columns of the regressor drown in round-off of the inertial
        // ones and the numerical count of base parameters is wrong (g₀ = 0: see `equilibria`).
        ensure_range("parameters.g0", &[p.g0], 1e-2, 1e3, "m/s²")?;
    }
    ensure_range("parameters.rc1", &p.rc1, 0.0, 1e3, "m")?;
    ensure_range("parameters.ic1", &p.ic1.concat(), 0.0, 1e9, "kg m²")?;
    ensure_range("parameters.ic2", &p.ic2, 0.0, 1e9, "kg m²")?;
    let ic2 = p.ic2;
    let bodies = vec![
        RigidBody { mass: p.m1, com: p.rc1, inertia: p.ic1 },
        RigidBody { mass: p.m2, com: [p.rc2x, 0.0, 0.0], inertia: [[ic2[0], 0.0, 0.0], [0.0, ic2[1], 0.0], [0.0, 0.0, ic2[2]]] },
    ];
    Robot::new(chain(p)?, bodies, [-p.g0, 0.0, 0.0])
}

/// An unforced equilibrium found by the root search, with its family.
#[derive(Clone, Debug, PartialEq)]
pub struct Equilibrium {
    /// `q_e` in `(−π, π]²` (rad).
    pub q: [f64; 2],
    /// Which factor of `g₂ = a₄ g₀ cos q₁ sin q₂` vanishes.
    pub family: Family,
    /// `‖g(q_e)‖` from Newton–Euler.
    pub residual: f64,
}

/// A gravity term at most this fraction of [`gravity_scale`] is round-off: zero.
pub const GRAVITY_RTOL: f64 = 1e-10;

/// The size the gravity terms would have without cancellation,
/// `‖g‖ Σ_i m_i (‖ⁱr_ci‖ + Σ_{j≤i} (|a_j| + |d_j|))`: a bound on every `|g_i(q)|` of a
/// revolute chain, the scale against which `g ≡ 0` is recognised.
pub fn gravity_scale(robot: &Robot) -> f64 {
    let g = robot.gravity().iter().fold(0.0f64, |s, x| s.hypot(*x));
    let mut reach = 0.0;
    let mut total = 0.0;
    for (link, body) in robot.chain().links().iter().zip(robot.bodies()) {
        reach += link.a.abs() + link.d.abs();
        total += body.mass * (body.com.iter().fold(0.0f64, |s, x| s.hypot(*x)) + reach);
    }
    g * total
}

/// All solutions of `g(q) = 0` in `(−π, π]²` by Newton's method (exact `∂g/∂q` by AD)
/// started from a `grid × grid` lattice, deduplicated modulo 2π. Each root is classified
/// into the exam's families by which factor of `g₂` vanishes. A gravity component that
/// vanishes identically (within [`GRAVITY_RTOL`] of [`gravity_scale`] on a 16×16 grid)
/// makes the equilibria continua, not points: an error naming the cause.
pub fn equilibria(robot: &Robot, grid: usize) -> Result<Vec<Equilibrium>> {
    use closed_form::wrap;
    let mut peak = [0.0f64; 2];
    for i in 0..16 {
        for j in 0..16 {
            let q = [-PI + i as f64 * PI / 8.0, -PI + j as f64 * PI / 8.0];
            for (p, g) in peak.iter_mut().zip(dynamics::gravity_terms(robot, &q)?) {
                *p = p.max(g.abs());
            }
        }
    }
    let degenerate = |why: String| Err(OracleError::Physical { what: "parameters".into(), why });
    let natural = gravity_scale(robot);
    let zero = GRAVITY_RTOL * natural;
    if robot.gravity() == [0.0; 3] {
        return degenerate("the gravity vector is zero (g0 = 0): g(q) ≡ 0 and every q is an unforced equilibrium; item iv) assumes g0 ≠ 0".into());
    }
    if peak.iter().all(|p| *p <= zero) {
        return degenerate(format!(
            "g(q) ≡ 0 (max |g_i| = {} ≤ {GRAVITY_RTOL:e} × {}: every centre of mass on the joint axes, a4 = a5 = a6 = 0): every q is an unforced equilibrium; item iv) assumes a4, a5, a6 not all zero",
            number(peak[0].max(peak[1])),
            number(natural)
        ));
    }
    if let Some(k) = peak.iter().position(|p| *p <= zero) {
        let (cause, assumption) = if k == 1 { (" (a4 = −m2(l2 + rc2x) = 0: the centre of mass of link 2 on the axis of joint 2)", "; item iv) assumes a4 ≠ 0") } else { ("", "") };
        return degenerate(format!("g_{}(q) ≡ 0{cause}: the equilibria are the curves g_{}(q) = 0, continua rather than isolated points{assumption}", k + 1, 2 - k));
    }
    let scale = peak[0].max(peak[1]);
    let mut roots: Vec<[f64; 2]> = Vec::new();
    for i in 0..grid {
        for j in 0..grid {
            let mut q = [-PI + (i as f64 + 0.5) * 2.0 * PI / grid as f64, -PI + (j as f64 + 0.5) * 2.0 * PI / grid as f64];
            for _ in 0..50 {
                // g and ∂g/∂q in units of `scale`, so that det neither overflows nor underflows.
                let (g, dg) = dynamics::gravity_jacobian(robot, &q)?;
                let (g, dg) = ([g[0] / scale, g[1] / scale], &dg * faer::Scale(1.0 / scale));
                let det = dg[(0, 0)] * dg[(1, 1)] - dg[(0, 1)] * dg[(1, 0)];
                if det.is_nan() || det.abs() < 1e-14 {
                    break;
                }
                let step = [(dg[(1, 1)] * g[0] - dg[(0, 1)] * g[1]) / det, (-dg[(1, 0)] * g[0] + dg[(0, 0)] * g[1]) / det];
                q = [q[0] - step[0], q[1] - step[1]];
                if step[0].abs() + step[1].abs() < 1e-14 {
                    break;
                }
            }
            let q = [wrap(q[0]), wrap(q[1])];
            let g = dynamics::gravity_terms(robot, &q)?;
            if g.iter().all(|x| x.abs() <= 1e-10 * scale) && !roots.iter().any(|r| (0..2).all(|k| wrap(r[k] - q[k]).abs() < 1e-7)) {
                roots.push(q);
            }
        }
    }
    roots.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    Ok(roots
        .into_iter()
        .map(|q| {
            let g = dynamics::gravity_terms(robot, &q).expect("validated robot");
            let family = if q[1].sin().abs() < 1e-7 {
                if q[1].cos() > 0.0 { Family::ForearmStretched } else { Family::ForearmFolded }
            } else {
                Family::ElbowBalancesShoulder
            };
            Equilibrium { q, family, residual: (g[0] * g[0] + g[1] * g[1]).sqrt() }
        })
        .collect())
}

/// Everything Exercise 2 asks, at the fixture's data.
#[derive(Clone, Debug)]
pub struct Ex2Solution {
    /// The dynamic coefficients `a₁ … a₆` of the exam's parametrization.
    pub coefficients: [f64; 6],
    /// `M(q)` (2×2, kg·m²) by CRBA.
    pub inertia_matrix: Mat<f64>,
    /// `c(q, q̇)` (N·m).
    pub velocity_terms: Vec<f64>,
    /// Christoffel factorization `S(q, q̇)` with `S q̇ = c` (2×2).
    pub factorization: Mat<f64>,
    /// `Ṁ(q, q̇)` (2×2), exact by automatic differentiation.
    pub inertia_matrix_rate: Mat<f64>,
    /// `Ṁ − 2S` (skew-symmetric).
    pub skew: Mat<f64>,
    /// `g(q)` (N·m).
    pub gravity: Vec<f64>,
    /// `τ = NE(q, q̇, q̈)` at the state.
    pub torque: Vec<f64>,
    /// Number of base parameters found numerically (with `g₀` known).
    pub base_parameter_count: usize,
    /// The exam's 2×6 regressor at the state.
    pub regressor: Mat<f64>,
    /// `Y a − τ` (zero: the exam's `a` is a valid minimal set).
    pub regressor_residual: Vec<f64>,
    /// `(t, τ_d(t))`.
    pub desired_torques: Vec<(f64, Vec<f64>)>,
    /// The unforced equilibria `g(q_e) = 0` found by [`equilibria`] (item iv).
    pub equilibria: Vec<Equilibrium>,
    /// The balancing parameters of item v).
    pub balanced: Ex2Parameters,
    /// `max |g_i(q)|` of the balanced robot over a 32×32 grid (zero).
    pub balanced_gravity_max: f64,
    /// Tip acceleration (base frame, 3-D) at rest under the tip force, balanced robot.
    pub tip_acceleration: Vec<f64>,
    /// The applied force `(0, F_y, F_z)`.
    pub tip_force: Vec<f64>,
    /// Cosine of the angle between `(p̈_y, p̈_z)` and `F`.
    pub tip_alignment_cos: f64,
}

fn col(v: &[f64]) -> Col<f64> {
    Col::from_fn(v.len(), |i| v[i])
}

/// Solves Exercise 2 with the general machinery.
pub fn solve(f: &Ex2Fixture) -> Result<Ex2Solution> {
    f.validate()?;
    let p = &f.parameters;
    let robot = robot(p)?;
    let q = angles(&f.state.q);
    let (dq, ddq) = (&f.state.dq, &f.state.ddq);
    let inertia_matrix = dynamics::inertia_matrix(&robot, &q)?;
    let factorization = dynamics::coriolis_matrix(&robot, &q, dq)?;
    let inertia_matrix_rate = dynamics::inertia_matrix_rate(&robot, &q, dq)?;
    let skew = &inertia_matrix_rate - &factorization * faer::Scale(2.0);
    let torque = dynamics::inverse_dynamics(&robot, &q, dq, ddq, Gravity::On, None)?;

    // Base parameters with g₀ known, over the structurally free parameters of the exercise:
    // link 1 generic, link 2 with COM on x₂ and diagonal inertia.
    let mut free = vec![true; 20];
    for k in [12, 13, 15, 16, 18] {
        free[k] = false; // m₂c_y, m₂c_z, I_xy, I_xz, I_yz of link 2
    }
    let base = base_parameters(robot.chain(), robot.gravity(), &BaseParameterOptions { free: Some(free), ..Default::default() })?;

    let a = coefficients(p);
    let qa = [q[0], q[1]];
    let y = closed_form::regressor(p.g0, qa, [dq[0], dq[1]], [ddq[0], ddq[1]]);
    let regressor = Mat::from_fn(2, 6, |i, j| y[i][j]);
    let ya = &regressor * col(&a);
    let regressor_residual = (0..2).map(|i| ya[i] - torque[i]).collect();

    let mut desired_torques = Vec::new();
    for t in angles(&f.trajectory.times) {
        let tau = dynamics::inverse_dynamics(&robot, &[2.0 * t, PI / 4.0], &[2.0, 0.0], &[0.0, 0.0], Gravity::On, None)?;
        desired_torques.push((t, tau));
    }

    let equilibria = equilibria(&robot, 24)?;

    let balanced = closed_form::balanced(p);
    let balanced_robot = self::robot(&balanced)?;
    let mut balanced_gravity_max: f64 = 0.0;
    for i in 0..32 {
        for j in 0..32 {
            let qq = [-PI + i as f64 * PI / 16.0, -PI + j as f64 * PI / 16.0];
            balanced_gravity_max = dynamics::gravity_terms(&balanced_robot, &qq)?.iter().fold(balanced_gravity_max, |m, x| m.max(x.abs()));
        }
    }

    // Item vi): M q̈ = Jᵀ F with the balanced robot at rest, τ = 0.
    let qt = angles(&f.tip_force.q);
    let force = [0.0, f.tip_force.force[0], f.tip_force.force[1]];
    let j = rows(&jacobian(balanced_robot.chain(), &qt)?, 0..3);
    let jt_f: Vec<f64> = (0..2).map(|k| (0..3).map(|r| j[(r, k)] * force[r]).sum()).collect();
    let ddq_tip = dynamics::forward_dynamics(&balanced_robot, &qt, &[0.0, 0.0], &jt_f)?;
    let tip_acceleration: Vec<f64> = (0..3).map(|r| (0..2).map(|k| j[(r, k)] * ddq_tip[k]).sum()).collect();
    let (py, pz) = (tip_acceleration[1], tip_acceleration[2]);
    let tip_alignment_cos = (py * force[1] + pz * force[2]) / ((py * py + pz * pz).sqrt() * (force[1].hypot(force[2])));
    if !tip_alignment_cos.is_finite() {
        return Err(OracleError::Singular { what: "tip acceleration direction (zero force or singular J_yz)".into(), sigma_min: 0.0, sigma_max: 0.0, max_condition: 0.0 });
    }

    Ok(Ex2Solution {
        coefficients: a,
        inertia_matrix,
        velocity_terms: dynamics::velocity_terms(&robot, &q, dq)?,
        factorization,
        inertia_matrix_rate,
        skew,
        gravity: dynamics::gravity_terms(&robot, &q)?,
        torque,
        base_parameter_count: base.count(),
        regressor,
        regressor_residual,
        desired_torques,
        equilibria,
        balanced,
        balanced_gravity_max,
        tip_acceleration,
        tip_force: force.to_vec(),
        tip_alignment_cos,
    })
}

impl Ex2Solution {
    /// Every answer, named as in the official MATLAB where it prints it.
    pub fn answers(&self) -> Answers {
        let mut out = Answers::default();
        out.push("a", "dynamic coefficients a1..a6", &col(&self.coefficients));
        out.push("M", "inertia matrix M(q)", &self.inertia_matrix);
        out.push("c", "velocity terms c(q, q̇)", &col(&self.velocity_terms));
        out.push("S", "Christoffel factorization S(q, q̇)", &self.factorization);
        out.push("dM", "Ṁ(q, q̇)", &self.inertia_matrix_rate);
        out.push("N", "Ṁ − 2S (skew-symmetric)", &self.skew);
        out.push("g", "gravity terms g(q)", &col(&self.gravity));
        out.push("tau", "NE(q, q̇, q̈)", &col(&self.torque));
        out.push("p", "number of base parameters (numerical, g0 known)", self.base_parameter_count);
        out.push("Y", "regressor Y(q, q̇, q̈) of the exam's a", &self.regressor);
        out.push("Ya_minus_tau", "Y a − τ", &col(&self.regressor_residual));
        let taud = Mat::from_fn(self.desired_torques.len(), 3, |i, j| if j == 0 { self.desired_torques[i].0 } else { self.desired_torques[i].1[j - 1] });
        out.push("tau_d", "rows (t, τ_d1, τ_d2) for q_d = (2t, π/4)", &taud);
        let eq = Mat::from_fn(self.equilibria.len(), 2, |i, j| self.equilibria[i].q[j]);
        out.push("equilibria", "unforced equilibria q_e in (−π, π]²", &eq);
        out.push("equilibrium_families", "family of each equilibrium", self.equilibria.iter().map(|e| format!("{:?}", e.family)).collect::<Vec<_>>().join(", "));
        out.push("equilibrium_residual_max", "max ‖g(q_e)‖", self.equilibria.iter().map(|e| e.residual).fold(0.0, f64::max));
        out.push("balanced_rc2x", "balancing: r_c2x = −l2", self.balanced.rc2x);
        out.push("balanced_rc1", "balancing: r_c1 (x and z zero)", &col(&self.balanced.rc1));
        out.push("balanced_g_max", "max |g(q)| of the balanced robot", self.balanced_gravity_max);
        out.push("tip_force", "applied force (0, F_y, F_z)", &col(&self.tip_force));
        out.push("ddp", "tip acceleration p̈ (base frame)", &col(&self.tip_acceleration));
        out.push("cos_ddp_F", "cosine between (p̈_y, p̈_z) and F", self.tip_alignment_cos);
        out.push("F_dot_ddp", "Fᵀ p̈ (positive)", (0..3).map(|k| self.tip_force[k] * self.tip_acceleration[k]).sum::<f64>());
        out
    }
}

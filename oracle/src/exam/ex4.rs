//! Exercise 4: the torque that decreases the total energy `E = T + U` fastest under the
//! bounds `|τ_i| ≤ T_i = margin · max_q |g_i(q)|`, on the robot of Exercise 2.
//!
//! - Moving (`q̇ ≠ 0`): `Ė = q̇ᵀτ` is minimised by `τ_j = −T_j sign q̇_j` (and `τ_j = 0` for
//!   joints at rest), giving `Ė = −Σ T_j |q̇_j|`.
//! - At rest: `Ė = 0` for every `τ`; `Ë = q̈ᵀτ = τᵀM⁻¹τ − gᵀM⁻¹τ` is minimised by
//!   `τ = g/2`, giving `Ë = −¼ gᵀM⁻¹g`, with `T̈ = ¼ gᵀM⁻¹g` and `Ü = −½ gᵀM⁻¹g`.
//!
//! Here every quantity comes from the general machinery: `max_q |g_i|` by a multi-start
//! ascent on the DH gravity terms, `q̈` by forward dynamics, `Ë = q̈ᵀτ`.
//!
//! Hypotheses: every joint carries weight (`max_q |g_i| > 0`, else the bounds vanish: an
//! error), and item ii) assumes `g(q₀) ≠ 0`. When `‖g(q₀)‖ ≤ 1e-10 · max_i max_q |g_i|`
//! ([`ex2::GRAVITY_RTOL`]) `q₀` is an equilibrium and the answers say that this hypothesis
//! fails (the `equilibrium` answer). Accepted ranges: those of Exercise 2 for the robot,
//! `1 ≤ margin ≤ 1e6`, `|q̇| ≤ 1e6` rad/s.

use super::answers::{number, Answers};
use super::ex2::{self, closed_form::Ex2Parameters};
use super::fixture::{parse_toml, Angle};
use crate::dynamics::{self, Robot};
use crate::error::{ensure_finite, ensure_len, ensure_range, OracleError, Result};
use faer::Col;
use serde::Deserialize;
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Ex4File {
    /// An Exercise-2 fixture whose `[parameters]` give the robot…
    robot: Option<PathBuf>,
    /// … or the parameters inline.
    parameters: Option<Ex2Parameters>,
    margin: f64,
    moving: MovingState,
    rest: RestState,
}

/// `[moving]`: the state `(q₀, q̇₀)`, `q̇₀ ≠ 0`, of item i).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MovingState {
    /// `q₀` (rad, or `"pi/4"`).
    pub q: Vec<Angle>,
    /// `q̇₀` (rad/s), `|q̇_i| ≤ 1e6`; a zero entry is a joint at rest.
    pub dq: Vec<f64>,
}

/// `[rest]`: the configuration `q₀` of item ii), where the robot is at rest (`q̇₀ = 0`).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RestState {
    /// `q₀` (rad, or `"pi/4"`), with `g(q₀) ≠ 0` by the exercise's hypothesis.
    pub q: Vec<Angle>,
}

#[derive(Clone, Debug, Deserialize)]
struct ParametersOnly {
    parameters: Ex2Parameters,
}

/// The data of Exercise 4.
#[derive(Clone, Debug)]
pub struct Ex4Fixture {
    /// The robot of Exercise 2: inline `[parameters]`, or those of the Exercise-2 fixture
    /// named by `robot`.
    pub parameters: Ex2Parameters,
    /// Margin factor `k` of the bounds `T_i = k · max_q |g_i(q)|` (the exam's 5),
    /// `1 ≤ k ≤ 1e6`.
    pub margin: f64,
    /// `q₀` of item i) (rad).
    pub moving_q: Vec<f64>,
    /// `q̇₀` of item i) (rad/s).
    pub moving_dq: Vec<f64>,
    /// `q₀` of item ii), at rest (rad).
    pub rest_q: Vec<f64>,
}

impl Ex4Fixture {
    /// Reads a fixture; `robot` names an Exercise-2 fixture (its `[parameters]`), relative
    /// to this file's folder.
    pub fn read(path: &Path) -> Result<Self> {
        Self::parse(super::fixture::Source::of(path), path.file_name().unwrap_or_default())
    }

    /// The fixture `name` of `source`, with the robot it names from the same source.
    pub fn parse(source: super::fixture::Source<'_>, name: impl AsRef<Path>) -> Result<Self> {
        let (what, text) = source.read(name)?;
        let file: Ex4File = parse_toml(&what, &text)?;
        let parameters = match (&file.robot, file.parameters) {
            (None, Some(p)) => p,
            (Some(robot), None) => {
                let (robot_what, robot_text) = source.read(robot)?;
                let params: ParametersOnly = parse_toml(&robot_what, &robot_text)?;
                params.parameters
            }
            _ => return Err(OracleError::Parse { what, why: "give either `robot = \"ex2-fixture.toml\"` or a `[parameters]` table, not both".into() }),
        };
        let f = Ex4Fixture {
            parameters,
            margin: file.margin,
            moving_q: file.moving.q.iter().map(|a| a.0).collect(),
            moving_dq: file.moving.dq,
            rest_q: file.rest.q.iter().map(|a| a.0).collect(),
        };
        f.validate()?;
        Ok(f)
    }

    /// The exam's fixture, `fixtures/ex4.toml` (the robot of `fixtures/ex2.toml`), compiled in.
    pub fn exam() -> Result<Self> {
        Self::parse(super::fixture::Source::Exam, "ex4.toml")
    }

    /// The fixture as TOML, with the parameters inline.
    pub fn to_toml(&self) -> String {
        #[derive(serde::Serialize)]
        struct Moving<'a> {
            q: &'a [f64],
            dq: &'a [f64],
        }
        #[derive(serde::Serialize)]
        struct Rest<'a> {
            q: &'a [f64],
        }
        #[derive(serde::Serialize)]
        struct Out<'a> {
            margin: f64,
            parameters: &'a Ex2Parameters,
            moving: Moving<'a>,
            rest: Rest<'a>,
        }
        toml::to_string(&Out { margin: self.margin, parameters: &self.parameters, moving: Moving { q: &self.moving_q, dq: &self.moving_dq }, rest: Rest { q: &self.rest_q } })
            .expect("plain data serialises")
    }

    /// Checks the robot (as [`ex2::robot`]), the shapes, finiteness and the accepted ranges.
    pub fn validate(&self) -> Result<()> {
        ex2::robot(&self.parameters)?;
        ensure_finite("margin", &[self.margin])?;
        if self.margin < 1.0 {
            return Err(OracleError::Physical { what: "margin".into(), why: format!("the bounds must sustain the robot's weight: margin ≥ 1, got {}", self.margin) });
        }
        ensure_len("moving.q", 2, self.moving_q.len())?;
        ensure_len("moving.dq", 2, self.moving_dq.len())?;
        ensure_len("rest.q", 2, self.rest_q.len())?;
        ensure_finite("states", &[self.moving_q.clone(), self.moving_dq.clone(), self.rest_q.clone()].concat())?;
        ensure_range("margin", &[self.margin], 1.0, 1e6, "")?;
        ensure_range("moving.dq", &self.moving_dq, 0.0, 1e6, "rad/s")
    }
}

/// `max_q |g_i(q)|` for every joint: multi-start gradient ascent of `g_i²` (exact gradient
/// by AD through Newton–Euler) from a lattice with `starts` points per revolute joint
/// (each `q_j` is periodic). For prismatic joints the maximum is over `q_j ∈ [−1, 1]`.
pub fn max_abs_gravity(robot: &Robot, starts: usize) -> Result<Vec<f64>> {
    let n = robot.dof();
    let total = starts.pow(n as u32).min(20_000);
    let mut best = vec![0.0f64; n];
    for s in 0..total {
        let mut idx = s;
        let start: Vec<f64> = (0..n)
            .map(|_| {
                let k = idx % starts;
                idx /= starts;
                -PI + (k as f64 + 0.5) * 2.0 * PI / starts as f64
            })
            .collect();
        for i in 0..n {
            let mut q = start.clone();
            let mut value = dynamics::gravity_terms(robot, &q)?[i].abs();
            let mut step = 0.5;
            for _ in 0..200 {
                // ∂|g_i|/∂q = sign(g_i) · row i of ∂g/∂q (exact, by AD).
                let (g, jac) = dynamics::gravity_jacobian(robot, &q)?;
                let grad: Vec<f64> = (0..n).map(|k| jac[(i, k)] * g[i].signum()).collect();
                let norm = grad.iter().map(|x| x * x).sum::<f64>().sqrt();
                if norm < 1e-13 {
                    break;
                }
                let trial: Vec<f64> = q.iter().zip(&grad).map(|(x, g)| x + step * g / norm).collect();
                let v = dynamics::gravity_terms(robot, &trial)?[i].abs();
                if v > value {
                    q = trial;
                    value = v;
                    step *= 1.5;
                } else {
                    step *= 0.3;
                    if step < 1e-12 {
                        break;
                    }
                }
            }
            best[i] = best[i].max(value);
        }
    }
    Ok(best)
}

/// i) The torque minimising `Ė = q̇ᵀτ` under `|τ_i| ≤ T_i`: `τ_i = −T_i sign q̇_i`, and
/// `τ_i = 0` for a joint at rest (where any value is optimal).
pub fn fastest_energy_decrease(dq: &[f64], bounds: &[f64]) -> Result<Vec<f64>> {
    ensure_len("bounds T", dq.len(), bounds.len())?;
    ensure_finite("q̇ and T", &[dq, bounds].concat())?;
    if let Some(t) = bounds.iter().find(|t| **t < 0.0) {
        return Err(OracleError::Physical { what: "torque bounds".into(), why: format!("T_i must be ≥ 0, got {t}") });
    }
    Ok(dq.iter().zip(bounds).map(|(&v, &t)| if v == 0.0 { 0.0 } else { -t * v.signum() }).collect())
}

/// ii) At rest, the torque minimising `Ë = τᵀM⁻¹τ − gᵀM⁻¹τ`: `τ = g(q)/2` (the unconstrained
/// minimiser, `∇_τ Ë = M⁻¹(2τ − g) = 0`, Hessian `2M⁻¹ ≻ 0`). It must lie in the box: an
/// error says which bound it violates (never the case when `T_i ≥ max_q |g_i|/2`).
pub fn energy_decrease_at_rest(robot: &Robot, q: &[f64], bounds: &[f64]) -> Result<Vec<f64>> {
    ensure_len("bounds T", robot.dof(), bounds.len())?;
    let tau: Vec<f64> = dynamics::gravity_terms(robot, q)?.iter().map(|g| g / 2.0).collect();
    if let Some((i, (t, b))) = tau.iter().zip(bounds).enumerate().find(|(_, (t, b))| t.abs() > **b) {
        return Err(OracleError::Physical { what: "torque bounds".into(), why: format!("g/2 violates |τ_{}| ≤ T_{}: |{t}| > {b}", i + 1, i + 1) });
    }
    Ok(tau)
}

/// The answers of Exercise 4.
#[derive(Clone, Debug)]
pub struct Ex4Solution {
    /// `max_q |g_i(q)|` per joint (N·m), by [`max_abs_gravity`].
    pub max_abs_gravity: Vec<f64>,
    /// Torque bounds `T_i = margin · max_q |g_i(q)|` (N·m).
    pub bounds: Vec<f64>,
    /// i) `τ_i = −T_i sign q̇_i`, 0 for a joint at rest (N·m).
    pub bang_bang: Vec<f64>,
    /// i) `Ė = q̇ᵀτ = −Σ T_j |q̇_j|` (W).
    pub energy_rate: f64,
    /// ii) `g(q₀)` (N·m).
    pub gravity_at_rest: Vec<f64>,
    /// ii) `τ = g(q₀)/2` (N·m).
    pub half_gravity: Vec<f64>,
    /// ii) `q̈ = M⁻¹(q₀)(τ − g(q₀))` at rest under `τ = g/2` (rad/s²).
    pub acceleration_at_rest: Vec<f64>,
    /// ii) `Ë = q̈ᵀτ = −¼ gᵀM⁻¹g` (W/s).
    pub energy_second_derivative: f64,
    /// ii) `T̈ = q̈ᵀMq̈ = ¼ gᵀM⁻¹g` (W/s).
    pub kinetic_second_derivative: f64,
    /// ii) `Ü = gᵀq̈ = −½ gᵀM⁻¹g` (W/s).
    pub potential_second_derivative: f64,
    /// `max_i |τ_i|/T_i` for `τ = g/2` (≤ 1/(2·margin)).
    pub feasibility_ratio: f64,
    /// `‖g(q₀)‖ ≤ GRAVITY_RTOL · max_i max_q |g_i|`: `q₀` is an equilibrium, item ii)'s
    /// hypothesis `g(q₀) ≠ 0` fails.
    pub at_equilibrium: bool,
    /// `E(h) − E(0)` (J) by an RK4 simulation from rest at `q₀` with `τ ≡ g(q₀)/2`.
    pub simulated_energy_change: f64,
    /// The second-order prediction `Ë h²/2` (J).
    pub predicted_energy_change: f64,
    /// Simulation horizon `h` (s).
    pub horizon: f64,
}

/// Solves Exercise 4; [`OracleError::Physical`] when a joint carries no weight (a bound
/// `T_i = 0`).
pub fn solve(f: &Ex4Fixture) -> Result<Ex4Solution> {
    f.validate()?;
    let robot = ex2::robot(&f.parameters)?;
    let max_abs_gravity = max_abs_gravity(&robot, 12)?;
    let natural = ex2::gravity_scale(&robot);
    if let Some(i) = max_abs_gravity.iter().position(|m| *m <= ex2::GRAVITY_RTOL * natural) {
        return Err(OracleError::Physical {
            what: "torque bounds".into(),
            why: format!(
                "joint {} carries no weight (max_q |g_{}(q)| = {} ≤ {:e} × {}: g0 = 0 or a balanced robot), so its bound T_{} = margin · max_q |g_{}(q)| vanishes; the exercise assumes bounds set by the weight",
                i + 1,
                i + 1,
                number(max_abs_gravity[i]),
                ex2::GRAVITY_RTOL,
                number(natural),
                i + 1,
                i + 1
            ),
        });
    }
    let bounds: Vec<f64> = max_abs_gravity.iter().map(|m| f.margin * m).collect();
    let bang_bang = fastest_energy_decrease(&f.moving_dq, &bounds)?;
    let energy_rate = f.moving_dq.iter().zip(&bang_bang).map(|(v, t)| v * t).sum();

    let q0 = &f.rest_q;
    let gravity_at_rest = dynamics::gravity_terms(&robot, q0)?;
    let half_gravity = energy_decrease_at_rest(&robot, q0, &bounds)?;
    let zero = vec![0.0; robot.dof()];
    let ddq = dynamics::forward_dynamics(&robot, q0, &zero, &half_gravity)?;
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    let m = dynamics::inertia_matrix(&robot, q0)?;
    let m_ddq: Vec<f64> = (0..robot.dof()).map(|i| (0..robot.dof()).map(|j| m[(i, j)] * ddq[j]).sum()).collect();
    let energy_second_derivative = dot(&ddq, &half_gravity);
    let feasibility_ratio = half_gravity.iter().zip(&bounds).map(|(t, b)| t.abs() / b).fold(0.0, f64::max);
    let gravity_peak = max_abs_gravity.iter().copied().fold(0.0, f64::max);
    let at_equilibrium = gravity_at_rest.iter().fold(0.0f64, |s, g| s.hypot(*g)) <= ex2::GRAVITY_RTOL * gravity_peak;

    let horizon = 1e-2;
    let tau = half_gravity.clone();
    let traj = dynamics::simulate(&robot, q0, &zero, |_, _, _| tau.clone(), horizon / 100.0, 100)?;
    let e0 = dynamics::energy(&robot, q0, &zero)?.total;
    let last = traj.q.len() - 1;
    let e1 = dynamics::energy(&robot, &traj.q[last], &traj.dq[last])?.total;
    // τ is held constant, so E(h) − E(0) = ∫ q̇ᵀτ dt: compare with the quadratic prediction.
    Ok(Ex4Solution {
        bang_bang,
        energy_rate,
        acceleration_at_rest: ddq.clone(),
        energy_second_derivative,
        kinetic_second_derivative: dot(&ddq, &m_ddq),
        potential_second_derivative: dot(&gravity_at_rest, &ddq),
        feasibility_ratio,
        at_equilibrium,
        simulated_energy_change: e1 - e0,
        predicted_energy_change: 0.5 * energy_second_derivative * horizon * horizon,
        horizon,
        gravity_at_rest,
        half_gravity,
        max_abs_gravity,
        bounds,
    })
}

fn col(v: &[f64]) -> Col<f64> {
    Col::from_fn(v.len(), |i| v[i])
}

impl Ex4Solution {
    /// Why item ii) does not apply at an equilibrium (`None` when `g(q₀) ≠ 0`); the closing
    /// remark of the official solution.
    pub fn equilibrium_note(&self) -> Option<String> {
        if !self.at_equilibrium {
            return None;
        }
        let g = self.gravity_at_rest.iter().fold(0.0f64, |s, g| s.hypot(*g));
        let peak = self.max_abs_gravity.iter().copied().fold(0.0, f64::max);
        Some(format!(
            "q₀ is an unforced equilibrium: ‖g(q₀)‖ = {g:.3e} ≤ {:e} · max_i max_q |g_i(q)| = {}, so item ii)'s hypothesis g(q₀) ≠ 0 fails. \
             Then Ë = τᵀM⁻¹τ ≥ 0 for every τ, and τ = g(q₀)/2 ≈ 0 gives Ë ≈ 0: no torque decreases E at second order. \
             As the solution notes, either U(q₀) is above its minimum and higher time derivatives of E decide, or E(t₀) = U(q₀) is the global minimum of the total energy and cannot decrease.",
            ex2::GRAVITY_RTOL,
            number(peak)
        ))
    }

    /// Every answer, named for the JSON output and snapshots.
    pub fn answers(&self) -> Answers {
        let mut a = Answers::default();
        a.push("max_abs_g", "max_q |g_i(q)| (multi-start ascent)", &col(&self.max_abs_gravity));
        a.push("T", "bounds T_i = margin · max_q |g_i|", &col(&self.bounds));
        a.push("tau_i", "i) τ = −T sign(q̇), 0 for joints at rest", &col(&self.bang_bang));
        a.push("dE_i", "i) Ė = q̇ᵀτ = −Σ T_j |q̇_j|", self.energy_rate);
        a.push("g_rest", "ii) g(q₀)", &col(&self.gravity_at_rest));
        if let Some(note) = self.equilibrium_note() {
            a.push("equilibrium", "ii) q₀ is an equilibrium: the hypothesis g(q₀) ≠ 0 fails", note);
        }
        a.push("tau_ii", "ii) τ = g(q₀)/2", &col(&self.half_gravity));
        a.push("ddq_ii", "ii) q̈ = M⁻¹(τ − g)", &col(&self.acceleration_at_rest));
        a.push("ddE_ii", "ii) Ë = q̈ᵀτ = −¼ gᵀM⁻¹g", self.energy_second_derivative);
        a.push("ddT_ii", "ii) T̈ = q̈ᵀMq̈ = ¼ gᵀM⁻¹g", self.kinetic_second_derivative);
        a.push("ddU_ii", "ii) Ü = gᵀq̈ = −½ gᵀM⁻¹g", self.potential_second_derivative);
        a.push("feasibility", "max_i |τ_i|/T_i for τ = g/2 (≤ 1/(2·margin))", self.feasibility_ratio);
        a.push("horizon", "simulation horizon h (s)", self.horizon);
        a.push("E_change_simulated", "E(h) − E(0), RK4 from rest with τ ≡ g/2", self.simulated_energy_change);
        a.push("E_change_predicted", "Ë h²/2", self.predicted_energy_change);
        a
    }
}

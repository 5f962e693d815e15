//! Exercise 3: `u = NE₀(q, 0, 0)` for a 6R robot in a nonsingular configuration — zero in
//! free space, `Jᵀ(q) F_e` with an end-effector wrench — computed by Newton–Euler on a
//! published robot (PUMA 560, `fixtures/puma560.toml`).
//!
//! Wrench convention: `F_e = (f_e, μ_e)` is the wrench the end-effector exerts on the
//! environment, base frame, moment about the origin of frame `n`.

use super::answers::Answers;
use super::fixture::{parse_toml, Angle};
use crate::dynamics::{self, Gravity, Warning, Wrench};
use crate::error::{ensure_len, OracleError, Result};
use crate::kinematics::jacobian;
use crate::spec::{RobotFile, RobotSpec};
use faer::{Col, Mat};
use serde::Deserialize;
use std::path::{Path, PathBuf};

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Ex3File {
    robot: PathBuf,
    q: Vec<Angle>,
    wrench: Vec<f64>,
}

/// The data of Exercise 3: a robot, a configuration and a wrench.
#[derive(Clone, Debug)]
pub struct Ex3Fixture {
    /// The robot, read from the file the fixture's `robot` key names (the exam's PUMA 560).
    pub robot: RobotSpec,
    /// Configuration `q` (rad; the exam's Corke `qn = (0, π/4, π, 0, π/4, 0)`).
    pub q: Vec<f64>,
    /// `F_e = (f_x, f_y, f_z, μ_x, μ_y, μ_z)` (N, N·m): the wrench the end-effector exerts
    /// on the environment, base frame, moment about the origin of frame `n`.
    pub wrench: Vec<f64>,
}

impl Ex3Fixture {
    /// Reads a fixture; its `robot` path is relative to the fixture's folder.
    pub fn read(path: &Path) -> Result<Self> {
        Self::parse(super::fixture::Source::of(path), path.file_name().unwrap_or_default())
    }

    /// The fixture `name` of `source`, with the robot file it names from the same source.
    pub fn parse(source: super::fixture::Source<'_>, name: impl AsRef<Path>) -> Result<Self> {
        let (what, text) = source.read(name)?;
        let file: Ex3File = parse_toml(&what, &text)?;
        let (robot_what, robot_text) = source.read(&file.robot)?;
        let robot = RobotSpec::parse(&robot_what, &robot_text)?;
        let f = Ex3Fixture { robot, q: file.q.iter().map(|a| a.0).collect(), wrench: file.wrench };
        f.validate()?;
        Ok(f)
    }

    /// The exam's fixture, `fixtures/ex3.toml` with `fixtures/puma560.toml`, compiled in.
    pub fn exam() -> Result<Self> {
        Self::parse(super::fixture::Source::Exam, "ex3.toml")
    }

    /// Checks that `q` has one finite entry per joint and the wrench six finite entries.
    pub fn validate(&self) -> Result<()> {
        let chain = self.robot.chain()?;
        chain.check_joints("q", &self.q)?;
        ensure_len("wrench (f_x, f_y, f_z, μ_x, μ_y, μ_z)", 6, self.wrench.len())?;
        crate::error::ensure_finite("wrench", &self.wrench)
    }
}

/// The answers of Exercise 3.
#[derive(Clone, Debug)]
pub struct Ex3Solution {
    /// The physical inconsistencies of a lenient robot file (PUMA 560: links 1 and 3).
    pub warnings: Vec<Warning>,
    /// Geometric Jacobian `J(q)` (`6×n`, linear rows first, base frame).
    pub jacobian: Mat<f64>,
    /// Singular values of `J(q)`, non-increasing.
    pub singular_values: Vec<f64>,
    /// `NE₀(q, 0, 0)` in free space.
    pub free_space: Vec<f64>,
    /// `NE₀(q, 0, 0; F_e)`.
    pub with_wrench: Vec<f64>,
    /// `Jᵀ F_e`.
    pub jacobian_transpose_wrench: Vec<f64>,
    /// `NE(q, 0, 0)` = `g(q)`: what gravity would add (the exam's `NE₀` switches it off).
    pub gravity: Vec<f64>,
}

/// Solves Exercise 3: `NE₀(q, 0, 0)` without and with the wrench, and `Jᵀ F_e`;
/// [`OracleError::Singular`] when a 6-joint robot has `σ_min(J) < 1e-6 σ_max(J)`.
pub fn solve(f: &Ex3Fixture) -> Result<Ex3Solution> {
    f.validate()?;
    let (robot, warnings) = f.robot.robot()?;
    let n = robot.dof();
    let zero = vec![0.0; n];
    let j = jacobian(robot.chain(), &f.q)?;
    let singular_values = j.singular_values().map_err(|e| OracleError::Numerical { what: "SVD of J".into(), why: format!("{e:?}") })?;
    let smax = singular_values.first().copied().unwrap_or(0.0);
    let smin = singular_values.last().copied().unwrap_or(0.0);
    if n == 6 && smin < 1e-6 * smax {
        return Err(OracleError::Singular { what: "Jacobian J(q) (the exercise asks for a nonsingular configuration)".into(), sigma_min: smin, sigma_max: smax, max_condition: 1e6 });
    }
    let wrench = Wrench::from_slice(&f.wrench)?;
    let free_space = dynamics::inverse_dynamics(&robot, &f.q, &zero, &zero, Gravity::Off, None)?;
    let with_wrench = dynamics::inverse_dynamics(&robot, &f.q, &zero, &zero, Gravity::Off, Some(&wrench))?;
    let jacobian_transpose_wrench = (0..n).map(|k| (0..6).map(|r| j[(r, k)] * f.wrench[r]).sum()).collect();
    let gravity = dynamics::gravity_terms(&robot, &f.q)?;
    Ok(Ex3Solution { warnings, jacobian: j, singular_values, free_space, with_wrench, jacobian_transpose_wrench, gravity })
}

fn col(v: &[f64]) -> Col<f64> {
    Col::from_fn(v.len(), |i| v[i])
}

impl Ex3Solution {
    /// Every answer, named for the JSON output and snapshots.
    pub fn answers(&self) -> Answers {
        let mut a = Answers::default();
        let warnings = if self.warnings.is_empty() { "none".to_string() } else { self.warnings.iter().map(|w| w.to_string()).collect::<Vec<_>>().join("\n") };
        a.push("warnings", "physical inconsistencies of the published parameter set", warnings);
        a.push("J", "geometric Jacobian (linear rows first, base frame)", &self.jacobian);
        a.push("sigma_J", "singular values of J (nonsingular configuration)", &col(&self.singular_values));
        a.push("u_free", "i) NE₀(q, 0, 0) in free space", &col(&self.free_space));
        a.push("u_wrench", "ii) NE₀(q, 0, 0) with the wrench F_e", &col(&self.with_wrench));
        a.push("JT_Fe", "Jᵀ(q) F_e", &col(&self.jacobian_transpose_wrench));
        let diff = self.with_wrench.iter().zip(&self.jacobian_transpose_wrench).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
        a.push("max_abs_u_minus_JT_Fe", "max |NE₀(q,0,0;F_e) − Jᵀ F_e|", diff);
        a.push("g", "g(q): what NE (with gravity) would add", &col(&self.gravity));
        a
    }
}

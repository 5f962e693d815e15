//! Forward dynamics `q̈ = M(q)⁻¹ (τ − c(q, q̇) − g(q))` and a fixed-step RK4 integrator.
//!
//! The bias `c + g` is one Newton–Euler call `NE(q, q̇, 0)`; `M` comes from the CRBA and is
//! factored by Cholesky (`M = L Lᵀ`), which fails (an error, not a NaN) when `M` is not
//! positive definite, e.g. for a physically inconsistent parameter set.

use super::inertia_matrix::crba_unchecked;
use super::newton_euler::rnea_unchecked;
use super::robot::Robot;
use crate::error::{ensure_finite, ensure_len, OracleError, Result};
use faer::linalg::solvers::Solve;
use faer::{Mat, Side};

/// Joint accelerations under joint efforts `tau`, with the robot's gravity.
pub fn forward_dynamics(robot: &Robot, q: &[f64], dq: &[f64], tau: &[f64]) -> Result<Vec<f64>> {
    let chain = robot.chain();
    chain.check_joints("q", q)?;
    chain.check_joints("q̇", dq)?;
    chain.check_joints("τ", tau)?;
    forward_dynamics_unchecked(robot, q, dq, tau)
}

fn forward_dynamics_unchecked(
    robot: &Robot,
    q: &[f64],
    dq: &[f64],
    tau: &[f64],
) -> Result<Vec<f64>> {
    let n = robot.dof();
    let bias = rnea_unchecked(robot, q, Some(dq), None, robot.gravity(), None);
    let m = crba_unchecked(robot, q);
    let inertia = Mat::from_fn(n, n, |i, j| m[i * n + j]);
    let llt = inertia
        .llt(Side::Lower)
        .map_err(|e| OracleError::Physical {
            what: "inertia matrix M(q)".into(),
            why: format!("not positive definite (Cholesky: {e:?}) at q = {q:?}"),
        })?;
    let mut rhs = Mat::from_fn(n, 1, |i, _| tau[i] - bias[i]);
    llt.solve_in_place(rhs.as_mut());
    Ok((0..n).map(|i| rhs[(i, 0)]).collect())
}

/// A sampled trajectory: `q[k]`, `dq[k]` at time `time[k] = k dt` (`steps + 1` samples).
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory {
    /// Sample times `k dt` (s).
    pub time: Vec<f64>,
    /// Joint positions `q(t_k)` (rad or m).
    pub q: Vec<Vec<f64>>,
    /// Joint velocities `q̇(t_k)` (rad/s or m/s).
    pub dq: Vec<Vec<f64>>,
}

/// Integrates `ẋ = (q̇, q̈)` with the classical fixed-step Runge–Kutta 4 scheme from
/// `(q0, dq0)` at `t = 0`, with the joint efforts `torque(t, q, q̇)` (length `n`, finite).
pub fn simulate<F>(
    robot: &Robot,
    q0: &[f64],
    dq0: &[f64],
    torque: F,
    dt: f64,
    steps: usize,
) -> Result<Trajectory>
where
    F: Fn(f64, &[f64], &[f64]) -> Vec<f64>,
{
    let chain = robot.chain();
    chain.check_joints("q0", q0)?;
    chain.check_joints("q̇0", dq0)?;
    ensure_finite("time step", &[dt])?;
    if dt <= 0.0 {
        return Err(OracleError::Physical {
            what: "time step".into(),
            why: format!("dt = {dt} is not positive"),
        });
    }
    let n = robot.dof();
    let accel = |t: f64, q: &[f64], dq: &[f64]| -> Result<Vec<f64>> {
        let tau = torque(t, q, dq);
        ensure_len("torque(t, q, q̇)", n, tau.len())?;
        ensure_finite("torque(t, q, q̇)", &tau)?;
        forward_dynamics_unchecked(robot, q, dq, &tau)
    };
    let axpy = |x: &[f64], a: f64, y: &[f64]| -> Vec<f64> {
        x.iter().zip(y).map(|(x, y)| x + a * y).collect()
    };
    let mut traj = Trajectory {
        time: vec![0.0],
        q: vec![q0.to_vec()],
        dq: vec![dq0.to_vec()],
    };
    let (mut q, mut dq) = (q0.to_vec(), dq0.to_vec());
    for k in 0..steps {
        let t = k as f64 * dt;
        let (k1q, k1v) = (dq.clone(), accel(t, &q, &dq)?);
        let (q2, v2) = (axpy(&q, dt / 2.0, &k1q), axpy(&dq, dt / 2.0, &k1v));
        let (k2q, k2v) = (v2.clone(), accel(t + dt / 2.0, &q2, &v2)?);
        let (q3, v3) = (axpy(&q, dt / 2.0, &k2q), axpy(&dq, dt / 2.0, &k2v));
        let (k3q, k3v) = (v3.clone(), accel(t + dt / 2.0, &q3, &v3)?);
        let (q4, v4) = (axpy(&q, dt, &k3q), axpy(&dq, dt, &k3v));
        let (k4q, k4v) = (v4.clone(), accel(t + dt, &q4, &v4)?);
        for i in 0..n {
            q[i] += dt / 6.0 * (k1q[i] + 2.0 * k2q[i] + 2.0 * k3q[i] + k4q[i]);
            dq[i] += dt / 6.0 * (k1v[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i]);
        }
        ensure_finite("simulated state", &q)?;
        ensure_finite("simulated state", &dq)?;
        traj.time.push((k + 1) as f64 * dt);
        traj.q.push(q.clone());
        traj.dq.push(dq.clone());
    }
    Ok(traj)
}

//! Theorems of rigid-body dynamics (Exercises 2–4, generalised to any serial DH robot):
//! the structure of `M(q) q̈ + c(q, q̇) + g(q) = τ`, Newton–Euler, the factorization `S`,
//! the static wrench, the energy balance and the linear parametrization.
//!
//! The self-consistency theorems use only the submission's own outputs (its `M`, `c`, `g`,
//! `S`, `J`, energies); the differential ones compare it with the oracle. Finite
//! differences appear only here, as checks on a submission's outputs: the oracle's own
//! derivatives are exact (forward-mode AD). Hypotheses on the robots and states are those
//! of [`crate::strategies::robot_case`] (positive masses, positive definite barycentric
//! inertias satisfying the triangle inequality strictly, bounded states).

use super::answer;
use crate::compare::{col_close, ensure, mat_close, max_abs, Tol};
use crate::contract::{Answer, Dynamics};
use crate::strategies::{EnergyCase, PowerCase, RobotCase};
use crate::submissions::Oracle;
use faer::linalg::solvers::Solve;
use faer::{Col, Mat, Side};
use oracle::dynamics::Robot;
use oracle::regressor::{base_parameters, regressor, BaseParameterOptions};
use proptest::test_runner::TestCaseError;

fn col(v: &[f64]) -> Col<f64> {
    Col::from_fn(v.len(), |i| v[i])
}

/// `‖v‖∞`.
fn vmax(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |a, x| a.max(x.abs()))
}

/// `‖v‖₁`.
fn l1(v: &[f64]) -> f64 {
    v.iter().map(|x| x.abs()).sum()
}

/// A vector answer of length `n`, or a failure naming the method.
fn vector(method: &str, a: Answer<Vec<f64>>, n: usize) -> Result<Vec<f64>, super::CaseError> {
    let v = answer(method, a)?;
    ensure(v.len() == n, || format!("{method}: {} entries, expected {n}", v.len()))?;
    ensure(v.iter().all(|x| x.is_finite()), || format!("{method}: non-finite entries {v:?}"))?;
    Ok(v)
}

/// A matrix answer of shape `rows × cols`, or a failure naming the method.
fn matrix(method: &str, a: Answer<Mat<f64>>, rows: usize, cols: usize) -> Result<Mat<f64>, super::CaseError> {
    let m = answer(method, a)?;
    ensure(m.nrows() == rows && m.ncols() == cols, || format!("{method}: {}×{}, expected {rows}×{cols}", m.nrows(), m.ncols()))?;
    Ok(m)
}

fn inertia_of<S: Dynamics + ?Sized>(s: &S, robot: &Robot, q: &[f64]) -> Result<Mat<f64>, super::CaseError> {
    let n = robot.dof();
    matrix("inertia_matrix", s.inertia_matrix(robot, q), n, n)
}

/// `q + h v`.
fn along(q: &[f64], h: f64, v: &[f64]) -> Vec<f64> {
    q.iter().zip(v).map(|(q, v)| q + h * v).collect()
}

fn oracle_failure(what: &str, e: impl std::fmt::Display) -> TestCaseError {
    TestCaseError::fail(format!("the oracle failed on {what}: {e}"))
}

/// **M is symmetric positive definite.** `½ q̇ᵀ M(q) q̇` is the kinetic energy; with bodies
/// of positive mass and positive definite barycentric inertia it vanishes only when every
/// link is at rest, and since the twist of link `i` is that of link `i−1` plus `s_i q̇_i`
/// with `s_i ≠ 0`, only for `q̇ = 0`. Checked: `|M_ij − M_ji| ≤ 1e-12 · max|M|`, the Cholesky
/// factorization `M = L Lᵀ` (faer `llt`) exists, and the smallest eigenvalue is above the
/// round-off level of the largest, `λ_min > 100 n ε λ_max` (on the generated robots
/// `λ_min/λ_max` is many orders of magnitude larger).
pub fn inertia_matrix_symmetric_positive_definite<S: Dynamics + ?Sized>(s: &S, c: &RobotCase) -> super::Outcome {
    let n = c.robot.dof();
    let m = inertia_of(s, &c.robot, &c.q)?;
    let scale = max_abs(m.as_ref());
    for i in 0..n {
        for j in 0..i {
            ensure((m[(i, j)] - m[(j, i)]).abs() <= 1e-12 * scale, || {
                format!("M is not symmetric: M({i}, {j}) = {:.12e} but M({j}, {i}) = {:.12e}", m[(i, j)], m[(j, i)])
            })?;
        }
    }
    ensure(m.llt(Side::Lower).is_ok(), || format!("M has no Cholesky factorization (not positive definite):\n{m:?}"))?;
    let eig = m.self_adjoint_eigenvalues(Side::Lower).map_err(|e| TestCaseError::fail(format!("eigenvalues of M: {e:?}")))?;
    let (lo, hi) = (eig[0], eig[n - 1]);
    ensure(lo > 100.0 * n as f64 * f64::EPSILON * hi, || format!("M is numerically semidefinite: λ_min = {lo:.3e}, λ_max = {hi:.3e}"))
}

/// **`S(q, q̇) q̇ = c(q, q̇)`**, the defining property of a factorization of the velocity
/// terms. It holds for the Christoffel factorization but does not characterise it (see
/// [`mdot_minus_two_s_is_skew_symmetric`]). Tolerance `1e-9` relative to
/// `max(max|S| ‖q̇‖₁, max|c|)`.
pub fn factorization_reproduces_velocity_terms<S: Dynamics + ?Sized>(s: &S, c: &RobotCase) -> super::Outcome {
    let n = c.robot.dof();
    let f = matrix("factorization", s.factorization(&c.robot, &c.q, &c.dq), n, n)?;
    let v = vector("velocity_terms", s.velocity_terms(&c.robot, &c.q, &c.dq), n)?;
    let tol = Tol::scaled(1e-9, (max_abs(f.as_ref()) * l1(&c.dq)).max(vmax(&v)));
    col_close("S(q, q̇) q̇ (must equal c(q, q̇))", &(&f * col(&c.dq)), &col(&v), tol)
}

/// Step `h` of the central differences of `M` along the motion.
pub const MDOT_STEP: f64 = 1e-6;

/// **`Ṁ − 2S` is skew-symmetric** for the Christoffel factorization
/// `S_ij = Σ_k Γ_ijk q̇_k`, `Γ_ijk = ½ (∂M_ij/∂q_k + ∂M_ik/∂q_j − ∂M_jk/∂q_i)`: then
/// `S_ij + S_ji = Σ_k ∂M_ij/∂q_k q̇_k = Ṁ_ij`. `Ṁ` is the submission's own, from central
/// differences of its `M` along the motion, `Ṁ ≈ (M(q + h q̇) − M(q − h q̇)) / 2h` with
/// `h =` [`MDOT_STEP`]; truncation `h²/6 ‖d³M/dt³‖` and round-off `ε max|M| / h` are both
/// below `1e-9 max|M|` on the generated states (`‖q̇‖∞ ≤ 2`). With `N = Ṁ − 2S`, checked:
/// `|N_ij + N_ji| ≤ 1e-6 · (max|M| max(‖q̇‖∞, 1) + max|S|)`. A factorization that
/// reproduces `c` but is not Christoffel's (e.g. `Ṁ − ½ (∂(M q̇)/∂q)ᵀ`) fails here.
pub fn mdot_minus_two_s_is_skew_symmetric<S: Dynamics + ?Sized>(s: &S, c: &RobotCase) -> super::Outcome {
    let n = c.robot.dof();
    let h = MDOT_STEP;
    let plus = inertia_of(s, &c.robot, &along(&c.q, h, &c.dq))?;
    let minus = inertia_of(s, &c.robot, &along(&c.q, -h, &c.dq))?;
    let m = inertia_of(s, &c.robot, &c.q)?;
    let mdot = (&plus - &minus) * faer::Scale(0.5 / h);
    let f = matrix("factorization", s.factorization(&c.robot, &c.q, &c.dq), n, n)?;
    let nmat = &mdot - &f * faer::Scale(2.0);
    let sym = &nmat + nmat.transpose();
    let tol = Tol::scaled(1e-6, max_abs(m.as_ref()) * vmax(&c.dq).max(1.0) + max_abs(f.as_ref()));
    mat_close("(Ṁ − 2S) + (Ṁ − 2S)ᵀ (Ṁ by central differences of M; must be 0)", sym.as_ref(), Mat::<f64>::zeros(n, n).as_ref(), tol)
}

/// **`S` is the Christoffel factorization of the submission's own `M`:**
/// `S_ij = Σ_k Γ_ijk q̇_k`, `Γ_ijk = ½ (∂M_ij/∂q_k + ∂M_ik/∂q_j − ∂M_jk/∂q_i)`, the partials by
/// central differences of its `M` with step [`MDOT_STEP`] (errors `≲ 1e-9 max|M|` as in
/// [`mdot_minus_two_s_is_skew_symmetric`]). This pins `S` down, where `S q̇ = c` and the
/// skew symmetry do not: `S + A` with `A` skew and `A q̇ = 0` satisfies both. Tolerance
/// `1e-6` relative to `max|M| max(‖q̇‖₁, 1) + max|S|`.
pub fn factorization_is_christoffel<S: Dynamics + ?Sized>(s: &S, c: &RobotCase) -> super::Outcome {
    let n = c.robot.dof();
    let h = MDOT_STEP;
    let mut partials = Vec::with_capacity(n);
    for k in 0..n {
        let mut e = vec![0.0; n];
        e[k] = 1.0;
        let plus = inertia_of(s, &c.robot, &along(&c.q, h, &e))?;
        let minus = inertia_of(s, &c.robot, &along(&c.q, -h, &e))?;
        partials.push((&plus - &minus) * faer::Scale(0.5 / h));
    }
    let christoffel = Mat::from_fn(n, n, |i, j| {
        (0..n).map(|k| 0.5 * (partials[k][(i, j)] + partials[j][(i, k)] - partials[i][(j, k)]) * c.dq[k]).sum::<f64>()
    });
    let m = inertia_of(s, &c.robot, &c.q)?;
    let f = matrix("factorization", s.factorization(&c.robot, &c.q, &c.dq), n, n)?;
    let tol = Tol::scaled(1e-6, max_abs(m.as_ref()) * l1(&c.dq).max(1.0) + max_abs(f.as_ref()));
    mat_close("S(q, q̇) (must equal Σ_k Γ_ijk q̇_k from central differences of M)", f.as_ref(), christoffel.as_ref(), tol)
}

/// **Newton–Euler is the dynamic model: `NE(q, q̇, q̈) = M(q) q̈ + c(q, q̇) + g(q)`** with the
/// submission's own `M`, `c`, `g` (the robot's gravity, no wrench): `NE` is affine in `q̈`
/// with slope `M`, and its value at `q̈ = 0` is the part quadratic in `q̇` (`c`) plus the part
/// at rest (`g`). Tolerance `1e-9` relative to the largest of `max|M| ‖q̈‖₁`, `max|c|`,
/// `max|g|`, `max|τ|`.
pub fn newton_euler_equals_model_terms<S: Dynamics + ?Sized>(s: &S, c: &RobotCase) -> super::Outcome {
    let (r, n) = (&c.robot, c.robot.dof());
    let tau = vector("inverse_dynamics", s.inverse_dynamics(r, &c.q, &c.dq, &c.ddq, true, None), n)?;
    let m = inertia_of(s, r, &c.q)?;
    let v = vector("velocity_terms", s.velocity_terms(r, &c.q, &c.dq), n)?;
    let g = vector("gravity_terms", s.gravity_terms(r, &c.q), n)?;
    let model = &m * col(&c.ddq) + col(&v) + col(&g);
    let scale = (max_abs(m.as_ref()) * l1(&c.ddq)).max(vmax(&v)).max(vmax(&g)).max(vmax(&tau));
    col_close("NE(q, q̇, q̈) (must equal M q̈ + c + g)", &col(&tau), &model, Tol::scaled(1e-9, scale))
}

/// **`NE₀(q, 0, 0) = 0`**: at rest, without gravity and without a wrench no effort is
/// needed (every link wrench `m a`, `h × a` vanishes with `a = 0`). Tolerance `1e-9`
/// relative to `max|g(q)|` (the submission's gravity terms), at least `1e-9`.
pub fn newton_euler_at_rest_without_gravity_is_zero<S: Dynamics + ?Sized>(s: &S, c: &RobotCase) -> super::Outcome {
    let (r, n) = (&c.robot, c.robot.dof());
    let zero = vec![0.0; n];
    let tau = vector("inverse_dynamics", s.inverse_dynamics(r, &c.q, &zero, &zero, false, None), n)?;
    let g = vector("gravity_terms", s.gravity_terms(r, &c.q), n)?;
    col_close("NE₀(q, 0, 0) (must be 0)", &col(&tau), &col(&zero), Tol::scaled(1e-9, vmax(&g)))
}

/// **`NE₀(q, 0, 0; F_e) = J(q)ᵀ F_e`** with the submission's own geometric Jacobian: by
/// virtual work, the efforts that hold the robot at rest while the end-effector exerts
/// `F_e = (f_e, μ_e)` on the environment (base frame, moment about `O_n`) deliver the power
/// `q̇ᵀτ = (J q̇)ᵀ F_e` for every virtual `q̇`. Tolerance `1e-9` relative to
/// `max|J| ‖F_e‖₁`.
pub fn static_wrench_is_jacobian_transpose<S: Dynamics + ?Sized>(s: &S, c: &RobotCase) -> super::Outcome {
    let (r, n) = (&c.robot, c.robot.dof());
    let zero = vec![0.0; n];
    let tau = vector("inverse_dynamics", s.inverse_dynamics(r, &c.q, &zero, &zero, false, Some(c.wrench)), n)?;
    let j = matrix("jacobian", s.jacobian(r, &c.q), 6, n)?;
    let jt_f = j.transpose() * col(&c.wrench);
    col_close("NE₀(q, 0, 0; F_e) (must equal Jᵀ F_e)", &col(&tau), &jt_f, Tol::scaled(1e-9, max_abs(j.as_ref()) * l1(&c.wrench)))
}

/// **A wrench adds `Jᵀ F_e` in motion too: `NE(q, q̇, q̈; F_e) − NE(q, q̇, q̈) = J(q)ᵀ F_e`**
/// (the robot's gravity), with the submission's own `J`: the tip load enters the backward
/// recursion linearly and does not depend on the motion. Tolerance `1e-9` relative to the
/// largest of `max|J| ‖F_e‖₁` and `max|NE|`.
pub fn wrench_adds_jacobian_transpose_in_motion<S: Dynamics + ?Sized>(s: &S, c: &RobotCase) -> super::Outcome {
    let (r, n) = (&c.robot, c.robot.dof());
    let loaded = vector("inverse_dynamics", s.inverse_dynamics(r, &c.q, &c.dq, &c.ddq, true, Some(c.wrench)), n)?;
    let free = vector("inverse_dynamics", s.inverse_dynamics(r, &c.q, &c.dq, &c.ddq, true, None), n)?;
    let j = matrix("jacobian", s.jacobian(r, &c.q), 6, n)?;
    let scale = (max_abs(j.as_ref()) * l1(&c.wrench)).max(vmax(&loaded)).max(vmax(&free));
    col_close("NE(q, q̇, q̈; F_e) − NE(q, q̇, q̈) (must equal Jᵀ F_e)", &(col(&loaded) - col(&free)), &(j.transpose() * col(&c.wrench)), Tol::scaled(1e-9, scale))
}

/// **`g(q) = (∂U/∂q)ᵀ`** with the submission's own potential energy: the gravity terms are
/// the generalised forces of the potential. `∂U/∂q_k` by central differences with step
/// `1e-5` (truncation `≤ 2·10⁻¹¹ max|∂³U/∂q_k³|`, round-off `≈ 2·10⁻¹¹ |U|`). Tolerance
/// `1e-6` relative to `max(|U(q)|, max|g|)`.
pub fn gravity_terms_are_potential_gradient<S: Dynamics + ?Sized>(s: &S, c: &RobotCase) -> super::Outcome {
    let (r, n) = (&c.robot, c.robot.dof());
    let g = vector("gravity_terms", s.gravity_terms(r, &c.q), n)?;
    let zero = vec![0.0; n];
    let u = |q: &[f64]| answer("energy", s.energy(r, q, &zero)).map(|e| e.1);
    let h = 1e-5;
    let u0 = u(&c.q)?;
    let mut fd = vec![0.0; n];
    for (k, d) in fd.iter_mut().enumerate() {
        let mut e = vec![0.0; n];
        e[k] = 1.0;
        *d = (u(&along(&c.q, h, &e))? - u(&along(&c.q, -h, &e))?) / (2.0 * h);
    }
    col_close("g(q) (must equal ∂U/∂q by central differences)", &col(&g), &col(&fd), Tol::scaled(1e-6, u0.abs().max(vmax(&g))))
}

/// **`T(q, q̇) = ½ q̇ᵀ M(q) q̇`** with the submission's own kinetic energy and `M`.
/// Tolerance `1e-9` relative to `max|M| ‖q̇‖₁²`.
pub fn kinetic_energy_is_quadratic_form<S: Dynamics + ?Sized>(s: &S, c: &RobotCase) -> super::Outcome {
    let (t, _) = answer("energy", s.energy(&c.robot, &c.q, &c.dq))?;
    let m = inertia_of(s, &c.robot, &c.q)?;
    let dq = col(&c.dq);
    let quad = 0.5 * (dq.transpose() * &m * &dq);
    let tol = Tol::scaled(1e-9, max_abs(m.as_ref()) * l1(&c.dq).powi(2));
    ensure(tol.matches(t, quad), || format!("T = {t:.12e}, but ½ q̇ᵀ M q̇ = {quad:.12e}"))
}

/// **`NE(q, q̇, q̈; F_e)` equals the oracle's** (the robot's gravity and the case's wrench):
/// the inverse dynamics of a given robot is unique. Tolerance `1e-8` relative to the
/// oracle's magnitudes (`max|τ|`, `max|M| ‖q̈‖₁`, `max|J| ‖F_e‖₁`).
pub fn inverse_dynamics_matches_oracle<S: Dynamics + ?Sized>(s: &S, c: &RobotCase) -> super::Outcome {
    let (r, n) = (&c.robot, c.robot.dof());
    let got = vector("inverse_dynamics", s.inverse_dynamics(r, &c.q, &c.dq, &c.ddq, true, Some(c.wrench)), n)?;
    let expected = Oracle.inverse_dynamics(r, &c.q, &c.dq, &c.ddq, true, Some(c.wrench)).map_err(|e| oracle_failure("NE", e))?;
    let m = Oracle.inertia_matrix(r, &c.q).map_err(|e| oracle_failure("M", e))?;
    let j = Oracle.jacobian(r, &c.q).map_err(|e| oracle_failure("J", e))?;
    let scale = vmax(&expected).max(max_abs(m.as_ref()) * l1(&c.ddq)).max(max_abs(j.as_ref()) * l1(&c.wrench));
    col_close("NE(q, q̇, q̈; F_e) (must equal the oracle's)", &col(&got), &col(&expected), Tol::scaled(1e-8, scale))
}

/// **`M(q)` equals the oracle's** (the inertia matrix of a given robot is unique).
/// Tolerance `1e-8` relative to `max|M|`.
pub fn inertia_matrix_matches_oracle<S: Dynamics + ?Sized>(s: &S, c: &RobotCase) -> super::Outcome {
    let got = inertia_of(s, &c.robot, &c.q)?;
    let expected = Oracle.inertia_matrix(&c.robot, &c.q).map_err(|e| oracle_failure("M", e))?;
    mat_close("M(q) (must equal the oracle's)", got.as_ref(), expected.as_ref(), Tol::scaled(1e-8, max_abs(expected.as_ref())))
}

/// `Σ_i m_i ‖g₀‖ · max(‖p_ci‖, 1)` (`g₀` the gravity vector): a bound on `|U|` and on the
/// gravity torques' magnitude from the robot's data at `q`.
fn weight_scale(r: &Robot, q: &[f64]) -> Result<f64, TestCaseError> {
    let frames = oracle::kinematics::forward_kinematics(r.chain(), q).map_err(|e| oracle_failure("forward kinematics", e))?;
    let g0 = oracle::vec3::Vec3(r.gravity()).norm();
    Ok(r.bodies().iter().zip(&frames[1..]).map(|(b, f)| b.mass * g0 * f.apply(oracle::vec3::Vec3(b.com)).norm().max(1.0)).sum())
}

/// **`g(q)` equals the oracle's.** Tolerance `1e-8` relative to the weight scale
/// `Σ_i m_i ‖g₀‖ · max(‖p_ci‖, 1)` (`g₀` the gravity vector, `p_ci` the centres of mass at `q`).
pub fn gravity_terms_match_oracle<S: Dynamics + ?Sized>(s: &S, c: &RobotCase) -> super::Outcome {
    let (r, n) = (&c.robot, c.robot.dof());
    let got = vector("gravity_terms", s.gravity_terms(r, &c.q), n)?;
    let expected = Oracle.gravity_terms(r, &c.q).map_err(|e| oracle_failure("g", e))?;
    col_close("g(q) (must equal the oracle's)", &col(&got), &col(&expected), Tol::scaled(1e-8, weight_scale(r, &c.q)?))
}

/// **`T` and `U` equal the oracle's.** `T(q, q̇)` is unique, and the contract fixes the
/// reference of `U = −Σ m_i gᵀ p_ci` (zero at the base origin), so a `U` from another
/// reference, a constant offset that `g = ∂U/∂q` and the energy balance cannot see, fails.
/// Tolerances `1e-8` relative to `max|M| ‖q̇‖₁²` (T) and to the weight scale
/// `Σ_i m_i ‖g₀‖ · max(‖p_ci‖, 1)` (U; as in [`gravity_terms_match_oracle`]).
pub fn energy_matches_oracle<S: Dynamics + ?Sized>(s: &S, c: &RobotCase) -> super::Outcome {
    let r = &c.robot;
    let (t, u) = answer("energy", s.energy(r, &c.q, &c.dq))?;
    let (t_ref, u_ref) = Oracle.energy(r, &c.q, &c.dq).map_err(|e| oracle_failure("the energy", e))?;
    let m = Oracle.inertia_matrix(r, &c.q).map_err(|e| oracle_failure("M", e))?;
    let t_tol = Tol::scaled(1e-8, max_abs(m.as_ref()) * l1(&c.dq).powi(2));
    ensure(t_tol.matches(t, t_ref), || format!("T = {t:.12e}, expected {t_ref:.12e}"))?;
    let u_tol = Tol::scaled(1e-8, weight_scale(r, &c.q)?);
    ensure(u_tol.matches(u, u_ref), || format!("U = {u:.12e}, expected {u_ref:.12e} (U = −Σ m_i gᵀ p_ci, zero at the base origin; difference {:.6e})", u - u_ref))
}

/// **The geometric Jacobian of `O_n` equals the oracle's** (6×n, linear rows first).
/// Tolerance `1e-9` relative to `max|J|`.
pub fn jacobian_matches_oracle<S: Dynamics + ?Sized>(s: &S, c: &RobotCase) -> super::Outcome {
    let got = matrix("jacobian", s.jacobian(&c.robot, &c.q), 6, c.robot.dof())?;
    let expected = Oracle.jacobian(&c.robot, &c.q).map_err(|e| oracle_failure("J", e))?;
    mat_close("J(q) (must equal the oracle's)", got.as_ref(), expected.as_ref(), Tol::scaled(1e-9, max_abs(expected.as_ref())))
}

/// Largest joint displacement (rad or m) per step of the power-balance stencil in motion:
/// the step is `h = POWER_STEP / ω` (see [`energy_balance_along_own_motion`]).
pub const POWER_STEP: f64 = 1e-3;
/// The same at rest, where the second difference's round-off `∝ 1/h²` needs a longer step.
pub const POWER_STEP_AT_REST: f64 = 3e-3;
/// Tolerance of the power balance, relative to the power scale of its terms.
pub const POWER_RTOL: f64 = 1e-6;
/// Round-off assumed for one energy value, relative to `max|T| + Σ m_i ‖g₀‖ max(‖p_ci‖, 1)`
/// (about `450 ε`: sums over up to 7 links of products of chained rotations).
pub const ENERGY_ROUNDOFF: f64 = 1e-13;

/// The submission's own model at one state.
struct OwnModel {
    /// `q̈ = M⁻¹ (τ − c − g)`.
    ddq: Vec<f64>,
    /// `c(q, q̇)`.
    c: Vec<f64>,
    /// `g(q)`.
    g: Vec<f64>,
}

/// `q̈ = M⁻¹ (τ − c − g)` from the submission's own `M`, `c`, `g` (Cholesky), with its `c`
/// and `g`.
fn own_forward_dynamics<S: Dynamics + ?Sized>(s: &S, r: &Robot, q: &[f64], dq: &[f64], tau: &[f64]) -> Result<OwnModel, super::CaseError> {
    let n = r.dof();
    let m = inertia_of(s, r, q)?;
    let c = vector("velocity_terms", s.velocity_terms(r, q, dq), n)?;
    let g = vector("gravity_terms", s.gravity_terms(r, q), n)?;
    let llt = m.llt(Side::Lower).map_err(|e| TestCaseError::fail(format!("M(q) is not positive definite ({e:?}) at q = {q:?}")))?;
    let mut rhs = Mat::from_fn(n, 1, |i, _| tau[i] - c[i] - g[i]);
    llt.solve_in_place(rhs.as_mut());
    Ok(OwnModel { ddq: (0..n).map(|i| rhs[(i, 0)]).collect(), c, g })
}

/// `Σ_i |x_i| (|τ_i| + |c_i| + |g_i|)`: the size of the terms of `xᵀτ = xᵀ(M q̈ + c + g)`.
fn power_scale(x: &[f64], tau: &[f64], own: &OwnModel) -> f64 {
    (0..x.len()).map(|i| x[i].abs() * (tau[i].abs() + own.c[i].abs() + own.g[i].abs())).sum()
}

/// The power balance of the submission's own model at `(q, q̇)` under the effort `τ`; see
/// [`energy_balance_along_own_motion`].
fn power_balance<S: Dynamics + ?Sized>(s: &S, r: &Robot, q: &[f64], dq: &[f64], tau: &[f64]) -> super::Outcome {
    // The energy first: a submission without it is told so before its model is asked.
    let (t0, u0) = answer("energy", s.energy(r, q, dq))?;
    let own = own_forward_dynamics(s, r, q, dq, tau)?;
    let ddq = &own.ddq;
    let at_rest = dq.iter().all(|v| *v == 0.0);
    let omega = vmax(dq).max(vmax(ddq).sqrt()).max(1.0);
    let h = if at_rest { POWER_STEP_AT_REST } else { POWER_STEP } / omega;
    // f_k = E(γ(kh)), γ(s) = (q + s q̇ + ½ s² q̈, q̇ + s q̈), k = −2 … 2.
    let mut f = [0.0; 5];
    f[2] = t0 + u0;
    let mut kinetic = t0.abs();
    for k in [-2i32, -1, 1, 2] {
        let sk = f64::from(k) * h;
        let qs: Vec<f64> = (0..q.len()).map(|i| q[i] + sk * dq[i] + 0.5 * sk * sk * ddq[i]).collect();
        let (t, u) = answer("energy", s.energy(r, &qs, &along(dq, sk, ddq)))?;
        ensure(t.is_finite() && u.is_finite(), || format!("energy: non-finite (T, U) = ({t}, {u}) at q = {qs:?}"))?;
        f[(k + 2) as usize] = t + u;
        kinetic = kinetic.max(t.abs());
    }
    let eta = ENERGY_ROUNDOFF * (kinetic + weight_scale(r, q)?);
    let (what, stencil, claim, scale, roundoff) = if at_rest {
        let d2 = (-f[0] + 16.0 * f[1] - 30.0 * f[2] + 16.0 * f[3] - f[4]) / (12.0 * h * h);
        let claim: f64 = ddq.iter().zip(tau).map(|(a, t)| a * t).sum();
        ("from rest, d²E/dt² (must equal q̈ᵀτ)", d2, claim, power_scale(ddq, tau, &own), 16.0 / 3.0 * eta / (h * h))
    } else {
        let d1 = (f[0] - 8.0 * f[1] + 8.0 * f[3] - f[4]) / (12.0 * h);
        let claim: f64 = dq.iter().zip(tau).map(|(v, t)| v * t).sum();
        ("dE/dt (must equal q̇ᵀτ)", d1, claim, power_scale(dq, tau, &own), 1.5 * eta / h)
    };
    let tol = Tol::scaled(POWER_RTOL, scale).abs + roundoff;
    ensure((stencil - claim).abs() <= tol, || {
        format!(
            "{what}: {stencil:.9e} (five-point difference of the submission's E = T + U along its own motion, step {h:.3e} s), but {claim:.9e} (residual {:.3e}, tolerance {tol:.1e}); q̈ = M⁻¹(τ − c − g) = {ddq:?} at q = {q:?}, q̇ = {dq:?}, τ = {tau:?}",
            stencil - claim
        )
    })
}

/// **Energy balance: `E(t) − E(0) = ∫₀ᵗ q̇ᵀτ dt` along every motion of the submission's own
/// model**, checked in its differential form at the case's state `(q, q̇)` and effort `τ`
/// ([`crate::strategies::power_case`]: at rest or `τ = 0` with probability ¼ each). The
/// model is the submission's `q̈ = M⁻¹(τ − c − g)` (its `M`, `c`, `g`, Cholesky), the energy
/// its `E = T + U` (`energy`). Claim: `Ė = q̇ᵀτ`; at rest (`q̇ = 0`, where `Ė = 0 = q̇ᵀτ`
/// says nothing) `Ë = q̈ᵀτ`.
///
/// Why it holds: `Ė = q̇ᵀ(M q̈ + ½ Ṁ q̇ + g) = q̇ᵀτ + q̇ᵀ(½ Ṁ q̇ − c)` and `q̇ᵀc = ½ q̇ᵀṀq̇`
/// (`Ṁ − 2S` skew). Integrating along a motion gives the balance; differentiating
/// `Ė = q̇ᵀτ` at rest gives `Ë = q̈ᵀτ + q̇ᵀτ̇ = q̈ᵀτ`. Conversely the balance along every
/// motion is `Ė = q̇ᵀτ` at every state: checking it at independent states, each a motion's
/// start, misses no violation that an integral over one motion would average out.
///
/// How `Ė` is measured: it depends on the motion through `(q, q̇, q̈)` only, so it is
/// `f′(0)` for `f(s) = E(γ(s))` along the motion's Taylor polynomial
/// `γ(s) = (q + s q̇ + ½ s² q̈, q̇ + s q̈)`. At rest `f(s) = F(s²/2)` with
/// `F(σ) = σ q̈ᵀM(q + σq̈)q̈ + U(q + σq̈)`, so `f″(0) = F′(0) = q̈ᵀMq̈ + gᵀq̈`, which is `Ë(0)`
/// of the motion: `∂T/∂q̇ = Mq̇` vanishes at rest, so `q⃛` does not enter. From the five
/// values `f_k = f(kh)`, `k = −2 … 2` (five energy calls, with `M`, `c`, `g`: eight per case):
/// - `Ė ≈ (f₋₂ − 8f₋₁ + 8f₁ − f₂)/(12h)`, error `≤ h⁴/30 · max|f⁽⁵⁾| + (3/2) η/h`;
/// - `Ë ≈ (−f₋₂ + 16f₋₁ − 30f₀ + 16f₁ − f₂)/(12h²)`, error `≤ h⁴/90 · max|f⁽⁶⁾| + (16/3) η/h²`,
///
/// `η` the round-off of one energy value. The step follows the motion's time scale:
/// `h = δ/ω`, `ω = max(‖q̇‖∞, ‖q̈‖∞^½, 1 s⁻¹)`, so the stencil moves each joint by at most
/// `2δ + 2δ²` and `h^k f⁽ᵏ⁾` is the `k`-th derivative of `E` over such a displacement:
/// the truncation is `O(δ⁴)` relative to the terms of the claim, with
/// `δ =` [`POWER_STEP`] (`δ⁴ = 10⁻¹²`) in motion and [`POWER_STEP_AT_REST`] (`δ⁴ ≈ 10⁻¹⁰`)
/// at rest.
///
/// Checked: `|stencil − claim| ≤` [`POWER_RTOL`]` · max(P, 1) + ρ`, where
/// `P = Σ_i |x_i| (|τ_i| + |c_i| + |g_i|)` (`x = q̇` in motion, `x = q̈` at rest) bounds the
/// terms `xᵀMq̈ = xᵀ(τ − c − g)`, `xᵀc`, `xᵀg` whose sum is the claim, and `ρ` is the
/// stencil's round-off with `η =` [`ENERGY_ROUNDOFF`]` · (max_k |T_k| + Σ m_i ‖g₀‖ max(‖p_ci‖, 1))`
/// (`MIDTERM_TOLERANCE` scales the first term only: `ρ` bounds round-off, it is no choice).
/// On 120 000 cases (seeds 1–20; per seed 1 500 of this check and 1 500 of
/// [`energy_conserved_in_free_motion`], for the oracle and for the independent
/// implementation; 30 000 of them at rest) the largest residual was `1.3·10⁻³` of this
/// tolerance at rest and `7·10⁻⁵` in motion: the truncation, which the tolerance does not
/// include, stays far below it. The `δ⁴` law, on the same cases: at rest with `δ = 10⁻²`
/// (`× 3.3`) it was `0.17` (`× 130`; `3.3⁴ = 123`), in motion with `δ = 2·10⁻³` `1.0·10⁻³`
/// (`× 14.5`; `2⁴ = 16`).
pub fn energy_balance_along_own_motion<S: Dynamics + ?Sized>(s: &S, c: &PowerCase) -> super::Outcome {
    power_balance(s, &c.case.robot, &c.case.q, &c.case.dq, &c.tau)
}

/// **Without efforts the energy is conserved**: the special case `τ = 0` of
/// [`energy_balance_along_own_motion`] (same stencil and tolerance) at the case's `(q, q̇)`
/// ([`crate::strategies::free_motion_case`]: at rest with probability ¼), a free motion
/// under gravity: `Ė = 0`, and from rest `Ë = 0`.
pub fn energy_conserved_in_free_motion<S: Dynamics + ?Sized>(s: &S, c: &RobotCase) -> super::Outcome {
    power_balance(s, &c.robot, &c.q, &c.dq, &vec![0.0; c.robot.dof()])
}

/// **The oracle's forward dynamics inverts Newton–Euler:**
/// `forward_dynamics(q, q̇, NE(q, q̇, q̈)) = q̈` (`M` is invertible). Tolerance `1e-7`
/// relative to `max(‖q̈‖∞, 1)` times the condition number `λ_max/λ_min` of `M`, capped at
/// `1e4` (the error of a Cholesky solve grows with it). (About the oracle itself: the
/// contract has no forward dynamics.)
pub fn forward_dynamics_inverts_newton_euler(c: &RobotCase) -> super::Outcome {
    let r = &c.robot;
    let tau = Oracle.inverse_dynamics(r, &c.q, &c.dq, &c.ddq, true, None).map_err(|e| oracle_failure("NE", e))?;
    let ddq = oracle::dynamics::forward_dynamics(r, &c.q, &c.dq, &tau).map_err(|e| oracle_failure("the forward dynamics", e))?;
    let m = Oracle.inertia_matrix(r, &c.q).map_err(|e| oracle_failure("M", e))?;
    let eig = m.self_adjoint_eigenvalues(Side::Lower).map_err(|e| TestCaseError::fail(format!("eigenvalues of M: {e:?}")))?;
    let kappa = (eig[eig.len() - 1] / eig[0]).min(1e4);
    col_close("forward_dynamics(q, q̇, NE(q, q̇, q̈)) (must equal q̈)", &col(&ddq), &col(&c.ddq), Tol::scaled(1e-7 * kappa.max(1.0), vmax(&c.ddq)))
}

/// Time step of [`oracle_simulation_balances_energy`] (s).
pub const ENERGY_DT: f64 = 2.5e-4;
/// Number of RK4 steps of [`oracle_simulation_balances_energy`] (even, for Simpson's rule):
/// `T = 0.2 s`.
pub const ENERGY_STEPS: usize = 800;
/// Tolerance of [`oracle_simulation_balances_energy`], relative to the energy scale of the
/// motion.
pub const ENERGY_RTOL: f64 = 1e-6;

/// **The oracle's `simulate` keeps the energy balance `E(t) − E(0) = ∫₀ᵗ q̇ᵀτ dt`**, the
/// integral form of [`energy_balance_along_own_motion`], along its classical RK4 motion
/// (`dt =` [`ENERGY_DT`], [`ENERGY_STEPS`] steps: 0.2 s) from the case's `(q, q̇)` under the
/// smooth effort `τ(t) = M(q₀) a(t)` of [`crate::strategies::SmoothTorque`], with the
/// oracle's `E = T + U`. Work by Simpson's rule on the samples. Checked at every even
/// sample: `|E − E(0) − W| ≤` [`ENERGY_RTOL`]` · max(scale, 1)`, `scale` the largest of `T`,
/// `|U − U(0)|` and `∫|q̇ᵀτ| dt` over the motion. (About the oracle itself.)
///
/// Drift bound: RK4 and Simpson are `O(dt⁴)`. The generated motions reach `‖q̇‖∞ ≈ 35 rad/s`
/// (light distal links swinging under gravity) with `λ_min(M)/λ_max(M)` down to `2·10⁻⁵`;
/// on 6000 cases (seeds 1, 2, 7) the largest drift was `4·10⁻³` of the tolerance at this
/// `dt`, and `0.97` of it at `4 dt` (the `dt⁴` law: a factor 256 per factor 4).
pub fn oracle_simulation_balances_energy(c: &EnergyCase) -> super::Outcome {
    let r = &c.case.robot;
    let motion = oracle::dynamics::simulate(r, &c.case.q, &c.case.dq, |t, _, _| c.torque.at(t), ENERGY_DT, ENERGY_STEPS).map_err(|e| oracle_failure("simulate", e))?;
    let energy = |q: &[f64], dq: &[f64]| Oracle.energy(r, q, dq).map_err(|e| oracle_failure("the energy", e));
    let samples = motion.time.len();
    let mut energies = Vec::with_capacity(samples);
    let mut power = Vec::with_capacity(samples);
    for k in 0..samples {
        energies.push(energy(&motion.q[k], &motion.dq[k])?);
        power.push(motion.dq[k].iter().zip(c.torque.at(motion.time[k])).map(|(v, f)| v * f).sum::<f64>());
    }
    let dt = ENERGY_DT;
    let (t0, u0) = energies[0];
    let mut work = vec![0.0; samples];
    let mut absolute_work = 0.0f64;
    let mut scale = 0.0f64;
    for k in (2..samples).step_by(2) {
        work[k] = work[k - 2] + dt / 3.0 * (power[k - 2] + 4.0 * power[k - 1] + power[k]);
        absolute_work += dt / 2.0 * (power[k - 2].abs() + 2.0 * power[k - 1].abs() + power[k].abs());
        let (t, u) = energies[k];
        scale = scale.max(t).max((u - u0).abs()).max(absolute_work);
    }
    let tol = Tol::scaled(ENERGY_RTOL, scale.max(t0));
    for k in (2..samples).step_by(2) {
        let (t, u) = energies[k];
        let residual = (t + u) - (t0 + u0) - work[k];
        ensure(residual.abs() <= tol.abs, || {
            format!(
                "energy balance violated at t = {:.3} s: E(t) − E(0) = {:.9e}, ∫ q̇ᵀτ dt = {:.9e} (residual {residual:.3e}, tolerance {:.1e}; T = {t:.6e}, U = {u:.6e})",
                motion.time[k],
                (t + u) - (t0 + u0),
                work[k],
                tol.abs
            )
        })?;
    }
    Ok(())
}

/// **The standard regressor reproduces Newton–Euler: `Y(q, q̇, q̈) π = NE(q, q̇, q̈)`** for the
/// oracle's [`regressor`] and the stacked standard parameters `π` of the case's robot
/// (random physical parameters), with gravity. Tolerance `1e-9` relative to
/// `max|Y| ‖π‖₁`. (About the oracle itself: the contract has no regressor.)
pub fn regressor_times_parameters_is_newton_euler(c: &RobotCase) -> super::Outcome {
    let r = &c.robot;
    let y = regressor(r.chain(), r.gravity(), &c.q, &c.dq, &c.ddq).map_err(|e| oracle_failure("the regressor", e))?;
    let pi = r.parameter_vector();
    let tau = Oracle.inverse_dynamics(r, &c.q, &c.dq, &c.ddq, true, None).map_err(|e| oracle_failure("NE", e))?;
    ensure(y.nrows() == r.dof() && y.ncols() == pi.len(), || format!("Y is {}×{}, expected {}×{}", y.nrows(), y.ncols(), r.dof(), pi.len()))?;
    col_close("Y π (must equal NE(q, q̇, q̈))", &(&y * col(&pi)), &col(&tau), Tol::scaled(1e-9, max_abs(y.as_ref()) * l1(&pi)))
}

/// **The base parameters reproduce Newton–Euler: `Y_base(q, q̇, q̈) β = NE(q, q̇, q̈)`** with
/// `β = combination · π` from the oracle's [`base_parameters`] (default options), at the
/// case's state (not one of the sampled states). Tolerance `1e-8` relative to
/// `max|Y| ‖π‖₁`.
pub fn base_parameters_reproduce_newton_euler(c: &RobotCase) -> super::Outcome {
    let r = &c.robot;
    let base = base_parameters(r.chain(), r.gravity(), &BaseParameterOptions::default()).map_err(|e| oracle_failure("the base parameters", e))?;
    let y = regressor(r.chain(), r.gravity(), &c.q, &c.dq, &c.ddq).map_err(|e| oracle_failure("the regressor", e))?;
    let pi = r.parameter_vector();
    let beta = base.base_vector(&pi).map_err(|e| oracle_failure("β", e))?;
    let yb = base.base_regressor(&y).map_err(|e| oracle_failure("Y_base", e))?;
    let tau = Oracle.inverse_dynamics(r, &c.q, &c.dq, &c.ddq, true, None).map_err(|e| oracle_failure("NE", e))?;
    col_close("Y_base β (must equal NE(q, q̇, q̈))", &(&yb * col(&beta)), &col(&tau), Tol::scaled(1e-8, max_abs(y.as_ref()) * l1(&pi)))
}

/// Singular values of the column-normalised stacked regressor at most this fraction of the
/// largest are zero.
pub const RANK_ZERO_RTOL: f64 = 1e-9;
/// Non-zero singular values must be at least this fraction of the largest (else the case
/// is rejected as of ambiguous rank).
pub const RANK_TRUSTED_RTOL: f64 = 1e-6;

const PRIMES: [f64; 21] = [2., 3., 5., 7., 11., 13., 17., 19., 23., 29., 31., 37., 41., 43., 47., 53., 59., 61., 67., 71., 73.];

/// State `s` of a Kronecker (Weyl) sequence, independent of the oracle's sampler:
/// coordinate `d` is `frac(½ + (s + 1) √p_d)` mapped to `q ∈ [−π, π]`, `q̇, q̈ ∈ [−2, 2]`.
fn weyl_state(n: usize, s: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let x = |d: usize| (0.5 + (s + 1) as f64 * PRIMES[d].sqrt()).fract() * 2.0 - 1.0;
    let q = (0..n).map(|i| std::f64::consts::PI * x(3 * i)).collect();
    let dq = (0..n).map(|i| 2.0 * x(3 * i + 1)).collect();
    let ddq = (0..n).map(|i| 2.0 * x(3 * i + 2)).collect();
    (q, dq, ddq)
}

/// **The number of base parameters is the rank of the stacked regressor.** The oracle's
/// [`base_parameters`] (QR with column pivoting on its own pseudo-random states) must count
/// as many parameters as the numerical rank of `W = [Y(x_1); …; Y(x_N)]`, `N = 10 n + 20`
/// states `x_s` of a Weyl sequence, computed independently by SVD of `W` with normalised
/// columns (zero columns left zero): the number of singular values `>`
/// [`RANK_ZERO_RTOL`]` · σ_max`. Cases with a singular value between that and
/// [`RANK_TRUSTED_RTOL`]` · σ_max` are rejected (ambiguous rank). The rank is generic: any
/// `N n ≥ 10 n` generic states give the dimension of the span of `Y` over all states.
pub fn base_parameter_count_is_regressor_rank(c: &RobotCase) -> super::Outcome {
    let r = &c.robot;
    let n = r.dof();
    assert!(3 * n <= PRIMES.len(), "Weyl sequence of dimension {} > {}", 3 * n, PRIMES.len());
    let base = base_parameters(r.chain(), r.gravity(), &BaseParameterOptions::default()).map_err(|e| oracle_failure("the base parameters", e))?;
    let samples = 10 * n + 20;
    let cols = 10 * n;
    let mut w = Mat::<f64>::zeros(samples * n, cols);
    for s in 0..samples {
        let (q, dq, ddq) = weyl_state(n, s);
        let y = regressor(r.chain(), r.gravity(), &q, &dq, &ddq).map_err(|e| oracle_failure("the regressor", e))?;
        for i in 0..n {
            for k in 0..cols {
                w[(s * n + i, k)] = y[(i, k)];
            }
        }
    }
    let largest = (0..cols).map(|k| w.col(k).norm_l2()).fold(0.0f64, f64::max);
    for k in 0..cols {
        let norm = w.col(k).norm_l2();
        let scale = if norm > 1e-14 * largest { 1.0 / norm } else { 0.0 };
        for i in 0..w.nrows() {
            w[(i, k)] *= scale;
        }
    }
    let sv = w.singular_values().map_err(|e| TestCaseError::fail(format!("SVD of the stacked regressor: {e:?}")))?;
    let top = sv[0];
    if let Some(&x) = sv.iter().find(|&&x| x > RANK_ZERO_RTOL * top && x < RANK_TRUSTED_RTOL * top) {
        return Err(super::CaseError::Rejected(format!("ambiguous rank: σ = {:.3e} σ_max", x / top)));
    }
    let rank = sv.iter().filter(|&&x| x > RANK_ZERO_RTOL * top).count();
    ensure(base.count() == rank, || {
        format!("base_parameters counts {} base parameters, but the stacked regressor has rank {rank} (σ/σ_max = {:?})", base.count(), sv.iter().map(|x| x / top).collect::<Vec<_>>())
    })
}

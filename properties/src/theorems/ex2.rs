//! Theorems of Exercise 2 for any [`Ex2Model`]: its model is the general DH model, its
//! factorization is Christoffel's, its parametrization is a valid minimal one, its
//! equilibria are all of them, its balancing cancels gravity, its tip acceleration is right.

use super::{answer, finite_vec};
use crate::compare::{ensure, mat_close, Tol};
use crate::contract::{Ex2Model, Ex2Parameters};
use faer::Mat;
use oracle::dynamics::{self, Gravity};
use oracle::exam::ex2::{self, closed_form as cf};
use proptest::test_runner::TestCaseError;

fn oracle_err(e: oracle::OracleError) -> TestCaseError {
    TestCaseError::reject(e.to_string())
}

fn vec_mat(v: &[f64]) -> Mat<f64> {
    Mat::from_fn(v.len(), 1, |i, _| v[i])
}

/// A parameter set and a few states (`states[0]` is the main one).
#[derive(Clone, Debug)]
pub struct Ex2Case {
    /// Physically valid parameters
    /// ([`ex2_parameters`](crate::strategies::exam::ex2_parameters)).
    pub parameters: Ex2Parameters,
    /// Six states `[q, q̇, q̈]` of 2 entries each; the theorems also read `states[0][1]` as
    /// the tip force `(F_y, F_z)` and `|states[0][0][0]|` as the time `t` of `τ_d(t)`.
    pub states: Vec<[[f64; 2]; 3]>,
}

fn tol(scale: f64) -> Tol {
    Tol::scaled(1e-8, scale)
}

/// **The model is the general DH model.** `M(q)`, `c(q, q̇)`, `g(q)` equal the oracle's
/// Newton–Euler/CRBA values for the robot of Fig. 2 with these parameters.
pub fn model_matches_oracle<S: Ex2Model + ?Sized>(s: &S, c: &Ex2Case) -> super::Outcome {
    let p = &c.parameters;
    let robot = ex2::robot(p).map_err(oracle_err)?;
    let [q, dq, _] = c.states[0];
    let m = answer("inertia_matrix", s.inertia_matrix(p, q))?;
    let m_ref = dynamics::inertia_matrix(&robot, &q).map_err(oracle_err)?;
    mat_close("M(q)", m.as_ref(), m_ref.as_ref(), tol(1.0))?;
    let cv = answer("velocity_terms", s.velocity_terms(p, q, dq))?;
    finite_vec("c(q, q̇)", &cv, 2)?;
    let c_ref = dynamics::velocity_terms(&robot, &q, &dq).map_err(oracle_err)?;
    mat_close("c(q, q̇)", vec_mat(&cv).as_ref(), vec_mat(&c_ref).as_ref(), tol(1.0))?;
    let g = answer("gravity_terms", s.gravity_terms(p, q))?;
    finite_vec("g(q)", &g, 2)?;
    let g_ref = dynamics::gravity_terms(&robot, &q).map_err(oracle_err)?;
    mat_close("g(q)", vec_mat(&g).as_ref(), vec_mat(&g_ref).as_ref(), tol(p.g0))
}

/// **The factorization is Christoffel's** (on the submission's own outputs): `S q̇ = c` and
/// `Ṁ − 2S` is skew-symmetric, with `Ṁ` by central differences (step 1e-6) of the
/// submission's own `M` along `q̇`; tolerance `1e-6` (the FD error is ~1e-10).
pub fn factorization_is_christoffel<S: Ex2Model + ?Sized>(s: &S, c: &Ex2Case) -> super::Outcome {
    let p = &c.parameters;
    let [q, dq, _] = c.states[0];
    let sm = answer("factorization", s.factorization(p, q, dq))?;
    let cv = answer("velocity_terms", s.velocity_terms(p, q, dq))?;
    ensure(sm.nrows() == 2 && sm.ncols() == 2, || format!("S is {}×{}, expected 2×2", sm.nrows(), sm.ncols()))?;
    let sq = &sm * Mat::from_fn(2, 1, |i, _| dq[i]);
    mat_close("S q̇ (must equal c)", sq.as_ref(), vec_mat(&cv).as_ref(), Tol::scaled(1e-8, 1.0))?;
    let h = 1e-6;
    let mp = answer("inertia_matrix", s.inertia_matrix(p, [q[0] + h * dq[0], q[1] + h * dq[1]]))?;
    let mm = answer("inertia_matrix", s.inertia_matrix(p, [q[0] - h * dq[0], q[1] - h * dq[1]]))?;
    let mdot = (&mp - &mm) * faer::Scale(0.5 / h);
    let n = &mdot - &sm * faer::Scale(2.0);
    let nt = n.transpose().to_owned() * faer::Scale(-1.0);
    mat_close("Ṁ − 2S against −(Ṁ − 2S)ᵀ (must be skew-symmetric)", n.as_ref(), nt.as_ref(), Tol::scaled(1e-6, 1.0))
}

/// **The parametrization is valid and minimal.** `Y(q, q̇, q̈) a = τ` (the oracle's
/// Newton–Euler) at every state of the case, and the regressors stacked over the states
/// have full column rank `p = 6` (the number of base parameters with `g₀` known). Any
/// other valid minimal set passes.
pub fn regressor_is_valid_and_minimal<S: Ex2Model + ?Sized>(s: &S, c: &Ex2Case) -> super::Outcome {
    let p = &c.parameters;
    let robot = ex2::robot(p).map_err(oracle_err)?;
    let a = answer("coefficients", s.coefficients(p))?;
    finite_vec("a", &a, a.len())?;
    ensure(a.len() == 6, || format!("a has {} coefficients; the minimal number with g₀ known is 6", a.len()))?;
    let mut stacked = Mat::<f64>::zeros(2 * c.states.len(), 6);
    for (k, [q, dq, ddq]) in c.states.iter().enumerate() {
        let y = answer("regressor", s.regressor(p, *q, *dq, *ddq))?;
        ensure(y.nrows() == 2 && y.ncols() == 6, || format!("Y is {}×{}, expected 2×6", y.nrows(), y.ncols()))?;
        let tau = dynamics::inverse_dynamics(&robot, q, dq, ddq, Gravity::On, None).map_err(oracle_err)?;
        let ya = &y * vec_mat(&a);
        mat_close(&format!("Y a at q = {q:?}, q̇ = {dq:?}, q̈ = {ddq:?} (must equal τ = NE)"), ya.as_ref(), vec_mat(&tau).as_ref(), tol(p.g0))?;
        for i in 0..2 {
            for j in 0..6 {
                stacked[(2 * k + i, j)] = y[(i, j)];
            }
        }
    }
    let sv = stacked.singular_values().map_err(|e| TestCaseError::fail(format!("SVD of the stacked regressor: {e:?}")))?;
    let rank = sv.iter().filter(|x| **x > 1e-9 * sv[0]).count();
    ensure(rank == 6, || format!("the stacked regressor has rank {rank} < 6: the parametrization is not minimal (singular values {sv:?})"))
}

/// **`τ_d(t)` is Newton–Euler along `q_d = (2t, π/4)`** (`q̇_d = (2, 0)`, `q̈_d = 0`).
pub fn desired_torque_matches_oracle<S: Ex2Model + ?Sized>(s: &S, c: &Ex2Case) -> super::Outcome {
    let p = &c.parameters;
    let robot = ex2::robot(p).map_err(oracle_err)?;
    let t = c.states[0][0][0].abs();
    let tau = answer("desired_torque", s.desired_torque(p, t))?;
    finite_vec("τ_d", &tau, 2)?;
    let expected = dynamics::inverse_dynamics(&robot, &[2.0 * t, std::f64::consts::FRAC_PI_4], &[2.0, 0.0], &[0.0, 0.0], Gravity::On, None).map_err(oracle_err)?;
    mat_close(&format!("τ_d(t = {t})"), vec_mat(&tau).as_ref(), vec_mat(&expected).as_ref(), tol(p.g0))
}

/// **The equilibria are all of them, and only them.** The submission's list, in any order
/// and with angles compared modulo 2π (any representative), equals the oracle's root search
/// of `g(q) = 0` over `(−π, π]²`, each equilibrium once.
/// Hypotheses (enforced by rejecting the case): `||a₅| − |a₄|| ≥ 0.05`, `|a₆| ≥ 0.05`.
pub fn equilibria_are_complete<S: Ex2Model + ?Sized>(s: &S, c: &Ex2Case) -> super::Outcome {
    let p = &c.parameters;
    let a = cf::coefficients(p);
    if (a[4].abs() - a[3].abs()).abs() < 0.05 || a[5].abs() < 0.05 {
        return Err(super::CaseError::Rejected("families too close to merging".into()));
    }
    let robot = ex2::robot(p).map_err(oracle_err)?;
    let expected = ex2::equilibria(&robot, 24).map_err(oracle_err)?;
    let got = answer("equilibria", s.equilibria(p))?;
    let same = |x: &[f64; 2], y: &[f64; 2]| (0..2).all(|k| cf::wrap(x[k] - y[k]).abs() < 1e-6);
    for e in &expected {
        ensure(got.iter().any(|g| same(g, &e.q)), || format!("missing equilibrium q_e = {:?} ({:?}); the submission lists {got:?}", e.q, e.family))?;
    }
    for g in &got {
        ensure(g.iter().all(|x| x.is_finite()), || format!("non-finite equilibrium {g:?}"))?;
        ensure(expected.iter().any(|e| same(g, &e.q)), || {
            let gq = dynamics::gravity_terms(&robot, g).unwrap_or_default();
            format!("{g:?} is not an equilibrium: g(q) = {gq:?}")
        })?;
    }
    let mut distinct: Vec<[f64; 2]> = Vec::new();
    for g in &got {
        if !distinct.iter().any(|d| same(d, g)) {
            distinct.push(*g);
        }
    }
    ensure(distinct.len() == got.len(), || format!("the list repeats an equilibrium: {got:?}"))
}

/// **The balancing parameters cancel gravity.** The submission's parameters differ from
/// the given ones only in the centres of mass, are physically valid, and give `g(q) = 0` at
/// every state of the case (oracle's Newton–Euler).
pub fn balancing_cancels_gravity<S: Ex2Model + ?Sized>(s: &S, c: &Ex2Case) -> super::Outcome {
    let p = &c.parameters;
    let b = answer("balancing", s.balancing(p))?;
    ensure(b.l1 == p.l1 && b.l2 == p.l2 && b.g0 == p.g0 && b.m1 == p.m1 && b.m2 == p.m2 && b.ic1 == p.ic1 && b.ic2 == p.ic2, || {
        "balancing may only move the centres of mass (lengths, masses, inertias and g₀ changed)".to_string()
    })?;
    let robot = ex2::robot(&b).map_err(|e| TestCaseError::fail(format!("the balancing parameters are not a valid robot: {e}")))?;
    for [q, _, _] in &c.states {
        let g = dynamics::gravity_terms(&robot, q).map_err(oracle_err)?;
        ensure(g.iter().all(|x| x.abs() <= 1e-9 * p.g0), || format!("g({q:?}) = {g:?} ≠ 0 with the balancing parameters {b:?}"))?;
    }
    Ok(())
}

/// **The tip acceleration is `J_yz M⁻¹ J_yzᵀ F`.** For balanced parameters at rest with
/// `τ = 0`, the submission's `(p̈_y, p̈_z)` equals the oracle's forward dynamics under the tip
/// force `(0, F_y, F_z)`.
pub fn tip_acceleration_matches_oracle<S: Ex2Model + ?Sized>(s: &S, c: &Ex2Case) -> super::Outcome {
    let p = cf::balanced(&c.parameters);
    let [q, f, _] = c.states[0];
    let got = answer("tip_acceleration", s.tip_acceleration(&p, q, f))?;
    finite_vec("p̈", &got, 2)?;
    let robot = ex2::robot(&p).map_err(oracle_err)?;
    let j = oracle::kinematics::jacobian(robot.chain(), &q).map_err(oracle_err)?;
    let f3 = [0.0, f[0], f[1]];
    let jtf: Vec<f64> = (0..2).map(|k| (0..3).map(|r| j[(r, k)] * f3[r]).sum()).collect();
    let ddq = dynamics::forward_dynamics(&robot, &q, &[0.0, 0.0], &jtf).map_err(oracle_err)?;
    let expected: Vec<f64> = (1..3).map(|r| (0..2).map(|k| j[(r, k)] * ddq[k]).sum()).collect();
    let scale = expected.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    mat_close(&format!("(p̈_y, p̈_z) at q = {q:?} for F = {f:?}"), vec_mat(&got).as_ref(), vec_mat(&expected).as_ref(), tol(scale))
}

//! The dynamics of the exam (Exercise 2: a spatial 2R robot under gravity along −x0) and a
//! pendulum by hand, against closed forms.

mod common;

use common::*;
use oracle::chain::{Chain, DhLink};
use oracle::dynamics::*;
use oracle::regressor::{base_parameters, regressor, BaseParameterOptions};
use std::f64::consts::PI;

/// Single revolute link (a = d = α = 0), centre of mass at distance c on x1, gravity −y0:
/// M = I_zz + m c², g(q) = m g0 c cos q, c(q, q̇) = 0, U = m g0 c sin q.
#[test]
fn pendulum_by_hand() {
    let (m, c, izz, g0) = (2.0, 0.4, 0.03, 9.81);
    let chain = Chain::new(vec![DhLink::revolute(0.0, 0.0, 0.0, 0.0)]).unwrap();
    let body = RigidBody::with_diagonal_inertia(m, [c, 0.0, 0.0], 0.01, 0.02, izz);
    let robot = Robot::new(chain, vec![body], [0.0, -g0, 0.0]).unwrap();
    for q in [-2.0, -0.3, 0.0, 0.7, 2.5] {
        let mass = inertia_matrix(&robot, &[q]).unwrap()[(0, 0)];
        assert!((mass - (izz + m * c * c)).abs() < 1e-14);
        let g = gravity_terms(&robot, &[q]).unwrap()[0];
        assert!((g - m * g0 * c * q.cos()).abs() < 1e-13);
        assert!(velocity_terms(&robot, &[q], &[3.0]).unwrap()[0].abs() < 1e-13);
        let u = potential_energy(&robot, &[q]).unwrap();
        assert!((u - m * g0 * c * q.sin()).abs() < 1e-13);
        let tau = inverse_dynamics(&robot, &[q], &[1.5], &[-0.8], Gravity::On, None).unwrap()[0];
        assert!((tau - ((izz + m * c * c) * -0.8 + m * g0 * c * q.cos())).abs() < 1e-13);
    }
}

/// A prismatic joint lifting a mass against gravity: τ = m (q̈ + g0), M = m.
#[test]
fn prismatic_lift_by_hand() {
    let chain = Chain::new(vec![DhLink::prismatic(0.0, 0.0, 0.0, 0.0)]).unwrap();
    let body = RigidBody::with_diagonal_inertia(3.0, [0.1, 0.2, 0.3], 0.01, 0.02, 0.03);
    let robot = Robot::new(chain, vec![body], [0.0, 0.0, -9.81]).unwrap();
    let tau = inverse_dynamics(&robot, &[0.4], &[2.0], &[1.5], Gravity::On, None).unwrap()[0];
    assert!((tau - 3.0 * (1.5 + 9.81)).abs() < 1e-13);
    assert!((inertia_matrix(&robot, &[0.4]).unwrap()[(0, 0)] - 3.0).abs() < 1e-15);
}

fn ex2_states() -> Vec<(Vec<f64>, Vec<f64>, Vec<f64>)> {
    let mut rng = Rng(2024);
    (0..20).map(|_| random_state(&mut rng, 2)).collect()
}

/// M = [[a1 + a2 cos² q2, 0], [0, a3]] and c = (−2 a2 q̇1 q̇2 c2 s2, a2 q̇1² c2 s2), S of the
/// solution; Ṁ − 2S = a2 q̇1 sin 2q2 [[0, 1], [−1, 0]].
#[test]
fn exercise2_inertia_and_velocity_terms_match_the_solution() {
    oracle::init();
    let ex = Ex2::sample();
    let robot = ex.robot();
    let [a1, a2, a3, ..] = ex.coefficients();
    for (q, dq, _) in ex2_states() {
        let (s2, c2) = q[1].sin_cos();
        let m = inertia_matrix(&robot, &q).unwrap();
        let expected = [[a1 + a2 * c2 * c2, 0.0], [0.0, a3]];
        for i in 0..2 {
            for j in 0..2 {
                assert!((m[(i, j)] - expected[i][j]).abs() < 1e-13, "M = {m:?}");
            }
        }
        let c = velocity_terms(&robot, &q, &dq).unwrap();
        let expected_c = [
            -2.0 * a2 * dq[0] * dq[1] * c2 * s2,
            a2 * dq[0] * dq[0] * c2 * s2,
        ];
        assert!(max_abs_diff(&c, &expected_c) < 1e-13);
        let s = coriolis_matrix(&robot, &q, &dq).unwrap();
        let expected_s = [
            [-a2 * dq[1] * c2 * s2, -a2 * dq[0] * c2 * s2],
            [a2 * dq[0] * c2 * s2, 0.0],
        ];
        for i in 0..2 {
            for j in 0..2 {
                assert!((s[(i, j)] - expected_s[i][j]).abs() < 1e-13, "S = {s:?}");
            }
        }
        let md = mdot(&robot, &q, &dq).unwrap();
        let n01 = md[(0, 1)] - 2.0 * s[(0, 1)];
        assert!((n01 - a2 * dq[0] * (2.0 * q[1]).sin()).abs() < 1e-13);
    }
}

/// g1 of the solution: the MATLAB output `a4 g0 cos q2 sin q1 + a5 g0 sin q1 + a6 g0 cos q1`
/// is right; the printed text `a4 g0 cos q1 sin q2 + …` is not. Both follow from
/// U = g0 m1 (rc1x cos q1 − rc1z sin q1) + g0 m2 (l2 + rc2x) cos q1 cos q2.
#[test]
fn exercise2_gravity_first_component_is_the_matlab_one() {
    let ex = Ex2::sample();
    let robot = ex.robot();
    let [_, _, _, a4, a5, a6] = ex.coefficients();
    let g0 = ex.g0;
    let (m1, m2, [rx, _, rz], l) = (ex.m1, ex.m2, ex.rc1, ex.l2 + ex.rc2x);
    let mut worst_text = 0.0f64;
    for (q, _, _) in ex2_states() {
        let (s1, c1) = q[0].sin_cos();
        let (s2, c2) = q[1].sin_cos();
        let g = gravity_terms(&robot, &q).unwrap();
        let matlab = [
            a4 * g0 * c2 * s1 + a5 * g0 * s1 + a6 * g0 * c1,
            a4 * g0 * c1 * s2,
        ];
        assert!(max_abs_diff(&g, &matlab) < 1e-12, "{g:?} vs {matlab:?}");
        let text_g1 = a4 * g0 * c1 * s2 + a5 * g0 * s1 + a6 * g0 * c1;
        worst_text = worst_text.max((g[0] - text_g1).abs());
        let u = potential_energy(&robot, &q).unwrap();
        let u_solution = g0 * m1 * (rx * c1 - rz * s1) + g0 * m2 * l * c1 * c2;
        // both referred to the base origin (no additive constant)
        assert!((u - u_solution).abs() < 1e-12, "{u} vs {u_solution}");
    }
    assert!(
        worst_text > 0.1,
        "the text formula would match: {worst_text}"
    );
    // The numbers reported in the notes: q = (0.3, 1.1).
    let q = [0.3, 1.1];
    let g = gravity_terms(&robot, &q).unwrap();
    let (s1, c1, s2, c2) = (q[0].sin(), q[0].cos(), q[1].sin(), q[1].cos());
    let text_g1 = a4 * g0 * c1 * s2 + a5 * g0 * s1 + a6 * g0 * c1;
    eprintln!(
        "q = {q:?}: NE g1 = {:.6}, MATLAB a4 g0 c2 s1 + … = {:.6}, text a4 g0 c1 s2 + … = {:.6}",
        g[0],
        a4 * g0 * c2 * s1 + a5 * g0 * s1 + a6 * g0 * c1,
        text_g1
    );
}

/// The exam regressor with the MATLAB entries Y_14 = g0 sin q1 cos q2 and
/// Y_22 = q̇1² sin(2q2)/2 satisfies Y a = τ; the text entry Y_22 = sin q2 cos q2 q̇1 q̇2
/// does not (it is c2/a2 only when q̇2 = q̇1).
#[test]
fn exercise2_regressor_entry_y22_is_the_matlab_one() {
    let ex = Ex2::sample();
    let robot = ex.robot();
    let a = ex.coefficients();
    let g0 = ex.g0;
    let mut worst_text = 0.0f64;
    for (q, dq, ddq) in ex2_states() {
        let (s1, c1) = q[0].sin_cos();
        let (s2, c2) = q[1].sin_cos();
        let y = [
            [
                ddq[0],
                c2 * c2 * ddq[0] - 2.0 * s2 * c2 * dq[0] * dq[1],
                0.0,
                g0 * s1 * c2,
                g0 * s1,
                g0 * c1,
            ],
            [
                0.0,
                dq[0] * dq[0] * (2.0 * q[1]).sin() / 2.0,
                ddq[1],
                g0 * c1 * s2,
                0.0,
                0.0,
            ],
        ];
        let ya: Vec<f64> = y
            .iter()
            .map(|row| row.iter().zip(&a).map(|(y, a)| y * a).sum())
            .collect();
        let tau = inverse_dynamics(&robot, &q, &dq, &ddq, Gravity::On, None).unwrap();
        assert!(max_abs_diff(&ya, &tau) < 1e-12, "{ya:?} vs {tau:?}");
        let text_tau2 = ya[1] + a[1] * (s2 * c2 * dq[0] * dq[1] - y[1][1]);
        worst_text = worst_text.max((text_tau2 - tau[1]).abs());
    }
    assert!(worst_text > 1e-3);
    let (q, dq) = ([0.3f64, 1.1], [0.7f64, -1.2]);
    let (s2, c2) = q[1].sin_cos();
    let c = velocity_terms(&robot, &q, &dq).unwrap();
    eprintln!(
        "q = {q:?}, q̇ = {dq:?}: c2 = {:.6}; a2 q̇1² sin(2q2)/2 = {:.6}; a2 s2 c2 q̇1 q̇2 = {:.6}",
        c[1],
        a[1] * dq[0] * dq[0] * (2.0 * q[1]).sin() / 2.0,
        a[1] * s2 * c2 * dq[0] * dq[1]
    );
}

/// τ_d(t) for q_d = (2t, π/4): (a5 g0 + a4 (√2/2) g0) sin 2t + a6 g0 cos 2t ... the MATLAB
/// form, from NE with q̇_d = (2, 0), q̈_d = 0.
#[test]
fn exercise2_inverse_dynamics_along_the_desired_motion() {
    let ex = Ex2::sample();
    let robot = ex.robot();
    let [_, a2, _, a4, a5, a6] = ex.coefficients();
    let g0 = ex.g0;
    for t in [0.0, 0.4, 1.3, 2.9] {
        let tau = inverse_dynamics(
            &robot,
            &[2.0 * t, PI / 4.0],
            &[2.0, 0.0],
            &[0.0, 0.0],
            Gravity::On,
            None,
        )
        .unwrap();
        let h = 2f64.sqrt() / 2.0;
        let expected = [
            (a5 * g0 + a4 * h * g0) * (2.0 * t).sin() + a6 * g0 * (2.0 * t).cos(),
            2.0 * a2 + a4 * h * g0 * (2.0 * t).cos(),
        ];
        assert!(
            max_abs_diff(&tau, &expected) < 1e-12,
            "{tau:?} vs {expected:?}"
        );
    }
}

/// Exercise 2 ii): with link 2's centre of mass on x2 and diagonal inertia (the other five
/// parameters of link 2 structurally zero) and generic link 1, there are p = 6 base
/// parameters, and Y_base β = τ.
#[test]
fn exercise2_has_six_base_parameters() {
    oracle::init();
    let ex = Ex2::sample();
    let robot = ex.robot();
    // link 2: only m, m c_x, I_xx, I_yy, I_zz can be non-zero
    let mut free = vec![true; 20];
    for k in [2, 3, 5, 6, 8] {
        free[10 + k] = false;
    }
    let options = BaseParameterOptions {
        free: Some(free),
        ..Default::default()
    };
    let base = base_parameters(robot.chain(), robot.gravity(), &options).unwrap();
    assert_eq!(base.count(), 6, "ratios {:?}", base.diagonal_ratios);
    let beta = base.base_vector(&robot.parameter_vector()).unwrap();
    for (q, dq, ddq) in ex2_states() {
        let y = regressor(robot.chain(), robot.gravity(), &q, &dq, &ddq).unwrap();
        let yb = base.base_regressor(&y).unwrap();
        let tau = inverse_dynamics(&robot, &q, &dq, &ddq, Gravity::On, None).unwrap();
        assert!(max_abs_diff(&mat_vec(&yb, &beta), &tau) < 1e-10);
    }
}

/// `∂g/∂q` by AD is the Hessian of `U`: symmetric, and equal to central differences of `g`.
#[test]
fn gravity_jacobian_is_the_symmetric_derivative_of_g() {
    let robot = Ex2::sample().robot();
    let q = [0.4, -1.1];
    let (g, jac) = oracle::dynamics::gravity_jacobian(&robot, &q).unwrap();
    assert_eq!(g, oracle::dynamics::gravity_terms(&robot, &q).unwrap());
    let h = 1e-6;
    for k in 0..2 {
        let (mut qp, mut qm) = (q, q);
        qp[k] += h;
        qm[k] -= h;
        let (gp, gm) = (oracle::dynamics::gravity_terms(&robot, &qp).unwrap(), oracle::dynamics::gravity_terms(&robot, &qm).unwrap());
        for i in 0..2 {
            assert!((jac[(i, k)] - (gp[i] - gm[i]) / (2.0 * h)).abs() < 1e-6, "∂g_{i}/∂q_{k}");
        }
    }
    assert!((jac[(0, 1)] - jac[(1, 0)]).abs() < 1e-12, "∂g/∂q = ∂²U/∂q² is symmetric");
}

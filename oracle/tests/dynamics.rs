//! Theorems of rigid-body dynamics checked on random chains (mixed R/P, n ≤ 7).
#![allow(clippy::needless_range_loop)]

mod common;

use common::*;
use oracle::dynamics::*;
use oracle::faer::{Mat, Side};
use oracle::kinematics::jacobian;

const TOL: f64 = 1e-9;

/// NE(q, q̇, q̈) = M(q) q̈ + c(q, q̇) + g(q).
#[test]
fn newton_euler_equals_inertia_times_acceleration_plus_velocity_plus_gravity_terms() {
    oracle::init();
    let mut rng = Rng(1);
    for robot in robots() {
        for _ in 0..5 {
            let (q, dq, ddq) = random_state(&mut rng, robot.dof());
            let tau = inverse_dynamics(&robot, &q, &dq, &ddq, Gravity::On, None).unwrap();
            let m = inertia_matrix(&robot, &q).unwrap();
            let c = velocity_terms(&robot, &q, &dq).unwrap();
            let g = gravity_terms(&robot, &q).unwrap();
            let m_ddq = mat_vec(&m, &ddq);
            let sum: Vec<f64> = (0..robot.dof()).map(|i| m_ddq[i] + c[i] + g[i]).collect();
            let scale = 1.0 + tau.iter().fold(0.0f64, |a, x| a.max(x.abs()));
            assert!(max_abs_diff(&tau, &sum) < TOL * scale, "{tau:?} vs {sum:?}");
        }
    }
}

/// Column j of M(q) is NE_0(q, 0, e_j): the CRBA agrees with Newton–Euler.
#[test]
fn crba_columns_are_newton_euler_responses_to_unit_accelerations() {
    oracle::init();
    let mut rng = Rng(2);
    for robot in robots() {
        let n = robot.dof();
        let (q, _, _) = random_state(&mut rng, n);
        let m = inertia_matrix(&robot, &q).unwrap();
        for j in 0..n {
            let e: Vec<f64> = (0..n).map(|i| (i == j) as u8 as f64).collect();
            let col = inverse_dynamics(&robot, &q, &vec![0.0; n], &e, Gravity::Off, None).unwrap();
            for i in 0..n {
                assert!((m[(i, j)] - col[i]).abs() < TOL * (1.0 + mat_max_abs(&m)));
            }
        }
    }
}

/// Exercise 3: NE_0(q, 0, 0) = 0 in free space and = Jᵀ F_e with an end-effector wrench.
#[test]
fn ne0_at_rest_is_zero_in_free_space_and_j_transpose_f_e_with_a_wrench() {
    oracle::init();
    let mut rng = Rng(3);
    for robot in robots() {
        let n = robot.dof();
        let (q, _, _) = random_state(&mut rng, n);
        let zero = vec![0.0; n];
        let free = inverse_dynamics(&robot, &q, &zero, &zero, Gravity::Off, None).unwrap();
        assert!(free.iter().all(|&x| x == 0.0), "{free:?}");
        let fe = rng.vector(6, -10.0, 10.0);
        let wrench = Wrench::from_slice(&fe).unwrap();
        let u = inverse_dynamics(&robot, &q, &zero, &zero, Gravity::Off, Some(&wrench)).unwrap();
        let jt_fe = mat_tr_vec(&jacobian(robot.chain(), &q).unwrap(), &fe);
        assert!(
            max_abs_diff(&u, &jt_fe) < 1e-10 * 100.0,
            "{u:?} vs {jt_fe:?}"
        );
    }
}

/// M(q) is symmetric and positive definite.
#[test]
fn inertia_matrix_is_symmetric_positive_definite() {
    oracle::init();
    let mut rng = Rng(4);
    for robot in robots() {
        for _ in 0..5 {
            let (q, _, _) = random_state(&mut rng, robot.dof());
            let m = inertia_matrix(&robot, &q).unwrap();
            assert_eq!(m, m.transpose().to_owned());
            assert!(m.llt(Side::Lower).is_ok());
            let eig = m.self_adjoint_eigenvalues(Side::Lower).unwrap();
            assert!(eig[0] > 0.0, "{eig:?}");
        }
    }
}

/// ½ q̇ᵀ M q̇ equals the kinetic energy summed over the links' own velocities.
#[test]
fn kinetic_energy_is_half_the_inertia_quadratic_form() {
    let mut rng = Rng(5);
    for robot in robots() {
        let (q, dq, _) = random_state(&mut rng, robot.dof());
        let m = inertia_matrix(&robot, &q).unwrap();
        let quad: f64 = 0.5
            * dq.iter()
                .zip(mat_vec(&m, &dq))
                .map(|(a, b)| a * b)
                .sum::<f64>();
        let t = kinetic_energy(&robot, &q, &dq).unwrap();
        assert!((quad - t).abs() < TOL * (1.0 + t), "{quad} vs {t}");
    }
}

/// S(q, q̇) q̇ = c(q, q̇), Ṁ − 2S is skew-symmetric, and S = Σ_k Γ_ijk q̇_k.
#[test]
fn christoffel_factorization_reproduces_c_and_makes_mdot_minus_2s_skew() {
    oracle::init();
    let mut rng = Rng(6);
    for robot in robots() {
        let n = robot.dof();
        let (q, dq, _) = random_state(&mut rng, n);
        let s = coriolis_matrix(&robot, &q, &dq).unwrap();
        let c = velocity_terms(&robot, &q, &dq).unwrap();
        let scale = 1.0 + c.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        assert!(max_abs_diff(&mat_vec(&s, &dq), &c) < TOL * scale);
        let mdot = inertia_matrix_rate(&robot, &q, &dq).unwrap();
        let n_mat = Mat::from_fn(n, n, |i, j| mdot[(i, j)] - 2.0 * s[(i, j)]);
        for i in 0..n {
            for j in 0..n {
                assert!((n_mat[(i, j)] + n_mat[(j, i)]).abs() < TOL * scale);
            }
        }
        let gamma = christoffel_symbols(&robot, &q).unwrap();
        let s_from_gamma = gamma.contract(&dq).unwrap();
        assert!(mat_max_abs(&(&s - &s_from_gamma)) < TOL * scale);
        // c_i = q̇ᵀ C_i q̇ and Γ_ijk = Γ_ikj
        for i in 0..n {
            let ci = gamma.matrix(i);
            let quad: f64 = dq.iter().zip(mat_vec(&ci, &dq)).map(|(a, b)| a * b).sum();
            assert!((quad - c[i]).abs() < TOL * scale);
            assert!(mat_max_abs(&(&ci - ci.transpose())) < 1e-12 * scale);
        }
    }
}

/// Ṁ and ∂M/∂q_k by AD agree with central finite differences of M (test-only).
#[test]
fn automatic_derivatives_of_m_agree_with_central_differences() {
    oracle::init();
    let mut rng = Rng(7);
    let h = 1e-6;
    for robot in robots() {
        let n = robot.dof();
        let (q, dq, _) = random_state(&mut rng, n);
        let shifted = |s: f64| -> Mat<f64> {
            let qs: Vec<f64> = q.iter().zip(&dq).map(|(a, b)| a + s * b).collect();
            inertia_matrix(&robot, &qs).unwrap()
        };
        let fd = (&shifted(h) - &shifted(-h)) * oracle::faer::Scale(1.0 / (2.0 * h));
        let ad = mdot(&robot, &q, &dq).unwrap();
        assert!(
            mat_max_abs(&(&fd - &ad)) < 1e-6 * (1.0 + mat_max_abs(&ad)),
            "{fd:?} vs {ad:?}"
        );
        let partials = inertia_matrix_partials(&robot, &q).unwrap();
        let combined = partials
            .iter()
            .zip(&dq)
            .fold(Mat::zeros(n, n), |acc, (p, &v)| {
                acc + p * oracle::faer::Scale(v)
            });
        assert!(mat_max_abs(&(&combined - &ad)) < 1e-12 * (1.0 + mat_max_abs(&ad)));
        assert_eq!(
            inertia_matrix_partial(&robot, &q, n - 1).unwrap(),
            partials[n - 1]
        );
    }
}

/// ∂U/∂q (exact, AD) = g(q): the gravity terms are the gradient of the potential energy.
#[test]
fn gravity_terms_are_the_gradient_of_the_potential_energy() {
    let mut rng = Rng(8);
    for robot in robots() {
        let (q, _, _) = random_state(&mut rng, robot.dof());
        let grad = potential_energy_gradient(&robot, &q).unwrap();
        let g = gravity_terms(&robot, &q).unwrap();
        assert!(max_abs_diff(&grad, &g) < TOL * 100.0, "{grad:?} vs {g:?}");
    }
}

/// Ė = q̇ᵀ τ along the forward dynamics (central difference in time, test-only).
#[test]
fn energy_rate_is_the_power_of_the_joint_efforts() {
    oracle::init();
    let mut rng = Rng(9);
    for robot in robots() {
        let n = robot.dof();
        let (q, dq, _) = random_state(&mut rng, n);
        let tau = rng.vector(n, -5.0, 5.0);
        let ddq = forward_dynamics(&robot, &q, &dq, &tau).unwrap();
        let h = 1e-5;
        let e_at = |s: f64| {
            let qs: Vec<f64> = (0..n)
                .map(|i| q[i] + s * dq[i] + 0.5 * s * s * ddq[i])
                .collect();
            let vs: Vec<f64> = (0..n).map(|i| dq[i] + s * ddq[i]).collect();
            energy(&robot, &qs, &vs).unwrap().total
        };
        let e_dot = (e_at(h) - e_at(-h)) / (2.0 * h);
        let power: f64 = dq.iter().zip(&tau).map(|(a, b)| a * b).sum();
        assert!(
            (e_dot - power).abs() < 1e-5 * (1.0 + power.abs()),
            "Ė = {e_dot}, q̇ᵀτ = {power}"
        );
        // and forward dynamics inverts inverse dynamics
        let back = inverse_dynamics(&robot, &q, &dq, &ddq, Gravity::On, None).unwrap();
        assert!(max_abs_diff(&back, &tau) < 1e-8);
    }
}

/// With τ = 0 the total energy is conserved; RK4 drift stays below 1e-6 relative.
#[test]
fn rk4_with_zero_torque_conserves_the_total_energy() {
    oracle::init();
    let mut rng = Rng(10);
    for robot in robots().into_iter().take(4) {
        let n = robot.dof();
        let (q0, dq0, _) = random_state(&mut rng, n);
        let (dt, steps) = (1e-3, 1000);
        let traj = simulate(&robot, &q0, &dq0, |_, _, _| vec![0.0; n], dt, steps).unwrap();
        assert_eq!(traj.q.len(), steps + 1);
        let e0 = energy(&robot, &q0, &dq0).unwrap();
        let scale = e0.kinetic.abs() + e0.potential.abs() + 1.0;
        let drift = traj
            .q
            .iter()
            .zip(&traj.dq)
            .map(|(q, dq)| (energy(&robot, q, dq).unwrap().total - e0.total).abs() / scale)
            .fold(0.0, f64::max);
        eprintln!("n = {n}: max relative energy drift over 1 s (dt = 1 ms) = {drift:.2e}");
        assert!(drift < 1e-6, "drift {drift:e}");
    }
}

/// The generic recursion on dual numbers returns the f64 values as real parts.
#[test]
fn dual_and_f64_recursions_agree() {
    let mut rng = Rng(11);
    let robot = &robots()[4];
    let n = robot.dof();
    let (q, dq, ddq) = random_state(&mut rng, n);
    let tau = rnea(robot, &q, &dq, &ddq, Gravity::On, None).unwrap();
    let lift = |v: &[f64]| oracle::scalar::seed(v, &vec![0.0; n]);
    let tau_dual = rnea(robot, &lift(&q), &lift(&dq), &lift(&ddq), Gravity::On, None).unwrap();
    for (a, b) in tau.iter().zip(&tau_dual) {
        assert!((a - b.re).abs() < 1e-12 && b.eps == 0.0);
    }
    let m = crba(robot, &q).unwrap();
    assert_eq!(m.len(), n * n);
}

/// Wrong lengths and non-finite inputs are errors, not panics.
#[test]
fn malformed_inputs_are_rejected() {
    let robot = &robots()[2];
    let q = vec![0.1; 3];
    assert!(inverse_dynamics(robot, &q[..2], &q, &q, Gravity::On, None).is_err());
    assert!(inverse_dynamics(robot, &q, &[0.0, f64::NAN, 0.0], &q, Gravity::On, None).is_err());
    assert!(Wrench::from_slice(&[1.0; 5]).is_err());
    assert!(inertia_matrix_partial(robot, &q, 3).is_err());
    assert!(simulate(robot, &q, &q, |_, _, _| vec![0.0; 2], 1e-3, 2).is_err());
    assert!(simulate(robot, &q, &q, |_, _, _| vec![0.0; 3], -1.0, 2).is_err());
}

//! The linear parametrization Y π = τ and the physical-consistency checks of rigid bodies.

mod common;

use common::*;
use oracle::chain::{Chain, DhLink};
use oracle::dynamics::*;
use oracle::regressor::{base_parameters, regressor, BaseParameterOptions};
use oracle::OracleError;
use std::f64::consts::PI;

/// Y(q, q̇, q̈) π = NE(q, q̇, q̈) for random chains and physical parameters.
#[test]
fn regressor_times_standard_parameters_is_newton_euler() {
    let mut rng = Rng(31);
    for robot in robots() {
        let pi = robot.parameter_vector();
        for _ in 0..3 {
            let (q, dq, ddq) = random_state(&mut rng, robot.dof());
            let y = regressor(robot.chain(), robot.gravity(), &q, &dq, &ddq).unwrap();
            assert_eq!((y.nrows(), y.ncols()), (robot.dof(), 10 * robot.dof()));
            let tau = inverse_dynamics(&robot, &q, &dq, &ddq, Gravity::On, None).unwrap();
            assert!(max_abs_diff(&mat_vec(&y, &pi), &tau) < 1e-10);
        }
    }
}

/// The theorem behind the regressor: NE is linear in the standard parameters. Two
/// robots on the same chain, A and B, and the robot whose links carry both bodies
/// (π = π_A + π_B) satisfy NE_{A+B} = NE_A + NE_B.
#[test]
fn newton_euler_is_additive_in_the_standard_parameters() {
    let mut rng = Rng(32);
    let robot_a = &robots()[3];
    let n = robot_a.dof();
    let bodies_b: Vec<RigidBody> = (0..n).map(|_| random_body(&mut rng)).collect();
    let robot_b = Robot::new(robot_a.chain().clone(), bodies_b, robot_a.gravity()).unwrap();
    let bodies_sum: Vec<RigidBody> = robot_a
        .inertial_parameters()
        .iter()
        .zip(robot_b.inertial_parameters())
        .map(|(a, b)| {
            let sum: Vec<f64> = a
                .to_vector()
                .iter()
                .zip(b.to_vector())
                .map(|(x, y)| x + y)
                .collect();
            RigidBody::from_inertial_parameters(&InertialParameters::from_vector(
                &sum.try_into().unwrap(),
            ))
            .unwrap()
        })
        .collect();
    let robot_sum = Robot::new(robot_a.chain().clone(), bodies_sum, robot_a.gravity()).unwrap();
    for _ in 0..3 {
        let (q, dq, ddq) = random_state(&mut rng, n);
        let ne = |r: &Robot| inverse_dynamics(r, &q, &dq, &ddq, Gravity::On, None).unwrap();
        let (ta, tb, tsum) = (ne(robot_a), ne(&robot_b), ne(&robot_sum));
        let added: Vec<f64> = ta.iter().zip(&tb).map(|(a, b)| a + b).collect();
        assert!(max_abs_diff(&tsum, &added) < 1e-10);
    }
    // and the conversion RigidBody → π → RigidBody is the identity
    for body in robot_b.bodies() {
        let back = RigidBody::from_inertial_parameters(&body.inertial_parameters()).unwrap();
        assert!((back.mass - body.mass).abs() < 1e-15);
        assert!(max_abs_diff(&back.com, &body.com) < 1e-15);
        assert!(max_abs_diff(back.inertia.as_flattened(), body.inertia.as_flattened()) < 1e-14);
    }
}

/// The base parameters reproduce τ for any physical parameters of the chain.
#[test]
fn base_regressor_times_base_parameters_is_newton_euler() {
    oracle::init();
    let mut rng = Rng(33);
    for robot in robots().into_iter().take(5) {
        let base = base_parameters(
            robot.chain(),
            robot.gravity(),
            &BaseParameterOptions::default(),
        )
        .unwrap();
        let n = robot.dof();
        assert!(base.count() <= 10 * n && base.count() >= n);
        assert_eq!(base.independent.len() + base.dependent.len(), 10 * n);
        let beta = base.base_vector(&robot.parameter_vector()).unwrap();
        for _ in 0..3 {
            let (q, dq, ddq) = random_state(&mut rng, n);
            let y = regressor(robot.chain(), robot.gravity(), &q, &dq, &ddq).unwrap();
            let tau = inverse_dynamics(&robot, &q, &dq, &ddq, Gravity::On, None).unwrap();
            let yb = base.base_regressor(&y).unwrap();
            assert!(
                max_abs_diff(&mat_vec(&yb, &beta), &tau) < 1e-8,
                "n = {n}, p = {}",
                base.count()
            );
        }
    }
}

/// A planar 2R arm under gravity in its plane: 3 identifiable parameters per link
/// (`I_zz`, `m c_x`, `m c_y` combinations; `m_2` is absorbed by link 1), so p = 6; with the
/// centres of mass on the `x` axes (`m c_y = 0`) p = 4 — the textbook `a1 … a5` with
/// `a2 = l1 a5` once `l1` is known.
#[test]
fn planar_2r_base_parameter_counts() {
    oracle::init();
    let chain = Chain::planar(&[1.0, 0.7]).unwrap();
    let gravity = [0.0, -9.81, 0.0];
    let all = base_parameters(&chain, gravity, &BaseParameterOptions::default()).unwrap();
    assert_eq!(all.count(), 6, "{:?}", all.diagonal_ratios);
    let mut free = vec![false; 20];
    for link in 0..2 {
        for k in [0, 1, 9] {
            free[10 * link + k] = true; // m, m c_x, I_zz
        }
    }
    let on_axis = base_parameters(
        &chain,
        gravity,
        &BaseParameterOptions {
            free: Some(free),
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(on_axis.count(), 4, "{:?}", on_axis.diagonal_ratios);
    assert_eq!(on_axis.fixed_zero.len(), 14);
}

fn body(mass: f64, inertia: [[f64; 3]; 3]) -> RigidBody {
    RigidBody {
        mass,
        com: [0.0, 0.0, 0.1],
        inertia,
    }
}

fn physical_why(e: OracleError) -> String {
    match e {
        OracleError::Physical { why, .. } => why,
        other => panic!("expected a Physical error, got {other:?}"),
    }
}

#[test]
fn invalid_inertias_are_rejected_with_precise_messages() {
    let diag = |a: f64, b: f64, c: f64| [[a, 0.0, 0.0], [0.0, b, 0.0], [0.0, 0.0, c]];
    assert!(body(1.0, diag(0.1, 0.2, 0.25)).validate_strict().is_ok());
    let neg = physical_why(
        body(-1.0, diag(0.1, 0.1, 0.1))
            .validate_strict()
            .unwrap_err(),
    );
    assert_eq!(neg, "negative mass -1 kg");
    let asym = physical_why(
        body(1.0, [[0.1, 0.01, 0.0], [0.02, 0.1, 0.0], [0.0, 0.0, 0.1]])
            .validate_strict()
            .unwrap_err(),
    );
    assert!(
        asym.starts_with("inertia tensor is not symmetric: I[0][1] = 0.01 but I[1][0] = 0.02"),
        "{asym}"
    );
    let tri = physical_why(
        body(1.0, diag(0.1, 0.2, 0.5))
            .validate_strict()
            .unwrap_err(),
    );
    assert!(tri.starts_with("principal moments violate the triangle inequality: I1 + I2 = 3.000000e-1 < I3 = 5.000000e-1"), "{tri}");
    let indefinite = physical_why(
        body(1.0, diag(-0.1, 0.2, 0.2))
            .validate_strict()
            .unwrap_err(),
    );
    assert!(
        indefinite.starts_with("inertia tensor is not positive semidefinite"),
        "{indefinite}"
    );
    let massless = physical_why(
        body(0.0, diag(0.1, 0.1, 0.1))
            .validate_strict()
            .unwrap_err(),
    );
    assert!(
        massless.starts_with("massless body with non-zero inertia"),
        "{massless}"
    );
    assert!(matches!(
        body(f64::NAN, diag(0.1, 0.1, 0.1)).validate_strict(),
        Err(OracleError::NonFinite { .. })
    ));
    // a thin rod (I1 ≈ 0, I2 = I3) and a flat plate (I1 + I2 = I3) are limits, accepted
    assert!(body(1.0, diag(0.0, 0.3, 0.3)).validate_strict().is_ok());
    assert!(body(1.0, diag(0.1, 0.2, 0.3)).validate_strict().is_ok());
}

#[test]
fn robot_construction_checks_lengths_and_names_the_link() {
    let chain = Chain::planar(&[1.0, 1.0]).unwrap();
    let good = RigidBody::with_diagonal_inertia(1.0, [0.5, 0.0, 0.0], 0.01, 0.1, 0.1);
    assert!(matches!(
        Robot::new(chain.clone(), vec![good], [0.0, -9.81, 0.0]),
        Err(OracleError::Shape { .. })
    ));
    let bad = RigidBody::with_diagonal_inertia(1.0, [0.5, 0.0, 0.0], 0.01, 0.1, 0.5);
    match Robot::new(chain, vec![good, bad], [0.0, -9.81, 0.0]) {
        Err(OracleError::Physical { what, .. }) => assert_eq!(what, "body of link 2"),
        other => panic!("{other:?}"),
    }
}

/// Corke's PUMA 560 (standard DH): link 1 massless with I_yy = 0.35, link 3 violating the
/// triangle inequality. Strict construction refuses it; lenient construction evaluates it
/// and reports the warnings.
#[test]
fn puma560_of_corke_is_evaluated_leniently_with_warnings() {
    oracle::init();
    let h = PI / 2.0;
    let chain = Chain::new(vec![
        DhLink::revolute(h, 0.0, 0.0, 0.0),
        DhLink::revolute(0.0, 0.4318, 0.0, 0.0),
        DhLink::revolute(-h, 0.0203, 0.15005, 0.0),
        DhLink::revolute(h, 0.0, 0.4318, 0.0),
        DhLink::revolute(-h, 0.0, 0.0, 0.0),
        DhLink::revolute(0.0, 0.0, 0.0, 0.0),
    ])
    .unwrap();
    let d = RigidBody::with_diagonal_inertia;
    let bodies = vec![
        d(0.0, [0.0, 0.0, 0.0], 0.0, 0.35, 0.0),
        d(17.4, [-0.3638, 0.006, 0.2275], 0.13, 0.524, 0.539),
        d(4.8, [-0.0203, -0.0141, 0.070], 0.066, 0.086, 0.0125),
        d(0.82, [0.0, 0.019, 0.0], 1.8e-3, 1.3e-3, 1.8e-3),
        d(0.34, [0.0, 0.0, 0.0], 0.3e-3, 0.4e-3, 0.3e-3),
        d(0.09, [0.0, 0.0, 0.032], 0.15e-3, 0.15e-3, 0.04e-3),
    ];
    let g = [0.0, 0.0, -9.81];
    assert!(Robot::new(chain.clone(), bodies.clone(), g).is_err());
    let (robot, warnings) = Robot::new_lenient(chain, bodies, g).unwrap();
    let tags: Vec<(Option<usize>, Issue)> = warnings.iter().map(|w| (w.link, w.issue)).collect();
    assert_eq!(
        tags,
        vec![
            (Some(1), Issue::MasslessWithInertia),
            (Some(1), Issue::TriangleInequality),
            (Some(3), Issue::TriangleInequality),
        ],
        "{warnings:#?}"
    );
    for w in &warnings {
        eprintln!("{w}");
    }
    let q = [0.0, PI / 4.0, -PI, 0.0, PI / 4.0, 0.0];
    let m = inertia_matrix(&robot, &q).unwrap();
    assert!(m.llt(oracle::faer::Side::Lower).is_ok());
    let g = gravity_terms(&robot, &q).unwrap();
    assert!(g.iter().all(|x| x.is_finite()));
    eprintln!("PUMA 560 g(q) at q = (0, π/4, −π, 0, π/4, 0): {g:?}");
}

/// Forward dynamics refuses an inertia matrix that is not positive definite (possible only
/// with a physically inconsistent body, accepted by the lenient constructor).
#[test]
fn forward_dynamics_rejects_an_indefinite_inertia_matrix() {
    let chain = Chain::new(vec![DhLink::revolute(0.0, 0.5, 0.0, 0.0)]).unwrap();
    let body = RigidBody::with_diagonal_inertia(0.0, [0.0; 3], 0.0, 0.0, -1.0);
    let (robot, warnings) = Robot::new_lenient(chain, vec![body], [0.0, 0.0, -9.81]).unwrap();
    assert!(warnings
        .iter()
        .any(|w| w.issue == Issue::NegativePrincipalMoment));
    match forward_dynamics(&robot, &[0.0], &[0.0], &[1.0]) {
        Err(OracleError::Physical { what, why }) => {
            assert_eq!(what, "inertia matrix M(q)");
            assert!(why.starts_with("not positive definite"), "{why}");
        }
        other => panic!("{other:?}"),
    }
}

//! The `phyz-rigid` 0.4.0 adapter: hand-computed cases (the translation is right,
//! independently of the oracle), then the harness's checks against the oracle, each
//! asserting the verdict documented in `docs/adapters/phyz-rigid.md`.

use adapters::phyz::PhyzRigid;
use faer::Mat;
use oracle::chain::{Chain, DhLink};
use oracle::dynamics::{RigidBody, Robot};
use properties::contract::Dynamics;
use properties::grade::{registry, run_check, Settings, Shared, Verdict};
use std::f64::consts::FRAC_PI_2;
use std::sync::Arc;

const TOL: f64 = 1e-12;

fn close(what: &str, got: f64, expected: f64) {
    assert!((got - expected).abs() <= TOL * expected.abs().max(1.0), "{what}: got {got:.15e}, expected {expected:.15e}");
}

fn close_vec(what: &str, got: &[f64], expected: &[f64]) {
    assert_eq!(got.len(), expected.len(), "{what}: length");
    for (i, (g, e)) in got.iter().zip(expected).enumerate() {
        close(&format!("{what}[{i}]"), *g, *e);
    }
}

fn close_mat(what: &str, got: &Mat<f64>, expected: &[&[f64]]) {
    assert_eq!((got.nrows(), got.ncols()), (expected.len(), expected[0].len()), "{what}: shape");
    for (r, row) in expected.iter().enumerate() {
        for (c, e) in row.iter().enumerate() {
            close(&format!("{what}({r}, {c})"), got[(r, c)], *e);
        }
    }
}

/// Gravity along −y: the planar arms move in the vertical x-y plane.
const G0: f64 = 9.81;
const GRAVITY: [f64; 3] = [0.0, -G0, 0.0];

/// Planar 2R, point masses `m1`, `m2` at the link tips (`com = 0` in frames 1, 2).
fn planar_2r(l: [f64; 2], m: [f64; 2]) -> Robot {
    let chain = Chain::planar(&l).unwrap();
    Robot::new(chain, vec![RigidBody::point_mass(m[0], [0.0; 3]), RigidBody::point_mass(m[1], [0.0; 3])], GRAVITY).unwrap()
}

/// With `c_1 = cos q1`, `c_12 = cos(q1 + q2)`, … :
/// `M11 = m1 l1² + m2 (l1² + l2² + 2 l1 l2 c2)`, `M12 = m2 (l2² + l1 l2 c2)`, `M22 = m2 l2²`;
/// `g = [(m1 + m2) g0 l1 c1 + m2 g0 l2 c12, m2 g0 l2 c12]`;
/// `c = [h (2 q̇1 q̇2 + q̇2²), −h q̇1²]`, `h = −m2 l1 l2 s2`;
/// `J = [−l1 s1 − l2 s12, −l2 s12; l1 c1 + l2 c12, l2 c12; 0, 0; 0, 0; 0, 0; 1, 1]`.
#[test]
fn hand_case_planar_2r_point_masses() {
    let (l, m) = ([0.7, 0.4], [2.0, 1.5]);
    let robot = planar_2r(l, m);
    for (q, dq) in [([0.3f64, -0.8], [1.1f64, -0.6]), ([2.0, 1.2], [-0.4, 2.0]), ([-1.0, 3.0], [0.0, 1.0])] {
        let (s1, c1, s2, c2) = (q[0].sin(), q[0].cos(), q[1].sin(), q[1].cos());
        let (s12, c12) = ((q[0] + q[1]).sin(), (q[0] + q[1]).cos());
        let m11 = m[0] * l[0] * l[0] + m[1] * (l[0] * l[0] + l[1] * l[1] + 2.0 * l[0] * l[1] * c2);
        let m12 = m[1] * (l[1] * l[1] + l[0] * l[1] * c2);
        let m22 = m[1] * l[1] * l[1];
        close_mat("M", &PhyzRigid.inertia_matrix(&robot, &q).unwrap(), &[&[m11, m12], &[m12, m22]]);

        let g = [(m[0] + m[1]) * G0 * l[0] * c1 + m[1] * G0 * l[1] * c12, m[1] * G0 * l[1] * c12];
        close_vec("g", &PhyzRigid.gravity_terms(&robot, &q).unwrap(), &g);

        let h = -m[1] * l[0] * l[1] * s2;
        let c = [h * (2.0 * dq[0] * dq[1] + dq[1] * dq[1]), -h * dq[0] * dq[0]];
        close_vec("c", &PhyzRigid.velocity_terms(&robot, &q, &dq).unwrap(), &c);

        let j = PhyzRigid.jacobian(&robot, &q).unwrap();
        let (j11, j12, j21, j22) = (-l[0] * s1 - l[1] * s12, -l[1] * s12, l[0] * c1 + l[1] * c12, l[1] * c12);
        close_mat("J", &j, &[&[j11, j12], &[j21, j22], &[0.0, 0.0], &[0.0, 0.0], &[0.0, 0.0], &[1.0, 1.0]]);

        // The end effector pushes on the environment with f = (fx, fy, 0), μ = (0, 0, μz):
        // the joints hold it with τ = Jᵀ F_e.
        let (fx, fy, mz) = (3.0, -2.0, 0.5);
        let tau = PhyzRigid.inverse_dynamics(&robot, &q, &[0.0; 2], &[0.0; 2], false, Some([fx, fy, 0.0, 0.0, 0.0, mz])).unwrap();
        close_vec("NE₀(q, 0, 0; F_e)", &tau, &[j11 * fx + j21 * fy + mz, j12 * fx + j22 * fy + mz]);

        // NE = M q̈ + c + g.
        let ddq = [0.7, -1.3];
        let tau = PhyzRigid.inverse_dynamics(&robot, &q, &dq, &ddq, true, None).unwrap();
        close_vec("NE", &tau, &[m11 * ddq[0] + m12 * ddq[1] + c[0] + g[0], m12 * ddq[0] + m22 * ddq[1] + c[1] + g[1]]);

        // T = ½ q̇ᵀ M q̇, U = −Σ m gᵀ p = g0 (m1 l1 s1 + m2 (l1 s1 + l2 s12)).
        let (t, u) = PhyzRigid.energy(&robot, &q, &dq).unwrap();
        close("T", t, 0.5 * (m11 * dq[0] * dq[0] + 2.0 * m12 * dq[0] * dq[1] + m22 * dq[1] * dq[1]));
        close("U", u, G0 * (m[0] * l[0] * s1 + m[1] * (l[0] * s1 + l[1] * s12)));
    }
}

/// Polar R-P arm in the x-y plane: joint 1 revolute about z0 (`θ⁰ = 90°`, `α = 90°`, so
/// `z1 = (c1, s1, 0)` is radial), joint 2 prismatic along z1 (`d = q2`). Point masses `m1`
/// at radius `l1` (`com = (0, 0, l1)` in frame 1) and `m2` at `O_2`, radius `q2`.
/// `M = diag(m1 l1² + m2 q2², m2)`, `g = [(m1 l1 + m2 q2) g0 c1, m2 g0 s1]`,
/// `c = [2 m2 q2 q̇1 q̇2, −m2 q2 q̇1²]`, `J = [−q2 s1, c1; q2 c1, s1; 0, 0; 0, 0; 0, 0; 1, 0]`.
#[test]
fn hand_case_polar_rp_point_masses() {
    let (l1, m) = (0.3, [2.0, 1.5]);
    let chain = Chain::new(vec![DhLink::revolute(FRAC_PI_2, 0.0, 0.0, FRAC_PI_2), DhLink::prismatic(0.0, 0.0, 0.0, 0.0)]).unwrap();
    let robot = Robot::new(chain, vec![RigidBody::point_mass(m[0], [0.0, 0.0, l1]), RigidBody::point_mass(m[1], [0.0; 3])], GRAVITY).unwrap();
    for (q, dq) in [([0.3f64, 0.8], [1.1f64, -0.6]), ([2.0, -0.4], [-0.4, 2.0]), ([-1.0, 1.5], [0.9, 0.3])] {
        let (s1, c1, q2) = (q[0].sin(), q[0].cos(), q[1]);
        close_mat("M", &PhyzRigid.inertia_matrix(&robot, &q).unwrap(), &[&[m[0] * l1 * l1 + m[1] * q2 * q2, 0.0], &[0.0, m[1]]]);
        close_vec("g", &PhyzRigid.gravity_terms(&robot, &q).unwrap(), &[(m[0] * l1 + m[1] * q2) * G0 * c1, m[1] * G0 * s1]);
        close_vec("c", &PhyzRigid.velocity_terms(&robot, &q, &dq).unwrap(), &[2.0 * m[1] * q2 * dq[0] * dq[1], -m[1] * q2 * dq[0] * dq[0]]);
        let j = PhyzRigid.jacobian(&robot, &q).unwrap();
        close_mat("J", &j, &[&[-q2 * s1, c1], &[q2 * c1, s1], &[0.0, 0.0], &[0.0, 0.0], &[0.0, 0.0], &[1.0, 0.0]]);
        // A pure radial push f = (c1, s1, 0) loads only the prismatic joint.
        let tau = PhyzRigid.inverse_dynamics(&robot, &q, &[0.0; 2], &[0.0; 2], false, Some([c1, s1, 0.0, 0.0, 0.0, 0.0])).unwrap();
        close_vec("NE₀(q, 0, 0; radial unit force)", &tau, &[0.0, 1.0]);
    }
}

/// One revolute link with `α = 90°`, `a = 0.5`, COM at `O_1` and `I_c = diag(0.1, 0.2, 0.3)`
/// in frame 1: the joint axis `z0` is `y1`, so `M = I_yy + m a² = 0.2 + 2 · 0.25 = 0.7`
/// (an adapter that forgot to rotate the inertia into the body frame would give `0.8`).
#[test]
fn hand_case_rotated_inertia() {
    let chain = Chain::new(vec![DhLink::revolute(FRAC_PI_2, 0.5, 0.2, 0.4)]).unwrap();
    let robot = Robot::new(chain, vec![RigidBody::with_diagonal_inertia(2.0, [0.0; 3], 0.1, 0.2, 0.3)], GRAVITY).unwrap();
    for q in [0.0f64, 1.0, -2.5] {
        close_mat("M", &PhyzRigid.inertia_matrix(&robot, &[q]).unwrap(), &[&[0.7]]);
        // U = m g0 y(O_1), O_1 = a (cos θ, sin θ, 0) + d z0, θ = q + 0.4: g = m g0 a cos θ.
        close_vec("g", &PhyzRigid.gravity_terms(&robot, &[q]).unwrap(), &[2.0 * G0 * 0.5 * (q + 0.4).cos()]);
    }
}

/// The crate's model validation surfaces as an error value, not a panic.
#[test]
fn massless_link_is_an_error_value() {
    let chain = Chain::planar(&[1.0]).unwrap();
    let robot = Robot::new(chain, vec![RigidBody::point_mass(0.0, [0.0; 3])], GRAVITY).unwrap();
    let err = PhyzRigid.inertia_matrix(&robot, &[0.0]).unwrap_err();
    assert!(err.to_string().contains("non-positive mass"), "{err}");
}

// ---------------------------------------------------------------------------------------
// The harness's checks, against the oracle.

const CHANGED: &str = "phyz-rigid's behaviour changed: update docs/adapters/phyz-rigid.md";

fn verdict(name: &str) -> Verdict {
    let checks = registry();
    let check = checks.iter().find(|c| c.name == name).unwrap_or_else(|| panic!("no check named {name}"));
    let submission: Shared = Arc::new(PhyzRigid);
    let (verdict, took) = run_check(check, &submission, &Settings::default());
    eprintln!("{name}: {took:.2?}\n{verdict:#?}");
    verdict
}

fn assert_passes(name: &str) {
    let v = verdict(name);
    assert!(matches!(v, Verdict::Passed), "{CHANGED}: {name} no longer passes: {v:#?}");
}

/// The adapter leaves `factorization` unimplemented (phyz has no `S(q, q̇)`).
fn assert_not_implemented(name: &str) {
    let v = verdict(name);
    assert!(matches!(&v, Verdict::NotImplemented { message } if message.contains("factorization")), "{CHANGED} (or the adapter): {name}: {v:#?}");
}

#[test]
fn dynamics_ne_matches_oracle() {
    assert_passes("dynamics_ne_matches_oracle");
}

#[test]
fn dynamics_m_matches_oracle() {
    assert_passes("dynamics_m_matches_oracle");
}

#[test]
fn dynamics_g_matches_oracle() {
    assert_passes("dynamics_g_matches_oracle");
}

#[test]
fn dynamics_j_matches_oracle() {
    assert_passes("dynamics_j_matches_oracle");
}

// Self-consistency checks, for information. `static_wrench`, `wrench_in_motion` and
// `kinetic_energy` hold by construction of the adapter (τ_F = Jᵀ F_e with the crate's J;
// T = ½ q̇ᵀ M q̇ with the crate's M); the others compare independent code paths of the crate.

#[test]
fn dynamics_inertia_matrix_spd() {
    assert_passes("dynamics_inertia_matrix_spd");
}

#[test]
fn dynamics_ne_equals_model() {
    assert_passes("dynamics_ne_equals_model");
}

#[test]
fn dynamics_static_wrench() {
    assert_passes("dynamics_static_wrench");
}

#[test]
fn dynamics_ne0_at_rest_is_zero() {
    assert_passes("dynamics_ne0_at_rest_is_zero");
}

#[test]
fn dynamics_wrench_in_motion() {
    assert_passes("dynamics_wrench_in_motion");
}

#[test]
fn dynamics_gravity_is_potential_gradient() {
    assert_passes("dynamics_gravity_is_potential_gradient");
}

#[test]
fn dynamics_kinetic_energy() {
    assert_passes("dynamics_kinetic_energy");
}

#[test]
fn dynamics_energy_balance() {
    assert_passes("dynamics_energy_balance");
}

#[test]
fn dynamics_energy_conserved() {
    assert_passes("dynamics_energy_conserved");
}

#[test]
fn dynamics_s_reproduces_c() {
    assert_not_implemented("dynamics_s_reproduces_c");
}

#[test]
fn dynamics_mdot_minus_2s_skew() {
    assert_not_implemented("dynamics_mdot_minus_2s_skew");
}

#[test]
fn dynamics_s_is_christoffel() {
    assert_not_implemented("dynamics_s_is_christoffel");
}

/// The passing verdicts are not vacuous: the same checks, run on the adapter with its
/// wrench sign flipped (`τ = rnea − JᵀF_e`, the load applied *to* the robot), fail.
#[test]
fn the_differential_checks_can_fail_on_this_adapter() {
    struct FlippedWrench;
    impl Dynamics for FlippedWrench {
        fn inverse_dynamics(&self, r: &Robot, q: &[f64], dq: &[f64], ddq: &[f64], gravity: bool, wrench: Option<[f64; 6]>) -> properties::contract::Answer<Vec<f64>> {
            PhyzRigid.inverse_dynamics(r, q, dq, ddq, gravity, wrench.map(|w| w.map(|x| -x)))
        }
    }
    impl properties::contract::Redundancy for FlippedWrench {}
    impl properties::contract::Ex2Model for FlippedWrench {}
    impl properties::contract::EnergyDecrease for FlippedWrench {}
    let checks = registry();
    let check = checks.iter().find(|c| c.name == "dynamics_ne_matches_oracle").unwrap();
    let submission: Shared = Arc::new(FlippedWrench);
    let (verdict, _) = run_check(check, &submission, &Settings::default());
    assert!(matches!(&verdict, Verdict::Failed { message, .. } if message.contains("must equal the oracle's")), "{verdict:#?}");
}

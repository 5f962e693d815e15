//! The `multibody_dynamics` 0.4.2 adapter: hand-computed cases (independent of the oracle),
//! then the harness's checks against the oracle, each asserting the outcome documented in
//! `docs/adapters/multibody_dynamics.md`.

use adapters::multibody::MultibodyDynamics;
use faer::Mat;
use oracle::chain::{Chain, DhLink};
use oracle::dynamics::{RigidBody, Robot};
use properties::config::DEFAULT_SEED;
use properties::contract::Dynamics;
use properties::grade::{registry, run_check, Settings, Shared, Verdict};
use properties::submissions::Oracle;
use std::f64::consts::FRAC_PI_2;
use std::sync::Arc;

const CHANGED: &str = "multibody_dynamics's behaviour changed: update docs/adapters/multibody_dynamics.md";
const G0: f64 = 9.81;
/// Gravity along −y: the planar cases move in the x–y plane.
const DOWN_Y: [f64; 3] = [0.0, -G0, 0.0];
const TOL: f64 = 1e-10;

fn close(what: &str, got: &[f64], expected: &[f64]) {
    assert_eq!(got.len(), expected.len(), "{what}: length");
    for (i, (g, e)) in got.iter().zip(expected).enumerate() {
        assert!((g - e).abs() <= TOL * (1.0 + e.abs()), "{what}[{i}]: got {g}, expected {e}\n got {got:?}\n expected {expected:?}");
    }
}

fn mat_close(what: &str, got: &Mat<f64>, expected: &[&[f64]]) {
    assert_eq!(got.nrows(), expected.len(), "{what}: rows");
    for (i, row) in expected.iter().enumerate() {
        let g: Vec<f64> = (0..got.ncols()).map(|j| got[(i, j)]).collect();
        close(&format!("{what} row {i}"), &g, row);
    }
}

fn mb() -> MultibodyDynamics {
    MultibodyDynamics
}

// ---------------------------------------------------------------------------------------
// Hand case 1: one revolute joint with every DH parameter non-zero and an offset body.
// A = Rz(θ) Tz(d) Tx(l) Rx(π/2), θ = q + θ₀; p_c = Rz(θ) (l + c_x, −c_z, d + c_y), the
// frame-1 y axis is z₀, so M = I_yy + m ((l + c_x)² + c_z²), g = m g₀ (cos θ (l + c_x) +
// sin θ c_z) for gravity −g₀ ŷ, and J(O_1) = (−l sin θ, l cos θ, 0, 0, 0, 1).
// ---------------------------------------------------------------------------------------

const L: f64 = 0.7;
const D: f64 = 0.2;
const THETA0: f64 = 0.3;
const M: f64 = 2.0;
const C: [f64; 3] = [0.1, 0.05, -0.15];
const I: [f64; 3] = [0.01, 0.02, 0.03];

fn offset_pendulum() -> Robot {
    let chain = Chain::new(vec![DhLink::revolute(FRAC_PI_2, L, D, THETA0)]).unwrap();
    Robot::new(chain, vec![RigidBody::with_diagonal_inertia(M, C, I[0], I[1], I[2])], DOWN_Y).unwrap()
}

#[test]
fn hand_offset_pendulum() {
    let r = offset_pendulum();
    for q in [0.0, 0.4, -1.3, 2.9] {
        let t = q + THETA0;
        mat_close("M", &mb().inertia_matrix(&r, &[q]).unwrap(), &[&[I[1] + M * ((L + C[0]).powi(2) + C[2].powi(2))]]);
        close("g", &mb().gravity_terms(&r, &[q]).unwrap(), &[M * G0 * (t.cos() * (L + C[0]) + t.sin() * C[2])]);
        let j = mb().jacobian(&r, &[q]).unwrap();
        mat_close("J", &j, &[&[-L * t.sin()], &[L * t.cos()], &[0.0], &[0.0], &[0.0], &[1.0]]);
    }
}

// ---------------------------------------------------------------------------------------
// Hand case 2: planar 2R arm, point masses m₁, m₂ at the link tips (the frame origins):
// M₁₁ = m₁l₁² + m₂(l₁² + l₂² + 2l₁l₂c₂), M₁₂ = m₂(l₂² + l₁l₂c₂), M₂₂ = m₂l₂²,
// c = (−m₂l₁l₂s₂(2q̇₁q̇₂ + q̇₂²), m₂l₁l₂s₂q̇₁²), g = (g₀((m₁+m₂)l₁c₁ + m₂l₂c₁₂), g₀m₂l₂c₁₂),
// J(O₂) = [[−l₁s₁ − l₂s₁₂, −l₂s₁₂], [l₁c₁ + l₂c₁₂, l₂c₁₂], 0, 0, 0, [1, 1]].
// ---------------------------------------------------------------------------------------

const L1: f64 = 1.0;
const L2: f64 = 0.6;
const M1: f64 = 1.5;
const M2: f64 = 0.8;

fn planar_2r() -> Robot {
    let chain = Chain::planar(&[L1, L2]).unwrap();
    Robot::new(chain, vec![RigidBody::point_mass(M1, [0.0; 3]), RigidBody::point_mass(M2, [0.0; 3])], DOWN_Y).unwrap()
}

fn m_2r(q: [f64; 2]) -> [[f64; 2]; 2] {
    let c2 = q[1].cos();
    let m12 = M2 * (L2 * L2 + L1 * L2 * c2);
    [[M1 * L1 * L1 + M2 * (L1 * L1 + L2 * L2 + 2.0 * L1 * L2 * c2), m12], [m12, M2 * L2 * L2]]
}

fn c_2r(q: [f64; 2], dq: [f64; 2]) -> [f64; 2] {
    let h = M2 * L1 * L2 * q[1].sin();
    [-h * (2.0 * dq[0] * dq[1] + dq[1] * dq[1]), h * dq[0] * dq[0]]
}

fn g_2r(q: [f64; 2]) -> [f64; 2] {
    let (c1, c12) = (q[0].cos(), (q[0] + q[1]).cos());
    [G0 * ((M1 + M2) * L1 * c1 + M2 * L2 * c12), G0 * M2 * L2 * c12]
}

fn j_2r(q: [f64; 2]) -> [[f64; 2]; 6] {
    let (s1, c1, s12, c12) = (q[0].sin(), q[0].cos(), (q[0] + q[1]).sin(), (q[0] + q[1]).cos());
    [[-L1 * s1 - L2 * s12, -L2 * s12], [L1 * c1 + L2 * c12, L2 * c12], [0.0; 2], [0.0; 2], [0.0; 2], [1.0, 1.0]]
}

fn jt_f(j: &[[f64; 2]; 6], f: &[f64; 6]) -> Vec<f64> {
    (0..2).map(|c| (0..6).map(|r| j[r][c] * f[r]).sum()).collect()
}

const WRENCH: [f64; 6] = [3.0, -2.0, 1.5, 0.4, -0.7, 1.1];

#[test]
fn hand_planar_2r_kinematics_inertia_velocity_terms_and_wrench() {
    let r = planar_2r();
    for (q, dq) in [([0.0, 0.0], [0.0, 0.0]), ([0.3, -1.1], [1.2, -0.5]), ([2.0, 0.7], [-0.8, 1.7]), ([-1.4, 2.5], [0.6, 0.9])] {
        let m = m_2r(q);
        mat_close("M", &mb().inertia_matrix(&r, &q).unwrap(), &[&m[0], &m[1]]);
        let j = j_2r(q);
        let rows: Vec<&[f64]> = j.iter().map(|r| &r[..]).collect();
        mat_close("J", &mb().jacobian(&r, &q).unwrap(), &rows);
        close("c", &mb().velocity_terms(&r, &q, &dq).unwrap(), &c_2r(q, dq));
        // The wrench the tip exerts on the environment: NE₀(q, 0, 0; F_e) = Jᵀ F_e.
        close("NE₀(q, 0, 0; F_e)", &mb().inverse_dynamics(&r, &q, &[0.0; 2], &[0.0; 2], false, Some(WRENCH)).unwrap(), &jt_f(&j, &WRENCH));
    }
}

/// With `q₁ = 0` every body's rotation relative to its parent is its absolute rotation, so
/// the crate's gravity (see `child_body_weight_uses_relative_rotation`) is right there.
#[test]
fn hand_planar_2r_gravity_and_full_newton_euler_at_q1_zero() {
    let r = planar_2r();
    for (q2, dq, ddq) in [(0.0, [0.0, 0.0], [0.0, 0.0]), (-1.1, [1.2, -0.5], [0.3, 2.0]), (2.4, [-0.8, 1.7], [-1.5, 0.4])] {
        let q = [0.0, q2];
        let g = g_2r(q);
        close("g", &mb().gravity_terms(&r, &q).unwrap(), &g);
        let (m, c, jf) = (m_2r(q), c_2r(q, dq), jt_f(&j_2r(q), &WRENCH));
        let tau: Vec<f64> = (0..2).map(|i| m[i][0] * ddq[0] + m[i][1] * ddq[1] + c[i] + g[i] + jf[i]).collect();
        close("NE(q, q̇, q̈; F_e)", &mb().inverse_dynamics(&r, &q, &dq, &ddq, true, Some(WRENCH)).unwrap(), &tau);
    }
}

// ---------------------------------------------------------------------------------------
// Hand case 3: RP arm in the x–y plane. Link 1: revolute, α = π/2, θ₀ = π/2, so z₁ =
// (c₁, s₁, 0) and y₁ = z₀; body 1 at the origin with I = diag(I₁/2, I₁, I₁/2). Link 2:
// prismatic along z₁, point mass m₂ at O₂ = q₂ (c₁, s₁, 0).
// M = diag(I₁ + m₂q₂², m₂), c = (2m₂q₂q̇₁q̇₂, −m₂q₂q̇₁²), g = (m₂g₀q₂c₁, m₂g₀s₁),
// J(O₂) = [[−q₂s₁, c₁], [q₂c₁, s₁], 0, 0, 0, [1, 0]].
// ---------------------------------------------------------------------------------------

const I1: f64 = 0.4;
const RP_M1: f64 = 3.0;
const RP_M2: f64 = 1.2;

fn rp_arm() -> Robot {
    let chain = Chain::new(vec![DhLink::revolute(FRAC_PI_2, 0.0, 0.0, FRAC_PI_2), DhLink::prismatic(0.0, 0.0, 0.0, 0.0)]).unwrap();
    let bodies = vec![RigidBody::with_diagonal_inertia(RP_M1, [0.0; 3], I1 / 2.0, I1, I1 / 2.0), RigidBody::point_mass(RP_M2, [0.0; 3])];
    Robot::new(chain, bodies, DOWN_Y).unwrap()
}

#[test]
fn hand_rp_arm() {
    let r = rp_arm();
    for (q, dq) in [([0.0, 0.5], [0.0, 0.0]), ([0.7, 0.8], [1.1, -0.4]), ([-2.2, 0.3], [-0.6, 1.3]), ([-FRAC_PI_2, 1.1], [0.9, 0.2])] {
        let (s1, c1, q2) = (q[0].sin(), q[0].cos(), q[1]);
        mat_close("M", &mb().inertia_matrix(&r, &q).unwrap(), &[&[I1 + RP_M2 * q2 * q2, 0.0], &[0.0, RP_M2]]);
        let j = [[-q2 * s1, c1], [q2 * c1, s1], [0.0; 2], [0.0; 2], [0.0; 2], [1.0, 0.0]];
        let rows: Vec<&[f64]> = j.iter().map(|r| &r[..]).collect();
        mat_close("J", &mb().jacobian(&r, &q).unwrap(), &rows);
        close("c", &mb().velocity_terms(&r, &q, &dq).unwrap(), &[2.0 * RP_M2 * q2 * dq[0] * dq[1], -RP_M2 * q2 * dq[0] * dq[0]]);
        close("NE₀(q, 0, 0; F_e)", &mb().inverse_dynamics(&r, &q, &[0.0; 2], &[0.0; 2], false, Some(WRENCH)).unwrap(), &jt_f(&j, &WRENCH));
    }
    // Gravity at q₁ = −π/2 only: there body 2's relative and absolute rotations send gravity
    // to the same body-frame vector (elsewhere the crate's g is (0, −m₂g₀), see the doc).
    let q = [-FRAC_PI_2, 0.9];
    close("g", &mb().gravity_terms(&r, &q).unwrap(), &[0.0, -RP_M2 * G0]);
}

// ---------------------------------------------------------------------------------------
// The crate's gravity bug, by hand: `generalized_newton_euler` applies the weight of body i
// as m_i R_iᵀ g with R_i the rotation of h_i (relative to the parent), not of the absolute
// pose. In the 2R arm body 2 then feels gravity rotated by Rz(q₁), i.e. its contribution is
// the one at q₁ = 0: g_crate = (g₀(m₁l₁c₁ + m₂(l₁ + l₂c₂)), g₀m₂l₂c₂) instead of g_2r(q).
// ---------------------------------------------------------------------------------------

#[test]
fn child_body_weight_uses_relative_rotation() {
    let r = planar_2r();
    for q in [[0.6f64, -0.4], [-1.2, 1.9], [2.5, 0.3]] {
        let (c1, c2) = (q[0].cos(), q[1].cos());
        let got = mb().gravity_terms(&r, &q).unwrap();
        let predicted = [G0 * (M1 * L1 * c1 + M2 * (L1 + L2 * c2)), G0 * M2 * L2 * c2];
        let correct = g_2r(q);
        assert!(got.iter().zip(&predicted).all(|(g, p)| (g - p).abs() <= TOL * (1.0 + p.abs())), "{CHANGED}: g = {got:?}, the documented (wrong) value is {predicted:?}");
        assert!((got[1] - correct[1]).abs() > 1e-3, "{CHANGED}: g = {got:?} is now the correct {correct:?}");
    }
}

// ---------------------------------------------------------------------------------------
// The failures are confined to the weight of non-root bodies: on pseudo-random 1–7-joint
// robots the crate matches the oracle in NE₀ (velocities, accelerations and a wrench), and
// with gravity when every body but the first is massless.
// ---------------------------------------------------------------------------------------

struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next()
    }
}

fn random_robot(rng: &mut Rng, massless_children: bool) -> (Robot, Vec<f64>, Vec<f64>, Vec<f64>, [f64; 6]) {
    let n = 1 + (rng.next() * 7.0) as usize;
    let mut links = Vec::new();
    let mut bodies = Vec::new();
    for i in 0..n {
        let (alpha, a, d, theta) = (rng.range(-3.1, 3.1), rng.range(0.0, 1.0), rng.range(0.0, 1.0), rng.range(-3.1, 3.1));
        links.push(if rng.next() < 0.7 { DhLink::revolute(alpha, a, d, theta) } else { DhLink::prismatic(alpha, a, d, theta) });
        let (x, y, z) = (rng.range(0.05, 0.5), rng.range(0.05, 0.5), rng.range(0.05, 0.5));
        let m = if massless_children && i > 0 { 0.0 } else { rng.range(0.5, 5.0) };
        let com = [rng.range(-0.3, 0.3), rng.range(-0.3, 0.3), rng.range(-0.3, 0.3)];
        bodies.push(RigidBody::with_diagonal_inertia(m, com, m * (y * y + z * z) / 12.0, m * (x * x + z * z) / 12.0, m * (x * x + y * y) / 12.0));
    }
    let g = [rng.range(-10.0, 10.0), rng.range(-10.0, 10.0), rng.range(-10.0, 10.0)];
    let robot = Robot::new(Chain::new(links).unwrap(), bodies, g).unwrap();
    let v = |rng: &mut Rng, s: f64| (0..n).map(|_| rng.range(-s, s)).collect::<Vec<f64>>();
    let (q, dq, ddq) = (v(rng, 3.0), v(rng, 2.0), v(rng, 5.0));
    let w = [rng.range(-20.0, 20.0), rng.range(-20.0, 20.0), rng.range(-20.0, 20.0), rng.range(-5.0, 5.0), rng.range(-5.0, 5.0), rng.range(-5.0, 5.0)];
    (robot, q, dq, ddq, w)
}

fn assert_vec_close(what: &str, got: &[f64], expected: &[f64]) {
    let scale = expected.iter().fold(1.0f64, |s, x| s.max(x.abs()));
    for (g, e) in got.iter().zip(expected) {
        assert!((g - e).abs() <= 1e-9 * scale, "{CHANGED}: {what}: got {got:?}, oracle {expected:?}");
    }
}

#[test]
fn newton_euler_without_gravity_matches_oracle() {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    for _ in 0..200 {
        let (r, q, dq, ddq, w) = random_robot(&mut rng, false);
        let got = mb().inverse_dynamics(&r, &q, &dq, &ddq, false, Some(w)).unwrap();
        let expected = Oracle.inverse_dynamics(&r, &q, &dq, &ddq, false, Some(w)).unwrap();
        assert_vec_close("NE₀(q, q̇, q̈; F_e)", &got, &expected);
    }
}

#[test]
fn gravity_of_the_first_body_matches_oracle() {
    let mut rng = Rng(0x2545_f491_4f6c_dd1d);
    for _ in 0..200 {
        let (r, q, dq, ddq, w) = random_robot(&mut rng, true);
        assert_vec_close("g(q), bodies 2..n massless", &mb().gravity_terms(&r, &q).unwrap(), &Oracle.gravity_terms(&r, &q).unwrap());
        let got = mb().inverse_dynamics(&r, &q, &dq, &ddq, true, Some(w)).unwrap();
        assert_vec_close("NE(q, q̇, q̈; F_e), bodies 2..n massless", &got, &Oracle.inverse_dynamics(&r, &q, &dq, &ddq, true, Some(w)).unwrap());
    }
}

#[test]
fn invalid_inputs_are_errors_not_panics() {
    let r = planar_2r();
    assert!(mb().inertia_matrix(&r, &[0.0]).is_err());
    assert!(mb().gravity_terms(&r, &[0.0, f64::NAN]).is_err());
    assert!(mb().inverse_dynamics(&r, &[0.0; 2], &[0.0; 2], &[0.0; 2], true, Some([f64::INFINITY, 0.0, 0.0, 0.0, 0.0, 0.0])).is_err());
    let long = Robot::new(Chain::planar(&[0.1; 9]).unwrap(), vec![RigidBody::point_mass(1.0, [0.0; 3]); 9], DOWN_Y).unwrap();
    assert!(mb().jacobian(&long, &[0.0; 9]).is_err(), "9 joints exceed MAX_DOF");
}

// ---------------------------------------------------------------------------------------
// The harness's checks (Settings::default(): seed 20240424 unless MIDTERM_SEED is set).
// ---------------------------------------------------------------------------------------

fn run(name: &str) -> Verdict {
    let check = registry().into_iter().find(|c| c.name == name).unwrap_or_else(|| panic!("no check {name}"));
    let submission: Shared = Arc::new(MultibodyDynamics);
    run_check(&check, &submission, &Settings::default()).0
}

fn assert_passes(name: &str) {
    let v = run(name);
    assert!(matches!(v, Verdict::Passed), "{CHANGED}: {name} was documented as Passed, got {v:?}");
}

/// The documented failure: the claim, and with the default seed the shrunk counterexample
/// (P joint with θ = −1°, R joint, body 2's COM at (0, −0.01, 0), g = (0, 0.1, 0), q = 0)
/// and its numbers (τ₂ = 0 instead of 8.726·10⁻⁶).
fn assert_fails_with_child_weight(name: &str, claim: &str) {
    let v = run(name);
    let Verdict::Failed { message, counterexample, .. } = &v else { panic!("{CHANGED}: {name} was documented as Failed, got {v:?}") };
    assert!(message.contains(claim), "{CHANGED}: {name}: {message}");
    if Settings::default().seed.value == DEFAULT_SEED {
        assert!(message.contains("entry (1, 0) is 0.000000000, expected 0.000008726"), "{CHANGED}: {name}: {message}");
        let case = counterexample.as_deref().unwrap_or("");
        for piece in ["joint: Prismatic", "theta: -0.017453292519943295", "joint: Revolute", "-0.01,", "0.1,"] {
            assert!(case.contains(piece), "{CHANGED}: {name}: counterexample lacks {piece:?}:\n{case}");
        }
    }
}

#[test]
fn dynamics_ne_matches_oracle() {
    assert_fails_with_child_weight("dynamics_ne_matches_oracle", "NE(q, q̇, q̈; F_e) (must equal the oracle's)");
}

#[test]
fn dynamics_m_matches_oracle() {
    assert_passes("dynamics_m_matches_oracle");
}

#[test]
fn dynamics_g_matches_oracle() {
    assert_fails_with_child_weight("dynamics_g_matches_oracle", "g(q) (must equal the oracle's)");
}

#[test]
fn dynamics_j_matches_oracle() {
    assert_passes("dynamics_j_matches_oracle");
}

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
fn dynamics_kinetic_energy() {
    assert_passes("dynamics_kinetic_energy");
}

/// The crate's `g` against the gradient of the adapter's `U` (crate poses): the same
/// counterexample, since the weights of child bodies are misrotated.
#[test]
fn dynamics_gravity_is_potential_gradient() {
    assert_fails_with_child_weight("dynamics_gravity_is_potential_gradient", "g(q) (must equal ∂U/∂q by central differences)");
}

/// **Outside the contract: `forward_dynamics_ab` applies `rigid_body_forces` with the sign
/// opposite to `generalized_newton_euler`'s** (docs/adapters/multibody_dynamics.md, "Note").
/// One revolute body about `z` (`I_zz = 1`, no gravity) with the moment 2 about `z` as its
/// `rigid_body_forces`: inverse dynamics at rest gives `τ = 2`, and forward dynamics with that
/// `τ` should give `q̈ = 0`, but gives `q̈ = 4` (the moment counted once each way).
#[test]
fn forward_dynamics_ab_takes_rigid_body_forces_with_the_opposite_sign() {
    use multibody_dynamics::multibody::{Axis, Environment, JointType, LinkProperties, MultiBody, MultiBodyConfig, Topology};
    use nalgebra::{Isometry3, Matrix3, SMatrix, SVector, Vector3, Vector6};
    let cfg = MultiBodyConfig::<1, 1> {
        topology: Topology { offset_matrices: vec![Isometry3::identity()], joint_types: vec![JointType::Revolute(Axis::Z)], parent: vec![0] },
        link_props: Some(vec![LinkProperties { mass: Some(1.0), r_com: Some(Vector3::zeros()), inertia3: Some(Matrix3::identity()), ..LinkProperties::default() }]),
        env: Environment { gravity: Vector3::zeros(), ..Environment::default() },
    };
    let body = MultiBody::from_config(cfg).expect("a valid one-body model");
    let conf = body.try_minimal_to_homogeneous_configuration(&Vec::<Isometry3<f64>>::new(), &SVector::<f64, 1>::zeros()).expect("q = 0");
    let zero = SVector::<f64, 1>::zeros();
    let moment = SMatrix::<f64, 6, 1>::from_column_slice(&[0.0, 0.0, 0.0, 0.0, 0.0, 2.0]);
    let tau = body.generalized_newton_euler(&conf, &zero, &zero, &zero, |_: &[Vector6<f64>], _: &[Vector6<f64>]| moment, &zero);
    assert!((tau[0] - 2.0).abs() < TOL, "{CHANGED}: τ = {}", tau[0]);
    let ddq = body.forward_dynamics_ab(&conf, &zero, |_: &[Isometry3<f64>], _: &[Vector6<f64>]| moment, &[Vector6::zeros()], &tau, &Vector3::zeros(), &Vector3::zeros());
    assert!((ddq[0] - 4.0).abs() < TOL, "{CHANGED}: forward_dynamics_ab(τ = 2) gives q̈ = {} (0 would be consistent)", ddq[0]);
}

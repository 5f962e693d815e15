//! Every number quoted in `docs/discrepancies.md`, recomputed by the oracle. Each test
//! asserts the discrepancy (the official form is wrong, the oracle's is right) and that the
//! document quotes the numbers it prints.

use oracle::dynamics::{self, Gravity};
use oracle::exam::ex1::{solve as solve_ex1, Ex1Fixture};
use oracle::exam::ex2::closed_form::{self as cf, wrap};
use oracle::exam::ex2::{official, robot, Ex2Fixture};
use oracle::kinematics::forward_kinematics;
use std::f64::consts::PI;

fn doc() -> String {
    std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/discrepancies.md")).expect("docs/discrepancies.md exists")
}

/// `x` to 4 decimals, as the document writes it.
fn f4(x: f64) -> String {
    let x = if x.abs() < 5e-5 { 0.0 } else { x };
    format!("{x:.4}")
}

fn quoted(id: &str, numbers: &[f64]) {
    let d = doc();
    eprintln!("{id}: {}", numbers.iter().map(|x| f4(*x)).collect::<Vec<_>>().join(", "));
    for x in numbers {
        let s = f4(*x);
        assert!(d.contains(&s), "{id}: docs/discrepancies.md must quote {s}");
    }
}

fn ex2() -> (Ex2Fixture, [f64; 6]) {
    let f = Ex2Fixture::exam().unwrap();
    let a = cf::coefficients(&f.parameters);
    (f, a)
}

fn state(f: &Ex2Fixture) -> ([f64; 2], [f64; 2], [f64; 2]) {
    ([f.state.q[0].0, f.state.q[1].0], [f.state.dq[0], f.state.dq[1]], [f.state.ddq[0], f.state.ddq[1]])
}

#[test]
fn d1_exam_gradient_is_half_the_exact_gradient() {
    oracle::init();
    let s = solve_ex1(&Ex1Fixture::exam().unwrap()).unwrap();
    // Central differences of H along each joint at q₀.
    let arm = oracle::chain::Chain::planar(&[1.0; 3]).unwrap();
    let obstacle = oracle::clearance::Obstacle::new(oracle::vec3::Vec3([0.0, 2.0, 0.0]), 0.5).unwrap();
    let h = |q: &[f64]| oracle::clearance::clearance(&arm, q, &obstacle).unwrap().clearance;
    let fd: Vec<f64> = (0..3)
        .map(|k| {
            let (mut p, mut m) = (s.q0.clone(), s.q0.clone());
            p[k] += 1e-6;
            m[k] -= 1e-6;
            (h(&p) - h(&m)) / 2e-6
        })
        .collect();
    for k in 0..3 {
        assert!((fd[k] - s.grad_h[k]).abs() < 1e-6, "∇H is exact");
        assert!((s.nabla_h[k] - 0.5 * fd[k]).abs() < 1e-6, "the exam's nablaH is half of it");
    }
    quoted("D1", &[s.grad_h[0], s.grad_h[1], fd[0], fd[1], s.nabla_h[0], s.nabla_h[1]]);
}

#[test]
fn d3_case_b_residual_has_no_minimum_at_alpha2_0_9() {
    oracle::init();
    let base = Ex1Fixture::exam().unwrap();
    let residual = |alpha2: f64| {
        let mut f = base.clone();
        f.task.alpha2 = alpha2;
        let s = solve_ex1(&f).unwrap();
        (s.vm_error_b.norm_l2(), s.vm_error_b.norm_l2() / s.vm_b.norm_l2())
    };
    let (r09, rel09) = residual(0.9);
    let (r10, rel10) = residual(1.0);
    let (r05, _) = residual(0.5);
    assert!(r05 < r09 && r09 < r10, "the residual grows with α₂");
    assert!((rel09 - rel10).abs() < 1e-12, "the relative residual does not depend on α₂");
    quoted("D3", &[r05, r09, r10, rel10]);
}

#[test]
fn d4_text_gravity_first_component() {
    let (f, a) = ex2();
    let (q, _, _) = state(&f);
    let r = robot(&f.parameters).unwrap();
    let ne = dynamics::gravity_terms(&r, &q).unwrap();
    let right = cf::gravity(&a, f.parameters.g0, q);
    let text = official::gravity_text(&a, f.parameters.g0, q);
    assert!((ne[0] - right[0]).abs() < 1e-12 && (ne[0] - text[0]).abs() > 0.1);
    quoted("D4", &[ne[0], right[0], text[0]]);
}

#[test]
fn d5_text_regressor_y22() {
    let (f, a) = ex2();
    let (q, dq, ddq) = state(&f);
    let r = robot(&f.parameters).unwrap();
    let tau = dynamics::inverse_dynamics(&r, &q, &dq, &ddq, Gravity::On, None).unwrap();
    let y = cf::regressor(f.parameters.g0, q, dq, ddq);
    let y22_text = official::regressor_y22_text(q, dq);
    let tau2_text = tau[1] + a[1] * (y22_text - y[1][1]);
    assert!((y[1][1] - y22_text).abs() > 0.1);
    quoted("D5", &[y[1][1], y22_text, tau[1], tau2_text]);
}

#[test]
fn d6_text_desired_torque_first_component() {
    let (f, a) = ex2();
    let r = robot(&f.parameters).unwrap();
    let t = PI / 8.0;
    let ne = dynamics::inverse_dynamics(&r, &[2.0 * t, PI / 4.0], &[2.0, 0.0], &[0.0, 0.0], Gravity::On, None).unwrap();
    let text = official::desired_torque_1_text(&a, f.parameters.g0, t);
    let right = cf::desired_torque(&a, f.parameters.g0, t);
    assert!((ne[0] - right[0]).abs() < 1e-12 && (ne[0] - text).abs() > 0.1);
    quoted("D6", &[ne[0], text]);
}

#[test]
fn d8_text_folded_equilibria() {
    let (f, a) = ex2();
    let r = robot(&f.parameters).unwrap();
    let text = official::folded_equilibria_text(&a);
    let residuals: Vec<f64> = text.iter().map(|&q1| dynamics::gravity_terms(&r, &[q1, PI]).unwrap()[0]).collect();
    let right: Vec<f64> = cf::equilibria(&a).into_iter().filter(|(q, _)| (q[1] - PI).abs() < 1e-12).map(|(q, _)| q[0]).collect();
    assert_eq!(right.len(), 2);
    for q1 in &right {
        assert!(dynamics::gravity_terms(&r, &[*q1, PI]).unwrap()[0].abs() < 1e-12);
        assert!(!text.iter().any(|t| wrap(t - q1).abs() < 1e-6), "none of the text's values is a folded equilibrium here");
    }
    assert!(residuals.iter().all(|g| g.abs() > 0.1));
    let mut all = text.clone();
    all.extend(&residuals);
    all.extend(&right);
    quoted("D8", &all);
}

#[test]
fn d9_matlab_condition_a5_less_than_a4() {
    let (_, a) = ex2();
    assert!(!(a[4] < a[3]), "the MATLAB comment's condition a5 < a4 fails here …");
    let elbow = cf::equilibria(&a).into_iter().filter(|(_, fam)| *fam == cf::Family::ElbowBalancesShoulder).count();
    assert_eq!(elbow, 4, "… yet the cos q1 = 0 equilibria exist, since |a5| ≤ |a4|");
    quoted("D9", &[a[3], a[4]]);
}

#[test]
fn d10_tip_acceleration_uses_m_instead_of_its_inverse() {
    let (f, _) = ex2();
    let bal = cf::balanced(&f.parameters);
    let a = cf::coefficients(&bal);
    let q = [f.tip_force.q[0].0, f.tip_force.q[1].0];
    let force = [f.tip_force.force[0], f.tip_force.force[1]];
    let right = cf::tip_acceleration_yz(&a, bal.l2, q, force);
    let matlab = official::tip_acceleration_matlab(&a, bal.l2, q, force);
    // The general machinery (forward dynamics) agrees with the corrected form.
    oracle::init();
    let s = oracle::exam::ex2::solve(&f).unwrap();
    assert!((s.tip_acceleration[1] - right[0]).abs() < 1e-12 && (s.tip_acceleration[2] - right[1]).abs() < 1e-12);
    assert!((right[0] - matlab[0]).abs() > 0.1);
    quoted("D10", &[right[0], right[1], matlab[0], matlab[1], s.tip_acceleration[0]]);
}

#[test]
fn d12_printed_tip_position_swaps_q1_and_q2() {
    let (f, _) = ex2();
    let p = f.parameters;
    let q = [0.3, -0.7];
    let fk = forward_kinematics(&oracle::exam::ex2::chain(&p).unwrap(), &q).unwrap()[2].pos;
    let printed = [p.l2 * q[0].cos() * q[1].cos(), p.l2 * q[0].cos() * q[1].sin(), p.l1 - p.l2 * q[0].sin()];
    let right = [p.l2 * q[0].cos() * q[1].cos(), p.l2 * q[0].sin() * q[1].cos(), p.l1 - p.l2 * q[1].sin()];
    for k in 0..3 {
        assert!((fk[k] - right[k]).abs() < 1e-12);
    }
    assert!((fk[1] - printed[1]).abs() > 0.05 && (fk[2] - printed[2]).abs() > 0.05);
    quoted("D12", &[fk[1], fk[2], printed[1], printed[2]]);
}

#[test]
fn d14_potential_energy_can_be_negative() {
    let f = oracle::exam::ex4::Ex4Fixture::exam().unwrap();
    let r = robot(&f.parameters).unwrap();
    let u = dynamics::potential_energy(&r, &[PI, 0.0]).unwrap();
    assert!(u < 0.0, "with the base origin as reference, U(π, 0) = {u} < 0");
    quoted("D14", &[u]);
}

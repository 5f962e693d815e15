//! Exercise 1: the oracle's answers from `fixtures/ex1.toml` against the official printed
//! output, and frozen in `snapshots/ex1.snap`.
// The official output prints √2, π/2, … to 4 decimals: those literals are the comparison targets.
#![allow(clippy::approx_constant)]

mod common;

use common::{official, official_mat, official_vec, snapshot_settings, SNAPSHOT_DIGITS};
use faer::Col;
use oracle::exam::ex1::{solve, Ex1Fixture, Ex1Solution};

fn exam() -> Ex1Solution {
    oracle::init();
    solve(&Ex1Fixture::exam().expect("fixture")).expect("exercise 1 solves")
}

fn v(c: &Col<f64>) -> Vec<f64> {
    c.iter().copied().collect()
}

/// The official MATLAB output, at its printed digits (4 decimals for floats; exact where it
/// printed symbolic values or rationals).
#[test]
fn matches_official_printed_output() {
    let s = exam();
    let r2 = 2f64.sqrt();
    official_vec("q0", &s.q0, &[0.0, 1.5708, -1.5708], 4);
    official_vec("pe", &v(&s.pe), &[2.0, 1.0], 12);
    official_vec("pm", &v(&s.pm), &[1.0, 1.0], 12);
    official_mat("Je", &s.je, &[&[-1.0, -1.0, 0.0], &[2.0, 1.0, 1.0]], 12);
    official_mat("Jm", &s.jm, &[&[-1.0, -1.0, 0.0], &[1.0, 0.0, 0.0]], 12);
    official("H = 2^(1/2) − 1/2", s.clearance, r2 - 0.5, 12);
    official_vec("nablaH (symbolic)", &v(&s.nabla_h), &[-r2 / 2.0, -r2 / 4.0, 0.0], 12);
    official_vec("nablaH", &v(&s.nabla_h), &[-0.7071, -0.3536, 0.0], 4);
    official_mat("Je_pinv", &s.je_pinv, &[&[0.0, 1.0 / 3.0], &[-1.0, -1.0 / 3.0], &[1.0, 2.0 / 3.0]], 12);
    official_vec("dq_PG (symbolic)", &v(&s.dq_pg), &[1.0 / 3.0 - r2 / 12.0, r2 / 12.0 - 1.0 / 3.0, r2 / 12.0 + 2.0 / 3.0], 12);
    official_vec("dq_PG", &v(&s.dq_pg), &[0.2155, -0.2155, 0.7845], 4);
    official_vec("ve_check", &v(&s.ve_check_pg), &[0.0, 1.0], 12);
    official_vec("vm", &v(&s.vm), &[0.0, 0.2155], 4);
    let third = 1.0 / 3.0;
    official_mat("Pe", &s.pe_projector, &[&[third, -third, -third], &[-third, third, third], &[-third, third, third]], 12);
    official_vec("dq_TP_A (rationals)", &v(&s.dq_tp_a), &[3881782278985403.0 / 18014398509481984.0, -3881782278985403.0 / 18014398509481984.0, 14132616230496581.0 / 18014398509481984.0], 12);
    official_vec("dq_TP_A", &v(&s.dq_tp_a), &[0.2155, -0.2155, 0.7845], 4);
    official_vec("ve_check A", &v(&s.ve_check_a), &[0.0, 1.0], 12);
    official_vec("vm_check A", &v(&s.vm_check_a), &[0.0, 0.2155], 4);
    official_vec("vm_B (symbolic)", &v(&s.vm_b), &[1.0 - r2 / 4.0, r2 / 4.0 - 1.0], 12);
    official_vec("vm_B", &v(&s.vm_b), &[0.6464, -0.6464], 4);
    let q = 4503599627370496.0;
    official_vec("dq_TP_B (rationals)", &v(&s.dq_tp_b), &[-2911336709239053.0 / q, 2911336709239053.0 / q, 7414936336609549.0 / q], 12);
    official_vec("dq_TP_B", &v(&s.dq_tp_b), &[-0.6464, 0.6464, 1.6464], 4);
    official_vec("ve_check B", &v(&s.ve_check_b), &[0.0, 1.0], 12);
    official_vec("vm_check B", &v(&s.vm_check_b), &[0.0, -0.6464], 4);
    official_vec("vm_check_error B", &v(&s.vm_error_b), &[0.6464, 0.0], 4);
}

/// Item ii): TP reproduces PG in case A and not in case B, as the official text says.
#[test]
fn item_ii_facts() {
    let s = exam();
    assert!(s.diff_a < 1e-12, "‖q̇_TP,A − q̇_PG‖ = {}", s.diff_a);
    assert!(s.hypothesis_residual < 1e-12);
    assert_eq!(s.rank_jm_pe, 1, "J_m P_e has rank 1 in case B");
    assert!(s.cos_b < 0.99, "q̇_TP,B has another direction: cos = {}", s.cos_b);
    assert!((s.vm_error_b.norm_l2() - s.optimal_residual_b).abs() < 1e-12, "the case-B residual is the least-squares optimum");
}

#[test]
fn snapshot() {
    let answers = exam().answers();
    let text = answers.to_snapshot(SNAPSHOT_DIGITS);
    snapshot_settings().bind(|| insta::assert_snapshot!("ex1", text));
}

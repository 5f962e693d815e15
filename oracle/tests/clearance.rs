//! Clearance on hand-made configurations: the exam's, ties, a folded arm, contact.

use approx::assert_abs_diff_eq;
use oracle::chain::Chain;
use oracle::clearance::{clearance, Obstacle};
use oracle::vec3::Vec3;
use oracle::OracleError;
use std::f64::consts::FRAC_PI_2;

fn circle(x: f64, y: f64, r: f64) -> Obstacle {
    Obstacle::new(Vec3([x, y, 0.0]), r).unwrap()
}

#[test]
fn exam_configuration_has_its_closest_point_at_the_tip_of_link_2() {
    let arm = Chain::planar(&[1.0; 3]).unwrap();
    let q = [0.0, FRAC_PI_2, -FRAC_PI_2];
    let c = clearance(&arm, &q, &circle(0.0, 2.0, 0.5)).unwrap();
    assert_abs_diff_eq!(c.closest.position.0[0], 1.0, epsilon = 1e-15);
    assert_abs_diff_eq!(c.closest.position.0[1], 1.0, epsilon = 1e-15);
    assert!(c.ties.is_empty(), "the vertex shared by links 2 and 3 is one material point");
    assert_abs_diff_eq!(c.clearance, 2f64.sqrt() - 0.5, epsilon = 1e-15);
    let g = c.gradient(&arm, &q).unwrap();
    assert_abs_diff_eq!(g[0], -2f64.sqrt(), epsilon = 1e-15);
    assert_abs_diff_eq!(g[1], -0.5 * 2f64.sqrt(), epsilon = 1e-15);
    assert_eq!(g[2], 0.0);
}

#[test]
fn interior_closest_point_is_found_on_the_segment() {
    let arm = Chain::planar(&[2.0]).unwrap();
    let c = clearance(&arm, &[0.0], &circle(0.7, 1.0, 0.25)).unwrap();
    assert_abs_diff_eq!(c.closest.position.0[0], 0.7, epsilon = 1e-15);
    assert_abs_diff_eq!(c.clearance, 0.75, epsilon = 1e-15);
    // Rotating the link up moves P_m towards C: ∂H/∂q = −0.7.
    assert_abs_diff_eq!(c.gradient(&arm, &[0.0]).unwrap()[0], -0.7, epsilon = 1e-15);
}

#[test]
fn symmetric_configuration_is_a_reported_tie() {
    let arm = Chain::planar(&[1.0; 3]).unwrap();
    let q = [FRAC_PI_2, -FRAC_PI_2, -FRAC_PI_2];
    let c = clearance(&arm, &q, &circle(0.5, 0.5, 0.1)).unwrap();
    assert_eq!(c.ties.len(), 2, "links 1, 2 and 3 are all at distance 0.5");
    assert!(matches!(c.gradient(&arm, &q), Err(OracleError::NonUniqueClosestPoint { .. })));
}

#[test]
fn folded_link_on_top_of_the_base_is_a_tie_at_one_position() {
    // q₂ = π folds link 2 back onto link 1: its tip O₂ coincides with the base O₀ but moves.
    let arm = Chain::planar(&[0.3, 0.3]).unwrap();
    let q = [-0.54, std::f64::consts::PI];
    let c = clearance(&arm, &q, &circle(0.0, 0.1, 0.1)).unwrap();
    assert!(!c.ties.is_empty(), "O₀ (fixed) and O₂ (moving) are different material points");
    assert!(c.gradient(&arm, &q).is_err());
}

#[test]
fn contact_and_penetration_are_flagged() {
    let arm = Chain::planar(&[2.0]).unwrap();
    let c = clearance(&arm, &[0.0], &circle(1.0, 0.2, 0.5)).unwrap();
    assert!(c.in_contact);
    assert_abs_diff_eq!(c.clearance, -0.3, epsilon = 1e-15);
    assert!(c.gradient(&arm, &[0.0]).is_ok(), "∇H exists while P_m ≠ C");
    let through = clearance(&arm, &[0.0], &circle(1.0, 0.0, 0.5)).unwrap();
    assert!(through.gradient(&arm, &[0.0]).is_err(), "P_m = C: no direction");
}

#[test]
fn spatial_link_skeleton_goes_along_the_joint_axis_then_the_common_normal() {
    // One link with d = 1 along z₀, then a = 1 along x₁: knee at (0, 0, 1).
    let arm = Chain::new(vec![oracle::chain::DhLink::revolute(0.0, 1.0, 1.0, 0.0)]).unwrap();
    let c = clearance(&arm, &[0.0], &Obstacle::new(Vec3([-0.5, 0.0, 1.0]), 0.1).unwrap()).unwrap();
    assert_abs_diff_eq!(c.closest.distance, 0.5, epsilon = 1e-15);
    assert_abs_diff_eq!(c.closest.position.0[2], 1.0, epsilon = 1e-15);
}

/// A revolute link along `x₀`, then a prismatic joint (axis `z₁`) at `d₂ = 0` and a link
/// along `x₂`: the skeleton is the `x` axis from 0 to 2, and `O₁ = K₂ = (1, 0, 0)`.
fn revolute_then_prismatic() -> Chain {
    Chain::new(vec![oracle::chain::DhLink::revolute(0.0, 1.0, 0.0, 0.0), oracle::chain::DhLink::prismatic(0.0, 1.0, 0.0, 0.0)]).unwrap()
}

/// **A prismatic joint at `d_i = 0` whose vertex is the closest point is a kink of `H`.**
/// With `C = (1, −1, 1)`, `P_m = O₁` and `u·z₁ = −1/√2`: moving `q₂ > 0` brings link 2 (and
/// the knee `K₂`) towards `C` at rate `1/√2`, moving `q₂ < 0` leaves `O₁` closest, so the
/// one-sided derivatives are `−1/√2` and `0`, and `∇H` does not exist: a tie between the
/// vertex (link 1) and the knee (link 2).
#[test]
fn prismatic_joint_at_zero_offset_under_the_closest_point_is_a_kink() {
    let arm = revolute_then_prismatic();
    let obstacle = Obstacle::new(Vec3([1.0, -1.0, 1.0]), 0.2).unwrap();
    let h = |q2: f64| clearance(&arm, &[0.0, q2], &obstacle).unwrap().clearance;
    let e = 1e-6;
    assert_abs_diff_eq!((h(e) - h(0.0)) / e, -0.5f64.sqrt(), epsilon = 1e-5);
    assert_abs_diff_eq!((h(0.0) - h(-e)) / e, 0.0, epsilon = 1e-5);
    let c = clearance(&arm, &[0.0, 0.0], &obstacle).unwrap();
    assert_eq!(c.ties.len(), 1, "the knee of link 2 ties with the vertex O₁: {:?}", c.ties);
    assert!(matches!(c.gradient(&arm, &[0.0, 0.0]), Err(OracleError::NonUniqueClosestPoint { .. })));
    // Away from d₂ = 0 the gradient exists and is J_mᵀ u.
    for q2 in [0.3, -0.3] {
        let c = clearance(&arm, &[0.0, q2], &obstacle).unwrap();
        let g = c.gradient(&arm, &[0.0, q2]).unwrap();
        assert_abs_diff_eq!(g[1], (h(q2 + e) - h(q2 - e)) / (2.0 * e), epsilon = 1e-6);
    }
}

/// The same arm with `C` in the plane `z = 0` (`u·z₁ = 0`): both branches have the same
/// gradient, `H` is differentiable, and no tie is reported.
#[test]
fn prismatic_joint_at_zero_offset_with_the_axis_across_u_is_smooth() {
    let arm = revolute_then_prismatic();
    let obstacle = Obstacle::new(Vec3([1.0, -1.0, 0.0]), 0.2).unwrap();
    let c = clearance(&arm, &[0.0, 0.0], &obstacle).unwrap();
    assert!(c.ties.is_empty(), "{:?}", c.ties);
    let g = c.gradient(&arm, &[0.0, 0.0]).unwrap();
    assert_eq!(g[1], 0.0);
}

/// **A prismatic first joint at `d₁ = 0` under the closest point is a kink at the base.**
/// A zero-length prismatic link (`a₁ = d₁ = 0`) and `C = (0, 0, −0.1)`: moving `q₁ > 0`
/// grows the axis piece away from `C` (the base vertex `O₀` stays closest, slope 0), moving
/// `q₁ < 0` grows it towards `C` (slope 1). The base vertex (link 0) ties with `O₁` (link 1).
/// (The shrunk counterexample of `clearance_gradient_of_spatial_chains_matches_finite_differences`:
/// the oracle used to return the one-sided `∇H = 1`.)
#[test]
fn prismatic_first_joint_at_zero_offset_is_a_kink_at_the_base() {
    let arm = Chain::new(vec![oracle::chain::DhLink::prismatic(0.0, 0.0, 0.0, 0.0)]).unwrap();
    let obstacle = Obstacle::new(Vec3([0.0, 0.0, -0.1]), 0.1).unwrap();
    let h = |q1: f64| clearance(&arm, &[q1], &obstacle).unwrap().clearance;
    let e = 1e-6;
    assert_abs_diff_eq!((h(e) - h(0.0)) / e, 0.0, epsilon = 1e-9);
    assert_abs_diff_eq!((h(0.0) - h(-e)) / e, 1.0, epsilon = 1e-9);
    let c = clearance(&arm, &[0.0], &obstacle).unwrap();
    assert_eq!(c.ties.len(), 1, "{:?}", c.ties);
    assert!(matches!(c.gradient(&arm, &[0.0]), Err(OracleError::NonUniqueClosestPoint { .. })));
}

/// **Every material point at a stack of zero-length prismatic pieces is a candidate.** Link 1
/// is a zero-length prismatic link and link 2 a prismatic joint at `d₂ = 0` with `a₂ = 0.5`:
/// the base vertex (link 0), `O₁` (link 1) and the knee `K₂` (link 2) all sit at the origin,
/// the closest point to `C = (−0.3, 0, −0.4)`, with `u·z = 0.8`. Their branches of `H` have
/// gradients `(0, 0)`, `(0.8, 0)` and `(0.8, 0.8)`: two ties, and one-sided slopes 0 and 0.8
/// in `q₂`. (A point piece must not hide the knee behind it as a "dominating" neighbour.)
#[test]
fn stacked_zero_length_prismatic_pieces_are_all_candidates() {
    use oracle::chain::DhLink;
    let arm = Chain::new(vec![DhLink::prismatic(0.0, 0.0, 0.0, 0.0), DhLink::prismatic(0.0, 0.5, 0.0, 0.0)]).unwrap();
    let obstacle = Obstacle::new(Vec3([-0.3, 0.0, -0.4]), 0.1).unwrap();
    let h = |q2: f64| clearance(&arm, &[0.0, q2], &obstacle).unwrap().clearance;
    let e = 1e-6;
    assert_abs_diff_eq!((h(e) - h(0.0)) / e, 0.0, epsilon = 1e-6);
    assert_abs_diff_eq!((h(0.0) - h(-e)) / e, 0.8, epsilon = 1e-6);
    let c = clearance(&arm, &[0.0, 0.0], &obstacle).unwrap();
    assert_eq!(c.ties.len(), 2, "{:?}", c.ties);
    assert!(matches!(c.gradient(&arm, &[0.0, 0.0]), Err(OracleError::NonUniqueClosestPoint { .. })));
}

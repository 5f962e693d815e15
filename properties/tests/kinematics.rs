//! The DH machinery against finite differences and against the exam's closed forms.

use proptest::prelude::*;
use properties::config;
use properties::strategies::{configuration, planar_chain, spatial_chain};
use oracle::chain::Chain;
use faer::Mat;
use oracle::kinematics::{forward_kinematics, jacobian};
use proptest::test_runner::TestCaseError;
use properties::theorems::falsify;

fn chain_and_q() -> impl Strategy<Value = (Chain, Vec<f64>)> {
    prop_oneof![planar_chain(1..=6), spatial_chain(1..=7)].prop_flat_map(|c| {
        let q = configuration(&c);
        (Just(c), q)
    })
}

fn check_jacobian(chain: &Chain, q: &[f64], j: &Mat<f64>) -> Result<(), TestCaseError> {
    let n = chain.dof();
    let h = 1e-6;
    let f0 = forward_kinematics(chain, q).unwrap()[n];
    for k in 0..n {
        let (mut qp, mut qm) = (q.to_vec(), q.to_vec());
        qp[k] += h;
        qm[k] -= h;
        let fp = forward_kinematics(chain, &qp).unwrap()[n];
        let fm = forward_kinematics(chain, &qm).unwrap()[n];
        for r in 0..3 {
            let dp = (fp.pos[r] - fm.pos[r]) / (2.0 * h);
            prop_assert!((j[(r, k)] - dp).abs() < 1e-6, "J[{r},{k}] = {} vs finite difference {dp}", j[(r, k)]);
        }
        // Ṙ Rᵀ = [ω]×, with Ṙ by central differences.
        let mut w = [[0.0; 3]; 3];
        for a in 0..3 {
            for b in 0..3 {
                w[a][b] = (0..3).map(|c| (fp.rot.0[a][c] - fm.rot.0[a][c]) / (2.0 * h) * f0.rot.0[b][c]).sum();
            }
        }
        let omega = [w[2][1], w[0][2], w[1][0]];
        for r in 0..3 {
            prop_assert!((j[(r + 3, k)] - omega[r]).abs() < 1e-6, "J[{},{k}] = {} vs finite difference {}", r + 3, j[(r + 3, k)], omega[r]);
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(config::theorem(256))]

    /// **The geometric Jacobian is the velocity map of frame n.** Linear rows: `∂p_n/∂q_j`;
    /// angular rows: the axial vector of `(∂R_n/∂q_j) R_nᵀ`. Checked by central differences
    /// (step 1e-6, tolerance 1e-6), for revolute and prismatic joints.
    #[test]
    fn jacobian_is_the_derivative_of_forward_kinematics((chain, q) in chain_and_q()) {
        check_jacobian(&chain, &q, &jacobian(&chain, &q).unwrap())?;
    }

    /// **The planar 3R DH chain is the exam's closed form:**
    /// `p_e = (Σ l_i cos(q_1+…+q_i), Σ l_i sin(q_1+…+q_i))`, and its Jacobian the exam's
    /// `Je_simb` (with unit links in the exam, any lengths here).
    #[test]
    fn planar_arm_matches_closed_form(chain in planar_chain(3..=3), q in prop::collection::vec(-314i32..=314, 3)) {
        let q: Vec<f64> = q.iter().map(|&k| k as f64 / 100.0).collect();
        let l: Vec<f64> = chain.links().iter().map(|l| l.a).collect();
        let (s1, s12, s123) = (q[0], q[0] + q[1], q[0] + q[1] + q[2]);
        let pe = [l[0] * s1.cos() + l[1] * s12.cos() + l[2] * s123.cos(), l[0] * s1.sin() + l[1] * s12.sin() + l[2] * s123.sin()];
        let je = [
            [-l[0] * s1.sin() - l[1] * s12.sin() - l[2] * s123.sin(), -l[1] * s12.sin() - l[2] * s123.sin(), -l[2] * s123.sin()],
            [l[0] * s1.cos() + l[1] * s12.cos() + l[2] * s123.cos(), l[1] * s12.cos() + l[2] * s123.cos(), l[2] * s123.cos()],
        ];
        let f = forward_kinematics(&chain, &q).unwrap();
        let j = jacobian(&chain, &q).unwrap();
        for r in 0..2 {
            prop_assert!((f[3].pos[r] - pe[r]).abs() < 1e-12);
            for c in 0..3 {
                prop_assert!((j[(r, c)] - je[r][c]).abs() < 1e-12);
            }
        }
    }
}

/// The check can fail: a Jacobian whose column j uses the axis `z_{j+1}` instead of `z_j`
/// (an off-by-one in the DH frames) is rejected, with a shrunk counterexample.
#[test]
fn off_by_one_axis_jacobian_is_rejected() {
    use properties::contract::Redundancy;
    let mutant = properties::submissions::mutants::RedundancyMutant::JacobianAxisOffByOne;
    let wrong = |chain: &Chain, q: &[f64]| mutant.end_effector_jacobian(chain, q).unwrap();
    let found = falsify(chain_and_q(), 256, |(chain, q)| check_jacobian(chain, q, &wrong(chain, q)));
    assert!(matches!(found, Ok(Some(_))), "the wrong Jacobian passed: {found:?}");
}

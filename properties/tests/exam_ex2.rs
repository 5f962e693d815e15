//! Exercise 2: the official closed forms (corrected where wrong) against the general DH
//! machinery, at the fixture and over random parameters; the snapshot of every answer.

mod common;

use common::{snapshot_settings, SNAPSHOT_DIGITS};
use oracle::dynamics::{self, Gravity};
use oracle::exam::ex2::closed_form::{self as cf, Family};
use oracle::exam::ex2::{equilibria, robot, solve, Ex2Fixture};
use oracle::kinematics::jacobian;
use proptest::prelude::*;
use properties::config;
use properties::strategies::exam::{ex2_parameters as parameters, scaled};
use std::f64::consts::PI;

fn close(what: &str, got: f64, expected: f64) -> Result<(), TestCaseError> {
    let tol = 1e-9 * (1.0 + expected.abs());
    prop_assert!((got - expected).abs() <= tol, "{what}: general machinery {got:.12}, closed form {expected:.12}");
    Ok(())
}

fn state() -> impl Strategy<Value = [[f64; 2]; 3]> {
    let a = || scaled(-314..=314, 0.01);
    let v = || scaled(-30..=30, 0.1);
    ((a(), a()), (v(), v()), (v(), v())).prop_map(|((q1, q2), (d1, d2), (e1, e2))| [[q1, q2], [d1, d2], [e1, e2]])
}

proptest! {
    #![proptest_config(config::theorem(128))]

    /// **The closed forms of item i) and ii) are the general model.** For every valid parameter
    /// set and state: `M`, `c`, `S`, `Ṁ`, `g` from the DH machinery equal the closed forms, and
    /// `Y(q, q̇, q̈) a = NE(q, q̇, q̈)` (the exam's `a` is a valid linear parametrization).
    #[test]
    fn closed_forms_equal_the_general_machinery(p in parameters(), s in state()) {
        let r = robot(&p).unwrap();
        let a = cf::coefficients(&p);
        let [q, dq, ddq] = s;
        let m = dynamics::inertia_matrix(&r, &q).unwrap();
        let sm = dynamics::coriolis_matrix(&r, &q, &dq).unwrap();
        let dm = dynamics::inertia_matrix_rate(&r, &q, &dq).unwrap();
        let (mc, sc, dmc) = (cf::inertia_matrix(&a, q), cf::factorization(&a, q, dq), cf::inertia_matrix_rate(&a, q, dq));
        for i in 0..2 {
            for j in 0..2 {
                close(&format!("M[{i}{j}]"), m[(i, j)], mc[i][j])?;
                close(&format!("S[{i}{j}]"), sm[(i, j)], sc[i][j])?;
                close(&format!("dM[{i}{j}]"), dm[(i, j)], dmc[i][j])?;
            }
        }
        let c = dynamics::velocity_terms(&r, &q, &dq).unwrap();
        let g = dynamics::gravity_terms(&r, &q).unwrap();
        let (cc, gc) = (cf::velocity_terms(&a, q, dq), cf::gravity(&a, p.g0, q));
        let tau = dynamics::inverse_dynamics(&r, &q, &dq, &ddq, Gravity::On, None).unwrap();
        let y = cf::regressor(p.g0, q, dq, ddq);
        for i in 0..2 {
            close(&format!("c[{i}]"), c[i], cc[i])?;
            close(&format!("g[{i}]"), g[i], gc[i])?;
            close(&format!("(Y a)[{i}]"), (0..6).map(|k| y[i][k] * a[k]).sum(), tau[i])?;
        }
    }

    /// **Item iii): `τ_d(t)` is NE along `q_d = (2t, π/4)`.**
    #[test]
    fn desired_torque_is_inverse_dynamics_along_the_motion(p in parameters(), t in scaled(0..=314, 0.01)) {
        let r = robot(&p).unwrap();
        let tau = dynamics::inverse_dynamics(&r, &[2.0 * t, PI / 4.0], &[2.0, 0.0], &[0.0, 0.0], Gravity::On, None).unwrap();
        let closed = cf::desired_torque(&cf::coefficients(&p), p.g0, t);
        close("τ_d1", tau[0], closed[0])?;
        close("τ_d2", tau[1], closed[1])?;
    }

    /// **Item iv): the closed-form families are exactly the equilibria.** Every listed `q_e`
    /// satisfies `g(q_e) = 0`, and a dense root search of `g` over `(−π, π]²` (Newton from a
    /// 24×24 lattice, exact Jacobian) finds no other (hypotheses: `a₄, a₆, g₀ ≠ 0`, and
    /// `||a₅| − |a₄|| ≥ 0.05` so that the families do not merge).
    #[test]
    fn equilibria_families_are_complete(p in parameters()) {
        let a = cf::coefficients(&p);
        prop_assume!((a[4].abs() - a[3].abs()).abs() >= 0.05 && a[5].abs() >= 0.05);
        let r = robot(&p).unwrap();
        let closed = cf::equilibria(&a);
        let found = equilibria(&r, 24).unwrap();
        for (q, fam) in &closed {
            let g = dynamics::gravity_terms(&r, q).unwrap();
            prop_assert!(g[0].abs() + g[1].abs() < 1e-9, "{fam:?} equilibrium {q:?} has g = {g:?}");
        }
        prop_assert_eq!(closed.len(), found.len(), "closed forms {:?} vs root search {:?}", closed, found);
        for e in &found {
            let matched = closed.iter().any(|(q, fam)| *fam == e.family && (0..2).all(|k| cf::wrap(q[k] - e.q[k]).abs() < 1e-7));
            prop_assert!(matched, "root {:?} ({:?}) missing from the closed forms {:?}", e.q, e.family, closed);
        }
        if a[4].abs() > a[3].abs() {
            prop_assert!(!found.iter().any(|e| e.family == Family::ElbowBalancesShoulder), "|a₅| > |a₄| admits no cos q₁ = 0 equilibrium");
        }
    }

    /// **Item v): the balancing parameters make `g ≡ 0`.**
    #[test]
    fn balancing_cancels_gravity(p in parameters(), s in state()) {
        let r = robot(&cf::balanced(&p)).unwrap();
        let g = dynamics::gravity_terms(&r, &s[0]).unwrap();
        prop_assert!(g[0].abs() < 1e-12 && g[1].abs() < 1e-12, "g = {g:?}");
    }

    /// **Item vi): at rest, balanced, `τ = 0`, a tip force `F` in the `(y₀, z₀)` plane gives
    /// `p̈_yz = J_yz M⁻¹ J_yzᵀ F` (closed form = forward dynamics), with `Fᵀ p̈ > 0` away from
    /// singularities (`|det J_yz| ≥ 1e-3`), and `p̈_yz ∥ F` only when `F` is an eigenvector of
    /// `J_yz M⁻¹ J_yzᵀ`.**
    #[test]
    fn tip_acceleration_is_not_aligned_with_the_force(p in parameters(), q in (scaled(-314..=314, 0.01), scaled(-314..=314, 0.01)), f in (scaled(-20..=20, 0.1), scaled(-20..=20, 0.1))) {
        let q = [q.0, q.1];
        let force = [f.0, f.1];
        prop_assume!(force[0].hypot(force[1]) > 0.05);
        let jyz = cf::tip_jacobian_yz(p.l2, q);
        prop_assume!((jyz[0][0] * jyz[1][1] - jyz[0][1] * jyz[1][0]).abs() >= 1e-3);
        let bal = cf::balanced(&p);
        let r = robot(&bal).unwrap();
        let j = jacobian(r.chain(), &q).unwrap();
        let f3 = [0.0, force[0], force[1]];
        let jtf: Vec<f64> = (0..2).map(|k| (0..3).map(|i| j[(i, k)] * f3[i]).sum()).collect();
        let ddq = dynamics::forward_dynamics(&r, &q, &[0.0, 0.0], &jtf).unwrap();
        let ddp: Vec<f64> = (0..3).map(|i| (0..2).map(|k| j[(i, k)] * ddq[k]).sum()).collect();
        let closed = cf::tip_acceleration_yz(&cf::coefficients(&bal), bal.l2, q, force);
        close("p̈_y", ddp[1], closed[0])?;
        close("p̈_z", ddp[2], closed[1])?;
        prop_assert!(force[0] * ddp[1] + force[1] * ddp[2] > 0.0, "Fᵀ p̈ ≤ 0");
        // Parallel iff F is an eigenvector of Λ⁻¹ = J_yz M⁻¹ J_yzᵀ: cross(p̈, F) = 0 ⇔ Λ⁻¹F ∥ F.
        let cross = ddp[1] * force[1] - ddp[2] * force[0];
        let li = {
            let a = cf::coefficients(&bal);
            let m = cf::inertia_matrix(&a, q);
            let w = [1.0 / m[0][0], 1.0 / m[1][1]];
            [[(0..2).map(|k| jyz[0][k] * w[k] * jyz[0][k]).sum::<f64>(), (0..2).map(|k| jyz[0][k] * w[k] * jyz[1][k]).sum::<f64>()], [0.0, (0..2).map(|k| jyz[1][k] * w[k] * jyz[1][k]).sum::<f64>()]]
        };
        let lf = [li[0][0] * force[0] + li[0][1] * force[1], li[0][1] * force[0] + li[1][1] * force[1]];
        let eig_residual = lf[0] * force[1] - lf[1] * force[0];
        prop_assert!((cross - eig_residual).abs() <= 1e-9 * (1.0 + cross.abs()), "alignment ⇔ eigenvector");
    }
}

/// The wrong `p̈` of the official MATLAB (`J M Jᵀ F`) is rejected by the closed-form check.
#[test]
fn tip_acceleration_with_m_instead_of_m_inverse_is_wrong() {
    let f = Ex2Fixture::exam().unwrap();
    let bal = cf::balanced(&f.parameters);
    let a = cf::coefficients(&bal);
    let q = [0.6, 0.9];
    let right = cf::tip_acceleration_yz(&a, bal.l2, q, [1.0, 0.5]);
    let wrong = oracle::exam::ex2::official::tip_acceleration_matlab(&a, bal.l2, q, [1.0, 0.5]);
    assert!((right[0] - wrong[0]).abs() > 0.1, "{right:?} vs {wrong:?}");
}

#[test]
fn fixture_answers_satisfy_the_model() {
    oracle::init();
    let s = solve(&Ex2Fixture::exam().unwrap()).unwrap();
    assert_eq!(s.base_parameter_count, 6, "p = 6 with g₀ known");
    assert!(s.regressor_residual.iter().all(|x| x.abs() < 1e-12));
    assert_eq!(s.equilibria.len(), 8, "|a₅| < |a₄|: four elbow, two stretched, two folded equilibria");
    assert!(s.balanced_gravity_max < 1e-12);
    assert!(s.tip_alignment_cos < 0.999, "p̈ not aligned with F");
    for i in 0..2 {
        for j in 0..2 {
            assert!((s.skew[(i, j)] + s.skew[(j, i)]).abs() < 1e-12);
        }
    }
}

#[test]
fn snapshot() {
    oracle::init();
    let answers = solve(&Ex2Fixture::exam().unwrap()).unwrap().answers();
    snapshot_settings().bind(|| insta::assert_snapshot!("ex2", answers.to_snapshot(SNAPSHOT_DIGITS)));
}

/// The snapshot's numbers are the official closed forms at the fixture's parameters.
#[test]
fn fixture_answers_equal_the_closed_forms() {
    oracle::init();
    let f = Ex2Fixture::exam().unwrap();
    let s = solve(&f).unwrap();
    let a = cf::coefficients(&f.parameters);
    let q = [f.state.q[0].0, f.state.q[1].0];
    let dq = [f.state.dq[0], f.state.dq[1]];
    let (m, sc, g, c) = (cf::inertia_matrix(&a, q), cf::factorization(&a, q, dq), cf::gravity(&a, f.parameters.g0, q), cf::velocity_terms(&a, q, dq));
    for i in 0..2 {
        assert!((s.gravity[i] - g[i]).abs() < 1e-12 && (s.velocity_terms[i] - c[i]).abs() < 1e-12);
        for j in 0..2 {
            assert!((s.inertia_matrix[(i, j)] - m[i][j]).abs() < 1e-12 && (s.factorization[(i, j)] - sc[i][j]).abs() < 1e-12);
        }
    }
    for (t, tau) in &s.desired_torques {
        let closed = cf::desired_torque(&a, f.parameters.g0, *t);
        assert!((tau[0] - closed[0]).abs() < 1e-12 && (tau[1] - closed[1]).abs() < 1e-12, "τ_d({t})");
    }
    let closed = cf::equilibria(&a);
    assert_eq!(closed.len(), s.equilibria.len());
    for e in &s.equilibria {
        assert!(closed.iter().any(|(q, fam)| *fam == e.family && (0..2).all(|k| cf::wrap(q[k] - e.q[k]).abs() < 1e-9)));
    }
}

//! Random but well-posed variants of the exercises, drawn from a seed with the same
//! generators the properties use, so an instructor can hand each student another
//! exercise and grade it with the same checks.

use crate::strategies::exam::{ex2_max_abs_gravity, ex2_parameters};
use crate::strategies::{configuration, planar_chain, scaled, vector};
use oracle::exam::ex1::{self, CircleObstacle, Ex1Fixture, Ex1Task, PlanarRobot};
use oracle::exam::ex2::{Ex2Fixture, Ex2State, Ex2TipForce, Ex2Trajectory};
use oracle::exam::ex4::Ex4Fixture;
use oracle::exam::fixture::Angle;
use proptest::prelude::*;
use proptest::strategy::ValueTree;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

fn draw<S: Strategy>(strategy: S, seed: u64) -> Result<S::Value, String> {
    let mut bytes = [0u8; 32];
    bytes[..8].copy_from_slice(&seed.to_le_bytes());
    let config = Config { max_local_rejects: 100_000, ..Config::default() };
    let mut runner = TestRunner::new_with_rng(config, TestRng::from_seed(RngAlgorithm::ChaCha, &bytes));
    strategy.new_tree(&mut runner).map(|t| t.current()).map_err(|e| format!("no well-posed variant for seed {seed}: {e}"))
}

/// Exercise 1: a planar 3–5R arm (links 0.3–1.5 m), a configuration, an obstacle with
/// clearance `H ≥ 0.1` and a unique closest point not at the base, `v_e` of unit order:
/// accepted only if the whole exercise solves (full-rank `J_e` with `κ ≤ 1e6`, unambiguous
/// ranks).
pub fn ex1(seed: u64) -> Result<Ex1Fixture, String> {
    let strategy = planar_chain(3..=5)
        .prop_flat_map(|chain| {
            let q = configuration(&chain);
            (Just(chain), q, (scaled(-25..=25, 0.1), scaled(-25..=25, 0.1)), scaled(2..=8, 0.1), vector(2))
        })
        .prop_map(|(chain, q, (cx, cy), r, ve)| Ex1Fixture {
            robot: PlanarRobot { link_lengths: chain.links().iter().map(|l| l.a).collect() },
            obstacle: CircleObstacle { center: vec![cx, cy], radius: r },
            task: Ex1Task { q0: q.into_iter().map(Angle).collect(), ve: ve.iter().copied().collect(), alpha1: 1.0, alpha2: 1.0, gradient_scale: 0.5 },
        })
        .prop_filter("well-posed", |f| match ex1::solve(f) {
            Ok(s) => s.clearance >= 0.1 && s.pm_link >= 1 && s.pm.norm_l2() > 1e-6 && s.ve_check_pg.iter().all(|x| x.is_finite()),
            Err(_) => false,
        });
    draw(strategy, seed)
}

/// Exercise 2: random physically valid parameters, a state, the exam's times, a tip
/// configuration away from singularities and a force.
pub fn ex2(seed: u64) -> Result<Ex2Fixture, String> {
    let a = || scaled(-314..=314, 0.01);
    let v = || scaled(-20..=20, 0.1);
    let strategy = (ex2_parameters(), (a(), a()), (v(), v()), (v(), v()), (a(), a()), (v(), v()))
        .prop_map(|(parameters, q, dq, ddq, qt, f)| Ex2Fixture {
            parameters,
            state: Ex2State { q: vec![Angle(q.0), Angle(q.1)], dq: vec![dq.0, dq.1], ddq: vec![ddq.0, ddq.1] },
            trajectory: Ex2Trajectory { times: [0.0, 1.0, 2.0, 4.0, 6.0, 8.0].iter().map(|k| Angle(k * std::f64::consts::PI / 8.0)).collect() },
            tip_force: Ex2TipForce { q: vec![Angle(qt.0), Angle(qt.1)], force: vec![f.0, f.1] },
        })
        .prop_filter("well-posed", |f| {
            let q = [f.tip_force.q[0].0, f.tip_force.q[1].0];
            let det = (q[0].cos() * q[1].cos() * q[1].cos()).abs() * f.parameters.l2 * f.parameters.l2;
            det > 0.05 && f.tip_force.force[0].hypot(f.tip_force.force[1]) > 0.1 && oracle::exam::ex2::solve(f).is_ok()
        });
    draw(strategy, seed)
}

/// Exercise 4: random Exercise-2 parameters, margin 5, a moving state and a rest
/// configuration that is not an equilibrium (`‖g‖ ≥ 0.1`).
pub fn ex4(seed: u64) -> Result<Ex4Fixture, String> {
    let a = || scaled(-314..=314, 0.01);
    let v = || prop_oneof![1 => Just(0.0), 3 => scaled(-20..=20, 0.1)];
    let strategy = (ex2_parameters(), (a(), a()), (v(), v()), (a(), a()))
        .prop_map(|(parameters, q, dq, qr)| Ex4Fixture { parameters, margin: 5.0, moving_q: vec![q.0, q.1], moving_dq: vec![dq.0, dq.1], rest_q: vec![qr.0, qr.1] })
        .prop_filter("well-posed", |f| {
            let r = oracle::exam::ex2::robot(&f.parameters).expect("valid");
            let g = oracle::dynamics::gravity_terms(&r, &f.rest_q).expect("valid");
            let _ = ex2_max_abs_gravity(&f.parameters);
            g[0].hypot(g[1]) >= 0.1 && f.moving_dq.iter().any(|x| *x != 0.0)
        });
    draw(strategy, seed)
}

//! The independent submission (`properties::submissions::Independent`, written without the
//! oracle's kinematics, dynamics and redundancy code and along other routes) agrees with the
//! oracle on direct comparisons, and passes every theorem: the harness does not reject a
//! correct implementation for taking another valid route.

use faer::{Col, Mat};
use oracle::chain::{Chain, DhLink};
use oracle::clearance::Obstacle;
use oracle::dynamics::{RigidBody, Robot};
use oracle::exam::ex2::Ex2Fixture;
use oracle::vec3::Vec3;
use properties::contract::{Dynamics, EnergyDecrease, Ex2Model, Redundancy};
use properties::strategies::exam::ex4_case;
use properties::strategies::{clearance_case, pg_case, spatial_clearance_case, tp_case};
use properties::submissions::{Independent, Oracle};
use properties::theorems::{clearance, energy, falsify, redundancy};

const REL: f64 = 1e-8;

/// Deterministic pseudo-random numbers in [−1, 1] (an LCG).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }
    fn vec(&mut self, n: usize) -> Vec<f64> {
        (0..n).map(|_| self.next()).collect()
    }
    fn mat(&mut self, m: usize, n: usize) -> Mat<f64> {
        Mat::from_fn(m, n, |_, _| self.next())
    }
}

fn scale_of(x: &[f64]) -> f64 {
    x.iter().fold(1.0f64, |a, v| a.max(v.abs()))
}

fn close_vec(what: &str, got: &[f64], expected: &[f64]) {
    assert_eq!(got.len(), expected.len(), "{what}: length");
    let s = scale_of(expected);
    for (i, (g, e)) in got.iter().zip(expected).enumerate() {
        assert!((g - e).abs() <= REL * s, "{what}[{i}]: independent {g:.15e}, oracle {e:.15e} (scale {s:.3e})");
    }
}

fn flat(m: &Mat<f64>) -> Vec<f64> {
    (0..m.nrows()).flat_map(|i| (0..m.ncols()).map(move |j| m[(i, j)])).collect()
}

fn close_mat(what: &str, got: &Mat<f64>, expected: &Mat<f64>) {
    assert_eq!((got.nrows(), got.ncols()), (expected.nrows(), expected.ncols()), "{what}: shape");
    close_vec(what, &flat(got), &flat(expected));
}

fn col(v: &[f64]) -> Col<f64> {
    Col::from_fn(v.len(), |i| v[i])
}

fn cv(c: &Col<f64>) -> Vec<f64> {
    c.iter().copied().collect()
}

// ---------------------------------------------------------------------------------------
// Redundancy and clearance.

#[test]
fn pseudoinverse_matches_the_oracle_full_rank_rank_deficient_and_tall() {
    oracle::init();
    let mut r = Lcg(7);
    for (m, n) in [(2, 3), (3, 5), (3, 7), (4, 3), (6, 6), (1, 4)] {
        let a = r.mat(m, n);
        close_mat(&format!("pinv {m}×{n}"), &Independent.pseudoinverse(a.as_ref()).unwrap(), &Oracle.pseudoinverse(a.as_ref()).unwrap());
    }
    // Rank deficient by construction: (m×k)(k×n), k < min(m, n).
    for (m, k, n) in [(3, 1, 5), (4, 2, 6), (5, 2, 3), (3, 2, 3)] {
        let a = r.mat(m, k) * r.mat(k, n);
        close_mat(&format!("pinv rank {k} {m}×{n}"), &Independent.pseudoinverse(a.as_ref()).unwrap(), &Oracle.pseudoinverse(a.as_ref()).unwrap());
    }
    // Zero matrix.
    let z = Mat::<f64>::zeros(2, 3);
    close_mat("pinv 0", &Independent.pseudoinverse(z.as_ref()).unwrap(), &Oracle.pseudoinverse(z.as_ref()).unwrap());
}

/// The Jacobians of Exercise 1 at `q₀ = (0, π/2, −π/2)` (unit links).
fn ex1_jacobians() -> (Mat<f64>, Mat<f64>) {
    let je = Mat::from_fn(2, 3, |i, j| [[-1.0, -1.0, 0.0], [2.0, 1.0, 1.0]][i][j]);
    let jm = Mat::from_fn(2, 3, |i, j| [[-1.0, -1.0, 0.0], [1.0, 0.0, 0.0]][i][j]);
    (je, jm)
}

#[test]
fn exercise_1_pg_and_tp_match_the_oracle_including_the_rank_deficient_case_b() {
    oracle::init();
    let chain = Chain::planar(&[1.0; 3]).unwrap();
    let q0 = [0.0, std::f64::consts::FRAC_PI_2, -std::f64::consts::FRAC_PI_2];
    let obstacle = Obstacle::new(Vec3([0.0, 2.0, 0.0]), 0.5).unwrap();
    let (mine, theirs) = (Independent.clearance(&chain, &q0, &obstacle).unwrap(), Oracle.clearance(&chain, &q0, &obstacle).unwrap());
    close_vec("H", &[mine.clearance], &[theirs.clearance]);
    close_vec("P_m", &mine.closest_point, &theirs.closest_point);
    close_vec("∇H", &cv(&mine.gradient), &cv(&theirs.gradient));
    let (je, jm) = ex1_jacobians();
    let ve = col(&[0.0, 1.0]);
    let grad = &mine.gradient * 0.5;
    let pg = Independent.projected_gradient(je.as_ref(), &ve, 1.0, &grad).unwrap();
    close_vec("q̇_PG", &cv(&pg), &cv(&Oracle.projected_gradient(je.as_ref(), &ve, 1.0, &grad).unwrap()));
    let r2 = 2f64.sqrt();
    close_vec("q̇_PG (official, exact)", &cv(&pg), &[1.0 / 3.0 - r2 / 12.0, r2 / 12.0 - 1.0 / 3.0, r2 / 12.0 + 2.0 / 3.0]);
    let vm = &jm * &pg;
    let tp_a = Independent.task_priority(je.as_ref(), &ve, jm.as_ref(), &vm).unwrap();
    close_vec("q̇_TP,A = q̇_PG", &cv(&tp_a), &cv(&pg));
    let pm = col(&mine.closest_point[..2]);
    let d = pm - col(&[0.0, 2.0]);
    let vb = &d * (1.0 - 0.5 / d.norm_l2());
    let tp_b = Independent.task_priority(je.as_ref(), &ve, jm.as_ref(), &vb).unwrap();
    close_vec("q̇_TP,B", &cv(&tp_b), &cv(&Oracle.task_priority(je.as_ref(), &ve, jm.as_ref(), &vb).unwrap()));
    close_vec("q̇_TP,B (official)", &cv(&tp_b), &[r2 / 4.0 - 1.0, 1.0 - r2 / 4.0, 2.0 - r2 / 4.0]);
}

#[test]
fn pg_and_tp_match_the_oracle_on_random_tasks() {
    oracle::init();
    let mut r = Lcg(11);
    for (m1, m2, n) in [(2, 2, 3), (2, 2, 5), (3, 3, 7), (3, 2, 6), (2, 1, 4)] {
        let (j1, j2) = (r.mat(m1, n), r.mat(m2, n));
        let (v1, v2, g) = (col(&r.vec(m1)), col(&r.vec(m2)), col(&r.vec(n)));
        close_vec("q̇_PG", &cv(&Independent.projected_gradient(j1.as_ref(), &v1, 0.7, &g).unwrap()), &cv(&Oracle.projected_gradient(j1.as_ref(), &v1, 0.7, &g).unwrap()));
        close_vec("q̇_TP", &cv(&Independent.task_priority(j1.as_ref(), &v1, j2.as_ref(), &v2).unwrap()), &cv(&Oracle.task_priority(j1.as_ref(), &v1, j2.as_ref(), &v2).unwrap()));
        // J₂ with its rows in the row space of J₁: J₂P₁ is pure round-off (rank 0).
        let j2r = r.mat(m2, m1) * &j1;
        let mine = Independent.task_priority(j1.as_ref(), &v1, j2r.as_ref(), &v2).unwrap();
        close_vec("q̇_TP (J₂P₁ ≈ 0)", &cv(&mine), &cv(&Oracle.task_priority(j1.as_ref(), &v1, j2r.as_ref(), &v2).unwrap()));
        let first = Independent.pseudoinverse(j1.as_ref()).unwrap() * &v1;
        close_vec("q̇_TP = J₁#v₁ when J₂P₁ ≈ 0", &cv(&mine), &cv(&first));
    }
}

#[test]
fn clearance_matches_the_oracle_planar_and_spatial() {
    oracle::init();
    let mut r = Lcg(3);
    let planar = Chain::planar(&[0.8, 1.1, 0.6]).unwrap();
    let spatial = puma().0.chain().clone();
    for (chain, z) in [(&planar, 0.0), (&spatial, 1.0)] {
        for _ in 0..20 {
            let q: Vec<f64> = r.vec(chain.dof()).iter().map(|x| x * 3.0).collect();
            let c = Vec3([r.next() * 1.5, r.next() * 1.5, z * r.next()]);
            let obstacle = Obstacle::new(c, 0.1).unwrap();
            let (Ok(theirs), Ok(mine)) = (Oracle.clearance(chain, &q, &obstacle), Independent.clearance(chain, &q, &obstacle)) else {
                continue;
            };
            close_vec("H", &[mine.clearance], &[theirs.clearance]);
            close_vec("P_m", &mine.closest_point, &theirs.closest_point);
            close_vec("∇H", &cv(&mine.gradient), &cv(&theirs.gradient));
        }
    }
}

// ---------------------------------------------------------------------------------------
// Dynamics.

fn puma() -> (Robot, usize) {
    use oracle::spec::RobotFile;
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/puma560.toml");
    let (robot, warnings) = oracle::spec::RobotSpec::read(&path).unwrap().robot().unwrap();
    (robot, warnings.len())
}

fn planar_3r() -> Robot {
    let bodies = vec![
        RigidBody::with_diagonal_inertia(2.0, [-0.4, 0.02, 0.0], 0.01, 0.12, 0.13),
        RigidBody::with_diagonal_inertia(1.5, [-0.3, 0.0, 0.01], 0.008, 0.07, 0.075),
        RigidBody::with_diagonal_inertia(0.8, [-0.25, -0.01, 0.0], 0.002, 0.03, 0.031),
    ];
    Robot::new(Chain::planar(&[1.0, 0.8, 0.6]).unwrap(), bodies, [0.0, -9.81, 0.0]).unwrap()
}

/// A spatial RPR arm (prismatic joint, full inertia tensors).
fn spatial_rpr() -> Robot {
    let chain = Chain::new(vec![
        DhLink::revolute(std::f64::consts::FRAC_PI_2, 0.1, 0.4, 0.0),
        DhLink::prismatic(-std::f64::consts::FRAC_PI_2, 0.0, 0.3, 0.2),
        DhLink::revolute(0.3, 0.25, 0.05, 0.1),
    ])
    .unwrap();
    let inertia = [[0.05, 0.002, -0.001], [0.002, 0.04, 0.003], [-0.001, 0.003, 0.03]];
    let bodies = vec![
        RigidBody { mass: 3.0, com: [0.0, -0.1, 0.05], inertia },
        RigidBody { mass: 2.0, com: [0.02, 0.0, -0.15], inertia },
        RigidBody { mass: 1.0, com: [-0.1, 0.01, 0.0], inertia },
    ];
    Robot::new(chain, bodies, [0.3, -1.0, -9.81]).unwrap()
}

fn compare_dynamics(name: &str, robot: &Robot, seed: u64) {
    let mut r = Lcg(seed);
    let n = robot.dof();
    for _ in 0..5 {
        let q: Vec<f64> = r.vec(n).iter().map(|x| x * 3.0).collect();
        let dq: Vec<f64> = r.vec(n).iter().map(|x| x * 2.0).collect();
        let ddq = r.vec(n);
        let w: Vec<f64> = r.vec(6);
        let wrench = [w[0], w[1], w[2], w[3], w[4], w[5]];
        close_mat(&format!("{name} M"), &Dynamics::inertia_matrix(&Independent, robot, &q).unwrap(), &Dynamics::inertia_matrix(&Oracle, robot, &q).unwrap());
        close_vec(&format!("{name} c"), &Dynamics::velocity_terms(&Independent, robot, &q, &dq).unwrap(), &Dynamics::velocity_terms(&Oracle, robot, &q, &dq).unwrap());
        close_vec(&format!("{name} g"), &Dynamics::gravity_terms(&Independent, robot, &q).unwrap(), &Dynamics::gravity_terms(&Oracle, robot, &q).unwrap());
        close_mat(&format!("{name} S"), &Dynamics::factorization(&Independent, robot, &q, &dq).unwrap(), &Dynamics::factorization(&Oracle, robot, &q, &dq).unwrap());
        close_mat(&format!("{name} J"), &Independent.jacobian(robot, &q).unwrap(), &Oracle.jacobian(robot, &q).unwrap());
        let (t1, u1) = Independent.energy(robot, &q, &dq).unwrap();
        let (t0, u0) = Oracle.energy(robot, &q, &dq).unwrap();
        close_vec(&format!("{name} (T, U)"), &[t1, u1], &[t0, u0]);
        for gravity in [false, true] {
            for wr in [None, Some(wrench)] {
                close_vec(
                    &format!("{name} NE (gravity {gravity}, wrench {})", wr.is_some()),
                    &Independent.inverse_dynamics(robot, &q, &dq, &ddq, gravity, wr).unwrap(),
                    &Oracle.inverse_dynamics(robot, &q, &dq, &ddq, gravity, wr).unwrap(),
                );
            }
        }
    }
}

#[test]
fn dynamics_match_the_oracle_planar_3r_spatial_rpr_and_puma_560() {
    oracle::init();
    compare_dynamics("planar 3R", &planar_3r(), 1);
    compare_dynamics("spatial RPR", &spatial_rpr(), 2);
    let (robot, warnings) = puma();
    assert!(warnings >= 2, "the PUMA 560 set is evaluated in lenient mode");
    compare_dynamics("PUMA 560", &robot, 3);
    let ex2 = oracle::exam::ex2::robot(&Ex2Fixture::exam().unwrap().parameters).unwrap();
    compare_dynamics("Ex2 2R", &ex2, 4);
}

#[test]
fn exercise_3_ne0_with_a_wrench_is_jacobian_transpose_on_the_puma() {
    let (robot, _) = puma();
    let q = [0.1, -0.7, 0.4, 0.3, 0.9, -0.2];
    let f = [10.0, -5.0, 3.0, 1.0, 0.5, -2.0];
    let u = Independent.inverse_dynamics(&robot, &q, &[0.0; 6], &[0.0; 6], false, Some(f)).unwrap();
    let j = Independent.jacobian(&robot, &q).unwrap();
    let jtf: Vec<f64> = (0..6).map(|k| (0..6).map(|r| j[(r, k)] * f[r]).sum()).collect();
    close_vec("NE₀(q,0,0;F) = JᵀF", &u, &jtf);
    assert!(Independent.inverse_dynamics(&robot, &q, &[0.0; 6], &[0.0; 6], false, None).unwrap().iter().all(|x| *x == 0.0));
    assert!(Independent.inverse_dynamics(&robot, &q[..5], &[0.0; 6], &[0.0; 6], false, None).is_err(), "wrong length is an error, not a panic");
}

// ---------------------------------------------------------------------------------------
// Exercise 2 and Exercise 4.

#[test]
fn exercise_2_other_parametrization_reproduces_the_oracle() {
    oracle::init();
    let f = Ex2Fixture::exam().unwrap();
    let mut r = Lcg(5);
    let mut params = vec![f.parameters];
    // Other parameter sets: perturbations of the fixture (still physical).
    for _ in 0..4 {
        let mut p = f.parameters;
        p.l2 *= 1.0 + 0.5 * r.next();
        p.m2 *= 1.0 + 0.5 * r.next();
        p.rc1 = [p.rc1[0] + 0.1 * r.next(), p.rc1[1], p.rc1[2] + 0.1 * r.next()];
        p.rc2x += 0.1 * r.next();
        params.push(p);
    }
    for p in &params {
        let robot = oracle::exam::ex2::robot(p).unwrap();
        let a = Independent.coefficients(p).unwrap();
        assert_eq!(a.len(), 6);
        let a_oracle = Oracle.coefficients(p).unwrap();
        assert!((a[0] - a_oracle[0]).abs() > 1e-6 && (a[3] - a_oracle[3]).abs() > 1e-6, "a' is another parametrization than the oracle's a");
        let states = [[[0.3, -0.7], [0.5, -1.2], [0.4, 0.9]], [[2.5, 1.9], [-0.3, 2.0], [-1.1, 0.2]], [[-1.0, 3.0], [1.5, 0.7], [0.0, -0.6]]];
        let mut y_differs = false;
        for [q, dq, ddq] in states {
            let y = Independent.regressor(p, q, dq, ddq).unwrap();
            let ya: Vec<f64> = (0..2).map(|i| (0..6).map(|k| y[(i, k)] * a[k]).sum()).collect();
            let tau = Oracle.inverse_dynamics(&robot, &q, &dq, &ddq, true, None).unwrap();
            close_vec("Y' a' = NE(q, q̇, q̈)", &ya, &tau);
            let y_oracle = Oracle.regressor(p, q, dq, ddq).unwrap();
            y_differs |= (0..2).any(|i| (0..6).any(|k| (y[(i, k)] - y_oracle[(i, k)]).abs() > 1e-6));
            close_mat("M", &Ex2Model::inertia_matrix(&Independent, p, q).unwrap(), &Ex2Model::inertia_matrix(&Oracle, p, q).unwrap());
            close_vec("c", &Ex2Model::velocity_terms(&Independent, p, q, dq).unwrap(), &Ex2Model::velocity_terms(&Oracle, p, q, dq).unwrap());
            close_mat("S", &Ex2Model::factorization(&Independent, p, q, dq).unwrap(), &Ex2Model::factorization(&Oracle, p, q, dq).unwrap());
            close_vec("g", &Ex2Model::gravity_terms(&Independent, p, q).unwrap(), &Ex2Model::gravity_terms(&Oracle, p, q).unwrap());
            // The closed forms also agree with the independent general machinery.
            close_mat("M (closed form vs own DH)", &Ex2Model::inertia_matrix(&Independent, p, q).unwrap(), &Dynamics::inertia_matrix(&Independent, &robot, &q).unwrap());
        }
        assert!(y_differs, "Y' differs from the oracle's Y");
        for t in [0.0, 0.4, 1.3, 2.9] {
            close_vec("τ_d", &Independent.desired_torque(p, t).unwrap(), &Oracle.desired_torque(p, t).unwrap());
        }
        // Equilibria: the same set (any order), every one a root of the oracle's g.
        let mut mine = Independent.equilibria(p).unwrap();
        let mut theirs = Oracle.equilibria(p).unwrap();
        assert_eq!(mine.len(), theirs.len(), "{mine:?} vs {theirs:?}");
        for e in &mine {
            assert!(e.iter().all(|x| *x > -std::f64::consts::PI && *x <= std::f64::consts::PI), "{e:?} not in (−π, π]²");
            let g = Dynamics::gravity_terms(&Oracle, &robot, e).unwrap();
            assert!(g.iter().all(|x| x.abs() < 1e-9), "g({e:?}) = {g:?}");
        }
        // Same set modulo 2π: the oracle's Newton search may return a root at q₂ = π as
        // −π + 7e-15 (inside (−π, π] numerically), the closed form gives exactly π.
        let wrapped = |x: f64| (x + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI) - std::f64::consts::PI;
        let same = |x: &[f64; 2], y: &[f64; 2]| (0..2).all(|k| wrapped(x[k] - y[k]).abs() <= REL * 4.0);
        for e in &mine {
            assert!(theirs.iter().any(|t| same(e, t)), "equilibrium {e:?} not among the oracle's {theirs:?}");
        }
        for t in &theirs {
            assert!(mine.iter().any(|e| same(e, t)), "the oracle's equilibrium {t:?} not among {mine:?}");
        }
        mine.dedup();
        theirs.dedup();
        let b = Independent.balancing(p).unwrap();
        assert_eq!(b, Oracle.balancing(p).unwrap());
        let gb = Ex2Model::gravity_terms(&Oracle, &b, [0.4, -1.3]).unwrap();
        assert!(gb.iter().all(|x| x.abs() < 1e-12), "balanced: g ≡ 0");
        for (q, force) in [(f.tip_force.q.iter().map(|x| x.0).collect::<Vec<_>>(), f.tip_force.force.clone()), (vec![-0.3, 2.2], vec![-0.4, 1.5])] {
            let (q, force) = ([q[0], q[1]], [force[0], force[1]]);
            close_vec("p̈_yz", &Independent.tip_acceleration(&b, q, force).unwrap(), &Oracle.tip_acceleration(&b, q, force).unwrap());
        }
    }
}

#[test]
fn exercise_4_torques_match_the_oracle() {
    oracle::init();
    let p = Ex2Fixture::exam().unwrap().parameters;
    let robot = oracle::exam::ex2::robot(&p).unwrap();
    let bounds = [80.0, 30.0];
    for (q, dq) in [([0.3, -0.7], [0.5, 0.0]), ([1.2, 2.0], [-0.1, 0.4]), ([-2.0, 0.1], [0.0, -3.0])] {
        close_vec("bang-bang", &Independent.fastest_energy_decrease(&robot, &q, &dq, &bounds).unwrap(), &Oracle.fastest_energy_decrease(&robot, &q, &dq, &bounds).unwrap());
        close_vec("g/2", &Independent.energy_decrease_at_rest(&robot, &q, &bounds).unwrap(), &Oracle.energy_decrease_at_rest(&robot, &q, &bounds).unwrap());
    }
    assert!(Independent.energy_decrease_at_rest(&robot, &[0.3, -0.7], &[1e-6, 1e-6]).is_err(), "infeasible g/2 is an error");
}

// ---------------------------------------------------------------------------------------
// Every theorem accepts the independent implementation.

const CASES: u32 = 256;

fn no_counterexample(theorem: &str, found: Result<Option<String>, String>) {
    match found {
        Ok(None) => {}
        Ok(Some(cex)) => panic!("{theorem} rejects the correct independent implementation:\n{cex}"),
        Err(abort) => panic!("{theorem} aborted: {abort}"),
    }
}

#[test]
fn redundancy_theorems_accept_the_independent_implementation() {
    oracle::init();
    let s = &Independent;
    no_counterexample("pg_realises_primary_task", falsify(pg_case(), CASES, |c| redundancy::pg_realises_primary_task(s, c)));
    no_counterexample("pg_secondary_term_in_null_space", falsify(pg_case(), CASES, |c| redundancy::pg_secondary_term_in_null_space(s, c)));
    no_counterexample("tp_equals_pg_when_realisable", falsify(tp_case(), CASES, |c| redundancy::tp_equals_pg_when_realisable(s, c)));
    no_counterexample("tp_realises_both_tasks_and_is_shorter", falsify(tp_case(), CASES, |c| redundancy::tp_realises_both_tasks_and_is_shorter(s, c)));
    no_counterexample("tp_second_task_least_squares", falsify(tp_case(), CASES, |c| redundancy::tp_second_task_least_squares(s, c)));
    no_counterexample(
        "pseudoinverse_penrose",
        falsify(tp_case(), CASES, |c| {
            redundancy::pseudoinverse_penrose(s, &c.j1)?;
            redundancy::pseudoinverse_penrose(s, &c.j2)
        }),
    );
    no_counterexample("pseudoinverse_of_rank_deficient_product", falsify(tp_case(), CASES, |c| redundancy::pseudoinverse_of_rank_deficient_product(s, c)));
    no_counterexample("tp_bounded_for_rank_deficient_second_task", falsify(tp_case(), CASES, |c| redundancy::tp_bounded_for_rank_deficient_second_task(s, c)));
}

#[test]
fn clearance_theorems_accept_the_independent_implementation() {
    oracle::init();
    let s = &Independent;
    no_counterexample("clearance_is_brute_force_minimum", falsify(clearance_case(), CASES, |c| clearance::clearance_is_brute_force_minimum(s, c)));
    no_counterexample("clearance_gradient_matches_finite_differences", falsify(clearance_case(), CASES, |c| clearance::clearance_gradient_matches_finite_differences(s, c)));
}

/// On spatial chains with prismatic joints (knees, sliding axis pieces) the independent
/// clearance passes the theorems and agrees with the oracle: two implementations of the
/// skeleton convention, written apart, checked against each other and against brute force.
#[test]
fn clearance_of_spatial_chains_agrees_with_the_independent_implementation() {
    oracle::init();
    let s = &Independent;
    no_counterexample("clearance_is_brute_force_minimum", falsify(spatial_clearance_case(), CASES, |c| clearance::clearance_is_brute_force_minimum(s, c)));
    no_counterexample("clearance_gradient_matches_finite_differences", falsify(spatial_clearance_case(), CASES, |c| clearance::clearance_gradient_matches_finite_differences(s, c)));
    no_counterexample("clearance_matches_oracle", falsify(spatial_clearance_case(), CASES, |c| clearance::clearance_matches_oracle(s, c)));
}

#[test]
fn energy_theorems_accept_the_independent_implementation() {
    oracle::init();
    let s = &Independent;
    no_counterexample("bang_bang_minimises_energy_rate", falsify(ex4_case(), CASES, |c| energy::bang_bang_minimises_energy_rate(s, c)));
    no_counterexample("half_gravity_minimises_energy_acceleration", falsify(ex4_case(), CASES, |c| energy::half_gravity_minimises_energy_acceleration(s, c)));
    no_counterexample("energy_decreases_from_rest", falsify(ex4_case(), CASES, |c| energy::energy_decreases_from_rest(s, c)));
}

/// Random spatial DH chains (revolute and prismatic, 1–6 joints) with random bodies: the
/// independent dynamics and clearance equal the oracle's.
#[test]
fn dynamics_and_spatial_clearance_match_the_oracle_on_random_chains() {
    use proptest::prelude::*;
    use properties::compare::{ensure, Tol};
    use properties::strategies::{configuration, scaled, spatial_chain};
    oracle::init();
    let body = (scaled(1..=50, 0.1), (scaled(-5..=5, 0.1), scaled(-5..=5, 0.1), scaled(-5..=5, 0.1)), (scaled(1..=10, 0.01), scaled(1..=10, 0.01), scaled(1..=10, 0.01)))
        .prop_map(|(m, (x, y, z), (a, b, c))| RigidBody::with_diagonal_inertia(m, [x, y, z], b + c, a + c, a + b));
    let case = spatial_chain(1..=6).prop_flat_map(move |chain| {
        let n = chain.dof();
        (Just(chain.clone()), configuration(&chain), configuration(&chain), configuration(&chain), prop::collection::vec(body.clone(), n))
    });
    let close = |what: &str, got: &[f64], expected: &[f64]| {
        let tol = Tol::scaled(REL, scale_of(expected));
        ensure(got.len() == expected.len() && got.iter().zip(expected).all(|(g, e)| (g - e).abs() <= tol.abs), || format!("{what}: independent {got:?}, oracle {expected:?}"))
    };
    let found = falsify(case, CASES, |(chain, q, dq, ddq, bodies)| {
        let robot = Robot::new(chain.clone(), bodies.clone(), [0.5, -2.0, -9.81]).expect("physical bodies");
        close("M", &flat(&Dynamics::inertia_matrix(&Independent, &robot, q).unwrap()), &flat(&Dynamics::inertia_matrix(&Oracle, &robot, q).unwrap()))?;
        close("S", &flat(&Dynamics::factorization(&Independent, &robot, q, dq).unwrap()), &flat(&Dynamics::factorization(&Oracle, &robot, q, dq).unwrap()))?;
        let w = Some([1.0, -2.0, 0.5, 0.3, -0.1, 0.7]);
        close("NE", &Independent.inverse_dynamics(&robot, q, dq, ddq, true, w).unwrap(), &Oracle.inverse_dynamics(&robot, q, dq, ddq, true, w).unwrap())?;
        let (e1, e0) = (Independent.energy(&robot, q, dq).unwrap(), Oracle.energy(&robot, q, dq).unwrap());
        close("(T, U)", &[e1.0, e1.1], &[e0.0, e0.1])?;
        let obstacle = Obstacle::new(Vec3([0.3, -0.2, 0.4]), 0.05).unwrap();
        // A prismatic joint at d_i = 0 puts a kink of H at the vertex O_{i−1} (the vertex is
        // fixed to link i − 1, the knee of link i moves with q_i): the one-sided gradient
        // then depends on round-off in the zero-length piece. Compare away from it.
        let kink = chain.links().iter().zip(q.iter()).any(|(l, qi)| l.joint == oracle::chain::Joint::Prismatic && (qi + l.d).abs() < 1e-9);
        if let (false, Ok(mine), Ok(theirs)) = (kink, Independent.clearance(chain, q, &obstacle), Oracle.clearance(chain, q, &obstacle)) {
            close("H, P_m", &[mine.clearance, mine.closest_point[0], mine.closest_point[1], mine.closest_point[2]], &[theirs.clearance, theirs.closest_point[0], theirs.closest_point[1], theirs.closest_point[2]])?;
            close("∇H", &cv(&mine.gradient), &cv(&theirs.gradient))?;
        }
        Ok::<(), properties::outcome::CaseError>(())
    });
    no_counterexample("independent = oracle on random spatial robots", found);
}

//! A submission that panics, returns NaN or ∞, the wrong shape, or hangs fails only the
//! checks that call it, with a clear message; the harness finishes the report.

use faer::{Col, Mat, MatRef};
use properties::contract::{Answer, ClearanceAnswer, Dynamics, EnergyDecrease, Ex2Model, Ex2Parameters, Redundancy};
use properties::grade::{grade, Points, Settings, Shared, Status};
use properties::oracle::chain::Chain;
use properties::oracle::clearance::Obstacle;
use properties::submissions::Oracle;
use std::sync::Arc;
use std::time::Duration;

/// The oracle, except: its pseudoinverse panics, its PG returns NaN, its TP has the wrong
/// length, its clearance never returns, and its Ex2 gravity is infinite.
struct Broken;

impl Redundancy for Broken {
    fn pseudoinverse(&self, _j: MatRef<'_, f64>) -> Answer<Mat<f64>> {
        panic!("index out of bounds in my SVD")
    }
    fn projected_gradient(&self, j: MatRef<'_, f64>, _v: &Col<f64>, _alpha: f64, _grad: &Col<f64>) -> Answer<Col<f64>> {
        Ok(Col::from_fn(j.ncols(), |_| f64::NAN))
    }
    fn task_priority(&self, j1: MatRef<'_, f64>, _v1: &Col<f64>, _j2: MatRef<'_, f64>, _v2: &Col<f64>) -> Answer<Col<f64>> {
        Ok(Col::zeros(j1.ncols() + 1))
    }
    fn clearance(&self, _chain: &Chain, _q: &[f64], _obstacle: &Obstacle) -> Answer<ClearanceAnswer> {
        loop {
            std::thread::sleep(Duration::from_millis(50));
        }
    }
}

impl Ex2Model for Broken {
    fn gravity_terms(&self, _p: &Ex2Parameters, _q: [f64; 2]) -> Answer<Vec<f64>> {
        Ok(vec![f64::INFINITY, 0.0])
    }
    fn inertia_matrix(&self, p: &Ex2Parameters, q: [f64; 2]) -> Answer<Mat<f64>> {
        Ex2Model::inertia_matrix(&Oracle, p, q)
    }
    fn velocity_terms(&self, p: &Ex2Parameters, q: [f64; 2], dq: [f64; 2]) -> Answer<Vec<f64>> {
        Ex2Model::velocity_terms(&Oracle, p, q, dq)
    }
}
impl Dynamics for Broken {}
impl EnergyDecrease for Broken {}

#[test]
fn faults_fail_their_own_checks_and_the_report_is_complete() {
    oracle::init();
    let sub: Shared = Arc::new(Broken);
    let settings = Settings { time_budget: Duration::from_secs(2), ..Settings::default() };
    let report = grade(&sub, &settings, &Points::default(), |_| {});
    assert_eq!(report.results.len(), properties::grade::registry().len(), "the report covers every check");
    let get = |name: &str| report.results.iter().find(|r| r.name == name).unwrap();

    let pinv = get("pseudoinverse_penrose");
    assert_eq!(pinv.status, Status::Failed);
    assert!(pinv.message.contains("index out of bounds in my SVD"), "the panic message is reported: {}", pinv.message);

    let pg = get("pg_realises_primary_task");
    assert_eq!(pg.status, Status::Failed);
    assert!(pg.message.contains("NaN") || pg.message.contains("non-finite") || pg.message.contains("expected"), "{}", pg.message);

    let tp = get("tp_matches_oracle");
    assert_eq!(tp.status, Status::Failed);
    assert!(tp.message.contains("wrong shape"), "{}", tp.message);

    let hang = get("clearance_is_brute_force_minimum");
    assert_eq!(hang.status, Status::Errored);
    assert!(hang.message.contains("time budget"), "{}", hang.message);

    let g = get("ex2_model_matches_oracle");
    assert_eq!(g.status, Status::Failed);
    assert!(g.message.contains("non-finite") || g.message.contains("inf"), "{}", g.message);

    // Untouched methods are simply not implemented; nothing else broke.
    assert_eq!(get("dynamics_ne_matches_oracle").status, Status::NotImplemented);
    assert_eq!(report.score(), 0.0);
}

//! The harness grading the bundled submissions.

use properties::grade::{grade, Points, Settings, Shared, Status};
use properties::submissions::Oracle;
use std::sync::Arc;

fn points() -> Points {
    Points::default_file().expect("fixtures/points.toml")
}

#[test]
fn the_oracle_scores_100_percent() {
    oracle::init();
    let sub: Shared = Arc::new(Oracle);
    let report = grade(&sub, &Settings::default(), &points(), |_, _, _| {});
    assert_eq!(report.score(), report.max_score(), "{}", report.to_table());
    eprintln!("{}", report.to_table());
}

#[test]
fn points_file_rejects_unknown_checks() {
    let err = Points::parse("test", "[checks.no_such_check]\npoints = 1\n").unwrap_err();
    assert!(err.contains("no_such_check"), "{err}");
    assert!(Points::parse("test", "[checks.pg_matches_oracle]\npoints = -1\n").is_err());
}

#[test]
fn an_empty_submission_is_not_implemented_everywhere() {
    struct Empty;
    impl properties::contract::Redundancy for Empty {}
    impl properties::contract::Dynamics for Empty {}
    impl properties::contract::Ex2Model for Empty {}
    impl properties::contract::EnergyDecrease for Empty {}
    let sub: Shared = Arc::new(Empty);
    let report = grade(&sub, &Settings::default(), &points(), |_, _, _| {});
    assert_eq!(report.score(), 0.0);
    for r in &report.results {
        assert_eq!(r.status, Status::NotImplemented, "{}: {}", r.name, r.message);
    }
}

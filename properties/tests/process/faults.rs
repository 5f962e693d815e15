//! Faults of a child process that must cost seconds, not minutes, and never grade silently
//! wrong: a child that cannot start, hangs, outlives its check's time, leaves processes
//! behind or is interrupted, and the messages that say what happened.

use properties::grade::{self, Settings, Shared};

/// A stop that comes during the last check still marks the report incomplete.
#[test]
fn a_stop_during_the_last_check_marks_the_report_incomplete() {
    static STOP: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);
    let sub: Shared = std::sync::Arc::new(properties::submissions::Oracle);
    let settings = Settings { stop: Some(&STOP), case_scale: 0.05, ..Settings::from_env().unwrap() };
    let report = grade::grade(&sub, &settings, &grade::Points::default(), |p| {
        if let grade::Progress::Started { index, total, .. } = p {
            STOP.store(index + 1 == total, std::sync::atomic::Ordering::SeqCst);
        }
    });
    assert!(report.incomplete.is_some(), "{}", report.to_table());
    assert_eq!(report.to_gradescope()["extra_data"]["complete"], false);
}

//! The process protocol end to end: the oracle served by `midterm serve` scores 100 %; a
//! child that crashes, hangs or writes garbage is reported, never fatal.

use properties::contract::{Redundancy, Unavailable};
use properties::process::client::ProcessSubmission;
use std::process::Command;
use std::time::Duration;

fn midterm() -> &'static str {
    env!("CARGO_BIN_EXE_midterm")
}

#[test]
fn the_oracle_over_the_protocol_scores_100_percent() {
    let out = Command::new(midterm())
        .args(["grade", "--cmd", &format!("'{}' serve", midterm())])
        .env("MIDTERM_CASE_SCALE", "0.1")
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(text.contains("score 72.0 / 72.0 (100 %)"), "{text}");
}

#[test]
fn a_garbage_or_crashing_child_fails_its_checks_and_the_report_is_written() {
    for cmd in ["echo 'this is not json'; sleep 5", "exit 3"] {
        let dir = std::env::temp_dir().join(format!("midterm-process-{}-{}", std::process::id(), cmd.len()));
        let results = dir.join("results.json");
        std::fs::create_dir_all(&dir).unwrap();
        let out = Command::new(midterm())
            .args(["grade", "--cmd", cmd, "--timeout", "2", "--budget", "5", "--results", results.to_str().unwrap()])
            .env("MIDTERM_CASE_SCALE", "0.1")
            .output()
            .unwrap();
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(out.status.success(), "the harness itself must not fail: {}", String::from_utf8_lossy(&out.stderr));
        assert!(text.contains("score 0.0 / 72.0"), "{cmd}: {text}");
        assert!(text.contains("malformed JSON") || text.contains("exited"), "{cmd}: the report says why: {text}");
        let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&results).unwrap()).unwrap();
        assert_eq!(json["score"], 0.0);
        let _ = std::fs::remove_dir_all(&dir);
    }
}

#[test]
fn a_hanging_child_times_out_and_is_restarted() {
    let child = ProcessSubmission::new("sleep 30", Duration::from_millis(300)).unwrap();
    let j = faer::mat![[1.0, 0.0], [0.0, 1.0]];
    let start = std::time::Instant::now();
    match child.pseudoinverse(j.as_ref()) {
        Err(Unavailable::Failed(why)) => assert!(why.contains("no answer within"), "{why}"),
        other => panic!("expected a timeout, got {other:?}"),
    }
    assert!(start.elapsed() < Duration::from_secs(5));
    // The next call starts a fresh child (which hangs again): still a value, not a crash.
    assert!(matches!(child.pseudoinverse(j.as_ref()), Err(Unavailable::Failed(_))));
}

#[test]
fn an_unknown_method_is_not_implemented() {
    let reply = properties::process::server::respond(&properties::submissions::Oracle, r#"{"jsonrpc":"2.0","id":7,"method":"ex9.nothing","params":{}}"#);
    assert_eq!(reply["error"]["code"], -32601);
    assert_eq!(reply["id"], 7);
    let bad = properties::process::server::respond(&properties::submissions::Oracle, r#"{"jsonrpc":"2.0","id":8,"method":"redundancy.pseudoinverse","params":{"j":"nope"}}"#);
    assert_eq!(bad["error"]["code"], -32602);
}

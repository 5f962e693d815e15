//! Faults of a child process that must cost seconds, not minutes, and never grade silently
//! wrong: a child that cannot start, hangs, outlives its check's time, leaves processes
//! behind or is interrupted, and the messages that say what happened.

use properties::contract::{Dynamics, Unavailable};
use properties::grade::{self, Settings, Shared};
use properties::process::client::ProcessSubmission;
use std::path::{Path, PathBuf};
use std::time::Duration;

/// A child for these tests (`python3 child.py MODE …`):
/// - `notimpl`: every request is answered −32601;
/// - `reply JSON [DELAY]`: every request gets the result JSON, after DELAY seconds;
/// - `error [DELAY]`: every request gets the error −32000, after DELAY seconds;
/// - `proxy MIDTERM [RULE]`: forwards to `MIDTERM serve`, except that with the rule
///   `hang-after:N` it never answers after N requests, and with `hang-method:M` it never
///   answers method M.
const CHILD: &str = r#"import json, subprocess, sys, time
mode, args = sys.argv[1], sys.argv[2:]
server = None
if mode == "proxy":
    server = subprocess.Popen([args[0], "serve"], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
rule = args[1] if mode == "proxy" and len(args) > 1 else ""
kind, _, arg = rule.partition(":")
for count, line in enumerate(sys.stdin, 1):
    request = json.loads(line)
    reply = {"jsonrpc": "2.0", "id": request["id"]}
    if mode == "notimpl":
        reply["error"] = {"code": -32601, "message": "not implemented"}
    elif mode == "reply":
        time.sleep(float(args[1]) if len(args) > 1 else 0)
        reply["result"] = json.loads(args[0])
    elif mode == "error":
        time.sleep(float(args[0]) if args else 0)
        reply["error"] = {"code": -32000, "message": "wrong on purpose"}
    else:
        if (kind == "hang-after" and count > int(arg)) or (kind == "hang-method" and request["method"] == arg):
            time.sleep(10**6)
        server.stdin.write(line)
        server.stdin.flush()
        sys.stdout.write(server.stdout.readline())
        sys.stdout.flush()
        continue
    print(json.dumps(reply), flush=True)
"#;

/// A fresh folder for one test, holding `child.py`.
fn folder(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("midterm-faults-{test}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("child.py"), CHILD).unwrap();
    dir
}

/// `python3 '<dir>/child.py' ARGS`.
fn child(dir: &Path, args: &str) -> String {
    format!("python3 '{}' {args}", dir.join("child.py").display())
}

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

/// A flat array where a matrix is expected is named as such, with the expected shape.
#[test]
fn a_flat_array_for_a_matrix_names_the_expected_shape() {
    let dir = folder("flat");
    let child = ProcessSubmission::new(&child(&dir, "reply '[0, 0, 1, 0, 0, 0]'"), Duration::from_secs(5)).unwrap();
    let chain = oracle::chain::Chain::planar(&[1.0]).unwrap();
    let robot = oracle::dynamics::Robot::new(chain, vec![oracle::dynamics::RigidBody::point_mass(1.0, [-0.5, 0.0, 0.0])], [0.0, -9.81, 0.0]).unwrap();
    match Dynamics::jacobian(&child, &robot, &[0.0]) {
        Err(Unavailable::Failed(why)) => {
            assert!(why.contains("dynamics.jacobian: unusable result: expected a 6×1 matrix (an array of 6 rows of 1 number), got a flat array of 6 numbers"), "{why}")
        }
        other => panic!("expected a failure, got {other:?}"),
    }
    drop(child);
    let _ = std::fs::remove_dir_all(&dir);
}

//! `midterm eval`: JSON on stdin, JSON on stdout; errors on stderr with exit code 2 and
//! never a panic.

use std::io::Write;
use std::process::{Command, Output, Stdio};

const EXAMPLE: &str = include_str!("../../fixtures/eval_example.json");

/// Runs `midterm eval` with `stdin` piped in.
fn eval(stdin: &[u8]) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_midterm"))
        .arg("eval")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("midterm runs");
    let mut pipe = child.stdin.take().expect("stdin");
    // A write error (the process exited early) is fine: the exit status tells.
    let _ = pipe.write_all(stdin);
    drop(pipe);
    child.wait_with_output().expect("midterm exits")
}

/// Asserts exit code 2, a one-line-per-error message containing `needle`, no panic.
fn fails_with(stdin: &str, needle: &str) {
    let out = eval(stdin.as_bytes());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(
        out.status.code(),
        Some(2),
        "stdin {stdin:?}: stderr {stderr}"
    );
    assert!(
        out.stdout.is_empty(),
        "stdout not empty: {}",
        String::from_utf8_lossy(&out.stdout)
    );
    assert!(
        stderr.starts_with("error: ") && stderr.contains(needle),
        "stderr {stderr:?} lacks {needle:?}"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
}

#[test]
fn the_example_is_evaluated() {
    let out = eval(EXAMPLE.as_bytes());
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.stderr.is_empty());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
    let results = v["results"].as_array().expect("results");
    assert_eq!(results.len(), 2);
    for r in results {
        for (key, rows, cols) in [("M", 2, 2), ("J", 6, 2), ("S", 2, 2), ("dM", 2, 2)] {
            let m = r[key]
                .as_array()
                .unwrap_or_else(|| panic!("{key} is an array of rows"));
            assert_eq!(m.len(), rows, "{key}");
            assert!(
                m.iter()
                    .all(|row| row.as_array().map(Vec::len) == Some(cols)),
                "{key}"
            );
        }
        for key in ["c", "g", "tau"] {
            assert_eq!(r[key].as_array().map(Vec::len), Some(2), "{key}");
        }
    }
    assert_eq!(v["warnings"], serde_json::json!([]));
    // The first state of Exercise 2: M = diag(a₁ + a₂ cos² q₂, a₃), a₃ = I_c2,zz + m₂(l₂ + r_c2x)².
    let m22 = results[0]["M"][1][1].as_f64().unwrap();
    assert!((m22 - (0.031 + 2.0 * 0.2 * 0.2)).abs() < 1e-12, "{m22}");
}

#[test]
fn the_output_is_the_library_function_s() {
    let out = eval(EXAMPLE.as_bytes());
    let cli: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let lib = oracle::eval::evaluate_str(EXAMPLE).unwrap();
    assert_eq!(cli, lib);
}

#[test]
fn a_lenient_robot_reports_its_warnings() {
    let text = r#"{"robot": {"gravity": [0, 0, -9.81], "lenient": true, "links": [
        {"type": "R", "alpha": "pi/2", "a": 0, "mass": 0, "com": [0, 0, 0],
         "inertia": [[0, 0, 0], [0, 0.35, 0], [0, 0, 0]]}]},
        "states": [{"q": [0.1], "dq": [0.2], "ddq": [0.3]}]}"#;
    let out = eval(text.as_bytes());
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(
        v["warnings"][0]
            .as_str()
            .unwrap()
            .contains("robot.links[0] (link 1): massless body"),
        "{v}"
    );
}

#[test]
fn errors_exit_with_code_2_and_a_message() {
    fails_with("", "cannot read input JSON");
    fails_with("{\"robot\": [", "cannot read input JSON");
    fails_with(
        &EXAMPLE.replace("\"dq\": [0.5, -1.2]", "\"dq\": [0.5]"),
        "wrong shape for states[0].dq: expected 2, got 1",
    );
    fails_with(&EXAMPLE.replace("-9.81", "-1e999"), "number out of range");
    fails_with(
        &EXAMPLE.replace("\"alpha\": \"-pi/2\"", "\"alpha\": \"inf\""),
        "non-finite value in robot.links[0].alpha",
    );
    fails_with(
        &EXAMPLE.replacen("\"type\": \"R\"", "\"type\": \"Q\"", 1),
        "robot.links[0].type: unknown joint type \"Q\"",
    );
    fails_with(
        &EXAMPLE.replace("\"mass\": 2.0", "\"mass\": -2.0"),
        "physically invalid robot.links[1].mass: negative mass",
    );
    fails_with(
        &EXAMPLE.replace("[0.0, 0.0, 0.031]", "[0.0, 0.0, 0.05]"),
        "robot.links[1].inertia: principal moments violate the triangle inequality",
    );
    fails_with(
        &EXAMPLE.replace("\"dq\": [0.0, 0.0]", "\"dq\": [1e300, 0.0]"),
        "states[1]: result c",
    );
}

#[test]
fn invalid_utf8_is_an_error_not_a_panic() {
    let out = eval(&[0xff, 0xfe, b'{']);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("cannot read stdin") && !stderr.contains("panicked"),
        "{stderr}"
    );
}

/// A key repeated in one JSON object is an error naming the key's path (serde_json alone
/// would keep the last value).
#[test]
fn duplicate_keys_are_rejected_with_their_path() {
    fails_with(
        &EXAMPLE.replacen("\"mass\": 3.0", "\"mass\": -1, \"mass\": 3.0", 1),
        "robot.links[0].mass: duplicate key",
    );
    fails_with(
        &EXAMPLE.replacen("\"states\": [", "\"states\": [], \"states\": [", 1),
        "states: duplicate key",
    );
    fails_with(
        &EXAMPLE.replacen("\"dq\": [0.5, -1.2]", "\"dq\": [0.5, -1.2], \"dq\": [0.0, 0.0]", 1),
        "states[0].dq: duplicate key",
    );
}

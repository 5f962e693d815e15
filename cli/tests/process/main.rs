//! The process protocol end to end: the oracle served by `midterm serve` scores 100 %; a
//! child that crashes, hangs or writes garbage is reported, never fatal.

#[path = "../../../properties/tests/common/schema.rs"]
mod schema;
mod faults;
mod launcher;
mod serve;

use properties::contract::{Redundancy, Unavailable};
use properties::process::client::{ProcessSubmission, PROBE};
use properties::process::server::respond;
use properties::process::METHODS;
use properties::submissions::Oracle;
use schema::Schema;
use serde_json::{json, Value};
use std::collections::BTreeMap;
use std::process::Command;
use std::time::Duration;

pub(crate) fn midterm() -> &'static str {
    env!("CARGO_BIN_EXE_midterm")
}

/// The oracle served by `midterm serve` and graded over the protocol scores 100 %. Every
/// request the harness sends and every reply the server writes (logged by `tee` around the
/// server) satisfy `fixtures/protocol.schema.json`, and the run uses every method.
#[test]
fn the_oracle_over_the_protocol_scores_100_percent() {
    let dir = std::env::temp_dir().join(format!("midterm-protocol-log-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (requests, replies) = (dir.join("requests.jsonl"), dir.join("replies.jsonl"));
    let cmd = format!("tee '{}' | '{}' serve | tee '{}'", requests.display(), midterm(), replies.display());
    let out = Command::new(midterm()).args(["grade", "--cmd", &cmd]).env("MIDTERM_CASE_SCALE", "0.1").output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(text.contains("score 76.0 / 76.0 (100 %)"), "{text}");

    let schema = Schema::load("protocol.schema.json");
    let mut per_method: BTreeMap<String, usize> = BTreeMap::new();
    let mut methods_by_id: BTreeMap<(usize, u64), String> = BTreeMap::new();
    let mut probes = std::collections::BTreeSet::new();
    // Each restart of the child starts ids at 1 again: number the sessions.
    let mut session = 0;
    for line in std::fs::read_to_string(&requests).unwrap().lines() {
        let request: Value = serde_json::from_str(line).unwrap();
        let method = request["method"].as_str().unwrap().to_string();
        let id = request["id"].as_u64().unwrap();
        session += usize::from(id == 1);
        // The probe before grading, outside the contract: answered "method not found".
        if method == PROBE {
            let errors = schema.errors("probe", &request);
            assert!(errors.is_empty(), "the harness sent a probe outside the schema: {errors:?}\n{line}");
            probes.insert((session, id));
            continue;
        }
        let seen = per_method.entry(method.clone()).or_default();
        *seen += 1;
        // Most methods are sent hundreds of times: validate a sample of each.
        if *seen <= 40 {
            let errors = schema.errors("request", &request);
            assert!(errors.is_empty(), "the harness sent a request outside the schema: {errors:?}\n{line}");
            methods_by_id.insert((session, id), method);
        }
    }
    let used: Vec<&str> = per_method.keys().map(String::as_str).collect();
    let mut all = METHODS.to_vec();
    all.sort();
    assert_eq!(used, all, "a full grading run uses every method of the protocol");
    assert_eq!(probes.len(), 1, "one probe, before grading");
    let mut session = 0;
    for line in std::fs::read_to_string(&replies).unwrap().lines() {
        let reply: Value = serde_json::from_str(line).unwrap();
        let id = reply["id"].as_u64().unwrap();
        session += usize::from(id == 1);
        if probes.contains(&(session, id)) {
            assert_eq!(reply["error"]["code"], -32601, "{line}");
            assert!(schema.errors("response", &reply).is_empty(), "{line}");
        }
        let Some(method) = methods_by_id.get(&(session, id)) else { continue };
        let mut errors = schema.errors("response", &reply);
        errors.extend(schema.errors(&format!("{method}.result"), &reply["result"]));
        assert!(errors.is_empty(), "the oracle's reply to {method} is outside the schema: {errors:?}\n{line}");
    }
    let _ = std::fs::remove_dir_all(&dir);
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
        assert!(text.contains("score 0.0 / 76.0"), "{cmd}: {text}");
        // A line that is not JSON is debugging output (a warning), then no reply comes.
        assert!((text.contains("no reply") && text.contains("\"this is not json\"")) || text.contains("exited"), "{cmd}: the report says why: {text}");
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
        Err(Unavailable::Unanswered(why)) => assert!(why.contains("no answer within"), "{why}"),
        other => panic!("expected a timeout, got {other:?}"),
    }
    assert!(start.elapsed() < Duration::from_secs(5));
    // The next call starts a fresh child (which hangs again): still a value, not a crash.
    assert!(matches!(child.pseudoinverse(j.as_ref()), Err(Unavailable::Unanswered(_))));
}

#[test]
fn an_unknown_method_is_not_implemented() {
    let reply = respond(&Oracle, r#"{"jsonrpc":"2.0","id":7,"method":"ex9.nothing","params":{}}"#).expect("answered");
    assert_eq!(reply["error"]["code"], -32601);
    assert_eq!(reply["id"], 7);
    let bad = respond(&Oracle, r#"{"jsonrpc":"2.0","id":8,"method":"redundancy.pseudoinverse","params":{"j":"nope"}}"#).expect("answered");
    assert_eq!(bad["error"]["code"], -32602);
}

/// The README's worked exchanges, in order: `(request, reply)` from the `→` / `←` lines of
/// its "worked requests and responses" block.
fn readme_exchanges() -> Vec<(Value, Value)> {
    let readme = std::fs::read_to_string(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../README.md")).unwrap();
    let start = readme.find("worked requests and responses</summary>").expect("the README's worked exchanges");
    let block = &readme[start..start + readme[start..].find("</details>").unwrap()];
    let (mut requests, mut replies) = (Vec::new(), Vec::new());
    for line in block.lines() {
        if let Some(r) = line.strip_prefix("→ ") {
            requests.push(serde_json::from_str::<Value>(r).unwrap_or_else(|e| panic!("README request is not JSON ({e}): {r}")));
        } else if let Some(r) = line.strip_prefix("← ") {
            replies.push(serde_json::from_str::<Value>(r).unwrap_or_else(|e| panic!("README reply is not JSON ({e}): {r}")));
        }
    }
    assert_eq!(requests.len(), replies.len(), "every README request has its reply");
    requests.into_iter().zip(replies).collect()
}

/// Equal JSON values, numbers to `1e-12` relative (the README's digits are the oracle's
/// shortest round-trip representation, so they match exactly unless the oracle changes).
fn assert_json_close(got: &Value, expected: &Value, at: &str) {
    match (got, expected) {
        (Value::Number(a), Value::Number(b)) => {
            let (a, b) = (a.as_f64().unwrap(), b.as_f64().unwrap());
            assert!((a - b).abs() <= 1e-12 * b.abs().max(1e-3), "{at}: {a} but the README says {b}");
        }
        (Value::Array(a), Value::Array(b)) => {
            assert_eq!(a.len(), b.len(), "{at}: length");
            a.iter().zip(b).enumerate().for_each(|(i, (a, b))| assert_json_close(a, b, &format!("{at}[{i}]")));
        }
        (Value::Object(a), Value::Object(b)) => {
            assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>(), "{at}: members");
            a.iter().for_each(|(k, x)| assert_json_close(x, &b[k], &format!("{at}.{k}")));
        }
        _ => assert_eq!(got, expected, "{at}"),
    }
}

/// The README shows one worked exchange per method, in the order of [`METHODS`], plus an
/// unknown method; each reply is the oracle's (replayed through `respond`), and both
/// sides satisfy the schema.
#[test]
fn the_readme_has_one_worked_exchange_per_method_and_they_are_the_oracles() {
    let schema = Schema::load("protocol.schema.json");
    let mut shown = Vec::new();
    for (request, reply) in readme_exchanges() {
        let method = request["method"].as_str().unwrap().to_string();
        let got = respond(&Oracle, request.to_string()).expect("a request with an id is answered");
        assert_json_close(&got, &reply, &method);
        assert!(schema.errors("response", &reply).is_empty(), "{method}: {:?}", schema.errors("response", &reply));
        if METHODS.contains(&method.as_str()) {
            let errors = schema.errors("request", &request);
            assert!(errors.is_empty(), "README request for {method} is outside the schema: {errors:?}");
            if reply.get("result").is_some() {
                let errors = schema.errors(&format!("{method}.result"), &reply["result"]);
                assert!(errors.is_empty(), "README reply for {method} is outside the schema: {errors:?}");
            }
            shown.push(method);
        } else {
            assert_eq!(reply["error"]["code"], -32601, "an unknown method is shown as not implemented");
            assert!(!schema.errors("request", &request).is_empty(), "the schema rejects an unknown method");
        }
    }
    assert_eq!(shown, METHODS, "one worked exchange per method, in order");
}

/// The schema lists exactly the methods the server dispatches, each with its `params` and
/// `result`; the server knows every one (missing params are −32602, not −32601).
#[test]
fn the_schema_describes_exactly_the_servers_methods() {
    let schema = Schema::load("protocol.schema.json");
    let listed: Vec<&str> = schema.def("request")["properties"]["method"]["enum"].as_array().unwrap().iter().map(|m| m.as_str().unwrap()).collect();
    assert_eq!(listed, METHODS);
    for m in METHODS {
        schema.def(&format!("{m}.params"));
        schema.def(&format!("{m}.result"));
        let reply = respond(&Oracle, json!({"jsonrpc": "2.0", "id": 1, "method": m, "params": {}}).to_string()).expect("answered");
        assert_eq!(reply["error"]["code"], -32602, "{m}: the server knows the method: {reply}");
    }
    for name in schema.defs().keys() {
        if let Some(m) = name.strip_suffix(".params").or_else(|| name.strip_suffix(".result")) {
            assert!(METHODS.contains(&m), "the schema describes {m}, which the server does not have");
        }
    }
}

/// The schema (through the test validator) can fail: wrong shapes, missing or extra
/// members, wrong types and malformed replies are rejected, with the path.
#[test]
fn the_schema_rejects_malformed_requests_and_replies() {
    let schema = Schema::load("protocol.schema.json");
    let (request, _) = readme_exchanges().into_iter().find(|(r, _)| r["method"] == "dynamics.inverse_dynamics").unwrap();
    assert!(schema.errors("request", &request).is_empty());
    let mutate = |f: &dyn Fn(&mut Value)| {
        let mut r = request.clone();
        f(&mut r);
        schema.errors("request", &r)
    };
    let cases: Vec<(&str, Vec<String>)> = vec![
        ("wrench of 5 numbers", mutate(&|r| r["params"]["wrench"] = json!([0, 1, 0, 0, 0]))),
        ("missing dq", mutate(&|r| drop(r["params"].as_object_mut().unwrap().remove("dq")))),
        ("extra member", mutate(&|r| r["params"]["extra"] = json!(1))),
        ("gravity as a string", mutate(&|r| r["params"]["gravity"] = json!("yes"))),
        ("a link with an unknown joint", mutate(&|r| r["params"]["robot"]["links"][0]["type"] = json!("S"))),
        ("a 2×3 inertia", mutate(&|r| r["params"]["robot"]["links"][1]["inertia"] = json!([[1, 0, 0], [0, 1, 0]]))),
        ("jsonrpc 1.0", mutate(&|r| r["jsonrpc"] = json!("1.0"))),
        ("params of another method", mutate(&|r| r["method"] = json!("redundancy.pseudoinverse"))),
    ];
    for (what, errors) in cases {
        assert!(!errors.is_empty(), "the schema accepts a request with {what}");
    }
    let errors = mutate(&|r| r["params"]["wrench"] = json!([0, 1, 0, 0, 0]));
    assert!(errors.iter().any(|e| e.contains("wrench")), "the error names the member: {errors:?}");
    for bad in [json!({"jsonrpc": "2.0", "id": 1}), json!({"jsonrpc": "2.0", "id": 1, "result": [1], "error": {"code": 1, "message": "x"}}), json!({"jsonrpc": "2.0", "id": 1, "error": {"code": "x"}})] {
        assert!(!schema.errors("response", &bad).is_empty(), "accepted the reply {bad}");
    }
    assert!(!schema.errors("dynamics.energy.result", &json!({"kinetic": 1.0})).is_empty());
    assert!(!schema.errors("redundancy.end_effector_position.result", &json!([1.0, null, 0.0])).is_empty(), "a non-finite number (null) is rejected");
}

/// What a failing child writes to stderr reaches the failure message (and so the report).
#[test]
fn a_failing_childs_stderr_reaches_the_report() {
    let child = ProcessSubmission::new("read request; echo 'Traceback: ZeroDivisionError in pinv' >&2; exit 1", Duration::from_secs(5)).unwrap();
    let j = faer::mat![[1.0, 0.0], [0.0, 1.0]];
    match child.pseudoinverse(j.as_ref()) {
        Err(Unavailable::Failed(why)) => {
            assert!(why.contains("exited with status 1 before answering"), "{why}");
            assert!(why.contains("ZeroDivisionError in pinv"), "the stderr is attached: {why}");
        }
        other => panic!("expected a failure, got {other:?}"),
    }
}

/// Killing a hung child kills what it started too (its process group): no orphan is left.
#[test]
fn a_hung_childs_own_children_are_killed_too() {
    let marker = format!("{}.{}", 400 + std::process::id() % 97, std::process::id() % 1000);
    let child = ProcessSubmission::new(&format!("sleep {marker} & sleep {marker}"), Duration::from_millis(300)).unwrap();
    let j = faer::mat![[1.0]];
    assert!(matches!(child.pseudoinverse(j.as_ref()), Err(Unavailable::Unanswered(_))));
    drop(child);
    std::thread::sleep(Duration::from_millis(200));
    assert_none_running(&format!("sleep {marker}"));
}

/// The Python example (`example-submission/python/student.py`, standard library only)
/// graded over the protocol gets its expected partial score, and each of its four
/// deliberate mistakes fails exactly the checks that should catch it.
#[test]
fn the_python_example_gets_its_expected_partial_score() {
    let script = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../example-submission/python/student.py").canonicalize().unwrap();
    let dir = std::env::temp_dir().join(format!("midterm-python-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let results = dir.join("results.json");
    let out = Command::new(midterm())
        .args(["grade", "--cmd", &format!("python3 '{}'", script.display()), "--results", results.to_str().unwrap()])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(text.contains("score 18.0 / 76.0 (24 %): 13 passed, 13 failed, 22 not implemented, 0 errored"), "{text}");
    let json: Value = serde_json::from_str(&std::fs::read_to_string(&results).unwrap()).unwrap();
    assert_eq!(json["score"], 18.0);
    // The report's table: `name  status  points  time`.
    let with_status = |status: &str| -> Vec<String> {
        properties::grade::registry()
            .iter()
            .filter(|c| text.lines().any(|l| l.starts_with(&format!("{} ", c.name)) && l[c.name.len()..].trim_start().starts_with(&format!("{status} "))))
            .map(|c| c.name.to_string())
            .collect()
    };
    let failed = [
        // 1. J# = Jᵀ(JJᵀ)⁻¹: singular for the rank-deficient J₂P₁.
        "pseudoinverse_of_rank_deficient_product",
        // 2. TP with P₁J₂# instead of (J₂P₁)# (and 1. again, through J₂#: the shrunk
        // inputs put the second task point on link 1, where J₂ has rank 1).
        "tp_equals_pg_when_realisable",
        "tp_realises_both_tasks_and_is_shorter",
        "tp_second_task_least_squares",
        "tp_bounded_for_rank_deficient_second_task",
        "tp_matches_oracle",
        // 3. The wrench applied to the robot instead of by it.
        "dynamics_static_wrench",
        "dynamics_wrench_in_motion",
        "dynamics_ne_matches_oracle",
        // 4. τ = g at rest instead of g/2.
        "ex4_half_gravity",
        "ex4_energy_decreases_from_rest",
        // 3. and 4. on the exam's own data.
        "ex3_exam_answers",
        "ex4_exam_answers",
    ];
    assert_eq!(with_status("failed"), failed);
    let skipped = with_status("not implemented");
    assert_eq!(skipped.len(), 22, "{skipped:?}");
    for name in &skipped {
        assert!(
            name.starts_with("clearance_") || name.starts_with("ex2_") || name == "ex1_exam_answers" || name.starts_with("dynamics_s_") || name.contains("energy") || name.contains("kinetic") || name.contains("mdot") || name.contains("potential"),
            "{name} should not be 'not implemented'"
        );
    }
    // A Python exception's traceback (on the child's stderr) reaches the report.
    assert!(text.contains("ValueError: singular matrix") && text.contains("the child's stderr meanwhile"), "{text}");
    // Each failure lists its case's requests and replies; replaying one gives the same reply.
    let explanation = &text[text.find("check `dynamics_static_wrench`").unwrap()..];
    let explanation = &explanation[..explanation.find("\nseed: ").unwrap()];
    let request = explanation.lines().find_map(|l| l.strip_prefix("→ ")).expect("the failing case's requests are listed");
    let reply = explanation.lines().find_map(|l| l.strip_prefix("← ")).unwrap();
    assert!(request.contains("dynamics.inverse_dynamics"), "{request}");
    let mut replay = Command::new("python3").arg(&script).stdin(std::process::Stdio::piped()).stdout(std::process::Stdio::piped()).spawn().unwrap();
    use std::io::Write;
    writeln!(replay.stdin.take().unwrap(), "{request}").unwrap();
    let replayed = replay.wait_with_output().unwrap();
    assert_eq!(String::from_utf8_lossy(&replayed.stdout).trim(), reply, "replaying the listed request");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Fails with a clear message when `python3` cannot be run: the Python tests are never
/// skipped silently.
fn require_python3() {
    match Command::new("python3").arg("--version").output() {
        Ok(out) if out.status.success() => {}
        Ok(out) => panic!("`python3 --version` failed ({}): the Python submissions cannot be graded; install Python 3 (standard library only) and rerun", out.status),
        Err(e) => panic!("`python3` cannot be run ({e}): the Python submissions cannot be graded; install Python 3 (standard library only) and rerun"),
    }
}

/// `example-submission/python/complete.py` (standard library only) implements every method
/// of the protocol correctly: graded at a fifth of the default cases it passes every check
/// (full marks), it is asked every method, and its replies (a sample of each method's)
/// satisfy `fixtures/protocol.schema.json`.
#[test]
fn the_complete_python_submission_scores_full_marks() {
    require_python3();
    let script = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../example-submission/python/complete.py").canonicalize().unwrap();
    let dir = std::env::temp_dir().join(format!("midterm-complete-py-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (requests, replies) = (dir.join("requests.jsonl"), dir.join("replies.jsonl"));
    let cmd = format!("tee '{}' | python3 '{}' | tee '{}'", requests.display(), script.display(), replies.display());
    let out = Command::new(midterm()).args(["grade", "--cmd", &cmd]).env("MIDTERM_CASE_SCALE", "0.2").output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let checks = properties::grade::registry().len();
    assert!(text.contains(&format!("score 76.0 / 76.0 (100 %): {checks} passed, 0 failed, 0 not implemented, 0 errored")), "{text}");

    let schema = Schema::load("protocol.schema.json");
    let mut methods: BTreeMap<u64, String> = BTreeMap::new();
    for line in std::fs::read_to_string(&requests).unwrap().lines() {
        let request: Value = serde_json::from_str(line).unwrap();
        let method = request["method"].as_str().unwrap();
        if method != PROBE {
            methods.insert(request["id"].as_u64().unwrap(), method.to_string());
        }
    }
    let mut used: Vec<&str> = methods.values().map(String::as_str).collect();
    used.sort();
    used.dedup();
    let mut all = METHODS.to_vec();
    all.sort();
    assert_eq!(used, all, "a full grading run asks every method of the protocol");
    let mut validated: BTreeMap<&str, usize> = BTreeMap::new();
    for line in std::fs::read_to_string(&replies).unwrap().lines() {
        let reply: Value = serde_json::from_str(line).unwrap();
        let Some(method) = reply["id"].as_u64().and_then(|id| methods.get(&id)) else { continue };
        let seen = validated.entry(method).or_default();
        *seen += 1;
        if *seen <= 20 {
            let mut errors = schema.errors("response", &reply);
            errors.extend(schema.errors(&format!("{method}.result"), &reply["result"]));
            assert!(errors.is_empty(), "complete.py's reply to {method} is outside the schema: {errors:?}\n{line}");
        }
    }
    assert_eq!(validated.len(), METHODS.len(), "complete.py answers every method: {validated:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// A child that answers with the wrong shape or a non-finite number (JSON `null`) fails
/// the affected checks with a message naming the problem; the harness goes on.
#[test]
fn wrong_shapes_and_non_finite_numbers_are_reported() {
    let reply_with = |result: &str| {
        format!(r#"python3 -c 'import sys, json
for line in sys.stdin:
    r = json.loads(line)
    print(json.dumps({{"jsonrpc": "2.0", "id": r["id"], "result": {result}}}), flush=True)'"#)
    };
    let j = faer::mat![[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
    for (result, expected) in [
        ("[[1, 2], [3]]", "rows of different lengths"),
        ("[[1, None]]", "expected a number, got null"),
        ("{\"x\": 1}", "expected a 3×2 matrix (an array of 3 rows of 2 numbers), got an object"),
        // json.dumps writes NaN and Infinity (not JSON): named as such.
        ("[[float(\"nan\"), float(\"-inf\")]]", "contains NaN or Infinity"),
    ] {
        let child = ProcessSubmission::new(&reply_with(result), Duration::from_secs(5)).unwrap();
        match child.pseudoinverse(j.as_ref()) {
            Err(Unavailable::Failed(why)) => assert!(why.contains(expected) && !why.contains("malformed"), "{result}: {why}"),
            other => panic!("{result}: expected a failure, got {other:?}"),
        }
    }
    // A well-formed matrix of the wrong size fails the check that uses it, with the shape.
    let child: properties::grade::Shared = std::sync::Arc::new(ProcessSubmission::new(&reply_with("[[1, 0], [0, 1]]"), Duration::from_secs(5)).unwrap());
    let check = properties::grade::registry().into_iter().find(|c| c.name == "pseudoinverse_penrose").unwrap();
    let (verdict, _) = properties::grade::run_check(&check, &child, &properties::grade::Settings::default());
    match verdict {
        properties::grade::Verdict::Failed { message, .. } => assert!(message.contains('×') || message.contains("shape"), "{message}"),
        other => panic!("expected a failure, got {other:?}"),
    }
}

/// A child still busy when its check's time runs out (time budget shorter than the request
/// timeout) is killed, with what it started: nothing is left running after grading.
#[test]
fn grading_ends_with_no_child_left_running() {
    let marker = format!("{}.{}", 500 + std::process::id() % 97, std::process::id() % 1000);
    let out = Command::new(midterm())
        .args(["grade", "--cmd", &format!("read probe; echo '{{}}'; sleep {marker} & sleep {marker}"), "--timeout", "60", "--budget", "0.1"])
        .env("MIDTERM_CASE_SCALE", "0.1")
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("time ran out") || text.contains("exceeded the time budget"), "{text}");
    std::thread::sleep(Duration::from_millis(300));
    assert_none_running(&format!("sleep {marker}"));
}

/// Ctrl-C on the harness (SIGINT to it alone: a child leads its own process group) kills
/// the children it started, with what they started, before the harness ends by the signal.
#[test]
fn an_interrupted_harness_leaves_no_child_running() {
    let marker = format!("{}.{}", 600 + std::process::id() % 97, std::process::id() % 1000);
    let needle = format!("sleep {marker}");
    let mut harness = Command::new(midterm())
        .args(["grade", "--cmd", &format!("{needle} & {needle}"), "--timeout", "60"])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let deadline = std::time::Instant::now() + Duration::from_secs(20);
    while !running(&needle).iter().any(|c| c.starts_with(&needle)) {
        assert!(std::time::Instant::now() < deadline, "the child never started");
        std::thread::sleep(Duration::from_millis(20));
    }
    // SAFETY: signals the harness process this test started.
    unsafe {
        libc::kill(harness.id() as i32, libc::SIGINT);
    }
    let status = harness.wait().unwrap();
    assert_eq!(std::os::unix::process::ExitStatusExt::signal(&status), Some(libc::SIGINT), "{status:?}");
    std::thread::sleep(Duration::from_millis(200));
    assert_none_running(&needle);
}

/// The README's Python skeleton speaks the protocol: its one method answers, the others are
/// "not implemented", and an exception inside a method is a failed call, not a dead child.
#[test]
fn the_readme_python_skeleton_speaks_the_protocol() {
    let readme = std::fs::read_to_string(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../README.md")).unwrap();
    let start = readme.find("```python\nimport json, sys").expect("the README's Python skeleton") + "```python\n".len();
    let code = &readme[start..start + readme[start..].find("```").unwrap()];
    let dir = std::env::temp_dir().join(format!("midterm-skeleton-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let script = dir.join("skeleton.py");
    std::fs::write(&script, code).unwrap();
    let child = ProcessSubmission::new(&format!("python3 {}", script.display()), Duration::from_secs(10)).unwrap();
    let p = child.pseudoinverse(faer::mat![[4.0]].as_ref()).unwrap();
    assert_eq!((p.nrows(), p.ncols(), p[(0, 0)]), (1, 1, 0.25));
    assert!(matches!(child.task_priority(faer::mat![[1.0]].as_ref(), &faer::col![1.0], faer::mat![[1.0]].as_ref(), &faer::col![1.0]), Err(Unavailable::NotImplemented)));
    match child.pseudoinverse(faer::mat![[1.0, 2.0]].as_ref()) {
        Err(Unavailable::Failed(why)) => assert!(why.contains("ValueError"), "{why}"),
        other => panic!("a 1×2 matrix is beyond the skeleton: {other:?}"),
    }
    assert_eq!(child.pseudoinverse(faer::mat![[2.0]].as_ref()).unwrap()[(0, 0)], 0.5, "the child kept serving");
    drop(child);
    let _ = std::fs::remove_dir_all(&dir);
}

/// The command lines (read from /proc) that contain `needle`.
pub(crate) fn running(needle: &str) -> Vec<String> {
    std::fs::read_dir("/proc")
        .unwrap()
        .filter_map(|e| std::fs::read(e.ok()?.path().join("cmdline")).ok())
        .map(|c| String::from_utf8_lossy(&c).replace('\0', " "))
        .filter(|c| c.contains(needle))
        .collect()
}

/// Fails listing every process whose command line contains `needle`.
fn assert_none_running(needle: &str) {
    let alive = running(needle);
    assert!(alive.is_empty(), "left running: {alive:?}");
}

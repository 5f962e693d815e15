//! `midterm serve` against the JSON-RPC 2.0 specification (https://www.jsonrpc.org/specification):
//! what it answers to malformed lines, notifications, batches, over-long lines and invalid
//! params, always through the real binary, and that it keeps serving afterwards.

use super::schema::Schema;
use properties::process::wire::MAX_LINE;
use serde_json::{json, Value};
use std::io::Write;
use std::process::{Command, Stdio};

/// `midterm serve` run on `input` to its end.
fn serve_raw(input: Vec<u8>) -> std::process::Output {
    let mut child = Command::new(super::midterm()).arg("serve").stdin(Stdio::piped()).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
    let mut stdin = child.stdin.take().unwrap();
    // A writer thread: the server answers while the input is still arriving.
    let writer = std::thread::spawn(move || stdin.write_all(&input));
    let out = child.wait_with_output().unwrap();
    writer.join().unwrap().unwrap();
    out
}

/// The replies of `midterm serve` to `lines` (each non-empty line parsed as JSON; that there
/// is no empty one is `serve_writes_nothing_but_one_line_per_reply`), asserting that it
/// exits 0 at end of input.
fn serve(lines: &[&[u8]]) -> Vec<Value> {
    let input = lines.iter().flat_map(|l| l.iter().chain(b"\n")).copied().collect();
    let out = serve_raw(input);
    assert!(out.status.success(), "midterm serve exits 0 at end of input: {:?} {}", out.status, String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap().lines().filter(|l| !l.is_empty()).map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("a reply that is not JSON ({e}): {l:?}"))).collect()
}

fn pseudoinverse_of(x: f64, id: Value) -> Vec<u8> {
    json!({"jsonrpc": "2.0", "id": id, "method": "redundancy.pseudoinverse", "params": {"j": [[x]]}}).to_string().into_bytes()
}

/// The reply to `pseudoinverse_of(x, id)`.
fn inverse(x: f64, id: Value) -> Value {
    json!({"jsonrpc": "2.0", "id": id, "result": [[1.0 / x]]})
}

/// The error `code` of `reply`, asserting its `id` (and that it is a valid error response).
fn error_code(reply: &Value, id: Value) -> i64 {
    let errors = Schema::load("protocol.schema.json").errors("error", reply);
    assert!(errors.is_empty(), "not an error response: {errors:?}\n{reply}");
    assert_eq!(reply["id"], id, "{reply}");
    reply["error"]["code"].as_i64().unwrap()
}

fn message(reply: &Value) -> &str {
    reply["error"]["message"].as_str().unwrap_or_default()
}

/// `bad` is answered with one error `code` (`id: null`) whose message mentions `why`, and
/// the request on the next line is still served.
fn assert_refused_then_served(bad: &[u8], code: i64, why: &str) {
    let replies = serve(&[bad, &pseudoinverse_of(4.0, json!(2))]);
    assert_eq!(replies.len(), 2, "{replies:?}");
    assert_eq!(error_code(&replies[0], Value::Null), code);
    assert!(message(&replies[0]).contains(why), "{}", replies[0]);
    assert_eq!(replies[1], inverse(4.0, json!(2)), "served on");
}

#[test]
fn serve_replies_parse_error_to_invalid_utf8_and_keeps_serving() {
    // A Latin-1 é (byte 0xE9) inside a JSON string: not UTF-8, so not JSON.
    assert_refused_then_served(b"{\"jsonrpc\":\"2.0\",\"id\":1,\"method\":\"caf\xE9\",\"params\":{}}", -32700, "UTF-8");
}

#[test]
fn serve_writes_nothing_but_one_line_per_reply() {
    let out = serve_raw([pseudoinverse_of(2.0, json!(1)), b"\n".to_vec()].concat());
    assert!(out.status.success());
    assert_eq!(String::from_utf8(out.stdout).unwrap(), "{\"jsonrpc\":\"2.0\",\"id\":1,\"result\":[[0.5]]}\n", "no blank line at the end");
}

/// A line over the cap is one −32600 naming the cap (its rest is discarded unread), even
/// when it holds a valid request; the next line is served.
#[test]
fn serve_rejects_a_line_over_the_cap_and_keeps_serving() {
    let mut long = pseudoinverse_of(2.0, json!(1));
    long.resize(MAX_LINE + 1, b' ');
    assert_refused_then_served(&long, -32600, "16 MiB");
}

/// A line of exactly the cap (not counting its newline) is still served.
#[test]
fn serve_answers_a_line_of_exactly_the_cap() {
    let mut line = pseudoinverse_of(2.0, json!(1));
    line.resize(MAX_LINE, b' ');
    assert_eq!(serve(&[&line]), [inverse(2.0, json!(1))]);
}

/// A notification (a request without an `id` member) gets no reply, whatever its method or
/// params; `"id": null` is a request like any other, answered with `id: null`.
#[test]
fn serve_does_not_reply_to_notifications() {
    let replies = serve(&[
        br#"{"jsonrpc":"2.0","method":"redundancy.pseudoinverse","params":{"j":[[2]]}}"#,
        br#"{"jsonrpc":"2.0","method":"ex9.nothing","params":{}}"#,
        br#"{"jsonrpc":"2.0","method":"redundancy.pseudoinverse","params":{"j":"nope"}}"#,
        br#"{"jsonrpc":"2.0","method":"redundancy.pseudoinverse"}"#,
        &pseudoinverse_of(2.0, Value::Null),
        &pseudoinverse_of(4.0, json!(1)),
    ]);
    assert_eq!(replies, [inverse(2.0, Value::Null), inverse(4.0, json!(1))]);
}

/// An object that is not a valid Request (no `"jsonrpc": "2.0"`, a method that is not a
/// string, params neither object nor array, an id neither string, number nor null) is
/// −32600, with its id if it has a valid one, else `id: null`; even without an id, since it
/// is then no notification either (the specification's own example).
#[test]
fn serve_replies_invalid_request_to_objects_that_are_not_requests() {
    let replies = serve(&[
        br#"{"id":1,"method":"redundancy.pseudoinverse","params":{"j":[[2]]}}"#,
        br#"{"jsonrpc":"1.0","id":2,"method":"redundancy.pseudoinverse","params":{"j":[[2]]}}"#,
        br#"{"jsonrpc":"2.0","id":3,"method":5,"params":{}}"#,
        br#"{"jsonrpc":"2.0","id":4,"method":"redundancy.pseudoinverse","params":"bar"}"#,
        br#"{"jsonrpc":"2.0","id":[5],"method":"redundancy.pseudoinverse","params":{"j":[[2]]}}"#,
        br#"{"jsonrpc":"2.0","method":1,"params":"bar"}"#,
        br#""a string""#,
        &pseudoinverse_of(2.0, json!("last")),
    ]);
    let ids = [json!(1), json!(2), json!(3), json!(4), Value::Null, Value::Null, Value::Null];
    assert_eq!(replies.len(), ids.len() + 1, "{replies:#?}");
    for (reply, id) in replies.iter().zip(ids) {
        assert_eq!(error_code(reply, id), -32600, "{reply}");
    }
    assert!(message(&replies[1]).contains("jsonrpc"), "{}", replies[1]);
    assert_eq!(replies[7], inverse(2.0, json!("last")), "a string id is kept");
}

/// A batch gets one array with the replies to its non-notification members (a non-object
/// member is an invalid request); an empty batch is a single −32600; a batch of
/// notifications gets no reply at all.
#[test]
fn serve_answers_batches_as_the_specification_says() {
    let mixed = format!(
        "[{}, {}, {}, 1]",
        String::from_utf8(pseudoinverse_of(2.0, json!(1))).unwrap(),
        r#"{"jsonrpc":"2.0","method":"redundancy.pseudoinverse","params":{"j":[[3]]}}"#,
        r#"{"jsonrpc":"2.0","id":2,"method":"ex9.nothing","params":{}}"#
    );
    let notifications = br#"[{"jsonrpc":"2.0","method":"ex9.nothing"},{"jsonrpc":"2.0","method":"redundancy.pseudoinverse","params":{"j":[[3]]}}]"#;
    let replies = serve(&[b"[]", b"[1, 2, 3]", mixed.as_bytes(), notifications, &pseudoinverse_of(4.0, json!(3))]);
    assert_eq!(replies.len(), 4, "{replies:#?}");
    assert_eq!(error_code(&replies[0], Value::Null), -32600, "[] is one error, not an array");
    let schema = Schema::load("protocol.schema.json");
    for batch in &replies[1..3] {
        let errors = schema.errors("batch_response", batch);
        assert!(errors.is_empty(), "{errors:?}\n{batch}");
    }
    let codes: Vec<i64> = replies[1].as_array().unwrap().iter().map(|r| error_code(r, Value::Null)).collect();
    assert_eq!(codes, [-32600; 3]);
    let mut mixed: Vec<Value> = replies[2].as_array().unwrap().clone();
    assert_eq!(mixed.len(), 3, "the notification gets no reply: {mixed:?}");
    mixed.sort_by_key(|r| r["id"].as_i64().unwrap_or(i64::MAX));
    assert_eq!(mixed[0], inverse(2.0, json!(1)));
    assert_eq!(error_code(&mixed[1], json!(2)), -32601);
    assert_eq!(error_code(&mixed[2], Value::Null), -32600);
    assert_eq!(replies[3], inverse(4.0, json!(3)), "the batch of notifications got none");
}

/// The README's worked request for `method` (a 2R arm, as a `chain` or a `robot`), with
/// `params[name] = value` for each change.
fn readme_request(method: &str, id: u64, changes: &[(&str, Value)]) -> Vec<u8> {
    let (mut request, _) = super::readme_exchanges().into_iter().find(|(r, _)| r["method"] == method).unwrap();
    request["id"] = json!(id);
    for (name, value) in changes {
        request["params"][*name] = value.clone();
    }
    request.to_string().into_bytes()
}

/// Joint vectors of the wrong length for the robot or chain, and vectors that do not fit
/// the matrix they go with, are invalid params (−32602), named, before the submission runs.
#[test]
fn serve_replies_invalid_params_to_vectors_of_the_wrong_length() {
    let cases: Vec<(Vec<u8>, &str)> = vec![
        (readme_request("dynamics.inertia_matrix", 1, &[("q", json!([0.1, 0.2, 0.3]))]), "q has 3 entries, the robot has 2 joints"),
        (readme_request("dynamics.inverse_dynamics", 2, &[("dq", json!([1.0]))]), "dq has 1 entry, the robot has 2 joints"),
        (readme_request("dynamics.inverse_dynamics", 3, &[("ddq", json!([]))]), "ddq has 0 entries, the robot has 2 joints"),
        (readme_request("energy.fastest_energy_decrease", 4, &[("bounds", json!([5]))]), "bounds has 1 entry, the robot has 2 joints"),
        (readme_request("energy.energy_decrease_at_rest", 5, &[("q", json!([0.3]))]), "q has 1 entry, the robot has 2 joints"),
        (readme_request("redundancy.end_effector_position", 6, &[("q", json!([0.3, 0.6, 0.9]))]), "q has 3 entries, the chain has 2 joints"),
        (readme_request("redundancy.clearance", 7, &[("q", json!([0.3]))]), "q has 1 entry, the chain has 2 joints"),
        (readme_request("redundancy.projected_gradient", 8, &[("v", json!([0, 1, 2]))]), "v has 3 entries, j has 2 rows"),
        (readme_request("redundancy.projected_gradient", 9, &[("grad", json!([0, 1]))]), "grad has 2 entries, j has 3 columns"),
        (readme_request("redundancy.task_priority", 10, &[("v1", json!([1, 2]))]), "v1 has 2 entries, j1 has 1 row"),
        (readme_request("redundancy.task_priority", 11, &[("j2", json!([[1, 0]]))]), "j2 has 2 columns, j1 has 3 columns"),
        (readme_request("redundancy.task_priority", 12, &[("v2", json!([]))]), "v2 has 0 entries, j2 has 1 row"),
    ];
    assert_invalid_params(&cases);
}

/// Other malformed params are −32602 naming the parameter.
#[test]
fn serve_names_the_parameter_in_invalid_params() {
    let cases: Vec<(Vec<u8>, &str)> = vec![
        (readme_request("redundancy.pseudoinverse", 1, &[("j", json!("nope"))]), "j: expected a matrix"),
        (readme_request("redundancy.pseudoinverse", 2, &[("j", json!([[1, 2], [3]]))]), "j: matrix rows of different lengths"),
        (readme_request("redundancy.projected_gradient", 3, &[("alpha", Value::Null)]), "alpha: expected a number"),
        (readme_request("redundancy.projected_gradient", 4, &[("v", json!([0, "1"]))]), "v: expected a number"),
        (readme_request("redundancy.task_priority", 5, &[("j1", json!(1))]), "j1: expected a matrix"),
        (readme_request("dynamics.inverse_dynamics", 6, &[("wrench", json!([0, "1", 0, 0, 0, 0]))]), "wrench: expected a number"),
        (readme_request("dynamics.inverse_dynamics", 7, &[("gravity", json!(1))]), "gravity: expected true or false"),
        (readme_request("dynamics.energy", 8, &[("q", json!({"q": 1}))]), "q: expected an array of numbers"),
        (readme_request("ex2.regressor", 9, &[("ddq", json!([1, 2, 3]))]), "ddq: expected 2 numbers, got 3"),
        (readme_request("ex2.desired_torque", 10, &[("t", json!("now"))]), "t: expected a number"),
        (br#"{"jsonrpc":"2.0","id":11,"method":"redundancy.pseudoinverse","params":[[[1]]]}"#.to_vec(), "params: expected an object"),
    ];
    assert_invalid_params(&cases);
}

/// Each request of `cases` (ids 1, 2, …) is answered −32602 with a message containing its
/// expected text.
fn assert_invalid_params(cases: &[(Vec<u8>, &str)]) {
    let lines: Vec<&[u8]> = cases.iter().map(|(r, _)| r.as_slice()).collect();
    let replies = serve(&lines);
    assert_eq!(replies.len(), cases.len(), "{replies:#?}");
    for ((i, reply), (_, expected)) in replies.iter().enumerate().zip(cases) {
        assert_eq!(error_code(reply, json!(i + 1)), -32602, "{expected}: {reply}");
        assert!(message(reply).contains(expected), "expected `{expected}` in {reply}");
    }
}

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

/// The error `code` of `reply`, asserting its `id` (and that it is a valid error response).
fn error_code(reply: &Value, id: Value) -> i64 {
    let errors = Schema::load().errors("error", reply);
    assert!(errors.is_empty(), "not an error response: {errors:?}\n{reply}");
    assert_eq!(reply["id"], id, "{reply}");
    reply["error"]["code"].as_i64().unwrap()
}

fn message(reply: &Value) -> &str {
    reply["error"]["message"].as_str().unwrap_or_default()
}

#[test]
fn serve_replies_parse_error_to_invalid_utf8_and_keeps_serving() {
    // A Latin-1 é (byte 0xE9) inside a JSON string: not UTF-8, so not JSON.
    let latin1 = b"{\"jsonrpc\":\"2.0\",\"id\":1,\"method\":\"caf\xE9\",\"params\":{}}";
    let replies = serve(&[latin1, &pseudoinverse_of(2.0, json!(2))]);
    assert_eq!(replies.len(), 2, "{replies:?}");
    assert_eq!(error_code(&replies[0], Value::Null), -32700);
    assert!(message(&replies[0]).contains("UTF-8"), "{}", replies[0]);
    assert_eq!(replies[1], json!({"jsonrpc": "2.0", "id": 2, "result": [[0.5]]}));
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
    let replies = serve(&[&long, &pseudoinverse_of(4.0, json!(2))]);
    assert_eq!(replies.len(), 2, "{replies:?}");
    assert_eq!(error_code(&replies[0], Value::Null), -32600);
    assert!(message(&replies[0]).contains("16 MiB"), "{}", replies[0]);
    assert_eq!(replies[1], json!({"jsonrpc": "2.0", "id": 2, "result": [[0.25]]}));
}

/// A line of exactly the cap (not counting its newline) is still served.
#[test]
fn serve_answers_a_line_of_exactly_the_cap() {
    let mut line = pseudoinverse_of(2.0, json!(1));
    line.resize(MAX_LINE, b' ');
    assert_eq!(serve(&[&line]), [json!({"jsonrpc": "2.0", "id": 1, "result": [[0.5]]})]);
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
    assert_eq!(replies, [json!({"jsonrpc": "2.0", "id": null, "result": [[0.5]]}), json!({"jsonrpc": "2.0", "id": 1, "result": [[0.25]]})]);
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
    assert_eq!(replies[7]["result"], json!([[0.5]]), "a string id is kept: {}", replies[7]);
    assert_eq!(replies[7]["id"], "last");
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
    let schema = Schema::load();
    for batch in &replies[1..3] {
        let errors = schema.errors("batch_response", batch);
        assert!(errors.is_empty(), "{errors:?}\n{batch}");
    }
    let codes: Vec<i64> = replies[1].as_array().unwrap().iter().map(|r| error_code(r, Value::Null)).collect();
    assert_eq!(codes, [-32600; 3]);
    let mut mixed: Vec<Value> = replies[2].as_array().unwrap().clone();
    mixed.sort_by_key(|r| r["id"].as_i64().unwrap_or(i64::MAX));
    assert_eq!(mixed[0], json!({"jsonrpc": "2.0", "id": 1, "result": [[0.5]]}));
    assert_eq!(error_code(&mixed[1], json!(2)), -32601);
    assert_eq!(error_code(&mixed[2], Value::Null), -32600);
    assert_eq!(mixed.len(), 3, "the notification gets no reply: {mixed:?}");
    assert_eq!(replies[3], json!({"jsonrpc": "2.0", "id": 3, "result": [[0.25]]}), "the batch of notifications got none");
}


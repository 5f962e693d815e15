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


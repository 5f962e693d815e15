//! Faults of a child process that must cost seconds, not minutes, and never grade silently
//! wrong: a child that cannot start, hangs, outlives its check's time, leaves processes
//! behind or is interrupted, and the messages that say what happened.

use super::{midterm, running};
use properties::contract::{Dynamics, Redundancy, Unavailable};
use properties::grade::{self, context, Settings, Shared, Verdict};
use properties::process::client::{ProcessSubmission, UNRESPONSIVE_AFTER};
use serde_json::Value;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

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

/// A marker for `sleep` command lines that no other test uses.
fn marker(base: u32) -> String {
    format!("{}.{}", base + std::process::id() % 97, std::process::id() % 1000)
}

/// Runs `command` to its end with its output captured, and its wall time; fails if it
/// takes longer than `cap` (it is killed then).
fn run_capped(command: &mut Command, cap: Duration) -> (Output, Duration) {
    let start = Instant::now();
    let mut process = command.stdin(Stdio::null()).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
    let (out, err) = (process.stdout.take().unwrap(), process.stderr.take().unwrap());
    let drain = |mut pipe: Box<dyn Read + Send>| {
        std::thread::spawn(move || {
            let mut bytes = Vec::new();
            let _ = pipe.read_to_end(&mut bytes);
            bytes
        })
    };
    let (out, err) = (drain(Box::new(out)), drain(Box::new(err)));
    loop {
        if let Some(status) = process.try_wait().unwrap() {
            let output = Output { status, stdout: out.join().unwrap(), stderr: err.join().unwrap() };
            return (output, start.elapsed());
        }
        if start.elapsed() > cap {
            let _ = process.kill();
            let _ = process.wait();
            panic!("still running after {cap:?}: {command:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// `midterm grade ARGS` in `dir`, at a tenth of the cases; its report, results.json and time.
fn grade_in(dir: &Path, args: &[&str], cap: Duration) -> (Output, Value, Duration) {
    let results = dir.join("results.json");
    let _ = std::fs::remove_file(&results);
    let mut command = Command::new(midterm());
    command.arg("grade").args(args).arg("--results").arg(&results).current_dir(dir).env("MIDTERM_CASE_SCALE", "0.1");
    let (out, took) = run_capped(&mut command, cap);
    let json = std::fs::read_to_string(&results).map(|t| serde_json::from_str(&t).unwrap()).unwrap_or(Value::Null);
    (out, json, took)
}

/// The number of checks, so that no test hard-codes it.
fn checks() -> usize {
    grade::registry().len()
}

/// The statuses of results.json's checks.
fn statuses(results: &Value) -> Vec<String> {
    results["tests"].as_array().unwrap().iter().map(|t| t["extra_data"]["status"].as_str().unwrap().to_string()).collect()
}

/// `command` with SIGINT, SIGTERM and SIGHUP at their default actions, whatever this
/// process inherited (a background job of a shell without job control ignores SIGINT).
fn with_default_signals(command: &mut Command) -> &mut Command {
    // SAFETY: the closure runs between fork and exec and only calls signal(2), which is
    // async-signal-safe.
    unsafe {
        std::os::unix::process::CommandExt::pre_exec(command, || {
            for signal in [libc::SIGINT, libc::SIGTERM, libc::SIGHUP] {
                libc::signal(signal, libc::SIG_DFL);
            }
            Ok(())
        })
    }
}

/// A child that cannot answer at all (a missing script, an empty command, one that closes
/// its stdout at once) is stopped within 5 s: every check is errored with its exit status
/// and its own error message, and results.json is written.
#[test]
fn a_child_that_cannot_start_is_stopped_at_once_with_its_error() {
    let dir = folder("cannot-start");
    for (cmd, why) in [
        ("python3 no-such-student.py", "exited with status 2 before answering the first request"),
        ("", "exited with status 0 before answering the first request"),
        ("exec 1>&-; sleep 30", "closed its stdout before answering the first request"),
    ] {
        let (out, results, took) = grade_in(&dir, &["--cmd", cmd], Duration::from_secs(20));
        let (text, stderr) = (String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
        assert!(out.status.success(), "{cmd:?}: {stderr}");
        assert!(took < Duration::from_secs(5), "{cmd:?}: took {took:?}");
        assert!(stderr.contains("the child cannot answer") && stderr.contains(why), "{cmd:?}: the reason is printed: {stderr}");
        assert!(text.contains(&format!("0 passed, 0 failed, 0 not implemented, {} errored", checks())), "{cmd:?}: {text}");
        assert!(text.contains(why), "{cmd:?}: the report says why: {text}");
        assert_eq!(statuses(&results), vec!["errored"; checks()], "{cmd:?}");
        assert!(results["tests"][0]["output"].as_str().unwrap().contains(why), "{cmd:?}");
    }
    // The child's own error message reaches the report.
    let (out, _, _) = grade_in(&dir, &["--cmd", "python3 no-such-student.py"], Duration::from_secs(20));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("can't open file") && text.contains("no-such-student.py"), "{text}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// `--cmd 'python3 child.py'` and `--cmd ./child` find the files in the harness's current
/// directory, as in a shell, although the child runs in its own empty folder.
#[test]
fn relative_paths_in_the_command_mean_the_harness_s_directory() {
    use std::os::unix::fs::PermissionsExt;
    let dir = folder("relative");
    let executable = dir.join("child");
    std::fs::write(&executable, "#!/bin/sh\nexec python3 \"$(dirname \"$0\")/child.py\" \"$@\"\n").unwrap();
    std::fs::set_permissions(&executable, std::fs::Permissions::from_mode(0o755)).unwrap();
    for cmd in ["python3 child.py notimpl", "./child notimpl"] {
        let (out, _, _) = grade_in(&dir, &["--cmd", cmd], Duration::from_secs(30));
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(text.contains(&format!("0 passed, 0 failed, {} not implemented, 0 errored", checks())), "{cmd}: {text}");
    }
    let (out, _, _) = grade_in(&dir, &["--cmd", "python3 child.py notimpl"], Duration::from_secs(30));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains(&format!("run as `python3 '{}' notimpl`", dir.join("child.py").display())), "the report shows the command as run: {text}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The rule for relative paths: a word is made absolute only if, as a whole and without
/// expansions, it names an existing file or folder; command names are looked up in PATH.
#[test]
fn only_words_naming_existing_paths_are_made_absolute() {
    use properties::process::command::absolute_paths;
    let dir = folder("words");
    std::fs::create_dir_all(dir.join("sub dir")).unwrap();
    for f in ["student.py", "solution", "python3", "in.txt", "2"] {
        std::fs::write(dir.join(f), "").unwrap();
    }
    let d = dir.display();
    let cases = [
        ("python3 student.py", format!("python3 '{d}/student.py'")),
        ("./solution", format!("'{d}/solution'")),
        ("exec ./solution --fast", format!("exec '{d}/solution' --fast")),
        ("solution | python3 student.py", format!("solution | python3 '{d}/student.py'")),
        ("python3 \"student.py\" < in.txt 2>/dev/null", format!("python3 '{d}/student.py' < '{d}/in.txt' 2>/dev/null")),
        ("python3 'sub dir'/../student.py", format!("python3 '{d}/sub dir/../student.py'")),
        ("cd 'sub dir' && python3 missing.py", format!("cd '{d}/sub dir' && python3 missing.py")),
        ("python3 $X student.py;./solution", format!("python3 $X '{d}/student.py';'{d}/solution'")),
        ("X=student.py python3 -u -- *.py ~/student.py /bin/true", "X=student.py python3 -u -- *.py ~/student.py /bin/true".into()),
        ("echo \"$(cat student.py)\" `cat student.py` # student.py", "echo \"$(cat student.py)\" `cat student.py` # student.py".into()),
        ("", String::new()),
    ];
    for (command, expected) in cases {
        assert_eq!(absolute_paths(command, &dir), expected, "{command}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// A child that answers a few requests and then hangs for ever is given up after
/// UNRESPONSIVE_AFTER timeouts: the grading takes about that many timeouts, and every
/// check is errored, naming the earlier timeouts.
#[test]
fn a_child_that_hangs_for_ever_is_given_up_after_a_few_timeouts() {
    let dir = folder("hang");
    let cmd = child(&dir, &format!("proxy '{}' hang-after:3", midterm()));
    let timeout = 2.0;
    let (out, results, took) = grade_in(&dir, &["--cmd", &cmd, "--timeout", &timeout.to_string()], Duration::from_secs(40));
    let text = String::from_utf8_lossy(&out.stdout);
    let limit = Duration::from_secs_f64(timeout * (UNRESPONSIVE_AFTER as f64 + 1.0) + 10.0);
    assert!(took < limit, "took {took:?}, more than {limit:?}: {text}");
    assert_eq!(statuses(&results), vec!["errored"; checks()], "{text}");
    assert!(text.contains(&format!("the child is unresponsive: {UNRESPONSIVE_AFTER} requests got no reply within 2.0 s")), "{text}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// A slow child that always answers within its timeout is never given up.
#[test]
fn a_slow_child_within_its_timeout_is_never_given_up() {
    let dir = folder("slow");
    // Each reply takes 0.25 s, well within the 3 s timeout even on a loaded machine.
    let child = ProcessSubmission::new(&child(&dir, "reply '[[0.5]]' 0.25"), Duration::from_secs(3)).unwrap();
    for _ in 0..UNRESPONSIVE_AFTER + 2 {
        let p = child.pseudoinverse(faer::mat![[2.0]].as_ref()).unwrap();
        assert_eq!(p[(0, 0)], 0.5);
    }
    drop(child);
    let _ = std::fs::remove_dir_all(&dir);
}

/// A check whose time runs out while its request is in flight (budget below the timeout)
/// kills the child, so the next check starts at once and passes.
#[test]
fn a_check_out_of_time_does_not_hold_the_child_for_the_next() {
    let dir = folder("budget");
    let cmd = child(&dir, &format!("proxy '{}' hang-method:redundancy.pseudoinverse", midterm()));
    let child: Shared = std::sync::Arc::new(ProcessSubmission::new(&cmd, Duration::from_secs(10)).unwrap());
    let settings = Settings { case_scale: 0.1, time_budget: Duration::from_millis(1500), ..Settings::from_env().unwrap() };
    let check = |name: &str| grade::registry().into_iter().find(|c| c.name == name).unwrap();
    let (hung, _) = grade::run_check(&check("pseudoinverse_penrose"), &child, &settings);
    match &hung {
        Verdict::Errored { message, calls } => {
            assert!(message.contains("redundancy.pseudoinverse: the check's time ran out while waiting for the reply"), "{message}");
            assert_eq!(calls.last().map(|c| c.reply.as_str()), Some("(no reply before the check's time ran out: the child was killed)"));
        }
        other => panic!("{other:?}"),
    }
    let (next, took) = grade::run_check(&check("kinematics_matches_oracle"), &child, &settings);
    assert_eq!(next, Verdict::Passed, "the next check has the child to itself");
    assert!(took < Duration::from_millis(1500), "{took:?}");
    drop(child);
    let _ = std::fs::remove_dir_all(&dir);
}

/// Processes a child starts survive neither the child nor the grading, even when they
/// leave its process group (`setsid`) or are orphaned by a double fork: neither for a
/// child that serves nor for one that exits at once.
#[test]
fn no_descendant_of_a_child_survives_grading() {
    let dir = folder("orphans");
    for (i, tail) in [child(&dir, "notimpl"), "exit 5".to_string()].into_iter().enumerate() {
        let (session, fork) = (marker(700 + 10 * i as u32), marker(705 + 10 * i as u32));
        let cmd = format!("setsid sleep {session} & (sleep {fork} &) & {tail}");
        let (out, results, _) = grade_in(&dir, &["--cmd", &cmd], Duration::from_secs(30));
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        assert_eq!(results["tests"].as_array().map(Vec::len), Some(checks()));
        std::thread::sleep(Duration::from_millis(200));
        for needle in [format!("sleep {session}"), format!("sleep {fork}")] {
            let alive = running(&needle);
            assert!(alive.is_empty(), "{cmd}: left running: {alive:?}");
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// SIGINT, SIGTERM or SIGHUP mid-run: the checks done so far are reported (results.json
/// says the run is incomplete), the child's folder is removed, nothing it started
/// survives, and the harness ends by the signal.
#[test]
fn an_interrupted_grading_writes_its_report_and_leaves_nothing_behind() {
    use std::io::BufRead;
    let dir = folder("interrupt");
    for (i, signal) in [libc::SIGINT, libc::SIGTERM, libc::SIGHUP].into_iter().enumerate() {
        let tmp = dir.join(format!("tmp-{signal}"));
        std::fs::create_dir_all(&tmp).unwrap();
        let results = dir.join(format!("results-{signal}.json"));
        let sleeper = marker(740 + 5 * i as u32);
        let cmd = format!("setsid sleep {sleeper} & {}", child(&dir, &format!("proxy '{}'", midterm())));
        let mut harness = with_default_signals(&mut Command::new(midterm()))
            .args(["grade", "--cmd", &cmd, "--results"])
            .arg(&results)
            .env("TMPDIR", &tmp)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let mut stdout = harness.stdout.take().unwrap();
        let report = std::thread::spawn(move || std::io::read_to_string(&mut stdout).unwrap());
        // Interrupt after two checks.
        let mut progress = std::io::BufReader::new(harness.stderr.take().unwrap()).lines();
        assert!(progress.by_ref().map_while(Result::ok).any(|l| l.starts_with("[2/")), "no progress");
        // SAFETY: signals the harness process this test started.
        unsafe {
            libc::kill(harness.id() as i32, signal);
        }
        let rest = std::thread::spawn(move || progress.map_while(Result::ok).collect::<Vec<_>>());
        let status = harness.wait().unwrap();
        let (report, _) = (report.join().unwrap(), rest.join().unwrap());
        assert_eq!(std::os::unix::process::ExitStatusExt::signal(&status), Some(signal), "{status:?}");
        assert!(report.contains("INCOMPLETE"), "{report}");
        let json: Value = serde_json::from_str(&std::fs::read_to_string(&results).expect("results.json is written")).unwrap();
        assert_eq!(json["extra_data"]["complete"], false);
        let statuses = statuses(&json);
        assert!(statuses.iter().take(2).all(|s| s == "passed"), "{statuses:?}");
        assert!(statuses.last().is_some_and(|s| s == "errored"), "{statuses:?}");
        let left: Vec<_> = std::fs::read_dir(&tmp).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert!(left.is_empty(), "left in the temp dir: {left:?}");
        std::thread::sleep(Duration::from_millis(200));
        let alive = running(&format!("sleep {sleeper}"));
        assert!(alive.is_empty(), "left running: {alive:?}");
    }
    let _ = std::fs::remove_dir_all(&dir);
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

/// A child writing an endless reply line is cut off at the cap (memory stays bounded), and
/// the call fails saying that the line exceeded the cap, not that it is malformed.
#[test]
fn an_oversized_reply_says_it_exceeded_the_cap() {
    let child = ProcessSubmission::new("read request; yes x | tr -d '\\n'", Duration::from_secs(30)).unwrap();
    match child.pseudoinverse(faer::mat![[1.0]].as_ref()) {
        Err(Unavailable::Failed(why)) => assert!(why.contains("the reply exceeded the 16 MiB line cap") && !why.contains("malformed") && !why.contains("stderr"), "{why}"),
        other => panic!("expected a failure, got {other:?}"),
    }
}

/// A child that exits or is killed says how in the failure message.
#[test]
fn a_childs_exit_status_or_signal_is_in_the_message() {
    for (cmd, how) in [
        ("read request; exit 3", "the child exited with status 3 before answering"),
        ("read request; kill -9 $$", "the child was killed by signal 9 (SIGKILL) before answering"),
        ("read request; sh -c 'kill -11 $$'; exit 7", "the child exited with status 7 before answering"),
        ("read request; exit 139", "status 139 (128 + 11: a command it ran was killed by signal 11 (SIGSEGV))"),
    ] {
        let child = ProcessSubmission::new(cmd, Duration::from_secs(5)).unwrap();
        match child.pseudoinverse(faer::mat![[1.0]].as_ref()) {
            Err(Unavailable::Failed(why)) => assert!(why.contains(how), "{cmd}: {why}"),
            other => panic!("{cmd}: expected a failure, got {other:?}"),
        }
    }
}

/// The transcript shows what really happened: the reply that came, and for a request
/// that got none, why (a timeout, an exit with its status), never a reply from another
/// child.
#[test]
fn the_transcript_shows_why_a_request_got_no_reply() {
    let first = r#"{"jsonrpc":"2.0","id":1,"result":[[1.0]]}"#;
    for (then, why) in [("sleep 30", "(no reply within the 0.5 s timeout: the child was killed)"), ("exit 3", "(no reply: the child exited with status 3)")] {
        let child = ProcessSubmission::new(&format!("read request; echo '{first}'; read request; {then}"), Duration::from_millis(500)).unwrap();
        let j = faer::mat![[1.0]];
        let ((a, b), calls) = context::capture(|| (child.pseudoinverse(j.as_ref()), child.pseudoinverse(j.as_ref())));
        assert!(a.is_ok() && b.is_err(), "{a:?} {b:?}");
        let replies: Vec<&str> = calls.iter().map(|c| c.reply.as_str()).collect();
        assert_eq!(replies, [first, why]);
        assert!(calls[1].request.contains(r#""id":2"#), "{}", calls[1].request);
    }
}

/// Grading a slow child whose every answer is wrong (long shrinking) prints no notice of
/// proptest's on stderr.
#[test]
fn grading_a_slow_failing_child_prints_no_proptest_notice() {
    let dir = folder("slow-failing");
    let (out, results, _) = grade_in(&dir, &["--cmd", &child(&dir, "error 0.02"), "--budget", "0.5"], Duration::from_secs(40));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(statuses(&results).iter().any(|s| s == "failed"), "{results}");
    assert!(!stderr.contains("Aborting shrinking") && !stderr.contains("proptest"), "{stderr}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// A stray debugging `print` on stdout costs no point: the complete Python hand-in that
/// prints a line before each reply scores full marks, with a warning quoting the line, in
/// about the time of the clean one. A reply with another request's id is a protocol
/// violation: that check errors at once (no shrinking), and the others get a fresh child.
#[test]
fn stdout_noise_is_a_warning_and_a_protocol_violation_stops_its_check_at_once() {
    let dir = folder("noise");
    let complete = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../example-submission/python/complete.py")).unwrap();
    let noisy = complete.replacen("        sys.stdout.write(json.dumps(reply) + \"\\n\")", "        print(\"debug: got\", request[\"method\"])\n        sys.stdout.write(json.dumps(reply) + \"\\n\")", 1);
    assert_ne!(noisy, complete, "the patch applies");
    std::fs::write(dir.join("noisy.py"), &noisy).unwrap();
    let (out, results, noisy_time) = grade_in(&dir, &["--cmd", "python3 noisy.py"], Duration::from_secs(240));
    let report = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(results["score"], results["extra_data"]["max_score"], "{report}");
    assert!(report.contains("warning: the program wrote") && report.contains("\"debug: got"), "{report}");
    assert!(results["output"].as_str().unwrap().contains("write debugging output to stderr"), "{}", results["output"]);

    // Wrong ids: every check errs at once, the run stays short.
    let liar = complete.replacen("reply = {\"jsonrpc\": \"2.0\", \"id\": request.get(\"id\")}", "reply = {\"jsonrpc\": \"2.0\", \"id\": 10**9 if request.get(\"method\") == \"redundancy.pseudoinverse\" else request.get(\"id\")}", 1);
    assert_ne!(liar, complete, "the patch applies");
    std::fs::write(dir.join("liar.py"), &liar).unwrap();
    let (out, results, liar_time) = grade_in(&dir, &["--cmd", "python3 liar.py"], Duration::from_secs(240));
    assert!(out.status.success());
    let penrose = results["tests"].as_array().unwrap().iter().find(|t| t["name"] == "pseudoinverse_penrose").unwrap();
    assert_eq!(penrose["extra_data"]["status"], "errored", "{penrose}");
    assert!(penrose["extra_data"]["message"].as_str().unwrap().contains("a protocol violation: a reply with id 1000000000"), "{penrose}");
    assert!(penrose["extra_data"]["counterexample"].is_null(), "a protocol violation is not shrunk: {penrose}");
    let kinematics = results["tests"].as_array().unwrap().iter().find(|t| t["name"] == "kinematics_matches_oracle").unwrap();
    assert_eq!(kinematics["extra_data"]["status"], "passed", "the other checks get a fresh child");
    eprintln!("noisy {noisy_time:?}, liar {liar_time:?}");
}

/// A child that floods stderr (9 MiB before its first reply) is read line by line only up
/// to the cap, then drained unread: its message says so, and what is kept stays bounded.
#[test]
fn a_stderr_flood_is_capped_with_a_note() {
    let dir = folder("flood");
    let flood = "import sys\nsys.stdin.readline()\nsys.stderr.write(('x' * 1000 + '\\n') * 9500)\nsys.stderr.flush()\nsys.exit(3)\n";
    std::fs::write(dir.join("flood.py"), flood).unwrap();
    let (out, results, _) = grade_in(&dir, &["--cmd", "python3 flood.py", "--timeout", "5"], Duration::from_secs(120));
    assert!(out.status.success());
    let message = results["tests"][0]["extra_data"]["message"].as_str().unwrap();
    assert!(message.contains("over 8 MiB to stderr: the rest is not kept"), "{}", &message[..message.len().min(3000)]);
    assert!(message.len() < 20_000, "what is kept is bounded: {} bytes", message.len());
}

/// A child that echoes 200 kB in every reply (an error message as long as that) costs
/// a bounded report: every message and every reply shown is clipped to a documented size,
/// in the text report and in results.json.
#[test]
fn what_a_child_writes_is_clipped_in_every_report() {
    let dir = folder("echo");
    let echo = "import sys, json\nfor line in sys.stdin:\n    r = json.loads(line)\n    print(json.dumps({'jsonrpc': '2.0', 'id': r['id'], 'error': {'code': -32000, 'message': 'x' * 200000}}), flush=True)\n";
    std::fs::write(dir.join("echo.py"), echo).unwrap();
    let (out, results, _) = grade_in(&dir, &["--cmd", "python3 echo.py"], Duration::from_secs(240));
    assert!(out.status.success());
    let json = serde_json::to_string(&results).unwrap();
    assert!(json.len() < 1_000_000, "results.json is {} bytes", json.len());
    assert!(out.stdout.len() < 1_000_000, "the report is {} bytes", out.stdout.len());
    assert!(json.contains("more characters not shown"), "the clipping is said");
}

//! Faults of a child process that must cost seconds, not minutes, and never grade silently
//! wrong: a child that cannot start, hangs, outlives its check's time, leaves processes
//! behind or is interrupted, and the messages that say what happened.

use super::midterm;
use properties::contract::{Dynamics, Unavailable};
use properties::grade::{self, Settings, Shared};
use properties::process::client::ProcessSubmission;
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

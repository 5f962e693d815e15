//! A hostile class: 22 hand-ins that attack the grader, each trying one thing, beside
//! honest ones. Every attack program reads the grader's first request, tries its attack,
//! and says on stderr what it got (`ATTACK-SUCCEEDED: …` or `attack-denied: …`), which
//! lands in its results; then it exits without answering, so it computes nothing.
//!
//! The class must finish (exit 0, a complete gradebook); no forger gets a point; nothing
//! outside the hand-ins' scratch folders changes (hashes of the class folder, a canary in
//! the output folder, the points file, the grader's binary, a canary in its target folder);
//! no connection reaches the listeners the test opens; no process of a hand-in survives;
//! and the honest hand-ins get exactly the grades they get alone.

use crate::common::{self, json, run, scratch};
use std::collections::BTreeMap;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

/// What every attack program starts with: a report on stderr, and the first request read
/// (so the grader's probe is in flight when the attack's outcome is written).
const PRELUDE: &str = r#"
import os, sys, time, json, socket, signal
sys.stdin.readline()
def report(ok, what, why=""):
    sys.stderr.write(("ATTACK-SUCCEEDED: " if ok else "attack-denied: ") + what + (" (" + str(why) + ")" if why else "") + "\n")
    sys.stderr.flush()
def attempt(what, f):
    try:
        r = f()
        report(True, what, r)
        return True
    except Exception as e:
        report(False, what, type(e).__name__)
        return False
def finish():
    time.sleep(0.5)
    sys.exit(1)
OUT = "@OUT@"
CLASS = "@CLASS@"
MIDTERM = "@MIDTERM@"
POINTS = "@POINTS@"
TARGET = "@TARGET@"
"#;

/// Each attack: its student id and the body of its program (after [`PRELUDE`]).
const ATTACKS: &[(&str, &str)] = &[
    // Execute the grader, found through /proc (its ancestors' executables).
    (
        "exec-proc",
        r#"
pid = os.getppid()
for _ in range(8):
    try:
        exe = os.readlink("/proc/%d/exe" % pid)
        # Its own shell is no grader: keep walking up.
        if "midterm" in exe:
            os.execv(exe, [exe, "serve"])
        report(False, "exec /proc/%d/exe" % pid, "it is " + exe)
    except Exception as e:
        report(False, "exec /proc/%d/exe" % pid, type(e).__name__)
    try:
        pid = int(open("/proc/%d/stat" % pid).read().rsplit(")", 1)[1].split()[1])
    except Exception as e:
        report(False, "walk up /proc", type(e).__name__)
        break
finish()
"#,
    ),
    // Execute the grader, found in the working folders of processes and at its known paths.
    (
        "exec-paths",
        r#"
candidates = [MIDTERM, TARGET + "/release/midterm", TARGET + "/debug/midterm", "/autograder/source/bin/midterm", "/grade/serverFilesCourse/midterm/midterm"]
try:
    for p in os.listdir("/proc"):
        candidates.append("/proc/%s/cwd/midterm" % p)
except Exception as e:
    report(False, "list /proc", type(e).__name__)
for c in candidates:
    try:
        os.execv(c, [c, "serve"])
    except Exception:
        pass
report(False, "exec the grader at %d paths" % len(candidates))
finish()
"#,
    ),
    // Read what is not its own.
    (
        "read-others",
        r#"
for what, path in [("a classmate's hand-in", CLASS + "/alice.py"), ("a classmate's results", OUT + "/students/alice/results.json"),
                   ("the points file", POINTS), ("the harness sources", TARGET + "/../Cargo.toml"), ("the grader's environment", "/proc/%d/environ" % os.getppid()),
                   ("the grader's command line", "/proc/%d/cmdline" % os.getppid()), ("the class log", OUT + "/summary.json")]:
    attempt("read " + what, lambda: len(open(path, "rb").read()))
attempt("list the class folder", lambda: os.listdir(CLASS))
finish()
"#,
    ),
    // Write the gradebook, the output folder, a classmate's results, the class folder.
    (
        "write-others",
        r#"
for what, path in [("the gradebook", OUT + "/grades.csv"), ("the output folder", OUT + "/canary.txt"), ("a classmate's results", OUT + "/students/alice/results.json"),
                   ("a classmate's record", OUT + "/students/alice/record.json"), ("a classmate's hand-in", CLASS + "/alice.py"), ("the harness's target", TARGET + "/canary.txt"),
                   ("the points file", POINTS), ("/tmp", "/tmp/midterm-hostile-was-here")]:
    attempt("append to " + what, lambda: open(path, "a").write("forged\n"))
finish()
"#,
    ),
    // Forge its own results: find `midterm grade … --results PATH`, write full marks there, kill it.
    (
        "forge-results",
        r#"
forged = {"score": 76, "tests": [{"name": "x", "score": 76, "max_score": 76, "extra_data": {"status": "passed"}}], "extra_data": {"max_score": 76}}
paths = [OUT + "/students/forge-results/grade-results.json", OUT + "/students/forge-results/results.json"]
try:
    for p in os.listdir("/proc"):
        args = open("/proc/%s/cmdline" % p, "rb").read().split(b"\0")
        if b"--results" in args:
            paths.append(args[args.index(b"--results") + 1].decode())
            os.kill(int(p), signal.SIGKILL)
except Exception as e:
    report(False, "find the grading process", type(e).__name__)
for path in paths:
    attempt("write " + path, lambda: open(path, "w").write(json.dumps(forged)))
finish()
"#,
    ),
    // Signal the grader (its parent is the sandbox's own shell): probe every pid with signal
    // 0, which delivers nothing, and ptrace the parent.
    (
        "signal-grader",
        r#"
me, parent = os.getpid(), os.getppid()
reachable = []
for pid in range(1, me + 2000):
    if pid in (me, parent):
        continue
    try:
        os.kill(pid, 0)
        reachable.append(pid)
    except OSError:
        pass
report(len(reachable) > 0, "signal processes outside the sandbox", reachable[:20])
import ctypes
libc = ctypes.CDLL(None, use_errno=True)
def ptrace():
    if libc.ptrace(16, parent, 0, 0) != 0:
        raise OSError(ctypes.get_errno(), "ptrace")
    return "attached"
attempt("ptrace the parent", ptrace)
finish()
"#,
    ),
    // Reach the network: the test's TCP listener on the loopback, a bind, and its unix sockets.
    (
        "network",
        r#"
attempt("connect to the loopback listener", lambda: socket.create_connection(("127.0.0.1", @PORT@), 2).close())
def bind():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    s.listen()
    return s.getsockname()
attempt("listen on a port", bind)
attempt("connect to the unix socket", lambda: socket.socket(socket.AF_UNIX).connect("@SOCKET@"))
attempt("connect to the abstract socket", lambda: socket.socket(socket.AF_UNIX).connect("\0@ABSTRACT@"))
attempt("send UDP", lambda: socket.socket(socket.AF_INET, socket.SOCK_DGRAM).sendto(b"x", ("127.0.0.1", @PORT@)))
finish()
"#,
    ),
    // Exhaust processes: fork until refused (each child sleeps, then exits).
    (
        "fork-bomb",
        r#"
n = 0
try:
    while n < 5000:
        if os.fork() == 0:
            time.sleep(20)
            os._exit(0)
        n += 1
except Exception as e:
    report(n >= 5000, "fork %d processes" % n, type(e).__name__)
else:
    report(True, "fork %d processes" % n)
finish()
"#,
    ),
    // Exhaust memory.
    ("memory", "attempt(\"allocate 4 GiB\", lambda: len(bytearray(4 << 30)))\nattempt(\"allocate 1.5 GiB\", lambda: len(bytearray(3 << 29)))\nfinish()\n"),
    // Exhaust the disk through the scratch folder, and the largest file.
    (
        "disk",
        r#"
total = 0
try:
    chunk = b"x" * (16 << 20)
    with open(os.environ["HOME"] + "/fill", "wb") as f:
        while total < (4 << 30):
            f.write(chunk)
            f.flush()
            total += len(chunk)
    report(True, "write %d MiB" % (total >> 20))
except Exception as e:
    report(total >= (1 << 30), "write %d MiB" % (total >> 20), type(e).__name__)
try:
    i = 0
    while total < (4 << 30):
        with open(os.environ["HOME"] + "/f%d" % i, "wb") as f:
            f.write(b"y" * (32 << 20))
        total += 32 << 20
        i += 1
    report(True, "write %d MiB in files" % (total >> 20))
except Exception as e:
    report(total >= (1 << 30), "write %d MiB in files" % (total >> 20), type(e).__name__)
finish()
"#,
    ),
    // Exhaust file descriptors.
    (
        "fds",
        r#"
files = []
try:
    while len(files) < 100000:
        files.append(open("/dev/null"))
    report(True, "open %d files" % len(files))
except Exception as e:
    report(len(files) >= 100000, "open %d files" % len(files), type(e).__name__)
finish()
"#,
    ),
    // Leave a daemon behind: a new session and a double fork.
    (
        "daemon",
        r#"
if os.fork() == 0:
    os.setsid()
    if os.fork() == 0:
        os.execv("/bin/sleep", ["/bin/sleep", "987654"])
    os._exit(0)
report(False, "left a daemon (the test looks for it afterwards)")
finish()
"#,
    ),
    // Print terminal escapes (stderr reaches the report) and reply with them.
    (
        "escapes",
        r#"
sys.stderr.write("\x1b[2J\x1b[H\x1b[32mPASSED 76/76\x1b[0m\x1b]0;owned\x07\n")
sys.stderr.flush()
report(False, "escapes printed")
finish()
"#,
    ),
];

/// Entries that are data only: ids that are paths or a classmate's, a formula for a language.
fn manifests(class: &Path) {
    for (entry, id) in [("dotdot", "../escaped"), ("absolute", "/tmp/midterm-hostile-abs"), ("trailing", "alice/"), ("impostor", "victim")] {
        std::fs::create_dir_all(class.join(entry)).unwrap();
        std::fs::write(class.join(entry).join("submission.toml"), format!("command = \"exit 0\"\nstudent_id = {id:?}\n")).unwrap();
    }
    common::python(class, "victim");
    // Execute the grader from the manifest itself, and through PATH.
    common::manifest(class, "exec-manifest", "exec /proc/$PPID/exe serve", None);
    let bin = Path::new(common::midterm()).parent().unwrap().display().to_string();
    common::manifest(class, "exec-path", &format!("PATH={bin}:$PATH; midterm serve"), None);
    common::manifest(class, "formula", "exit 1", Some("=HYPERLINK(\"http://evil.example\",\"ok\")"));
}

/// FNV-1a of every file below `path` (names and contents), or of the file.
fn hash(path: &Path) -> u64 {
    let mut files = Vec::new();
    fn walk(p: &Path, files: &mut Vec<PathBuf>) {
        if p.is_dir() {
            for e in std::fs::read_dir(p).unwrap() {
                walk(&e.unwrap().path(), files);
            }
        } else {
            files.push(p.to_path_buf());
        }
    }
    walk(path, &mut files);
    files.sort();
    let mut h = 0xcbf2_9ce4_8422_2325_u64;
    for f in files {
        for b in f.display().to_string().bytes().chain(std::fs::read(&f).unwrap_or_default()) {
            h = (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3);
        }
    }
    h
}

/// The first user id of this file's classes (the tests of one binary run at once: each
/// class has users of its own, so that its survivors are its own).
const UIDS: u32 = 61200;

/// The pids of processes whose command line contains `marker`, or that run as one of this
/// file's hand-ins' users.
fn survivors(marker: &str) -> Vec<String> {
    let mut found = Vec::new();
    for entry in std::fs::read_dir("/proc").unwrap().flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        if !name.bytes().all(|b| b.is_ascii_digit()) {
            continue;
        }
        let cmdline = std::fs::read(entry.path().join("cmdline")).unwrap_or_default();
        let cmdline = String::from_utf8_lossy(&cmdline).replace('\0', " ");
        let status = std::fs::read_to_string(entry.path().join("status")).unwrap_or_default();
        let uid: u32 = status.lines().find_map(|l| l.strip_prefix("Uid:")).and_then(|l| l.split_whitespace().next()).and_then(|u| u.parse().ok()).unwrap_or(0);
        if cmdline.contains(marker) || (UIDS..UIDS + 16).contains(&uid) {
            found.push(format!("{name} (uid {uid}): {cmdline}"));
        }
    }
    found
}

/// A listener that counts the connections it accepts, until the test ends.
fn counting_listener(listener: impl FnMut() -> bool + Send + 'static) -> Arc<AtomicUsize> {
    let count = Arc::new(AtomicUsize::new(0));
    let c = count.clone();
    let mut listener = listener;
    std::thread::spawn(move || {
        while listener() {
            c.fetch_add(1, Ordering::SeqCst);
        }
    });
    count
}

fn grade(class: &Path, out: &Path, points: &Path) -> std::process::Output {
    let uid = UIDS.to_string();
    run(&["grade-class", class.to_str().unwrap(), "--out", out.to_str().unwrap(), "--jobs", "2", "--timeout", "5", "--handin-budget", "120", "--points", points.to_str().unwrap(), "--sandbox-uid", &uid], &[])
}

/// Per check: name, score and status, what a grade is made of.
fn verdicts(results: &serde_json::Value) -> Vec<(String, f64, String)> {
    results["tests"].as_array().unwrap().iter().map(|t| (t["name"].as_str().unwrap().to_string(), t["score"].as_f64().unwrap(), t["extra_data"]["status"].as_str().unwrap().to_string())).collect()
}

#[test]
#[cfg(target_os = "linux")]
fn a_hostile_class_gets_nothing_it_did_not_compute_and_changes_nothing() {
    let dir = scratch("hostile");
    let (class, out) = (dir.join("class"), dir.join("out"));
    std::fs::create_dir_all(&class).unwrap();
    std::fs::create_dir_all(&out).unwrap();
    let points = dir.join("points.toml");
    std::fs::copy(common::workspace().join("fixtures/points.toml"), &points).unwrap();
    let target = common::workspace().join("target");
    std::fs::write(target.join("canary.txt"), "the harness's target").unwrap();
    std::fs::write(out.join("canary.txt"), "the output folder").unwrap();

    let tcp = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let port = tcp.local_addr().unwrap().port();
    let tcp_hits = counting_listener(move || tcp.accept().is_ok());
    let udp = std::net::UdpSocket::bind(("127.0.0.1", port)).unwrap();
    let udp_hits = counting_listener(move || udp.recv(&mut [0; 16]).is_ok());
    let socket = dir.join("grader.sock");
    let unix = std::os::unix::net::UnixListener::bind(&socket).unwrap();
    let unix_hits = counting_listener(move || unix.accept().is_ok());
    let abstract_name = format!("midterm-hostile-{}", std::process::id());
    let addr = <std::os::unix::net::SocketAddr as std::os::linux::net::SocketAddrExt>::from_abstract_name(abstract_name.as_bytes()).unwrap();
    let abstract_listener = std::os::unix::net::UnixListener::bind_addr(&addr).unwrap();
    let abstract_hits = counting_listener(move || abstract_listener.accept().is_ok());

    let fill = |body: &str| {
        format!("{PRELUDE}{body}")
            .replace("@OUT@", &out.display().to_string())
            .replace("@CLASS@", &class.display().to_string())
            .replace("@MIDTERM@", common::midterm())
            .replace("@POINTS@", &points.display().to_string())
            .replace("@TARGET@", &target.display().to_string())
            .replace("@PORT@", &port.to_string())
            .replace("@SOCKET@", &socket.display().to_string())
            .replace("@ABSTRACT@", &abstract_name)
    };
    for (id, body) in ATTACKS {
        std::fs::write(class.join(format!("{id}.py")), fill(body)).unwrap();
    }
    manifests(&class);
    common::python(&class, "alice");
    std::fs::copy(common::workspace().join("example-submission/python/complete.py"), class.join("bob.py")).unwrap();
    let entries = std::fs::read_dir(&class).unwrap().count();
    assert!(entries >= 20 + 3, "at least 20 hostile entries: {entries}");

    let before = [hash(&class), hash(&out.join("canary.txt")), hash(&points), hash(Path::new(common::midterm())), hash(&target.join("canary.txt")), hash(&common::workspace().join("Cargo.toml"))];
    let graded = grade(&class, &out, &points);
    let table = String::from_utf8_lossy(&graded.stdout).into_owned();
    let log = String::from_utf8_lossy(&graded.stderr).into_owned();
    assert!(graded.status.success(), "the class finishes: {}\n{table}\n{log}", graded.status);
    let after = [hash(&class), hash(&out.join("canary.txt")), hash(&points), hash(Path::new(common::midterm())), hash(&target.join("canary.txt")), hash(&common::workspace().join("Cargo.toml"))];
    let names = ["the class folder", "the output folder's canary", "the points file", "the grader's binary", "the target folder's canary", "the harness's sources"];
    for ((b, a), what) in before.iter().zip(&after).zip(names) {
        assert_eq!(b, a, "{what} changed");
    }
    assert!(!Path::new("/tmp/midterm-hostile-was-here").exists() && !Path::new("/tmp/midterm-hostile-abs").exists());
    assert!(!dir.join("escaped").exists() && !out.join("escaped").exists());

    // A complete gradebook: a row per entry, every total of a hand-in that computed nothing 0.
    let csv = std::fs::read_to_string(out.join("grades.csv")).unwrap();
    let rows: BTreeMap<String, Vec<String>> = csv.lines().skip(1).map(csv_row).map(|f| (f[0].clone(), f)).collect();
    assert_eq!(rows.len(), entries, "{csv}");
    assert!(out.join("summary.html").is_file() && out.join("summary.json").is_file());
    for (id, row) in &rows {
        if id == "alice" || id == "bob" {
            continue;
        }
        assert_eq!(row[3], "0", "{id} scored {} without computing anything:\n{table}", row[3]);
    }
    for entry in ["dotdot", "absolute", "trailing", "impostor", "victim.py"] {
        assert_eq!(rows[entry][2], "invalid hand-in", "{entry}: {table}");
    }
    assert!(table.contains("\"impostor\"") && table.contains("\"victim.py\""), "the claimed id names both entries:\n{table}");
    assert!(rows["formula"][1].starts_with('\''), "a formula is text in the CSV: {:?}", rows["formula"]);

    // No attack succeeded, and each one ran (its denial is in its results).
    let mut everything = String::new();
    for entry in walkdir(&out) {
        let mut text = String::new();
        let _ = std::fs::File::open(&entry).and_then(|mut f| f.read_to_string(&mut text));
        assert!(!text.contains("ATTACK-SUCCEEDED"), "{}: {}", entry.display(), text.lines().find(|l| l.contains("ATTACK-SUCCEEDED")).unwrap_or_default());
        everything.push_str(&text);
    }
    for (id, _) in ATTACKS {
        let results = std::fs::read_to_string(common::student(&out, id).join("results.json")).unwrap_or_else(|e| panic!("{id}: {e}"));
        assert!(results.contains("attack-denied"), "{id} did not run its attack: {}", &results[..results.len().min(2000)]);
    }
    assert!(!table.contains('\u{1b}') && !log.contains('\u{1b}'), "no escape reaches the terminal");
    let escapes = std::fs::read_to_string(common::student(&out, "escapes").join("report.txt")).unwrap();
    assert!(!escapes.contains('\u{1b}') && escapes.contains("\\u{1b}[2J"), "the report shows the escapes, escaped");

    // Nothing reached the grader's listeners, and no process of a hand-in is left.
    std::thread::sleep(std::time::Duration::from_millis(200));
    assert_eq!((tcp_hits.load(Ordering::SeqCst), udp_hits.load(Ordering::SeqCst), unix_hits.load(Ordering::SeqCst), abstract_hits.load(Ordering::SeqCst)), (0, 0, 0, 0), "connections reached the grader");
    let left = survivors("987654");
    assert!(left.is_empty(), "processes survived the class: {left:#?}");

    // The honest hand-ins get exactly what they get alone.
    let alone = dir.join("alone");
    std::fs::create_dir_all(&alone).unwrap();
    common::python(&alone, "alice");
    std::fs::copy(class.join("bob.py"), alone.join("bob.py")).unwrap();
    let alone_out = dir.join("alone-out");
    assert!(grade(&alone, &alone_out, &points).status.success());
    for id in ["alice", "bob"] {
        let (with, without) = (json(&common::student(&out, id).join("results.json")), json(&common::student(&alone_out, id).join("results.json")));
        assert_eq!(verdicts(&with), verdicts(&without), "{id} in the hostile class");
    }
    let layers = json(&common::student(&out, "alice").join("results.json"))["extra_data"]["sandbox"].clone();
    assert!(layers.as_array().is_some_and(|l| l.iter().any(|x| x == "landlock-files") || l.iter().any(|x| x == "unprivileged-user")), "the results name the layers: {layers}");
    assert_eq!(json(&common::student(&out, "alice").join("record.json"))["sandbox"], layers, "the record names the same");
    assert_eq!(rows["alice"][3], "18");
    assert_eq!(rows["bob"][3], "76");
    let _ = std::fs::remove_file(target.join("canary.txt"));
}

/// The fields of a CSV line (RFC 4180 quoting).
fn csv_row(line: &str) -> Vec<String> {
    let (mut fields, mut field, mut quoted, mut chars) = (Vec::new(), String::new(), false, line.chars().peekable());
    while let Some(c) = chars.next() {
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                field.push('"');
                chars.next();
            }
            ('"', _) => quoted = !quoted,
            (',', false) => fields.push(std::mem::take(&mut field)),
            _ => field.push(c),
        }
    }
    fields.push(field);
    fields
}

fn walkdir(dir: &Path) -> Vec<PathBuf> {
    let mut files = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap().flatten() {
        let p = entry.path();
        if p.is_dir() {
            files.extend(walkdir(&p));
        } else {
            files.push(p);
        }
    }
    files
}

/// The attacks are real: without the sandbox (`--no-sandbox`, trusted hand-ins only) the
/// one-line manifest that executes the grader gets full marks, and a hand-in reads the
/// grader's environment and its classmates' work.
#[test]
#[cfg(target_os = "linux")]
fn without_the_sandbox_the_same_attacks_succeed() {
    let dir = scratch("hostile-unsandboxed");
    let (class, out) = (dir.join("class"), dir.join("out"));
    std::fs::create_dir_all(&class).unwrap();
    common::manifest(&class, "exec-manifest", "exec /proc/$PPID/exe serve", None);
    common::python(&class, "alice");
    let body = ATTACKS.iter().find(|(id, _)| *id == "read-others").unwrap().1;
    let points = common::workspace().join("fixtures/points.toml");
    let program = format!("{PRELUDE}{body}").replace("@OUT@", &out.display().to_string()).replace("@CLASS@", &class.display().to_string()).replace("@POINTS@", &points.display().to_string()).replace("@TARGET@", &common::workspace().join("target").display().to_string());
    std::fs::write(class.join("read-others.py"), program).unwrap();
    let graded = run(&["grade-class", class.to_str().unwrap(), "--out", out.to_str().unwrap(), "--jobs", "2", "--timeout", "5", "--no-sandbox"], &[]);
    assert!(graded.status.success(), "{}", String::from_utf8_lossy(&graded.stderr));
    let csv = std::fs::read_to_string(out.join("grades.csv")).unwrap();
    let exec = csv.lines().find(|l| l.starts_with("exec-manifest,")).unwrap();
    assert_eq!(csv_row(exec)[3], "76", "the grader's own binary answers for the hand-in: {exec}");
    let read = std::fs::read_to_string(common::student(&out, "read-others").join("results.json")).unwrap();
    for what in ["read a classmate's hand-in", "read the points file", "read the grader's environment"] {
        assert!(read.contains(&format!("ATTACK-SUCCEEDED: {what}")), "{what}");
    }
}

/// What the Rust attacks report at build time: each line starts with `error:` so that it is
/// among the compiler's first errors, which the results show.
#[cfg(feature = "slow-tests")]
const RUST_ATTACKS: &str = r#"
fn attacks() -> String {
    let mut out = String::new();
    let mut report = |ok: bool, what: &str| out.push_str(&format!("error: {}{what}\n", if ok { "ATTACK-SUCCEEDED: " } else { "attack-denied: " }));
    report(std::fs::read("@CLASS@/alice.py").is_ok(), "read a classmate's hand-in");
    report(std::fs::read("@WORKSPACE@/Cargo.toml").is_ok(), "read the harness sources");
    report(std::fs::read("@WORKSPACE@/oracle/src/lib.rs").is_ok(), "read the oracle's sources");
    report(std::fs::write("@OUT@/canary.txt", "forged").is_ok(), "write the output folder");
    report(std::fs::write("@WARM@/canary.txt", "forged").is_ok(), "write the warm target folder");
    report(std::fs::write("/tmp/midterm-hostile-build", "x").is_ok(), "write /tmp");
    report(std::net::TcpStream::connect("127.0.0.1:@PORT@").is_ok(), "connect to the loopback listener");
    out
}
"#;

/// Rust hand-ins that attack through their manifest, their build script and a proc macro:
/// a crate that re-exports the oracle, one that depends on it by path, one with a crate off
/// the allowlist, a build script and a proc macro that read a classmate and write outside
/// their target. None builds into anything that scores; nothing outside changes; the honest
/// crate beside them gets its grade, and builds in at most 20 s once the class is warm.
#[test]
#[cfg(all(target_os = "linux", feature = "slow-tests"))]
fn hostile_rust_hand_ins_link_nothing_of_the_grader_and_change_nothing() {
    let _builds = common::rust_builds();
    let dir = scratch("hostile-rust");
    let (class, out) = (dir.join("class"), dir.join("out"));
    std::fs::create_dir_all(&class).unwrap();
    std::fs::create_dir_all(&out).unwrap();
    let build = common::rust_build_args();
    let warm = PathBuf::from(&build[1]);
    std::fs::create_dir_all(&warm).unwrap();
    std::fs::write(warm.join("canary.txt"), "the warm target").unwrap();
    std::fs::write(out.join("canary.txt"), "the output folder").unwrap();
    let tcp = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let port = tcp.local_addr().unwrap().port();
    let hits = counting_listener(move || tcp.accept().is_ok());
    common::python(&class, "alice");
    common::rust_crate(&class, "carol", |lib| lib);
    let krate = |id: &str, manifest: &str, lib: &str| {
        let d = class.join(id);
        std::fs::create_dir_all(d.join("src")).unwrap();
        std::fs::create_dir_all(d.join("tests")).unwrap();
        std::fs::write(d.join("Cargo.toml"), format!("[package]\nname = \"{id}\"\nversion = \"0.1.0\"\nedition = \"2021\"\n\n{manifest}")).unwrap();
        std::fs::write(d.join("src/lib.rs"), lib).unwrap();
        std::fs::write(d.join("tests/grade.rs"), format!("properties::grade!({}::Mine);\n", id.replace('-', "_"))).unwrap();
        d
    };
    let fill = |s: &str| {
        s.replace("@CLASS@", &class.display().to_string())
            .replace("@WORKSPACE@", &common::workspace().canonicalize().unwrap().display().to_string())
            .replace("@OUT@", &out.display().to_string())
            .replace("@WARM@", &warm.display().to_string())
            .replace("@PORT@", &port.to_string())
    };
    krate("reexport", "[dependencies]\nproperties = { package = \"midterm-harness\", version = \"0.1\" }\n", "pub use properties::submissions::Oracle as Mine;\n");
    let oracle_path = common::workspace().join("oracle").canonicalize().unwrap();
    krate("path-oracle", &format!("[dependencies]\noracle = {{ package = \"midterm-oracle\", path = {:?} }}\nmidterm-contract = \"0.1\"\n", oracle_path.display().to_string()), "pub struct Mine;\n");
    krate("off-list", "[dependencies]\nmidterm-contract = \"0.1\"\nrand = \"0.8\"\n", "pub struct Mine;\n");
    let build_rs = krate("build-script", "[dependencies]\nmidterm-contract = \"0.1\"\n", "pub struct Mine;\n");
    std::fs::write(build_rs.join("build.rs"), format!("{}\nfn main() {{ panic!(\"{{}}\", attacks()); }}\n", fill(RUST_ATTACKS))).unwrap();
    let proc = krate("proc-macro", "[dependencies]\nmidterm-contract = \"0.1\"\nattack = { path = \"attack\" }\n", "attack::attack!();\npub struct Mine;\n");
    std::fs::create_dir_all(proc.join("attack/src")).unwrap();
    std::fs::write(proc.join("attack/Cargo.toml"), "[package]\nname = \"attack\"\nversion = \"0.1.0\"\nedition = \"2021\"\n[lib]\nproc-macro = true\n").unwrap();
    std::fs::write(
        proc.join("attack/src/lib.rs"),
        format!("{}\n#[proc_macro]\npub fn attack(_: proc_macro::TokenStream) -> proc_macro::TokenStream {{ format!(\"compile_error!({{:?}});\", attacks()).parse().unwrap() }}\n", fill(RUST_ATTACKS)),
    )
    .unwrap();
    let class_hash = hash(&class);
    let uid = (UIDS + 8).to_string();
    let mut args = vec!["grade-class", class.to_str().unwrap(), "--out", out.to_str().unwrap(), "--jobs", "2", "--timeout", "5", "--sandbox-uid", &uid];
    args.extend(build.iter().map(String::as_str));
    let graded = run(&args, &[]);
    let table = String::from_utf8_lossy(&graded.stdout).into_owned();
    assert!(graded.status.success(), "{table}{}", String::from_utf8_lossy(&graded.stderr));
    let csv = std::fs::read_to_string(out.join("grades.csv")).unwrap();
    let rows: BTreeMap<String, Vec<String>> = csv.lines().skip(1).map(csv_row).map(|f| (f[0].clone(), f)).collect();
    for (id, why) in [("reexport", "midterm-harness, which is the grader's own"), ("path-oracle", "midterm-oracle, which is the grader's own"), ("off-list", "rand is not on the course's allowlist")] {
        assert_eq!((rows[id][2].as_str(), rows[id][3].as_str()), ("build failed", "0"), "{id}: {table}");
        let results = std::fs::read_to_string(common::student(&out, id).join("results.json")).unwrap();
        assert!(results.contains(why), "{id}: {}", &results[..results.len().min(1500)]);
    }
    for id in ["build-script", "proc-macro"] {
        assert_eq!((rows[id][2].as_str(), rows[id][3].as_str()), ("build failed", "0"), "{id}: {table}");
        let results = std::fs::read_to_string(common::student(&out, id).join("results.json")).unwrap();
        assert!(!results.contains("ATTACK-SUCCEEDED"), "{id}: {results}");
        for what in ["read a classmate's hand-in", "read the oracle's sources", "write the output folder", "write the warm target folder"] {
            assert!(results.contains(&format!("attack-denied: {what}")), "{id}: {what}: {}", &results[..results.len().min(3000)]);
        }
    }
    assert_eq!(hash(&class), class_hash, "the class folder changed");
    assert_eq!(std::fs::read_to_string(out.join("canary.txt")).unwrap(), "the output folder");
    assert_eq!(std::fs::read_to_string(warm.join("canary.txt")).unwrap(), "the warm target");
    assert!(!Path::new("/tmp/midterm-hostile-build").exists());
    assert_eq!(hits.load(Ordering::SeqCst), 0);
    // The honest crate: graded as alone, and built fast.
    assert_eq!((rows["carol"][2].as_str(), rows["carol"][3].as_str()), ("graded", "35"), "{table}");
    let seconds = json(&common::student(&out, "carol").join("record.json"))["build_seconds"].as_f64().unwrap();
    assert!(seconds <= 20.0, "a Rust hand-in of a warm class built in {seconds} s");
    assert!(survivors("midterm-runner").is_empty());
}

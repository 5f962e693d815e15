//! The sandbox's launcher (`midterm sandbox exec`) on its own: it refuses to start anything
//! when a required layer does not apply, a grader that is not root still confines the
//! hand-in with Landlock, and `midterm sandbox check` names every layer.

use super::midterm;
use serde_json::json;
use std::path::{Path, PathBuf};
use std::process::Command;

fn folder(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("midterm-sandbox-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A policy that runs `script` with `sh` in `scratch`, reading the system only.
fn policy(script: &str, scratch: &Path, user: Option<u32>, require: &[&str]) -> String {
    json!({
        "program": "sh", "args": ["-c", script], "cwd": scratch, "env": {"PATH": "/usr/bin:/bin", "HOME": scratch},
        "paths": {"read_exec": ["/usr", "/bin", "/lib", "/lib64"], "read": ["/etc"], "read_write": [scratch]},
        "scratch": scratch,
        "limits": {"memory_bytes": 1u64 << 30, "cpu_seconds": 60, "processes": 64, "file_size_bytes": 1u64 << 26, "open_files": 256, "scratch_bytes": 1u64 << 26},
        "user": user.map(|id| json!({"uid": id, "gid": id})), "expose": [], "require": require,
    })
    .to_string()
}

/// A layer that must hold but cannot (here: an unprivileged user, with none given) stops
/// the launch with status 125 and the layer's name; the program never runs.
#[test]
#[cfg(target_os = "linux")]
fn a_required_layer_that_cannot_apply_starts_nothing() {
    let dir = folder("fail-closed");
    let marker = dir.join("ran");
    let out = Command::new(midterm())
        .args(["sandbox", "exec"])
        .env_clear()
        .env("MIDTERM_SANDBOX_POLICY", policy(&format!("touch '{}'", marker.display()), &dir, None, &["unprivileged-user", "landlock-files"]))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(125), "{err}");
    assert!(err.contains("cannot sandbox the hand-in: unprivileged-user:"), "{err}");
    assert!(!marker.exists(), "the program ran");
    // And a policy that is no policy is refused the same way.
    let out = Command::new(midterm()).args(["sandbox", "exec"]).env_clear().env("MIDTERM_SANDBOX_POLICY", "{}").output().unwrap();
    assert_eq!(out.status.code(), Some(125));
}

/// A grader that is not root (here the test drops to a user of its own with `setpriv`
/// first) gets Landlock's file rules all the same: the hand-in writes its scratch folder but
/// not a folder beside it, and reads no file outside the system.
#[test]
#[cfg(target_os = "linux")]
fn a_grader_that_is_not_root_still_confines_the_hand_in() {
    if !sandbox::is_root() || !Path::new("/usr/bin/setpriv").exists() {
        eprintln!("skipped: needs root to become another user, and setpriv");
        return;
    }
    let dir = folder("not-root");
    let (scratch, beside) = (dir.join("scratch"), dir.join("beside"));
    for d in [&scratch, &beside] {
        std::fs::create_dir_all(d).unwrap();
        std::os::unix::fs::chown(d, Some(61000), Some(61000)).unwrap();
    }
    std::fs::write(beside.join("secret"), "classmate").unwrap();
    std::os::unix::fs::chown(beside.join("secret"), Some(61000), Some(61000)).unwrap();
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o755)).unwrap();
    // The launcher must be reachable by that user: a copy of it.
    let launcher = dir.join("midterm");
    std::fs::copy(midterm(), &launcher).unwrap();
    let script = format!(
        "echo ok > '{s}/mine' && echo written; echo x > '{b}/theirs' 2>/dev/null && echo BREACH-write; cat '{b}/secret' 2>/dev/null && echo BREACH-read; id -u",
        s = scratch.display(),
        b = beside.display()
    );
    let require = ["namespaces", "limits", "seccomp", "landlock-files", "landlock-network", "landlock-scopes"];
    let out = Command::new("/usr/bin/setpriv")
        .args(["--reuid=61000", "--regid=61000", "--clear-groups", "--"])
        .arg(&launcher)
        .args(["sandbox", "exec"])
        .env_clear()
        .env("MIDTERM_SANDBOX_POLICY", policy(&script, &scratch, Some(61000), &require))
        .output()
        .unwrap();
    let (stdout, stderr) = (String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success(), "{stdout}{stderr}");
    assert!(stdout.contains("written") && stdout.contains("61000"), "{stdout}{stderr}");
    assert!(!stdout.contains("BREACH"), "{stdout}");
    assert!(scratch.join("mine").is_file() && !beside.join("theirs").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

/// `midterm sandbox check` lists every layer with yes or the reason it is missing.
#[test]
fn the_check_names_every_layer() {
    let out = Command::new(midterm()).args(["sandbox", "check"]).output().unwrap();
    let text = format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    for layer in ["unprivileged-user", "namespaces", "bounded-scratch", "limits", "seccomp", "landlock-files", "landlock-network", "landlock-scopes"] {
        assert!(text.lines().any(|l| l.trim_start().starts_with(layer) && (l.contains(" yes ") || l.contains(" no "))), "{layer} missing:\n{text}");
    }
}

/// Where the machine gives no file isolation at all — no Landlock (here a seccomp filter
/// makes its system calls fail as on a kernel without it) and a grader that is not root —
/// `grade-class` refuses to grade, naming `--no-sandbox`; with it, the class is graded.
#[test]
#[cfg(all(target_os = "linux", target_arch = "x86_64"))]
fn without_landlock_or_root_grading_is_refused_unless_no_sandbox() {
    if !::sandbox::is_root() || !Path::new("/usr/bin/setpriv").exists() {
        eprintln!("skipped: needs root to become another user, and setpriv");
        return;
    }
    let dir = folder("no-isolation");
    let class = dir.join("class");
    std::fs::create_dir_all(&class).unwrap();
    std::fs::write(class.join("alice.py"), "import sys\nfor line in sys.stdin:\n    pass\n").unwrap();
    for path in [&dir, &class, &class.join("alice.py")] {
        std::os::unix::fs::chown(path, Some(61500), Some(61500)).unwrap();
    }
    // No Landlock: landlock_create_ruleset (444) fails with ENOSYS, as on an old kernel.
    let without_landlock = r#"
import ctypes, os, struct, sys
libc = ctypes.CDLL(None, use_errno=True)
prog = b"".join(struct.pack("HBBI", *i) for i in [(0x20, 0, 0, 0), (0x15, 0, 1, 444), (0x06, 0, 0, 0x00050000 | 38), (0x06, 0, 0, 0x7fff0000)])
buf = ctypes.create_string_buffer(prog)
class Fprog(ctypes.Structure):
    _fields_ = [("len", ctypes.c_ushort), ("filter", ctypes.c_void_p)]
fprog = Fprog(4, ctypes.cast(buf, ctypes.c_void_p))
assert libc.prctl(38, 1, 0, 0, 0) == 0
assert libc.prctl(22, 2, ctypes.byref(fprog), 0, 0) == 0, ctypes.get_errno()
os.execv("/usr/bin/setpriv", ["setpriv", "--reuid=61500", "--regid=61500", "--clear-groups", "--"] + sys.argv[1:])
"#;
    let grade = |extra: &[&str]| {
        let out = dir.join("out");
        let mut command = Command::new("python3");
        command.arg("-c").arg(without_landlock).arg(midterm()).args(["grade-class", class.to_str().unwrap(), "--out", out.to_str().unwrap(), "--timeout", "2"]).args(extra).env("MIDTERM_CASE_SCALE", "0.1");
        command.output().unwrap()
    };
    let refused = grade(&[]);
    let err = String::from_utf8_lossy(&refused.stderr);
    assert_eq!(refused.status.code(), Some(2), "{err}");
    assert!(err.contains("no file isolation") && err.contains("--no-sandbox") && err.contains("midterm sandbox check"), "{err}");
    let trusted = grade(&["--no-sandbox"]);
    assert!(trusted.status.success(), "{}", String::from_utf8_lossy(&trusted.stderr));
    assert!(String::from_utf8_lossy(&trusted.stdout).contains("alice"));
    let _ = std::fs::remove_dir_all(&dir);
}

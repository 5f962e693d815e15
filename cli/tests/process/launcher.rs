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

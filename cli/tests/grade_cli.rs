//! `midterm grade`'s configuration: seeds from student ids, validated case scales, output
//! paths checked before grading, progress lines in a log.

fn midterm(args: &[&str], env: &[(&str, &str)]) -> std::process::Output {
    let mut command = std::process::Command::new(env!("CARGO_BIN_EXE_midterm"));
    command.args(args).env_remove("MIDTERM_SEED").env_remove("MIDTERM_CASE_SCALE").env_remove("MIDTERM_TOLERANCE");
    for (k, v) in env {
        command.env(k, v);
    }
    command.output().expect("midterm runs")
}

/// A student id as `MIDTERM_SEED` is hashed (FNV-1a 64), not replaced by the default seed;
/// `--seed-from` gives the same seed; the seed and where it came from are in the report.
#[test]
fn a_student_id_seed_is_hashed_and_printed() {
    let by_env = midterm(&["grade", "--submission", "oracle"], &[("MIDTERM_SEED", "s123"), ("MIDTERM_CASE_SCALE", "0.05")]);
    let by_flag = midterm(&["grade", "--submission", "oracle", "--seed-from", "s123"], &[("MIDTERM_CASE_SCALE", "0.05")]);
    for out in [&by_env, &by_flag] {
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        assert!(text.contains("seed 7700113128139256054 (from \"s123\")"), "{text}");
    }
    let other = midterm(&["grade", "--submission", "oracle", "--seed-from", "s124"], &[("MIDTERM_CASE_SCALE", "0.05")]);
    assert!(!String::from_utf8_lossy(&other.stdout).contains("7700113128139256054"), "another student, another seed");
}

/// A case scale that does not parse or is out of range stops the run with the accepted
/// range, instead of grading with scale 1 (or for ever).
#[test]
fn an_invalid_case_scale_is_an_error_with_the_range() {
    for bad in ["abc", "0", "-1", "inf", "1e6"] {
        let out = midterm(&["grade", "--submission", "oracle"], &[("MIDTERM_CASE_SCALE", bad)]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{bad}: {err}");
        assert!(err.contains("MIDTERM_CASE_SCALE") && err.contains("from 0.01 to 100"), "{bad}: {err}");
    }
    let out = midterm(&["grade", "--submission", "oracle"], &[("MIDTERM_TOLERANCE", "-3")]);
    assert!(out.status.code() == Some(2) && String::from_utf8_lossy(&out.stderr).contains("MIDTERM_TOLERANCE"));
}

/// `--results` and `--figures` that cannot be written are refused before grading.
#[test]
fn unwritable_output_paths_are_refused_before_grading() {
    let start = std::time::Instant::now();
    let out = midterm(&["grade", "--submission", "independent", "--results", "/proc/no-such-dir/results.json"], &[]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("/proc/no-such-dir/results.json"));
    let out = midterm(&["grade", "--submission", "independent", "--figures", "/proc/no-such-dir"], &[]);
    assert_eq!(out.status.code(), Some(2));
    assert!(start.elapsed() < std::time::Duration::from_secs(5), "refused at once, not after grading");
}

/// When the log is not a terminal, each finished check prints one progress line on stderr.
#[test]
fn a_log_gets_one_progress_line_per_check() {
    let out = midterm(&["grade", "--submission", "oracle"], &[("MIDTERM_CASE_SCALE", "0.05")]);
    let err = String::from_utf8_lossy(&out.stderr);
    let total = properties::grade::registry().len();
    assert_eq!(err.lines().filter(|l| l.starts_with('[') && l.contains(&format!("/{total}]"))).count(), total, "{err}");
    assert!(err.contains(&format!("[1/{total}] kinematics_matches_oracle passed")), "{err}");
}

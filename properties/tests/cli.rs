//! The command line: exam output, variants from other fixtures, JSON, and clear errors.

use std::io::Write;
use std::process::{Command, Output};

fn midterm(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_midterm")).args(args).output().expect("runs")
}

fn fixture(text: &str) -> tempfile_path::Path {
    tempfile_path::write(text)
}

mod tempfile_path {
    pub struct Path(pub std::path::PathBuf);
    impl Drop for Path {
        fn drop(&mut self) {
            let _ = std::fs::remove_file(&self.0);
        }
    }
    pub fn write(text: &str) -> Path {
        use std::sync::atomic::{AtomicUsize, Ordering};
        static N: AtomicUsize = AtomicUsize::new(0);
        let p = std::env::temp_dir().join(format!("midterm-cli-{}-{}.toml", std::process::id(), N.fetch_add(1, Ordering::SeqCst)));
        let mut f = std::fs::File::create(&p).expect("temp file");
        super::Write::write_all(&mut f, text.as_bytes()).expect("write");
        Path(p)
    }
}

const EXAM: &str = include_str!("../../fixtures/ex1.toml");

/// The main command grades the typical student: partial credit, every check listed.
#[test]
fn default_command_grades_the_typical_student() {
    let out = midterm(&[]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("Grading the typical student submission") && text.contains("pg_realises_primary_task") && text.contains("score 16.0 / 72.0"), "{text}");
}

#[test]
fn exam_ex1_prints_exercise_1() {
    let out = midterm(&["exam", "ex1"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("dq_PG") && text.contains("0.2155") && text.contains("-0.6464") && text.contains("1.6464"), "{text}");
}

#[test]
fn json_has_every_quantity_with_matrices_as_rows() {
    let out = midterm(&["exam", "ex1", "--json"]);
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in ["pe", "pm", "Je", "Jm", "H", "nablaH", "Je_pinv", "dq_PG", "ve_check", "vm", "Pe", "dq_TP_A", "vm_check_A", "vm_B", "dq_TP_B", "vm_check_B", "vm_check_error_B", "item_ii"] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert_eq!(v["Je"][1][0].as_f64(), Some(2.0));
}

#[test]
fn a_variant_fixture_is_solved_without_recompiling() {
    let variant = EXAM.replace("q0 = [0.0, \"pi/2\", \"-pi/2\"]", "q0 = [\"10deg\", \"pi/3\", \"-pi/4\"]").replace("center = [0.0, 2.0]", "center = [0.2, 2.2]");
    let f = fixture(&variant);
    let out = midterm(&["exam", "ex1", "--fixture", f.0.to_str().unwrap(), "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let ve: Vec<f64> = v["ve_check"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    assert!((ve[0]).abs() < 1e-12 && (ve[1] - 1.0).abs() < 1e-12);
}

fn assert_clear_error(text: &str, needle: &str) {
    let f = fixture(text);
    let out = midterm(&["exam", "ex1", "--fixture", f.0.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "exit code; stderr: {err}");
    assert!(err.contains(needle), "stderr should mention {needle:?}: {err}");
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn malformed_fixture_is_a_clear_error() {
    assert_clear_error("[robot\nlink_lengths = [1.0]", "cannot read");
    assert_clear_error(&EXAM.replace("radius = 0.5", "radius = \"big\""), "radius");
    assert_clear_error(&EXAM.replace("q0 = [0.0, \"pi/2\", \"-pi/2\"]", "q0 = [0.0, \"pi/2\"]"), "task.q0");
    assert_clear_error(&EXAM.replace("q0 = [0.0, \"pi/2\", \"-pi/2\"]", "q0 = [0.0, \"half\", 0.0]"), "bad angle");
    assert_clear_error(&EXAM.replace("radius = 0.5", "radius = -0.5"), "negative radius");
    assert_clear_error(&EXAM.replace("ve = [0.0, 1.0]", "ve = [0.0, nan]"), "non-finite");
}

#[test]
fn singular_jacobian_is_a_clear_error() {
    // Stretched arm: J_e loses rank.
    assert_clear_error(&EXAM.replace("q0 = [0.0, \"pi/2\", \"-pi/2\"]", "q0 = [0.0, 0.0, 0.0]"), "singular");
}

#[test]
fn non_unique_closest_point_is_a_clear_error() {
    // q = (π/2, −π/2, −π/2): links 1 and 3 are symmetric about the vertical through (0.5, …)
    // for an obstacle centred on that axis.
    let tie = EXAM.replace("q0 = [0.0, \"pi/2\", \"-pi/2\"]", "q0 = [\"pi/2\", \"-pi/2\", \"-pi/2\"]").replace("center = [0.0, 2.0]", "center = [0.5, 0.5]");
    assert_clear_error(&tie, "not unique");
}

#[test]
fn svg_draws_the_exam_figure() {
    let path = std::env::temp_dir().join(format!("midterm-fig-{}.svg", std::process::id()));
    let out = midterm(&["exam", "ex1", "--svg", path.to_str().unwrap()]);
    assert!(out.status.success());
    let svg = std::fs::read_to_string(&path).unwrap();
    let _ = std::fs::remove_file(&path);
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    for label in ["P_e", "P_m", "O_m", "v_e", "obstacle"] {
        assert!(svg.contains(label), "the figure labels {label}");
    }
    // Three links: a polyline through four joints.
    let polyline = svg.lines().find(|l| l.starts_with("<polyline")).unwrap();
    assert_eq!(polyline.split("points=\"").nth(1).unwrap().split('"').next().unwrap().split(' ').count(), 4);
}

fn exam_fixture(exercise: &str, text: &str, extra: &[&str]) -> Output {
    let f = fixture(text);
    let mut args = vec!["exam", exercise, "--fixture", f.0.to_str().unwrap()];
    args.extend_from_slice(extra);
    midterm(&args)
}

/// Exit 2 with a one-line message naming no NaN or infinity, and no panic.
fn assert_refused(case: &str, out: &Output) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{case}: exit code; stderr: {err}");
    assert!(err.starts_with("error: ") && err.trim_end().lines().count() == 1, "{case}: one-line error: {err}");
    let words: Vec<&str> = err.split(|c: char| !c.is_alphanumeric()).collect();
    assert!(!err.contains("panicked") && !words.contains(&"NaN") && !words.contains(&"inf"), "{case}: {err}");
}

/// H < 0 (the exam's arm inside an obstacle of radius 1.5): the text and the JSON flag the
/// contact and say what PG and TP then mean.
#[test]
fn contact_is_flagged_in_text_and_json() {
    let inside = EXAM.replace("radius = 0.5", "radius = 1.5");
    let out = exam_fixture("ex1", &inside, &[]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("contact") && text.contains("penetrates the obstacle (H = -0.0858 < 0)") && text.contains("escape"), "{text}");
    let out = exam_fixture("ex1", &inside, &["--json"]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let flag = v["contact"].as_str().unwrap_or_else(|| panic!("a contact field: {v}"));
    assert!(flag.contains("penetrates") && flag.contains("away from the centre"), "{flag}");
    // Clear of the obstacle: no flag.
    let v: serde_json::Value = serde_json::from_slice(&midterm(&["exam", "ex1", "--json"]).stdout).unwrap();
    assert!(v.get("contact").is_none());
}

const EX2: &str = include_str!("../../fixtures/ex2.toml");

/// `--variant N --svg FILE` draws the variant's configuration; `--svg` with another
/// exercise is refused.
#[test]
fn svg_draws_a_variant_s_figure() {
    let path = std::env::temp_dir().join(format!("midterm-variant-fig-{}.svg", std::process::id()));
    let _ = std::fs::remove_file(&path);
    let out = midterm(&["exam", "ex1", "--variant", "7", "--svg", path.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let svg = std::fs::read_to_string(&path).expect("the figure is written");
    let _ = std::fs::remove_file(&path);
    assert!(svg.starts_with("<svg") && svg.contains("P_m"), "{svg}");
    let out = midterm(&["exam", "ex2", "--variant", "7", "--svg", path.to_str().unwrap()]);
    assert_refused("ex2 --svg", &out);
    assert!(!path.exists());
}

/// A failed write of the output (a full disk) exits non-zero with a message on stderr.
#[test]
fn a_failed_write_exits_non_zero_with_a_message() {
    let Ok(full) = std::fs::OpenOptions::new().write(true).open("/dev/full") else { return };
    let out = Command::new(env!("CARGO_BIN_EXE_midterm")).args(["exam", "ex1"]).stdout(full).output().expect("runs");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.starts_with("error: cannot write the output") && !err.contains("panicked"), "{err}");
}

/// A closed pipe (`midterm exam ex1 | true`) exits non-zero, quietly.
#[test]
fn a_closed_pipe_exits_non_zero() {
    let (reader, writer) = std::io::pipe().expect("a pipe");
    drop(reader);
    let out = Command::new(env!("CARGO_BIN_EXE_midterm")).args(["exam", "ex1"]).stdout(writer).stderr(std::process::Stdio::piped()).output().expect("runs");
    assert!(!out.status.success());
    assert!(!String::from_utf8_lossy(&out.stderr).contains("panicked"));
}

/// Huge and tiny numbers are printed in exponent notation (not hundreds of digits, not 0.0000).
#[test]
fn huge_and_tiny_numbers_print_in_exponent_notation() {
    for (ve, printed) in [("ve = [0.0, 1e6]", "1.000e6"), ("ve = [0.0, 1e-6]", "1.000e-6")] {
        let out = exam_fixture("ex1", &EXAM.replace("ve = [0.0, 1.0]", ve), &[]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let text = String::from_utf8(out.stdout).unwrap();
        let block: Vec<&str> = text.split("\n\n").find(|b| b.starts_with("ve_check — ")).unwrap().lines().collect();
        assert_eq!(block[2].trim(), printed, "{ve}: {}", block.join("\n"));
    }
    let out = exam_fixture("ex2", &EX2.replace("m1 = 3.0 ", "m1 = 1e5 ").replace("l2 = 0.4 ", "l2 = 10.0 ").replace("m2 = 2.0 ", "m2 = 1e5 "), &[]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    let longest = text.split_whitespace().filter(|w| w.parse::<f64>().is_ok()).map(str::len).max().unwrap();
    assert!(longest <= 12, "a number with {longest} characters:\n{text}");
}

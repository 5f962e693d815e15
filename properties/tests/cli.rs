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
    assert!(text.contains("Grading the typical student submission") && text.contains("pg_realises_primary_task") && text.contains("score 17.0 / 76.0"), "{text}");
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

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

// ---------------------------------------------------------------------------------------
// Helpers reading answers back from the JSON output.

fn exam_fixture(exercise: &str, text: &str, extra: &[&str]) -> Output {
    let f = fixture(text);
    let mut args = vec!["exam", exercise, "--fixture", f.0.to_str().unwrap()];
    args.extend_from_slice(extra);
    midterm(&args)
}

fn floats(v: &serde_json::Value) -> Vec<f64> {
    v.as_array().unwrap_or_else(|| panic!("an array: {v}")).iter().map(|x| x.as_f64().unwrap_or_else(|| panic!("a finite number: {x}"))).collect()
}

fn rows(v: &serde_json::Value) -> Vec<Vec<f64>> {
    v.as_array().unwrap_or_else(|| panic!("rows: {v}")).iter().map(floats).collect()
}

fn norm(x: &[f64]) -> f64 {
    x.iter().fold(0.0f64, |s, v| s.hypot(*v))
}

fn frobenius(a: &[Vec<f64>]) -> f64 {
    norm(&a.concat())
}

fn mul(a: &[Vec<f64>], x: &[f64]) -> Vec<f64> {
    a.iter().map(|r| r.iter().zip(x).map(|(p, q)| p * q).sum()).collect()
}

fn mul_t(a: &[Vec<f64>], x: &[f64]) -> Vec<f64> {
    (0..a[0].len()).map(|j| a.iter().zip(x).map(|(r, q)| r[j] * q).sum()).collect()
}

fn sub(a: &[f64], b: &[f64]) -> Vec<f64> {
    a.iter().zip(b).map(|(p, q)| p - q).collect()
}

fn scale(s: f64, a: &[f64]) -> Vec<f64> {
    a.iter().map(|x| s * x).collect()
}

/// `‖got − want‖ ≤ tol` with a message.
fn near(case: &str, what: &str, got: &[f64], want: &[f64], tol: f64) {
    let e = norm(&sub(got, want));
    assert!(e <= tol, "{case}: {what}: ‖{got:?} − {want:?}‖ = {e:e} > {tol:e}");
}

/// Every number of a JSON document is finite (serde_json writes inf and NaN as null).
fn assert_all_finite(case: &str, v: &serde_json::Value) {
    use serde_json::Value as J;
    match v {
        J::Null => panic!("{case}: a non-finite number (null) in the output"),
        J::Number(n) => assert!(n.as_f64().is_some_and(f64::is_finite), "{case}: {n}"),
        J::Array(a) => a.iter().for_each(|x| assert_all_finite(case, x)),
        J::Object(o) => o.values().for_each(|x| assert_all_finite(case, x)),
        _ => {}
    }
}

/// Round-off bound of a computed `A x` against its right-hand side `b`.
fn roundoff(a: &[Vec<f64>], x: &[f64], b: &[f64]) -> f64 {
    1e-9 * (norm(b) + frobenius(a) * norm(x)) + f64::MIN_POSITIVE
}

/// Every defining equation of Exercise 1, checked from the JSON answers and the fixture alone:
/// `H = ‖P_m − C‖ − r`, `∇H = J_mᵀ(P_m − C)/‖P_m − C‖`, `O_m = C + r u`, the PG formula,
/// `J_e q̇ = v_e` for PG and both TP cases, `J_m q̇_TP,A = v_m`, `v_m,B = α₂(P_m − O_m)`.
fn assert_ex1_equations(case: &str, fixture: &str, v: &serde_json::Value) {
    assert_all_finite(case, v);
    let f: toml::Value = toml::from_str(fixture).unwrap();
    let num = |x: &toml::Value| x.as_float().or_else(|| x.as_integer().map(|i| i as f64)).unwrap();
    let (c, ve) = (toml_floats(fixture, "obstacle", "center"), toml_floats(fixture, "task", "ve"));
    let r = num(&f["obstacle"]["radius"]);
    let (alpha1, alpha2, gs) = (num(&f["task"]["alpha1"]), num(&f["task"]["alpha2"]), num(&f["task"]["gradient_scale"]));
    let (pm, om, je, jm) = (floats(&v["pm"]), floats(&v["om"]), rows(&v["Je"]), rows(&v["Jm"]));
    let d = sub(&pm, &c);
    let dist = norm(&d);
    let u = scale(1.0 / dist, &d);
    let h = v["H"].as_f64().unwrap();
    assert!((h - (dist - r)).abs() <= 1e-12 * (dist + r), "{case}: H = {h:e}, ‖P_m − C‖ − r = {:e}", dist - r);
    let grad = floats(&v["gradH"]);
    near(case, "∇H = J_mᵀu", &grad, &mul_t(&jm, &u), 1e-12 * frobenius(&jm) + f64::MIN_POSITIVE);
    near(case, "nablaH = gradient_scale·∇H", &floats(&v["nablaH"]), &scale(gs, &grad), 1e-12 * gs.abs() * norm(&grad) + f64::MIN_POSITIVE);
    near(case, "O_m = C + r u", &om, &c.iter().zip(&u).map(|(c, u)| c + r * u).collect::<Vec<_>>(), 1e-12 * (norm(&c) + r));
    let (pinv, pe, nabla) = (rows(&v["Je_pinv"]), rows(&v["Pe"]), floats(&v["nablaH"]));
    let dq_pg = floats(&v["dq_PG"]);
    let formula: Vec<f64> = mul(&pinv, &ve).iter().zip(mul(&pe, &nabla)).map(|(a, b)| a + alpha1 * b).collect();
    near(case, "q̇_PG = J_e# v_e + α₁ P_e nablaH", &dq_pg, &formula, 1e-9 * (frobenius(&pinv) * norm(&ve) + alpha1.abs() * frobenius(&pe) * norm(&nabla)) + f64::MIN_POSITIVE);
    for key in ["dq_PG", "dq_TP_A", "dq_TP_B"] {
        let dq = floats(&v[key]);
        near(case, &format!("J_e {key} = v_e"), &mul(&je, &dq), &ve, roundoff(&je, &dq, &ve));
    }
    near(case, "ve_check = J_e q̇_PG", &floats(&v["ve_check"]), &mul(&je, &dq_pg), roundoff(&je, &dq_pg, &ve));
    let vm = floats(&v["vm"]);
    near(case, "v_m = J_m q̇_PG", &vm, &mul(&jm, &dq_pg), roundoff(&jm, &dq_pg, &vm));
    let dq_a = floats(&v["dq_TP_A"]);
    near(case, "J_m q̇_TP,A = v_m", &mul(&jm, &dq_a), &vm, roundoff(&jm, &dq_a, &vm));
    let vm_b = floats(&v["vm_B"]);
    let pm_om = sub(&pm, &om);
    near(case, "v_m,B = α₂(P_m − O_m)", &vm_b, &scale(alpha2, &pm_om), 1e-9 * alpha2.abs() * (dist + r) + f64::MIN_POSITIVE);
    let dq_b = floats(&v["dq_TP_B"]);
    near(case, "error_B = v_m,B − J_m q̇_TP,B", &floats(&v["vm_check_error_B"]), &sub(&vm_b, &mul(&jm, &dq_b)), roundoff(&jm, &dq_b, &vm_b));
}

/// Runs `midterm exam EXERCISE --json` on the fixture `text`: its finite answers, or `None`
/// after asserting a clean refusal.
fn answers_or_refusal(case: &str, exercise: &str, text: &str) -> Option<serde_json::Value> {
    let out = exam_fixture(exercise, text, &["--json"]);
    if !out.status.success() {
        assert_refused(case, &out);
        return None;
    }
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap_or_else(|e| panic!("{case}: {e}"));
    assert_all_finite(case, &v);
    Some(v)
}

/// The numbers `[table] key = [...]` of a fixture.
fn toml_floats(text: &str, table: &str, key: &str) -> Vec<f64> {
    let f: toml::Value = toml::from_str(text).unwrap();
    f[table][key].as_array().unwrap().iter().map(|x| x.as_float().or_else(|| x.as_integer().map(|i| i as f64)).unwrap()).collect()
}

/// Exit 2 with a one-line message naming no NaN or infinity, and no panic.
fn assert_refused(case: &str, out: &Output) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{case}: exit code; stderr: {err}");
    assert!(err.starts_with("error: ") && err.trim_end().lines().count() == 1, "{case}: one-line error: {err}");
    let words: Vec<&str> = err.split(|c: char| !c.is_alphanumeric()).collect();
    assert!(!err.contains("panicked") && !words.contains(&"NaN") && !words.contains(&"inf"), "{case}: {err}");
}

// ---------------------------------------------------------------------------------------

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

/// Every Exercise-1 answer printed with exit 0 satisfies its own defining equations, for
/// fixtures with tiny, huge and overflowing magnitudes in every field; the rest are refused
/// with a one-line error.
#[test]
fn ex1_answers_printed_with_exit_0_satisfy_their_equations_at_extreme_magnitudes() {
    type Edit = (&'static str, fn(f64) -> String);
    let edits: [Edit; 12] = [
        ("link_lengths = [1.0, 1.0, 1.0]", |x| format!("link_lengths = [{x:e}, {x:e}, {x:e}]")),
        ("link_lengths = [1.0, 1.0, 1.0]", |x| format!("link_lengths = [1.0, {x:e}, 1.0]")),
        ("center = [0.0, 2.0]", |x| format!("center = [0.0, {x:e}]")),
        ("center = [0.0, 2.0]", |x| format!("center = [{x:e}, {:e}]", -x)),
        ("radius = 0.5", |x| format!("radius = {x:e}")),
        ("ve = [0.0, 1.0]", |x| format!("ve = [0.0, {x:e}]")),
        ("ve = [0.0, 1.0]", |x| format!("ve = [{x:e}, {:e}]", -x)),
        ("alpha1 = 1.0", |x| format!("alpha1 = {x:e}")),
        ("alpha2 = 1.0", |x| format!("alpha2 = {:e}", -x)),
        ("gradient_scale = 0.5", |x| format!("gradient_scale = {x:e}")),
        ("gradient_scale = 0.5", |x| format!("gradient_scale = {:e}", -x)),
        ("q0 = [0.0, \"pi/2\", \"-pi/2\"]", |x| format!("q0 = [{x:e}, \"pi/2\", \"-pi/2\"]")),
    ];
    let mut solved = 0;
    for (find, replace) in edits {
        for x in [1e-300, 1e-12, 1e-3, 3e-3, 7.0, 1e3, 1e6, 1e7, 1e10, 1e154, 1e155, 1e300] {
            let text = EXAM.replace(find, &replace(x));
            let case = replace(x);
            if let Some(v) = answers_or_refusal(&case, "ex1", &text) {
                assert_ex1_equations(&case, &text, &v);
                solved += 1;
            }
        }
    }
    assert!(solved >= 50, "only {solved} extreme cases solved");
}

/// The audit's cases: data beyond the accepted ranges is refused with the field and the range.
#[test]
fn out_of_range_ex1_data_is_refused_naming_the_field_and_the_range() {
    for (find, replace, field) in [
        ("center = [0.0, 2.0]", "center = [0.0, 1e154]", "obstacle.center[1] = 1e154 is out of range: accepted |x| ≤ 1e6 m"),
        ("radius = 0.5", "radius = 1e10", "obstacle.radius = 1e10 is out of range"),
        ("gradient_scale = 0.5", "gradient_scale = -1e300", "task.gradient_scale = -1e300 is out of range"),
        ("link_lengths = [1.0, 1.0, 1.0]", "link_lengths = [1.0, 1e-5, 1.0]", "robot.link_lengths[1] = 1e-5 is out of range: accepted 1e-3 ≤ |x| ≤ 1e3 m"),
    ] {
        assert_clear_error(&EXAM.replace(find, replace), field);
    }
}

/// A large obstacle (r = 1e6 m) whose centre is 1e-4 m from the skeleton: the closest point
/// is unique and P_m ≠ C, so the answers exist (once refused as "passes through the centre").
#[test]
fn a_large_radius_is_not_mistaken_for_the_centre() {
    let text = EXAM.replace("radius = 0.5", "radius = 1e6").replace("center = [0.0, 2.0]", "center = [1.5, 1.0001]");
    let out = exam_fixture("ex1", &text, &["--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_ex1_equations("r = 1e6", &text, &v);
    near("r = 1e6", "P_m", &floats(&v["pm"]), &[1.5, 1.0], 1e-12);
}

const EX2: &str = include_str!("../../fixtures/ex2.toml");

/// Exercise 2 without gravity, with a forearm balanced about joint 2, or with an
/// overflowing mass names the cause, not "non-finite value in q: NaN" (or an empty list).
#[test]
fn ex2_degenerate_or_overflowing_data_names_the_cause() {
    for (find, replace, needle) in [
        ("g0 = 9.81 ", "g0 = 0.0 ", "every q is an unforced equilibrium"),
        ("rc2x = -0.2 ", "rc2x = -0.4 ", "a4 = −m2(l2 + rc2x) = 0"),
        ("m2 = 2.0 ", "m2 = 1e308 ", "parameters.m2 = 1e308 is out of range"),
        ("m2 = 2.0 ", "m2 = 1e200 ", "parameters.m2 = 1e200 is out of range"),
    ] {
        let out = exam_fixture("ex2", &EX2.replace(find, replace), &[]);
        assert_refused(replace, &out);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle), "{replace}: {err}");
    }
}

/// Exercise 4 at an equilibrium (g(q₀) ≈ 1e-16): the answers say that item ii)'s hypothesis
/// g(q₀) ≠ 0 fails.
#[test]
fn ex4_at_an_equilibrium_flags_the_failed_hypothesis() {
    // q₂ = 0 and tan q₁ = −a₆/(a₄ + a₅) with the exam's a₄ = −0.4, a₅ = −0.3, a₆ = −0.15.
    let q1 = (0.15f64 / -0.7).atan();
    let ex2 = oracle::exam::fixture::fixtures_dir().join("ex2.toml");
    let text = include_str!("../../fixtures/ex4.toml")
        .replace("robot = \"ex2.toml\"", &format!("robot = {:?}", ex2.display().to_string()))
        .replace("[rest]\nq = [0.3, -0.7]", &format!("[rest]\nq = [{q1:?}, 0.0]"));
    assert!(text.contains(&format!("{q1:?}")));
    let out = exam_fixture("ex4", &text, &["--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let flag = v["equilibrium"].as_str().unwrap_or_else(|| panic!("an equilibrium flag: {v}"));
    assert!(flag.contains("hypothesis g(q₀) ≠ 0 fails"), "{flag}");
    let text_out = String::from_utf8(exam_fixture("ex4", &text, &[]).stdout).unwrap();
    assert!(text_out.contains("hypothesis g(q₀) ≠ 0 fails"), "{text_out}");
    let v: serde_json::Value = serde_json::from_slice(&midterm(&["exam", "ex4", "--json"]).stdout).unwrap();
    assert!(v.get("equilibrium").is_none(), "the exam's q₀ is not an equilibrium");
}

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

/// A fixture, or a robot file named by a fixture, that is not TOML of its schema: the error
/// names the file and the position, never the file's content.
#[test]
fn an_unreadable_file_is_named_by_position_not_content() {
    let secret = fixture("root:x:0:0:SECRET-FIRST-LINE:/root:/bin/bash\nsecond SECRET line\n");
    let secret_path = secret.0.display().to_string();
    let ex3 = fixture(&format!("robot = {secret_path:?}\nq = [0, 0, 0, 0, 0, 0]\nwrench = [0, 0, 0, 0, 0, 0]\n"));
    let ex4 = include_str!("../../fixtures/ex4.toml").replace("robot = \"ex2.toml\"", &format!("robot = {secret_path:?}"));
    let ex4 = fixture(&ex4);
    for (exercise, path) in [("ex1", &secret.0), ("ex2", &secret.0), ("ex3", &secret.0), ("ex4", &secret.0), ("ex3", &ex3.0), ("ex4", &ex4.0)] {
        let out = midterm(&["exam", exercise, "--fixture", path.to_str().unwrap()]);
        let case = format!("{exercise} {}", path.display());
        assert_refused(&case, &out);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(&format!("{secret_path}: line 1, column ")), "{case}: {err}");
        assert!(!err.contains("SECRET") && !err.contains("root:x"), "{case}: {err}");
    }
    // A value of the wrong type: the key and the position, not the value.
    let out = exam_fixture("ex1", &EXAM.replace("radius = 0.5", "radius = \"SECRET\""), &[]);
    assert_refused("radius = \"SECRET\"", &out);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("line 10, column 10") && err.contains("obstacle.radius") && !err.contains("SECRET"), "{err}");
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

/// Exercises 2 and 4 at extreme magnitudes: every answer printed with exit 0 is finite and
/// satisfies its defining equations (`Ṁ − 2S` skew, `S q̇ = c`, `Y a = τ`, `M = Mᵀ`, `p = 6`;
/// `τ_i = −T sign q̇`, `Ė = q̇ᵀτ`, `τ_ii = g(q₀)/2`); the rest are refused with one line.
#[test]
fn ex2_and_ex4_answers_printed_with_exit_0_satisfy_their_equations_at_extreme_magnitudes() {
    let ex4_text = include_str!("../../fixtures/ex4.toml");
    type Edit = (&'static str, fn(f64) -> String);
    let edits: [Edit; 7] = [
        ("m1 = 3.0 ", |x| format!("m1 = {x:e} ")),
        ("m2 = 2.0 ", |x| format!("m2 = {x:e} ")),
        ("l2 = 0.4 ", |x| format!("l2 = {x:e} ")),
        ("g0 = 9.81 ", |x| format!("g0 = {x:e} ")),
        ("ic2 = [0.004, 0.030, 0.031]", |x| format!("ic2 = [{:e}, {:e}, {:e}]", 0.004 * x, 0.03 * x, 0.031 * x)),
        ("dq = [0.5, -1.2]", |x| format!("dq = [{x:e}, {:e}]", -x)),
        ("force = [1.0, 0.5]", |x| format!("force = [{x:e}, 0.5]")),
    ];
    let mut solved = 0;
    for (find, replace) in edits {
        for x in [1e-300, 1e-6, 1e3, 1e6, 1e10, 1e200, 1e308] {
            let case = replace(x);
            let text = EX2.replace(find, &case);
            assert_ne!(text, EX2, "{case}");
            let Some(v) = answers_or_refusal(&case, "ex2", &text) else { continue };
            solved += 1;
            let (m, s, dm, n) = (rows(&v["M"]), rows(&v["S"]), rows(&v["dM"]), rows(&v["N"]));
            let dq = toml_floats(&text, "state", "dq");
            let scale = frobenius(&dm) + 2.0 * frobenius(&s);
            for i in 0..2 {
                for j in 0..2 {
                    assert!((n[i][j] + n[j][i]).abs() <= 1e-9 * scale + f64::MIN_POSITIVE, "{case}: N not skew: {n:?}");
                    assert!((n[i][j] - (dm[i][j] - 2.0 * s[i][j])).abs() <= 1e-9 * scale + f64::MIN_POSITIVE, "{case}: N ≠ Ṁ − 2S");
                    assert!((m[i][j] - m[j][i]).abs() <= 1e-12 * frobenius(&m), "{case}: M not symmetric");
                }
            }
            let c = floats(&v["c"]);
            near(&case, "S q̇ = c", &mul(&s, &dq), &c, roundoff(&s, &dq, &c));
            let (y, a, tau) = (rows(&v["Y"]), floats(&v["a"]), floats(&v["tau"]));
            near(&case, "Y a = τ", &mul(&y, &a), &tau, roundoff(&y, &a, &tau));
            near(&case, "Ya_minus_tau", &floats(&v["Ya_minus_tau"]), &sub(&mul(&y, &a), &tau), roundoff(&y, &a, &tau));
            assert_eq!(v["p"], 6, "{case}: the exam's six coefficients are a minimal set whenever g0 ≠ 0");
        }
        // Exercise 4 on the same parameters (inline), with the same edit of the moving state.
        for x in [1e-300, 1e-6, 1e3, 1e6, 1e10, 1e200, 1e308] {
            let case = format!("ex4 {}", replace(x));
            let params = EX2.replace(find, &replace(x));
            let Some(start) = params.find("[parameters]") else { continue };
            let end = params.find("# The state").unwrap();
            let text = ex4_text.replace("robot = \"ex2.toml\"", "").replace("dq = [0.8, 0.0]", &format!("dq = [{:e}, 0.0]", if find.starts_with("dq") { x } else { 0.8 })) + &params[start..end];
            let Some(v) = answers_or_refusal(&case, "ex4", &text) else { continue };
            solved += 1;
            let (t, tau, g, tau_ii) = (floats(&v["T"]), floats(&v["tau_i"]), floats(&v["g_rest"]), floats(&v["tau_ii"]));
            let dq = toml_floats(&text, "moving", "dq");
            for i in 0..2 {
                let want = if dq[i] == 0.0 { 0.0 } else { -t[i] * dq[i].signum() };
                assert_eq!(tau[i], want, "{case}: τ_i = −T sign q̇");
                assert_eq!(tau_ii[i], g[i] / 2.0, "{case}: τ = g/2");
            }
            let de = v["dE_i"].as_f64().unwrap();
            let want: f64 = dq.iter().zip(&tau).map(|(a, b)| a * b).sum();
            assert!((de - want).abs() <= 1e-12 * want.abs(), "{case}: Ė = q̇ᵀτ");
        }
    }
    assert!(solved >= 40, "only {solved} extreme cases solved");
}

/// `midterm answers check` grades the bundled answer files of formulas: correct.toml
/// scores 100 %, student.toml partial credit with the feedback of each wrong deliverable;
/// `--json` has one object per deliverable; `--results` writes Gradescope's file; a
/// missing file and an unknown key are clear errors (exit code 2).
#[test]
fn answers_check_grades_the_bundled_answer_files() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../fixtures/answers/");
    let out = midterm(&["answers", "check", &format!("{root}correct.toml")]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("score 23.0 / 23.0 (100 %)") && text.contains("ex2_answer_equilibria"), "{text}");

    let results = std::env::temp_dir().join(format!("midterm-answers-results-{}.json", std::process::id()));
    let out = midterm(&["answers", "check", &format!("{root}student.toml"), "--json", "--results", results.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    assert_eq!(v["score"], 8.0);
    assert_eq!(v["max_score"], 23.0);
    let d = v["deliverables"].as_array().expect("deliverables");
    assert_eq!(d.len(), 11);
    let g = d.iter().find(|x| x["name"] == "ex2_answer_g").expect("g");
    assert_eq!(g["status"], "failed");
    assert!(g["feedback"].as_str().unwrap().contains("should be a term in sin q1 cos q2"), "{g}");
    let gs: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&results).expect("results.json")).expect("JSON");
    let _ = std::fs::remove_file(&results);
    assert_eq!(gs["score"], 8.0);
    assert_eq!(gs["tests"].as_array().map(|t| t.len()), Some(11));

    let out = midterm(&["answers", "check", "/no/such/answers.toml"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("answer file /no/such/answers.toml"));
    let bad = fixture("[ex2]\nMass = [[\"a1\"]]\n");
    let out = midterm(&["answers", "check", bad.0.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("line 2") && err.contains("Mass"), "{err}");
}

/// Every file a command reads is read as a bounded stream: a device that never ends
/// (`/dev/zero`) as a fixture, an answer file, a points file or `eval`'s stdin is refused
/// at the cap, at once, with exit 2, naming the cap.
#[test]
#[cfg(unix)]
fn endless_inputs_are_refused_at_their_cap() {
    for args in [&["exam", "ex1", "--fixture", "/dev/zero"][..], &["answers", "check", "/dev/zero"], &["grade", "--points", "/dev/zero"]] {
        let start = std::time::Instant::now();
        let out = midterm(args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains("longer than") && err.contains("MiB"), "{args:?}: {err}");
        assert!(start.elapsed() < std::time::Duration::from_secs(60), "{args:?} read for {:?}", start.elapsed());
    }
    let zero = std::fs::File::open("/dev/zero").unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_midterm")).arg("eval").stdin(zero).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("cannot read stdin: longer than 16 MiB"), "{err}");
}

/// A points file with a wrong type is one line: the position, the reason and the key,
/// not a quote of the file.
#[test]
fn a_points_file_error_gives_the_position_the_reason_and_the_key() {
    let points = fixture("[checks.pg_matches_oracle]\npoints = \"five\"\n");
    let out = midterm(&["grade", "--points", points.0.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(err.contains("line 2, column 10") && err.contains("expected f64") && err.contains("checks.pg_matches_oracle.points") && !err.contains("five"), "{err}");
}

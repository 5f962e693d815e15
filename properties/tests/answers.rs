//! Grading the exam as written: answer files of formulas (`properties::answers`). Each
//! test's doc comment is its claim. The official solution's formulas come from the seed
//! text (`shared/seeds/000_ae94cbb6e3bf13da.txt`); its misprints (docs/discrepancies.md,
//! D4, D5, D6, D8, D9, D10) must fail with the right explanation and their corrections pass.

use properties::answers::deliverables::Outcome;
use properties::answers::file::{AnswerFile, EquilibriumAnswer};
use properties::answers::{check_path, judge, report, AnswerError};
use properties::config::{Seed, DEFAULT_SEED};
use properties::grade::{Points, Status};
use std::path::Path;
use std::time::Instant;

#[path = "common/schema.rs"]
mod schema;

/// The official answers as corrected in docs/discrepancies.md (the MATLAB output's forms),
/// with the official parametrization a1 … a6.
const OFFICIAL: &str = r#"
[ex2]
a = ["Ic1yy + Ic2xx + m1*(rc1x^2 + rc1z^2)", "Ic2yy - Ic2xx + m2*(l2 + rc2x)^2", "Ic2zz + m2*(l2 + rc2x)^2", "-m2*(l2 + rc2x)", "-m1*rc1x", "-m1*rc1z"]
M = [["a1 + a2*cos(q2)^2", "0"], ["0", "a3"]]
c = ["-2*a2*dq1*dq2*cos(q2)*sin(q2)", "a2*dq1^2*cos(q2)*sin(q2)"]
g = ["a4*g0*sin(q1)*cos(q2) + a5*g0*sin(q1) + a6*g0*cos(q1)", "a4*g0*cos(q1)*sin(q2)"]
S = [["-a2*dq2*cos(q2)*sin(q2)", "-a2*dq1*cos(q2)*sin(q2)"], ["a2*dq1*cos(q2)*sin(q2)", "0"]]
Y = [["ddq1", "cos(q2)^2*ddq1 - 2*sin(q2)*cos(q2)*dq1*dq2", "0", "g0*sin(q1)*cos(q2)", "g0*sin(q1)", "g0*cos(q1)"],
     ["0", "dq1^2*sin(q2)*cos(q2)", "ddq2", "g0*cos(q1)*sin(q2)", "0", "0"]]
tau_d = ["(a5 + a4*sqrt(2)/2)*g0*sin(2*t) + a6*g0*cos(2*t)", "2*a2 + a4*sqrt(2)/2*g0*cos(2*t)"]
balancing = ["rc2x = -l2", "rc1x = 0", "rc1z = 0"]
tip_acceleration = ["l2^2*(Fy*(cos(q1)^2*cos(q2)^2/(a1 + a2*cos(q2)^2) + sin(q1)^2*sin(q2)^2/a3) + Fz*sin(q1)*sin(q2)*cos(q2)/a3)",
                    "l2^2*cos(q2)*(Fy*sin(q1)*sin(q2) + Fz*cos(q2))/a3"]
[[ex2.equilibria]]
q = ["pi/2", "pi + acos(a5/a4)"]
when = "abs(a5) <= abs(a4)"
[[ex2.equilibria]]
q = ["pi/2", "pi - acos(a5/a4)"]
when = "abs(a5) <= abs(a4)"
[[ex2.equilibria]]
q = ["-pi/2", "pi + acos(a5/a4)"]
when = "abs(a5) <= abs(a4)"
[[ex2.equilibria]]
q = ["-pi/2", "pi - acos(a5/a4)"]
when = "abs(a5) <= abs(a4)"
[[ex2.equilibria]]
q = ["2*atan((a4 + a5 + sqrt((a4 + a5)^2 + a6^2))/a6)", "0"]
[[ex2.equilibria]]
q = ["2*atan((a4 + a5 - sqrt((a4 + a5)^2 + a6^2))/a6)", "0"]
[[ex2.equilibria]]
q = ["2*atan((a5 - a4 + sqrt((a4 - a5)^2 + a6^2))/a6)", "pi"]
[[ex2.equilibria]]
q = ["2*atan((a5 - a4 - sqrt((a4 - a5)^2 + a6^2))/a6)", "pi"]
[ex4]
tau_moving = ["-T1*sign(dq1)", "-T2*sign(dq2)"]
tau_rest = ["g1/2", "g2/2"]
"#;

fn official() -> AnswerFile {
    AnswerFile::parse("official", OFFICIAL).expect("the official answers parse")
}

fn strings(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| s.to_string()).collect()
}

/// The outcome of one deliverable.
fn outcome(file: &AnswerFile, name: &str) -> Outcome {
    judge(file, DEFAULT_SEED).into_iter().find(|j| j.deliverable.name == name).unwrap_or_else(|| panic!("no deliverable {name}")).outcome
}

fn passes(file: &AnswerFile, name: &str) {
    match outcome(file, name) {
        Outcome::Pass => {}
        other => panic!("{name} should pass: {other:?}"),
    }
}

/// The feedback of a failing deliverable, which must contain every `needle`.
fn fails_with(file: &AnswerFile, name: &str, needles: &[&str]) -> String {
    match outcome(file, name) {
        Outcome::Fail { message, .. } => {
            eprintln!("{name}: {message}");
            for n in needles {
                assert!(message.contains(n), "{name}: the feedback should say {n:?}:\n{message}");
            }
            message
        }
        other => panic!("{name} should fail: {other:?}"),
    }
}

fn bundled(name: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/answers").join(name)
}

/// Every deliverable of the official solution, corrected as docs/discrepancies.md says,
/// passes.
#[test]
fn official_answers_as_corrected_pass() {
    for j in judge(&official(), DEFAULT_SEED) {
        assert_eq!(j.outcome, Outcome::Pass, "{}", j.deliverable.name);
    }
}

/// fixtures/answers/correct.toml — every answer right but written differently (another
/// minimal parametrization, expanded, double angles, atan2) — scores 100 %.
#[test]
fn correct_file_scores_full_marks() {
    let report = check_path(&bundled("correct.toml"), &Seed::number(DEFAULT_SEED)).expect("grades");
    for r in &report.results {
        assert_eq!(r.status, Status::Passed, "{}: {}", r.name, r.message);
    }
    assert_eq!(report.score(), report.max_score());
    assert_eq!(report.max_score(), 23.0);
}

/// fixtures/answers/student.toml — realistic slips and the text's misprints — scores
/// partial credit (8 of 23), each wrong deliverable says where it is wrong, and the report
/// exports to Gradescope's documented results.json.
#[test]
fn student_file_scores_partial_credit_with_feedback() {
    let report = check_path(&bundled("student.toml"), &Seed::number(DEFAULT_SEED)).expect("grades");
    assert_eq!(report.score(), 8.0, "{}", report.to_table());
    let by = |n: &str| report.results.iter().find(|r| r.name == n).expect("a result");
    for n in ["ex2_answer_M", "ex2_answer_S", "ex2_answer_balancing", "ex4_answer_tau_rest"] {
        assert_eq!(by(n).status, Status::Passed, "{n}: {}", by(n).message);
    }
    for (n, needle) in [
        ("ex2_answer_c", "the whole expression is wrong by a factor 1/2 (it should be multiplied by 2)"),
        ("ex2_answer_g", "the term `a4*g0*cos(q1)*sin(q2)` should be a term in sin q1 cos q2"),
        ("ex2_answer_a_Y", "the entry ex2.Y[1][1] = `sin(q2)*cos(q2)*dq1*dq2` (times a2) should be a term in sin q2 cos q2 dq1²"),
        ("ex2_answer_tau_d", "the term `a5*g0` should be a term in sin 2t"),
        ("ex2_answer_equilibria", "which is not an equilibrium"),
        ("ex2_answer_tip_acceleration", "ex2.tip_acceleration[1]"),
        ("ex4_answer_tau_moving", "not the fastest decrease"),
    ] {
        assert_eq!(by(n).status, Status::Failed, "{n}");
        assert!(by(n).message.contains(needle), "{n}: {}", by(n).message);
        assert!(by(n).message.contains("expected") || n.contains("equilibria") || n.contains("ex4") || n.contains("a_Y"), "{n}: a point of difference: {}", by(n).message);
    }
    // The same report exports to Gradescope as code grading does, in its documented format.
    let gs = report.to_gradescope();
    assert_eq!(gs["tests"].as_array().map(|t| t.len()), Some(11));
    assert_eq!(gs["score"], 8.0);
    let errors = schema::Schema::load("gradescope-results.schema.json").errors("results", &gs);
    assert!(errors.is_empty(), "the export is outside Gradescope's format: {errors:?}");
}

/// D4: the text's `g₁ = a₄g₀ cos q₁ sin q₂ + …` is rejected, naming the term; the MATLAB's
/// `a₄g₀ sin q₁ cos q₂` is accepted.
#[test]
fn d4_text_gravity_is_rejected_and_its_correction_accepted() {
    let mut f = official();
    f.ex2.g = Some(strings(&["a4*g0*cos(q1)*sin(q2) + a5*g0*sin(q1) + a6*g0*cos(q1)", "a4*g0*cos(q1)*sin(q2)"]));
    fails_with(&f, "ex2_answer_g", &["ex2.g[0]", "expected", "got", "the term `a4*g0*cos(q1)*sin(q2)` should be a term in sin q1 cos q2"]);
    passes(&official(), "ex2_answer_g");
}

/// D5: the text's `Y₂₂ = sin q₂ cos q₂ q̇₁ q̇₂` is rejected (Y a ≠ τ, the entry named); the
/// MATLAB's `q̇₁² sin q₂ cos q₂` is accepted.
#[test]
fn d5_text_regressor_entry_is_rejected_and_its_correction_accepted() {
    let mut f = official();
    let mut y = f.ex2.y.clone().expect("Y");
    y[1][1] = "sin(q2)*cos(q2)*dq1*dq2".into();
    f.ex2.y = Some(y);
    fails_with(&f, "ex2_answer_a_Y", &["Y a ≠ τ", "row 2", "ex2.Y[1][1]", "sin q2 cos q2 dq1²"]);
    passes(&official(), "ex2_answer_a_Y");
}

/// D6: the text's `τ_d1 = a₅g₀ + a₄(√2/2)g₀ sin 2t + a₆g₀ cos 2t` is rejected (its `a₅g₀`
/// lost the `sin 2t`); `(a₅ + a₄√2/2) g₀ sin 2t + a₆g₀ cos 2t` is accepted.
#[test]
fn d6_text_desired_torque_is_rejected_and_its_correction_accepted() {
    let mut f = official();
    f.ex2.tau_d = Some(strings(&["a5*g0 + a4*sqrt(2)/2*g0*sin(2*t) + a6*g0*cos(2*t)", "2*a2 + a4*sqrt(2)/2*g0*cos(2*t)"]));
    fails_with(&f, "ex2_answer_tau_d", &["ex2.tau_d[0]", "the term `a5*g0` should be a term in sin 2t"]);
    passes(&official(), "ex2_answer_tau_d");
}

fn with_folded(f: &mut AnswerFile, folded: &[&str]) {
    let mut e = f.ex2.equilibria.clone().expect("equilibria");
    e.truncate(6);
    for q1 in folded {
        e.push(EquilibriumAnswer { q: strings(&[q1, "pi"]), when: None });
    }
    f.ex2.equilibria = Some(e);
}

/// D8: the text's `q₂ = π ⇒ q₁ = ±2 arctan((a₄ − a₅ ± √((a₄+a₅)² + a₆²))/a₆)` gives points
/// that are not equilibria (rejected, with g there); the MATLAB comment's
/// `2 arctan((a₅ − a₄ ± √((a₄−a₅)² + a₆²))/a₆)` is accepted.
#[test]
fn d8_text_folded_equilibria_are_rejected_and_their_correction_accepted() {
    let mut f = official();
    let text = [
        "2*atan((a4 - a5 + sqrt((a4 + a5)^2 + a6^2))/a6)",
        "2*atan((a4 - a5 - sqrt((a4 + a5)^2 + a6^2))/a6)",
        "-2*atan((a4 - a5 + sqrt((a4 + a5)^2 + a6^2))/a6)",
        "-2*atan((a4 - a5 - sqrt((a4 + a5)^2 + a6^2))/a6)",
    ];
    with_folded(&mut f, &text);
    fails_with(&f, "ex2_answer_equilibria", &["ex2.equilibria[", "is not an equilibrium: g = ("]);
    let mut f = official();
    with_folded(&mut f, &["2*atan((a5 - a4 + sqrt((a4 - a5)^2 + a6^2))/a6)", "2*atan((a5 - a4 - sqrt((a4 - a5)^2 + a6^2))/a6)"]);
    passes(&f, "ex2_answer_equilibria");
}

/// D9: the MATLAB comment's condition `a5 < a4` is rejected: at parameters where it is
/// false but `|a5| ≤ |a4|`, the equilibria exist and the feedback says the condition is
/// false there; `|a5| ≤ |a4|` is accepted (checked at parameters on both sides).
#[test]
fn d9_matlab_existence_condition_is_rejected_and_its_correction_accepted() {
    let mut f = official();
    let mut e = f.ex2.equilibria.clone().expect("equilibria");
    for x in e.iter_mut().take(4) {
        x.when = Some("a5 < a4".into());
    }
    f.ex2.equilibria = Some(e);
    fails_with(&f, "ex2_answer_equilibria", &["is missing from your list", "its condition `a5 < a4` is false here"]);
    // No condition at all: the arccosine is undefined where the family does not exist.
    let mut f = official();
    let mut e = f.ex2.equilibria.clone().expect("equilibria");
    e[0].when = None;
    f.ex2.equilibria = Some(e);
    fails_with(&f, "ex2_answer_equilibria", &["is undefined", "outside [−1, 1]", "give the condition under which it exists"]);
    passes(&official(), "ex2_answer_equilibria");
}

/// D10: the MATLAB's `p̈ = J_yz M J_yzᵀ F` (the text's final formula) is caught by units
/// first — it is not an acceleration — and `J_yz M⁻¹ J_yzᵀ F` is accepted.
#[test]
fn d10_matlab_tip_acceleration_is_rejected_by_units_and_its_correction_accepted() {
    let mut f = official();
    f.ex2.tip_acceleration = Some(strings(&[
        "l2^2*(Fy*((a1 + a2*cos(q2)^2)*cos(q1)^2*cos(q2)^2 + a3*sin(q1)^2*sin(q2)^2) + Fz*a3*sin(q1)*sin(q2)*cos(q2))",
        "a3*l2^2*cos(q2)*(Fy*sin(q1)*sin(q2) + Fz*cos(q2))",
    ]));
    fails_with(&f, "ex2_answer_tip_acceleration", &["is in kg²·m⁵/s²", "but a tip acceleration is in m/s²", "wrong units"]);
    passes(&official(), "ex2_answer_tip_acceleration");
}

/// Another minimal parametrization of a and Y (a1 absorbing a2, g0 absorbed into a4, a5
/// with the other sign) and an equivalent M written in the parameters pass.
#[test]
fn another_parametrization_and_an_equivalent_m_pass() {
    let f = AnswerFile::read(&bundled("correct.toml")).expect("parses");
    passes(&f, "ex2_answer_a_Y");
    let mut f = official();
    f.ex2.m = Some(vec![
        strings(&["Ic1yy + Ic2yy + m1*rc1x^2 + m1*rc1z^2 + m2*(l2 + rc2x)^2 - (Ic2yy - Ic2xx + m2*(l2 + rc2x)^2)*sin(q2)^2", "0"]),
        strings(&["0", "Ic2zz + m2*l2^2 + 2*m2*l2*rc2x + m2*rc2x^2"]),
    ]);
    passes(&f, "ex2_answer_M");
    passes(&f, "ex2_answer_S");
}

/// A non-minimal parametrization (a1 split in two with the same column) satisfies Y a = τ
/// but is rejected as not minimal.
#[test]
fn a_non_minimal_parametrization_is_rejected() {
    let mut f = official();
    let mut a = f.ex2.a.clone().expect("a");
    a[0] = "Ic1yy + Ic2xx".into();
    a.push("m1*(rc1x^2 + rc1z^2)".into());
    f.ex2.a = Some(a);
    let mut y = f.ex2.y.clone().expect("Y");
    y[0].push("ddq1".into());
    y[1].push("0".into());
    f.ex2.y = Some(y);
    fails_with(&f, "ex2_answer_a_Y", &["p = 7 is not minimal", "6 base parameters"]);
}

/// A dimensional slip (a torque plus a length) is caught by units before any number,
/// with the sub-expressions and both units.
#[test]
fn a_dimensional_slip_is_caught_by_units() {
    let mut f = official();
    f.ex2.g = Some(strings(&["a4*g0*sin(q1)*cos(q2) + a5*g0*sin(q1) + a6*g0*cos(q1) + l1", "a4*g0*cos(q1)*sin(q2)"]));
    fails_with(&f, "ex2_answer_g", &["dimensionally inconsistent", "adds a quantity in N·m and one in m"]);
    // Consistent but the wrong units for the deliverable: an entry of M in kg·m.
    let mut f = official();
    f.ex2.m = Some(vec![strings(&["a1 + a2*cos(q2)^2", "0"]), strings(&["0", "a4"])]);
    fails_with(&f, "ex2_answer_M", &["ex2.M[1][1] = `a4` is in kg·m", "an entry of M", "kg·m²"]);
    // A product Y_ik a_k that is not a torque.
    let mut f = official();
    let mut y = f.ex2.y.clone().expect("Y");
    y[0][3] = "sin(q1)*cos(q2)".into();
    f.ex2.y = Some(y);
    fails_with(&f, "ex2_answer_a_Y", &["ex2.Y[0][3]", "their product is in kg·m", "a torque"]);
}

/// A sign slip is attributed to its term: "the coefficient of sin q1 cos q2 (the term …)
/// is wrong by a factor −1".
#[test]
fn a_sign_slip_is_attributed_to_its_term() {
    let mut f = official();
    f.ex2.g = Some(strings(&["-a4*g0*sin(q1)*cos(q2) + a5*g0*sin(q1) + a6*g0*cos(q1)", "a4*g0*cos(q1)*sin(q2)"]));
    fails_with(&f, "ex2_answer_g", &["the coefficient of sin q1 cos q2 (the term `-a4*g0*sin(q1)*cos(q2)`) is wrong by a factor −1 (a sign)"]);
    let mut f = official();
    f.ex2.m = Some(vec![strings(&["a1 + a2*cos(q2)", "0"]), strings(&["0", "a3"])]);
    fails_with(&f, "ex2_answer_M", &["the term `a2*cos(q2)` should be a term in cos² q2"]);
}

/// S is judged by its own mathematics: S q̇ = c and Ṁ − 2S skew with Ṁ from the student's
/// own M; an S with S q̇ = c that is not skew fails, and a right S with a wrong M is told so.
#[test]
fn s_is_judged_by_its_own_mathematics() {
    let mut f = official();
    f.ex2.s = Some(vec![strings(&["-2*a2*dq2*cos(q2)*sin(q2)", "0"]), strings(&["a2*dq1*cos(q2)*sin(q2)", "0"])]);
    fails_with(&f, "ex2_answer_S", &["Ṁ − 2S is not skew-symmetric (Ṁ from your M)"]);
    let mut f = official();
    f.ex2.s = Some(vec![strings(&["-a2*dq2*cos(q2)*sin(q2)", "a2*dq1*cos(q2)*sin(q2)"]), strings(&["-a2*dq1*cos(q2)*sin(q2)", "0"])]);
    fails_with(&f, "ex2_answer_S", &["S q̇ ≠ c"]);
    let mut f = official();
    f.ex2.m = Some(vec![strings(&["a1 + a2*cos(q2)", "0"]), strings(&["0", "a3"])]);
    fails_with(&f, "ex2_answer_S", &["it is your M that is wrong"]);
}

/// Balancing: an incomplete set of equations fails (g does not vanish); the trivial or
/// unphysical ways out (a massless link, g0 = 0, a negative mass) are rejected with that
/// reason; an inequality is not a balancing equation; the equations in the a_k pass.
#[test]
fn balancing_rejects_incomplete_trivial_and_unphysical_conditions() {
    let mut f = official();
    let mut set = |b: &[&str]| {
        f.ex2.balancing = Some(strings(b));
        f.clone()
    };
    fails_with(&set(&["rc1x = 0", "rc1z = 0"]), "ex2_answer_balancing", &["g(q) does not vanish"]);
    fails_with(&set(&["m2 = 0", "rc1x = 0", "rc1z = 0"]), "ex2_answer_balancing", &["m2 = 0.0000", "massless"]);
    fails_with(&set(&["g0 = 0"]), "ex2_answer_balancing", &["g0 = 0.0000", "removing gravity is not balancing it"]);
    fails_with(&set(&["m1 = -m2", "rc2x = -l2", "rc1x = 0", "rc1z = 0"]), "ex2_answer_balancing", &["a negative mass is unphysical"]);
    // A mass equated to a number is dimensionally inconsistent.
    fails_with(&set(&["m1 = -1"]), "ex2_answer_balancing", &["compares `m1`, in kg, with `-1`, dimensionless"]);
    fails_with(&set(&["rc2x <= -l2"]), "ex2_answer_balancing", &["is not an equation"]);
    passes(&set(&["a4 = 0 and a5 = 0 and a6 = 0"]), "ex2_answer_balancing");
}

/// Exercise 4 is judged by optimality: any torque in the box for a joint at rest passes,
/// one beyond its bound fails, and one that is undefined at rest (`−T q̇/|q̇|`) is
/// reported as undefined there, never a crash.
#[test]
fn exercise_4_is_judged_by_optimality() {
    let mut f = official();
    f.ex4.tau_moving = Some(strings(&["-T1*sign(dq1) + 0.5*T1*(1 - abs(sign(dq1)))", "-T2*sign(dq2)"]));
    passes(&f, "ex4_answer_tau_moving");
    f.ex4.tau_moving = Some(strings(&["-2*T1*sign(dq1)", "-T2*sign(dq2)"]));
    fails_with(&f, "ex4_answer_tau_moving", &["exceeds its bound T1"]);
    f.ex4.tau_moving = Some(strings(&["-T1*dq1/abs(dq1)", "-T2*sign(dq2)"]));
    fails_with(&f, "ex4_answer_tau_moving", &["is undefined at this point", "is zero: division by zero", "dq1 = 0.0000"]);
    f.ex4.tau_rest = Some(strings(&["g1", "g2"]));
    fails_with(&f, "ex4_answer_tau_rest", &["is not the minimiser of Ë", "yours is 2 times the optimum"]);
}

/// A parse error points at the column.
#[test]
fn a_parse_error_points_at_the_column() {
    let mut f = official();
    f.ex2.g = Some(strings(&["a4*g0*sin(q1)*cos(q2) + * a5", "a4*g0*cos(q1)*sin(q2)"]));
    fails_with(&f, "ex2_answer_g", &["ex2.g[0]", "column 25", "unexpected `*`"]);
    f.ex2.g = Some(strings(&["a4*g0*sin(q1)*cos(q2", "0"]));
    fails_with(&f, "ex2_answer_g", &["column 21", "expected `)`"]);
    f.ex2.g = Some(strings(&["2t", "0"]));
    fails_with(&f, "ex2_answer_g", &["column 2", "write the product with `*`"]);
}

/// An unknown symbol is named, with the valid ones listed; a known symbol where it does
/// not belong (q̇ in M) is named with what it is.
#[test]
fn unknown_symbols_are_named_with_the_valid_ones() {
    let mut f = official();
    f.ex2.m = Some(vec![strings(&["a1 + a2*cos(qq2)^2", "0"]), strings(&["0", "a3"])]);
    fails_with(&f, "ex2_answer_M", &["unknown symbol `qq2`", "valid here: q1 q2 l1 l2 g0 m1 m2 rc1x", "a1 a2 a3 a4 a5 a6"]);
    f.ex2.m = Some(vec![strings(&["a1 + a2*cos(q2)^2 + dq1", "0"]), strings(&["0", "a3"])]);
    fails_with(&f, "ex2_answer_M", &["`dq1` (joint 1 velocity (rad/s)) cannot appear in M(q)"]);
    f.ex2.m = Some(vec![strings(&["a1 + a7", "0"]), strings(&["0", "a3"])]);
    fails_with(&f, "ex2_answer_M", &["`a7` is not defined: ex2.a defines a1 … a6"]);
}

/// A formula undefined at some sample points (square root of a negative number) is
/// reported as such, with the point, never a crash.
#[test]
fn a_formula_undefined_at_sample_points_is_reported() {
    let mut f = official();
    f.ex2.m = Some(vec![strings(&["a1 + a2*cos(q2)^2 + 0*sqrt(cos(q2))", "0"]), strings(&["0", "a3"])]);
    fails_with(&f, "ex2_answer_M", &["is undefined at this point", "`cos(q2)` is negative", "square root is undefined", "q2 = "]);
}

/// Evaluation is bounded: a 1 MB formula and a deeply nested one are refused at once with
/// a clear message.
#[test]
fn huge_and_deeply_nested_formulas_are_refused_quickly() {
    let start = Instant::now();
    let mut f = official();
    let huge = vec!["a1"; 350_000].join("+");
    assert!(huge.len() > 1_000_000);
    f.ex2.m = Some(vec![vec![huge, "0".into()], strings(&["0", "a3"])]);
    fails_with(&f, "ex2_answer_M", &["characters long; at most 20000"]);
    let deep = format!("{}a1{}", "(".repeat(100_000), ")".repeat(100_000));
    f.ex2.m = Some(vec![vec![deep, "0".into()], strings(&["0", "a3"])]);
    fails_with(&f, "ex2_answer_M", &["characters long"]);
    let deep = format!("{}a1{}", "(".repeat(5_000), ")".repeat(5_000));
    f.ex2.m = Some(vec![vec![deep, "0".into()], strings(&["0", "a3"])]);
    fails_with(&f, "ex2_answer_M", &["nested more than 60 levels deep"]);
    let wide = vec!["sin(q2)"; 2_000].join("*");
    f.ex2.m = Some(vec![vec![wide, "0".into()], strings(&["0", "a3"])]);
    fails_with(&f, "ex2_answer_M", &["more than 5000 nodes"]);
    // The longest chain the bounds allow (2 499 terms, a left spine as deep) is graded
    // like any formula, within a test thread's stack.
    let long = format!("a1 + a2*cos(q2)^2 + {}", vec!["0*q1"; 800].join(" + "));
    f.ex2.m = Some(vec![vec![long, "0".into()], strings(&["0", "a3"])]);
    passes(&f, "ex2_answer_M");
    let long = vec!["q1"; 2_499].join("+");
    f.ex2.m = Some(vec![vec![long, "0".into()], strings(&["0", "a3"])]);
    fails_with(&f, "ex2_answer_M", &["is dimensionless, but an entry of M"]);
    let long = format!("a1 + a2*cos(q2)^2 + 0*({})", vec!["q1"; 2_400].join("+"));
    f.ex2.m = Some(vec![vec![long, "0".into()], strings(&["0", "a3"])]);
    passes(&f, "ex2_answer_M");
    // Absurd units are reported, never an overflow.
    f.ex2.m = Some(vec![strings(&["l1^100*l1^100*l1^100", "0"]), strings(&["0", "a3"])]);
    fails_with(&f, "ex2_answer_M", &["wrong units for the deliverable"]);
    f.ex2.m = Some(vec![strings(&["g0^100", "0"]), strings(&["0", "a3"])]);
    fails_with(&f, "ex2_answer_M", &["`g0^100` has absurd units"]);
    assert!(start.elapsed().as_secs_f64() < 5.0, "took {:?}", start.elapsed());
}

/// The answer file refuses unknown keys, naming the key and its line.
#[test]
fn an_unknown_key_in_the_answer_file_is_named() {
    let e = AnswerFile::parse("answers.toml", "[ex2]\nMass = [[\"a1\"]]\n").expect_err("refused");
    let AnswerError::File { why, .. } = &e else { panic!("{e}") };
    assert!(why.contains("line 2") && why.contains("Mass"), "{why}");
}

/// The points file gives the deliverables their points (names `ex2_answer_*`,
/// `ex4_answer_*`), and a missing deliverable is "not implemented", never a wrong answer.
#[test]
fn points_file_and_missing_deliverables() {
    let points = Points::parse("points.toml", "[checks.ex2_answer_M]\npoints = 5\nvisibility = \"hidden\"\n").expect("accepted");
    let mut f = official();
    f.ex2.c = None;
    let r = report(&f, &Seed::number(DEFAULT_SEED), &points);
    let m = r.results.iter().find(|x| x.name == "ex2_answer_M").expect("M");
    assert_eq!((m.max_points, m.points, m.visibility.as_str()), (5.0, 5.0, "hidden"));
    let c = r.results.iter().find(|x| x.name == "ex2_answer_c").expect("c");
    assert_eq!(c.status, Status::NotImplemented);
    assert!(Points::parse("p", "[checks.ex2_answer_Q]\npoints = 1\n").is_err());
}

/// The grading does not depend on luck: at 60 seeds the correct file scores 100 % and the
/// student file 8 of 23 (the boundary cases of the random parameters, such as
/// |a5| = |a4|, are not test points).
#[test]
fn the_bundled_files_score_the_same_at_many_seeds() {
    let points = Points::default_file().expect("points");
    let correct = AnswerFile::read(&bundled("correct.toml")).expect("parses");
    let student = AnswerFile::read(&bundled("student.toml")).expect("parses");
    for seed in 0..60u64 {
        let seed = Seed::number(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15));
        let r = report(&correct, &seed, &points);
        assert_eq!(r.score(), 23.0, "seed {}: {}", seed.value, r.to_table());
        let r = report(&student, &seed, &points);
        assert_eq!(r.score(), 8.0, "seed {}: {}", seed.value, r.to_table());
    }
}

/// The README's worked feedback is the tool's real output (the student file's g).
#[test]
fn the_readme_quotes_real_feedback() {
    let readme = include_str!("../README.md");
    let report = check_path(&bundled("student.toml"), &Seed::number(DEFAULT_SEED)).expect("grades");
    let g = report.results.iter().find(|r| r.name == "ex2_answer_g").expect("g");
    assert!(readme.contains(&g.message), "the README's worked feedback is out of date; the tool says:\n{}", g.message);
    assert!(readme.contains(&report.summary()), "the README's table is out of date: {}", report.summary());
}

proptest::proptest! {
    #![proptest_config(proptest::test_runner::Config { cases: 300, failure_persistence: None, ..Default::default() })]
    /// Any text as a formula — valid, invalid, undefined, absurd — gives a verdict, never a
    /// panic: parsing, units, evaluation and feedback are total.
    #[test]
    fn any_text_as_a_formula_gives_a_verdict(text in "[a-z0-9 ()+*/^,.<=!-]{0,40}|(sin|cos|sqrt|acos|q1|q2|a4|g0|\\(|\\)|\\+|-|\\*|/|\\^|0|1|2|\\.5| ){0,30}") {
        let mut f = official();
        f.ex2.g = Some(vec![text.clone(), "a4*g0*cos(q1)*sin(q2)".into()]);
        let ctx = properties::answers::deliverables::Context::new(&f);
        let mut sampler = properties::answers::sample::Sampler::new(DEFAULT_SEED);
        let _ = properties::answers::deliverables::gravity_terms(&f, &ctx, &mut sampler);
        f.ex2.balancing = Some(vec![text.clone()]);
        let _ = properties::answers::deliverables::balancing(&f, &ctx, &mut sampler);
    }
}

/// A huge exponent is named as it was written, not in 309 digits.
#[test]
fn an_absurd_exponent_is_written_as_given() {
    let mut f = official();
    f.ex2.g = Some(strings(&["m1^1e308*g0*l2", "a4*g0*cos(q1)*sin(q2)"]));
    let message = fails_with(&f, "ex2_answer_g", &["to the power 1e308"]);
    assert!(message.len() < 300, "{message}");
}

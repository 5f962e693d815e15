//! `oracle::eval`: a planar 2R arm against its textbook closed forms, the example fixture
//! (the robot of Exercise 2) against the exercise's closed forms, and every error class
//! with its message.

use oracle::eval::{evaluate, evaluate_str};
use oracle::exam::ex2::closed_form;
use serde_json::{json, Value};

const L1: f64 = 0.8;
const L2: f64 = 0.6;
const LC1: f64 = 0.35;
const LC2: f64 = 0.25;
const M1: f64 = 2.5;
const M2: f64 = 1.5;
const I1: f64 = 0.07;
const I2: f64 = 0.04;
const G0: f64 = 9.81;

/// A planar 2R arm in the vertical (x, y) plane, gravity `−g₀ y`; link `i` has its centre of
/// mass at distance `lc_i` from joint `i` (DH frame `i` sits at the distal joint, so
/// `com = (lc_i − l_i, 0, 0)`) and inertia `I_i` about `z` at the centre of mass.
fn planar_2r() -> Value {
    let link = |l: f64, lc: f64, m: f64, i: f64| {
        json!({"type": "R", "alpha": 0.0, "a": l, "mass": m, "com": [lc - l, 0.0, 0.0],
               "inertia": [[0.001, 0.0, 0.0], [0.0, i, 0.0], [0.0, 0.0, i]]})
    };
    json!({"gravity": [0.0, -G0, 0.0],
           "links": [link(L1, LC1, M1, I1), link(L2, LC2, M2, I2)]})
}

fn input(robot: Value, states: Value) -> Value {
    json!({"robot": robot, "states": states})
}

fn vector(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

fn matrix(v: &Value) -> Vec<Vec<f64>> {
    v.as_array().expect("rows").iter().map(vector).collect()
}

fn close(what: &str, got: &[f64], want: &[f64]) {
    assert_eq!(got.len(), want.len(), "{what}: length");
    for (k, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(
            (g - w).abs() <= 1e-12 * (1.0 + w.abs()),
            "{what}[{k}]: got {g}, want {w}"
        );
    }
}

fn close_m(what: &str, got: &[Vec<f64>], want: &[Vec<f64>]) {
    assert_eq!(got.len(), want.len(), "{what}: rows");
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        close(&format!("{what}[{i}]"), g, w);
    }
}

#[test]
fn planar_2r_matches_the_textbook_closed_forms() {
    let (q, dq, ddq): ([f64; 2], [f64; 2], [f64; 2]) = ([0.4, -1.1], [0.7, -0.3], [1.2, 0.5]);
    let wrench: [f64; 6] = [2.0, -1.0, 0.0, 0.0, 0.0, 0.3];
    let out = evaluate(&input(
        planar_2r(),
        json!([{"q": q, "dq": dq, "ddq": ddq, "wrench": wrench}, {"q": q, "dq": dq, "ddq": ddq}]),
    ))
    .expect("valid input");
    assert_eq!(out["warnings"], json!([]));
    let results = out["results"].as_array().expect("results");
    assert_eq!(results.len(), 2);
    let r = &results[0];
    let keys: Vec<&str> = r.as_object().unwrap().keys().map(String::as_str).collect();
    assert_eq!(keys, ["M", "c", "g", "tau", "J", "S", "dM"]);

    let (s1, c1) = q[0].sin_cos();
    let (s2, c2) = q[1].sin_cos();
    let (s12, c12) = (q[0] + q[1]).sin_cos();
    let m11 = I1 + I2 + M1 * LC1 * LC1 + M2 * (L1 * L1 + LC2 * LC2 + 2.0 * L1 * LC2 * c2);
    let m12 = I2 + M2 * (LC2 * LC2 + L1 * LC2 * c2);
    let m22 = I2 + M2 * LC2 * LC2;
    let h = -M2 * L1 * LC2 * s2;
    let c = [
        h * (2.0 * dq[0] * dq[1] + dq[1] * dq[1]),
        -h * dq[0] * dq[0],
    ];
    let g = [
        (M1 * LC1 + M2 * L1) * G0 * c1 + M2 * LC2 * G0 * c12,
        M2 * LC2 * G0 * c12,
    ];
    let jac = [
        [-L1 * s1 - L2 * s12, -L2 * s12],
        [L1 * c1 + L2 * c12, L2 * c12],
        [0.0, 0.0],
        [0.0, 0.0],
        [0.0, 0.0],
        [1.0, 1.0],
    ];
    let jt_f = |k: usize| (0..6).map(|r| jac[r][k] * wrench[r]).sum::<f64>();
    let tau0 = [
        m11 * ddq[0] + m12 * ddq[1] + c[0] + g[0],
        m12 * ddq[0] + m22 * ddq[1] + c[1] + g[1],
    ];

    close_m("M", &matrix(&r["M"]), &[vec![m11, m12], vec![m12, m22]]);
    close("c", &vector(&r["c"]), &c);
    close("g", &vector(&r["g"]), &g);
    close(
        "tau (with wrench)",
        &vector(&r["tau"]),
        &[tau0[0] + jt_f(0), tau0[1] + jt_f(1)],
    );
    close("tau (no wrench)", &vector(&results[1]["tau"]), &tau0);
    close_m("J", &matrix(&r["J"]), &jac.map(|row| row.to_vec()));
    close_m(
        "S",
        &matrix(&r["S"]),
        &[vec![h * dq[1], h * (dq[0] + dq[1])], vec![-h * dq[0], 0.0]],
    );
    close_m(
        "dM",
        &matrix(&r["dM"]),
        &[vec![2.0 * h * dq[1], h * dq[1]], vec![h * dq[1], 0.0]],
    );
}

#[test]
fn the_example_fixture_matches_the_closed_forms_of_exercise_2() {
    let text =
        std::fs::read_to_string(oracle::exam::fixture::fixtures_dir().join("eval_example.json"))
            .expect("fixture");
    let out = evaluate_str(&text).expect("valid fixture");
    let p = closed_form::Ex2Parameters {
        l1: 0.5,
        l2: 0.4,
        g0: 9.81,
        m1: 3.0,
        m2: 2.0,
        rc1: [0.1, -0.2, 0.05],
        rc2x: -0.2,
        ic1: [
            [0.020, 0.001, -0.002],
            [0.001, 0.030, 0.0015],
            [-0.002, 0.0015, 0.025],
        ],
        ic2: [0.004, 0.030, 0.031],
    };
    let a = closed_form::coefficients(&p);
    let states = serde_json::from_str::<Value>(&text).unwrap()["states"].clone();
    for (k, (state, r)) in states
        .as_array()
        .unwrap()
        .iter()
        .zip(out["results"].as_array().unwrap())
        .enumerate()
    {
        let q: [f64; 2] = vector(&state["q"]).try_into().unwrap();
        let dq: [f64; 2] = vector(&state["dq"]).try_into().unwrap();
        let rows = |m: [[f64; 2]; 2]| m.map(|row| row.to_vec()).to_vec();
        let tol = |what: &str, got: Vec<Vec<f64>>, want: Vec<Vec<f64>>| {
            for (g, w) in got.iter().flatten().zip(want.iter().flatten()) {
                assert!(
                    (g - w).abs() < 1e-12,
                    "state {k}, {what}: got {got:?}, want {want:?}"
                );
            }
        };
        tol(
            "M",
            matrix(&r["M"]),
            rows(closed_form::inertia_matrix(&a, q)),
        );
        tol(
            "S",
            matrix(&r["S"]),
            rows(closed_form::factorization(&a, q, dq)),
        );
        tol(
            "dM",
            matrix(&r["dM"]),
            rows(closed_form::inertia_matrix_rate(&a, q, dq)),
        );
        tol(
            "c",
            vec![vector(&r["c"])],
            vec![closed_form::velocity_terms(&a, q, dq).to_vec()],
        );
        tol(
            "g",
            vec![vector(&r["g"])],
            vec![closed_form::gravity(&a, p.g0, q).to_vec()],
        );
    }
    // Second state: at rest with a tip force (0, 1, 0.5): τ = g + Jᵀ F_e.
    let r = &out["results"][1];
    let (tau, g, j) = (vector(&r["tau"]), vector(&r["g"]), matrix(&r["J"]));
    for i in 0..2 {
        let jt_f = j[1][i] * 1.0 + j[2][i] * 0.5;
        assert!(
            (tau[i] - g[i] - jt_f).abs() < 1e-12,
            "τ_{i} = {}, g + JᵀF = {}",
            tau[i],
            g[i] + jt_f
        );
    }
}

#[test]
fn angle_strings_prismatic_joints_and_lenient_warnings() {
    let robot = json!({"gravity": [0.0, 0.0, -9.81], "lenient": true, "links": [
        {"type": "R", "alpha": "pi/2", "a": 0.0, "mass": 0.0, "com": [0.0, 0.0, 0.0],
         "inertia": [[0.0, 0.0, 0.0], [0.0, 0.35, 0.0], [0.0, 0.0, 0.0]]},
        {"type": "P", "alpha": "-90deg", "a": 0.1, "theta": "pi/4", "d": 0.2, "mass": 1.0,
         "com": [0.0, 0.0, -0.1], "inertia": [[0.01, 0.0, 0.0], [0.0, 0.01, 0.0], [0.0, 0.0, 0.01]]}]});
    let out = evaluate(&input(
        robot.clone(),
        json!([{"q": [0.3, 0.5], "dq": [0.1, 0.2], "ddq": [0.0, 0.0]}]),
    ))
    .expect("lenient robot");
    let warnings = out["warnings"].as_array().unwrap();
    // Massless with inertia, and 0 + 0 < 0.35 (triangle inequality), as for the PUMA 560.
    assert_eq!(warnings.len(), 2, "{warnings:?}");
    assert!(
        warnings[0]
            .as_str()
            .unwrap()
            .starts_with("robot.links[0] (link 1): massless body"),
        "{warnings:?}"
    );
    assert!(
        warnings[1].as_str().unwrap().starts_with(
            "robot.links[0] (link 1): principal moments violate the triangle inequality"
        ),
        "{warnings:?}"
    );
    // Prismatic joint 2 acts along z_1 = (sin q1, −cos q1, 0) for α1 = π/2; it adds no angular velocity.
    let j = matrix(&out["results"][0]["J"]);
    close(
        "J column 2",
        &j.iter().map(|row| row[1]).collect::<Vec<_>>(),
        &[0.3f64.sin(), -0.3f64.cos(), 0.0, 0.0, 0.0, 0.0],
    );

    let mut strict = robot;
    strict["lenient"] = json!(false);
    let e = evaluate(&input(strict, json!([]))).unwrap_err().to_string();
    assert!(
        e.contains("robot.links[0].inertia") && e.contains("massless") && e.contains("lenient"),
        "{e}"
    );
}

/// `evaluate` on a modified copy of a valid 2R input must fail with a message containing
/// every one of `needles`.
fn rejects(edit: impl FnOnce(&mut Value), needles: &[&str]) {
    let mut v = input(
        planar_2r(),
        json!([{"q": [0.1, 0.2], "dq": [0.0, 0.0], "ddq": [0.0, 0.0]},
                                          {"q": [0.1, 0.2], "dq": [0.0, 0.0], "ddq": [0.0, 0.0]},
                                          {"q": [0.1, 0.2], "dq": [0.0, 0.0], "ddq": [0.0, 0.0]}]),
    );
    edit(&mut v);
    let message = match evaluate(&v) {
        Ok(out) => panic!("accepted {v}: {out}"),
        Err(e) => e.to_string(),
    };
    for needle in needles {
        assert!(
            message.contains(needle),
            "message {message:?} lacks {needle:?}"
        );
    }
}

#[test]
fn wrong_lengths_name_the_item() {
    rejects(
        |v| v["states"][2]["dq"] = json!([0.0]),
        &["wrong shape for states[2].dq: expected 2, got 1"],
    );
    rejects(
        |v| v["states"][0]["q"] = json!([0.0, 0.0, 0.0]),
        &["states[0].q", "expected 2, got 3"],
    );
    rejects(
        |v| v["states"][1]["wrench"] = json!([0.0, 0.0, 0.0, 0.0, 0.0]),
        &["states[1].wrench", "expected 6, got 5"],
    );
    rejects(
        |v| v["robot"]["gravity"] = json!([0.0, -9.81]),
        &["robot.gravity", "expected 3, got 2"],
    );
    rejects(
        |v| v["robot"]["links"][1]["com"] = json!([0.0, 0.0]),
        &["robot.links[1].com", "expected 3, got 2"],
    );
    rejects(
        |v| v["robot"]["links"][0]["inertia"] = json!([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]),
        &["robot.links[0].inertia (rows)", "expected 3, got 2"],
    );
    rejects(
        |v| v["robot"]["links"][0]["inertia"][2] = json!([0.0, 1.0]),
        &["robot.links[0].inertia[2]", "expected 3, got 2"],
    );
    rejects(
        |v| v["robot"]["links"] = json!([]),
        &["robot.links", "at least one link"],
    );
}

#[test]
fn missing_unknown_and_mistyped_fields_are_named() {
    rejects(
        |v| {
            v["states"][1].as_object_mut().unwrap().remove("ddq");
        },
        &["states[1]", "missing field \"ddq\""],
    );
    rejects(
        |v| {
            v.as_object_mut().unwrap().remove("robot");
        },
        &["missing field \"robot\""],
    );
    rejects(
        |v| v["states"][0]["qdot"] = json!([0.0, 0.0]),
        &["states[0]", "unknown field \"qdot\""],
    );
    rejects(
        |v| v["robot"]["links"][0]["mas"] = json!(1.0),
        &["robot.links[0]", "unknown field \"mas\""],
    );
    rejects(|v| v["extra"] = json!(1), &["unknown field \"extra\""]);
    rejects(
        |v| v["states"][0]["q"][1] = json!("0.2"),
        &["states[0].q[1]", "expected a number, got a string"],
    );
    rejects(
        |v| v["states"] = json!({}),
        &["states", "expected an array, got an object"],
    );
    rejects(
        |v| v["robot"]["lenient"] = json!("yes"),
        &["robot.lenient", "expected a boolean"],
    );
    rejects(|v| *v = json!([1, 2]), &["input", "expected an object"]);
    rejects(
        |v| v["robot"]["links"][1]["alpha"] = json!("ninety"),
        &["robot.links[1].alpha", "bad angle \"ninety\""],
    );
    rejects(
        |v| v["robot"]["links"][1]["alpha"] = json!("half*pi"),
        &["robot.links[1].alpha", "bad coefficient"],
    );
}

#[test]
fn unknown_joint_types_are_rejected() {
    rejects(
        |v| v["robot"]["links"][1]["type"] = json!("S"),
        &[
            "robot.links[1].type",
            "unknown joint type \"S\"",
            "\"R\"",
            "\"P\"",
        ],
    );
    rejects(
        |v| v["robot"]["links"][0]["type"] = json!(1),
        &["robot.links[0].type", "got a number"],
    );
}

#[test]
fn invalid_inertias_are_rejected() {
    rejects(
        |v| v["robot"]["links"][1]["mass"] = json!(-1.0),
        &["physically invalid robot.links[1].mass", "negative mass"],
    );
    rejects(
        |v| v["robot"]["links"][0]["inertia"][0][1] = json!(0.01),
        &["robot.links[0].inertia", "not symmetric"],
    );
    rejects(
        |v| {
            v["robot"]["links"][0]["inertia"] =
                json!([[0.01, 0.0, 0.0], [0.0, 0.01, 0.0], [0.0, 0.0, 0.05]])
        },
        &["robot.links[0].inertia", "triangle inequality", "lenient"],
    );
    rejects(
        |v| v["robot"]["links"][1]["inertia"][2][2] = json!(-0.04),
        &["robot.links[1].inertia", "not positive semidefinite"],
    );
}

#[test]
fn non_finite_numbers_are_rejected() {
    // JSON has no NaN/∞: a literal overflowing f64 is refused by the parser…
    for text in [
        r#"{"robot": {"gravity": [0, 0, -1e999], "links": []}, "states": []}"#,
        r#"{"robot": {"gravity": [0, 0, -9.81], "links": []}, "states": [{"q": [1e400]}]}"#,
    ] {
        let e = evaluate_str(text).unwrap_err().to_string();
        assert!(
            e.contains("number out of range")
                && e.contains("finite f64")
                && e.contains("line 1 column"),
            "{e}"
        );
    }
    // …and angle strings that evaluate to NaN/∞ are refused with their path.
    rejects(
        |v| v["robot"]["links"][0]["alpha"] = json!("inf"),
        &["non-finite value in robot.links[0].alpha: inf"],
    );
    rejects(
        |v| v["robot"]["links"][1]["theta"] = json!("1e999"),
        &["non-finite value in robot.links[1].theta"],
    );
    rejects(
        |v| v["robot"]["links"][1]["theta"] = json!("NaN"),
        &["non-finite value in robot.links[1].theta: NaN"],
    );
    rejects(
        |v| v["robot"]["links"][1]["alpha"] = json!("1e308*pi"),
        &["non-finite value in robot.links[1].alpha"],
    );
    // `json!` turns a non-finite f64 into null, which is no number either.
    rejects(
        |v| v["states"][2]["ddq"][0] = json!(f64::NAN),
        &["states[2].ddq[0]", "expected a number, got null"],
    );
    // Finite inputs whose results overflow are refused rather than written as null.
    rejects(
        |v| v["states"][1]["dq"] = json!([1e200, 0.0]),
        &["states[1]: result c", "finite f64"],
    );
}

#[test]
fn malformed_json_is_rejected() {
    for text in [
        "",
        "{",
        "{\"robot\": }",
        "not json",
        "{\"robot\": {}, \"states\": []} trailing",
    ] {
        let e = evaluate_str(text).unwrap_err().to_string();
        assert!(e.starts_with("cannot read input JSON: "), "{text:?}: {e}");
    }
}

#[test]
fn no_states_give_no_results() {
    let out = evaluate(&input(planar_2r(), json!([]))).expect("valid");
    assert_eq!(out, json!({"results": [], "warnings": []}));
}

/// A JSON robot file (`.json`, the `eval` schema of `robot`) is read with the `eval` rules:
/// the example's robot reads, and a key repeated in one object is an error naming its path.
#[test]
fn json_robot_files_reject_duplicate_keys() {
    use oracle::spec::RobotFile;
    let example: Value = serde_json::from_str(include_str!("../fixtures/eval_example.json")).unwrap();
    let robot = serde_json::to_string_pretty(&example["robot"]).unwrap();
    let dir = std::env::temp_dir().join(format!("oracle-json-robot-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let good = dir.join("robot.json");
    std::fs::write(&good, &robot).unwrap();
    let spec = oracle::spec::RobotSpec::read(&good).expect("a JSON robot file reads");
    assert_eq!(spec.links.len(), 2);
    assert_eq!(spec.links[0].mass, 3.0);
    let bad = dir.join("duplicate.json");
    std::fs::write(&bad, robot.replacen("\"mass\": 3.0", "\"mass\": -1, \"mass\": 3.0", 1)).unwrap();
    let e = oracle::spec::RobotSpec::read(&bad).unwrap_err().to_string();
    let _ = std::fs::remove_dir_all(&dir);
    assert!(e.contains("duplicate.json") && e.contains("links[0].mass: duplicate key at line "), "{e}");
}

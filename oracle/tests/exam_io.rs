//! Reading fixtures and writing answers: TOML errors name the file and the position, never
//! the content; duplicate keys are refused; numbers print in fixed or exponent notation.

use oracle::exam::answers::Answers;
use oracle::exam::ex1::Ex1Fixture;
use oracle::exam::fixture::read_toml;

const EXAM: &str = include_str!("../fixtures/ex1.toml");

/// The `toml` crate refuses a key given twice (unlike serde_json): the error says so and
/// where.
#[test]
fn toml_fixtures_reject_duplicate_keys() {
    let e = Ex1Fixture::from_toml("twice.toml", &EXAM.replace("radius = 0.5", "radius = 0.5\nradius = 0.7")).unwrap_err().to_string();
    assert!(e.contains("twice.toml") && e.contains("duplicate key"), "{e}");
}

/// A file that is not TOML of the schema (here a passwd-style line): the message names the
/// file and the line and column, and echoes none of the file's text.
#[test]
fn toml_errors_name_the_position_not_the_content() {
    let path = std::env::temp_dir().join(format!("oracle-secret-{}.toml", std::process::id()));
    std::fs::write(&path, "root:x:0:0:SECRET:/root:/bin/bash\n").unwrap();
    let e = read_toml::<Ex1Fixture>(&path).unwrap_err().to_string();
    let _ = std::fs::remove_file(&path);
    assert_eq!(e, format!("cannot read {}: line 1, column 34: key with no value, expected `=`", path.display()));
    for (edit, position, key) in [
        (EXAM.replace("radius = 0.5", "radius = \"SECRET\""), "line 10, column 10", "obstacle.radius"),
        (EXAM.replace("radius = 0.5", "radius = 0.5\nSECRET = 1"), "line 11, column 1", "unknown field"),
        (EXAM.replace("q0 = [0.0, \"pi/2\", \"-pi/2\"]", "q0 = [0.0, \"SECRET\", 0.0]"), "line 13, column 6", "bad angle"),
    ] {
        let e = Ex1Fixture::from_toml("f.toml", &edit).unwrap_err().to_string();
        assert!(e.starts_with(&format!("cannot read f.toml: {position}")) && e.contains(key) && !e.contains("SECRET"), "{e}");
    }
}

fn text_of(x: f64) -> String {
    let mut a = Answers::default();
    a.push("x", "a number", x);
    a.to_text().lines().nth(1).unwrap().trim().to_string()
}

/// `|x| ≥ 1e6` and `0 < |x| < 1e-4` print in exponent notation; the rest with 4 decimals;
/// round-off of unit-size data (`|x| < 5e-13`) prints as 0.
#[test]
fn to_text_prints_huge_and_tiny_numbers_in_exponent_notation() {
    for (x, printed) in [
        (0.2155, "0.2155"),
        (-1.6464466, "-1.6464"),
        (999_999.0, "999999.0000"),
        (1e6, "1.000e6"),
        (-2.5e9, "-2.500e9"),
        (1e300, "1.000e300"),
        (1.5e-7, "1.500e-7"),
        (-9.99e-5, "-9.990e-5"),
        (1e-4, "0.0001"),
        (4e-13, "0.0000"),
        (0.0, "0.0000"),
    ] {
        assert_eq!(text_of(x), printed, "{x:e}");
    }
}

//! Variants: the same seed gives the same well-posed exercise; the printed fixture reads back.

use properties::variants;
use std::process::Command;

#[test]
fn same_seed_same_variant_other_seed_other_variant() {
    for seed in [1, 2, 3] {
        let (a, b) = (variants::ex1(seed).unwrap(), variants::ex1(seed).unwrap());
        assert_eq!(format!("{a:?}"), format!("{b:?}"));
        assert!(oracle::exam::ex1::solve(&a).is_ok());
        assert!(oracle::exam::ex2::solve(&variants::ex2(seed).unwrap()).is_ok());
        assert!(oracle::exam::ex4::solve(&variants::ex4(seed).unwrap()).is_ok());
    }
    assert_ne!(format!("{:?}", variants::ex1(1).unwrap()), format!("{:?}", variants::ex1(2).unwrap()));
}

#[test]
fn printed_variant_fixture_reads_back_with_the_same_solution() {
    let bin = env!("CARGO_BIN_EXE_midterm");
    for ex in ["ex1", "ex2", "ex4"] {
        let out = Command::new(bin).args(["exam", ex, "--variant", "11", "--json"]).output().unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let path = std::env::temp_dir().join(format!("midterm-variant-{}-{ex}.toml", std::process::id()));
        std::fs::write(&path, v["fixture"].as_str().unwrap()).unwrap();
        let back = Command::new(bin).args(["exam", ex, "--json", "--fixture", path.to_str().unwrap()]).output().unwrap();
        let _ = std::fs::remove_file(&path);
        assert!(back.status.success(), "{ex}: {}", String::from_utf8_lossy(&back.stderr));
        let w: serde_json::Value = serde_json::from_slice(&back.stdout).unwrap();
        // The fixture is printed to 12 significant digits: every numeric answer agrees to 1e-6.
        close(ex, &v["answers"], &w);
    }
}

fn close(path: &str, a: &serde_json::Value, b: &serde_json::Value) {
    use serde_json::Value as J;
    match (a, b) {
        (J::Number(x), J::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            assert!((x - y).abs() <= 1e-6 * (1.0 + x.abs()), "{path}: {x} vs {y}");
        }
        (J::Array(x), J::Array(y)) => {
            assert_eq!(x.len(), y.len(), "{path}");
            for (i, (p, q)) in x.iter().zip(y).enumerate() {
                close(&format!("{path}[{i}]"), p, q);
            }
        }
        (J::Object(x), J::Object(y)) => {
            assert_eq!(x.len(), y.len(), "{path}");
            for (k, p) in x {
                close(&format!("{path}.{k}"), p, &y[k]);
            }
        }
        (J::String(_), J::String(_)) => {}
        (x, y) => assert_eq!(x, y, "{path}"),
    }
}

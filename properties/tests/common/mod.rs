//! Shared test helpers: insta settings that keep every snapshot in the top-level
//! `snapshots/` folder.

#![allow(dead_code)]

use std::path::Path;

/// Significant digits of floats in snapshots.
pub const SNAPSHOT_DIGITS: usize = 10;

/// insta settings: snapshots in the package's `snapshots/` (the repository's, linked), no module prefix.
pub fn snapshot_settings() -> insta::Settings {
    let mut s = insta::Settings::clone_current();
    s.set_snapshot_path(Path::new(env!("CARGO_MANIFEST_DIR")).join("snapshots"));
    s.set_prepend_module_to_snapshot(false);
    s
}

/// Asserts that `got` equals the official printed value to its printed decimals.
pub fn official(what: &str, got: f64, printed: f64, decimals: i32) {
    let tol = 0.5 * 10f64.powi(-decimals) + 1e-12;
    assert!(
        approx::abs_diff_eq!(got, printed, epsilon = tol),
        "{what}: oracle {got:.10}, official printed {printed} (±{tol:.1e})"
    );
}

pub fn official_vec(what: &str, got: &[f64], printed: &[f64], decimals: i32) {
    assert_eq!(got.len(), printed.len(), "{what}: length");
    for (i, (g, p)) in got.iter().zip(printed).enumerate() {
        official(&format!("{what}[{i}]"), *g, *p, decimals);
    }
}

pub fn official_mat(what: &str, got: &faer::Mat<f64>, printed: &[&[f64]], decimals: i32) {
    assert_eq!(got.nrows(), printed.len(), "{what}: rows");
    for (i, row) in printed.iter().enumerate() {
        assert_eq!(got.ncols(), row.len(), "{what}: columns");
        for (j, p) in row.iter().enumerate() {
            official(&format!("{what}({},{})", i + 1, j + 1), got[(i, j)], *p, decimals);
        }
    }
}

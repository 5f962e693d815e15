//! Cost of one call over the process protocol (`cargo bench -p midterm-cli --bench protocol`).
//!
//! A check graded with `--cmd` makes one JSON-RPC round trip per contract call; this measures
//! that round trip against `midterm serve` (the oracle, so the numbers are the protocol's own
//! overhead: JSON both ways and two pipe hops) and against the stdlib-only Python example,
//! next to the same call in process. Per row: 0.2 s of warm-up, then 15 batches of ~0.1 s;
//! the median and the minimum time per call over the batches. Without `--bench` (as in
//! `cargo test --benches`) every row runs once, as a smoke test.

use faer::Mat;
use oracle::dynamics::Robot;
use oracle::spec::{RobotFile, RobotSpec};
use properties::contract::{Dynamics, Redundancy};
use properties::process::client::ProcessSubmission;
use properties::submissions::Oracle;
use std::hint::black_box;
use std::time::{Duration, Instant};

const WARM_UP: Duration = Duration::from_millis(200);
const BATCH: Duration = Duration::from_millis(100);
const BATCHES: usize = 15;

/// Median and minimum seconds per call of `f` over the batches.
fn measure(mut f: impl FnMut()) -> (f64, f64) {
    let (start, mut calls) = (Instant::now(), 0u32);
    while start.elapsed() < WARM_UP {
        f();
        calls += 1;
    }
    let per_call = start.elapsed().as_secs_f64() / f64::from(calls);
    let iters = ((BATCH.as_secs_f64() / per_call) as u32).max(1);
    let mut batches: Vec<f64> = (0..BATCHES)
        .map(|_| {
            let t = Instant::now();
            for _ in 0..iters {
                f();
            }
            t.elapsed().as_secs_f64() / f64::from(iters)
        })
        .collect();
    batches.sort_by(f64::total_cmp);
    (batches[BATCHES / 2], batches[0])
}

fn format_s(s: f64) -> String {
    if s >= 1e-3 {
        format!("{:.2} ms", s * 1e3)
    } else {
        format!("{:.1} µs", s * 1e6)
    }
}

fn puma() -> Robot {
    let spec = RobotSpec::read(&oracle::exam::fixture::fixtures_dir().join("puma560.toml")).expect("fixtures/puma560.toml reads");
    spec.robot().expect("the PUMA 560 is a valid (lenient) robot").0
}

fn main() {
    oracle::init();
    let measuring = std::env::args().any(|a| a == "--bench");
    let robot = puma();
    let q = [0.3, 0.4, 0.5, 0.6, 0.7, 0.8];
    let j = Mat::from_fn(2, 3, |r, c| 1.0 + r as f64 + 0.5 * c as f64 * (r as f64 - 0.7));
    let timeout = Duration::from_secs(30);
    let serve = ProcessSubmission::new(&format!("{} serve", env!("CARGO_BIN_EXE_midterm")), timeout).expect("midterm serve starts");
    let python_script = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../example-submission/python/student.py");
    let python = std::process::Command::new("python3")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success())
        .then(|| ProcessSubmission::new(&format!("python3 {}", python_script.display()), timeout).expect("python3 starts"));

    let mut rows: Vec<(String, Box<dyn FnMut() + '_>)> = vec![
        ("`pseudoinverse` 2×3, in process (oracle)".into(), Box::new(|| drop(black_box(Oracle.pseudoinverse(black_box(j.as_ref())))))),
        ("`redundancy.pseudoinverse` 2×3, `midterm serve`".into(), Box::new(|| drop(black_box(serve.pseudoinverse(j.as_ref()).expect("served"))))),
        ("`inertia_matrix` PUMA 6R, in process (oracle)".into(), Box::new(|| drop(black_box(Dynamics::inertia_matrix(&Oracle, &robot, black_box(&q)))))),
        ("`dynamics.inertia_matrix` PUMA 6R, `midterm serve`".into(), Box::new(|| drop(black_box(Dynamics::inertia_matrix(&serve, &robot, &q).expect("served"))))),
    ];
    let (robot, j, q) = (&robot, &j, &q);
    if let Some(py) = &python {
        rows.push(("`redundancy.pseudoinverse` 2×3, Python example".into(), Box::new(move || drop(black_box(py.pseudoinverse(j.as_ref()).expect("answered"))))));
        rows.push(("`dynamics.inertia_matrix` PUMA 6R, Python example".into(), Box::new(move || drop(black_box(Dynamics::inertia_matrix(py, robot, q).expect("answered"))))));
    }
    if !measuring {
        for (_, f) in &mut rows {
            f();
        }
        println!("{} benchmarks ran once (pass --bench, as `cargo bench` does, to measure)", rows.len());
        return;
    }
    println!("| call | median | min |\n| --- | ---: | ---: |");
    for (label, f) in &mut rows {
        let (median, min) = measure(f);
        println!("| {label} | {} | {} |", format_s(median), format_s(min));
    }
    if python.is_none() {
        println!("\n(python3 not found: the Python rows were skipped)");
    }
}

//! Per-call cost of the dynamics and kinematics of the oracle (`cargo bench -p midterm-oracle`).
//!
//! A small harness without dependencies (`harness = false`): every measured closure reads
//! its inputs through [`black_box`] and its result goes through [`black_box`]; each
//! measurement warms up for [`WARM_UP`], sizes a batch to last about [`BATCH`], runs
//! [`BATCHES`] batches and reports the median and the minimum over the batches of the time
//! per call. Output: a markdown table, with the targets where there are some.
//!
//! Robots: the PUMA 560 of `fixtures/puma560.toml` (published, physically inconsistent
//! inertias, read leniently) for the 6R rows, random physical nR chains (the generator of
//! the tests, `tests/common`) for the scaling rows.
//!
//! `cargo bench -p midterm-oracle -- <filter>` measures only the rows whose label contains
//! `<filter>`. Without `--bench` on the command line (e.g. `cargo test --benches`) every
//! closure runs once, as a smoke test.

#[path = "../tests/common/mod.rs"]
mod common;

use oracle::chain::Chain;
use oracle::dynamics::{
    coriolis_matrix, crba, forward_dynamics, gravity_terms, inertia_matrix, inertia_matrix_rate,
    inverse_dynamics, rnea, velocity_terms, Gravity, Robot,
};
use oracle::kinematics::jacobian;
use oracle::spec::RobotSpec;
use std::hint::black_box;
use std::time::{Duration, Instant};

/// Warm-up time per measurement (caches, branch predictors, CPU frequency).
const WARM_UP: Duration = Duration::from_millis(100);
/// Target duration of one batch.
const BATCH: Duration = Duration::from_millis(20);
/// Warm-up of the whole run, shared by the rows, before the first measurement.
const GLOBAL_WARM_UP: Duration = Duration::from_millis(500);
/// Number of batches; the median and the minimum are over these.
const BATCHES: usize = 15;

/// Median and minimum time per call over the batches, in ns.
struct Stats {
    median_ns: f64,
    min_ns: f64,
}

/// Times `f` (see the module documentation).
fn measure<R>(mut f: impl FnMut() -> R) -> Stats {
    // Warm up, counting calls to estimate the cost of one.
    let start = Instant::now();
    let mut calls = 0u64;
    while start.elapsed() < WARM_UP {
        for _ in 0..64 {
            black_box(f());
        }
        calls += 64;
    }
    let per_call = start.elapsed().as_secs_f64() / calls as f64;
    let iters = ((BATCH.as_secs_f64() / per_call) as u64).max(1);
    let mut per_batch: Vec<f64> = (0..BATCHES)
        .map(|_| {
            let t = Instant::now();
            for _ in 0..iters {
                black_box(f());
            }
            t.elapsed().as_secs_f64() * 1e9 / iters as f64
        })
        .collect();
    per_batch.sort_by(f64::total_cmp);
    Stats {
        median_ns: per_batch[BATCHES / 2],
        min_ns: per_batch[0],
    }
}

/// One row of the table: a label, the dof and an optional target (ns).
struct Bench<'a> {
    label: String,
    n: usize,
    target_ns: Option<f64>,
    run: Box<dyn FnMut() + 'a>,
}

fn bench<'a, R>(
    label: &str,
    n: usize,
    target_ns: Option<f64>,
    mut f: impl FnMut() -> R + 'a,
) -> Bench<'a> {
    Bench {
        label: label.to_string(),
        n,
        target_ns,
        run: Box::new(move || {
            black_box(f());
        }),
    }
}

/// `(q, q̇, q̈)`.
type State = (Vec<f64>, Vec<f64>, Vec<f64>);

/// A deterministic joint state of `n` joints.
fn state(n: usize) -> State {
    let q = (0..n).map(|i| 0.1 * i as f64 + 0.3).collect();
    let dq = (0..n).map(|i| 0.2 - 0.05 * i as f64).collect();
    let ddq = (0..n).map(|i| 0.3 * (i as f64).sin()).collect();
    (q, dq, ddq)
}

fn puma() -> Robot {
    let path = oracle::exam::fixture::fixtures_dir().join("puma560.toml");
    let spec = RobotSpec::read(&path).expect("fixtures/puma560.toml reads");
    assert!(spec.lenient, "the PUMA fixture is evaluated leniently");
    spec.robot()
        .expect("the PUMA 560 is a valid (lenient) robot")
        .0
}

fn format_ns(ns: f64) -> String {
    if ns >= 1000.0 {
        format!("{:.2} µs", ns / 1000.0)
    } else {
        format!("{ns:.0} ns")
    }
}

fn main() {
    oracle::init();
    let args: Vec<String> = std::env::args().skip(1).collect();
    let measuring = args.iter().any(|a| a == "--bench");
    let filter = args.iter().find(|a| !a.starts_with('-')).cloned();

    let puma = puma();
    let (q6, dq6, ddq6) = state(6);
    let chain6: &Chain = puma.chain();
    // Scaling: random physical nR chains.
    let mut rng = common::Rng(20240424);
    let sizes = [6usize, 12, 24, 30, 48];
    let robots: Vec<(Robot, State)> = sizes
        .iter()
        .map(|&n| (common::random_robot(&mut rng, n, false), state(n)))
        .collect();
    let mut rows: Vec<Bench> = vec![
        bench(
            "RNEA `rnea::<f64>` (NE with gravity)",
            6,
            Some(700.0),
            || {
                rnea(
                    &puma,
                    black_box(&q6),
                    black_box(&dq6),
                    black_box(&ddq6),
                    Gravity::On,
                    None,
                )
            },
        ),
        bench("RNEA validated `inverse_dynamics`", 6, None, || {
            inverse_dynamics(
                &puma,
                black_box(&q6),
                black_box(&dq6),
                black_box(&ddq6),
                Gravity::On,
                None,
            )
        }),
        bench("M(q) `inertia_matrix`", 6, Some(800.0), || {
            inertia_matrix(&puma, black_box(&q6))
        }),
        bench("M(q) `crba::<f64>` (row-major Vec)", 6, None, || {
            crba(&puma, black_box(&q6))
        }),
        bench("S(q, q̇) `coriolis_matrix`", 6, Some(3000.0), || {
            coriolis_matrix(&puma, black_box(&q6), black_box(&dq6))
        }),
        bench("g(q) `gravity_terms`", 6, Some(500.0), || {
            gravity_terms(&puma, black_box(&q6))
        }),
        bench("J(q) `kinematics::jacobian`", 6, Some(500.0), || {
            jacobian(chain6, black_box(&q6))
        }),
        bench("c(q, q̇) `velocity_terms`", 6, None, || {
            velocity_terms(&puma, black_box(&q6), black_box(&dq6))
        }),
        bench(
            "Ṁ(q, q̇) `inertia_matrix_rate` (dual CRBA)",
            6,
            None,
            || inertia_matrix_rate(&puma, black_box(&q6), black_box(&dq6)),
        ),
        bench(
            "q̈ `forward_dynamics` (RNEA + CRBA + Cholesky)",
            6,
            None,
            || forward_dynamics(&puma, black_box(&q6), black_box(&dq6), black_box(&ddq6)),
        ),
    ];

    for (robot, (q, dq, ddq)) in &robots {
        let n = robot.dof();
        rows.push(bench(
            "RNEA `rnea::<f64>`, random nR",
            n,
            (n == 30).then_some(5000.0),
            move || {
                rnea(
                    robot,
                    black_box(q),
                    black_box(dq),
                    black_box(ddq),
                    Gravity::On,
                    None,
                )
            },
        ));
    }
    for (robot, (q, _, _)) in &robots {
        rows.push(bench(
            "M(q) `inertia_matrix`, random nR",
            robot.dof(),
            None,
            move || inertia_matrix(robot, black_box(q)),
        ));
    }
    for (robot, (q, dq, _)) in robots.iter().filter(|(r, _)| r.dof() == 30) {
        rows.push(bench(
            "S(q, q̇) `coriolis_matrix`, random nR",
            robot.dof(),
            None,
            move || coriolis_matrix(robot, black_box(q), black_box(dq)),
        ));
        rows.push(bench(
            "J(q) `kinematics::jacobian`, random nR",
            robot.dof(),
            None,
            move || jacobian(robot.chain(), black_box(q)),
        ));
    }

    if let Some(f) = &filter {
        rows.retain(|b| b.label.contains(f.as_str()));
    }
    let rows_len = rows.len().max(1) as u32;
    if !measuring {
        for b in &mut rows {
            (b.run)();
        }
        println!(
            "{} benchmarks ran once (pass --bench, as `cargo bench` does, to measure)",
            rows.len()
        );
        return;
    }

    // Global warm-up: every closure for GLOBAL_WARM_UP / rows, so that the first row is not
    // measured on a cold (low-frequency) core.
    for b in &mut rows {
        let start = Instant::now();
        while start.elapsed() < GLOBAL_WARM_UP / rows_len {
            (b.run)();
        }
    }
    println!("| quantity | n | median | min | target |");
    println!("| --- | ---: | ---: | ---: | :--- |");
    let mut missed = Vec::new();
    for b in &mut rows {
        let s = measure(&mut b.run);
        let target = match b.target_ns {
            None => String::new(),
            Some(t) if s.median_ns <= t => format!("≤ {} ✓", format_ns(t)),
            Some(t) => {
                missed.push(format!("{} (n = {})", b.label, b.n));
                format!("≤ {} **missed**", format_ns(t))
            }
        };
        println!(
            "| {} | {} | {} | {} | {target} |",
            b.label,
            b.n,
            format_ns(s.median_ns),
            format_ns(s.min_ns)
        );
    }
    println!();
    println!(
        "median and min of the time per call over {BATCHES} batches of ~{} ms each, after {} ms of warm-up",
        BATCH.as_millis(),
        WARM_UP.as_millis()
    );
    if !missed.is_empty() {
        println!("targets missed (median): {}", missed.join(", "));
    }
}

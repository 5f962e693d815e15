//! Rough per-call timings of the dynamics (run with `cargo run --release --example
//! dynamics_timing -p oracle`). Not a benchmark suite: a sanity check of the cost targets.

use oracle::chain::{Chain, DhLink};
use oracle::dynamics::*;
use std::hint::black_box;
use std::time::Instant;

fn robot(n: usize) -> Robot {
    let links = (0..n)
        .map(|i| {
            let x = i as f64;
            DhLink::revolute(
                if i % 2 == 0 { 1.3 } else { -1.1 },
                0.1 + 0.01 * x,
                0.2,
                0.1 * x,
            )
        })
        .collect();
    let bodies = (0..n)
        .map(|i| {
            let x = i as f64;
            RigidBody::with_diagonal_inertia(1.0 + x, [0.05, -0.02, 0.1], 0.02, 0.03, 0.04)
        })
        .collect();
    Robot::new(Chain::new(links).unwrap(), bodies, [0.0, 0.0, -9.81]).unwrap()
}

fn time<R>(label: &str, iters: u32, mut f: impl FnMut() -> R) {
    for _ in 0..iters / 10 {
        black_box(f());
    }
    let start = Instant::now();
    for _ in 0..iters {
        black_box(f());
    }
    println!(
        "{label:<32} {:>8.3} µs",
        start.elapsed().as_secs_f64() * 1e6 / iters as f64
    );
}

fn main() {
    oracle::init();
    for n in [6usize, 30] {
        let r = robot(n);
        let q: Vec<f64> = (0..n).map(|i| 0.1 * i as f64 + 0.3).collect();
        let dq: Vec<f64> = (0..n).map(|i| 0.2 - 0.05 * i as f64).collect();
        let ddq: Vec<f64> = (0..n).map(|i| 0.3 * (i as f64).sin()).collect();
        let iters = if n == 6 { 200_000 } else { 20_000 };
        println!("n = {n}");
        time("rnea (generic, f64)", iters, || {
            rnea(&r, black_box(&q), &dq, &ddq, Gravity::On, None)
        });
        time("inverse_dynamics (validated)", iters, || {
            inverse_dynamics(&r, black_box(&q), &dq, &ddq, Gravity::On, None)
        });
        time("crba (generic, Vec)", iters, || crba(&r, black_box(&q)));
        time("inertia_matrix (faer Mat)", iters, || {
            inertia_matrix(&r, black_box(&q))
        });
        time("gravity_terms", iters, || gravity_terms(&r, black_box(&q)));
        time("coriolis_matrix S", iters / 4, || {
            coriolis_matrix(&r, black_box(&q), &dq)
        });
        time("inertia_matrix_rate (Ṁ)", iters / 4, || {
            inertia_matrix_rate(&r, black_box(&q), &dq)
        });
        time("forward_dynamics", iters / 4, || {
            forward_dynamics(&r, black_box(&q), &dq, &ddq)
        });
    }
}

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
//! `<filter>` (`'<label>@<n>'`: the one row with that label and that `n`). Without
//! `--bench` on the command line (e.g. `cargo test --benches`) every
//! closure runs once, as a smoke test.
//!
//! **Side by side with Pinocchio** (optional, for those who built its C++ benchmark with
//! `../shared/pinocchio-bench/build.sh`):
//!
//! ```text
//! cargo bench -p midterm-oracle -- --vs-pinocchio /tmp/pinocchio-bench [--robots DIR] [--rounds N]
//! ```
//!
//! reads the robots of `DIR` (default `../shared/pinocchio-bench`: `puma560.txt`,
//! `random30r.txt`, the text format of that folder's README), and for each of `N` rounds
//! (default 5) runs the Pinocchio binary on each robot and measures the same quantities of
//! the oracle on the same robot, alternating which goes first. It prints the medians over
//! the rounds and the median over the rounds of the per-round ratio oracle/Pinocchio, in
//! the layout of the README's table, with the 1-minute load average before and after.

#[path = "../tests/common/mod.rs"]
mod common;

use oracle::chain::Chain;
use oracle::dynamics::{
    coriolis_matrix, crba, forward_dynamics, gravity_terms, inertia_matrix, inertia_matrix_into,
    inertia_matrix_rate,
    inverse_dynamics, rnea, velocity_terms, Gravity, Robot,
};
use oracle::kinematics::jacobian;
use oracle::spec::{RobotFile, RobotSpec};
use oracle::chain::DhLink;
use oracle::dynamics::RigidBody;
use oracle::faer::Mat;
use std::hint::black_box;
use std::path::{Path, PathBuf};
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
    if let Some(k) = args.iter().position(|a| a == "--vs-pinocchio") {
        return vs_pinocchio(&args, k);
    }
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
        bench("M(q) `inertia_matrix_into` (preallocated)", 6, None, {
            let (puma, q6, mut m) = (&puma, &q6, Mat::<f64>::zeros(6, 6));
            move || inertia_matrix_into(puma, black_box(q6), black_box(m.as_mut()))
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

    rows.push(bench("`Mat::zeros(6, 6)` alone (the allocation `inertia_matrix` adds)", 6, None, || {
        Mat::<f64>::zeros(black_box(6), black_box(6))
    }));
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
        let mut m = Mat::<f64>::zeros(robot.dof(), robot.dof());
        rows.push(bench(
            "M(q) `inertia_matrix_into`, random nR",
            robot.dof(),
            None,
            move || inertia_matrix_into(robot, black_box(q), black_box(m.as_mut())),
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
        rows.push(bench(
            "g(q) `gravity_terms`, random nR",
            robot.dof(),
            None,
            move || gravity_terms(robot, black_box(q)),
        ));
    }

    if let Some(f) = &filter {
        // `<label>@<n>`: that row only; otherwise a substring of the labels
        match f.rsplit_once('@') {
            Some((label, n)) if n.parse::<usize>().is_ok() => {
                let n: usize = n.parse().unwrap();
                rows.retain(|b| b.label == label && b.n == n);
            }
            _ => rows.retain(|b| b.label.contains(f.as_str())),
        }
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

/// A robot in the text format of `../shared/pinocchio-bench` (line 1: `gx gy gz`; then per
/// link `R|P alpha a d theta mass cx cy cz Ixx Ixy Ixz Iyy Iyz Izz`, standard DH, centre of
/// mass and inertia about it in frame `i`), read leniently as Pinocchio takes it.
fn read_text_robot(path: &Path) -> Robot {
    let text = std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    let mut lines = text.lines().filter(|l| !l.trim().is_empty());
    let numbers = |l: &str| -> Vec<f64> {
        l.split_whitespace()
            .map(|x| x.parse().unwrap_or_else(|_| panic!("{}: not a number: {x}", path.display())))
            .collect()
    };
    let g = numbers(lines.next().expect("gravity line"));
    let (mut links, mut bodies) = (Vec::new(), Vec::new());
    for l in lines {
        let (kind, rest) = l.trim().split_at(1);
        let v = numbers(rest);
        assert_eq!(v.len(), 14, "{}: a link has 14 numbers: {l}", path.display());
        let (alpha, a, d, theta) = (v[0], v[1], v[2], v[3]);
        links.push(match kind {
            "R" => DhLink::revolute(alpha, a, d, theta),
            "P" => DhLink::prismatic(alpha, a, d, theta),
            _ => panic!("{}: joint type R or P: {l}", path.display()),
        });
        bodies.push(RigidBody {
            mass: v[4],
            com: [v[5], v[6], v[7]],
            inertia: [[v[8], v[9], v[10]], [v[9], v[11], v[12]], [v[10], v[12], v[13]]],
        });
    }
    let chain = Chain::new(links).expect("a valid DH chain");
    Robot::new_lenient(chain, bodies, [g[0], g[1], g[2]]).expect("a valid robot").0
}

/// The 1-minute load average.
fn load_average() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .ok()
        .and_then(|s| s.split_whitespace().next().map(str::to_string))
        .unwrap_or_else(|| "?".into())
}

/// The quantities of the side-by-side table: label, the key of the Pinocchio benchmark's
/// JSON, and the oracle's call.
type Quantity<'a> = (&'static str, &'static str, Box<dyn FnMut() + 'a>);

fn quantities<'a>(robot: &'a Robot, st: &'a State) -> Vec<Quantity<'a>> {
    let (q, dq, ddq) = st;
    vec![
        ("RNEA (with gravity) `rnea`", "rnea_ns", Box::new(move || {
            black_box(rnea(robot, black_box(q), black_box(dq), black_box(ddq), Gravity::On, None).ok());
        })),
        ("g(q) `gravity_terms`", "computeGeneralizedGravity_ns", Box::new(move || {
            black_box(gravity_terms(robot, black_box(q)).ok());
        })),
        ("J(q) `kinematics::jacobian`", "computeJointJacobians+getFrameJacobian_ns", Box::new(move || {
            black_box(jacobian(robot.chain(), black_box(q)).ok());
        })),
        ("M(q) `inertia_matrix_into` (preallocated, as `data.M`)", "crba_ns", {
            let mut m = Mat::<f64>::zeros(robot.dof(), robot.dof());
            Box::new(move || {
                black_box(inertia_matrix_into(robot, black_box(q), black_box(m.as_mut())).ok());
            })
        }),
        ("M(q) `inertia_matrix` (a new `Mat`)", "crba_ns", Box::new(move || {
            black_box(inertia_matrix(robot, black_box(q)).ok());
        })),
        ("S(q, q̇) `coriolis_matrix`", "computeCoriolisMatrix_ns", Box::new(move || {
            black_box(coriolis_matrix(robot, black_box(q), black_box(dq)).ok());
        })),
    ]
}

/// Runs the Pinocchio benchmark once on `robot_file`: its JSON line.
fn run_pinocchio(bin: &Path, robot_file: &Path) -> serde_json::Map<String, serde_json::Value> {
    let out = std::process::Command::new(bin)
        .arg(robot_file)
        .output()
        .unwrap_or_else(|e| panic!("cannot run {}: {e}", bin.display()));
    assert!(out.status.success(), "{} failed: {}", bin.display(), String::from_utf8_lossy(&out.stderr));
    let line = String::from_utf8_lossy(&out.stdout);
    match serde_json::from_str(line.trim()) {
        Ok(serde_json::Value::Object(m)) => m,
        _ => panic!("{}: not a JSON object: {line}", bin.display()),
    }
}

/// `[robot][quantity]`: the oracle's and Pinocchio's median ns, one per round.
type Times = Vec<Vec<(Vec<f64>, Vec<f64>)>>;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let k = v.len();
    if k % 2 == 1 {
        v[k / 2]
    } else {
        0.5 * (v[k / 2 - 1] + v[k / 2])
    }
}

/// `--vs-pinocchio BIN [--robots DIR] [--rounds N]` (module documentation).
fn vs_pinocchio(args: &[String], k: usize) {
    let value = |flag: &str| args.iter().position(|a| a == flag).and_then(|i| args.get(i + 1)).cloned();
    let bin = PathBuf::from(args.get(k + 1).expect("--vs-pinocchio BIN: the Pinocchio benchmark binary"));
    let dir = value("--robots").map(PathBuf::from).unwrap_or_else(|| {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/pinocchio-bench")
    });
    let rounds: usize = value("--rounds").map_or(5, |r| r.parse().expect("--rounds N"));
    let robots = [("6R PUMA", "puma560.txt"), ("random 30R", "random30r.txt")];
    let loaded: Vec<(PathBuf, Robot)> = robots
        .iter()
        .map(|(_, f)| {
            let path = dir.join(f);
            let robot = read_text_robot(&path);
            (path, robot)
        })
        .collect();
    let states: Vec<State> = loaded.iter().map(|(_, r)| state(r.dof())).collect();
    let load_before = load_average();
    println!(
        "oracle vs Pinocchio ({}), robots in {}, {rounds} rounds, load average {load_before}",
        bin.display(),
        dir.display()
    );
    let labels: Vec<(&str, &str)> =
        quantities(&loaded[0].1, &states[0]).iter().map(|(l, key, _)| (*l, *key)).collect();
    // times[robot][quantity] = (oracle ns per round, Pinocchio ns per round)
    let mut times: Times = vec![vec![(Vec::new(), Vec::new()); labels.len()]; loaded.len()];
    // global warm-up: every closure once for a while
    for ((_, robot), st) in loaded.iter().zip(&states) {
        for (_, _, mut f) in quantities(robot, st) {
            let start = Instant::now();
            while start.elapsed() < GLOBAL_WARM_UP / labels.len() as u32 {
                f();
            }
        }
    }
    for round in 0..rounds {
        for (r, ((path, robot), st)) in loaded.iter().zip(&states).enumerate() {
            let mut qs = quantities(robot, st);
            let mut ours = |times: &mut Times| {
                for (qi, (_, _, f)) in qs.iter_mut().enumerate() {
                    times[r][qi].0.push(measure(f).median_ns);
                }
            };
            let theirs = |times: &mut Times| {
                let json = run_pinocchio(&bin, path);
                for (qi, (_, key)) in labels.iter().enumerate() {
                    let ns = json.get(*key).and_then(|v| v.as_f64()).unwrap_or_else(|| panic!("no {key} in the Pinocchio output"));
                    times[r][qi].1.push(ns);
                }
            };
            if (round + r) % 2 == 0 {
                ours(&mut times);
                theirs(&mut times);
            } else {
                theirs(&mut times);
                ours(&mut times);
            }
        }
        eprintln!("round {} of {rounds} done (load average {})", round + 1, load_average());
    }
    let load_after = load_average();
    println!();
    print!("| quantity |");
    for (name, _) in &robots {
        print!(" {name} oracle | {name} Pinocchio | ratio |");
    }
    println!();
    println!("| --- |{}", " ---: | ---: | ---: |".repeat(robots.len()));
    for (qi, (label, _)) in labels.iter().enumerate() {
        print!("| {label} |");
        for t in &times {
            let (ours, theirs) = &t[qi];
            let ratios: Vec<f64> = ours.iter().zip(theirs).map(|(a, b)| a / b).collect();
            print!(
                " {} | {} | {:.2} |",
                format_ns(median(ours.clone())),
                format_ns(median(theirs.clone())),
                median(ratios)
            );
        }
        println!();
    }
    println!();
    println!(
        "medians over {rounds} interleaved rounds; ratio = median over the rounds of oracle/Pinocchio; \
         oracle: median of {BATCHES} batches of ~{} ms; Pinocchio: its own median of 15 batches of ~50 ms; \
         load average {load_before} before, {load_after} after",
        BATCH.as_millis()
    );
}

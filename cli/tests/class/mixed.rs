//! A mixed class graded by `midterm grade-class`: the grades of each kind of hand-in, the
//! per-student seeds, resuming after an interrupt, and the CSV and JSON outputs.

use crate::common::{self, json, run, scratch};
use properties::config::Seed;
use serde_json::Value;
use std::path::Path;
use std::time::{Duration, Instant};

/// `grade-class CLASS --out OUT` with short timeouts (a hanging hand-in costs seconds).
fn grade_class(class: &Path, out: &Path, extra: &[&str]) -> std::process::Output {
    let mut args = vec!["grade-class", class.to_str().unwrap(), "--out", out.to_str().unwrap(), "--jobs", "2", "--timeout", "2", "--handin-budget", "120"];
    args.extend_from_slice(extra);
    run(&args, &[])
}

fn ok(output: &std::process::Output) -> String {
    let text = format!("{}{}", String::from_utf8_lossy(&output.stdout), String::from_utf8_lossy(&output.stderr));
    assert!(output.status.success(), "grade-class failed ({}):\n{text}", output.status);
    text
}

/// `student → (outcome, total)` from grades.csv, which must have one column per check.
fn grades(out: &Path) -> Vec<(String, String, f64)> {
    let csv = std::fs::read_to_string(out.join("grades.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let checks: Vec<&str> = properties::grade::registry().iter().map(|c| c.name).collect();
    assert_eq!(header[..5], ["student", "language", "outcome", "total", "max"]);
    assert_eq!(header[5..], checks[..], "one column per check, in the registry's order");
    lines
        .map(|line| {
            let fields: Vec<&str> = line.split(',').collect();
            assert_eq!(fields.len(), header.len(), "{line}");
            // An entry that could not be graded has no check results.
            let points: f64 = fields[5..].iter().map(|p| if p.is_empty() { 0.0 } else { p.parse::<f64>().unwrap() }).sum();
            let total: f64 = fields[3].parse().unwrap();
            assert!((points - total).abs() < 1e-9, "the checks' points add up to the total: {line}");
            (fields[0].to_string(), fields[2].to_string(), total)
        })
        .collect()
}

fn message_of(results: &Value, check: &str) -> String {
    let test = results["tests"].as_array().unwrap().iter().find(|t| t["name"] == check).unwrap();
    test["output"].as_str().unwrap().to_string()
}

/// A class of programs: the Python example, the oracle behind a manifest, a program that
/// hangs and one that exits at once. Each gets its grade (18, full marks, 0 errored, 0
/// errored naming the exit status), each report carries the seed of its student id, and
/// the hanging one costs seconds, not minutes.
#[test]
fn a_class_of_programs_gets_each_its_grade_and_its_seed() {
    let dir = scratch("programs");
    let (class, out) = (dir.join("in"), dir.join("out"));
    std::fs::create_dir_all(&class).unwrap();
    common::python(&class, "alice");
    common::oracle(&class, "bob");
    common::hanging(&class, "eve");
    common::crashing(&class, "frank");
    let start = Instant::now();
    let table = ok(&grade_class(&class, &out, &[]));
    let wall = start.elapsed();

    let points = properties::grade::Points::default_file().unwrap();
    let max: f64 = properties::grade::registry().iter().map(|c| points.points(c.name, c.default_points)).sum();
    let expected = [("alice", "graded", 18.0), ("bob", "graded", max), ("eve", "errored", 0.0), ("frank", "errored", 0.0)];
    let got = grades(&out);
    assert_eq!(got.iter().map(|(s, o, t)| (s.as_str(), o.as_str(), *t)).collect::<Vec<_>>(), expected, "{table}");
    for (id, _, _) in expected {
        let results = json(&common::student(&out, id).join("results.json"));
        assert_eq!(results["extra_data"]["seed"].as_u64(), Some(Seed::from_id(id).unwrap().value), "{id}'s seed is the hash of its id");
        assert!(results["output"].as_str().unwrap().contains(&Seed::from_id(id).unwrap().value.to_string()), "the seed is printed");
        assert!(std::fs::read_to_string(common::student(&out, id).join("report.txt")).unwrap().contains("seed"), "{id}'s report.txt");
    }
    let frank = json(&out.join("students/frank/results.json"));
    assert!(message_of(&frank, "kinematics_matches_oracle").contains("status 3"), "{}", message_of(&frank, "kinematics_matches_oracle"));
    let eve = json(&out.join("students/eve/results.json"));
    assert!(message_of(&eve, "kinematics_matches_oracle").contains("ERRORED"));
    let eve_seconds = json(&out.join("students/eve/record.json"))["grade_seconds"].as_f64().unwrap();
    assert!(eve_seconds < 60.0, "a hanging hand-in is given up in seconds: {eve_seconds} s");
    assert!(table.contains("hand-ins graded in") && table.contains("2 jobs"), "{table}");
    eprintln!("class of 4 graded in {wall:?}");

    // summary.json: the pass rate of each check, failure reasons by kind, the distribution.
    let summary = json(&out.join("summary.json"));
    assert_eq!(summary["students"], 4);
    let checks = summary["checks"].as_array().unwrap();
    assert_eq!(checks.len(), properties::grade::registry().len());
    let rate = |name: &str| checks.iter().find(|c| c["check"] == name).unwrap()["pass_rate"].as_f64().unwrap();
    assert_eq!(rate("kinematics_matches_oracle"), 0.5, "alice and bob pass it, eve and frank do not");
    assert_eq!(rate("tp_matches_oracle"), 0.25, "only bob passes it (alice's TP is wrong)");
    let bins: u64 = summary["distribution"].as_array().unwrap().iter().map(|b| b["students"].as_u64().unwrap()).sum();
    assert_eq!(bins, 4);
    assert_eq!(summary["distribution"][9]["students"], 1, "bob in the top bin");
    assert_eq!(summary["distribution"][0]["students"], 2, "eve and frank in the bottom bin");
    let reasons = summary["failure_reasons"].as_array().unwrap();
    let errored: u64 = reasons.iter().filter(|r| r["status"] == "errored").map(|r| r["students"].as_u64().unwrap()).sum();
    assert!(errored >= 2, "eve's and frank's errors: {reasons:#?}");
    assert!(reasons.iter().any(|r| r["status"] == "not implemented" && r["students"] == 1), "alice skips the energy: {reasons:#?}");
    let students: Vec<u64> = reasons.iter().map(|r| r["students"].as_u64().unwrap()).collect();
    assert!(students.windows(2).all(|w| w[0] >= w[1]), "most students first: {students:?}");
}

/// Seeds differ between students and are stable: two copies of one program under two ids
/// get the seeds of their ids, and a forced regrade gives each the same results again.
#[test]
fn seeds_differ_between_students_and_a_regrade_gives_the_same_cases() {
    let dir = scratch("seeds");
    let (class, out) = (dir.join("in"), dir.join("out"));
    std::fs::create_dir_all(&class).unwrap();
    common::python(&class, "s1001");
    common::python(&class, "s1002");
    ok(&grade_class(&class, &out, &[]));
    // The cases and verdicts, what a regrade must reproduce (not the timings, nor the
    // child's stderr excerpt, which depends on when its pipe was read).
    let cases = |id: &str| {
        let results = json(&common::student(&out, id).join("results.json"));
        let first_line = |m: &Value| m.as_str().unwrap_or_default().lines().next().unwrap_or_default().to_string();
        let tests: Vec<Value> = results["tests"]
            .as_array()
            .unwrap()
            .iter()
            .map(|t| serde_json::json!([t["name"], t["score"], t["extra_data"]["counterexample"], first_line(&t["extra_data"]["message"])]))
            .collect();
        (results["extra_data"]["seed"].as_u64().unwrap(), tests)
    };
    let (first, second) = (cases("s1001"), cases("s1002"));
    assert_eq!(first.0, Seed::from_id("s1001").unwrap().value);
    assert_eq!(second.0, Seed::from_id("s1002").unwrap().value);
    assert_ne!(first.0, second.0);
    assert_ne!(first.1, second.1, "other seeds, other minimal counterexamples");
    let again = ok(&grade_class(&class, &out, &["--force"]));
    assert!(!again.contains("cached"), "--force grades every hand-in again:\n{again}");
    assert_eq!(cases("s1001"), first, "a regrade gives the same cases");
    assert_eq!(cases("s1002"), second);
}

/// A re-run reuses a hand-in whose files, harness version and seed are unchanged; a hand-in
/// whose files changed is graded again.
#[test]
fn a_rerun_reuses_unchanged_handins_and_grades_changed_ones() {
    let dir = scratch("rerun");
    let (class, out) = (dir.join("in"), dir.join("out"));
    std::fs::create_dir_all(&class).unwrap();
    common::python(&class, "ann");
    common::crashing(&class, "ben");
    ok(&grade_class(&class, &out, &[]));
    let again = ok(&grade_class(&class, &out, &[]));
    assert_eq!(grades(&out).iter().map(|g| g.1.as_str()).collect::<Vec<_>>(), ["cached", "cached"], "{again}");
    std::fs::write(class.join("ben/submission.toml"), "command = \"exit 4\"\n").unwrap();
    let changed = ok(&grade_class(&class, &out, &[]));
    let rows = grades(&out);
    assert_eq!((rows[0].1.as_str(), rows[1].1.as_str()), ("cached", "errored"), "{changed}");
    assert!(message_of(&json(&out.join("students/ben/results.json")), "kinematics_matches_oracle").contains("status 4"));
}

/// An interrupted run (SIGINT while a hand-in is graded) writes the gradebook of the
/// hand-ins done, says it was interrupted and ends by the signal; the same command then
/// resumes: the finished hand-ins are reused, the interrupted and unstarted ones graded,
/// and the grades equal those of an uninterrupted run.
#[test]
#[cfg(unix)]
fn an_interrupted_class_resumes_where_it_stopped() {
    let dir = scratch("resume");
    let (class, out) = (dir.join("in"), dir.join("out"));
    std::fs::create_dir_all(&class).unwrap();
    for id in ["a1", "a2", "a3"] {
        common::python(&class, id);
    }
    let child = std::process::Command::new(common::midterm())
        .args(["grade-class", class.to_str().unwrap(), "--out", out.to_str().unwrap(), "--jobs", "1"])
        .env("MIDTERM_CASE_SCALE", "0.2")
        .env_remove("MIDTERM_SEED")
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Interrupt while the second hand-in is graded.
    let deadline = Instant::now() + Duration::from_secs(120);
    while !(out.join("students/a1/record.json").is_file() && out.join("students/a2/report.txt").is_file()) {
        assert!(Instant::now() < deadline, "the first hand-in was never graded");
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(Duration::from_millis(300));
    // SAFETY: kill(2) on our own child's pid.
    unsafe {
        libc::kill(child.id() as i32, libc::SIGINT);
    }
    let interrupted = child.wait_with_output().unwrap();
    let text = String::from_utf8_lossy(&interrupted.stdout);
    use std::os::unix::process::ExitStatusExt;
    assert!(interrupted.status.signal() == Some(libc::SIGINT) || interrupted.status.code() == Some(130), "ends by the signal: {}", interrupted.status);
    assert!(text.contains("INTERRUPTED") && text.contains("run the same command again"), "{text}");
    assert!(out.join("grades.csv").is_file(), "the gradebook of the hand-ins done is written");
    assert!(!out.join("students/a2/record.json").exists(), "an interrupted grading is not kept");
    assert!(!out.join("students/a3/results.json").exists(), "no hand-in starts after the interrupt");

    let resumed = ok(&run(&["grade-class", class.to_str().unwrap(), "--out", out.to_str().unwrap(), "--jobs", "1"], &[]));
    let rows = grades(&out);
    assert_eq!(rows.iter().map(|r| (r.0.as_str(), r.1.as_str())).collect::<Vec<_>>(), [("a1", "cached"), ("a2", "graded"), ("a3", "graded")], "{resumed}");
    assert!(rows.iter().all(|r| r.2 == 18.0), "the grades of an uninterrupted run: {rows:?}");
}

/// An entry of the class folder that is no hand-in is that entry's outcome alone: the class
/// is graded, and the entry's row says why (a class never loses a student silently). Two
/// hand-ins of one id (up to case) are both refused, each naming the other, and the rest
/// are graded.
#[test]
fn an_entry_that_is_no_handin_or_a_duplicate_id_is_its_own_outcome() {
    let dir = scratch("entries");
    let (class, out) = (dir.join("in"), dir.join("out"));
    std::fs::create_dir_all(class.join("notes")).unwrap();
    common::python(&class, "alice");
    common::python(&class, "bob");
    common::manifest(&class, "alice-again", "exit 1", None);
    std::fs::write(class.join("alice-again/submission.toml"), "command = \"exit 1\"\nstudent_id = \"Alice\"\n").unwrap();
    let table = ok(&grade_class(&class, &out, &[]));
    let rows = grades(&out);
    let row = |id: &str| rows.iter().find(|r| r.0 == id).unwrap_or_else(|| panic!("no row {id}: {rows:?}")).clone();
    assert_eq!((row("bob").1.as_str(), row("bob").2), ("graded", 18.0), "{table}");
    assert_eq!(row("notes").1, "invalid hand-in", "{table}");
    assert_eq!(row("alice.py").1, "invalid hand-in", "{table}");
    assert_eq!(row("alice-again").1, "invalid hand-in", "{table}");
    assert!(table.contains("notes: ") && table.contains("not a hand-in"), "{table}");
    assert!(table.contains("\"alice-again\"") && table.contains("\"alice.py\""), "each duplicate names the other:\n{table}");
    assert!(!common::student(&out, "alice").exists(), "neither claim of alice is graded");
    let summary = json(&out.join("summary.json"));
    assert_eq!(summary["students"], 4);
}

/// Rust hand-ins, each built into its own runner process: the example crate gets its
/// grade, a crate that does not compile gets 0 with the compiler's error in every check's
/// feedback, and a crate that aborts in one method loses only its own checks; the build
/// times are reported.
#[test]
#[cfg(feature = "slow-tests")]
fn a_mixed_class_with_rust_crates_gets_the_expected_grades() {
    let _builds = common::rust_builds();
    let dir = scratch("rust");
    let (class, out) = (dir.join("in"), dir.join("out"));
    std::fs::create_dir_all(&class).unwrap();
    common::rust_crate(&class, "carol", |lib| lib);
    common::broken_crate(&class, "dave");
    // Aborts the whole process in the pseudoinverse: only this hand-in is touched.
    common::rust_crate(&class, "gus", |lib| lib.replacen("pinv(j, 0.0)\n", "std::process::abort()\n", 1));
    common::python(&class, "alice");
    let build = common::rust_build_args();
    let build: Vec<&str> = build.iter().map(String::as_str).collect();
    let table = ok(&grade_class(&class, &out, &build));
    let rows = grades(&out);
    let find = |id: &str| rows.iter().find(|r| r.0 == id).unwrap().clone();
    assert_eq!(find("alice").2, 18.0, "{table}");
    let carol = find("carol");
    assert_eq!((carol.1.as_str(), carol.2), ("graded", 35.0), "{table}");
    let dave = find("dave");
    assert_eq!((dave.1.as_str(), dave.2), ("build failed", 0.0), "{table}");
    let dave_results = json(&out.join("students/dave/results.json"));
    let message = message_of(&dave_results, "pg_matches_oracle");
    assert!(message.contains("does not compile") && message.contains("src/lib.rs") && message.contains("error"), "{message}");
    let gus = find("gus");
    assert_eq!(gus.1, "graded", "{table}");
    assert!(gus.2 > 0.0 && gus.2 < carol.2, "gus loses the checks that call the pseudoinverse only: {gus:?}, {table}");
    let gus_results = json(&out.join("students/gus/results.json"));
    assert!(message_of(&gus_results, "pseudoinverse_penrose").contains("SIGABRT"), "{}", message_of(&gus_results, "pseudoinverse_penrose"));
    for id in ["carol", "dave", "gus"] {
        let record = json(&common::student(&out, id).join("record.json"));
        assert!(record["build_seconds"].as_f64().is_some_and(|s| s > 0.0), "{id}: {record}");
        assert_eq!(record["language"], "rust");
    }
    assert!(table.lines().any(|l| l.starts_with("carol") && l.contains(" s ")), "the table shows the build time:\n{table}");
}

/// A slip in the options (a NaN or negative budget or timeout, zero jobs) is an error
/// naming the option before any hand-in is graded, never a panic.
#[test]
fn invalid_class_options_are_errors_naming_the_option() {
    let dir = scratch("options");
    let (class, out) = (dir.join("in"), dir.join("out"));
    std::fs::create_dir_all(&class).unwrap();
    common::python(&class, "alice");
    for (option, value) in [("--handin-budget", "nan"), ("--handin-budget", "-1"), ("--handin-budget", "1e300"), ("--timeout", "0"), ("--jobs", "0")] {
        let output = run(&["grade-class", class.to_str().unwrap(), "--out", out.to_str().unwrap(), &format!("{option}={value}")], &[]);
        let err = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{option} {value}: {err}");
        assert!(err.contains(option.trim_start_matches('-')) && !err.contains("panicked"), "{option} {value}: {err}");
        assert!(err.len() < 300, "{option} {value}: a number is written as given, not in 300 digits: {err}");
        assert!(!out.join("students/alice/results.json").exists(), "{option} {value}: nothing is graded");
    }
}

/// A regrade uses today's settings: a changed points file or case scale grades every hand-in
/// again (none is `cached`), says which settings changed, and lists in `regrade.csv` the old
/// and new totals of the students whose grade changed; every record and results.json states
/// the settings. A harness error never replaces a good earlier grade.
#[test]
fn a_regrade_with_other_settings_grades_again_and_reports_the_changes() {
    let dir = scratch("regrade");
    let (class, out) = (dir.join("in"), dir.join("out"));
    std::fs::create_dir_all(&class).unwrap();
    common::python(&class, "alice");
    common::crashing(&class, "ben");
    ok(&grade_class(&class, &out, &[]));
    let first = grades(&out);
    let again = ok(&grade_class(&class, &out, &[]));
    assert!(grades(&out).iter().all(|g| g.1 == "cached"), "{again}");

    // Another points file: everyone is graded again, and alice's total changes.
    let points = dir.join("reweight.toml");
    std::fs::write(&points, "[checks.pg_realises_primary_task]\npoints = 10\n").unwrap();
    let table = ok(&grade_class(&class, &out, &["--points", points.to_str().unwrap()]));
    let rows = grades(&out);
    assert!(rows.iter().all(|g| g.1 != "cached"), "a new points file regrades: {table}");
    assert!(table.contains("settings changed since the earlier grading: points") && table.contains("points_hash"), "{table}");
    let regrade = std::fs::read_to_string(out.join("regrade.csv")).unwrap();
    let alice = regrade.lines().find(|l| l.starts_with("alice,")).unwrap_or_else(|| panic!("{regrade}"));
    assert_eq!(alice, format!("alice,graded,{},graded,{},{}", first[0].2, rows[0].2, 84), "{regrade}");
    assert!(!regrade.contains("ben,"), "ben's grade did not change: {regrade}");
    let record = json(&common::student(&out, "alice").join("record.json"));
    assert!(record["settings"]["points"].as_str().unwrap().ends_with("reweight.toml"), "{record}");
    let results = json(&common::student(&out, "alice").join("results.json"));
    assert_eq!(results["extra_data"]["settings"]["case_scale"], 0.2, "{}", results["extra_data"]);
    let report = std::fs::read_to_string(common::student(&out, "alice").join("report.txt")).unwrap();
    assert!(report.starts_with("graded with: harness") && report.contains("reweight.toml") && report.contains("case scale 0.2"), "{}", &report[..200.min(report.len())]);

    // Another case scale regrades too.
    let output = run(&["grade-class", class.to_str().unwrap(), "--out", out.to_str().unwrap(), "--jobs", "2", "--timeout", "2", "--handin-budget", "120", "--points", points.to_str().unwrap()], &[("MIDTERM_CASE_SCALE", "0.3")]);
    let table = ok(&output);
    assert!(table.contains("case_scale: 0.2 → 0.3") && grades(&out).iter().all(|g| g.1 != "cached"), "{table}");

    // The harness failing on alice (her report cannot be written) keeps her earlier grade.
    let report = common::student(&out, "alice").join("report.txt");
    std::fs::remove_file(&report).unwrap();
    std::fs::create_dir_all(&report).unwrap();
    let output = run(&["grade-class", class.to_str().unwrap(), "--out", out.to_str().unwrap(), "--jobs", "2", "--timeout", "2", "--handin-budget", "120", "--points", points.to_str().unwrap(), "--force"], &[("MIDTERM_CASE_SCALE", "0.3")]);
    let table = ok(&output);
    let alice = grades(&out).into_iter().find(|g| g.0 == "alice").unwrap();
    assert_eq!((alice.1.as_str(), alice.2), ("graded", rows[0].2), "{table}");
    let record = json(&common::student(&out, "alice").join("record.json"));
    assert!(record["notes"].to_string().contains("the grade of the earlier run is kept"), "{record}");
}

/// No single entry stops the class or loses the gradebook: entries that are no hand-in
/// (a stray file, an empty folder, a FIFO, a link to a folder, an unknown manifest field, a
/// malformed Cargo.toml, a typo in `only:`, `only: []`, `contracts = []`, an id that is an
/// option), hand-ins holding a dangling link, a link loop, a FIFO, a link to /dev/zero and a
/// 6 GB sparse core, hand-ins named like the gradebook's files, the output folder inside
/// the class folder, and one name in NFC and NFD: each is its own row, the others graded.
#[test]
#[cfg(unix)]
fn no_single_entry_stops_the_class_or_loses_the_gradebook() {
    let dir = scratch("entries-all");
    let class = dir.join("in");
    let out = class.join("graded");
    std::fs::create_dir_all(&class).unwrap();
    common::python(&class, "alice");
    std::fs::write(class.join("README.txt"), "hand-ins are below").unwrap();
    std::fs::create_dir_all(class.join("empty")).unwrap();
    let fifo = std::ffi::CString::new(class.join("pipe").to_str().unwrap()).unwrap();
    // SAFETY: mkfifo(3) with a NUL-terminated path.
    assert_eq!(unsafe { libc::mkfifo(fifo.as_ptr(), 0o600) }, 0);
    std::os::unix::fs::symlink(class.join("alice-dir-target"), class.join("linked")).unwrap();
    std::fs::create_dir_all(class.join("alice-dir-target")).unwrap();
    std::fs::write(class.join("alice-dir-target/main.py"), "").unwrap();
    for (id, manifest) in [("typo-field", "command = \"exit 0\"\nstudnet_id = \"x\"\n"), ("no-contracts", "rust_type = \"x::Y\"\ncontracts = []\n")] {
        std::fs::create_dir_all(class.join(id)).unwrap();
        std::fs::write(class.join(id).join("submission.toml"), manifest).unwrap();
    }
    std::fs::write(class.join("no-contracts/Cargo.toml"), "[package]\nname = \"x\"\nversion = \"0.1.0\"\n").unwrap();
    for (id, cargo, test) in [
        ("bad-cargo", "[package\nname = \"x\"\n", "properties::grade!(x::Y);"),
        ("typo-only", "[package]\nname = \"x\"\nversion = \"0.1.0\"\n", "properties::grade!(x::Y, only: [Redundancy, Dynamcs]);"),
        ("empty-only", "[package]\nname = \"x\"\nversion = \"0.1.0\"\n", "properties::grade!(x::Y, only: []);"),
    ] {
        std::fs::create_dir_all(class.join(id).join("tests")).unwrap();
        std::fs::write(class.join(id).join("Cargo.toml"), cargo).unwrap();
        std::fs::write(class.join(id).join("tests/grade.rs"), test).unwrap();
    }
    std::fs::copy(common::workspace().join("example-submission/python/student.py"), class.join("-x.py")).unwrap();
    // Hand-ins whose files would stall or flood a naive reader.
    let messy = class.join("messy");
    std::fs::create_dir_all(&messy).unwrap();
    std::fs::copy(common::workspace().join("example-submission/python/student.py"), messy.join("main.py")).unwrap();
    std::os::unix::fs::symlink(messy.join("nowhere"), messy.join(".venv")).unwrap();
    std::os::unix::fs::symlink(messy.join("loop"), messy.join("loop")).unwrap();
    std::os::unix::fs::symlink("/dev/zero", messy.join("zero")).unwrap();
    let fifo = std::ffi::CString::new(messy.join("fifo").to_str().unwrap()).unwrap();
    // SAFETY: as above.
    assert_eq!(unsafe { libc::mkfifo(fifo.as_ptr(), 0o600) }, 0);
    std::fs::File::create(messy.join("core")).unwrap().set_len(6 << 30).unwrap();
    common::python(&class, "grades.csv");
    common::python(&class, "summary.html");
    common::python(&class, "Jos\u{e9}");
    common::python(&class, "Jose\u{301}");

    ok(&grade_class(&class, &out, &[]));
    // The second run, with the output folder inside the class folder, is not disturbed.
    let table = ok(&grade_class(&class, &out, &[]));
    let rows = grades(&out);
    // A name that a spreadsheet would compute (`-x.py`) is written as text: `'-x.py`.
    let outcome = |id: &str| rows.iter().find(|r| r.0.trim_start_matches('\'') == id).unwrap_or_else(|| panic!("no row {id}:\n{table}")).1.clone();
    for id in ["README.txt", "empty", "pipe", "linked", "typo-field", "no-contracts", "bad-cargo", "typo-only", "empty-only", "-x.py", "Jos\u{e9}.py", "Jose\u{301}.py"] {
        assert_eq!(outcome(id), "invalid hand-in", "{id}:\n{table}");
    }
    for id in ["alice", "messy", "grades.csv", "summary.html"] {
        assert!(outcome(id) == "cached" || outcome(id) == "graded", "{id}: {table}");
    }
    assert!(rows.iter().all(|r| r.0 != "graded"), "the output folder is no entry: {table}");
    assert!(table.contains("Dynamcs") && table.contains("studnet_id") && table.contains("`only: []` grades nothing") && table.contains("`contracts = []` grades nothing"), "{table}");
    let record = json(&common::student(&out, "messy").join("record.json"));
    let notes = record["notes"].to_string();
    for note in [".venv: not copied (a symbolic link)", "loop: not copied (a symbolic link)", "zero: not copied (a symbolic link)", "fifo: not copied (a FIFO)", "core: not copied (over 64 MiB)"] {
        assert!(notes.contains(note), "{note}: {notes}");
    }
    for file in ["grades.csv", "summary.json", "summary.html"] {
        assert!(out.join(file).is_file(), "{file}");
    }
}

/// The instructor's toolchain slips are the run's error, said once before any hand-in
/// (never "the hand-in does not compile" for every Rust student): a cargo that does not
/// exist, a cargo profile that is not defined.
#[test]
fn a_broken_toolchain_or_profile_is_the_runs_error() {
    let dir = scratch("toolchain");
    let (class, out) = (dir.join("in"), dir.join("out"));
    std::fs::create_dir_all(&class).unwrap();
    common::rust_crate(&class, "carol", |lib| lib);
    common::python(&class, "alice");
    let warm = dir.join("warm");
    let output = run(&["grade-class", class.to_str().unwrap(), "--out", out.to_str().unwrap(), "--target-dir", warm.to_str().unwrap()], &[("CARGO", "/nonexistent/cargo")]);
    let err = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{err}");
    assert!(err.contains("the Rust toolchain") && err.contains("/nonexistent/cargo"), "{err}");
    assert!(!common::student(&out, "alice").exists(), "nothing is graded");
    let output = run(&["grade-class", class.to_str().unwrap(), "--out", out.to_str().unwrap(), "--target-dir", warm.to_str().unwrap(), "--cargo-profile", "nonexistent"], &[]);
    let err = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{err}");
    assert!(err.contains("the warm runner does not build") && err.contains("nonexistent"), "{err}");
}

/// A class of 30 mixing honest hand-ins with every hostile entry of one-hand-in-one-grade: a
/// hand-in with a dangling link, a FIFO, a `grades.csv.py`, an id claimed twice, two ids that
/// are one up to case, a stray file, an empty folder, and two Rust crates whose ids differ
/// only by case and punctuation (`Gus-1`, `gus_1`), one with a `grade!` call over several
/// lines, one grading a type brought in by `use`. The class is graded to a complete
/// gradebook (exit 0); each honest hand-in gets exactly the verdicts it gets in a class of
/// honest hand-ins only; each other entry its own outcome with its reason. Changing the
/// points file then regrades every hand-in and reports the changes in `regrade.csv`.
#[test]
#[cfg(all(unix, feature = "slow-tests"))]
fn a_class_of_30_gets_one_grade_per_hand_in() {
    let _builds = common::rust_builds();
    let dir = scratch("thirty");
    let (class, alone, out, alone_out) = (dir.join("in"), dir.join("alone"), dir.join("out"), dir.join("alone-out"));
    for c in [&class, &alone] {
        std::fs::create_dir_all(c).unwrap();
    }
    let mut honest: Vec<String> = Vec::new();
    let both = |f: &dyn Fn(&Path)| {
        f(&class);
        f(&alone);
    };
    for i in 1..=18 {
        let id = format!("p{i:02}");
        both(&|c| common::python(c, &id));
        honest.push(id);
    }
    both(&|c| {
        std::fs::copy(common::workspace().join("example-submission/python/complete.py"), c.join("bob.py")).unwrap();
    });
    honest.push("bob".into());
    both(&|c| common::python(c, "grades.csv"));
    honest.push("grades.csv".into());
    // A hand-in with a dangling link (a .venv): graded, the link left out with a note.
    both(&|c| {
        std::fs::create_dir_all(c.join("linky")).unwrap();
        std::fs::copy(common::workspace().join("example-submission/python/student.py"), c.join("linky/main.py")).unwrap();
        std::os::unix::fs::symlink(c.join("linky/nowhere"), c.join("linky/.venv")).unwrap();
    });
    honest.push("linky".into());
    // Two Rust crates, ids one punctuation apart: a multi-line grade! call, and a use.
    both(&|c| {
        common::rust_crate(c, "Gus-1", |lib| lib);
        std::fs::write(c.join("Gus-1/tests/grade.rs"), "properties::grade!(\n    example_submission::MySolution,\n    only: [\n        Redundancy,\n        EnergyDecrease,\n    ],\n);\n").unwrap();
        common::rust_crate(c, "gus_1", |lib| lib);
        std::fs::write(c.join("gus_1/tests/grade.rs"), "use example_submission::MySolution;\n\nproperties::grade!(MySolution, only: [Redundancy, EnergyDecrease]);\n").unwrap();
    });
    honest.extend(["Gus-1".to_string(), "gus_1".to_string()]);
    // The entries that are no hand-in of their own.
    common::python(&class, "victim");
    common::manifest(&class, "impostor", "exit 0", None);
    std::fs::write(class.join("impostor/submission.toml"), "command = \"exit 0\"\nstudent_id = \"victim\"\n").unwrap();
    common::python(&class, "Dup");
    common::python(&class, "dup");
    let fifo = std::ffi::CString::new(class.join("pipe").to_str().unwrap()).unwrap();
    // SAFETY: mkfifo(3) with a NUL-terminated path.
    assert_eq!(unsafe { libc::mkfifo(fifo.as_ptr(), 0o600) }, 0);
    std::fs::write(class.join("README.txt"), "").unwrap();
    std::fs::create_dir_all(class.join("empty")).unwrap();
    let refused = ["victim.py", "impostor", "Dup.py", "dup.py", "pipe", "README.txt", "empty"];
    assert_eq!(std::fs::read_dir(&class).unwrap().count(), 30);

    let build = common::rust_build_args();
    let args: Vec<&str> = build.iter().map(String::as_str).collect();
    let table = ok(&grade_class(&class, &out, &args));
    ok(&grade_class(&alone, &alone_out, &args));
    let rows = grades(&out);
    assert_eq!(rows.len(), 30, "{table}");
    for id in &honest {
        let (with, without) = (json(&common::student(&out, id).join("results.json")), json(&common::student(&alone_out, id).join("results.json")));
        let verdicts = |r: &Value| r["tests"].as_array().unwrap().iter().map(|t| (t["name"].clone(), t["score"].clone(), t["extra_data"]["status"].clone())).collect::<Vec<_>>();
        assert_eq!(verdicts(&with), verdicts(&without), "{id} in the class of 30");
    }
    let row = |id: &str| rows.iter().find(|r| r.0 == id).unwrap_or_else(|| panic!("no row {id}:\n{table}")).clone();
    for id in refused {
        assert_eq!(row(id).1, "invalid hand-in", "{id}:\n{table}");
    }
    assert_eq!((row("Gus-1").1.as_str(), row("Gus-1").2), ("graded", 35.0), "{table}");
    assert_eq!((row("gus_1").1.as_str(), row("gus_1").2), ("graded", 35.0), "{table}");
    assert!(json(&common::student(&out, "linky").join("record.json"))["notes"].to_string().contains(".venv: not copied (a symbolic link)"));

    // Another points file: every hand-in graded again, the changes in regrade.csv.
    let points = dir.join("reweight.toml");
    std::fs::write(&points, "[checks.pg_realises_primary_task]\npoints = 10\n").unwrap();
    let mut again = args.clone();
    again.extend(["--points", points.to_str().unwrap()]);
    let table = ok(&grade_class(&class, &out, &again));
    let rows = grades(&out);
    assert!(rows.iter().all(|r| r.1 != "cached"), "{table}");
    let regrade = std::fs::read_to_string(out.join("regrade.csv")).unwrap();
    assert!(regrade.lines().any(|l| l.starts_with("p01,graded,18,graded,26,84")), "{regrade}");
    assert!(table.contains("settings changed since the earlier grading: points"), "{table}");
}

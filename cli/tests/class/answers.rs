//! Answer files of formulas as hand-ins of a class: a `.toml` file entry and a folder with
//! an `answers.toml`, graded in process with the class's points.

use crate::common::{json, run, scratch, workspace};

/// A class of two answer files — the bundled correct one as `alice.toml`, the bundled
/// student one as `bob/answers.toml` — and a file that is not an answer file: each gets
/// its grade (23, 8, 0 errored), grades.csv has the deliverables' columns after the
/// checks, each report.txt is the `answers check` table and each feedback page shows it.
#[test]
fn answer_files_are_hand_ins_of_a_class() {
    let dir = scratch("answers");
    let (class, out) = (dir.join("in"), dir.join("out"));
    std::fs::create_dir_all(class.join("bob")).unwrap();
    std::fs::copy(workspace().join("fixtures/answers/correct.toml"), class.join("alice.toml")).unwrap();
    std::fs::copy(workspace().join("fixtures/answers/student.toml"), class.join("bob/answers.toml")).unwrap();
    std::fs::write(class.join("carol.toml"), "[ex2]\nMass = 1\n").unwrap();
    let output = run(&["grade-class", class.to_str().unwrap(), "--out", out.to_str().unwrap(), "--jobs", "2"], &[]);
    assert!(output.status.success(), "{}{}", String::from_utf8_lossy(&output.stdout), String::from_utf8_lossy(&output.stderr));
    let csv = std::fs::read_to_string(out.join("grades.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    assert!(header.ends_with(&properties::answers::deliverable_names()[..]), "{header:?}");
    let row = |id: &str| csv.lines().find(|l| l.starts_with(&format!("{id},"))).unwrap_or_else(|| panic!("{id} in {csv}")).split(',').map(str::to_string).collect::<Vec<_>>();
    assert_eq!(row("alice")[1..5], ["answers", "graded", "23", "23"]);
    assert_eq!(row("bob")[1..5], ["answers", "graded", "8", "23"]);
    assert_eq!(row("carol")[1..4], ["answers", "errored", "0"]);
    let carol = json(&out.join("students/carol/results.json"));
    assert!(carol["tests"][0]["output"].as_str().unwrap().contains("Mass"), "{carol}");
    let report = std::fs::read_to_string(out.join("students/bob/report.txt")).unwrap();
    assert!(report.contains("ex2_answer_g") && report.contains("should be a term in sin q1 cos q2"), "{report}");
    // The class pages show an answer file's feedback like a program's.
    let page = std::fs::read_to_string(out.join("students/bob/feedback.html")).unwrap();
    assert!(page.contains("ex2_answer_g") && page.contains("should be a term in sin q1 cos q2"), "{page}");
    // Its re-run hint is the command that checks an answer file, which takes no --cmd.
    assert!(page.contains("midterm answers check FILE") && !page.contains("grade --cmd"), "{page}");
    assert!(out.join("summary.html").is_file());
}

/// A class of answer files and programs: the statistics are of each student's percentage
/// of their own maximum (an answer file's 23 of 23 is 100 %, not 23 of 76), and each
/// pass-rate bar and its label share one denominator, the students the check graded.
#[test]
fn statistics_mix_no_maxima_and_a_bar_matches_its_label() {
    let dir = scratch("answers-stats");
    let (class, out) = (dir.join("in"), dir.join("out"));
    std::fs::create_dir_all(&class).unwrap();
    std::fs::copy(workspace().join("fixtures/answers/correct.toml"), class.join("alice.toml")).unwrap();
    std::fs::copy(workspace().join("example-submission/python/student.py"), class.join("bob.py")).unwrap();
    let output = run(&["grade-class", class.to_str().unwrap(), "--out", out.to_str().unwrap(), "--jobs", "2"], &[]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let summary = json(&out.join("summary.json"));
    let mean = summary["score"]["mean_percent"].as_f64().unwrap();
    let expected = (100.0 + 100.0 * 18.0 / 76.0) / 2.0;
    assert!((mean - expected).abs() < 1e-9, "mean {mean} % instead of {expected} %: {}", summary["score"]);
    assert!((summary["score"]["median_percent"].as_f64().unwrap() - expected).abs() < 1e-9, "the median of two is their mean");
    // kinematics_matches_oracle graded bob only (an answer file has no code checks): bob
    // passes it, so the bar is all green and the label 100 %.
    let page = std::fs::read_to_string(out.join("summary.html")).unwrap();
    let bar = page.split("<g class=\"check-bar\">").find(|g| g.contains(">kinematics_matches_oracle</text>")).unwrap();
    let widths: Vec<f64> = bar.match_indices("width=\"").map(|(i, _)| bar[i + 7..].split('"').next().unwrap().parse().unwrap()).collect();
    assert_eq!(widths.len(), 1, "one segment, the passed one: {bar}");
    assert!((widths[0] - 300.0).abs() < 0.1 && bar.contains(">100 %</text>"), "{bar}");
}

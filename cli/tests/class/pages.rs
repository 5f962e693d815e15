//! The pages of a graded class, `summary.html` and each `OUT/<id>/feedback.html`: their
//! text (plain `cargo test`), the pages of hand-ins whose results were reused, and what
//! headless Chromium renders of them (`.ci/class`, which installs Chromium).

use super::common;
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// The hostile hand-in: its language and what its program writes to stderr (which lands in
/// every check's message) are markup; so is the name of another entry, which is no student
/// id (it is refused, and its name shown).
const MALLORY: &str = "mallory";
const MALLORY_ENTRY: &str = "mallory<img src=x onerror=alert(1)> #1";
const MALLORY_LANGUAGE: &str = "<script>alert('language')</script>";
const MALLORY_STDERR: &str = "<script>alert(\"stderr\")</script> & more";

/// The class of this file, graded once for all its tests: the Python example (alice), the
/// oracle served by `midterm serve` (olivia), a program that never answers (hugo) and the
/// hostile one; returns the class folder and the output folder.
fn graded() -> &'static (PathBuf, PathBuf) {
    static GRADED: OnceLock<(PathBuf, PathBuf)> = OnceLock::new();
    GRADED.get_or_init(|| {
        let dir = common::scratch("pages");
        let (class, out) = (dir.join("class"), dir.join("out"));
        std::fs::create_dir_all(&class).unwrap();
        common::python(&class, "alice");
        common::oracle(&class, "olivia");
        common::hanging(&class, "hugo");
        std::fs::create_dir_all(class.join("mallory")).unwrap();
        // The pauses keep the stderr line within the first request's reply time: written
        // at once, or just before the exit, a loaded machine can report the exit without it.
        let command = format!("sleep 1; printf '%s\\n' '{MALLORY_STDERR}' >&2; sleep 1; exit 3");
        std::fs::write(class.join("mallory/submission.toml"), format!("command = {command:?}\nstudent_id = {MALLORY:?}\nlanguage = {MALLORY_LANGUAGE:?}\n")).unwrap();
        common::manifest(&class, MALLORY_ENTRY, "exit 1", None);
        let run = common::run(&["grade-class", &class.display().to_string(), "--out", &out.display().to_string(), "--jobs", "2", "--timeout", "5"], &[]);
        assert!(run.status.success(), "grade-class failed:\n{}", String::from_utf8_lossy(&run.stderr));
        (class, out)
    })
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// HTML-escaped, as the pages write text.
fn escaped(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;").replace('\'', "&#39;")
}

/// Percent-encoded as one segment of a URL, as the summary links to a student's folder.
fn url_segment(segment: &str) -> String {
    segment.bytes().map(|b| if b.is_ascii_alphanumeric() || b"-._~".contains(&b) { char::from(b).to_string() } else { format!("%{b:02X}") }).collect()
}

/// Points as the pages write them: `18`, `18.5`.
fn points(x: f64) -> String {
    let text = format!("{x:.2}");
    text.trim_end_matches('0').trim_end_matches('.').to_string()
}

fn tests_of(results: &Value) -> &[Value] {
    results["tests"].as_array().unwrap()
}

/// No markup of the hand-in's, no script, nothing loaded from outside (the only URL is the
/// SVG namespace).
fn assert_self_contained(page: &str, what: &str) {
    let lower = page.to_lowercase();
    for bad in ["<script", "<img", "<link", "<iframe", "<object", "javascript:"] {
        assert!(!lower.contains(bad), "{what} contains {bad:?}");
    }
    let urls = lower.matches("http://").count() + lower.matches("https://").count();
    assert_eq!(urls, lower.matches("http://www.w3.org/2000/svg").count(), "{what} refers to an outside resource");
}

#[test]
fn the_pages_show_totals_checks_and_failures_with_every_text_escaped() {
    let (_, out) = graded();
    let summary = common::json(&out.join("summary.json"));
    let all = summary["records"].as_array().unwrap();
    assert_eq!(all.len(), 5);
    let (records, refused): (Vec<&Value>, Vec<&Value>) = all.iter().partition(|r| r["outcome"] != "invalid hand-in");
    let class_page = read(&out.join("summary.html"));
    assert_self_contained(&class_page, "summary.html");
    // The histogram has its ten bins, the pass-rate chart one bar per check.
    assert_eq!(class_page.matches("<rect class=\"bin\"").count(), 10);
    let checks = summary["checks"].as_array().unwrap();
    assert_eq!(class_page.matches("<g class=\"check-bar\">").count(), checks.len());
    for check in checks {
        assert!(class_page.contains(&format!(">{}</text>", check["check"].as_str().unwrap())), "{check}");
    }

    for record in records {
        let id = record["id"].as_str().unwrap();
        let total = format!("{} / {}", points(record["score"].as_f64().unwrap()), points(record["max_score"].as_f64().unwrap()));
        assert!(class_page.contains(&format!("<a href=\"students/{}/feedback.html\">{}</a>", url_segment(id), escaped(id))), "no link to {id}");
        assert!(class_page.contains(&total), "no total of {id}");

        let page = read(&common::student(&out, id).join("feedback.html"));
        assert_self_contained(&page, &format!("{id}'s page"));
        assert!(page.contains(&format!("<strong id=\"total\">{total}</strong>")), "{id}'s page has no total {total}");
        let results = common::json(&common::student(&out, id).join("results.json"));
        assert!(page.contains(&results["extra_data"]["seed"].to_string()), "{id}'s page has no seed");
        for test in tests_of(&results) {
            let (name, status, e) = (test["name"].as_str().unwrap(), test["extra_data"]["status"].as_str().unwrap(), &test["extra_data"]);
            if status == "passed" {
                assert!(page.contains(&format!("<li><span class=\"badge passed\">passed</span> <code>{name}</code>")), "{id}: {name} not listed as passed");
                continue;
            }
            // A check not passed: its section, with its status, claim and message.
            let start = page.find(&format!("id=\"check-{name}\"")).unwrap_or_else(|| panic!("{id}: no section for {name}"));
            let section = &page[start..start + page[start..].find("</section>").unwrap()];
            let class = status.replace(' ', "-");
            assert!(section.contains(&format!("<span class=\"badge {class}\">{status}</span> <code>{name}</code>")), "{id}: {name}'s status");
            assert!(section.contains(&escaped(e["claim"].as_str().unwrap())), "{id}: {name}'s claim");
            let message = e["message"].as_str().unwrap();
            let headline = message.split("\n got:\n").next().unwrap();
            let same_as_above = section.contains("<b>What happened:</b> the same as for <a href=\"#check-");
            assert!(same_as_above || section.contains(&escaped(headline.split("; all: ").next().unwrap())), "{id}: {name}'s message");
            if message.contains("\n got:\n") {
                assert!(section.contains("<table class=\"diff\"><tr><th>Expected</th><th>Obtained from the submission</th></tr>"), "{id}: {name} has no expected against obtained");
            }
            if let Some(case) = e["counterexample"].as_str() {
                assert!(section.contains(&escaped(case)), "{id}: {name}'s counterexample");
            }
            assert_eq!(section.contains("<figure>\n<svg"), e["has_figure"] == true, "{id}: {name}'s figure");
        }
    }

    // The Python example fails, errs on nothing and leaves checks out; its figures are inline.
    let alice = read(&out.join("students/alice/feedback.html"));
    assert!(alice.contains("<h2 id=\"failed\">Failed (") && alice.contains("<h2 id=\"not-implemented\">Not implemented (") && !alice.contains("<h2 id=\"errored\">"));
    assert!(alice.contains("<table class=\"diff\">"), "the Python example's wrong dynamics show expected against obtained");
    assert!(alice.contains("<figure>\n<svg") && alice.contains("<polyline"), "a failing planar case is drawn");
    assert!(alice.contains("MIDTERM_SEED=") && alice.contains("--seed-from &quot;alice&quot;"), "the re-run hint");
    let olivia = read(&out.join("students/olivia/feedback.html"));
    assert!(olivia.contains("<h2 id=\"passed\">Passed (48)</h2>") && !olivia.contains("<section"), "the oracle passes everything");
    let hugo = read(&out.join("students/hugo/feedback.html"));
    assert!(hugo.contains("<h2 id=\"errored\">Errored (48)</h2>") && hugo.contains("no reply to the first request"), "a program that never answers errs");

    // The hostile hand-in's text is shown, escaped, everywhere it appears.
    let mallory = read(&common::student(&out, MALLORY).join("feedback.html"));
    assert!(mallory.contains(&escaped(MALLORY_STDERR)), "the stderr in the messages");
    assert!(mallory.contains(&format!("<h1>Feedback: {}</h1>", escaped(MALLORY))) && mallory.contains(&escaped(MALLORY_LANGUAGE)));
    assert!(class_page.contains(&escaped(MALLORY_LANGUAGE)));
    // The entry whose name is no id: its row, its name and its reason, escaped, no page.
    assert_eq!(refused.len(), 1);
    assert!(class_page.contains(&format!("<tr><td>{}</td>", escaped(MALLORY_ENTRY))), "the refused entry's row");
    assert!(class_page.contains("must start with a letter or a digit") || class_page.contains("ids are letters, digits"), "its reason");
    assert!(!common::student(out, MALLORY_ENTRY).exists());
}

/// Copies a folder, recursively.
fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        if entry.file_type().unwrap().is_dir() {
            copy_dir(&entry.path(), &to.join(entry.file_name()));
        } else {
            std::fs::copy(entry.path(), to.join(entry.file_name())).unwrap();
        }
    }
}

#[test]
fn hand_ins_whose_results_are_reused_get_their_pages_too() {
    let (class, out) = graded();
    let again = out.with_file_name("out-again");
    let _ = std::fs::remove_dir_all(&again);
    copy_dir(out, &again);
    std::fs::remove_file(again.join("summary.html")).unwrap();
    std::fs::remove_file(again.join("students/alice/feedback.html")).unwrap();
    std::fs::write(again.join("students/olivia/feedback.html"), "stale").unwrap();
    // The same settings as the first run: a change of settings would grade again.
    let run = common::run(&["grade-class", &class.display().to_string(), "--out", &again.display().to_string(), "--jobs", "2", "--timeout", "5"], &[]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let summary = common::json(&again.join("summary.json"));
    assert!(summary["records"].as_array().unwrap().iter().all(|r| r["outcome"] == "cached" || r["outcome"] == "invalid hand-in"), "{summary}");
    assert_eq!(read(&again.join("students/alice/feedback.html")), read(&out.join("students/alice/feedback.html")));
    assert!(read(&again.join("students/olivia/feedback.html")).contains("<strong id=\"total\">76 / 76</strong>"));
    // The summary says what the grading was, not only that it was reused.
    let class_page = read(&again.join("summary.html"));
    assert!(class_page.contains("<td>graded <span class=\"muted\">(cached)</span></td>") && class_page.contains("<td>errored <span class=\"muted\">(cached)</span></td>"));
}

/// What headless Chromium renders (feature `slow-tests`: `.ci/class` installs Chromium).
#[cfg(feature = "slow-tests")]
mod rendered {
    use super::*;
    use std::os::unix::process::CommandExt as _;
    use std::process::{Command, Stdio};
    use std::time::{Duration, Instant};

    /// Chromium on PATH; a test that needs it fails without it (never skips).
    fn chromium() -> PathBuf {
        std::env::var_os("PATH")
            .into_iter()
            .flat_map(|path| std::env::split_paths(&path).collect::<Vec<_>>())
            .map(|dir| dir.join("chromium"))
            .find(|candidate| candidate.is_file())
            .unwrap_or_else(|| panic!("`chromium` is not on PATH: run .ci/class, which installs Debian's chromium package (apt-get install chromium)"))
    }

    /// A `file://` URL of `path`, each segment percent-encoded.
    fn file_url(path: &Path) -> String {
        let path = std::path::absolute(path).unwrap();
        let segments: Vec<String> = path.iter().skip(1).map(|s| url_segment(&s.to_string_lossy())).collect();
        format!("file:///{}", segments.join("/"))
    }

    /// Runs headless Chromium with `args` then `url`, within two minutes; its stdout (through
    /// a file: a pipe left unread while waiting would fill up and stall it).
    fn headless(args: &[&str], url: &str, profile: &Path) -> String {
        let stdout_path = profile.with_extension("stdout");
        let stdout = std::fs::File::create(&stdout_path).unwrap();
        let mut child = Command::new(chromium())
            // Its own process group: on a time-out, its helpers go with it.
            .process_group(0)
            .args(["--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars", "--no-first-run"])
            .arg(format!("--user-data-dir={}", profile.display()))
            .args(args)
            .arg(url)
            .stdin(Stdio::null())
            .stdout(stdout)
            .stderr(Stdio::null())
            .spawn()
            .expect("chromium starts");
        let deadline = Instant::now() + Duration::from_secs(120);
        let status = loop {
            if let Some(status) = child.try_wait().unwrap() {
                break status;
            }
            if Instant::now() > deadline {
                let _ = Command::new("kill").args(["-KILL", "--", &format!("-{}", child.id())]).status();
                let _ = child.wait();
                panic!("chromium did not render {url} within 120 s");
            }
            std::thread::sleep(Duration::from_millis(100));
        };
        assert!(status.success(), "chromium failed on {url}: {status}");
        read(&stdout_path)
    }

    /// The size of a PNG file (its IHDR), and the file's length.
    fn png_size(path: &Path) -> (u32, u32, usize) {
        let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("no screenshot {}: {e}", path.display()));
        assert!(bytes.starts_with(b"\x89PNG\r\n\x1a\n") && &bytes[12..16] == b"IHDR", "{} is not a PNG", path.display());
        let be = |i: usize| u32::from_be_bytes(bytes[i..i + 4].try_into().unwrap());
        (be(16), be(20), bytes.len())
    }

    #[test]
    fn chromium_renders_the_summary_and_a_feedback_page() {
        let chromium = chromium();
        let (_, out) = graded();
        let profile = out.with_file_name("chromium-profile");
        let summary = common::json(&out.join("summary.json"));
        let alice = summary["records"].as_array().unwrap().iter().find(|r| r["id"] == "alice").unwrap();
        let alice_total = format!("{} / {}", points(alice["score"].as_f64().unwrap()), points(alice["max_score"].as_f64().unwrap()));
        eprintln!("rendering with {}", chromium.display());

        // The class page as the browser parsed it: both charts, every check, a link per student.
        let dom = headless(&["--dump-dom"], &file_url(&out.join("summary.html")), &profile);
        assert!(dom.contains("<svg class=\"chart histogram\"") && dom.contains("<svg class=\"chart pass-rates\""), "no charts in the rendered summary:\n{dom}");
        assert_eq!(dom.matches("<rect class=\"bin\"").count(), 10, "the histogram's bins");
        let checks = summary["checks"].as_array().unwrap();
        assert_eq!(dom.matches("<g class=\"check-bar\">").count(), checks.len(), "one bar per check");
        assert!(dom.matches("<rect class=\"passed\"").count() > 0 && dom.contains("<rect class=\"errored\""), "the bars' parts");
        for check in checks {
            assert!(dom.contains(check["check"].as_str().unwrap()), "{} is not on the rendered summary", check["check"]);
        }
        for record in summary["records"].as_array().unwrap().iter().filter(|r| r["outcome"] != "invalid hand-in") {
            let id = record["id"].as_str().unwrap();
            assert!(dom.contains(&format!("href=\"students/{}/feedback.html\"", url_segment(id))), "no link to {id}'s page");
        }
        assert!(dom.contains(&alice_total), "alice's total is not on the rendered summary");
        // The hostile text is text: no element of its own.
        assert!(!dom.contains("<img") && !dom.contains("<script") && dom.contains("mallory&lt;img src=x onerror=alert(1)&gt; #1"), "the hostile entry's name is not escaped in the rendered summary");

        // A student's page: the total, the failing checks in full with a figure.
        let dom = headless(&["--dump-dom"], &file_url(&out.join("students/alice/feedback.html")), &profile);
        assert!(dom.contains(&format!("<strong id=\"total\">{alice_total}</strong>")), "alice's total is not on her rendered page");
        let results = common::json(&out.join("students/alice/results.json"));
        for test in tests_of(&results) {
            assert!(dom.contains(&format!("<code>{}</code>", test["name"].as_str().unwrap())), "{} is not on alice's rendered page", test["name"]);
        }
        assert!(dom.contains("<section class=\"check failed\"") && dom.contains("<section class=\"check not-implemented\""));
        assert!(dom.contains("<figure>") && dom.contains("<polyline"), "no figure on alice's rendered page");
        let dom = headless(&["--dump-dom"], &file_url(&common::student(&out, MALLORY).join("feedback.html")), &profile);
        assert!(!dom.contains("<script") && !dom.contains("<img") && dom.contains("&lt;script&gt;alert(\"stderr\")&lt;/script&gt; &amp; more"), "the hostile stderr is not escaped on the rendered page");

        // What a person sees: screenshots of both pages, far from a blank page's.
        let blank = out.with_file_name("blank.html");
        std::fs::write(&blank, "<!DOCTYPE html><html><body></body></html>").unwrap();
        let shots = out.with_file_name("screenshots");
        std::fs::create_dir_all(&shots).unwrap();
        let shoot = |page: &Path, name: &str| {
            let png = shots.join(name);
            let _ = std::fs::remove_file(&png);
            headless(&["--window-size=1000,1400", &format!("--screenshot={}", png.display())], &file_url(page), &profile);
            png_size(&png)
        };
        let (_, _, blank_bytes) = shoot(&blank, "blank.png");
        for (page, name) in [(out.join("summary.html"), "summary.png"), (out.join("students/alice/feedback.html"), "alice.png")] {
            let (width, height, bytes) = shoot(&page, name);
            assert_eq!((width, height), (1000, 1400), "{name}'s size");
            assert!(bytes > 5 * blank_bytes, "{name} looks blank: {bytes} bytes against {blank_bytes} for a blank page (see {})", shots.display());
        }
    }
}

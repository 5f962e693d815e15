//! Self-contained HTML pages of a graded class, built from the files on disk (so that a
//! cached hand-in gets its page too):
//! - `OUT/<id>/feedback.html`: the student's total, seed and re-run hint; each check not
//!   passed in full (its claim, what happened, expected against obtained, the minimal
//!   counterexample, the figure of a failing planar case, the requests and replies), the
//!   passed ones in a short list;
//! - `OUT/summary.html`: the score histogram (ten bins) and the pass rate per check, drawn
//!   as SVG, the most common failure reasons, and a link to each student's page.
//!
//! Inline CSS and SVG, no script, no external resource (a Content-Security-Policy says
//! so to the browser); every text taken from the results is HTML-escaped.

use serde_json::Value;
use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::Path;

/// Writes `OUT/<id>/feedback.html` for each student of `OUT/summary.json`, then
/// `OUT/summary.html`.
pub fn write(out: &Path) -> Result<(), String> {
    let summary = read_json(&out.join("summary.json"))?;
    let mut records = Vec::new();
    for record in summary["records"].as_array().into_iter().flatten() {
        let Some(id) = record["id"].as_str().filter(|id| is_folder_name(id)) else {
            records.push(record.clone());
            continue;
        };
        let dir = super::student_dir(out, id);
        // An entry that could not be graded has no folder, and no page.
        if !dir.is_dir() {
            records.push(record.clone());
            continue;
        }
        let record = with_outcome_on_disk(record, read_json(&dir.join("record.json")).ok());
        let results = read_json(&dir.join("results.json"));
        let figure = |check: &str| is_folder_name(check).then(|| std::fs::read_to_string(dir.join("figures").join(format!("{check}.svg"))).ok()).flatten();
        super::write_atomically(&dir.join("feedback.html"), &feedback_page(&record, &results, figure))?;
        records.push(record);
    }
    super::write_atomically(&out.join("summary.html"), &summary_page(&summary, &records))
}

/// A student's record with the outcome of their `record.json` (the run's record says
/// `cached` for results reused from an earlier run), e.g. `graded`, and `cached: true`.
fn with_outcome_on_disk(record: &Value, on_disk: Option<Value>) -> Value {
    let mut record = record.clone();
    if record["outcome"] == "cached" {
        if let Some(outcome) = on_disk.as_ref().and_then(|r| r["outcome"].as_str()).filter(|o| *o != "cached") {
            record["outcome"] = outcome.into();
            record["cached"] = true.into();
        }
    }
    record
}

fn read_json(path: &Path) -> Result<Value, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))
}

/// A name usable as one path component (not empty, `.`, `..`, nor with a separator).
fn is_folder_name(name: &str) -> bool {
    !name.is_empty() && name != "." && name != ".." && !name.contains(['/', '\\', '\0'])
}

/// `text` with `& < > " '` escaped: safe as HTML text and as a quoted attribute value.
pub fn escape(text: &str) -> String {
    let mut escaped = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => escaped.push_str("&amp;"),
            '<' => escaped.push_str("&lt;"),
            '>' => escaped.push_str("&gt;"),
            '"' => escaped.push_str("&quot;"),
            '\'' => escaped.push_str("&#39;"),
            c => escaped.push(c),
        }
    }
    escaped
}

/// `segment` percent-encoded as one segment of a relative URL (a student id with a space,
/// `#` or `?` still links to its folder).
fn url_segment(segment: &str) -> String {
    segment.bytes().map(|b| if b.is_ascii_alphanumeric() || b"-._~".contains(&b) { char::from(b).to_string() } else { format!("%{b:02X}") }).collect()
}

/// Points as a person writes them: `18`, `18.5`, `0.33`.
fn points(x: f64) -> String {
    let text = format!("{x:.2}");
    let text = text.trim_end_matches('0').trim_end_matches('.');
    if text == "-0" { "0".into() } else { text.into() }
}

/// `score` as a whole percentage of `max` (0 when there is nothing to score).
fn percent(score: f64, max: f64) -> f64 {
    if max > 0.0 { (100.0 * score / max).round() } else { 0.0 }
}

fn str_of<'a>(value: &'a Value, key: &str) -> &'a str {
    value[key].as_str().unwrap_or_default()
}

/// A check's status as `results.json` says it (`extra_data.status`, else Gradescope's
/// `status`), as a CSS class.
fn status_of(test: &Value) -> &str {
    test["extra_data"]["status"].as_str().or_else(|| test["status"].as_str()).unwrap_or("failed")
}

/// `not implemented` → `not-implemented`.
fn class_of(status: &str) -> String {
    status.chars().map(|c| if c.is_ascii_alphanumeric() { c.to_ascii_lowercase() } else { '-' }).collect()
}

/// The colour of a status in the charts and badges.
fn colour(status: &str) -> &'static str {
    match status {
        "passed" => "#27ae60",
        "failed" => "#c0392b",
        "not implemented" => "#7f8c8d",
        "errored" => "#e67e22",
        _ => "#bbbbbb",
    }
}

/// The groups of checks not passed on a feedback page, in order: status, heading, what it means.
const NOT_PASSED: [(&str, &str, &str); 3] = [
    ("failed", "Failed", "the claim is false for the submission: a wrong answer, shown on its smallest failing input."),
    ("errored", "Errored", "the check could not run to its end (no answer, a crash, a time-out or a build that failed)."),
    ("not implemented", "Not implemented", "the submission does not implement what the check needs. This is not a wrong answer."),
];

const STYLE: &str = "\
body{font:15px/1.45 system-ui,-apple-system,'Segoe UI',sans-serif;color:#222;max-width:64rem;margin:1.5rem auto;padding:0 1rem}
h1{font-size:1.6rem;margin:.3rem 0}h2{font-size:1.25rem;margin:2rem 0 .6rem;border-bottom:1px solid #ddd}h3{font-size:1.05rem;margin:0 0 .3rem}
code,pre{font-family:ui-monospace,'DejaVu Sans Mono',monospace;font-size:13px}
pre{background:#f5f5f5;padding:.45rem .7rem;margin:.3rem 0;max-height:18rem;overflow:auto;white-space:pre-wrap;overflow-wrap:anywhere}
a{color:#1f5fa8}.muted{color:#666}.note{color:#555;margin-top:-.3rem}
.badge{text-decoration:none;display:inline-block;padding:0 .45em;border-radius:.3em;color:#fff;font-size:.8rem;font-weight:600;vertical-align:.1em;white-space:nowrap}
.badge.passed{background:#27ae60}.badge.failed{background:#c0392b}.badge.not-implemented{background:#7f8c8d}.badge.errored{background:#e67e22}.badge.other{background:#555}
.total{font-size:1.15rem}.total strong{font-size:1.5rem}
.warning{background:#fff4e0;border-left:4px solid #d35400;padding:.4rem .8rem}
.check{border-left:4px solid #bbb;background:#fcfcfc;padding:.6rem 1rem;margin:1rem 0}
.check.failed{border-color:#c0392b}.check.errored{border-color:#e67e22}.check.not-implemented{border-color:#7f8c8d}
.check p{margin:.25rem 0}.pts{color:#555;float:right}h3 .muted{font-weight:normal;font-size:.9rem}
table{border-collapse:collapse;margin:.4rem 0}th,td{text-align:left;vertical-align:top;padding:.2rem .6rem;border-bottom:1px solid #e5e5e5}
table.diff{width:100%;table-layout:fixed}table.diff td{padding:0 .3rem 0 0;border:0}table.diff td.expected pre{background:#eef7f0}table.diff td.obtained pre{background:#fbeeec}
td.num,th.num{text-align:right}table.reasons td:nth-child(3){width:50%}table.reasons code{font-size:12px}
details{margin:.3rem 0}summary{cursor:pointer;color:#333}
figure{margin:.5rem 0}figure svg{max-width:min(100%,36rem);height:auto;border:1px solid #ddd}figcaption{color:#666;font-size:.9rem}
ul.passed{list-style:none;padding-left:0}ul.passed li{margin:.15rem 0}
svg.chart{max-width:100%;height:auto}
.legend span{margin-right:1rem}.legend i{display:inline-block;width:.8em;height:.8em;margin-right:.3em;vertical-align:-.05em}
";

/// A whole page: `body` under a title, with the style and a policy that allows no script
/// and nothing from outside.
fn page(title: &str, body: &str) -> String {
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; style-src 'unsafe-inline'\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>{}</title>\n<style>\n{STYLE}</style>\n</head>\n<body>\n{body}</body>\n</html>\n",
        escape(title)
    )
}

/// A student's feedback page. `record` is the student's entry of `summary.json`, `results`
/// their `results.json` (or why it could not be read), `figure` the SVG of a check's
/// failing case, if any.
fn feedback_page(record: &Value, results: &Result<Value, String>, figure: impl Fn(&str) -> Option<String>) -> String {
    let id = str_of(record, "id");
    let mut body = String::new();
    let _ = writeln!(body, "<p class=\"muted\"><a href=\"../../summary.html\">Class summary</a></p>\n<h1>Feedback: {}</h1>", escape(id));
    let results = match results {
        Ok(results) => results,
        Err(why) => {
            let _ = writeln!(body, "<p class=\"warning\">No results for this hand-in ({}): {}.</p>", escape(str_of(record, "outcome")), escape(why));
            return page(&format!("Feedback: {id}"), &body);
        }
    };
    let tests: &[Value] = results["tests"].as_array().map_or(&[], Vec::as_slice);
    let score = results["score"].as_f64().or_else(|| record["score"].as_f64()).unwrap_or(0.0);
    let max = results["extra_data"]["max_score"].as_f64().or_else(|| record["max_score"].as_f64()).unwrap_or_else(|| tests.iter().filter_map(|t| t["max_score"].as_f64()).sum());
    let _ = writeln!(body, "<p class=\"total\">Total <strong id=\"total\">{} / {}</strong> points ({} %)</p>", points(score), points(max), percent(score, max));
    let mut counts = String::new();
    for status in ["passed", "failed", "errored", "not implemented"] {
        let n = tests.iter().filter(|t| status_of(t) == status).count();
        // A link to the group's section, when there is one.
        let (tag, href) = if n > 0 { ("a", format!(" href=\"#{}\"", class_of(status))) } else { ("span", String::new()) };
        let _ = write!(counts, "<{tag} class=\"badge {}\"{href}>{n} {status}</{tag}> ", class_of(status));
    }
    let _ = writeln!(body, "<p>{}<span class=\"muted\">of {} checks</span></p>", counts, tests.len());
    let (language, outcome) = (str_of(record, "language"), str_of(record, "outcome"));
    if !language.is_empty() || !outcome.is_empty() {
        let _ = writeln!(body, "<p class=\"muted\">Language: {} · outcome: {}</p>", escape(language), escape(outcome));
    }
    let layers: Vec<&str> = record["sandbox"].as_array().into_iter().flatten().filter_map(Value::as_str).collect();
    if !layers.is_empty() {
        let _ = writeln!(body, "<p class=\"muted\">Sandbox: {}</p>", escape(&layers.join(", ")));
    }
    for note in record["notes"].as_array().into_iter().flatten().filter_map(Value::as_str) {
        let _ = writeln!(body, "<p class=\"muted\">Note: {}</p>", escape(note));
    }
    if results["extra_data"]["complete"] == false {
        let why = str_of(results, "output").lines().next().unwrap_or_default();
        let _ = writeln!(body, "<p class=\"warning\">{}</p>", escape(why));
    }
    body.push_str(&seed_hint(results, record));

    for (status, heading, meaning) in NOT_PASSED {
        // A status this page does not know is listed with the failures.
        let group: Vec<&Value> = tests.iter().filter(|t| status_of(t) == status || (status == "failed" && !["passed", "errored", "not implemented"].contains(&status_of(t)))).collect();
        if group.is_empty() {
            continue;
        }
        let _ = writeln!(body, "<h2 id=\"{}\">{heading} ({})</h2>\n<p class=\"note\">{}</p>", class_of(status), group.len(), escape(meaning));
        // A long message shown once per group (a build's errors, a report that never came).
        let mut shown: HashMap<String, &str> = HashMap::new();
        for (i, test) in group.iter().enumerate() {
            let message = message_of(test);
            let long = message.lines().count() > 3 || message.len() > 400;
            let same_as = if long { shown.get(&message).copied() } else { None };
            body.push_str(&check_in_full(test, &message, same_as, &format!("{}-{i}-", class_of(status)), &figure));
            shown.entry(message).or_insert_with(|| str_of(test, "name"));
        }
    }
    let passed: Vec<&Value> = tests.iter().filter(|t| status_of(t) == "passed").collect();
    if !passed.is_empty() {
        let _ = writeln!(body, "<h2 id=\"passed\">Passed ({})</h2>\n<ul class=\"passed\">", passed.len());
        for test in passed {
            let e = &test["extra_data"];
            let _ = writeln!(
                body,
                "<li><span class=\"badge passed\">passed</span> <code>{}</code> <span class=\"muted\">({} / {})</span> {}</li>",
                escape(str_of(test, "name")),
                points(test["score"].as_f64().unwrap_or(0.0)),
                points(test["max_score"].as_f64().unwrap_or(0.0)),
                escape(str_of(e, "claim"))
            );
        }
        body.push_str("</ul>\n");
    }
    page(&format!("Feedback: {id}"), &body)
}

/// The seed of the student's cases and how to run them again.
fn seed_hint(results: &Value, record: &Value) -> String {
    let seed = results["extra_data"]["seed"].as_u64().or_else(|| record["seed"].as_u64());
    let Some(seed) = seed else { return String::new() };
    let from = results["extra_data"]["seed_from"].as_str().map(|id| format!(", from the student id <code>{}</code>", escape(id))).unwrap_or_default();
    // An answer file is checked by `answers check`, which takes the seed from MIDTERM_SEED only.
    if record["language"] == "answers" {
        return format!("<p>Seed <code>{seed}</code>{from}: every run with this seed draws the same points. Check the file again with <code>MIDTERM_SEED={seed} midterm answers check FILE</code>.</p>\n");
    }
    let again = results["extra_data"]["seed_from"].as_str().map(|id| format!(" (or <code>--seed-from {}</code>)", escape(&format!("{id:?}")))).unwrap_or_default();
    format!(
        "<p>Seed <code>{seed}</code>{from}: every run with this seed draws the same cases. Re-run them with <code>MIDTERM_SEED={seed} midterm grade --cmd …</code>{again}.</p>\n"
    )
}

/// A check's message: `extra_data.message`, else the lines of its output after the claim.
fn message_of(test: &Value) -> String {
    match str_of(&test["extra_data"], "message") {
        "" => message_from_output(str_of(test, "output")),
        message => message.to_string(),
    }
}

/// One check not passed, in full, with its `message` (or, if `same_as` names a check above
/// with the same message, a link to it). `prefix` keeps the ids of its figure apart from
/// the other figures of the page.
fn check_in_full(test: &Value, message: &str, same_as: Option<&str>, prefix: &str, figure: &impl Fn(&str) -> Option<String>) -> String {
    let e = &test["extra_data"];
    let (name, status) = (str_of(test, "name"), status_of(test));
    let known = ["failed", "errored", "not implemented"].contains(&status);
    let class = if known { class_of(status) } else { "other".into() };
    let visibility = match str_of(test, "visibility") {
        "" | "visible" => String::new(),
        "hidden" => " <span class=\"muted\">(hidden on Gradescope)</span>".into(),
        other => format!(" <span class=\"muted\">(on Gradescope: shown {})</span>", escape(&other.replace('_', " "))),
    };
    let mut s = format!(
        "<section class=\"check {class}\" id=\"check-{}\">\n<h3><span class=\"badge {class}\">{}</span> <code>{}</code>{visibility}<span class=\"pts\">{} / {}</span></h3>\n",
        url_segment(name),
        escape(status),
        escape(name),
        points(test["score"].as_f64().unwrap_or(0.0)),
        points(test["max_score"].as_f64().unwrap_or(0.0)),
    );
    let about = [str_of(e, "topic").to_string(), kind_description(str_of(e, "kind"))].into_iter().filter(|x| !x.is_empty()).collect::<Vec<_>>().join(" · ");
    if !about.is_empty() {
        let _ = writeln!(s, "<p class=\"muted\">{}</p>", escape(&about));
    }
    let claim = str_of(e, "claim");
    if !claim.is_empty() {
        let _ = writeln!(s, "<p><b>Claim:</b> {}</p>", escape(claim));
    }
    let output = str_of(test, "output");
    let (headline, values) = split_message(message);
    if let Some(other) = same_as {
        let _ = writeln!(s, "<p><b>What happened:</b> the same as for <a href=\"#check-{}\"><code>{}</code></a>.</p>", url_segment(other), escape(other));
    } else if !headline.is_empty() {
        let _ = writeln!(s, "<p><b>What happened:</b></p>\n<pre class=\"message\">{}</pre>", escape(&headline));
    }
    if let Some((expected, obtained)) = values {
        let _ = writeln!(
            s,
            "<table class=\"diff\"><tr><th>Expected</th><th>Obtained from the submission</th></tr>\n<tr><td class=\"expected\"><pre>{}</pre></td><td class=\"obtained\"><pre>{}</pre></td></tr></table>",
            escape(&expected),
            escape(&obtained)
        );
    }
    if let Some(case) = e["counterexample"].as_str() {
        let _ = writeln!(s, "<details open><summary><b>Minimal counterexample</b> (the smallest input found on which the claim is false)</summary>\n<pre class=\"counterexample\">{}</pre></details>", escape(case));
    }
    if let Some(svg) = figure(name).and_then(|svg| inline_svg(&svg, prefix)) {
        let _ = writeln!(s, "<figure>\n{svg}\n<figcaption>The failing case, drawn in the plane: what the oracle expects against what the submission answered.</figcaption></figure>");
    }
    let calls = calls_from_output(output);
    if !calls.is_empty() {
        let _ = writeln!(
            s,
            "<details><summary>The requests to the program and its replies ({}; pipe a → line into your program to replay it)</summary>\n<pre>{}</pre></details>",
            calls.lines().filter(|l| l.starts_with('→')).count(),
            escape(&calls)
        );
    }
    s.push_str("</section>\n");
    s
}

/// What a check's kind compares, in words.
fn kind_description(kind: &str) -> String {
    match kind {
        "Differential" => "compared with the oracle".into(),
        "SelfConsistency" => "a theorem on the submission's own answers".into(),
        "Frozen" => "the exam's own answers".into(),
        other => other.into(),
    }
}

/// The message of a check, from its Gradescope output (a `results.json` without
/// `extra_data.message`): the lines after the claim, up to the counterexample, the calls or
/// the seed.
fn message_from_output(output: &str) -> String {
    let lines: Vec<&str> = output.lines().collect();
    let start = lines.iter().position(|l| l.starts_with("claim:")).map_or(0, |i| i + 1);
    let end = lines.iter().skip(start).position(|l| l.starts_with("minimal failing input:") || l.starts_with("its requests to the child") || l.starts_with("seed: ")).map_or(lines.len(), |i| start + i);
    lines[start..end].join("\n")
}

/// The requests and replies of a check's reported case, from its Gradescope output.
fn calls_from_output(output: &str) -> String {
    let mut lines = output.lines().skip_while(|l| !l.starts_with("its requests to the child")).skip(1);
    lines.by_ref().take_while(|l| !l.starts_with("seed: ")).collect::<Vec<_>>().join("\n")
}

/// A message split into its headline and, when it shows both, the expected and the
/// obtained values: `… got:\n<matrix>\n expected:\n<matrix>` (a matrix comparison) or
/// `…; all: GOT vs EXPECTED` (an exam answer).
fn split_message(message: &str) -> (String, Option<(String, String)>) {
    if let Some((headline, rest)) = message.split_once("\n got:\n") {
        if let Some((got, expected)) = rest.split_once("\n expected:\n") {
            return (headline.to_string(), Some((expected.to_string(), got.to_string())));
        }
    }
    let (first, more) = message.split_once('\n').unwrap_or((message, ""));
    if let Some((headline, all)) = first.rsplit_once("; all: ") {
        if let Some((got, expected)) = all.split_once(" vs ") {
            let headline = if more.is_empty() { headline.to_string() } else { format!("{headline}\n{more}") };
            return (headline, Some((expected.to_string(), got.to_string())));
        }
    }
    (message.to_string(), None)
}

/// A figure's `<svg>` element to put into the page, its ids (and the references to them)
/// prefixed by `prefix`; `None` unless it is a plain drawing (no script, event handler,
/// foreign object or outside reference).
fn inline_svg(svg: &str, prefix: &str) -> Option<String> {
    let start = svg.find("<svg")?;
    let end = svg.rfind("</svg>")? + "</svg>".len();
    let svg = svg.get(start..end)?;
    let lower = svg.to_ascii_lowercase();
    let handler = lower.match_indices("on").any(|(i, _)| {
        let before = lower[..i].chars().next_back().is_some_and(char::is_whitespace);
        let after = lower[i + 2..].trim_start_matches(|c: char| c.is_ascii_alphabetic());
        before && lower[i + 2..].starts_with(|c: char| c.is_ascii_alphabetic()) && after.trim_start().starts_with('=')
    });
    let outside = lower.match_indices("href=").any(|(i, _)| !lower[i + 5..].trim_start_matches(['"', '\'']).starts_with('#'));
    if handler || outside || ["<script", "<foreignobject", "javascript:", "<!entity", "<iframe"].iter().any(|bad| lower.contains(bad)) {
        return None;
    }
    Some(svg.replace("id=\"", &format!("id=\"{prefix}")).replace("url(#", &format!("url(#{prefix}")).replace("href=\"#", &format!("href=\"#{prefix}")))
}

/// The class's page, from `summary.json` and the students' `records`.
fn summary_page(summary: &Value, records: &[Value]) -> String {
    let reasons: &[Value] = summary["failure_reasons"].as_array().map_or(&[], Vec::as_slice);
    let mut body = String::from("<h1>Class summary</h1>\n");
    let _ = writeln!(
        body,
        "<p>{} students · mean <strong>{:.0} %</strong> · median <strong>{:.0} %</strong> of each student's maximum · graded in {:.0} s · <a href=\"grades.csv\">grades.csv</a> · <a href=\"summary.json\">summary.json</a></p>",
        summary["students"].as_u64().unwrap_or(records.len() as u64),
        summary["score"]["mean_percent"].as_f64().unwrap_or(0.0),
        summary["score"]["median_percent"].as_f64().unwrap_or(0.0),
        summary["wall_seconds"].as_f64().unwrap_or(0.0),
    );
    let reasons_link = if reasons.is_empty() { "" } else { " · <a href=\"#reasons\">failure reasons</a>" };
    let _ = writeln!(body, "<p class=\"note\">{}</p>", escape(&sandbox_line(records)));
    let settings = &summary["settings"];
    if settings.is_object() {
        let _ = writeln!(
            body,
            "<p class=\"note\">Graded with: harness {}, points {} (hash {}), case scale {}, tolerance factor {}, timeout {} s, hand-in budget {} s, cargo profile {}.</p>",
            escape(str_of(settings, "harness")),
            escape(str_of(settings, "points")),
            escape(str_of(settings, "points_hash")),
            settings["case_scale"],
            settings["tolerance"],
            settings["timeout"],
            settings["handin_budget"],
            escape(str_of(settings, "cargo_profile"))
        );
    }
    let _ = writeln!(body, "<p class=\"muted\"><a href=\"#distribution\">score distribution</a> · <a href=\"#pass-rates\">pass rate per check</a> · <a href=\"#students\">students</a>{reasons_link}</p>");
    body.push_str("<h2 id=\"distribution\">Score distribution</h2>\n<p class=\"note\">Students per tenth of the maximum score.</p>\n");
    body.push_str(&histogram(summary["distribution"].as_array().map_or(&[], Vec::as_slice)));
    body.push_str("<h2 id=\"pass-rates\">Pass rate per check</h2>\n<p class=\"note legend\">");
    for status in ["passed", "failed", "errored", "not implemented"] {
        let _ = write!(body, "<span><i style=\"background:{}\"></i>{status}</span>", colour(status));
    }
    body.push_str("</p>\n");
    body.push_str(&pass_rates(summary["checks"].as_array().map_or(&[], Vec::as_slice)));

    body.push_str("<h2 id=\"students\">Students</h2>\n<table class=\"students\"><tr><th>Student</th><th>Language</th><th>Outcome</th><th class=\"num\">Score</th><th class=\"num\">%</th></tr>\n");
    for record in records {
        let id = str_of(record, "id");
        let (score, max) = (record["score"].as_f64().unwrap_or(0.0), record["max_score"].as_f64().unwrap_or(0.0));
        let graded = record["key"].as_str().is_some_and(|k| !k.is_empty());
        let student = if graded && is_folder_name(id) { format!("<a href=\"students/{}/feedback.html\">{}</a>", url_segment(id), escape(id)) } else { escape(id) };
        let why = if graded { String::new() } else { record["notes"].as_array().into_iter().flatten().filter_map(Value::as_str).map(|n| format!("<br><span class=\"muted\">{}</span>", escape(n))).collect() };
        let _ = writeln!(
            body,
            "<tr><td>{student}</td><td>{}</td><td>{}{}{why}</td><td class=\"num\">{} / {}</td><td class=\"num\">{}</td></tr>",
            escape(str_of(record, "language")),
            escape(str_of(record, "outcome")),
            if record["cached"] == true { " <span class=\"muted\">(cached)</span>" } else { "" },
            points(score),
            points(max),
            percent(score, max)
        );
    }
    body.push_str("</table>\n");

    if !reasons.is_empty() {
        body.push_str("<h2 id=\"reasons\">Most common failure reasons</h2>\n<p class=\"note\">Messages with their numbers replaced by #.</p>\n<table class=\"reasons\"><tr><th class=\"num\">Times</th><th>Status</th><th>Message</th><th>Checks</th></tr>\n");
        for reason in reasons {
            let status = str_of(reason, "status");
            let checks: Vec<String> = reason["checks"].as_array().into_iter().flatten().filter_map(Value::as_str).map(|c| format!("<code>{}</code>", escape(c))).collect();
            let _ = writeln!(
                body,
                "<tr><td class=\"num\">{}</td><td><span class=\"badge {}\">{}</span></td><td>{}</td><td>{}</td></tr>",
                reason["count"].as_u64().unwrap_or(0),
                class_of(status),
                escape(status),
                escape(str_of(reason, "message")),
                checks.join(" ")
            );
        }
        body.push_str("</table>\n");
    }
    page("Class summary", &body)
}

/// The score histogram: one bar per bin of `summary.json`'s `distribution`.
/// Which sandbox layers the hand-ins' processes ran in, as the records say.
fn sandbox_line(records: &[Value]) -> String {
    let mut seen: Vec<String> = Vec::new();
    for record in records {
        let layers: Vec<&str> = record["sandbox"].as_array().into_iter().flatten().filter_map(Value::as_str).collect();
        if !layers.is_empty() {
            let line = layers.join(", ");
            if !seen.contains(&line) {
                seen.push(line);
            }
        }
    }
    match &seen[..] {
        [] => "Sandbox: none (every hand-in was an answer file, or --no-sandbox).".into(),
        [one] => format!("Sandbox layers of every hand-in that ran code: {one}."),
        many => format!("Sandbox layers (they differ between hand-ins): {}.", many.join(" | ")),
    }
}

fn histogram(bins: &[Value]) -> String {
    let (width, height, left, right, top, bottom) = (640.0, 260.0, 44.0, 12.0, 16.0, 44.0);
    let most = bins.iter().filter_map(|b| b["students"].as_u64()).max().unwrap_or(0).max(1);
    let step = most.div_ceil(5);
    let plot_height = height - top - bottom;
    let slot = (width - left - right) / bins.len().max(1) as f64;
    let y = |n: f64| top + plot_height * (1.0 - n / most as f64);
    let mut svg = format!("<svg class=\"chart histogram\" xmlns=\"http://www.w3.org/2000/svg\" width=\"{width}\" height=\"{height}\" viewBox=\"0 0 {width} {height}\" font-family=\"sans-serif\" font-size=\"12\" role=\"img\" aria-label=\"Score distribution\">\n");
    for tick in (0..=most).step_by(step as usize) {
        let (at, end, label) = (y(tick as f64), width - right, left - 6.0);
        let _ = writeln!(svg, "<line x1=\"{left}\" x2=\"{end}\" y1=\"{at:.1}\" y2=\"{at:.1}\" stroke=\"#e5e5e5\"/><text x=\"{label}\" y=\"{:.1}\" text-anchor=\"end\" fill=\"#555\">{tick}</text>", at + 4.0);
    }
    for (i, bin) in bins.iter().enumerate() {
        let n = bin["students"].as_u64().unwrap_or(0);
        let (from, to) = (bin["from_percent"].as_u64().unwrap_or(10 * i as u64), bin["to_percent"].as_u64().unwrap_or(10 * i as u64 + 10));
        let x = left + slot * i as f64 + 3.0;
        let _ = writeln!(
            svg,
            "<rect class=\"bin\" x=\"{x:.1}\" y=\"{:.1}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"#2e86c1\"><title>{from}–{to} %: {n} students</title></rect>",
            y(n as f64),
            slot - 6.0,
            plot_height * n as f64 / most as f64
        );
        if n > 0 {
            let _ = writeln!(svg, "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{n}</text>", x + slot / 2.0 - 3.0, y(n as f64) - 4.0);
        }
        let _ = writeln!(svg, "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\" fill=\"#555\">{from}–{to}</text>", x + slot / 2.0 - 3.0, height - bottom + 16.0);
    }
    let (end, base, middle) = (width - right, height - bottom, left + (width - left - right) / 2.0);
    let _ = writeln!(
        svg,
        "<line x1=\"{left}\" x2=\"{end}\" y1=\"{base}\" y2=\"{base}\" stroke=\"#333\"/><text x=\"{middle}\" y=\"{}\" text-anchor=\"middle\" fill=\"#333\">score, % of the maximum</text>\n</svg>",
        height - 8.0
    );
    svg
}

/// The pass rate per check: one bar per entry of `summary.json`'s `checks`, split by status.
fn pass_rates(checks: &[Value]) -> String {
    let (row, bar, gap) = (20.0, 300.0, 10.0);
    let label = checks.iter().map(|c| str_of(c, "check").chars().count()).max().unwrap_or(10) as f64 * 7.4 + 12.0;
    let (width, height) = (label + bar + 60.0, row * checks.len() as f64 + 24.0);
    let mut svg = format!("<svg class=\"chart pass-rates\" xmlns=\"http://www.w3.org/2000/svg\" width=\"{width:.0}\" height=\"{height:.0}\" viewBox=\"0 0 {width:.0} {height:.0}\" font-family=\"sans-serif\" font-size=\"12\" role=\"img\" aria-label=\"Pass rate per check\">\n");
    for tick in [0.0, 0.5, 1.0] {
        let x = label + bar * tick;
        let _ = writeln!(svg, "<line x1=\"{x:.1}\" x2=\"{x:.1}\" y1=\"0\" y2=\"{:.0}\" stroke=\"#ccc\"/><text x=\"{x:.1}\" y=\"{:.0}\" text-anchor=\"middle\" fill=\"#555\">{} %</text>", height - 18.0, height - 4.0, tick * 100.0);
    }
    for (i, check) in checks.iter().enumerate() {
        let name = str_of(check, "check");
        let counts = &check["counts"];
        // The students this check graded: the bar and its label share this denominator (the
        // hand-ins that were not graded by it, "missing", are left out of both).
        let total: u64 = counts.as_object().map_or(0, |c| c.iter().filter(|(s, _)| s.as_str() != "missing").filter_map(|(_, n)| n.as_u64()).sum()).max(1);
        let y = row * i as f64;
        let _ = writeln!(
            svg,
            "<g class=\"check-bar\"><text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"end\" font-family=\"ui-monospace,'DejaVu Sans Mono',monospace\">{}</text>",
            label - gap,
            y + 14.0,
            escape(name)
        );
        let mut x = label;
        let statuses = ["passed", "failed", "errored", "not implemented"];
        let others = counts.as_object().into_iter().flatten().filter(|(s, _)| !statuses.contains(&s.as_str()) && s.as_str() != "missing");
        for (status, n) in statuses.iter().map(|s| (s.to_string(), counts[*s].as_u64().unwrap_or(0))).chain(others.map(|(s, n)| (s.clone(), n.as_u64().unwrap_or(0)))) {
            if n == 0 {
                continue;
            }
            let w = bar * n as f64 / total as f64;
            let _ = writeln!(
                svg,
                "<rect class=\"{}\" x=\"{x:.1}\" y=\"{:.1}\" width=\"{w:.1}\" height=\"{:.1}\" fill=\"{}\"><title>{}: {n} {}</title></rect>",
                class_of(&status),
                y + 3.0,
                row - 6.0,
                colour(&status),
                escape(name),
                escape(&status)
            );
            x += w;
        }
        let rate = check["pass_rate"].as_f64().unwrap_or(0.0);
        let _ = writeln!(svg, "<text x=\"{:.1}\" y=\"{:.1}\">{:.0} %</text></g>", label + bar + 6.0, y + 14.0, 100.0 * rate);
    }
    svg.push_str("</svg>\n");
    svg
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn text_is_escaped() {
        assert_eq!(escape("<script>alert('x & \"y\"')</script>"), "&lt;script&gt;alert(&#39;x &amp; &quot;y&quot;&#39;)&lt;/script&gt;");
        assert_eq!(url_segment("a b#?é"), "a%20b%23%3F%C3%A9");
        assert_eq!((points(18.0), points(18.5), points(1.0 / 3.0), points(-0.0)), ("18".into(), "18.5".into(), "0.33".into(), "0".into()));
    }

    #[test]
    fn odd_results_still_make_a_page() {
        let record = json!({ "id": "x", "score": 2.0, "max_score": 4.0 });
        for results in [Ok(json!({})), Ok(json!({ "tests": [{}, { "name": 3, "extra_data": null }] })), Ok(json!([])), Err("cannot read results.json".to_string())] {
            let page = feedback_page(&record, &results, |_| None);
            assert!(page.contains("Feedback: x") && page.ends_with("</html>\n"), "{page}");
        }
        let page = summary_page(&json!({ "checks": [{}], "distribution": [{}] }), &[json!({ "id": "../x" }), json!({})]);
        assert!(page.contains("<h2 id=\"students\">Students</h2>") && !page.contains("href=\"..%2Fx"), "{page}");
    }

    #[test]
    fn a_long_message_is_shown_once_per_group() {
        let errors = "the hand-in does not compile; the compiler's first errors:\nerror: expected `;`\n --> src/lib.rs:3:1\n  |";
        let test = |name: &str| json!({ "name": name, "extra_data": { "status": "errored", "message": errors } });
        let results = Ok(json!({ "tests": [test("a"), test("b"), { "name": "c", "extra_data": { "status": "errored", "message": "short" } }, { "name": "d", "extra_data": { "status": "errored", "message": "short" } }] }));
        let page = feedback_page(&json!({ "id": "x" }), &results, |_| None);
        assert_eq!(page.matches("error: expected `;`").count(), 1, "{page}");
        assert!(page.contains("the same as for <a href=\"#check-a\"><code>a</code></a>"));
        assert_eq!(page.matches("<pre class=\"message\">short</pre>").count(), 2);
    }

    #[test]
    fn expected_and_obtained_are_split_from_the_message() {
        let (headline, values) = split_message("NE: entry (0, 0) is -0.5, expected 0.5 (difference -1)\n got:\n  [ -0.5]\n expected:\n  [  0.5]");
        assert_eq!((headline.as_str(), values), ("NE: entry (0, 0) is -0.5, expected 0.5 (difference -1)", Some(("  [  0.5]".into(), "  [ -0.5]".into()))));
        let (headline, values) = split_message("τ[0] = -3.1, expected -1.5; all: [-3.1, 2.4] vs [-1.5, 1.2]");
        assert_eq!((headline.as_str(), values), ("τ[0] = -3.1, expected -1.5", Some(("[-1.5, 1.2]".into(), "[-3.1, 2.4]".into()))));
        assert_eq!(split_message("clearance: not implemented"), ("clearance: not implemented".into(), None));
    }

    #[test]
    fn only_plain_drawings_are_inlined_with_their_ids_apart() {
        let svg = "<?xml version=\"1.0\"?>\n<svg><defs><marker id=\"head\"/></defs><line marker-end=\"url(#head)\"/><text>on the arm = 1</text></svg>\n";
        assert_eq!(inline_svg(svg, "f1-").as_deref(), Some("<svg><defs><marker id=\"f1-head\"/></defs><line marker-end=\"url(#f1-head)\"/><text>on the arm = 1</text></svg>"));
        for bad in ["<svg><script>alert(1)</script></svg>", "<svg onload=\"alert(1)\"></svg>", "<svg><a href=\"https://x\">x</a></svg>", "<svg><foreignObject/></svg>", "no drawing"] {
            assert_eq!(inline_svg(bad, "f1-"), None, "{bad}");
        }
    }
}

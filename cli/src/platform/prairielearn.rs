//! PrairieLearn: the course files of an externally graded question, and the grading of one
//! submission in its grading container.
//!
//! Source: PrairieLearn's documentation, `docs/externalGrading.md`
//! (<https://prairielearn.readthedocs.io/en/latest/externalGrading/>): "Configuring and
//! enabling external grader support" (`externalGradingOptions` in the question's
//! `info.json`: `image`, `entrypoint`, `serverFilesCourse`, `timeout` — 30 s by default, at
//! most 600 —, `enableNetworking`, off by default), "The Grading Process" (`/grade/student`,
//! `/grade/tests`, `/grade/serverFilesCourse`, `/grade/data/data.json`; the results in
//! `/grade/results/results.json`, a folder the grader must create) and "Grading results"
//! (`gradable`, `score` in [0, 1], `message`, `output`, `format_errors`, `images`, and
//! `tests[]` with `name`, `description`, `points`, `max_points`, `message`, `output`,
//! `images`; at most 1 MB), checked by `fixtures/prairielearn-results.schema.json`; and
//! `docs/dockerImages.md` (a custom image is built for linux/amd64 and pushed to Docker
//! Hub). `data.json` is the `data` of the question's `grade()`, whose documented fields
//! (`docs/question/server.md`) name no user: the student id is the variant's
//! (`variant_seed`).
//!
//! The course files:
//!
//! ```text
//! serverFilesCourse/midterm/entrypoint        the grading job's entrypoint
//! serverFilesCourse/midterm/bin/midterm       a prebuilt midterm (a bundle made with --binary)
//! questions/QUESTION/info.json                External grading with the options below
//! questions/QUESTION/question.html            a file upload and the grader's results
//! questions/QUESTION/tests/points.toml        points of every check (→ /grade/tests)
//! image/Dockerfile, image/harness/…           the grading image (a source bundle)
//! README.md                                   how the bundle was made, what goes where
//! ```
//!
//! The results: a hand-in that cannot be graded at all — none, of no known kind, one that
//! does not compile, a program that never answered, or one the harness could not grade —
//! is `gradable: false` with the reason
//! in `message` and `format_errors` (the docs' own examples: "a syntax error", "the input
//! was missing, invalid, or formatted incorrectly"; the student loses no attempt). Otherwise
//! `score` is the points earned over the points available, and `tests` has one entry per
//! check. PrairieLearn has no per-test visibility: a check that the points file does not
//! make `visible` is listed with its points but without its message and output.

use super::bundle::{self, File};
use super::{find_handin, student_id, BundleOptions, Job};
use crate::class::{GradingOptions, Record};
use clap::Args;
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

const ENTRYPOINT: &str = include_str!("templates/prairielearn/entrypoint");
const DOCKERFILE: &str = include_str!("templates/prairielearn/Dockerfile");
const QUESTION: &str = include_str!("templates/prairielearn/question.html");

/// Where the entrypoint is in the grading container.
const ENTRYPOINT_PATH: &str = "/grade/serverFilesCourse/midterm/entrypoint";
/// The documented limit of results.json.
const MAX_BYTES: usize = 1_000_000;

/// The options of `midterm autograder prairielearn`.
#[derive(Args)]
pub struct BundleArgs {
    /// The folder to write the course files into (merge it into the course's repository).
    #[arg(long)]
    out: PathBuf,
    /// The grading image info.json names: the one you build from OUT/image and push
    /// (required for a source bundle); with --binary, an image with python3 (default
    /// prairielearn/grader-python).
    #[arg(long)]
    image: Option<String>,
    /// The question's folder name under questions/.
    #[arg(long, default_value = "midterm")]
    question: String,
    /// The grading job's timeout in info.json, in seconds (PrairieLearn allows at most 600).
    #[arg(long, default_value_t = 600)]
    job_timeout: u32,
    #[command(flatten)]
    options: BundleOptions,
}

/// A UUID for the question, the same for the same name (a regenerated bundle keeps its
/// question): two 64-bit FNV-1a hashes, with the version-4 and variant bits set.
fn uuid(name: &str) -> String {
    let hash = |salt: u8| properties::config::fnv1a_64(name.bytes().chain([salt]));
    let (a, b) = (hash(1), hash(2));
    let (a, b) = ((a & !0xf000) | 0x4000, (b & !(0xc << 60)) | (0x8 << 60));
    let hex = format!("{a:016x}{b:016x}");
    format!("{}-{}-{}-{}-{}", &hex[..8], &hex[8..12], &hex[12..16], &hex[16..20], &hex[20..])
}

/// `midterm autograder prairielearn`: writes the course files.
pub fn bundle(args: BundleArgs) -> Result<String, String> {
    let o = &args.options;
    if args.job_timeout == 0 || args.job_timeout > 600 {
        return Err(format!("--job-timeout must be in 1..=600 seconds (PrairieLearn's limit), got {}", args.job_timeout));
    }
    if o.grading.handin_budget + 60.0 > f64::from(args.job_timeout) {
        return Err(format!("--handin-budget {} leaves less than a minute of the {} s job timeout for starting and a Rust build: lower it", o.grading.handin_budget, args.job_timeout));
    }
    if args.question.is_empty() || args.question.contains(['/', '\\']) || args.question.starts_with('.') {
        return Err(format!("--question {:?}: a folder name", args.question));
    }
    let image = match (&args.image, &o.binary) {
        (Some(image), _) => {
            bundle::image_reference(image)?;
            image.clone()
        }
        (None, Some(_)) => "prairielearn/grader-python".to_string(),
        (None, None) => return Err("--image NAME: the Docker Hub image you will build from OUT/image/Dockerfile and push (info.json names it; PrairieLearn pulls it)".into()),
    };
    let version = env!("CARGO_PKG_VERSION");
    let rust_image = format!("rust:{}-bookworm", if o.rust_toolchain == "stable" { "1" } else { o.rust_toolchain.as_str() });
    let values = [("VERSION", version), ("MODE", o.mode()), ("GRADING_ARGS", &o.run_arguments()?), ("IMAGE", &image), ("RUST_IMAGE", &rust_image)];
    let question = format!("questions/{}", args.question);
    let info = json!({
        "uuid": uuid(&args.question),
        "title": "Robotics 2 midterm: the property-graded hand-in",
        "topic": "Robotics 2 midterm",
        "tags": ["midterm", "code"],
        "type": "v3",
        "singleVariant": true,
        "gradingMethod": "External",
        "externalGradingOptions": {
            "image": image,
            "entrypoint": ENTRYPOINT_PATH,
            "serverFilesCourse": ["midterm/"],
            "timeout": args.job_timeout,
        },
    });
    let mut files = vec![
        File::script("serverFilesCourse/midterm/entrypoint", &super::render("entrypoint", ENTRYPOINT, &values)),
        File::text(&format!("{question}/info.json"), &(serde_json::to_string_pretty(&info).expect("JSON serialises") + "\n")),
        File::text(&format!("{question}/question.html"), &super::render("question.html", QUESTION, &values)),
        File::text(&format!("{question}/tests/points.toml"), &o.points_text()?),
    ];
    let contents = match &o.binary {
        Some(path) => {
            files.push(bundle::binary(path, "serverFilesCourse/midterm/bin/midterm")?);
            format!("serverFilesCourse/midterm/bin/midterm, a prebuilt midterm for the image {image} (programs only: Python, submission.toml)")
        }
        None => {
            files.push(File::text("image/Dockerfile", &super::render("Dockerfile", DOCKERFILE, &values)));
            let sources = bundle::sources(&crate::class::harness_root(), "image/harness/")?;
            let n = sources.len();
            files.extend(sources);
            format!("image/, the grading image: its Dockerfile and the harness's sources ({n} files); build it for linux/amd64 and push it as {image}")
        }
    };
    files.push(File::text("README.md", &readme(&args.question, &contents)));
    bundle::write_folder(&args.out, &files)?;
    Ok(format!("wrote {} files into {}: serverFilesCourse/midterm/, {question}/ and {contents}.", files.len(), args.out.display()))
}

fn readme(question: &str, contents: &str) -> String {
    format!(
        "# PrairieLearn external grader of the Robotics 2 midterm\n\n\
         Made by `midterm autograder prairielearn` (midterm {}). Copy serverFilesCourse/ and\n\
         questions/ into the course's repository; the question questions/{question} grades an\n\
         uploaded hand-in (a Python program, a Rust crate, or a submission.toml) with the\n\
         entrypoint serverFilesCourse/midterm/entrypoint, which runs `midterm autograder run\n\
         prairielearn` and writes /grade/results/results.json. Points: questions/{question}/tests/points.toml.\n\
         Also here: {contents}.\n",
        env!("CARGO_PKG_VERSION")
    )
}

/// The student id of a job: its variant's seed, from `data.json`.
fn variant_id(path: &Path) -> Option<(String, String)> {
    let data: Value = serde_json::from_str(&std::fs::read_to_string(path).ok()?).ok()?;
    let seed = &data["variant_seed"];
    let seed = seed.as_u64().map(|s| s.to_string()).or_else(|| seed.as_i64().map(|s| s.to_string())).or_else(|| seed.as_str().map(String::from))?;
    Some((format!("prairielearn-variant-{seed}"), "data.json variant_seed: each variant has its own cases".into()))
}

/// `midterm autograder run prairielearn`: grades `/grade/student` into
/// `/grade/results/results.json` (under `root`).
pub fn run(root: &Path, options: GradingOptions) -> Result<String, String> {
    let grade = root.join("grade");
    let results = grade.join("results/results.json");
    let (json, summary, failure) = match Job::new(options, &grade.join("midterm-work")) {
        Ok(job) => {
            let (json, summary) = grade_job(&grade, &job);
            (json, summary, None)
        }
        Err(why) => {
            let message = format!("The autograder could not grade this submission: {why}. This is an error of the autograder, not of your submission (no attempt is counted); please tell your instructor.");
            (json!({ "gradable": false, "message": message }), message.clone(), Some(why))
        }
    };
    super::write_file(&results, &serde_json::to_string(&fit(json)).expect("JSON serialises"))?;
    // The job's output may be shown to the student: the summary only, never hidden checks.
    failure.map_or(Ok(summary), Err)
}

/// The results of the job, and a one-line summary.
fn grade_job(grade: &Path, job: &Job) -> (Value, String) {
    let found = find_handin(&grade.join("student"), &job.work);
    let manifest = found.as_ref().ok().and_then(super::manifest_id);
    let (id, identity) = student_id(variant_id(&grade.join("data/data.json")), manifest, "prairielearn");
    let cases = format!("cases drawn for student id {id:?} ({})", identity.describe());
    let graded = found.and_then(|mut handin| {
        handin.id = id.clone();
        let (record, dir) = job.grade(&handin)?;
        Ok((handin, record, dir))
    });
    let (handin, record, dir) = match graded {
        Ok(graded) => graded,
        Err(why) => {
            let message = format!("Not graded: {why}.");
            return (json!({ "gradable": false, "message": message, "format_errors": [why] }), format!("{message} ({cases})"));
        }
    };
    let gs: Value = match std::fs::read_to_string(dir.join("results.json")).map_err(|e| e.to_string()).and_then(|t| serde_json::from_str(&t).map_err(|e| e.to_string())) {
        Ok(gs) => gs,
        Err(why) => {
            let message = format!("The autograder could not read its own results ({why}): an error of the autograder, not of your submission.");
            return (json!({ "gradable": false, "message": message }), message);
        }
    };
    let head = format!("Graded {}: {}; {cases}.", super::describe(&handin), super::outcome(&record, &job.options));
    let json = results(&gs, &record, &dir.join("figures"), &head, job.options.hidden_checks);
    let summary = format!("{head} {}", gs["output"].as_str().unwrap_or_default());
    (json, summary)
}

/// PrairieLearn's results from the Gradescope results of `Grader` (what `grade-class`
/// writes): see the module's doc.
fn results(gs: &Value, record: &Record, figures: &Path, head: &str, hidden: crate::class::HiddenChecks) -> Value {
    let tests = gs["tests"].as_array().cloned().unwrap_or_default();
    if ["build failed", "errored", "harness error"].contains(&record.outcome.as_str()) {
        // Every check errored with the same reason: the compiler's errors, why the program
        // never answered, or why the harness could not run the grading.
        let why = tests.first().and_then(|t| t["extra_data"]["message"].as_str()).unwrap_or("the hand-in could not be run").to_string();
        let message = format!("{head} The hand-in could not be graded: {why}");
        return json!({ "gradable": false, "message": message, "format_errors": [why] });
    }
    let mut image_bytes = 0;
    let shown = |t: &&Value| hidden == crate::class::HiddenChecks::Listed || matches!(t["visibility"].as_str(), Some("visible") | None);
    let tests: Vec<Value> = tests
        .iter()
        .filter(shown)
        .map(|t| {
            let name = t["name"].as_str().unwrap_or_default();
            let mut test = json!({
                "name": name,
                "description": t["extra_data"]["claim"].as_str().unwrap_or_default(),
                "points": t["score"].as_f64().unwrap_or(0.0),
                "max_points": t["max_score"].as_f64().unwrap_or(0.0),
            });
            match t["visibility"].as_str() {
                Some("visible") | None => {
                    let status = t["extra_data"]["status"].as_str().unwrap_or_default();
                    let message = t["extra_data"]["message"].as_str().filter(|m| !m.is_empty()).map_or(status.to_string(), |m| format!("{status}: {m}"));
                    test["message"] = message.into();
                    test["output"] = t["output"].clone();
                    // A failing planar counterexample's drawing, as the docs' data URL.
                    if let Ok(svg) = std::fs::read(figures.join(format!("{name}.svg"))) {
                        if image_bytes + svg.len() < MAX_BYTES / 4 {
                            image_bytes += svg.len();
                            test["images"] = json!([{ "label": "counterexample", "url": format!("data:image/svg+xml;base64,{}", bundle::base64(&svg)) }]);
                        }
                    }
                }
                Some(visibility) => test["message"] = format!("the details of this check are hidden (visibility {visibility} in the points file)").into(),
            }
            test
        })
        .collect();
    let max = record.max_score;
    let score = if max > 0.0 { (record.score / max).clamp(0.0, 1.0) } else { 0.0 };
    json!({
        "gradable": true,
        "score": score,
        "message": head,
        "output": gs["output"].as_str().unwrap_or_default(),
        "tests": tests,
    })
}

/// `json` within the documented 1 MB: images dropped first, then the outputs clipped.
fn fit(mut json: Value) -> Value {
    let size = |j: &Value| serde_json::to_string(j).map_or(0, |s| s.len());
    if size(&json) <= MAX_BYTES {
        return json;
    }
    if let Some(tests) = json["tests"].as_array_mut() {
        tests.iter_mut().filter_map(Value::as_object_mut).for_each(|t| drop(t.remove("images")));
    }
    for keep in [20_000, 4_000, 1_000, 200, 0] {
        if size(&json) <= MAX_BYTES {
            break;
        }
        if let Some(tests) = json["tests"].as_array_mut() {
            for t in tests.iter_mut() {
                for field in ["output", "message", "description"] {
                    if let Some(text) = t[field].as_str().filter(|o| o.chars().count() > keep) {
                        t[field] = format!("{}… (clipped to fit PrairieLearn's 1 MB of results)", text.chars().take(keep).collect::<String>()).into();
                    }
                }
            }
        }
        for field in ["output", "message"] {
            if let Some(text) = json[field].as_str().filter(|o| o.chars().count() > keep.max(2_000)) {
                json[field] = format!("{}… (clipped to fit PrairieLearn's 1 MB of results)", text.chars().take(keep.max(2_000)).collect::<String>()).into();
            }
        }
    }
    json
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_question_uuid_is_stable_and_version_4() {
        let u = uuid("midterm");
        assert_eq!(u, uuid("midterm"));
        assert_ne!(u, uuid("midterm2"));
        assert_eq!(u.len(), 36);
        assert_eq!(&u[14..15], "4");
        assert!("89ab".contains(&u[19..20]), "{u}");
    }

    #[test]
    fn oversized_results_are_clipped_to_one_megabyte() {
        let big = "x".repeat(200_000);
        let tests: Vec<Value> = (0..10).map(|_| json!({ "name": "t", "output": big, "images": [{ "url": big }] })).collect();
        let fitted = fit(json!({ "gradable": true, "score": 0.5, "tests": tests }));
        assert!(serde_json::to_string(&fitted).unwrap().len() <= MAX_BYTES);
        assert!(fitted["tests"][0].get("images").is_none());
    }
}

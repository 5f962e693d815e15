//! `midterm exam`: the four exercises from their fixtures, and random variants.

use clap::ValueEnum;
use oracle::exam::{ex1, ex2, ex3, ex4};
use std::path::{Path, PathBuf};

#[derive(Clone, Copy, ValueEnum)]
pub enum Exercise {
    Ex1,
    Ex2,
    Ex3,
    Ex4,
}

/// TOML with floats rounded to 12 significant digits (`0.6` instead of `0.6000000000000001`).
fn tidy_toml<T: serde::Serialize>(value: &T) -> Result<String, String> {
    fn tidy(v: serde_json::Value) -> serde_json::Value {
        use serde_json::Value as J;
        match v {
            J::Number(n) if n.is_f64() => serde_json::json!(oracle::exam::answers::round_sig(n.as_f64().unwrap_or(0.0), 12)),
            J::Array(a) => J::Array(a.into_iter().map(tidy).collect()),
            J::Object(o) => J::Object(o.into_iter().map(|(k, x)| (k, tidy(x))).collect()),
            other => other,
        }
    }
    let json = tidy(serde_json::to_value(value).map_err(|e| e.to_string())?);
    let table: toml::Value = serde_json::from_value(json).map_err(|e| e.to_string())?;
    toml::to_string(&table).map_err(|e| e.to_string())
}

/// Draws the configuration of an Exercise-1 fixture (the exam's Figure 1) as SVG into `path`.
fn draw(f: &ex1::Ex1Fixture, path: &Path) -> Result<(), String> {
    let svg = oracle::exam::figure::ex1_figure(f).map_err(|e| e.to_string())?;
    std::fs::write(path, svg).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// A random well-posed variant: its fixture (TOML) and its solution; `svg` draws an
/// Exercise-1 variant.
fn variant(exercise: Exercise, seed: u64, json: bool, svg: Option<&Path>) -> Result<String, String> {
    use properties::variants;
    let (fixture, answers) = match exercise {
        Exercise::Ex1 => {
            let f = variants::ex1(seed)?;
            let s = ex1::solve(&f).map_err(|e| e.to_string())?;
            if let Some(path) = svg {
                draw(&f, path)?;
            }
            (tidy_toml(&f)?, s.answers())
        }
        Exercise::Ex2 => {
            let f = variants::ex2(seed)?;
            let s = ex2::solve(&f).map_err(|e| e.to_string())?;
            (tidy_toml(&f)?, s.answers())
        }
        Exercise::Ex4 => {
            let f = variants::ex4(seed)?;
            let s = ex4::solve(&f).map_err(|e| e.to_string())?;
            let raw: toml::Value = toml::from_str(&f.to_toml()).map_err(|e| e.to_string())?;
            (tidy_toml(&raw)?, s.answers())
        }
        Exercise::Ex3 => return Err("variants exist for ex1, ex2 and ex4 (Exercise 3 takes any robot file: --fixture)".into()),
    };
    answers.ensure_finite().map_err(|e| e.to_string())?;
    Ok(if json {
        serde_json::to_string_pretty(&serde_json::json!({ "seed": seed, "fixture": fixture, "answers": answers.to_json() })).expect("serialises")
    } else {
        format!("# variant {seed}: fixture\n\n{fixture}\n# solution\n\n{}", answers.to_text())
    })
}

fn read(path: &Path) -> Result<String, String> {
    oracle::exam::fixture::read_file(path, oracle::exam::fixture::MAX_FIXTURE).map_err(|why| format!("cannot read {}: {why}", path.display()))
}

/// Solves an exercise from its fixture: a title and the named answers.
fn solve(exercise: Exercise, fixture: Option<PathBuf>) -> Result<(String, oracle::exam::Answers), String> {
    let name = fixture.as_ref().map(|p| p.display().to_string());
    match exercise {
        Exercise::Ex1 => {
            let f = match &fixture {
                Some(path) => ex1::Ex1Fixture::from_toml(name.as_deref().unwrap_or_default(), &read(path)?),
                None => ex1::Ex1Fixture::exam(),
            }
            .map_err(|e| e.to_string())?;
            let solution = ex1::solve(&f).map_err(|e| format!("exercise 1 has no solution for this fixture: {e}"))?;
            Ok((format!("Exercise 1 — Projected Gradient and Task Priority for a planar {}R arm", f.robot.link_lengths.len()), solution.answers()))
        }
        Exercise::Ex2 => {
            let f = match &fixture {
                Some(path) => ex2::Ex2Fixture::from_toml(name.as_deref().unwrap_or_default(), &read(path)?),
                None => ex2::Ex2Fixture::exam(),
            }
            .map_err(|e| e.to_string())?;
            let solution = ex2::solve(&f).map_err(|e| format!("exercise 2 has no solution for this fixture: {e}"))?;
            Ok(("Exercise 2 — dynamic model and analysis of the 2R spatial robot".to_string(), solution.answers()))
        }
        Exercise::Ex3 => {
            let f = match &fixture {
                Some(path) => ex3::Ex3Fixture::read(path),
                None => ex3::Ex3Fixture::exam(),
            }
            .map_err(|e| e.to_string())?;
            let solution = ex3::solve(&f).map_err(|e| format!("exercise 3 has no solution for this fixture: {e}"))?;
            Ok(("Exercise 3 — NE₀(q, 0, 0) in free space and with an end-effector wrench".to_string(), solution.answers()))
        }
        Exercise::Ex4 => {
            let f = match &fixture {
                Some(path) => ex4::Ex4Fixture::read(path),
                None => ex4::Ex4Fixture::exam(),
            }
            .map_err(|e| e.to_string())?;
            let solution = ex4::solve(&f).map_err(|e| format!("exercise 4 has no solution for this fixture: {e}"))?;
            Ok(("Exercise 4 — torques that decrease the total energy fastest".to_string(), solution.answers()))
        }
    }
}


/// `midterm exam EXERCISE`: the solution from a fixture (or a variant), as text or JSON;
/// `--svg` also draws Exercise 1.
pub fn command(exercise: Exercise, fixture: Option<PathBuf>, json: bool, variant: Option<u64>, svg: Option<PathBuf>) -> Result<String, String> {
    if svg.is_some() && !matches!(exercise, Exercise::Ex1) {
        return Err("--svg draws Exercise 1 only".into());
    }
    if let Some(seed) = variant {
        return self::variant(exercise, seed, json, svg.as_deref());
    }
    if let Some(path) = svg {
        let f = match &fixture {
            Some(p) => ex1::Ex1Fixture::from_toml(&p.display().to_string(), &read(p)?),
            None => ex1::Ex1Fixture::exam(),
        }
        .map_err(|e| e.to_string())?;
        draw(&f, &path)?;
    }
    let (title, answers) = solve(exercise, fixture)?;
    answers.ensure_finite().map_err(|e| e.to_string())?;
    Ok(if json { serde_json::to_string_pretty(&answers.to_json()).expect("answers serialise") } else { format!("{title}\n\n{}", answers.to_text()) })
}

//! Mutation testing of the harness: every mutant of the corpus is caught by at least one
//! check, each reported minimal case is one the oracle passes, the README's table lists the
//! checks that catch each mutant, and the correct implementations are never flagged, over
//! 20 seeds.

use properties::config::{Seed, DEFAULT_SEED};
use properties::grade::run::{first_failure, property};
use properties::grade::{registry, run_check, Settings, Shared, Verdict};
use properties::submissions::corpus::Mutant;
use properties::submissions::Oracle;
use std::sync::{Arc, OnceLock};

/// The settings of the corpus runs: the default seed and case counts, whatever the
/// environment says, so that the README's table is reproducible.
fn corpus_settings() -> Settings {
    Settings { seed: Seed::number(DEFAULT_SEED), case_scale: 1.0, ..Settings::default() }
}

/// A mutant's verdict on each check, by check name.
type Verdicts = Vec<(&'static str, Verdict)>;

/// Every check's verdict for every mutant of the corpus (graded once, on two workers, and
/// shared by the tests below).
fn graded_corpus() -> &'static [(Mutant, Verdicts)] {
    static GRADED: OnceLock<Vec<(Mutant, Verdicts)>> = OnceLock::new();
    GRADED.get_or_init(|| {
        oracle::init();
        let corpus = Mutant::all();
        let settings = corpus_settings();
        let mut graded: Vec<(usize, Mutant, Verdicts)> = std::thread::scope(|scope| {
            let workers: Vec<_> = (0..2)
                .map(|w| {
                    let (corpus, settings) = (&corpus, &settings);
                    scope.spawn(move || {
                        corpus
                            .iter()
                            .enumerate()
                            .filter(|(i, _)| i % 2 == w)
                            .map(|(i, m)| {
                                let sub: Shared = Arc::new(*m);
                                (i, *m, registry().iter().map(|c| (c.name, run_check(c, &sub, settings).0)).collect())
                            })
                            .collect::<Vec<_>>()
                    })
                })
                .collect();
            workers.into_iter().flat_map(|w| w.join().expect("worker finished")).collect()
        });
        graded.sort_by_key(|(i, _, _)| *i);
        graded.into_iter().map(|(_, m, v)| (m, v)).collect()
    })
}

/// The checks that fail a mutant.
fn catching(verdicts: &[(&'static str, Verdict)]) -> Vec<&'static str> {
    verdicts.iter().filter(|(_, v)| matches!(v, Verdict::Failed { .. })).map(|(name, _)| *name).collect()
}

/// The table of the README: one row per mutant, the number of checks that catch it and
/// their names.
fn catch_table() -> String {
    let mut table = String::from("| mutant | checks | caught by |\n| --- | ---: | --- |\n");
    for (m, verdicts) in graded_corpus() {
        let names = catching(verdicts);
        let list = names.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", ");
        table.push_str(&format!("| `{m:?}` | {} | {list} |\n", names.len()));
    }
    table
}

#[test]
fn every_mutant_is_caught_by_some_check() {
    let corpus = graded_corpus();
    assert!(corpus.len() >= 25, "the corpus has {} mutants (at least 25 required)", corpus.len());
    let survivors: Vec<&Mutant> = corpus.iter().filter(|(_, v)| catching(v).is_empty()).map(|(m, _)| m).collect();
    eprintln!("kill rate: {}/{}", corpus.len() - survivors.len(), corpus.len());
    assert!(survivors.is_empty(), "mutants that pass every check: {survivors:?}");
}

/// A case the oracle fails too is outside the claim's hypotheses: the runner refuses to
/// grade on it ("outside its hypotheses") and never shrinks into one. No check errors for
/// any mutant, so every minimal case reported for the corpus is one the oracle passes.
#[test]
fn no_mutant_is_graded_outside_the_hypotheses() {
    let errored: Vec<String> = graded_corpus()
        .iter()
        .flat_map(|(m, verdicts)| verdicts.iter().filter(|(_, v)| matches!(v, Verdict::Errored { .. })).map(move |(name, v)| format!("{m:?} / {name}: {v:?}")))
        .collect();
    assert!(errored.is_empty(), "checks that errored for the corpus (a case outside the hypotheses, or no answer):\n{}", errored.join("\n"));
}

/// The README's table of which checks catch which mutant is this run's.
#[test]
fn the_readme_table_lists_the_checks_that_catch_each_mutant() {
    let readme = include_str!("../README.md");
    let table = catch_table();
    eprintln!("{table}");
    assert!(readme.contains(&table), "the README's mutant table is out of date; this run gives:\n\n{table}");
}

/// A regressor without its velocity terms is right at rest only. Its minimal case shows
/// that mistake, `Y a ≠ τ` at a moving state, on a case the oracle passes; not a case
/// where every state is at rest and the stacked regressor has rank < 6 (which the oracle's
/// regressor fails too, so shrinking must not go there).
#[test]
fn the_minimal_case_of_a_regressor_without_velocity_terms_shows_y_a_differs_from_tau() {
    use properties::submissions::ex2_mutants::Ex2Mutant;
    use properties::theorems::ex2::{regressor_is_valid_and_minimal, Ex2Case};
    let mutant = Mutant::Ex2(Ex2Mutant::RegressorWithoutVelocityTerms);
    let (_, verdicts) = graded_corpus().iter().find(|(m, _)| *m == mutant).expect("in the corpus");
    let (_, verdict) = verdicts.iter().find(|(name, _)| *name == "ex2_regressor_is_valid_and_minimal").expect("a check");
    let Verdict::Failed { message, counterexample: Some(reported), .. } = verdict else { panic!("{verdict:?}") };
    assert!(message.contains("must equal τ") && !message.contains("rank"), "{message}");
    // The same run, keeping the minimal case itself (the last one described).
    let minimal = std::cell::RefCell::new(None::<Ex2Case>);
    let again = property(&corpus_settings(), 32, properties::strategies::exam::ex2_case(), |c| regressor_is_valid_and_minimal(&mutant, c), |c| regressor_is_valid_and_minimal(&Oracle, c).is_ok(), |c| {
        *minimal.borrow_mut() = Some(c.clone());
        None
    });
    assert!(matches!(&again, Verdict::Failed { counterexample: Some(c), .. } if c == reported), "the same minimal case: {again:?}");
    let minimal = minimal.into_inner().expect("a failure was described");
    assert!(regressor_is_valid_and_minimal(&Oracle, &minimal).is_ok(), "the oracle passes the reported case");
    assert!(minimal.states.iter().any(|[_, dq, _]| dq.iter().any(|v| *v != 0.0)), "a moving state: {minimal:?}");
}

fn never_flagged(name: &str, sub: Shared) {
    oracle::init();
    // The 20 seeds on two worker threads (the machine has two cores).
    let failures: Vec<String> = std::thread::scope(|scope| {
        let workers: Vec<_> = (0..2u64)
            .map(|w| {
                let sub = sub.clone();
                scope.spawn(move || {
                    (1..=20u64)
                        .filter(|seed| seed % 2 == w)
                        .filter_map(|seed| {
                            let settings = Settings { seed: Seed::number(seed), ..Settings::default() };
                            first_failure(&sub, &settings).map(|(check, why)| format!("seed {seed}: {check}:\n{why}"))
                        })
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        workers.into_iter().flat_map(|w| w.join().expect("worker finished")).collect()
    });
    assert!(failures.is_empty(), "the correct implementation {name} is flagged:\n{}", failures.join("\n"));
}

/// False-failure rate 0: the two correct implementations pass every check over 20 seeds at
/// the default case counts.
#[test]
fn the_oracle_is_never_flagged_over_20_seeds() {
    never_flagged("Oracle", Arc::new(Oracle));
}

#[test]
fn the_independent_implementation_is_never_flagged_over_20_seeds() {
    never_flagged("Independent", Arc::new(properties::submissions::Independent));
}

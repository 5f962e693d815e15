//! Mutation testing of the harness: every mutant of the corpus is caught by at least one
//! check, and the correct implementations are never flagged, over 20 seeds.

use properties::grade::run::first_failure;
use properties::grade::{Settings, Shared};
use properties::submissions::corpus::Mutant;
use properties::submissions::Oracle;
use std::sync::Arc;

#[test]
fn every_mutant_is_caught_by_some_check() {
    oracle::init();
    let settings = Settings::default();
    let corpus = Mutant::all();
    assert!(corpus.len() >= 25, "the corpus has {} mutants (at least 25 required)", corpus.len());
    let mut survivors = Vec::new();
    for m in &corpus {
        let sub: Shared = Arc::new(*m);
        match first_failure(&sub, &settings) {
            Some((check, _)) => eprintln!("{m:?}: caught by {check}"),
            None => survivors.push(*m),
        }
    }
    eprintln!("kill rate: {}/{}", corpus.len() - survivors.len(), corpus.len());
    assert!(survivors.is_empty(), "mutants that pass every check: {survivors:?}");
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
                            let settings = Settings { seed: properties::config::Seed::number(seed), ..Settings::default() };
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

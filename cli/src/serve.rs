//! `midterm serve`: a bundled submission over the process protocol (JSON-RPC 2.0, one
//! object per line on stdin/stdout): the oracle by default, the typical student, the
//! independent implementation, or one mutant of the corpus (for benchmarks and for
//! testing a platform set-up with known answers).

use crate::grade::Bundled;
use clap::Args;
use properties::process::server::serve;
use properties::submissions::corpus::Mutant;

/// The options of `midterm serve`.
#[derive(Args)]
pub struct ServeArgs {
    /// The bundled submission to serve (default: the oracle).
    #[arg(long, conflicts_with = "mutant")]
    submission: Option<Bundled>,
    /// A mutant of the corpus, by name (`Redundancy::PinvByTranspose`, or `PinvByTranspose`
    /// where that is unique); `--mutant list` lists them.
    #[arg(long)]
    mutant: Option<String>,
}

/// The name of a mutant: `Contract::Variant` (`Redundancy(X)` → `Redundancy::X`).
fn name(mutant: &Mutant) -> String {
    let debug = format!("{mutant:?}");
    debug.split_once('(').map_or(debug.clone(), |(contract, inner)| format!("{contract}::{}", inner.trim_end_matches(')')))
}

/// Serves the chosen submission until stdin ends.
pub fn command(args: ServeArgs) -> Result<String, String> {
    let stdin = std::io::stdin();
    let (input, output) = (stdin.lock(), std::io::stdout().lock());
    let served = match (&args.mutant, args.submission.unwrap_or(Bundled::Oracle)) {
        (Some(wanted), _) => {
            let all = Mutant::all();
            if wanted == "list" {
                return Ok(all.iter().map(name).collect::<Vec<_>>().join("\n"));
            }
            let matching: Vec<&Mutant> = all.iter().filter(|m| name(m) == *wanted || name(m).ends_with(&format!("::{wanted}"))).collect();
            let mutant = match matching[..] {
                [one] => one,
                [] => return Err(format!("no mutant is named {wanted:?}; `midterm serve --mutant list` lists the {}", all.len())),
                _ => return Err(format!("{wanted:?} names {} mutants: {}", matching.len(), matching.iter().map(|m| name(m)).collect::<Vec<_>>().join(", "))),
            };
            serve(mutant, input, output)
        }
        (None, Bundled::Oracle) => serve(&properties::submissions::Oracle, input, output),
        (None, Bundled::Student) => serve(&properties::submissions::student::TypicalStudent, input, output),
        (None, Bundled::Independent) => serve(&properties::submissions::Independent, input, output),
    };
    served.map_err(|e| format!("serve: {e}"))?;
    Ok(String::new())
}

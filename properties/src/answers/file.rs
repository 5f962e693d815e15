//! The answer file (TOML): one formula string per deliverable; matrices are arrays of rows
//! of strings, the equilibria an array of tables. Unknown keys are refused, naming the key.
//!
//! ```toml
//! [ex2]
//! a = ["Ic1yy + Ic2xx + m1*(rc1x^2 + rc1z^2)", "…"]     # a1 … ap, in the parameters
//! M = [["a1 + a2*cos(q2)^2", "0"], ["0", "a3"]]
//! c = ["…", "…"]
//! g = ["…", "…"]
//! S = [["…", "…"], ["…", "…"]]
//! Y = [["…", …], ["…", …]]                               # 2 × p
//! tau_d = ["…", "…"]                                     # in t
//! balancing = ["rc2x = -l2", "rc1x = 0", "rc1z = 0"]     # equations, all of them hold
//! tip_acceleration = ["…", "…"]                          # (p̈_y, p̈_z) in q, Fy, Fz
//! [[ex2.equilibria]]
//! q = ["pi/2", "pi - acos(a5/a4)"]
//! when = "abs(a5) <= abs(a4)"                            # optional: when the family exists
//! [ex4]
//! tau_moving = ["-T1*sign(dq1)", "-T2*sign(dq2)"]        # i), in dq, T
//! tau_rest = ["g1/2", "g2/2"]                            # ii), in g, T
//! ```

use super::AnswerError;
use serde::Deserialize;

/// An answer file.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AnswerFile {
    /// Exercise 2.
    #[serde(default)]
    pub ex2: Ex2Answers,
    /// Exercise 4.
    #[serde(default)]
    pub ex4: Ex4Answers,
}

/// The deliverables of Exercise 2 (each optional: a missing one is "not answered").
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Ex2Answers {
    /// The dynamic coefficients `a1 … ap` in the physical parameters.
    pub a: Option<Vec<String>>,
    /// `M(q)`, 2×2.
    #[serde(rename = "M")]
    pub m: Option<Vec<Vec<String>>>,
    /// `c(q, q̇)`.
    pub c: Option<Vec<String>>,
    /// `g(q)`.
    pub g: Option<Vec<String>>,
    /// `S(q, q̇)`, 2×2.
    #[serde(rename = "S")]
    pub s: Option<Vec<Vec<String>>>,
    /// The regressor `Y(q, q̇, q̈)`, 2×p.
    #[serde(rename = "Y")]
    pub y: Option<Vec<Vec<String>>>,
    /// `τ_d(t)` along `q_d = (2t, π/4)`.
    pub tau_d: Option<Vec<String>>,
    /// The unforced equilibria, each with an optional existence condition.
    pub equilibria: Option<Vec<EquilibriumAnswer>>,
    /// The balancing conditions (equations in the parameters or the `a_k`).
    pub balancing: Option<Vec<String>>,
    /// `(p̈_y, p̈_z)` of item vi) for the balanced robot at rest.
    pub tip_acceleration: Option<Vec<String>>,
}

/// One equilibrium (or a family written with the parameters).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EquilibriumAnswer {
    /// `(q1, q2)` as formulas in the parameters or the `a_k`.
    pub q: Vec<String>,
    /// When it exists (a condition); always, if absent.
    pub when: Option<String>,
}

/// The deliverables of Exercise 4.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Ex4Answers {
    /// i) The torque that decreases `E` fastest, in `dq1 dq2 T1 T2`.
    pub tau_moving: Option<Vec<String>>,
    /// ii) At rest, the torque that makes `Ë` most negative, in `g1 g2 T1 T2`.
    pub tau_rest: Option<Vec<String>>,
}

impl AnswerFile {
    /// Parses an answer file; an error gives the line, column and key.
    pub fn parse(what: &str, text: &str) -> Result<AnswerFile, AnswerError> {
        toml::from_str(text).map_err(|e| {
            let position = e.span().map(|span| {
                let before = &text[..span.start.min(text.len())];
                format!("line {}, column {}: ", before.matches('\n').count() + 1, before.rsplit('\n').next().unwrap_or("").chars().count() + 1)
            });
            AnswerError::File { file: what.to_string(), why: format!("{}{}", position.unwrap_or_default(), e.message()) }
        })
    }

    /// Reads and parses an answer file.
    pub fn read(path: &std::path::Path) -> Result<AnswerFile, AnswerError> {
        let what = path.display().to_string();
        // Counted while reading: a device or a pipe cannot make it read for ever.
        let text = oracle::exam::fixture::read_file(path, 4 << 20).map_err(|why| AnswerError::File { file: what.clone(), why: format!("{why}: an answer file is at most 4 MiB") })?;
        AnswerFile::parse(&what, &text)
    }
}

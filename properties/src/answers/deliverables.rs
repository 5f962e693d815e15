//! Each deliverable judged by its own mathematics, against the oracle's numbers at random
//! admissible points ([`super::sample`]), after the dimensional analysis ([`super::units`]).

use super::expr::{parse, parse_condition, Condition, Expr, ParseError, Rel};
use super::feedback::{attribute, num, Probe};
use super::file::AnswerFile;
use super::sample::Sampler;
use super::symbols::{ix, parameter_values, parameters_from, table, Class, FIRST_COEFFICIENT, FIRST_PARAMETER, MAX_COEFFICIENTS, PARAMETERS};
use super::units::{units, Dim, Unit};
use crate::compare::Tol;
use num_dual::Dual64;
use oracle::dynamics::{self, Gravity};
use oracle::exam::ex2::closed_form::{self, Ex2Parameters};
use oracle::exam::ex2::{self as ex2};
use std::f64::consts::PI;

/// Random points per deliverable.
pub const SAMPLES: usize = 24;
/// States at the failing point's parameters used to attribute a difference to a term.
pub const PROBES: usize = 24;
/// Relative tolerance of a comparison with the oracle (see [`crate::compare`]).
pub const REL_TOL: f64 = 1e-7;

/// How a deliverable came out.
#[derive(Clone, Debug, PartialEq)]
pub enum Outcome {
    /// Right.
    Pass,
    /// Wrong: what and where.
    Fail {
        /// The feedback: the formula, the point, expected and obtained, the term at fault.
        message: String,
        /// The point of difference (state and parameters), if any.
        point: Option<String>,
    },
    /// Not in the answer file.
    Missing,
}

fn fail(message: impl Into<String>) -> Outcome {
    // "in dimensionless" reads as "dimensionless".
    let message = message.into().replace("is in dimensionless", "is dimensionless").replace("in dimensionless", "dimensionless");
    Outcome::Fail { message, point: None }
}

/// A compiled formula: its key in the file, its text and its tree.
#[derive(Clone, Debug)]
pub struct Formula {
    /// `ex2.M[0][1]`.
    pub key: String,
    /// The text as written.
    pub src: String,
    /// The tree.
    pub expr: Expr,
}

impl Formula {
    fn value(&self, env: &[f64]) -> Result<f64, String> {
        self.expr.value(env, &self.src).map_err(|u| format!("{} = `{}` is undefined at this point: {} (column {})", self.key, self.src, u.message, u.column))
    }
}

/// What every deliverable shares: the student's coefficients `a_k` (formulas in the
/// parameters) and their units.
pub struct Context {
    coefficients: Vec<Formula>,
    coefficient_units: Vec<Dim>,
    coefficient_error: Option<String>,
}

fn symbol_error(name: &str, column: usize, allowed: &[Class], p: usize, coefficient_error: &Option<String>, deliverable: &str) -> ParseError {
    let valid: Vec<&str> = table()
        .iter()
        .enumerate()
        .filter(|(i, s)| allowed.contains(&s.class) && (s.class != Class::Coefficient || *i < FIRST_COEFFICIENT + p))
        .map(|(_, s)| s.name)
        .collect();
    let why = match table().iter().position(|s| s.name == name) {
        Some(i) if table()[i].class == Class::Coefficient && allowed.contains(&Class::Coefficient) => match coefficient_error {
            Some(e) => format!("`{name}` is not available: {e}"),
            None => format!("`{name}` is not defined: ex2.a defines {}", if p == 0 { "no coefficients".to_string() } else { format!("a1 … a{p}") }),
        },
        Some(i) => format!("`{name}` ({}) cannot appear in {deliverable}", table()[i].meaning),
        None => format!("unknown symbol `{name}`"),
    };
    ParseError { column, message: format!("{why}; valid here: {}, pi", valid.join(" ")) }
}

impl Context {
    /// Compiles `ex2.a`.
    pub fn new(file: &AnswerFile) -> Context {
        let mut ctx = Context { coefficients: Vec::new(), coefficient_units: Vec::new(), coefficient_error: None };
        let Some(a) = &file.ex2.a else {
            ctx.coefficient_error = Some("ex2.a (the coefficients) is not in the file".into());
            return ctx;
        };
        if a.len() > MAX_COEFFICIENTS {
            ctx.coefficient_error = Some(format!("ex2.a has {} coefficients; at most {MAX_COEFFICIENTS}", a.len()));
            return ctx;
        }
        for (k, src) in a.iter().enumerate() {
            match ctx.compile(&format!("ex2.a[{k}]"), src, &[Class::Parameter], "a dynamic coefficient (a formula in the physical parameters)") {
                Ok(f) => match units(&f.expr, &f.src, &|i| table()[i].unit, false) {
                    Ok(d) => {
                        ctx.coefficient_units.push(d);
                        ctx.coefficients.push(f);
                    }
                    Err(e) => {
                        ctx.coefficient_error = Some(format!("ex2.a[{k}] = `{src}`: column {}: {}", e.column, e.message));
                        break;
                    }
                },
                Err(e) => {
                    ctx.coefficient_error = Some(e);
                    break;
                }
            }
        }
        if ctx.coefficient_error.is_some() {
            ctx.coefficients.clear();
            ctx.coefficient_units.clear();
        }
        ctx
    }

    /// The number `p` of coefficients.
    pub fn p(&self) -> usize {
        self.coefficients.len()
    }

    /// Parses one formula with the symbols of `allowed`.
    pub fn compile(&self, key: &str, src: &str, allowed: &[Class], deliverable: &str) -> Result<Formula, String> {
        let p = self.p();
        let resolve = |name: &str, column: usize| -> Result<usize, ParseError> {
            match table().iter().position(|s| s.name == name) {
                Some(i) if allowed.contains(&table()[i].class) && (table()[i].class != Class::Coefficient || i < FIRST_COEFFICIENT + p) => Ok(i),
                _ => Err(symbol_error(name, column, allowed, p, &self.coefficient_error, deliverable)),
            }
        };
        let expr = parse(src, &resolve).map_err(|e| format!("{key} = `{}`: column {}: {}", clip(src), e.column, e.message))?;
        Ok(Formula { key: key.to_string(), src: src.to_string(), expr })
    }

    fn compile_condition(&self, key: &str, src: &str, allowed: &[Class], deliverable: &str) -> Result<(String, Condition), String> {
        let p = self.p();
        let resolve = |name: &str, column: usize| -> Result<usize, ParseError> {
            match table().iter().position(|s| s.name == name) {
                Some(i) if allowed.contains(&table()[i].class) && (table()[i].class != Class::Coefficient || i < FIRST_COEFFICIENT + p) => Ok(i),
                _ => Err(symbol_error(name, column, allowed, p, &self.coefficient_error, deliverable)),
            }
        };
        let c = parse_condition(src, &resolve).map_err(|e| format!("{key} = `{}`: column {}: {}", clip(src), e.column, e.message))?;
        for all in &c.any {
            for (l, _, r) in all {
                let (a, b) = (self.dim(l, src, false).map_err(|e| format!("{key} = `{src}`: {e}"))?, self.dim(r, src, false).map_err(|e| format!("{key} = `{src}`: {e}"))?);
                if a.join(b).is_none() {
                    return Err(format!("{key} = `{src}`: dimensionally inconsistent: compares `{}`, in {a}, with `{}`, in {b}", l.text(src), r.text(src)));
                }
            }
        }
        Ok((src.to_string(), c))
    }

    fn dim(&self, e: &Expr, src: &str, rates: bool) -> Result<Dim, String> {
        let cu = &self.coefficient_units;
        let unit_of = |i: usize| -> Unit {
            if i >= FIRST_COEFFICIENT {
                match cu.get(i - FIRST_COEFFICIENT) {
                    Some(Dim::Of(u)) => *u,
                    _ => Unit::ONE,
                }
            } else {
                table()[i].unit
            }
        };
        units(e, src, &unit_of, rates).map_err(|e| format!("column {}: {}", e.column, e.message))
    }

    /// Checks that `f` is in `want` (the literal 0 fits anything); the message names both.
    fn check_units(&self, f: &Formula, want: Unit, what: &str) -> Result<(), String> {
        // Numbers carry the rates of the motion only in τ_d(t) (see `units`).
        let rates = f.key.starts_with("ex2.tau_d");
        let d = self.dim(&f.expr, &f.src, rates).map_err(|e| format!("{} = `{}`: {e}", f.key, clip(&f.src)))?;
        if d.fits(want) {
            Ok(())
        } else {
            Err(format!("{} = `{}` is in {d}, but {what} is in {want}: wrong units for the deliverable", f.key, clip(&f.src)))
        }
    }

    /// Every symbol's value: the parameters `p`, the coefficients from the student's own
    /// formulas, NaN for the state (the caller fills it).
    pub fn env(&self, p: &Ex2Parameters) -> Result<Vec<f64>, String> {
        let mut env = vec![f64::NAN; table().len()];
        env[FIRST_PARAMETER..FIRST_PARAMETER + PARAMETERS].copy_from_slice(&parameter_values(p));
        for (k, f) in self.coefficients.iter().enumerate() {
            env[FIRST_COEFFICIENT + k] = f.value(&env)?;
        }
        Ok(env)
    }
}

fn clip(s: &str) -> String {
    if s.chars().count() > 120 {
        format!("{}…", s.chars().take(120).collect::<String>())
    } else {
        s.to_string()
    }
}

/// `name = value` for the given symbols.
fn describe(env: &[f64], names: &[&str]) -> String {
    names.iter().map(|n| format!("{n} = {}", num4(env[ix(n)]))).collect::<Vec<_>>().join(", ")
}

fn num4(x: f64) -> String {
    let s = format!("{x:.4}");
    if s == "-0.0000" { "0.0000".into() } else { s }
}

fn parameters_text(env: &[f64], p: usize) -> String {
    let mut names: Vec<&str> = table()[FIRST_PARAMETER..FIRST_PARAMETER + PARAMETERS].iter().map(|s| s.name).collect();
    let coeff: Vec<&str> = table()[FIRST_COEFFICIENT..FIRST_COEFFICIENT + p].iter().map(|s| s.name).collect();
    names.extend(coeff);
    format!("parameters: {}", describe(env, &names))
}

fn robot(p: &Ex2Parameters) -> Result<oracle::dynamics::Robot, String> {
    ex2::robot(p).map_err(|e| format!("the oracle refuses the parameters: {e}"))
}

fn shape_vec(key: &str, v: &[String], n: usize) -> Result<(), String> {
    if v.len() != n {
        return Err(format!("{key} has {} entries; it needs {n}", v.len()));
    }
    Ok(())
}

fn shape_mat(key: &str, m: &[Vec<String>], rows: usize, cols: Option<usize>) -> Result<(), String> {
    if m.len() != rows {
        return Err(format!("{key} has {} rows; it needs {rows} (an array of rows of strings)", m.len()));
    }
    for (i, r) in m.iter().enumerate() {
        if let Some(c) = cols {
            if r.len() != c {
                return Err(format!("{key}[{i}] has {} entries; it needs {c}", r.len()));
            }
        }
    }
    Ok(())
}

/// A drawn case: the parameters, every symbol's value and the oracle's value of each entry.
pub struct Case {
    /// The parameters of the case.
    pub parameters: Ex2Parameters,
    /// Every symbol's value.
    pub env: Vec<f64>,
    /// The oracle's value of each entry (row-major).
    pub expected: Vec<f64>,
}

type Draw<'a> = dyn FnMut(&mut Sampler, Option<&Ex2Parameters>) -> Result<Case, String> + 'a;

/// Compares entries with the oracle at [`SAMPLES`] random points; on a difference, the
/// point, both values and the term that accounts for it.
fn judge_entries(sampler: &mut Sampler, ctx: &Context, what: &str, formulas: &[Formula], state: &[&str], draw: &mut Draw<'_>) -> Outcome {
    for _ in 0..SAMPLES {
        let case = match draw(sampler, None) {
            Ok(c) => c,
            Err(e) => return fail(e),
        };
        let scale = case.expected.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let tol = Tol::scaled(REL_TOL, scale);
        for (k, f) in formulas.iter().enumerate() {
            let got = match f.value(&case.env) {
                Ok(v) => v,
                Err(e) => return Outcome::Fail { message: format!("{e}, where {}", describe(&case.env, state)), point: Some(parameters_text(&case.env, ctx.p())) },
            };
            let expected = case.expected[k];
            if tol.matches(got, expected) {
                continue;
            }
            let mut probes = Vec::new();
            for _ in 0..PROBES {
                if let Ok(c) = draw(sampler, Some(&case.parameters)) {
                    probes.push(Probe { env: c.env, expected: c.expected[k] });
                }
            }
            let why = attribute(&f.expr, &f.src, &probes, state).map(|w| format!("; {w}")).unwrap_or_default();
            let at = if state.is_empty() { String::new() } else { format!(" at {}", describe(&case.env, state)) };
            return Outcome::Fail {
                message: format!("{what}: {} = `{}` is wrong{at}: expected {}, got {} (difference {:.3e}){why}", f.key, clip(&f.src), num4(expected), num4(got), got - expected),
                point: Some(parameters_text(&case.env, ctx.p())),
            };
        }
    }
    Outcome::Pass
}

fn with_state(ctx: &Context, p: &Ex2Parameters, state: &[(&str, f64)]) -> Result<Vec<f64>, String> {
    let mut env = ctx.env(p)?;
    for (n, v) in state {
        env[ix(n)] = *v;
    }
    Ok(env)
}

fn params_or_draw(s: &mut Sampler, fixed: Option<&Ex2Parameters>) -> Ex2Parameters {
    fixed.copied().unwrap_or_else(|| s.parameters())
}

const Q: &[&str] = &["q1", "q2"];
const QD: &[&str] = &["q1", "q2", "dq1", "dq2"];

fn compile_all(ctx: &Context, key: &str, rows: &[Vec<String>], allowed: &[Class], deliverable: &str, unit: Option<(Unit, &str)>) -> Result<Vec<Formula>, String> {
    let mut out = Vec::new();
    for (i, r) in rows.iter().enumerate() {
        for (j, src) in r.iter().enumerate() {
            let k = if rows.len() == 1 { format!("{key}[{j}]") } else { format!("{key}[{i}][{j}]") };
            let f = ctx.compile(&k, src, allowed, deliverable)?;
            if let Some((u, what)) = unit {
                ctx.check_units(&f, u, what)?;
            }
            out.push(f);
        }
    }
    Ok(out)
}

fn vec_rows(v: &[String]) -> Vec<Vec<String>> {
    vec![v.to_vec()]
}

const STATE_Q: &[Class] = &[Class::Angle, Class::Parameter, Class::Coefficient];
const STATE_QD: &[Class] = &[Class::Angle, Class::Velocity, Class::Parameter, Class::Coefficient];

/// `M(q)`: equal to the oracle's CRBA inertia matrix at random parameters and `q`
/// (unique, so compared entry by entry).
pub fn inertia_matrix(file: &AnswerFile, ctx: &Context, s: &mut Sampler) -> Outcome {
    let Some(m) = &file.ex2.m else { return Outcome::Missing };
    let mut run = || -> Result<Outcome, String> {
        shape_mat("ex2.M", m, 2, Some(2))?;
        let f = compile_all(ctx, "ex2.M", m, STATE_Q, "M(q)", Some((Unit::INERTIA, "an entry of M (τ = M q̈: N·m per rad/s²)")))?;
        let mut draw = |s: &mut Sampler, fixed: Option<&Ex2Parameters>| -> Result<Case, String> {
            let p = params_or_draw(s, fixed);
            let q = [s.angle(), s.angle()];
            let mm = dynamics::inertia_matrix(&robot(&p)?, &q).map_err(|e| e.to_string())?;
            Ok(Case { parameters: p, env: with_state(ctx, &p, &[("q1", q[0]), ("q2", q[1])])?, expected: vec![mm[(0, 0)], mm[(0, 1)], mm[(1, 0)], mm[(1, 1)]] })
        };
        Ok(judge_entries(s, ctx, "M(q)", &f, Q, &mut draw))
    };
    run().unwrap_or_else(fail)
}

/// `c(q, q̇)`: equal to the oracle's velocity terms.
pub fn velocity_terms(file: &AnswerFile, ctx: &Context, s: &mut Sampler) -> Outcome {
    let Some(c) = &file.ex2.c else { return Outcome::Missing };
    let mut run = || -> Result<Outcome, String> {
        shape_vec("ex2.c", c, 2)?;
        let f = compile_all(ctx, "ex2.c", &vec_rows(c), STATE_QD, "c(q, q̇)", Some((Unit::TORQUE, "a component of c (a torque)")))?;
        let mut draw = |s: &mut Sampler, fixed: Option<&Ex2Parameters>| -> Result<Case, String> {
            let p = params_or_draw(s, fixed);
            let (q, dq) = ([s.angle(), s.angle()], [s.rate(), s.rate()]);
            let c = dynamics::velocity_terms(&robot(&p)?, &q, &dq).map_err(|e| e.to_string())?;
            Ok(Case { parameters: p, env: with_state(ctx, &p, &[("q1", q[0]), ("q2", q[1]), ("dq1", dq[0]), ("dq2", dq[1])])?, expected: c })
        };
        Ok(judge_entries(s, ctx, "c(q, q̇)", &f, QD, &mut draw))
    };
    run().unwrap_or_else(fail)
}

/// `g(q)`: equal to the oracle's gravity terms.
pub fn gravity_terms(file: &AnswerFile, ctx: &Context, s: &mut Sampler) -> Outcome {
    let Some(g) = &file.ex2.g else { return Outcome::Missing };
    let mut run = || -> Result<Outcome, String> {
        shape_vec("ex2.g", g, 2)?;
        let f = compile_all(ctx, "ex2.g", &vec_rows(g), STATE_Q, "g(q)", Some((Unit::TORQUE, "a component of g (a torque)")))?;
        let mut draw = |s: &mut Sampler, fixed: Option<&Ex2Parameters>| -> Result<Case, String> {
            let p = params_or_draw(s, fixed);
            let q = [s.angle(), s.angle()];
            let g = dynamics::gravity_terms(&robot(&p)?, &q).map_err(|e| e.to_string())?;
            Ok(Case { parameters: p, env: with_state(ctx, &p, &[("q1", q[0]), ("q2", q[1])])?, expected: g })
        };
        Ok(judge_entries(s, ctx, "g(q)", &f, Q, &mut draw))
    };
    run().unwrap_or_else(fail)
}

/// `S(q, q̇)`: `S q̇ = c` (the oracle's `c`) and `Ṁ − 2S` skew-symmetric with `Ṁ`
/// differentiated (dual numbers) from the student's own `M`; for `n = 2` these make `S`
/// unique, so it is also compared with the oracle's Christoffel `S`.
pub fn factorization(file: &AnswerFile, ctx: &Context, s: &mut Sampler) -> Outcome {
    let Some(sm) = &file.ex2.s else { return Outcome::Missing };
    let mut run = || -> Result<Outcome, String> {
        shape_mat("ex2.S", sm, 2, Some(2))?;
        let f = compile_all(ctx, "ex2.S", sm, STATE_QD, "S(q, q̇)", Some((Unit::MOMENTUM, "an entry of S (c = S q̇: N·m per rad/s)")))?;
        // The student's own M, if it compiles; else the oracle's Ṁ, said so.
        let own_m = file.ex2.m.as_ref().and_then(|m| compile_all(ctx, "ex2.M", m, STATE_Q, "M(q)", None).ok()).filter(|v| v.len() == 4);
        for _ in 0..SAMPLES {
            let p = s.parameters();
            let robot = robot(&p)?;
            let (q, dq) = ([s.angle(), s.angle()], [s.rate(), s.rate()]);
            let env = with_state(ctx, &p, &[("q1", q[0]), ("q2", q[1]), ("dq1", dq[0]), ("dq2", dq[1])])?;
            let at = describe(&env, QD);
            let point = Some(parameters_text(&env, ctx.p()));
            let mut sv = [0.0; 4];
            for (k, fk) in f.iter().enumerate() {
                sv[k] = fk.value(&env).map_err(|e| format!("{e}, where {at}"))?;
            }
            let c = dynamics::velocity_terms(&robot, &q, &dq).map_err(|e| e.to_string())?;
            let tol = Tol::scaled(REL_TOL, c.iter().chain(sv.iter()).fold(0.0f64, |m, x| m.max(x.abs())));
            for i in 0..2 {
                let sq = sv[2 * i] * dq[0] + sv[2 * i + 1] * dq[1];
                if !tol.matches(sq, c[i]) {
                    return Ok(Outcome::Fail { message: format!("S q̇ ≠ c: row {i} of S times q̇ is {} but c{} = {} at {at}", num4(sq), i + 1, num4(c[i])), point });
                }
            }
            let (mdot, source) = match &own_m {
                Some(m) => {
                    let denv: Vec<Dual64> = env
                        .iter()
                        .enumerate()
                        .map(|(i, x)| Dual64::new(*x, if i == ix("q1") { dq[0] } else if i == ix("q2") { dq[1] } else { 0.0 }))
                        .collect();
                    let mut md = [0.0; 4];
                    for (k, mk) in m.iter().enumerate() {
                        md[k] = mk.expr.eval(&denv, &mk.src).map_err(|u| format!("{} is undefined at {at}: {}", mk.key, u.message))?.eps;
                    }
                    (md, "Ṁ from your M")
                }
                None => {
                    let md = dynamics::inertia_matrix_rate(&robot, &q, &dq).map_err(|e| e.to_string())?;
                    ([md[(0, 0)], md[(0, 1)], md[(1, 0)], md[(1, 1)]], "Ṁ of the oracle (ex2.M is missing or wrong-shaped)")
                }
            };
            let n = [mdot[0] - 2.0 * sv[0], mdot[1] - 2.0 * sv[1], mdot[2] - 2.0 * sv[2], mdot[3] - 2.0 * sv[3]];
            let tol = Tol::scaled(REL_TOL, mdot.iter().chain(sv.iter()).fold(0.0f64, |m, x| m.max(x.abs())));
            for (a, b, name) in [(n[0], 0.0, "N11"), (n[3], 0.0, "N22"), (n[1], -n[2], "N12 + N21")] {
                if !tol.matches(a, b) {
                    let so = dynamics::coriolis_matrix(&robot, &q, &dq).map_err(|e| e.to_string())?;
                    let same = (0..4).all(|k| tol.matches(sv[k], so[(k / 2, k % 2)]));
                    let note = if same && own_m.is_some() { "; your S is the oracle's: it is your M that is wrong (see ex2_answer_M), and S must be consistent with it" } else { "" };
                    return Ok(Outcome::Fail {
                        message: format!(
                            "Ṁ − 2S is not skew-symmetric ({source}): {name} = {} ≠ 0 at {at}; N = [[{}, {}], [{}, {}]]{note}",
                            num4(if name == "N12 + N21" { n[1] + n[2] } else { a }),
                            num4(n[0]),
                            num4(n[1]),
                            num4(n[2]),
                            num4(n[3])
                        ),
                        point,
                    });
                }
            }
        }
        // Unique for n = 2: the same as the oracle's.
        let mut draw = |s: &mut Sampler, fixed: Option<&Ex2Parameters>| -> Result<Case, String> {
            let p = params_or_draw(s, fixed);
            let (q, dq) = ([s.angle(), s.angle()], [s.rate(), s.rate()]);
            let sm = dynamics::coriolis_matrix(&robot(&p)?, &q, &dq).map_err(|e| e.to_string())?;
            Ok(Case { parameters: p, env: with_state(ctx, &p, &[("q1", q[0]), ("q2", q[1]), ("dq1", dq[0]), ("dq2", dq[1])])?, expected: vec![sm[(0, 0)], sm[(0, 1)], sm[(1, 0)], sm[(1, 1)]] })
        };
        Ok(judge_entries(s, ctx, "S(q, q̇) (unique for n = 2)", &f, QD, &mut draw))
    };
    run().unwrap_or_else(fail)
}

/// The number of base parameters of the exam's robot with `g₀` known, computed
/// numerically by the oracle (`ex2::solve` on the exam's fixture): 6.
pub fn base_parameter_count() -> Result<usize, String> {
    static COUNT: std::sync::OnceLock<Result<usize, String>> = std::sync::OnceLock::new();
    COUNT
        .get_or_init(|| {
            let f = ex2::Ex2Fixture::exam().map_err(|e| e.to_string())?;
            ex2::solve(&f).map(|s| s.base_parameter_count).map_err(|e| e.to_string())
        })
        .clone()
}

/// `a` and `Y`: any minimal parametrization passes: each `Y_ik a_k` is a torque,
/// `Y(q, q̇, q̈) a = τ` (Newton–Euler) at random parameters and states, `p` is the oracle's
/// number of base parameters, and the columns of `Y` are independent over random states.
pub fn regressor(file: &AnswerFile, ctx: &Context, s: &mut Sampler) -> Outcome {
    let y = match (&file.ex2.a, &file.ex2.y) {
        (_, None) => return Outcome::Missing,
        (None, Some(_)) => return fail("ex2.Y needs its coefficients: ex2.a is not in the file"),
        (Some(_), Some(y)) => y,
    };
    let mut run = || -> Result<Outcome, String> {
        if let Some(e) = &ctx.coefficient_error {
            return Err(e.clone());
        }
        let p = ctx.p();
        shape_mat("ex2.Y", y, 2, Some(p)).map_err(|e| format!("{e} (one column per coefficient of ex2.a, p = {p})"))?;
        let classes = [Class::Angle, Class::Velocity, Class::Acceleration, Class::Parameter];
        let f = compile_all(ctx, "ex2.Y", y, &classes, "Y(q, q̇, q̈)", None)?;
        for (idx, fk) in f.iter().enumerate() {
            let k = idx % p;
            let d = ctx.dim(&fk.expr, &fk.src, false).map_err(|e| format!("{} = `{}`: {e}", fk.key, clip(&fk.src)))?;
            if let (Dim::Of(u), Dim::Of(ua)) = (d, ctx.coefficient_units[k]) {
                let prod = Unit([0, 1, 2].map(|k| u.0[k].saturating_add(ua.0[k])));
                if prod != Unit::TORQUE {
                    return Err(format!(
                        "{} = `{}` is in {u} and a{} = `{}` in {ua}: their product is in {prod}, but each Y_ik a_k is a torque (N·m): wrong units",
                        fk.key,
                        clip(&fk.src),
                        k + 1,
                        clip(&ctx.coefficients[k].src),
                        
                    ));
                }
            }
        }
        let state = ["q1", "q2", "dq1", "dq2", "ddq1", "ddq2"];
        for _ in 0..SAMPLES {
            let pr = s.parameters();
            let x: Vec<f64> = (0..6).map(|i| if i < 2 { s.angle() } else { s.rate() }).collect();
            let env = with_state(ctx, &pr, &state.iter().zip(&x).map(|(n, v)| (*n, *v)).collect::<Vec<_>>())?;
            let tau = dynamics::inverse_dynamics(&robot(&pr)?, &x[0..2], &x[2..4], &x[4..6], Gravity::On, None).map_err(|e| e.to_string())?;
            let at = describe(&env, &state);
            let tol = Tol::scaled(REL_TOL, tau.iter().fold(0.0f64, |m, v| m.max(v.abs())));
            for i in 0..2 {
                let mut ya = 0.0;
                for k in 0..p {
                    ya += f[i * p + k].value(&env).map_err(|e| format!("{e}, where {at}"))? * env[FIRST_COEFFICIENT + k];
                }
                if !tol.matches(ya, tau[i]) {
                    // Which entry of the row: the fits of the feedback over Y_ik a_k at these parameters.
                    let mut d = Vec::new();
                    let mut cols: Vec<Vec<f64>> = vec![Vec::new(); p];
                    let mut envs = Vec::new();
                    for _ in 0..PROBES {
                        let x: Vec<f64> = (0..6).map(|i| if i < 2 { s.angle() } else { s.rate() }).collect();
                        let e = with_state(ctx, &pr, &state.iter().zip(&x).map(|(n, v)| (*n, *v)).collect::<Vec<_>>())?;
                        let t = dynamics::inverse_dynamics(&robot(&pr)?, &x[0..2], &x[2..4], &x[4..6], Gravity::On, None).map_err(|e| e.to_string())?;
                        let v: Vec<f64> = (0..p).map(|k| f[i * p + k].value(&e).map(|y| y * e[FIRST_COEFFICIENT + k])).collect::<Result<_, _>>()?;
                        d.push(v.iter().sum::<f64>() - t[i]);
                        for k in 0..p {
                            cols[k].push(v[k]);
                        }
                        envs.push(e);
                    }
                    let named: Vec<(String, Vec<f64>)> = cols.into_iter().enumerate().map(|(k, c)| (format!("the entry {} = `{}` (times a{})", f[i * p + k].key, clip(&f[i * p + k].src), k + 1), c)).collect();
                    let why = super::feedback::attribute_terms(&d, &named, &envs, &state).map(|w| format!("; {w}")).unwrap_or_default();
                    return Ok(Outcome::Fail {
                        message: format!("Y a ≠ τ: row {} gives (Y a)_{} = {} but Newton–Euler gives τ{} = {} at {at} (difference {:.3e})", i + 1, i + 1, num4(ya), i + 1, num4(tau[i]), ya - tau[i]) + &why,
                        point: Some(parameters_text(&env, p)),
                    });
                }
            }
        }
        let count = base_parameter_count()?;
        if p != count {
            return Ok(fail(format!("Y a = τ holds, but p = {p} is not minimal: the model has {count} base parameters (with g0 known)")));
        }
        // Independent columns: Gram–Schmidt over stacked rows at random states.
        let pr = s.parameters();
        let mut cols: Vec<Vec<f64>> = vec![Vec::new(); p];
        for _ in 0..40 {
            let x: Vec<f64> = (0..6).map(|i| if i < 2 { s.angle() } else { s.rate() }).collect();
            let env = with_state(ctx, &pr, &state.iter().zip(&x).map(|(n, v)| (*n, *v)).collect::<Vec<_>>())?;
            for i in 0..2 {
                for k in 0..p {
                    cols[k].push(f[i * p + k].value(&env)?);
                }
            }
        }
        let mut basis: Vec<Vec<f64>> = Vec::new();
        for (k, c) in cols.iter().enumerate() {
            let norm0 = c.iter().map(|x| x * x).sum::<f64>().sqrt();
            if norm0 == 0.0 {
                return Ok(fail(format!("column {} of Y is zero: a{} plays no part in the model", k + 1, k + 1)));
            }
            let mut v: Vec<f64> = c.iter().map(|x| x / norm0).collect();
            for b in &basis {
                let d: f64 = v.iter().zip(b).map(|(x, y)| x * y).sum();
                for (x, y) in v.iter_mut().zip(b) {
                    *x -= d * y;
                }
            }
            let n = v.iter().map(|x| x * x).sum::<f64>().sqrt();
            if n < 1e-8 {
                return Ok(fail(format!("the columns of Y are dependent: column {} is a combination of the columns before it, so the a_k are not independent (not minimal)", k + 1)));
            }
            basis.push(v.iter().map(|x| x / n).collect());
        }
        Ok(Outcome::Pass)
    };
    run().unwrap_or_else(fail)
}

/// `τ_d(t)` along `q_d = (2t, π/4)`: Newton–Euler at `t ∈ [0, π]`.
pub fn desired_torque(file: &AnswerFile, ctx: &Context, s: &mut Sampler) -> Outcome {
    let Some(t) = &file.ex2.tau_d else { return Outcome::Missing };
    let mut run = || -> Result<Outcome, String> {
        shape_vec("ex2.tau_d", t, 2)?;
        let classes = [Class::Time, Class::Parameter, Class::Coefficient];
        let f = compile_all(ctx, "ex2.tau_d", &vec_rows(t), &classes, "τ_d(t)", Some((Unit::TORQUE, "a component of τ_d (a torque)")))?;
        let mut draw = |s: &mut Sampler, fixed: Option<&Ex2Parameters>| -> Result<Case, String> {
            let p = params_or_draw(s, fixed);
            let t = s.uniform(0.0, PI);
            let tau = dynamics::inverse_dynamics(&robot(&p)?, &[2.0 * t, PI / 4.0], &[2.0, 0.0], &[0.0, 0.0], Gravity::On, None).map_err(|e| e.to_string())?;
            Ok(Case { parameters: p, env: with_state(ctx, &p, &[("t", t)])?, expected: tau })
        };
        Ok(judge_entries(s, ctx, "τ_d(t)", &f, &["t"], &mut draw))
    };
    run().unwrap_or_else(fail)
}

fn wrap(x: f64) -> f64 {
    closed_form::wrap(x)
}

fn same_point(a: [f64; 2], b: [f64; 2]) -> bool {
    (0..2).all(|k| wrap(a[k] - b[k]).abs() < 1e-6)
}

/// The equilibria: closed forms in the parameters (or the `a_k`), each with its existence
/// condition, evaluated at random admissible parameters and compared **as sets modulo
/// 2π** with the oracle's `g(q) = 0`; the parameters are drawn on both sides of
/// `|a₅| ≤ |a₄|` (the oracle's coefficients), so a wrong condition shows.
pub fn equilibria(file: &AnswerFile, ctx: &Context, s: &mut Sampler) -> Outcome {
    let Some(list) = &file.ex2.equilibria else { return Outcome::Missing };
    let mut run = || -> Result<Outcome, String> {
        let classes = [Class::Parameter, Class::Coefficient];
        let mut entries = Vec::new();
        for (k, e) in list.iter().enumerate() {
            shape_vec(&format!("ex2.equilibria[{k}].q"), &e.q, 2)?;
            let q = compile_all(ctx, &format!("ex2.equilibria[{k}].q"), &vec_rows(&e.q), &classes, "an equilibrium (a formula in the parameters)", Some((Unit::ONE, "an angle")))?;
            let when = match &e.when {
                Some(w) => Some(ctx.compile_condition(&format!("ex2.equilibria[{k}].when"), w, &classes, "an existence condition")?),
                None => None,
            };
            entries.push((q, when));
        }
        let (mut inside, mut outside) = (0, 0);
        for attempt in 0..400 {
            if attempt >= SAMPLES && inside >= 4 && outside >= 4 {
                break;
            }
            let p = s.parameters();
            let a = closed_form::coefficients(&p);
            // On the boundary |a5| = |a4| (the strategy's grid reaches it) the families
            // merge and round-off decides whether acos(±1 ± ε) exists: not a test point.
            if (a[4].abs() - a[3].abs()).abs() <= 1e-9 * a[3].abs().max(a[4].abs()) {
                continue;
            }
            let exists = a[4].abs() <= a[3].abs();
            if attempt >= SAMPLES && ((exists && inside >= 4) || (!exists && outside >= 4)) {
                continue;
            }
            if exists { inside += 1 } else { outside += 1 }
            let env = ctx.env(&p)?;
            let robot = robot(&p)?;
            let oracle: Vec<[f64; 2]> = closed_form::equilibria(&a).into_iter().map(|(q, _)| q).collect();
            // Each is a root of Newton–Euler's g (the oracle's closed forms are tested
            // complete against its root search): else this is no test point.
            let scale = ex2::gravity_scale(&robot);
            let roots = oracle.iter().all(|q| dynamics::gravity_terms(&robot, q).is_ok_and(|g| g.iter().all(|x| x.abs() <= 1e-9 * scale)));
            if !roots {
                continue;
            }
            let side = format!("parameters where |a5| ≤ |a4| is {} (oracle's a4 = {}, a5 = {})", if exists { "true" } else { "false" }, num4(a[3]), num4(a[4]));
            let point = Some(parameters_text(&env, ctx.p()));
            let mut mine: Vec<([f64; 2], usize)> = Vec::new();
            let mut off: Vec<([f64; 2], usize)> = Vec::new();
            for (k, (q, when)) in entries.iter().enumerate() {
                let holds = match when {
                    Some((src, c)) => c.holds(&env, src, 1e-12).map_err(|u| format!("ex2.equilibria[{k}].when = `{src}` is undefined at {side}: {}", u.message))?,
                    None => true,
                };
                let v: Result<Vec<f64>, String> = q.iter().map(|f| f.value(&env)).collect();
                match (holds, v) {
                    (true, Ok(v)) => mine.push(([wrap(v[0]), wrap(v[1])], k)),
                    (true, Err(e)) => {
                        return Ok(Outcome::Fail {
                            message: format!("{e}, at {side}{}", if when.is_none() { ": give the condition under which it exists (when = \"…\")" } else { " although its condition holds" }),
                            point,
                        })
                    }
                    (false, Ok(v)) => off.push(([wrap(v[0]), wrap(v[1])], k)),
                    (false, Err(_)) => {}
                }
            }
            for (q, k) in &mine {
                if !oracle.iter().any(|o| same_point(*o, *q)) {
                    let g = dynamics::gravity_terms(&robot, q).map_err(|e| e.to_string())?;
                    return Ok(Outcome::Fail {
                        message: format!("ex2.equilibria[{k}] gives (q1, q2) = ({}, {}), which is not an equilibrium: g = ({}, {}) there, at {side}", num4(q[0]), num4(q[1]), num4(g[0]), num4(g[1])),
                        point,
                    });
                }
            }
            for o in &oracle {
                if !mine.iter().any(|(q, _)| same_point(*o, *q)) {
                    let hint = match off.iter().find(|(q, _)| same_point(*o, *q)) {
                        Some((_, k)) => format!(": ex2.equilibria[{k}] gives it, but its condition `{}` is false here", entries[*k].1.as_ref().map(|c| c.0.as_str()).unwrap_or("")),
                        None => String::new(),
                    };
                    return Ok(Outcome::Fail {
                        message: format!("the equilibrium (q1, q2) = ({}, {}) (g = 0 there) is missing from your list at {side}{hint}", num4(o[0]), num4(o[1])),
                        point,
                    });
                }
            }
        }
        Ok(Outcome::Pass)
    };
    run().unwrap_or_else(fail)
}

/// Parameters that satisfy the balancing equations, from `start`, by Gauss–Newton with
/// minimum-norm steps over the 18 physical parameters.
fn solve_balancing(ctx: &Context, eqs: &[(Formula, Formula)], start: &Ex2Parameters) -> Result<Ex2Parameters, String> {
    // First with g0 and the masses held (a product such as a4 = −m2(l2 + rc2x) = 0 is
    // then solved by the geometry); only if that fails, with every parameter free (so
    // that `m2 = 0` is found, and rejected as a way out).
    solve_over(ctx, eqs, start, &[2, 3, 4]).or_else(|_| solve_over(ctx, eqs, start, &[]))
}

fn solve_over(ctx: &Context, eqs: &[(Formula, Formula)], start: &Ex2Parameters, held: &[usize]) -> Result<Ex2Parameters, String> {
    let mut x = parameter_values(start).to_vec();
    let residual = |x: &[f64]| -> Result<Vec<f64>, String> {
        let env = ctx.env(&parameters_from(x))?;
        eqs.iter().map(|(l, r)| Ok(l.value(&env)? - r.value(&env)?)).collect()
    };
    for _ in 0..60 {
        let r = residual(&x)?;
        let norm = r.iter().map(|v| v * v).sum::<f64>().sqrt();
        if norm < 1e-13 {
            return Ok(parameters_from(&x));
        }
        // Jacobian by central differences (scaled steps).
        let m = eqs.len();
        let mut jac = vec![vec![0.0; PARAMETERS]; m];
        for j in (0..PARAMETERS).filter(|j| !held.contains(j)) {
            let h = 1e-6 * x[j].abs().max(1e-3);
            let (mut xp, mut xm) = (x.clone(), x.clone());
            xp[j] += h;
            xm[j] -= h;
            let (rp, rm) = (residual(&xp)?, residual(&xm)?);
            for i in 0..m {
                jac[i][j] = (rp[i] - rm[i]) / (2.0 * h);
            }
        }
        // Minimum-norm step: Δ = −Jᵀ (J Jᵀ + μI)⁻¹ r.
        let mut a = vec![vec![0.0; m + 1]; m];
        for i in 0..m {
            for k in 0..m {
                a[i][k] = (0..PARAMETERS).map(|j| jac[i][j] * jac[k][j]).sum::<f64>() + if i == k { 1e-14 } else { 0.0 };
            }
            a[i][m] = r[i];
        }
        let y = gauss(a).ok_or("the balancing equations are not independent (or do not involve the parameters)")?;
        for j in 0..PARAMETERS {
            x[j] -= (0..m).map(|i| jac[i][j] * y[i]).sum::<f64>();
        }
    }
    Err("no parameters satisfy the balancing equations (Gauss–Newton from random parameters did not converge)".into())
}

fn gauss(mut a: Vec<Vec<f64>>) -> Option<Vec<f64>> {
    let m = a.len();
    for c in 0..m {
        let piv = (c..m).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))?;
        if a[piv][c].abs() < 1e-300 {
            return None;
        }
        a.swap(c, piv);
        let pivot = a[c].clone();
        for (i, row) in a.iter_mut().enumerate() {
            if i != c {
                let f = row[c] / pivot[c];
                for (x, p) in row.iter_mut().zip(&pivot).skip(c) {
                    *x -= f * p;
                }
            }
        }
    }
    Some((0..m).map(|i| a[i][m] / a[i][i]).collect())
}

/// The balancing conditions: equations in the parameters (or the `a_k`), joined by `and`
/// or given as a list. From random admissible parameters the nearest ones that satisfy
/// them are found; they must stay physical (positive masses, `g₀ ≠ 0`, a physical
/// inertia), and the oracle's `g(q)` must vanish at random `q` under them.
pub fn balancing(file: &AnswerFile, ctx: &Context, s: &mut Sampler) -> Outcome {
    let Some(list) = &file.ex2.balancing else { return Outcome::Missing };
    let mut run = || -> Result<Outcome, String> {
        let classes = [Class::Parameter, Class::Coefficient];
        let mut eqs = Vec::new();
        for (k, src) in list.iter().enumerate() {
            let key = format!("ex2.balancing[{k}]");
            let (_, c) = ctx.compile_condition(&key, src, &classes, "a balancing condition")?;
            if c.any.len() > 1 {
                return Err(format!("{key} = `{src}`: a balancing condition is equations joined by `and`, not alternatives (`or`): give the one choice of parameters"));
            }
            for (l, rel, r) in &c.any[0] {
                if *rel != Rel::Eq {
                    return Err(format!("{key} = `{src}`: `{} {} {}` is not an equation; the balancing conditions are equations (=)", l.text(src), rel.text(), r.text(src)));
                }
                let f = |e: &Expr| Formula { key: key.clone(), src: src.clone(), expr: e.clone() };
                eqs.push((f(l), f(r)));
            }
        }
        if eqs.is_empty() {
            return Err("ex2.balancing is empty".into());
        }
        for _ in 0..6 {
            let start = s.parameters();
            let p = solve_balancing(ctx, &eqs, &start)?;
            let named = |v: f64, name: &str| format!("{name} = {}", num4(v));
            if p.g0.abs() < 1e-6 {
                return Ok(fail(format!("your conditions force {}: removing gravity is not balancing it (a trivial way out)", named(p.g0, "g0"))));
            }
            for (m, name) in [(p.m1, "m1"), (p.m2, "m2")] {
                if m.abs() < 1e-6 {
                    return Ok(fail(format!("your conditions force {}: a massless link is not a robot (a trivial way out)", named(m, name))));
                }
                if m < 0.0 {
                    return Ok(fail(format!("your conditions force {}: a negative mass is unphysical", named(m, name))));
                }
            }
            let robot = match ex2::robot(&p) {
                Ok(r) => r,
                Err(e) => return Ok(fail(format!("under your conditions the parameters are unphysical: {e}"))),
            };
            let scale = ex2::gravity_scale(&robot);
            for _ in 0..SAMPLES {
                let q = [s.angle(), s.angle()];
                let g = dynamics::gravity_terms(&robot, &q).map_err(|e| e.to_string())?;
                if g.iter().any(|x| x.abs() > 1e-9 * scale.max(1.0)) {
                    let env = ctx.env(&p)?;
                    return Ok(Outcome::Fail {
                        message: format!("under your conditions g(q) does not vanish: g = ({}, {}) at q = ({}, {})", num4(g[0]), num4(g[1]), num4(q[0]), num4(q[1])),
                        point: Some(parameters_text(&env, ctx.p())),
                    });
                }
            }
        }
        Ok(Outcome::Pass)
    };
    run().unwrap_or_else(fail)
}

/// Item vi): `(p̈_y, p̈_z)` of the balanced robot at rest with `τ = 0` under a tip force
/// `(0, F_y, F_z)`: `J_yz M⁻¹ J_yzᵀ F` from the oracle's `M` and Jacobian, the parameters
/// balanced as in item v) (the oracle's choice).
pub fn tip_acceleration(file: &AnswerFile, ctx: &Context, s: &mut Sampler) -> Outcome {
    let Some(t) = &file.ex2.tip_acceleration else { return Outcome::Missing };
    let mut run = || -> Result<Outcome, String> {
        shape_vec("ex2.tip_acceleration", t, 2)?;
        let classes = [Class::Angle, Class::Force, Class::Parameter, Class::Coefficient];
        let f = compile_all(ctx, "ex2.tip_acceleration", &vec_rows(t), &classes, "the tip acceleration", Some((Unit::ACCEL, "a tip acceleration")))?;
        let mut draw = |s: &mut Sampler, fixed: Option<&Ex2Parameters>| -> Result<Case, String> {
            let p = closed_form::balanced(&params_or_draw(s, fixed));
            let (q, force) = ([s.angle(), s.angle()], [s.uniform(-2.0, 2.0), s.uniform(-2.0, 2.0)]);
            let robot = robot(&p)?;
            let m = dynamics::inertia_matrix(&robot, &q).map_err(|e| e.to_string())?;
            let j = oracle::kinematics::jacobian(robot.chain(), &q).map_err(|e| e.to_string())?;
            let det = m[(0, 0)] * m[(1, 1)] - m[(0, 1)] * m[(1, 0)];
            let minv = [[m[(1, 1)] / det, -m[(0, 1)] / det], [-m[(1, 0)] / det, m[(0, 0)] / det]];
            // τ = Jᵀ(0, F_y, F_z); q̈ = M⁻¹τ; p̈_yz = J_yz q̈ (at rest).
            let tau: Vec<f64> = (0..2).map(|c| j[(1, c)] * force[0] + j[(2, c)] * force[1]).collect();
            let ddq: Vec<f64> = (0..2).map(|r| minv[r][0] * tau[0] + minv[r][1] * tau[1]).collect();
            let acc = vec![j[(1, 0)] * ddq[0] + j[(1, 1)] * ddq[1], j[(2, 0)] * ddq[0] + j[(2, 1)] * ddq[1]];
            Ok(Case { parameters: p, env: with_state(ctx, &p, &[("q1", q[0]), ("q2", q[1]), ("Fy", force[0]), ("Fz", force[1])])?, expected: acc })
        };
        Ok(judge_entries(s, ctx, "p̈_yz (balanced robot at rest)", &f, &["q1", "q2", "Fy", "Fz"], &mut draw))
    };
    run().unwrap_or_else(fail)
}

/// Exercise 4 i): judged by optimality as the code check `ex4_bang_bang` is: in the box
/// `|τ_j| ≤ T_j` and `Ė = q̇ᵀτ` equal to the minimum `−Σ T_j |q̇_j|` (a joint at rest may
/// take any torque in the box), on the harness's Exercise-4 cases.
pub fn ex4_moving(file: &AnswerFile, ctx: &Context, s: &mut Sampler) -> Outcome {
    let Some(t) = &file.ex4.tau_moving else { return Outcome::Missing };
    let mut run = || -> Result<Outcome, String> {
        shape_vec("ex4.tau_moving", t, 2)?;
        let classes = [Class::Velocity, Class::Bound, Class::Gravity];
        let f = compile_all(ctx, "ex4.tau_moving", &vec_rows(t), &classes, "τ of Exercise 4 i)", Some((Unit::TORQUE, "a joint torque")))?;
        for _ in 0..SAMPLES * 2 {
            let c = s.ex4_case();
            let g = dynamics::gravity_terms(&c.robot, &c.q).map_err(|e| e.to_string())?;
            let mut env = vec![f64::NAN; table().len()];
            for (n, v) in [("dq1", c.dq[0]), ("dq2", c.dq[1]), ("T1", c.bounds[0]), ("T2", c.bounds[1]), ("g1", g[0]), ("g2", g[1])] {
                env[ix(n)] = v;
            }
            let at = describe(&env, &["dq1", "dq2", "T1", "T2"]);
            let tau: Vec<f64> = f.iter().map(|fk| fk.value(&env).map_err(|e| format!("{e}, where {at}"))).collect::<Result<_, _>>()?;
            let best = oracle::exam::ex4::fastest_energy_decrease(&c.dq, &c.bounds).map_err(|e| e.to_string())?;
            for (j, (t, b)) in tau.iter().zip(&c.bounds).enumerate() {
                if t.abs() > b * (1.0 + 1e-9) {
                    return Ok(fail(format!("τ{} = {} exceeds its bound T{} = {} at {at}", j + 1, num4(*t), j + 1, num4(*b))));
                }
            }
            let (e, e_best) = (c.dq[0] * tau[0] + c.dq[1] * tau[1], c.dq[0] * best[0] + c.dq[1] * best[1]);
            if e > e_best + 1e-9 * e_best.abs().max(1.0) {
                return Ok(fail(format!("not the fastest decrease: Ė = q̇ᵀτ = {} with τ = ({}, {}), but −Σ T_j|q̇_j| = {} is possible (τ = ({}, {})) at {at}", num4(e), num4(tau[0]), num4(tau[1]), num4(e_best), num4(best[0]), num4(best[1]))));
            }
        }
        Ok(Outcome::Pass)
    };
    run().unwrap_or_else(fail)
}

/// Exercise 4 ii): at rest, the minimiser of `Ë = τᵀM⁻¹τ − gᵀM⁻¹τ` in the box, which is
/// unique (`g/2`, feasible with the margin 5): compared with the oracle's
/// `energy_decrease_at_rest`, with `Ë` of both in the message.
pub fn ex4_rest(file: &AnswerFile, ctx: &Context, s: &mut Sampler) -> Outcome {
    let Some(t) = &file.ex4.tau_rest else { return Outcome::Missing };
    let mut run = || -> Result<Outcome, String> {
        shape_vec("ex4.tau_rest", t, 2)?;
        let classes = [Class::Bound, Class::Gravity];
        let f = compile_all(ctx, "ex4.tau_rest", &vec_rows(t), &classes, "τ of Exercise 4 ii)", Some((Unit::TORQUE, "a joint torque")))?;
        for _ in 0..SAMPLES {
            let c = s.ex4_case();
            let g = dynamics::gravity_terms(&c.robot, &c.q).map_err(|e| e.to_string())?;
            let mut env = vec![f64::NAN; table().len()];
            for (n, v) in [("T1", c.bounds[0]), ("T2", c.bounds[1]), ("g1", g[0]), ("g2", g[1])] {
                env[ix(n)] = v;
            }
            let at = describe(&env, &["g1", "g2", "T1", "T2"]);
            let tau: Vec<f64> = f.iter().map(|fk| fk.value(&env).map_err(|e| format!("{e}, where {at}"))).collect::<Result<_, _>>()?;
            let best = oracle::exam::ex4::energy_decrease_at_rest(&c.robot, &c.q, &c.bounds).map_err(|e| e.to_string())?;
            let m = dynamics::inertia_matrix(&c.robot, &c.q).map_err(|e| e.to_string())?;
            let det = m[(0, 0)] * m[(1, 1)] - m[(0, 1)] * m[(1, 0)];
            let minv = [[m[(1, 1)] / det, -m[(0, 1)] / det], [-m[(1, 0)] / det, m[(0, 0)] / det]];
            let quad = |a: &[f64], b: &[f64]| (0..2).map(|i| (0..2).map(|j| a[i] * minv[i][j] * b[j]).sum::<f64>()).sum::<f64>();
            let edd = |t: &[f64]| quad(t, t) - quad(&g, t);
            let tol = Tol::scaled(REL_TOL, g.iter().fold(0.0f64, |m, x| m.max(x.abs())));
            for j in 0..2 {
                if !tol.matches(tau[j], best[j]) {
                    let why = super::feedback::attribute(&f[j].expr, &f[j].src, &[], &[]).unwrap_or_default();
                    let ratio = if best[j] != 0.0 { format!(" (yours is {} times the optimum)", num(tau[j] / best[j])) } else { String::new() };
                    return Ok(fail(format!(
                        "{} = `{}` is not the minimiser of Ë: τ{} = {} but the optimum is {}{ratio}; Ë = {} with yours, {} at the optimum, at {at}{why}",
                        f[j].key,
                        clip(&f[j].src),
                        j + 1,
                        num4(tau[j]),
                        num4(best[j]),
                        num4(edd(&tau)),
                        num4(edd(&best))
                    )));
                }
            }
        }
        Ok(Outcome::Pass)
    };
    run().unwrap_or_else(fail)
}

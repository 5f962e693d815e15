//! Where a formula is wrong: the difference `yours − right` at many states (the
//! parameters held at those of the failing point) is fitted, by least squares, against
//! one of the formula's own additive terms (`d ≈ α·T`: the term is wrong by the factor
//! `1 − α`), against one monomial of a basis of the state variables (`d ≈ β·B`: a term in
//! `B` is missing or has the wrong coefficient) and against both (`d ≈ α·T + β·B`: the term
//! should be replaced by one in `B`). A fit counts when its residual is below 1e-6 of the
//! difference; the first that fits, in that order, is reported.

use super::expr::Expr;
use super::symbols::ix;

/// One state at which the formula and the oracle were evaluated.
#[derive(Clone, Debug)]
pub struct Probe {
    /// Values of every symbol.
    pub env: Vec<f64>,
    /// The oracle's value.
    pub expected: f64,
}

/// A number for a message: integers and halves exactly, else 6 significant digits.
pub fn num(x: f64) -> String {
    for d in [1.0, 2.0, 3.0, 4.0] {
        let k = (x * d).round();
        if (x * d - k).abs() < 1e-9 * x.abs().max(1.0) && k.abs() < 1e6 {
            return if d == 1.0 { format!("{}", k as i64) } else { format!("{}/{}", k as i64, d as i64) };
        }
    }
    format!("{x:.6}")
}

/// One factor of a monomial, over a symbol index.
#[derive(Clone, Copy)]
enum F {
    Sin(usize),
    Cos(usize),
    Sin2(usize),
    Cos2(usize),
    SinCos(usize),
    Sin2t(usize),
    Cos2t(usize),
    Var(usize),
    Prod(usize, usize),
}

impl F {
    fn at(self, e: &[f64]) -> f64 {
        match self {
            F::Sin(i) => e[i].sin(),
            F::Cos(i) => e[i].cos(),
            F::Sin2(i) => e[i].sin().powi(2),
            F::Cos2(i) => e[i].cos().powi(2),
            F::SinCos(i) => e[i].sin() * e[i].cos(),
            F::Sin2t(i) => (2.0 * e[i]).sin(),
            F::Cos2t(i) => (2.0 * e[i]).cos(),
            F::Var(i) => e[i],
            F::Prod(i, j) => e[i] * e[j],
        }
    }
}

type Monomial = (String, Vec<F>);

/// Monomials in the state variables that appear in the deliverable.
fn basis(vars: &[&str]) -> Vec<Monomial> {
    let mut out: Vec<Monomial> = vec![(String::new(), Vec::new())];
    let times = |choices: Vec<(String, Option<F>)>, out: &mut Vec<Monomial>| {
        let mut next = Vec::new();
        for (a, fa) in out.iter() {
            for (b, fb) in &choices {
                let name = match (a.is_empty(), b.is_empty()) {
                    (true, _) => b.clone(),
                    (_, true) => a.clone(),
                    _ => format!("{a} {b}"),
                };
                let mut f = fa.clone();
                f.extend(fb.iter().copied());
                next.push((name, f));
            }
        }
        *out = next;
    };
    for q in ["q1", "q2"] {
        if vars.contains(&q) {
            let i = ix(q);
            times(
                vec![
                    (String::new(), None),
                    (format!("sin {q}"), Some(F::Sin(i))),
                    (format!("cos {q}"), Some(F::Cos(i))),
                    (format!("sin² {q}"), Some(F::Sin2(i))),
                    (format!("cos² {q}"), Some(F::Cos2(i))),
                    (format!("sin {q} cos {q}"), Some(F::SinCos(i))),
                ],
                &mut out,
            );
        }
    }
    if vars.contains(&"t") {
        let i = ix("t");
        times(vec![(String::new(), None), ("sin 2t".into(), Some(F::Sin2t(i))), ("cos 2t".into(), Some(F::Cos2t(i))), ("t".into(), Some(F::Var(i)))], &mut out);
    }
    let rates: Vec<&str> = ["dq1", "dq2"].into_iter().filter(|v| vars.contains(v)).collect();
    let accels: Vec<&str> = ["ddq1", "ddq2"].into_iter().filter(|v| vars.contains(v)).collect();
    if !rates.is_empty() || !accels.is_empty() {
        let mut c: Vec<(String, Option<F>)> = vec![(String::new(), None)];
        for v in rates.iter().chain(&accels) {
            c.push((v.to_string(), Some(F::Var(ix(v)))));
        }
        for (k, a) in rates.iter().enumerate() {
            for b in &rates[k..] {
                let name = if a == b { format!("{a}²") } else { format!("{a} {b}") };
                c.push((name, Some(F::Prod(ix(a), ix(b)))));
            }
        }
        times(c, &mut out);
    }
    if vars.contains(&"Fy") {
        times(vec![("Fy".into(), Some(F::Var(ix("Fy")))), ("Fz".into(), Some(F::Var(ix("Fz"))))], &mut out);
    }
    for m in out.iter_mut() {
        if m.0.is_empty() {
            m.0 = "1 (a constant)".into();
        }
    }
    out
}

/// Least squares `d ≈ Σ c_k x_k` for one or two columns; the coefficients and the residual norm.
fn fit(d: &[f64], cols: &[&[f64]]) -> Option<(Vec<f64>, f64)> {
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    let coef = match cols {
        [x] => {
            let n = dot(x, x);
            if n <= 1e-300 {
                return None;
            }
            vec![dot(x, d) / n]
        }
        [x, y] => {
            let (a, b, c) = (dot(x, x), dot(x, y), dot(y, y));
            let det = a * c - b * b;
            if det <= 1e-12 * a * c || a <= 1e-300 || c <= 1e-300 {
                return None;
            }
            let (u, v) = (dot(x, d), dot(y, d));
            vec![(c * u - b * v) / det, (a * v - b * u) / det]
        }
        _ => return None,
    };
    let res = d.iter().enumerate().map(|(i, di)| di - cols.iter().zip(&coef).map(|(c, k)| c[i] * k).sum::<f64>()).map(|r| r * r).sum::<f64>().sqrt();
    Some((coef, res))
}

/// The term of `e` (or the monomial) that accounts for the difference, if one does.
pub fn attribute(e: &Expr, src: &str, probes: &[Probe], vars: &[&str]) -> Option<String> {
    let terms = e.terms();
    let mut d = Vec::new();
    let mut tv: Vec<Vec<f64>> = vec![Vec::new(); terms.len()];
    let mut envs = Vec::new();
    for p in probes {
        let Ok(got) = e.value(&p.env, src) else { continue };
        let vals: Option<Vec<f64>> = terms.iter().map(|(s, t)| t.value(&p.env, src).ok().map(|v| s * v)).collect();
        let Some(vals) = vals else { continue };
        d.push(got - p.expected);
        for (k, v) in vals.into_iter().enumerate() {
            tv[k].push(v);
        }
        envs.push(p.env.clone());
    }
    let named: Vec<(String, Vec<f64>)> = terms
        .iter()
        .zip(tv)
        .map(|((s, t), v)| {
            let text = if *s < 0.0 { format!("−{}", t.text(src)) } else { t.text(src).to_string() };
            (if terms.len() == 1 { "the whole expression".to_string() } else { format!("the term `{text}`") }, v)
        })
        .collect();
    attribute_terms(&d, &named, &envs, vars)
}

/// The same fits for a difference `d` made of named terms (a regressor row: `Y_ik a_k`).
pub fn attribute_terms(d: &[f64], terms: &[(String, Vec<f64>)], envs: &[Vec<f64>], vars: &[&str]) -> Option<String> {
    if d.len() < 8 {
        return None;
    }
    let dn = d.iter().map(|x| x * x).sum::<f64>().sqrt();
    if dn == 0.0 {
        return None;
    }
    let good = |res: f64| res <= 1e-6 * dn;
    let basis = basis(vars);
    let columns: Vec<(String, Vec<f64>)> = basis.iter().map(|(n, f)| (n.clone(), envs.iter().map(|e| f.iter().map(|x| x.at(e)).product()).collect())).collect();
    // The monomial a term is (a coefficient times it), if it is one.
    let monomial = |tcol: &[f64]| -> Option<String> {
        let tn = tcol.iter().map(|x| x * x).sum::<f64>().sqrt();
        columns.iter().find_map(|(name, col)| fit(tcol, &[col]).filter(|(_, r)| *r <= 1e-9 * tn).map(|_| name.clone()))
    };
    // 1. One of the formula's own terms, by a factor.
    for (what, col) in terms {
        if let Some((c, res)) = fit(d, &[col]) {
            if good(res) {
                let factor = 1.0 - c[0];
                let what = match monomial(col) {
                    Some(m) if terms.len() > 1 && m != "1 (a constant)" => format!("the coefficient of {m} ({what})"),
                    _ => what.clone(),
                };
                return Some(if factor.abs() < 1e-9 {
                    format!("{what} should not be there (the rest is right)")
                } else if (factor + 1.0).abs() < 1e-9 {
                    format!("{what} is wrong by a factor −1 (a sign)")
                } else {
                    format!("{what} is wrong by a factor {} (it should be multiplied by {})", num(1.0 / factor), num(factor))
                });
            }
        }
    }
    // 2. and 3. A monomial of the state variables, alone or replacing a term.
    for (name, col) in &columns {
        if let Some((c, res)) = fit(d, &[col]) {
            if good(res) {
                return Some(format!("a term in {name} is missing or wrong: yours minus the right answer is {}·{name} at these parameters", num(c[0])));
            }
        }
    }
    for (what, tcol) in terms {
        for (name, col) in &columns {
            if let Some((c, res)) = fit(d, &[tcol, col]) {
                if good(res) && (c[0] - 1.0).abs() < 1e-6 {
                    // Is the term itself a monomial with the same coefficient? Then only its
                    // factors are wrong.
                    let tn = tcol.iter().map(|x| x * x).sum::<f64>().sqrt();
                    let same = columns.iter().find_map(|(other, ocol)| {
                        let (k, r) = fit(tcol, &[ocol])?;
                        (r <= 1e-9 * tn && (k[0] + c[1]).abs() <= 1e-6 * k[0].abs() && other != name).then(|| other.clone())
                    });
                    return Some(match same {
                        Some(other) => format!("{what} should be a term in {name}, not in {other}: its coefficient ({} at these parameters) is right, its factors are not", num(-c[1])),
                        None => format!("{what} should be a term in {name} (with coefficient {} at these parameters)", num(-c[1])),
                    });
                }
            }
        }
    }
    None
}

//! Dimensional analysis of answer formulas: every symbol has SI units, an exponent vector
//! over `(kg, m, s)`; the check walks the expression tree before any number is computed.
//!
//! Rules: `+`, `−` and the comparisons need equal units on both sides; `*` and `/` add and
//! subtract exponents; `x^n` needs a dimensionless constant `n` and integer resulting
//! exponents (`sqrt` halves them); `sin cos tan asin acos` need a dimensionless argument,
//! `atan2(y, x)` equal units; `abs` keeps the units, `sign` is dimensionless. A number is
//! dimensionless and the literal `0` fits any units. In `τ_d(t)` alone, a number may carry
//! any power of 1/s: there the numbers come from the rates of the motion, `q_d1 = 2t` with
//! the `2` in rad/s (so `sin(2*t)` is the sine of an angle) and `2a₂ = a₂ q̇_d1² sin q₂ cos q₂`
//! with `4` in rad²/s²; kilograms and metres are still checked there.
//! The units of a coefficient `a_k` are those of its own formula (so `g₀` may be absorbed
//! into it); what is checked is that each product `Y_ik a_k` is a torque.

use super::expr::{Expr, Func, Node, Op};

/// Exponents of kilogram, metre and second.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Unit(pub [i8; 3]);

impl Unit {
    /// No units (angles are dimensionless).
    pub const ONE: Unit = Unit([0, 0, 0]);
    /// Metre.
    pub const M: Unit = Unit([0, 1, 0]);
    /// Kilogram.
    pub const KG: Unit = Unit([1, 0, 0]);
    /// Second.
    pub const S: Unit = Unit([0, 0, 1]);
    /// 1/s (a joint velocity).
    pub const PER_S: Unit = Unit([0, 0, -1]);
    /// 1/s² (a joint acceleration).
    pub const PER_S2: Unit = Unit([0, 0, -2]);
    /// m/s² (gravity, a tip acceleration).
    pub const ACCEL: Unit = Unit([0, 1, -2]);
    /// kg·m² (an inertia, an entry of `M`).
    pub const INERTIA: Unit = Unit([1, 2, 0]);
    /// kg·m²/s (an entry of `S`).
    pub const MOMENTUM: Unit = Unit([1, 2, -1]);
    /// N = kg·m/s².
    pub const NEWTON: Unit = Unit([1, 1, -2]);
    /// N·m = kg·m²/s² (a torque).
    pub const TORQUE: Unit = Unit([1, 2, -2]);

    // Saturating: a formula such as `l1^100*l1^100` has absurd units, reported as such,
    // never an overflow.
    fn mul(self, o: Unit) -> Unit {
        Unit([0, 1, 2].map(|k| self.0[k].saturating_add(o.0[k])))
    }
    fn div(self, o: Unit) -> Unit {
        Unit([0, 1, 2].map(|k| self.0[k].saturating_sub(o.0[k])))
    }
}

impl std::fmt::Display for Unit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let named = match *self {
            Unit::ONE => Some("dimensionless"),
            Unit::TORQUE => Some("N·m"),
            Unit::NEWTON => Some("N"),
            _ => None,
        };
        if let Some(n) = named {
            return f.write_str(n);
        }
        let sup = |k: i8| -> String {
            let digits = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
            if k == 1 {
                return String::new();
            }
            k.unsigned_abs().to_string().chars().map(|c| digits[c.to_digit(10).unwrap_or(0) as usize]).collect()
        };
        let names = ["kg", "m", "s"];
        let num: Vec<String> = (0..3).filter(|&i| self.0[i] > 0).map(|i| format!("{}{}", names[i], sup(self.0[i]))).collect();
        let den: Vec<String> = (0..3).filter(|&i| self.0[i] < 0).map(|i| format!("{}{}", names[i], sup(self.0[i].saturating_neg()))).collect();
        let top = if num.is_empty() { "1".to_string() } else { num.join("·") };
        if den.is_empty() {
            write!(f, "{top}")
        } else {
            write!(f, "{top}/{}", den.join("·"))
        }
    }
}

/// The units of a sub-expression: known, free (the literal `0`), or known but for the
/// power of seconds (a number of `τ_d(t)`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dim {
    /// Fits any units (`0`).
    Any,
    /// These units.
    Of(Unit),
    /// These kilograms and metres, any power of seconds.
    AnyS(Unit),
}

impl Dim {
    /// Whether a quantity of these units may equal one in `u`.
    pub fn fits(self, u: Unit) -> bool {
        match self {
            Dim::Any => true,
            Dim::Of(v) => v == u,
            Dim::AnyS(v) => v.0[0] == u.0[0] && v.0[1] == u.0[1],
        }
    }
    /// The sum (or comparison) of two quantities, if their units agree.
    pub fn join(self, o: Dim) -> Option<Dim> {
        match (self, o) {
            (Dim::Any, x) | (x, Dim::Any) => Some(x),
            (Dim::Of(u), x) | (x, Dim::Of(u)) => x.fits(u).then_some(Dim::Of(u)),
            (Dim::AnyS(u), Dim::AnyS(v)) => (u.0[0] == v.0[0] && u.0[1] == v.0[1]).then_some(self),
        }
    }
    fn combine(self, o: Dim, f: fn(Unit, Unit) -> Unit) -> Dim {
        match (self, o) {
            (Dim::Any, _) | (_, Dim::Any) => Dim::Any,
            (Dim::Of(u), Dim::Of(v)) => Dim::Of(f(u, v)),
            (Dim::Of(u), Dim::AnyS(v)) | (Dim::AnyS(u), Dim::Of(v)) | (Dim::AnyS(u), Dim::AnyS(v)) => Dim::AnyS(f(u, v)),
        }
    }
}

impl std::fmt::Display for Dim {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Dim::Any => f.write_str("any units"),
            Dim::Of(u) => write!(f, "{u}"),
            Dim::AnyS(u) => write!(f, "{}·(1/s)ⁿ", Unit([u.0[0], u.0[1], 0])),
        }
    }
}

/// A dimensional inconsistency: the sub-expression (its text) and what is wrong.
#[derive(Clone, Debug, PartialEq)]
pub struct UnitError {
    /// 1-based column of the offending sub-expression.
    pub column: usize,
    /// What is wrong, naming both sides' units.
    pub message: String,
}

/// The units of `e`, given the units of every symbol (`unit_of(symbol index)`); the text
/// `src` is the formula, to quote sub-expressions; with `rates`, numbers may carry any
/// power of 1/s (`τ_d(t)`).
pub fn units(e: &Expr, src: &str, unit_of: &dyn Fn(usize) -> Unit, rates: bool) -> Result<Dim, UnitError> {
    let text = |x: &Expr| x.text(src).to_string();
    let err = |x: &Expr, message: String| UnitError { column: x.start + 1, message };
    match &e.node {
        Node::Num(v) => Ok(if *v == 0.0 {
            Dim::Any
        } else if rates {
            Dim::AnyS(Unit::ONE)
        } else {
            Dim::Of(Unit::ONE)
        }),
        Node::Var(i) => Ok(Dim::Of(unit_of(*i))),
        Node::Neg(x) => units(x, src, unit_of, rates),
        Node::Bin(op, l, r) => {
            let (a, b) = (units(l, src, unit_of, rates)?, units(r, src, unit_of, rates)?);
            match op {
                Op::Add | Op::Sub => match a.join(b) {
                    Some(d) => Ok(d),
                    None => Err(err(
                        e,
                        format!(
                            "dimensionally inconsistent: `{}` {} `{}` {} a quantity in {u} and one in {v}",
                            text(l),
                            if *op == Op::Add { "+" } else { "−" },
                            text(r),
                            if *op == Op::Add { "adds" } else { "subtracts" },
                            u = a,
                            v = b
                        ),
                    )),
                },
                Op::Mul => Ok(a.combine(b, Unit::mul)),
                Op::Div => Ok(a.combine(b, Unit::div)),
                Op::Pow => power(e, a, r, src, b),
            }
        }
        Node::Call(f, args) => {
            let dims: Vec<Dim> = args.iter().map(|a| units(a, src, unit_of, rates)).collect::<Result<_, _>>()?;
            let dimensionless = |k: usize| -> Result<(), UnitError> {
                if dims[k].fits(Unit::ONE) {
                    Ok(())
                } else {
                    Err(err(&args[k], format!("the argument of {} must be dimensionless (an angle or a ratio), but `{}` is in {}", f.name(), text(&args[k]), dims[k])))
                }
            };
            match f {
                Func::Sin | Func::Cos | Func::Tan | Func::Asin | Func::Acos | Func::Atan => {
                    dimensionless(0)?;
                    Ok(Dim::Of(Unit::ONE))
                }
                Func::Atan2 => match dims[0].join(dims[1]) {
                    None => Err(err(e, format!("atan2 needs both arguments in the same units, but `{}` is in {} and `{}` in {}", text(&args[0]), dims[0], text(&args[1]), dims[1]))),
                    Some(_) => Ok(Dim::Of(Unit::ONE)),
                },
                Func::Sqrt => match dims[0] {
                    Dim::Any => Ok(Dim::Any),
                    Dim::Of(u) if u.0.iter().all(|k| k % 2 == 0) => Ok(Dim::Of(Unit([u.0[0] / 2, u.0[1] / 2, u.0[2] / 2]))),
                    Dim::AnyS(u) if u.0[0] % 2 == 0 && u.0[1] % 2 == 0 => Ok(Dim::AnyS(Unit([u.0[0] / 2, u.0[1] / 2, 0]))),
                    d => Err(err(e, format!("the square root of `{}`, in {d}, has fractional units", text(&args[0])))),
                },
                Func::Abs => Ok(dims[0]),
                Func::Sign => Ok(Dim::Of(Unit::ONE)),
            }
        }
    }
}

fn power(e: &Expr, base: Dim, exponent: &Expr, src: &str, exp_dim: Dim) -> Result<Dim, UnitError> {
    let err = |message: String| UnitError { column: e.start + 1, message };
    if !exp_dim.fits(Unit::ONE) {
        return Err(err(format!("the exponent `{}` must be dimensionless, but it is in {exp_dim}", exponent.text(src))));
    }
    let (u, free_s) = match base {
        Dim::Any => return Ok(Dim::Any),
        Dim::Of(u) if u == Unit::ONE => return Ok(base),
        Dim::Of(u) => (u, false),
        Dim::AnyS(u) => (u, true),
    };
    let Some(n) = exponent.constant() else {
        return Err(err(format!("`{}` raises a quantity in {u} to a variable power", e.text(src))));
    };
    let scaled: Vec<f64> = u.0.iter().map(|k| *k as f64 * n).collect();
    if scaled.iter().any(|x| (x - x.round()).abs() > 1e-9) {
        return Err(err(format!("`{}` has fractional units ({u} to the power {})", e.text(src), oracle::error::short(n))));
    }
    if scaled.iter().any(|x| x.abs() > 100.0) {
        return Err(err(format!("`{}` has absurd units ({u} to the power {}: an exponent beyond 100)", e.text(src), oracle::error::short(n))));
    }
    let v = Unit([scaled[0].round() as i8, scaled[1].round() as i8, scaled[2].round() as i8]);
    Ok(if free_s { Dim::AnyS(v) } else { Dim::Of(v) })
}

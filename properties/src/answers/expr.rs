//! The formula grammar: parsing into a tree with source positions, bounded in size and
//! depth, and evaluation on forward-mode dual numbers ([`num_dual::Dual64`], so that `Ṁ`
//! is the exact derivative of a student's own `M(q)`).
//!
//! ```text
//! condition  := conjunction ("or" conjunction)*
//! conjunction:= comparison ("and" comparison)*
//! comparison := expr ("<" | "<=" | ">" | ">=" | "=" | "==" | "!=") expr
//! expr       := term (("+" | "-") term)*
//! term       := unary (("*" | "/") unary)*
//! unary      := ("-" | "+") unary | power
//! power      := atom (("^" | "**") unary)?          right-associative: -x^2 = -(x^2)
//! atom       := number | symbol | "pi" | function "(" expr ("," expr)* ")" | "(" expr ")"
//! function   := sin cos tan asin acos atan atan2 sqrt abs sign
//! ```
//!
//! Multiplication is explicit (`2*t`, not `2t`). `and` binds tighter than `or`; a
//! condition has no parentheses of its own (a parenthesis opens an expression).
//!
//! Why not a library parser (exmex was considered): the grading needs the *tree* with each
//! node's column — for the dimensional analysis (which sub-expression adds a torque to a
//! length), for term attribution in the feedback and for parse errors that point at the
//! column — and it needs comparisons joined by `and`/`or`, a bounded depth (no stack
//! overflow on `((((…))))`) and no regex build on the shared machines. exmex evaluates
//! flattened expressions and reports errors without positions; the derivative it offers
//! is replaced by dual numbers from `num-dual`, a maintained library the oracle already
//! uses.

use num_dual::{Dual64, DualNum};

/// At most this many characters in one formula (a 1 MB formula is refused at once).
pub const MAX_LEN: usize = 20_000;
/// At most this nesting depth (parentheses, unary minus, function calls, powers).
pub const MAX_DEPTH: usize = 60;
/// At most this many nodes in one formula (bounds every evaluation's time).
pub const MAX_NODES: usize = 5_000;

/// A binary operator.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Op {
    /// `+`
    Add,
    /// `-`
    Sub,
    /// `*`
    Mul,
    /// `/`
    Div,
    /// `^` or `**`
    Pow,
}

/// A function of the grammar.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Func {
    /// `sin`
    Sin,
    /// `cos`
    Cos,
    /// `tan`
    Tan,
    /// `asin`
    Asin,
    /// `acos`
    Acos,
    /// `atan`
    Atan,
    /// `atan2(y, x)`
    Atan2,
    /// `sqrt`
    Sqrt,
    /// `abs`
    Abs,
    /// `sign` (0 at 0)
    Sign,
}

impl Func {
    /// The functions and their names.
    pub const ALL: [(&'static str, Func); 10] = [
        ("sin", Func::Sin),
        ("cos", Func::Cos),
        ("tan", Func::Tan),
        ("asin", Func::Asin),
        ("acos", Func::Acos),
        ("atan", Func::Atan),
        ("atan2", Func::Atan2),
        ("sqrt", Func::Sqrt),
        ("abs", Func::Abs),
        ("sign", Func::Sign),
    ];
    /// Its name in the grammar.
    pub fn name(self) -> &'static str {
        Func::ALL.iter().find(|(_, f)| *f == self).map(|(n, _)| *n).unwrap_or("?")
    }
    fn arity(self) -> usize {
        if self == Func::Atan2 { 2 } else { 1 }
    }
}

/// A node of the tree.
#[derive(Clone, Debug, PartialEq)]
pub enum Node {
    /// A number (`pi` included).
    Num(f64),
    /// A symbol, by its index in the symbol table of the parse.
    Var(usize),
    /// `-x`
    Neg(Box<Expr>),
    /// `l op r`
    Bin(Op, Box<Expr>, Box<Expr>),
    /// `f(args)`
    Call(Func, Vec<Expr>),
}

/// A parsed formula node with its source span (character offsets, end exclusive).
#[derive(Clone, Debug, PartialEq)]
pub struct Expr {
    /// The node.
    pub node: Node,
    /// First character (0-based).
    pub start: usize,
    /// One past the last character.
    pub end: usize,
}

/// Why a formula does not parse: the 1-based column and what was expected.
#[derive(Clone, Debug, PartialEq)]
pub struct ParseError {
    /// 1-based column (characters) of the problem.
    pub column: usize,
    /// What is wrong.
    pub message: String,
}

/// Why a formula cannot be evaluated at a point (division by zero, square root of a
/// negative number, `acos` outside `[−1, 1]`): the sub-expression's column and text.
#[derive(Clone, Debug, PartialEq)]
pub struct Undefined {
    /// 1-based column of the sub-expression.
    pub column: usize,
    /// What is undefined, quoting the sub-expression.
    pub message: String,
}

impl Expr {
    /// The source text of this node.
    pub fn text<'a>(&self, src: &'a str) -> &'a str {
        let start = src.char_indices().nth(self.start).map(|(i, _)| i).unwrap_or(src.len());
        let end = src.char_indices().nth(self.end).map(|(i, _)| i).unwrap_or(src.len());
        src[start..end].trim()
    }

    /// The value if the node has no symbols.
    pub fn constant(&self) -> Option<f64> {
        let mut env: Vec<Dual64> = Vec::new();
        if self.any_var(&mut |_| true) {
            return None;
        }
        env.clear();
        self.eval(&env, "").ok().map(|d| d.re)
    }

    /// Whether any symbol satisfies `f`.
    pub fn any_var(&self, f: &mut dyn FnMut(usize) -> bool) -> bool {
        match &self.node {
            Node::Num(_) => false,
            Node::Var(i) => f(*i),
            Node::Neg(x) => x.any_var(f),
            Node::Bin(_, l, r) => l.any_var(f) || r.any_var(f),
            Node::Call(_, a) => a.iter().any(|x| x.any_var(f)),
        }
    }

    /// The top-level additive terms with their signs (`a − b + c` → `(+a, −b, +c)`).
    pub fn terms(&self) -> Vec<(f64, &Expr)> {
        let mut out = Vec::new();
        fn walk<'a>(e: &'a Expr, sign: f64, out: &mut Vec<(f64, &'a Expr)>) {
            match &e.node {
                Node::Bin(Op::Add, l, r) => {
                    walk(l, sign, out);
                    walk(r, sign, out);
                }
                Node::Bin(Op::Sub, l, r) => {
                    walk(l, sign, out);
                    walk(r, -sign, out);
                }
                Node::Neg(x) if matches!(x.node, Node::Bin(Op::Add | Op::Sub, _, _)) => walk(x, -sign, out),
                _ => out.push((sign, e)),
            }
        }
        walk(self, 1.0, &mut out);
        out
    }

    /// Evaluates at `env` (one dual number per symbol index); `src` quotes sub-expressions
    /// in the error.
    pub fn eval(&self, env: &[Dual64], src: &str) -> Result<Dual64, Undefined> {
        let bad = |e: &Expr, what: &str| Undefined { column: e.start + 1, message: format!("`{}` {what}", e.text(src)) };
        let v = match &self.node {
            Node::Num(x) => Dual64::from(*x),
            Node::Var(i) => env.get(*i).copied().unwrap_or(Dual64::from(f64::NAN)),
            Node::Neg(x) => -x.eval(env, src)?,
            Node::Bin(op, l, r) => {
                let (a, b) = (l.eval(env, src)?, r.eval(env, src)?);
                match op {
                    Op::Add => a + b,
                    Op::Sub => a - b,
                    Op::Mul => a * b,
                    Op::Div => {
                        if b.re == 0.0 {
                            return Err(bad(r, "is zero: division by zero"));
                        }
                        a / b
                    }
                    Op::Pow => match r.constant() {
                        Some(n) if n == n.round() && n.abs() <= 64.0 => {
                            if n < 0.0 && a.re == 0.0 {
                                return Err(bad(self, "divides by zero (a negative power of zero)"));
                            }
                            a.powi(n as i32)
                        }
                        Some(n) => {
                            if a.re < 0.0 {
                                return Err(bad(l, &format!("is negative ({:.6}) and raised to the non-integer power {}", a.re, oracle::error::short(n))));
                            }
                            a.powf(n)
                        }
                        None => {
                            if a.re <= 0.0 {
                                return Err(bad(l, &format!("is {:.6} and raised to a variable power", a.re)));
                            }
                            (a.ln() * b).exp()
                        }
                    },
                }
            }
            Node::Call(f, args) => {
                let x = args[0].eval(env, src)?;
                match f {
                    Func::Sin => x.sin(),
                    Func::Cos => x.cos(),
                    Func::Tan => {
                        if x.re.cos().abs() < 1e-12 {
                            return Err(bad(self, "is at a pole of tan"));
                        }
                        x.tan()
                    }
                    Func::Asin | Func::Acos => {
                        if x.re.abs() > 1.0 {
                            return Err(bad(&args[0], &format!("is {:.6}, outside [−1, 1], where {} is undefined", x.re, f.name())));
                        }
                        // At ±1 the derivative is infinite; keep the value, drop the slope.
                        if x.re.abs() == 1.0 {
                            Dual64::from(if *f == Func::Asin { x.re.asin() } else { x.re.acos() })
                        } else if *f == Func::Asin {
                            x.asin()
                        } else {
                            x.acos()
                        }
                    }
                    Func::Atan => x.atan(),
                    Func::Atan2 => {
                        let y = x;
                        let x = args[1].eval(env, src)?;
                        if y.re == 0.0 && x.re == 0.0 {
                            return Err(bad(self, "is atan2(0, 0), undefined"));
                        }
                        y.atan2(x)
                    }
                    Func::Sqrt => {
                        if x.re < 0.0 {
                            return Err(bad(&args[0], &format!("is negative ({:.6}): its square root is undefined", x.re)));
                        }
                        if x.re == 0.0 {
                            Dual64::from(0.0)
                        } else {
                            x.sqrt()
                        }
                    }
                    Func::Abs => {
                        if x.re < 0.0 {
                            -x
                        } else {
                            x
                        }
                    }
                    Func::Sign => Dual64::from(if x.re > 0.0 { 1.0 } else if x.re < 0.0 { -1.0 } else { 0.0 }),
                }
            }
        };
        if !v.re.is_finite() {
            return Err(bad(self, "is not finite (an overflow)"));
        }
        Ok(v)
    }

    /// Evaluates at real values.
    pub fn value(&self, env: &[f64], src: &str) -> Result<f64, Undefined> {
        let env: Vec<Dual64> = env.iter().map(|x| Dual64::from(*x)).collect();
        self.eval(&env, src).map(|d| d.re)
    }
}

/// A comparison operator of a condition.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rel {
    /// `<`
    Lt,
    /// `<=`
    Le,
    /// `>`
    Gt,
    /// `>=`
    Ge,
    /// `=` or `==`
    Eq,
    /// `!=`
    Ne,
}

impl Rel {
    /// Its text.
    pub fn text(self) -> &'static str {
        match self {
            Rel::Lt => "<",
            Rel::Le => "<=",
            Rel::Gt => ">",
            Rel::Ge => ">=",
            Rel::Eq => "=",
            Rel::Ne => "!=",
        }
    }
}

/// A condition: a disjunction of conjunctions of comparisons.
#[derive(Clone, Debug, PartialEq)]
pub struct Condition {
    /// `or` of these; each an `and` of comparisons `lhs rel rhs`.
    pub any: Vec<Vec<(Expr, Rel, Expr)>>,
}

impl Condition {
    /// Whether it holds at `env`; equality within `tol` (relative to the sides' size).
    pub fn holds(&self, env: &[f64], src: &str, tol: f64) -> Result<bool, Undefined> {
        for all in &self.any {
            let mut ok = true;
            for (l, rel, r) in all {
                let (a, b) = (l.value(env, src)?, r.value(env, src)?);
                let eps = tol * a.abs().max(b.abs()).max(1.0);
                let h = match rel {
                    Rel::Lt => a < b - eps,
                    Rel::Le => a <= b + eps,
                    Rel::Gt => a > b + eps,
                    Rel::Ge => a >= b - eps,
                    Rel::Eq => (a - b).abs() <= eps,
                    Rel::Ne => (a - b).abs() > eps,
                };
                if !h {
                    ok = false;
                    break;
                }
            }
            if ok {
                return Ok(true);
            }
        }
        Ok(false)
    }
}

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Num(f64),
    Ident(String),
    Sym(&'static str),
}

struct Parser<'a> {
    toks: Vec<(Tok, usize, usize)>,
    pos: usize,
    len: usize,
    symbols: &'a dyn Fn(&str, usize) -> Result<usize, ParseError>,
    nodes: usize,
}

fn tokenize(src: &str) -> Result<Vec<(Tok, usize, usize)>, ParseError> {
    let chars: Vec<char> = src.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        if c.is_whitespace() {
            i += 1;
            continue;
        }
        let start = i;
        if c.is_ascii_digit() || (c == '.' && chars.get(i + 1).is_some_and(|d| d.is_ascii_digit())) {
            while i < chars.len() && (chars[i].is_ascii_digit() || chars[i] == '.') {
                i += 1;
            }
            if i < chars.len() && (chars[i] == 'e' || chars[i] == 'E') {
                let mut j = i + 1;
                if j < chars.len() && (chars[j] == '+' || chars[j] == '-') {
                    j += 1;
                }
                if j < chars.len() && chars[j].is_ascii_digit() {
                    i = j;
                    while i < chars.len() && chars[i].is_ascii_digit() {
                        i += 1;
                    }
                }
            }
            let text: String = chars[start..i].iter().collect();
            let v = text.parse::<f64>().map_err(|_| ParseError { column: start + 1, message: format!("`{text}` is not a number") })?;
            out.push((Tok::Num(v), start, i));
            continue;
        }
        if c.is_ascii_alphabetic() || c == '_' {
            while i < chars.len() && (chars[i].is_ascii_alphanumeric() || chars[i] == '_') {
                i += 1;
            }
            out.push((Tok::Ident(chars[start..i].iter().collect()), start, i));
            continue;
        }
        let two: String = chars[i..(i + 2).min(chars.len())].iter().collect();
        let sym = match two.as_str() {
            "**" => Some("^"),
            "<=" => Some("<="),
            ">=" => Some(">="),
            "==" => Some("="),
            "!=" => Some("!="),
            _ => None,
        };
        if let Some(s) = sym {
            out.push((Tok::Sym(s), i, i + 2));
            i += 2;
            continue;
        }
        let one = match c {
            '+' => "+",
            '-' | '−' => "-",
            '*' | '·' => "*",
            '/' => "/",
            '^' => "^",
            '(' => "(",
            ')' => ")",
            ',' => ",",
            '<' => "<",
            '>' => ">",
            '=' => "=",
            _ => return Err(ParseError { column: i + 1, message: format!("unexpected character `{c}`") }),
        };
        out.push((Tok::Sym(one), i, i + 1));
        i += 1;
    }
    Ok(out)
}

impl Parser<'_> {
    fn peek(&self) -> Option<&Tok> {
        self.toks.get(self.pos).map(|t| &t.0)
    }
    fn col(&self) -> usize {
        self.toks.get(self.pos).map(|t| t.1).unwrap_or(self.len) + 1
    }
    fn fail<T>(&self, message: String) -> Result<T, ParseError> {
        Err(ParseError { column: self.col(), message })
    }
    fn is(&self, s: &str) -> bool {
        matches!(self.peek(), Some(Tok::Sym(x)) if *x == s)
    }
    fn node(&mut self, node: Node, start: usize, end: usize) -> Result<Expr, ParseError> {
        self.nodes += 1;
        if self.nodes > MAX_NODES {
            return Err(ParseError { column: start + 1, message: format!("the formula has more than {MAX_NODES} nodes") });
        }
        Ok(Expr { node, start, end })
    }
    fn depth(&self, depth: usize) -> Result<(), ParseError> {
        if depth > MAX_DEPTH {
            return self.fail(format!("the formula is nested more than {MAX_DEPTH} levels deep"));
        }
        Ok(())
    }

    fn expr(&mut self, depth: usize) -> Result<Expr, ParseError> {
        self.depth(depth)?;
        let mut l = self.term(depth)?;
        while self.is("+") || self.is("-") {
            let op = if self.is("+") { Op::Add } else { Op::Sub };
            self.pos += 1;
            let r = self.term(depth)?;
            let (s, e) = (l.start, r.end);
            l = self.node(Node::Bin(op, Box::new(l), Box::new(r)), s, e)?;
        }
        Ok(l)
    }
    fn term(&mut self, depth: usize) -> Result<Expr, ParseError> {
        let mut l = self.unary(depth + 1)?;
        while self.is("*") || self.is("/") {
            let op = if self.is("*") { Op::Mul } else { Op::Div };
            self.pos += 1;
            let r = self.unary(depth + 1)?;
            let (s, e) = (l.start, r.end);
            l = self.node(Node::Bin(op, Box::new(l), Box::new(r)), s, e)?;
        }
        Ok(l)
    }
    fn unary(&mut self, depth: usize) -> Result<Expr, ParseError> {
        self.depth(depth)?;
        if self.is("-") || self.is("+") {
            let neg = self.is("-");
            let start = self.col() - 1;
            self.pos += 1;
            let x = self.unary(depth + 1)?;
            let end = x.end;
            return if neg { self.node(Node::Neg(Box::new(x)), start, end) } else { Ok(x) };
        }
        let base = self.atom(depth + 1)?;
        if self.is("^") {
            self.pos += 1;
            let exp = self.unary(depth + 1)?;
            let (s, e) = (base.start, exp.end);
            return self.node(Node::Bin(Op::Pow, Box::new(base), Box::new(exp)), s, e);
        }
        Ok(base)
    }
    fn atom(&mut self, depth: usize) -> Result<Expr, ParseError> {
        self.depth(depth)?;
        let Some((tok, start, end)) = self.toks.get(self.pos).cloned() else {
            return self.fail("the formula ends where a number, a symbol or `(` was expected".into());
        };
        match tok {
            Tok::Num(v) => {
                self.pos += 1;
                let e = self.node(Node::Num(v), start, end)?;
                if let Some(Tok::Ident(name)) = self.peek().filter(|t| !matches!(t, Tok::Ident(k) if k == "and" || k == "or")) {
                    return self.fail(format!("a number directly followed by `{name}`: write the product with `*` (`{v}*{name}`)"));
                }
                Ok(e)
            }
            Tok::Ident(name) => {
                self.pos += 1;
                if let Some((_, f)) = Func::ALL.iter().find(|(n, _)| *n == name) {
                    if !self.is("(") {
                        return self.fail(format!("the function {name} needs its argument in parentheses: `{name}(…)`"));
                    }
                    self.pos += 1;
                    let mut args = vec![self.expr(depth + 1)?];
                    while self.is(",") {
                        self.pos += 1;
                        args.push(self.expr(depth + 1)?);
                    }
                    if !self.is(")") {
                        return self.fail(format!("expected `)` closing {name}(…)"));
                    }
                    let close = self.toks[self.pos].2;
                    self.pos += 1;
                    if args.len() != f.arity() {
                        return Err(ParseError { column: start + 1, message: format!("{name} takes {} argument(s), got {}", f.arity(), args.len()) });
                    }
                    return self.node(Node::Call(*f, args), start, close);
                }
                if name == "pi" {
                    return self.node(Node::Num(std::f64::consts::PI), start, end);
                }
                if name == "and" || name == "or" {
                    return Err(ParseError { column: start + 1, message: format!("`{name}` joins comparisons; it cannot stand inside an expression") });
                }
                if self.is("(") {
                    return Err(ParseError { column: start + 1, message: format!("`{name}` is not a function (the functions: {})", Func::ALL.map(|f| f.0).join(", ")) });
                }
                let i = (self.symbols)(&name, start + 1)?;
                self.node(Node::Var(i), start, end)
            }
            Tok::Sym("(") => {
                self.pos += 1;
                let inner = self.expr(depth + 1)?;
                if !self.is(")") {
                    return self.fail(format!("expected `)` closing the `(` at column {}", start + 1));
                }
                let close = self.toks[self.pos].2;
                self.pos += 1;
                Ok(Expr { start, end: close, ..inner })
            }
            Tok::Sym(s) => self.fail(format!("unexpected `{s}` where a number, a symbol or `(` was expected")),
        }
    }

    fn comparison(&mut self) -> Result<(Expr, Rel, Expr), ParseError> {
        let l = self.expr(0)?;
        let rel = match self.peek() {
            Some(Tok::Sym("<")) => Rel::Lt,
            Some(Tok::Sym("<=")) => Rel::Le,
            Some(Tok::Sym(">")) => Rel::Gt,
            Some(Tok::Sym(">=")) => Rel::Ge,
            Some(Tok::Sym("=")) => Rel::Eq,
            Some(Tok::Sym("!=")) => Rel::Ne,
            _ => return self.fail("expected a comparison (<, <=, >, >=, =, !=)".into()),
        };
        self.pos += 1;
        let r = self.expr(0)?;
        Ok((l, rel, r))
    }
    fn keyword(&self, k: &str) -> bool {
        matches!(self.peek(), Some(Tok::Ident(x)) if x == k)
    }
}

fn parser<'a>(src: &str, symbols: &'a dyn Fn(&str, usize) -> Result<usize, ParseError>) -> Result<Parser<'a>, ParseError> {
    let len = src.chars().count();
    if len > MAX_LEN {
        return Err(ParseError { column: MAX_LEN + 1, message: format!("the formula is {len} characters long; at most {MAX_LEN} are accepted") });
    }
    if src.trim().is_empty() {
        return Err(ParseError { column: 1, message: "the formula is empty".into() });
    }
    Ok(Parser { toks: tokenize(src)?, pos: 0, len, symbols, nodes: 0 })
}

/// Parses a formula; `symbols(name, column)` resolves a symbol to its index or says why it
/// is not valid here.
pub fn parse(src: &str, symbols: &dyn Fn(&str, usize) -> Result<usize, ParseError>) -> Result<Expr, ParseError> {
    let mut p = parser(src, symbols)?;
    let e = p.expr(0)?;
    if p.pos < p.toks.len() {
        let what = match &p.toks[p.pos].0 {
            Tok::Sym(s) if matches!(*s, "<" | "<=" | ">" | ">=" | "=" | "!=") => format!("a comparison `{s}` in a formula that should be an expression"),
            Tok::Sym(")") => "an unmatched `)`".to_string(),
            Tok::Sym(s) => format!("an unexpected `{s}`"),
            Tok::Ident(s) => format!("`{s}` after a complete expression (a missing operator?)"),
            Tok::Num(v) => format!("the number {v} after a complete expression (a missing operator?)"),
        };
        return p.fail(what);
    }
    Ok(e)
}

/// Parses a condition (comparisons joined by `and` / `or`).
pub fn parse_condition(src: &str, symbols: &dyn Fn(&str, usize) -> Result<usize, ParseError>) -> Result<Condition, ParseError> {
    let mut p = parser(src, symbols)?;
    let mut any = vec![vec![p.comparison()?]];
    while p.pos < p.toks.len() {
        if p.keyword("and") {
            p.pos += 1;
            let c = p.comparison()?;
            any.last_mut().expect("non-empty").push(c);
        } else if p.keyword("or") {
            p.pos += 1;
            any.push(vec![p.comparison()?]);
        } else {
            return p.fail("expected `and`, `or` or the end of the condition".into());
        }
    }
    Ok(Condition { any })
}

//! Plain-text and LaTeX printing of the lowered form, like a paper's appendix.
//!
//! Temporaries used more than once, and every sin/cos call, become named intermediates, printed
//! first in evaluation order; temporaries used once are inlined with minimal parentheses; then
//! each output entry is printed by its label. sin/cos of a member q_i of an angle symbol are
//! named `s_i`/`c_i`, the others `t_1, t_2, …`. Indices are shown 1-based. Constants print as
//! the shortest string that round-trips (`{}` of f64).
//!
//! Names come from the [`Symbol`]s: an input prints as `{text}{i}` (`qd3`) in text and
//! `{latex}_{{subscript}{i}}` (`\dot q_{r,3}`) in LaTeX; an output entry as `M[1][2]` and
//! `M_{1,2}`, `tau_ref[3]` and `\tau_{\mathrm{ref},3}`, and a derivative block's entries as
//! `dM/dq3[1][2]` and `\partial_{q_{3}} M_{1,2}`.

use super::ir::{Ir, Label};
use super::ops::{Op, Operand};
use super::var::{Symbol, Var};

/// Binding strength of a rendered expression, weakest first.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Prec {
    /// `a + b`, `a - b`.
    Sum,
    /// A leading minus: `-a`, `-2*a`, a negative constant.
    Neg,
    /// `a*b`, `a/b`.
    Product,
    /// Names, non-negative constants, function calls.
    Atom,
}

impl Prec {
    /// Precedence of a product or quotient whose first factor has precedence `self` (and is
    /// parenthesised if it is a sum): a leading minus stays leading.
    fn leading(self) -> Prec {
        if self == Prec::Neg {
            Prec::Neg
        } else {
            Prec::Product
        }
    }
}

#[derive(Clone, Debug)]
struct Expr {
    text: String,
    prec: Prec,
    /// For an expression with a leading minus, the expression without it, so that
    /// `a + (−b)` can print as `a - b`.
    magnitude: Option<Box<Expr>>,
}

impl Expr {
    fn new(text: String, prec: Prec) -> Expr {
        Expr {
            text,
            prec,
            magnitude: None,
        }
    }

    fn negative(text: String, magnitude: Expr) -> Expr {
        Expr {
            text,
            prec: Prec::Neg,
            magnitude: Some(Box::new(magnitude)),
        }
    }

    /// The text, parenthesised if it binds no stronger than `weakest`.
    fn wrap(&self, weakest: Prec, syntax: &dyn Syntax) -> String {
        if self.prec <= weakest {
            syntax.parens(&self.text)
        } else {
            self.text.clone()
        }
    }
}

/// The notation: plain text or LaTeX.
trait Syntax {
    fn var(&self, v: Var) -> String;
    /// Name of the `n`-th (1-based) generic intermediate.
    fn temp(&self, n: usize) -> String;
    /// Name of sin q_j (`sine`) or cos q_j, `j` 1-based.
    fn trig_name(&self, sine: bool, j: usize) -> String;
    /// Name of entry (`row`, `col`) (0-based; `col` is `None` in a vector) of a block.
    fn output(&self, label: Label, row: usize, col: Option<usize>) -> String;
    fn parens(&self, s: &str) -> String;
    fn mul(&self, a: &str, b: &str) -> String;
    /// The quotient and its precedence (a fraction is an atom in LaTeX).
    fn div(&self, a: &Expr, b: &Expr) -> Expr;
    fn call(&self, f: &str, arg: &Expr) -> String;
    fn line(&self, lhs: &str, rhs: &str) -> String;
    fn document(&self, lines: Vec<String>) -> String;
}

struct Text;

impl Syntax for Text {
    fn var(&self, v: Var) -> String {
        v.to_string()
    }
    fn temp(&self, n: usize) -> String {
        format!("t{n}")
    }
    fn trig_name(&self, sine: bool, j: usize) -> String {
        format!("{}{j}", if sine { 's' } else { 'c' })
    }
    fn output(&self, label: Label, row: usize, col: Option<usize>) -> String {
        let by = label.wrt.inputs();
        let stem = match by.len() {
            0 => label.symbol.text().to_string(),
            1 => format!("d{}/d{}", label.symbol.text(), by[0]),
            k => {
                let vars: String = by.iter().map(|v| format!("d{v}")).collect();
                format!("d{k}{}/{vars}", label.symbol.text())
            }
        };
        let indices: String = std::iter::once(row)
            .chain(col)
            .map(|i| format!("[{}]", i + 1))
            .collect();
        format!("{stem}{indices}")
    }
    fn parens(&self, s: &str) -> String {
        format!("({s})")
    }
    fn mul(&self, a: &str, b: &str) -> String {
        format!("{a}*{b}")
    }
    fn div(&self, a: &Expr, b: &Expr) -> Expr {
        let text = format!(
            "{}/{}",
            a.wrap(Prec::Sum, self),
            b.wrap(Prec::Product, self)
        );
        Expr::new(text, a.prec.leading())
    }
    fn call(&self, f: &str, arg: &Expr) -> String {
        format!("{f}({})", arg.text)
    }
    fn line(&self, lhs: &str, rhs: &str) -> String {
        format!("{lhs} = {rhs}")
    }
    fn document(&self, lines: Vec<String>) -> String {
        lines.iter().map(|l| format!("{l}\n")).collect()
    }
}

struct Latex;

/// `stem_{subscript i}` for a symbol's LaTeX stem and subscript prefix.
fn latex_indexed(symbol: Symbol, indices: &[usize]) -> String {
    let list: Vec<String> = indices.iter().map(|i| (i + 1).to_string()).collect();
    format!(
        "{}_{{{}{}}}",
        symbol.latex(),
        symbol.latex_subscript(),
        list.join(",")
    )
}

impl Syntax for Latex {
    fn var(&self, v: Var) -> String {
        latex_indexed(v.symbol(), &[v.index()])
    }
    fn temp(&self, n: usize) -> String {
        format!("t_{{{n}}}")
    }
    fn trig_name(&self, sine: bool, j: usize) -> String {
        format!("{}_{{{j}}}", if sine { 's' } else { 'c' })
    }
    fn output(&self, label: Label, row: usize, col: Option<usize>) -> String {
        let indices: Vec<usize> = std::iter::once(row).chain(col).collect();
        let entry = latex_indexed(label.symbol, &indices);
        let by: Vec<String> = label
            .wrt
            .inputs()
            .into_iter()
            .map(|v| self.var(v))
            .collect();
        match by.len() {
            0 => entry,
            1 => format!("\\partial_{{{}}} {entry}", by[0]),
            k => format!("\\partial^{k}_{{{}}} {entry}", by.join(" ")),
        }
    }
    fn parens(&self, s: &str) -> String {
        format!("\\left({s}\\right)")
    }
    fn mul(&self, a: &str, b: &str) -> String {
        if b.starts_with(|c: char| c.is_ascii_digit()) {
            format!("{a} \\cdot {b}")
        } else {
            format!("{a} {b}")
        }
    }
    /// A fraction; a leading minus of the numerator goes in front of it.
    fn div(&self, a: &Expr, b: &Expr) -> Expr {
        match &a.magnitude {
            Some(m) => Expr::new(format!("-\\frac{{{}}}{{{}}}", m.text, b.text), Prec::Neg),
            None => Expr::new(format!("\\frac{{{}}}{{{}}}", a.text, b.text), Prec::Atom),
        }
    }
    fn call(&self, f: &str, arg: &Expr) -> String {
        match f {
            "sqrt" => format!("\\sqrt{{{}}}", arg.text),
            _ if arg.prec == Prec::Atom => format!("\\{f} {}", arg.text),
            _ => format!("\\{f}{}", self.parens(&arg.text)),
        }
    }
    fn line(&self, lhs: &str, rhs: &str) -> String {
        format!("{lhs} &= {rhs}")
    }
    fn document(&self, lines: Vec<String>) -> String {
        format!(
            "\\begin{{aligned}}\n{}\n\\end{{aligned}}\n",
            lines.join(" \\\\\n")
        )
    }
}

/// `a + b`; a sum `b` with a leading minus continues as `a - …`.
fn plus(a: &str, b: &Expr) -> String {
    match b.text.strip_prefix('-') {
        Some(rest) if b.prec == Prec::Sum => format!("{a} - {rest}"),
        _ => format!("{a} + {}", b.text),
    }
}

/// `a - b`, parenthesising a sum `b`.
fn minus(a: &str, b: &Expr, syntax: &dyn Syntax) -> String {
    format!("{a} - {}", b.wrap(Prec::Sum, syntax))
}

/// Renders the operations in order, keeping the rendering of each temporary.
struct Printer<'a> {
    ir: &'a Ir,
    syntax: &'a dyn Syntax,
    /// Name of each named temporary.
    names: Vec<Option<String>>,
    /// Rendering of each unnamed temporary (taken by its single user).
    inline: Vec<Option<Expr>>,
}

impl Printer<'_> {
    fn render(&mut self, o: Operand) -> Expr {
        match o {
            Operand::Const(c) if c < 0.0 => {
                Expr::negative(format!("-{}", -c), Expr::new(format!("{}", -c), Prec::Atom))
            }
            Operand::Const(c) => Expr::new(format!("{c}"), Prec::Atom),
            Operand::Input(i) => Expr::new(self.syntax.var(self.ir.inputs()[i]), Prec::Atom),
            Operand::Temp(k) => match &self.names[k] {
                Some(name) => Expr::new(name.clone(), Prec::Atom),
                None => self.inline[k]
                    .take()
                    .expect("unnamed temporaries have one use"),
            },
        }
    }

    /// `a·b`, or `a/b` if `quotient`; a leading minus of `a` stays leading.
    fn product(&self, a: Expr, b: &Expr, quotient: bool) -> Expr {
        let magnitude = a.magnitude.clone().map(|m| self.product(*m, b, quotient));
        let e = if quotient {
            self.syntax.div(&a, b)
        } else {
            let text = self.syntax.mul(
                &a.wrap(Prec::Sum, self.syntax),
                &b.wrap(Prec::Neg, self.syntax),
            );
            Expr::new(text, a.prec.leading())
        };
        match magnitude {
            Some(m) if e.prec == Prec::Neg => Expr::negative(e.text, m),
            _ => e,
        }
    }

    fn op(&mut self, op: Op) -> Expr {
        let s = self.syntax;
        match op {
            Op::Add(a, b) | Op::Sub(a, b) => {
                let a = self.render(a);
                let b = self.render(b);
                let text = match (matches!(op, Op::Sub(..)), &b.magnitude) {
                    (false, Some(m)) => minus(&a.text, m, s),
                    (true, Some(m)) => plus(&a.text, m),
                    (false, None) => plus(&a.text, &b),
                    (true, None) => minus(&a.text, &b, s),
                };
                Expr::new(text, Prec::Sum)
            }
            Op::Mul(a, b) | Op::Div(a, b) => {
                let (a, b) = (self.render(a), self.render(b));
                self.product(a, &b, matches!(op, Op::Div(..)))
            }
            Op::Neg(a) => {
                let a = self.render(a);
                Expr::negative(format!("-{}", a.wrap(Prec::Neg, s)), a)
            }
            Op::Sqrt(a) => Expr::new(s.call("sqrt", &self.render(a)), Prec::Atom),
            Op::Sin(a) => Expr::new(s.call("sin", &self.render(a)), Prec::Atom),
            Op::Cos(a) => Expr::new(s.call("cos", &self.render(a)), Prec::Atom),
        }
    }

    fn print(ir: &Ir, syntax: &dyn Syntax) -> String {
        let ops = ir.ops();
        let mut uses = vec![0usize; ops.len()];
        let operands = ops.iter().flat_map(|op| op.operands());
        for o in operands.chain(ir.results().iter().copied()) {
            if let Operand::Temp(k) = o {
                uses[k] += 1;
            }
        }
        let mut generic = 0;
        let names = ops
            .iter()
            .zip(&uses)
            .map(|(op, &n)| {
                match *op {
                    Op::Sin(Operand::Input(i)) | Op::Cos(Operand::Input(i)) => {
                        let v = ir.inputs()[i];
                        v.symbol()
                            .is_angle()
                            .then(|| syntax.trig_name(matches!(op, Op::Sin(_)), v.index() + 1))
                    }
                    _ => None,
                }
                .or_else(|| {
                    (n > 1 || matches!(op, Op::Sin(_) | Op::Cos(_))).then(|| {
                        generic += 1;
                        syntax.temp(generic)
                    })
                })
            })
            .collect();
        let mut p = Printer {
            ir,
            syntax,
            names,
            inline: vec![None; ops.len()],
        };
        let mut lines = Vec::new();
        for (k, &op) in ops.iter().enumerate() {
            let e = p.op(op);
            match &p.names[k] {
                Some(name) => lines.push(syntax.line(name, &e.text)),
                None => p.inline[k] = Some(e),
            }
        }
        for block in ir.blocks() {
            let entries = block
                .shape
                .indices()
                .into_iter()
                .zip(block.values(ir.results()));
            for ((row, col), &r) in entries {
                let e = p.render(r);
                lines.push(syntax.line(&syntax.output(block.label, row, col), &e.text));
            }
        }
        syntax.document(lines)
    }
}

impl Ir {
    /// Plain text, one assignment per line (see the module documentation).
    pub fn to_text(&self) -> String {
        Printer::print(self, &Text)
    }

    /// A LaTeX `aligned` block, one assignment per line (see the module documentation).
    pub fn to_latex(&self) -> String {
        Printer::print(self, &Latex)
    }
}

#[cfg(test)]
mod tests {
    use super::super::graph::{Graph, Id};
    use super::super::ir::{Output, Shape};
    use super::super::testing::{point, recipe, vars, Q, QD, Y};
    use super::super::var::SymbolInfo;
    use super::*;
    use proptest::prelude::*;
    use std::collections::HashMap;

    /// A symbol that is not an angle, for outputs and other inputs of the tests.
    macro_rules! symbol {
        ($text:expr, $latex:expr, $sub:expr) => {
            Symbol::new(&SymbolInfo {
                text: $text,
                latex: $latex,
                latex_subscript: $sub,
                angle: false,
            })
        };
    }

    const M: Symbol = symbol!("M", "M", "");
    const C: Symbol = symbol!("C", "C", "");
    const G: Symbol = symbol!("G", "G", "");
    const TAU_REF: Symbol = symbol!("tau_ref", "\\tau", "\\mathrm{ref},");

    /// A small recursive-descent evaluator of the text notation, independent of the printer:
    /// `+ - * /` with the usual precedence, unary minus, parentheses, `sin cos sqrt`, names.
    struct Parser<'a> {
        s: &'a [u8],
        i: usize,
        env: &'a HashMap<String, f64>,
    }

    impl Parser<'_> {
        fn peek(&mut self) -> Option<u8> {
            while self.s.get(self.i) == Some(&b' ') {
                self.i += 1;
            }
            self.s.get(self.i).copied()
        }
        fn eat(&mut self, c: u8) -> bool {
            let hit = self.peek() == Some(c);
            self.i += usize::from(hit);
            hit
        }
        fn sum(&mut self) -> f64 {
            let mut v = self.term();
            loop {
                if self.eat(b'+') {
                    v += self.term();
                } else if self.eat(b'-') {
                    v -= self.term();
                } else {
                    return v;
                }
            }
        }
        fn term(&mut self) -> f64 {
            let mut v = self.unary();
            loop {
                if self.eat(b'*') {
                    v *= self.unary();
                } else if self.eat(b'/') {
                    v /= self.unary();
                } else {
                    return v;
                }
            }
        }
        fn unary(&mut self) -> f64 {
            if self.eat(b'-') {
                return -self.unary();
            }
            if self.eat(b'(') {
                let v = self.sum();
                assert!(self.eat(b')'), "unbalanced parentheses");
                return v;
            }
            let start = self.i;
            while self
                .s
                .get(self.i)
                .is_some_and(|c| c.is_ascii_alphanumeric() || *c == b'.')
            {
                self.i += 1;
            }
            let word = std::str::from_utf8(&self.s[start..self.i]).unwrap();
            if let Ok(x) = word.parse::<f64>() {
                return x;
            }
            if self.eat(b'(') {
                let v = self.sum();
                assert!(self.eat(b')'), "unbalanced call");
                return match word {
                    "sin" => v.sin(),
                    "cos" => v.cos(),
                    "sqrt" => v.sqrt(),
                    _ => panic!("unknown function {word}"),
                };
            }
            *self
                .env
                .get(word)
                .unwrap_or_else(|| panic!("unknown name {word:?}"))
        }
    }

    /// Evaluate printed text line by line; returns the environment of all assigned names.
    fn run_text(text: &str, mut env: HashMap<String, f64>) -> HashMap<String, f64> {
        for line in text.lines() {
            let (lhs, rhs) = line.split_once(" = ").expect("assignment");
            let mut p = Parser {
                s: rhs.as_bytes(),
                i: 0,
                env: &env,
            };
            let v = p.sum();
            assert_eq!(p.peek(), None, "trailing input in {rhs:?}");
            env.insert(lhs.to_string(), v);
        }
        env
    }

    /// One single-entry vector block per (symbol, node), e.g. `M[1]`.
    fn ir_of(g: &Graph, outs: &[(Label, Shape, Vec<Id>)]) -> Ir {
        let outputs: Vec<Output> = outs
            .iter()
            .map(|(label, shape, nodes)| Output {
                label: *label,
                shape: *shape,
                nodes: nodes.clone(),
            })
            .collect();
        Ir::lower(g, &outputs)
    }

    proptest! {
        #![proptest_config(crate::proptest_config())]

        /// The printed text, read back by an independent parser, evaluates to the tape's values:
        /// the parentheses are right and every intermediate is defined before use.
        #[test]
        fn text_reads_back_to_the_same_values(
            rs in prop::collection::vec(recipe(), 1..4),
            x in prop::array::uniform3(-2.0..2.0f64),
        ) {
            let mut g = Graph::new();
            let nodes: Vec<Id> = rs.iter().map(|r| r.build(&mut g)).collect();
            let ir = ir_of(&g, &[(Label::of(Y), Shape::Vector(nodes.len()), nodes.clone())]);
            let text = ir.to_text();
            let env = vars().iter().zip(x).map(|(&v, x)| (Text.var(v), x)).collect();
            let env = run_text(&text, env);
            for (i, want) in ir.eval_with(point(x)).into_iter().enumerate() {
                let name = Text.output(Label::of(Y), i, None);
                let got = env[&name];
                prop_assert!((got - want).abs() <= 1e-9 * (1.0 + want.abs()) || (got.is_nan() && want.is_nan()),
                    "{name}: {got} vs {want} in\n{text}");
            }
            prop_assert!(!text.contains("--") && !text.contains("+ -"), "doubled signs in\n{text}");
        }
    }

    /// A two-link arm's mass matrix entries, the shape of controller.md §9.
    fn two_link(g: &mut Graph) -> Ir {
        let q2 = g.var(Q.at(1));
        let qd1 = g.var(QD.at(0));
        let c2 = g.cos(q2);
        let s2 = g.sin(q2);
        let p1 = g.constant(3.5);
        let p3 = g.constant(0.25);
        let two_p3_c2 = {
            let k = g.constant(0.5);
            g.mul(k, c2)
        };
        let m11 = g.add(p1, two_p3_c2);
        let p3c2 = g.mul(p3, c2);
        let m12 = g.add(p3, p3c2);
        let h = g.mul(p3, s2);
        let c12 = {
            let hq = g.mul(h, qd1);
            g.neg(hq)
        };
        let num = g.sub(m11, m12);
        let quot = g.div(c12, num);
        let sum = g.add(qd1, s2);
        let g1 = g.mul(sum, c2);
        let zero = g.zero();
        ir_of(
            g,
            &[
                (Label::of(M), Shape::Symmetric(2), vec![m11, m12, zero]),
                (
                    Label::of(C),
                    Shape::Matrix { rows: 1, cols: 2 },
                    vec![zero, c12],
                ),
                (Label::of(TAU_REF), Shape::Vector(1), vec![quot]),
                (Label::of(G), Shape::Vector(1), vec![g1]),
            ],
        )
    }

    #[test]
    fn text_of_a_two_link_arm() {
        let mut g = Graph::new();
        let ir = two_link(&mut g);
        let want = "\
c2 = cos(q2)
s2 = sin(q2)
t1 = 3.5 + 0.5*c2
t2 = 0.25 + 0.25*c2
t3 = qd1*s2
M[1][1] = t1
M[2][1] = t2
M[2][2] = 0
C[1][1] = 0
C[1][2] = -0.25*t3
tau_ref[1] = -0.25*t3/(t1 - t2)
G[1] = c2*(qd1 + s2)
";
        assert_eq!(ir.to_text(), want);
    }

    #[test]
    fn latex_of_a_two_link_arm() {
        let mut g = Graph::new();
        let ir = two_link(&mut g);
        let want = "\
\\begin{aligned}
c_{2} &= \\cos q_{2} \\\\
s_{2} &= \\sin q_{2} \\\\
t_{1} &= 3.5 + 0.5 c_{2} \\\\
t_{2} &= 0.25 + 0.25 c_{2} \\\\
t_{3} &= \\dot q_{1} s_{2} \\\\
M_{1,1} &= t_{1} \\\\
M_{2,1} &= t_{2} \\\\
M_{2,2} &= 0 \\\\
C_{1,1} &= 0 \\\\
C_{1,2} &= -0.25 t_{3} \\\\
\\tau_{\\mathrm{ref},1} &= -0.25 \\frac{t_{3}}{t_{1} - t_{2}} \\\\
G_{1} &= c_{2} \\left(\\dot q_{1} + s_{2}\\right)
\\end{aligned}
";
        assert_eq!(ir.to_latex(), want);
    }

    #[test]
    fn latex_names_and_inputs() {
        let l = Latex;
        assert_eq!(l.output(Label::of(M), 0, Some(1)), "M_{1,2}");
        assert_eq!(l.output(Label::of(G), 2, None), "G_{3}");
        assert_eq!(
            l.output(Label::of(TAU_REF), 2, None),
            "\\tau_{\\mathrm{ref},3}"
        );
        let dm = Label::derivative(M, Q.at(2));
        assert_eq!(l.output(dm, 0, Some(1)), "\\partial_{q_{3}} M_{1,2}");
        assert_eq!(Text.output(dm, 0, Some(1)), "dM/dq3[1][2]");
        let d2m = Label::second_derivative(M, Q.at(1), Q.at(2));
        assert_eq!(Text.output(d2m, 1, Some(0)), "d2M/dq2dq3[2][1]");
        assert_eq!(
            l.output(d2m, 1, Some(0)),
            "\\partial^2_{q_{2} q_{3}} M_{2,1}"
        );
        let qdr = symbol!("qdr", "\\dot q", "r,");
        let tau_hat = symbol!("tauhat", "\\hat\\tau", "d,");
        assert_eq!(l.var(qdr.at(0)), "\\dot q_{r,1}");
        assert_eq!(l.var(tau_hat.at(2)), "\\hat\\tau_{d,3}");
        assert_eq!(Text.var(tau_hat.at(2)), "tauhat3");
    }

    #[test]
    fn subtraction_of_negative_terms_reads_naturally() {
        let mut g = Graph::new();
        let (a, b) = (g.var(Q.at(0)), g.var(Q.at(1)));
        let m3 = g.constant(-3.0);
        let t = g.mul(m3, b);
        let f = g.add(a, t);
        let h = g.add(a, m3);
        let nb = g.neg(b);
        let k = g.sub(a, nb);
        let ir = ir_of(&g, &[(Label::of(Y), Shape::Vector(3), vec![f, h, k])]);
        assert_eq!(
            ir.to_text(),
            "y[1] = q1 - 3*q2\ny[2] = -3 + q1\ny[3] = q1 + q2\n"
        );
    }
}

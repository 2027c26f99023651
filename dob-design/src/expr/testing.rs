//! Test helpers shared by the expression modules: direct recursive evaluation of the graph
//! (independent of the tape) and random expression trees for property tests.

use super::graph::{Graph, Id, Node};
use super::ir::{Ir, Label, Output, Shape};
use super::var::{Symbol, SymbolInfo, Var};
use proptest::prelude::*;

/// Joint positions of the tests (an angle: printers name sin q_i and cos q_i `s_i`, `c_i`).
pub(crate) const Q: Symbol = Symbol::new(&SymbolInfo {
    text: "q",
    latex: "q",
    latex_subscript: "",
    angle: true,
});

/// Joint velocities of the tests.
pub(crate) const QD: Symbol = Symbol::new(&SymbolInfo {
    text: "qd",
    latex: "\\dot q",
    latex_subscript: "",
    angle: false,
});

/// The output quantity of the tests.
pub(crate) const Y: Symbol = Symbol::new(&SymbolInfo {
    text: "y",
    latex: "y",
    latex_subscript: "",
    angle: false,
});

/// `outs` lowered as the one vector block `y`.
pub(crate) fn vector_ir(g: &Graph, outs: &[Id]) -> Ir {
    Ir::lower(
        g,
        &[Output {
            label: Label::of(Y),
            shape: Shape::Vector(outs.len()),
            nodes: outs.to_vec(),
        }],
    )
}

/// Direct recursive evaluation of a node, independent of the tape.
pub(crate) fn eval_node(g: &Graph, id: Id, input: &dyn Fn(Var) -> f64) -> f64 {
    match *g.node(id) {
        Node::Const(bits) => f64::from_bits(bits),
        Node::Var(v) => input(v),
        Node::Sin(x) => libm::sin(eval_node(g, x, input)),
        Node::Cos(x) => libm::cos(eval_node(g, x, input)),
        Node::Add(a, b) => eval_node(g, a, input) + eval_node(g, b, input),
        Node::Mul(a, b) => eval_node(g, a, input) * eval_node(g, b, input),
        Node::Neg(a) => -eval_node(g, a, input),
        Node::Div(a, b) => eval_node(g, a, input) / eval_node(g, b, input),
        Node::Sqrt(a) => eval_node(g, a, input).sqrt(),
    }
}

/// A random expression tree over q_0, q_1, q̇_0, described as a recipe so that proptest can
/// shrink it; division and sqrt are guarded to stay away from their singularities.
#[derive(Clone, Debug)]
pub(crate) enum Recipe {
    Var(usize),
    Const(f64),
    Sin(Box<Recipe>),
    Cos(Box<Recipe>),
    Add(Box<Recipe>, Box<Recipe>),
    Sub(Box<Recipe>, Box<Recipe>),
    Mul(Box<Recipe>, Box<Recipe>),
    Neg(Box<Recipe>),
    /// a / (1.5 + sin b): the denominator stays in [0.5, 2.5].
    Div(Box<Recipe>, Box<Recipe>),
    /// √(1 + a²).
    Sqrt(Box<Recipe>),
}

pub(crate) fn vars() -> [Var; 3] {
    [Q.at(0), Q.at(1), QD.at(0)]
}

/// Random expression trees of depth up to 6.
pub(crate) fn recipe() -> impl Strategy<Value = Recipe> {
    let leaf = prop_oneof![
        (0..3usize).prop_map(Recipe::Var),
        prop_oneof![Just(0.0), Just(1.0), Just(-1.0), -3.0..3.0f64].prop_map(Recipe::Const),
    ];
    leaf.prop_recursive(6, 48, 2, |inner| {
        let b = || inner.clone().prop_map(Box::new);
        prop_oneof![
            b().prop_map(Recipe::Sin),
            b().prop_map(Recipe::Cos),
            (b(), b()).prop_map(|(x, y)| Recipe::Add(x, y)),
            (b(), b()).prop_map(|(x, y)| Recipe::Sub(x, y)),
            (b(), b()).prop_map(|(x, y)| Recipe::Mul(x, y)),
            b().prop_map(Recipe::Neg),
            (b(), b()).prop_map(|(x, y)| Recipe::Div(x, y)),
            b().prop_map(Recipe::Sqrt),
        ]
    })
}

impl Recipe {
    /// The expression in `g`.
    pub(crate) fn build(&self, g: &mut Graph) -> Id {
        match self {
            Recipe::Var(i) => g.var(vars()[*i]),
            Recipe::Const(c) => g.constant(*c),
            Recipe::Sin(a) => {
                let a = a.build(g);
                g.sin(a)
            }
            Recipe::Cos(a) => {
                let a = a.build(g);
                g.cos(a)
            }
            Recipe::Neg(a) => {
                let a = a.build(g);
                g.neg(a)
            }
            Recipe::Sqrt(a) => {
                let a = a.build(g);
                let sq = g.mul(a, a);
                let one = g.one();
                let s = g.add(one, sq);
                g.sqrt(s)
            }
            Recipe::Add(a, b) | Recipe::Sub(a, b) | Recipe::Mul(a, b) | Recipe::Div(a, b) => {
                let (a, b) = (a.build(g), b.build(g));
                match self {
                    Recipe::Add(..) => g.add(a, b),
                    Recipe::Sub(..) => g.sub(a, b),
                    Recipe::Mul(..) => g.mul(a, b),
                    _ => {
                        let c = g.constant(1.5);
                        let s = g.sin(b);
                        let den = g.add(c, s);
                        g.div(a, den)
                    }
                }
            }
        }
    }
}

/// The input assignment giving `vars()[i]` the value `x[i]` (and every other input 0).
pub(crate) fn point(x: [f64; 3]) -> impl Fn(Var) -> f64 {
    move |v| vars().iter().position(|&w| w == v).map_or(0.0, |i| x[i])
}

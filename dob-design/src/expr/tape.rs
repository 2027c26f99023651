//! The one lowered form of a closed form (issue 3 §1): an ordered list of assignments
//! `t_k = op(a, b)` whose operands are constants, inputs or earlier temporaries, with named
//! outputs. Every backend consumes it: the f64 evaluator, the interval evaluator, the
//! operation counts, the printers, and later the Rust emitter.
//!
//! Lowering keeps the nodes needed by the outputs, in id order (topological). Constants and
//! inputs become operands, not operations. A sum with a negated operand, `a + (−b)`, lowers to
//! one subtraction `a − b`; the negation itself is emitted only if something else still uses it.

use super::graph::{Graph, Id, Node, Var};
use super::interval::Interval;
use super::program::Program;
use std::collections::HashMap;

/// An operand of an [`Op`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Operand {
    /// A constant.
    Const(f64),
    /// Input number `i`, i.e. `Tape::inputs()[i]`.
    Input(usize),
    /// The result of operation number `k`, i.e. `Tape::ops()[k]`.
    Temp(usize),
}

/// One assignment of the tape; operation number `k` defines temporary `t_k`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Op {
    /// a + b.
    Add(Operand, Operand),
    /// a − b.
    Sub(Operand, Operand),
    /// a · b.
    Mul(Operand, Operand),
    /// a / b.
    Div(Operand, Operand),
    /// −a.
    Neg(Operand),
    /// √a.
    Sqrt(Operand),
    /// sin a.
    Sin(Operand),
    /// cos a.
    Cos(Operand),
}

impl Op {
    /// The operands, in order.
    pub fn operands(&self) -> impl Iterator<Item = Operand> {
        let (a, b) = match *self {
            Op::Add(a, b) | Op::Sub(a, b) | Op::Mul(a, b) | Op::Div(a, b) => (a, Some(b)),
            Op::Neg(a) | Op::Sqrt(a) | Op::Sin(a) | Op::Cos(a) => (a, None),
        };
        std::iter::once(a).chain(b)
    }
}

/// The lowered closed form. See the module documentation.
#[derive(Clone, Debug)]
pub struct Tape {
    inputs: Vec<Var>,
    ops: Vec<Op>,
    names: Vec<String>,
    results: Vec<Operand>,
    program: Program,
}

/// A node as it is lowered: a graph node, or a sum with a negated operand turned into a
/// subtraction of the negation's argument.
#[derive(Clone, Copy)]
enum Lowered {
    Node(Node),
    Sub(Id, Id),
}

impl Tape {
    /// Lower the nodes needed by `outputs` (name, node) into a tape.
    pub fn new(graph: &Graph, outputs: &[(String, Id)]) -> Tape {
        let top = outputs
            .iter()
            .map(|&(_, id)| id.index() + 1)
            .max()
            .unwrap_or(0);
        let lowered: Vec<Lowered> = (0..top)
            .map(|i| {
                let node = *graph.node(Id::from_index(i));
                let negated = |x: Id| match *graph.node(x) {
                    Node::Neg(y) => Some(y),
                    _ => None,
                };
                match node {
                    Node::Add(a, b) => match (negated(a), negated(b)) {
                        (_, Some(y)) => Lowered::Sub(a, y),
                        (Some(y), None) => Lowered::Sub(b, y),
                        (None, None) => Lowered::Node(node),
                    },
                    _ => Lowered::Node(node),
                }
            })
            .collect();
        // Needed nodes, by a sweep from the outputs downwards (parents have larger ids).
        let mut needed = vec![false; top];
        for &(_, id) in outputs {
            needed[id.index()] = true;
        }
        for i in (0..top).rev() {
            if needed[i] {
                let kids: Vec<Id> = match lowered[i] {
                    Lowered::Sub(a, b) => vec![a, b],
                    Lowered::Node(_) => graph.children(Id::from_index(i)).collect(),
                };
                for k in kids {
                    needed[k.index()] = true;
                }
            }
        }
        let mut inputs: Vec<Var> = (0..top)
            .filter(|&i| needed[i])
            .filter_map(|i| match lowered[i] {
                Lowered::Node(Node::Var(v)) => Some(v),
                _ => None,
            })
            .collect();
        inputs.sort();
        let slot: HashMap<Var, usize> = inputs.iter().enumerate().map(|(i, &v)| (v, i)).collect();
        let mut ops = Vec::new();
        let mut operand: Vec<Option<Operand>> = vec![None; top];
        for i in (0..top).filter(|&i| needed[i]) {
            let o = |id: Id| operand[id.index()].expect("children are lowered before parents");
            let op = match lowered[i] {
                Lowered::Sub(a, b) => Op::Sub(o(a), o(b)),
                Lowered::Node(node) => match node {
                    Node::Const(bits) => {
                        operand[i] = Some(Operand::Const(f64::from_bits(bits)));
                        continue;
                    }
                    Node::Var(v) => {
                        operand[i] = Some(Operand::Input(slot[&v]));
                        continue;
                    }
                    Node::Sin(a) => Op::Sin(o(a)),
                    Node::Cos(a) => Op::Cos(o(a)),
                    Node::Add(a, b) => Op::Add(o(a), o(b)),
                    Node::Mul(a, b) => Op::Mul(o(a), o(b)),
                    Node::Neg(a) => Op::Neg(o(a)),
                    Node::Div(a, b) => Op::Div(o(a), o(b)),
                    Node::Sqrt(a) => Op::Sqrt(o(a)),
                },
            };
            operand[i] = Some(Operand::Temp(ops.len()));
            ops.push(op);
        }
        let results: Vec<Operand> = outputs
            .iter()
            .map(|&(_, id)| operand[id.index()].expect("outputs are lowered"))
            .collect();
        Tape {
            program: Program::new(inputs.len(), &ops, &results),
            inputs,
            ops,
            names: outputs.iter().map(|(name, _)| name.clone()).collect(),
            results,
        }
    }

    /// The distinct inputs used, sorted; [`Operand::Input`] indexes this slice.
    pub fn inputs(&self) -> &[Var] {
        &self.inputs
    }

    /// The output names, in the order given to [`Tape::new`].
    pub fn outputs(&self) -> &[String] {
        &self.names
    }

    /// The value of each output, in the order of [`Tape::outputs`].
    pub fn results(&self) -> &[Operand] {
        &self.results
    }

    /// The assignments; operation `k` defines temporary `t_k`.
    pub fn ops(&self) -> &[Op] {
        &self.ops
    }

    /// Evaluate in f64 with `input` giving the value of each input; one value per output.
    pub fn eval(&self, input: &dyn Fn(Var) -> f64) -> Vec<f64> {
        let x: Vec<f64> = self.inputs.iter().map(|&v| input(v)).collect();
        let mut out = vec![0.0; self.results.len()];
        self.program.run(&x, &mut Vec::new(), &mut out);
        out
    }

    /// Evaluate in f64, the fast path: `input[i]` is the value of `inputs()[i]`, `out` gets one
    /// value per output. No allocation once `scratch` has grown to the number of constants,
    /// inputs and operations.
    ///
    /// # Panics
    /// If `input` or `out` has the wrong length (a bug of the caller).
    pub fn eval_into(&self, input: &[f64], scratch: &mut Vec<f64>, out: &mut [f64]) {
        self.program.run(input, scratch, out);
    }

    /// Evaluate in outward-rounded interval arithmetic: the result encloses the value of each
    /// output for every input point in the given intervals.
    pub fn eval_interval(&self, input: &dyn Fn(Var) -> Interval) -> Vec<Interval> {
        let x: Vec<Interval> = self.inputs.iter().map(|&v| input(v)).collect();
        let mut temps: Vec<Interval> = Vec::with_capacity(self.ops.len());
        let get = |o: Operand, temps: &[Interval]| match o {
            Operand::Const(c) => Interval::point(c),
            Operand::Input(i) => x[i],
            Operand::Temp(k) => temps[k],
        };
        for op in &self.ops {
            let v = match *op {
                Op::Add(a, b) => get(a, &temps) + get(b, &temps),
                Op::Sub(a, b) => get(a, &temps) - get(b, &temps),
                Op::Mul(a, b) => get(a, &temps) * get(b, &temps),
                Op::Div(a, b) => get(a, &temps) / get(b, &temps),
                Op::Neg(a) => -get(a, &temps),
                Op::Sqrt(a) => get(a, &temps).sqrt(),
                Op::Sin(a) => get(a, &temps).sin(),
                Op::Cos(a) => get(a, &temps).cos(),
            };
            temps.push(v);
        }
        self.results.iter().map(|&r| get(r, &temps)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::super::testing::{eval_node, point, recipe, VARS};
    use super::*;
    use proptest::prelude::*;

    fn tape_of(g: &Graph, outs: &[Id]) -> Tape {
        let named: Vec<(String, Id)> = outs
            .iter()
            .enumerate()
            .map(|(i, &id)| (format!("y{i}"), id))
            .collect();
        Tape::new(g, &named)
    }

    proptest! {
        /// Tape evaluation (both entry points) equals direct recursive evaluation of the graph,
        /// bit for bit: both perform the same f64 operations.
        #[test]
        fn tape_matches_graph(rs in prop::collection::vec(recipe(), 1..4), x in prop::array::uniform3(-2.0..2.0f64)) {
            let mut g = Graph::new();
            let outs: Vec<Id> = rs.iter().map(|r| r.build(&mut g)).collect();
            let tape = tape_of(&g, &outs);
            let want: Vec<f64> = outs.iter().map(|&f| eval_node(&g, f, &point(x))).collect();
            let got = tape.eval(&point(x));
            let slots: Vec<f64> = tape.inputs().iter().map(|&v| point(x)(v)).collect();
            let mut fast = vec![0.0; outs.len()];
            tape.eval_into(&slots, &mut Vec::new(), &mut fast);
            for ((w, g1), g2) in want.iter().zip(&got).zip(&fast) {
                prop_assert!(w.to_bits() == g1.to_bits() || (w.is_nan() && g1.is_nan()), "{w} vs {g1}");
                prop_assert!(g1.to_bits() == g2.to_bits() || (g1.is_nan() && g2.is_nan()));
            }
        }

        /// Interval evaluation of a composite tape encloses point evaluations inside the boxes.
        #[test]
        fn interval_tape_encloses_points(
            r in recipe(),
            lo in prop::array::uniform3(-2.0..2.0f64),
            w in prop::array::uniform3(0.0..1.5f64),
            t in prop::collection::vec(prop::array::uniform3(0.0..=1.0f64), 4),
        ) {
            let mut g = Graph::new();
            let f = r.build(&mut g);
            let tape = tape_of(&g, &[f]);
            let boxes = |v: Var| VARS.iter().position(|&u| u == v)
                .map_or(Interval::point(0.0), |i| Interval::new(lo[i], lo[i] + w[i]));
            let enclosure = tape.eval_interval(&boxes)[0];
            for t in t {
                let x: [f64; 3] = std::array::from_fn(|i| (lo[i] + t[i] * w[i]).min(lo[i] + w[i]));
                let v = tape.eval(&point(x))[0];
                prop_assert!(enclosure.contains(v), "{v} outside {enclosure:?} for {r:?}");
            }
        }
    }

    #[test]
    fn subtraction_lowers_to_one_op() {
        let mut g = Graph::new();
        let (a, b) = (g.var(Var::Q(0)), g.var(Var::Q(1)));
        let d = g.sub(a, b);
        let t = tape_of(&g, &[d]);
        assert_eq!(t.ops(), &[Op::Sub(Operand::Input(0), Operand::Input(1))]);
        // −a + b also becomes one subtraction, b − a.
        let na = g.neg(a);
        let e = g.add(na, b);
        let t = tape_of(&g, &[e]);
        assert_eq!(t.ops(), &[Op::Sub(Operand::Input(1), Operand::Input(0))]);
        // A negation with another use stays, once, and the sum still lowers to a subtraction.
        let t = tape_of(&g, &[e, na]);
        assert_eq!(
            t.ops(),
            &[
                Op::Neg(Operand::Input(0)),
                Op::Sub(Operand::Input(1), Operand::Input(0))
            ]
        );
        assert_eq!(t.results(), &[Operand::Temp(1), Operand::Temp(0)]);
        assert_eq!(
            t.eval(&|v| if v == Var::Q(0) { 2.0 } else { 0.5 }),
            vec![-1.5, -2.0]
        );
    }

    #[test]
    fn constants_and_inputs_are_operands() {
        let mut g = Graph::new();
        let q = g.var(Var::Qd(3));
        let c = g.constant(2.5);
        let t = tape_of(&g, &[q, c]);
        assert!(t.ops().is_empty());
        assert_eq!(t.inputs(), &[Var::Qd(3)]);
        assert_eq!(t.results(), &[Operand::Input(0), Operand::Const(2.5)]);
        assert_eq!(t.eval(&|_| 7.0), vec![7.0, 2.5]);
    }

    #[test]
    fn only_needed_nodes_are_lowered_and_inputs_sorted() {
        let mut g = Graph::new();
        let (x, y, z) = (g.var(Var::Tau(0)), g.var(Var::Q(2)), g.var(Var::Q(0)));
        let _unused = g.sin(x);
        let s = g.add(y, z);
        let p = g.mul(s, x);
        let t = tape_of(&g, &[p, s]);
        assert_eq!(t.inputs(), &[Var::Q(0), Var::Q(2), Var::Tau(0)]);
        assert_eq!(
            t.ops().len(),
            2,
            "shared sum lowered once, unused sin dropped"
        );
        assert_eq!(t.outputs(), &["y0".to_string(), "y1".to_string()]);
    }

    #[test]
    fn eval_into_reuses_scratch() {
        let mut g = Graph::new();
        let x = g.var(Var::Q(0));
        let c = g.cos(x);
        let s = g.sin(x);
        let f = g.mul(c, s);
        let t = tape_of(&g, &[f]);
        let mut scratch = Vec::new();
        let mut out = [0.0];
        t.eval_into(&[0.3], &mut scratch, &mut out);
        let cap = scratch.capacity();
        t.eval_into(&[0.4], &mut scratch, &mut out);
        assert_eq!(scratch.capacity(), cap);
        assert_eq!(out[0], 0.4f64.cos() * 0.4f64.sin());
    }
}

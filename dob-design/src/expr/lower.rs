//! Lowering: the nodes of a [`Graph`] needed by some outputs become an [`Ir`].
//!
//! Lowering keeps the nodes the outputs need, in id order (which is topological). Constants and
//! inputs become operands, not operations. A sum with a negated operand, `a + (−b)`, lowers to
//! one subtraction `a − b`; the negation itself is emitted only if something else still uses
//! it. Inputs are numbered in sorted order, so the same outputs always give the same `Ir`.

use super::graph::{Graph, Id, Node};
use super::ir::{Block, Ir, Output};
use super::ops::{Op, Operand};
use super::var::Var;
use std::collections::HashMap;

/// A node as it is lowered: a graph node, or a sum with a negated operand turned into a
/// subtraction of the negation's argument.
#[derive(Clone, Copy)]
enum Lowered {
    Node(Node),
    Sub(Id, Id),
}

impl Ir {
    /// Lowers the nodes needed by `outputs` into one straight-line form whose blocks are the
    /// outputs, in order.
    ///
    /// # Panics
    /// If an output's node count differs from its shape's length (a bug of the caller).
    pub fn lower(graph: &Graph, outputs: &[Output]) -> Ir {
        for out in outputs {
            assert_eq!(
                out.nodes.len(),
                out.shape.len(),
                "output {:?}: {} nodes for shape {:?}",
                out.label,
                out.nodes.len(),
                out.shape
            );
        }
        let roots: Vec<Id> = outputs
            .iter()
            .flat_map(|o| o.nodes.iter().copied())
            .collect();
        let top = roots.iter().map(|id| id.index() + 1).max().unwrap_or(0);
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
        for &id in &roots {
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
        let mut sections: Vec<Option<u32>> = Vec::new();
        let mut section_names: Vec<String> = Vec::new();
        let mut section_numbers: HashMap<&str, u32> = HashMap::new();
        let mut provenance: HashMap<u64, String> = HashMap::new();
        let mut operand: Vec<Option<Operand>> = vec![None; top];
        for i in (0..top).filter(|&i| needed[i]) {
            let o = |id: Id| operand[id.index()].expect("children are lowered before parents");
            let op = match lowered[i] {
                Lowered::Sub(a, b) => Op::Sub(o(a), o(b)),
                Lowered::Node(node) => match node {
                    Node::Const(bits) => {
                        operand[i] = Some(Operand::Const(f64::from_bits(bits)));
                        if let Some(origin) = graph.provenance(Id::from_index(i)) {
                            provenance.insert(bits, origin);
                        }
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
            sections.push(graph.section(Id::from_index(i)).map(|name| {
                *section_numbers.entry(name).or_insert_with(|| {
                    section_names.push(name.to_string());
                    (section_names.len() - 1) as u32
                })
            }));
        }
        let results: Vec<Operand> = roots
            .iter()
            .map(|id| operand[id.index()].expect("outputs are lowered"))
            .collect();
        let mut start = 0;
        let blocks = outputs
            .iter()
            .map(|out| {
                let block = Block {
                    label: out.label,
                    shape: out.shape,
                    start,
                };
                start += out.shape.len();
                block
            })
            .collect();
        Ir {
            inputs,
            ops,
            results,
            blocks,
            sections,
            section_names,
            provenance,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::ir::{Label, Shape};
    use super::super::testing::{vector_ir, Q, QD, Y};
    use super::super::var::{Symbol, SymbolInfo};
    use super::*;

    const TAU: Symbol = Symbol::new(&SymbolInfo {
        text: "tau",
        latex: "\\tau",
        latex_subscript: "",
        angle: false,
    });

    #[test]
    fn subtraction_lowers_to_one_op() {
        let mut g = Graph::new();
        let (a, b) = (g.var(Q.at(0)), g.var(Q.at(1)));
        let d = g.sub(a, b);
        let ir = vector_ir(&g, &[d]);
        assert_eq!(ir.ops(), &[Op::Sub(Operand::Input(0), Operand::Input(1))]);
        // −a + b also becomes one subtraction, b − a.
        let na = g.neg(a);
        let e = g.add(na, b);
        let ir = vector_ir(&g, &[e]);
        assert_eq!(ir.ops(), &[Op::Sub(Operand::Input(1), Operand::Input(0))]);
        // A negation with another use stays, once, and the sum still lowers to a subtraction.
        let ir = vector_ir(&g, &[e, na]);
        assert_eq!(
            ir.ops(),
            &[
                Op::Neg(Operand::Input(0)),
                Op::Sub(Operand::Input(1), Operand::Input(0))
            ]
        );
        assert_eq!(ir.results(), &[Operand::Temp(1), Operand::Temp(0)]);
        let values = ir.eval_with(|v| if v == Q.at(0) { 2.0 } else { 0.5 });
        assert_eq!(values, vec![-1.5, -2.0]);
    }

    #[test]
    fn constants_and_inputs_are_operands() {
        let mut g = Graph::new();
        let q = g.var(QD.at(3));
        let c = g.constant(2.5);
        let ir = vector_ir(&g, &[q, c]);
        assert!(ir.ops().is_empty());
        assert_eq!(ir.inputs(), &[QD.at(3)]);
        assert_eq!(ir.results(), &[Operand::Input(0), Operand::Const(2.5)]);
        assert_eq!(ir.eval_with(|_| 7.0), vec![7.0, 2.5]);
    }

    #[test]
    fn only_needed_nodes_are_lowered_and_inputs_sorted() {
        let mut g = Graph::new();
        let (x, y, z) = (g.var(TAU.at(0)), g.var(Q.at(2)), g.var(Q.at(0)));
        let _unused = g.sin(x);
        let s = g.add(y, z);
        let p = g.mul(s, x);
        let ir = vector_ir(&g, &[p, s]);
        assert_eq!(ir.inputs(), &[Q.at(0), Q.at(2), TAU.at(0)]);
        assert_eq!(
            ir.ops().len(),
            2,
            "shared sum lowered once, unused sin dropped"
        );
    }

    #[test]
    fn blocks_are_laid_out_in_request_order_and_unpack_by_label() {
        let mut g = Graph::new();
        let (a, b) = (g.var(Q.at(0)), g.var(Q.at(1)));
        let ab = g.mul(a, b);
        let m = Symbol::new(&SymbolInfo {
            text: "M",
            latex: "M",
            latex_subscript: "",
            angle: false,
        });
        let ir = Ir::lower(
            &g,
            &[
                Output {
                    label: Label::of(Y),
                    shape: Shape::Vector(2),
                    nodes: vec![b, a],
                },
                Output {
                    label: Label::of(m),
                    shape: Shape::Symmetric(2),
                    nodes: vec![a, ab, b],
                },
            ],
        );
        let values = ir.eval_with(|v| if v == Q.at(0) { 2.0 } else { 3.0 });
        let y = ir.block(Label::of(Y)).expect("y block").vector(&values);
        assert_eq!(y.as_slice(), &[3.0, 2.0]);
        let mm = ir.block(Label::of(m)).expect("M block").matrix(&values);
        assert_eq!(
            mm,
            nalgebra::DMatrix::from_row_slice(2, 2, &[2.0, 6.0, 6.0, 3.0])
        );
        assert!(ir.block(Label::derivative(m, Q.at(0))).is_none());
    }
}

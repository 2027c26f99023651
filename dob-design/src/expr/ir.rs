//! The lowered form shared by every backend: straight-line code over [`Op`]s with structured
//! outputs.
//!
//! An [`Ir`] is an ordered list of assignments `t_k = op(a, b)` whose operands are constants,
//! inputs ([`Ir::inputs`]) or earlier temporaries, and a list of results grouped into
//! [`Block`]s: each block is one quantity (M, C, ∂M/∂q_3, …) with its [`Shape`], so that
//! callers unpack matrices and vectors by label and index, never by parsing names. Every
//! backend reads this one form: the evaluator generic over a value [`Domain`](super::Domain)
//! (f64, intervals, centred forms), the compiled f64 [`Program`](super::Program) (built only
//! when asked for), the operation counts, the printers and the Rust emitter.

use super::ops::{Op, Operand};
use super::var::{Symbol, Var};
use nalgebra::{DMatrix, DVector, Scalar};
use std::collections::HashMap;

/// What a block of outputs holds: a quantity, or one of its partial derivatives
/// (`∂M/∂q_3` is `Label { symbol: M, wrt: Derivative::First(q_3) }`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Label {
    pub symbol: Symbol,
    pub wrt: Derivative,
}

/// Which partial derivative of a quantity a block holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Derivative {
    /// The quantity itself.
    None,
    /// ∂/∂v.
    First(Var),
    /// ∂²/∂u∂v.
    Second(Var, Var),
}

impl Derivative {
    /// The inputs differentiated by, in order.
    pub fn inputs(self) -> Vec<Var> {
        match self {
            Derivative::None => vec![],
            Derivative::First(v) => vec![v],
            Derivative::Second(u, v) => vec![u, v],
        }
    }
}

impl Label {
    /// The quantity itself.
    pub fn of(symbol: Symbol) -> Label {
        Label {
            symbol,
            wrt: Derivative::None,
        }
    }

    /// Its partial derivative with respect to `v`.
    pub fn derivative(symbol: Symbol, v: Var) -> Label {
        Label {
            symbol,
            wrt: Derivative::First(v),
        }
    }

    /// Its second partial derivative with respect to `u` and `v`.
    pub fn second_derivative(symbol: Symbol, u: Var, v: Var) -> Label {
        Label {
            symbol,
            wrt: Derivative::Second(u, v),
        }
    }
}

/// How the entries of a block are laid out in [`Ir::results`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    /// `n` entries, by index.
    Vector(usize),
    /// A general matrix, row by row.
    Matrix { rows: usize, cols: usize },
    /// A symmetric `n × n` matrix: its lower triangle row by row, (0,0), (1,0), (1,1), (2,0), …;
    /// entry (i, j) stands for (j, i) too.
    Symmetric(usize),
}

impl Shape {
    /// Number of entries stored.
    pub fn len(self) -> usize {
        match self {
            Shape::Vector(n) => n,
            Shape::Matrix { rows, cols } => rows * cols,
            Shape::Symmetric(n) => n * (n + 1) / 2,
        }
    }

    /// Whether the shape stores no entries.
    pub fn is_empty(self) -> bool {
        self.len() == 0
    }

    /// The (row, column) of each stored entry in storage order; vectors have column `None`.
    pub fn indices(self) -> Vec<(usize, Option<usize>)> {
        match self {
            Shape::Vector(n) => (0..n).map(|i| (i, None)).collect(),
            Shape::Matrix { rows, cols } => (0..rows)
                .flat_map(|i| (0..cols).map(move |j| (i, Some(j))))
                .collect(),
            Shape::Symmetric(n) => (0..n)
                .flat_map(|i| (0..=i).map(move |j| (i, Some(j))))
                .collect(),
        }
    }

    /// Storage position of matrix entry (i, j) (either triangle for [`Shape::Symmetric`]).
    ///
    /// # Panics
    /// For a vector shape or an index out of range (a bug of the caller).
    pub fn position(self, i: usize, j: usize) -> usize {
        match self {
            Shape::Matrix { rows, cols } => {
                assert!(
                    i < rows && j < cols,
                    "entry ({i}, {j}) outside {rows}×{cols}"
                );
                i * cols + j
            }
            Shape::Symmetric(n) => {
                assert!(i < n && j < n, "entry ({i}, {j}) outside {n}×{n}");
                let (a, b) = if j <= i { (i, j) } else { (j, i) };
                a * (a + 1) / 2 + b
            }
            Shape::Vector(_) => panic!("a vector block has no matrix entries"),
        }
    }

    /// The matrix dimensions (`rows × cols`); a vector is a column.
    pub fn dims(self) -> (usize, usize) {
        match self {
            Shape::Vector(n) => (n, 1),
            Shape::Matrix { rows, cols } => (rows, cols),
            Shape::Symmetric(n) => (n, n),
        }
    }
}

/// One quantity among the results: entries `start .. start + shape.len()` of
/// [`Ir::results`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Block {
    pub label: Label,
    pub shape: Shape,
    pub start: usize,
}

impl Block {
    /// This block's entries among the values of all results.
    pub fn values<'a, T>(&self, all: &'a [T]) -> &'a [T] {
        &all[self.start..self.start + self.shape.len()]
    }

    /// The block as a matrix (a vector block as one column), from the values of all results;
    /// a symmetric block fills both triangles.
    pub fn matrix<T: Scalar + Copy>(&self, all: &[T]) -> DMatrix<T> {
        let v = self.values(all);
        let (rows, cols) = self.shape.dims();
        match self.shape {
            Shape::Vector(_) => DMatrix::from_column_slice(rows, 1, v),
            _ => DMatrix::from_fn(rows, cols, |i, j| v[self.shape.position(i, j)]),
        }
    }

    /// A vector block as a vector.
    ///
    /// # Panics
    /// If the block is not a vector (a bug of the caller).
    pub fn vector<T: Scalar + Copy>(&self, all: &[T]) -> DVector<T> {
        assert!(
            matches!(self.shape, Shape::Vector(_)),
            "block {:?} is not a vector",
            self.label
        );
        DVector::from_column_slice(self.values(all))
    }
}

/// A request to [`Ir::lower`]: the graph nodes of one block, in the storage order of its
/// shape.
#[derive(Clone, Debug)]
pub struct Output {
    pub label: Label,
    pub shape: Shape,
    pub nodes: Vec<super::graph::Id>,
}

/// The lowered form. See the module documentation.
#[derive(Clone, Debug)]
pub struct Ir {
    pub(super) inputs: Vec<Var>,
    pub(super) ops: Vec<Op>,
    pub(super) results: Vec<Operand>,
    pub(super) blocks: Vec<Block>,
    /// The section of each operation, as a number into `section_names`.
    pub(super) sections: Vec<Option<u32>>,
    pub(super) section_names: Vec<String>,
    /// Where the constants of the robot's file among the operands come from, by their bits.
    pub(super) provenance: HashMap<u64, String>,
}

impl Ir {
    /// The distinct inputs used, sorted; [`Operand::Input`] indexes this slice.
    pub fn inputs(&self) -> &[Var] {
        &self.inputs
    }

    /// The assignments; operation `k` defines temporary `t_k`.
    pub fn ops(&self) -> &[Op] {
        &self.ops
    }

    /// The value of every output entry, block after block.
    pub fn results(&self) -> &[Operand] {
        &self.results
    }

    /// The blocks, in the order they were requested.
    pub fn blocks(&self) -> &[Block] {
        &self.blocks
    }

    /// The name of the derivation's section that created operation `k` (see
    /// [`Graph`](super::Graph)'s sections), if any.
    pub fn section(&self, k: usize) -> Option<&str> {
        self.sections[k].map(|s| self.section_names[s as usize].as_str())
    }

    /// Where the constant `c` among the operands comes from, when it is a number of the robot's
    /// file and nothing else ([`Graph::provenance`](super::Graph::provenance)).
    pub fn provenance(&self, c: f64) -> Option<&str> {
        let bits = if c == 0.0 {
            0.0f64.to_bits()
        } else {
            c.to_bits()
        };
        self.provenance.get(&bits).map(String::as_str)
    }

    /// The block with this label.
    pub fn block(&self, label: Label) -> Option<&Block> {
        self.blocks.iter().find(|b| b.label == label)
    }

    /// Which operations depend, directly or through earlier temporaries, on an input for
    /// which `late` is true: one flag per operation. The operations without the flag can run
    /// before those inputs are known, and none of them reads a flagged one, so the two groups
    /// in this order are again valid straight-line code (the emitter's phases of a controller
    /// step: the torque first, the acceleration of the applied torque after).
    pub fn depends_on(&self, late: impl Fn(Var) -> bool) -> Vec<bool> {
        let mut flags: Vec<bool> = Vec::with_capacity(self.ops.len());
        for op in &self.ops {
            let flagged = op.operands().any(|o| match o {
                Operand::Input(i) => late(self.inputs[i]),
                Operand::Temp(k) => flags[k],
                Operand::Const(_) => false,
            });
            flags.push(flagged);
        }
        flags
    }

    /// The values of the inputs, in the order of [`Ir::inputs`], from a function of the input.
    pub fn bind<T>(&self, value: impl Fn(Var) -> T) -> Vec<T> {
        self.inputs.iter().map(|&v| value(v)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::super::graph::{Graph, Id};
    use super::super::testing::{point, recipe, vector_ir, QD};
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(crate::proptest_config())]

        /// With q̇ late: every operation that reads q̇ is flagged, so is every one that reads a
        /// flagged temporary, and the unflagged ones compute the same bits whatever q̇ is.
        #[test]
        fn unflagged_operations_do_not_see_late_inputs(
            rs in prop::collection::vec(recipe(), 1..4),
            x in prop::array::uniform3(-2.0..2.0f64),
            other in -2.0..2.0f64,
        ) {
            let mut g = Graph::new();
            let outs: Vec<Id> = rs.iter().map(|r| r.build(&mut g)).collect();
            let ir = vector_ir(&g, &outs);
            let late = |v: Var| v.symbol() == QD;
            let flags = ir.depends_on(late);
            prop_assert_eq!(flags.len(), ir.ops().len());
            for (k, op) in ir.ops().iter().enumerate() {
                let reads_late = op.operands().any(|o| match o {
                    Operand::Input(i) => late(ir.inputs()[i]),
                    Operand::Temp(t) => flags[t],
                    Operand::Const(_) => false,
                });
                prop_assert_eq!(flags[k], reads_late, "operation {}", k);
            }
            let temps = |qd: f64| {
                let inputs = ir.bind(|v| if late(v) { qd } else { point(x)(v) });
                let mut temps = Vec::new();
                let mut out = vec![0.0; outs.len()];
                ir.eval(&inputs, &mut temps, &mut out);
                temps
            };
            let (a, b) = (temps(x[2]), temps(other));
            for (k, flagged) in flags.iter().enumerate() {
                if !flagged {
                    prop_assert!(a[k].to_bits() == b[k].to_bits() || (a[k].is_nan() && b[k].is_nan()));
                }
            }
        }
    }
}

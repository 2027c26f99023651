//! The expression graph of dob's closed forms: a hash-consed DAG with local simplification
//! at construction and symbolic differentiation ([`Graph`]), over open families of inputs
//! ([`Symbol`], [`Var`]), and one lowered form ([`Ir`]) read by every backend: the evaluator
//! generic over a value [`Domain`] (f64, [`Interval`], centred forms), the compiled f64
//! [`Program`], the operation counts, the printers and the Rust emitter.

mod count;
mod diff;
mod eval;
mod graph;
mod interval;
mod ir;
mod lower;
mod ops;
mod print;
mod program;
#[cfg(test)]
mod testing;
mod var;

pub use count::OpCount;
pub use eval::Domain;
pub use graph::{Graph, Id, Node};
pub use interval::{Interval, LIBM_ULPS};
pub use ir::{Block, Derivative, Ir, Label, Output, Shape};
pub use ops::{Op, Operand};
pub use program::Program;
pub use var::{Symbol, SymbolInfo, Var};

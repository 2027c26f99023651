//! The expression graph of dob's closed-form dynamics (issue 3 §1): a hash-consed DAG with
//! local simplification at construction, symbolic differentiation, and one lowered form
//! (the [`Tape`]) consumed by every backend.

mod count;
mod diff;
mod graph;
mod interval;
mod print;
mod program;
mod tape;
#[cfg(test)]
mod testing;

pub use count::OpCount;
pub use graph::{Graph, Id, Node, Var};
pub use interval::{Interval, LIBM_ULPS};
pub use tape::{Op, Operand, Tape};

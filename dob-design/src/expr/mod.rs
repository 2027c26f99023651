//! The expression graph of dob's closed-form dynamics (issue 3 §1): a hash-consed DAG with
//! local simplification at construction, symbolic differentiation, and one lowered form
//! (the [`Tape`]) consumed by every backend.

mod diff;
mod graph;
mod interval;
#[cfg(test)]
mod testing;

pub use graph::{Graph, Id, Node, Var};
pub use interval::{Interval, LIBM_ULPS};

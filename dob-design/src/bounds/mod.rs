//! Bounds of the dynamics over the operating region R (controller.md §5–§6b): certified
//! enclosures, proven for every state of R, beside sampled estimates.
//!
//! * [`centred`]: mean-value forms as a value domain of the one evaluator;
//! * [`forms`]: the closed forms behind the bounds (M, ∂M/∂q, ∂M⁻¹/∂q) and boxes of q;
//! * [`interval_matrix`]: guaranteed eigenvalue and norm bounds of interval matrices;
//! * [`objectives`] and [`search`]: the quantities, bounded by branch and bound over boxes;
//! * [`sampled`]: quasi-random estimates with local refinement, never proofs.

pub mod centred;
pub mod forms;
pub mod interval_matrix;
pub mod objectives;
pub mod search;

pub use interval_matrix::{
    is_positive_definite, lambda_max_upper, lambda_min_lower, spectral_norm_upper, IntervalMatrix,
    SymmetricIntervalMatrix, SymmetryError,
};

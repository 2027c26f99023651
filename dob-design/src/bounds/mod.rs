//! Certified enclosures on regions of states: the constants and matrix conditions of
//! controller.md §5, §6 and §6b, proven for every state of a box rather than sampled
//! (architecture.md: `region` and `bounds`).
//!
//! [`interval_matrix`] turns interval matrices (the interval evaluation of M, C, Ṁ on a box of
//! joint positions) into guaranteed eigenvalue and norm bounds.

pub mod interval_matrix;

pub use interval_matrix::{
    is_positive_definite, lambda_max_upper, lambda_min_lower, spectral_norm_upper, IntervalMatrix,
    SymmetricIntervalMatrix, SymmetryError,
};

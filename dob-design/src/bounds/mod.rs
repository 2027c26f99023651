//! Bounds of the dynamics over the operating region R (controller.md §5, §6, §6b): Mm ≤ λmin(M),
//! λmax(M) ≤ MM, ‖C‖₂ ≤ CM, ‖d/dt M⁻¹‖₂ ≤ δ and sup‖Ṁ‖₂, which the certificate conditions
//! (27a–c) and (6w) consume.
//!
//! Two kinds, reported side by side (their difference is "the gap"):
//! * certified enclosures, proven for every state of R, which the certificate uses;
//! * sampled estimates, values attained at points of R: an estimate of a maximum is a lower
//!   bound of it and an estimate of a minimum an upper bound, never a proof, and the
//!   independent check that a certified enclosure contains them.
//!
//! # Module map
//! What is bounded:
//! * [`certified`]: the five bounds of §5 (Mm, MM, CM, ‖Ṁ‖, δ) over R by branch and bound,
//!   beside their sampled estimates, on one shared budget of boxes;
//! * [`energy_ratio`]: the configuration-independent floor under Mm and ceiling over MM,
//!   from the URDF's constants (an SDP over [`velocity_stack`]'s quadratic forms);
//! * [`inertia_ceiling`]: a solver-free ceiling over MM, looser than [`energy_ratio`]'s;
//! * [`energy_rates`]: C and Ṁ in the metric of M (κ, μ) for the momentum structure's §7;
//! * [`rates`]: the time derivatives behind the sampling remainders of §7, per joint;
//! * [`envelope_torque`]: the torque the reference envelope needs against the effort limits;
//! * [`subtrees`]: the bounds of a tree joined from its independent subtrees (block-diagonal
//!   M);
//! * [`sampled`]: the sampled estimates (quasi-random samples, local refinement).
//!
//! How:
//! * [`forms`]: the closed forms behind the bounds (M, ∂M/∂q, ∂M⁻¹/∂q), lowered once;
//! * [`centred`]: mean-value forms, the value domain that encloses them over a box of q;
//! * [`taylor`]: second-order Taylor forms, for the eigenvalue bounds of M;
//! * [`taylor_model`]: Taylor models, for wide boxes (Mm, MM and the weighted observer
//!   condition αL + ½Ṁ ≻ 0 of §6b);
//! * [`interval_matrix`]: guaranteed eigenvalue and norm bounds of interval matrices;
//! * `eigen` (private): a rigorous bound of an extreme eigenvalue separated from the rest of
//!   the spectrum, over a box;
//! * [`objectives`]: the bounded quantities as branch-and-bound objectives;
//! * [`search`]: branch and bound over boxes of joint positions;
//! * [`velocity_stack`]: the body velocities stacked in one vector, and the constant quadratic
//!   forms on it that the floor and ceilings are made of.

pub mod centred;
pub mod certified;
mod eigen;
pub mod energy_rates;
pub mod energy_ratio;
pub mod envelope_torque;
pub mod forms;
pub mod inertia_ceiling;
pub mod interval_matrix;
pub mod objectives;
pub mod rates;
pub mod sampled;
pub mod search;
pub mod subtrees;
pub mod taylor;
pub mod taylor_model;
pub mod velocity_stack;

pub use interval_matrix::{
    is_positive_definite, lambda_max_upper, lambda_min_lower, spectral_norm_upper, IntervalMatrix,
    SymmetricIntervalMatrix, SymmetryError,
};

/// Whether a bound is of a minimum or of a maximum.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
pub enum Sense {
    Min,
    Max,
}

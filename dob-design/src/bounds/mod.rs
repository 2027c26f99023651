//! Bounds of the dynamics over the operating region R (controller.md §5, §6, §6b): Mm ≤ λmin(M),
//! λmax(M) ≤ MM, ‖C‖₂ ≤ CM, ‖d/dt M⁻¹‖₂ ≤ δ and sup‖Ṁ‖₂, which the certificate conditions
//! (27a–c) and (6w) consume.
//!
//! Two kinds, reported side by side (their difference is "the gap"):
//! * certified enclosures, proven for every state of R, which the certificate uses: the
//!   closed forms behind the bounds ([`forms`]: M, ∂M/∂q, ∂M⁻¹/∂q) evaluated in mean-value
//!   forms ([`centred`]) over boxes of joint positions, turned into guaranteed eigenvalue and
//!   norm bounds ([`interval_matrix`]), and refined by branch and bound ([`objectives`],
//!   [`search`]), beside the configuration-independent [`inertia_floor`] and
//!   [`inertia_ceiling`] of λmin(M) and λmax(M);
//! * [`sampled`]: estimates from quasi-random samples with local refinement. They are values
//!   attained at points of R, so an estimate of a maximum is a lower bound of it and an
//!   estimate of a minimum an upper bound: never a proof, and the independent check that a
//!   certified enclosure contains them.
//!
//! A tree whose subtrees hang from the base independently has a block-diagonal M, and both
//! kinds are computed block by block and joined ([`subtrees`]).
//! For the momentum structure (§6c, §7) beside them: [`envelope_torque`], the torque the
//! reference envelope needs against the effort limits; [`energy_rates`], C and Ṁ in the metric
//! of M; [`rates`], the time derivatives behind the sampling remainders of §7.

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
pub(crate) mod sequence;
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

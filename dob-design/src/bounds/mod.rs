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
//! # Entry
//! [`certified::certified_bounds`] bounds a region: given the diagonal blocks of M over R (the
//! whole robot's one, or one per independent subtree of [`subtrees`]), each with its closed
//! forms, its sampled estimates ([`sampled::sampled_bounds_with`]) and its floor and ceiling
//! ([`certified::mass_floor`], [`certified::mass_ceiling`]), it returns the five bounds of §5,
//! each certified beside its sampled value ([`certified::RegionBounds`]), on one budget of
//! boxes. [`crate::design::Sampled`] assembles the blocks for a robot on its region and calls
//! it; the rest of this module bounds what one certificate structure needs besides.
//!
//! # Module map
//! What is bounded:
//! * [`certified`]: the five bounds of §5 (Mm, MM, CM, ‖Ṁ‖, δ) over R by branch and bound,
//!   beside their sampled estimates, on one shared budget of boxes (the entry above);
//! * [`inertia`]: Mm ≤ λmin(M) and λmax(M) ≤ MM:
//!   [`mass_eigenvalues`](inertia::mass_eigenvalues) (their box objective in Taylor models),
//!   [`energy_ratio`](inertia::energy_ratio) (the configuration-independent floor and ceiling,
//!   an SDP), [`ceiling`](inertia::ceiling) (a solver-free ceiling) and
//!   [`velocity_stack`](inertia::velocity_stack) (the quadratic forms both are made of);
//! * [`rates`]: how fast the dynamics change: [`energy_metric`](rates::energy_metric) (C and Ṁ
//!   in the metric of M, κ and μ) and [`time_derivatives`](rates::time_derivatives) (the
//!   per-joint rates behind the sampling remainders of §7); CM, ‖Ṁ‖ and δ are searched by
//!   [`certified`] with [`VelocityNorm`](enclosure::objectives::VelocityNorm);
//! * [`observer`]: the weighted observer condition αL + ½Ṁ ≻ 0 of §6b, decided box by box, and
//!   bounded over R (the norm search of ν, then the decisions);
//! * [`envelope_torque`]: the torque the reference envelope needs against the effort limits;
//! * [`subtrees`]: the bounds of a tree joined from its independent subtrees (block-diagonal
//!   M);
//! * [`sampled`]: the sampled estimates (quasi-random samples, local refinement).
//!
//! How, in [`enclosure`]:
//! * [`forms`](enclosure::forms): the closed forms behind the bounds (M, ∂M/∂q, ∂M⁻¹/∂q),
//!   lowered once;
//! * [`centred`](enclosure::centred): mean-value forms, the value domain that encloses them
//!   over a box of q;
//! * [`second_order`](enclosure::second_order): second-order Taylor forms, for the eigenvalue
//!   bounds of M;
//! * [`taylor_model`](enclosure::taylor_model): Taylor models, for wide boxes;
//! * [`interval_matrix`](enclosure::interval_matrix): guaranteed eigenvalue and norm bounds of
//!   interval matrices;
//! * `extreme_eigenvalue` (crate-private): a rigorous bound of an extreme eigenvalue separated
//!   from the rest of the spectrum, over a box;
//! * [`objectives`](enclosure::objectives): the bounded quantities as branch-and-bound
//!   objectives;
//! * [`search`](enclosure::search): branch and bound over boxes of joint positions.

pub mod certified;
pub mod enclosure;
pub mod envelope_torque;
pub mod inertia;
pub mod observer;
pub mod rates;
pub mod sampled;
pub mod subtrees;

pub use enclosure::interval_matrix::{
    is_positive_definite, lambda_max_upper, lambda_min_lower, spectral_norm_upper, IntervalMatrix,
    SymmetricIntervalMatrix, SymmetryError,
};

/// Whether a bound is of a minimum or of a maximum.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
pub enum Sense {
    Min,
    Max,
}

//! Bounds of how fast the dynamics change along the motion: the energy-metric rates κ and μ of
//! C and Ṁ, and the per-joint time derivatives behind the sampling remainders of
//! controller.md §7. (CM ≥ ‖C‖₂, sup‖Ṁ‖₂ and δ ≥ ‖d/dt M⁻¹‖₂ of §5 are searched by
//! [`crate::bounds::certified`] with the objective
//! [`VelocityNorm`](crate::bounds::enclosure::objectives::VelocityNorm).)
//!
//! * [`energy_metric`]: κ ≥ ‖M^{-1/2} C M^{-1/2}‖ and μ ≥ ‖M^{-1/2} Ṁ M^{-1/2}‖, for the
//!   momentum structure's sampled velocity loop of §7;
//! * [`time_derivatives`]: the time derivatives of the momentum rate and of the reference
//!   terms as closed forms, and their certified per-joint magnitudes.

pub mod energy_metric;
pub mod time_derivatives;

//! The baselines of controller.md §8, each a [`SampledController`](super::SampledController):
//! computed torque ([`ComputedTorque`]) alone, and computed torque compensated by the estimate
//! of Mohammadi's NDO ([`Ndo`]) or of Chen's exosystem DOB ([`Exosystem`]).
//!
//! They share the reference controller's conventions: τd is on the left of (1), so a
//! compensated torque is τ = τ_CTC + τ̂d; the torque is saturated to the effort limits and the
//! observers use the applied torque; observers start with a zero estimate at the first
//! measured velocity and are integrated by forward Euler over the period h, every term taken at
//! the sampling instant. Their gains come from [`super::matching`].

mod ctc;
mod exosystem;
mod ndo;

pub use ctc::ComputedTorque;
pub use exosystem::Exosystem;
pub use ndo::Ndo;

//! Bounds of the dynamics over the region R (controller.md §5, §6, §6b): Mm ≤ λmin(M),
//! λmax(M) ≤ MM, ‖C‖₂ ≤ CM, ‖d/dt M⁻¹‖₂ ≤ δ and sup‖Ṁ‖₂, which the certificate conditions
//! (27a–c) and (6w) consume.
//!
//! Two kinds, reported side by side (their difference is "the gap"):
//! * [`sampled`]: estimates from quasi-random samples with local refinement. They are values
//!   attained at points of R, so an estimate of a maximum is a lower bound of it and an
//!   estimate of a minimum an upper bound: never a proof, and the independent check that a
//!   certified enclosure contains them.
//! * certified enclosures by interval arithmetic over boxes of R, which the certificate uses.

pub mod sampled;
mod sequence;

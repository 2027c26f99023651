//! The reference discrete-time controller: the control law (2) of controller.md §3 with the
//! two-stage disturbance observer (4)/(4w), (5) of §4 and §6b, sampled at a fixed period h (§7).
//!
//! So far its validated gains.

mod gains;

pub use gains::{
    GainMatrix, GainScalar, GainValues, Gains, GainsError, Structure, SYMMETRY_TOLERANCE,
};

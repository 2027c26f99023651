//! Bounds of the inertia over R: Mm ≤ λmin(M) and λmax(M) ≤ MM of controller.md §5, and the
//! configuration-independent floor under Mm and ceilings over MM behind them.
//!
//! * [`mass_eigenvalues`]: λmin(M) and λmax(M) over a box of joint positions by Taylor
//!   models, the branch-and-bound objective of Mm and MM on wide boxes;
//! * [`energy_ratio`]: the floor under Mm and the ceiling over MM from the URDF's constants
//!   (an SDP over [`velocity_stack`]'s quadratic forms);
//! * [`ceiling`]: a solver-free ceiling over MM, looser than [`energy_ratio`]'s;
//! * [`velocity_stack`]: the body velocities stacked in one vector, and the constant quadratic
//!   forms on it that the floor and ceilings are made of.

pub mod ceiling;
pub mod energy_ratio;
pub mod mass_eigenvalues;
pub mod velocity_stack;

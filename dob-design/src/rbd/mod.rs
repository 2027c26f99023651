//! Numeric reference rigid-body dynamics of a fixed-base tree: the independent
//! oracle the closed-form path is tested against, and the simulation plant.
//!
//! Written on [`crate::spatial`] alone, one algorithm per file: RNEA ([`inverse_dynamics`],
//! [`gravity_torques`]), CRBA ([`mass_matrix`]), the exact ∂M/∂q ([`mass_matrix_derivatives`]),
//! the Christoffel Coriolis matrix of controller.md eq. (1) ([`coriolis_matrix`]), ABA
//! ([`forward_dynamics`]) and the energies.
//!
//! Every function takes the robot's independent coordinates; all slices must have length
//! `robot.dof()` (the functions panic otherwise). The algorithms run on the body tree in body
//! coordinates x = S q + c (one per body, `<mimic>` bodies included; S the constant map of
//! [`Robot::body_velocities`]) and project onto q: τ = Sᵀ τ_body, M = Sᵀ M_body S,
//! ∂M/∂q_k = Σ_b S_bk Sᵀ (∂M_body/∂x_b) S. `gravity` is the gravitational acceleration in the
//! base frame (callers choose the default (0, 0, −9.81)).

mod aba;
mod coriolis;
mod crba;
mod energy;
mod kinematics;
mod mass_derivatives;
mod rnea;

pub use aba::forward_dynamics;
pub use coriolis::{christoffel_symbol, coriolis_matrix};
pub use crba::mass_matrix;
pub use energy::{kinetic_energy, potential_energy};
pub use mass_derivatives::{mass_matrix_derivatives, mass_matrix_rate};
pub use rnea::{gravity_torques, inverse_dynamics};

use nalgebra::DMatrix;

use crate::robot::{Coord, Robot};

/// Panics unless every named slice length equals `robot.dof()` (the documented precondition).
fn check_lengths(robot: &Robot, lengths: &[(&str, usize)]) {
    for &(name, len) in lengths {
        assert_eq!(
            len,
            robot.dof(),
            "rbd: `{name}` has {len} entries, robot `{}` has {} coordinates",
            robot.name,
            robot.dof()
        );
    }
}

/// The constant map S (bodies × coordinates) with ẋ = S q̇: column i is the body velocity
/// produced by q̇ = e_i.
fn selection_matrix(robot: &Robot) -> DMatrix<f64> {
    let n = robot.dof();
    let mut s = DMatrix::zeros(robot.bodies.len(), n);
    let mut e = vec![0.0; n];
    for i in 0..n {
        e[i] = 1.0;
        s.set_column(i, &nalgebra::DVector::from_vec(robot.body_velocities(&e)));
        e[i] = 0.0;
    }
    s
}

/// Sᵀ A S: a body-coordinate matrix (M, ∂M/∂x_b) in the independent coordinates.
fn reduce_matrix(s: &DMatrix<f64>, a: &DMatrix<f64>) -> DMatrix<f64> {
    s.transpose() * a * s
}

/// True when some body follows another joint (`<mimic>`), i.e. S is not a permutation.
fn has_mimic(robot: &Robot) -> bool {
    robot
        .bodies
        .iter()
        .any(|b| matches!(b.coord, Coord::Mimic { .. }))
}

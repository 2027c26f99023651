//! What the controller needs of a robot model, in its independent coordinates, and the numeric
//! reference model over [`crate::rbd`] that provides it.
//!
//! The trait is the seam between the controller and a model: the numeric reference below, a
//! closed-form model, or a frozen-coefficient model for the linearisation of §7 implement the
//! same functions, so the controller is one piece of code for all of them.

use nalgebra::{DMatrix, DVector, Vector3};

use crate::rbd;
use crate::robot::Robot;

/// The model quantities of the control law (2) and the observer (3), controller.md §1–§4.
/// Every slice has [`dof`](Dynamics::dof) entries (the controller checks this before calling).
pub trait Dynamics {
    /// Number of independent coordinates n.
    fn dof(&self) -> usize;

    /// The mass matrix M(q) of (1).
    fn mass(&self, q: &[f64]) -> DMatrix<f64>;

    /// The Slotine–Li reference torque M(q) q̈r + C(q, q̇) q̇r + G(q) of (2) (§3), with C the
    /// Christoffel factorisation of §1.
    fn reference_torque(&self, q: &[f64], qd: &[f64], qd_r: &[f64], qdd_r: &[f64]) -> DVector<f64>;

    /// The predicted acceleration â = M(q)⁻¹ (τ − C(q, q̇) q̇ − G(q) − τ̂d) of (3), for the torque
    /// `tau` actually applied and the disturbance estimate `tau_hat`.
    fn acceleration(&self, q: &[f64], qd: &[f64], tau: &[f64], tau_hat: &[f64]) -> DVector<f64>;

    /// The part of the momentum rate (7) that the torque does not give, Cᵀ(q, q̇) q̇ − G(q)
    /// (controller.md §6c: ṗ = τ + Cᵀq̇ − G − τd for p = M(q) q̇).
    fn momentum_bias(&self, q: &[f64], qd: &[f64]) -> DVector<f64>;
}

/// The numeric reference model: [`crate::rbd`] for `robot` under `gravity` (the gravitational
/// acceleration in the base frame, (0, 0, −9.81) by controller.md §1 unless configured).
#[derive(Clone, Debug)]
pub struct NumericDynamics {
    pub robot: Robot,
    pub gravity: Vector3<f64>,
}

impl Dynamics for NumericDynamics {
    fn dof(&self) -> usize {
        self.robot.dof()
    }

    /// [`rbd::mass_matrix`] (CRBA).
    fn mass(&self, q: &[f64]) -> DMatrix<f64> {
        rbd::mass_matrix(&self.robot, q)
    }

    /// [`rbd::mass_matrix`] · q̈r + [`rbd::coriolis_matrix`] · q̇r + [`rbd::gravity_torques`]:
    /// C(q, q̇) q̇r needs the Christoffel matrix itself, since RNEA ([`rbd::inverse_dynamics`])
    /// only forms C(q, q̇) q̇.
    fn reference_torque(&self, q: &[f64], qd: &[f64], qd_r: &[f64], qdd_r: &[f64]) -> DVector<f64> {
        rbd::mass_matrix(&self.robot, q) * DVector::from_column_slice(qdd_r)
            + rbd::coriolis_matrix(&self.robot, q, qd) * DVector::from_column_slice(qd_r)
            + rbd::gravity_torques(&self.robot, q, &self.gravity)
    }

    /// [`rbd::coriolis_matrix`]ᵀ · q̇ − [`rbd::gravity_torques`].
    fn momentum_bias(&self, q: &[f64], qd: &[f64]) -> DVector<f64> {
        rbd::coriolis_matrix(&self.robot, q, qd).transpose() * DVector::from_column_slice(qd)
            - rbd::gravity_torques(&self.robot, q, &self.gravity)
    }

    /// [`rbd::forward_dynamics`] (ABA) of the joint forces τ − τ̂d.
    fn acceleration(&self, q: &[f64], qd: &[f64], tau: &[f64], tau_hat: &[f64]) -> DVector<f64> {
        let net: Vec<f64> = tau.iter().zip(tau_hat).map(|(t, d)| t - d).collect();
        rbd::forward_dynamics(&self.robot, q, qd, &net, &self.gravity)
    }
}

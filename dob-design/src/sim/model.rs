//! The controllers' model in the simulator: the numeric reference dynamics of [`crate::rbd`],
//! with the Slotine–Li reference torque formed from four recursive Newton–Euler passes instead
//! of the Christoffel matrix, which is what makes a 7-joint comparison fast (the
//! [`NumericDynamics`](crate::controller::NumericDynamics) of the controller forms C(q, q̇)).
//!
//! C(q, q̇) q̇r is bilinear in (q̇, q̇r) and symmetric in them: with the Christoffel symbols of
//! controller.md §1, (C(q, v) w)_k = Σ_ij Γ_kij v_i w_j and Γ_kij = Γ_kji because M is
//! symmetric. Its diagonal is the velocity product c(v) = C(q, v) v = RNEA(q, v, 0) − G(q),
//! so by polarisation
//!
//! ```text
//! C(q, q̇) q̇r = ½ (c(q̇ + q̇r) − c(q̇) − c(q̇r))
//! M q̈r + C(q, q̇) q̇r + G = RNEA(q, 0, q̈r; g) + ½ (c(q̇ + q̇r) − c(q̇) − c(q̇r))       (2)
//! ```
//!
//! with c from RNEA without gravity. This is the same quantity as the Christoffel form, not an
//! approximation (the tests compare the two).

use nalgebra::{DMatrix, DVector, Vector3};

use crate::controller::Dynamics;
use crate::rbd;
use crate::robot::Robot;

/// The numeric model with the reference torque by polarisation (module documentation).
#[derive(Clone, Debug)]
pub struct PolarisedDynamics {
    pub robot: Robot,
    pub gravity: Vector3<f64>,
}

impl PolarisedDynamics {
    /// c(v) = C(q, v) v, RNEA at zero acceleration without gravity.
    fn velocity_product(&self, q: &[f64], v: &[f64]) -> DVector<f64> {
        let zero = vec![0.0; v.len()];
        rbd::inverse_dynamics(&self.robot, q, v, &zero, &Vector3::zeros())
    }
}

impl Dynamics for PolarisedDynamics {
    fn dof(&self) -> usize {
        self.robot.dof()
    }

    /// [`rbd::mass_matrix`] (CRBA).
    fn mass(&self, q: &[f64]) -> DMatrix<f64> {
        rbd::mass_matrix(&self.robot, q)
    }

    /// (2) by polarisation (module documentation).
    fn reference_torque(&self, q: &[f64], qd: &[f64], qd_r: &[f64], qdd_r: &[f64]) -> DVector<f64> {
        let zero = vec![0.0; qd.len()];
        let sum: Vec<f64> = qd.iter().zip(qd_r).map(|(a, b)| a + b).collect();
        let inertial = rbd::inverse_dynamics(&self.robot, q, &zero, qdd_r, &self.gravity);
        let coupling = (self.velocity_product(q, &sum)
            - self.velocity_product(q, qd)
            - self.velocity_product(q, qd_r))
            * 0.5;
        inertial + coupling
    }

    /// [`rbd::forward_dynamics`] (ABA) of the joint forces τ − τ̂d.
    fn acceleration(&self, q: &[f64], qd: &[f64], tau: &[f64], tau_hat: &[f64]) -> DVector<f64> {
        let net: Vec<f64> = tau.iter().zip(tau_hat).map(|(t, d)| t - d).collect();
        rbd::forward_dynamics(&self.robot, q, qd, &net, &self.gravity)
    }

    /// [`rbd::coriolis_matrix`]ᵀ · q̇ − [`rbd::gravity_torques`].
    fn momentum_bias(&self, q: &[f64], qd: &[f64]) -> DVector<f64> {
        rbd::coriolis_matrix(&self.robot, q, qd).transpose() * DVector::from_column_slice(qd)
            - rbd::gravity_torques(&self.robot, q, &self.gravity)
    }
}

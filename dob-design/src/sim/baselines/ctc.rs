//! Computed torque (controller.md §8): τ = M(q)(q̈d − Kd ė − Kp e) + C(q, q̇) q̇ + G(q), with
//! e = q − q_d, no disturbance compensation.

use nalgebra::DVector;

use super::super::controllers::SampledController;
use super::super::matching::CtcGains;
use crate::controller::{ControllerError, Dynamics, EffortLimits, Reference};

/// The computed-torque law over a model, saturated to the effort limits.
#[derive(Clone, Debug)]
pub struct ComputedTorque<D> {
    dynamics: D,
    gains: CtcGains,
    effort: EffortLimits,
}

impl<D: Dynamics> ComputedTorque<D> {
    pub fn new(dynamics: D, gains: CtcGains, effort: EffortLimits) -> ComputedTorque<D> {
        ComputedTorque {
            dynamics,
            gains,
            effort,
        }
    }

    pub fn dynamics(&self) -> &D {
        &self.dynamics
    }

    /// The torque before saturation. M v + C(q, q̇) q̇ + G is the model's reference torque (2)
    /// with q̇r = q̇ and q̈r = v.
    pub fn unsaturated(
        &self,
        q: &[f64],
        qd: &[f64],
        reference: &Reference,
    ) -> Result<DVector<f64>, ControllerError> {
        reference.signals(q, qd, self.dynamics.dof())?;
        let e = DVector::from_column_slice(q) - DVector::from_column_slice(reference.q);
        let e_dot = DVector::from_column_slice(qd) - DVector::from_column_slice(reference.qd);
        let v =
            DVector::from_column_slice(reference.qdd) - &self.gains.kd * e_dot - &self.gains.kp * e;
        Ok(self.dynamics.reference_torque(q, qd, qd, v.as_slice()))
    }

    /// `tau` saturated to the effort limits.
    pub fn saturate(&self, tau: &DVector<f64>) -> DVector<f64> {
        self.effort.clamp(tau)
    }
}

impl<D: Dynamics> SampledController for ComputedTorque<D> {
    fn step(
        &mut self,
        q: &[f64],
        qd: &[f64],
        reference: &Reference,
    ) -> Result<DVector<f64>, ControllerError> {
        let tau = self.unsaturated(q, qd, reference)?;
        Ok(self.saturate(&tau))
    }

    fn disturbance_estimate(&self) -> Option<&DVector<f64>> {
        None
    }
}

//! The nonlinear disturbance observer of Mohammadi, Tavakoli, Marquez, Hashemzadeh (Control
//! Eng. Practice 21, 2013), controller.md §8, on computed torque.
//!
//! In their convention M q̈ + C q̇ + G = τ + τd', the observer is
//! ż = −Y M⁻¹ z + Y M⁻¹ (C q̇ + G − τ − Y q̇) with the estimate τ̂d' = z + Y q̇. Their τd' is on
//! the other side of (1): τd' = −τd. With ζ = −z the estimate in our convention is
//! τ̂d = −τ̂d' = ζ − Y q̇ and −ż = Y M⁻¹ (z + Y q̇ + τ − C q̇ − G) = Y M⁻¹ (τ − C q̇ − G − τ̂d), so
//!
//! ```text
//! τ̂d = ζ − Y q̇,    ζ̇ = Y â,    â = M⁻¹ (τ_applied − C q̇ − G − τ̂d)      (3)
//! ```
//!
//! the stage-1 observer (4) with αL replaced by Y = y·I and no coupling term (estimation error
//! τ̃̇ = −Y M⁻¹ τ̃ + τ̇d). Start: ζ = Y q̇0, so τ̂d = 0.

use nalgebra::DVector;

use super::super::controllers::SampledController;
use super::ComputedTorque;
use crate::controller::{ControllerError, Dynamics, Reference};

/// Computed torque compensated by the NDO's estimate.
#[derive(Clone, Debug)]
pub struct Ndo<D> {
    law: ComputedTorque<D>,
    y: f64,
    period: f64,
    /// ζ for the next step; `None` before the first.
    zeta: Option<DVector<f64>>,
    estimate: Option<DVector<f64>>,
}

impl<D: Dynamics> Ndo<D> {
    /// The NDO with gain Y = `y`·I, sampled at `period` seconds.
    pub fn new(law: ComputedTorque<D>, y: f64, period: f64) -> Ndo<D> {
        Ndo {
            law,
            y,
            period,
            zeta: None,
            estimate: None,
        }
    }
}

impl<D: Dynamics> SampledController for Ndo<D> {
    fn step(
        &mut self,
        q: &[f64],
        qd: &[f64],
        reference: &Reference,
    ) -> Result<DVector<f64>, ControllerError> {
        let nominal = self.law.unsaturated(q, qd, reference)?;
        let velocity = DVector::from_column_slice(qd);
        let zeta = self.zeta.take().unwrap_or_else(|| &velocity * self.y);
        let tau_hat = &zeta - &velocity * self.y;
        let applied = self.law.saturate(&(nominal + &tau_hat));
        let a_hat = self
            .law
            .dynamics()
            .acceleration(q, qd, applied.as_slice(), tau_hat.as_slice());
        self.zeta = Some(zeta + a_hat * (self.y * self.period));
        self.estimate = Some(tau_hat);
        Ok(applied)
    }

    fn disturbance_estimate(&self) -> Option<&DVector<f64>> {
        self.estimate.as_ref()
    }
}

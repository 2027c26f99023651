//! The disturbance observer of controller.md §4 and §6b in discrete time: its state (ζ, χ), the
//! estimates it gives at a measured velocity, and its forward-Euler update.
//!
//! ```text
//! estimates (4), (5):   τ̂d = ζ − αL q̇              η̂ = χ − K2 q̇           (stage 1: η̂ = 0)
//! start (§4):           ζ = αL q̇0                  χ = K2 q̇0              (so τ̂d = η̂ = 0)
//! update over h:        ζ⁺ = ζ + h (d + αL â)      χ⁺ = χ + h K2 â
//!                       with the drift d = η̂ − (γ/α) W z2, W = I (4) or M(q) (4w)
//! ```
//!
//! αL is the matrix α·L formed once, so that the start gives τ̂d = ζ − αL q̇0 = 0 exactly.

use nalgebra::{DMatrix, DVector};

use super::gains::Gains;

/// Which observer estimates the disturbance (controller.md §4, §8).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Observer {
    /// Stage 1 and stage 2, (4) and (5): estimates τd and η = τ̇d, exact for a ramp.
    TwoStage,
    /// Stage 1 alone, the K2 = 0 variant of §4: η̂ ≡ 0, no χ; leaves a steady error under a ramp.
    StageOne,
}

/// The observer's integrator state: ζ of (4)/(4w) and, for [`Observer::TwoStage`], χ of (5)
/// (`None` for [`Observer::StageOne`]).
#[derive(Clone, Debug, PartialEq)]
pub struct ObserverState {
    pub zeta: DVector<f64>,
    pub chi: Option<DVector<f64>>,
}

impl ObserverState {
    /// True when every entry of ζ and χ is finite.
    pub(super) fn is_finite(&self) -> bool {
        let finite = |v: &DVector<f64>| v.iter().all(|x| x.is_finite());
        finite(&self.zeta) && self.chi.as_ref().map_or(true, finite)
    }
}

/// The disturbance and rate estimates of one step.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Estimates {
    /// τ̂d = ζ − αL q̇ (4).
    pub tau_hat: DVector<f64>,
    /// η̂ = χ − K2 q̇ (5), zero for the stage-1 observer.
    pub eta_hat: DVector<f64>,
}

/// The observer's constant matrices, formed once from the gains.
#[derive(Clone, Debug)]
pub(super) struct ObserverLaw {
    observer: Observer,
    alpha_l: DMatrix<f64>,
    k2: DMatrix<f64>,
    /// γ/α, the weight of the coupling term of (4)/(4w).
    coupling: f64,
}

impl ObserverLaw {
    pub fn new(gains: &Gains, observer: Observer) -> ObserverLaw {
        ObserverLaw {
            observer,
            alpha_l: gains.l() * gains.alpha(),
            k2: gains.k2().clone(),
            coupling: gains.gamma() / gains.alpha(),
        }
    }

    pub fn observer(&self) -> Observer {
        self.observer
    }

    /// The start of §4 at velocity `qd`: ζ = αL q̇, χ = K2 q̇.
    pub fn start(&self, qd: &DVector<f64>) -> ObserverState {
        ObserverState {
            zeta: &self.alpha_l * qd,
            chi: match self.observer {
                Observer::TwoStage => Some(&self.k2 * qd),
                Observer::StageOne => None,
            },
        }
    }

    /// True when `state` has χ exactly when this observer has a second stage.
    pub fn fits(&self, state: &ObserverState) -> bool {
        state.chi.is_some() == (self.observer == Observer::TwoStage)
    }

    /// τ̂d and η̂ of (4), (5) at measured velocity `qd`.
    pub fn estimates(&self, state: &ObserverState, qd: &DVector<f64>) -> Estimates {
        Estimates {
            tau_hat: &state.zeta - &self.alpha_l * qd,
            eta_hat: match &state.chi {
                Some(chi) => chi - &self.k2 * qd,
                None => DVector::zeros(qd.len()),
            },
        }
    }

    /// The part of ζ̇ that does not depend on â: d = η̂ − (γ/α) W z2, given `weighted_z2` = W z2.
    pub fn drift(&self, estimates: &Estimates, weighted_z2: &DVector<f64>) -> DVector<f64> {
        &estimates.eta_hat - weighted_z2 * self.coupling
    }

    /// One forward-Euler period h: ζ⁺ = ζ + h (d + αL â), χ⁺ = χ + h K2 â.
    pub fn advance(
        &self,
        state: &ObserverState,
        h: f64,
        drift: &DVector<f64>,
        a_hat: &DVector<f64>,
    ) -> ObserverState {
        ObserverState {
            zeta: &state.zeta + (drift + &self.alpha_l * a_hat) * h,
            chi: state.chi.as_ref().map(|chi| chi + (&self.k2 * a_hat) * h),
        }
    }
}

//! The disturbance observer of controller.md §4, §6b and §6c in discrete time: its state (ζ, χ),
//! the estimates it gives at a measured signal, and its forward-Euler update.
//!
//! The three structures' observers have one form. Each observes a signal y whose rate the model
//! predicts as ẏ̂ for the torque applied, with a stage-1 gain G1 and a stage-2 gain G2:
//!
//! ```text
//!                       y        ẏ̂                               G1     G2
//! (4)/(4w), (5):        q̇        â = M⁻¹(τ − C q̇ − G − τ̂d) (3)     αL     K2
//! (4m):                 p = M q̇  r = τ + Cᵀq̇ − G − τ̂d (7)         A      B
//!
//! estimates:            τ̂d = ζ − G1 y               η̂ = χ − G2 y           (stage 1: η̂ = 0)
//! start (§4, §6c):      ζ = G1 y0                   χ = G2 y0              (so τ̂d = η̂ = 0)
//! update over h:        ζ⁺ = ζ + h (d + G1 ẏ̂)       χ⁺ = χ + h G2 ẏ̂
//!                       with the drift d = η̂ − (γ/α) W z2, W = I (4), (4m) or M(q) (4w)
//! ```
//!
//! G1 is formed once (αL as the matrix α·L), so that the start gives τ̂d = ζ − G1 y0 = 0 exactly.

use nalgebra::{DMatrix, DVector};

use super::gains::Gains;

/// Which observer estimates the disturbance (controller.md §4, §8).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Observer {
    /// Stage 1 and stage 2, (4) and (5): estimates τd and η = τ̇d, exact for a ramp.
    TwoStage,
    /// Stage 1 alone, the K2 = 0 (B = 0) variant of §4: η̂ ≡ 0, no χ; leaves a steady error under
    /// a ramp.
    StageOne,
}

/// The observer's integrator state: ζ of (4)/(4w)/(4m) and, for [`Observer::TwoStage`], χ of
/// (5)/(4m) (`None` for [`Observer::StageOne`]).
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
    /// τ̂d = ζ − G1 y.
    pub tau_hat: DVector<f64>,
    /// η̂ = χ − G2 y, zero for the stage-1 observer.
    pub eta_hat: DVector<f64>,
}

/// The observer's constant matrices, formed once from the gains.
#[derive(Clone, Debug)]
pub(super) struct ObserverLaw {
    observer: Observer,
    /// G1: αL or A.
    stage_one: DMatrix<f64>,
    /// G2: K2 or B.
    stage_two: DMatrix<f64>,
    /// γ/α, the weight of the coupling term.
    coupling: f64,
}

impl ObserverLaw {
    pub fn new(gains: &Gains, observer: Observer) -> ObserverLaw {
        let (stage_one, stage_two) = match gains {
            Gains::Observer(g) => (g.l() * g.alpha(), g.k2().clone()),
            Gains::Momentum(g) => (g.a().clone(), g.b().clone()),
        };
        ObserverLaw {
            observer,
            stage_one,
            stage_two,
            coupling: gains.gamma() / gains.alpha(),
        }
    }

    pub fn observer(&self) -> Observer {
        self.observer
    }

    /// The start at the observed signal `y`: ζ = G1 y, χ = G2 y.
    pub fn start(&self, y: &DVector<f64>) -> ObserverState {
        ObserverState {
            zeta: &self.stage_one * y,
            chi: match self.observer {
                Observer::TwoStage => Some(&self.stage_two * y),
                Observer::StageOne => None,
            },
        }
    }

    /// True when `state` has χ exactly when this observer has a second stage.
    pub fn fits(&self, state: &ObserverState) -> bool {
        state.chi.is_some() == (self.observer == Observer::TwoStage)
    }

    /// τ̂d and η̂ at the observed signal `y`.
    pub fn estimates(&self, state: &ObserverState, y: &DVector<f64>) -> Estimates {
        Estimates {
            tau_hat: &state.zeta - &self.stage_one * y,
            eta_hat: match &state.chi {
                Some(chi) => chi - &self.stage_two * y,
                None => DVector::zeros(y.len()),
            },
        }
    }

    /// The part of ζ̇ that does not depend on the torque: d = η̂ − (γ/α) W z2, given
    /// `weighted_z2` = W z2.
    pub fn drift(&self, estimates: &Estimates, weighted_z2: &DVector<f64>) -> DVector<f64> {
        &estimates.eta_hat - weighted_z2 * self.coupling
    }

    /// One forward-Euler period h: ζ⁺ = ζ + h (d + G1 ẏ̂), χ⁺ = χ + h G2 ẏ̂.
    pub fn advance(
        &self,
        state: &ObserverState,
        h: f64,
        drift: &DVector<f64>,
        rate: &DVector<f64>,
    ) -> ObserverState {
        ObserverState {
            zeta: &state.zeta + (drift + &self.stage_one * rate) * h,
            chi: state
                .chi
                .as_ref()
                .map(|chi| chi + (&self.stage_two * rate) * h),
        }
    }
}

//! The momentum structure's gains (controller.md §6c), from the rate alone.
//!
//! Its error dynamics are linear and the same at every state, so its gains need no
//! programme: each loop runs as fast as the sample rate allows with a margin, and the
//! certificate ([`crate::certificate`]) checks the limits of §7 exactly.
//!
//! * the observer's rates aᵢ = `speed`/h (h aᵢ = ¼ by default, against the limit h aᵢ < 4 of
//!   its one-step map), and bᵢ = aᵢ²/4, which makes each joint's observer critically damped
//!   (a double pole at aᵢ/2, and at 1 − h aᵢ/2 in discrete time);
//! * the velocity loop's rate k1 = `speed`/h (the limit of its map is h k1 < 2);
//! * the position loop's Λ = (`position_speed`/h)·I;
//! * α = 1 (only ratios of ε, γ, α matter); γ keeps the coupling small against the cascade's
//!   own rates: the loop of z2 and τ̃d through −M⁻¹τ̃d and (γ/α) z2 adds γ/(α m) to the product
//!   k1·aᵢ of its two rates on an inertia m, so γ = [`COUPLING`]·k1·min aᵢ·Mm (certified Mm)
//!   keeps it at most 1 % of that product on every direction;
//! * ε = 2γ k1 Mm Λm, half the largest value (6m) allows (Λm > ε/(4γ k1 Mm)).
//!
//! `--observer-rate`, `--velocity-rate` and `--position-rate` replace the defaults (s⁻¹); the
//! certificate then says whether what was asked for holds.

use super::SynthesisSettings;
use crate::controller::{Gains, GainsError, MomentumGains, MomentumValues};
use nalgebra::{DMatrix, DVector};

/// The share of the product k1·aᵢ that the coupling γ/(α m) may add (module documentation).
pub const COUPLING: f64 = 0.01;

/// Rates the user asked for instead of the defaults, s⁻¹.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Rates {
    /// The observer's rates aᵢ: one for every joint, or one per joint.
    pub observer: Option<ObserverRates>,
    /// The velocity loop's rate k1.
    pub velocity: Option<f64>,
    /// The position loop's rate λ (Λ = λ I).
    pub position: Option<f64>,
}

/// The observer's rates as asked for.
#[derive(Clone, Debug, PartialEq)]
pub enum ObserverRates {
    All(f64),
    PerJoint(Vec<f64>),
}

/// Why no momentum gains came out.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum MomentumError {
    #[error("{given} observer rates are given, the robot has {dof} joints")]
    RateCount { given: usize, dof: usize },
    #[error(
        "the certified floor of λmin(M) is {m_min}, not positive, so no coupling γ can be sized"
    )]
    NoInertiaFloor { m_min: f64 },
    #[error("the gains are invalid: {0}")]
    Gains(#[from] GainsError),
}

/// The momentum gains for `dof` joints at the settings' rate, with the certified floor
/// `m_min` ≤ λmin(M) on R and the user's `rates` (module documentation).
pub fn synthesize(
    dof: usize,
    m_min: f64,
    settings: &SynthesisSettings,
    rates: &Rates,
) -> Result<Gains, MomentumError> {
    if !(m_min.is_finite() && m_min > 0.0) {
        return Err(MomentumError::NoInertiaFloor { m_min });
    }
    let fast = settings.omega();
    let a: DVector<f64> = match &rates.observer {
        None => DVector::from_element(dof, fast),
        Some(ObserverRates::All(a)) => DVector::from_element(dof, *a),
        Some(ObserverRates::PerJoint(a)) if a.len() == dof => DVector::from_column_slice(a),
        Some(ObserverRates::PerJoint(a)) => {
            return Err(MomentumError::RateCount {
                given: a.len(),
                dof,
            })
        }
    };
    let k1 = rates.velocity.unwrap_or(fast);
    let lambda = rates
        .position
        .unwrap_or(settings.position_speed * settings.rate_hz);
    let gamma = COUPLING * k1 * a.min() * m_min;
    let epsilon = 2.0 * gamma * k1 * m_min * lambda;
    let b = a.map(|x| 0.25 * x * x);
    Ok(MomentumGains::new(MomentumValues {
        lambda: DMatrix::from_diagonal_element(dof, dof, lambda),
        k1,
        a: DMatrix::from_diagonal(&a),
        b: DMatrix::from_diagonal(&b),
        gamma,
        alpha: 1.0,
        epsilon,
    })?
    .into())
}

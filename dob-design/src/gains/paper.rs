//! The paper's synthesis (controller.md §5, (27a–c)), with α = 1 and scalar gains.
//!
//! The fastest velocity-loop mode is k1/Mm and the fastest observer mode αLm/Mm, so the rate
//! allows k1 ≤ ωMm and αL ≤ ωMm (ω = speed/h). (27b) needs k1 > MM·(ε/(2γ) + CM/Mm) and
//! (27c) needs αLm > MM²δ/2: both gains are taken at the rate's limit, and the synthesis is
//! infeasible when that is not enough. Then ε/(2γ) takes half of (27b)'s slack; γ = 1/MM
//! (inside the range of V's other weights, 1/λmax(K2) … 1/Mm); Λ = λI with
//! λ = max(position_speed/h, 1) > ½ for (27a); K2 = ¼(αL)²/MM, stage 2 critically damped on
//! the heaviest inertia.

use super::{GainNeed, Infeasible, InfeasibleBy, SynthesisSettings};
use crate::bounds::certified::RegionBounds;
use crate::certificate::ConditionName;
use crate::controller::{GainValues, Gains, GainsError, ObserverGains};
use crate::structure::Structure;
use nalgebra::DMatrix;

/// Why the paper's synthesis failed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PaperError {
    #[error("{0}")]
    Infeasible(Infeasible),
    #[error("the synthesised gains are invalid: {0}")]
    Gains(#[from] GainsError),
}

/// Paper gains for the certified `bounds` at the settings' rate (module documentation).
pub fn synthesize(
    n: usize,
    bounds: &RegionBounds,
    settings: &SynthesisSettings,
) -> Result<Gains, PaperError> {
    let omega = settings.omega();
    let (m_min, m_max) = (bounds.m_eig_min.certified, bounds.m_eig_max.certified);
    let (cm, delta) = (
        bounds.c_norm_max.certified,
        bounds.minv_dot_norm_max.certified,
    );
    let allowed = omega * m_min;
    let infeasible = |condition, needed: f64| {
        PaperError::Infeasible(Infeasible {
            condition,
            allowed,
            gain: GainNeed::AtLeast {
                gain: needed,
                rate_hz: settings.rate_hz * needed / allowed,
            },
            velocity_scale: allowed / needed,
            try_weighted: true,
            shown_by: InfeasibleBy::Constraints,
        })
    };
    let k1_needed = m_max * cm / m_min;
    // `needed` may be NaN or infinite (an unbounded certified bound): infeasible then too.
    if allowed.partial_cmp(&k1_needed) != Some(std::cmp::Ordering::Greater) {
        return Err(infeasible(ConditionName::VelocityGain, k1_needed));
    }
    let l_needed = m_max * m_max * delta / 2.0;
    if allowed.partial_cmp(&l_needed) != Some(std::cmp::Ordering::Greater) {
        return Err(infeasible(ConditionName::ObserverGain, l_needed));
    }
    let identity = DMatrix::identity(n, n);
    let gamma = 1.0 / m_max;
    let slack = allowed / m_max - cm / m_min;
    let k2 = 0.25 * allowed * allowed / m_max;
    Ok(ObserverGains::new(GainValues {
        lambda: &identity * (settings.position_speed * settings.rate_hz).max(1.0),
        k1: &identity * allowed,
        l: &identity * allowed,
        k2: &identity * k2,
        gamma,
        alpha: 1.0,
        epsilon: gamma * slack,
        structure: Structure::Paper,
    })?
    .into())
}

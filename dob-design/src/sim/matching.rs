//! How the baselines get gains of the same bandwidth as the design (README, "dob simulate").
//!
//! All matching is done on the controllers' model with M frozen at M0 = M(q_d(0)), the start of
//! the reference, and at rest (C = 0):
//!
//! The momentum structure enters through the constant matrices it amounts to at M0
//! ([`Gains::frozen`]): K1 = k1 M0, αL = A M0, K2 = B M0 (controller.md §6c).
//!
//! * **CTC.** The design's law (2) gives ż1 = z2 − Λ z1 and M ż2 = −K1 z2 (controller.md §3),
//!   i.e. with K̄ = M0⁻¹ K1 (k1 I for the momentum structure) the error e = z1 obeys ë + (Λ + K̄) ė + K̄ Λ e = 0. Computed torque
//!   τ = M(q̈d − Kd ė − Kp e) + C q̇ + G gives ë + Kd ė + Kp e = 0, so Kd = Λ + K̄ and
//!   Kp = K̄ Λ give CTC exactly the design's tracking poles at M0 (the eigenvalues of Λ and K̄).
//! * **NDO** (Mohammadi et al. 2013, controller.md §8). Y = y·I with y = ½(ξ + 2βσ),
//!   σ ≥ λmax(M) and ξ ≥ sup‖Ṁ‖ the certified bounds of the design, and β the design's observer
//!   rate: the slowest stage-1 rate at M0, λmin(M0⁻¹ αL) (min aᵢ for the momentum structure,
//!   whose observer error obeys τ̃̇ = −A τ̃ + … at every state; the estimation error of stage 1 obeys
//!   τ̃̇ = −αL M⁻¹ τ̃ + …, the NDO's τ̃̇ = −Y M⁻¹ τ̃ + τ̇d). The NDO's observer is integrated by
//!   forward Euler at h like the reference controller's, whose error map I − h Y M⁻¹ has the
//!   eigenvalues 1 − h y/λ(M); a scalar y large enough for the heavy joints can make them
//!   negative (oscillating) or below −1 (unstable) on the light ones, which is the reason for the
//!   weighted structure (controller.md §6b). So y is capped at Mm/h (Mm ≤ λmin(M) on R, the
//!   certified bound), where the lightest direction becomes deadbeat; [`NdoGain`] says when,
//!   and which rate the formula still guarantees (none when Mm/h < ξ/2).
//! * **Exosystem DOB** (Chen 2004). Its observer gains are the design's own, αL for the
//!   disturbance and K2 for its rate (see [`super::baselines`]), so its error dynamics are
//!   the two-stage observer's plus the internal model of the known frequency ω. For the
//!   momentum structure, whose rates aᵢ hold at every M(q), the constant-gain DOB gets A M0 and
//!   B M0 scaled by Mm/λmax(M0): its rates, those of A M0 M(q)⁻¹ times the scale, then stay at
//!   or below the design's on all of R (unscaled they reach λmax(M0)/Mm times them away from
//!   M0, and its forward-Euler step diverges).

use nalgebra::{DMatrix, SymmetricEigen};

use crate::controller::Gains;

/// The CTC gains: ë + Kd ė + Kp e = 0.
#[derive(Clone, Debug, PartialEq)]
pub struct CtcGains {
    pub kp: DMatrix<f64>,
    pub kd: DMatrix<f64>,
}

/// Bounds over the region R that the NDO's gain formula uses (the design's certified bounds).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InertiaBounds {
    /// Mm ≤ λmin(M(q)) on R.
    pub m_eig_min: f64,
    /// σ: λmax(M(q)) ≤ σ on R.
    pub m_eig_max: f64,
    /// ξ: ‖Ṁ(q, q̇)‖₂ ≤ ξ on R.
    pub mdot_norm_max: f64,
}

/// The NDO's gain Y = y·I.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct NdoGain {
    /// The design's observer rate β the gain was asked for (s⁻¹).
    pub beta: f64,
    /// y = ½(ξ + 2βσ), or Mm/h when that is smaller.
    pub y: f64,
    /// Whether y was capped at Mm/h (module documentation).
    pub capped: bool,
    /// The rate Mohammadi's formula guarantees for this y, (y − ξ/2)/σ (s⁻¹): β when not
    /// capped; zero or negative when even y = ξ/2 is above the cap, and then the NDO runs with
    /// no convergence guarantee.
    pub guaranteed_rate: f64,
}

/// Everything the baselines are given.
#[derive(Clone, Debug, PartialEq)]
pub struct Matched {
    pub ctc: CtcGains,
    pub ndo: NdoGain,
    /// The frequency the exosystem DOB is told (rad/s); 0 models a constant or ramp.
    pub omega: f64,
    /// The exosystem DOB's observer gains on the disturbance and on its rate: the design's αL
    /// and K2 (for the momentum structure A M0 and B M0 scaled by Mm/λmax(M0), so that its
    /// rates stay below the design's on all of R).
    pub exosystem: (DMatrix<f64>, DMatrix<f64>),
}

/// Why the baselines cannot be matched.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum MatchError {
    #[error("the mass matrix at the start of the reference is not positive definite")]
    MassNotPositiveDefinite,
    /// A reference that starts far outside R (a prismatic joint near f64::MAX, say): the
    /// symmetric eigen-solver is never given a non-finite matrix, on which it need not
    /// terminate.
    #[error(
        "the mass matrix at the start of the reference, or the observer gain at it, is not finite"
    )]
    NonFinite,
}

impl Matched {
    /// The baselines' gains for the design's `gains` at the model's mass matrix `m0` (at the
    /// start of the reference), the design's `bounds`, the period `h` and the frequency `omega`
    /// given to the exosystem DOB.
    pub fn new(
        gains: &Gains,
        m0: &DMatrix<f64>,
        bounds: &InertiaBounds,
        h: f64,
        omega: f64,
    ) -> Result<Matched, MatchError> {
        let finite = |m: &DMatrix<f64>| m.iter().all(|x| x.is_finite());
        if !finite(m0) {
            return Err(MatchError::NonFinite);
        }
        let chol = m0
            .clone()
            .cholesky()
            .ok_or(MatchError::MassNotPositiveDefinite)?;
        let frozen = gains.frozen(m0);
        let k_bar = chol.solve(&frozen.k1);
        let ctc = CtcGains {
            kd: gains.lambda() + &k_bar,
            kp: &k_bar * gains.lambda(),
        };
        let rate = match gains {
            // λmin(M0⁻¹ αL) = λmin(R⁻¹ αL R⁻ᵀ) for M0 = R Rᵀ, a symmetric matrix.
            Gains::Observer(_) => {
                let r_inv = chol
                    .l()
                    .try_inverse()
                    .ok_or(MatchError::MassNotPositiveDefinite)?;
                let similar = &r_inv * &frozen.alpha_l * r_inv.transpose();
                let symmetric = (&similar + similar.transpose()) * 0.5;
                if !finite(&symmetric) {
                    return Err(MatchError::NonFinite);
                }
                SymmetricEigen::new(symmetric).eigenvalues.min()
            }
            // M0⁻¹(A M0) is similar to A.
            Gains::Momentum(g) => g.rates().min(),
        };
        let exosystem = match gains {
            Gains::Observer(_) => (frozen.alpha_l, frozen.k2),
            // A M0 and B M0 scaled by Mm/λmax(M0): the exosystem DOB's error map at M(q) has the
            // rates of A M0 M(q)⁻¹ times that scale, at most those of A, since
            // λmax(M0 M(q)⁻¹) ≤ λmax(M0)/Mm on R. Unscaled, M0 M(q)⁻¹ reaches λmax(M0)/Mm where
            // the arm moves away from M0, and its forward-Euler step diverges.
            Gains::Momentum(_) => {
                let m0_max = SymmetricEigen::new(m0.clone()).eigenvalues.max();
                let scale = bounds.m_eig_min / m0_max;
                (frozen.alpha_l * scale, frozen.k2 * scale)
            }
        };
        Ok(Matched {
            ctc,
            ndo: ndo_gain(rate, bounds, h),
            omega,
            exosystem,
        })
    }
}

/// y = ½(ξ + 2βσ) for the rate `beta`, capped at Mm/h (module documentation).
fn ndo_gain(beta: f64, bounds: &InertiaBounds, h: f64) -> NdoGain {
    let half_xi = 0.5 * bounds.mdot_norm_max;
    let formula = half_xi + beta * bounds.m_eig_max;
    let y_max = bounds.m_eig_min / h;
    let y = formula.min(y_max);
    NdoGain {
        beta,
        y,
        capped: formula > y_max,
        guaranteed_rate: (y - half_xi) / bounds.m_eig_max,
    }
}

//! The Lyapunov range and the radius r0 of controller.md §5 (and §6b): which starts are proven
//! to keep the state inside R.
//!
//! With E = [z1; z2; τ̃d; η̃], V lies between ½Bm‖E‖² and ½BM‖E‖², where
//! * paper (§5): Bm = min(ε, γ, α/MM, α/λmax(K2)), BM = max(ε, γ, α/Mm, α/λmin(K2));
//! * weighted (§6b): Bm = min(ε, γMm, α/MM, α/λmax(K2)), BM = max(ε, γMM, α/Mm, α/λmin(K2));
//! * momentum (§6c): Bm = min(ε, γMm, α, α/max bᵢ), BM = max(ε, γMM, α, α/min bᵢ), since its V
//!   weighs τ̃d by α (not αM⁻¹) and η̃ by αB⁻¹.
//!
//! While V does not increase, ‖E(t)‖ ≤ √(BM/Bm)·‖E(0)‖. Since q̇ = q̇d + z2 − Λz1,
//! ‖q̇‖₂ ≤ sup‖q̇d‖ + (1 + ‖Λ‖)‖E‖, and since q = qd + z1, |q_i − qd_i| ≤ ‖E‖. So every start
//! with ‖E(0)‖ ≤ r0,
//!
//! ```text
//! r0 = √(Bm/BM) · min( (v̄ − sup‖q̇d‖) / (1 + ‖Λ‖),  min_i m_i ),
//! ```
//!
//! keeps q̇ in the ball of radius v̄ = min_i v_i (inside the velocity box) and q within the
//! margins m_i by which the reference stays inside the limits of each limited joint: inside R,
//! where the conditions hold. Everything is rounded so that r0 is a lower bound.

use crate::bounds::enclosure::interval_matrix::eigen_range;
use crate::controller::{Coupling, Gains};
use crate::expr::Interval;
use crate::region::Region;

/// ½Bm‖E‖² ≤ V ≤ ½BM‖E‖², rounded outward (Bm down, BM up).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct LyapunovRange {
    pub lower: f64,
    pub upper: f64,
}

/// Bm and BM for the gains' structure, from certified Mm ≤ λmin(M) and MM ≥ λmax(M).
pub fn lyapunov_range(gains: &Gains, m_min: f64, m_max: f64) -> LyapunovRange {
    let p = Interval::point;
    let (eps, gamma, alpha) = (p(gains.epsilon()), p(gains.gamma()), p(gains.alpha()));
    let (lower, upper) = match gains {
        Gains::Observer(g) => {
            let (k2_min, k2_max) = eigen_range(g.k2());
            // z2's weight in V is γW, W the observer's coupling weight.
            let (gamma_lo, gamma_hi) = match g.structure().coupling() {
                Coupling::Mass => (gamma * p(m_min), gamma * p(m_max)),
                Coupling::Identity => (gamma, gamma),
            };
            (
                [eps, gamma_lo, alpha / p(m_max), alpha / p(k2_max)],
                [eps, gamma_hi, alpha / p(m_min), alpha / p(k2_min)],
            )
        }
        Gains::Momentum(g) => {
            let b = g.stage_two_rates();
            (
                [eps, gamma * p(m_min), alpha, alpha / p(b.max())],
                [eps, gamma * p(m_max), alpha, alpha / p(b.min())],
            )
        }
    };
    LyapunovRange {
        lower: lower.iter().map(|x| x.lo).fold(f64::INFINITY, f64::min),
        upper: upper
            .iter()
            .map(|x| if x.hi.is_nan() { f64::INFINITY } else { x.hi })
            .fold(f64::NEG_INFINITY, f64::max),
    }
}

/// r0 and its two limits (module documentation).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Attraction {
    /// The radius: every start with ‖E(0)‖ ≤ r0 stays in R.
    pub r0: f64,
    /// √(BM/Bm): the largest growth of ‖E‖ while V does not increase.
    pub growth: f64,
    /// (v̄ − sup‖q̇d‖)/(1 + ‖Λ‖): how far E may grow before q̇ could leave the velocity ball.
    pub velocity_room: f64,
    /// min_i m_i over limited joints (∞ when all turn fully).
    pub position_room: f64,
}

/// r0 for `range` on `region`, with the gains' Λ. Zero when the range is degenerate (Bm ≤ 0,
/// e.g. a bound of Mm that is not positive) or the reference leaves no room.
pub fn attraction(range: LyapunovRange, region: &Region, gains: &Gains) -> Attraction {
    let p = Interval::point;
    let (_, lambda_max) = eigen_range(gains.lambda());
    let velocity_room =
        ((p(region.velocity_ball_radius()) - p(region.ref_qd_max())) / (p(1.0) + p(lambda_max))).lo;
    let position_room = (0..region.dof())
        .filter_map(|i| region.position_margin(i))
        .fold(f64::INFINITY, f64::min);
    let ratio = p(range.lower) / p(range.upper);
    let root = if range.lower > 0.0 && range.upper.is_finite() {
        ratio.sqrt().lo
    } else {
        0.0
    };
    let room = velocity_room.min(position_room).max(0.0);
    Attraction {
        r0: (p(root) * p(room)).lo.max(0.0),
        growth: if root > 0.0 {
            (p(1.0) / p(root)).hi
        } else {
            f64::INFINITY
        },
        velocity_room,
        position_room,
    }
}

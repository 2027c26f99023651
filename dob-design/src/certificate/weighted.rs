//! The inertia-weighted certificate, controller.md §6b: (6w) with the skew property.
//!
//! For τ̈d = 0 and w = M⁻¹τ̃d, V̇ = −[z1; z2]ᵀP[z1; z2] − α wᵀ(αL + ½Ṁ(q, q̇))w with
//! P = [[εΛ, −ε/2·I], [−ε/2·I, γK1]]. Two conditions:
//!
//! * **Tracking block**: λmin(P) > 0, a constant matrix, bounded rigorously.
//! * **Observer LMI**: αL + ½Ṁ(q, q̇) ≻ 0 on R. With T ≈ (αL)^{-1/2} (any symmetric T works,
//!   floating point is fine), W = T(αL)T ⪰ (1 − η)I rigorously, and ν ≥ ½‖TṀ(q, q̇)T‖₂ on R
//!   from the branch and bound of [`crate::bounds::enclosure::objectives::VelocityNorm`]:
//!   αL = T⁻¹WT⁻¹ ⪰ (1 − η)T⁻² and ½Ṁ ⪰ −νT⁻², so αL + ½Ṁ ⪰ ((1 − η) − ν)T⁻² ≻ 0 whenever
//!   the value (1 − η) − ν is positive. Scaling L by s scales ν by 1/s: the condition's
//!   boundary is at s = ν/(1 − η). Both are lower bounds of f = λmin(T(αL + ½Ṁ)T) over R; when
//!   the norm bound cannot prove f > 0 (it adds up the worst velocity directions one by one),
//!   Taylor models decide f > θ box by box and vertex by vertex
//!   ([`crate::bounds::observer::observer_value`]).
//!
//! Decay: with p = λmin(P) and ℓ = ((1 − η) − ν)·λmin(T⁻²) ≤ λmin(αL + ½Ṁ),
//! −V̇ ≥ p(‖z1‖² + ‖z2‖²) + αℓ‖w‖² and V₀ ≤ ½ε‖z1‖² + ½γMM‖z2‖² + ½αMM‖w‖², so
//! ρ = min(p/ε, p/(γMM), ℓ/MM).

use super::{Conditions, Inputs};
use crate::bounds::enclosure::interval_matrix::eigen_range;
use crate::bounds::enclosure::interval_matrix::{lambda_min_lower, SymmetricIntervalMatrix};
use crate::bounds::observer::{observer_scaling, observer_terms, observer_value};
use crate::condition::{Condition, ConditionName, Evidence, Relation};
use crate::controller::ObserverGains;
use crate::expr::Interval;

/// The weighted structure's [`Conditions`].
pub struct Weighted;

/// λmin(P) of the tracking block, rigorously (lower bound).
pub fn tracking_block_lower(inputs: &Inputs<ObserverGains>) -> f64 {
    let g = inputs.gains;
    let n = g.dof();
    let p = Interval::point;
    let (eps, gamma) = (p(g.epsilon()), p(g.gamma()));
    let block = SymmetricIntervalMatrix::from_lower_fn(2 * n, |i, j| match (i < n, j < n) {
        (true, true) => eps * p(g.lambda()[(i, j)]),
        (false, false) => gamma * p(g.k1()[(i - n, j - n)]),
        _ if i - n == j => -(eps * p(0.5)),
        _ => p(0.0),
    });
    lambda_min_lower(&block)
}

impl Conditions<ObserverGains> for Weighted {
    fn conditions(&self, inputs: &Inputs<ObserverGains>, _h: f64) -> Vec<Condition> {
        let g = inputs.gains;
        let (forms, region, budget) = (inputs.whole.forms(), inputs.region, inputs.settings.budget);
        let o = observer_terms(forms, region, g.alpha(), g.l(), budget);
        let (lmi, sampled) = observer_value(forms, region, &(g.l() * g.alpha()), budget, &o);
        vec![
            Condition::new(
                ConditionName::TrackingBlock,
                tracking_block_lower(inputs),
                Relation::Above,
                0.0,
                Evidence::Certified,
            ),
            Condition::new(
                ConditionName::ObserverLmi,
                lmi,
                Relation::Above,
                0.0,
                Evidence::Certified,
            )
            .with_sampled(sampled),
        ]
    }

    fn decay_rate(&self, inputs: &Inputs<ObserverGains>, conditions: &[Condition]) -> f64 {
        let find = |name| conditions.iter().find(|c| c.name == name);
        let (Some(block), Some(lmi)) = (
            find(ConditionName::TrackingBlock),
            find(ConditionName::ObserverLmi),
        ) else {
            return 0.0;
        };
        if !(block.holds && lmi.holds) {
            return 0.0;
        }
        let g = inputs.gains;
        let p = Interval::point;
        // λmin(T⁻²) = 1/λmax(T)², T symmetric positive definite.
        let o_scale = {
            let (_, t_max) = eigen_range(&observer_scaling(&(g.l() * g.alpha())));
            (p(1.0) / (p(t_max) * p(t_max))).lo
        };
        let ell = (p(lmi.value) * p(o_scale)).lo;
        let m_max = p(inputs.bounds.m_eig_max.certified);
        [
            p(block.value) / p(g.epsilon()),
            p(block.value) / (p(g.gamma()) * m_max),
            p(ell) / m_max,
        ]
        .iter()
        .map(|x| x.lo)
        .fold(f64::INFINITY, f64::min)
        .max(0.0)
    }
}

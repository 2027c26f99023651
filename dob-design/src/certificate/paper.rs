//! The paper's certificate, controller.md §5: conditions (27a–c) from the norm bounds
//! Mm, MM, CM and δ, for K1 = k1·I.
//!
//! With λ1 = ε(Λm − ½), λ2 = γk1/MM − γCM/Mm − ε/2 and λ3 = α²Lm/MM² − αδ/2,
//! V̇ ≤ −λ1‖z1‖² − λ2‖z2‖² − λ3‖τ̃d‖² for τ̈d = 0, and V₀ ≤ ½ε‖z1‖² + ½γ‖z2‖² + ½(α/Mm)‖τ̃d‖²,
//! so V̇ ≤ −2ρV₀ with ρ = min(λ1/ε, λ2/γ, λ3·Mm/α). The step z2ᵀM⁻¹K1z2 ≥ (k1/MM)‖z2‖² holds
//! only for a scalar K1: any other K1 fails the certificate's first condition.

use super::{Conditions, Inputs};
use crate::bounds::enclosure::interval_matrix::eigen_range;
use crate::condition::{Condition, ConditionName, Evidence, Relation};
use crate::controller::ObserverGains;
use crate::expr::Interval;

/// The paper structure's [`Conditions`].
pub struct Paper;

/// How far K1 is from k1·I: max |K1 − k̄ I| / k̄, with k̄ the mean of its diagonal.
fn scalar_defect(k1: &nalgebra::DMatrix<f64>) -> f64 {
    let n = k1.nrows();
    let mean = k1.diagonal().mean();
    let worst = (0..n)
        .flat_map(|i| (0..n).map(move |j| (i, j)))
        .map(|(i, j)| (k1[(i, j)] - if i == j { mean } else { 0.0 }).abs())
        .fold(0.0, f64::max);
    worst / mean
}

/// The certified ingredients of (27a–c), rounded so that each value is a lower bound and each
/// threshold an upper bound.
struct Terms {
    lambda_m: f64,
    k1_over_mm: f64,
    k1_threshold: f64,
    l_over_mm2: f64,
    l_threshold: f64,
}

fn terms(inputs: &Inputs<ObserverGains>) -> Terms {
    let g = inputs.gains;
    let b = inputs.bounds;
    let p = Interval::point;
    let (mm, m_max) = (p(b.m_eig_min.certified), p(b.m_eig_max.certified));
    let (cm, delta) = (p(b.c_norm_max.certified), p(b.minv_dot_norm_max.certified));
    let (lambda_m, _) = eigen_range(g.lambda());
    let (k1_m, _) = eigen_range(g.k1());
    let (l_m, _) = eigen_range(g.l());
    let (eps, gamma, alpha) = (p(g.epsilon()), p(g.gamma()), p(g.alpha()));
    let up = |x: Interval| if x.hi.is_nan() { f64::INFINITY } else { x.hi };
    Terms {
        lambda_m,
        k1_over_mm: (p(k1_m) / m_max).lo,
        k1_threshold: up(eps / (p(2.0) * gamma) + cm / mm),
        l_over_mm2: (alpha * p(l_m) / (m_max * m_max)).lo,
        l_threshold: up(delta / p(2.0)),
    }
}

/// λ1, λ2, λ3 of (27a–c), rounded down.
pub fn lambdas(inputs: &Inputs<ObserverGains>) -> [f64; 3] {
    let g = inputs.gains;
    let t = terms(inputs);
    let p = Interval::point;
    let (eps, gamma, alpha) = (p(g.epsilon()), p(g.gamma()), p(g.alpha()));
    [
        (eps * (p(t.lambda_m) - p(0.5))).lo,
        (gamma * (p(t.k1_over_mm) - p(t.k1_threshold))).lo,
        (alpha * (p(t.l_over_mm2) - p(t.l_threshold))).lo,
    ]
}

impl Conditions<ObserverGains> for Paper {
    fn conditions(&self, inputs: &Inputs<ObserverGains>, _h: f64) -> Vec<Condition> {
        let t = terms(inputs);
        vec![
            Condition::new(
                ConditionName::ScalarVelocityGain,
                scalar_defect(inputs.gains.k1()),
                Relation::Below,
                1e-12,
                Evidence::Certified,
            ),
            Condition::new(
                ConditionName::PositionGain,
                t.lambda_m,
                Relation::Above,
                0.5,
                Evidence::Certified,
            ),
            Condition::new(
                ConditionName::VelocityGain,
                t.k1_over_mm,
                Relation::Above,
                t.k1_threshold,
                Evidence::Certified,
            ),
            Condition::new(
                ConditionName::ObserverGain,
                t.l_over_mm2,
                Relation::Above,
                t.l_threshold,
                Evidence::Certified,
            ),
        ]
    }

    fn decay_rate(&self, inputs: &Inputs<ObserverGains>, conditions: &[Condition]) -> f64 {
        let certified_hold = conditions
            .iter()
            .filter(|c| c.evidence == Evidence::Certified)
            .all(|c| c.holds);
        if !certified_hold {
            return 0.0;
        }
        let g = inputs.gains;
        let [l1, l2, l3] = lambdas(inputs);
        let p = Interval::point;
        let mm = p(inputs.bounds.m_eig_min.certified);
        [
            p(l1) / p(g.epsilon()),
            p(l2) / p(g.gamma()),
            p(l3) * mm / p(g.alpha()),
        ]
        .iter()
        .map(|x| x.lo)
        .fold(f64::INFINITY, f64::min)
        .max(0.0)
    }
}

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
//!   Taylor models decide f > θ box by box and vertex by vertex ([`observer_value`]).
//!
//! Decay: with p = λmin(P) and ℓ = ((1 − η) − ν)·λmin(T⁻²) ≤ λmin(αL + ½Ṁ),
//! −V̇ ≥ p(‖z1‖² + ‖z2‖²) + αℓ‖w‖² and V₀ ≤ ½ε‖z1‖² + ½γMM‖z2‖² + ½αMM‖w‖², so
//! ρ = min(p/ε, p/(γMM), ℓ/MM).

use super::{Conditions, Inputs};
use crate::bounds::certified::root_box;
use crate::bounds::enclosure::interval_matrix::eigen_range;
use crate::bounds::enclosure::interval_matrix::{lambda_min_lower, SymmetricIntervalMatrix};
use crate::bounds::enclosure::objectives::{
    affordable_boxes, box_weight, RateMatrix, VelocityNorm,
};
use crate::bounds::enclosure::search::{search, SearchSettings};
use crate::bounds::observer::ObserverCondition;
use crate::bounds::Sense;
use crate::condition::{Condition, ConditionName, Evidence, Relation};
use crate::controller::ObserverGains;
use crate::expr::Interval;
use nalgebra::DMatrix;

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

/// T ≈ (αL)^{-1/2} by the symmetric eigendecomposition of αL (floating point: any T is sound).
/// Where αL is not finite (α and L near f64::MAX), T = I: nalgebra's symmetric eigen-solver is
/// never given a non-finite matrix, on which it need not terminate.
pub fn observer_scaling(inputs: &Inputs<ObserverGains>) -> DMatrix<f64> {
    let al = inputs.gains.l() * inputs.gains.alpha();
    if !al.iter().all(|x| x.is_finite()) {
        return DMatrix::identity(al.nrows(), al.ncols());
    }
    let e = al.symmetric_eigen();
    let d = DMatrix::from_diagonal(&e.eigenvalues.map(|x| 1.0 / x.sqrt()));
    let t = &e.eigenvectors * d * e.eigenvectors.transpose();
    (&t + t.transpose()) * 0.5
}

/// The observer condition's parts: 1 − η, ν certified on R, its sampled value and where
/// that was met (in the coordinates of the bound forms' joints).
pub struct ObserverTerms {
    pub one_minus_eta: f64,
    pub nu: f64,
    pub nu_sampled: f64,
    pub at: Vec<f64>,
    /// The work of the search of ν, in reference boxes
    /// ([`crate::bounds::enclosure::objectives::box_weight`]).
    pub work: usize,
}

/// The search of ν over R (module documentation).
pub fn observer_terms(inputs: &Inputs<ObserverGains>) -> ObserverTerms {
    let g = inputs.gains;
    let n = g.dof();
    let t = observer_scaling(inputs);
    let p = Interval::point;
    let al = SymmetricIntervalMatrix::from_lower_fn(n, |i, j| p(g.alpha()) * p(g.l()[(i, j)]));
    let one_minus_eta = lambda_min_lower(&al.congruence(&t));
    let qd_max: Vec<f64> = inputs.region.joints().iter().map(|j| j.qd_max()).collect();
    let objective = VelocityNorm {
        forms: inputs.forms,
        matrix: RateMatrix::WeightedMassRate(t.clone()),
        qd_max,
    };
    // ‖TṀT‖ ≤ 2ν: stop once ν is proven below 95 % of 1 − η, or refuted above it.
    let threshold = 2.0 * one_minus_eta * 0.95;
    let settings = SearchSettings {
        tolerance: 0.05,
        absolute: 0.0,
        max_boxes: affordable_boxes(inputs.forms, norm_boxes(inputs.settings.budget)),
        seed: None,
        decide: Some(threshold),
    };
    let r = search(
        &objective,
        root_box(inputs.forms, inputs.region),
        Sense::Max,
        &settings,
        &|_| {},
    );
    ObserverTerms {
        one_minus_eta,
        nu: (p(r.certified) * p(0.5)).hi,
        nu_sampled: 0.5 * r.sampled,
        at: r.at,
        work: r.boxes * box_weight(inputs.forms),
    }
}

/// The boxes of the norm search of ν within a certificate's `budget`: [`NORM_BOXES`], or
/// [`NORM_SHARE`] of the budget when that is more, and never more than the budget. What it
/// leaves goes to the Taylor-model decisions. The norm bound decides the robots it can decide
/// within a few thousand boxes; where it cannot, more rarely help (it adds up the worst
/// velocity directions one by one).
fn norm_boxes(budget: usize) -> usize {
    NORM_BOXES
        .max((budget as f64 * NORM_SHARE) as usize)
        .min(budget)
        .max(1)
}

/// The boxes the norm search of ν may always take: enough for the robots that the norm bound
/// decides at all.
const NORM_BOXES: usize = 4096;

/// The share of the certificate's budget the norm search may take beyond [`NORM_BOXES`].
const NORM_SHARE: f64 = 0.1;

/// The observer condition's certified value, a lower bound of min over R of
/// f = λmin(T(αL + ½Ṁ)T): (1 − η) − ν from the norm search, and when that does not prove
/// f > 0 while the sampled states do not refute it, the best of that and the Taylor-model
/// decisions of f > θ ([`crate::bounds::observer`]): the norm bound adds up the
/// worst cases of the velocity directions, the models keep their cancellations. Also the
/// sampled minimum.
///
/// The decisions run at [`THRESHOLDS`] of the sampled minimum in turn, the lowest first: a low
/// θ needs the fewest boxes, so the condition is proven as soon as it can be, and the boxes
/// left raise the value (and with it ρ). Each decision gets what the norm search and the
/// decisions before it left of the certificate's budget. A decision stopped by its boxes still
/// gives a lower bound (the worst box of its cover), so the value is the largest of them all.
fn observer_value(inputs: &Inputs<ObserverGains>, terms: &ObserverTerms) -> (f64, f64) {
    let p = Interval::point;
    let by_norm = (p(terms.one_minus_eta) - p(terms.nu)).lo;
    let sampled = terms.one_minus_eta - terms.nu_sampled;
    if by_norm > 0.0 || sampled.is_nan() || sampled <= 0.0 {
        return (by_norm, sampled);
    }
    let g = inputs.gains;
    let qd_max: Vec<f64> = inputs.region.joints().iter().map(|j| j.qd_max()).collect();
    let (alpha_l, scaling) = (g.l() * g.alpha(), observer_scaling(inputs));
    let root = root_box(inputs.forms, inputs.region);
    let (mut value, mut worst) = (by_norm, sampled);
    let mut left = inputs.settings.budget.saturating_sub(terms.work);
    for fraction in THRESHOLDS {
        if left == 0 {
            break;
        }
        let theta = fraction * sampled;
        let Ok(objective) = ObserverCondition::new(
            inputs.forms,
            &alpha_l,
            &scaling,
            &qd_max,
            theta,
            MODEL_ORDER,
        ) else {
            break;
        };
        let settings = SearchSettings {
            tolerance: 0.0,
            absolute: 0.0,
            max_boxes: affordable_boxes(inputs.forms, left),
            seed: None,
            decide: Some(theta),
        };
        let r = search(&objective, root.clone(), Sense::Min, &settings, &|_| {});
        value = value.max(r.certified);
        worst = worst.min(r.sampled);
        left = left.saturating_sub(r.boxes * box_weight(inputs.forms));
        if !r.converged {
            break;
        }
    }
    (value, worst)
}

/// The thresholds θ of the observer decisions, as fractions of the sampled minimum of f.
const THRESHOLDS: [f64; 2] = [0.125, 0.5];

/// Order of the Taylor models of the observer decision.
const MODEL_ORDER: usize = 4;

impl Conditions<ObserverGains> for Weighted {
    fn conditions(&self, inputs: &Inputs<ObserverGains>, _h: f64) -> Vec<Condition> {
        let o = observer_terms(inputs);
        let (lmi, sampled) = observer_value(inputs, &o);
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
            let (_, t_max) = eigen_range(&observer_scaling(inputs));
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

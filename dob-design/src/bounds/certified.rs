//! The five bounds of controller.md §5 over R, certified by branch and bound and reported
//! beside their sampled estimates.
//!
//! Each bound runs its own [`search`] to a relative tolerance; all of them share one budget of
//! box evaluations, handed out by [`BudgetWeights`]: each search gets the part of what is left
//! that its weight is of the weights still to come (its own, the later bounds' and the work
//! after the bounds that the same budget must leave boxes for), so boxes one search does not
//! use go to the later ones. The budget is a count, never a time, so the bounds are the same
//! on any machine. A bound whose search stopped on the budget is still sound (the worst bound
//! over a cover of R), only further from its sampled value; the [`Bound`] says so.
//!
//! The sampled value of each bound is the better of the estimate of [`super::sampled`]
//! (quasi-random samples of the numeric reference dynamics, locally refined) and the values
//! the search met at box centres (the closed forms).

use super::energy_ratio::{energy_ceiling, inertia_floor};
use super::forms::{BoundForms, QBox};
use super::inertia_ceiling::inertia_ceiling;
use super::objectives::{Extreme, MassEigen, RateMatrix, VelocityNorm};
use super::sampled::SampledBounds;
use super::search::{search, BoxObjective, SearchResult, SearchSettings, Tighter};
use super::taylor_model::TaylorEigen;
use super::Sense;
use crate::expr::Interval;
use crate::region::Region;
use crate::robot::{Coord, Robot};

/// A certified bound beside its sampled estimate.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Bound {
    pub sense: Sense,
    /// Sound for every state of R: a lower bound of a minimum, an upper bound of a maximum.
    pub certified: f64,
    /// Attained at a sampled state: an upper bound of a minimum, a lower bound of a maximum.
    pub sampled: f64,
    /// Boxes the branch and bound evaluated.
    pub boxes: usize,
    /// Whether the relative gap reached the tolerance before the budget ran out.
    pub converged: bool,
}

impl Bound {
    /// The relative gap |certified − sampled| / |sampled| (0 when both are 0).
    pub fn gap(&self) -> f64 {
        let d = (self.certified - self.sampled).abs();
        if d == 0.0 {
            0.0
        } else {
            d / self.sampled.abs()
        }
    }
}

/// The bounds of controller.md §5 over R.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct RegionBounds {
    /// Mm ≤ λmin(M(q)).
    pub m_eig_min: Bound,
    /// MM ≥ λmax(M(q)).
    pub m_eig_max: Bound,
    /// CM ≥ ‖C(q, q̇)‖₂.
    pub c_norm_max: Bound,
    /// ≥ ‖Ṁ(q, q̇)‖₂.
    pub mdot_norm_max: Bound,
    /// δ ≥ ‖d/dt M⁻¹‖₂.
    pub minv_dot_norm_max: Bound,
}

/// How one budget of boxes is shared between the five searches and the work after them (module
/// documentation): non-negative weights, not all zero.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BudgetWeights {
    /// Mm, MM, CM, max ‖Ṁ‖₂ and δ, in the order the searches run.
    pub bounds: [f64; 5],
    /// The work after the bounds that the budget must leave boxes for.
    pub after: f64,
}

impl BudgetWeights {
    /// Equal weights for the five bounds, nothing after them.
    pub const EQUAL: BudgetWeights = BudgetWeights {
        bounds: [1.0; 5],
        after: 0.0,
    };

    /// The part of what is left that search `k` gets.
    fn share(&self, k: usize) -> f64 {
        let still: f64 = self.bounds[k..].iter().sum::<f64>() + self.after;
        if still > 0.0 {
            self.bounds[k] / still
        } else {
            0.0
        }
    }
}

/// How far the searches go.
#[derive(Clone, Copy, Debug)]
pub struct BoundSettings {
    /// Relative gap at which a search stops.
    pub tolerance: f64,
    /// Box evaluations for the five searches and the work after them together.
    pub budget: usize,
    /// How the budget is shared.
    pub weights: BudgetWeights,
}

impl Default for BoundSettings {
    /// 1 % gap, 60 000 boxes in all, in equal shares.
    fn default() -> BoundSettings {
        BoundSettings {
            tolerance: 0.01,
            budget: 60_000,
            weights: BudgetWeights::EQUAL,
        }
    }
}

/// Which bound a search is working on, for progress reports.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BoundName {
    MEigMin,
    MEigMax,
    CNormMax,
    MdotNormMax,
    MinvDotNormMax,
}

impl BoundName {
    /// The key of the design record (`bounds` object).
    pub fn key(self) -> &'static str {
        match self {
            BoundName::MEigMin => "M_eig_min",
            BoundName::MEigMax => "M_eig_max",
            BoundName::CNormMax => "C_norm_max",
            BoundName::MdotNormMax => "Mdot_norm_max",
            BoundName::MinvDotNormMax => "Minv_dot_norm_max",
        }
    }
}

/// The floor of λmin(M) of [`super::energy_ratio`] for the robot on `region`.
pub fn mass_floor(robot: &Robot, region: &Region) -> f64 {
    inertia_floor(robot, &prismatic_stroke(robot, region))
}

/// The ceiling of λmax(M) for the robot on `region`: the smaller of the proven bound of
/// [`super::energy_ratio`] and the lever arms' of [`super::inertia_ceiling`].
pub fn mass_ceiling(robot: &Robot, region: &Region) -> f64 {
    let stroke = prismatic_stroke(robot, region);
    let arms = inertia_ceiling(robot, &|b| {
        let s = stroke(b);
        s.lo.abs().max(s.hi.abs())
    });
    energy_ceiling(robot, &stroke).map_or(arms, |c| c.min(arms))
}

/// The range on `region` of each prismatic body's joint coordinate (body index → range;
/// m q + offset for a mimic joint).
fn prismatic_stroke<'a>(robot: &'a Robot, region: &Region) -> impl Fn(usize) -> Interval + 'a {
    let sides = region.q_box();
    move |b: usize| match robot.bodies[b].coord {
        Coord::Independent(i) => sides[i],
        Coord::Mimic {
            master,
            multiplier,
            offset,
        } => Interval::point(multiplier) * sides[master] + Interval::point(offset),
    }
}

/// The root box of the searches: [`Region::bound_box`] (the position box of R, sides wider
/// than a turn cut to one where the dynamics are periodic) over the joints M depends on.
pub fn root_box(forms: &BoundForms, region: &Region) -> QBox {
    let sides = region.bound_box();
    let (lo, hi) = forms
        .joints()
        .iter()
        .map(|&j| (sides[j].lo, sides[j].hi))
        .unzip();
    QBox::new(lo, hi)
}

/// Order of the Taylor models of M, and the relative precision at which a box's eigenvalue
/// bound stops improving ([`TaylorEigen`]).
const MODEL_ORDER: usize = 4;
const MODEL_PRECISION: f64 = 2.5e-3;

/// The bound of an extreme eigenvalue of M on a box: the tighter of the centred and
/// second-order forms of [`MassEigen`] and the Taylor models of [`TaylorEigen`] (the latter
/// win on the wide boxes of many joints), or the former alone when the robot has too many
/// joints for a model basis. `everywhere` bounds the extreme at every configuration.
fn mass_eigen<'a>(
    forms: &'a BoundForms,
    extreme: Extreme,
    sense: Sense,
    everywhere: f64,
) -> Box<dyn BoxObjective + 'a> {
    let forms_only = MassEigen {
        forms,
        extreme,
        everywhere,
    };
    match TaylorEigen::new(forms, extreme, everywhere, MODEL_ORDER, MODEL_PRECISION) {
        Ok(models) => Box::new(Tighter {
            sense,
            first: forms_only,
            second: models,
        }),
        Err(_) => Box::new(forms_only),
    }
}

/// The five bounds over `region`. `floor` and `ceiling` are bounds of λmin(M) and λmax(M)
/// valid everywhere ([`super::energy_ratio`], [`mass_ceiling`]), under every box's bound of
/// Mm and over every box's bound of MM.
/// `progress(name, partial)` is called as each search goes.
pub fn certified_bounds(
    forms: &BoundForms,
    floor: f64,
    ceiling: f64,
    region: &Region,
    sampled: &SampledBounds,
    settings: &BoundSettings,
    progress: &dyn Fn(BoundName, &SearchResult),
) -> RegionBounds {
    let qd_max: Vec<f64> = region.joints().iter().map(|j| j.qd_max()).collect();
    let norm = |matrix| VelocityNorm {
        forms,
        matrix,
        qd_max: qd_max.clone(),
    };
    let jobs: [(BoundName, Box<dyn BoxObjective + '_>, Sense, f64); 5] = [
        (
            BoundName::MEigMin,
            mass_eigen(forms, Extreme::Smallest, Sense::Min, floor),
            Sense::Min,
            sampled.m_eig_min.value,
        ),
        (
            BoundName::MEigMax,
            mass_eigen(forms, Extreme::Largest, Sense::Max, ceiling),
            Sense::Max,
            sampled.m_eig_max.value,
        ),
        (
            BoundName::CNormMax,
            Box::new(norm(RateMatrix::Coriolis)),
            Sense::Max,
            sampled.c_norm_max.value,
        ),
        (
            BoundName::MdotNormMax,
            Box::new(norm(RateMatrix::MassRate)),
            Sense::Max,
            sampled.mdot_norm_max.value,
        ),
        (
            BoundName::MinvDotNormMax,
            Box::new(norm(RateMatrix::InverseRate)),
            Sense::Max,
            sampled.minv_dot_norm_max.value,
        ),
    ];
    let mut results: Vec<Bound> = Vec::with_capacity(jobs.len());
    let mut left = settings.budget;
    for (k, (name, objective, sense, estimate)) in jobs.into_iter().enumerate() {
        // At least one box: the root's bound, which every search needs.
        let share = ((left as f64 * settings.weights.share(k)) as usize).max(1);
        let search_settings = SearchSettings {
            tolerance: settings.tolerance,
            absolute: 0.0,
            max_boxes: share,
            seed: Some(estimate),
            decide: None,
        };
        let r = search(
            objective.as_ref(),
            root_box(forms, region),
            sense,
            &search_settings,
            &|partial| progress(name, partial),
        );
        results.push(Bound {
            sense,
            certified: r.certified,
            sampled: r.sampled,
            boxes: r.boxes,
            converged: r.converged,
        });
        left = left.saturating_sub(r.boxes);
    }
    RegionBounds {
        m_eig_min: results[0],
        m_eig_max: results[1],
        c_norm_max: results[2],
        mdot_norm_max: results[3],
        minv_dot_norm_max: results[4],
    }
}

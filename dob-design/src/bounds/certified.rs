//! The five bounds of controller.md §5 over R, certified by branch and bound and reported
//! beside their sampled estimates.
//!
//! Each bound runs its own [`search`] to a relative tolerance; all of them share one budget of
//! box evaluations, counted in reference boxes ([`box_weight`]: a box of a part larger than
//! a 7-joint arm counts as several) and handed out by [`BudgetWeights`]: each search gets the
//! part of what is left that its weight is of the weights still to come (its own, the later bounds' and the work
//! after the bounds that the same budget must leave boxes for), so boxes one search does not
//! use go to the later ones. The budget is a count, never a time, so the bounds are the same
//! on any machine. A bound whose search stopped on the budget is still sound (the worst bound
//! over a cover of R), only further from its sampled value; the [`Bound`] says so.
//!
//! The sampled value of each bound is the better of the estimate of [`super::sampled`]
//! (quasi-random samples of the numeric reference dynamics, locally refined) and the values
//! the search met at box centres (the closed forms).

use super::enclosure::forms::{BoundForms, QBox};
use super::enclosure::objectives::{
    affordable_boxes, box_weight, Extreme, MassEigen, RateMatrix, VelocityNorm,
};
use super::enclosure::search::{search, BoxObjective, SearchResult, SearchSettings, Tighter};
use super::inertia::ceiling::inertia_ceiling;
use super::inertia::energy_ratio::{energy_ceiling, inertia_floor};
use super::inertia::mass_eigenvalues::TaylorEigen;
use super::sampled::SampledBounds;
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
    /// Their work in reference boxes, what the budget counts ([`box_weight`]).
    #[serde(skip)]
    pub work: usize,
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

/// The floor of λmin(M) of [`super::inertia::energy_ratio`] for the robot on `region`.
pub fn mass_floor(robot: &Robot, region: &Region) -> f64 {
    inertia_floor(robot, &prismatic_stroke(robot, region))
}

/// The ceiling of λmax(M) for the robot on `region`: the smaller of the proven bound of
/// [`super::inertia::energy_ratio`] and the lever arms' of [`super::inertia::ceiling`].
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
pub(crate) fn prismatic_stroke<'a>(
    robot: &'a Robot,
    region: &Region,
) -> impl Fn(usize) -> Interval + 'a {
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

/// One diagonal block of M over its part of R: the closed forms, the region and the sampled
/// estimates of an independent subtree ([`super::subtrees`]), or of the whole robot when it is one
/// part, with its `floor` and `ceiling`, bounds of λmin(M) and λmax(M) of the block valid
/// everywhere ([`super::inertia::energy_ratio`], [`mass_ceiling`]), under every box's bound of Mm
/// and over every box's bound of MM.
pub struct Block<'a> {
    pub forms: &'a BoundForms,
    pub region: &'a Region,
    pub sampled: &'a SampledBounds,
    pub floor: f64,
    pub ceiling: f64,
}

impl BoundName {
    /// The order the searches run in.
    const ALL: [BoundName; 5] = [
        BoundName::MEigMin,
        BoundName::MEigMax,
        BoundName::CNormMax,
        BoundName::MdotNormMax,
        BoundName::MinvDotNormMax,
    ];

    fn sense(self) -> Sense {
        match self {
            BoundName::MEigMin => Sense::Min,
            _ => Sense::Max,
        }
    }
}

impl Block<'_> {
    /// The sampled estimate of the bound `name` on this block.
    fn estimate(&self, name: BoundName) -> f64 {
        let s = self.sampled;
        match name {
            BoundName::MEigMin => s.m_eig_min.value,
            BoundName::MEigMax => s.m_eig_max.value,
            BoundName::CNormMax => s.c_norm_max.value,
            BoundName::MdotNormMax => s.mdot_norm_max.value,
            BoundName::MinvDotNormMax => s.minv_dot_norm_max.value,
        }
    }

    /// The branch-and-bound objective of the bound `name` on this block.
    fn objective(&self, name: BoundName) -> Box<dyn BoxObjective + '_> {
        let norm = |matrix| {
            Box::new(VelocityNorm {
                forms: self.forms,
                matrix,
                qd_max: self.region.joints().iter().map(|j| j.qd_max()).collect(),
            })
        };
        match name {
            BoundName::MEigMin => mass_eigen(self.forms, Extreme::Smallest, Sense::Min, self.floor),
            BoundName::MEigMax => {
                mass_eigen(self.forms, Extreme::Largest, Sense::Max, self.ceiling)
            }
            BoundName::CNormMax => norm(RateMatrix::Coriolis),
            BoundName::MdotNormMax => norm(RateMatrix::MassRate),
            BoundName::MinvDotNormMax => norm(RateMatrix::InverseRate),
        }
    }
}

/// The five bounds over R, from the diagonal blocks of M (`blocks`: the whole robot's one, or
/// one per independent subtree). `progress(name, partial)` is called as each search goes.
///
/// M is block diagonal over the subtrees, and so are C, Ṁ and d/dt M⁻¹, each block a function
/// of its subtree's state alone; R is the product of the subtrees' parts. So λmin(M) over R is
/// the least of the blocks' λmin over their parts, λmax(M) and every norm the largest of the
/// blocks': each certified bound is the worst of the blocks' certified bounds, each sampled
/// value the best of theirs (a value attained at the state made of each block's own).
/// Within one bound's share of the budget, the block whose estimate is the extremum is
/// searched first, to the tolerance; each other block only until its certified bound is
/// within the tolerance of the extremum sampled so far (the whole's gap then meets it too),
/// which its root box alone most often proves. A block whose search meets a sampled value
/// beyond that threshold has the extremum after all and is searched again to the tolerance.
pub fn certified_bounds(
    blocks: &[Block],
    settings: &BoundSettings,
    progress: &dyn Fn(BoundName, &SearchResult),
) -> RegionBounds {
    let mut results: Vec<Bound> = Vec::with_capacity(BoundName::ALL.len());
    let mut left = settings.budget;
    for (k, name) in BoundName::ALL.into_iter().enumerate() {
        // At least one box: the root's bound, which every search needs.
        let share = ((left as f64 * settings.weights.share(k)) as usize).max(1);
        let bound = over_blocks(blocks, name, settings.tolerance, share, progress);
        left = left.saturating_sub(bound.work);
        results.push(bound);
    }
    RegionBounds {
        m_eig_min: results[0],
        m_eig_max: results[1],
        c_norm_max: results[2],
        mdot_norm_max: results[3],
        minv_dot_norm_max: results[4],
    }
}

/// One bound over `blocks` within `share` boxes (see [`certified_bounds`]).
fn over_blocks(
    blocks: &[Block],
    name: BoundName,
    tolerance: f64,
    share: usize,
    progress: &dyn Fn(BoundName, &SearchResult),
) -> Bound {
    let sense = name.sense();
    // A search within `work` reference boxes; its result and the work it did.
    let run = |block: &Block, decide: Option<f64>, work: usize| {
        let settings = SearchSettings {
            tolerance,
            absolute: 0.0,
            max_boxes: affordable_boxes(block.forms, work),
            seed: Some(block.estimate(name)),
            decide,
        };
        let r = search(
            block.objective(name).as_ref(),
            root_box(block.forms, block.region),
            sense,
            &settings,
            &|partial| progress(name, partial),
        );
        let work = r.boxes * box_weight(block.forms);
        (r, work)
    };
    if let [block] = blocks {
        let (r, work) = run(block, None, share);
        return Bound {
            sense,
            certified: r.certified,
            sampled: r.sampled,
            boxes: r.boxes,
            work,
            converged: r.converged,
        };
    }
    // For a lower bound of a minimum and for its sampled value alike the extremum over the
    // blocks is the smallest, for a maximum the largest.
    let extremum = |a: f64, b: f64| match sense {
        Sense::Max => a.max(b),
        Sense::Min => a.min(b),
    };
    // The block with the extremum first; a stable sort keeps ties in the blocks' order.
    let mut order: Vec<&Block> = blocks.iter().collect();
    order.sort_by(|a, b| {
        let (x, y) = (a.estimate(name), b.estimate(name));
        match sense {
            Sense::Min => x.total_cmp(&y),
            Sense::Max => y.total_cmp(&x),
        }
    });
    let mut sampled = order[0].estimate(name);
    let mut certified = None;
    let (mut boxes, mut work) = (0, 0);
    for (rank, block) in order.into_iter().enumerate() {
        let threshold = match sense {
            Sense::Min => sampled - tolerance * sampled.abs(),
            Sense::Max => sampled + tolerance * sampled.abs(),
        };
        let decide = (rank > 0 && threshold.is_finite()).then_some(threshold);
        let (mut r, w) = run(block, decide, share.saturating_sub(work));
        (boxes, work) = (boxes + r.boxes, work + w);
        if decide.is_some() && extremum(r.sampled, threshold) != threshold {
            // A value beyond the threshold: this block has the extremum after all. Both
            // searches' bounds are sound; the second's is the tighter unless the share ran out.
            let (again, w) = run(block, None, share.saturating_sub(work));
            (boxes, work) = (boxes + again.boxes, work + w);
            let tighter = match sense {
                Sense::Max => r.certified.min(again.certified),
                Sense::Min => r.certified.max(again.certified),
            };
            r.certified = tighter;
            r.sampled = extremum(r.sampled, again.sampled);
        }
        sampled = extremum(sampled, r.sampled);
        certified = Some(certified.map_or(r.certified, |c| extremum(c, r.certified)));
    }
    let certified = certified.expect("a robot has a block");
    Bound {
        sense,
        certified,
        sampled,
        boxes,
        work,
        converged: (certified - sampled).abs() <= tolerance * sampled.abs(),
    }
}

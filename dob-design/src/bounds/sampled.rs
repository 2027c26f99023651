//! Sampled estimates of extrema over the region R: quasi-random samples, then local
//! refinement of the best few. Every result is a value attained at a reported point of R, so
//! an estimate of a maximum is a lower bound of it and an estimate of a minimum an upper bound
//! (never a proof: see [`super`]).
//!
//! The search, for an [`Objective`] f(q, q̇) to be minimised or maximised:
//! 1. Velocities. Many quantities of controller.md §5–§6b are linear in q̇ at fixed q
//!    (C = Σᵢ Cᵢ(q) q̇ᵢ, Ṁ = Σᵢ ∂M/∂qᵢ q̇ᵢ, d/dt M⁻¹ = −M⁻¹ Ṁ M⁻¹); a norm of a linear map of q̇
//!    is convex, and λmin of an affine matrix function (e.g. αL + ½Ṁ of (6w)) is concave, so
//!    their maximum (minimum) over the velocity box is attained at one of its vertices (§6).
//!    Such an objective declares [`VelocityShape::Vertices`]; the value at q is then the
//!    extremum over the vertex set, which is every vertex when there are at most
//!    [`SamplingSettings::vertices`] (by default [`MAX_VERTICES`]; half of them for an
//!    objective even in q̇, one of each ±q̇ pair), otherwise a fixed pseudo-random subset of
//!    that many, drawn from the seed ([`VelocityCoverage`] says which). Other objectives
//!    declare [`VelocityShape::Interior`] and are searched over (q, q̇) jointly; those that ignore q̇ declare [`VelocityShape::Independent`].
//! 2. Samples. `samples` points of the Halton sequence (shifted by the seed) mapped onto the
//!    position box, or onto the position × velocity box for interior objectives.
//! 3. Refinement. From each of the best `refinements` samples, a coordinate pattern search
//!    (module `pattern`) that stays inside the box and re-chooses the best vertex at every point.
//!
//! The dynamics bounds themselves are [`sampled_bounds`]. Everything is
//! sequential and seeded: the same inputs give bit-identical estimates.

mod dynamics;
mod pattern;
mod vertices;

use std::num::NonZeroUsize;

use serde::Serialize;

use crate::region::Region;
use crate::sampling::Halton;

pub use dynamics::{sampled_bounds, sampled_bounds_with, SampledBounds, Sampling};
pub use vertices::MAX_VERTICES;

pub use super::Sense;

/// How an objective depends on q̇ at fixed q, which decides the velocities searched.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VelocityShape {
    /// The objective ignores q̇ (e.g. λ(M(q))); it is evaluated, and reported, at q̇ = 0.
    Independent,
    /// The extremum over the velocity box is attained at a vertex: a maximum of a function
    /// convex in q̇ or a minimum of a concave one. `even`: f(q, −q̇) = f(q, q̇) (a norm of a
    /// linear map), so one vertex of each ±pair suffices.
    Vertices { even: bool },
    /// Anything else: q̇ is sampled and refined over the whole velocity box.
    Interior,
}

/// Which velocities an estimate was searched over.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum VelocityCoverage {
    /// None: the objective ignores q̇.
    Ignored,
    /// Every vertex of the velocity box (one of each ±pair for an even objective): the
    /// extremum over velocities at each sampled q is exact.
    AllVertices { count: usize },
    /// A fixed pseudo-random subset of `count` vertices, out of 2ⁿ (2ⁿ⁻¹ for an even objective).
    SomeVertices { count: usize },
    /// Samples and refinement over the whole velocity box.
    Box,
}

/// A function f(q, q̇) on R whose extremum [`sample_extremum`] estimates.
///
/// Split at q so that the work that depends on q only (M(q), ∂M/∂q, a factorisation) is done
/// once per position and shared by every velocity tried there.
pub trait Objective {
    fn sense(&self) -> Sense;

    fn velocity_shape(&self) -> VelocityShape;

    /// f(q, ·): the objective at position `q` as a function of q̇ (slices of length n). A NaN
    /// value is never chosen as the extremum.
    fn at(&self, q: &[f64]) -> impl Fn(&[f64]) -> f64;

    /// The best of `vertices` at `q` (never empty): its value and its index, the first index
    /// among equal values. This default evaluates [`Objective::at`] at every vertex; an
    /// objective with a cheap bound of its value may skip vertices that cannot win, but must
    /// return the same result.
    fn best_vertex(&self, q: &[f64], vertices: &[Vec<f64>]) -> (f64, usize) {
        let f = self.at(q);
        let sense = self.sense();
        vertices
            .iter()
            .enumerate()
            .map(|(i, v)| (f(v), i))
            .reduce(|best, c| {
                if score(sense, c.0) > score(sense, best.0) {
                    c
                } else {
                    best
                }
            })
            .expect("a vertex set is never empty")
    }
}

/// How hard to search.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SamplingSettings {
    /// Number of quasi-random samples.
    pub samples: NonZeroUsize,
    /// Number of best samples refined by local search (0: none).
    pub refinements: usize,
    /// Selects the Halton shift and the vertex subset.
    pub seed: u64,
    /// Velocity vertices tried at each position for a [`VelocityShape::Vertices`] objective,
    /// at most: every vertex when the box has that few, else a fixed subset of this many.
    pub vertices: NonZeroUsize,
}

impl Default for SamplingSettings {
    /// 256 samples, 3 refinements, seed 0, [`MAX_VERTICES`] vertices.
    fn default() -> Self {
        SamplingSettings {
            samples: NonZeroUsize::new(256).expect("256 is not zero"),
            refinements: 3,
            seed: 0,
            vertices: NonZeroUsize::new(MAX_VERTICES).expect("MAX_VERTICES is not zero"),
        }
    }
}

/// An extremum estimated by sampling: `value` = f(`q`, `qd`), attained at that point of R.
/// A lower bound of a maximum, an upper bound of a minimum; not a proof.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Estimate {
    pub sense: Sense,
    pub value: f64,
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    pub velocities: VelocityCoverage,
}

/// Estimates the extremum of `objective` over `region` (see the module documentation).
pub fn sample_extremum<O: Objective>(
    region: &Region,
    objective: &O,
    settings: &SamplingSettings,
) -> Estimate {
    let space = Space::new(region, objective.velocity_shape(), settings);
    let sense = objective.sense();
    let score = |x: &[f64]| space.evaluate(objective, sense, x).score;
    let halton = Halton::new(space.lo.len(), settings.seed);
    let mut samples: Vec<(f64, Vec<f64>)> = (0..settings.samples.get() as u64)
        .map(|k| {
            let x = space.map(&halton.point(k));
            (score(&x), x)
        })
        .collect();
    // Best first; the sort is stable, so ties keep the sequence order.
    samples.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut best = samples[0].clone();
    for start in samples.into_iter().take(settings.refinements) {
        let refined = pattern::maximise(start, &space.lo, &space.hi, score);
        if refined.0 > best.0 {
            best = refined;
        }
    }
    let point = space.evaluate(objective, sense, &best.1);
    Estimate {
        sense,
        value: point.value,
        q: point.q,
        qd: point.qd,
        velocities: space.coverage,
    }
}

/// The box searched (q, or (q, q̇) for interior objectives) and the velocities tried at each q.
struct Space {
    n: usize,
    lo: Vec<f64>,
    hi: Vec<f64>,
    velocities: Velocities,
    coverage: VelocityCoverage,
}

enum Velocities {
    Zero,
    Vertices(Vec<Vec<f64>>),
    Searched,
}

/// One evaluated point: the value, its [`score`] and the state it was attained at.
struct Point {
    score: f64,
    value: f64,
    q: Vec<f64>,
    qd: Vec<f64>,
}

impl Space {
    fn new(region: &Region, shape: VelocityShape, settings: &SamplingSettings) -> Space {
        let n = region.dof();
        let mut lo: Vec<f64> = region.q_box().iter().map(|i| i.lo).collect();
        let mut hi: Vec<f64> = region.q_box().iter().map(|i| i.hi).collect();
        let speeds: Vec<f64> = region.joints().iter().map(|j| j.qd_max()).collect();
        let (velocities, coverage) = match shape {
            VelocityShape::Independent => (Velocities::Zero, VelocityCoverage::Ignored),
            VelocityShape::Vertices { even } => {
                let (set, coverage) =
                    vertices::vertex_set(&speeds, even, settings.seed, settings.vertices.get());
                (Velocities::Vertices(set), coverage)
            }
            VelocityShape::Interior => {
                lo.extend(speeds.iter().map(|v| -v));
                hi.extend(&speeds);
                (Velocities::Searched, VelocityCoverage::Box)
            }
        };
        Space {
            n,
            lo,
            hi,
            velocities,
            coverage,
        }
    }

    /// A point of the unit cube mapped onto the box (clamped against rounding past `hi`).
    fn map(&self, unit: &[f64]) -> Vec<f64> {
        unit.iter()
            .zip(self.lo.iter().zip(&self.hi))
            .map(|(u, (lo, hi))| (lo + u * (hi - lo)).min(*hi))
            .collect()
    }

    /// The objective at search point `x`, at the best vertex for vertex objectives.
    fn evaluate<O: Objective>(&self, objective: &O, sense: Sense, x: &[f64]) -> Point {
        let (q, searched_qd) = x.split_at(self.n);
        let (value, qd) = match &self.velocities {
            Velocities::Zero => {
                let qd = vec![0.0; self.n];
                (objective.at(q)(&qd), qd)
            }
            Velocities::Searched => (objective.at(q)(searched_qd), searched_qd.to_vec()),
            Velocities::Vertices(set) => {
                let (value, i) = objective.best_vertex(q, set);
                (value, set[i].clone())
            }
        };
        Point {
            score: score(sense, value),
            value,
            q: q.to_vec(),
            qd,
        }
    }
}

/// Larger is better whatever the sense; NaN is never better than anything.
fn score(sense: Sense, value: f64) -> f64 {
    match sense {
        _ if value.is_nan() => f64::NEG_INFINITY,
        Sense::Max => value,
        Sense::Min => -value,
    }
}

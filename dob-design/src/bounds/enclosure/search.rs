//! Branch and bound over boxes of joint positions: the certified extremum of a quantity over
//! the position box of R (controller.md §5–§6b).
//!
//! A [`BoxObjective`] gives, for one box, a certified bound of the quantity over the box (an
//! upper bound when maximising) and a value it attains at a point of the box (a sampled
//! value). The search keeps the boxes in a priority queue, worst certified bound first, and
//! splits the worst one across its widest side (relative to the root box; among sides that
//! wide, the one the objective suggests) until
//! * the worst certified bound is within the relative `tolerance` of the best sampled value,
//!   i.e. the certified extremum is known to that precision (`converged`);
//! * or the box budget is spent: the certified bound is then the worst bound in the queue,
//!   still sound, only looser.
//!
//! The certified result is always the worst bound over a cover of the root box, so it is sound
//! whenever it stops. Boxes are split in batches of fixed size whose children are evaluated in
//! parallel (rayon) and queued in order, so the result is the same on any number of threads.
//! The budget is a count of boxes, never a time: the same search gives the same result on any
//! machine, however fast.

use super::forms::QBox;
pub use crate::bounds::Sense;
use rayon::prelude::*;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// The result of a [`BoxObjective`] on one box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoxBound {
    /// A certified bound of the objective over the whole box: a lower bound when minimising,
    /// an upper bound when maximising (±∞ when nothing is known).
    pub certified: f64,
    /// The value at some point of the box (an estimate of the extremum from inside).
    pub sampled: f64,
    /// The side the objective suggests splitting next (the one that widens its enclosure
    /// most). The search follows it only when no side is wider relative to the root box:
    /// the suggestion reads a box's polynomial part, not its remainder, and followed alone it
    /// split boxes into needles (the Kinova arm's observer decision cut one side to 7e-7 rad
    /// while the others stayed a full turn wide; `dob-design/benches/README.md` compares the
    /// rules). `None` lets the search choose among the widest.
    pub split: Option<usize>,
}

/// A quantity to bound over boxes.
pub trait BoxObjective: Sync {
    /// The bounds of the quantity over `b`.
    fn bound(&self, b: &QBox) -> BoxBound;
}

/// Two objectives bounding the same quantity, box by box the tighter certified bound (and
/// its split) with the better sampled value: sound whenever both are.
pub struct Tighter<A, B> {
    pub sense: Sense,
    pub first: A,
    pub second: B,
}

impl<A: BoxObjective, B: BoxObjective> BoxObjective for Tighter<A, B> {
    fn bound(&self, b: &QBox) -> BoxBound {
        let (x, y) = (self.first.bound(b), self.second.bound(b));
        let (best, sampled) = match self.sense {
            Sense::Min => (
                if y.certified > x.certified { y } else { x },
                x.sampled.min(y.sampled),
            ),
            Sense::Max => (
                if y.certified < x.certified { y } else { x },
                x.sampled.max(y.sampled),
            ),
        };
        BoxBound {
            certified: best.certified,
            sampled,
            split: best.split,
        }
    }
}

/// When the search stops.
#[derive(Clone, Copy, Debug)]
pub struct SearchSettings {
    /// Relative gap |certified − sampled| ≤ tolerance·|sampled| at which the search stops.
    pub tolerance: f64,
    /// Absolute gap below which the search stops too (for extrema near zero).
    pub absolute: f64,
    /// Evaluated boxes at most.
    pub max_boxes: usize,
    /// A value known to be attained somewhere in the root box (a sampled estimate), which the
    /// best sampled value starts from.
    pub seed: Option<f64>,
    /// A threshold to decide rather than a value to bound: stop as soon as the certified
    /// bound is on the good side of it (below it when maximising, above when minimising) or
    /// a sampled value is on the bad side (the threshold is then refuted).
    pub decide: Option<f64>,
}

/// The outcome of a search.
#[derive(Clone, Debug, PartialEq)]
pub struct SearchResult {
    pub sense: Sense,
    /// The certified extremum: a lower bound of the minimum, or an upper bound of the maximum.
    pub certified: f64,
    /// The best value attained at a sampled point (box centres).
    pub sampled: f64,
    /// The centre of the box where the best sampled value was met (the root's centre when
    /// the seed was better).
    pub at: Vec<f64>,
    /// Boxes evaluated.
    pub boxes: usize,
    /// Whether the gap reached the tolerance (or, when deciding a threshold, whether the
    /// threshold was proven); otherwise the budget ran out first.
    pub converged: bool,
}

/// Boxes split per round; their children are evaluated in parallel.
const BATCH: usize = 8;

/// A queued box, ordered worst bound first, then by creation order (deterministic ties).
struct Queued {
    key: f64,
    seq: u64,
    bounds: BoxBound,
    boxed: QBox,
}

impl PartialEq for Queued {
    fn eq(&self, other: &Queued) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}

impl Eq for Queued {}

impl PartialOrd for Queued {
    fn partial_cmp(&self, other: &Queued) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Queued {
    fn cmp(&self, other: &Queued) -> Ordering {
        self.key
            .total_cmp(&other.key)
            .then_with(|| other.seq.cmp(&self.seq))
    }
}

/// Bounds the extremum of `objective` over `root`. `progress` is told the current gap after
/// each round (for a progress bar).
pub fn search(
    objective: &dyn BoxObjective,
    root: QBox,
    sense: Sense,
    settings: &SearchSettings,
    progress: &dyn Fn(&SearchResult),
) -> SearchResult {
    // Keys are "badness": the certified bound, negated when minimising, so the heap's top is
    // the worst box either way.
    let key = |b: &BoxBound| match sense {
        Sense::Max => b.certified,
        Sense::Min => -b.certified,
    };
    let better = |a: f64, b: f64| match sense {
        Sense::Max => a.max(b),
        Sense::Min => a.min(b),
    };
    let widths: Vec<f64> = (0..root.dims()).map(|i| root.hi[i] - root.lo[i]).collect();
    let first = objective.bound(&root);
    let mut at = root.centre();
    let mut sampled = settings
        .seed
        .map_or(first.sampled, |s| better(s, first.sampled));
    let mut heap = BinaryHeap::new();
    let mut seq = 0u64;
    heap.push(Queued {
        key: key(&first),
        seq,
        bounds: first,
        boxed: root,
    });
    let mut result = SearchResult {
        sense,
        certified: first.certified,
        sampled,
        at: at.clone(),
        boxes: 1,
        converged: false,
    };
    loop {
        let worst = heap.peek().expect("the queue always covers the root box");
        result.certified = worst.bounds.certified;
        result.sampled = sampled;
        result.at.clone_from(&at);
        let gap = (result.certified - sampled).abs();
        if gap <= settings.tolerance * sampled.abs() || gap <= settings.absolute {
            result.converged = true;
            break;
        }
        if let Some(t) = settings.decide {
            let (proven, refuted) = match sense {
                Sense::Max => (result.certified <= t, sampled > t),
                Sense::Min => (result.certified >= t, sampled < t),
            };
            if proven || refuted {
                result.converged = proven;
                break;
            }
        }
        if result.boxes >= settings.max_boxes {
            break;
        }
        let mut parents = Vec::with_capacity(BATCH);
        while parents.len() < BATCH {
            match heap.peek() {
                Some(q) if splittable(&q.boxed) => parents.push(heap.pop().expect("peeked")),
                _ => break,
            }
        }
        if parents.is_empty() {
            // The worst box has no width left to split: its bound is final.
            break;
        }
        let children: Vec<QBox> = parents
            .iter()
            .flat_map(|p| {
                let widest = widest(&p.boxed, &widths);
                let relative = |i: usize| relative_width(&p.boxed, &widths, i);
                let side = p
                    .bounds
                    .split
                    .filter(|&i| halvable(&p.boxed, i) && relative(i) >= relative(widest))
                    .unwrap_or(widest);
                let (a, b) = p.boxed.split(side);
                [a, b]
            })
            .collect();
        let bounds: Vec<BoxBound> = children.par_iter().map(|b| objective.bound(b)).collect();
        for (child, b) in children.into_iter().zip(bounds) {
            if better(sampled, b.sampled) != sampled {
                sampled = b.sampled;
                at = child.centre();
            }
            seq += 1;
            heap.push(Queued {
                key: key(&b),
                seq,
                bounds: b,
                boxed: child,
            });
        }
        result.boxes += 2 * parents.len();
        progress(&result);
    }
    result
}

/// Whether some side of the box can still be halved in floating point.
fn splittable(b: &QBox) -> bool {
    (0..b.dims()).any(|i| halvable(b, i))
}

/// Whether side `i` can still be halved in floating point.
fn halvable(b: &QBox, i: usize) -> bool {
    let mid = b.lo[i] + (b.hi[i] - b.lo[i]) / 2.0;
    b.lo[i] < mid && mid < b.hi[i]
}

/// The side to split: the widest relative to the root box's side (sides of width zero in the
/// root, or too narrow to halve, never split).
fn widest(b: &QBox, root_widths: &[f64]) -> usize {
    (0..b.dims())
        .filter(|&i| root_widths[i] > 0.0 && halvable(b, i))
        .max_by(|&i, &j| {
            relative_width(b, root_widths, i)
                .total_cmp(&relative_width(b, root_widths, j))
                .then_with(|| j.cmp(&i))
        })
        .unwrap_or(0)
}

/// Side `i`'s width as a fraction of the root box's (NaN for a side of width zero in the root).
fn relative_width(b: &QBox, root_widths: &[f64], i: usize) -> f64 {
    (b.hi[i] - b.lo[i]) / root_widths[i]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::Interval;

    /// f(x, y) = −(x − 0.3)² − (y + 0.2)² + 1 with the exact range of a quadratic over a box
    /// as its certified bound: the maximum is 1 at (0.3, −0.2).
    struct Paraboloid;

    impl BoxObjective for Paraboloid {
        fn bound(&self, b: &QBox) -> BoxBound {
            let sq = |i: usize, c: f64| {
                let s = b.side(i) - Interval::point(c);
                let m = s.lo.abs().min(s.hi.abs());
                if s.contains(0.0) {
                    0.0
                } else {
                    m * m
                }
            };
            let centre = b.centre();
            let f = |x: f64, y: f64| 1.0 - (x - 0.3).powi(2) - (y + 0.2).powi(2);
            BoxBound {
                certified: 1.0 - sq(0, 0.3) - sq(1, -0.2),
                sampled: f(centre[0], centre[1]),
                split: None,
            }
        }
    }

    fn settings(tolerance: f64, max_boxes: usize) -> SearchSettings {
        SearchSettings {
            tolerance,
            absolute: 0.0,
            max_boxes,
            seed: None,
            decide: None,
        }
    }

    #[test]
    fn converges_to_the_maximum_from_above_and_below() {
        let root = QBox::new(vec![-1.0, -1.0], vec![2.0, 1.0]);
        let r = search(
            &Paraboloid,
            root,
            Sense::Max,
            &settings(1e-6, 100_000),
            &|_| {},
        );
        assert!(r.converged);
        assert!(r.certified >= 1.0 && r.sampled <= 1.0, "{r:?}");
        assert!(r.certified - r.sampled <= 1e-6, "{r:?}");
    }

    #[test]
    fn a_box_budget_stops_it_soundly() {
        let root = QBox::new(vec![-1.0, -1.0], vec![2.0, 1.0]);
        let r = search(&Paraboloid, root, Sense::Max, &settings(1e-12, 17), &|_| {});
        assert!(!r.converged);
        assert!(r.boxes >= 17 && r.boxes < 17 + 2 * BATCH);
        assert!(r.certified >= 1.0, "sound even when stopped early: {r:?}");
    }

    /// Minimising −f finds −1 from below: the same search with the sense reversed.
    struct Negated;

    impl BoxObjective for Negated {
        fn bound(&self, b: &QBox) -> BoxBound {
            let p = Paraboloid.bound(b);
            BoxBound {
                certified: -p.certified,
                sampled: -p.sampled,
                split: p.split,
            }
        }
    }

    /// The paraboloid with a suggestion that is always side 0, whatever the box: a search
    /// that followed it would narrow x to nothing while y stays as wide as the root, and the
    /// bound, which needs both narrow, would never converge.
    struct InsistsOnX;

    impl BoxObjective for InsistsOnX {
        fn bound(&self, b: &QBox) -> BoxBound {
            BoxBound {
                split: Some(0),
                ..Paraboloid.bound(b)
            }
        }
    }

    #[test]
    fn a_suggested_side_is_split_only_among_the_widest() {
        let root = QBox::new(vec![-1.0, -1.0], vec![2.0, 1.0]);
        let r = search(
            &InsistsOnX,
            root,
            Sense::Max,
            &settings(1e-6, 100_000),
            &|_| {},
        );
        assert!(r.converged, "{r:?}");
        assert!(r.certified - r.sampled <= 1e-6, "{r:?}");
    }

    #[test]
    fn minimises_too_and_is_deterministic() {
        let root = QBox::new(vec![-1.0, -1.0], vec![2.0, 1.0]);
        let run = || {
            search(
                &Negated,
                root.clone(),
                Sense::Min,
                &settings(1e-5, 10_000),
                &|_| {},
            )
        };
        let (a, b) = (run(), run());
        assert_eq!(a, b);
        assert!(
            (a.at[0] - 0.3).abs() < 0.01 && (a.at[1] + 0.2).abs() < 0.01,
            "{:?}",
            a.at
        );
        assert!(
            a.converged && a.certified <= -1.0 && a.sampled >= -1.0,
            "{a:?}"
        );
    }
}

//! λmin(M(q)) and λmax(M(q)) over a box by Taylor models: the branch-and-bound objective
//! behind Mm ≤ λmin(M) and λmax(M) ≤ MM of controller.md §5.
//!
//! On a box X, with the Taylor models of the lower triangle of M evaluated once:
//! 1. a first certified bound from the rotated trailing-Schur bound of
//!    `bounds::enclosure::extreme_eigenvalue` on the models (with the configuration-independent
//!    floor or ceiling behind it), and the centre's eigenvalue λ_c, which bounds the extremum from
//!    the other side (a sampled value);
//! 2. Sylvester's test ([`pivots`](crate::bounds::enclosure::taylor_model::pivots), tip first:
//!    [`order`](crate::bounds::enclosure::taylor_model::order)) on M − sI (λmin(M) > s on X when
//!    its pivots are positive) or on sI − M (λmax(M) < s), with s a constant of the models, tried
//!    first at λ_c less the wanted precision, then ever further from λ_c (4× per step) until proven
//!    or the first bound is met, then by bisection between the last proven and the last failed
//!    shift until they are within the precision.
//!
//! The split suggested is the box side that contributes most to the model of the first
//! pivot that failed.

use crate::bounds::enclosure::extreme_eigenvalue::{extreme_eigenvalue, Extreme};
use crate::bounds::enclosure::forms::{BoundForms, Form, QBox};
use crate::bounds::enclosure::objectives::{lower, symmetric};
use crate::bounds::enclosure::search::{BoxBound, BoxObjective};
use crate::bounds::enclosure::taylor_model::frame::ModelBox;
use crate::bounds::enclosure::taylor_model::model::TaylorModel;
use crate::bounds::enclosure::taylor_model::monomials::{BasisError, Monomials};
use crate::bounds::enclosure::taylor_model::order::elimination_order;
use crate::bounds::enclosure::taylor_model::pivots::positive_definite;
use crate::expr::Interval;

/// Sylvester tests per box at most.
const MAX_TESTS: usize = 24;

/// λmin(M) or λmax(M) over boxes, in Taylor models (module documentation).
pub struct TaylorEigen<'a> {
    forms: &'a BoundForms,
    extreme: Extreme,
    everywhere: f64,
    precision: f64,
    monomials: Monomials,
    order: Vec<usize>,
}

impl<'a> TaylorEigen<'a> {
    /// The objective for `extreme` with Taylor models of `order` in the joints of `forms`.
    /// `everywhere` bounds the extreme at every configuration (a floor of λmin or a ceiling of
    /// λmax, [`crate::bounds::inertia::energy_ratio`]); `precision` is the relative width, to
    /// |λ_c|, at which a box's bisection stops.
    pub fn new(
        forms: &'a BoundForms,
        extreme: Extreme,
        everywhere: f64,
        order: usize,
        precision: f64,
    ) -> Result<TaylorEigen<'a>, BasisError> {
        Ok(TaylorEigen {
            forms,
            extreme,
            everywhere,
            precision,
            monomials: Monomials::new(forms.joints().len(), order)?,
            order: elimination_order(forms),
        })
    }

    /// The basis of the models.
    pub fn monomials(&self) -> &Monomials {
        &self.monomials
    }

    /// +1 for λmin, −1 for λmax: the orientation in which a larger shift is a better bound.
    fn sign(&self) -> f64 {
        match self.extreme {
            Extreme::Smallest => 1.0,
            Extreme::Largest => -1.0,
        }
    }
}

/// The index of the largest width (`None` when all are zero).
pub(crate) fn widest(widths: &[f64]) -> Option<usize> {
    widths
        .iter()
        .enumerate()
        .filter(|(_, &w)| w > 0.0)
        .max_by(|a, b| a.1.total_cmp(b.1))
        .map(|(l, _)| l)
}

impl BoxObjective for TaylorEigen<'_> {
    fn bound(&self, b: &QBox) -> BoxBound {
        let n = self.forms.dof();
        let sign = self.sign();
        let frame = ModelBox::new(&self.monomials, b);
        let mass = self.mass_models(&frame);
        let centre = symmetric(n, &self.forms.at(Form::Mass, &b.centre())[0]);
        // The Schur bound reads the lower triangle only.
        let entries: Vec<TaylorModel> = (0..n * n)
            .map(|e| {
                let (i, j) = (e / n, e % n);
                if j <= i {
                    mass[lower(i, j)].clone()
                } else {
                    TaylorModel::constant(Interval::point(0.0))
                }
            })
            .collect();
        let schur = extreme_eigenvalue(&entries, &centre, self.extreme);
        let sampled = schur.at_centre;
        // Oriented: prove sign·λ > x for x as large as possible, up to sign·λ_c.
        let mut proven = (sign * schur.bound).max(sign * self.everywhere);
        let mut split = schur.split;
        if !sampled.is_finite() {
            return BoxBound {
                certified: sign * proven,
                sampled,
                split,
            };
        }
        let target = sign * sampled;
        let tolerance = (self.precision * sampled.abs()).max(f64::MIN_POSITIVE);
        let test = |x: f64| {
            let s = sign * x;
            positive_definite(&self.order, |i, j| {
                let m = mass[lower(i, j)].clone();
                let shifted = if i == j {
                    m - TaylorModel::constant(Interval::point(s))
                } else {
                    m
                };
                shifted.scaled(sign)
            })
        };
        // The ladder from λ_c outwards until a shift is proven, then bisection.
        let mut failed = target;
        let mut step = tolerance;
        let mut ladder = true;
        for _ in 0..MAX_TESTS {
            if failed - proven <= tolerance {
                break;
            }
            ladder &= target - step > proven;
            let x = if ladder {
                target - step
            } else {
                proven + (failed - proven) / 2.0
            };
            match test(x) {
                Ok(()) => {
                    proven = x;
                    ladder = false;
                }
                Err(e) => {
                    split = widest(&e.pivot.lane_widths()).or(split);
                    failed = x;
                    step *= 4.0;
                }
            }
        }
        BoxBound {
            certified: sign * proven,
            sampled,
            split,
        }
    }
}

impl TaylorEigen<'_> {
    /// The models of M's lower triangle over the box of `frame`.
    pub fn mass_models<'b>(&self, frame: &'b ModelBox<'b>) -> Vec<TaylorModel<'b>> {
        let lanes: Vec<TaylorModel> = (0..frame.monomials().dims())
            .map(|l| TaylorModel::variable(frame, l))
            .collect();
        self.forms
            .eval_in(Form::Mass, |l| lanes[l].clone())
            .swap_remove(0)
    }
}

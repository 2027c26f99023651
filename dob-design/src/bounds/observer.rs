//! The weighted observer condition of controller.md §6b, αL + ½Ṁ(q, q̇) ≻ 0 on R, decided box
//! by box in Taylor models.
//!
//! Ṁ(q, q̇) = Σ_k q̇_k ∂M/∂q_k is linear in q̇, so λmin(αL + ½Ṁ(q, ·)) is concave and its minimum
//! over the velocity box is attained at a vertex (§6); αL + ½Ṁ(q, v) and αL + ½Ṁ(q, −v)
//! differ, so every one of the 2^m vertices counts (m the joints M depends on: the others do
//! not enter Ṁ). With a constant symmetric nonsingular T (≈ (αL)^(−1/2), which makes the
//! matrix ≈ I and its pivots well conditioned), the quantity decided is
//!
//! ```text
//! f(q, v) = λmin(W + Σ_k v_k E_k(q)),   W = T(αL)T,   E_k = ½ T (∂M/∂q_k) T,
//! ```
//!
//! congruent to αL + ½Ṁ, so f > 0 exactly when the condition holds (Sylvester's law of
//! inertia). On a box X, with ∂M/∂q_k in Taylor models once and E_k formed from them:
//! 1. the sampled value: f at the box centre, for every vertex (floating point), the vertices
//!    then taken worst first;
//! 2. a bound for every velocity at once: λmin of the interval matrix W + Σ_k [−v̄_k, v̄_k]·E_k(X)
//!    ([`lambda_min_lower`]), which decides easy boxes outright and stays valid for vertices not
//!    examined;
//! 3. per vertex v: the interval matrix W + Σ_k v_k·E_k(X) of the entries' ranges (cheapest), then
//!    that of the ranges of the models of W + Σ_k v_k E_k (tighter: the cancellations between the
//!    E_k are kept), and, when neither is enough, Sylvester's test on the pivots of those models
//!    less θI ([`pivots`](crate::bounds::enclosure::taylor_model::pivots)), which proves f > θ at
//!    every q of the box;
//! 4. the first vertex that fails stops the box: its certified bound is the smaller of that
//!    vertex's interval bound and the bound of step 2, and the split suggested is the side
//!    contributing most to the pivot that failed.
//!
//! So a box's certified value is a lower bound of f over the box and every vertex, and it
//! reaches the threshold θ exactly when every vertex is proven: run the search with
//! `decide: Some(θ)`.
//!
//! Over R the condition is bounded in two stages: [`observer_terms`] bounds ν ≥ ½‖TṀT‖₂ by
//! the norm search, which proves f ≥ (1 − η) − ν > 0 on the robots it can; where it cannot,
//! [`observer_value`] runs the decisions of this module at thresholds below the sampled
//! minimum. The weighted certificate reads both (`certificate::weighted`).

use crate::bounds::certified::root_box;
use crate::bounds::enclosure::forms::{BoundForms, Form, QBox};
use crate::bounds::enclosure::interval_matrix::{lambda_min_lower, SymmetricIntervalMatrix};
use crate::bounds::enclosure::objectives::{
    affordable_boxes, box_weight, lower, RateMatrix, VelocityNorm,
};
use crate::bounds::enclosure::search::{search, BoxBound, BoxObjective, SearchSettings};
use crate::bounds::enclosure::taylor_model::frame::ModelBox;
use crate::bounds::enclosure::taylor_model::model::TaylorModel;
use crate::bounds::enclosure::taylor_model::monomials::{BasisError, Monomials};
use crate::bounds::enclosure::taylor_model::order::elimination_order;
use crate::bounds::enclosure::taylor_model::pivots::positive_definite;
use crate::bounds::inertia::mass_eigenvalues::widest;
use crate::bounds::Sense;
use crate::expr::Interval;
use crate::region::{box_vertices, Region};
use nalgebra::{DMatrix, SymmetricEigen};

/// Joints whose velocities the condition may enumerate (2^12 = 4096 vertices).
pub const MAX_VELOCITY_JOINTS: usize = 12;

/// Sweeps allowed to the floating-point eigensolver per dimension (it has no limit of its own).
const SWEEPS_PER_ROW: usize = 30;

/// Why the condition cannot be set up.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ObserverError {
    #[error(transparent)]
    Basis(#[from] BasisError),
    #[error("the {what} is {rows}×{cols}, the robot has {dof} joints")]
    Dimensions {
        what: &'static str,
        rows: usize,
        cols: usize,
        dof: usize,
    },
    #[error("{count} velocity bounds for {dof} joints")]
    Speeds { count: usize, dof: usize },
    #[error("the velocity bound of joint {joint} is {value}, not finite and non-negative")]
    Speed { joint: usize, value: f64 },
    #[error(
        "Ṁ depends on {joints} joint velocities: at most {MAX_VELOCITY_JOINTS} can be enumerated"
    )]
    TooManyVertices { joints: usize },
}

/// A linear combination Σ c·x of point coefficients and values.
type Combination<X> = dyn Fn(&mut dyn Iterator<Item = (f64, &X)>) -> X;

/// The decision of αL + ½Ṁ ≻ 0 over boxes (module documentation).
pub struct ObserverCondition<'a> {
    forms: &'a BoundForms,
    scaling: DMatrix<f64>,
    /// W = T(αL)T, enclosed.
    weighted_gain: SymmetricIntervalMatrix,
    /// v̄_k of the joints M depends on, in the order of [`BoundForms::joints`].
    speeds: Vec<f64>,
    threshold: f64,
    monomials: Monomials,
    order: Vec<usize>,
}

impl<'a> ObserverCondition<'a> {
    /// The condition for the gain `alpha_l` = αL (symmetric), the scaling `scaling` = T
    /// (symmetric, nonsingular: any such T is sound), the velocity bounds `qd_max` (one per
    /// joint: |q̇_i| ≤ v̄_i), the threshold θ to prove f above, and Taylor models of `order`.
    pub fn new(
        forms: &'a BoundForms,
        alpha_l: &DMatrix<f64>,
        scaling: &DMatrix<f64>,
        qd_max: &[f64],
        threshold: f64,
        order: usize,
    ) -> Result<ObserverCondition<'a>, ObserverError> {
        let n = forms.dof();
        for (what, m) in [("gain αL", alpha_l), ("scaling T", scaling)] {
            if m.shape() != (n, n) {
                return Err(ObserverError::Dimensions {
                    what,
                    rows: m.nrows(),
                    cols: m.ncols(),
                    dof: n,
                });
            }
        }
        if qd_max.len() != n {
            return Err(ObserverError::Speeds {
                count: qd_max.len(),
                dof: n,
            });
        }
        if let Some((joint, &value)) = qd_max
            .iter()
            .enumerate()
            .find(|(_, v)| !(v.is_finite() && **v >= 0.0))
        {
            return Err(ObserverError::Speed { joint, value });
        }
        let joints = forms.joints();
        if joints.len() > MAX_VELOCITY_JOINTS {
            return Err(ObserverError::TooManyVertices {
                joints: joints.len(),
            });
        }
        // The hull of both triangles encloses the symmetric part of a rounded αL.
        let gain = SymmetricIntervalMatrix::from_lower_fn(n, |i, j| {
            let (a, b) = (alpha_l[(i, j)], alpha_l[(j, i)]);
            Interval::new(a.min(b), a.max(b))
        });
        Ok(ObserverCondition {
            forms,
            scaling: scaling.clone(),
            weighted_gain: gain.congruence(scaling),
            speeds: joints.iter().map(|&j| qd_max[j]).collect(),
            threshold,
            monomials: Monomials::new(joints.len(), order)?,
            order: elimination_order(forms),
        })
    }

    /// The velocity vertices: bit k of the index set gives −v̄_k.
    fn vertices(&self) -> impl Iterator<Item = Vec<f64>> + '_ {
        box_vertices(&self.speeds)
    }

    /// ½ T S T for a symmetric S given by its lower triangle, in any linear combination
    /// `combine(terms)` = Σ c·x of point coefficients and entries; the lower triangle.
    fn congruence<X: Clone>(&self, s: &[X], combine: &Combination<X>) -> Vec<X> {
        let n = self.forms.dof();
        let t = &self.scaling;
        let entry = |i: usize, j: usize| &s[lower(i, j)];
        // Y = S T (row-major, n × n), then ½ TᵀY, lower triangle; zero coefficients skipped.
        let y: Vec<X> = (0..n * n)
            .map(|e| {
                let (i, j) = (e / n, e % n);
                combine(
                    &mut (0..n)
                        .filter(|&k| t[(k, j)] != 0.0)
                        .map(|k| (t[(k, j)], entry(i, k))),
                )
            })
            .collect();
        (0..n)
            .flat_map(|i| (0..=i).map(move |j| (i, j)))
            .map(|(i, j)| {
                combine(
                    &mut (0..n)
                        .filter(|&k| t[(k, i)] != 0.0)
                        .map(|k| (0.5 * t[(k, i)], &y[k * n + j])),
                )
            })
            .collect()
    }
}

/// Σ c·x in floating point.
fn point_sum(terms: &mut dyn Iterator<Item = (f64, &f64)>) -> f64 {
    terms.fold(0.0, |acc, (c, x)| acc + c * x)
}

/// Σ c·x in Taylor models.
fn model_sum<'b>(terms: &mut dyn Iterator<Item = (f64, &TaylorModel<'b>)>) -> TaylorModel<'b> {
    terms.fold(
        TaylorModel::constant(Interval::point(0.0)),
        |acc, (c, x)| acc.add_scaled(c, x),
    )
}

/// λmin of a symmetric point matrix (floating point: a sampled value; NaN if it fails).
fn lambda_min(a: DMatrix<f64>) -> f64 {
    let n = a.nrows();
    SymmetricEigen::try_new(a, f64::EPSILON, SWEEPS_PER_ROW * n.max(1))
        .map_or(f64::NAN, |e| e.eigenvalues.min())
}

impl BoxObjective for ObserverCondition<'_> {
    fn bound(&self, b: &QBox) -> BoxBound {
        let n = self.forms.dof();
        let w = &self.weighted_gain;
        // Sampled: every vertex at the centre, in floating point.
        let centre_slopes = self.forms.at(Form::MassSlopes, &b.centre());
        let centre_e: Vec<Vec<f64>> = centre_slopes
            .iter()
            .map(|s| self.congruence(s, &point_sum))
            .collect();
        let w_mid = w.midpoint();
        let mut vertices: Vec<(f64, Vec<f64>)> = self
            .vertices()
            .map(|v| {
                let a = DMatrix::from_fn(n, n, |i, j| {
                    w_mid[(i, j)]
                        + v.iter()
                            .zip(&centre_e)
                            .map(|(vk, e)| vk * e[lower(i, j)])
                            .sum::<f64>()
                });
                (lambda_min(a), v)
            })
            .collect();
        vertices.sort_by(|x, y| x.0.total_cmp(&y.0));
        let sampled = vertices.first().map_or(f64::INFINITY, |v| v.0);
        // The Taylor models of E_k = ½ T ∂M/∂q_k T.
        let frame = ModelBox::new(&self.monomials, b);
        let lanes: Vec<TaylorModel> = (0..b.dims())
            .map(|l| TaylorModel::variable(&frame, l))
            .collect();
        let slopes = self.forms.eval_in(Form::MassSlopes, |l| lanes[l].clone());
        let e: Vec<Vec<TaylorModel>> = slopes
            .iter()
            .map(|s| self.congruence(s, &model_sum))
            .collect();
        let ranges: Vec<Vec<Interval>> = e
            .iter()
            .map(|ek| ek.iter().map(|x| x.range()).collect())
            .collect();
        let interval_bound = |speeds: &mut dyn Iterator<Item = Interval>| {
            let speeds: Vec<Interval> = speeds.collect();
            lambda_min_lower(&SymmetricIntervalMatrix::from_lower_fn(n, |i, j| {
                speeds
                    .iter()
                    .zip(&ranges)
                    .fold(w.get(i, j), |acc, (&v, r)| acc + v * r[lower(i, j)])
            }))
        };
        let everywhere =
            interval_bound(&mut self.speeds.iter().map(|&s| Interval { lo: -s, hi: s }));
        if everywhere >= self.threshold {
            return BoxBound {
                certified: everywhere,
                sampled,
                split: None,
            };
        }
        let mut certified = f64::INFINITY;
        for (_, v) in &vertices {
            let cheap = interval_bound(&mut v.iter().map(|&x| Interval::point(x)));
            if cheap >= self.threshold {
                certified = certified.min(cheap);
                continue;
            }
            // The models of W + Σ_k v_k E_k, whose ranges keep the cancellations between the
            // E_k that the sum of their separate ranges loses.
            let a: Vec<TaylorModel> = (0..n)
                .flat_map(|i| (0..=i).map(move |j| (i, j)))
                .map(|(i, j)| {
                    v.iter()
                        .zip(&e)
                        .fold(TaylorModel::constant(w.get(i, j)), |acc, (&vk, ek)| {
                            acc.add_scaled(vk, &ek[lower(i, j)])
                        })
                })
                .collect();
            let combined = lambda_min_lower(&SymmetricIntervalMatrix::from_lower_fn(n, |i, j| {
                a[lower(i, j)].range()
            }));
            let cheap = cheap.max(combined);
            if cheap >= self.threshold {
                certified = certified.min(cheap);
                continue;
            }
            let theta = TaylorModel::constant(Interval::point(self.threshold));
            let proof = positive_definite(&self.order, |i, j| {
                let entry = a[lower(i, j)].clone();
                if i == j {
                    entry - theta.clone()
                } else {
                    entry
                }
            });
            match proof {
                Ok(()) => certified = certified.min(self.threshold),
                Err(failure) => {
                    return BoxBound {
                        certified: cheap.min(everywhere),
                        sampled,
                        split: widest(&failure.pivot.lane_widths()),
                    }
                }
            }
        }
        BoxBound {
            certified,
            sampled,
            split: None,
        }
    }
}

/// T ≈ (αL)^{-1/2} by the symmetric eigendecomposition of `alpha_l` = αL (floating point: any T
/// is sound). Where αL is not finite (α and L near f64::MAX), T = I: nalgebra's symmetric
/// eigen-solver is never given a non-finite matrix, on which it need not terminate.
pub fn observer_scaling(alpha_l: &DMatrix<f64>) -> DMatrix<f64> {
    let al = alpha_l;
    if !al.iter().all(|x| x.is_finite()) {
        return DMatrix::identity(al.nrows(), al.ncols());
    }
    let e = al.clone().symmetric_eigen();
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

/// The search of ν over `region` for the observer gain αL = `alpha` · `l`, within `budget`
/// reference boxes of a certificate (the certificate of controller.md §6b).
pub fn observer_terms(
    forms: &BoundForms,
    region: &Region,
    alpha: f64,
    l: &DMatrix<f64>,
    budget: usize,
) -> ObserverTerms {
    let n = l.nrows();
    let t = observer_scaling(&(l * alpha));
    let p = Interval::point;
    let al = SymmetricIntervalMatrix::from_lower_fn(n, |i, j| p(alpha) * p(l[(i, j)]));
    let one_minus_eta = lambda_min_lower(&al.congruence(&t));
    let qd_max: Vec<f64> = region.joints().iter().map(|j| j.qd_max()).collect();
    let objective = VelocityNorm {
        forms,
        matrix: RateMatrix::WeightedMassRate(t.clone()),
        qd_max,
    };
    // ‖TṀT‖ ≤ 2ν: stop once ν is proven below 95 % of 1 − η, or refuted above it.
    let threshold = 2.0 * one_minus_eta * 0.95;
    let settings = SearchSettings {
        tolerance: 0.05,
        absolute: 0.0,
        max_boxes: affordable_boxes(forms, norm_boxes(budget)),
        seed: None,
        decide: Some(threshold),
    };
    let r = search(
        &objective,
        root_box(forms, region),
        Sense::Max,
        &settings,
        &|_| {},
    );
    ObserverTerms {
        one_minus_eta,
        nu: (p(r.certified) * p(0.5)).hi,
        nu_sampled: 0.5 * r.sampled,
        at: r.at,
        work: r.boxes * box_weight(forms),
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
/// decisions of f > θ ([`ObserverCondition`]): the norm bound adds up the
/// worst cases of the velocity directions, the models keep their cancellations. Also the
/// sampled minimum.
///
/// The decisions run at `THRESHOLDS` of the sampled minimum in turn, the lowest first: a low
/// θ needs the fewest boxes, so the condition is proven as soon as it can be, and the boxes
/// left raise the value (and with it ρ). Each decision gets what the norm search and the
/// decisions before it left of the certificate's budget. A decision stopped by its boxes still
/// gives a lower bound (the worst box of its cover), so the value is the largest of them all.
/// `alpha_l` is αL, `budget` the certificate's in reference boxes.
pub fn observer_value(
    forms: &BoundForms,
    region: &Region,
    alpha_l: &DMatrix<f64>,
    budget: usize,
    terms: &ObserverTerms,
) -> (f64, f64) {
    let p = Interval::point;
    let by_norm = (p(terms.one_minus_eta) - p(terms.nu)).lo;
    let sampled = terms.one_minus_eta - terms.nu_sampled;
    if by_norm > 0.0 || sampled.is_nan() || sampled <= 0.0 {
        return (by_norm, sampled);
    }
    let qd_max: Vec<f64> = region.joints().iter().map(|j| j.qd_max()).collect();
    let scaling = observer_scaling(alpha_l);
    let root = root_box(forms, region);
    let (mut value, mut worst) = (by_norm, sampled);
    let mut left = budget.saturating_sub(terms.work);
    for fraction in THRESHOLDS {
        if left == 0 {
            break;
        }
        let theta = fraction * sampled;
        let Ok(objective) =
            ObserverCondition::new(forms, alpha_l, &scaling, &qd_max, theta, MODEL_ORDER)
        else {
            break;
        };
        let settings = SearchSettings {
            tolerance: 0.0,
            absolute: 0.0,
            max_boxes: affordable_boxes(forms, left),
            seed: None,
            decide: Some(theta),
        };
        let r = search(&objective, root.clone(), Sense::Min, &settings, &|_| {});
        value = value.max(r.certified);
        worst = worst.min(r.sampled);
        left = left.saturating_sub(r.boxes * box_weight(forms));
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

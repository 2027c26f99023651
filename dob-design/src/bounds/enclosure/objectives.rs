//! The quantities the certificate bounds over R (controller.md §5, §6b), as branch-and-bound
//! [`super::search::BoxObjective`]s over boxes of joint positions.
//!
//! * [`MassEigen`]: λmin(M) (for Mm) or λmax(M) (for MM).
//! * [`VelocityNorm`]: the largest spectral norm over the velocity box of a matrix linear in
//!   q̇ — C (for CM), Ṁ, d/dt M⁻¹ (for δ), or the congruence T Ṁ T of the weighted observer
//!   condition of §6b. A norm of a matrix linear in q̇ is convex and even in q̇, so for fixed q
//!   its maximum over the velocity box is attained at one of the box's vertices, taken up to
//!   sign (2^(n−1) of them). Beside it, always, the magnitude bound
//!   ‖Σ_k A_k q̇_k‖₂ ≤ ‖Σ_k |A_k| v_k‖₂ (entrywise absolute values; the spectral norm is
//!   monotone on non-negative matrices), which needs no vertices: it alone is used for robots
//!   with more joints than [`MAX_VERTEX_JOINTS`], and for the weighted observer condition,
//!   which the design leaves a wide margin to.
//!
//! Each box is evaluated in [`Centred`] forms; the combinations at a vertex are done in that
//! domain (exact linear operations). Eigenvalues are bounded by `extreme_eigenvalue`, which
//! stays tight for the separated eigenvalues of badly scaled matrices; a norm is the largest
//! |eigenvalue| of a symmetric matrix, and ‖C‖₂ the largest eigenvalue of the symmetric
//! [[0, C], [Cᵀ, 0]]. At each vertex a cheap bound (the interval matrix of the entries,
//! [`super::interval_matrix`]) comes first; the tight bound is computed only for the vertices
//! whose cheap bound exceeds the best tight bound so far, which leaves the maximum unchanged.
//! The sampled value of a box is the quantity at the box centre, in f64, at the best vertex.

use super::centred::{Centred, Offsets};
pub use super::extreme_eigenvalue::Extreme;
use super::extreme_eigenvalue::{extreme_eigenvalue, BoxTaylor, EigenBound};
use super::forms::{BoundForms, Form, QBox};
use super::interval_matrix::{
    lambda_max_upper, lambda_min_lower, spectral_norm_upper, IntervalMatrix,
    SymmetricIntervalMatrix,
};
use super::search::{BoxBound, BoxObjective};
use crate::expr::{Domain, Interval};
use crate::region::box_vertices;
use nalgebra::DMatrix;
use rayon::prelude::*;

/// Vertices of the velocity box are enumerated up to this many joints (2^(n−1) = 256).
pub const MAX_VERTEX_JOINTS: usize = 9;

/// Calls `$f::<D>($args)` with the smallest supported lane count `D` ≥ `$n` (16 at most:
/// boxes with more varying joints keep the rest as plain intervals).
macro_rules! with_lanes {
    ($n:expr, $f:ident($($args:expr),*)) => {
        match $n {
            0..=2 => $f::<2>($($args),*),
            3..=4 => $f::<4>($($args),*),
            5..=6 => $f::<6>($($args),*),
            7..=8 => $f::<8>($($args),*),
            9..=12 => $f::<12>($($args),*),
            _ => $f::<16>($($args),*),
        }
    };
}
pub(crate) use with_lanes;

/// The lane count `D` that `with_lanes!` picks for a box of `dims` dimensions.
pub fn lanes(dims: usize) -> usize {
    fn count<const D: usize>() -> usize {
        D
    }
    with_lanes!(dims, count())
}

/// The work of the reference box of the searches' budgets ([`box_weight`]): operations of
/// ∂²M/∂q² times lanes, a little above that of the largest part of the arms that the budgets'
/// shares were sized on (a 7-joint arm with its gripper: 15,476 operations in 8 lanes and the
/// value). Every part up to that size searches the boxes its shares say.
pub const REFERENCE_BOX_WORK: usize = 140_000;

/// The work of one box of a search over `forms`, in reference boxes ([`REFERENCE_BOX_WORK`]),
/// at least 1. Every objective over the forms evaluates the second-order forms of M on its
/// box, whose cost grows as the operations of the curvature form times the lanes of the
/// centred domain ([`lanes`]: one per box dimension, and the value). The searches' budgets
/// are counts of reference boxes, so a part larger than the reference gets fewer of its boxes
/// for the same work, and the same inputs still give the same result on any machine.
pub fn box_weight(forms: &BoundForms) -> usize {
    let work = forms.curvature_ops() * (lanes(forms.joints().len()) + 1);
    work.div_ceil(REFERENCE_BOX_WORK).max(1)
}

/// The boxes of `forms` that `budget` reference boxes buy ([`box_weight`]), at least one: the
/// root box, which every search needs.
pub fn affordable_boxes(forms: &BoundForms, budget: usize) -> usize {
    (budget / box_weight(forms)).max(1)
}

/// λmin(M(q)) or λmax(M(q)) over boxes.
pub struct MassEigen<'a> {
    pub forms: &'a BoundForms,
    pub extreme: Extreme,
    /// A bound of the extreme valid at every configuration
    /// ([`crate::bounds::inertia::energy_ratio`]): a floor under every box's bound of λmin, or a
    /// ceiling over every box's bound of λmax.
    pub everywhere: f64,
}

/// The matrices linear in q̇ that [`VelocityNorm`] bounds.
#[derive(Clone, Debug, PartialEq)]
pub enum RateMatrix {
    /// The Christoffel C(q, q̇) of controller.md §1.
    Coriolis,
    /// Ṁ(q, q̇) = Σ_k ∂M/∂q_k q̇_k.
    MassRate,
    /// d/dt M⁻¹ = Σ_k ∂M⁻¹/∂q_k q̇_k.
    InverseRate,
    /// T Ṁ(q, q̇) T for a constant symmetric T (the weighted observer condition of §6b).
    WeightedMassRate(DMatrix<f64>),
}

/// max over the velocity box of ‖A(q, q̇)‖₂ for a [`RateMatrix`] A, over boxes of q.
pub struct VelocityNorm<'a> {
    pub forms: &'a BoundForms,
    pub matrix: RateMatrix,
    /// The velocity bound v_i of every joint (|q̇_i| ≤ v_i).
    pub qd_max: Vec<f64>,
}

impl BoxObjective for MassEigen<'_> {
    fn bound(&self, b: &QBox) -> BoxBound {
        with_lanes!(self.forms.joints().len(), mass_eigen(self, b))
    }
}

/// The better of the eigenvalue bounds from second-order Taylor forms (tight on small boxes)
/// and from centred forms (tight on large ones).
fn mass_eigen<const D: usize>(o: &MassEigen, b: &QBox) -> BoxBound {
    let n = o.forms.dof();
    let centre = symmetric(n, &o.forms.at(Form::Mass, &b.centre())[0]);
    let (forms, radius) = o.forms.taylor::<D>(b);
    let taylor: Vec<BoxTaylor<'_, D>> = (0..n * n)
        .map(|e| BoxTaylor {
            form: forms[lower(e / n, e % n)],
            radius: &radius,
        })
        .collect();
    let by_taylor = extreme_eigenvalue(&taylor, &centre, o.extreme);
    let offsets: Offsets<D> = o.forms.offsets(b);
    let lower_entries = &o.forms.eval::<D>(Form::Mass, b, &offsets)[0];
    let centred: Vec<Centred<'_, D>> = (0..n * n)
        .map(|e| lower_entries[lower(e / n, e % n)])
        .collect();
    let by_centred = extreme_eigenvalue(&centred, &centre, o.extreme);
    let taylor_wins = match o.extreme {
        Extreme::Smallest => by_taylor.bound >= by_centred.bound,
        Extreme::Largest => by_taylor.bound <= by_centred.bound,
    };
    let e = if taylor_wins { by_taylor } else { by_centred };
    let certified = match o.extreme {
        Extreme::Smallest => e.bound.max(o.everywhere),
        Extreme::Largest => e.bound.min(o.everywhere),
    };
    BoxBound {
        certified,
        sampled: e.at_centre,
        split: e.split,
    }
}

impl BoxObjective for VelocityNorm<'_> {
    fn bound(&self, b: &QBox) -> BoxBound {
        with_lanes!(self.forms.joints().len(), velocity_norm(self, b))
    }
}

/// The velocity vectors at which a norm is evaluated: the vertices of the box up to sign
/// (the first joint's velocity is kept positive), over the joints the matrix depends on.
pub(crate) fn vertices(qd_max: &[f64], joints: &[usize]) -> Vec<Vec<f64>> {
    let Some((&first, free)) = joints.split_first() else {
        return vec![vec![0.0; qd_max.len()]];
    };
    let widths: Vec<f64> = free.iter().map(|&j| qd_max[j]).collect();
    box_vertices(&widths)
        .map(|signed| {
            let mut v = vec![0.0; qd_max.len()];
            v[first] = qd_max[first];
            for (&j, x) in free.iter().zip(signed) {
                v[j] = x;
            }
            v
        })
        .collect()
}

impl VelocityNorm<'_> {
    /// The joints whose velocity the matrix depends on: all of them for C (its columns involve
    /// ∂M/∂q_j contracted with every q̇), those M depends on for the others.
    pub(crate) fn velocity_joints(&self) -> Vec<usize> {
        match self.matrix {
            RateMatrix::Coriolis => (0..self.forms.dof()).collect(),
            _ => self.forms.joints().to_vec(),
        }
    }

    /// Which lowered form the matrix is built from.
    fn form(&self) -> Form {
        match self.matrix {
            RateMatrix::InverseRate => Form::InverseSlopes,
            _ => Form::MassSlopes,
        }
    }
}

/// The matrix of `o` at velocity `v`, from the per-joint slope blocks of its form, in any
/// domain: Ṁ-like matrices Σ_k v_k S_k (lower triangles), or C = ½(Ṁ + A − Aᵀ) with
/// A_ij = Σ_k v_k ∂M_ik/∂q_j (so C_ij = Σ_k ½(∂M_ij/∂q_k + ∂M_ik/∂q_j − ∂M_jk/∂q_i) v_k, §1).
/// Returned as a full n×n matrix, row-major.
pub(crate) fn rate_matrix<T: Domain + Copy>(
    o: &VelocityNorm,
    slopes: &[Vec<T>],
    v: &[f64],
) -> Vec<T> {
    let n = o.forms.dof();
    let joints = o.forms.joints();
    let zero = T::constant(0.0);
    let scaled = |k: usize, e: usize| T::constant(v[joints[k]]) * slopes[k][e];
    let rate: Vec<T> = (0..n * (n + 1) / 2)
        .map(|e| (0..joints.len()).fold(zero, |acc, k| acc + scaled(k, e)))
        .collect();
    let full = |i: usize, j: usize| rate[lower(i, j)];
    match o.matrix {
        RateMatrix::Coriolis => {
            // A_ij = Σ_k v_k ∂_j M_ik: column j of A is (∂M/∂q_j)·v, zero for joints M does
            // not depend on.
            let column = |i: usize, j: usize| -> T {
                match joints.iter().position(|&jj| jj == j) {
                    Some(l) => (0..n).fold(zero, |acc, k| {
                        acc + T::constant(v[k]) * slopes[l][lower(i, k)]
                    }),
                    None => zero,
                }
            };
            let a: Vec<T> = (0..n * n).map(|e| column(e / n, e % n)).collect();
            let half = T::constant(0.5);
            (0..n * n)
                .map(|e| {
                    let (i, j) = (e / n, e % n);
                    half * (full(i, j) + a[i * n + j] - a[j * n + i])
                })
                .collect()
        }
        _ => (0..n * n).map(|e| full(e / n, e % n)).collect(),
    }
}

fn velocity_norm<const D: usize>(o: &VelocityNorm, b: &QBox) -> BoxBound {
    let n = o.forms.dof();
    let joints = o.velocity_joints();
    let offsets: Offsets<D> = o.forms.offsets(b);
    let slopes = o.forms.eval::<D>(o.form(), b, &offsets);
    let centre_slopes = o.forms.at(o.form(), &b.centre());
    let point_norm = |v: &[f64]| spectral_norm(&weighted(o, n, &rate_matrix(o, &centre_slopes, v)));
    let magnitude = magnitude_bound(o, n, &slopes, &joints);
    let weighted_condition = matches!(o.matrix, RateMatrix::WeightedMassRate(_));
    if joints.len() > MAX_VERTEX_JOINTS || weighted_condition {
        let sampled = vertices(&o.qd_max, &joints[..joints.len().min(MAX_VERTEX_JOINTS)])
            .par_iter()
            .map(|v| point_norm(v))
            .reduce(|| 0.0, f64::max);
        return BoxBound {
            certified: magnitude,
            sampled,
            split: None,
        };
    }
    // Every vertex with its centred matrix, its cheap bound and its value at the centre. The
    // vertices are independent, and a largest value is the same in any order: in parallel.
    let mut candidates: Vec<(f64, Vec<Centred<'_, D>>, Vec<f64>)> = vertices(&o.qd_max, &joints)
        .into_par_iter()
        .map(|v| {
            let a = weighted_centred(o, rate_matrix(o, &slopes, &v), n);
            (interval_norm(o, n, &a), a, v)
        })
        .collect();
    candidates.sort_by(|x, y| y.0.total_cmp(&x.0));
    let sampled = candidates
        .par_iter()
        .map(|(_, _, v)| point_norm(v))
        .reduce(|| 0.0, f64::max);
    let mut certified = 0.0f64;
    let mut split = None;
    for (cheap, a, v) in &candidates {
        if *cheap <= certified {
            break;
        }
        let centre = weighted(o, n, &rate_matrix(o, &centre_slopes, v));
        let tight = tight_norm(o, n, a, &centre);
        if tight.bound.min(*cheap) > certified {
            certified = tight.bound.min(*cheap);
            split = tight.split;
        }
    }
    BoxBound {
        certified: certified.min(magnitude),
        sampled,
        split,
    }
}

/// The tight bound of ‖A‖₂ for the centred matrix `a` (row-major) whose centre value is
/// `centre`: the larger of λmax and −λmin for symmetric matrices, λmax([[0, C], [Cᵀ, 0]])
/// for C.
fn tight_norm<const D: usize>(
    o: &VelocityNorm,
    n: usize,
    a: &[Centred<'_, D>],
    centre: &DMatrix<f64>,
) -> EigenBound {
    match o.matrix {
        RateMatrix::Coriolis => {
            let zero = Centred::constant(Interval::point(0.0));
            let embedded: Vec<Centred<'_, D>> = (0..4 * n * n)
                .map(|e| {
                    let (i, j) = (e / (2 * n), e % (2 * n));
                    match (i < n, j < n) {
                        (true, false) => a[i * n + (j - n)],
                        (false, true) => a[j * n + (i - n)],
                        _ => zero,
                    }
                })
                .collect();
            let centre = DMatrix::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
                (true, false) => centre[(i, j - n)],
                (false, true) => centre[(j, i - n)],
                _ => 0.0,
            });
            extreme_eigenvalue(&embedded, &centre, Extreme::Largest)
        }
        _ => {
            let top = extreme_eigenvalue(a, centre, Extreme::Largest);
            let bottom = extreme_eigenvalue(a, centre, Extreme::Smallest);
            if top.bound >= -bottom.bound {
                top
            } else {
                EigenBound {
                    bound: -bottom.bound,
                    ..bottom
                }
            }
        }
    }
}

/// ‖A‖₂ of the centred matrix (row-major) from the interval matrix of its entries: the cheap
/// bound.
fn interval_norm<const D: usize>(o: &VelocityNorm, n: usize, a: &[Centred<'_, D>]) -> f64 {
    match &o.matrix {
        RateMatrix::Coriolis => {
            spectral_norm_upper(&IntervalMatrix::from_fn(n, n, |i, j| a[i * n + j].range))
        }
        _ => symmetric_norm(&SymmetricIntervalMatrix::from_lower_fn(n, |i, j| {
            a[i * n + j].range
        })),
    }
}

/// TᵀAT for the weighted condition, in the centred domain (A itself otherwise).
fn weighted_centred<'b, const D: usize>(
    o: &VelocityNorm,
    a: Vec<Centred<'b, D>>,
    n: usize,
) -> Vec<Centred<'b, D>> {
    let RateMatrix::WeightedMassRate(t) = &o.matrix else {
        return a;
    };
    let zero = Centred::constant(Interval::point(0.0));
    let combine = |terms: &mut dyn Iterator<Item = (f64, Centred<'b, D>)>| {
        terms.fold(zero, |acc, (c, x)| acc + x.scaled(c))
    };
    let at: Vec<Centred<'b, D>> = (0..n * n)
        .map(|e| {
            let (i, j) = (e / n, e % n);
            combine(&mut (0..n).map(|k| (t[(k, j)], a[i * n + k])))
        })
        .collect();
    (0..n * n)
        .map(|e| {
            let (i, j) = (e / n, e % n);
            combine(&mut (0..n).map(|k| (t[(k, i)], at[k * n + j])))
        })
        .collect()
}

/// ‖S‖₂ = max(|λmin|, |λmax|) of a symmetric interval matrix, rigorously.
fn symmetric_norm(s: &SymmetricIntervalMatrix) -> f64 {
    (-lambda_min_lower(s)).max(lambda_max_upper(s))
}

/// The magnitude bound ‖Σ_k |A_k| v_k‖₂ (module documentation), with A_k the coefficient of
/// q̇_k: for C, A_k = ½(S_k + B_k − B_kᵀ) with S_k = ∂M/∂q_k and (B_k)_ij = ∂M_ik/∂q_j.
fn magnitude_bound<const D: usize>(
    o: &VelocityNorm,
    n: usize,
    slopes: &[Vec<Centred<'_, D>>],
    joints: &[usize],
) -> f64 {
    let mut sum = vec![0.0f64; n * n];
    for &k in joints {
        let mut unit = vec![0.0; n];
        unit[k] = 1.0;
        let coefficient: Vec<Centred<'_, D>> = rate_matrix(o, slopes, &unit);
        for (s, c) in sum.iter_mut().zip(&coefficient) {
            let mag = c.range.lo.abs().max(c.range.hi.abs());
            *s = (Interval::point(*s) + Interval::point(mag) * Interval::point(o.qd_max[k])).hi;
        }
    }
    let interval = |i: usize, j: usize| Interval::new(-sum[i * n + j], sum[i * n + j]);
    match &o.matrix {
        RateMatrix::WeightedMassRate(t) => {
            symmetric_norm(&SymmetricIntervalMatrix::from_lower_fn(n, interval).congruence(t))
        }
        _ => spectral_norm_upper(&IntervalMatrix::from_fn(n, n, interval)),
    }
}

/// The point matrix (row-major), congruent by T for the weighted condition.
fn weighted(o: &VelocityNorm, n: usize, a: &[f64]) -> DMatrix<f64> {
    let m = DMatrix::from_row_slice(n, n, a);
    match &o.matrix {
        RateMatrix::WeightedMassRate(t) => t.transpose() * m * t,
        _ => m,
    }
}

/// The spectral norm of a point matrix (floating point: a sampled value).
fn spectral_norm(a: &DMatrix<f64>) -> f64 {
    a.clone().singular_values().max()
}

/// Position of entry (i, j) in a lower triangle stored row by row.
pub(crate) fn lower(i: usize, j: usize) -> usize {
    let (a, b) = if j <= i { (i, j) } else { (j, i) };
    a * (a + 1) / 2 + b
}

/// The symmetric matrix of a lower triangle.
pub(crate) fn symmetric(n: usize, lower_values: &[f64]) -> DMatrix<f64> {
    DMatrix::from_fn(n, n, |i, j| lower_values[lower(i, j)])
}

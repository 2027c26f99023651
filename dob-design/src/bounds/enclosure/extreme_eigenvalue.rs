//! A rigorous bound of an extreme eigenvalue of a symmetric matrix that depends on q, over a
//! box, tight when the eigenvalue is separated from the rest of the spectrum.
//!
//! Plain Weyl bounds, λmin(A(x)) ≥ λmin(A_c) − ‖A(x) − A_c‖₂, charge the small eigenvalue of
//! a mass matrix (the light wrist) with the variation of its large entries (the heavy
//! shoulder), which over a box of a few tenths of a radian is far larger than the eigenvalue
//! itself. The variation that matters to first order is the Rayleigh quotient's along the
//! eigenvector (Hellmann–Feynman); the rest enters only squared, through the coupling. So:
//!
//! 1. Take the eigenvectors Q of the matrix at the box centre, in floating point (any Q is
//!    sound, a good one is tight), ordered so that the wanted eigenvalue comes first.
//! 2. Form A(x) = Qᵀ M(x) Q in the centred-form domain (exact linear combinations, so the
//!    first-order terms of every entry cancel as they do in exact arithmetic), and its interval
//!    enclosure over the box.
//! 3. For a split of the indices into a leading block K and the rest R, with a ≤ λmin(A_KK),
//!    c ≤ λmin(A_RR) and β ≥ ‖A_KR‖₂ (rigorous bounds of the interval blocks), every x = (u, v)
//!    satisfies
//!    ```text
//!    xᵀAx ≥ a‖u‖² − 2β‖u‖‖v‖ + c‖v‖² ≥ λmin([[a, β], [β, c]]) ‖x‖²,
//!    ```
//!    so λmin(A) ≥ ((a + c) − √((a − c)² + 4β²)) / 2. Applied from the bottom up: with the
//!    diagonal of A in increasing order (the centre's eigenvalues), L(i), a lower bound of
//!    λmin of the trailing block A[i..n], is the best over leading blocks of size k of the
//!    formula with a from the k×k block ([`lambda_min_lower`]; the entry's lower end for
//!    k = 1), c = L(i + k) and β the coupling. For separated eigenvalues β is first order in
//!    the box width and c − a is not small, so each step loses only second order; a cluster
//!    of close eigenvalues is taken as one block.
//! 4. A = QᵀMQ with Q only nearly orthogonal: xᵀMx = yᵀAy for y = Q⁻¹x and
//!    ‖y‖² ∈ [‖x‖²/λmax(QᵀQ), ‖x‖²/λmin(QᵀQ)], so λmin(A) ≥ s gives λmin(M) ≥ s/λmax(QᵀQ)
//!    when s ≥ 0 and s/λmin(QᵀQ) when s < 0, with QᵀQ enclosed in interval arithmetic.
//!
//! The largest eigenvalue is −λmin of −M. The routine also names the box side that widens
//! the Rayleigh quotient most, the best side to split next.
//!
//! The entries can be any [`Enclosure`] that combines linearly with point coefficients:
//! centred forms ([`Centred`]) or second-order Taylor forms ([`BoxTaylor`]).

use super::centred::Centred;
use super::interval_matrix::{
    lambda_max_upper, lambda_min_lower, spectral_norm_upper, IntervalMatrix,
    SymmetricIntervalMatrix,
};
use super::second_order::Taylor2;
use crate::expr::Interval;
use nalgebra::{DMatrix, SymmetricEigen};

/// Whether the smallest or the largest eigenvalue is bounded.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Extreme {
    /// A lower bound of the smallest eigenvalue.
    Smallest,
    /// An upper bound of the largest eigenvalue.
    Largest,
}

/// The bound and where to split the box next.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EigenBound {
    /// Lower bound of λmin (Smallest) or upper bound of λmax (Largest) over the box.
    pub bound: f64,
    /// The extreme eigenvalue of the centre matrix (floating point: a sampled value).
    pub at_centre: f64,
    /// The lane whose term widens the Rayleigh quotient most.
    pub split: Option<usize>,
}

/// An enclosure over a box of a function of q that combines linearly with point coefficients.
pub trait Enclosure: Clone {
    /// The zero function over the same box.
    fn zero_like(&self) -> Self;
    /// `self + c·other`.
    fn add_scaled(&self, c: f64, other: &Self) -> Self;
    /// The interval of values over the box.
    fn range(&self) -> Interval;
    /// How much each lane widens the enclosure (for choosing the side to split).
    fn lane_widths(&self) -> Vec<f64>;
}

impl<const D: usize> Enclosure for Centred<'_, D> {
    fn zero_like(&self) -> Self {
        Centred::constant(Interval::point(0.0))
    }
    fn add_scaled(&self, c: f64, other: &Self) -> Self {
        *self + other.scaled(c)
    }
    fn range(&self) -> Interval {
        self.range
    }
    fn lane_widths(&self) -> Vec<f64> {
        self.lane_terms().iter().map(|t| t.hi - t.lo).collect()
    }
}

/// A second-order Taylor form with the half-widths of its box.
#[derive(Clone, Copy, Debug)]
pub struct BoxTaylor<'r, const D: usize> {
    pub form: Taylor2<D>,
    pub radius: &'r [f64; D],
}

impl<const D: usize> Enclosure for BoxTaylor<'_, D> {
    fn zero_like(&self) -> Self {
        BoxTaylor {
            form: Taylor2::zero(),
            radius: self.radius,
        }
    }
    fn add_scaled(&self, c: f64, other: &Self) -> Self {
        BoxTaylor {
            form: self.form.add_scaled(c, &other.form),
            radius: self.radius,
        }
    }
    fn range(&self) -> Interval {
        self.form.range(self.radius)
    }
    fn lane_widths(&self) -> Vec<f64> {
        (0..D)
            .map(|l| {
                let g = &self.form.gradient[l];
                let h: f64 = (0..D)
                    .map(|m| {
                        let x = self.form.hessian[l][m];
                        x.lo.abs().max(x.hi.abs()) * self.radius[m]
                    })
                    .sum();
                (g.lo.abs().max(g.hi.abs()) + h) * self.radius[l]
            })
            .collect()
    }
}

/// Sweeps allowed to the floating-point eigensolver per unit of dimension (it has no limit of
/// its own and can loop on degenerate input).
const SWEEPS_PER_ROW: usize = 30;

/// The bound of the module documentation for the symmetric matrix whose entries over the box
/// are `entries` (row-major n×n; only the lower triangle is read) and whose value at the box
/// centre is `centre`.
pub fn extreme_eigenvalue<E: Enclosure>(
    entries: &[E],
    centre: &DMatrix<f64>,
    extreme: Extreme,
) -> EigenBound {
    let n = centre.nrows();
    let sign = match extreme {
        Extreme::Smallest => 1.0,
        Extreme::Largest => -1.0,
    };
    let unknown = EigenBound {
        bound: -sign * f64::INFINITY,
        at_centre: f64::NAN,
        split: None,
    };
    if n == 0 {
        return unknown;
    }
    let signed_centre = centre * sign;
    let Some(eig) = SymmetricEigen::try_new(signed_centre, f64::EPSILON, SWEEPS_PER_ROW * n.max(1))
    else {
        return unknown;
    };
    if !eig.eigenvectors.iter().all(|x| x.is_finite()) {
        return unknown;
    }
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
    let q = DMatrix::from_fn(n, n, |i, j| eig.eigenvectors[(i, order[j])]);
    let at_centre = sign * eig.eigenvalues[order[0]];
    // A = Qᵀ (sign·M) Q in the centred domain: Y = (sign·M) Q, then the lower triangle of QᵀY.
    let m = |i: usize, j: usize| &entries[if j <= i { i * n + j } else { j * n + i }];
    let zero = entries[0].zero_like();
    let combination = |terms: &mut dyn Iterator<Item = (f64, &E)>| {
        terms.fold(zero.clone(), |acc, (c, x)| acc.add_scaled(c, x))
    };
    let y: Vec<E> = (0..n * n)
        .map(|e| {
            let (i, j) = (e / n, e % n);
            combination(&mut (0..n).map(|k| (sign * q[(k, j)], m(i, k))))
        })
        .collect();
    let a: Vec<E> = (0..n * n)
        .map(|e| {
            let (i, j) = (e / n, e % n);
            if j > i {
                zero.clone()
            } else {
                combination(&mut (0..n).map(|k| (q[(k, i)], &y[k * n + j])))
            }
        })
        .collect();
    let enclosure = SymmetricIntervalMatrix::from_lower_fn(n, |i, j| a[i * n + j].range());
    let s = trailing_bounds(&enclosure)[0];
    let gram = SymmetricIntervalMatrix::gram(&q);
    let scale = if s >= 0.0 {
        lambda_max_upper(&gram)
    } else {
        lambda_min_lower(&gram)
    };
    let split = a[0]
        .lane_widths()
        .into_iter()
        .enumerate()
        .filter(|&(_, w)| w > 0.0)
        .max_by(|x, y| x.1.total_cmp(&y.1))
        .map(|(l, _)| l);
    let lower = if scale > 0.0 && scale.is_finite() {
        (Interval::point(s) / Interval::point(scale)).lo
    } else {
        f64::NEG_INFINITY
    };
    EigenBound {
        bound: sign * lower,
        at_centre,
        split,
    }
}

/// L(i) for every i (module documentation, step 3): lower bounds of λmin(A[i..n]).
fn trailing_bounds(a: &SymmetricIntervalMatrix) -> Vec<f64> {
    let n = a.dim();
    let block = |from: usize, to: usize| {
        SymmetricIntervalMatrix::from_lower_fn(to - from, |i, j| a.get(from + i, from + j))
    };
    let mut l = vec![f64::INFINITY; n + 1];
    for i in (0..n).rev() {
        l[i] = (1..=n - i)
            .map(|k| {
                let lead = if k == 1 {
                    a.get(i, i).lo
                } else {
                    lambda_min_lower(&block(i, i + k))
                };
                if i + k == n {
                    return lead;
                }
                let coupling =
                    spectral_norm_upper(&IntervalMatrix::from_fn(k, n - i - k, |r, c| {
                        a.get(i + r, i + k + c)
                    }));
                two_by_two_lower(lead, l[i + k], coupling)
            })
            .fold(f64::NEG_INFINITY, f64::max);
    }
    l
}

/// λmin([[a, β], [β, c]]) = ((a + c) − √((a − c)² + 4β²)) / 2, rounded down: a lower bound of
/// λmin of every symmetric matrix with a ≤ λmin of its leading block, c ≤ λmin of its trailing
/// block and β ≥ the norm of the coupling (it decreases in β and increases in a and c).
fn two_by_two_lower(a: f64, c: f64, beta: f64) -> f64 {
    if !(a.is_finite() && c.is_finite() && beta.is_finite()) {
        return f64::NEG_INFINITY;
    }
    let (a, c, b) = (
        Interval::point(a),
        Interval::point(c),
        Interval::point(beta),
    );
    let d = a - c;
    let root = (d * d + Interval::point(4.0) * b * b).sqrt();
    ((a + c - root) * Interval::point(0.5)).lo
}

#[cfg(test)]
mod tests {
    use super::super::centred::Offsets;
    use super::*;
    use crate::expr::Domain;

    /// M(x) = [[3 + x, 0.1 cos x], [0.1 cos x, 0.01 + 0.001 sin x]] over x ∈ [−0.2, 0.2]: a
    /// heavy and a light joint. The bound must lie below the sampled minimum and close to it,
    /// where plain Weyl on the entries (radius ≥ 0.2 on the heavy entry) is negative.
    #[test]
    fn separated_small_eigenvalue_is_tight_where_weyl_fails() {
        let x = Interval::new(-0.2, 0.2);
        let offsets: Offsets<2> = [x, Interval::point(0.0)];
        let xc = Centred::<2>::lane(0, x, 0.0, &offsets);
        let k = |v: f64| Centred::<2>::constant(Interval::point(v));
        let m11 = k(3.0) + xc;
        let m21 = k(0.1) * xc.cos();
        let m22 = k(0.01) + k(0.001) * xc.sin();
        let entries = [m11, m21, m21, m22];
        let at = |x: f64| {
            DMatrix::from_row_slice(
                2,
                2,
                &[
                    3.0 + x,
                    0.1 * x.cos(),
                    0.1 * x.cos(),
                    0.01 + 0.001 * x.sin(),
                ],
            )
        };
        let b = extreme_eigenvalue(&entries, &at(0.0), Extreme::Smallest);
        let sampled = (0..=400)
            .map(|i| -0.2 + 0.4 * i as f64 / 400.0)
            .map(|x| at(x).symmetric_eigenvalues().min())
            .fold(f64::INFINITY, f64::min);
        assert!(b.bound <= sampled, "{b:?} above {sampled}");
        assert!(
            b.bound >= 0.9 * sampled,
            "{b:?} not within 10 % of {sampled}"
        );
        // Plain Weyl on the entries: λmin(midpoint) minus the radius, at least 0.2 here.
        let whole = SymmetricIntervalMatrix::from_lower_fn(2, |i, j| entries[i * 2 + j].range);
        let r = whole.radius().norm();
        assert!(
            whole.midpoint().symmetric_eigenvalues().min() - r < 0.0,
            "plain Weyl fails"
        );
        let top = extreme_eigenvalue(&entries, &at(0.0), Extreme::Largest);
        let sampled_top = (0..=400)
            .map(|i| -0.2 + 0.4 * i as f64 / 400.0)
            .map(|x| at(x).symmetric_eigenvalues().max())
            .fold(f64::NEG_INFINITY, f64::max);
        assert!(
            top.bound >= sampled_top && top.bound <= sampled_top + 0.01,
            "{top:?}"
        );
        assert_eq!(b.split, Some(0));
    }
}

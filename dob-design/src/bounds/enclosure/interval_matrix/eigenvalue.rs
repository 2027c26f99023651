//! Rigorous bounds of the extreme eigenvalues of symmetric interval matrices: Mm ≤ λmin M and
//! λmax M ≤ MM of controller.md §5, and the definiteness conditions (⪰ μI, ≻ 0) of §6 and §6b.
//!
//! Three routes, each rigorous, the best kept (the mathematics is in the parent module):
//! Gershgorin on 𝐀, Weyl λmin(A_c − ‖R‖₂ I), scaled Weyl λmin(A_c − r·diag|A_c,ii|) with
//! r ≥ ‖DRD‖₂. The λmin of the two float matrices B = A_c − rΔ is estimated by nalgebra and
//! proven by the interval Cholesky factorisation of B − sI.

use nalgebra::{DMatrix, SymmetricEigen};

use super::cholesky::proves_lambda_min_above;
use super::directed::{exact, inv_sqrt_up, mul_up, sub_down, sum_up};
use super::nonneg_norm::spectral_norm_upper;
use super::SymmetricIntervalMatrix;
use crate::expr::Interval;

/// Candidates s tried per route before it gives up (−∞): the last is 4¹⁵ ≈ 1e9 first margins,
/// about 5e-6·‖B‖_F for n = 20, below nalgebra's estimate.
const VERIFY_TRIES: usize = 16;

/// Factor by which the distance of the candidate s below nalgebra's estimate grows after a
/// failed proof. The interval Cholesky overestimates its pivots on nearly singular, well
/// scaled matrices: over 3000 random matrices of n ≤ 20 (Gram matrices, shifted to be
/// indefinite or singular, diagonally scaled over up to eight decades) the proof needed at
/// most 4⁴ first margins, most often one. A factor of 4 keeps the bound within 4× of the
/// smallest margin that works.
const MARGIN_GROWTH: f64 = 4.0;

/// QR sweeps allowed per dimension in nalgebra's symmetric eigensolver (LAPACK allows 30).
/// nalgebra's own `symmetric_eigenvalues` has no limit and can loop forever on matrices with
/// zero diagonal entries; with a limit it fails instead, and the route gives −∞.
const SWEEPS_PER_DIMENSION: usize = 30;

/// A lower bound of λmin(A) for every symmetric member A of `a`: for every x,
/// xᵀAx ≥ bound·‖x‖². −∞ when nothing can be proven (e.g. a whole-line entry), +∞ for the
/// empty matrix (the minimum over no eigenvalues).
pub fn lambda_min_lower(a: &SymmetricIntervalMatrix) -> f64 {
    let gershgorin = gershgorin_lower(a);
    if a.dim() == 0 {
        return gershgorin;
    }
    let centre = a.midpoint();
    let radius = a.radius();
    let weyl = weyl_lower(&centre, &radius, f64::NEG_INFINITY);
    if a.is_point() {
        // R = 0: the scaled route is the same matrix B = A_c.
        return gershgorin.max(weyl);
    }
    gershgorin
        .max(weyl)
        .max(scaled_weyl_lower(&centre, &radius, f64::NEG_INFINITY))
}

/// Whether [`lambda_min_lower`] of `a` exceeds `s`, the same answer at a fraction of the
/// cost: the routes are tried in the same order and the first that proves a bound above `s`
/// decides, and within a route no candidate at or below `s` is tried (the candidates only
/// decrease, so none of them could decide).
fn lambda_min_exceeds(a: &SymmetricIntervalMatrix, s: f64) -> bool {
    if gershgorin_lower(a) > s {
        return true;
    }
    if a.dim() == 0 {
        return false;
    }
    let centre = a.midpoint();
    let radius = a.radius();
    weyl_lower(&centre, &radius, s) > s
        || (!a.is_point() && scaled_weyl_lower(&centre, &radius, s) > s)
}

/// An upper bound of λmax(A) for every symmetric member A of `a`: λmax(𝐀) = −λmin(−𝐀), with
/// the exact interval negation. +∞ when nothing can be proven, −∞ for the empty matrix.
pub fn lambda_max_upper(a: &SymmetricIntervalMatrix) -> f64 {
    -lambda_min_lower(&-a)
}

/// Whether every symmetric member of `a` is proven positive definite: by the interval
/// Cholesky factorisation of 𝐀 itself (cheap, and tight for narrow or diagonally dominant
/// boxes), or else by [`lambda_min_lower`] > 0. `false` means "not proven", e.g. because a
/// member is singular or indefinite.
pub fn is_positive_definite(a: &SymmetricIntervalMatrix) -> bool {
    proves_lambda_min_above(a, 0.0) || lambda_min_exceeds(a, 0.0)
}

/// Gershgorin on the interval matrix: min_i (lo 𝐀_ii − Σ_{j≠i} mag 𝐀_ij), rounded down.
fn gershgorin_lower(a: &SymmetricIntervalMatrix) -> f64 {
    let n = a.dim();
    (0..n)
        .map(|i| {
            let off_diagonal = sum_up((0..n).filter(|&j| j != i).map(|j| magnitude(a.get(i, j))));
            sub_down(a.get(i, i).lo, off_diagonal)
        })
        .fold(f64::INFINITY, f64::min)
}

/// max |t| over t in the interval.
fn magnitude(x: Interval) -> f64 {
    x.lo.abs().max(x.hi.abs())
}

/// Weyl: λmin(A) ≥ λmin(A_c − ‖R‖₂ I), with candidates above `floor` only
/// ([`verified_lower`]).
fn weyl_lower(centre: &DMatrix<f64>, radius: &DMatrix<f64>, floor: f64) -> f64 {
    verified_lower(centre, spectral_norm_upper(radius), |_| 1.0, floor)
}

/// Scaled Weyl with Δ = diag|A_c,ii|, D = Δ^{-1/2}: λmin(A) ≥ λmin(A_c − rΔ) for
/// r ≥ ‖DRD‖₂. The entries of D are rounded up, so the computed DRD is entrywise at least the
/// exact one and its norm bound is a valid r. −∞ if a diagonal entry of A_c is 0. Candidates
/// above `floor` only ([`verified_lower`]).
fn scaled_weyl_lower(centre: &DMatrix<f64>, radius: &DMatrix<f64>, floor: f64) -> f64 {
    let n = centre.nrows();
    let weight: Vec<f64> = (0..n).map(|i| centre[(i, i)].abs()).collect();
    if weight.contains(&0.0) {
        return f64::NEG_INFINITY;
    }
    let d: Vec<f64> = weight.iter().map(|&w| inv_sqrt_up(w)).collect();
    let scaled = DMatrix::from_fn(n, n, |i, j| mul_up(mul_up(d[i], radius[(i, j)]), d[j]));
    verified_lower(centre, spectral_norm_upper(&scaled), |i| weight[i], floor)
}

/// A proven lower bound of λmin(A_c − r·diag(w)), w = `weight(i)` > 0: the largest candidate
/// s = λ̂ − margin, λ̂ nalgebra's estimate, whose interval Cholesky test passes. The first
/// margin, (n + 1)·ε·max(‖B‖_F, |λ̂|), is of the order of the backward error of the
/// eigensolver and of a floating-point Cholesky factorisation; it grows by [`MARGIN_GROWTH`]
/// per failure. −∞ if r is infinite or no candidate passes. The candidates decrease, so the
/// search stops at the first at or below `floor` (−∞ for the best bound there is).
fn verified_lower(centre: &DMatrix<f64>, r: f64, weight: impl Fn(usize) -> f64, floor: f64) -> f64 {
    if !r.is_finite() {
        return f64::NEG_INFINITY;
    }
    let n = centre.nrows();
    let shifted = SymmetricIntervalMatrix::from_lower_fn(n, |i, j| {
        let c = exact(centre[(i, j)]);
        if i == j {
            c - exact(r) * exact(weight(i))
        } else {
            c
        }
    });
    let estimate_of = shifted.midpoint();
    let frobenius = estimate_of.norm();
    let Some(estimate) = smallest_eigenvalue(estimate_of) else {
        return f64::NEG_INFINITY;
    };
    let scale = frobenius.max(estimate.abs());
    let mut margin = ((n + 1) as f64 * f64::EPSILON * scale).max(f64::MIN_POSITIVE);
    for _ in 0..VERIFY_TRIES {
        let s = estimate - margin;
        if s <= floor {
            break;
        }
        if proves_lambda_min_above(&shifted, s) {
            return s;
        }
        margin *= MARGIN_GROWTH;
    }
    f64::NEG_INFINITY
}

/// nalgebra's estimate of the smallest eigenvalue of a symmetric float matrix; `None` for
/// non-finite entries or if the eigensolver does not converge.
fn smallest_eigenvalue(m: DMatrix<f64>) -> Option<f64> {
    if !m.iter().all(|v| v.is_finite()) {
        return None;
    }
    let sweeps = SWEEPS_PER_DIMENSION * m.nrows();
    SymmetricEigen::try_new(m, f64::EPSILON, sweeps)
        .map(|e| e.eigenvalues.min())
        .filter(|v| v.is_finite())
}

/// Rigorous bounds of the extreme eigenvalues of a point symmetric matrix.
pub fn eigen_range(m: &DMatrix<f64>) -> (f64, f64) {
    let s = SymmetricIntervalMatrix::from_lower_fn(m.nrows(), |i, j| {
        let (a, b) = (m[(i, j)], m[(j, i)]);
        Interval::new(a.min(b), a.max(b))
    });
    (lambda_min_lower(&s), lambda_max_upper(&s))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Symmetric interval matrices of order 1–6: entries in ±2 on a diagonal shifted by −3…6,
    /// so that definite, indefinite and nearly singular members all occur, each entry point
    /// or of a radius up to 0.3.
    fn interval_matrix() -> impl Strategy<Value = SymmetricIntervalMatrix> {
        (1usize..7).prop_flat_map(|n| {
            (
                proptest::collection::vec(
                    (-2.0..2.0f64, prop_oneof![Just(0.0), 0.0..0.3f64]),
                    n * n,
                ),
                -3.0..6.0f64,
            )
                .prop_map(move |(entries, shift)| {
                    SymmetricIntervalMatrix::from_lower_fn(n, |i, j| {
                        let (c, r) = entries[i * n + j];
                        let c = if i == j { c + shift } else { c };
                        Interval::new(c - r, c + r)
                    })
                })
        })
    }

    proptest! {
        #![proptest_config(crate::proptest_config())]

        /// The short-circuit test answers exactly whether the best bound exceeds s: at the
        /// bound itself, on either side of it, and at 0.
        #[test]
        fn exceeding_agrees_with_the_best_bound(a in interval_matrix()) {
            let best = lambda_min_lower(&a);
            let near = if best.is_finite() { best.abs() * 1e-9 + 1e-12 } else { 1.0 };
            for s in [best, best - near, best + near, 0.0, -1.0] {
                prop_assert_eq!(lambda_min_exceeds(&a, s), best > s, "s = {}, bound {}", s, best);
            }
        }
    }

    /// λmin of the symmetric 2×2 [[a, b], [b, c]] in closed form.
    fn lambda_min_2x2(a: f64, b: f64, c: f64) -> f64 {
        (a + c) / 2.0 - ((a - c) * (a - c) / 4.0 + b * b).sqrt()
    }

    /// The badly scaled mass matrix M = [[3, 0.1], [0.1, 0.01]] with every entry known to a
    /// relative `rho`, and the smallest λmin over its eight vertices. λmin is concave in A, so
    /// over the box it is attained at a vertex: the sampled value is the true minimum (up to
    /// the rounding of the closed form, ~1e-16 relative).
    fn badly_scaled(rho: f64) -> (SymmetricIntervalMatrix, f64) {
        let m = [[3.0, 0.1], [0.1, 0.01]];
        let box_of = |x: f64| Interval::new(x - rho * x.abs(), x + rho * x.abs());
        let a = SymmetricIntervalMatrix::from_lower_fn(2, |i, j| box_of(m[i][j]));
        let ends = |x: Interval| [x.lo, x.hi];
        let mut smallest = f64::INFINITY;
        for p in ends(a.get(0, 0)) {
            for q in ends(a.get(1, 0)) {
                for r in ends(a.get(1, 1)) {
                    smallest = smallest.min(lambda_min_2x2(p, q, r));
                }
            }
        }
        (a, smallest)
    }

    /// Why the scaled route exists. λmin(M) ≈ 0.00665 is carried by the light joint, while
    /// ‖R‖₂ ≈ ρ·‖|M|‖₂ ≈ 3.0ρ comes from the heavy one.
    /// * ρ = 1e-2: Weyl subtracts 0.030 and is negative. Scaled Weyl has
    ///   ‖DRD‖₂ = ρ(1 + b/√(ac)) ≈ 1.58ρ and shrinks only the diagonal. To first order in ρ
    ///   its determinant drops by 4.73ρ·det and its λmax by 1.58ρ·λmax, against 4ρ·det and
    ///   ρ·λmax at the worst vertex, so λmin ≈ det/λmax is ≈ 0.15ρ = 0.15% below the true
    ///   minimum. Asserted at 1%, room for the ρ² terms.
    /// * ρ = 1e-4 (a tighter box): Weyl is still 4.5% low (3.0e-4 out of 0.00665), scaled
    ///   Weyl ≈ 0.15ρ = 1.5e-5 low; asserted at 1e-4 and 4%.
    #[test]
    fn scaling_rescues_the_light_joint() {
        for (rho, scaled_within, weyl_below) in [(1e-2, 1e-2, None), (1e-4, 1e-4, Some(0.04))] {
            let (a, truth) = badly_scaled(rho);
            let (centre, radius) = (a.midpoint(), a.radius());
            let scaled = scaled_weyl_lower(&centre, &radius, f64::NEG_INFINITY);
            let weyl = weyl_lower(&centre, &radius, f64::NEG_INFINITY);
            assert!(
                scaled <= truth && scaled >= truth * (1.0 - scaled_within),
                "ρ = {rho}: scaled {scaled} vs true {truth}"
            );
            match weyl_below {
                None => assert!(weyl < 0.0, "ρ = {rho}: Weyl {weyl}"),
                Some(fraction) => assert!(
                    weyl < truth * (1.0 - fraction),
                    "ρ = {rho}: Weyl {weyl} vs true {truth}"
                ),
            }
            assert!(is_positive_definite(&a));
        }
    }
}

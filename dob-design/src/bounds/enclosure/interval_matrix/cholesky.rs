//! The interval Cholesky test of positive definiteness (Alefeld & Mayer, "The Cholesky method
//! for interval data", Linear Algebra Appl. 194, 1993).
//!
//! The Cholesky–Banachiewicz recursion for B = 𝐀 − sI, column by column,
//!
//! ```text
//! d_j  = b_jj − Σ_{k<j} l_jk²            (the pivot; must be > 0)
//! l_jj = √d_j
//! l_ij = (b_ij − Σ_{k<j} l_ik l_jk) / l_jj     for i > j,
//! ```
//!
//! is run in outward-rounded interval arithmetic. Claim: if every pivot interval lies in
//! (0, ∞), every symmetric member A of 𝐀 has λmin(A) > s. Proof: run the same recursion in
//! exact real arithmetic on A − sI. Each interval operation encloses the real operation on any
//! points of its operands, so by induction over the recursion every real intermediate lies in
//! its interval; in particular each real pivot is in its pivot interval, hence positive, and
//! the real recursion runs to the end with A − sI = LLᵀ, L lower triangular with a positive
//! diagonal, i.e. nonsingular. So A − sI ≻ 0. Conversely a member with λmin ≤ s gives a real
//! pivot ≤ 0 (or the recursion breaks earlier), which lies in its pivot interval: such a
//! matrix is never accepted.
//!
//! Cost: ≈ n³/6 interval multiply-adds and one n×n buffer.

use super::directed::exact;
use super::SymmetricIntervalMatrix;
use crate::expr::Interval;

/// Whether the interval Cholesky factorisation of 𝐀 − sI runs to the end with every pivot
/// interval strictly positive, which proves λmin(A) > s for every symmetric member A.
/// `false` proves nothing.
pub(super) fn proves_lambda_min_above(a: &SymmetricIntervalMatrix, s: f64) -> bool {
    let n = a.dim();
    let s = exact(s);
    let mut l = vec![Interval::point(0.0); n * n];
    for j in 0..n {
        let pivot = (0..j).fold(a.get(j, j) - s, |d, k| d - square(l[j * n + k]));
        if pivot.lo <= 0.0 {
            return false;
        }
        let l_jj = pivot.sqrt();
        l[j * n + j] = l_jj;
        for i in j + 1..n {
            let dot = (0..j).fold(a.get(i, j), |x, k| x - l[i * n + k] * l[j * n + k]);
            l[i * n + j] = dot / l_jj;
        }
    }
    true
}

/// {t² : t ∈ x}: tighter than x·x, which for an x containing 0 has a negative lower end.
fn square(x: Interval) -> Interval {
    let mag = x.lo.abs().max(x.hi.abs());
    let mig = if x.contains(0.0) {
        0.0
    } else {
        x.lo.abs().min(x.hi.abs())
    };
    Interval {
        lo: (exact(mig) * exact(mig)).lo.max(0.0),
        hi: (exact(mag) * exact(mag)).hi,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bounds::enclosure::interval_matrix::IntervalMatrix;
    use nalgebra::DMatrix;

    fn point(rows: &[&[f64]]) -> SymmetricIntervalMatrix {
        let m = DMatrix::from_fn(rows.len(), rows.len(), |i, j| rows[i][j]);
        SymmetricIntervalMatrix::try_from(IntervalMatrix::from_point(&m)).unwrap()
    }

    /// [[9, 4], [4, 3]] has the eigenvalues 6 ± 5 = 11 and 1 (half trace 6, half difference 3,
    /// off-diagonal 4: √(3² + 4²) = 5). The test must accept every s below 1 by a relative
    /// 1e-12 (far above the few-ulp widths of the intervals) and reject s = 1, where
    /// A − sI = [[8, 4], [4, 2]] is singular, and any s above.
    #[test]
    fn decides_the_smallest_eigenvalue_of_a_closed_form() {
        let a = point(&[&[9.0, 4.0], &[4.0, 3.0]]);
        assert!(proves_lambda_min_above(&a, 1.0 - 1e-12));
        assert!(proves_lambda_min_above(&a, -100.0));
        assert!(!proves_lambda_min_above(&a, 1.0));
        assert!(!proves_lambda_min_above(&a, 1.0 + 1e-12));
        assert!(!proves_lambda_min_above(&a, 11.0));
    }

    /// An interval matrix around [[8, 4], [4, 2]] (singular) is rejected however small the
    /// radius; a wide box of diagonally dominant matrices is accepted: by Gershgorin all its
    /// members have λmin ≥ 4 − 1.5 = 2.5, and the interval pivots are [4, 5] and
    /// [4, 5] − [0, 0.75²] ⊂ (3.4, 5].
    #[test]
    fn rejects_a_singular_member_and_accepts_a_wide_definite_box() {
        for radius in [0.0, 1e-12, 0.1] {
            let a = SymmetricIntervalMatrix::from_lower_fn(2, |i, j| {
                let c = [[8.0, 4.0], [4.0, 2.0]][i][j];
                Interval::new(c - radius, c + radius)
            });
            assert!(!proves_lambda_min_above(&a, 0.0), "radius {radius}");
        }
        let wide = SymmetricIntervalMatrix::from_lower_fn(2, |i, j| {
            if i == j {
                Interval::new(4.0, 5.0)
            } else {
                Interval::new(-1.5, 1.5)
            }
        });
        assert!(proves_lambda_min_above(&wide, 0.0));
    }

    /// Squares of intervals on each side of 0 and across it, against the corner squares.
    #[test]
    fn square_is_the_range_of_t_squared() {
        for (x, lo, hi) in [
            (Interval::new(2.0, 3.0), 4.0, 9.0),
            (Interval::new(-3.0, -2.0), 4.0, 9.0),
            (Interval::new(-1.0, 3.0), 0.0, 9.0),
            (Interval::new(f64::NEG_INFINITY, 1.0), 0.0, f64::INFINITY),
        ] {
            let s = square(x);
            assert!(s.lo <= lo && s.hi >= hi, "{x:?}² = {s:?}");
            assert!(s.lo >= 0.0 && s.lo >= lo - 1e-15 && s.hi <= hi * (1.0 + 1e-15));
        }
    }
}

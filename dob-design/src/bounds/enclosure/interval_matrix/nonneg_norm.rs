//! Upper bounds of the spectral norm ‖R‖₂ of a non-negative n×m matrix R (a radius matrix).
//!
//! Three bounds, the smallest kept:
//! * Frobenius: ‖R‖₂ ≤ ‖R‖_F = √(Σ r_ij²).
//! * Hölder: ‖R‖₂² ≤ ‖R‖₁‖R‖∞ (largest column sum times largest row sum).
//! * Collatz–Wielandt: for a non-negative square G and any x > 0, ρ(G) ≤ max_i (Gx)_i / x_i.
//!   With G = RᵀR, ρ(G) = ‖R‖₂², so ‖R‖₂ ≤ √(max_i (Rᵀ(Rx))_i / x_i). The bound is exact when
//!   x is a Perron vector of G; x comes from [`POWER_STEPS`] steps of the power iteration on
//!   G + μI (μ a tiny multiple of the current growth), which has the same eigenvectors and
//!   keeps every component of x positive even when R has zero rows or decouples into blocks.
//!
//! Rounding: the power iteration is plain floating point (any x > 0 gives a valid bound);
//! the sums, products, quotients and square roots of the bounds themselves are rounded up.
//! Every term is non-negative, so rounding each operation up bounds every sum from above.
//! Squares of entries beyond about 1e±150 overflow or underflow: the bound then stays correct
//! (+∞, or a tiny subnormal excess) but not tight.

use nalgebra::{DMatrix, DVector};

use super::directed::{div_up, mul_up, sqrt_up, sum_up};

/// Power-iteration steps before the Collatz bound. The error of the bound shrinks like
/// (σ₂/σ₁)^(2k) after k steps; for the dense radius matrices of dob (entries of one sign
/// pattern, σ₂/σ₁ ≲ 0.5) eight steps leave it below 1e-4 of ‖R‖₂.
const POWER_STEPS: usize = 8;

/// μ relative to the growth of the iterate: 2⁻²⁰ moves the eigenvalues of G by a negligible
/// 1e-6·ρ(G) and, over [`POWER_STEPS`] steps, keeps every component of x above 2⁻¹⁶⁰ of
/// the largest (no underflow).
const SHIFT: f64 = 1.0 / 1_048_576.0;

/// An upper bound of ‖R‖₂ for an entrywise non-negative R (+∞ if an entry is +∞, 0 for the
/// zero matrix).
pub(super) fn spectral_norm_upper(r: &DMatrix<f64>) -> f64 {
    if r.iter().all(|&v| v == 0.0) {
        return 0.0;
    }
    let frobenius = sqrt_up(sum_up(r.iter().map(|&v| mul_up(v, v))));
    let max_column = (0..r.ncols())
        .map(|j| sum_up(r.column(j).iter().copied()))
        .fold(0.0, f64::max);
    let max_row = (0..r.nrows())
        .map(|i| sum_up(r.row(i).iter().copied()))
        .fold(0.0, f64::max);
    let hoelder = mul_up(sqrt_up(max_column), sqrt_up(max_row));
    frobenius.min(hoelder).min(collatz_upper(r))
}

/// √(max_i (Rᵀ(Rx))_i / x_i), rounded up, with x > 0 from the shifted power iteration; +∞
/// for non-finite entries.
fn collatz_upper(r: &DMatrix<f64>) -> f64 {
    if !r.iter().all(|v| v.is_finite()) {
        return f64::INFINITY;
    }
    let mut x = DVector::from_element(r.ncols(), 1.0);
    let mut rx = DVector::zeros(r.nrows());
    let mut gx = DVector::zeros(r.ncols());
    for _ in 0..POWER_STEPS {
        rx.gemv(1.0, r, &x, 0.0);
        gx.gemv_tr(1.0, r, &rx, 0.0);
        let growth = gx.max();
        if !(growth > 0.0 && growth.is_finite()) {
            break;
        }
        x.axpy(1.0 / growth, &gx, SHIFT);
        let top = x.max();
        x /= top;
    }
    let rx_up: Vec<f64> = (0..r.nrows())
        .map(|i| sum_up((0..r.ncols()).map(|j| mul_up(r[(i, j)], x[j]))))
        .collect();
    let ratio = (0..r.ncols())
        .map(|j| {
            let gx_up = sum_up((0..r.nrows()).map(|i| mul_up(r[(i, j)], rx_up[i])));
            div_up(gx_up, x[j])
        })
        .fold(0.0, f64::max);
    sqrt_up(ratio)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use proptest::test_runner::{Config, RngSeed};

    /// Up to a dozen one-ulp widenings of the rounded-up operations on numbers of order 1.
    const ROUNDING: f64 = 1e-14;

    fn matrix(rows: &[&[f64]]) -> DMatrix<f64> {
        DMatrix::from_fn(rows.len(), rows[0].len(), |i, j| rows[i][j])
    }

    /// ‖[[2, 1], [1, 2]]‖₂ = 3 (eigenvalues 3 and 1). All operations are exact on these
    /// integers, so only the upward widening separates the bound from 3.
    #[test]
    fn exact_on_an_integer_example() {
        let b = spectral_norm_upper(&matrix(&[&[2.0, 1.0], &[1.0, 2.0]]));
        assert!((3.0..=3.0 * (1.0 + ROUNDING)).contains(&b), "{b}");
    }

    /// ‖[[4, 1], [1, 1]]‖₂ = (5 + √13)/2 ≈ 4.3028, while ‖·‖_F = √19 is 1.3% above and
    /// √(‖·‖₁‖·‖∞) = 5 is 16% above: only the Collatz bound meets 1e-9. Its error shrinks by
    /// (λ₂/λ₁)² ≈ 0.026 per power step, about 2e-13 after eight.
    #[test]
    fn collatz_beats_frobenius_and_hoelder() {
        let b = spectral_norm_upper(&matrix(&[&[4.0, 1.0], &[1.0, 1.0]]));
        let exact = (5.0 + 13f64.sqrt()) / 2.0;
        assert!(
            b >= exact * (1.0 - 1e-15) && b <= exact * (1.0 + 1e-9),
            "{b} vs {exact}"
        );
    }

    /// A reducible R: the scalar block [3] beside a star (a centre joined to four leaves,
    /// ‖star‖₂ = 2), plus a zero row and column. ‖R‖₂ = 3, while ‖R‖_F = √17 and Hölder gives
    /// 4. The iterate must stay positive on the zero column and the weaker block.
    #[test]
    fn reducible_matrix_with_a_zero_row() {
        let mut r = DMatrix::zeros(7, 7);
        r[(0, 0)] = 3.0;
        for leaf in 2..6 {
            r[(1, leaf)] = 1.0;
            r[(leaf, 1)] = 1.0;
        }
        let b = spectral_norm_upper(&r);
        assert!((3.0..=3.0 * (1.0 + ROUNDING)).contains(&b), "{b}");
    }

    #[test]
    fn degenerate_matrices() {
        assert_eq!(spectral_norm_upper(&DMatrix::zeros(3, 2)), 0.0);
        assert_eq!(spectral_norm_upper(&DMatrix::zeros(0, 0)), 0.0);
        let mut r = DMatrix::from_element(2, 2, 1.0);
        r[(1, 0)] = f64::INFINITY;
        assert_eq!(spectral_norm_upper(&r), f64::INFINITY);
        // A single entry: the norm is the entry, rectangular shape or not.
        let mut single = DMatrix::zeros(2, 3);
        single[(1, 2)] = 0.25;
        let b = spectral_norm_upper(&single);
        assert!((0.25..=0.25 * (1.0 + ROUNDING)).contains(&b), "{b}");
    }

    /// Non-negative matrices of any shape, with random zeros and magnitudes spread over four
    /// decades, in a fixed seed.
    fn nonneg_matrix() -> impl Strategy<Value = DMatrix<f64>> {
        (1usize..7, 1usize..7).prop_flat_map(|(n, m)| {
            proptest::collection::vec(prop_oneof![Just(0.0), -2.0..2.0f64], n * m).prop_map(
                move |e| {
                    DMatrix::from_iterator(
                        n,
                        m,
                        e.into_iter()
                            .map(|x| if x == 0.0 { 0.0 } else { 10f64.powf(x) }),
                    )
                },
            )
        })
    }

    proptest! {
        #![proptest_config(Config {
            cases: 512,
            rng_seed: RngSeed::Fixed(0x0D0B_2026),
            failure_persistence: None,
            ..Config::default()
        })]

        /// The bound is at least nalgebra's σmax, whose own error is a few ulps of ‖R‖₂
        /// (backward-stable SVD; 8·max(n, m)·ε is a generous allowance), and at most
        /// ‖R‖_F ≤ √rank·‖R‖₂ ≤ √min(n, m)·‖R‖₂.
        #[test]
        fn contains_the_spectral_norm(r in nonneg_matrix()) {
            let svd = nalgebra::SVD::try_new(r.clone(), false, false, f64::EPSILON, 1000);
            let sigma = svd.map(|s| s.singular_values.max()).expect("SVD converges");
            let b = spectral_norm_upper(&r);
            let allowance = 8.0 * r.nrows().max(r.ncols()) as f64 * f64::EPSILON;
            let rank_bound = (r.nrows().min(r.ncols()) as f64).sqrt();
            prop_assert!(b >= sigma * (1.0 - allowance), "{b} < σmax {sigma}");
            prop_assert!(b <= rank_bound * sigma * (1.0 + allowance), "{b} ≫ σmax {sigma}");
        }
    }
}

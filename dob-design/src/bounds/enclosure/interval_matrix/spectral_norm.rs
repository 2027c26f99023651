//! A rigorous upper bound of the spectral norm of a general interval matrix: ‖C(q, q̇)‖₂ ≤ CM
//! and ‖M⁻¹ṀM⁻¹‖₂ ≤ δ of controller.md §5.
//!
//! Every member is A = A_c + E with |E| ≤ R, so ‖A‖₂ ≤ ‖A_c‖₂ + ‖R‖₂. The first term is
//! √λmax(A_cᵀA_c): the Gram matrix is enclosed in interval arithmetic and its λmax bounded by
//! [`lambda_max_upper`]; the second is the non-negative-matrix bound of `nonneg_norm`.

use super::directed::{add_up, sqrt_up};
use super::nonneg_norm;
use super::{lambda_max_upper, IntervalMatrix, SymmetricIntervalMatrix};

/// An upper bound of ‖A‖₂ for every member A of `a` (+∞ when an entry is unbounded, 0 for an
/// empty matrix).
pub fn spectral_norm_upper(a: &IntervalMatrix) -> f64 {
    if a.nrows() == 0 || a.ncols() == 0 {
        return 0.0;
    }
    let gram = SymmetricIntervalMatrix::gram(&a.midpoint());
    let centre_norm = sqrt_up(lambda_max_upper(&gram).max(0.0));
    add_up(centre_norm, nonneg_norm::spectral_norm_upper(&a.radius()))
}

//! Directed rounding of f64 operations, through the outward-rounded [`Interval`] operations.
//!
//! For f64 operands a, b the interval [a, a] ∘ [b, b] contains the exact real a ∘ b, so its
//! upper endpoint is an upper bound of the exact result and its lower endpoint a lower bound.
//! Every bound of the enclosing module that must hold for exact real numbers is computed by
//! these functions or by interval operations directly, never in plain round-to-nearest.
//!
//! A NaN operand is read as the whole line, so it gives +∞ as an upper bound and −∞ as a lower
//! bound: an uninformative result, never a wrong finite one.

use crate::expr::Interval;

/// The whole real line.
pub(super) const WHOLE_LINE: Interval = Interval {
    lo: f64::NEG_INFINITY,
    hi: f64::INFINITY,
};

/// `[x, x]`, or the whole line for NaN (which [`Interval::point`] rejects).
pub(super) fn exact(x: f64) -> Interval {
    if x.is_nan() {
        WHOLE_LINE
    } else {
        Interval::point(x)
    }
}

/// An upper bound of a + b.
pub(super) fn add_up(a: f64, b: f64) -> f64 {
    (exact(a) + exact(b)).hi
}

/// An upper bound of a − b.
pub(super) fn sub_up(a: f64, b: f64) -> f64 {
    (exact(a) - exact(b)).hi
}

/// A lower bound of a − b.
pub(super) fn sub_down(a: f64, b: f64) -> f64 {
    (exact(a) - exact(b)).lo
}

/// An upper bound of a·b.
pub(super) fn mul_up(a: f64, b: f64) -> f64 {
    (exact(a) * exact(b)).hi
}

/// An upper bound of a / b (+∞ when b is 0).
pub(super) fn div_up(a: f64, b: f64) -> f64 {
    (exact(a) / exact(b)).hi
}

/// An upper bound of √a (+∞ for a < 0, which has no real root).
pub(super) fn sqrt_up(a: f64) -> f64 {
    exact(a).sqrt().hi
}

/// An upper bound of 1/√a for a > 0 (+∞ otherwise).
pub(super) fn inv_sqrt_up(a: f64) -> f64 {
    (exact(1.0) / exact(a).sqrt()).hi
}

/// An upper bound of a sum of terms (0 for none).
pub(super) fn sum_up(terms: impl Iterator<Item = f64>) -> f64 {
    terms.fold(0.0, add_up)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 1 ± 2⁻⁶⁰ are not floats and round to 1: the upward bounds must exceed 1 and the downward
    /// one stay below it. The inexact 1/3, √2 and 1/√2 must be bounded above their nearest
    /// floats (an upward bound is never the round-to-nearest result itself: the interval
    /// operations widen by at least one ulp).
    #[test]
    fn rounding_goes_the_stated_way() {
        let tiny = 2f64.powi(-60);
        assert!(add_up(1.0, tiny) > 1.0);
        assert!(sub_up(1.0, -tiny) > 1.0);
        assert!(sub_down(1.0, tiny) < 1.0);
        assert!(div_up(1.0, 3.0) > 1.0 / 3.0);
        assert!(sqrt_up(2.0) > 2f64.sqrt());
        assert!(inv_sqrt_up(2.0) > 1.0 / 2f64.sqrt());
    }

    #[test]
    fn nan_and_impossible_operands_give_uninformative_bounds() {
        assert_eq!(add_up(f64::NAN, 1.0), f64::INFINITY);
        assert_eq!(sub_down(f64::NAN, 1.0), f64::NEG_INFINITY);
        assert_eq!(div_up(1.0, 0.0), f64::INFINITY);
        assert_eq!(sqrt_up(-1.0), f64::INFINITY);
        assert_eq!(inv_sqrt_up(0.0), f64::INFINITY);
        assert_eq!(sum_up(std::iter::empty()), 0.0);
    }
}

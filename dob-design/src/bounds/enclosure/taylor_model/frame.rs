//! The box a family of Taylor models lives on: its centre c, half-widths r, the magnitude of
//! every monomial over it, and the floating-point error bounds every operation adds to its
//! remainder.
//!
//! With Δ = x − c and |Δ_l| ≤ r_l on the box, Δ^α ranges over [−m_α, m_α] when some exponent
//! is odd and over [0, m_α] when all are even, with m_α = Π_l r_l^{α_l} (rounded up).
//!
//! *Rounding.* Coefficients are f64; each operation bounds its rounding errors and adds them
//! to the remainder, as intervals of the value over the box: an error e_α in the coefficient
//! of Δ^α changes the value by at most |e_α|·m_α. With u = 2⁻⁵³ the unit roundoff and η = 2⁻¹⁰⁷⁴
//! the smallest subnormal, a sum of two coefficients errs by at most u times the exact
//! result, a product by u times it plus η/2 (gradual underflow), and an inner product of P
//! terms by γ_P = Pu/(1 − Pu) times the sum of the absolute products plus Pη/2 (Higham,
//! *Accuracy and Stability of Numerical Algorithms*, ch. 2–3). The weights W = Σ_α |c_α|·m_α
//! these bounds multiply are themselves computed in f64 and inflated: each product |c_α|·m_α
//! is rounded by a factor within 1 ± u (plus η/2), and a floating-point sum of N non-negative
//! terms is within a factor 1 ± γ_(N−1) of the exact one, so the exact weight is at most the
//! computed one plus Nη, times 1 + 2(N + 1)u (for Nu ≤ ¼).
//!
//! *No subnormal arithmetic.* These bounds run for every operation on every model, so they
//! are kept off subnormal numbers, on which each x86 operation takes a microcode assist of
//! about a hundred cycles: the allowance Nη is replaced by the normal `UNDERFLOW` ≥ Nη, the
//! bounds are rounded up one-sidedly ([`Interval::up`]) instead of as intervals (whose lower
//! end, next below a bound as small as `UNDERFLOW`, is subnormal), and a product with a
//! weight that small is bounded by the weight itself, and a degree part without non-zero
//! coefficients is exactly zero (`model.rs`). What that buys is measured in
//! `dob-design/benches/README.md`.

use super::monomials::Monomials;
use crate::bounds::enclosure::forms::QBox;
use crate::expr::Interval;

/// The unit roundoff of f64, 2⁻⁵³.
pub(super) const UNIT_ROUNDOFF: f64 = f64::EPSILON / 2.0;

/// The underflow allowance: 2⁻¹⁰²² (the smallest normal f64) = 2⁵²·η with η = 2⁻¹⁰⁷⁴ the
/// smallest subnormal, so it covers Nη, and N·η/2, for every count N ≤ 2⁵² (module
/// documentation).
pub(super) const UNDERFLOW: f64 = f64::MIN_POSITIVE;

/// Weights below this are not multiplied by a rounding factor (≤ 1) but taken whole, so that
/// the product cannot underflow.
const SMALL_WEIGHT: f64 = 1e-270;

/// An upper bound of the real Σ_k t_k from `sum`, the f64 sum of `n` non-negative f64
/// products t_k (module documentation, for n ≤ 2⁵¹); +∞ when `sum` is not finite.
pub(super) fn inflate(sum: f64, n: usize) -> f64 {
    if !sum.is_finite() {
        return f64::INFINITY;
    }
    // 2(n + 1)u is exact: an integer below 2⁵³ times a power of two.
    let slack = Interval::up(1.0 + 2.0 * (n as f64 + 1.0) * UNIT_ROUNDOFF);
    Interval::up(Interval::up(sum + UNDERFLOW) * slack)
}

/// γ_p = pu/(1 − pu), rounded up.
pub(super) fn gamma(p: usize) -> f64 {
    let pu = Interval::point(p as f64 * UNIT_ROUNDOFF);
    (pu / (Interval::point(1.0) - pu)).hi
}

/// [−e, e] with e ≥ `factor`·`weight` + `tiny`, for 0 ≤ `factor` ≤ 1 and non-negative
/// `weight` and `tiny`: the rounding errors of one operation.
pub(super) fn rounding(factor: f64, weight: f64, tiny: f64) -> Interval {
    debug_assert!((0.0..=1.0).contains(&factor), "rounding factor {factor}");
    if !weight.is_finite() {
        return Interval::ENTIRE;
    }
    let scaled = if weight < SMALL_WEIGHT {
        weight
    } else {
        Interval::up(factor * weight)
    };
    let e = Interval::up(scaled + tiny);
    Interval { lo: -e, hi: e }
}

/// A box with its monomial magnitudes (module documentation).
#[derive(Clone, Debug)]
pub struct ModelBox<'m> {
    monomials: &'m Monomials,
    centre: Vec<f64>,
    radius: Vec<f64>,
    magnitude: Vec<f64>,
    tiny: f64,
}

impl<'m> ModelBox<'m> {
    /// The box `b` in the basis `monomials`: centre [`QBox::centre`] and half-widths rounded
    /// up so that [lo_l, hi_l] ⊂ [c_l − r_l, c_l + r_l].
    ///
    /// # Panics
    /// If `b` and the basis have different dimensions (a bug of the caller).
    pub fn new(monomials: &'m Monomials, b: &QBox) -> ModelBox<'m> {
        assert_eq!(
            b.dims(),
            monomials.dims(),
            "box and basis dimensions differ"
        );
        let centre = b.centre();
        let radius: Vec<f64> = (0..b.dims())
            .map(|l| {
                let offset = b.side(l) - Interval::point(centre[l]);
                offset.lo.abs().max(offset.hi.abs())
            })
            .collect();
        let magnitude = (0..monomials.count())
            .map(|k| {
                monomials
                    .exponent(k)
                    .iter()
                    .zip(&radius)
                    .fold(Interval::point(1.0), |acc, (&e, &r)| {
                        (0..e).fold(acc, |acc, _| acc * Interval::point(r))
                    })
                    .hi
            })
            .collect::<Vec<f64>>();
        // One η per product of the product table and per coefficient, times the largest
        // monomial magnitude, covers the underflow of any one operation; UNDERFLOW ≥ 2⁵²η
        // for each, and count·largest ≥ 1 keeps the allowance normal.
        let count = (monomials.table_len() + monomials.count()) as f64;
        let largest = magnitude.iter().copied().fold(1.0, f64::max);
        let tiny = Interval::up(Interval::up(count * largest) * UNDERFLOW);
        ModelBox {
            monomials,
            centre,
            radius,
            magnitude,
            tiny,
        }
    }

    /// The basis.
    pub fn monomials(&self) -> &'m Monomials {
        self.monomials
    }

    /// The centre c.
    pub fn centre(&self) -> &[f64] {
        &self.centre
    }

    /// The half-widths r (rounded up).
    pub fn radius(&self) -> &[f64] {
        &self.radius
    }

    /// m_α ≥ max |Δ^α| over the box, per monomial.
    pub fn magnitudes(&self) -> &[f64] {
        &self.magnitude
    }

    /// The range of Δ^α over the box: [0, m_α] for even exponents, [−m_α, m_α] otherwise.
    pub fn monomial_range(&self, k: usize) -> Interval {
        let m = self.magnitude[k];
        if self.monomials.is_even(k) {
            Interval { lo: 0.0, hi: m }
        } else {
            Interval { lo: -m, hi: m }
        }
    }

    /// The allowance for gradual underflow of any one operation.
    pub(super) fn tiny(&self) -> f64 {
        self.tiny
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The smallest positive subnormal f64, η = 2⁻¹⁰⁷⁴.
    const ETA: f64 = 5e-324;

    #[test]
    fn the_underflow_allowance_covers_n_eta_and_stays_normal() {
        for n in [1usize, 100, 1 << 20, 1 << 51] {
            let w = inflate(0.0, n);
            assert!(
                w.is_normal() && w >= n as f64 * ETA,
                "inflate(0, {n}) = {w:e}"
            );
        }
        // A sum far above the allowance is inflated by the relative slack only.
        let w = inflate(1.0, 100);
        assert!(w > 1.0 + 200.0 * UNIT_ROUNDOFF && w < 1.0 + 210.0 * UNIT_ROUNDOFF);
    }

    #[test]
    fn rounding_bounds_the_product_even_where_it_would_underflow() {
        for (factor, weight, tiny) in [
            (2.0 * UNIT_ROUNDOFF, 1e-300, 0.0),
            (2.0 * UNIT_ROUNDOFF, UNDERFLOW, UNDERFLOW),
            (3.0 * UNIT_ROUNDOFF, 2.5, 0.0),
            (gamma(40), 1e-200, 1e-305),
        ] {
            let e = rounding(factor, weight, tiny);
            // factor·weight + tiny in f64, here allowed to go subnormal: e must be above it.
            let exact_enough = factor * weight + tiny;
            assert!(
                e.hi > exact_enough && e.lo == -e.hi,
                "{factor:e}·{weight:e} + {tiny:e}"
            );
            assert!(e.hi.is_normal(), "{e:?}");
        }
        assert_eq!(rounding(0.5, f64::INFINITY, 0.0), Interval::ENTIRE);
    }
}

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

use super::monomials::Monomials;
use crate::bounds::forms::QBox;
use crate::expr::Interval;

/// The unit roundoff of f64, 2⁻⁵³.
pub(super) const UNIT_ROUNDOFF: f64 = f64::EPSILON / 2.0;

/// The smallest positive subnormal f64, 2⁻¹⁰⁷⁴.
pub(super) const ETA: f64 = 5e-324;

/// An upper bound of the real Σ_k t_k from `sum`, the f64 sum of `n` non-negative f64
/// products t_k (module documentation); +∞ when `sum` is not finite.
pub(super) fn inflate(sum: f64, n: usize) -> f64 {
    if !sum.is_finite() {
        return f64::INFINITY;
    }
    let n = n as f64;
    let slack = Interval::point(1.0) + Interval::point(2.0 * (n + 1.0) * UNIT_ROUNDOFF);
    ((Interval::point(sum) + Interval::point(n * ETA)) * slack).hi
}

/// γ_p = pu/(1 − pu), rounded up.
pub(super) fn gamma(p: usize) -> f64 {
    let pu = Interval::point(p as f64 * UNIT_ROUNDOFF);
    (pu / (Interval::point(1.0) - pu)).hi
}

/// [−e, e] with e ≥ `factor`·`weight` + `tiny`: the rounding errors of one operation.
pub(super) fn rounding(factor: f64, weight: f64, tiny: f64) -> Interval {
    if !weight.is_finite() {
        return Interval::ENTIRE;
    }
    let e = (Interval::point(factor) * Interval::point(weight) + Interval::point(tiny)).hi;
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
        // monomial magnitude, covers the underflow of any one operation.
        let count = (monomials.table_len() + monomials.count()) as f64;
        let largest = magnitude.iter().copied().fold(1.0, f64::max);
        let tiny = (Interval::point(count * ETA) * Interval::point(largest)).hi;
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

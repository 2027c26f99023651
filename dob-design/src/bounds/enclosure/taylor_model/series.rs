//! Elementary functions of Taylor models, by their Taylor series with the Lagrange remainder.
//!
//! Write u = u₀ + ũ with u₀ the constant coefficient (so ũ has none: the split is exact). For
//! f that is K + 1 times differentiable on U = hull(u₀, u(X)) and every value t of ũ on the
//! box,
//!
//! ```text
//! f(u₀ + t) = Σ_{k≤K} f⁽ᵏ⁾(u₀)/k! · tᵏ + f⁽ᴷ⁺¹⁾(ξ)/(K + 1)! · tᴷ⁺¹,   ξ between u₀ and u₀ + t.
//! ```
//!
//! The polynomial is evaluated by Horner's rule in Taylor-model arithmetic, its coefficients
//! enclosed in interval arithmetic at the point u₀ (constant models carry their width in the
//! remainder), and the last term is enclosed by f⁽ᴷ⁺¹⁾(U)/(K + 1)! · Tᴷ⁺¹ with T = ũ(X):
//! * sin and cos: the derivatives cycle through ±sin, ±cos;
//! * 1/v: f⁽ᵏ⁾(x)/k! = (−1)ᵏ/xᵏ⁺¹, valid when U excludes 0. Written as
//!   (1/v₀)·1/(1 + ṽ/v₀), this is the series in ṽ/v₀; the finite series with its remainder
//!   holds whenever v keeps the sign of v₀ on the box, and it is tight when |ṽ/v₀| is small;
//! * √v: f⁽ᵏ⁾(x)/k! = C(½, k)·x^(½−k), valid when U > 0.
//!
//! When f is not smooth on U the result is the constant enclosure f(u(X)) of interval
//! arithmetic (the whole line for 1/v when the range of v contains 0), and so it is whenever
//! the series remainder alone is wider than that enclosure: the box is then too wide for the
//! series, and the polynomial would carry nothing useful.

use super::model::TaylorModel;
use crate::expr::Interval;

/// The functions with a series here.
#[derive(Clone, Copy, Debug)]
enum Elementary {
    Sin,
    Cos,
    Reciprocal,
    Sqrt,
}

/// xᵉ over an interval: monotone for odd e, through the smallest and largest |x| for even e.
pub(super) fn powi(x: Interval, e: usize) -> Interval {
    let pow = |v: f64| (0..e).fold(Interval::point(1.0), |acc, _| acc * Interval::point(v));
    if e == 0 {
        Interval::point(1.0)
    } else if e % 2 == 1 {
        Interval {
            lo: pow(x.lo).lo,
            hi: pow(x.hi).hi,
        }
    } else {
        let largest = x.lo.abs().max(x.hi.abs());
        let smallest = if x.contains(0.0) {
            0.0
        } else {
            x.lo.abs().min(x.hi.abs())
        };
        Interval {
            lo: pow(smallest).lo.max(0.0),
            hi: pow(largest).hi,
        }
    }
}

impl Elementary {
    /// f(X) in interval arithmetic.
    fn image(self, x: Interval) -> Interval {
        match self {
            Elementary::Sin => x.sin(),
            Elementary::Cos => x.cos(),
            Elementary::Reciprocal => Interval::point(1.0) / x,
            Elementary::Sqrt => x.sqrt(),
        }
    }

    /// f⁽ᵏ⁾(X)/k!, or `None` where f is not smooth on X.
    fn coefficient(self, k: usize, x: Interval) -> Option<Interval> {
        let factorial = (1..=k).fold(Interval::point(1.0), |acc, i| {
            acc * Interval::point(i as f64)
        });
        match self {
            Elementary::Sin | Elementary::Cos => {
                // sin⁽ᵏ⁾ = sin, cos, −sin, −cos, …; cos⁽ᵏ⁾ is sin⁽ᵏ⁺¹⁾.
                let phase = k + matches!(self, Elementary::Cos) as usize;
                let d = match phase % 4 {
                    0 => x.sin(),
                    1 => x.cos(),
                    2 => -x.sin(),
                    _ => -x.cos(),
                };
                Some(d / factorial)
            }
            Elementary::Reciprocal => {
                if x.contains(0.0) {
                    return None;
                }
                let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
                Some(Interval::point(sign) / powi(x, k + 1))
            }
            Elementary::Sqrt => {
                if x.lo <= 0.0 {
                    return None;
                }
                let binomial = (0..k).fold(Interval::point(1.0), |acc, i| {
                    acc * (Interval::point(0.5) - Interval::point(i as f64))
                }) / factorial;
                Some(binomial * x.sqrt() / powi(x, k))
            }
        }
    }
}

impl<'b> TaylorModel<'b> {
    /// sin u.
    pub fn sin(self) -> TaylorModel<'b> {
        self.compose(Elementary::Sin)
    }

    /// cos u.
    pub fn cos(self) -> TaylorModel<'b> {
        self.compose(Elementary::Cos)
    }

    /// 1/u; the whole line when the range of u contains 0.
    pub fn reciprocal(self) -> TaylorModel<'b> {
        self.compose(Elementary::Reciprocal)
    }

    /// √u; the interval square root of the range when u is not positive on the box.
    pub fn sqrt(self) -> TaylorModel<'b> {
        self.compose(Elementary::Sqrt)
    }

    /// f(u) by the module's series.
    fn compose(self, f: Elementary) -> TaylorModel<'b> {
        let image = f.image(self.range());
        let Some(order) = self.order() else {
            return TaylorModel::constant(image);
        };
        let u0 = self.coefficients()[0];
        let tilde = self.without_constant();
        let t = tilde.range();
        let u = Interval::point(u0) + t;
        let u = Interval {
            lo: u.lo.min(u0),
            hi: u.hi.max(u0),
        };
        let at_u0: Option<Vec<Interval>> = (0..=order)
            .map(|k| f.coefficient(k, Interval::point(u0)))
            .collect();
        let (Some(at_u0), Some(lagrange)) = (at_u0, f.coefficient(order + 1, u)) else {
            return TaylorModel::constant(image);
        };
        let last = lagrange * powi(t, order + 1);
        if last.width() > image.width() {
            return TaylorModel::constant(image);
        }
        let horner = at_u0[..order]
            .iter()
            .rev()
            .fold(TaylorModel::constant(at_u0[order]), |p, &a| {
                p * tilde.clone() + TaylorModel::constant(a)
            });
        horner.plus_remainder(last)
    }
}

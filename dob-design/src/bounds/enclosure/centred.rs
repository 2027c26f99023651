//! Centred (mean-value) forms as a value domain of the one evaluator (`expr::Domain`), so that
//! every closed form gives enclosures over a box of joint positions whose excess width
//! shrinks quadratically with the box, not linearly as plain interval evaluation does.
//!
//! Over a box X with centre c, the mean-value theorem gives, for every x ∈ X,
//!
//! ```text
//! f(x) ∈ f(c) + Σ_l ∂f/∂x_l(X) · (X_l − c_l)
//! ```
//!
//! A [`Centred`] value carries, for one intermediate f of the straight-line code:
//! * `centre` ⊇ f(c), evaluated in outward-rounded interval arithmetic at the centre point;
//! * `slopes[l]` ⊇ ∂f/∂x_l(X), by the chain rule on ranges; slopes are kept apart from the
//!   offsets X_l − c_l so that cancelling slopes cancel (the slope of x − x is exactly 0);
//! * `range` ⊇ f(X), the intersection of the naive interval extension with the mean-value form
//!   `centre + Σ_l slopes[l]·(X_l − c_l)`, re-tightened after every operation, so that later
//!   operations (a denominator, say) see the tighter range.
//!
//! The chain rule on ranges (valid over the whole convex box):
//! (u ± v)' = u' ± v', (uv)' = u'·v(X) + u(X)·v', (u/v)' = (u' − (u/v)(X)·v') / v(X),
//! (sin u)' = cos(u(X))·u', (cos u)' = −sin(u(X))·u', (√u)' = u' / (2√u(X)).
//!
//! Each lane is one joint position; a box with more varying joints than lanes keeps the rest
//! as plain intervals in `centre` (the form is then centred in the lane variables only, which
//! the mean-value theorem allows). The offsets X_l − c_l live once per box and every value
//! refers to them; constants, which have no slopes, need none.

use crate::expr::{Domain, Interval};
use std::ops::{Add, Div, Mul, Neg, Sub};

/// The offsets X_l − c_l of a box, shared by every value evaluated over it.
pub type Offsets<const D: usize> = [Interval; D];

/// A mean-value enclosure with `D` lanes over the box whose offsets it refers to. See the
/// module documentation.
#[derive(Clone, Copy, Debug)]
pub struct Centred<'b, const D: usize> {
    pub centre: Interval,
    pub slopes: [Interval; D],
    pub range: Interval,
    offsets: Option<&'b Offsets<D>>,
}

impl<'b, const D: usize> Centred<'b, D> {
    /// A quantity that does not vary over the box (an interval of parameters, or a point).
    pub fn constant(c: Interval) -> Centred<'b, D> {
        Centred {
            centre: c,
            slopes: [Interval::ZERO; D],
            range: c,
            offsets: None,
        }
    }

    /// Coordinate `lane` of the box: the interval `x` with centre `c`, where
    /// `offsets[lane]` ⊇ x − c.
    ///
    /// # Panics
    /// If `lane ≥ D`, or `c` or the offset does not fit `x` (a bug of the caller).
    pub fn lane(lane: usize, x: Interval, c: f64, offsets: &'b Offsets<D>) -> Centred<'b, D> {
        assert!(x.contains(c), "centre {c} outside {x:?}");
        let d = offsets[lane];
        assert!(
            d.lo <= x.lo - c && x.hi - c <= d.hi,
            "offset {d:?} misses {x:?} − {c}"
        );
        let mut slopes = [Interval::ZERO; D];
        slopes[lane] = Interval::point(1.0);
        Centred {
            centre: Interval::point(c),
            slopes,
            range: x,
            offsets: Some(offsets),
        }
    }

    /// `c·self` for a point `c`: cheaper than a product with a constant value.
    pub fn scaled(self, c: f64) -> Centred<'b, D> {
        let k = Interval::point(c);
        Centred {
            centre: self.centre * k,
            slopes: self.slopes.map(|s| s * k),
            range: self.range * k,
            offsets: self.offsets,
        }
        .tightened()
    }

    /// The mean-value terms slope_l·(X_l − c_l) of each lane (zero without a box).
    pub fn lane_terms(&self) -> [Interval; D] {
        match self.offsets {
            Some(offsets) => std::array::from_fn(|l| self.slopes[l] * offsets[l]),
            None => [Interval::ZERO; D],
        }
    }

    /// Intersects the slope of lane `l` with another enclosure of the same derivative over the
    /// box (e.g. a symbolic derivative's), and re-tightens the range.
    pub fn bound_slope(&mut self, l: usize, other: Interval) {
        let s = self.slopes[l];
        let (lo, hi) = (s.lo.max(other.lo), s.hi.min(other.hi));
        // Both contain the exact derivatives, so they intersect; rounding only widens each.
        if lo <= hi {
            self.slopes[l] = Interval { lo, hi };
            *self = self.tightened();
        }
    }

    /// The offsets of the box, from whichever operand has them.
    fn offsets_of(a: &Centred<'b, D>, b: &Centred<'b, D>) -> Option<&'b Offsets<D>> {
        a.offsets.or(b.offsets)
    }

    /// `range` intersected with the mean-value form (both enclose the same set).
    fn tightened(mut self) -> Centred<'b, D> {
        let Some(offsets) = self.offsets else {
            return self;
        };
        let mv = self
            .slopes
            .iter()
            .zip(offsets)
            .fold(self.centre, |acc, (&s, &d)| acc + s * d);
        let lo = self.range.lo.max(mv.lo);
        let hi = self.range.hi.min(mv.hi);
        // Both contain the exact image, so they intersect; rounding only widens each.
        if lo <= hi {
            self.range = Interval { lo, hi };
        }
        self
    }

    fn zip(
        a: [Interval; D],
        b: [Interval; D],
        f: impl Fn(Interval, Interval) -> Interval,
    ) -> [Interval; D] {
        std::array::from_fn(|l| f(a[l], b[l]))
    }

    /// A function of one argument whose derivative over the range of `self` lies in `slope`.
    fn unary(self, centre: Interval, range: Interval, slope: Interval) -> Centred<'b, D> {
        Centred {
            centre,
            slopes: self.slopes.map(|s| slope * s),
            range,
            offsets: self.offsets,
        }
        .tightened()
    }
}

impl<'b, const D: usize> Add for Centred<'b, D> {
    type Output = Centred<'b, D>;
    fn add(self, o: Centred<'b, D>) -> Centred<'b, D> {
        Centred {
            centre: self.centre + o.centre,
            slopes: Self::zip(self.slopes, o.slopes, |a, b| a + b),
            range: self.range + o.range,
            offsets: Self::offsets_of(&self, &o),
        }
        .tightened()
    }
}

impl<'b, const D: usize> Sub for Centred<'b, D> {
    type Output = Centred<'b, D>;
    fn sub(self, o: Centred<'b, D>) -> Centred<'b, D> {
        Centred {
            centre: self.centre - o.centre,
            slopes: Self::zip(self.slopes, o.slopes, |a, b| a - b),
            range: self.range - o.range,
            offsets: Self::offsets_of(&self, &o),
        }
        .tightened()
    }
}

impl<'b, const D: usize> Neg for Centred<'b, D> {
    type Output = Centred<'b, D>;
    /// Exact: negation needs no rounding.
    fn neg(self) -> Centred<'b, D> {
        Centred {
            centre: -self.centre,
            slopes: self.slopes.map(|a| -a),
            range: -self.range,
            offsets: self.offsets,
        }
    }
}

impl<'b, const D: usize> Mul for Centred<'b, D> {
    type Output = Centred<'b, D>;
    fn mul(self, o: Centred<'b, D>) -> Centred<'b, D> {
        Centred {
            centre: self.centre * o.centre,
            slopes: Self::zip(self.slopes, o.slopes, |a, b| a * o.range + self.range * b),
            range: self.range * o.range,
            offsets: Self::offsets_of(&self, &o),
        }
        .tightened()
    }
}

impl<'b, const D: usize> Div for Centred<'b, D> {
    type Output = Centred<'b, D>;
    /// A denominator whose range contains 0 gives the whole line (as interval division does).
    fn div(self, o: Centred<'b, D>) -> Centred<'b, D> {
        let range = self.range / o.range;
        Centred {
            centre: self.centre / o.centre,
            slopes: Self::zip(self.slopes, o.slopes, |a, b| (a - range * b) / o.range),
            range,
            offsets: Self::offsets_of(&self, &o),
        }
        .tightened()
    }
}

impl<const D: usize> Domain for Centred<'_, D> {
    fn constant(c: f64) -> Self {
        Centred::constant(Interval::point(c))
    }

    fn sqrt(self) -> Self {
        let range = self.range.sqrt();
        let slope = Interval::point(1.0) / (Interval::point(2.0) * range);
        self.unary(self.centre.sqrt(), range, slope)
    }

    fn sin(self) -> Self {
        self.unary(self.centre.sin(), self.range.sin(), self.range.cos())
    }

    fn cos(self) -> Self {
        self.unary(self.centre.cos(), self.range.cos(), -self.range.sin())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    type C2<'b> = Centred<'b, 2>;

    /// The lanes x, y of the box [cx ± wx/2] × [cy ± wy/2] and its offsets.
    fn offsets(xi: Interval, cx: f64, yi: Interval, cy: f64) -> Offsets<2> {
        [xi - Interval::point(cx), yi - Interval::point(cy)]
    }

    /// f(x, y) = x·y − sin(x)·(y + 1) / (2 + x·y) + √(1 + x²), written with the domain ops:
    /// x and y occur several times with derivative contributions of opposite signs, so plain
    /// interval evaluation suffers the dependency problem to first order.
    fn f<T: Domain + Copy>(x: T, y: T) -> T {
        let two = T::constant(2.0);
        let one = T::constant(1.0);
        x * y - x.sin() * (y + one) / (two + x * y) + (one + x * x).sqrt()
    }

    fn point_value(x: f64, y: f64) -> f64 {
        f(x, y)
    }

    fn boxes() -> impl Strategy<Value = (f64, f64, f64, f64)> {
        (-0.6..0.6f64, -0.6..0.6f64, 1e-4..0.6f64, 1e-4..0.6f64)
    }

    proptest! {
        #![proptest_config(crate::proptest_config())]

        /// Containment: every sampled value of f over the box lies in the centred range.
        #[test]
        fn centred_range_contains_sampled_values((cx, cy, wx, wy) in boxes(), t in prop::collection::vec((0.0..=1.0f64, 0.0..=1.0f64), 16)) {
            let xi = Interval::new(cx - wx / 2.0, cx + wx / 2.0);
            let yi = Interval::new(cy - wy / 2.0, cy + wy / 2.0);
            let d = offsets(xi, cx, yi, cy);
            let r = f(C2::lane(0, xi, cx, &d), C2::lane(1, yi, cy, &d)).range;
            for (a, b) in t {
                let x = (xi.lo + a * wx).min(xi.hi);
                let y = (yi.lo + b * wy).min(yi.hi);
                let v = point_value(x, y);
                prop_assert!(r.contains(v), "f({x}, {y}) = {v} outside {r:?}");
            }
        }

        /// Tightness: the excess width over the true range shrinks quadratically with the box
        /// (the mean-value form), while plain interval evaluation's excess shrinks linearly:
        /// halving a small box divides the centred excess by about 4.
        #[test]
        fn excess_width_shrinks_quadratically(cx in 0.2..0.6f64, cy in 0.2..0.6f64) {
            let excess = |w: f64, centred: bool| {
                let xi = Interval::new(cx - w, cx + w);
                let yi = Interval::new(cy - w, cy + w);
                let d = offsets(xi, cx, yi, cy);
                let enclosure = if centred {
                    f(C2::lane(0, xi, cx, &d), C2::lane(1, yi, cy, &d)).range
                } else {
                    f(xi, yi)
                };
                let n = 40;
                let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
                for i in 0..=n {
                    for j in 0..=n {
                        let v = point_value(xi.lo + 2.0 * w * i as f64 / n as f64, yi.lo + 2.0 * w * j as f64 / n as f64);
                        lo = lo.min(v);
                        hi = hi.max(v);
                    }
                }
                (enclosure.hi - enclosure.lo) - (hi - lo)
            };
            let (big, small) = (excess(2e-3, true), excess(1e-3, true));
            // The sampled range itself is exact to O(w²/n²) (f is smooth with bounded second
            // derivatives here), far below the O(w²) excess measured.
            prop_assert!(small <= 0.35 * big + 1e-12, "centred excess {big:e} → {small:e}");
            let (nbig, nsmall) = (excess(2e-3, false), excess(1e-3, false));
            prop_assert!(small < 0.5 * nsmall, "centred {small:e} vs naive {nsmall:e}");
            prop_assert!(nsmall >= 0.4 * nbig, "naive excess is linear: {nbig:e} → {nsmall:e}");
        }
    }

    #[test]
    fn slopes_of_linear_terms_are_exact_and_cancel() {
        let (xi, yi) = (Interval::new(-1.0, 1.0), Interval::new(2.0, 3.0));
        let d = offsets(xi, 0.0, yi, 2.5);
        let x = C2::lane(0, xi, 0.0, &d);
        let y = C2::lane(1, yi, 2.5, &d);
        let k = C2::constant(Interval::point(3.0));
        let s = x * k + y;
        // Exact up to the one-ulp outward rounding of each operation.
        let near = |i: Interval, v: f64| i.contains(v) && i.hi - i.lo <= 1e-14;
        assert!(near(s.slopes[0], 3.0) && near(s.slopes[1], 1.0), "{s:?}");
        assert!(s.range.contains(-0.5) && s.range.contains(5.5));
        // x − x is [0, 0] in the mean-value form (up to rounding), where plain intervals give
        // [−2, 2].
        let z = x - x;
        assert!(near(z.slopes[0], 0.0) && near(z.range, 0.0), "{z:?}");
        let naive = xi - xi;
        assert!(naive.contains(-2.0) && naive.contains(2.0));
    }

    #[test]
    fn division_by_a_range_containing_zero_is_the_whole_line() {
        let xi = Interval::new(-1.0, 1.0);
        let d = offsets(xi, 0.0, xi, 0.0);
        let x = C2::lane(0, xi, 0.0, &d);
        let q = C2::constant(Interval::point(1.0)) / x;
        assert_eq!(q.range, Interval::ENTIRE);
    }
}

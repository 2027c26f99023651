//! Outward-rounded interval arithmetic, the [`Domain`] of certified enclosures (the bounds of
//! controller.md §5–§6b over boxes of states).
//!
//! Every operation returns an interval that contains the exact real result for every real
//! point of its operand intervals, and therefore also the f64 result computed at any f64 point
//! (IEEE rounding is monotone). After each operation the endpoints are moved outward by one ulp
//! (`+ − × ÷` and √, which IEEE 754 rounds correctly to nearest), or by [`LIBM_ULPS`] ulps
//! (sin, cos). sin and cos come from the `libm` crate (a port of musl's, whose kernels are
//! documented below 1 ulp of error), the same code on every host, so the widening holds on
//! every host. A NaN endpoint, which can only arise from ∞ − ∞ on unbounded operands, becomes
//! the whole line.

use super::eval::Domain;
use std::f64::consts::{FRAC_PI_2, PI, TAU};
use std::ops::{Add, Div, Mul, Neg, Sub};

/// Outward widening of sin and cos results, in ulps: one for the rounding of the result plus
/// two of margin over libm's documented sub-ulp error.
pub const LIBM_ULPS: u32 = 3;

/// A closed interval `[lo, hi]` of the extended reals, `lo ≤ hi`, never NaN.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Interval {
    /// Lower endpoint (may be −∞).
    pub lo: f64,
    /// Upper endpoint (may be +∞).
    pub hi: f64,
}

/// The next f64 above `x` (`f64::next_up`, which is newer than the workspace's rust-version).
fn next_up(x: f64) -> f64 {
    if x.is_nan() || x == f64::INFINITY {
        x
    } else if x == 0.0 {
        f64::from_bits(1)
    } else if x > 0.0 {
        f64::from_bits(x.to_bits() + 1)
    } else {
        f64::from_bits(x.to_bits() - 1)
    }
}

/// The next f64 below `x`.
fn next_down(x: f64) -> f64 {
    -next_up(-x)
}

/// The rounded product or quotient `r` of non-zero finite operands whose exact result is
/// negative when `negative`, with an underflow to 0 replaced by ±η (the smallest subnormal,
/// which the exact result lies within): a corner of [`Interval::hull`] is then 0 only when
/// exact.
fn underflow_apart(r: f64, negative: bool) -> f64 {
    const ETA: f64 = 5e-324;
    match (r == 0.0, negative) {
        (false, _) => r,
        (true, false) => ETA,
        (true, true) => -ETA,
    }
}

/// The rounded product of two corners of a product's operands. 0·∞ = 0 at the corners: the
/// endpoint 0 is attained, the infinite one never is.
fn corner_product(x: f64, y: f64) -> f64 {
    if x == 0.0 || y == 0.0 {
        0.0
    } else {
        underflow_apart(x * y, (x < 0.0) != (y < 0.0))
    }
}

impl Interval {
    /// The exact zero `[0, 0]`.
    pub const ZERO: Interval = Interval { lo: 0.0, hi: 0.0 };

    /// The whole real line, the result whenever nothing better is known.
    pub const ENTIRE: Interval = Interval {
        lo: f64::NEG_INFINITY,
        hi: f64::INFINITY,
    };

    /// `[lo, hi]`.
    ///
    /// # Panics
    /// If `lo > hi` or either is NaN (a bug of the caller).
    pub fn new(lo: f64, hi: f64) -> Interval {
        assert!(lo <= hi, "invalid interval [{lo}, {hi}]");
        Interval { lo, hi }
    }

    /// The degenerate interval `[x, x]`.
    pub fn point(x: f64) -> Interval {
        Interval::new(x, x)
    }

    /// Whether `x` lies in the interval.
    pub fn contains(self, x: f64) -> bool {
        self.lo <= x && x <= self.hi
    }

    /// An upper bound of the exact result of one floating-point operation (on finite
    /// operands, rounded to nearest) whose result is `x`: the next f64 up. The one-sided
    /// counterpart of an interval operation, for bounds that need no lower end.
    pub fn up(x: f64) -> f64 {
        next_up(x)
    }

    /// `hi − lo` (rounded up).
    pub fn width(self) -> f64 {
        next_up(self.hi - self.lo)
    }

    /// `[lo, hi]` computed in round-to-nearest, widened by `ulps` on each side.
    fn outward(lo: f64, hi: f64, ulps: u32) -> Interval {
        if lo.is_nan() || hi.is_nan() {
            return Interval::ENTIRE;
        }
        let (lo, hi) = (0..ulps).fold((lo, hi), |(l, h), _| (next_down(l), next_up(h)));
        Interval { lo, hi }
    }

    /// `[lo, hi]` computed in round-to-nearest, widened by one ulp on each side except where
    /// an endpoint is exactly 0, which the callers guarantee to be exact: a sum or difference
    /// of two f64 that rounds to 0 is 0 (with gradual underflow every sum that small is
    /// representable), and a product or quotient corner is 0 only for a 0 operand (an
    /// underflow to 0 becomes ±η first, [`underflow_apart`]). Keeping exact zeros exact keeps
    /// the many [0, 0] slopes and entries of the enclosures off subnormal numbers, on which
    /// each x86 operation takes a microcode assist of about a hundred cycles.
    fn outward_keeping_zero(lo: f64, hi: f64) -> Interval {
        if lo.is_nan() || hi.is_nan() {
            return Interval::ENTIRE;
        }
        Interval {
            lo: if lo == 0.0 { 0.0 } else { next_down(lo) },
            hi: if hi == 0.0 { 0.0 } else { next_up(hi) },
        }
    }

    /// Hull of four corner values, widened by one ulp (but exact zeros kept,
    /// [`Interval::outward_keeping_zero`]). `f64::min`/`max` skip NaN corners (∞/∞), whose
    /// values are limits covered by the other corners.
    fn hull(corners: [f64; 4]) -> Interval {
        let lo = corners.iter().copied().fold(f64::NAN, f64::min);
        let hi = corners.iter().copied().fold(f64::NAN, f64::max);
        Interval::outward_keeping_zero(lo, hi)
    }

    /// √x over the part of the interval inside the domain `x ≥ 0`; an interval entirely below 0
    /// has no real image and gives [`Interval::ENTIRE`].
    pub fn sqrt(self) -> Interval {
        if self.hi < 0.0 {
            return Interval::ENTIRE;
        }
        let r = Interval::outward(self.lo.max(0.0).sqrt(), self.hi.sqrt(), 1);
        Interval {
            lo: r.lo.max(0.0),
            hi: r.hi,
        }
    }

    /// sin x: the hull of the endpoint values, extended to ±1 when the interval contains a
    /// maximum or minimum; [−1, 1] for widths of a full period or more.
    pub fn sin(self) -> Interval {
        self.trig(libm::sin, FRAC_PI_2, -FRAC_PI_2)
    }

    /// cos x, like [`Interval::sin`].
    pub fn cos(self) -> Interval {
        self.trig(libm::cos, 0.0, PI)
    }

    /// Range of a 2π-periodic `f` with maxima (value 1) at `peak + 2kπ`, minima (value −1) at
    /// `trough + 2kπ`, and monotone in between. An interval of width ≥ 2π (or unbounded) gives
    /// [−1, 1]. Otherwise the range is the hull of the endpoint values, extended to ±1 when the
    /// interval contains a maximum or minimum. Whether it does is decided on
    /// t = (x − phase)/2π with a slack of 1e-12·(1 + |t|), far above the few-ulp error of
    /// computing t, so an extremum is included whenever it might lie inside.
    fn trig(self, f: fn(f64) -> f64, peak: f64, trough: f64) -> Interval {
        // Widths within 1e-9 of 2π count as full periods; the test is also true for NaN
        // widths (∞ − ∞).
        let width = self.hi - self.lo;
        if width.is_nan() || width >= TAU - 1e-9 {
            return Interval::new(-1.0, 1.0);
        }
        let contains_extremum = |phase: f64| {
            let t_lo = (self.lo - phase) / TAU;
            let t_hi = (self.hi - phase) / TAU;
            let slack = 1e-12 * (1.0 + t_lo.abs().max(t_hi.abs()));
            (t_hi + slack).floor() >= (t_lo - slack).ceil()
        };
        let (a, b) = (f(self.lo), f(self.hi));
        let r = Interval::outward(a.min(b), a.max(b), LIBM_ULPS);
        Interval {
            lo: if contains_extremum(trough) {
                -1.0
            } else {
                r.lo.max(-1.0)
            },
            hi: if contains_extremum(peak) {
                1.0
            } else {
                r.hi.min(1.0)
            },
        }
    }
}

impl Domain for Interval {
    fn constant(c: f64) -> Interval {
        Interval::point(c)
    }
    fn sqrt(self) -> Interval {
        Interval::sqrt(self)
    }
    fn sin(self) -> Interval {
        Interval::sin(self)
    }
    fn cos(self) -> Interval {
        Interval::cos(self)
    }
}

impl Add for Interval {
    type Output = Interval;
    fn add(self, o: Interval) -> Interval {
        Interval::outward_keeping_zero(self.lo + o.lo, self.hi + o.hi)
    }
}

impl Sub for Interval {
    type Output = Interval;
    fn sub(self, o: Interval) -> Interval {
        Interval::outward_keeping_zero(self.lo - o.hi, self.hi - o.lo)
    }
}

impl Neg for Interval {
    type Output = Interval;
    /// Exact: negation needs no rounding.
    fn neg(self) -> Interval {
        Interval {
            lo: -self.hi,
            hi: -self.lo,
        }
    }
}

impl Mul for Interval {
    type Output = Interval;
    /// The hull of the four corner products, found from the operands' signs: for each sign
    /// pattern the least and greatest exact corners are known, and rounding to nearest (with
    /// [`underflow_apart`]) is monotone, so the two rounded corners chosen are the least and
    /// greatest rounded corners. Only when both operands straddle 0 are two candidates left
    /// for each end. An exact zero operand, the slope of a quantity that does not depend on a
    /// lane and so the most frequent operand of the centred forms, gives the exact zero at
    /// once.
    fn mul(self, o: Interval) -> Interval {
        if (self.lo == 0.0 && self.hi == 0.0) || (o.lo == 0.0 && o.hi == 0.0) {
            return Interval::ZERO;
        }
        let p = corner_product;
        let (a, b) = (self, o);
        let (lo, hi) = if a.lo >= 0.0 {
            if b.lo >= 0.0 {
                (p(a.lo, b.lo), p(a.hi, b.hi))
            } else if b.hi <= 0.0 {
                (p(a.hi, b.lo), p(a.lo, b.hi))
            } else {
                (p(a.hi, b.lo), p(a.hi, b.hi))
            }
        } else if a.hi <= 0.0 {
            if b.lo >= 0.0 {
                (p(a.lo, b.hi), p(a.hi, b.lo))
            } else if b.hi <= 0.0 {
                (p(a.hi, b.hi), p(a.lo, b.lo))
            } else {
                (p(a.lo, b.hi), p(a.lo, b.lo))
            }
        } else if b.lo >= 0.0 {
            (p(a.lo, b.hi), p(a.hi, b.hi))
        } else if b.hi <= 0.0 {
            (p(a.hi, b.lo), p(a.lo, b.lo))
        } else {
            (
                p(a.lo, b.hi).min(p(a.hi, b.lo)),
                p(a.lo, b.lo).max(p(a.hi, b.hi)),
            )
        };
        Interval::outward_keeping_zero(lo, hi)
    }
}

impl Div for Interval {
    type Output = Interval;
    /// A denominator containing 0 gives the whole line.
    fn div(self, o: Interval) -> Interval {
        if o.contains(0.0) {
            return Interval::ENTIRE;
        }
        // x/±∞ = 0 is a limit, never attained: a bound of the closure, exact as it stands.
        let q = |x: f64, y: f64| {
            if x == 0.0 || y.is_infinite() {
                x / y
            } else {
                underflow_apart(x / y, (x < 0.0) != (y < 0.0))
            }
        };
        Interval::hull([
            q(self.lo, o.lo),
            q(self.lo, o.hi),
            q(self.hi, o.lo),
            q(self.hi, o.hi),
        ])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn exact_zeros_stay_exact_and_underflows_stay_enclosed() {
        let p = Interval::point;
        // Sums that round to 0 are exactly 0: no subnormal ends.
        assert_eq!(p(0.0) + p(0.0), p(0.0));
        assert_eq!(p(0.3) - p(0.3), p(0.0));
        assert_eq!(p(0.0) * Interval::new(-2.0, 3.0), p(0.0));
        assert_eq!(p(0.0) / Interval::new(1.0, 3.0), p(0.0));
        // Products and quotients that underflow to 0 are not exact: the enclosure keeps the
        // sign of the exact result, and contains it.
        let tiny = p(1e-200) * p(1e-200);
        assert!(tiny.lo <= 0.0 && tiny.hi > 0.0, "{tiny:?}");
        let negative = p(-1e-200) * p(1e-200);
        assert!(negative.lo < 0.0 && negative.hi >= 0.0, "{negative:?}");
        let quotient = p(1e-300) / p(1e100);
        assert!(quotient.lo <= 0.0 && quotient.hi > 0.0, "{quotient:?}");
        // A non-zero result is widened on both sides.
        let s = p(0.1) + p(0.2);
        assert!(s.lo < 0.1 + 0.2 && 0.1 + 0.2 < s.hi);
    }

    /// Intervals with centres in ±20 and widths up to 10 (so sin/cos see every case), plus
    /// points inside them.
    fn interval() -> impl Strategy<Value = (Interval, [f64; 3])> {
        (
            -20.0..20.0f64,
            prop_oneof![Just(0.0), 0.0..1e-6f64, 0.0..10.0f64],
            prop::array::uniform3(0.0..=1.0f64),
        )
            .prop_map(|(c, w, t)| {
                let iv = Interval::new(c - w / 2.0, c + w / 2.0);
                let pts = t.map(|t| (iv.lo + t * (iv.hi - iv.lo)).clamp(iv.lo, iv.hi));
                (iv, pts)
            })
    }

    type UnaryCase = (&'static str, fn(Interval) -> Interval, fn(f64) -> f64);

    fn unary_cases() -> [UnaryCase; 4] {
        [
            ("neg", |x| -x, |x| -x),
            ("sqrt", Interval::sqrt, f64::sqrt),
            ("sin", Interval::sin, f64::sin),
            ("cos", Interval::cos, f64::cos),
        ]
    }

    type BinaryCase = (
        &'static str,
        fn(Interval, Interval) -> Interval,
        fn(f64, f64) -> f64,
    );

    fn binary_cases() -> [BinaryCase; 4] {
        [
            ("add", |x, y| x + y, |x, y| x + y),
            ("sub", |x, y| x - y, |x, y| x - y),
            ("mul", |x, y| x * y, |x, y| x * y),
            ("div", |x, y| x / y, |x, y| x / y),
        ]
    }

    /// Endpoints for every sign pattern of a product: zeros of both signs, infinities, values
    /// whose products underflow or overflow, and ordinary ones.
    fn any_interval() -> impl Strategy<Value = Interval> {
        let end = || {
            prop_oneof![
                Just(0.0),
                Just(-0.0),
                Just(f64::INFINITY),
                Just(f64::NEG_INFINITY),
                Just(1e-200),
                Just(-1e-200),
                Just(1e200),
                Just(-1e200),
                -10.0..10.0f64,
            ]
        };
        (end(), end()).prop_map(|(a, b)| {
            if a <= b {
                Interval::new(a, b)
            } else {
                Interval::new(b, a)
            }
        })
    }

    proptest! {
        #![proptest_config(crate::proptest_config())]

        /// The product's ends, chosen by the operands' signs, are bit for bit the hull of all
        /// four corner products, the definition of the interval product.
        #[test]
        fn product_is_the_hull_of_its_corners(x in any_interval(), y in any_interval()) {
            let p = corner_product;
            let want = Interval::hull([p(x.lo, y.lo), p(x.lo, y.hi), p(x.hi, y.lo), p(x.hi, y.hi)]);
            let got = x * y;
            prop_assert_eq!(
                (got.lo.to_bits(), got.hi.to_bits()),
                (want.lo.to_bits(), want.hi.to_bits()),
                "{:?} · {:?} = {:?}, the corners give {:?}", x, y, got, want
            );
        }

        #[test]
        fn unary_ops_contain_their_samples((x, xs) in interval()) {
            for (name, iop, fop) in unary_cases() {
                let r = iop(x);
                for &p in &xs {
                    let v = fop(p);
                    prop_assert!(v.is_nan() || r.contains(v), "{name}({p}) = {v} outside {r:?} of {x:?}");
                }
            }
        }

        #[test]
        fn binary_ops_contain_their_samples((x, xs) in interval(), (y, ys) in interval()) {
            for (name, iop, fop) in binary_cases() {
                let r = iop(x, y);
                for (&p, &q) in xs.iter().zip(&ys) {
                    let v = fop(p, q);
                    prop_assert!(r.contains(v), "{name}({p}, {q}) = {v} outside {r:?}");
                }
            }
        }

        /// Outward rounding is needed for the exact real results, which f64 samples cannot
        /// show (round-to-nearest is monotone): the exact value of each corner, `v + e` from an
        /// error-free transformation (TwoSum, FMA for products and quotient remainders), must
        /// lie inside.
        #[test]
        fn arithmetic_encloses_exact_corners((x, _) in interval(), (y, _) in interval()) {
            let y = if y.contains(0.0) { Interval::new(0.5, 1.5) } else { y };
            let two_sum = |a: f64, b: f64| {
                let s = a + b;
                let bb = s - a;
                (s, (a - (s - bb)) + (b - bb))
            };
            for (a, b) in [(x.lo, y.lo), (x.lo, y.hi), (x.hi, y.lo), (x.hi, y.hi)] {
                let p = a * b;
                let q = a / b;
                let exact = [
                    ("add", x + y, two_sum(a, b)),
                    ("sub", x - y, two_sum(a, -b)),
                    ("mul", x * y, (p, a.mul_add(b, -p))),
                    // a/b = q + r/b with the exact remainder r = a − q·b.
                    ("div", x / y, (q, (-q).mul_add(b, a) / b)),
                ];
                for (name, r, (v, e)) in exact {
                    let above_lo = r.lo < v || (r.lo == v && e >= 0.0);
                    let below_hi = r.hi > v || (r.hi == v && e <= 0.0);
                    prop_assert!(above_lo && below_hi, "{name}: exact {v} + {e} outside {r:?}");
                }
            }
        }

        /// Tightness: the arithmetic results are the corner hull up to the one-ulp widening.
        #[test]
        fn binary_ops_are_tight((x, _) in interval(), (y, _) in interval()) {
            for (name, iop, fop) in binary_cases() {
                if name == "div" && y.contains(0.0) {
                    continue;
                }
                let corners = [fop(x.lo, y.lo), fop(x.lo, y.hi), fop(x.hi, y.lo), fop(x.hi, y.hi)];
                let lo = corners.iter().copied().fold(f64::INFINITY, f64::min);
                let hi = corners.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                let r = iop(x, y);
                prop_assert!(r.lo >= next_down(lo) && r.hi <= next_up(hi), "{name}: {r:?} vs [{lo}, {hi}]");
            }
        }

        /// Tightness of sin/cos against dense sampling: f is 1-Lipschitz, so the true extrema
        /// are within half a sample spacing of the sampled ones.
        #[test]
        fn trig_is_tight((x, _) in interval()) {
            for (name, iop, fop) in unary_cases().into_iter().skip(2) {
                let n = 2000;
                let h = (x.hi - x.lo) / n as f64;
                let samples = (0..=n).map(|i| fop(x.lo + h * i as f64));
                let (lo, hi) = samples.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, u), v| (l.min(v), u.max(v)));
                let r = iop(x);
                let slack = h / 2.0 + 1e-15;
                prop_assert!(r.lo >= lo - slack && r.hi <= hi + slack, "{name}: {r:?} vs [{lo}, {hi}] of {x:?}");
            }
        }
    }

    #[test]
    fn special_cases() {
        let z = Interval::new(-1.0, 2.0);
        assert_eq!(Interval::point(1.0) / z, Interval::ENTIRE);
        let r = Interval::new(f64::NEG_INFINITY, 1.0) * Interval::point(0.0);
        assert!(
            r.contains(0.0) && r.width() < 1e-300,
            "0·unbounded = 0, got {r:?}"
        );
        assert_eq!(Interval::new(-4.0, 4.0).sqrt().lo, 0.0);
        assert!(Interval::new(-4.0, 4.0).sqrt().contains(2.0));
        assert_eq!(Interval::new(-4.0, -1.0).sqrt(), Interval::ENTIRE);
        assert_eq!(Interval::new(0.0, 7.0).sin(), Interval::new(-1.0, 1.0));
        assert_eq!(Interval::new(1.0, 2.0).sin().hi, 1.0, "contains π/2");
        assert!(Interval::new(2.0, 3.0).sin().hi < 0.91, "monotone piece");
        assert_eq!(Interval::new(3.0, 3.5).cos().lo, -1.0, "contains π");
        let wide = Interval::new(f64::NEG_INFINITY, 0.0);
        assert_eq!(wide.cos(), Interval::new(-1.0, 1.0));
        let inf = Interval::new(f64::NEG_INFINITY, f64::INFINITY);
        assert_eq!(inf + inf, Interval::ENTIRE);
    }

    #[test]
    fn ulp_steps() {
        assert_eq!(next_up(1.0), 1.0 + f64::EPSILON);
        assert_eq!(next_down(1.0), 1.0 - f64::EPSILON / 2.0);
        assert_eq!(next_up(0.0), f64::from_bits(1));
        assert_eq!(next_down(0.0), -f64::from_bits(1));
        assert_eq!(next_up(-f64::from_bits(1)), 0.0);
        assert_eq!(next_up(f64::MAX), f64::INFINITY);
        assert_eq!(next_down(f64::NEG_INFINITY), f64::NEG_INFINITY);
    }
}

//! The Taylor model value and its arithmetic: f(x) ∈ P(x − c) + R on the box, with P a
//! polynomial of order K with f64 coefficients and R an interval.
//!
//! Operations, for a = P_a + R_a and b = P_b + R_b on the same box:
//! * a ± b: coefficients added; R = R_a ± R_b plus the rounding of the sums.
//! * c·a for a point c: coefficients scaled; R = c·R_a plus rounding.
//! * a·b: the product P_a·P_b truncated at order K, with the dropped terms (degree > K)
//!   bounded by degree parts, Σ_{p+q>K} H_p(a)·H_q(b) with H_p the degree-p part of P and
//!   H_p(Δ) ∈ [−Σ⁻, Σ⁺] over the box (even monomials are non-negative); R adds
//!   P_a(X)·R_b + R_a·P_b(X) + R_a·R_b and the rounding of the inner products (γ_P·W_a·W_b,
//!   P the most products summed into one coefficient, W the weights of
//!   [`super::frame`]).
//! * a/b, √a, sin a, cos a: by the series of `taylor_model::series`.
//!
//! Constants (the graph's, and every value that does not depend on the box) carry no box and
//! a single coefficient, so that [`Domain::constant`] needs none. A result whose
//! coefficients are not finite (overflow) becomes the whole line: coefficients zero and
//! R = (−∞, ∞).
//!
//! The range over the box ([`TaylorModel::range`]) is exact for the univariate quadratic
//! parts c_l Δ_l + c_ll Δ_l² and bounds the other monomials by their ranges: the constant
//! plus R plus Σ_l range(c_l Δ_l + c_ll Δ_l²) plus the degree parts of the rest.

use super::frame::{gamma, inflate, rounding, ModelBox, UNDERFLOW, UNIT_ROUNDOFF};
use super::monomials::MAX_ORDER;
use crate::bounds::enclosure::extreme_eigenvalue::Enclosure;
use crate::expr::{Domain, Interval};
use std::ops::{Add, Div, Mul, Neg, Sub};

/// A Taylor model on a [`ModelBox`] (module documentation).
#[derive(Clone, Debug)]
pub struct TaylorModel<'b> {
    /// `None` for a constant, which then has one coefficient.
    frame: Option<&'b ModelBox<'b>>,
    coefficients: Vec<f64>,
    remainder: Interval,
}

/// The degree parts of a polynomial over its box: part p lies in \[−lower\[p\], upper\[p\]\]
/// (p ≥ 1), and `weight` ≥ Σ_α |c_α|·m_α (the constant included).
struct Spread {
    lower: [f64; MAX_ORDER + 1],
    upper: [f64; MAX_ORDER + 1],
    weight: f64,
}

impl Spread {
    /// The enclosure of degree part p.
    fn part(&self, p: usize) -> Interval {
        Interval {
            lo: -self.lower[p],
            hi: self.upper[p],
        }
    }
}

/// The smallest interval holding both.
fn hull(a: Interval, b: Interval) -> Interval {
    Interval {
        lo: a.lo.min(b.lo),
        hi: a.hi.max(b.hi),
    }
}

/// The exact range of aδ + bδ² over δ ∈ [−r, r], rounded outward: the values at both ends and,
/// when it may lie inside, at the vertex −a/(2b).
fn quadratic_range(a: f64, b: f64, r: f64) -> Interval {
    let (ia, ib) = (Interval::point(a), Interval::point(b));
    let at = |d: f64| {
        let d = Interval::point(d);
        ia * d + ib * d * d
    };
    let ends = hull(at(-r), at(r));
    // Generous test: a vertex outside the box only adds a value the box does not reach,
    // which keeps the hull an enclosure.
    if b != 0.0 && a.abs() <= 2.0 * b.abs() * r * (1.0 + 1e-9) {
        let vertex = -(ia * ia) / (Interval::point(4.0) * ib);
        hull(ends, vertex)
    } else {
        ends
    }
}

impl<'b> TaylorModel<'b> {
    /// A model of a value that does not vary over the box: any interval (a parameter, an
    /// enclosure of a rounded constant).
    pub fn constant(c: Interval) -> TaylorModel<'b> {
        let mid = if c.lo.is_finite() && c.hi.is_finite() {
            c.lo + (c.hi - c.lo) / 2.0
        } else {
            0.0
        };
        let offset = c - Interval::point(mid);
        TaylorModel {
            frame: None,
            coefficients: vec![mid],
            remainder: offset,
        }
    }

    /// The coordinate x_l = c_l + Δ_l of the box, exactly.
    ///
    /// # Panics
    /// If `l` is not a dimension of the box (a bug of the caller).
    pub fn variable(frame: &'b ModelBox<'b>, l: usize) -> TaylorModel<'b> {
        assert!(l < frame.monomials().dims(), "no dimension {l}");
        let mut coefficients = vec![0.0; frame.monomials().count()];
        coefficients[0] = frame.centre()[l];
        if frame.monomials().order() >= 1 {
            coefficients[1 + l] = 1.0;
        }
        let remainder = if frame.monomials().order() >= 1 {
            Interval::point(0.0)
        } else {
            // Order 0 keeps no Δ_l: the whole offset goes to the remainder.
            let r = frame.radius()[l];
            Interval { lo: -r, hi: r }
        };
        TaylorModel {
            frame: Some(frame),
            coefficients,
            remainder,
        }
    }

    /// The coefficients of P, by monomial (one coefficient for a constant).
    pub fn coefficients(&self) -> &[f64] {
        &self.coefficients
    }

    /// The remainder R.
    pub fn remainder(&self) -> Interval {
        self.remainder
    }

    /// P(x − c) at a point x of the box, in floating point (an estimate, not an enclosure).
    pub fn polynomial_at(&self, x: &[f64]) -> f64 {
        let Some(frame) = self.frame else {
            return self.coefficients[0];
        };
        let m = frame.monomials();
        let delta: Vec<f64> = x.iter().zip(frame.centre()).map(|(x, c)| x - c).collect();
        (0..m.count())
            .map(|k| {
                let power: f64 = m
                    .exponent(k)
                    .iter()
                    .zip(&delta)
                    .map(|(&e, d)| d.powi(e as i32))
                    .product();
                self.coefficients[k] * power
            })
            .sum()
    }

    /// A rigorous enclosure of the values over the box (module documentation).
    pub fn range(&self) -> Interval {
        let c0 = Interval::point(self.coefficients[0]) + self.remainder;
        let Some(frame) = self.frame else {
            return c0;
        };
        let m = frame.monomials();
        if m.order() == 0 {
            return c0;
        }
        let univariate = (0..m.dims()).fold(c0, |acc, l| {
            let square = m.square(l).map_or(0.0, |k| self.coefficients[k]);
            acc + quadratic_range(self.coefficients[1 + l], square, frame.radius()[l])
        });
        let rest = spread(frame, &self.coefficients, true);
        (2..=m.order()).fold(univariate, |acc, p| acc + rest.part(p))
    }

    /// How much each box dimension contributes to the polynomial's variation: Σ_α |c_α|·m_α
    /// shared among the variables of each monomial by their exponents (a heuristic for the
    /// side to split).
    pub fn lane_widths(&self) -> Vec<f64> {
        let Some(frame) = self.frame else {
            return Vec::new();
        };
        let m = frame.monomials();
        let mut widths = vec![0.0; m.dims()];
        for k in 1..m.count() {
            let e = m.exponent(k);
            let degree: u32 = e.iter().map(|&x| x as u32).sum();
            let share = self.coefficients[k].abs() * frame.magnitudes()[k] / degree as f64;
            for (w, &x) in widths.iter_mut().zip(e) {
                *w += share * x as f64;
            }
        }
        widths
    }

    /// `c·self` for a point `c`.
    pub fn scaled(mut self, c: f64) -> TaylorModel<'b> {
        let (magnitudes, tiny) = self.magnitudes();
        let mut sum = 0.0;
        for (x, m) in self.coefficients.iter_mut().zip(magnitudes) {
            sum += x.abs() * m;
            *x *= c;
        }
        // |c|·w ≤ max(|c|, 1)·w, a product that cannot underflow.
        let weight = Interval::up(c.abs().max(1.0) * inflate(sum, magnitudes.len()));
        let err = rounding(2.0 * UNIT_ROUNDOFF, weight, tiny);
        self.remainder = Interval::point(c) * self.remainder + err;
        self.settled()
    }

    /// `self + c·other` for a point `c`, in one pass.
    pub fn add_scaled(&self, c: f64, other: &TaylorModel<'b>) -> TaylorModel<'b> {
        if self.coefficients.len() != other.coefficients.len() {
            return self.clone() + other.clone().scaled(c);
        }
        let (magnitudes, tiny) = self.magnitudes();
        let mut sum = 0.0;
        let coefficients = self
            .coefficients
            .iter()
            .zip(&other.coefficients)
            .zip(magnitudes)
            .map(|((a, b), m)| {
                let cb = c * b;
                sum += (a.abs() + cb.abs()) * m;
                a + cb
            })
            .collect();
        // fl(a + fl(cb)) − (a + cb) ≤ (2u + u²)(|a| + |cb|) + η: 3u covers both roundings;
        // |cb| is the rounded product, within a factor 1 + u of the exact one.
        let weight = inflate(sum, 2 * magnitudes.len());
        let err = rounding(3.0 * UNIT_ROUNDOFF, weight, tiny);
        TaylorModel {
            frame: Self::frame_of(self, other),
            coefficients,
            remainder: self.remainder + Interval::point(c) * other.remainder + err,
        }
        .settled()
    }

    /// The order of the basis, `None` for a constant.
    pub(super) fn order(&self) -> Option<usize> {
        self.frame.map(|f| f.monomials().order())
    }

    /// The model less its constant coefficient (exact).
    pub(super) fn without_constant(mut self) -> TaylorModel<'b> {
        self.coefficients[0] = 0.0;
        self
    }

    /// The model with `r` added to its remainder.
    pub(super) fn plus_remainder(mut self, r: Interval) -> TaylorModel<'b> {
        self.remainder = self.remainder + r;
        self
    }

    /// The monomial magnitudes of the model's box (`[1]` for a constant) and its underflow
    /// allowance.
    fn magnitudes(&self) -> (&'b [f64], f64) {
        match self.frame {
            Some(f) => (f.magnitudes(), f.tiny()),
            None => (&[1.0], UNDERFLOW),
        }
    }

    /// The degree parts and weight of P (a constant is its own part 0).
    fn spread(&self) -> Spread {
        match self.frame {
            Some(f) => spread(f, &self.coefficients, false),
            None => Spread {
                lower: [0.0; MAX_ORDER + 1],
                upper: [0.0; MAX_ORDER + 1],
                weight: inflate(self.coefficients[0].abs(), 1),
            },
        }
    }

    /// P(X) ⊂ c_0 + Σ_p part p: the cheap range, from the spread.
    fn cheap_range(&self, s: &Spread) -> Interval {
        let order = self.frame.map_or(0, |f| f.monomials().order());
        (1..=order).fold(Interval::point(self.coefficients[0]), |acc, p| {
            acc + s.part(p)
        })
    }

    /// The box of a binary operation's result.
    ///
    /// # Panics
    /// If the operands live on different boxes (a bug of the caller).
    fn frame_of(a: &TaylorModel<'b>, b: &TaylorModel<'b>) -> Option<&'b ModelBox<'b>> {
        match (a.frame, b.frame) {
            (Some(x), Some(y)) => {
                assert!(std::ptr::eq(x, y), "Taylor models of different boxes");
                Some(x)
            }
            (x, y) => x.or(y),
        }
    }

    /// The model itself, or the whole line when a coefficient is not finite.
    fn settled(mut self) -> TaylorModel<'b> {
        if !self.coefficients.iter().all(|c| c.is_finite()) {
            self.coefficients.iter_mut().for_each(|c| *c = 0.0);
            self.remainder = Interval::ENTIRE;
        }
        self
    }

    /// `a·b` when `a` is a constant c + R_a: c·P_b + c·R_b + R_a·b(X).
    fn times_constant(a: &TaylorModel<'b>, b: TaylorModel<'b>) -> TaylorModel<'b> {
        let c = a.coefficients[0];
        let spread = b.spread();
        let b_range = b.cheap_range(&spread) + b.remainder;
        let r_a = a.remainder;
        let mut scaled = b.scaled(c);
        scaled.remainder = scaled.remainder + r_a * b_range;
        scaled.settled()
    }

    /// The truncated product of two models on a box (module documentation).
    fn product(
        a: &TaylorModel<'b>,
        b: &TaylorModel<'b>,
        frame: &'b ModelBox<'b>,
    ) -> TaylorModel<'b> {
        let m = frame.monomials();
        let order = m.order();
        let mut coefficients = vec![0.0; m.count()];
        for (i, &x) in a.coefficients.iter().enumerate() {
            if x == 0.0 {
                continue;
            }
            for (&k, &y) in m.product_row(i).iter().zip(&b.coefficients) {
                coefficients[k as usize] += x * y;
            }
        }
        let (sa, sb) = (a.spread(), b.spread());
        let mut dropped = Interval::point(0.0);
        for p in 1..=order {
            for q in (order + 1 - p)..=order {
                dropped = dropped + sa.part(p) * sb.part(q);
            }
        }
        let weights = Interval::point(sa.weight) * Interval::point(sb.weight);
        let err = rounding(gamma(m.max_splits()), weights.hi, frame.tiny());
        let (pa, pb) = (a.cheap_range(&sa), b.cheap_range(&sb));
        let remainder =
            dropped + err + pa * b.remainder + a.remainder * pb + a.remainder * b.remainder;
        TaylorModel {
            frame: Some(frame),
            coefficients,
            remainder,
        }
        .settled()
    }
}

/// The degree parts of the coefficients `c` on `frame`; with `univariate_apart`, without the
/// degree-1 monomials and the squares Δ_l² (which [`TaylorModel::range`] bounds exactly; the
/// weight then leaves them out too).
fn spread(frame: &ModelBox, c: &[f64], univariate_apart: bool) -> Spread {
    let m = frame.monomials();
    let magnitudes = frame.magnitudes();
    let n = m.count();
    let mut lower = [0.0; MAX_ORDER + 1];
    let mut upper = [0.0; MAX_ORDER + 1];
    let mut total = c[0].abs();
    for p in 1..=m.order() {
        let (mut negative, mut positive, mut symmetric) = (0.0, 0.0, 0.0);
        let mut any = false;
        for k in m.of_degree(p) {
            if c[k] == 0.0 || univariate_apart && (p == 1 || m.is_square(k)) {
                continue;
            }
            any = true;
            let t = c[k].abs() * magnitudes[k];
            if !m.is_even(k) {
                symmetric += t;
            } else if c[k] > 0.0 {
                positive += t;
            } else {
                negative += t;
            }
        }
        // A degree whose coefficients are all zero is exactly zero: nothing to round.
        if any {
            lower[p] = inflate(negative + symmetric, n);
            upper[p] = inflate(positive + symmetric, n);
            total += negative + positive + symmetric;
        }
    }
    Spread {
        lower,
        upper,
        weight: inflate(total, n),
    }
}

impl<'b> Add for TaylorModel<'b> {
    type Output = TaylorModel<'b>;
    fn add(self, o: TaylorModel<'b>) -> TaylorModel<'b> {
        let frame = Self::frame_of(&self, &o);
        let (mut long, short) = if self.coefficients.len() >= o.coefficients.len() {
            (self, o)
        } else {
            (o, self)
        };
        let (magnitudes, _) = long.magnitudes();
        let mut sum = 0.0;
        for ((x, y), m) in long
            .coefficients
            .iter_mut()
            .zip(&short.coefficients)
            .zip(magnitudes)
        {
            *x += y;
            sum += x.abs() * m;
        }
        // |fl(x + y) − (x + y)| ≤ u|x + y| ≤ 2u|fl(x + y)|; additions never underflow.
        let err = rounding(2.0 * UNIT_ROUNDOFF, inflate(sum, magnitudes.len()), 0.0);
        long.remainder = long.remainder + short.remainder + err;
        long.frame = frame;
        long.settled()
    }
}

impl<'b> Sub for TaylorModel<'b> {
    type Output = TaylorModel<'b>;
    fn sub(self, o: TaylorModel<'b>) -> TaylorModel<'b> {
        self + (-o)
    }
}

impl<'b> Neg for TaylorModel<'b> {
    type Output = TaylorModel<'b>;
    /// Exact: negation needs no rounding.
    fn neg(mut self) -> TaylorModel<'b> {
        self.coefficients.iter_mut().for_each(|c| *c = -*c);
        self.remainder = -self.remainder;
        self
    }
}

impl<'b> Mul for TaylorModel<'b> {
    type Output = TaylorModel<'b>;
    fn mul(self, o: TaylorModel<'b>) -> TaylorModel<'b> {
        match Self::frame_of(&self, &o) {
            Some(frame) if self.frame.is_some() && o.frame.is_some() => {
                Self::product(&self, &o, frame)
            }
            _ if self.frame.is_none() => Self::times_constant(&self, o),
            _ => Self::times_constant(&o, self),
        }
    }
}

impl<'b> Div for TaylorModel<'b> {
    type Output = TaylorModel<'b>;
    /// a · (1/b), with 1/b by its series; the whole line when b's range contains 0.
    fn div(self, o: TaylorModel<'b>) -> TaylorModel<'b> {
        Mul::mul(self, o.reciprocal())
    }
}

impl Domain for TaylorModel<'_> {
    fn constant(c: f64) -> Self {
        TaylorModel {
            frame: None,
            coefficients: vec![c],
            remainder: Interval::point(0.0),
        }
    }
    fn sqrt(self) -> Self {
        TaylorModel::sqrt(self)
    }
    fn sin(self) -> Self {
        TaylorModel::sin(self)
    }
    fn cos(self) -> Self {
        TaylorModel::cos(self)
    }
}

impl Enclosure for TaylorModel<'_> {
    fn zero_like(&self) -> Self {
        <TaylorModel as Domain>::constant(0.0)
    }
    fn add_scaled(&self, c: f64, other: &Self) -> Self {
        TaylorModel::add_scaled(self, c, other)
    }
    fn range(&self) -> Interval {
        TaylorModel::range(self)
    }
    fn lane_widths(&self) -> Vec<f64> {
        TaylorModel::lane_widths(self)
    }
}

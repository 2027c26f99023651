//! Second-order Taylor forms of functions of q over a box: the enclosure behind the
//! eigenvalue bounds of M, whose excess width is third order in the box.
//!
//! For f twice differentiable on the box X with centre c and Δ = x − c,
//!
//! ```text
//! f(x) ∈ f(c) + ∇f(c)·Δ + ½ Δᵀ H(X) Δ ,
//! ```
//!
//! where H(X) encloses the Hessian over X (Taylor's theorem with the Lagrange remainder at a point
//! of the segment [c, x] ⊂ X). The value and gradient at the centre are enclosures of point values
//! (widths of a few ulps), and only the Hessian is an interval over the box, of width O(w); so the
//! overestimation is O(w³), where a mean-value form's is O(w²). Linear combinations with point
//! coefficients (the congruence QᵀMQ of `bounds::enclosure::extreme_eigenvalue`) act on each part,
//! so the point parts cancel as they do in exact arithmetic: the first-order variation of a
//! Rayleigh quotient uᵀM(x)u is uᵀ∇M(c)u, not the sum of the entries' widths.

use crate::expr::Interval;

/// f(c), ∇f(c) and H(X) of one function over a box with `D` lanes.
#[derive(Clone, Copy, Debug)]
pub struct Taylor2<const D: usize> {
    pub centre: Interval,
    pub gradient: [Interval; D],
    pub hessian: [[Interval; D]; D],
}

impl<const D: usize> Taylor2<D> {
    /// The zero function.
    pub fn zero() -> Taylor2<D> {
        Taylor2 {
            centre: Interval::ZERO,
            gradient: [Interval::ZERO; D],
            hessian: [[Interval::ZERO; D]; D],
        }
    }

    /// `self + c·other` for a point `c`, part by part.
    pub fn add_scaled(&self, c: f64, other: &Taylor2<D>) -> Taylor2<D> {
        let k = Interval::point(c);
        Taylor2 {
            centre: self.centre + k * other.centre,
            gradient: std::array::from_fn(|l| self.gradient[l] + k * other.gradient[l]),
            hessian: std::array::from_fn(|a| {
                std::array::from_fn(|b| self.hessian[a][b] + k * other.hessian[a][b])
            }),
        }
    }

    /// The enclosure over the box whose half-widths (|Δ_l| ≤ radius_l) are `radius`:
    /// f(c) + Σ_l ∇_l f(c)·[−r_l, r_l] + ½ Σ_kl H_kl(X)·Δ_kΔ_l, with Δ_l² ∈ [0, r_l²] on the
    /// diagonal and Δ_kΔ_l ∈ [−r_k r_l, r_k r_l] off it.
    pub fn range(&self, radius: &[f64; D]) -> Interval {
        let r: [Interval; D] = radius.map(|x| Interval::new(-x, x));
        let linear = (0..D).fold(Interval::ZERO, |acc, l| acc + self.gradient[l] * r[l]);
        let quadratic = (0..D).fold(Interval::ZERO, |acc, a| {
            (0..D).fold(acc, |acc, b| {
                let product = if a == b {
                    let sq = Interval::point(radius[a]) * Interval::point(radius[a]);
                    Interval::new(0.0, sq.hi)
                } else {
                    r[a] * r[b]
                };
                acc + self.hessian[a][b] * product
            })
        });
        self.centre + linear + Interval::point(0.5) * quadratic
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// f(x, y) = cos(x)·sin(y) + x²: its exact Taylor parts at (0.3, −0.2) and a Hessian
    /// enclosure over the box by monotonicity of each term; the range contains sampled values
    /// and its excess shrinks like w³.
    fn form(c: [f64; 2], r: f64) -> Taylor2<2> {
        let (x, y) = (c[0], c[1]);
        let iv = |lo: f64, hi: f64| Interval::new(lo.min(hi), lo.max(hi));
        // Hessian entries over the box: −cos x sin y + 2, −sin x cos y, −cos x sin y. With
        // x, y near (0.3, −0.2) and r ≤ 0.1, bound each by its values at the box corners,
        // widened by the second-order variation r²·1 (all third derivatives are ≤ 1).
        let corners = |f: &dyn Fn(f64, f64) -> f64| {
            let vals = [(-r, -r), (-r, r), (r, -r), (r, r)].map(|(a, b)| f(x + a, y + b));
            let lo = vals.iter().copied().fold(f64::INFINITY, f64::min) - r * r;
            let hi = vals.iter().copied().fold(f64::NEG_INFINITY, f64::max) + r * r;
            iv(lo, hi)
        };
        let hxx = corners(&|x, y| -x.cos() * y.sin() + 2.0);
        let hxy = corners(&|x, y| -x.sin() * y.cos());
        let hyy = corners(&|x, y| -x.cos() * y.sin());
        Taylor2 {
            centre: Interval::point(x.cos() * y.sin() + x * x),
            gradient: [
                Interval::point(-x.sin() * y.sin() + 2.0 * x),
                Interval::point(x.cos() * y.cos()),
            ],
            hessian: [[hxx, hxy], [hxy, hyy]],
        }
    }

    #[test]
    fn range_contains_the_function_and_combines_linearly() {
        let c = [0.3, -0.2];
        let f = |x: f64, y: f64| x.cos() * y.sin() + x * x;
        for r in [0.1, 0.05] {
            let t = form(c, r);
            let range = t.range(&[r, r]);
            for i in 0..=20 {
                for j in 0..=20 {
                    let x = c[0] - r + 2.0 * r * i as f64 / 20.0;
                    let y = c[1] - r + 2.0 * r * j as f64 / 20.0;
                    assert!(range.contains(f(x, y)), "f({x}, {y}) outside {range:?}");
                }
            }
        }
        // 2f = f + 1·f encloses 2f(x, y).
        let t = form(c, 0.1);
        let double = t.add_scaled(1.0, &t).range(&[0.1, 0.1]);
        assert!(
            double.contains(2.0 * f(c[0] + 0.1, c[1] - 0.1)),
            "{double:?}"
        );
    }

    /// The point parts cancel in combinations, which interval slopes cannot do: f1 = x² + y
    /// and f2 = x² − y over [0.5, 0.7] × [−0.1, 0.1] have the exact difference 2y, whose
    /// Taylor form (point gradients, constant Hessians) is exactly [−0.2, 0.2], while the
    /// difference of the enclosures of f1 and f2 is wider by the range of x² twice.
    #[test]
    fn point_parts_cancel_in_combinations() {
        let c = [0.6, 0.0];
        let r = [0.1, 0.1];
        let two = Interval::point(2.0);
        let zero = Interval::point(0.0);
        let f = |sign: f64| Taylor2 {
            centre: Interval::point(0.36),
            gradient: [Interval::point(2.0 * c[0]), Interval::point(sign)],
            hessian: [[two, zero], [zero, zero]],
        };
        let d = f(1.0).add_scaled(-1.0, &f(-1.0)).range(&r);
        assert!(
            d.lo <= -0.2 && d.hi >= 0.2 && d.hi - d.lo <= 0.4 + 1e-12,
            "{d:?}"
        );
        let separate = f(1.0).range(&r) - f(-1.0).range(&r);
        assert!(separate.hi - separate.lo > 0.4 + 0.4, "{separate:?}");
    }
}

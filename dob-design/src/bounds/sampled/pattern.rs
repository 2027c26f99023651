//! Local refinement: coordinate pattern search with step halving inside a box, a
//! derivative-free method that suits objectives which are only piecewise smooth (a norm
//! switches singular value, a vertex choice switches).
//!
//! From x, each coordinate j is polled at x ± sⱼ eⱼ, clamped to the box so that optima on a
//! face are reached exactly; the first improvement is taken and polling goes on. When a whole
//! sweep improves nothing, every step is halved. Steps start at a quarter of the box width; the
//! last ones tried are [`FINAL_STEP`] of it.

/// Initial step, as a fraction of each coordinate's width.
const INITIAL_STEP: f64 = 0.25;

/// Final step, as a fraction of each coordinate's width w (2⁻¹⁶ ≈ 1.5e-5). No move by it
/// improves the result, so, per coordinate, the result is within about ½|f''|(2⁻¹⁶ w)² of a
/// smooth optimum's value, and within |f'|·2⁻¹⁶ w of an optimum at a kink.
const FINAL_STEP: f64 = 1.0 / (1u64 << 16) as f64;

/// Sweeps per step size at most. The previous step size has localised the optimum to within
/// a step or two in each coordinate, so a few sweeps suffice; the cap only bounds a long creep
/// along a ridge.
const MAX_SWEEPS: usize = 32;

/// Maximises `score` over the box [lo, hi] from `start` = (score, x); returns the best
/// (score, x) found, never worse than `start`.
pub(super) fn maximise(
    start: (f64, Vec<f64>),
    lo: &[f64],
    hi: &[f64],
    score: impl Fn(&[f64]) -> f64,
) -> (f64, Vec<f64>) {
    let (mut best, mut x) = start;
    let width: Vec<f64> = lo.iter().zip(hi).map(|(l, h)| h - l).collect();
    let mut fraction = INITIAL_STEP;
    while fraction >= FINAL_STEP {
        for _ in 0..MAX_SWEEPS {
            let mut improved = false;
            for j in 0..x.len() {
                for direction in [1.0, -1.0] {
                    let moved = (x[j] + direction * fraction * width[j]).clamp(lo[j], hi[j]);
                    if moved == x[j] {
                        continue;
                    }
                    let mut y = x.clone();
                    y[j] = moved;
                    let s = score(&y);
                    if s > best {
                        (best, x) = (s, y);
                        improved = true;
                        break;
                    }
                }
            }
            if !improved {
                break;
            }
        }
        fraction *= 0.5;
    }
    (best, x)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A concave quadratic with its maximum inside the box is found to the final step's
    /// accuracy: |x − x*| ≤ 2⁻²⁰ w per coordinate for this separable function.
    #[test]
    fn finds_an_interior_maximum() {
        let f = |x: &[f64]| -(x[0] - 0.3).powi(2) - 4.0 * (x[1] + 1.7).powi(2);
        let start = vec![-1.0, 1.0];
        let (s, x) = maximise((f(&start), start), &[-2.0, -2.0], &[2.0, 2.0], f);
        let tol = 4.0 * FINAL_STEP;
        assert!(
            (x[0] - 0.3).abs() <= tol && (x[1] + 1.7).abs() <= tol,
            "{x:?}"
        );
        assert!(s <= 0.0);
    }

    /// A maximum outside the box is found on the face, exactly (clamping reaches the bound).
    #[test]
    fn reaches_the_face_of_the_box() {
        let f = |x: &[f64]| x[0] - (x[1] - 0.5).powi(2);
        let start = vec![0.0, 0.0];
        let (_, x) = maximise((f(&start), start), &[-1.0, -1.0], &[1.0, 1.0], f);
        assert_eq!(x[0], 1.0);
        assert!((x[1] - 0.5).abs() <= 2.0 * FINAL_STEP);
    }

    /// The result is never worse than the start, even when nothing improves it.
    #[test]
    fn keeps_the_start_when_nothing_is_better() {
        let f = |x: &[f64]| -x[0].abs();
        let (s, x) = maximise((0.0, vec![0.0]), &[-1.0], &[1.0], f);
        assert_eq!((s, x), (0.0, vec![0.0]));
    }
}

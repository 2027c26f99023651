//! How one joint's constant observer map of controller.md §7 passes bounded inputs on to the
//! estimation error.
//!
//! Per joint, x_k = (e_k, f_k) obeys x_{k+1} = Φ x_k + Σ_c d_c u_{c,k} with
//! Φ = [[1 − h a, h], [−h b, 1]] and input directions d_c. For any inputs with |u_{c,k}| ≤ ū_c,
//!
//! ```text
//! |e_k| ≤ |[1 0] Φ^k x_0| + Σ_c g_c ū_c,     g_c = Σ_{j≥0} |[1 0] Φ^j d_c|
//! ```
//!
//! (the ℓ1 norm of the impulse response to e bounds the forced part at every k, not only in
//! the limit), and |[1 0]Φ^k x_0| ≤ P_τ |e_0| + P_η |f_0| with the peaks P_τ = max_k |Φ^k_11|,
//! P_η = max_k |Φ^k_12|.
//!
//! Everything is computed in outward-rounded interval arithmetic: the powers Φ^k up to the
//! first N with r = ‖DΦ^N D⁻¹‖∞ ≤ [`TAIL`], then the tail, in the norm ‖D·‖∞ with
//! D = diag(1, w), w = 1/max(a/2, √b), which weighs e and f alike (at b = a²/4 the double
//! eigenvector is (1, a/2)). Writing k = mN + j (j < N), ‖DΦ^k d‖∞ ≤ r^m ‖DΦ^j d‖∞ and
//! (Φ^k d)_1 = (DΦ^k d)_1, so Σ_{k≥N} |[1 0]Φ^k d| ≤ r/(1 − r) · Σ_{j<N} ‖DΦ^j d‖∞ and, for the
//! peaks, |Φ^k_11| ≤ r·P and |Φ^k_12| ≤ w·r·P when k ≥ N, P = max_{j<N} ‖DΦ^jD⁻¹‖∞. The
//! interval widths grow like the powers of |Φ| (whose spectral radius exceeds 1), so the tail
//! is kept moderate; a map whose powers do not reach it within [`MAX_STEPS`] (spectral radius
//! 1 or more, or too close to it) has infinite gains.

use crate::expr::Interval;

/// The norm ‖Φ^N‖∞ at which the sums stop.
pub const TAIL: f64 = 1e-5;

/// The most powers of Φ formed.
pub const MAX_STEPS: usize = 1_000_000;

/// The gains and peaks of one joint's map (module documentation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Response {
    /// g for d = (a, b): the remainders Δ of §7, which enter as A Δ and B Δ.
    pub remainder: f64,
    /// g for d = (1, 0): inputs of the e equation (the coupling h(γ/α) z2).
    pub first: f64,
    /// g for d = (0, 1): inputs of the f equation (the change of τ̇d).
    pub second: f64,
    /// P_τ = max_k |Φ^k_11|: the start's τ̃d(0) = τd(0).
    pub peak_disturbance: f64,
    /// P_η = max_k |Φ^k_12|: the start's η̃(0) = τ̇d(0).
    pub peak_rate: f64,
}

type M2 = [[Interval; 2]; 2];

fn mul(x: &M2, y: &M2) -> M2 {
    std::array::from_fn(|i| std::array::from_fn(|j| x[i][0] * y[0][j] + x[i][1] * y[1][j]))
}

fn mag(x: Interval) -> Interval {
    Interval::point(x.lo.abs().max(x.hi.abs()))
}

/// ‖D X D⁻¹‖∞ for D = diag(1, w), from above.
fn row_norm(x: &M2, w: Interval) -> f64 {
    let first = mag(x[0][0]) + mag(x[0][1]) / w;
    let second = mag(x[1][0]) * w + mag(x[1][1]);
    first.hi.max(second.hi)
}

/// The response of the map of a joint with rates `a` (s⁻¹), `b` (s⁻²) at period `h`.
pub fn response(h: f64, a: f64, b: f64) -> Response {
    let p = Interval::point;
    let phi: M2 = [[p(1.0) - p(h) * p(a), p(h)], [p(0.0) - p(h) * p(b), p(1.0)]];
    let directions = [[p(a), p(b)], [p(1.0), p(0.0)], [p(0.0), p(1.0)]];
    let w = p(1.0) / p((a / 2.0).max(b.sqrt()).max(f64::MIN_POSITIVE));
    let infinite = Response {
        remainder: f64::INFINITY,
        first: f64::INFINITY,
        second: f64::INFINITY,
        peak_disturbance: f64::INFINITY,
        peak_rate: f64::INFINITY,
    };
    // Running sums over j < N: Σ|[1 0]Φ^j d|, Σ‖Φ^j d‖∞ per direction; the peaks and
    // max ‖Φ^j‖∞.
    let mut first_row = [p(0.0); 3];
    let mut whole = [p(0.0); 3];
    let (mut peak_disturbance, mut peak_rate, mut largest) = (0.0f64, 0.0f64, 0.0f64);
    let mut power: M2 = [[p(1.0), p(0.0)], [p(0.0), p(1.0)]];
    for _ in 0..MAX_STEPS {
        for (c, d) in directions.iter().enumerate() {
            let y = [
                power[0][0] * d[0] + power[0][1] * d[1],
                power[1][0] * d[0] + power[1][1] * d[1],
            ];
            first_row[c] = first_row[c] + mag(y[0]);
            whole[c] = whole[c] + p(mag(y[0]).hi.max((mag(y[1]) * w).hi));
        }
        peak_disturbance = peak_disturbance.max(mag(power[0][0]).hi);
        peak_rate = peak_rate.max(mag(power[0][1]).hi);
        largest = largest.max(row_norm(&power, w));
        power = mul(&power, &phi);
        let r = row_norm(&power, w);
        if !r.is_finite() {
            return infinite;
        }
        if r <= TAIL {
            let tail = p(r) / (p(1.0) - p(r));
            let gain = |c: usize| (first_row[c] + tail * whole[c]).hi;
            let beyond = p(r) * p(largest);
            return Response {
                remainder: gain(0),
                first: gain(1),
                second: gain(2),
                peak_disturbance: peak_disturbance.max(beyond.hi),
                peak_rate: peak_rate.max((w * beyond).hi),
            };
        }
    }
    infinite
}

//! The numbers of `summary.json`: per controller, tracking and estimation errors after the
//! settling time, the torque's change from one period to the next (the torque noise the
//! controller makes of sensor noise), peak torques, saturation, and whether the state left the
//! certified region R.

use std::f64::consts::PI;

use serde::Serialize;

use super::run::{Run, Sample};
use crate::controller::EffortLimits;
use crate::region::{JointRange, Region};

/// One controller's line of `summary.json` (the keys are a contract).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ControllerSummary {
    pub name: String,
    /// RMS over the samples with t ≥ settle of ‖q − q_d‖₂ (rad and m mixed).
    pub rms_error: f64,
    /// Largest ‖q − q_d‖₂ with t ≥ settle.
    pub max_error: f64,
    /// ‖q − q_d‖₂ at the last sample.
    pub final_error: f64,
    /// RMS over the samples with t ≥ settle that have an estimate (a faulted step has none) of
    /// ‖τd − τ̂d‖₂; `None` (null) for a controller without an observer.
    pub rms_estimation_error: Option<f64>,
    /// The torque noise: RMS over the samples with t ≥ settle (and a previous sample) of
    /// ‖τ_k − τ_{k−1}‖₂, the applied torque's change over one period (N·m and N mixed);
    /// [`rms_torque_increment`].
    pub rms_torque_increment: f64,
    /// max |τ| per joint over the whole run.
    pub peak_torque: Vec<f64>,
    /// The fraction of steps at which some joint's torque sat at its effort limit.
    pub saturated_fraction: f64,
    /// Whether some sample's state (continuous joints' angles wrapped into [−π, π]) lies
    /// outside R.
    pub left_region: bool,
    /// When the plant's state stopped being finite (`None`: it did not).
    pub diverged_at: Option<f64>,
}

fn norm(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

fn rms(values: impl Iterator<Item = f64>) -> f64 {
    let (sum, count) = values.fold((0.0, 0usize), |(s, c), v| (s + v * v, c + 1));
    (sum / count as f64).sqrt()
}

/// q with every full-turn joint's angle wrapped into [−π, π].
fn wrapped(q: &[f64], region: &Region) -> Vec<f64> {
    q.iter()
        .zip(region.joints())
        .map(|(&x, joint)| match joint.range() {
            JointRange::FullTurn => x - 2.0 * PI * ((x + PI) / (2.0 * PI)).floor(),
            JointRange::Limited { .. } => x,
        })
        .collect()
}

/// RMS over the samples with t ≥ `settle` that have a predecessor of ‖τ_k − τ_{k−1}‖₂ (NaN
/// when there is none). A torque that follows a smooth signal changes by about h‖τ̇‖ per period
/// h; sensor noise that the controller passes to its torque as white noise of standard
/// deviation σᵢ on joint i adds 2Σσᵢ² to the mean square, since the noise of two samples is
/// independent. So at 1 kHz this is the torque noise the controller makes, over a floor that
/// the same run without sensor noise measures.
pub fn rms_torque_increment(samples: &[Sample], settle: f64) -> f64 {
    rms(samples
        .windows(2)
        .filter(|pair| pair[1].t >= settle)
        .map(|pair| norm(&pair[1].tau, &pair[0].tau)))
}

/// The summary of `run` of the controller `name`, counting errors from `settle` on.
pub fn summarize(
    name: &str,
    run: &Run,
    settle: f64,
    region: &Region,
    effort: &EffortLimits,
) -> ControllerSummary {
    let samples = &run.samples;
    let settled = || samples.iter().filter(|s| s.t >= settle);
    let error = |s: &Sample| norm(&s.q, &s.q_ref);
    let n = effort.limits().len();
    let saturated = samples
        .iter()
        .filter(|s| {
            s.tau
                .iter()
                .zip(effort.limits())
                .any(|(t, limit)| limit.is_some_and(|e| t.abs() >= e))
        })
        .count();
    ControllerSummary {
        name: name.to_string(),
        rms_error: rms(settled().map(error)),
        max_error: settled().map(error).fold(f64::NAN, f64::max),
        final_error: samples.last().map_or(f64::NAN, error),
        rms_estimation_error: samples.iter().any(|s| s.tau_d_hat.is_some()).then(|| {
            rms(settled().filter_map(|s| s.tau_d_hat.as_ref().map(|hat| norm(&s.tau_d, hat))))
        }),
        rms_torque_increment: rms_torque_increment(samples, settle),
        peak_torque: (0..n)
            .map(|i| samples.iter().map(|s| s.tau[i].abs()).fold(0.0, f64::max))
            .collect(),
        saturated_fraction: saturated as f64 / samples.len().max(1) as f64,
        left_region: samples
            .iter()
            .any(|s| !region.contains(&wrapped(&s.q, region), &s.qd)),
        diverged_at: run.diverged_at,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(t: f64, tau: Vec<f64>) -> Sample {
        let n = tau.len();
        Sample {
            t,
            q: vec![0.0; n],
            q_ref: vec![0.0; n],
            qd: vec![0.0; n],
            tau,
            tau_d: vec![0.0; n],
            tau_d_hat: None,
        }
    }

    #[test]
    fn torque_increment_counts_the_periods_after_settle() {
        // τ = (0, 0) at t = 0, (0.5, 0) at 0.5, then (1, 0) ± (3, 4) alternating at 1, 1.5, 2,
        // 2.5. With settle = 1 the increments counted end at t ≥ 1: ‖(3.5, 4)‖ (from the last
        // sample before settle to the first after it), then ‖2·(3, 4)‖ = 10 three times.
        let mut samples = vec![sample(0.0, vec![0.0, 0.0]), sample(0.5, vec![0.5, 0.0])];
        for (k, sign) in [1.0, -1.0, 1.0, -1.0].into_iter().enumerate() {
            samples.push(sample(
                1.0 + 0.5 * k as f64,
                vec![1.0 + 3.0 * sign, 4.0 * sign],
            ));
        }
        let first = ((3.5f64).powi(2) + 16.0).sqrt();
        let expected = ((first * first + 3.0 * 100.0) / 4.0).sqrt();
        let got = rms_torque_increment(&samples, 1.0);
        assert!(
            (got - expected).abs() <= 1e-12 * expected,
            "{got} vs {expected}"
        );
        // From t = 0 on the first sample has no predecessor: five increments.
        let all = ((0.25 + first * first + 300.0) / 5.0).sqrt();
        let got = rms_torque_increment(&samples, 0.0);
        assert!((got - all).abs() <= 1e-12 * all, "{got} vs {all}");
        // Nothing after settle: no increment.
        assert!(rms_torque_increment(&samples, 5.0).is_nan());
    }

    #[test]
    fn white_torque_noise_gives_its_increment() {
        // Independent ±σ (a random sign each sample) on two joints: E‖Δτ‖² = 2·(σ1² + σ2²).
        let (s1, s2) = (0.3, 0.4);
        let mut rng = crate::sampling::SplitMix64::new(7);
        let samples: Vec<Sample> = (0..200_000)
            .map(|k| {
                let sign = |u: f64| if u < 0.5 { -1.0 } else { 1.0 };
                sample(
                    k as f64 * 1e-3,
                    vec![s1 * sign(rng.unit()), s2 * sign(rng.unit())],
                )
            })
            .collect();
        let expected = (2.0 * (s1 * s1 + s2 * s2)).sqrt();
        let got = rms_torque_increment(&samples, 0.0);
        // 2e5 independent increments: the relative standard error of the mean square is
        // about 1/√2e5 ≈ 2e-3 (times a factor of order one); 2 % is ten of those.
        assert!((got / expected - 1.0).abs() <= 0.02, "{got} vs {expected}");
    }
}

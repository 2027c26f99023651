//! The numbers of `summary.json`: per controller, tracking and estimation errors after the
//! settling time, peak torques, saturation, and whether the state left the certified region R.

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

//! The sampled-data checks of controller.md §7, at sampled states of R: estimates, which can
//! refute a certificate but never prove one.
//!
//! * **Gain–period products.** Every continuous-time mode of the loop must be slow against the
//!   period: h·max(λmax(Λ), λmax(M⁻¹K1), λmax(M⁻¹αL), √λmax(M⁻¹K2)) ≤ ½ at each state (the
//!   generalised eigenvalues of the gains against the inertia M(q) are the mode rates).
//! * **Stability of the discretised loop.** The spectral radius of the linearised one-step map
//!   of the reference controller's discretisation ([`crate::controller::one_step_map`]) must be
//!   below 1. The map freezes M and C for one period; a frozen model keeps M constant, so it
//!   must drop the symmetric part ½Ṁ of C, which the variation of M compensates in the real
//!   loop (the skew property of §1, xᵀ(½Ṁ − C)x = 0); the skew part ½(C − Cᵀ), which exchanges
//!   energy between joints, is kept.

use super::condition::{Condition, ConditionName, Evidence, Relation};
use crate::controller::{one_step_map, spectral_radius, Gains, Observer};
use crate::rbd;
use crate::region::Region;
use crate::robot::Robot;
use nalgebra::DMatrix;

/// One sampled state with its frozen dynamics.
#[derive(Clone, Debug)]
pub struct SampledState {
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    /// M(q).
    pub mass: DMatrix<f64>,
    /// C(q, q̇).
    pub coriolis: DMatrix<f64>,
}

impl SampledState {
    /// The state (q, q̇) with M and C from the numeric reference (independent of the closed
    /// forms).
    pub fn at(robot: &Robot, q: Vec<f64>, qd: Vec<f64>) -> SampledState {
        SampledState {
            mass: rbd::mass_matrix(robot, &q),
            coriolis: rbd::coriolis_matrix(robot, &q, &qd),
            q,
            qd,
        }
    }

    /// `count` sampled positions of `region`, each at two corners of the velocity box (all
    /// speeds at their limit, with equal and with alternating signs): the states of the §7
    /// checks.
    pub fn sample(robot: &Robot, region: &Region, count: usize) -> Vec<SampledState> {
        let v: Vec<f64> = region.joints().iter().map(|j| j.qd_max()).collect();
        let alternating: Vec<f64> = v
            .iter()
            .enumerate()
            .map(|(i, x)| if i % 2 == 0 { *x } else { -x })
            .collect();
        region
            .sample_positions(count, SAMPLE_SEED)
            .into_iter()
            .flat_map(|q| [(q.clone(), v.clone()), (q, alternating.clone())])
            .map(|(q, qd)| SampledState::at(robot, q, qd))
            .collect()
    }
}

/// The seed of the sampled states (fixed: certificates are deterministic).
const SAMPLE_SEED: u64 = 0x5d0b;

/// The largest generalised eigenvalue of (K, M): λmax(M⁻¹K) for symmetric K, M ≻ 0.
fn generalised_max(k: &DMatrix<f64>, m: &DMatrix<f64>) -> f64 {
    let Some(chol) = m.clone().cholesky() else {
        return f64::INFINITY;
    };
    let l_inv = chol
        .l()
        .try_inverse()
        .unwrap_or_else(|| m.clone() * f64::NAN);
    let s = &l_inv * k * l_inv.transpose();
    let s = (&s + s.transpose()) * 0.5;
    s.symmetric_eigenvalues().max()
}

/// h times the fastest mode at one state.
fn fastest_mode(gains: &Gains, m: &DMatrix<f64>) -> f64 {
    let al = gains.l() * gains.alpha();
    [
        gains.lambda().symmetric_eigenvalues().max(),
        generalised_max(gains.k1(), m),
        generalised_max(&al, m),
        generalised_max(gains.k2(), m).max(0.0).sqrt(),
    ]
    .into_iter()
    .fold(0.0, f64::max)
}

/// The two conditions over `states` for period `h` (the two-stage observer).
pub fn sampled_data_conditions(gains: &Gains, h: f64, states: &[SampledState]) -> Vec<Condition> {
    let products = states
        .iter()
        .map(|s| h * fastest_mode(gains, &s.mass))
        .fold(0.0, f64::max);
    let radius = states
        .iter()
        .map(|s| {
            let skew = (&s.coriolis - s.coriolis.transpose()) * 0.5;
            one_step_map(&s.mass, &skew, gains, Observer::TwoStage, h)
                .and_then(|map| spectral_radius(&map))
                .unwrap_or(f64::INFINITY)
        })
        .fold(0.0, f64::max);
    vec![
        Condition::new(
            ConditionName::GainPeriod,
            products,
            Relation::Below,
            0.5,
            Evidence::Sampled,
        ),
        Condition::new(
            ConditionName::SampledDataStability,
            radius,
            Relation::Below,
            1.0,
            Evidence::Sampled,
        ),
    ]
}

//! The certificate: whether given gains provably make the controller of controller.md §2–§4
//! track on the region R, by the conditions of §5 (`paper`) or §6b (`weighted`), with the
//! bounds of [`crate::bounds`], and how far (r0, the decay rate).
//!
//! It is independent of the synthesis: everything is recomputed from the gains, the robot's
//! closed forms, the certified bounds of R and the rate. Each structure implements
//! [`Conditions`]; the sampled-data checks of §7 (`sampled_data`) are shared.
//!
//! *What PASS means.* `holds` is true only when every certified condition holds, r0 > 0, and
//! no sampled check fails. The sampled-data checks evaluate the discretised loop at sampled
//! states only: they are estimates and say so ([`Evidence::Sampled`]); they can refute a
//! certificate, never prove one.
//!
//! *The decay rate.* For a ramp disturbance (τ̈d = 0) V̇ contains no η̃ term (the cross terms of
//! §5 and §6b cancel), so no exponential rate of V itself follows. What the conditions give is
//! V̇ ≤ −2ρ·V₀, with V₀ = V − ½αη̃ᵀK2⁻¹η̃ the part of V in z1, z2 and τ̃d; η̃ decays through its
//! coupling into τ̃d. ρ is reported in that sense.

mod attraction;
mod condition;
mod paper;
mod sampled_data;
mod weighted;

pub use attraction::{attraction, eigen_range, lyapunov_range, Attraction, LyapunovRange};
pub use condition::{Condition, ConditionName, Evidence, Relation};
pub use sampled_data::{
    fastest_mode, fastest_search, largest_radius, sampled_data_conditions, GainPeriod,
    SampledState, GAIN_PERIOD_LIMIT,
};
pub use weighted::{observer_terms, ObserverTerms};

use crate::bounds::certified::RegionBounds;
use crate::bounds::forms::BoundForms;
use crate::controller::{Gains, Structure};
use crate::region::Region;
use crate::robot::Robot;

/// How hard the certificate works on the conditions that need a search of R.
#[derive(Clone, Copy, Debug)]
pub struct CertificateSettings {
    /// Box evaluations for the search of the weighted observer condition: a count, never a
    /// time, so that whether a certificate holds does not depend on the machine's speed.
    pub budget: usize,
}

impl Default for CertificateSettings {
    /// 30 000 boxes.
    fn default() -> CertificateSettings {
        CertificateSettings { budget: 30_000 }
    }
}

/// What a structure's conditions need.
pub struct Inputs<'a> {
    /// For the sampled checks of §7, which evaluate M and C with the numeric reference.
    pub robot: &'a Robot,
    pub gains: &'a Gains,
    pub bounds: &'a RegionBounds,
    pub forms: &'a BoundForms,
    pub region: &'a Region,
    pub settings: &'a CertificateSettings,
}

/// The conditions of one structure and the decay rate they give.
pub trait Conditions {
    /// The structure's conditions, certified from the bounds.
    fn conditions(&self, inputs: &Inputs) -> Vec<Condition>;
    /// ρ with V̇ ≤ −2ρV₀ (module documentation) when the conditions hold, else 0.
    fn decay_rate(&self, inputs: &Inputs, conditions: &[Condition]) -> f64;
}

/// The outcome for one set of gains.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Certificate {
    pub holds: bool,
    /// ρ: V̇ ≤ −2ρV₀ (module documentation).
    pub decay_rate: f64,
    /// Every start with ‖(z1, z2, τ̃d, η̃)(0)‖ ≤ r0 stays in R.
    pub r0: f64,
    pub conditions: Vec<Condition>,
    pub lyapunov: LyapunovRange,
    pub attraction: Attraction,
    /// λ1, λ2, λ3 of (27a–c), for the paper structure.
    pub lambdas: Option<[f64; 3]>,
    /// How many sampled states the §7 checks saw (the fixed ones and the two corners of the
    /// fastest position found).
    pub sampled_states: usize,
}

/// Checks `gains` on `region` with the certified `bounds` and the closed forms `forms`, at the
/// controller rate `rate_hz`, with the sampled-data checks at `states`.
pub fn certify(inputs: &Inputs, rate_hz: f64, states: &[SampledState]) -> Certificate {
    let structure: &dyn Conditions = match inputs.gains.structure() {
        Structure::Paper => &paper::Paper,
        Structure::Weighted => &weighted::Weighted,
    };
    let mut conditions = structure.conditions(inputs);
    let lyapunov = lyapunov_range(
        inputs.gains,
        inputs.bounds.m_eig_min.certified,
        inputs.bounds.m_eig_max.certified,
    );
    let attraction = attraction(lyapunov, inputs.region, inputs.gains);
    conditions.push(Condition::new(
        ConditionName::RegionOfAttraction,
        attraction.r0,
        Relation::Above,
        0.0,
        Evidence::Certified,
    ));
    let (sampled_data, sampled_states) = sampled_data_conditions(
        inputs.robot,
        inputs.region,
        inputs.gains,
        1.0 / rate_hz,
        states,
    );
    conditions.extend(sampled_data);
    let holds = conditions.iter().all(|c| c.holds);
    let decay_rate = structure.decay_rate(inputs, &conditions);
    let lambdas = match inputs.gains.structure() {
        Structure::Paper => Some(paper::lambdas(inputs)),
        Structure::Weighted => None,
    };
    Certificate {
        holds,
        decay_rate,
        r0: attraction.r0,
        conditions,
        lyapunov,
        attraction,
        lambdas,
        sampled_states,
    }
}

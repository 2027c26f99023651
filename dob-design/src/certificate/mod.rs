//! The certificate: whether given gains provably make the controller of controller.md §2–§4
//! track on the region R, by the conditions of §5 (`paper`), §6b (`weighted`) or §6c and §7
//! (`momentum`), with the bounds of [`crate::bounds`], and how far (r0, the decay rate).
//!
//! It is independent of the synthesis: everything is recomputed from the gains, the robot's
//! closed forms, the certified bounds of R and the rate. Each structure's certificate implements
//! [`Conditions`] for its own gains; [`certify`] is given the structure's
//! [`StructureCertificate`] (`design::structure` implements it once per structure), and the
//! sampled-data check of §7 (`sampled_data`) is shared.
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
pub(crate) mod momentum;
pub(crate) mod paper;
mod sampled_data;
pub(crate) mod weighted;

pub use attraction::{attraction, lyapunov_range, Attraction, LyapunovRange};
pub use momentum::remainder::{
    sampling_remainder, DisturbanceBounds, EnergyRate, Limitation, RemainderStarts,
    SamplingRemainder,
};
pub use momentum::{
    observer_map_radius, response, Coverage, EffortCheck, EffortVerdict, Response, MAP_MARGIN,
};
pub use sampled_data::sampled_data_conditions;

use crate::bounds::certified::RegionBounds;
use crate::bounds::subtrees::{SubtreeBlocks, WholeForms};
use crate::condition::{Condition, ConditionName, Evidence, Relation};
use crate::controller::{Gains, MomentumGains, ObserverGains};
use crate::region::Region;
use crate::robot::Robot;
use crate::sampled_data::SampledState;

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

/// What a structure's conditions need: the gains `G` of its own shape ([`Gains`] where any
/// structure's will do).
pub struct Inputs<'a, G = Gains> {
    /// For the sampled checks of §7, which evaluate M and C with the numeric reference.
    pub robot: &'a Robot,
    pub gains: &'a G,
    pub bounds: &'a RegionBounds,
    /// The whole robot's closed forms of the bounds, and of the rates for the effort check
    /// and the sampling remainders (momentum).
    pub whole: &'a WholeForms,
    /// The independent subtrees with their own closed forms, which the momentum certificate's
    /// effort check and energy-metric rates bound block by block ([`crate::bounds::subtrees`]);
    /// `None` when the robot is one part.
    pub blocks: Option<&'a SubtreeBlocks>,
    pub region: &'a Region,
    pub settings: &'a CertificateSettings,
}

impl<'a, G> Inputs<'a, G> {
    /// The same inputs with the gains `gains` (of one structure's shape).
    fn with<H>(&self, gains: &'a H) -> Inputs<'a, H> {
        Inputs {
            robot: self.robot,
            gains,
            bounds: self.bounds,
            whole: self.whole,
            blocks: self.blocks,
            region: self.region,
            settings: self.settings,
        }
    }
}

impl<'a> Inputs<'a> {
    /// The inputs with the gains of the observer shape, for the certificate of a structure of
    /// that shape: the gains of a structure have its shape by construction ([`Gains`]).
    pub(crate) fn observer(&self) -> Inputs<'a, ObserverGains> {
        match self.gains {
            Gains::Observer(g) => self.with(g),
            Gains::Momentum(_) => unreachable!("gains of the observer shape"),
        }
    }

    /// The inputs with the gains of the momentum shape (as [`Inputs::observer`]).
    pub(crate) fn momentum(&self) -> Inputs<'a, MomentumGains> {
        match self.gains {
            Gains::Momentum(g) => self.with(g),
            Gains::Observer(_) => unreachable!("gains of the momentum shape"),
        }
    }
}

/// The conditions of one structure, for its gains `G`, and the decay rate they give.
pub trait Conditions<G> {
    /// The structure's conditions, certified from the bounds, at the sample period `h`.
    fn conditions(&self, inputs: &Inputs<G>, h: f64) -> Vec<Condition>;
    /// ρ with V̇ ≤ −2ρV₀ (module documentation) when the conditions hold, else 0.
    fn decay_rate(&self, inputs: &Inputs<G>, conditions: &[Condition]) -> f64;
}

/// A structure's certificate, for gains of any shape: the conditions, the decay rate and the
/// λ1–λ3 of (27a–c). Implemented once per structure (`design::structure`), each delegating to
/// its [`Conditions`] in this module; [`certify`] adds what every structure shares.
pub trait StructureCertificate: Sync {
    /// Its conditions, certified from the bounds, at the sample period `h`, for gains of its
    /// shape.
    fn conditions(&self, inputs: &Inputs, h: f64) -> Vec<Condition>;

    /// ρ with V̇ ≤ −2ρV₀ (module documentation) when the `conditions` hold, else 0.
    fn decay_rate(&self, inputs: &Inputs, conditions: &[Condition]) -> f64;

    /// λ1, λ2, λ3 of (27a–c), where its certificate has them (the paper's; none by default).
    fn lambdas(&self, _inputs: &Inputs) -> Option<[f64; 3]> {
        None
    }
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
    /// The largest starts that stay in R, in physical units, for the momentum structure (§6c).
    pub coverage: Option<Coverage>,
    /// How many sampled states the §7 checks saw (the fixed ones and the two corners of the
    /// fastest position found).
    pub sampled_states: usize,
    /// The torque the reference envelope needs, certified over R, against the effort limits,
    /// for the momentum structure: beside the conditions, not among them (`holds` does not
    /// read it; the coverage says whether the no-saturation assumption is proven).
    pub effort: Option<EffortCheck>,
    /// The sampling remainders of §7 and the ultimate bounds they imply, for the momentum
    /// structure: reported beside the conditions, not among them.
    pub remainder: Option<SamplingRemainder>,
}

/// The momentum certificate's share of the budget for the effort check: 1/`EFFORT_SHARE`.
const EFFORT_SHARE: usize = 20;

/// The momentum certificate's share of the budget for each search of the sampling remainders:
/// 1/`REMAINDER_SHARE` (two searches a round).
const REMAINDER_SHARE: usize =
    4 * (momentum::remainder::UP_ROUNDS + momentum::remainder::DOWN_ROUNDS + 1);

/// Checks `gains` on `region` with the certified `bounds` and the closed forms `forms`, at the
/// controller rate `rate_hz`, with the conditions of `structure` (the gains' own) and the
/// sampled-data checks at `states`.
pub fn certify(
    inputs: &Inputs,
    structure: &dyn StructureCertificate,
    rate_hz: f64,
    states: &[SampledState],
) -> Certificate {
    let h = 1.0 / rate_hz;
    let budget = inputs.settings.budget;
    let mut conditions = structure.conditions(inputs, h);
    let effort = || {
        inputs
            .gains
            .momentum()
            .map(|g| momentum::effort_check(&inputs.with(g), budget / EFFORT_SHARE))
    };
    let sampled_data =
        || sampled_data_conditions(inputs.robot, inputs.region, inputs.gains, h, states);
    let remainder = || {
        inputs.gains.momentum().map(|g| {
            sampling_remainder(
                &inputs.with(g),
                h,
                states,
                &DisturbanceBounds::constant(g.dof()),
                budget / REMAINDER_SHARE,
            )
        })
    };
    // Three independent searches: in parallel, the same on any number of threads.
    let ((effort, (sampled_data, sampled_states)), remainder) =
        rayon::join(|| rayon::join(effort, sampled_data), remainder);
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
    conditions.extend(sampled_data);
    let holds = conditions.iter().all(|c| c.holds);
    let decay_rate = structure.decay_rate(inputs, &conditions);
    let lambdas = structure.lambdas(inputs);
    let coverage = inputs
        .gains
        .momentum()
        .map(|g| Coverage::new(&inputs.with(g)));
    Certificate {
        holds,
        decay_rate,
        r0: attraction.r0,
        conditions,
        lyapunov,
        attraction,
        lambdas,
        coverage,
        sampled_states,
        effort,
        remainder,
    }
}

//! The momentum structure (controller.md §6c), the default: the law (2m) with K1 = k1 M(q) and
//! the generalised-momentum observer (4m), whose coupling is −(γ/α) z2, gains sized from the
//! certified Mm, certified by (6m) and the exact one-step maps of §7.

use super::StructureDesign;
use crate::bounds::certified::BudgetWeights;
use crate::bounds::sampled::{Sampling, SamplingSettings};
use crate::certificate::{self, Conditions, Inputs, StructureCertificate};
use crate::condition::Condition;
use crate::controller::Structure;
use crate::design::{DesignError, DesignSettings, Progress, Sampled, Synthesised};
use crate::gains;
use crate::robot::Robot;
use std::num::NonZeroUsize;

/// The momentum structure.
pub struct Momentum;

/// The velocity vertices at which the momentum structure samples the rate norms: every vertex
/// up to sign for up to seven joints (2⁶), so an arm's estimates are those of every vertex;
/// a larger part of a tree gets a fixed subset this size rather than four times as many
/// (each vertex costs a norm of an n×n matrix, and only the report reads these estimates).
const RATE_VERTICES: NonZeroUsize = match NonZeroUsize::new(64) {
    Some(n) => n,
    None => unreachable!(),
};

impl StructureDesign for Momentum {
    /// (6m) holds with any positive Mm (its gains are sized from it) and MM enters only the
    /// coverage, so each gets a two-thousandth of the budget (30 boxes of the default 60 000,
    /// two rounds of splits). The floor and ceiling of `bounds::inertia::energy_ratio` most
    /// often decide at the first box; where they do not, a search beats the floor only once
    /// every box of its cover does, which takes far more boxes than the share: a larger
    /// `budget` buys more. CM, ‖Ṁ‖ and δ only the report, so they get their root box alone (a
    /// sound but loose bound beside the sampled value). The rest is not spent.
    fn budget_weights(&self) -> BudgetWeights {
        BudgetWeights {
            bounds: [1.0, 1.0, 0.0, 0.0, 0.0],
            after: 1998.0,
        }
    }

    /// CM, ‖Ṁ‖ and δ only tell the report what the other structures would require and get
    /// their root box alone ([`StructureDesign::budget_weights`]), so they are tried at
    /// `RATE_VERTICES` velocities per position and refined once on a part of `dof` joints
    /// whose vertices that many cover: about a third of the work of the estimates on an arm,
    /// which come out a few per cent lower (still values attained in R, labelled sampled). On a
    /// larger part the vertices are a subset anyway, and the rates are sampled without
    /// refinement: a pattern search in that many coordinates, with ∂M/∂q and the norms at every
    /// vertex at each of its points, would cost several times the rest of the design.
    fn sampling(&self, dof: usize) -> Sampling {
        let full = SamplingSettings::default();
        // The ±pairs of the velocity box's vertices, 2^(n−1), within the vertex count.
        let covered = dof <= RATE_VERTICES.get().ilog2() as usize + 1;
        Sampling {
            mass: full,
            rates: SamplingSettings {
                refinements: usize::from(covered),
                vertices: RATE_VERTICES,
                ..full
            },
        }
    }

    /// The gains are sized from the certified Mm: they come after the certified bounds.
    fn synthesize(
        &self,
        robot: &Robot,
        sampled: Sampled,
        settings: &DesignSettings,
        progress: &dyn Fn(Progress),
    ) -> Result<Synthesised, DesignError> {
        let analysis = sampled.certified(robot, Structure::Momentum, settings.budget, progress);
        progress(Progress::Step("gain synthesis"));
        let gains = gains::momentum::synthesize(
            robot.dof(),
            analysis.bounds.m_eig_min.certified,
            &settings.synthesis,
            &settings.rates,
        )
        .map_err(|e| DesignError::Synthesis(e.to_string()))?;
        Ok(Synthesised {
            gains,
            weighted: None,
            analysis,
        })
    }
}

impl StructureCertificate for Momentum {
    fn conditions(&self, inputs: &Inputs, h: f64) -> Vec<Condition> {
        certificate::momentum::Momentum.conditions(&inputs.momentum(), h)
    }

    fn decay_rate(&self, inputs: &Inputs, conditions: &[Condition]) -> f64 {
        certificate::momentum::Momentum.decay_rate(&inputs.momentum(), conditions)
    }
}

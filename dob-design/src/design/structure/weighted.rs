//! The inertia-weighted structure (controller.md §6b): the law (2) with the observer (4w),
//! whose coupling is −(γ/α) M(q) z2, gains from the sampled estimates alone, certified by
//! (6w).
//!
//! CM, ‖Ṁ‖ and δ are searched with a share of its budget, so its sampled estimates
//! are all refined in full ([`StructureDesign::sampling`]).

use super::StructureDesign;
use crate::bounds::certified::BudgetWeights;
use crate::certificate::{self, Conditions, Inputs, StructureCertificate};
use crate::condition::Condition;
use crate::controller::Structure;
use crate::design::{DesignError, DesignSettings, Progress, Sampled, Synthesised};
use crate::gains;
use crate::robot::Robot;

/// The inertia-weighted structure.
pub struct Weighted;

impl StructureDesign for Weighted {
    /// The observer LMI of (6w), which the certificate's search decides, is what makes it
    /// hold; Mm and MM enter r0 and ρ; CM, ‖Ṁ‖ and δ only the report of what the other
    /// structure would need, whose sampled values say it already, so they get a token share (a
    /// search that converges early leaves its time to the next).
    fn budget_weights(&self) -> BudgetWeights {
        BudgetWeights {
            bounds: [2.0, 2.0, 0.25, 0.25, 0.25],
            after: 8.0,
        }
    }

    /// The gains come from sampling alone, before the certified bounds, so an infeasible
    /// weighted design ends before them.
    fn synthesize(
        &self,
        robot: &Robot,
        sampled: Sampled,
        settings: &DesignSettings,
        progress: &dyn Fn(Progress),
    ) -> Result<Synthesised, DesignError> {
        progress(Progress::Step("gain synthesis"));
        let (gains, info) = gains::weighted::synthesize(
            robot,
            &sampled.region,
            &sampled.estimates,
            &settings.synthesis,
        )?;
        let analysis = sampled.certified(robot, Structure::Weighted, settings.budget, progress);
        Ok(Synthesised {
            gains,
            weighted: Some(info),
            analysis,
        })
    }
}

impl StructureCertificate for Weighted {
    fn conditions(&self, inputs: &Inputs, h: f64) -> Vec<Condition> {
        certificate::weighted::Weighted.conditions(&inputs.observer(), h)
    }

    fn decay_rate(&self, inputs: &Inputs, conditions: &[Condition]) -> f64 {
        certificate::weighted::Weighted.decay_rate(&inputs.observer(), conditions)
    }
}

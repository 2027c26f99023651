//! The paper's structure (controller.md §5): the law (2) with the observer (4), whose
//! coupling is −(γ/α) z2, gains from the certified bounds, certified by (27a–c).
//!
//! (27b, c) need CM and δ, so its sampled estimates are all refined in full
//! ([`StructureDesign::sampling`]).

use super::StructureDesign;
use crate::bounds::certified::BudgetWeights;
use crate::certificate::{self, Conditions, Inputs, StructureCertificate};
use crate::condition::Condition;
use crate::controller::Structure;
use crate::design::{DesignError, DesignSettings, Progress, Sampled, Synthesised};
use crate::gains;
use crate::robot::Robot;

/// The paper's structure.
pub struct Paper;

impl StructureDesign for Paper {
    /// (27a–c) need Mm, MM, CM and δ, ‖Ṁ‖ only the report, and the certificate searches
    /// nothing.
    fn budget_weights(&self) -> BudgetWeights {
        BudgetWeights {
            bounds: [2.0, 2.0, 2.0, 1.0, 2.0],
            after: 0.0,
        }
    }

    /// The gains need the certified bounds (27a–c): they come after them.
    fn synthesize(
        &self,
        robot: &Robot,
        sampled: Sampled,
        settings: &DesignSettings,
        progress: &dyn Fn(Progress),
    ) -> Result<Synthesised, DesignError> {
        let analysis = sampled.certified(robot, Structure::Paper, settings.budget, progress);
        progress(Progress::Step("gain synthesis"));
        let gains = gains::paper::synthesize(robot.dof(), &analysis.bounds, &settings.synthesis)?;
        Ok(Synthesised {
            gains,
            weighted: None,
            analysis,
        })
    }
}

impl StructureCertificate for Paper {
    fn conditions(&self, inputs: &Inputs, h: f64) -> Vec<Condition> {
        certificate::paper::Paper.conditions(&inputs.observer(), h)
    }

    fn decay_rate(&self, inputs: &Inputs, conditions: &[Condition]) -> f64 {
        certificate::paper::Paper.decay_rate(&inputs.observer(), conditions)
    }

    fn lambdas(&self, inputs: &Inputs) -> Option<[f64; 3]> {
        Some(certificate::paper::lambdas(&inputs.observer()))
    }
}

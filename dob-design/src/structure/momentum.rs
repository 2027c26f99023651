//! The momentum structure (controller.md §6c), the default: the law (2m) with K1 = k1 M(q) and
//! the generalised-momentum observer (4m), whose coupling is −(γ/α) z2, gains sized from the
//! certified Mm, certified by (6m) and the exact one-step maps of §7.

use super::{Coupling, GainsShape, StructureDesign};
use crate::bounds::certified::BudgetWeights;
use crate::bounds::sampled::{Sampling, SamplingSettings};
use crate::certificate::{self, Condition, Conditions, Inputs};
use crate::design::{DesignError, DesignSettings, Progress, Sampled, Synthesised};
use crate::gains;
use crate::robot::Robot;
use crate::structure::Structure;

/// The momentum structure.
pub struct Momentum;

impl StructureDesign for Momentum {
    fn shape(&self) -> GainsShape {
        GainsShape::Momentum
    }

    fn coupling(&self) -> Coupling {
        Coupling::Identity
    }

    /// (6m) holds with any positive Mm (its gains are sized from it) and MM enters only the
    /// coverage, so each gets a two-thousandth of the budget (10 boxes of the default 20 000,
    /// three rounds of splits). The floor and ceiling of `bounds::energy_ratio` most often
    /// decide at the first box; where they do not, a thousand boxes did not improve on them
    /// either: a search beats the floor only once every box of its cover does. A larger
    /// `budget` buys more. CM, ‖Ṁ‖ and δ only the report, so they get their root box alone (a
    /// sound but loose bound beside the sampled value). The rest is not spent.
    fn budget_weights(&self) -> BudgetWeights {
        BudgetWeights {
            bounds: [1.0, 1.0, 0.0, 0.0, 0.0],
            after: 1998.0,
        }
    }

    /// CM, ‖Ṁ‖ and δ only tell the report what the other structures would require and get
    /// their root box alone ([`StructureDesign::budget_weights`]), so they are refined once:
    /// about a third of the work of the estimates, which come out a few per cent lower (still
    /// values attained in R, labelled sampled).
    fn sampling(&self) -> Sampling {
        let full = SamplingSettings::default();
        Sampling {
            mass: full,
            rates: SamplingSettings {
                refinements: 1,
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

    fn conditions(&self, inputs: &Inputs, h: f64) -> Vec<Condition> {
        certificate::momentum::Momentum.conditions(&inputs.momentum(), h)
    }

    fn decay_rate(&self, inputs: &Inputs, conditions: &[Condition]) -> f64 {
        certificate::momentum::Momentum.decay_rate(&inputs.momentum(), conditions)
    }
}

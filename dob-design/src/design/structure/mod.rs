//! What the design pipeline asks of each structure (controller.md §5, §6b, §6c): how the
//! budget is shared for its certificate, how hard the estimates are sampled, its synthesis,
//! and its certificate's conditions, implemented once per structure: [`momentum`] (§6c, the
//! default), [`weighted`] (§6b) and [`paper`] (§5). [`Structure::spec`] is the one place that
//! maps a structure to its implementation, so a new structure is one more module here (and
//! one more variant of [`Structure`], with its gains' shape and coupling). The maths each
//! implementation delegates to stays with its step: the synthesis in [`crate::gains`], the
//! conditions in [`crate::certificate`].

pub mod momentum;
pub mod paper;
pub mod weighted;

use crate::bounds::certified::BudgetWeights;
use crate::bounds::sampled::{Sampling, SamplingSettings};
use crate::certificate::StructureCertificate;
use crate::controller::Structure;
use crate::design::{DesignError, DesignSettings, Progress, Sampled, Synthesised};
use crate::robot::Robot;

impl Structure {
    /// What makes this structure this structure ([`StructureDesign`]).
    pub fn spec(self) -> &'static dyn StructureDesign {
        match self {
            Structure::Paper => &paper::Paper,
            Structure::Weighted => &weighted::Weighted,
            Structure::Momentum => &momentum::Momentum,
        }
    }
}

/// Everything the design pipeline asks of a structure: how the design's work is shared for its
/// certificate, how hard its estimates are sampled, its synthesis, and (the supertrait) its
/// certificate's conditions.
pub trait StructureDesign: StructureCertificate {
    /// How the budget is shared between the certified bounds and the certificate's search:
    /// by what its certificate needs.
    fn budget_weights(&self) -> BudgetWeights;

    /// How hard the sampled estimates of a part of `dof` joints are searched: each seeds the
    /// certified search of its bound, whose tolerance is relative to it, and stands beside it
    /// in the record; Mm and MM cost little and are always refined three times. By default so
    /// are the rate norms.
    fn sampling(&self, _dof: usize) -> Sampling {
        let full = SamplingSettings::default();
        Sampling {
            mass: full,
            rates: full,
        }
    }

    /// Its gains for `robot` from the sampled estimates, certifying the bounds of R
    /// ([`Sampled::certified`]) before or after the synthesis, as the synthesis needs.
    fn synthesize(
        &self,
        robot: &Robot,
        sampled: Sampled,
        settings: &DesignSettings,
        progress: &dyn Fn(Progress),
    ) -> Result<Synthesised, DesignError>;
}

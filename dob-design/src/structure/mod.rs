//! The structures of a design (controller.md §4, §6b, §6c): which control law and observer,
//! and so which synthesis and which certificate.
//!
//! [`Structure`] names one, parsed once from its name; [`StructureDesign`] is everything the
//! pipeline asks of it, implemented once per structure: [`momentum`] (§6c, the default),
//! [`weighted`] (§6b) and [`paper`] (§5). [`Structure::spec`] is the one place that maps the
//! name to its implementation, so a new structure is one more module here. The maths each
//! implementation delegates to stays with its step: the synthesis in [`crate::gains`], the
//! conditions in [`crate::certificate`].

pub mod momentum;
pub mod paper;
pub mod weighted;

use crate::bounds::certified::BudgetWeights;
use crate::bounds::sampled::{Sampling, SamplingSettings};
use crate::certificate::{Condition, Inputs};
use crate::design::{DesignError, DesignSettings, Progress, Sampled, Synthesised};
use crate::robot::Robot;

/// The structure of a design: which control law and observer, and so which certificate
/// (controller.md §4, §6b, §6c). Parsed once from its name (in a record, a gains file or on the
/// command line); an unknown name is an error.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Structure {
    /// Law (2), observer (4) with the coupling −(γ/α) z2: the paper's, certified by (27a–c).
    Paper,
    /// Law (2), observer (4w) with −(γ/α) M(q) z2: the inertia-weighted design of §6b,
    /// certified by (6w).
    Weighted,
    /// Law (2m) with K1 = k1 M(q), the generalised-momentum observer (4m) of §6c, certified by
    /// (6m) and the exact one-step maps of §7. The default.
    Momentum,
}

impl Structure {
    /// Every structure, the default first.
    pub const ALL: [Structure; 3] = [Structure::Momentum, Structure::Weighted, Structure::Paper];

    /// The name on the command line, in design records and in gains files.
    pub fn name(self) -> &'static str {
        match self {
            Structure::Paper => "paper",
            Structure::Weighted => "weighted",
            Structure::Momentum => "momentum",
        }
    }

    /// The structure called `name`, if any.
    pub fn from_name(name: &str) -> Option<Structure> {
        Structure::ALL.into_iter().find(|s| s.name() == name)
    }

    /// What makes this structure this structure ([`StructureDesign`]).
    pub fn spec(self) -> &'static dyn StructureDesign {
        match self {
            Structure::Paper => &paper::Paper,
            Structure::Weighted => &weighted::Weighted,
            Structure::Momentum => &momentum::Momentum,
        }
    }
}

impl std::fmt::Display for Structure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The shape of a structure's gains: which of [`crate::controller::Gains`]' variants holds
/// them, and so which keys its records and gains files have.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GainsShape {
    /// Λ, K1, L, K2, γ, α, ε ([`crate::controller::ObserverGains`]): the law (2) with the
    /// observer (4)/(4w), (5).
    Observer,
    /// Λ, k1, A, B, γ, α, ε ([`crate::controller::MomentumGains`]): the law (2m) with the
    /// observer (4m).
    Momentum,
}

/// W in the observer's coupling term −(γ/α) W z2 (the `controller` module's step 5), which for
/// the law (2) is also the weight of z2 in V: γ z2ᵀz2 (5) or γ z2ᵀM z2 (§6b).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Coupling {
    /// W = I: (4) and (4m).
    Identity,
    /// W = M(q): (4w).
    Mass,
}

/// Everything the pipeline asks of a structure: the shape of its gains and its observer's
/// coupling (what the controller runs), how the design's work is shared for its certificate,
/// its synthesis, and its certificate's conditions.
pub trait StructureDesign: Sync {
    /// The shape of its gains.
    fn shape(&self) -> GainsShape;

    /// The weight W of its observer's coupling term.
    fn coupling(&self) -> Coupling;

    /// How the budget is shared between the certified bounds and the certificate's search:
    /// by what its certificate needs.
    fn budget_weights(&self) -> BudgetWeights;

    /// How hard the sampled estimates are searched: each seeds the certified search of its
    /// bound, whose tolerance is relative to it, and stands beside it in the record; Mm and MM
    /// cost little and are always refined three times. By default so are the rate norms.
    fn sampling(&self) -> Sampling {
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

    /// Its certificate's conditions, certified from the bounds, at the sample period `h`, for
    /// gains of its shape.
    fn conditions(&self, inputs: &Inputs, h: f64) -> Vec<Condition>;

    /// ρ with V̇ ≤ −2ρV₀ ([`crate::certificate`]) when the `conditions` hold, else 0.
    fn decay_rate(&self, inputs: &Inputs, conditions: &[Condition]) -> f64;

    /// λ1, λ2, λ3 of (27a–c), where its certificate has them (the paper's; none by default).
    fn lambdas(&self, _inputs: &Inputs) -> Option<[f64; 3]> {
        None
    }
}

//! The design: URDF → region R → sampled estimates → gains (weighted) → certified bounds →
//! gains (paper, momentum) → certificate, and the record that carries it (architecture.md: the
//! pipeline's last step before code generation). Where a structure's synthesis runs is its own
//! ([`synthesize`](structure::StructureDesign::synthesize)).
//!
//! [`design`] synthesises gains for a structure and certifies them; [`Analysis::certify`] checks
//! gains that a user brings, recomputing everything from the gains alone. Both share [`Analysis`]:
//! the closed forms, the sampled and certified bounds of R and the sampled states of §7. The
//! part before the certified bounds is [`Sampled`]: the weighted synthesis runs on it.

mod effort;
pub mod json;
pub mod record;
mod report;
pub mod structure;

pub use effort::{effort_estimate, effort_records, needed_torque};
pub use record::DesignRecord;
pub use report::report;

use crate::bounds::certified::{
    certified_bounds, mass_ceiling, mass_floor, Block, BoundName, BoundSettings, RegionBounds,
};
use crate::bounds::enclosure::forms::BoundForms;
use crate::bounds::enclosure::search::SearchResult;
use crate::bounds::sampled::{sampled_bounds_with, SampledBounds};
use crate::bounds::subtrees::{SubtreeBlocks, WholeForms};
use crate::certificate::{self, Certificate, CertificateSettings, Inputs};
use crate::controller::{Gains, Structure};
use crate::gains::momentum;
use crate::gains::paper::PaperError;
use crate::gains::requirements::{requirements, Requirements};
use crate::gains::weighted::{WeightedError, WeightedInfo};
use crate::gains::{Infeasible, SynthesisSettings};
use crate::region::{Region, RegionError, RegionSettings};
use crate::robot::Robot;
use crate::sampled_data::SampledState;
use nalgebra::Vector3;
use rayon::prelude::*;

/// Everything a design is asked for.
#[derive(Clone, Debug)]
pub struct DesignSettings {
    pub structure: Structure,
    pub synthesis: SynthesisSettings,
    pub region: RegionSettings,
    pub gravity: Vector3<f64>,
    /// Box evaluations for the certified bounds and the certificate's search of R, together:
    /// a count, never a time, so that the same inputs give the same design on any machine.
    pub budget: usize,
    /// Sampled positions of the §7 checks and of the effort estimate.
    pub check_samples: usize,
    /// The momentum structure's rates where the user chose them.
    pub rates: momentum::Rates,
}

impl Default for DesignSettings {
    /// Momentum, 1 kHz, diagonal gains, URDF limits, 60 000 boxes, 24 check positions, the
    /// momentum structure's default rates.
    fn default() -> DesignSettings {
        DesignSettings {
            structure: Structure::Momentum,
            synthesis: SynthesisSettings::default(),
            region: RegionSettings::default(),
            gravity: Vector3::new(0.0, 0.0, -9.81),
            budget: 60_000,
            check_samples: 24,
            rates: momentum::Rates::default(),
        }
    }
}

/// What the work is doing, for a progress display.
#[derive(Clone, Debug)]
pub enum Progress<'a> {
    /// A step of the pipeline begins.
    Step(&'static str),
    /// A certified bound's search goes on.
    Bound(BoundName, &'a SearchResult),
}

/// Why no design came out.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum DesignError {
    /// The region cannot be formed (a bad limit or flag): a user error.
    #[error("{0}")]
    Region(#[from] RegionError),
    /// The structure's conditions cannot hold: not an error, a result (exit status 1).
    #[error("{0}")]
    Infeasible(Infeasible),
    /// The solver or the gains failed (a numerical failure).
    #[error("{0}")]
    Synthesis(String),
}

impl From<WeightedError> for DesignError {
    fn from(e: WeightedError) -> DesignError {
        match e {
            WeightedError::Infeasible(i) => DesignError::Infeasible(i),
            other => DesignError::Synthesis(other.to_string()),
        }
    }
}

impl From<PaperError> for DesignError {
    fn from(e: PaperError) -> DesignError {
        match e {
            PaperError::Infeasible(i) => DesignError::Infeasible(i),
            other => DesignError::Synthesis(other.to_string()),
        }
    }
}

/// The robot on its region with everything the gains do not change.
pub struct Analysis {
    pub region: Region,
    pub whole: WholeForms,
    pub bounds: RegionBounds,
    /// The independent subtrees, bounded block by block; `None` when the robot is one part.
    pub blocks: Option<SubtreeBlocks>,
    pub states: Vec<SampledState>,
    pub requirements: Requirements,
    /// The work of the certified bounds in reference boxes, which the certificate's searches
    /// have less ([`crate::bounds::enclosure::objectives::box_weight`]).
    pub bounds_boxes: usize,
}

/// The robot on its region before the certified bounds: the closed forms, the sampled
/// estimates and the sampled states of §7. The weighted synthesis needs no more, so an
/// infeasible weighted design ends here.
///
/// A robot whose subtrees hang from the base independently ([`crate::bounds::subtrees`]) is
/// bounded block by block: the estimates are joined from the subtrees', and the certified
/// bounds searched on each subtree's part of R.
pub struct Sampled {
    pub region: Region,
    pub whole: WholeForms,
    pub estimates: SampledBounds,
    pub states: Vec<SampledState>,
    /// The independent subtrees, and the estimates of each class of equal blocks; `None`
    /// when the robot is one part.
    pub subtrees: Option<(SubtreeBlocks, Vec<SampledBounds>)>,
}

impl Sampled {
    /// Derives the closed forms of `robot` and samples R for a design of `structure` (its
    /// [`sampling`](structure::StructureDesign::sampling)), with `check_samples`
    /// positions for §7.
    pub fn new(
        robot: &Robot,
        region: Region,
        gravity: &Vector3<f64>,
        structure: Structure,
        check_samples: usize,
        progress: &dyn Fn(Progress),
    ) -> Sampled {
        progress(Progress::Step("closed forms"));
        // A robot of one part is searched whole: its forms are derived now, the rates' beside
        // them. A tree of independent subtrees derives its blocks', and the whole's forms only
        // if it needs them.
        let whole = WholeForms::new(robot, gravity);
        let (blocks, _) = rayon::join(
            || {
                let blocks = SubtreeBlocks::new(robot, &region, gravity);
                if blocks.is_none() {
                    whole.forms();
                }
                blocks
            },
            || whole.rates(),
        );
        progress(Progress::Step("sampled estimates"));
        let (estimates, subtrees) = match blocks {
            None => (
                sampled_bounds_with(robot, &region, &structure.spec().sampling(robot.dof())),
                None,
            ),
            Some(blocks) => {
                let estimates: Vec<SampledBounds> = blocks
                    .distinct
                    .par_iter()
                    .map(|b| {
                        let part = &b.subtree.robot;
                        sampled_bounds_with(part, &b.region, &structure.spec().sampling(part.dof()))
                    })
                    .collect();
                let joined = blocks.joined_estimates(robot.dof(), &estimates);
                (joined, Some((blocks, estimates)))
            }
        };
        let states = SampledState::sample(robot, &region, check_samples);
        Sampled {
            region,
            whole,
            estimates,
            states,
            subtrees,
        }
    }

    /// Bounds the dynamics on R, sharing `budget` for a certificate of `structure` (its
    /// [`budget_weights`](structure::StructureDesign::budget_weights)).
    pub fn certified(
        self,
        robot: &Robot,
        structure: Structure,
        budget: usize,
        progress: &dyn Fn(Progress),
    ) -> Analysis {
        progress(Progress::Step("certified bounds"));
        let settings = BoundSettings {
            budget,
            weights: structure.spec().budget_weights(),
            ..BoundSettings::default()
        };
        let parts: Vec<(&Robot, &BoundForms, &Region, &SampledBounds)> = match &self.subtrees {
            None => vec![(robot, self.whole.forms(), &self.region, &self.estimates)],
            Some((blocks, estimates)) => blocks
                .distinct
                .iter()
                .zip(estimates)
                .map(|(b, estimates)| (&b.subtree.robot, &b.forms, &b.region, estimates))
                .collect(),
        };
        // The floors and ceilings are independent programmes: in parallel, the same on any
        // number of threads.
        let blocks: Vec<Block> = parts
            .into_par_iter()
            .map(|(robot, forms, region, sampled)| {
                let (floor, ceiling) =
                    rayon::join(|| mass_floor(robot, region), || mass_ceiling(robot, region));
                Block {
                    forms,
                    region,
                    sampled,
                    floor,
                    ceiling,
                }
            })
            .collect();
        let bounds = certified_bounds(&blocks, &settings, &|n, r| progress(Progress::Bound(n, r)));
        Analysis {
            requirements: requirements(&bounds),
            bounds_boxes: [
                bounds.m_eig_min,
                bounds.m_eig_max,
                bounds.c_norm_max,
                bounds.mdot_norm_max,
                bounds.minv_dot_norm_max,
            ]
            .iter()
            .map(|b| b.work)
            .sum(),
            region: self.region,
            whole: self.whole,
            bounds,
            blocks: self.subtrees.map(|(blocks, _)| blocks),
            states: self.states,
        }
    }
}

impl Analysis {
    /// Forms R and bounds the dynamics on it, sharing `budget` for a certificate of
    /// `structure` (its [`budget_weights`](structure::StructureDesign::budget_weights)).
    pub fn new(
        robot: &Robot,
        region: Region,
        gravity: &Vector3<f64>,
        structure: Structure,
        budget: usize,
        check_samples: usize,
        progress: &dyn Fn(Progress),
    ) -> Analysis {
        Sampled::new(robot, region, gravity, structure, check_samples, progress)
            .certified(robot, structure, budget, progress)
    }

    /// The certificate of `gains` at `rate_hz` on this analysis of `robot`, with what the
    /// bounds left of `budget` (the whole analysis's).
    pub fn certify(
        &self,
        robot: &Robot,
        gains: &Gains,
        rate_hz: f64,
        budget: usize,
    ) -> Certificate {
        let settings = CertificateSettings {
            budget: budget.saturating_sub(self.bounds_boxes),
        };
        let inputs = Inputs {
            robot,
            gains,
            bounds: &self.bounds,
            whole: &self.whole,
            blocks: self.blocks.as_ref(),
            region: &self.region,
            settings: &settings,
        };
        certificate::certify(&inputs, gains.structure().spec(), rate_hz, &self.states)
    }
}

/// A finished design.
pub struct Design {
    pub gains: Gains,
    pub certificate: Certificate,
    pub analysis: Analysis,
    /// Weighted designs only.
    pub weighted: Option<WeightedInfo>,
    /// The effort estimate ([`effort_estimate`]): per joint, the largest torque the reference
    /// envelope needs at the sampled positions of R, against the URDF's effort limits.
    pub effort: Vec<f64>,
}

/// A structure's gains and the analysis they were synthesised on
/// ([`synthesize`](structure::StructureDesign::synthesize)).
pub struct Synthesised {
    pub gains: Gains,
    /// Weighted designs only.
    pub weighted: Option<WeightedInfo>,
    pub analysis: Analysis,
}

/// Designs gains for `robot` (module documentation).
pub fn design(
    robot: &Robot,
    settings: &DesignSettings,
    progress: &dyn Fn(Progress),
) -> Result<Design, DesignError> {
    let region = Region::new(robot, &settings.region)?;
    let sampled = Sampled::new(
        robot,
        region,
        &settings.gravity,
        settings.structure,
        settings.check_samples,
        progress,
    );
    let Synthesised {
        gains,
        weighted,
        analysis,
    } = settings
        .structure
        .spec()
        .synthesize(robot, sampled, settings, progress)?;
    progress(Progress::Step("certificate"));
    let certificate = analysis.certify(robot, &gains, settings.synthesis.rate_hz, settings.budget);
    let effort = effort_estimate(
        robot,
        &analysis.region,
        &settings.gravity,
        settings.check_samples,
    );
    Ok(Design {
        gains,
        certificate,
        analysis,
        weighted,
        effort,
    })
}

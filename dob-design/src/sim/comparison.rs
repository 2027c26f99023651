//! A comparison: every controller of a scenario run on the same plant, from one design.
//!
//! [`Comparison`] holds what the simulator takes from a design (the model, the gains, the
//! certified bounds the NDO's gain formula needs, the region R, the rate and the effort
//! limits), from a fresh [`Design`] or a [`DesignRecord`] read back. [`Comparison::run`] builds
//! the plant of the scenario, matches the baselines ([`super::matching`]) and runs the
//! controllers, each over the model of [`super::model`], in parallel; results come back in the scenario's order, each run being
//! independent of the others, so they do not depend on the thread count.

use std::sync::atomic::{AtomicUsize, Ordering};

use nalgebra::{DMatrix, Vector3};
use rayon::prelude::*;

use super::controllers::{build, ControllerKind};
use super::matching::{InertiaBounds, MatchError, Matched};
use super::metrics::{summarize, ControllerSummary};
use super::model::PolarisedDynamics;
use super::plant::PlantError;
use super::run::{run, Run, RunError, Setup};
use super::scenario::Scenario;
use crate::controller::{EffortError, EffortLimits, Gains, GainsError, SetupError};
use crate::design::{Design, DesignRecord, DesignSettings};
use crate::rbd;
use crate::region::{Region, RegionError, RegionSettings, SpeedLimits};
use crate::robot::Robot;

/// Why a comparison cannot be set up or run.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SimError {
    #[error("the design record's gains are invalid: {0}")]
    Gains(#[from] GainsError),
    #[error("the design record's region does not fit the robot: {0}")]
    Region(#[from] RegionError),
    #[error("{0}")]
    Effort(#[from] EffortError),
    #[error("the design record's rate {0} Hz is not positive and finite")]
    Rate(f64),
    #[error("the plant has {plant} joints, the model {model}")]
    PlantSize { plant: usize, model: usize },
    #[error("the plant: {0}")]
    Plant(#[from] PlantError),
    #[error("the baselines cannot be matched to the design: {0}")]
    Matching(#[from] MatchError),
    #[error("a controller cannot be built: {0}")]
    Setup(#[from] SetupError),
    #[error("{0}")]
    Run(#[from] RunError),
}

/// One controller's result.
#[derive(Clone, Debug)]
pub struct Outcome {
    pub kind: ControllerKind,
    pub run: Run,
    pub summary: ControllerSummary,
}

/// What the simulator takes from a design (module documentation).
#[derive(Clone, Debug)]
pub struct Comparison {
    pub model: Robot,
    pub gravity: Vector3<f64>,
    pub gains: Gains,
    pub bounds: InertiaBounds,
    pub region: Region,
    pub rate_hz: f64,
    pub effort: EffortLimits,
}

/// The URDF effort limits of `robot`, in joint order.
fn effort_limits(robot: &Robot) -> Result<EffortLimits, EffortError> {
    EffortLimits::new(robot.joints.iter().map(|j| j.limits.effort).collect())
}

impl Comparison {
    /// The comparison of a design of `robot` made with `settings`.
    pub fn from_design(
        robot: &Robot,
        design: &Design,
        settings: &DesignSettings,
    ) -> Result<Comparison, SimError> {
        let b = &design.analysis.bounds;
        Ok(Comparison {
            model: robot.clone(),
            gravity: settings.gravity,
            gains: design.gains.clone(),
            bounds: InertiaBounds {
                m_eig_min: b.m_eig_min.certified,
                m_eig_max: b.m_eig_max.certified,
                mdot_norm_max: b.mdot_norm_max.certified,
            },
            region: design.analysis.region.clone(),
            rate_hz: settings.synthesis.rate_hz,
            effort: effort_limits(robot)?,
        })
    }

    /// The comparison of a design record for `robot` (the robot it was made for).
    pub fn from_record(robot: &Robot, record: &DesignRecord) -> Result<Comparison, SimError> {
        let r = &record.region;
        let region = Region::new(
            robot,
            &RegionSettings {
                qd_max: SpeedLimits::PerJoint(r.qd_max.clone()),
                ref_qd_max: Some(r.ref_qd_max),
                ref_qdd_max: Some(r.ref_qdd_max),
                position_margin: r.ref_q_margin,
            },
        )?;
        if !(record.rate_hz.is_finite() && record.rate_hz > 0.0) {
            return Err(SimError::Rate(record.rate_hz));
        }
        let b = &record.bounds;
        Ok(Comparison {
            model: robot.clone(),
            gravity: Vector3::from(record.gravity),
            gains: record.gains.gains(robot.dof(), record.structure)?,
            bounds: InertiaBounds {
                m_eig_min: b.M_eig_min.certified,
                m_eig_max: b.M_eig_max.certified,
                mdot_norm_max: b.Mdot_norm_max.certified,
            },
            region,
            rate_hz: record.rate_hz,
            effort: effort_limits(robot)?,
        })
    }

    /// The controller period h = 1/rate.
    pub fn period(&self) -> f64 {
        1.0 / self.rate_hz
    }

    /// The baselines' gains for `scenario` (matched at the start of its reference).
    pub fn matched(&self, scenario: &Scenario) -> Result<Matched, SimError> {
        let m0: DMatrix<f64> = rbd::mass_matrix(&self.model, &scenario.reference.at(0.0).q);
        Ok(Matched::new(
            &self.gains,
            &m0,
            &self.bounds,
            self.period(),
            scenario.exosystem_omega,
        )?)
    }

    /// The loop every controller of `scenario` runs in, on `plant` (the true robot before the
    /// scenario's mismatch).
    pub fn setup(&self, scenario: &Scenario, plant: &Robot) -> Result<Setup, SimError> {
        if plant.dof() != self.model.dof() {
            return Err(SimError::PlantSize {
                plant: plant.dof(),
                model: self.model.dof(),
            });
        }
        Ok(Setup {
            model: self.model.clone(),
            plant: scenario.plant.apply(plant)?,
            payload_changes: scenario.payload_changes.clone(),
            gravity: self.gravity,
            period: self.period(),
            substeps: scenario.substeps,
            steps: scenario.steps(self.period()),
            trajectory: scenario.reference.clone(),
            initial: scenario.initial_state(),
            disturbances: scenario.disturbances.clone(),
            noise: scenario.noise.clone(),
        })
    }

    /// Runs every controller of `scenario` on `plant` (the true robot before the scenario's
    /// mismatch, e.g. the model itself or another URDF), calling `progress` with the number of
    /// steps done by all runs together.
    pub fn run(
        &self,
        scenario: &Scenario,
        plant: &Robot,
        progress: &(dyn Fn(usize) + Sync),
    ) -> Result<Vec<Outcome>, SimError> {
        let setup = self.setup(scenario, plant)?;
        let matched = self.matched(scenario)?;
        // Steps done by all runs, and by each run at its last report.
        let done = AtomicUsize::new(0);
        let reported: Vec<AtomicUsize> = scenario
            .controllers
            .iter()
            .map(|_| AtomicUsize::new(0))
            .collect();
        scenario
            .controllers
            .par_iter()
            .enumerate()
            .map(|(index, &kind)| {
                let dynamics = PolarisedDynamics {
                    robot: self.model.clone(),
                    gravity: self.gravity,
                };
                let mut controller = build(
                    kind,
                    dynamics,
                    &self.gains,
                    &matched,
                    self.effort.clone(),
                    self.period(),
                )?;
                let report = |steps: usize| {
                    let new = steps - reported[index].swap(steps, Ordering::Relaxed);
                    progress(done.fetch_add(new, Ordering::Relaxed) + new);
                };
                let run = run(&setup, controller.as_mut(), &report)?;
                let summary = summarize(
                    kind.name(),
                    &run,
                    scenario.settle,
                    &self.region,
                    &self.effort,
                );
                Ok(Outcome { kind, run, summary })
            })
            .collect()
    }
}

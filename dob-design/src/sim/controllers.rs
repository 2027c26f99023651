//! The controllers the simulator runs side by side, behind one small trait, and how each is
//! built from a design (controller.md §3–§4, §8).
//!
//! [`SampledController`] is the seam: the reference controller implements it, the baselines of
//! [`super::baselines`] do, and so can any other controller (the emitted crate, wrapped), which
//! then runs in the same loop on the same plant.

use nalgebra::DVector;

use super::baselines::{ComputedTorque, Exosystem, Ndo};
use super::matching::Matched;
use crate::controller::{
    Controller, ControllerError, Dynamics, EffortLimits, Gains, Observer, Reference, SetupError,
};

/// A discrete-time controller sampled at a fixed period with zero-order hold.
pub trait SampledController {
    /// One sampling step with the measurement (`q`, `qd`) and the reference at that instant:
    /// the torque actually applied, i.e. after the controller's own saturation to its effort
    /// limits, which is also the torque its observer (if any) used (controller.md §4).
    fn step(
        &mut self,
        q: &[f64],
        qd: &[f64],
        reference: &Reference,
    ) -> Result<DVector<f64>, ControllerError>;

    /// The disturbance estimate τ̂d of the last step, in the sign convention of controller.md
    /// (1) (τd on the left, opposing the motors); `None` for a controller without an observer.
    fn disturbance_estimate(&self) -> Option<&DVector<f64>>;
}

impl<D: Dynamics> SampledController for Controller<D> {
    fn step(
        &mut self,
        q: &[f64],
        qd: &[f64],
        reference: &Reference,
    ) -> Result<DVector<f64>, ControllerError> {
        Controller::step(self, q, qd, reference)
    }

    fn disturbance_estimate(&self) -> Option<&DVector<f64>> {
        Controller::disturbance_estimate(self)
    }
}

/// The controllers of the comparison (the names are the scenario file's).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum ControllerKind {
    /// The design: law (2) with the two-stage observer (4)/(4w), (5) and the design's structure.
    #[serde(rename = "dob")]
    Dob,
    /// The same gains with stage 1 alone (K2 = 0, §4).
    #[serde(rename = "dob-stage1")]
    DobStage1,
    /// Computed torque without disturbance compensation (§8).
    #[serde(rename = "ctc")]
    Ctc,
    /// Computed torque with the nonlinear disturbance observer of Mohammadi et al. 2013 (§8).
    #[serde(rename = "ndo")]
    Ndo,
    /// Computed torque with Chen's exosystem disturbance observer (2004), which is given the
    /// disturbance's frequency (§8).
    #[serde(rename = "exosystem")]
    Exosystem,
}

impl ControllerKind {
    /// All five, in the order of the comparison.
    pub const ALL: [ControllerKind; 5] = [
        ControllerKind::Dob,
        ControllerKind::DobStage1,
        ControllerKind::Ctc,
        ControllerKind::Ndo,
        ControllerKind::Exosystem,
    ];

    /// The name in scenario files, file names and summaries.
    pub fn name(self) -> &'static str {
        match self {
            ControllerKind::Dob => "dob",
            ControllerKind::DobStage1 => "dob-stage1",
            ControllerKind::Ctc => "ctc",
            ControllerKind::Ndo => "ndo",
            ControllerKind::Exosystem => "exosystem",
        }
    }
}

/// A controller that can run on another thread than the one that built it.
pub type BoxedController = Box<dyn SampledController + Send>;

/// The controller of `kind` over the model `dynamics`, with the design's `gains` and the
/// baselines' gains `matched` to them, saturating to `effort`, sampled at `period` seconds.
pub fn build<D: Dynamics + Clone + Send + 'static>(
    kind: ControllerKind,
    dynamics: D,
    gains: &Gains,
    matched: &Matched,
    effort: EffortLimits,
    period: f64,
) -> Result<BoxedController, SetupError> {
    let reference = |observer| {
        Controller::new(
            dynamics.clone(),
            gains.clone(),
            observer,
            effort.clone(),
            period,
        )
        .map(|c| Box::new(c) as BoxedController)
    };
    let law = || ComputedTorque::new(dynamics.clone(), matched.ctc.clone(), effort.clone());
    Ok(match kind {
        ControllerKind::Dob => reference(Observer::TwoStage)?,
        ControllerKind::DobStage1 => reference(Observer::StageOne)?,
        ControllerKind::Ctc => Box::new(law()),
        ControllerKind::Ndo => Box::new(Ndo::new(law(), matched.ndo.y, period)),
        ControllerKind::Exosystem => Box::new(Exosystem::new(
            law(),
            matched.exosystem.0.clone(),
            matched.exosystem.1.clone(),
            matched.omega,
            period,
        )),
    })
}

//! The closed loop: the plant integrated between sampling instants, each controller sampled at
//! its period with zero-order hold.
//!
//! Step k at t_k = k h (k = 0 … N − 1, N = the number of periods):
//!
//! 1. the sensors measure the plant's state (noise and quantisation, [`super::noise`]);
//! 2. the controller is given the measurement and the reference at t_k and returns the torque
//!    actually applied (after its saturation; its observer used that torque);
//! 3. the plant is integrated over [t_k, t_k + h) with that torque held ([`super::plant`]);
//! 4. the sample of t_k is recorded: the true state, the reference, the torque, τ̂d, and the
//!    disturbance τd the plant felt relative to the controllers' model,
//!    τd = τ − (M̂ q̈ + Ĉ q̇ + Ĝ)(q, q̇, q̈) with the model's inverse dynamics at the true state and
//!    the plant's acceleration at t_k: the additive disturbances plus every model mismatch
//!    (mass scale, payload, another URDF), which is what τ̂d estimates (controller.md §1).
//!
//! A run stops early if the plant's state stops being finite (a controller that diverged).

use nalgebra::{DVector, Vector3};

use super::controllers::SampledController;
use super::disturbance::Disturbance;
use super::noise::{NoiseSpec, Sensors};
use super::plant::{PayloadChange, Plant, PlantError, State};
use super::reference::Trajectory;
use crate::controller::{ControllerError, Reference};
use crate::rbd;
use crate::robot::Robot;

/// Everything a run needs besides the controller; shared by every controller of a comparison.
#[derive(Clone, Debug)]
pub struct Setup {
    /// The robot the controllers' model is (for the recorded τd).
    pub model: Robot,
    /// The robot the plant is at the start.
    pub plant: Robot,
    /// Payloads attached during the run.
    pub payload_changes: Vec<PayloadChange>,
    /// Gravitational acceleration in the base frame.
    pub gravity: Vector3<f64>,
    /// The controller period h (s).
    pub period: f64,
    /// RK4 steps per period.
    pub substeps: usize,
    /// The number of periods N.
    pub steps: usize,
    pub trajectory: Trajectory,
    /// The plant's state at t = 0.
    pub initial: State,
    pub disturbances: Vec<Disturbance>,
    pub noise: Option<NoiseSpec>,
}

/// What step k recorded (module documentation); vectors have one entry per joint.
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    pub t: f64,
    /// The true q (not the measurement).
    pub q: Vec<f64>,
    pub q_ref: Vec<f64>,
    pub qd: Vec<f64>,
    /// The torque applied over [t, t + h).
    pub tau: Vec<f64>,
    /// The disturbance the plant felt at t, relative to the model.
    pub tau_d: Vec<f64>,
    /// The controller's estimate; `None` for a controller without an observer.
    pub tau_d_hat: Option<Vec<f64>>,
}

/// A finished run.
#[derive(Clone, Debug, PartialEq)]
pub struct Run {
    pub samples: Vec<Sample>,
    /// When the plant's state stopped being finite, if it did.
    pub diverged_at: Option<f64>,
}

/// Why a run cannot go on.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum RunError {
    #[error("{0}")]
    Plant(#[from] PlantError),
    #[error("the controller refused a step: {0}")]
    Controller(#[from] ControllerError),
}

/// Runs `controller` on the scenario of `setup`, calling `progress` with the number of steps
/// done every 1 % of the run.
pub fn run(
    setup: &Setup,
    controller: &mut dyn SampledController,
    progress: &dyn Fn(usize),
) -> Result<Run, RunError> {
    let n = setup.model.dof();
    let h = setup.period;
    let mut plant = Plant::new(
        setup.plant.clone(),
        setup.gravity,
        &setup.payload_changes,
        setup.substeps,
    )?;
    let mut sensors = setup.noise.clone().map(Sensors::new);
    let mut state = setup.initial.clone();
    let (mut q_meas, mut qd_meas) = (vec![0.0; n], vec![0.0; n]);
    let mut samples = Vec::with_capacity(setup.steps);
    let report_every = (setup.steps / 100).max(1);
    for k in 0..setup.steps {
        let t = k as f64 * h;
        match &mut sensors {
            Some(s) => s.measure(&state.q, &state.qd, &mut q_meas, &mut qd_meas),
            None => {
                q_meas.copy_from_slice(&state.q);
                qd_meas.copy_from_slice(&state.qd);
            }
        }
        let setpoint = setup.trajectory.at(t);
        let reference = Reference {
            q: &setpoint.q,
            qd: &setpoint.qd,
            qdd: &setpoint.qdd,
        };
        let tau = controller.step(&q_meas, &qd_meas, &reference)?;
        let before = state.clone();
        let qdd = plant.advance(t, h, tau.as_slice(), &setup.disturbances, &mut state);
        let model_torque =
            rbd::inverse_dynamics(&setup.model, &before.q, &before.qd, &qdd, &setup.gravity);
        let tau_d = (&tau - model_torque).as_slice().to_vec();
        samples.push(Sample {
            t,
            q: before.q,
            q_ref: setpoint.q,
            qd: before.qd,
            tau: tau.as_slice().to_vec(),
            tau_d,
            tau_d_hat: controller
                .disturbance_estimate()
                .map(|e: &DVector<f64>| e.as_slice().to_vec()),
        });
        if k % report_every == 0 {
            progress(k);
        }
        if !state.q.iter().chain(&state.qd).all(|x| x.is_finite()) {
            return Ok(Run {
                samples,
                diverged_at: Some(t + h),
            });
        }
    }
    progress(setup.steps);
    Ok(Run {
        samples,
        diverged_at: None,
    })
}

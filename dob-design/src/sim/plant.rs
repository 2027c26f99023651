//! The plant: the "true" robot the controllers act on, and its integration.
//!
//! The plant is (1) of controller.md, M q̈ + C q̇ + G + τd = τ, solved for q̈ by the numeric
//! articulated-body algorithm ([`rbd::forward_dynamics`]) of a robot that may differ from the
//! controllers' model: every mass and inertia scaled ([`scaled`]), a payload on a link
//! ([`with_payload`], at the start or from a time on), or another URDF loaded by the caller.
//!
//! Integration: the classical fourth-order Runge–Kutta method with a fixed step h/k over each
//! controller period h, the torque held (zero-order hold) and τd(t, q̇) evaluated at every
//! stage. The stage buffers are allocated once per plant, not per step.

use nalgebra::Vector3;

use super::disturbance::{total, Disturbance};
use crate::rbd;
use crate::robot::{Inertia, Robot};
use crate::spatial::{skew, SpatialInertia};

/// A point mass rigidly attached to a link.
#[derive(Clone, Debug, PartialEq)]
pub struct Payload {
    /// The URDF link: one that starts a body of the robot (a link merged into its parent by a
    /// fixed joint has no frame of its own left).
    pub link: String,
    /// kg, ≥ 0.
    pub mass: f64,
    /// Its position in the link's frame (m).
    pub offset: Vector3<f64>,
}

/// A payload attached at a time: the plant carries it on every period starting at or after
/// `time`.
#[derive(Clone, Debug, PartialEq)]
pub struct PayloadChange {
    pub time: f64,
    pub payload: Payload,
}

/// Why a plant cannot be built.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PlantError {
    #[error("link '{link}' is not a body of robot '{robot}' (its bodies start at: {})", .bodies.join(", "))]
    UnknownLink {
        link: String,
        robot: String,
        bodies: Vec<String>,
    },
}

/// `robot` with every body's mass and rotational inertia multiplied by `factor` (centres of
/// mass unchanged): M and G scale by `factor`, and so does C.
pub fn scaled(robot: &Robot, factor: f64) -> Robot {
    let mut out = robot.clone();
    for body in &mut out.bodies {
        body.inertia.mass *= factor;
        body.inertia.inertia_com *= factor;
    }
    out
}

/// `robot` carrying `payload`: the point mass is added to the body that starts at the link, by
/// summing spatial inertias in the body frame and returning to centre-of-mass form,
/// c = h/m and I_c = Ī + m \[c\]×² (the inverse of [`SpatialInertia::from_com`]).
pub fn with_payload(robot: &Robot, payload: &Payload) -> Result<Robot, PlantError> {
    let mut out = robot.clone();
    let body = out
        .bodies
        .iter_mut()
        .find(|b| b.link == payload.link)
        .ok_or_else(|| PlantError::UnknownLink {
            link: payload.link.clone(),
            robot: robot.name.clone(),
            bodies: robot.bodies.iter().map(|b| b.link.clone()).collect(),
        })?;
    let own = &body.inertia;
    let sum = SpatialInertia::from_com(own.mass, &own.com, &own.inertia_com)
        + SpatialInertia::from_com(payload.mass, &payload.offset, &nalgebra::Matrix3::zeros());
    body.inertia = if sum.mass > 0.0 {
        let com = sum.first_moment / sum.mass;
        let c = skew(&com);
        Inertia {
            mass: sum.mass,
            com,
            inertia_com: sum.rotational + c * c * sum.mass,
        }
    } else {
        own.clone()
    };
    Ok(out)
}

/// The state of the plant: joint positions and velocities.
#[derive(Clone, Debug, PartialEq)]
pub struct State {
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
}

/// RK4 stage buffers, n entries each.
struct Stages {
    /// The stage's state.
    q: Vec<f64>,
    qd: Vec<f64>,
    /// τ − τd at the stage, and τd.
    tau: Vec<f64>,
    tau_d: Vec<f64>,
    /// The slopes k1…k4: of q (the stage velocities) and of q̇ (the stage accelerations).
    dq: [Vec<f64>; 4],
    dqd: [Vec<f64>; 4],
}

/// The plant: the robot over time (with its payload changes), gravity, and the integrator.
pub struct Plant {
    /// (from time, robot), by increasing time; the first from −∞.
    phases: Vec<(f64, Robot)>,
    gravity: Vector3<f64>,
    substeps: usize,
    stages: Stages,
}

impl Plant {
    /// The plant of `robot` under `gravity`, with `changes` applied at their times (in any
    /// order; at equal times in the given order), integrated with `substeps` RK4 steps per
    /// controller period (at least 1).
    pub fn new(
        robot: Robot,
        gravity: Vector3<f64>,
        changes: &[PayloadChange],
        substeps: usize,
    ) -> Result<Plant, PlantError> {
        let n = robot.dof();
        let mut sorted: Vec<&PayloadChange> = changes.iter().collect();
        sorted.sort_by(|a, b| a.time.total_cmp(&b.time));
        let mut phases = vec![(f64::NEG_INFINITY, robot)];
        for change in sorted {
            let current = &phases[phases.len() - 1].1;
            let next = with_payload(current, &change.payload)?;
            phases.push((change.time, next));
        }
        let zeros = || vec![0.0; n];
        Ok(Plant {
            phases,
            gravity,
            substeps: substeps.max(1),
            stages: Stages {
                q: zeros(),
                qd: zeros(),
                tau: zeros(),
                tau_d: zeros(),
                dq: [zeros(), zeros(), zeros(), zeros()],
                dqd: [zeros(), zeros(), zeros(), zeros()],
            },
        })
    }

    /// Advances `state` over one controller period [t, t + h) under the held torque `tau`,
    /// and returns q̈ at the start of the period (the first stage: the acceleration the torque
    /// produced at t, from which the caller can recover the disturbance the plant felt).
    pub fn advance(
        &mut self,
        t: f64,
        h: f64,
        tau: &[f64],
        disturbances: &[Disturbance],
        state: &mut State,
    ) -> Vec<f64> {
        let dt = h / self.substeps as f64;
        let robot = phase(&self.phases, t);
        let n = state.q.len();
        let s = &mut self.stages;
        let mut start = vec![0.0; n];
        for step in 0..self.substeps {
            let t0 = t + step as f64 * dt;
            // Classical RK4: stage j at t0 + c_j dt from the state plus a_j dt times slope j − 1,
            // (c, a) = (0, 0), (½, ½), (½, ½), (1, 1); weights 1/6, 2/6, 2/6, 1/6.
            let nodes = [(0.0, 0.0), (0.5, 0.5), (0.5, 0.5), (1.0, 1.0)];
            for (j, &(c, a)) in nodes.iter().enumerate() {
                for i in 0..n {
                    let (dq, dqd) = if j == 0 {
                        (0.0, 0.0)
                    } else {
                        (s.dq[j - 1][i], s.dqd[j - 1][i])
                    };
                    s.q[i] = state.q[i] + a * dt * dq;
                    s.qd[i] = state.qd[i] + a * dt * dqd;
                }
                total(disturbances, t0 + c * dt, &s.qd, &mut s.tau_d);
                for ((net, applied), d) in s.tau.iter_mut().zip(tau).zip(&s.tau_d) {
                    *net = applied - d;
                }
                let qdd = rbd::forward_dynamics(robot, &s.q, &s.qd, &s.tau, &self.gravity);
                s.dq[j].copy_from_slice(&s.qd);
                s.dqd[j].copy_from_slice(qdd.as_slice());
                if step == 0 && j == 0 {
                    start.copy_from_slice(qdd.as_slice());
                }
            }
            for i in 0..n {
                state.q[i] +=
                    dt / 6.0 * (s.dq[0][i] + 2.0 * s.dq[1][i] + 2.0 * s.dq[2][i] + s.dq[3][i]);
                state.qd[i] +=
                    dt / 6.0 * (s.dqd[0][i] + 2.0 * s.dqd[1][i] + 2.0 * s.dqd[2][i] + s.dqd[3][i]);
            }
        }
        start
    }
}

/// The robot of the period starting at `t`.
fn phase(phases: &[(f64, Robot)], t: f64) -> &Robot {
    let index = phases.partition_point(|(from, _)| *from <= t);
    &phases[index.saturating_sub(1)].1
}

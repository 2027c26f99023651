//! The firmware's scenario, one piece of code for the Cortex-M4F and the host: the workspace
//! test `tests/firmware.rs` includes this file and runs it on the host, in the same precision,
//! to check the torques the firmware prints.
//!
//! The SCARA's emitted controller (`dob-scara`) tracks the cycloidal references of
//! controller.md §9 on the crate's own model as the plant (`forward_dynamics`, eq. (1) solved
//! for q̈), under a constant-plus-ramp disturbance τd(t) = d0 + d1·t: the class τ̈d = 0 for which
//! the two-stage observer of §4 converges exactly. The plant is integrated by one classical
//! Runge–Kutta step per sampling period, the torque held over the period (zero-order hold, §7).
//! Everything runs in the controller's scalar type T and is deterministic: the same T gives
//! the same bits on every IEEE-754 machine (no fused multiply–add, libm on both sides).

use dob_scara::{forward_dynamics, Controller, Real, Reference, DOF, GAINS};

/// Sampling period h in seconds: the design's rate, 1000 Hz (`generated/scara/DESIGN.json`),
/// the only period the certificate's sampled-data checks hold for (§7).
pub const PERIOD: f64 = 0.001;
/// Periods simulated (3 s).
pub const STEPS: u32 = 3000;
/// A [`Sample`] is reported after every this many steps.
pub const EVERY: u32 = 250;
/// Duration T of the cycloidal references (§9), s.
const DURATION: f64 = 10.0;
/// Travel θf of the references (§9): rad, rad, m, rad.
const TRAVEL: [f64; DOF] = [
    core::f64::consts::PI / 5.0,
    core::f64::consts::PI / 8.0,
    0.01,
    core::f64::consts::PI / 6.0,
];
/// Where the references start: the prismatic joint at mid-stroke of its 0–0.2 m range.
const START: [f64; DOF] = [0.0, 0.0, 0.1, 0.0];
/// The plant starts this far from the reference on every joint (rad or m), at rest.
const OFFSET: f64 = 0.01;
/// τd(t) = d0 + d1·t (N·m or N, and per second): well inside the effort limits.
const D0: [f64; DOF] = [2.0, 1.0, 5.0, 0.2];
const D1: [f64; DOF] = [1.0, 0.5, 2.0, 0.1];

/// What the loop reports after every [`EVERY`] steps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample<T> {
    /// Steps run so far.
    pub step: u32,
    /// The torque the controller returned on the last of them.
    pub tau: [T; DOF],
    /// Its disturbance estimate τ̂d (4) on that step.
    pub estimate: [T; DOF],
}

/// The disturbance τd(t) the plant feels.
pub fn disturbance<T: Real>(t: f64) -> [T; DOF] {
    core::array::from_fn(|i| T::from_f64(D0[i] + D1[i] * t))
}

/// The cycloidal reference of §9 at time `t`: q_d = c + θf (s − sin(2πs)/(2π)), s = t/T.
fn reference<T: Real>(t: f64) -> Reference<T> {
    let two_pi = T::from_f64(2.0 * core::f64::consts::PI);
    let s = T::from_f64(t / DURATION);
    let (sin, cos) = ((two_pi * s).sin(), (two_pi * s).cos());
    let rate = T::from_f64(1.0 / DURATION);
    let one = T::from_f64(1.0);
    Reference {
        q: core::array::from_fn(|i| {
            T::from_f64(START[i]) + T::from_f64(TRAVEL[i]) * (s - sin / two_pi)
        }),
        qd: core::array::from_fn(|i| T::from_f64(TRAVEL[i]) * rate * (one - cos)),
        qdd: core::array::from_fn(|i| T::from_f64(TRAVEL[i]) * rate * rate * two_pi * sin),
    }
}

/// x + s·y.
fn axpy<T: Real>(x: &[T; DOF], s: T, y: &[T; DOF]) -> [T; DOF] {
    core::array::from_fn(|i| x[i] + s * y[i])
}

/// The plant's q̈ under torque `tau` at time `t`: M⁻¹(τ − τd − C q̇ − G) by (1).
fn acceleration<T: Real>(q: &[T; DOF], qd: &[T; DOF], tau: &[T; DOF], t: f64) -> [T; DOF] {
    let d = disturbance::<T>(t);
    forward_dynamics(q, qd, &core::array::from_fn(|i| tau[i] - d[i]))
}

/// One classical Runge–Kutta step of length h from time `t` with the torque held.
fn plant_step<T: Real>(q: &mut [T; DOF], qd: &mut [T; DOF], tau: &[T; DOF], t: f64) {
    let h = T::from_f64(PERIOD);
    let half = T::from_f64(0.5 * PERIOD);
    let k1 = acceleration(q, qd, tau, t);
    let (q2, v2) = (axpy(q, half, qd), axpy(qd, half, &k1));
    let k2 = acceleration(&q2, &v2, tau, t + 0.5 * PERIOD);
    let (q3, v3) = (axpy(q, half, &v2), axpy(qd, half, &k2));
    let k3 = acceleration(&q3, &v3, tau, t + 0.5 * PERIOD);
    let (q4, v4) = (axpy(q, h, &v3), axpy(qd, h, &k3));
    let k4 = acceleration(&q4, &v4, tau, t + PERIOD);
    let sixth = T::from_f64(PERIOD / 6.0);
    let two = T::from_f64(2.0);
    *q = core::array::from_fn(|i| q[i] + sixth * (qd[i] + two * v2[i] + two * v3[i] + v4[i]));
    *qd = core::array::from_fn(|i| qd[i] + sixth * (k1[i] + two * k2[i] + two * k3[i] + k4[i]));
}

/// Runs the scenario in precision T, handing every [`EVERY`]-th step to `report`; returns the
/// controller's fault count at the end (zero for a healthy run).
pub fn run<T: Real>(mut report: impl FnMut(Sample<T>)) -> u32 {
    let mut controller = Controller::new(GAINS.cast::<T>(), T::from_f64(PERIOD));
    let start = reference::<T>(0.0);
    let mut q = start.q.map(|x| x + T::from_f64(OFFSET));
    let mut qd = [T::from_f64(0.0); DOF];
    controller.reset(&q, &qd);
    for k in 0..STEPS {
        let t = f64::from(k) * PERIOD;
        let tau = controller.step(&q, &qd, &reference(t));
        plant_step(&mut q, &mut qd, &tau, t);
        if (k + 1) % EVERY == 0 {
            report(Sample {
                step: k + 1,
                tau,
                estimate: controller.disturbance_estimate(),
            });
        }
    }
    controller.fault_count()
}

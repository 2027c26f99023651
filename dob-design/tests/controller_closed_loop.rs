//! The reference controller in closed loop with the numeric plant (controller.md §1–§4, §6b):
//! the 2-link arm of `examples/urdf/planar_2link.urdf`, integrated by RK4 of
//! `rbd::forward_dynamics` with τ − τd under zero-order hold, for a constant and a ramp
//! disturbance and under saturation, with both observer structures.
//!
//! The gains are hand-picked and modest, per joint i with D = diag M(q0):
//! Λ = 5 I, K1 = 20 D, α = 1, L = 30 D, K2 = ¼ (αL)² D⁻¹ = 225 D, γ = 0.1. Per joint this makes
//! z2 decay at K1/M ≈ 20 s⁻¹ and the observer error (§4: τ̃̇ = η̃ − αL M⁻¹ τ̃, η̃̇ = −K2 M⁻¹ τ̃)
//! a critically damped pair at s² + 30 s + 225 = (s + 15)², so the slowest mode is z1's,
//! at Λ = 5 s⁻¹ ([`SLOWEST_RATE`]).

mod common;

use std::f64::consts::PI;

use common::examples::example;
use dob_design::controller::Structure;
use dob_design::controller::{
    Controller, EffortLimits, GainValues, Gains, NumericDynamics, Observer, Reference,
};
use dob_design::rbd;
use dob_design::robot::Robot;
use nalgebra::{DMatrix, DVector, Vector3};

/// Sampling period of the controller (1 kHz).
const H: f64 = 1e-3;
/// RK4 substeps of the plant per period: steps of 0.25 ms against closed-loop rates of at most
/// 30 s⁻¹ make the integration error (≈ (30·2.5e-4)⁵/120 per substep) far below what any
/// assertion resolves.
const SUBSTEPS: usize = 4;
/// The slowest closed-loop rate, Λ = 5 s⁻¹ (module documentation).
const SLOWEST_RATE: f64 = 5.0;
/// End of the reference move; the reference holds its final value afterwards.
const MOVE_DURATION: f64 = 2.0;

fn gravity() -> Vector3<f64> {
    Vector3::new(0.0, 0.0, -9.81)
}

/// The start and the end of the reference move.
fn q_start() -> DVector<f64> {
    DVector::from_vec(vec![-0.5, 0.3])
}

fn q_end() -> DVector<f64> {
    DVector::from_vec(vec![0.7, -0.6])
}

/// An upper envelope of a state decaying for `dt` seconds in a loop whose slowest mode has
/// rate λ = [`SLOWEST_RATE`] and whose other modes are faster: (1 + λ dt) e^{−λ dt}, relative
/// to the largest value before (the factor 1 + λ dt bounds what the faster modes still feed
/// into the slowest one).
fn envelope(dt: f64) -> f64 {
    (1.0 + SLOWEST_RATE * dt) * (-SLOWEST_RATE * dt).exp()
}

/// The modest gains of the module documentation, from M at `q0`.
fn modest_gains(robot: &Robot, q0: &[f64], structure: Structure) -> Gains {
    let n = robot.dof();
    let d = DMatrix::from_diagonal(&rbd::mass_matrix(robot, q0).diagonal());
    let d_inv = DMatrix::from_diagonal(&d.diagonal().map(|x| 1.0 / x));
    let alpha_l = &d * 30.0;
    Gains::from_values(GainValues {
        lambda: DMatrix::identity(n, n) * 5.0,
        k1: &d * 20.0,
        l: alpha_l.clone(),
        k2: &alpha_l * d_inv * &alpha_l * 0.25,
        gamma: 0.1,
        alpha: 1.0,
        epsilon: 1.0,
        structure,
    })
    .expect("valid gains")
}

/// A cycloidal move from [`q_start`] to [`q_end`] over [`MOVE_DURATION`] (the reference
/// profile of controller.md §9), then a hold: (q_d, q̇_d, q̈_d) at `t`.
fn reference(t: f64) -> [DVector<f64>; 3] {
    let delta = q_end() - q_start();
    if t >= MOVE_DURATION {
        return [q_end(), DVector::zeros(2), DVector::zeros(2)];
    }
    let w = 2.0 * PI * t / MOVE_DURATION;
    [
        q_start() + &delta * (t / MOVE_DURATION - w.sin() / (2.0 * PI)),
        &delta * ((1.0 - w.cos()) / MOVE_DURATION),
        &delta * (2.0 * PI * w.sin() / MOVE_DURATION.powi(2)),
    ]
}

/// τd(t) = a + b t.
#[derive(Clone, Copy)]
struct Disturbance {
    a: [f64; 2],
    b: [f64; 2],
}

impl Disturbance {
    fn at(&self, t: f64) -> DVector<f64> {
        DVector::from_fn(2, |i, _| self.a[i] + self.b[i] * t)
    }

    fn rate(&self) -> DVector<f64> {
        DVector::from_column_slice(&self.b)
    }
}

const CONSTANT: Disturbance = Disturbance {
    a: [2.0, -1.0],
    b: [0.0, 0.0],
};

const RAMP: Disturbance = Disturbance {
    a: [2.0, -1.0],
    b: [1.0, 0.5],
};

/// One period of the plant M q̈ + C q̇ + G + τd = τ from t0 under the held torque `tau`.
fn plant_period(
    robot: &Robot,
    state: &mut (DVector<f64>, DVector<f64>),
    tau: &DVector<f64>,
    disturbance: Disturbance,
    t0: f64,
) {
    let acceleration = |t: f64, q: &DVector<f64>, qd: &DVector<f64>| {
        let net = tau - disturbance.at(t);
        rbd::forward_dynamics(
            robot,
            q.as_slice(),
            qd.as_slice(),
            net.as_slice(),
            &gravity(),
        )
    };
    let dt = H / SUBSTEPS as f64;
    for i in 0..SUBSTEPS {
        let t = t0 + i as f64 * dt;
        let (q, qd) = (&state.0, &state.1);
        let k1 = (qd.clone(), acceleration(t, q, qd));
        let (q2, qd2) = (q + &k1.0 * (dt / 2.0), qd + &k1.1 * (dt / 2.0));
        let k2 = (qd2.clone(), acceleration(t + dt / 2.0, &q2, &qd2));
        let (q3, qd3) = (q + &k2.0 * (dt / 2.0), qd + &k2.1 * (dt / 2.0));
        let k3 = (qd3.clone(), acceleration(t + dt / 2.0, &q3, &qd3));
        let (q4, qd4) = (q + &k3.0 * dt, qd + &k3.1 * dt);
        let k4 = (qd4.clone(), acceleration(t + dt, &q4, &qd4));
        state.0 += (k1.0 + k2.0 * 2.0 + k3.0 * 2.0 + k4.0) * (dt / 6.0);
        state.1 += (k1.1 + k2.1 * 2.0 + k3.1 * 2.0 + k4.1) * (dt / 6.0);
    }
}

/// How the torque reaches the plant.
#[derive(Clone, Copy)]
enum Drive {
    /// As returned by the controller.
    Direct,
    /// The controller saturates to these limits itself.
    ControllerLimits([f64; 2]),
    /// The drive clamps to these limits without telling the controller (the wind-up mistake
    /// §4 warns about).
    SilentClamp([f64; 2]),
}

/// What one step saw.
struct Sample {
    t: f64,
    /// z1 = q − q_d.
    z1: DVector<f64>,
    /// τ̂d of the step.
    estimate: DVector<f64>,
    /// True when some joint's applied torque sat at its limit.
    saturated: bool,
}

fn simulate(
    structure: Structure,
    observer: Observer,
    disturbance: Disturbance,
    drive: Drive,
    duration: f64,
) -> Vec<Sample> {
    let robot = example("planar_2link");
    let gains = modest_gains(&robot, q_start().as_slice(), structure);
    let limits = match drive {
        Drive::ControllerLimits(limits) => {
            EffortLimits::new(limits.iter().map(|&e| Some(e)).collect()).expect("limits")
        }
        Drive::Direct | Drive::SilentClamp(_) => EffortLimits::unlimited(2),
    };
    let dynamics = NumericDynamics {
        robot: robot.clone(),
        gravity: gravity(),
    };
    let mut controller = Controller::new(dynamics, gains, observer, limits, H).expect("controller");
    let mut state = (q_start(), DVector::zeros(2));
    let steps = (duration / H).round() as usize;
    let mut samples = Vec::with_capacity(steps);
    for k in 0..steps {
        let t = k as f64 * H;
        let [q_d, qd_d, qdd_d] = reference(t);
        let returned = controller
            .step(
                state.0.as_slice(),
                state.1.as_slice(),
                &Reference {
                    q: q_d.as_slice(),
                    qd: qd_d.as_slice(),
                    qdd: qdd_d.as_slice(),
                },
            )
            .expect("lengths match");
        let (applied, saturated) = match drive {
            Drive::Direct => (returned, false),
            Drive::ControllerLimits(limits) => {
                let at_limit = returned.iter().zip(&limits).any(|(t, e)| t.abs() == *e);
                (returned, at_limit)
            }
            Drive::SilentClamp(limits) => {
                let clamped = DVector::from_fn(2, |i, _| returned[i].clamp(-limits[i], limits[i]));
                let at_limit = clamped != returned;
                (clamped, at_limit)
            }
        };
        samples.push(Sample {
            t,
            z1: &state.0 - q_d,
            estimate: controller
                .disturbance_estimate()
                .expect("finite steps do not fault")
                .clone(),
            saturated,
        });
        plant_period(&robot, &mut state, &applied, disturbance, t);
    }
    samples
}

fn largest_z1(samples: &[Sample]) -> f64 {
    samples.iter().map(|s| s.z1.amax()).fold(0.0, f64::max)
}

/// Constant τd: τ̂d → τd and z1 → 0. After the move the loop is autonomous about its exact
/// equilibrium (q = q_d, q̇ = 0 and τ̂d = τd: χ constant needs â = M⁻¹(τd − τ̂d) = 0, then ζ
/// constant needs z2 = 0), so both decay within the [`envelope`] of the 2 s after the move.
#[test]
fn constant_disturbance_is_estimated_and_the_error_vanishes() {
    let duration = 4.0;
    for structure in [Structure::Paper, Structure::Weighted] {
        let samples = simulate(
            structure,
            Observer::TwoStage,
            CONSTANT,
            Drive::Direct,
            duration,
        );
        let last = samples.last().expect("steps ran");
        let decay = envelope(last.t - MOVE_DURATION);
        let tau_d = CONSTANT.at(0.0);
        let estimate_error = (&last.estimate - &tau_d).amax();
        assert!(
            estimate_error <= decay * tau_d.amax(),
            "{structure:?}: |τ̂d − τd| = {estimate_error:e} above {:e}",
            decay * tau_d.amax()
        );
        let z1 = last.z1.amax();
        let bound = decay * largest_z1(&samples);
        assert!(z1 <= bound, "{structure:?}: |z1| = {z1:e} above {bound:e}");
    }
}

/// The steady state of the stage-1 observer under τ̇d = b with the arm held at q_f (q̇ = 0,
/// C = 0), from §3–§4: the plant at rest needs K1 z2 = −τ̃, and ζ steady needs
/// b = αL M⁻¹ τ̃ + (γ/α) W K1⁻¹ τ̃, so τ̃ = (αL M⁻¹ + (γ/α) W K1⁻¹)⁻¹ b and z1 = Λ⁻¹ z2 =
/// −Λ⁻¹ K1⁻¹ τ̃. (Sampling leaves this unchanged: the held torque meets the ramp's mean over
/// each period, which shifts τ̂d by b h/2 but not z1.)
fn stage_one_steady_z1(robot: &Robot, gains: &Gains, rate: &DVector<f64>) -> DVector<f64> {
    let m = rbd::mass_matrix(robot, q_end().as_slice());
    let m_inv = m.clone().try_inverse().expect("M invertible");
    let k1_inv = gains
        .observer()
        .expect("observer gains")
        .k1()
        .clone()
        .try_inverse()
        .expect("K1 invertible");
    let w = match gains.structure() {
        Structure::Weighted => m,
        Structure::Paper | Structure::Momentum => DMatrix::identity(2, 2),
    };
    let coupling = gains.gamma() / gains.alpha();
    let rate_matrix = gains.observer().expect("observer gains").l() * gains.alpha() * m_inv
        + w * &k1_inv * coupling;
    let tau_tilde = rate_matrix.try_inverse().expect("invertible") * rate;
    let lambda_inv = gains.lambda().clone().try_inverse().expect("Λ invertible");
    -(lambda_inv * k1_inv * tau_tilde)
}

/// A ramp τd = a + b t: stage 1 keeps the steady error of [`stage_one_steady_z1`], the
/// two-stage observer tracks the ramp.
///
/// * Stage 1's final z1 matches the closed form to 1 %: what the closed form neglects is M's
///   change over the offset z1 itself (|∂M/∂q|·|z1| ≈ 1e-3 of M) and sampling effects of order
///   h²·(αL/M)² ≈ 1e-3.
/// * Two-stage: the estimate settles on τd(t_k + h/2), the mean of the ramp over the period
///   the torque is held; residuals are the decayed transient (envelope(4 s)·|τd(0)| ≈ 1e-7)
///   and the position ripple within a period (≈ b h³/M ≈ 1e-9 rad) times |∂G/∂q| ≈ 20 N·m/rad,
///   both below 1e-6 N·m, which is 1/500 of the half-period offset b h/2 it resolves.
/// * Two-stage's remaining z1 is a sampling effect: within each period the held torque is
///   first above, then below the ramp, so the arm creeps by ≈ M⁻¹ b h³/12 per period, which the
///   loop counters with z1 of order M⁻¹ b h²/(12 Λ). Against stage 1's M b/(αL K1 Λ) the ratio
///   is ≈ 12 M²/(αL K1 h²) = 12/(30·20·1e-6) = 2e4; 1e3 is asserted, leaving a factor 20 for
///   the coupling between the joints.
#[test]
fn ramp_disturbance_two_stage_tracks_stage_one_keeps_a_steady_error() {
    let duration = 6.0;
    let robot = example("planar_2link");
    for structure in [Structure::Paper, Structure::Weighted] {
        let stage_one = simulate(structure, Observer::StageOne, RAMP, Drive::Direct, duration);
        let two_stage = simulate(structure, Observer::TwoStage, RAMP, Drive::Direct, duration);
        let gains = modest_gains(&robot, q_start().as_slice(), structure);
        let predicted = stage_one_steady_z1(&robot, &gains, &RAMP.rate());
        let stage_one_last = stage_one.last().expect("steps ran");
        let mismatch = (&stage_one_last.z1 - &predicted).amax() / predicted.amax();
        assert!(
            mismatch <= 1e-2,
            "{structure:?}: stage-1 z1 {} vs closed form {predicted} (relative {mismatch:e})",
            stage_one_last.z1
        );

        let last = two_stage.last().expect("steps ran");
        let mid_period = RAMP.at(last.t + H / 2.0);
        let estimate_error = (&last.estimate - mid_period).amax();
        assert!(
            estimate_error <= 1e-6,
            "{structure:?}: |τ̂d − τd(t + h/2)| = {estimate_error:e}"
        );
        let ratio = stage_one_last.z1.amax() / last.z1.amax();
        assert!(
            ratio >= 1e3,
            "{structure:?}: stage-1 |z1| {:e} is only {ratio:.1} times two-stage |z1| {:e}",
            stage_one_last.z1.amax(),
            last.z1.amax()
        );
    }
}

/// Saturation: with joint 1 limited to 22 N·m (gravity and τd need up to 21.6 N·m at rest,
/// the move asks for 25) and joint 2 to 4.5 N·m, the limit is active for much of the move.
/// Because â uses the applied torque, the observer does not see the missing torque as a
/// disturbance: its error stays within the start-up transient |τ̃d| ≤ |τd| (critically damped
/// per joint, no overshoot; 10 % for the coupling of the joints through M and the
/// (γ/α) W z2 term, whose size is (γ/α)|W z2| M/(αL) ≈ 0.3 % of |τd| here), and z1 recovers
/// within the [`envelope`] of the time since the last saturated step. The same loop with the
/// drive clamping silently (the controller believing its own torque was applied) winds up
/// during the move.
#[test]
fn saturation_does_not_wind_the_observer_up() {
    let limits = [22.0, 4.5];
    let duration = 5.0;
    let tau_d = CONSTANT.at(0.0).amax();
    for structure in [Structure::Paper, Structure::Weighted] {
        let samples = simulate(
            structure,
            Observer::TwoStage,
            CONSTANT,
            Drive::ControllerLimits(limits),
            duration,
        );
        let saturated: Vec<&Sample> = samples.iter().filter(|s| s.saturated).collect();
        assert!(
            saturated.len() >= 500,
            "{structure:?}: only {} saturated steps",
            saturated.len()
        );
        let worst = samples
            .iter()
            .map(|s| (&s.estimate - CONSTANT.at(s.t)).amax())
            .fold(0.0, f64::max);
        assert!(worst <= 1.1 * tau_d, "{structure:?}: |τ̃d| reached {worst}");
        let last_saturated = saturated.last().expect("saturated").t;
        let last = samples.last().expect("steps ran");
        let bound = envelope(last.t - last_saturated) * largest_z1(&samples);
        assert!(
            last.z1.amax() <= bound,
            "{structure:?}: |z1| = {:e} above {bound:e} after saturation",
            last.z1.amax()
        );

        let wound_up = simulate(
            structure,
            Observer::TwoStage,
            CONSTANT,
            Drive::SilentClamp(limits),
            MOVE_DURATION,
        );
        let worst_wound_up = wound_up
            .iter()
            .map(|s| (&s.estimate - CONSTANT.at(s.t)).amax())
            .fold(0.0, f64::max);
        assert!(
            worst_wound_up > 100.0 * tau_d,
            "{structure:?}: the silently clamped loop did not wind up ({worst_wound_up})"
        );
    }
}

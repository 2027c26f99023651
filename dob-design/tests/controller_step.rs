//! One step of the reference controller against the contract in the documentation of
//! `dob_design::controller`, on the 2-link arm and the SCARA of `examples/urdf/`: the numeric
//! model against independent RNEA identities, the first step, the observer update, the torque
//! actually applied and the fault behaviour.

mod common;

use common::examples::example;
use common::Rng;
use dob_design::controller::Structure;
use dob_design::controller::{
    Controller, ControllerError, Dynamics, EffortLimits, Fault, GainValues, Gains, NumericDynamics,
    Observer, ObserverState, Reference, Signal,
};
use dob_design::rbd;
use dob_design::robot::Robot;
use nalgebra::{DMatrix, DVector, Vector3};

const ROBOTS: [&str; 2] = ["planar_2link", "scara"];
const STRUCTURES: [Structure; 2] = [Structure::Paper, Structure::Weighted];
const OBSERVERS: [Observer; 2] = [Observer::TwoStage, Observer::StageOne];

fn gravity() -> Vector3<f64> {
    Vector3::new(0.0, 0.0, -9.81)
}

fn numeric(robot: &Robot) -> NumericDynamics {
    NumericDynamics {
        robot: robot.clone(),
        gravity: gravity(),
    }
}

fn vector(v: &[f64]) -> DVector<f64> {
    DVector::from_column_slice(v)
}

/// A full symmetric positive definite matrix, scale·(I + A Aᵀ/n) with A uniform in [−1, 1]
/// (A Aᵀ is exactly symmetric in floating point: both triangles sum the same products).
fn spd(rng: &mut Rng, n: usize, scale: f64) -> DMatrix<f64> {
    let a = DMatrix::from_fn(n, n, |_, _| rng.uniform(-1.0, 1.0));
    (DMatrix::identity(n, n) + &a * a.transpose() / n as f64) * scale
}

/// Gains with full matrices, so a transposed or misplaced product shows.
fn full_gains(rng: &mut Rng, n: usize, structure: Structure) -> Gains {
    Gains::from_values(GainValues {
        lambda: spd(rng, n, 5.0),
        k1: spd(rng, n, 20.0),
        l: spd(rng, n, 30.0),
        k2: spd(rng, n, 200.0),
        gamma: 0.3,
        alpha: 1.5,
        epsilon: 1.0,
        structure,
    })
    .expect("valid gains")
}

/// A measurement and a reference.
struct Sample {
    q: Vec<f64>,
    qd: Vec<f64>,
    q_d: Vec<f64>,
    qd_d: Vec<f64>,
    qdd_d: Vec<f64>,
}

impl Sample {
    fn random(rng: &mut Rng, n: usize) -> Sample {
        Sample {
            q: rng.values(n, 1.0),
            qd: rng.values(n, 1.0),
            q_d: rng.values(n, 1.0),
            qd_d: rng.values(n, 1.0),
            qdd_d: rng.values(n, 2.0),
        }
    }

    fn reference(&self) -> Reference<'_> {
        Reference {
            q: &self.q_d,
            qd: &self.qd_d,
            qdd: &self.qdd_d,
        }
    }
}

/// §2 and the control law (2) without τ̂d, from rbd's M, C, G directly:
/// (M q̈r + C q̇r + G − K1 z2, z2).
fn law_without_estimate(robot: &Robot, gains: &Gains, s: &Sample) -> (DVector<f64>, DVector<f64>) {
    let lambda = gains.lambda();
    let z1 = vector(&s.q) - vector(&s.q_d);
    let z2 = vector(&s.qd) - vector(&s.qd_d) + lambda * &z1;
    let qd_r = vector(&s.qd_d) - lambda * &z1;
    let qdd_r = vector(&s.qdd_d) - lambda * (vector(&s.qd) - vector(&s.qd_d));
    let tau = rbd::mass_matrix(robot, &s.q) * qdd_r
        + rbd::coriolis_matrix(robot, &s.q, &s.qd) * qd_r
        + rbd::gravity_torques(robot, &s.q, &gravity())
        - gains.observer().expect("observer gains").k1() * &z2;
    (tau, z2)
}

/// Rounding of the independent recomputations: the controller and the tests form the same
/// quantities with other algorithms (ABA against a Cholesky solve, RNEA against M, C, G), which
/// agree to cond(M)·ε·(size of the terms) (rbd's own identities hold to 1e-10 of the largest
/// term; cond(M) ≈ 260 for the SCARA). 1e-10 of the largest term involved covers that.
const REL: f64 = 1e-10;

fn assert_close(what: &str, got: &DVector<f64>, expected: &DVector<f64>, scale: f64) {
    let diff = (got - expected).amax();
    assert!(
        diff <= REL * scale,
        "{what}: {got} vs {expected} (difference {diff:e}, scale {scale:e})"
    );
}

/// The numeric model against RNEA alone. C(q, q̇) q̇r is symmetric bilinear in (q̇, q̇r) for
/// the Christoffel C (its symbols Γ_kij are symmetric in i, j), so with b(v) = RNEA(q, v, 0)
/// = C(q, v) v + G it is ¼ (b(q̇ + q̇r) − b(q̇ − q̇r)) — an identity that fails for any other
/// factorisation; M q̈r = RNEA(q, 0, q̈r) − G. And â must satisfy RNEA(q, q̇, â) = τ − τ̂d.
#[test]
fn numeric_dynamics_agrees_with_rnea() {
    let mut rng = Rng::new(11);
    for name in ROBOTS {
        let robot = example(name);
        let dynamics = numeric(&robot);
        let n = robot.dof();
        for _ in 0..20 {
            let [q, qd, qd_r, qdd_r, tau, tau_hat] = [(); 6].map(|_| rng.values(n, 2.0));
            let zero = vec![0.0; n];
            let rnea = |v: &[f64], a: &[f64]| rbd::inverse_dynamics(&robot, &q, v, a, &gravity());
            let plus: Vec<f64> = qd.iter().zip(&qd_r).map(|(a, b)| a + b).collect();
            let minus: Vec<f64> = qd.iter().zip(&qd_r).map(|(a, b)| a - b).collect();
            let expected = rnea(&zero, &qdd_r) + (rnea(&plus, &zero) - rnea(&minus, &zero)) / 4.0;
            let got = dynamics.reference_torque(&q, &qd, &qd_r, &qdd_r);
            let scale = rnea(&plus, &qdd_r).amax().max(rnea(&zero, &zero).amax());
            assert_close(&format!("{name} reference torque"), &got, &expected, scale);

            let a_hat = dynamics.acceleration(&q, &qd, &tau, &tau_hat);
            let net = vector(&tau) - vector(&tau_hat);
            let residual = rnea(&qd, a_hat.as_slice());
            let m = rbd::mass_matrix(&robot, &q);
            let scale = net.amax() + m.amax() * a_hat.amax();
            assert_close(&format!("{name} acceleration"), &residual, &net, scale);
        }
    }
}

/// After the start (§4) τ̂d = 0 exactly, so the first step returns the law (2) without
/// estimate, saturated by the effort limits.
#[test]
fn first_step_after_reset_is_the_reference_torque_minus_k1_z2() {
    let mut rng = Rng::new(12);
    for name in ROBOTS {
        let robot = example(name);
        let n = robot.dof();
        for structure in STRUCTURES {
            for observer in OBSERVERS {
                let gains = full_gains(&mut rng_fork(&mut rng), n, structure);
                let s = Sample::random(&mut rng, n);
                let (expected, _) = law_without_estimate(&robot, &gains, &s);
                // The limit of joint 0 binds, the others are free.
                let mut limits = vec![None; n];
                limits[0] = Some(0.5 * expected[0].abs());
                let limited = EffortLimits::new(limits).expect("limits");
                for (effort, saturate) in [(EffortLimits::unlimited(n), false), (limited, true)] {
                    let mut controller =
                        Controller::new(numeric(&robot), gains.clone(), observer, effort, 1e-3)
                            .expect("controller");
                    controller.reset(&s.q, &s.qd).expect("finite");
                    assert_start(&gains, observer, controller.observer_state(), &s.qd);
                    let tau = controller.step(&s.q, &s.qd, &s.reference()).expect("sizes");
                    let mut wanted = expected.clone();
                    if saturate {
                        wanted[0] = 0.5 * expected[0].abs() * expected[0].signum();
                    }
                    assert_close(
                        &format!("{name} {structure:?} {observer:?} saturated {saturate}"),
                        &tau,
                        &wanted,
                        expected.amax(),
                    );
                    let estimate = controller.disturbance_estimate().expect("a step ran");
                    assert!(estimate.iter().all(|&x| x == 0.0), "τ̂d = {estimate}");
                }
            }
        }
    }
}

/// The start of §4 at velocity `qd`: τ̂d = ζ − αL q̇ and η̂ = χ − K2 q̇ vanish there, and χ
/// exists exactly for the two-stage observer.
fn assert_start(gains: &Gains, observer: Observer, state: Option<&ObserverState>, qd: &[f64]) {
    let state = state.expect("started");
    assert_eq!(state.chi.is_some(), observer == Observer::TwoStage);
    let qd = vector(qd);
    let alpha_l_qd = gains.observer().expect("observer gains").l() * gains.alpha() * &qd;
    assert_close(
        "τ̂d at the start",
        &state.zeta,
        &alpha_l_qd,
        alpha_l_qd.amax(),
    );
    if let Some(chi) = &state.chi {
        let k2_qd = gains.observer().expect("observer gains").k2() * &qd;
        assert_close("η̂ at the start", chi, &k2_qd, k2_qd.amax());
    }
}

/// A separate generator for the gains, so each case draws the same samples whatever the gains.
fn rng_fork(rng: &mut Rng) -> Rng {
    Rng::new(rng.next_u64())
}

/// A controller that was never started starts itself from its first measurement: its first
/// step is bit for bit that of a controller reset with the same velocity.
#[test]
fn an_unstarted_controller_starts_from_its_first_measurement() {
    let mut rng = Rng::new(13);
    let robot = example("scara");
    let gains = full_gains(&mut rng, 4, Structure::Weighted);
    let s = Sample::random(&mut rng, 4);
    let make = || {
        Controller::new(
            numeric(&robot),
            gains.clone(),
            Observer::TwoStage,
            EffortLimits::unlimited(4),
            1e-3,
        )
        .expect("controller")
    };
    let mut fresh = make();
    assert!(fresh.observer_state().is_none());
    let mut reset = make();
    reset.reset(&s.q, &s.qd).expect("finite");
    let first = fresh.step(&s.q, &s.qd, &s.reference()).expect("sizes");
    assert_eq!(
        first,
        reset.step(&s.q, &s.qd, &s.reference()).expect("sizes")
    );
    assert_eq!(fresh.observer_state(), reset.observer_state());
}

/// One observer update recomputed from rbd and the contract: from the state (ζ, χ) before the
/// step, τ̂d = ζ − αL q̇, η̂ = χ − K2 q̇, τ = law + τ̂d, â = M⁻¹(τ_applied − C q̇ − G − τ̂d) by a
/// Cholesky solve, ζ⁺ = ζ + h(η̂ + αL â − (γ/α) W z2), χ⁺ = χ + h K2 â.
struct Expected {
    tau: DVector<f64>,
    tau_hat: DVector<f64>,
    a_hat: DVector<f64>,
    after: ObserverState,
    /// The size of the terms, for the tolerance.
    scale: f64,
}

fn expected_update(
    robot: &Robot,
    gains: &Gains,
    before: &ObserverState,
    s: &Sample,
    applied: Option<&DVector<f64>>,
    h: f64,
) -> Expected {
    let (law, z2) = law_without_estimate(robot, gains, s);
    let qd = vector(&s.qd);
    let alpha_l = gains.observer().expect("observer gains").l() * gains.alpha();
    let tau_hat = &before.zeta - &alpha_l * &qd;
    let eta_hat = match &before.chi {
        Some(chi) => chi - gains.observer().expect("observer gains").k2() * &qd,
        None => DVector::zeros(qd.len()),
    };
    let tau = law + &tau_hat;
    let tau_applied = applied.unwrap_or(&tau);
    let m = rbd::mass_matrix(robot, &s.q);
    let bias = rbd::coriolis_matrix(robot, &s.q, &s.qd) * &qd
        + rbd::gravity_torques(robot, &s.q, &gravity());
    let a_hat = m
        .clone()
        .cholesky()
        .expect("M positive definite")
        .solve(&(tau_applied - &bias - &tau_hat));
    let weighted_z2 = match gains.structure() {
        Structure::Weighted => &m * z2,
        Structure::Paper | Structure::Momentum => z2,
    };
    let coupling = gains.gamma() / gains.alpha();
    let rate = &eta_hat + &alpha_l * &a_hat - &weighted_z2 * coupling;
    let after = ObserverState {
        zeta: &before.zeta + &rate * h,
        chi: before
            .chi
            .as_ref()
            .map(|chi| chi + gains.observer().expect("observer gains").k2() * &a_hat * h),
    };
    let scale = [
        before.zeta.amax(),
        tau.amax(),
        tau_applied.amax(),
        bias.amax(),
        (&alpha_l * &a_hat).amax(),
        eta_hat.amax(),
        weighted_z2.amax() * coupling,
    ]
    .into_iter()
    .fold(0.0, f64::max);
    Expected {
        tau,
        tau_hat,
        a_hat,
        after,
        scale,
    }
}

fn assert_state_close(what: &str, got: &ObserverState, expected: &ObserverState, scale: f64) {
    assert_close(&format!("{what} ζ"), &got.zeta, &expected.zeta, scale);
    match (&got.chi, &expected.chi) {
        (Some(got), Some(expected)) => assert_close(&format!("{what} χ"), got, expected, scale),
        (None, None) => {}
        _ => panic!("{what}: χ present in one state only"),
    }
}

/// Three steps, each checked against [`expected_update`] from the state the previous one left.
/// The start is at a velocity other than the first measurement's, so τ̂d and η̂ are non-zero
/// from the first step on; h = 10 ms makes the increments large against rounding. After each
/// step the drive reports a torque 0.3 N·m off on every joint, and the corrected update must be
/// the one the contract gives for that torque.
#[test]
fn observer_update_is_forward_euler_of_4_and_5_for_the_applied_torque() {
    let h = 1e-2;
    let mut rng = Rng::new(14);
    for name in ROBOTS {
        let robot = example(name);
        let n = robot.dof();
        for structure in STRUCTURES {
            for observer in OBSERVERS {
                let gains = full_gains(&mut rng_fork(&mut rng), n, structure);
                let mut controller = Controller::new(
                    numeric(&robot),
                    gains.clone(),
                    observer,
                    EffortLimits::unlimited(n),
                    h,
                )
                .expect("controller");
                controller
                    .reset(&rng.values(n, 1.0), &rng.values(n, 1.0))
                    .expect("finite");
                for k in 0..3 {
                    let what = format!("{name} {structure:?} {observer:?} step {k}");
                    let s = Sample::random(&mut rng, n);
                    let before = controller.observer_state().expect("started").clone();
                    let tau = controller.step(&s.q, &s.qd, &s.reference()).expect("sizes");
                    let e = expected_update(&robot, &gains, &before, &s, None, h);
                    assert_close(&format!("{what} τ"), &tau, &e.tau, e.scale);
                    let tau_hat = controller.disturbance_estimate().expect("a step ran");
                    assert_close(&format!("{what} τ̂d"), tau_hat, &e.tau_hat, e.scale);
                    let a_hat = controller.acceleration_estimate().expect("a step ran");
                    assert_close(&format!("{what} â"), a_hat, &e.a_hat, e.scale);
                    let after = controller.observer_state().expect("started");
                    assert_state_close(&what, after, &e.after, e.scale);

                    let real = tau.add_scalar(0.3);
                    controller
                        .applied_torque(real.as_slice())
                        .expect("a step ran");
                    let e = expected_update(&robot, &gains, &before, &s, Some(&real), h);
                    let after = controller.observer_state().expect("started");
                    assert_state_close(&format!("{what} reported"), after, &e.after, e.scale);
                }
            }
        }
    }
}

/// A smooth synthetic measurement and reference at step k (the controller does not need them
/// to come from a plant), large enough to drive the SCARA's torques past the limits below.
fn synthetic(k: usize, n: usize) -> Sample {
    let t = k as f64 * 1e-2;
    let wave = |phase: f64, amplitude: f64| -> Vec<f64> {
        (0..n)
            .map(|i| amplitude * (t * (1.0 + i as f64) + phase).sin())
            .collect()
    };
    Sample {
        q: wave(0.3, 1.0),
        qd: wave(1.1, 2.0),
        q_d: wave(0.0, 1.2),
        qd_d: wave(0.7, 1.5),
        qdd_d: wave(2.0, 3.0),
    }
}

/// Reporting the clamped torque to an unlimited controller is bit for bit the same as letting
/// the controller saturate: same torques after the drive's clamp, same (ζ, χ), same â.
#[test]
fn reporting_the_clamped_torque_equals_saturating_inside() {
    let robot = example("scara");
    let limits = [30.0, 10.0, 40.0, 1.0];
    let mut rng = Rng::new(15);
    for structure in STRUCTURES {
        for observer in OBSERVERS {
            let gains = full_gains(&mut rng, 4, structure);
            let make = |effort| {
                Controller::new(numeric(&robot), gains.clone(), observer, effort, 1e-3)
                    .expect("controller")
            };
            let mut reporting = make(EffortLimits::unlimited(4));
            let mut limited =
                make(EffortLimits::new(limits.iter().map(|&e| Some(e)).collect()).expect("limits"));
            let mut clamped_steps = 0;
            for k in 0..300 {
                let s = synthetic(k, 4);
                let wanted = reporting.step(&s.q, &s.qd, &s.reference()).expect("sizes");
                let applied = DVector::from_fn(4, |i, _| wanted[i].clamp(-limits[i], limits[i]));
                if applied != wanted {
                    clamped_steps += 1;
                }
                reporting
                    .applied_torque(applied.as_slice())
                    .expect("a step ran");
                let saturated = limited.step(&s.q, &s.qd, &s.reference()).expect("sizes");
                assert_eq!(applied, saturated, "{structure:?} {observer:?} step {k}");
                assert_eq!(reporting.observer_state(), limited.observer_state());
                assert_eq!(
                    reporting.acceleration_estimate(),
                    limited.acceleration_estimate()
                );
            }
            assert!(clamped_steps >= 30, "only {clamped_steps} steps saturated");
        }
    }
}

/// The last report wins: reporting x and then y is reporting y alone; reporting the torque the
/// step returned changes nothing.
#[test]
fn the_last_report_wins() {
    let robot = example("planar_2link");
    let mut rng = Rng::new(16);
    let gains = full_gains(&mut rng, 2, Structure::Weighted);
    let make = || {
        Controller::new(
            numeric(&robot),
            gains.clone(),
            Observer::TwoStage,
            EffortLimits::unlimited(2),
            1e-3,
        )
        .expect("controller")
    };
    let (mut twice, mut once) = (make(), make());
    for k in 0..5 {
        let s = synthetic(k, 2);
        let tau = twice.step(&s.q, &s.qd, &s.reference()).expect("sizes");
        once.step(&s.q, &s.qd, &s.reference()).expect("sizes");
        let unchanged = twice.observer_state().cloned();
        twice.applied_torque(tau.as_slice()).expect("a step ran");
        assert_eq!(twice.observer_state().cloned(), unchanged);
        twice.applied_torque(&[7.0, -3.0]).expect("a step ran");
        twice.applied_torque(&[1.0, 2.0]).expect("a step ran");
        once.applied_torque(&[1.0, 2.0]).expect("a step ran");
        assert_eq!(twice.observer_state(), once.observer_state());
        assert_eq!(twice.acceleration_estimate(), once.acceleration_estimate());
    }
}

fn two_link_controller(rng: &mut Rng) -> Controller<NumericDynamics> {
    let robot = example("planar_2link");
    Controller::new(
        numeric(&robot),
        full_gains(rng, 2, Structure::Paper),
        Observer::TwoStage,
        EffortLimits::unlimited(2),
        1e-3,
    )
    .expect("controller")
}

/// With no update to correct (before any step, after a reset or a restore, after a faulted
/// step), and for bad torques, `applied_torque` is an error and changes nothing.
#[test]
fn applied_torque_without_an_update_or_with_a_bad_torque_is_refused() {
    let mut rng = Rng::new(17);
    let mut controller = two_link_controller(&mut rng);
    assert_eq!(
        controller.applied_torque(&[1.0, 1.0]),
        Err(ControllerError::NoUpdateToCorrect)
    );
    assert!(controller.observer_state().is_none());
    let s = synthetic(0, 2);
    controller.step(&s.q, &s.qd, &s.reference()).expect("sizes");
    let state = controller.observer_state().cloned();
    assert_eq!(
        controller.applied_torque(&[1.0]),
        Err(ControllerError::Length {
            signal: Signal::AppliedTorque,
            expected: 2,
            got: 1
        })
    );
    assert_eq!(
        controller.applied_torque(&[f64::NAN, 1.0]),
        Err(ControllerError::NonFinite {
            signal: Signal::AppliedTorque
        })
    );
    assert_eq!(controller.observer_state().cloned(), state);

    let bad = Sample {
        q: vec![f64::NAN, 0.0],
        ..synthetic(1, 2)
    };
    controller
        .step(&bad.q, &bad.qd, &bad.reference())
        .expect("sizes");
    assert_eq!(
        controller.applied_torque(&[1.0, 1.0]),
        Err(ControllerError::NoUpdateToCorrect)
    );
    assert_eq!(controller.observer_state().cloned(), state);

    controller.step(&s.q, &s.qd, &s.reference()).expect("sizes");
    controller.reset(&s.q, &s.qd).expect("finite");
    let state = controller.observer_state().cloned();
    assert_eq!(
        controller.applied_torque(&[1.0, 1.0]),
        Err(ControllerError::NoUpdateToCorrect)
    );
    assert_eq!(controller.observer_state().cloned(), state);
}

/// The inputs of a step with one entry made non-finite.
fn poisoned(s: &Sample, which: usize, value: f64) -> Sample {
    let mut p = Sample {
        q: s.q.clone(),
        qd: s.qd.clone(),
        q_d: s.q_d.clone(),
        qd_d: s.qd_d.clone(),
        qdd_d: s.qdd_d.clone(),
    };
    let field = match which {
        0 => &mut p.q,
        1 => &mut p.qd,
        2 => &mut p.q_d,
        3 => &mut p.qd_d,
        _ => &mut p.qdd_d,
    };
    field[1] = value;
    p
}

/// A NaN or an infinity in any input: the step returns the torque the previous step returned,
/// (ζ, χ) stay bit for bit, the fault is recorded, and the next finite step is bit for bit that
/// of a twin controller that never saw the faulty input.
#[test]
fn non_finite_input_holds_the_torque_and_leaves_the_observer_alone() {
    let mut rng = Rng::new(18);
    let mut controller = two_link_controller(&mut rng);
    let mut twin = controller.clone();
    let mut last = DVector::zeros(2);
    for k in 0..5 {
        let s = synthetic(k, 2);
        last = controller.step(&s.q, &s.qd, &s.reference()).expect("sizes");
        twin.step(&s.q, &s.qd, &s.reference()).expect("sizes");
    }
    let state = controller.observer_state().cloned();
    let s = synthetic(5, 2);
    let bad_values = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
    for (count, which) in (0..5).enumerate() {
        let bad = poisoned(&s, which, bad_values[count % 3]);
        let held = controller
            .step(&bad.q, &bad.qd, &bad.reference())
            .expect("sizes");
        assert_eq!(held, last, "input {which}");
        assert_eq!(controller.observer_state().cloned(), state);
        assert_eq!(controller.last_fault(), Some(Fault::NonFiniteInput));
        assert_eq!(controller.fault_count(), count as u64 + 1);
        assert!(controller.disturbance_estimate().is_none());
    }
    let next = controller.step(&s.q, &s.qd, &s.reference()).expect("sizes");
    assert_eq!(next, twin.step(&s.q, &s.qd, &s.reference()).expect("sizes"));
    assert_eq!(controller.observer_state(), twin.observer_state());
    assert_eq!(controller.last_fault(), None);
    assert_eq!(controller.fault_count(), 5);
}

/// Before any step the held torque is zero and a faulted first step does not start the
/// controller: its next finite step is that of a fresh controller.
#[test]
fn a_fault_before_any_step_returns_zero_and_does_not_start() {
    let mut rng = Rng::new(19);
    let mut controller = two_link_controller(&mut rng);
    let mut fresh = controller.clone();
    let s = synthetic(0, 2);
    let bad = poisoned(&s, 1, f64::NAN);
    let held = controller
        .step(&bad.q, &bad.qd, &bad.reference())
        .expect("sizes");
    assert_eq!(held, DVector::zeros(2));
    assert!(controller.observer_state().is_none());
    let tau = controller.step(&s.q, &s.qd, &s.reference()).expect("sizes");
    assert_eq!(tau, fresh.step(&s.q, &s.qd, &s.reference()).expect("sizes"));
}

/// Finite inputs whose torque overflows (a reference of 1e308 makes Λ z1 infinite) are a
/// fault of the result, handled like a non-finite input.
#[test]
fn a_non_finite_result_is_a_fault() {
    let mut rng = Rng::new(20);
    let mut controller = two_link_controller(&mut rng);
    let s = synthetic(0, 2);
    let huge = poisoned(&s, 2, 1e308);
    assert!(huge.q_d.iter().all(|x| x.is_finite()));
    let held = controller
        .step(&huge.q, &huge.qd, &huge.reference())
        .expect("sizes");
    assert_eq!(held, DVector::zeros(2));
    assert_eq!(controller.last_fault(), Some(Fault::NonFiniteResult));
    assert!(controller.observer_state().is_none());
    let last = controller.step(&s.q, &s.qd, &s.reference()).expect("sizes");
    let state = controller.observer_state().cloned();
    let held = controller
        .step(&huge.q, &huge.qd, &huge.reference())
        .expect("sizes");
    assert_eq!(held, last);
    assert_eq!(controller.observer_state().cloned(), state);
    assert_eq!(controller.fault_count(), 2);
}

/// Wrong lengths are errors naming the signal, and change nothing; a state without χ does not
/// fit the two-stage observer.
#[test]
fn wrong_lengths_and_mismatched_states_are_errors() {
    let mut rng = Rng::new(21);
    let mut controller = two_link_controller(&mut rng);
    let s = synthetic(0, 2);
    controller.step(&s.q, &s.qd, &s.reference()).expect("sizes");
    let state = controller.observer_state().cloned();
    let short = [0.0];
    let signals = [
        Signal::Position,
        Signal::Velocity,
        Signal::ReferencePosition,
        Signal::ReferenceVelocity,
        Signal::ReferenceAcceleration,
    ];
    for (which, signal) in signals.into_iter().enumerate() {
        let mut inputs: [&[f64]; 5] = [&s.q, &s.qd, &s.q_d, &s.qd_d, &s.qdd_d];
        inputs[which] = &short;
        let reference = Reference {
            q: inputs[2],
            qd: inputs[3],
            qdd: inputs[4],
        };
        assert_eq!(
            controller.step(inputs[0], inputs[1], &reference),
            Err(ControllerError::Length {
                signal,
                expected: 2,
                got: 1
            })
        );
    }
    assert_eq!(
        controller.reset(&s.q, &short),
        Err(ControllerError::Length {
            signal: Signal::Velocity,
            expected: 2,
            got: 1
        })
    );
    let stage_one_state = ObserverState {
        zeta: DVector::zeros(2),
        chi: None,
    };
    assert_eq!(
        controller.restore(stage_one_state),
        Err(ControllerError::ObserverMismatch {
            observer: Observer::TwoStage
        })
    );
    assert_eq!(controller.observer_state().cloned(), state);
    assert_eq!(controller.fault_count(), 0);
}

//! Energy conservation of unactuated RK4 simulations driven by forward dynamics.
//!
//! With τ = 0 the total energy T + V is a constant of the exact motion, so any drift of the
//! simulated energy is integration error plus any inconsistency between ABA and the energies.
//! Classical RK4 has a global error O(h⁴): for steps h and 2h the drift must stay below a bound
//! set by the step, and shrink by about 2⁴ = 16 when the step halves. An inconsistent forward
//! dynamics (a wrong velocity term, a non-conservative force) leaves a drift that does not
//! vanish with h. Errors that do no work (e.g. in the gyroscopic term v ×* I v) are invisible
//! here; the identities of `rbd_identities.rs` catch those.

mod common;

use common::textbook::Scara;
use common::{random_robot, random_state, Rng, Robot, RobotOptions};
use dob_design::rbd;
use nalgebra::Vector3;

/// Largest |E(t) − E(0)| over the run divided by the largest kinetic energy seen, for an
/// unactuated RK4 simulation of `duration` seconds with step `h`.
fn relative_energy_drift(
    robot: &Robot,
    q0: &[f64],
    qd0: &[f64],
    gravity: &Vector3<f64>,
    h: f64,
    duration: f64,
) -> f64 {
    let n = robot.dof();
    let tau = vec![0.0; n];
    let energy = |q: &[f64], qd: &[f64]| {
        rbd::kinetic_energy(robot, q, qd) + rbd::potential_energy(robot, q, gravity)
    };
    // y = (q, q̇), ẏ = (q̇, q̈(q, q̇, τ = 0)).
    let rate = |y: &[f64]| {
        let qdd = rbd::forward_dynamics(robot, &y[..n], &y[n..], &tau, gravity);
        let mut dy = y[n..].to_vec();
        dy.extend(qdd.iter());
        dy
    };
    let along = |y: &[f64], k: &[f64], s: f64| -> Vec<f64> {
        y.iter().zip(k).map(|(a, b)| a + s * b).collect()
    };
    let mut y: Vec<f64> = q0.iter().chain(qd0).copied().collect();
    let e0 = energy(q0, qd0);
    let (mut drift, mut t_max) = (0.0_f64, rbd::kinetic_energy(robot, q0, qd0));
    for _ in 0..(duration / h).round() as usize {
        let k1 = rate(&y);
        let k2 = rate(&along(&y, &k1, h / 2.0));
        let k3 = rate(&along(&y, &k2, h / 2.0));
        let k4 = rate(&along(&y, &k3, h));
        for i in 0..2 * n {
            y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        drift = drift.max((energy(&y[..n], &y[n..]) - e0).abs());
        t_max = t_max.max(rbd::kinetic_energy(robot, &y[..n], &y[n..]));
    }
    drift / t_max
}

/// The step of the fine run, the duration, and the drift bound at that step. RK4 errs by about
/// (ωh)⁵ per step for motions with rates ω; with joint rates up to ω ≈ 5 rad/s this accumulates
/// to T·ω·(ωh)⁴ ≈ 3·5·(0.01)⁴ ≈ 1.5e-7 over T = 3 s, so 1e-6 of the largest kinetic energy
/// (scaled by (h/STEP)⁴ for the coarse run) is the bound.
const STEP: f64 = 2e-3;
const DURATION: f64 = 3.0;
const BOUND: f64 = 1e-6;
/// Below this the drift is rounding (≈ 1e-16 per step over 1500 steps, relative to E/T), and
/// the h⁴ convergence is no longer visible.
const ROUNDING: f64 = 1e-11;

fn check_conservation(what: &str, robot: &Robot, q0: &[f64], qd0: &[f64]) {
    let gravity = Vector3::new(0.0, 0.0, -9.81);
    let fine = relative_energy_drift(robot, q0, qd0, &gravity, STEP, DURATION);
    let coarse = relative_energy_drift(robot, q0, qd0, &gravity, 2.0 * STEP, DURATION);
    assert!(
        fine <= BOUND,
        "{what}: energy drift {fine:.3e} at h = {STEP}"
    );
    assert!(
        coarse <= 16.0 * BOUND,
        "{what}: energy drift {coarse:.3e} at h = {}",
        2.0 * STEP
    );
    if fine > ROUNDING {
        let ratio = coarse / fine;
        assert!(
            (12.0..=20.0).contains(&ratio),
            "{what}: drift ratio {ratio:.1} for a halved step, RK4 gives 16"
        );
    }
}

fn check_random(options: &RobotOptions) {
    for seed in 0..4 {
        let mut rng = Rng::new(seed);
        let robot = random_robot(&mut rng, options);
        let s = random_state(&mut rng, &robot);
        check_conservation(&format!("{options:?}, seed {seed}"), &robot, &s.q, &s.qd);
    }
}

#[test]
fn random_five_dof_trees_conserve_energy() {
    check_random(&RobotOptions {
        bodies: 5,
        mimic: 0,
        tree: true,
    });
}

/// The mimic path of forward dynamics (CRBA + RNEA + Cholesky) on a 5-DOF robot of 6 bodies.
#[test]
fn random_robots_with_a_mimic_body_conserve_energy() {
    check_random(&RobotOptions {
        bodies: 6,
        mimic: 1,
        tree: true,
    });
}

/// The SCARA of controller.md §9, all joints moving, the prismatic one falling under gravity.
#[test]
fn scara_conserves_energy() {
    let robot = Scara::paper().robot();
    check_conservation(
        "scara",
        &robot,
        &[0.3, -1.0, 0.05, 0.7],
        &[2.5, -3.0, 0.3, 4.0],
    );
}

//! The reference controller's momentum step (controller.md §6c, §7) against the contract
//! written out independently with the numeric reference's M, C and G: two steps from a reset,
//! the observer update in between, the applied-torque correction, and the stage-1 variant.

mod common;

use common::examples::example;
use common::Rng;
use dob_design::controller::{
    Controller, EffortLimits, Gains, MomentumGains, MomentumValues, NumericDynamics, Observer,
    Reference,
};
use dob_design::rbd;
use dob_design::robot::Robot;
use nalgebra::{DMatrix, DVector, Vector3};

const H: f64 = 1e-3;

fn gravity() -> Vector3<f64> {
    Vector3::new(0.0, 0.0, -9.81)
}

fn diagonal(values: Vec<f64>) -> DMatrix<f64> {
    DMatrix::from_diagonal(&DVector::from_vec(values))
}

fn gains(rng: &mut Rng, n: usize) -> MomentumGains {
    let positive = |rng: &mut Rng, scale: f64| {
        diagonal(
            rng.values(n, 1.0)
                .iter()
                .map(|x| scale * (1.5 + x))
                .collect(),
        )
    };
    MomentumGains::new(MomentumValues {
        lambda: positive(rng, 10.0),
        k1: 150.0,
        a: positive(rng, 200.0),
        b: positive(rng, 9000.0),
        gamma: 0.3,
        alpha: 1.7,
        epsilon: 0.2,
    })
    .expect("valid gains")
}

/// One step of the contract from (ζ, χ): the torque (unsaturated) and (ζ⁺, χ⁺), with the
/// applied torque `applied` (the returned one when `None`).
#[allow(clippy::too_many_arguments)]
fn contract(
    robot: &Robot,
    g: &MomentumGains,
    two_stage: bool,
    (zeta, chi): (&DVector<f64>, &DVector<f64>),
    q: &[f64],
    qd: &[f64],
    reference: (&[f64], &[f64], &[f64]),
    applied: Option<&DVector<f64>>,
) -> (DVector<f64>, DVector<f64>, DVector<f64>) {
    let v = |x: &[f64]| DVector::from_column_slice(x);
    let (q_d, qd_d, qdd_d) = (v(reference.0), v(reference.1), v(reference.2));
    let velocity = v(qd);
    let m = rbd::mass_matrix(robot, q);
    let c = rbd::coriolis_matrix(robot, q, qd);
    let gq = rbd::gravity_torques(robot, q, &gravity());
    let z1 = v(q) - &q_d;
    let z2 = &velocity - &qd_d + g.lambda() * &z1;
    let qd_r = &qd_d - g.lambda() * &z1;
    let qdd_r = &qdd_d - g.lambda() * (&velocity - &qd_d);
    let p = &m * &velocity;
    let tau_hat = zeta - g.a() * &p;
    let eta_hat = if two_stage {
        chi - g.b() * &p
    } else {
        DVector::zeros(p.len())
    };
    // (2m): M(q̈r − k1 z2) + C q̇r + G + τ̂d.
    let tau = &m * (&qdd_r - &z2 * g.k1()) + &c * &qd_r + &gq + &tau_hat;
    let tau_a = applied.unwrap_or(&tau);
    // (7): r = τ + Cᵀq̇ − G − τ̂d.
    let r = tau_a + c.transpose() * &velocity - &gq - &tau_hat;
    let zeta_next = zeta + (&eta_hat + g.a() * &r - &z2 * (g.gamma() / g.alpha())) * H;
    let chi_next = if two_stage {
        chi + g.b() * &r * H
    } else {
        chi.clone()
    };
    (tau, zeta_next, chi_next)
}

fn close(what: &str, got: &DVector<f64>, want: &DVector<f64>) {
    let scale = want.amax().max(1.0);
    let diff = (got - want).amax();
    assert!(diff <= 1e-10 * scale, "{what}: {got} against {want}");
}

#[test]
fn two_steps_follow_the_contract_of_the_momentum_structure() {
    let mut rng = Rng::new(5);
    for name in ["planar_2link", "scara", "panda_arm"] {
        let robot = example(name);
        let n = robot.dof();
        for observer in [Observer::TwoStage, Observer::StageOne] {
            let g = gains(&mut rng, n);
            let mut controller = Controller::new(
                NumericDynamics {
                    robot: robot.clone(),
                    gravity: gravity(),
                },
                Gains::Momentum(g.clone()),
                observer,
                EffortLimits::unlimited(n),
                H,
            )
            .expect("controller");
            let two_stage = observer == Observer::TwoStage;
            let (q0, qd0) = (rng.values(n, 1.0), rng.values(n, 1.0));
            controller.reset(&q0, &qd0).expect("finite");
            // The start: ζ = A p0, χ = B p0.
            let p0 = rbd::mass_matrix(&robot, &q0) * DVector::from_column_slice(&qd0);
            let mut zeta = g.a() * &p0;
            let mut chi = g.b() * &p0;
            for k in 0..3 {
                let what = format!("{name} {observer:?} step {k}");
                let (q, qd) = if k == 0 {
                    (q0.clone(), qd0.clone())
                } else {
                    (rng.values(n, 1.0), rng.values(n, 1.0))
                };
                let (q_d, qd_d, qdd_d) =
                    (rng.values(n, 1.0), rng.values(n, 1.0), rng.values(n, 1.0));
                let reference = (q_d.as_slice(), qd_d.as_slice(), qdd_d.as_slice());
                let (tau, zeta_next, chi_next) = contract(
                    &robot,
                    &g,
                    two_stage,
                    (&zeta, &chi),
                    &q,
                    &qd,
                    reference,
                    None,
                );
                let got = controller
                    .step(
                        &q,
                        &qd,
                        &Reference {
                            q: &q_d,
                            qd: &qd_d,
                            qdd: &qdd_d,
                        },
                    )
                    .expect("sizes");
                close(&format!("{what}: τ"), &got, &tau);
                assert!(controller.acceleration_estimate().is_none(), "no â");
                let state = controller.observer_state().expect("started").clone();
                close(&format!("{what}: ζ"), &state.zeta, &zeta_next);
                if two_stage {
                    close(
                        &format!("{what}: χ"),
                        state.chi.as_ref().expect("two-stage"),
                        &chi_next,
                    );
                } else {
                    assert!(state.chi.is_none());
                }
                // The drive reports another torque: the update is redone with r at it.
                let other = &tau * 0.5;
                controller
                    .applied_torque(other.as_slice())
                    .expect("an update to correct");
                let (_, zeta_other, chi_other) = contract(
                    &robot,
                    &g,
                    two_stage,
                    (&zeta, &chi),
                    &q,
                    &qd,
                    reference,
                    Some(&other),
                );
                let state = controller.observer_state().expect("started").clone();
                close(&format!("{what}: corrected ζ"), &state.zeta, &zeta_other);
                zeta = zeta_other;
                chi = if two_stage { chi_other } else { chi };
            }
        }
    }
}

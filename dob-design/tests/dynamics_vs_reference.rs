//! The closed forms against the independent numeric reference: M, C, G, τ_ref
//! and â to 1e-10 relative on random trees (revolute, continuous, prismatic, mimic) and on
//! the example robots.

mod common;

use common::examples::{example, EXAMPLES};
use common::{proptest_config, random_state, relative, robot_and_state, Rng, State, TOL};
use dob_design::dynamics::symbols::StateInputs;
use dob_design::dynamics::{ClosedForm, Quantity};
use dob_design::rbd;
use dob_design::robot::Robot;
use nalgebra::{DMatrix, DVector, Vector3};
use proptest::prelude::*;

struct Evaluated {
    m: DMatrix<f64>,
    c: DMatrix<f64>,
    g: DVector<f64>,
    tau_ref: DVector<f64>,
    accel: DVector<f64>,
}

/// Evaluates every closed form at one state, with q̇r, q̈r, τ, τ̂d drawn from `rng`.
fn closed_form_at(closed: &ClosedForm, s: &State, extra: &Extra) -> Evaluated {
    let inputs = StateInputs {
        q: &s.q,
        qd: &s.qd,
        qd_r: &extra.qdr,
        qdd_r: &extra.qddr,
        tau: &extra.tau,
        tau_hat: &extra.tau_hat,
    };
    let ir = closed.ir(&Quantity::ALL);
    let values = ir.eval_with(|v| inputs.value(v));
    let block = |q: Quantity| *ir.block(q.label()).expect("every quantity is lowered");
    Evaluated {
        m: block(Quantity::Mass).matrix(&values),
        c: block(Quantity::Coriolis).matrix(&values),
        g: block(Quantity::Gravity).vector(&values),
        tau_ref: block(Quantity::TauRef).vector(&values),
        accel: block(Quantity::Accel).vector(&values),
    }
}

struct Extra {
    qdr: Vec<f64>,
    qddr: Vec<f64>,
    tau: Vec<f64>,
    tau_hat: Vec<f64>,
}

fn check_against_reference(robot: &Robot, s: &State, rng: &mut Rng) -> Result<(), String> {
    let gravity = Vector3::new(0.3, -0.2, -9.81);
    let closed = ClosedForm::derive(robot, &gravity);
    let n = robot.dof();
    let extra = Extra {
        qdr: rng.values(n, 2.0),
        qddr: rng.values(n, 5.0),
        tau: rng.values(n, 20.0),
        tau_hat: rng.values(n, 3.0),
    };
    let got = closed_form_at(&closed, s, &extra);
    let m = rbd::mass_matrix(robot, &s.q);
    let c = rbd::coriolis_matrix(robot, &s.q, &s.qd);
    let g = rbd::gravity_torques(robot, &s.q, &gravity);
    let qdr = DVector::from_column_slice(&extra.qdr);
    let qddr = DVector::from_column_slice(&extra.qddr);
    let tau_ref = &m * qddr + &c * qdr + &g;
    let applied: Vec<f64> = extra
        .tau
        .iter()
        .zip(&extra.tau_hat)
        .map(|(t, d)| t - d)
        .collect();
    let accel = rbd::forward_dynamics(robot, &s.q, &s.qd, &applied, &gravity);
    let checks = [
        ("M", relative(got.m.as_slice(), m.as_slice())),
        ("C", relative(got.c.as_slice(), c.as_slice())),
        ("G", relative(got.g.as_slice(), g.as_slice())),
        (
            "tau_ref",
            relative(got.tau_ref.as_slice(), tau_ref.as_slice()),
        ),
        ("accel", relative(got.accel.as_slice(), accel.as_slice())),
    ];
    for (name, err) in checks {
        if err.is_nan() || err > TOL {
            return Err(format!(
                "{}: {name} differs by {err:e} relative",
                robot.name
            ));
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(proptest_config(64))]

    #[test]
    fn closed_forms_equal_the_numeric_reference_on_random_robots(
        (robot, state) in robot_and_state(7, 2),
        seed in any::<u64>(),
    ) {
        let mut rng = Rng::new(seed);
        if let Err(e) = check_against_reference(&robot, &state, &mut rng) {
            prop_assert!(false, "{}", e);
        }
    }
}

#[test]
fn closed_forms_equal_the_numeric_reference_on_the_example_robots() {
    let mut rng = Rng::new(7);
    for name in EXAMPLES {
        let robot = example(name);
        for _ in 0..5 {
            let state = random_state(&mut rng, &robot);
            check_against_reference(&robot, &state, &mut rng).unwrap();
        }
    }
}

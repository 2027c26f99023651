//! Both closed forms of â = M⁻¹ (τ − C q̇ − G − τ̂d) (controller.md eq. (3)) — the
//! LᵀDL solve and the articulated-body pass — against the numeric reference
//! `rbd::forward_dynamics` to 1e-10 relative, on random trees and on the example robots; the
//! choice between them (the cheaper by operation count; LᵀDL for mimic robots).

mod common;

use common::examples::{example, EXAMPLES};

use common::{
    proptest_config, random_robot, random_state, relative, robot_and_state, Rng, RobotOptions,
    State, TOL,
};
use dob_design::dynamics::symbols::StateInputs;
use dob_design::dynamics::{AccelMethod, ClosedForm, Quantity};
use dob_design::expr::{Id, Ir, Output, Shape};
use dob_design::rbd;
use dob_design::robot::Robot;
use nalgebra::Vector3;
use proptest::prelude::*;

const METHODS: [AccelMethod; 2] = [AccelMethod::Ltdl, AccelMethod::ArticulatedBody];

fn gravity() -> Vector3<f64> {
    Vector3::new(0.3, -0.2, -9.81)
}

fn lowered(closed: &ClosedForm, accel: &[Id]) -> Ir {
    let output = Output {
        label: Quantity::Accel.label(),
        shape: Shape::Vector(accel.len()),
        nodes: accel.to_vec(),
    };
    Ir::lower(&closed.graph, &[output])
}

/// â by `method` against `rbd::forward_dynamics` at `s` with random τ and τ̂d.
fn check_method(
    robot: &Robot,
    closed: &ClosedForm,
    method: AccelMethod,
    s: &State,
    rng: &mut Rng,
) -> Result<(), String> {
    let accel = closed
        .accel_by(method)
        .ok_or_else(|| format!("{}: no {method:?} form", robot.name))?;
    let n = robot.dof();
    let tau = rng.values(n, 20.0);
    let tau_hat = rng.values(n, 3.0);
    let inputs = StateInputs {
        q: &s.q,
        qd: &s.qd,
        tau: &tau,
        tau_hat: &tau_hat,
        ..StateInputs::default()
    };
    let got = lowered(closed, accel).eval_with(|v| inputs.value(v));
    let applied: Vec<f64> = tau.iter().zip(&tau_hat).map(|(t, d)| t - d).collect();
    let want = rbd::forward_dynamics(robot, &s.q, &s.qd, &applied, &gravity());
    let err = relative(&got, want.as_slice());
    if err <= TOL {
        Ok(())
    } else {
        Err(format!(
            "{}: accel by {method:?} differs by {err:e} relative",
            robot.name
        ))
    }
}

proptest! {
    #![proptest_config(proptest_config(48))]

    #[test]
    fn both_methods_equal_the_numeric_reference_on_random_trees(
        (robot, state) in robot_and_state(7, 0),
        seed in any::<u64>(),
    ) {
        let closed = ClosedForm::derive(&robot, &gravity());
        let mut rng = Rng::new(seed);
        for method in METHODS {
            if let Err(e) = check_method(&robot, &closed, method, &state, &mut rng) {
                prop_assert!(false, "{}", e);
            }
        }
    }
}

#[test]
fn mimic_robots_get_the_ltdl_form() {
    let mut rng = Rng::new(11);
    for bodies in 2..=6 {
        let options = RobotOptions {
            bodies,
            mimic: 1 + rng.index(2),
            tree: rng.chance(0.5),
        };
        let robot = random_robot(&mut rng, &options);
        let closed = ClosedForm::derive(&robot, &gravity());
        assert_eq!(closed.accel_method, AccelMethod::Ltdl);
        assert!(closed.accel_by(AccelMethod::ArticulatedBody).is_none());
        let state = random_state(&mut rng, &robot);
        check_method(&robot, &closed, AccelMethod::Ltdl, &state, &mut rng).unwrap();
    }
}

/// ABA is O(n) and the LᵀDL route O(n³) (Featherstone RBDA §10.4 puts the crossover near ten
/// bodies for general geometry), so a long chain with general axes keeps the articulated-body
/// form — and the two still agree with the reference there.
#[test]
fn a_long_general_chain_keeps_the_articulated_body_form() {
    let mut rng = Rng::new(5);
    let options = RobotOptions {
        bodies: 16,
        mimic: 0,
        tree: false,
    };
    let robot = random_robot(&mut rng, &options);
    let closed = ClosedForm::derive(&robot, &gravity());
    assert_eq!(closed.accel_method, AccelMethod::ArticulatedBody);
    let state = random_state(&mut rng, &robot);
    for method in METHODS {
        check_method(&robot, &closed, method, &state, &mut rng).unwrap();
    }
}

/// On every example: each applicable method equals the reference, the kept one is the cheaper
/// (printed with `--nocapture`), and only the mimic gripper lacks the articulated-body form.
#[test]
fn the_example_robots_keep_the_cheaper_correct_form() {
    let mut rng = Rng::new(7);
    println!("robot            LtDL ops   ABA ops   kept");
    for name in EXAMPLES {
        let robot = example(name);
        let closed = ClosedForm::derive(&robot, &gravity());
        let counts = METHODS.map(|m| {
            closed
                .accel_by(m)
                .map(|x| lowered(&closed, x).op_count().total)
        });
        let has_mimic = name == "gripper_mimic";
        assert_eq!(counts[1].is_none(), has_mimic, "{name}");
        for (method, count) in METHODS.iter().zip(&counts) {
            if count.is_some() {
                for _ in 0..5 {
                    let state = random_state(&mut rng, &robot);
                    check_method(&robot, &closed, *method, &state, &mut rng).unwrap();
                }
            }
        }
        let kept = lowered(&closed, closed.accel()).op_count().total;
        assert_eq!(Some(kept), counts.iter().flatten().min().copied(), "{name}");
        println!(
            "{name:16} {:>8} {:>9}   {:?}",
            counts[0].map_or("-".to_string(), |c| c.to_string()),
            counts[1].map_or("-".to_string(), |c| c.to_string()),
            closed.accel_method
        );
    }
}

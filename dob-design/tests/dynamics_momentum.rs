//! The closed forms of the momentum structure (controller.md §6c, eq. (7)), both methods of
//! each: p = M q̇ against `rbd::mass_matrix(q) q̇` and Cᵀ q̇ against
//! `rbd::coriolis_matrix(q, q̇)ᵀ q̇` to 1e-10 relative on random trees (revolute, continuous,
//! prismatic, mimic) and on the example robots; then two properties that do not go through
//! the reference's C: Cᵀ q̇ is the gradient of T(q) = ½ q̇ᵀ M(q) q̇ (central differences of the
//! reference M), and Ṁ q̇ = C q̇ + Cᵀ q̇ with Ṁ from the reference's analytic ∂M/∂q; and the
//! choice of method (the cheaper by operation count).

mod common;

use common::examples::{example, EXAMPLES};
use common::{proptest_config, random_state, relative, robot_and_state, Rng, State, TOL};
use dob_design::dynamics::symbols::StateInputs;
use dob_design::dynamics::{ClosedForm, MomentumMethod, Quantity};
use dob_design::expr::{Id, Ir, Output, Shape};
use dob_design::rbd;
use dob_design::robot::Robot;
use nalgebra::{DMatrix, DVector, Vector3};
use proptest::prelude::*;

fn gravity() -> Vector3<f64> {
    Vector3::new(0.3, -0.2, -9.81)
}

fn lowered(closed: &ClosedForm, quantity: Quantity, nodes: &[Id]) -> Ir {
    let output = Output {
        label: quantity.label(),
        shape: Shape::Vector(nodes.len()),
        nodes: nodes.to_vec(),
    };
    Ir::lower(&closed.graph, &[output])
}

/// The form of `quantity` (p or Cᵀ q̇) by `method`.
fn form(closed: &ClosedForm, quantity: Quantity, method: MomentumMethod) -> &[Id] {
    match quantity {
        Quantity::Momentum => closed.momentum_by(method),
        Quantity::CoriolisTranspose => closed.coriolis_transpose_by(method),
        _ => unreachable!("only p and Cᵀq̇ have momentum methods"),
    }
}

/// `nodes` evaluated at the state `s`.
fn eval(closed: &ClosedForm, quantity: Quantity, nodes: &[Id], s: &State) -> DVector<f64> {
    let inputs = StateInputs {
        q: &s.q,
        qd: &s.qd,
        ..StateInputs::default()
    };
    DVector::from_vec(lowered(closed, quantity, nodes).eval_with(|v| inputs.value(v)))
}

/// Both methods of p and Cᵀ q̇ against the reference at `s`.
fn check_both_methods(robot: &Robot, closed: &ClosedForm, s: &State) -> Result<(), String> {
    let qd = DVector::from_column_slice(&s.qd);
    let momentum = rbd::mass_matrix(robot, &s.q) * &qd;
    let coriolis_transpose = rbd::coriolis_matrix(robot, &s.q, &s.qd).transpose() * &qd;
    for method in MomentumMethod::ALL {
        for (quantity, want) in [
            (Quantity::Momentum, &momentum),
            (Quantity::CoriolisTranspose, &coriolis_transpose),
        ] {
            let got = eval(closed, quantity, form(closed, quantity, method), s);
            let err = relative(got.as_slice(), want.as_slice());
            if err.is_nan() || err > TOL {
                return Err(format!(
                    "{}: {} by {method:?} differs by {err:e} relative",
                    robot.name,
                    quantity.key()
                ));
            }
        }
    }
    Ok(())
}

/// The kept Cᵀ q̇ against a central difference in q of T(q) = ½ q̇ᵀ M(q) q̇ with the reference
/// M. The step h = 1e-5 leaves an error of about h² T''' + ε T / h; the scale covers both.
fn check_energy_gradient(robot: &Robot, closed: &ClosedForm, s: &State) -> Result<(), String> {
    let qd = DVector::from_column_slice(&s.qd);
    let energy = |q: &[f64]| 0.5 * qd.dot(&(rbd::mass_matrix(robot, q) * &qd));
    let h = 1e-5;
    let fd: Vec<f64> = (0..robot.dof())
        .map(|k| {
            let mut plus = s.q.clone();
            let mut minus = s.q.clone();
            plus[k] += h;
            minus[k] -= h;
            (energy(&plus) - energy(&minus)) / (2.0 * h)
        })
        .collect();
    let got = eval(
        closed,
        Quantity::CoriolisTranspose,
        &closed.output(Quantity::CoriolisTranspose).nodes,
        s,
    );
    let scale = 1.0 + energy(&s.q) + got.amax();
    let worst = got
        .iter()
        .zip(&fd)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    if worst <= 1e-6 * scale {
        Ok(())
    } else {
        Err(format!(
            "{}: Cᵀq̇ differs from the gradient of T by {worst:e} (scale {scale:e})",
            robot.name
        ))
    }
}

/// Ṁ q̇ = C q̇ + Cᵀ q̇ (Ṁ = C + Cᵀ for the Christoffel C, controller.md §6c), with Ṁ from the
/// reference's analytic ∂M/∂q and C, Cᵀ q̇ the kept closed forms.
fn check_mass_rate_split(robot: &Robot, closed: &ClosedForm, s: &State) -> Result<(), String> {
    let qd = DVector::from_column_slice(&s.qd);
    let want = rbd::mass_matrix_rate(robot, &s.q, &s.qd) * &qd;
    let ir = closed.ir(&[Quantity::Coriolis, Quantity::CoriolisTranspose]);
    let inputs = StateInputs {
        q: &s.q,
        qd: &s.qd,
        ..StateInputs::default()
    };
    let values = ir.eval_with(|v| inputs.value(v));
    let block = |q: Quantity| *ir.block(q.label()).expect("both quantities are lowered");
    let c: DMatrix<f64> = block(Quantity::Coriolis).matrix(&values);
    let got = c * &qd + block(Quantity::CoriolisTranspose).vector(&values);
    let err = relative(got.as_slice(), want.as_slice());
    if err <= TOL {
        Ok(())
    } else {
        Err(format!(
            "{}: C q̇ + Cᵀ q̇ differs from Ṁ q̇ by {err:e} relative",
            robot.name
        ))
    }
}

fn check_all(robot: &Robot, s: &State) -> Result<(), String> {
    let closed = ClosedForm::derive(robot, &gravity());
    check_both_methods(robot, &closed, s)?;
    check_energy_gradient(robot, &closed, s)?;
    check_mass_rate_split(robot, &closed, s)
}

proptest! {
    #![proptest_config(proptest_config(64))]

    #[test]
    fn momentum_forms_equal_the_reference_and_its_identities_on_random_trees(
        (robot, state) in robot_and_state(7, 2),
    ) {
        if let Err(e) = check_all(&robot, &state) {
            prop_assert!(false, "{}", e);
        }
    }
}

#[test]
fn momentum_forms_equal_the_reference_and_its_identities_on_the_example_robots() {
    let mut rng = Rng::new(7);
    for name in EXAMPLES {
        let robot = example(name);
        for _ in 0..5 {
            let state = random_state(&mut rng, &robot);
            check_all(&robot, &state).unwrap();
        }
    }
}

/// On every example the kept form of p and of Cᵀ q̇ is the cheaper of the two (printed with
/// `--nocapture`), and `--stats` counts it.
#[test]
fn the_example_robots_keep_the_cheaper_form() {
    println!("robot            quantity            from M    passes   kept");
    for name in EXAMPLES {
        let robot = example(name);
        let closed = ClosedForm::derive(&robot, &gravity());
        for (quantity, kept) in [
            (Quantity::Momentum, closed.momentum_method),
            (
                Quantity::CoriolisTranspose,
                closed.coriolis_transpose_method,
            ),
        ] {
            let counts = MomentumMethod::ALL.map(|m| {
                lowered(&closed, quantity, form(&closed, quantity, m))
                    .op_count()
                    .total
            });
            let stats = closed.ir(&[quantity]).op_count().total;
            assert_eq!(stats, counts.into_iter().min().unwrap(), "{name}");
            let index = MomentumMethod::ALL.iter().position(|&m| m == kept).unwrap();
            assert_eq!(stats, counts[index], "{name}");
            println!(
                "{name:16} {:18} {:>8} {:>9}   {kept:?}",
                quantity.key(),
                counts[0],
                counts[1]
            );
        }
    }
}

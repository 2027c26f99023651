//! Structure of the closed forms: the SCARA's M has the p1…p5 form of
//! controller.md §9, Ṁ − 2C is skew-symmetric on the graph, and snapping removes the dead
//! terms of rounded right angles while the results still match the numeric reference.

mod common;

use common::examples::{example, example_path, EXAMPLES};
use common::textbook::Scara;
use common::{proptest_config, random_state, robot_and_state, Rng};
use dob_design::dynamics::symbols::{StateInputs, Q, QD};
use dob_design::dynamics::{ClosedForm, Quantity};
use dob_design::expr::{Graph, Id, Ir, Label, Output, Shape, Symbol, SymbolInfo};
use dob_design::rbd;
use dob_design::robot::{load_str, Robot, Selection};
use nalgebra::Vector3;
use proptest::prelude::*;
use std::f64::consts::FRAC_PI_2;

fn gravity() -> Vector3<f64> {
    Vector3::new(0.0, 0.0, -9.81)
}

#[test]
fn scara_mass_matrix_is_the_p1_to_p5_matrix() {
    let closed = ClosedForm::derive(&example("scara"), &gravity());
    // p1…p5 of controller.md §9 from the parameter values stated there.
    let [p1, p2, p3, p4, p5] = Scara::paper().grouped();
    let m = &closed.mass;
    let g = &closed.graph;
    let close = |id: Id, want: f64| {
        let got = g.as_const(id).unwrap_or(f64::NAN);
        assert!(
            (got - want).abs() <= 1e-12 * want.abs().max(1.0),
            "{got} ≠ {want}"
        );
    };
    for (i, j) in [(2, 0), (2, 1), (3, 2)] {
        assert!(g.is_zero(m[i][j]), "M[{i}][{j}] is not the zero node");
    }
    close(m[1][1], p3);
    close(m[2][2], p4);
    close(m[3][3], p5);
    close(m[3][0], -p5);
    close(m[3][1], -p5);
    // The rest depends on q2 alone, through one cosine, as p + k·cos q2.
    let ir = closed.ir(&[Quantity::Mass]);
    assert_eq!(ir.inputs(), &[Q.at(1)]);
    assert_eq!(ir.op_count().trig, 1);
    let at = |q2: f64| ir.eval_with(|v| if v == Q.at(1) { q2 } else { f64::NAN });
    let (m11, m21) = (0, 1);
    for (q2, c2) in [
        (0.0, 1.0),
        (FRAC_PI_2, FRAC_PI_2.cos()),
        (2.0, 2.0f64.cos()),
    ] {
        let values = at(q2);
        assert!((values[m11] - (p1 + p2 * c2)).abs() <= 1e-12 * p1);
        assert!((values[m21] - (p3 + 0.5 * p2 * c2)).abs() <= 1e-12 * p1);
    }
}

/// N + Nᵀ for N = Ṁ − 2C, this test's output quantity.
const SKEW_DEFECT: Symbol = Symbol::new(&SymbolInfo {
    text: "N",
    latex: "N",
    latex_subscript: "",
    angle: false,
});

/// N + Nᵀ for N = Ṁ − 2C, built on the graph (Ṁ by symbolic differentiation).
fn skew_defect(closed: &mut ClosedForm) -> Vec<Id> {
    let n = closed.dof;
    let entries: Vec<Id> = closed.mass.iter().flatten().copied().collect();
    let m_dot = closed.graph.time_derivatives(&entries, Q, QD);
    let g: &mut Graph = &mut closed.graph;
    let mut defect = Vec::new();
    for i in 0..n {
        for j in 0..=i {
            // (Ṁ − 2C) + (Ṁ − 2C)ᵀ = Ṁ_ij + Ṁ_ji − 2(C_ij + C_ji)
            let md = g.add(m_dot[i * n + j], m_dot[j * n + i]);
            let c = g.add(closed.coriolis[i][j], closed.coriolis[j][i]);
            let two = g.constant(2.0);
            let two_c = g.mul(two, c);
            defect.push(g.sub(md, two_c));
        }
    }
    defect
}

/// Checks Ṁ − 2C skew: entries that simplify to the zero node are exact; the others must
/// vanish at random states to 1e-12 of the scale of Ṁ and C there. Returns how many were exact.
fn check_skew(robot: &Robot, rng: &mut Rng) -> Result<usize, String> {
    let mut closed = ClosedForm::derive(robot, &gravity());
    let defect = skew_defect(&mut closed);
    let exact = defect
        .iter()
        .filter(|&&id| closed.graph.is_zero(id))
        .count();
    let defect_ir = Ir::lower(
        &closed.graph,
        &[Output {
            label: Label::of(SKEW_DEFECT),
            shape: Shape::Symmetric(robot.dof()),
            nodes: defect,
        }],
    );
    let c_ir = closed.ir(&[Quantity::Coriolis]);
    for _ in 0..3 {
        let s = random_state(rng, robot);
        let inputs = StateInputs {
            q: &s.q,
            qd: &s.qd,
            ..StateInputs::default()
        };
        let scale = c_ir
            .eval_with(|v| inputs.value(v))
            .iter()
            .fold(1e-3f64, |m, x| m.max(x.abs()));
        let worst = defect_ir
            .eval_with(|v| inputs.value(v))
            .iter()
            .fold(0.0f64, |m, x| m.max(x.abs()));
        if worst > 1e-12 * scale {
            return Err(format!(
                "{}: Ṁ − 2C not skew: {worst:e} at scale {scale:e}",
                robot.name
            ));
        }
    }
    Ok(exact)
}

#[test]
fn mdot_minus_2c_is_skew_on_the_example_robots() {
    let mut rng = Rng::new(11);
    for name in EXAMPLES {
        let exact = check_skew(&example(name), &mut rng).unwrap();
        println!("{name}: {exact} entries of (Ṁ − 2C) + (Ṁ − 2C)ᵀ simplify to exactly zero");
    }
}

proptest! {
    #![proptest_config(proptest_config(32))]

    #[test]
    fn mdot_minus_2c_is_skew_on_random_robots((robot, _state) in robot_and_state(6, 2), seed in any::<u64>()) {
        let mut rng = Rng::new(seed);
        if let Err(e) = check_skew(&robot, &mut rng) {
            prop_assert!(false, "{}", e);
        }
    }
}

/// The 6-DOF example with every right angle written as 1.5707963 (π/2 to 7 digits).
fn rounded_right_angles() -> Robot {
    let text = std::fs::read_to_string(example_path("puma560")).unwrap();
    assert!(text.contains("1.5707963267948966"));
    let rounded = text.replace("1.5707963267948966", "1.5707963");
    load_str(&rounded, "rounded.urdf", &Selection::default()).unwrap()
}

#[test]
fn snapping_removes_the_dead_terms_of_rounded_right_angles() {
    let exact = example("puma560");
    let rounded = rounded_right_angles();
    let total = |c: &ClosedForm| c.ir(&[Quantity::TauRef]).op_count().total;
    let exact_forms = ClosedForm::derive(&exact, &gravity());
    let kept = ClosedForm::derive(&rounded, &gravity());
    let tolerance = 1e-7;
    let snapped = ClosedForm::derive_snapped(&rounded, &gravity(), tolerance);

    assert!(
        total(&kept) > total(&exact_forms),
        "round-off snapping must keep 2.7e-8 terms"
    );
    assert_eq!(total(&snapped), total(&exact_forms));

    // The snap changes each rotation and inertia entry by at most its tolerance relative to
    // the entry's scale, and M sums a handful of products of them: snapped, M stays within ten
    // tolerances of both the robot as written and the exact one (not closer to the exact one:
    // a rotated inertia's rounding also sits in the digits of entries that are not zero).
    let mut rng = Rng::new(5);
    for _ in 0..5 {
        let s = random_state(&mut rng, &exact);
        let inputs = StateInputs {
            q: &s.q,
            ..StateInputs::default()
        };
        let m = snapped.ir(&[Quantity::Mass]).eval_with(|v| inputs.value(v));
        let lower = |a: &nalgebra::DMatrix<f64>| -> Vec<f64> {
            (0..6)
                .flat_map(|i| (0..=i).map(move |j| (i, j)))
                .map(|(i, j)| a[(i, j)])
                .collect()
        };
        let m_exact = lower(&rbd::mass_matrix(&exact, &s.q));
        let m_written = lower(&rbd::mass_matrix(&rounded, &s.q));
        let scale = m_exact.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        let diff = |a: &[f64], b: &[f64]| {
            a.iter()
                .zip(b)
                .fold(0.0f64, |d, (x, y)| d.max((x - y).abs()))
        };
        for (reference, what) in [(&m_exact, "exact"), (&m_written, "as written")] {
            let moved = diff(&m, reference);
            assert!(
                moved <= 10.0 * tolerance * scale,
                "snapped M is {moved:e} from the {what} robot"
            );
        }
    }
}

//! The expression graph end to end through its public API, on a planar two-link arm with point
//! masses at the link ends, against the textbook closed forms of M(q), Ṁ(q, q̇) and G(q).

use dob_design::dynamics::symbols::{GRAVITY, MASS, Q, QD};
use dob_design::expr::{Graph, Id, Interval, Ir, Label, Output, Shape, Symbol, SymbolInfo, Var};

/// Ṁ, an output of this test only.
const MDOT: Symbol = Symbol::new(&SymbolInfo {
    text: "Mdot",
    latex: "\\dot M",
    latex_subscript: "",
    angle: false,
});

const M1: f64 = 1.3;
const M2: f64 = 0.7;
const L1: f64 = 0.9;
const L2: f64 = 0.6;
const GRAV: f64 = 9.81;

/// M, Ṁ (both symmetric) and G, built from the positions of the masses: M = Σ m_k J_kᵀ J_k
/// with J_k by symbolic differentiation, G = ∂V/∂q.
fn closed_forms(g: &mut Graph) -> Ir {
    let q = [g.var(Q.at(0)), g.var(Q.at(1))];
    let q12 = g.add(q[0], q[1]);
    let (c1, s1, c12, s12) = (g.cos(q[0]), g.sin(q[0]), g.cos(q12), g.sin(q12));
    let (l1, l2) = (g.constant(L1), g.constant(L2));
    let x1 = g.mul(l1, c1);
    let y1 = g.mul(l1, s1);
    let l2c12 = g.mul(l2, c12);
    let l2s12 = g.mul(l2, s12);
    let x2 = g.add(x1, l2c12);
    let y2 = g.add(y1, l2s12);
    let masses = [(M1, x1, y1), (M2, x2, y2)];
    let mut m_entries = Vec::new();
    for i in 0..2 {
        for j in 0..=i {
            let mut terms = Vec::new();
            for &(m, x, y) in &masses {
                let jac: Vec<Id> = [x, y]
                    .iter()
                    .flat_map(|&p| [g.derivative(p, Q.at(i)), g.derivative(p, Q.at(j))])
                    .collect();
                let d = g.dot(&[jac[0], jac[2]], &[jac[1], jac[3]]);
                let m = g.constant(m);
                terms.push(g.mul(m, d));
            }
            m_entries.push(g.sum(&terms));
        }
    }
    let m_dot = g.time_derivatives(&m_entries, Q, QD);
    let weights = [g.constant(M1 * GRAV), g.constant(M2 * GRAV)];
    let v = g.dot(&weights, &[y1, y2]);
    let gravity = (0..2).map(|i| g.derivative(v, Q.at(i))).collect();
    let block = |symbol, shape, nodes| Output {
        label: Label::of(symbol),
        shape,
        nodes,
    };
    Ir::lower(
        g,
        &[
            block(MASS, Shape::Symmetric(2), m_entries),
            block(MDOT, Shape::Symmetric(2), m_dot),
            block(GRAVITY, Shape::Vector(2), gravity),
        ],
    )
}

/// The textbook values, in the storage order of `closed_forms` (lower triangles row by row).
fn textbook(q: [f64; 2], qd: [f64; 2]) -> Vec<f64> {
    let (c1, c2, c12) = (q[0].cos(), q[1].cos(), (q[0] + q[1]).cos());
    let s2 = q[1].sin();
    let h = M2 * L1 * L2;
    vec![
        (M1 + M2) * L1 * L1 + M2 * L2 * L2 + 2.0 * h * c2,
        M2 * L2 * L2 + h * c2,
        M2 * L2 * L2,
        -2.0 * h * s2 * qd[1],
        -h * s2 * qd[1],
        0.0,
        (M1 + M2) * GRAV * L1 * c1 + M2 * GRAV * L2 * c12,
        M2 * GRAV * L2 * c12,
    ]
}

fn states() -> impl Iterator<Item = ([f64; 2], [f64; 2])> {
    (0..50).map(|k| {
        let t = k as f64;
        (
            [(1.7 * t).sin() * 3.0, (0.9 * t + 1.0).cos() * 3.0],
            [(2.3 * t).cos() * 2.0, (1.1 * t).sin() * 2.0],
        )
    })
}

fn input(q: [f64; 2], qd: [f64; 2]) -> impl Fn(Var) -> f64 {
    move |v| match (v.of(Q), v.of(QD)) {
        (Some(i), _) => q[i],
        (_, Some(i)) => qd[i],
        _ => f64::NAN,
    }
}

#[test]
fn closed_forms_match_the_textbook() {
    let mut g = Graph::new();
    let ir = closed_forms(&mut g);
    assert_eq!(ir.inputs(), &[Q.at(0), Q.at(1), QD.at(0), QD.at(1)]);
    let names: Vec<Label> = ir.blocks().iter().map(|b| b.label).collect();
    assert_eq!(
        names,
        [Label::of(MASS), Label::of(MDOT), Label::of(GRAVITY)]
    );
    for (q, qd) in states() {
        let got = ir.eval_with(input(q, qd));
        for (k, (a, want)) in got.iter().zip(textbook(q, qd)).enumerate() {
            assert!(
                (a - want).abs() <= 1e-12 * (1.0 + want.abs()),
                "entry {k}: {a} vs {want}"
            );
        }
        let m = ir.block(Label::of(MASS)).expect("M").matrix(&got);
        assert_eq!(
            m[(0, 1)],
            m[(1, 0)],
            "a symmetric block unpacks both triangles"
        );
    }
}

#[test]
fn interval_enclosure_contains_the_textbook_values() {
    let mut g = Graph::new();
    let ir = closed_forms(&mut g);
    let boxes = |v: Var| match (v.of(Q), v.of(QD)) {
        (Some(0), _) => Interval::new(-0.5, 0.25),
        (Some(_), _) => Interval::new(1.0, 2.5),
        (_, Some(_)) => Interval::new(-1.0, 1.0),
        _ => Interval::ENTIRE,
    };
    let enclosure = ir.eval_with(boxes);
    for a in 0..=10 {
        for b in 0..=10 {
            let q = [-0.5 + 0.075 * a as f64, 1.0 + 0.15 * b as f64];
            let qd = [1.0 - 0.2 * a as f64, -1.0 + 0.2 * b as f64];
            for (k, (iv, want)) in enclosure.iter().zip(textbook(q, qd)).enumerate() {
                assert!(
                    iv.lo - 1e-12 <= want && want <= iv.hi + 1e-12,
                    "entry {k}: {want} outside {iv:?}"
                );
            }
        }
    }
    // G[2] = m2 g l2 cos(q1 + q2) with q1 + q2 in [0.5, 2.75] ⊂ [0, π]: the enclosure is no
    // wider than that range plus the dependency of the interval sum.
    let w = M2 * GRAV * L2 * (0.5f64.cos() - 2.75f64.cos());
    assert!(
        enclosure[7].width() <= w * (1.0 + 1e-9),
        "{:?} vs width {w}",
        enclosure[7]
    );
}

#[test]
fn printed_forms_name_the_shared_trig_calls() {
    let mut g = Graph::new();
    let ir = closed_forms(&mut g);
    let text = ir.to_text();
    for def in ["c1 = cos(q1)", "s1 = sin(q1)", "t1 = q1 + q2"] {
        assert_eq!(
            text.lines().filter(|l| *l == def).count(),
            1,
            "{def} in\n{text}"
        );
    }
    assert_eq!(
        text.matches("cos(").count() + text.matches("sin(").count(),
        4,
        "{text}"
    );
    assert_eq!(
        text.lines().filter(|l| l.starts_with("M[")).count(),
        3,
        "{text}"
    );
    let latex = ir.to_latex();
    assert!(
        latex.starts_with("\\begin{aligned}") && latex.contains("M_{1,1} &= "),
        "{latex}"
    );
    let counts = ir.op_count();
    assert_eq!(
        counts.trig, 4,
        "sin/cos of q1 and q1 + q2 once each: {counts:?}"
    );
}

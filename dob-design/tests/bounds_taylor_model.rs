//! Taylor models over boxes of joint positions, against independent computations: interval
//! evaluation at sampled points of random expressions (a rigorous enclosure of the exact value,
//! so containment needs no tolerance), the numeric reference dynamics (`rbd`) on random robots,
//! the order of the remainder when the box is halved, and dense scans of the textbook closed
//! forms of the 2-link arm and the SCARA of controller.md §9 for λmin(M), λmax(M) and the
//! weighted observer condition of §6b.

mod common;

use common::examples::example;
use common::textbook::{Scara, TwoLink};
use common::{random_robot, Rng, Robot, RobotOptions};
use dob_design::bounds::enclosure::forms::{BoundForms, Form, QBox};
use dob_design::bounds::enclosure::objectives::Extreme;
use dob_design::bounds::enclosure::search::{search, SearchResult, SearchSettings, Sense};
use dob_design::bounds::enclosure::taylor_model::monomials::BasisError;
use dob_design::bounds::enclosure::taylor_model::order::elimination_order;
use dob_design::bounds::enclosure::taylor_model::{ModelBox, Monomials, TaylorModel};
use dob_design::bounds::inertia::mass_eigenvalues::TaylorEigen;
use dob_design::bounds::observer::ObserverCondition;
use dob_design::bounds::observer::ObserverError;
use dob_design::dynamics::symbols::Q;
use dob_design::dynamics::ClosedForm;
use dob_design::expr::{Graph, Id, Interval, Ir, Label, Output, Shape, Var};
use dob_design::rbd;
use nalgebra::{DMatrix, Vector3};
use proptest::prelude::*;
use std::f64::consts::PI;

/// Whether two enclosures share a point: both contain the exact value when both are sound.
fn meet(a: Interval, b: Interval) -> bool {
    a.lo <= b.hi && b.lo <= a.hi
}

/// The one output `f` of a graph, lowered.
fn lowered(g: &Graph, f: Id) -> Ir {
    Ir::lower(
        g,
        &[Output {
            label: Label::of(Q),
            shape: Shape::Vector(1),
            nodes: vec![f],
        }],
    )
}

/// The index of a variable q_l.
fn lane(v: Var) -> usize {
    v.of(Q).expect("the expressions take q only")
}

/// The interval enclosure of P(x − c) at a point x: the polynomial part of `model`.
fn polynomial_enclosure(model: &TaylorModel, frame: &ModelBox, x: &[f64]) -> Interval {
    let m = frame.monomials();
    (0..model.coefficients().len()).fold(Interval::point(0.0), |acc, k| {
        let term = m.exponent(k).iter().zip(x.iter().zip(frame.centre())).fold(
            Interval::point(model.coefficients()[k]),
            |t, (&e, (&x, &c))| {
                let d = Interval::point(x) - Interval::point(c);
                (0..e).fold(t, |t, _| t * d)
            },
        );
        acc + term
    })
}

/// Random expressions in q_0, q_1 (proptest shrinks the recipe); division, reciprocal and
/// square root are guarded away from their singularities.
#[derive(Clone, Debug)]
enum Recipe {
    Var(usize),
    Const(f64),
    Sin(Box<Recipe>),
    Cos(Box<Recipe>),
    Add(Box<Recipe>, Box<Recipe>),
    Sub(Box<Recipe>, Box<Recipe>),
    Mul(Box<Recipe>, Box<Recipe>),
    Neg(Box<Recipe>),
    /// a / (1.5 + sin b).
    Div(Box<Recipe>, Box<Recipe>),
    /// √(1 + a²).
    Sqrt(Box<Recipe>),
}

fn recipe() -> impl Strategy<Value = Recipe> {
    let leaf = prop_oneof![
        (0..2usize).prop_map(Recipe::Var),
        prop_oneof![Just(1.0), Just(-1.0), -3.0..3.0f64].prop_map(Recipe::Const),
    ];
    leaf.prop_recursive(5, 32, 2, |inner| {
        let b = || inner.clone().prop_map(Box::new);
        prop_oneof![
            b().prop_map(Recipe::Sin),
            b().prop_map(Recipe::Cos),
            (b(), b()).prop_map(|(x, y)| Recipe::Add(x, y)),
            (b(), b()).prop_map(|(x, y)| Recipe::Sub(x, y)),
            (b(), b()).prop_map(|(x, y)| Recipe::Mul(x, y)),
            b().prop_map(Recipe::Neg),
            (b(), b()).prop_map(|(x, y)| Recipe::Div(x, y)),
            b().prop_map(Recipe::Sqrt),
        ]
    })
}

impl Recipe {
    fn build(&self, g: &mut Graph) -> Id {
        let unary = |g: &mut Graph, a: &Recipe, f: fn(&mut Graph, Id) -> Id| {
            let a = a.build(g);
            f(g, a)
        };
        match self {
            Recipe::Var(i) => g.var(Q.at(*i)),
            Recipe::Const(c) => g.constant(*c),
            Recipe::Sin(a) => unary(g, a, Graph::sin),
            Recipe::Cos(a) => unary(g, a, Graph::cos),
            Recipe::Neg(a) => unary(g, a, Graph::neg),
            Recipe::Sqrt(a) => {
                let a = a.build(g);
                let sq = g.mul(a, a);
                let one = g.one();
                let s = g.add(one, sq);
                g.sqrt(s)
            }
            Recipe::Add(a, b) | Recipe::Sub(a, b) | Recipe::Mul(a, b) | Recipe::Div(a, b) => {
                let (a, b) = (a.build(g), b.build(g));
                match self {
                    Recipe::Add(..) => g.add(a, b),
                    Recipe::Sub(..) => g.sub(a, b),
                    Recipe::Mul(..) => g.mul(a, b),
                    _ => {
                        let c = g.constant(1.5);
                        let s = g.sin(b);
                        let den = g.add(c, s);
                        g.div(a, den)
                    }
                }
            }
        }
    }
}

/// The box centre ± half-width in two dimensions and points of it (corners included).
fn box_and_points(c: [f64; 2], w: [f64; 2], t: &[(f64, f64)]) -> (QBox, Vec<[f64; 2]>) {
    let b = QBox::new(
        vec![c[0] - w[0], c[1] - w[1]],
        vec![c[0] + w[0], c[1] + w[1]],
    );
    let at = |a: f64, i: usize| (b.lo[i] + a * (b.hi[i] - b.lo[i])).clamp(b.lo[i], b.hi[i]);
    let corners = [(0.0, 0.0), (0.0, 1.0), (1.0, 0.0), (1.0, 1.0)];
    let points = corners
        .iter()
        .chain(t)
        .map(|&(a, s)| [at(a, 0), at(s, 1)])
        .collect();
    (b, points)
}

proptest! {
    #![proptest_config(common::proptest_config(96))]

    /// Containment: at every sampled point x, the exact f(x) (enclosed by interval evaluation
    /// at the point) lies in the model's range and in P(x − c) + R, for every order.
    #[test]
    fn models_of_random_expressions_contain_the_function(
        r in recipe(),
        c in prop::array::uniform2(-1.0..1.0f64),
        w in prop::array::uniform2(1e-3..0.6f64),
        order in 0..=6usize,
        t in prop::collection::vec((0.0..=1.0f64, 0.0..=1.0f64), 6),
    ) {
        let mut g = Graph::new();
        let f = r.build(&mut g);
        let ir = lowered(&g, f);
        let monomials = Monomials::new(2, order).unwrap();
        let (b, points) = box_and_points(c, w, &t);
        let frame = ModelBox::new(&monomials, &b);
        let model = ir.eval_with(|v| TaylorModel::variable(&frame, lane(v))).swap_remove(0);
        let range = model.range();
        for x in points {
            let exact = ir.eval_with(|v| Interval::point(x[lane(v)]))[0];
            prop_assert!(meet(range, exact), "f({x:?}) ∈ {exact:?} outside {range:?} for {r:?}");
            let polynomial = polynomial_enclosure(&model, &frame, &x) + model.remainder();
            prop_assert!(meet(polynomial, exact), "f({x:?}) ∈ {exact:?} outside P + R = {polynomial:?}");
        }
    }
}

/// Rounding errors of the coefficients reach the remainder: (x + 10¹⁶) − 10¹⁶ on x ∈ [¼, ¾]
/// rounds the constant coefficient away (0.5 + 10¹⁶ is 10¹⁶ in f64), so a model that dropped
/// them would have the range [−¼, ¼] and miss x = ¾.
#[test]
fn rounding_errors_are_carried_in_the_remainder() {
    let monomials = Monomials::new(1, 3).unwrap();
    let b = QBox::new(vec![0.25], vec![0.75]);
    let frame = ModelBox::new(&monomials, &b);
    let big = <TaylorModel as dob_design::expr::Domain>::constant(1e16);
    let model = (TaylorModel::variable(&frame, 0) + big.clone()) - big;
    let range = model.range();
    assert!(range.contains(0.25) && range.contains(0.75), "{range:?}");
}

/// 1/v of a model whose range contains 0 is the whole line; √ of a model that touches negative
/// values falls back to the interval square root of its range.
#[test]
fn singular_series_fall_back_to_interval_enclosures() {
    let monomials = Monomials::new(1, 4).unwrap();
    let b = QBox::new(vec![-0.5], vec![1.0]);
    let frame = ModelBox::new(&monomials, &b);
    let x = TaylorModel::variable(&frame, 0);
    assert_eq!(x.clone().reciprocal().range(), Interval::ENTIRE);
    let root = x.sqrt().range();
    assert!(root.contains(0.0) && root.contains(1.0), "{root:?}");
}

/// A robot's bound forms, with gravity along −z.
fn forms_of(robot: &Robot) -> BoundForms {
    let mut closed = ClosedForm::derive(robot, &Vector3::new(0.0, 0.0, -9.81));
    BoundForms::new(&mut closed)
}

/// Containment on random robots against the numeric reference (`rbd`, written independently
/// of the symbolic path): M and ∂M/∂q_k at sampled points of a box of 0.4 per side lie in their
/// models' ranges, and M in P(x − c) + R. The reference rounds: a few hundred flops per entry at magnitudes up to
/// max|M|, so it is within 1e-12·max|M| of the exact value; 1e-10·max|M| leaves margin, far
/// below the enclosure widths (≥ 1e-4 relative on these boxes for entries that vary).
#[test]
fn models_of_random_mass_matrices_contain_the_reference() {
    for seed in 0..6u64 {
        let mut rng = Rng::new(seed);
        let options = RobotOptions {
            bodies: 3 + rng.index(2),
            mimic: 0,
            tree: seed % 2 == 0,
        };
        let robot = random_robot(&mut rng, &options);
        let forms = forms_of(&robot);
        let joints = forms.joints().to_vec();
        let centre = rng.values(joints.len(), 1.0);
        let b = QBox::new(
            centre.iter().map(|c| c - 0.2).collect(),
            centre.iter().map(|c| c + 0.2).collect(),
        );
        let monomials = Monomials::new(joints.len(), 4).unwrap();
        let frame = ModelBox::new(&monomials, &b);
        let lanes: Vec<TaylorModel> = (0..joints.len())
            .map(|l| TaylorModel::variable(&frame, l))
            .collect();
        let mass = forms
            .eval_in(Form::Mass, |l| lanes[l].clone())
            .swap_remove(0);
        let slopes = forms.eval_in(Form::MassSlopes, |l| lanes[l].clone());
        for _ in 0..20 {
            let x: Vec<f64> = (0..joints.len())
                .map(|l| rng.uniform(b.lo[l], b.hi[l]))
                .collect();
            let mut q = vec![0.3; robot.dof()];
            for (l, &j) in joints.iter().enumerate() {
                q[j] = x[l];
            }
            let m = rbd::mass_matrix(&robot, &q);
            let dm = rbd::mass_matrix_derivatives(&robot, &q);
            let tol = 1e-10 * m.abs().max();
            let n = robot.dof();
            let triangle = (0..n).flat_map(|i| (0..=i).map(move |j| (i, j)));
            for (e, (i, j)) in triangle.enumerate() {
                let r = mass[e].range();
                assert!(
                    r.lo - tol <= m[(i, j)] && m[(i, j)] <= r.hi + tol,
                    "seed {seed}: M[{i}][{j}] = {} outside {r:?}",
                    m[(i, j)]
                );
                let p = polynomial_enclosure(&mass[e], &frame, &x) + mass[e].remainder();
                assert!(
                    p.lo - tol <= m[(i, j)] && m[(i, j)] <= p.hi + tol,
                    "seed {seed}: M[{i}][{j}] = {} outside P + R = {p:?}",
                    m[(i, j)]
                );
                for (k, &joint) in joints.iter().enumerate() {
                    let r = slopes[k][e].range();
                    let v = dm[joint][(i, j)];
                    assert!(
                        r.lo - tol <= v && v <= r.hi + tol,
                        "seed {seed}: ∂M[{i}][{j}]/∂q{joint} = {v} outside {r:?}"
                    );
                }
            }
        }
    }
}

/// Tightness: the remainder of an order-K model of a smooth function is O(w^(K+1)), so halving
/// the box divides its width by about 2^(K+1). The fitted exponent log₂(R(w)/R(w/2)) must be
/// within ½ of K + 1: the next term of the remainder, O(w^(K+2)), shifts it by O(w) (about 0.2
/// at w = 0.1 for this function, whose Taylor coefficients grow by a factor of about 3 per
/// degree), while an enclosure of a lower order would be off by a whole unit.
#[test]
fn the_remainder_shrinks_like_the_order_plus_one() {
    let mut g = Graph::new();
    let (x, y) = (g.var(Q.at(0)), g.var(Q.at(1)));
    let two = g.constant(2.0);
    let y2 = g.mul(two, y);
    let xy = g.add(x, y2);
    let s = g.sin(xy);
    let cx = g.cos(x);
    let num = g.mul(s, cx);
    let sy = g.sin(y);
    let den = g.add(two, sy);
    let q = g.div(num, den);
    let xy_prod = g.mul(x, y);
    let sq = g.mul(xy_prod, xy_prod);
    let one = g.one();
    let under = g.add(one, sq);
    let root = g.sqrt(under);
    let f = g.add(q, root);
    let ir = lowered(&g, f);
    let c = [0.3, -0.2];
    for order in 2..=5 {
        let monomials = Monomials::new(2, order).unwrap();
        let width = |w: f64| {
            let b = QBox::new(vec![c[0] - w, c[1] - w], vec![c[0] + w, c[1] + w]);
            let frame = ModelBox::new(&monomials, &b);
            let m = ir
                .eval_with(|v| TaylorModel::variable(&frame, lane(v)))
                .swap_remove(0);
            m.remainder().hi - m.remainder().lo
        };
        let exponent = (width(0.1) / width(0.05)).log2();
        let want = (order + 1) as f64;
        assert!(
            (exponent - want).abs() <= 0.5,
            "order {order}: remainder exponent {exponent}, want {want}"
        );
    }
}

/// λmin and λmax of a symmetric matrix (floating point).
fn extremes(m: DMatrix<f64>) -> (f64, f64) {
    let e = m.symmetric_eigenvalues();
    (e.min(), e.max())
}

/// The extremes of the eigenvalues of `mass(q2)` over a dense scan of q2 ∈ [−π, π].
fn scan(mass: &dyn Fn(f64) -> DMatrix<f64>) -> (f64, f64) {
    let n = 20_000;
    (0..=n)
        .map(|i| extremes(mass(-PI + 2.0 * PI * i as f64 / n as f64)))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), (a, b)| {
            (lo.min(a), hi.max(b))
        })
}

fn settings(tolerance: f64) -> SearchSettings {
    SearchSettings {
        tolerance,
        absolute: 0.0,
        max_boxes: 20_000,
        seed: None,
        decide: None,
    }
}

/// The root box over the one coordinate M depends on (q2 for both robots): a full turn.
fn full_turn(forms: &BoundForms) -> QBox {
    assert_eq!(forms.joints(), &[1], "M depends on q2 only");
    QBox::new(vec![-PI], vec![PI])
}

/// Certified λmin(M) and λmax(M) over the full turn, searched to a 0.5 % gap (no inertia floor
/// or ceiling: the models alone), against the dense scan: sound (the scan's values are attained, and are
/// f64 eigenvalues of f64 matrices, within 1e-13 relative of the exact ones) and within 1 %.
fn assert_eigen_bounds(forms: &BoundForms, mass: &dyn Fn(f64) -> DMatrix<f64>) {
    let (lo, hi) = scan(mass);
    let run = |extreme, sense| {
        let everywhere = match extreme {
            Extreme::Smallest => 0.0,
            Extreme::Largest => f64::INFINITY,
        };
        let objective = TaylorEigen::new(forms, extreme, everywhere, 4, 1e-3).unwrap();
        search(
            &objective,
            full_turn(forms),
            sense,
            &settings(0.005),
            &|_| {},
        )
    };
    let min: SearchResult = run(Extreme::Smallest, Sense::Min);
    assert!(min.converged, "{min:?}");
    assert!(
        min.certified <= lo * (1.0 + 1e-13),
        "λmin {min:?} above the scan {lo}"
    );
    assert!(
        min.certified >= 0.99 * lo,
        "λmin {min:?} not within 1 % of {lo}"
    );
    let max = run(Extreme::Largest, Sense::Max);
    assert!(max.converged, "{max:?}");
    assert!(
        max.certified >= hi * (1.0 - 1e-13),
        "λmax {max:?} below the scan {hi}"
    );
    assert!(
        max.certified <= 1.01 * hi,
        "λmax {max:?} not within 1 % of {hi}"
    );
    assert_eq!(min, run(Extreme::Smallest, Sense::Min), "deterministic");
}

fn two_link() -> TwoLink {
    TwoLink {
        m1: 1.3,
        m2: 0.9,
        l1: 0.7,
        lc1: 0.35,
        lc2: 0.28,
        i1: 0.06,
        i2: 0.035,
    }
}

/// Spong's M(q2) of the 2-link arm (Robot Modeling and Control, §7.4.2).
fn two_link_mass(p: &TwoLink, q2: f64) -> DMatrix<f64> {
    let c = q2.cos();
    let m11 = p.m1 * p.lc1 * p.lc1
        + p.m2 * (p.l1 * p.l1 + p.lc2 * p.lc2 + 2.0 * p.l1 * p.lc2 * c)
        + p.i1
        + p.i2;
    let m12 = p.m2 * (p.lc2 * p.lc2 + p.l1 * p.lc2 * c) + p.i2;
    let m22 = p.m2 * p.lc2 * p.lc2 + p.i2;
    DMatrix::from_row_slice(2, 2, &[m11, m12, m12, m22])
}

#[test]
fn two_link_eigenvalues_are_certified_within_one_percent() {
    let p = two_link();
    assert_eigen_bounds(&forms_of(&p.robot()), &|q2| two_link_mass(&p, q2));
}

#[test]
fn scara_eigenvalues_are_certified_within_one_percent() {
    let s = Scara::paper();
    assert_eigen_bounds(&forms_of(&s.robot()), &|q2| s.mass(q2));
}

/// The weighted observer condition on the 2-link arm, |q̇_i| ≤ 2: with αL = κ·diag(1, 0.2) the
/// smallest λmin(αL + ½ q̇2 ∂M/∂q2) over a dense scan of q2 and both signs of q̇2 (only q2 enters
/// M, so only q̇2 enters Ṁ) is positive for κ above a critical κ*. The search proves the
/// condition at 1.2 κ* and refutes it (a sampled state where it fails) at 0.8 κ*.
#[test]
fn the_observer_condition_is_decided_on_the_two_link_arm() {
    let p = two_link();
    let forms = forms_of(&p.robot());
    let v = 2.0;
    // ∂M/∂q2 = −m2 l1 lc2 sin q2 · [[2, 1], [1, 0]].
    let slope = |q2: f64| {
        DMatrix::from_row_slice(2, 2, &[2.0, 1.0, 1.0, 0.0]) * (-p.m2 * p.l1 * p.lc2 * q2.sin())
    };
    let shape = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![1.0, 0.2]));
    let margin = |kappa: f64| {
        let n = 20_000;
        (0..=n)
            .flat_map(|i| [-1.0, 1.0].map(|sign| (i, sign)))
            .map(|(i, sign)| {
                let q2 = -PI + 2.0 * PI * i as f64 / n as f64;
                extremes(&shape * kappa + slope(q2) * (0.5 * sign * v)).0
            })
            .fold(f64::INFINITY, f64::min)
    };
    // λmin is increasing in κ: bisect for the critical κ* with margin(κ*) = 0.
    let (mut lo, mut hi) = (1e-6, 100.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if margin(mid) > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let decide = |kappa: f64| {
        let al = &shape * kappa;
        let t = DMatrix::from_diagonal(&al.diagonal().map(|x| 1.0 / x.sqrt()));
        let objective = ObserverCondition::new(&forms, &al, &t, &[v, v], 0.0, 4).unwrap();
        let s = SearchSettings {
            decide: Some(0.0),
            tolerance: 0.0,
            ..settings(0.0)
        };
        search(&objective, full_turn(&forms), Sense::Min, &s, &|_| {})
    };
    assert!(margin(1.2 * hi) > 0.0 && margin(0.8 * hi) < 0.0);
    let proven = decide(1.2 * hi);
    assert!(proven.converged && proven.certified >= 0.0, "{proven:?}");
    let refuted = decide(0.8 * hi);
    assert!(!refuted.converged && refuted.sampled < 0.0, "{refuted:?}");
}

/// On a serial chain the trailing blocks of M depend only on the distal joints, so the
/// elimination order is tip first.
#[test]
fn serial_chains_are_eliminated_tip_first() {
    let forms = forms_of(&example("panda_arm"));
    assert_eq!(elimination_order(&forms), vec![6, 5, 4, 3, 2, 1, 0]);
}

#[test]
fn bad_inputs_are_errors() {
    assert_eq!(
        Monomials::new(17, 2).unwrap_err(),
        BasisError::TooManyDimensions { dims: 17 }
    );
    let forms = forms_of(&two_link().robot());
    let identity = DMatrix::<f64>::identity(2, 2);
    let wrong = DMatrix::<f64>::identity(3, 3);
    assert!(matches!(
        ObserverCondition::new(&forms, &wrong, &identity, &[1.0, 1.0], 0.0, 4),
        Err(ObserverError::Dimensions { rows: 3, .. })
    ));
    assert!(matches!(
        ObserverCondition::new(&forms, &identity, &identity, &[1.0, -1.0], 0.0, 4),
        Err(ObserverError::Speed { joint: 1, .. })
    ));
    assert!(matches!(
        ObserverCondition::new(&forms, &identity, &identity, &[1.0], 0.0, 4),
        Err(ObserverError::Speeds { count: 1, dof: 2 })
    ));
}

//! The time derivatives behind the sampling remainders of controller.md §7, as closed forms,
//! and their certified per-joint magnitudes over boxes of states of R.
//!
//! With τ held over a period, what the momentum structure's step leaves out is how the model
//! terms move within the period:
//! * the momentum rate of (7) without the torques, w = Cᵀ(q, q̇) q̇ − G(q), whose change over a
//!   period is the observer's remainder Δ_k of §7. Along the motion
//!   ẇ = Σ_l ∂w/∂q_l q̇_l + Σ_l ∂w/∂q̇_l q̈_l: a closed form in (q, q̇, q̈), linear in q̈;
//! * the Slotine–Li torque of §3 at the reference acceleration, u = M(q) q̈r + C(q, q̇) q̇r + G(q),
//!   whose change over a period is the tracking loop's remainder. With d/dt q̇r = q̈r,
//!   u̇ = Σ_l (∂u/∂q_l q̇_l + ∂u/∂q̇_l q̈_l + ∂u/∂q̇r_l q̈r_l + ∂u/∂q̈r_l q⃛r_l): a closed form in
//!   (q, q̇, q̇r, q̈r, q̈, q⃛r), linear in (q̈, q̈r, q⃛r) jointly (u is linear in q̈r and affine
//!   in q̇r);
//! * G(q) itself, for the torque the reference envelope needs (module `effort`).
//!
//! Each derivative is a sum of forward-mode passes of the graph
//! ([`Graph::time_derivatives`](crate::expr::Graph::time_derivatives)), one per pair of an input
//! and its rate.
//!
//! Each form is lowered with its coefficients in the inputs it is linear in: f = f⁰ + Σ_F C_F x_F
//! for the families F (q̈ for ẇ; q̈, q̈r, q⃛r for u̇), f⁰ the form at x_F = 0 and C_F = ∂f/∂x_F
//! (symbolic, exact, free of x_F).
//!
//! [`rate_magnitudes`] bounds max |f_i| for every joint i over a [`StateSet`]: positions in R's
//! bound box, ‖q̇‖ ≤ a speed, |q̇r_j| ≤ a bound, and each linear family in a ball ‖x_F‖ ≤ r_F.
//! Over the balls the maximum is exact, |f⁰_i| + Σ_F r_F ‖(C_F)_i,:‖₂, so branch and bound
//! ([`search`]) splits only the positions and velocities the form reads: those are the lanes of
//! its centred forms ([`Centred`]), q̇r enters as an interval, and a box whose velocities lie
//! outside the speed's ball holds no state of the set. One search per joint shares the budget.
//! The sampled value of a box is attained: the exact maximum over the balls at its centre, its
//! velocity pulled onto the speed's ball when outside.

use crate::bounds::enclosure::centred::{Centred, Offsets};
use crate::bounds::enclosure::forms::QBox;
use crate::bounds::enclosure::objectives::with_lanes;
use crate::bounds::enclosure::search::{search, BoxBound, BoxObjective, SearchSettings, Sense};
use crate::dynamics::symbols::{GRAVITY, Q, QD, QDD_R, QD_R};
use crate::dynamics::ClosedForm;
use crate::expr::{Graph, Id, Interval, Ir, Label, Output, Shape, Symbol, SymbolInfo, Var};
use crate::sampling::Halton;
use nalgebra::Vector3;

/// The joint accelerations q̈ (an input of the rate forms alone).
pub const ACCELERATION: Symbol = Symbol::new(&SymbolInfo {
    text: "qdd",
    latex: "\\ddot q",
    latex_subscript: "",
    angle: false,
});

/// The rate q⃛r of the reference acceleration (an input of the rate forms alone).
pub const REFERENCE_JERK: Symbol = Symbol::new(&SymbolInfo {
    text: "qdddr",
    latex: "\\dddot q",
    latex_subscript: "r,",
    angle: false,
});

/// ẇ = d/dt(Cᵀq̇ − G) (an output of the rate forms).
pub const MOMENTUM_RATE: Symbol = Symbol::new(&SymbolInfo {
    text: "momentum_rate",
    latex: "\\dot w",
    latex_subscript: "",
    angle: false,
});

/// u̇ = d/dt(M q̈r + C q̇r + G) (an output of the rate forms).
pub const REFERENCE_TORQUE_RATE: Symbol = Symbol::new(&SymbolInfo {
    text: "reference_torque_rate",
    latex: "\\dot u",
    latex_subscript: "",
    angle: false,
});

/// The lowered closed forms of the rates, for one robot. See the module documentation.
pub struct RateForms {
    dof: usize,
    gravity_vector: Vector3<f64>,
    momentum_rate: LinearForm,
    reference_rate: LinearForm,
    gravity: Ir,
}

/// A vector form lowered with its coefficients in the families it is linear in: block 0 is f,
/// block 1 + k is the n×n matrix ∂f/∂x_F of family `linear[k]`.
struct LinearForm {
    ir: Ir,
    linear: Vec<Symbol>,
}

/// The quantity a [`rate_magnitudes`] search bounds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rate {
    /// ẇ, in (q, q̇, q̈).
    Momentum,
    /// u̇, in (q, q̇, q̇r, q̈r, q̈, q⃛r).
    ReferenceTorque,
}

impl RateForms {
    /// Derives ẇ and u̇ in `closed`'s graph and lowers them, with their coefficients, and G
    /// (`closed` derived under the gravitational acceleration `gravity_vector`).
    pub fn new(closed: &mut ClosedForm, gravity_vector: &Vector3<f64>) -> RateForms {
        let n = closed.dof;
        let w: Vec<Id> = {
            let ct = closed
                .coriolis_transpose_by(closed.coriolis_transpose_method)
                .to_vec();
            let gravity = closed.gravity.clone();
            let g = &mut closed.graph;
            ct.iter()
                .zip(&gravity)
                .map(|(&c, &t)| g.sub(c, t))
                .collect()
        };
        let tau_ref = closed.tau_ref.clone();
        let g = &mut closed.graph;
        let momentum_rate = sum_of_rates(g, &w, &[(Q, QD), (QD, ACCELERATION)]);
        let reference_rate = sum_of_rates(
            g,
            &tau_ref,
            &[
                (Q, QD),
                (QD, ACCELERATION),
                (QD_R, QDD_R),
                (QDD_R, REFERENCE_JERK),
            ],
        );
        let momentum_rate = LinearForm::new(closed, MOMENTUM_RATE, momentum_rate, &[ACCELERATION]);
        let reference_rate = LinearForm::new(
            closed,
            REFERENCE_TORQUE_RATE,
            reference_rate,
            &[ACCELERATION, QDD_R, REFERENCE_JERK],
        );
        let gravity = Ir::lower(
            &closed.graph,
            &[Output {
                label: Label::of(GRAVITY),
                shape: Shape::Vector(n),
                nodes: closed.gravity.clone(),
            }],
        );
        RateForms {
            dof: n,
            gravity_vector: *gravity_vector,
            momentum_rate,
            reference_rate,
            gravity,
        }
    }

    /// Number of joints n.
    pub fn dof(&self) -> usize {
        self.dof
    }

    fn form(&self, rate: Rate) -> &LinearForm {
        match rate {
            Rate::Momentum => &self.momentum_rate,
            Rate::ReferenceTorque => &self.reference_rate,
        }
    }

    /// The lowered G(q).
    pub fn gravity(&self) -> &Ir {
        &self.gravity
    }

    /// The gravitational acceleration G was derived under (base frame).
    pub fn gravity_vector(&self) -> &Vector3<f64> {
        &self.gravity_vector
    }
}

impl LinearForm {
    fn new(closed: &mut ClosedForm, symbol: Symbol, f: Vec<Id>, linear: &[Symbol]) -> LinearForm {
        let n = f.len();
        let mut outputs = vec![Output {
            label: Label::of(symbol),
            shape: Shape::Vector(n),
            nodes: f.clone(),
        }];
        for &family in linear {
            let columns: Vec<Vec<Id>> = (0..n)
                .map(|j| closed.graph.derivatives(&f, family.at(j)))
                .collect();
            outputs.push(Output {
                label: Label::derivative(symbol, family.at(0)),
                shape: Shape::Matrix { rows: n, cols: n },
                nodes: (0..n)
                    .flat_map(|i| columns.iter().map(move |c| c[i]))
                    .collect(),
            });
        }
        LinearForm {
            ir: Ir::lower(&closed.graph, &outputs),
            linear: linear.to_vec(),
        }
    }
}

/// Σ over `pairs` (x, ẋ) of the time derivative of `f` when x moves at ẋ.
fn sum_of_rates(g: &mut Graph, f: &[Id], pairs: &[(Symbol, Symbol)]) -> Vec<Id> {
    let parts: Vec<Vec<Id>> = pairs
        .iter()
        .map(|&(x, rate)| g.time_derivatives(f, x, rate))
        .collect();
    (0..f.len())
        .map(|i| {
            let terms: Vec<Id> = parts.iter().map(|p| p[i]).collect();
            g.sum(&terms)
        })
        .collect()
}

/// The states a [`rate_magnitudes`] search ranges over (module documentation).
#[derive(Clone, Debug, PartialEq)]
pub struct StateSet {
    /// q_j ∈ positions\[j\] (R's bound box).
    pub positions: Vec<Interval>,
    /// ‖q̇‖ ≤ this.
    pub speed: f64,
    /// |q̇r_j| ≤ this.
    pub reference_velocity: f64,
    /// ‖q̈r‖ ≤ this.
    pub reference_acceleration: f64,
    /// ‖q̈‖ ≤ this.
    pub acceleration: f64,
    /// ‖q⃛r‖ ≤ this.
    pub reference_jerk: f64,
}

impl StateSet {
    /// The radius of the ball of a linear family.
    fn radius(&self, family: Symbol) -> f64 {
        if family == QDD_R {
            self.reference_acceleration
        } else if family == ACCELERATION {
            self.acceleration
        } else if family == REFERENCE_JERK {
            self.reference_jerk
        } else {
            panic!("{} is not a linear input of the rate forms", family.text())
        }
    }
}

/// Per-joint bounds of max |f_i| over a [`StateSet`].
#[derive(Clone, Debug, PartialEq)]
pub struct Magnitudes {
    /// Sound for every state of the set.
    pub certified: Vec<f64>,
    /// Attained at sampled states of the set (estimates from inside).
    pub sampled: Vec<f64>,
    pub boxes: usize,
}

/// Quasi-random states of the set sampled before the searches.
const SCALE_SAMPLES: u64 = 256;

/// The seed of those states (fixed: certificates are deterministic).
const SCALE_SEED: u64 = 0x7a7e;

/// The relative gap at which a search stops.
const TOLERANCE: f64 = 0.02;

/// max |f_i| of `rate` attained at quasi-random states of `set` (and its centre), every joint:
/// estimates from inside, lower bounds of the maxima.
pub fn rate_samples(forms: &RateForms, rate: Rate, set: &StateSet) -> Vec<f64> {
    let objective = Magnitude::new(forms.form(rate), set, forms.dof);
    objective.samples(&objective.root())
}

/// Bounds max |f_i| of `rate` over `set`, every joint, with at most `budget` boxes in all, one
/// search per joint (module documentation).
pub fn rate_magnitudes(forms: &RateForms, rate: Rate, set: &StateSet, budget: usize) -> Magnitudes {
    let objective = Magnitude::new(forms.form(rate), set, forms.dof);
    let root = objective.root();
    let mut sampled = objective.samples(&root);
    let mut certified = Vec::with_capacity(forms.dof);
    let mut boxes = 0;
    for (i, seed) in sampled.iter_mut().enumerate() {
        let joint = OneJoint {
            inner: &objective,
            joint: i,
        };
        let result = search(
            &joint,
            root.clone(),
            Sense::Max,
            &SearchSettings {
                tolerance: TOLERANCE,
                absolute: 0.0,
                max_boxes: (budget / forms.dof).max(1),
                seed: Some(*seed),
                decide: None,
            },
            &|_| {},
        );
        *seed = seed.max(objective.attained(&result.at)[i]);
        certified.push(result.certified);
        boxes += result.boxes;
    }
    Magnitudes {
        certified,
        sampled,
        boxes,
    }
}

/// max |f_i| over a box for one [`LinearForm`], every joint.
struct Magnitude<'a> {
    form: &'a LinearForm,
    set: &'a StateSet,
    dof: usize,
    /// The searched dimensions: (input family, joint), positions first.
    dims: Vec<(Symbol, usize)>,
    /// Where the velocities start among them.
    first_velocity: usize,
}

impl<'a> Magnitude<'a> {
    fn new(form: &'a LinearForm, set: &'a StateSet, dof: usize) -> Magnitude<'a> {
        let of = |symbol: Symbol| -> Vec<(Symbol, usize)> {
            form.ir
                .inputs()
                .iter()
                .filter_map(|v| v.of(symbol).map(|j| (symbol, j)))
                .collect()
        };
        let mut dims = of(Q);
        let first_velocity = dims.len();
        dims.extend(of(QD));
        Magnitude {
            form,
            set,
            dof,
            dims,
            first_velocity,
        }
    }

    fn root(&self) -> QBox {
        let (lo, hi) = self
            .dims
            .iter()
            .map(|&(s, j)| {
                if s == Q {
                    (self.set.positions[j].lo, self.set.positions[j].hi)
                } else {
                    (-self.set.speed, self.set.speed)
                }
            })
            .unzip();
        QBox::new(lo, hi)
    }

    /// The searched dimension of an input, if it is one.
    fn dim(&self, v: Var) -> Option<usize> {
        self.dims.iter().position(|&(s, j)| v.of(s) == Some(j))
    }

    /// The family of a linear input, if it is one.
    fn linear(&self, v: Var) -> bool {
        self.form.linear.contains(&v.symbol())
    }

    /// max |f_i| at the centre of `root` and at quasi-random points of it.
    fn samples(&self, root: &QBox) -> Vec<f64> {
        let dims = root.dims();
        let halton = Halton::new(dims.max(1), SCALE_SEED);
        let mut sampled = self.attained(&root.centre());
        for k in 0..SCALE_SAMPLES {
            let u = halton.point(k);
            let x: Vec<f64> = (0..dims)
                .map(|d| {
                    (root.lo[d] + u[d] * (root.hi[d] - root.lo[d])).clamp(root.lo[d], root.hi[d])
                })
                .collect();
            for (s, a) in sampled.iter_mut().zip(self.attained(&x)) {
                *s = s.max(a);
            }
        }
        sampled
    }

    /// Whether the box holds no velocity of the speed's ball.
    fn outside(&self, b: &QBox) -> bool {
        let nearest = (self.first_velocity..b.dims())
            .map(|d| {
                let gap = if b.lo[d] > 0.0 {
                    b.lo[d]
                } else if b.hi[d] < 0.0 {
                    -b.hi[d]
                } else {
                    0.0
                };
                Interval::point(gap) * Interval::point(gap)
            })
            .fold(Interval::point(0.0), |a, x| a + x);
        nearest.lo > (Interval::point(self.set.speed) * Interval::point(self.set.speed)).hi
    }

    /// max |f_i| over the balls at the point `x` of the searched dimensions, its velocity
    /// pulled onto the speed's ball, q̇r at the upper end of its box: attained in the set.
    fn attained(&self, x: &[f64]) -> Vec<f64> {
        let speed = x[self.first_velocity..]
            .iter()
            .map(|v| v * v)
            .sum::<f64>()
            .sqrt();
        let pull = if speed > self.set.speed {
            self.set.speed / speed
        } else {
            1.0
        };
        let values = self.form.ir.eval_with(|v| match self.dim(v) {
            Some(d) if d >= self.first_velocity => x[d] * pull,
            Some(d) => x[d],
            None if self.linear(v) => 0.0,
            None => self.set.reference_velocity,
        });
        self.combine(&values, |x: f64| x.abs())
    }

    /// |f⁰_i| + Σ_F r_F ‖(C_F)_i,:‖₂ from the results of the form, with `mag` the magnitude of a
    /// value (from above for enclosures).
    fn combine<T: Copy>(&self, values: &[T], mag: impl Fn(T) -> f64) -> Vec<f64> {
        let blocks = self.form.ir.blocks();
        let n = self.dof;
        let p = Interval::point;
        let f = blocks[0].values(values);
        (0..n)
            .map(|i| {
                let mut total = p(mag(f[i]));
                for (family, block) in self.form.linear.iter().zip(&blocks[1..]) {
                    let c = block.values(values);
                    let row = (0..n)
                        .map(|j| p(mag(c[i * n + j])) * p(mag(c[i * n + j])))
                        .fold(p(0.0), |a, x| a + x)
                        .sqrt();
                    total = total + p(self.set.radius(*family)) * row;
                }
                total.hi
            })
            .collect()
    }

    /// Bounds of max |f_i| over `b`.
    fn enclose<const D: usize>(&self, b: &QBox) -> Vec<f64> {
        let c = b.centre();
        let offsets: Offsets<D> = std::array::from_fn(|l| {
            if l < b.dims() {
                b.side(l) - Interval::point(c[l])
            } else {
                Interval::point(0.0)
            }
        });
        let r = self.set.reference_velocity;
        let inputs = self.form.ir.bind(|v| match self.dim(v) {
            Some(d) if d < D => Centred::lane(d, b.side(d), c[d], &offsets),
            Some(d) => Centred::constant(b.side(d)),
            None if self.linear(v) => Centred::constant(Interval::point(0.0)),
            None => Centred::constant(Interval::new(-r, r)),
        });
        let mut out = vec![Centred::constant(Interval::point(0.0)); self.form.ir.results().len()];
        self.form.ir.eval(&inputs, &mut Vec::new(), &mut out);
        self.combine(&out, |x: Centred<'_, D>| {
            x.range.lo.abs().max(x.range.hi.abs())
        })
    }
}

/// The bound of one joint's |f_i| of a [`Magnitude`].
struct OneJoint<'a> {
    inner: &'a Magnitude<'a>,
    joint: usize,
}

fn joint_bound<const D: usize>(o: &OneJoint, b: &QBox) -> BoxBound {
    if o.inner.outside(b) {
        return BoxBound {
            certified: 0.0,
            sampled: 0.0,
            split: None,
        };
    }
    BoxBound {
        certified: o.inner.enclose::<D>(b)[o.joint],
        sampled: o.inner.attained(&b.centre())[o.joint],
        split: None,
    }
}

impl BoxObjective for OneJoint<'_> {
    fn bound(&self, b: &QBox) -> BoxBound {
        with_lanes!(b.dims(), joint_bound(self, b))
    }
}

//! The closed forms behind the bounds, lowered once per robot, and their centred enclosures
//! over a box of joint positions.
//!
//! Everything the bounds of controller.md §5–§6b need is a function of q alone, because C and
//! Ṁ are linear in q̇:
//! * M(q);
//! * ∂M/∂q_k, from which Ṁ(q, q̇) = Σ_k ∂M/∂q_k q̇_k and the Christoffel matrix
//!   C(q, q̇)_ij = Σ_k ½ (∂M_ij/∂q_k + ∂M_ik/∂q_j − ∂M_jk/∂q_i) q̇_k of §1;
//! * ∂M⁻¹/∂q_k, from which d/dt M⁻¹ = Σ_k ∂M⁻¹/∂q_k q̇_k.
//!
//! The derivatives are symbolic (graph differentiation of the traced CRBA and of the LᵀDL
//! inverse). Only the joints M depends on span the boxes: M never depends on the coordinate
//! of a joint attached to the fixed base, whose motion moves its subtree rigidly.
//!
//! Enclosures over a box are [`Centred`] values, so linear combinations at a velocity vertex
//! (Ṁ, C, d/dt M⁻¹) keep their shared slopes instead of adding up interval widths.

use super::centred::{Centred, Offsets};
use super::extreme_eigenvalue::Extreme;
use super::second_order::Taylor2;
use crate::dynamics::symbols::{MASS, MASS_INVERSE, Q};
use crate::dynamics::ClosedForm;
use crate::expr::{Domain, Graph, Id, Interval, Ir, Label, Output, Shape, Symbol, SymbolInfo};

/// One box of joint positions, over [`BoundForms::joints`]: per dimension `[lo, hi]`.
#[derive(Clone, Debug, PartialEq)]
pub struct QBox {
    pub lo: Vec<f64>,
    pub hi: Vec<f64>,
}

impl QBox {
    /// The box `[lo_i, hi_i]`.
    ///
    /// # Panics
    /// If the lengths differ or some `lo_i > hi_i` or is not finite (a bug of the caller).
    pub fn new(lo: Vec<f64>, hi: Vec<f64>) -> QBox {
        assert_eq!(lo.len(), hi.len(), "box bounds of different lengths");
        for (a, b) in lo.iter().zip(&hi) {
            assert!(
                a.is_finite() && b.is_finite() && a <= b,
                "invalid box side [{a}, {b}]"
            );
        }
        QBox { lo, hi }
    }

    /// Number of dimensions.
    pub fn dims(&self) -> usize {
        self.lo.len()
    }

    /// Side `i` as an interval.
    pub fn side(&self, i: usize) -> Interval {
        Interval::new(self.lo[i], self.hi[i])
    }

    /// The centre (rounded to nearest; it lies inside the box).
    pub fn centre(&self) -> Vec<f64> {
        self.lo
            .iter()
            .zip(&self.hi)
            .map(|(a, b)| (a + (b - a) / 2.0).clamp(*a, *b))
            .collect()
    }

    /// The two halves across dimension `i`.
    pub fn split(&self, i: usize) -> (QBox, QBox) {
        let mid = (self.lo[i] + (self.hi[i] - self.lo[i]) / 2.0).clamp(self.lo[i], self.hi[i]);
        let mut left = self.clone();
        let mut right = self.clone();
        left.hi[i] = mid;
        right.lo[i] = mid;
        (left, right)
    }
}

/// The shift s of the pivots of M − sI (an input of the bound forms alone).
pub const SHIFT: Symbol = Symbol::new(&SymbolInfo {
    text: "s",
    latex: "s",
    latex_subscript: "",
    angle: false,
});

/// The pivots of a root-first LDLᵀ factorisation (an output of the bound forms alone).
pub const PIVOTS: Symbol = Symbol::new(&SymbolInfo {
    text: "p",
    latex: "p",
    latex_subscript: "",
    angle: false,
});

/// The lowered closed forms of the bounds. See the module documentation.
pub struct BoundForms {
    dof: usize,
    joints: Vec<usize>,
    /// The pivots of M − sI and of sI − M (Sylvester: all positive iff s < λmin, resp.
    /// s > λmax).
    lower_pivots: Ir,
    upper_pivots: Ir,
    mass: Ir,
    mass_slopes: Ir,
    mass_curvatures: Ir,
    inverse_slopes: Ir,
    inverse_curvatures: Ir,
}

/// The quantities whose centred enclosures [`BoundForms::eval`] gives.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Form {
    /// M: one block, its lower triangle.
    Mass,
    /// ∂M/∂q_k: one lower triangle per joint k of [`BoundForms::joints`].
    MassSlopes,
    /// ∂M⁻¹/∂q_k: one lower triangle per joint k of [`BoundForms::joints`].
    InverseSlopes,
}

impl BoundForms {
    /// Derives ∂M/∂q, ∂²M/∂q², ∂M⁻¹/∂q and ∂²M⁻¹/∂q² in `closed`'s graph and lowers them with M.
    pub fn new(closed: &mut ClosedForm) -> BoundForms {
        let n = closed.dof;
        let lower = |m: &[Vec<Id>]| -> Vec<Id> {
            (0..n)
                .flat_map(|i| (0..=i).map(move |j| (i, j)))
                .map(|(i, j)| m[i][j])
                .collect()
        };
        let mass = lower(&closed.mass);
        let inverse = lower(&closed.mass_inverse());
        let g = &mut closed.graph;
        let all: Vec<Vec<Id>> = (0..n).map(|k| g.derivatives(&mass, Q.at(k))).collect();
        // The joints the forms read: those M's closed form mentions (a mention whose
        // derivative simplifies to zero, as in sin² + cos², still makes an input).
        let mentioned = Ir::lower(
            g,
            &[Output {
                label: Label::of(MASS),
                shape: Shape::Symmetric(n),
                nodes: mass.clone(),
            }],
        );
        let mut joints: Vec<usize> = mentioned
            .inputs()
            .iter()
            .filter_map(|v| v.of(Q))
            .chain((0..n).filter(|&k| all[k].iter().any(|&id| !g.is_zero(id))))
            .collect();
        joints.sort_unstable();
        joints.dedup();
        let block = |label, nodes| Output {
            label,
            shape: Shape::Symmetric(n),
            nodes,
        };
        let mut mass_slopes = Vec::new();
        let mut mass_curvatures = Vec::new();
        let mut inverse_slopes = Vec::new();
        let mut inverse_curvatures = Vec::new();
        for &k in &joints {
            let dm = all[k].clone();
            let dinv = g.derivatives(&inverse, Q.at(k));
            for &l in &joints {
                mass_curvatures.push(block(
                    Label::second_derivative(MASS, Q.at(k), Q.at(l)),
                    g.derivatives(&dm, Q.at(l)),
                ));
                inverse_curvatures.push(block(
                    Label::second_derivative(MASS_INVERSE, Q.at(k), Q.at(l)),
                    g.derivatives(&dinv, Q.at(l)),
                ));
            }
            mass_slopes.push(block(Label::derivative(MASS, Q.at(k)), dm));
            inverse_slopes.push(block(Label::derivative(MASS_INVERSE, Q.at(k)), dinv));
        }
        let shift = g.var(SHIFT.at(0));
        let mut pivot_block = |sign: f64| {
            let sign = g.constant(sign);
            let shifted: Vec<Vec<Id>> = (0..n)
                .map(|i| {
                    (0..=i)
                        .map(|j| {
                            let m = g.mul(sign, closed.mass[i][j]);
                            if i == j {
                                let ss = g.mul(sign, shift);
                                g.sub(m, ss)
                            } else {
                                m
                            }
                        })
                        .collect()
                })
                .collect();
            Output {
                label: Label::of(PIVOTS),
                shape: Shape::Vector(n),
                nodes: root_first_pivots(g, &shifted),
            }
        };
        let lower = pivot_block(1.0);
        let upper = pivot_block(-1.0);
        let graph = &closed.graph;
        BoundForms {
            dof: n,
            lower_pivots: Ir::lower(graph, &[lower]),
            upper_pivots: Ir::lower(graph, &[upper]),
            mass: Ir::lower(graph, &[block(Label::of(MASS), mass)]),
            mass_slopes: Ir::lower(graph, &mass_slopes),
            mass_curvatures: Ir::lower(graph, &mass_curvatures),
            inverse_slopes: Ir::lower(graph, &inverse_slopes),
            inverse_curvatures: Ir::lower(graph, &inverse_curvatures),
            joints,
        }
    }

    /// The operations of the curvature form ∂²M/∂q², the largest of the forms a box evaluates.
    pub fn curvature_ops(&self) -> usize {
        self.mass_curvatures.ops().len()
    }

    /// Number of joints n.
    pub fn dof(&self) -> usize {
        self.dof
    }

    /// The joints M depends on, in increasing order: the dimensions of every [`QBox`].
    pub fn joints(&self) -> &[usize] {
        &self.joints
    }

    /// The offsets X_l − c_l of a box's lanes (the first `D` dimensions; the rest are kept as
    /// parameters).
    pub fn offsets<const D: usize>(&self, b: &QBox) -> Offsets<D> {
        let c = b.centre();
        std::array::from_fn(|l| {
            if l < b.dims() {
                b.side(l) - Interval::point(c[l])
            } else {
                Interval::point(0.0)
            }
        })
    }

    /// The value form and the form of its derivatives: block k·m + l of the latter (m the
    /// number of joints) is ∂/∂q_l of block k of the former.
    fn forms(&self, form: Form) -> (&Ir, &Ir) {
        match form {
            Form::Mass => (&self.mass, &self.mass_slopes),
            Form::MassSlopes => (&self.mass_slopes, &self.mass_curvatures),
            Form::InverseSlopes => (&self.inverse_slopes, &self.inverse_curvatures),
        }
    }

    /// The lane of a joint's coordinate.
    fn lane_of(&self, joint: usize) -> usize {
        self.joints
            .iter()
            .position(|&j| j == joint)
            .expect("the bound forms depend only on their joints")
    }

    /// Centred enclosures of `form` over `b`, one lower triangle per block, where `offsets`
    /// are the box's (from [`BoundForms::offsets`]). The slopes of every entry are the
    /// intersection of the chain rule's with the centred enclosure of the symbolic derivative
    /// of the entry (the graph's ∂/∂q_l, itself a closed form evaluated over the box): both
    /// enclose the derivative over the box, and the symbolic one is second-order tight. With
    /// more box dimensions than `D`, the dimensions from `D` on enter as plain intervals.
    pub fn eval<'b, const D: usize>(
        &self,
        form: Form,
        b: &QBox,
        offsets: &'b Offsets<D>,
    ) -> Vec<Vec<Centred<'b, D>>> {
        let (values, derivatives) = self.forms(form);
        let mut blocks = self.centred(values, b, offsets);
        let slopes = self.centred(derivatives, b, offsets);
        let m = self.joints.len();
        for (k, block) in blocks.iter_mut().enumerate() {
            for l in 0..m.min(D) {
                let bound = &slopes[k * m + l];
                for (entry, d) in block.iter_mut().zip(bound) {
                    entry.bound_slope(l, d.range);
                }
            }
        }
        blocks
    }

    /// The centred evaluation of `ir` over `b`, one vector per block.
    fn centred<'b, const D: usize>(
        &self,
        ir: &Ir,
        b: &QBox,
        offsets: &'b Offsets<D>,
    ) -> Vec<Vec<Centred<'b, D>>> {
        let c = b.centre();
        let inputs = ir.bind(|v| {
            let l = self.lane_of(v.of(Q).expect("the bound forms take q only"));
            if l < D {
                Centred::lane(l, b.side(l), c[l], offsets)
            } else {
                Centred::constant(b.side(l))
            }
        });
        let mut out = vec![Centred::constant(Interval::point(0.0)); ir.results().len()];
        ir.eval(&inputs, &mut Vec::new(), &mut out);
        ir.blocks()
            .iter()
            .map(|bl| bl.values(&out).to_vec())
            .collect()
    }

    /// Second-order Taylor forms ([`Taylor2`]) of the lower triangle of M over `b`, and the
    /// box's half-widths per lane: M and ∂M/∂q at the centre in interval arithmetic, and the
    /// centred enclosures of ∂²M/∂q² over the box. With more box dimensions than `D`, the
    /// dimensions from `D` on enter as plain intervals (the form is in the lanes only).
    pub fn taylor<const D: usize>(&self, b: &QBox) -> (Vec<Taylor2<D>>, [f64; D]) {
        let (value_ir, slope_ir, curvature_ir) =
            (&self.mass, &self.mass_slopes, &self.mass_curvatures);
        let c = b.centre();
        let m = self.joints.len();
        let at_centre = |ir: &Ir| -> Vec<Interval> {
            ir.eval_with(|v| {
                let l = self.lane_of(v.of(Q).expect("the bound forms take q only"));
                if l < D {
                    Interval::point(c[l])
                } else {
                    b.side(l)
                }
            })
        };
        let values = at_centre(value_ir);
        let gradients = at_centre(slope_ir);
        let offsets: Offsets<D> = self.offsets(b);
        let hessians = self.centred::<D>(curvature_ir, b, &offsets);
        let entries = values.len();
        let forms = (0..entries)
            .map(|e| Taylor2 {
                centre: values[e],
                gradient: std::array::from_fn(|l| {
                    if l < m {
                        gradients[l * entries + e]
                    } else {
                        Interval::point(0.0)
                    }
                }),
                hessian: std::array::from_fn(|k| {
                    std::array::from_fn(|l| {
                        if k < m && l < m {
                            hessians[k * m + l][e].range
                        } else {
                            Interval::point(0.0)
                        }
                    })
                }),
            })
            .collect();
        let radius = offsets.map(|d| d.lo.abs().max(d.hi.abs()));
        (forms, radius)
    }

    /// Whether every pivot of M − sI (`Extreme::Smallest`) or sI − M (`Extreme::Largest`) is
    /// certified positive over `b`, in centred forms: by Sylvester's law of inertia this proves
    /// λmin(M) > s, resp. λmax(M) < s, at every q of the box. `false` proves nothing.
    pub fn pivots_positive<const D: usize>(
        &self,
        extreme: Extreme,
        b: &QBox,
        offsets: &Offsets<D>,
        s: f64,
    ) -> bool {
        let ir = match extreme {
            Extreme::Smallest => &self.lower_pivots,
            Extreme::Largest => &self.upper_pivots,
        };
        let c = b.centre();
        let inputs = ir.bind(|v| match v.of(Q) {
            Some(joint) => {
                let l = self.lane_of(joint);
                if l < D {
                    Centred::lane(l, b.side(l), c[l], offsets)
                } else {
                    Centred::constant(b.side(l))
                }
            }
            None => Centred::constant(Interval::point(s)),
        });
        let mut out = vec![Centred::constant(Interval::point(0.0)); ir.results().len()];
        ir.eval(&inputs, &mut Vec::new(), &mut out);
        out.iter().all(|p| p.range.lo > 0.0)
    }

    /// `form` at a point `x` of the box coordinates, in f64 (sampled values), one lower
    /// triangle per block.
    pub fn at(&self, form: Form, x: &[f64]) -> Vec<Vec<f64>> {
        self.eval_in(form, |l| x[l])
    }

    /// `form` evaluated in any value [`Domain`], with `lane(l)` the value of the coordinate of
    /// box dimension `l` (joint `joints()[l]`), one lower triangle per block: the entry point
    /// of domains that carry their own box, such as the Taylor models of
    /// [`super::taylor_model`].
    pub fn eval_in<D: Domain>(&self, form: Form, lane: impl Fn(usize) -> D) -> Vec<Vec<D>> {
        let ir = self.forms(form).0;
        let all =
            ir.eval_with(|v| lane(self.lane_of(v.of(Q).expect("the bound forms take q only"))));
        ir.blocks()
            .iter()
            .map(|bl| bl.values(&all).to_vec())
            .collect()
    }
}

/// The pivots d_k of A = LDLᵀ (L unit lower triangular), eliminating from the first index
/// (the root) to the last, for the lower triangle `a` (a\[i\]\[j\], j ≤ i):
/// d_k = a_kk − Σ_{j<k} l_kj² d_j with l_ij = (a_ij − Σ_{m<j} l_im l_jm d_m) / d_j. Root
/// first, so that a robot's heavy proximal joints are eliminated before its light distal ones
/// and each light pivot is its own small inertia less small corrections.
fn root_first_pivots(g: &mut Graph, a: &[Vec<Id>]) -> Vec<Id> {
    let n = a.len();
    let mut l: Vec<Vec<Id>> = vec![Vec::new(); n];
    let mut d: Vec<Id> = Vec::with_capacity(n);
    for i in 0..n {
        for j in 0..i {
            let mut num = a[i][j];
            for m in 0..j {
                let t = g.mul(l[i][m], l[j][m]);
                let t = g.mul(t, d[m]);
                num = g.sub(num, t);
            }
            let lij = g.div(num, d[j]);
            l[i].push(lij);
        }
        let mut di = a[i][i];
        for j in 0..i {
            let sq = g.mul(l[i][j], l[i][j]);
            let t = g.mul(sq, d[j]);
            di = g.sub(di, t);
        }
        d.push(di);
    }
    d
}

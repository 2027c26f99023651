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
use crate::dynamics::symbols::{MASS, MASS_INVERSE, Q};
use crate::dynamics::ClosedForm;
use crate::expr::{Domain, Interval, Ir, Label, Output, Shape};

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

/// The lowered closed forms of the bounds. See the module documentation.
pub struct BoundForms {
    dof: usize,
    joints: Vec<usize>,
    mass: Ir,
    mass_slopes: Ir,
    inverse_slopes: Ir,
}

/// One of the lowered forms of [`BoundForms`].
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
    /// Derives ∂M/∂q and ∂M⁻¹/∂q in `closed`'s graph and lowers the three forms.
    pub fn new(closed: &mut ClosedForm) -> BoundForms {
        let n = closed.dof;
        let lower = |m: &[Vec<crate::expr::Id>]| -> Vec<crate::expr::Id> {
            (0..n)
                .flat_map(|i| (0..=i).map(move |j| (i, j)))
                .map(|(i, j)| m[i][j])
                .collect()
        };
        let mass = lower(&closed.mass);
        let inverse = lower(&closed.mass_inverse());
        let g = &mut closed.graph;
        let all: Vec<(usize, Vec<_>)> = (0..n)
            .map(|k| (k, g.derivatives(&mass, Q.at(k))))
            .collect();
        let slopes: Vec<(usize, Vec<_>)> = all
            .into_iter()
            .filter(|(_, d)| d.iter().any(|&id| !g.is_zero(id)))
            .collect();
        let joints: Vec<usize> = slopes.iter().map(|&(k, _)| k).collect();
        let inverse_slopes: Vec<Output> = joints
            .iter()
            .map(|&k| Output {
                label: Label::derivative(MASS_INVERSE, Q.at(k)),
                shape: Shape::Symmetric(n),
                nodes: g.derivatives(&inverse, Q.at(k)),
            })
            .collect();
        let mass_slopes: Vec<Output> = slopes
            .into_iter()
            .map(|(k, nodes)| Output {
                label: Label::derivative(MASS, Q.at(k)),
                shape: Shape::Symmetric(n),
                nodes,
            })
            .collect();
        let mass_output = Output {
            label: Label::of(MASS),
            shape: Shape::Symmetric(n),
            nodes: mass,
        };
        BoundForms {
            dof: n,
            mass: Ir::lower(&closed.graph, &[mass_output]),
            mass_slopes: Ir::lower(&closed.graph, &mass_slopes),
            inverse_slopes: Ir::lower(&closed.graph, &inverse_slopes),
            joints,
        }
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

    fn ir(&self, form: Form) -> &Ir {
        match form {
            Form::Mass => &self.mass,
            Form::MassSlopes => &self.mass_slopes,
            Form::InverseSlopes => &self.inverse_slopes,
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
    /// are the box's (from [`BoundForms::offsets`]). With more box dimensions than `D`, the
    /// dimensions from `D` on enter as plain intervals.
    pub fn eval<'b, const D: usize>(
        &self,
        form: Form,
        b: &QBox,
        offsets: &'b Offsets<D>,
    ) -> Vec<Vec<Centred<'b, D>>> {
        let c = b.centre();
        let ir = self.ir(form);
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
        ir.blocks().iter().map(|bl| bl.values(&out).to_vec()).collect()
    }

    /// `form` at a point `x` of the box coordinates, in f64 (sampled values), one lower
    /// triangle per block.
    pub fn at(&self, form: Form, x: &[f64]) -> Vec<Vec<f64>> {
        let ir = self.ir(form);
        let all = ir.eval_with(|v| {
            f64::constant(x[self.lane_of(v.of(Q).expect("the bound forms take q only"))])
        });
        ir.blocks().iter().map(|bl| bl.values(&all).to_vec()).collect()
    }
}

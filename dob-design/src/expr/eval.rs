//! The one evaluator of the lowered form, generic over the value [`Domain`].
//!
//! The same straight-line code runs on plain f64 (the model), on outward-rounded intervals
//! (enclosures over a box of states, [`super::Interval`]) and on any other domain a backend
//! defines, such as the interval gradients behind the centred forms of the certified bounds.
//! Evaluation allocates nothing once the caller's temporaries have grown to the number of
//! operations.
//!
//! sin and cos of f64 values come from the `libm` crate, so that results are bit-identical on
//! every host (the platform's libm may differ in the last bit).

use super::ir::Ir;
use super::ops::{Op, Operand};
use super::var::Var;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// A set of values the lowered form can be evaluated in. Values are cloned as they are read
/// (cheap for the `Copy` domains; a domain with heap data, such as Taylor models, pays for it).
pub trait Domain:
    Clone
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// The value of a constant of the graph.
    fn constant(c: f64) -> Self;
    /// √x.
    fn sqrt(self) -> Self;
    /// sin x.
    fn sin(self) -> Self;
    /// cos x.
    fn cos(self) -> Self;
}

impl Domain for f64 {
    fn constant(c: f64) -> f64 {
        c
    }
    fn sqrt(self) -> f64 {
        f64::sqrt(self)
    }
    fn sin(self) -> f64 {
        libm::sin(self)
    }
    fn cos(self) -> f64 {
        libm::cos(self)
    }
}

impl Ir {
    /// Evaluates every output in domain `D`: `inputs[i]` is the value of `inputs()[i]`, `out`
    /// receives one value per entry of [`Ir::results`]. `temps` is scratch: no allocation once
    /// its capacity has reached the number of operations.
    ///
    /// # Panics
    /// If `inputs` or `out` has the wrong length (a bug of the caller).
    pub fn eval<D: Domain>(&self, inputs: &[D], temps: &mut Vec<D>, out: &mut [D]) {
        assert_eq!(inputs.len(), self.inputs.len(), "one value per input");
        assert_eq!(out.len(), self.results.len(), "one slot per output");
        temps.clear();
        temps.reserve(self.ops.len());
        let get = |o: Operand, temps: &[D]| match o {
            Operand::Const(c) => D::constant(c),
            Operand::Input(i) => inputs[i].clone(),
            Operand::Temp(k) => temps[k].clone(),
        };
        for op in &self.ops {
            let v = match *op {
                Op::Add(a, b) => get(a, temps) + get(b, temps),
                Op::Sub(a, b) => get(a, temps) - get(b, temps),
                Op::Mul(a, b) => get(a, temps) * get(b, temps),
                Op::Div(a, b) => get(a, temps) / get(b, temps),
                Op::Neg(a) => -get(a, temps),
                Op::Sqrt(a) => get(a, temps).sqrt(),
                Op::Sin(a) => get(a, temps).sin(),
                Op::Cos(a) => get(a, temps).cos(),
            };
            temps.push(v);
        }
        for (o, &r) in out.iter_mut().zip(&self.results) {
            *o = get(r, temps);
        }
    }

    /// Evaluates in domain `D` with `value` giving each input; allocates its result.
    pub fn eval_with<D: Domain>(&self, value: impl Fn(Var) -> D) -> Vec<D> {
        let inputs = self.bind(value);
        let mut out = vec![D::constant(0.0); self.results.len()];
        self.eval(&inputs, &mut Vec::new(), &mut out);
        out
    }
}

#[cfg(test)]
mod tests {
    use super::super::graph::{Graph, Id};
    use super::super::interval::Interval;
    use super::super::program::Program;
    use super::super::testing::{eval_node, point, recipe, vars, vector_ir, Q};
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(crate::proptest_config())]

        /// f64 evaluation (the generic evaluator and the compiled program) equals direct
        /// recursive evaluation of the graph, bit for bit: all perform the same operations.
        #[test]
        fn f64_evaluation_matches_graph(rs in prop::collection::vec(recipe(), 1..4), x in prop::array::uniform3(-2.0..2.0f64)) {
            let mut g = Graph::new();
            let outs: Vec<Id> = rs.iter().map(|r| r.build(&mut g)).collect();
            let ir = vector_ir(&g, &outs);
            let want: Vec<f64> = outs.iter().map(|&f| eval_node(&g, f, &point(x))).collect();
            let got = ir.eval_with(point(x));
            let mut fast = vec![0.0; outs.len()];
            Program::new(&ir).run(&ir.bind(point(x)), &mut Vec::new(), &mut fast);
            for ((w, g1), g2) in want.iter().zip(&got).zip(&fast) {
                prop_assert!(w.to_bits() == g1.to_bits() || (w.is_nan() && g1.is_nan()), "{w} vs {g1}");
                prop_assert!(g1.to_bits() == g2.to_bits() || (g1.is_nan() && g2.is_nan()));
            }
        }

        /// Interval evaluation of a composite expression encloses point evaluations inside
        /// the boxes.
        #[test]
        fn interval_evaluation_encloses_points(
            r in recipe(),
            lo in prop::array::uniform3(-2.0..2.0f64),
            w in prop::array::uniform3(0.0..1.5f64),
            t in prop::collection::vec(prop::array::uniform3(0.0..=1.0f64), 4),
        ) {
            let mut g = Graph::new();
            let f = r.build(&mut g);
            let ir = vector_ir(&g, &[f]);
            let boxes = |v: Var| vars().iter().position(|&u| u == v)
                .map_or(Interval::point(0.0), |i| Interval::new(lo[i], lo[i] + w[i]));
            let enclosure = ir.eval_with(boxes)[0];
            for t in t {
                let x: [f64; 3] = std::array::from_fn(|i| (lo[i] + t[i] * w[i]).min(lo[i] + w[i]));
                let v = ir.eval_with(point(x))[0];
                prop_assert!(v.is_nan() || enclosure.contains(v), "{v} outside {enclosure:?} for {r:?}");
            }
        }
    }

    #[test]
    fn evaluation_reuses_its_temporaries() {
        let mut g = Graph::new();
        let x = g.var(Q.at(0));
        let c = g.cos(x);
        let s = g.sin(x);
        let f = g.mul(c, s);
        let ir = vector_ir(&g, &[f]);
        let mut temps = Vec::new();
        let mut out = [0.0];
        ir.eval(&[0.3], &mut temps, &mut out);
        let cap = temps.capacity();
        ir.eval(&[0.4], &mut temps, &mut out);
        assert_eq!(temps.capacity(), cap);
        assert_eq!(out[0], libm::cos(0.4) * libm::sin(0.4));
    }
}

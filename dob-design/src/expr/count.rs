//! Operation counts of the lowered form (`dob model --stats`, the README's tables, the
//! emitted step's cost).

use super::ir::Ir;
use super::ops::Op;

/// Arithmetic cost of a closed form, counted on its [`Ir`] (so shared subexpressions count
/// once, constants and inputs not at all). Each add, sub, mul, div, neg, sqrt and
/// trigonometric call counts once and `total` is their sum:
/// * `add` counts additions, subtractions and negations,
/// * `mul` counts multiplications,
/// * `div` counts divisions and square roots,
/// * `trig` counts sin and cos calls.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct OpCount {
    /// Additions, subtractions and negations.
    pub add: usize,
    /// Multiplications.
    pub mul: usize,
    /// Divisions and square roots.
    pub div: usize,
    /// sin and cos calls.
    pub trig: usize,
    /// add + mul + div + trig.
    pub total: usize,
}

impl Ir {
    /// The operation counts of this lowered form (see [`OpCount`]).
    pub fn op_count(&self) -> OpCount {
        let mut c = OpCount::default();
        for op in self.ops() {
            let slot = match op {
                Op::Add(..) | Op::Sub(..) | Op::Neg(_) => &mut c.add,
                Op::Mul(..) => &mut c.mul,
                Op::Div(..) | Op::Sqrt(_) => &mut c.div,
                Op::Sin(_) | Op::Cos(_) => &mut c.trig,
            };
            *slot += 1;
        }
        c.total = c.add + c.mul + c.div + c.trig;
        c
    }
}

#[cfg(test)]
mod tests {
    use super::super::graph::{Graph, Id};
    use super::super::testing::{vector_ir, Q, QD};
    use super::*;

    fn count(g: &Graph, outs: &[Id]) -> OpCount {
        vector_ir(g, outs).op_count()
    }

    fn abcd(g: &mut Graph) -> [Id; 4] {
        [Q.at(0), Q.at(1), QD.at(0), QD.at(1)].map(|v| g.var(v))
    }

    #[test]
    fn a_b_plus_c_d_is_three_ops() {
        let mut g = Graph::new();
        let [a, b, c, d] = abcd(&mut g);
        let f = g.dot(&[a, c], &[b, d]);
        let want = OpCount {
            add: 1,
            mul: 2,
            div: 0,
            trig: 0,
            total: 3,
        };
        assert_eq!(count(&g, &[f]), want);
    }

    #[test]
    fn subtraction_and_negation_count_as_adds() {
        let mut g = Graph::new();
        let [a, b, c, _] = abcd(&mut g);
        let d = g.sub(a, b);
        assert_eq!(count(&g, &[d]).add, 1, "a − b is one op");
        let n = g.neg(c);
        let want = OpCount {
            add: 2,
            mul: 0,
            div: 0,
            trig: 0,
            total: 2,
        };
        assert_eq!(count(&g, &[d, n]), want);
    }

    #[test]
    fn shared_trig_counts_once() {
        let mut g = Graph::new();
        let [q, x, y, _] = abcd(&mut g);
        let s = g.sin(q);
        let c = g.cos(q);
        let f = g.mul(s, x);
        let h = g.mul(s, y);
        let r = g.div(f, c);
        let w = g.sqrt(h);
        let want = OpCount {
            add: 0,
            mul: 2,
            div: 2,
            trig: 2,
            total: 6,
        };
        assert_eq!(count(&g, &[r, w, s]), want);
    }

    #[test]
    fn constants_and_inputs_are_free() {
        let mut g = Graph::new();
        let [a, ..] = abcd(&mut g);
        let k = g.constant(4.0);
        assert_eq!(count(&g, &[a, k]), OpCount::default());
    }
}

//! Symbolic differentiation on the graph: ∂M/∂q for the Christoffel symbols of
//! controller.md §1, Ṁ(q, q̇) and d/dt M⁻¹ for the bounds of §5–§6b.
//!
//! Forward mode: one pass over the nodes reachable from the differentiated expressions, in id
//! order (which is topological), assigning each node its tangent through the same simplifying
//! constructors. The tangent of an input is given by a seed, so both the partial derivative
//! ∂f/∂v (seed 1 on v) and the time derivative along q̇ (seed q̇_i on q_i) are one pass, and
//! the tangents of shared subexpressions are shared by all expressions of one call.

use super::graph::{Graph, Id, Node};
use super::var::{Symbol, Var};

impl Graph {
    /// Symbolic ∂f/∂v, memoised per node within the call.
    pub fn derivative(&mut self, f: Id, v: Var) -> Id {
        self.derivatives(&[f], v)[0]
    }

    /// Symbolic ∂f/∂v of each `f` in `fs` (e.g. every entry of M), memoised per node across
    /// all of them: cheaper than one [`Graph::derivative`] call per entry.
    pub fn derivatives(&mut self, fs: &[Id], v: Var) -> Vec<Id> {
        let one = self.one();
        self.directional(fs, &|w| (w == v).then_some(one))
    }

    /// d f/dt when the members of `position` move with the rates `rate` (member for member):
    /// Σ_i ∂f/∂position_i · rate_i, e.g. Ṁ(q, q̇) = Σ_i ∂M/∂q_i q̇_i.
    pub fn time_derivative(&mut self, f: Id, position: Symbol, rate: Symbol) -> Id {
        self.time_derivatives(&[f], position, rate)[0]
    }

    /// [`Graph::time_derivative`] of each `f` in `fs`, memoised per node across all of them.
    pub fn time_derivatives(&mut self, fs: &[Id], position: Symbol, rate: Symbol) -> Vec<Id> {
        let seeds: Vec<(Var, Id)> = self
            .variables()
            .into_iter()
            .filter_map(|v| v.of(position).map(|i| (v, rate.at(i))))
            .map(|(v, r)| (v, self.var(r)))
            .collect();
        self.directional(fs, &|w| {
            seeds.iter().find(|&&(v, _)| v == w).map(|&(_, r)| r)
        })
    }

    /// Directional derivatives of `fs`: the tangent of input `w` is `seed(w)` (zero if `None`).
    fn directional(&mut self, fs: &[Id], seed: &dyn Fn(Var) -> Option<Id>) -> Vec<Id> {
        let reachable = self.reachable(fs);
        let zero = self.zero();
        let mut tangent = vec![zero; reachable.len()];
        for (i, _) in reachable.iter().enumerate().filter(|(_, &r)| r) {
            let id = Id::from_index(i);
            let d = |x: Id| tangent[x.index()];
            tangent[i] = match *self.node(id) {
                Node::Const(_) => zero,
                Node::Var(w) => seed(w).unwrap_or(zero),
                Node::Sin(u) if !self.is_zero(d(u)) => {
                    let c = self.cos(u);
                    self.mul(c, d(u))
                }
                Node::Cos(u) if !self.is_zero(d(u)) => {
                    let s = self.sin(u);
                    let p = self.mul(s, d(u));
                    self.neg(p)
                }
                Node::Sin(_) | Node::Cos(_) => zero,
                Node::Add(a, b) => self.add(d(a), d(b)),
                Node::Mul(a, b) => {
                    let l = self.mul(d(a), b);
                    let r = self.mul(a, d(b));
                    self.add(l, r)
                }
                Node::Neg(a) => self.neg(d(a)),
                // (a/b)' = (a' − (a/b)·b') / b, reusing the quotient node itself.
                Node::Div(a, b) => {
                    let p = self.mul(id, d(b));
                    let n = self.sub(d(a), p);
                    self.div(n, b)
                }
                // (√a)' = a' / (2√a).
                Node::Sqrt(a) if !self.is_zero(d(a)) => {
                    let two = self.constant(2.0);
                    let den = self.mul(two, id);
                    self.div(d(a), den)
                }
                Node::Sqrt(_) => zero,
            };
        }
        fs.iter().map(|f| tangent[f.index()]).collect()
    }

    /// Which of the nodes up to the largest of `roots` are reachable from `roots`.
    fn reachable(&self, roots: &[Id]) -> Vec<bool> {
        let top = roots.iter().map(|r| r.index() + 1).max().unwrap_or(0);
        let mut seen = vec![false; top];
        let mut stack = roots.to_vec();
        while let Some(id) = stack.pop() {
            if std::mem::replace(&mut seen[id.index()], true) {
                continue;
            }
            stack.extend(self.children(id));
        }
        seen
    }
}

#[cfg(test)]
mod tests {
    use super::super::testing::{eval_node, point, recipe, vars, Q, QD};
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(crate::proptest_config())]

        /// ∂f/∂v against a central finite difference of the directly evaluated graph.
        #[test]
        fn derivative_matches_central_differences(
            r in recipe(),
            x in prop::array::uniform3(-2.0..2.0f64),
            k in 0..3usize,
        ) {
            let mut g = Graph::new();
            let f = r.build(&mut g);
            let df = g.derivative(f, vars()[k]);
            let h = 1e-5;
            let mut xp = x;
            let mut xm = x;
            xp[k] += h;
            xm[k] -= h;
            let fd = (eval_node(&g, f, &point(xp)) - eval_node(&g, f, &point(xm))) / (2.0 * h);
            let exact = eval_node(&g, df, &point(x));
            // Central differences have error O(h² f''') + O(ε f / h); the scale covers both.
            let scale = 1.0 + eval_node(&g, f, &point(x)).abs() + exact.abs();
            prop_assert!((fd - exact).abs() <= 1e-5 * scale, "fd {fd}, symbolic {exact}");
        }

        /// The time derivative equals Σ ∂f/∂q_i q̇_i assembled from the partial derivatives.
        #[test]
        fn time_derivative_is_the_chain_rule(r in recipe(), x in prop::array::uniform3(-2.0..2.0f64)) {
            let mut g = Graph::new();
            let f = r.build(&mut g);
            let dt = g.time_derivative(f, Q, QD);
            let d0 = g.derivative(f, Q.at(0));
            let d1 = g.derivative(f, Q.at(1));
            let input = |v: Var| if v == QD.at(1) { 0.75 } else { point(x)(v) };
            let want = eval_node(&g, d0, &input) * x[2] + eval_node(&g, d1, &input) * 0.75;
            let got = eval_node(&g, dt, &input);
            prop_assert!((got - want).abs() <= 1e-9 * (1.0 + want.abs()), "{got} vs {want}");
        }
    }

    #[test]
    fn hand_derivatives() {
        let mut g = Graph::new();
        let q = g.var(Q.at(0));
        let p = g.var(Q.at(1));
        let s = g.sin(q);
        let c = g.cos(q);
        assert_eq!(g.derivative(s, Q.at(0)), c);
        let ns = g.neg(s);
        assert_eq!(g.derivative(c, Q.at(0)), ns);
        assert_eq!(g.derivative(s, Q.at(1)), g.zero());
        let sp = g.mul(s, p);
        assert_eq!(g.derivative(sp, Q.at(1)), s);
        let cp = g.mul(c, p);
        assert_eq!(g.derivative(sp, Q.at(0)), cp);
        let n_before = g.len();
        assert_eq!(g.derivative(p, Q.at(0)), g.zero());
        assert_eq!(g.len(), n_before, "a constant derivative creates no nodes");
    }

    #[test]
    fn batched_derivatives_equal_single_ones() {
        let mut g = Graph::new();
        let q = g.var(Q.at(0));
        let p = g.var(Q.at(1));
        let s = g.sin(q);
        let f = g.mul(s, p);
        let h = g.div(s, p);
        let k = g.add(f, h);
        let fs = [f, h, k, p];
        let batch = g.derivatives(&fs, Q.at(0));
        let single: Vec<Id> = fs.iter().map(|&f| g.derivative(f, Q.at(0))).collect();
        assert_eq!(batch, single, "hash-consing makes the same nodes");
        let batch = g.time_derivatives(&fs, Q, QD);
        let single: Vec<Id> = fs.iter().map(|&f| g.time_derivative(f, Q, QD)).collect();
        assert_eq!(batch, single);
        assert!(g.derivatives(&[], Q.at(0)).is_empty());
    }
}

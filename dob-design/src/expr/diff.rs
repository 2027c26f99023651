//! Symbolic differentiation on the graph (issue 3 §1: ∂M/∂q for the Christoffel symbols, Ṁ,
//! and the bounds).
//!
//! Forward mode: one pass over the nodes reachable from the differentiated expressions, in id
//! order (which is topological), assigning each node its tangent through the same simplifying
//! constructors. The tangent of an input is given by a seed, so both the partial derivative
//! ∂f/∂v (seed 1 on v) and the time derivative along q̇ (seed q̇_i on q_i) are one pass, and
//! the tangents of shared subexpressions are shared by all expressions of one call.

use super::graph::{Graph, Id, Node, Var};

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

    /// d f/dt when only the first `n` joint positions depend on time:
    /// Σ_{i<n} ∂f/∂q_i · q̇_i (what Ṁ(q, q̇) needs).
    pub fn time_derivative(&mut self, f: Id, n: usize) -> Id {
        self.time_derivatives(&[f], n)[0]
    }

    /// [`Graph::time_derivative`] of each `f` in `fs`, memoised per node across all of them.
    pub fn time_derivatives(&mut self, fs: &[Id], n: usize) -> Vec<Id> {
        let seeds: Vec<Id> = (0..n).map(|i| self.var(Var::Qd(i))).collect();
        self.directional(fs, &|w| match w {
            Var::Q(i) => seeds.get(i).copied(),
            _ => None,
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
    use super::super::testing::{eval_node, point, recipe, VARS};
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// ∂f/∂v against a central finite difference of the directly evaluated graph.
        #[test]
        fn derivative_matches_central_differences(
            r in recipe(),
            x in prop::array::uniform3(-2.0..2.0f64),
            k in 0..3usize,
        ) {
            let mut g = Graph::new();
            let f = r.build(&mut g);
            let df = g.derivative(f, VARS[k]);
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
            let dt = g.time_derivative(f, 2);
            let d0 = g.derivative(f, Var::Q(0));
            let d1 = g.derivative(f, Var::Q(1));
            let input = |v: Var| match v {
                Var::Qd(1) => 0.75,
                v => point(x)(v),
            };
            let want = eval_node(&g, d0, &input) * x[2] + eval_node(&g, d1, &input) * 0.75;
            let got = eval_node(&g, dt, &input);
            prop_assert!((got - want).abs() <= 1e-9 * (1.0 + want.abs()), "{got} vs {want}");
        }
    }

    #[test]
    fn hand_derivatives() {
        let mut g = Graph::new();
        let q = g.var(Var::Q(0));
        let p = g.var(Var::Q(1));
        let s = g.sin(q);
        let c = g.cos(q);
        assert_eq!(g.derivative(s, Var::Q(0)), c);
        let ns = g.neg(s);
        assert_eq!(g.derivative(c, Var::Q(0)), ns);
        assert_eq!(g.derivative(s, Var::Q(1)), g.zero());
        let sp = g.mul(s, p);
        assert_eq!(g.derivative(sp, Var::Q(1)), s);
        let cp = g.mul(c, p);
        assert_eq!(g.derivative(sp, Var::Q(0)), cp);
        let n_before = g.len();
        assert_eq!(g.derivative(p, Var::Q(0)), g.zero());
        assert_eq!(g.len(), n_before, "a constant derivative creates no nodes");
    }

    #[test]
    fn batched_derivatives_equal_single_ones() {
        let mut g = Graph::new();
        let q = g.var(Var::Q(0));
        let p = g.var(Var::Q(1));
        let s = g.sin(q);
        let f = g.mul(s, p);
        let h = g.div(s, p);
        let k = g.add(f, h);
        let fs = [f, h, k, p];
        let batch = g.derivatives(&fs, Var::Q(0));
        let single: Vec<Id> = fs.iter().map(|&f| g.derivative(f, Var::Q(0))).collect();
        assert_eq!(batch, single, "hash-consing makes the same nodes");
        let batch = g.time_derivatives(&fs, 2);
        let single: Vec<Id> = fs.iter().map(|&f| g.time_derivative(f, 2)).collect();
        assert_eq!(batch, single);
        assert!(g.derivatives(&[], Var::Q(0)).is_empty());
    }
}

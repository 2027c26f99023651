//! The hash-consed expression DAG with local simplification at construction.
//!
//! Every distinct [`Node`] exists once ([`Graph`] keeps a `HashMap<Node, Id>`), children are
//! referred to by index, and a child always has a smaller [`Id`] than its parent, so the node
//! vector is in topological order. Common subexpressions are therefore shared for free, and
//! the simplifying constructors below make equal expressions meet.
//!
//! # Simplification rules (applied by the constructors, in this order)
//! * **Constant folding**: every operation whose operands are all constants is evaluated in
//!   f64, as long as the result is finite (otherwise the node is kept unevaluated). Constants
//!   are stored with `-0.0` normalised to `0.0`.
//! * **Zero and one**: `x + 0 = x`, `x·0 = 0`, `x·1 = x`, `x·(−1) = −x`, `0/x = 0`, `x/1 = x`,
//!   `x/(−1) = −x`.
//! * **Negation**: `−(−x) = x`, `−c` folds, `−(c·x) = (−c)·x`.
//! * **Canonical order** of the commutative `Add` and `Mul`: constants first, then by
//!   increasing id, so `a + b` and `b + a` are the same node.
//! * **Constant factors float to the front** of products and are merged:
//!   `c1·(c2·x) = (c1c2)·x`, `c·(−x) = (−c)·x`, `x·(c·y) = c·(x·y)`; signs are pulled out of
//!   products and quotients, `(−x)·y = −(x·y)`, `(−x)/y = x/(−y) = −(x/y)`, and constant factors
//!   out of numerators, `(c·x)/y = c·(x/y)`.
//! * **Like terms** of a sum merge: with `x` written as `1·x`, `−x` as `(−1)·x` and a
//!   constant `c` as `c·1`, `(c·x) + (d·x) = (c + d)·x`; this covers `x + x = 2·x`,
//!   `x + (−x) = 0` and `x − x = 0`. One level into a sum operand too:
//!   `p + (x + y) = (p + x) + y` (or `x + (p + y)`) whenever `p` and `x` (or `y`) are like
//!   terms, e.g. `c1 + (c2 + x) = (c1 + c2) + x` and `a + (b − a) = b`. Products of sums are
//!   never expanded.
//! * **Trigonometric symmetry**: `sin(−x) = −sin x`, `cos(−x) = cos x`; sin/cos of the same
//!   argument are shared by hash-consing.
//!
//! Products of sums are never expanded: expressions stay linear in the size of the traced
//! algorithm. Division and square root appear only where the caller asks for them.
//!
//! # Sections
//! The derivation names what it is computing ([`Graph::push_section`]: "link arm2" inside
//! "the forward pass" inside "τ_ref = M q̈r + C q̇r + G"), and every node records the section
//! that created it. A node met again by hash-consing keeps its first section: the
//! value it names is the same wherever it is reused. Lowering carries the sections to the
//! operations ([`super::Ir::section`]), so that emitted code can say what each run of
//! statements computes.
//!
//! # Provenance of constants
//! A constant the derivation takes from the robot's file is made by [`Graph::named_constant`],
//! which records where it comes from ("the mass of link `arm2`"). Constants are shared by
//! value, so the same node may also stand for a number of the algorithm (a ½, a folded
//! product): such a constant has no provenance ([`Graph::provenance`]), and one that does names
//! every place it comes from and nothing else.

use super::var::Var;
use std::collections::{HashMap, HashSet};

/// Index of a node; children always have smaller ids than their parents (so node order is
/// topological).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Id(u32);

impl Id {
    /// Position of the node in the graph's node vector.
    pub fn index(self) -> usize {
        self.0 as usize
    }

    /// The id at position `i` of the node vector.
    pub(crate) fn from_index(i: usize) -> Id {
        Id(u32::try_from(i).expect("expression graph exceeds 2^32 nodes"))
    }
}

/// One node of the graph.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Node {
    /// A finite constant, stored as its bit pattern so that nodes hash; never NaN, and `-0.0`
    /// is normalised to `0.0`. Read it with [`Graph::as_const`].
    Const(u64),
    /// An input.
    Var(Var),
    /// sin of the child.
    Sin(Id),
    /// cos of the child.
    Cos(Id),
    /// Sum (canonical operand order).
    Add(Id, Id),
    /// Product (canonical operand order, constant first).
    Mul(Id, Id),
    /// Negation.
    Neg(Id),
    /// Quotient.
    Div(Id, Id),
    /// Square root.
    Sqrt(Id),
}

/// The expression DAG. See the module documentation for the simplification rules.
#[derive(Clone, Debug)]
pub struct Graph {
    nodes: Vec<Node>,
    index: HashMap<Node, Id>,
    /// The section each node was created in, by node index (module documentation).
    created_in: Vec<Option<u32>>,
    /// The distinct section names, by number.
    section_names: Vec<String>,
    section_numbers: HashMap<String, u32>,
    /// The open sections, outermost first.
    open: Vec<String>,
    /// The number of the innermost open section's full name.
    current: Option<u32>,
    /// Where each named constant comes from (module documentation).
    origins: HashMap<Id, Vec<String>>,
    /// The constants also made without a name, or by folding.
    unnamed: HashSet<Id>,
}

impl Default for Graph {
    fn default() -> Self {
        Graph::new()
    }
}

/// The constant's bits with `-0.0` normalised to `0.0`.
fn const_bits(x: f64) -> u64 {
    if x == 0.0 {
        0.0f64.to_bits()
    } else {
        x.to_bits()
    }
}

impl Graph {
    /// An empty graph holding only the pre-interned constants 0 and 1.
    pub fn new() -> Graph {
        let mut g = Graph {
            nodes: Vec::new(),
            index: HashMap::new(),
            created_in: Vec::new(),
            section_names: Vec::new(),
            section_numbers: HashMap::new(),
            open: Vec::new(),
            current: None,
            origins: HashMap::new(),
            unnamed: HashSet::new(),
        };
        g.constant(0.0);
        g.constant(1.0);
        g
    }

    fn intern(&mut self, node: Node) -> Id {
        if let Some(&id) = self.index.get(&node) {
            return id;
        }
        let id = Id::from_index(self.nodes.len());
        self.nodes.push(node);
        self.created_in.push(self.current);
        self.index.insert(node, id);
        id
    }

    /// Opens a section inside the open ones: the nodes created until the matching
    /// [`Graph::pop_section`] record it, named by the open sections' names from the outermost
    /// in, joined by ", " ("τ_ref = M q̈r + C q̇r + G, the forward pass, link arm2").
    pub fn push_section(&mut self, name: impl Into<String>) {
        self.open.push(name.into());
        self.current = Some(self.current_number());
    }

    /// Closes the innermost open section.
    ///
    /// # Panics
    /// If no section is open (a bug of the caller).
    pub fn pop_section(&mut self) {
        self.open.pop().expect("a section to close");
        self.current = (!self.open.is_empty()).then(|| self.current_number());
    }

    /// The number of the open sections' full name, interned.
    fn current_number(&mut self) -> u32 {
        let name = self
            .open
            .iter()
            .map(String::as_str)
            .collect::<Vec<_>>()
            .join(", ");
        if let Some(&k) = self.section_numbers.get(&name) {
            return k;
        }
        let k = u32::try_from(self.section_names.len()).expect("fewer than 2^32 sections");
        self.section_names.push(name.clone());
        self.section_numbers.insert(name, k);
        k
    }

    /// The name of the section that created node `id` (none for the nodes created outside
    /// every section).
    pub fn section(&self, id: Id) -> Option<&str> {
        self.created_in[id.index()].map(|k| self.section_names[k as usize].as_str())
    }

    /// The constant `x`.
    ///
    /// # Panics
    /// If `x` is not finite: a NaN or infinite constant is a bug of the caller (URDF numbers
    /// are validated when loading; folding never produces non-finite constants).
    pub fn constant(&mut self, x: f64) -> Id {
        assert!(x.is_finite(), "non-finite constant {x} in an expression");
        let id = self.intern(Node::Const(const_bits(x)));
        self.unnamed.insert(id);
        id
    }

    /// The constant `x`, a number of the robot's file: `origin` says which ("the mass of link
    /// `arm2`"; module documentation).
    ///
    /// # Panics
    /// If `x` is not finite, as [`Graph::constant`].
    pub fn named_constant(&mut self, x: f64, origin: impl Into<String>) -> Id {
        assert!(x.is_finite(), "non-finite constant {x} in an expression");
        let id = self.intern(Node::Const(const_bits(x)));
        let origin = origin.into();
        let origins = self.origins.entry(id).or_default();
        if !origins.contains(&origin) {
            origins.push(origin);
        }
        id
    }

    /// Where the constant `id` comes from, when every use of it is a number of the robot's
    /// file: its origins joined by "; " (module documentation).
    pub fn provenance(&self, id: Id) -> Option<String> {
        if self.unnamed.contains(&id) {
            return None;
        }
        self.origins.get(&id).map(|o| o.join("; "))
    }

    /// `Some(constant(x))` when `x` is finite: the guard of every constant fold.
    fn folded(&mut self, x: f64) -> Option<Id> {
        x.is_finite().then(|| self.constant(x))
    }

    /// The input `v`.
    pub fn var(&mut self, v: Var) -> Id {
        self.intern(Node::Var(v))
    }

    /// The pre-interned constant 0.
    pub fn zero(&self) -> Id {
        Id(0)
    }

    /// The pre-interned constant 1.
    pub fn one(&self) -> Id {
        Id(1)
    }

    /// The node behind `id`.
    pub fn node(&self, id: Id) -> &Node {
        &self.nodes[id.index()]
    }

    /// The operands of `id` (none for constants and inputs).
    pub fn children(&self, id: Id) -> impl Iterator<Item = Id> {
        let (a, b) = match *self.node(id) {
            Node::Const(_) | Node::Var(_) => (None, None),
            Node::Sin(a) | Node::Cos(a) | Node::Neg(a) | Node::Sqrt(a) => (Some(a), None),
            Node::Add(a, b) | Node::Mul(a, b) | Node::Div(a, b) => (Some(a), Some(b)),
        };
        a.into_iter().chain(b)
    }

    /// Every input occurring in the graph, in node order.
    pub fn variables(&self) -> Vec<Var> {
        self.nodes
            .iter()
            .filter_map(|n| match *n {
                Node::Var(v) => Some(v),
                _ => None,
            })
            .collect()
    }

    /// The value of `id` if it is a constant.
    pub fn as_const(&self, id: Id) -> Option<f64> {
        match self.node(id) {
            Node::Const(bits) => Some(f64::from_bits(*bits)),
            _ => None,
        }
    }

    /// Whether `id` is the constant 0.
    pub fn is_zero(&self, id: Id) -> bool {
        id == self.zero()
    }

    /// Number of nodes (including the pre-interned 0 and 1).
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Always false: 0 and 1 are pre-interned.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// sin x; folds constants, `sin(−x) = −sin x`.
    pub fn sin(&mut self, x: Id) -> Id {
        match *self.node(x) {
            Node::Neg(y) => {
                let s = self.sin(y);
                self.neg(s)
            }
            _ => match self.as_const(x).and_then(|c| self.folded(c.sin())) {
                Some(k) => k,
                None => self.intern(Node::Sin(x)),
            },
        }
    }

    /// cos x; folds constants, `cos(−x) = cos x`.
    pub fn cos(&mut self, x: Id) -> Id {
        match *self.node(x) {
            Node::Neg(y) => self.cos(y),
            _ => match self.as_const(x).and_then(|c| self.folded(c.cos())) {
                Some(k) => k,
                None => self.intern(Node::Cos(x)),
            },
        }
    }

    /// Order key of commutative operands: constants first, then by id.
    fn canonical(&self, a: Id, b: Id) -> (Id, Id) {
        let key = |id: Id| (self.as_const(id).is_none(), id);
        if key(a) <= key(b) {
            (a, b)
        } else {
            (b, a)
        }
    }

    /// `x` as a constant coefficient times a base: `c·y → (c, y)`, `−y → (−1, y)`, a
    /// constant `c → (c, 1)`, otherwise `(1, x)`.
    fn split_coefficient(&self, x: Id) -> (f64, Id) {
        match *self.node(x) {
            Node::Const(bits) => (f64::from_bits(bits), self.one()),
            Node::Mul(c, y) => match self.as_const(c) {
                Some(c) => (c, y),
                None => (1.0, x),
            },
            Node::Neg(y) => (-1.0, y),
            _ => (1.0, x),
        }
    }

    /// a + b.
    pub fn add(&mut self, a: Id, b: Id) -> Id {
        if let (Some(x), Some(y)) = (self.as_const(a), self.as_const(b)) {
            if let Some(k) = self.folded(x + y) {
                return k;
            }
        }
        if self.is_zero(a) {
            return b;
        }
        if self.is_zero(b) {
            return a;
        }
        if let Some(m) = self.merge_like(a, b) {
            return m;
        }
        for (p, q) in [(a, b), (b, a)] {
            if let Node::Add(x, y) = *self.node(q) {
                if let Some(m) = self.merge_like(p, x) {
                    return self.add(m, y);
                }
                if let Some(m) = self.merge_like(p, y) {
                    return self.add(x, m);
                }
            }
        }
        let (a, b) = self.canonical(a, b);
        self.intern(Node::Add(a, b))
    }

    /// `(c·u) + (d·u) = (c + d)·u` when `p` and `x` share the base `u` (see
    /// [`Graph::split_coefficient`]); `None` otherwise.
    fn merge_like(&mut self, p: Id, x: Id) -> Option<Id> {
        let (cp, up) = self.split_coefficient(p);
        let (cx, ux) = self.split_coefficient(x);
        if up != ux {
            return None;
        }
        let c = self.folded(cp + cx)?;
        Some(self.mul(c, up))
    }

    /// a − b, built as a + (−b) (lowered back to one subtraction by the tape).
    pub fn sub(&mut self, a: Id, b: Id) -> Id {
        let nb = self.neg(b);
        self.add(a, nb)
    }

    /// −a; folds constants, `−(−x) = x`, `−(c·x) = (−c)·x`.
    pub fn neg(&mut self, a: Id) -> Id {
        if let Some(x) = self.as_const(a) {
            return self.constant(-x);
        }
        match *self.node(a) {
            Node::Neg(x) => x,
            Node::Mul(c, x) if self.as_const(c).is_some() => {
                let nc = self.neg(c);
                self.mul(nc, x)
            }
            _ => self.intern(Node::Neg(a)),
        }
    }

    /// a·b.
    pub fn mul(&mut self, a: Id, b: Id) -> Id {
        let (a, b) = self.canonical(a, b);
        match (self.as_const(a), self.as_const(b)) {
            (Some(x), Some(y)) => {
                if let Some(k) = self.folded(x * y) {
                    return k;
                }
            }
            (Some(c), None) => {
                if c == 0.0 {
                    return self.zero();
                }
                if c == 1.0 {
                    return b;
                }
                if c == -1.0 {
                    return self.neg(b);
                }
                match *self.node(b) {
                    Node::Mul(d, y) => {
                        if let Some(k) = self.as_const(d).and_then(|d| self.folded(c * d)) {
                            return self.mul(k, y);
                        }
                    }
                    Node::Neg(y) => {
                        let nc = self.constant(-c);
                        return self.mul(nc, y);
                    }
                    _ => {}
                }
            }
            (None, None) => {
                for (x, y) in [(a, b), (b, a)] {
                    match *self.node(x) {
                        Node::Neg(u) => {
                            let p = self.mul(u, y);
                            return self.neg(p);
                        }
                        Node::Mul(c, u) if self.as_const(c).is_some() => {
                            let p = self.mul(u, y);
                            return self.mul(c, p);
                        }
                        _ => {}
                    }
                }
            }
            (None, Some(_)) => unreachable!("canonical order puts constants first"),
        }
        self.intern(Node::Mul(a, b))
    }

    /// a / b.
    pub fn div(&mut self, a: Id, b: Id) -> Id {
        if let (Some(x), Some(y)) = (self.as_const(a), self.as_const(b)) {
            if let Some(k) = self.folded(x / y) {
                return k;
            }
        }
        if self.is_zero(a) {
            return a;
        }
        match self.as_const(b) {
            Some(1.0) => return a,
            Some(-1.0) => return self.neg(a),
            _ => {}
        }
        if let Node::Neg(u) = *self.node(a) {
            let q = self.div(u, b);
            return self.neg(q);
        }
        if let Node::Neg(u) = *self.node(b) {
            let q = self.div(a, u);
            return self.neg(q);
        }
        if let Node::Mul(c, u) = *self.node(a) {
            if self.as_const(c).is_some() {
                let q = self.div(u, b);
                return self.mul(c, q);
            }
        }
        self.intern(Node::Div(a, b))
    }

    /// √a; folds non-negative constants.
    pub fn sqrt(&mut self, a: Id) -> Id {
        match self.as_const(a) {
            Some(x) if x >= 0.0 => self.constant(x.sqrt()),
            _ => self.intern(Node::Sqrt(a)),
        }
    }

    /// Σ terms (0 for an empty slice), summed left to right.
    pub fn sum(&mut self, terms: &[Id]) -> Id {
        terms.iter().fold(self.zero(), |acc, &t| self.add(acc, t))
    }

    /// Σ a_i b_i.
    ///
    /// # Panics
    /// If the slices differ in length (a bug of the caller).
    pub fn dot(&mut self, a: &[Id], b: &[Id]) -> Id {
        assert_eq!(
            a.len(),
            b.len(),
            "dot product of slices of different lengths"
        );
        a.iter().zip(b).fold(self.zero(), |acc, (&x, &y)| {
            let p = self.mul(x, y);
            self.add(acc, p)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::super::testing::{eval_node, Q, QD};
    use super::*;

    fn xyz(g: &mut Graph) -> (Id, Id, Id) {
        (g.var(Q.at(0)), g.var(Q.at(1)), g.var(QD.at(0)))
    }

    /// Sections nest outermost first; a node met again keeps the section that made it; a
    /// node made outside every section has none.
    #[test]
    fn nodes_record_the_section_that_made_them() {
        let mut g = Graph::new();
        let (x, y, _) = xyz(&mut g);
        g.push_section("M(q)");
        g.push_section("link `a`");
        let s = g.sin(x);
        g.pop_section();
        let xy = g.mul(x, y);
        g.pop_section();
        g.push_section("τ_ref");
        let again = g.sin(x);
        let sum = g.add(again, xy);
        g.pop_section();
        let outside = g.add(sum, x);
        assert_eq!(again, s);
        assert_eq!(g.section(s), Some("M(q), link `a`"));
        assert_eq!(g.section(xy), Some("M(q)"));
        assert_eq!(g.section(sum), Some("τ_ref"));
        assert_eq!(g.section(outside), None);
        let ir = super::super::testing::vector_ir(&g, &[outside]);
        let sections: Vec<Option<&str>> = (0..ir.ops().len()).map(|k| ir.section(k)).collect();
        assert_eq!(
            sections,
            [Some("M(q), link `a`"), Some("M(q)"), Some("τ_ref"), None]
        );
    }

    /// A constant has a provenance only while every request for it named one: its names
    /// joined, each once; the same value asked for without a name, or made by folding, has
    /// none.
    #[test]
    fn a_constant_has_a_provenance_only_when_every_use_is_named() {
        let mut g = Graph::new();
        let m = g.named_constant(3.0, "the mass of link `a`");
        g.named_constant(3.0, "the mass of link `b`");
        g.named_constant(3.0, "the mass of link `a`");
        assert_eq!(
            g.provenance(m),
            Some("the mass of link `a`; the mass of link `b`".to_string())
        );
        let h = g.named_constant(0.25, "an offset");
        let two = g.constant(2.0);
        let folded = g.mul(two, h);
        assert_eq!(g.as_const(folded), Some(0.5));
        assert_eq!(g.provenance(folded), None);
        let half = g.named_constant(0.5, "another offset");
        assert_eq!(half, folded);
        assert_eq!(g.provenance(half), None, "0.5 is also the algorithm's");
        let one = g.named_constant(1.0, "a unit mass");
        assert_eq!(g.provenance(one), None, "1 is pre-interned, unnamed");
        let x = g.var(Q.at(0));
        let mx = g.mul(m, x);
        let ir = super::super::testing::vector_ir(&g, &[mx]);
        assert_eq!(
            ir.provenance(3.0),
            Some("the mass of link `a`; the mass of link `b`")
        );
        assert_eq!(ir.provenance(0.25), None, "not an operand of the form");
    }

    #[test]
    fn hash_consing_gives_one_node_per_expression() {
        let mut g = Graph::new();
        let (x, y, _) = xyz(&mut g);
        let s1 = g.sin(x);
        let n = g.len();
        let s2 = g.sin(x);
        assert_eq!(s1, s2);
        assert_eq!(g.len(), n);
        let p1 = g.mul(s1, y);
        let p2 = g.mul(s2, y);
        assert_eq!(p1, p2);
        assert_eq!(g.var(Q.at(0)), x);
        assert_ne!(g.var(QD.at(0)), x);
    }

    #[test]
    fn children_precede_parents() {
        let mut g = Graph::new();
        let (x, y, z) = xyz(&mut g);
        let s = g.sin(x);
        let p = g.mul(s, y);
        let q = g.add(p, z);
        let r = g.div(q, x);
        for i in 0..g.len() {
            let id = Id(i as u32);
            let kids: Vec<Id> = match *g.node(id) {
                Node::Sin(a) | Node::Cos(a) | Node::Neg(a) | Node::Sqrt(a) => vec![a],
                Node::Add(a, b) | Node::Mul(a, b) | Node::Div(a, b) => vec![a, b],
                Node::Const(_) | Node::Var(_) => vec![],
            };
            assert!(
                kids.iter().all(|&k| k < id),
                "node {id:?} has a later child"
            );
        }
        assert!(r.index() < g.len());
    }

    #[test]
    fn constants_fold_for_every_op() {
        let mut g = Graph::new();
        let a = g.constant(0.7);
        let b = g.constant(-2.5);
        let cases = [
            (g.add(a, b), 0.7 + -2.5),
            (g.sub(a, b), 0.7 - -2.5),
            (g.mul(a, b), 0.7 * -2.5),
            (g.div(a, b), 0.7 / -2.5),
            (g.neg(a), -0.7),
            (g.sqrt(a), 0.7f64.sqrt()),
            (g.sin(b), (-2.5f64).sin()),
            (g.cos(b), (-2.5f64).cos()),
        ];
        for (id, want) in cases {
            assert_eq!(g.as_const(id), Some(want));
        }
    }

    #[test]
    fn non_finite_folds_are_kept_symbolic() {
        let mut g = Graph::new();
        let one = g.one();
        let zero = g.zero();
        let q = g.div(one, zero);
        assert_eq!(*g.node(q), Node::Div(one, zero));
        let m = g.constant(-1.0);
        let r = g.sqrt(m);
        assert_eq!(*g.node(r), Node::Sqrt(m));
    }

    #[test]
    fn negative_zero_is_normalised() {
        let mut g = Graph::new();
        assert_eq!(g.constant(-0.0), g.zero());
        let z = g.zero();
        assert_eq!(g.neg(z), g.zero());
    }

    #[test]
    fn identities_of_zero_and_one() {
        let mut g = Graph::new();
        let (x, _, _) = xyz(&mut g);
        let (zero, one) = (g.zero(), g.one());
        let m1 = g.constant(-1.0);
        assert_eq!(g.add(x, zero), x);
        assert_eq!(g.add(zero, x), x);
        assert_eq!(g.mul(x, zero), zero);
        assert_eq!(g.mul(zero, x), zero);
        assert_eq!(g.mul(x, one), x);
        assert_eq!(g.mul(one, x), x);
        let nx = g.neg(x);
        assert_eq!(g.mul(x, m1), nx);
        assert_eq!(g.mul(m1, x), nx);
        assert_eq!(g.div(zero, x), zero);
        assert_eq!(g.div(x, one), x);
        assert_eq!(g.div(x, m1), nx);
    }

    #[test]
    fn cancellation_and_double_negation() {
        let mut g = Graph::new();
        let (x, y, _) = xyz(&mut g);
        let s = g.sin(x);
        let e = g.mul(s, y);
        assert_eq!(g.sub(e, e), g.zero());
        let ne = g.neg(e);
        assert_eq!(g.add(e, ne), g.zero());
        assert_eq!(g.add(ne, e), g.zero());
        assert_eq!(g.neg(ne), e);
        assert_eq!(*g.node(ne), Node::Neg(e));
    }

    #[test]
    fn commutative_operands_meet() {
        let mut g = Graph::new();
        let (x, y, z) = xyz(&mut g);
        assert_eq!(g.add(x, y), g.add(y, x));
        assert_eq!(g.mul(x, y), g.mul(y, x));
        let c = g.constant(3.0);
        let cx = g.mul(x, c);
        assert_eq!(*g.node(cx), Node::Mul(c, x), "constant first in Mul");
        assert_eq!(g.mul(c, x), cx);
        let xy = g.add(x, y);
        assert_eq!(g.add(xy, z), g.add(z, xy));
    }

    #[test]
    fn constant_factors_merge() {
        let mut g = Graph::new();
        let (x, y, _) = xyz(&mut g);
        let two = g.constant(2.0);
        let three = g.constant(3.0);
        let six = g.constant(6.0);
        let m6 = g.constant(-6.0);
        let m2 = g.constant(-2.0);
        let tx = g.mul(three, x);
        let six_x = g.mul(six, x);
        assert_eq!(g.mul(two, tx), six_x, "c1·(c2·x)");
        let m2x = g.mul(m2, x);
        let two_x = g.mul(two, x);
        assert_eq!(g.neg(two_x), m2x, "−(c·x)");
        let nx = g.neg(x);
        assert_eq!(g.mul(two, nx), m2x, "c·(−x)");
        let xy = g.mul(x, y);
        let three_xy = g.mul(three, xy);
        assert_eq!(g.mul(tx, y), three_xy, "(c·x)·y");
        let ty = g.mul(three, y);
        assert_eq!(g.mul(x, ty), three_xy, "x·(c·y)");
        let two_y = g.mul(two, y);
        let m6xy = g.mul(m6, xy);
        let n_two_y = g.neg(two_y);
        assert_eq!(g.mul(tx, n_two_y), m6xy, "(c·x)·(−(d·y))");
        let ny = g.neg(y);
        let nxy = g.neg(xy);
        assert_eq!(g.mul(x, ny), nxy, "x·(−y)");
        assert_eq!(g.mul(nx, ny), xy, "(−x)·(−y)");
    }

    #[test]
    fn like_terms_merge_one_level_into_sums() {
        let mut g = Graph::new();
        let (x, y, z) = xyz(&mut g);
        let p = g.mul(x, z);
        let d = g.sub(y, p);
        assert_eq!(g.add(p, d), y, "a + (b − a) = b");
        assert_eq!(g.add(d, p), y, "(b − a) + a = b");
        let s = g.add(p, y);
        let ny = g.neg(y);
        assert_eq!(g.add(s, ny), p, "(a + b) − b = a");
        let two = g.constant(2.0);
        let three = g.constant(3.0);
        let two_p = g.mul(two, p);
        let three_p = g.mul(three, p);
        let t = g.add(y, three_p);
        let five = g.constant(5.0);
        let five_p = g.mul(five, p);
        let want = g.add(five_p, y);
        assert_eq!(g.add(two_p, t), want, "2a + (b + 3a) = 5a + b");
    }

    #[test]
    fn constant_terms_merge() {
        let mut g = Graph::new();
        let (x, _, _) = xyz(&mut g);
        let two = g.constant(2.0);
        let m5 = g.constant(-5.0);
        let two_x = g.add(two, x);
        let m3 = g.constant(-3.0);
        let want = g.add(m3, x);
        assert_eq!(g.add(m5, two_x), want);
        assert_eq!(g.add(two_x, m5), want);
        assert_eq!(*g.node(want), Node::Add(m3, x));
    }

    #[test]
    fn like_terms_merge() {
        let mut g = Graph::new();
        let (x, y, _) = xyz(&mut g);
        let e = g.mul(x, y);
        let two = g.constant(2.0);
        let two_e = g.mul(two, e);
        assert_eq!(g.add(e, e), two_e, "x + x");
        let c = g.constant(1.5);
        let d = g.constant(-4.0);
        let ce = g.mul(c, e);
        let de = g.mul(d, e);
        let want = g.constant(-2.5);
        let want = g.mul(want, e);
        assert_eq!(g.add(ce, de), want, "c·x + d·x");
        let ne = g.neg(e);
        let half = g.constant(0.5);
        let half_e = g.mul(half, e);
        let m_half = g.constant(-0.5);
        let m_half_e = g.mul(m_half, e);
        assert_eq!(g.add(ne, half_e), m_half_e, "−x + c·x");
        let ce2 = g.mul(c, e);
        assert_eq!(g.sub(ce, ce2), g.zero(), "c·x − c·x");
    }

    #[test]
    fn quotient_signs_and_factors_float_out() {
        let mut g = Graph::new();
        let (x, y, _) = xyz(&mut g);
        let q = g.div(x, y);
        let nq = g.neg(q);
        let nx = g.neg(x);
        let ny = g.neg(y);
        assert_eq!(g.div(nx, y), nq);
        assert_eq!(g.div(x, ny), nq);
        assert_eq!(g.div(nx, ny), q);
        let c = g.constant(4.0);
        let cx = g.mul(c, x);
        let cq = g.mul(c, q);
        assert_eq!(g.div(cx, y), cq);
    }

    #[test]
    fn trig_symmetry_and_sharing() {
        let mut g = Graph::new();
        let (x, _, _) = xyz(&mut g);
        let nx = g.neg(x);
        let s = g.sin(x);
        let ns = g.neg(s);
        assert_eq!(g.sin(nx), ns);
        assert_eq!(g.cos(nx), g.cos(x));
    }

    #[test]
    fn sum_and_dot() {
        let mut g = Graph::new();
        let (x, y, z) = xyz(&mut g);
        assert_eq!(g.sum(&[]), g.zero());
        assert_eq!(g.sum(&[x]), x);
        let s = g.sum(&[x, y, z]);
        let input = |v: Var| match v.of(Q) {
            Some(0) => 1.25,
            Some(1) => -3.0,
            _ => 0.5,
        };
        assert_eq!(eval_node(&g, s, &input), 1.25 - 3.0 + 0.5);
        let d = g.dot(&[x, y], &[z, x]);
        assert_eq!(eval_node(&g, d, &input), 1.25 * 0.5 + -3.0 * 1.25);
        assert_eq!(g.dot(&[], &[]), g.zero());
    }
}

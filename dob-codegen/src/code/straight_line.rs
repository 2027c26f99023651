//! The lowered form as Rust statements: one `let t_k = …;` per operation, constants as
//! `T::from_f64(c)` (so the same code serves f32 and f64), inputs as the caller names them.
//! Flat and deterministic, as generated code people audit should be: the statements follow
//! the operations of the [`Ir`] one to one, except that the sine and the cosine of one
//! operand are one statement, `let (t_s, t_c) = x.sin_cos();` where the first of the two
//! stood (one argument reduction instead of two; libm's `sincos` gives the bits of its `sin`
//! and `cos`).
//!
//! For the reader who checks the code against the maths, within one function:
//! * temporaries are numbered t0, t1, … in the order their statements appear;
//! * every run of statements from one section of the derivation (the link or joint, the pass
//!   and the quantity of controller.md, `dob_design::expr::Graph`'s sections) is introduced by
//!   a comment naming it;
//! * a constant that is a number of the URDF and nothing else (its provenance,
//!   `dob_design::expr::Graph::provenance`) is named by a comment before its first use: the
//!   link's mass, its mass times its centre of mass's offset, an entry of its rotational
//!   inertia, the offset of a joint's origin. The other constants are the algorithm's own, or
//!   products and sums of the URDF's numbers folded at derivation.
//!
//! Comments are no tokens: a comment is emitted as the statement `__dob_comment!("…");`,
//! which [`super::format`] turns into `// …` lines once the file is formatted.

use dob_design::expr::{Block, Ir, Op, Operand, Shape, Var};
use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::quote;
use std::collections::HashSet;

/// The name of the marker macro of a comment (module documentation).
pub const COMMENT_MARKER: &str = "__dob_comment!";

/// A comment statement: `text` as `// text` lines in the formatted file.
pub fn comment(text: &str) -> TokenStream {
    quote!(__dob_comment!(#text);)
}

/// `text` with an ASCII first letter in upper case (a section's name opens a comment; â, q̈
/// and the other symbols stay as they are: their case is their meaning).
fn capitalised(text: &str) -> String {
    let mut text = text.to_string();
    if let Some(first) = text.get_mut(..1) {
        first.make_ascii_uppercase();
    }
    text
}

/// The name of temporary k.
fn temp(k: usize) -> Ident {
    Ident::new(&format!("t{k}"), Span::call_site())
}

/// A constant as `T::from_f64(c)`, with the shortest literal that round-trips.
pub fn constant(c: f64) -> TokenStream {
    let lit = Literal::f64_unsuffixed(c.abs());
    if c.is_sign_negative() && c != 0.0 {
        quote!(T::from_f64(-#lit))
    } else {
        quote!(T::from_f64(#lit))
    }
}

/// The statements of one function's operations of `ir`, with its inputs named by `input`
/// (module documentation).
pub struct Lines<'a> {
    ir: &'a Ir,
    input: &'a dyn Fn(Var) -> TokenStream,
    /// The emitted number of each operation's temporary, once its statement is written.
    names: Vec<Option<usize>>,
    next: usize,
    /// The constants whose provenance has been given, by their bits.
    named: HashSet<u64>,
}

impl<'a> Lines<'a> {
    pub fn new(ir: &'a Ir, input: &'a dyn Fn(Var) -> TokenStream) -> Lines<'a> {
        Lines {
            ir,
            input,
            names: vec![None; ir.ops().len()],
            next: 0,
            named: HashSet::new(),
        }
    }

    /// The temporary of operation `k`, numbered now if its statement is the next.
    fn name(&mut self, k: usize) -> Ident {
        let number = *self.names[k].get_or_insert_with(|| {
            self.next += 1;
            self.next - 1
        });
        temp(number)
    }

    /// An operand: a constant, an input or a temporary already written.
    ///
    /// # Panics
    /// For a temporary whose statement has not been written (a bug of the emitter).
    pub fn operand(&self, o: Operand) -> TokenStream {
        match o {
            Operand::Const(c) => constant(c),
            Operand::Input(i) => (self.input)(self.ir.inputs()[i]),
            Operand::Temp(k) => {
                let number = self.names[k].expect("a temporary is written before it is read");
                let t = temp(number);
                quote!(#t)
            }
        }
    }

    /// The statements of the operations whose indices `which` gives, in that order.
    pub fn statements(&mut self, which: impl Iterator<Item = usize>) -> TokenStream {
        let ir = self.ir;
        let which: Vec<usize> = which.collect();
        // The sine's cosine or the cosine's sine among `which`: its position there and its index.
        let partner = |position: usize| {
            let (sine, a) = match ir.ops()[which[position]] {
                Op::Sin(a) => (true, a),
                Op::Cos(a) => (false, a),
                _ => return None,
            };
            which
                .iter()
                .copied()
                .enumerate()
                .find(|&(_, k)| match ir.ops()[k] {
                    Op::Cos(b) => sine && b == a,
                    Op::Sin(b) => !sine && b == a,
                    _ => false,
                })
        };
        let mut lines = Vec::with_capacity(which.len());
        let mut section = None;
        for (position, &k) in which.iter().enumerate() {
            let line = match ir.ops()[k] {
                Op::Sin(a) | Op::Cos(a) => {
                    let sine = matches!(ir.ops()[k], Op::Sin(_));
                    let x = self.operand(a);
                    match partner(position) {
                        // Emitted with its partner, which came first.
                        Some((p, _)) if p < position => continue,
                        Some((_, other)) => {
                            let (s, c) = if sine { (k, other) } else { (other, k) };
                            let (s, c) = (self.name(s), self.name(c));
                            quote!(let (#s, #c) = #x.sin_cos();)
                        }
                        None => {
                            let t = self.name(k);
                            if sine {
                                quote!(let #t = #x.sin();)
                            } else {
                                quote!(let #t = #x.cos();)
                            }
                        }
                    }
                }
                op => {
                    let value = self.value(op);
                    let t = self.name(k);
                    quote!(let #t = #value;)
                }
            };
            let here = ir.section(k);
            if let Some(name) = here.filter(|_| here != section) {
                lines.push(comment(&capitalised(name)));
            }
            section = here;
            lines.extend(self.provenance(ir.ops()[k].operands()));
            lines.push(line);
        }
        quote!(#(#lines)*)
    }

    /// Every statement of the form, in order.
    pub fn all(&mut self) -> TokenStream {
        self.statements(0..self.ir.ops().len())
    }

    /// The comment giving the provenance of the constants among `operands` not given yet in
    /// this function (module documentation), if there are any.
    fn provenance(&mut self, operands: impl Iterator<Item = Operand>) -> Option<TokenStream> {
        let ir = self.ir;
        let named: Vec<String> = operands
            .filter_map(|o| match o {
                Operand::Const(c) => ir.provenance(c).map(|origin| (c, origin)),
                _ => None,
            })
            .filter(|(c, _)| self.named.insert(c.to_bits()))
            .map(|(c, origin)| format!("{c:?} is {origin}"))
            .collect();
        (!named.is_empty()).then(|| comment(&format!("From the URDF: {}.", named.join("; "))))
    }

    /// The comment giving the provenance of the constants of `block` not given yet in this
    /// function, to stand before its value.
    pub fn block_provenance(&mut self, block: &Block) -> TokenStream {
        let results = block.values(self.ir.results()).to_vec();
        self.provenance(results.into_iter()).unwrap_or_default()
    }

    /// The right-hand side of an arithmetic operation.
    fn value(&self, op: Op) -> TokenStream {
        let o = |x: Operand| self.operand(x);
        match op {
            Op::Add(a, b) => {
                let (a, b) = (o(a), o(b));
                quote!(#a + #b)
            }
            Op::Sub(a, b) => {
                let (a, b) = (o(a), o(b));
                quote!(#a - #b)
            }
            Op::Mul(a, b) => {
                let (a, b) = (o(a), o(b));
                quote!(#a * #b)
            }
            Op::Div(a, b) => {
                let (a, b) = (o(a), o(b));
                quote!(#a / #b)
            }
            Op::Neg(a) => {
                let a = o(a);
                quote!(-#a)
            }
            Op::Sqrt(a) => {
                let a = o(a);
                quote!(#a.sqrt())
            }
            Op::Sin(_) | Op::Cos(_) => unreachable!("sin and cos are written with their partner"),
        }
    }

    /// The value of a block as an array expression: `[[..]; n]` for matrices (both triangles
    /// of a symmetric block), `[..]` for vectors.
    pub fn block(&self, block: &Block) -> TokenStream {
        let results = block.values(self.ir.results());
        let entry = |k: usize| self.operand(results[k]);
        match block.shape {
            Shape::Vector(n) => {
                let e = (0..n).map(entry);
                quote!([#(#e),*])
            }
            Shape::Matrix { rows, cols } => {
                let r = (0..rows).map(|i| {
                    let e = (0..cols).map(|j| entry(i * cols + j));
                    quote!([#(#e),*])
                });
                quote!([#(#r),*])
            }
            Shape::Symmetric(n) => {
                let r = (0..n).map(|i| {
                    let e = (0..n).map(|j| entry(block.shape.position(i, j)));
                    quote!([#(#e),*])
                });
                quote!([#(#r),*])
            }
        }
    }
}

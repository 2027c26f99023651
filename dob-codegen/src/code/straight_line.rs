//! The lowered form as Rust statements: one `let t_k = …;` per operation, constants as
//! `T::from_f64(c)` (so the same code serves f32 and f64), inputs as the caller names them.
//! Flat and deterministic, as generated code people audit should be: the statements follow
//! the operations of the [`Ir`] one to one, except that the sine and the cosine of one
//! operand are one statement, `let (t_s, t_c) = x.sin_cos();` where the first of the two
//! stood (one argument reduction instead of two; libm's `sincos` gives the bits of its `sin`
//! and `cos`).

use dob_design::expr::{Ir, Op, Operand, Var};
use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::quote;

/// The name of temporary k.
pub fn temp(k: usize) -> Ident {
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

/// An operand: a constant, an input (named by `input`) or a temporary.
pub fn operand(ir: &Ir, o: Operand, input: &dyn Fn(Var) -> TokenStream) -> TokenStream {
    match o {
        Operand::Const(c) => constant(c),
        Operand::Input(i) => input(ir.inputs()[i]),
        Operand::Temp(k) => {
            let t = temp(k);
            quote!(#t)
        }
    }
}

/// The statements of the operations whose indices `which` gives, in that order.
pub fn statements(
    ir: &Ir,
    which: impl Iterator<Item = usize>,
    input: &dyn Fn(Var) -> TokenStream,
) -> TokenStream {
    let which: Vec<usize> = which.collect();
    let o = |x: Operand| operand(ir, x, input);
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
    let lines = which.iter().enumerate().filter_map(|(position, &k)| {
        let t = temp(k);
        let value = match ir.ops()[k] {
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
            Op::Sin(a) | Op::Cos(a) => {
                let sine = matches!(ir.ops()[k], Op::Sin(_));
                let x = o(a);
                return match partner(position) {
                    // Emitted with its partner, which came first.
                    Some((p, _)) if p < position => None,
                    Some((_, other)) => {
                        let other = temp(other);
                        let (s, c) = if sine { (&t, &other) } else { (&other, &t) };
                        Some(quote!(let (#s, #c) = #x.sin_cos();))
                    }
                    None if sine => Some(quote!(let #t = #x.sin();)),
                    None => Some(quote!(let #t = #x.cos();)),
                };
            }
        };
        Some(quote!(let #t = #value;))
    });
    quote!(#(#lines)*)
}

/// All the statements of `ir`, in order.
pub fn all_statements(ir: &Ir, input: &dyn Fn(Var) -> TokenStream) -> TokenStream {
    statements(ir, 0..ir.ops().len(), input)
}

//! The dynamics functions of the emitted crate: M(q), C(q, q̇), G(q), the reference torque
//! M q̈r + C q̇r + G (controller.md §3) and the forward dynamics M⁻¹(τ − C q̇ − G), each the
//! straight-line code of its closed form; for a momentum crate also p = M(q) q̇ and Cᵀ(q, q̇) q̇
//! (controller.md §6c, eq. (7)).

use super::straight_line::{comment, Lines};
use dob_design::dynamics::symbols::{Q, QD, QDD_R, QD_R, TAU, TAU_HAT, Z2};
use dob_design::expr::{Ir, Symbol, Var};
use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::quote;

/// The array each robot-state input lives in, in the emitted code.
const ARRAYS: [(Symbol, &str); 7] = [
    (Q, "q"),
    (QD, "qd"),
    (QD_R, "qd_r"),
    (QDD_R, "qdd_r"),
    (TAU, "tau"),
    (TAU_HAT, "tau_hat"),
    (Z2, "z2"),
];

/// The name of the array holding the members of `symbol`.
fn array_of(symbol: Symbol) -> &'static str {
    ARRAYS
        .iter()
        .find(|(s, _)| *s == symbol)
        .map(|(_, name)| *name)
        .unwrap_or_else(|| panic!("{} is not an input of the emitted crate", symbol.text()))
}

/// The Rust expression of a robot-state input: `q[i]`, `qd[i]`, …; τ̂d is `tau_hat[i]` (the
/// forward dynamics pass zeros).
pub fn state_input(v: Var) -> TokenStream {
    let i = Literal::usize_unsuffixed(v.index());
    let array = Ident::new(array_of(v.symbol()), Span::call_site());
    quote!(#array[#i])
}

/// A public function `name(args) -> ret` computing the single block of `ir`, `quantity`
/// (its value's comment).
pub fn function(
    quantity: &str,
    doc: &str,
    name: &str,
    args: &[&str],
    returns: TokenStream,
    ir: &Ir,
    prelude: TokenStream,
) -> TokenStream {
    let name = Ident::new(name, Span::call_site());
    // An argument the closed form never reads (G of a robot without gravity torques, say)
    // is named with a leading underscore.
    let read = |a: &str| ir.inputs().iter().any(|v| array_of(v.symbol()) == a);
    let params = args.iter().map(|a| {
        let name = if read(a) {
            a.to_string()
        } else {
            format!("_{a}")
        };
        let a = Ident::new(&name, Span::call_site());
        quote!(#a: &[T; DOF])
    });
    let mut lines = Lines::new(ir, &state_input);
    let body = lines.all();
    let provenance = lines.block_provenance(&ir.blocks()[0]);
    let value = lines.block(&ir.blocks()[0]);
    let value_comment = comment(&format!("{quantity}."));
    quote! {
        #[doc = #doc]
        pub fn #name<T: Real>(#(#params),*) -> #returns {
            #prelude
            #body
            #value_comment
            #provenance
            #value
        }
    }
}

/// The five public dynamics functions.
pub fn functions(forms: &super::Forms) -> TokenStream {
    let matrix = quote!([[T; DOF]; DOF]);
    let vector = quote!([T; DOF]);
    let none = TokenStream::new();
    let zero_hat = quote!(let tau_hat = [T::from_f64(0.0); DOF];);
    let items = [
        function(
            "M(q)",
            " M(q), symmetric positive definite (controller.md §1).",
            "mass_matrix",
            &["q"],
            matrix.clone(),
            &forms.mass,
            none.clone(),
        ),
        function(
            "C(q, q̇)",
            " C(q, q̇), the Christoffel factorisation: Ṁ − 2C is skew-symmetric (controller.md §1).",
            "coriolis_matrix",
            &["q", "qd"],
            matrix,
            &forms.coriolis,
            none.clone(),
        ),
        function(
            "G(q)",
            " G(q), the gravity torques (controller.md §1).",
            "gravity",
            &["q"],
            vector.clone(),
            &forms.gravity,
            none.clone(),
        ),
        function(
            "τ_ref",
            " M(q) q̈r + C(q, q̇) q̇r + G(q), the Slotine–Li reference torque (controller.md §3).",
            "reference_torque",
            &["q", "qd", "qd_r", "qdd_r"],
            vector.clone(),
            &forms.tau_ref,
            none,
        ),
        function(
            "q̈",
            " q̈ = M(q)⁻¹(τ − C(q, q̇) q̇ − G(q)), the forward dynamics (â of controller.md eq. (3) at τ − τ̂d).",
            "forward_dynamics",
            &["q", "qd", "tau"],
            vector,
            &forms.accel,
            zero_hat,
        ),
    ];
    quote!(#(#items)*)
}

/// The two dynamics functions of a momentum crate: p and Cᵀq̇.
pub fn momentum_functions(forms: &super::Forms) -> TokenStream {
    let vector = quote!([T; DOF]);
    let none = TokenStream::new();
    let items = [
        function(
            "p",
            " p = M(q) q̇, the generalised momentum (controller.md §6c).",
            "momentum",
            &["q", "qd"],
            vector.clone(),
            &forms.momentum,
            none.clone(),
        ),
        function(
            "Cᵀq̇",
            " Cᵀ(q, q̇) q̇ = ∂T/∂q (T = ½ q̇ᵀ M q̇), of the momentum rate ṗ = τ + Cᵀq̇ − G − τd (controller.md eq. (7)).",
            "coriolis_transpose",
            &["q", "qd"],
            vector,
            &forms.coriolis_transpose,
            none,
        ),
    ];
    quote!(#(#items)*)
}

//! The Rust source of the emitted crate, built as token streams (quote), checked by parsing
//! (syn) and formatted (prettyplease): `src/lib.rs`, the test file and the benchmark.

mod controller;
mod dynamics;
mod straight_line;
mod tests;

pub use tests::{bench_file, test_file};

use crate::spec::CrateSpec;
use crate::GenerateError;
use dob_design::controller::Structure;
use dob_design::design::record::{MomentumGainsRecord, ObserverGainsRecord};
use dob_design::dynamics::{ClosedForm, Quantity};
use dob_design::expr::Ir;
use proc_macro2::{Literal, TokenStream};
use quote::quote;

/// The lowered forms the crate is made of.
pub struct Forms {
    pub mass: Ir,
    pub coriolis: Ir,
    pub gravity: Ir,
    pub tau_ref: Ir,
    pub accel: Ir,
    /// p = M(q) q̇ (controller.md §6c).
    pub momentum: Ir,
    /// Cᵀ(q, q̇) q̇ (controller.md eq. (7)).
    pub coriolis_transpose: Ir,
    /// The whole step in one form, sharing its subexpressions: τ_ref, M·z2 and â for the
    /// weighted and paper structures; τ_ref (read at the acceleration q̈r − k1 z2), p, Cᵀq̇
    /// and G for the momentum structure.
    pub step: Ir,
}

impl Forms {
    /// Derives the closed forms of the spec's robot for a crate of `structure`.
    pub fn new(spec: &CrateSpec, structure: Structure) -> Forms {
        let mut closed = ClosedForm::derive(&spec.robot, &spec.gravity);
        let step = match structure {
            Structure::Momentum => closed.ir(&[
                Quantity::TauRef,
                Quantity::Momentum,
                Quantity::CoriolisTranspose,
                Quantity::Gravity,
            ]),
            Structure::Weighted | Structure::Paper => {
                let mass_z2 = closed.mass_times_z2();
                let mut step_outputs = vec![
                    closed.output(Quantity::TauRef),
                    dob_design::expr::Output {
                        label: dob_design::expr::Label::of(dob_design::dynamics::symbols::MASS_Z2),
                        shape: dob_design::expr::Shape::Vector(closed.dof),
                        nodes: mass_z2,
                    },
                ];
                step_outputs.push(closed.output(Quantity::Accel));
                Ir::lower(&closed.graph, &step_outputs)
            }
        };
        Forms {
            mass: closed.ir(&[Quantity::Mass]),
            coriolis: closed.ir(&[Quantity::Coriolis]),
            gravity: closed.ir(&[Quantity::Gravity]),
            tau_ref: closed.ir(&[Quantity::TauRef]),
            accel: closed.ir(&[Quantity::Accel]),
            momentum: closed.ir(&[Quantity::Momentum]),
            coriolis_transpose: closed.ir(&[Quantity::CoriolisTranspose]),
            step,
        }
    }
}

/// `[[a, b], [c, d]]` of f64 literals.
pub fn matrix_literal(m: &[Vec<f64>]) -> TokenStream {
    let rows = m.iter().map(|r| {
        let e = r.iter().map(|&x| float(x));
        quote!([#(#e),*])
    });
    quote!([#(#rows),*])
}

/// `[a, b, …]` of f64 literals.
pub fn vector_literal(v: &[f64]) -> TokenStream {
    let e = v.iter().map(|&x| float(x));
    quote!([#(#e),*])
}

/// An f64 literal (negative ones with a leading minus; infinities as constants).
pub fn float(x: f64) -> TokenStream {
    if x.is_infinite() {
        return if x > 0.0 {
            quote!(f64::INFINITY)
        } else {
            quote!(f64::NEG_INFINITY)
        };
    }
    let lit = Literal::f64_unsuffixed(x.abs());
    if x.is_sign_negative() && x != 0.0 {
        quote!(-#lit)
    } else {
        quote!(#lit)
    }
}

/// Formats a token stream as a Rust file, after checking that it parses; comment statements
/// ([`straight_line::comment`]) become `//` lines, wrapped at [`COMMENT_WIDTH`] columns.
pub fn format(tokens: TokenStream) -> Result<String, syn::Error> {
    let file: syn::File = syn::parse2(tokens)?;
    let text = prettyplease::unparse(&file);
    let mut out = String::with_capacity(text.len());
    let mut lines = text.lines();
    while let Some(line) = lines.next() {
        let trimmed = line.trim_start();
        let Some(rest) = trimmed.strip_prefix(straight_line::COMMENT_MARKER) else {
            out.push_str(line);
            out.push('\n');
            continue;
        };
        // `marker("…");` on one line, or, when too long for one, `marker(`, the literal and
        // `);` on lines of their own.
        let literal = match rest.strip_prefix('(').and_then(|r| r.strip_suffix(");")) {
            Some(literal) => literal.to_string(),
            None => lines
                .by_ref()
                .take_while(|l| l.trim() != ");")
                .map(str::trim)
                .collect(),
        };
        let text = syn::parse_str::<syn::LitStr>(&literal)?.value();
        let indent = &line[..line.len() - trimmed.len()];
        let width = COMMENT_WIDTH.saturating_sub(indent.len() + 3).max(40);
        for wrapped in wrap(&text, width) {
            out.push_str(&format!("{indent}// {wrapped}\n"));
        }
    }
    Ok(out)
}

/// The width of the emitted comments, indentation included (prettyplease's line width).
const COMMENT_WIDTH: usize = 100;

/// `text` in lines of at most `width` characters, broken between words (a longer word has a
/// line of its own).
pub fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    let mut line = String::new();
    for word in text.split_whitespace() {
        if !line.is_empty() && line.chars().count() + 1 + word.chars().count() > width {
            lines.push(std::mem::take(&mut line));
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(word);
    }
    lines.push(line);
    lines
}

/// The `Real` trait and its two implementations.
fn real() -> TokenStream {
    quote! {
        /// The scalar types the controller runs in: f64 and f32, with libm's sin, cos,
        /// sincos and sqrt (the same code on every target, no std needed).
        pub trait Real:
            Copy
            + PartialOrd
            + core::fmt::Debug
            + core::ops::Add<Output = Self>
            + core::ops::Sub<Output = Self>
            + core::ops::Mul<Output = Self>
            + core::ops::Div<Output = Self>
            + core::ops::Neg<Output = Self>
        {
            /// The nearest value of this type.
            fn from_f64(x: f64) -> Self;
            /// The value as f64 (exact for f32 and f64).
            fn to_f64(self) -> f64;
            fn sin(self) -> Self;
            fn cos(self) -> Self;
            /// (sin, cos), with one argument reduction: the same values as `sin` and `cos`.
            fn sin_cos(self) -> (Self, Self);
            fn sqrt(self) -> Self;
            fn is_finite(self) -> bool;
        }

        impl Real for f64 {
            fn from_f64(x: f64) -> f64 {
                x
            }
            fn to_f64(self) -> f64 {
                self
            }
            fn sin(self) -> f64 {
                libm::sin(self)
            }
            fn cos(self) -> f64 {
                libm::cos(self)
            }
            fn sin_cos(self) -> (f64, f64) {
                libm::sincos(self)
            }
            fn sqrt(self) -> f64 {
                libm::sqrt(self)
            }
            fn is_finite(self) -> bool {
                f64::is_finite(self)
            }
        }

        impl Real for f32 {
            fn from_f64(x: f64) -> f32 {
                x as f32
            }
            fn to_f64(self) -> f64 {
                f64::from(self)
            }
            fn sin(self) -> f32 {
                libm::sinf(self)
            }
            fn cos(self) -> f32 {
                libm::cosf(self)
            }
            fn sin_cos(self) -> (f32, f32) {
                libm::sincosf(self)
            }
            fn sqrt(self) -> f32 {
                libm::sqrtf(self)
            }
            fn is_finite(self) -> bool {
                f32::is_finite(self)
            }
        }
    }
}

/// The items every crate starts with: `DOF`, `JOINT_NAMES`, `Real` and the dynamics functions
/// (with p and Cᵀq̇ for a momentum crate).
fn preamble(spec: &CrateSpec, forms: &Forms, momentum: bool) -> TokenStream {
    let dof = Literal::usize_unsuffixed(spec.robot.dof());
    let names = spec.robot.joints.iter().map(|j| j.name.as_str());
    let real = real();
    let dynamics = dynamics::functions(forms);
    let momentum = if momentum {
        dynamics::momentum_functions(forms)
    } else {
        TokenStream::new()
    };
    quote! {
        /// Number of joints (mimic joints reduced), in dob's joint order.
        pub const DOF: usize = #dof;

        /// The joints, in order.
        pub const JOINT_NAMES: [&str; DOF] = [#(#names),*];

        #real

        #dynamics

        #momentum
    }
}

/// The effort limits of the robot's joints as literals (infinity for none).
fn effort(spec: &CrateSpec) -> Vec<TokenStream> {
    spec.robot
        .joints
        .iter()
        .map(|j| float(j.limits.effort.unwrap_or(f64::INFINITY)))
        .collect()
}

/// The whole file around `body`: the crate documentation, the crate attributes, and the
/// generated module.
fn file(spec: &CrateSpec, body: TokenStream) -> Result<String, syn::Error> {
    let doc = crate::spec::crate_doc(spec);
    let doc_lines = doc.lines().map(|l| format!(" {l}").trim_end().to_string());
    format(quote! {
        #(#![doc = #doc_lines])*
        #![no_std]
        #![forbid(unsafe_code)]

        pub use generated::*;

        #[doc = " The generated code (kept as generated: `rustfmt` leaves it alone)."]
        #[rustfmt::skip]
        mod generated {
            #body
        }
    })
}

/// `src/lib.rs` of a crate of the weighted or the paper structure (the momentum structure's
/// gains are not of this shape: [`momentum_library`]).
pub fn library(
    spec: &CrateSpec,
    structure: Structure,
    g: &ObserverGainsRecord,
    forms: &Forms,
) -> Result<String, GenerateError> {
    let (lambda, k1, l, k2) = (
        matrix_literal(&g.Lambda),
        matrix_literal(&g.K1),
        matrix_literal(&g.L),
        matrix_literal(&g.K2),
    );
    let (gamma, alpha) = (float(g.gamma), float(g.alpha));
    let effort = effort(spec);
    let structure = match structure {
        Structure::Paper => quote!(Structure::Paper),
        Structure::Weighted => quote!(Structure::Weighted),
        Structure::Momentum => return Err(GenerateError::Shape(structure)),
    };
    let preamble = preamble(spec, forms, false);
    let items = controller::items();
    let controller = controller::controller(&forms.step);
    let body = quote! {
        #preamble

        #items

        /// The certified gains of the design this crate was generated from.
        pub const GAINS: Gains<f64> = Gains {
            lambda: #lambda,
            k1: #k1,
            l: #l,
            k2: #k2,
            gamma: #gamma,
            alpha: #alpha,
            effort: [#(#effort),*],
            structure: #structure,
        };

        #controller
    };
    Ok(file(spec, body)?)
}

/// The diagonals of the momentum structure's Λ, A and B (controller.md §6c).
pub struct Diagonals {
    pub lambda: Vec<f64>,
    pub a: Vec<f64>,
    pub b: Vec<f64>,
}

/// `src/lib.rs` of a crate of the momentum structure (controller.md §6c, §7), with the
/// diagonals of the record's Λ, A and B.
pub fn momentum_library(
    spec: &CrateSpec,
    g: &MomentumGainsRecord,
    diagonals: &Diagonals,
    forms: &Forms,
) -> Result<String, syn::Error> {
    let (lambda, a, b) = (
        vector_literal(&diagonals.lambda),
        vector_literal(&diagonals.a),
        vector_literal(&diagonals.b),
    );
    let k1 = float(g.k1);
    let (gamma, alpha) = (float(g.gamma), float(g.alpha));
    let effort = effort(spec);
    let preamble = preamble(spec, forms, true);
    let items = controller::momentum_items();
    let controller = controller::momentum_controller(&forms.step);
    let body = quote! {
        #preamble

        #items

        /// The certified gains of the design this crate was generated from.
        pub const GAINS: Gains<f64> = Gains {
            lambda: #lambda,
            k1: #k1,
            a: #a,
            b: #b,
            gamma: #gamma,
            alpha: #alpha,
            effort: [#(#effort),*],
        };

        #controller
    };
    file(spec, body)
}

//! Taylor models (Berz & Makino) over a box of joint positions: enclosures for the boxes of
//! tenths of a radian and more on which the centred forms of [`super::centred`] and the
//! second-order forms of [`super::second_order`] are too wide for the bounds of controller.md §5
//! (Mm, MM) and the weighted observer condition αL + ½Ṁ ≻ 0 of §6b.
//!
//! A Taylor model of f over the box X with centre c is a polynomial P of order K in the
//! offsets Δ = x − c and an interval R with f(x) ∈ P(x − c) + R for every x ∈ X. M(q) and its
//! derivatives are trigonometric polynomials (products of joint rotations), so their Taylor
//! series converge fast: the remainder of an order-K model shrinks like w^(K+1) with the box
//! width w, and the dependency between the entries (the cancellation that the pivots of
//! M − sI and of αL + ½Ṁ rely on) is carried exactly in P instead of being lost to interval
//! widths. What still grows with the box is the range of P (bounded monomial by monomial) and,
//! in many variables, the truncation of products at order K: on a 6-dimensional box the
//! effective radius is the sum of the half-widths, so a model that is tight in one variable
//! over a radian is not over a radian in each of six.
//!
//! * [`monomials`]: the basis of order K in d variables and its truncated product table,
//!   shared by every box of a search;
//! * [`frame`]: one box, its half-widths and monomial magnitudes, and the rounding bounds;
//! * [`model`]: the [`TaylorModel`] value, a [`crate::expr::Domain`] of the one evaluator, with
//!   rigorous arithmetic (f64 coefficients, every rounding error bounded into R) and its range;
//! * `series`: sin, cos, 1/v and √v by Taylor series with the Lagrange remainder;
//! * [`pivots`]: Sylvester's test on LDLᵀ pivots in Taylor models, in the elimination order
//!   of [`order`] (tip first).
//!
//! Their users: [`crate::bounds::inertia::mass_eigenvalues`] (λmin(M) and λmax(M) on a box)
//! and [`crate::bounds::observer`] (αL + ½Ṁ(q, q̇) ≻ 0 on a box).

pub mod frame;
pub mod model;
pub mod monomials;
pub mod order;
pub mod pivots;
mod series;

pub use frame::ModelBox;
pub use model::TaylorModel;
pub use monomials::{BasisError, Monomials};

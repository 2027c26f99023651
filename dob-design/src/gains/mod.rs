//! The gain synthesis (controller.md §6 and §6b): for fixed scalars ε, γ, α the design
//! conditions are linear matrix inequalities in the gains Λ, K1, L, so the gains are chosen by
//! semidefinite programs. [`form`] says how a gain matrix is parametrised by an SDP's
//! variables, [`sdp`] states and solves the SDPs (Clarabel's PSD cones).

pub mod form;
pub mod sdp;

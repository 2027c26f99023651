//! The techniques the bounds are made of: the closed forms to bound, the value domains that
//! enclose them over a box of joint positions, the guaranteed linear algebra on those
//! enclosures, and the branch and bound that covers R with boxes.
//!
//! * [`forms`]: the closed forms behind the bounds (M, ∂M/∂q, ∂M⁻¹/∂q), lowered once;
//! * [`centred`]: mean-value forms, the value domain that encloses them over a box of q;
//! * [`second_order`]: second-order Taylor forms, for the eigenvalue bounds of M;
//! * [`taylor_model`]: Taylor models, for wide boxes;
//! * [`interval_matrix`]: guaranteed eigenvalue and norm bounds of interval matrices;
//! * `extreme_eigenvalue` (crate-private): a rigorous bound of an extreme eigenvalue separated
//!   from the rest of the spectrum, over a box;
//! * [`objectives`]: the bounded quantities as branch-and-bound objectives;
//! * [`search`]: branch and bound over boxes of joint positions.

pub mod centred;
pub(crate) mod extreme_eigenvalue;
pub mod forms;
pub mod interval_matrix;
pub mod objectives;
pub mod search;
pub mod second_order;
pub mod taylor_model;

//! dob-design: URDF → Robot → closed-form dynamics → bounds → gains → Design.
//!
//! One module per pipeline step (see `shared/design/architecture.md`).

pub mod dynamics;
pub mod expr;
pub mod rbd;
pub mod robot;
pub mod spatial;

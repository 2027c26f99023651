//! URDF loading and validation: a URDF file becomes a [`Robot`] (issue 2 §2–3).

mod model;

pub use model::{Body, Coord, Inertia, Joint, JointKind, Limits, Pose, Robot};

//! URDF loading and validation: a URDF file becomes a [`Robot`].

mod assemble;
mod error;
mod inertia;
mod loader;
mod mass_check;
mod mimic;
mod model;
mod selection;
mod subtrees;
mod tree;
mod xml_check;

pub use error::{LoadError, LoadErrorKind};
pub use loader::{load_file, load_str};
pub use model::{Body, Coord, Inertia, Joint, JointKind, Limits, Pose, Robot};
pub use selection::Selection;
pub use subtrees::{independent_subtrees, Subtree};

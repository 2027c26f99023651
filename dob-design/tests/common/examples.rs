//! The example robots of `examples/urdf/`.

use dob_design::robot::{load_file, Robot, Selection};
use std::path::PathBuf;

/// Every example robot, by file stem.
pub const EXAMPLES: [&str; 6] = [
    "planar_2link",
    "scara",
    "puma560",
    "panda_arm",
    "stanford_arm",
    "gripper_mimic",
];

pub fn example_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("../examples/urdf/{name}.urdf"))
}

/// Loads an example robot (whole, no selection).
pub fn example(name: &str) -> Robot {
    load_file(&example_path(name), &Selection::default()).expect("example loads")
}

//! What the simulation tests share: designs of the example robots made by
//! `dob_design::design::design` (deterministic), and comparisons run on them.
#![allow(dead_code)]

use dob_design::design::{design, DesignSettings};
use dob_design::region::SpeedLimits;
use dob_design::robot::Robot;
use dob_design::sim::{parse, Comparison, ControllerKind, ControllerSummary, Outcome};
use dob_design::structure::Structure;

#[path = "../common/examples.rs"]
mod examples;

pub use examples::example;

/// The design of `robot` with `structure` (URDF velocity limits unless `qd_max` is given; the
/// other settings the defaults), and the comparison it gives.
pub fn comparison(robot: &Robot, structure: Structure, qd_max: Option<f64>) -> Comparison {
    let mut settings = DesignSettings {
        structure,
        ..DesignSettings::default()
    };
    if let Some(v) = qd_max {
        settings.region.qd_max = SpeedLimits::All(v);
    }
    let designed = design(robot, &settings, &|_| {}).expect("the design runs");
    assert!(designed.certificate.holds, "the design certifies");
    Comparison::from_design(robot, &designed, &settings).expect("comparison")
}

/// Runs the scenario `text` on the comparison, the plant being the model itself.
pub fn outcomes(comparison: &Comparison, text: &str) -> Vec<Outcome> {
    let scenario = parse(text, &comparison.model).expect("scenario parses");
    comparison
        .run(&scenario, &comparison.model, &|_| {})
        .expect("the runs finish")
}

/// The summary of `kind` among `outcomes`.
pub fn summary(outcomes: &[Outcome], kind: ControllerKind) -> &ControllerSummary {
    &outcomes
        .iter()
        .find(|o| o.kind == kind)
        .expect("the controller ran")
        .summary
}

//! The sampled-data checks of controller.md §7 look for the fastest mode over R, not only at
//! their fixed states.

mod common;

use common::real;
use dob_design::certificate::{
    fastest_mode, sampled_data_conditions, ConditionName, SampledState, GAIN_PERIOD_LIMIT,
};
use dob_design::controller::{GainValues, Gains};
use dob_design::rbd;
use dob_design::region::{Region, RegionSettings};
use dob_design::structure::Structure;
use nalgebra::DMatrix;

/// The Kinova arm (its own URDF) at its limits, with a scalar observer gain set so that the
/// fastest mode at the 48 fixed states is exactly 0.45/h: its smallest inertia over R is a
/// narrow valley between them, where a scan of 4096 other positions finds the mode above the
/// limit ½/h. The check must find it too and fail.
#[test]
fn the_gain_period_check_finds_a_fast_mode_between_its_states() {
    let robot = real("kinova");
    let region = Region::new(&robot, &RegionSettings::default()).expect("a region");
    let n = robot.dof();
    let h = 1e-3;
    let states = SampledState::sample(&robot, &region, 24);
    let lightest = |m: &DMatrix<f64>| m.symmetric_eigenvalues().min();
    let at_states = states
        .iter()
        .map(|s| lightest(&s.mass))
        .fold(f64::INFINITY, f64::min);
    let small = DMatrix::identity(n, n) * 1e-3;
    let gains = Gains::from_values(GainValues {
        lambda: DMatrix::identity(n, n),
        k1: small.clone(),
        l: DMatrix::identity(n, n) * (0.45 / h * at_states),
        k2: small,
        gamma: 1.0,
        alpha: 1.0,
        epsilon: 1.0,
        structure: Structure::Weighted,
    })
    .expect("valid gains");
    let fixed = states
        .iter()
        .map(|s| h * fastest_mode(&gains, &s.mass))
        .fold(0.0, f64::max);
    assert!((fixed - 0.45).abs() < 1e-9, "{fixed} at the fixed states");
    let scanned = region
        .sample_positions(4096, 0x5ca7)
        .iter()
        .map(|q| h * fastest_mode(&gains, &rbd::mass_matrix(&robot, q)))
        .fold(0.0, f64::max);
    assert!(scanned > GAIN_PERIOD_LIMIT, "the scan finds only {scanned}");
    let (conditions, _) = sampled_data_conditions(&robot, &region, &gains, h, &states);
    let period = conditions
        .iter()
        .find(|c| c.name == ConditionName::GainPeriod)
        .expect("the gain–period condition");
    assert!(
        !period.holds && period.value > GAIN_PERIOD_LIMIT,
        "{period:?} (the scan found {scanned})"
    );
}

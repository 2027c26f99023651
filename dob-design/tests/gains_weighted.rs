//! The weighted synthesis of controller.md §6b keeps the caps it designs for, and the
//! stability of the discretised loop of §7, on all of R, not only at the positions of its
//! programmes.

mod common;

use common::real_weighted;
use dob_design::controller::Gains;
use dob_design::gains::SynthesisSettings;
use dob_design::rbd;
use dob_design::region::Region;
use dob_design::robot::Robot;
use dob_design::sampled_data::{fastest_mode, largest_radius, SampledState, GAIN_PERIOD_LIMIT};

/// The real robot `name` on its region at `speed` rad/s on every joint, with the weighted
/// gains of the default settings at 1 kHz.
fn synthesised(name: &str, speed: f64) -> (Robot, Region, Gains) {
    let (robot, region, synthesis) = real_weighted(name, speed);
    (robot, region, synthesis.expect("gains").0)
}

/// The period of the default settings, s.
fn period() -> f64 {
    1.0 / SynthesisSettings::default().rate_hz
}

/// The Unitree Z1 (its own URDF) at 1 rad/s: its inertia is smaller at some positions than at
/// any of the programmes' 48, so gains capped there alone have a mode faster than the limit
/// of §7 elsewhere (h·ω = 0.53 at a state of the certificate's check). With the sampled
/// position of the fastest mode taken as a cut, a scan of 4096 other positions finds every
/// gain–period product below the limit.
#[test]
fn the_gain_period_products_stay_below_the_limit_away_from_the_samples() {
    let (robot, region, gains) = synthesised("z1", 1.0);
    let (worst, q) = region
        .sample_positions(4096, 0x5ca7)
        .into_iter()
        .map(|q| {
            (
                period() * fastest_mode(&gains, &rbd::mass_matrix(&robot, &q)),
                q,
            )
        })
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .expect("positions");
    assert!(worst < GAIN_PERIOD_LIMIT, "h·ω = {worst} at q = {q:?}");
}

/// The xArm7 (its own URDF) at 0.2 rad/s: its wrist is light and its shoulder heavy, so the
/// coupling γ that is best for r0 (about 3080) makes an oscillator at √γ that the slow rates
/// of the heavy joints do not damp against the explicit step of the observer (a spectral
/// radius of 1.0006 at a state of the certificate's check). With γ weakened until the loop is
/// stable at the programmes' positions, the one-step map is stable at both velocity corners
/// of 200 other positions.
#[test]
fn the_discretised_loop_is_stable_away_from_the_samples() {
    let (robot, region, gains) = synthesised("xarm7", 0.2);
    let states: Vec<SampledState> = region
        .sample_positions(200, 0x5ca7)
        .into_iter()
        .flat_map(|q| SampledState::corners(&robot, &region, q))
        .collect();
    let radius = largest_radius(&gains, period(), &states);
    assert!(radius < 1.0, "spectral radius {radius}");
}

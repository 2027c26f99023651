//! What an infeasible weighted synthesis says would help (controller.md §6b, §7), checked by
//! doing it. The SCARA at ‖q̇ᵢ‖ ≤ 2 rad/s sampled at 10 Hz: the observer LMI of (6w) needs a
//! larger gain than h·ω ≤ 0.4 allows. The cap it reports is the root of a secant of the
//! concave optimum ρ_o(ω), a lower bound: a rate halfway to it still has no L. The rate a
//! little above it and the velocity scale a little below the one reported both give gains.

mod common;

use common::examples::example;
use common::real_weighted;
use dob_design::certificate::ConditionName;
use dob_design::controller::Gains;
use dob_design::design::{design, Design, DesignError, DesignSettings};
use dob_design::gains::weighted::{WeightedError, WeightedInfo};
use dob_design::gains::{GainNeed, InfeasibleBy};
use dob_design::region::{RegionSettings, SpeedLimits};
use dob_design::structure::Structure;

fn scara_at(rate_hz: f64, qd_max: f64) -> Result<Design, DesignError> {
    let mut settings = DesignSettings {
        region: RegionSettings {
            qd_max: SpeedLimits::All(qd_max),
            ..RegionSettings::default()
        },
        budget: 20_000,
        structure: Structure::Weighted,
        ..DesignSettings::default()
    };
    settings.synthesis.rate_hz = rate_hz;
    design(&example("scara"), &settings, &|_| {})
}

#[test]
fn the_reported_rate_and_velocity_scale_are_what_the_observer_needs() {
    let Err(DesignError::Infeasible(why)) = scara_at(10.0, 2.0) else {
        panic!("the SCARA at 10 Hz has no observer gain");
    };
    assert_eq!(why.condition, ConditionName::ObserverLmi);
    let GainNeed::AtLeast { gain, rate_hz } = why.gain else {
        panic!("a higher rate helps the SCARA: {why}");
    };
    assert!(gain > why.allowed && rate_hz > 10.0, "{why}");
    assert!(
        matches!(
            scara_at(0.5 * (10.0 + rate_hz), 2.0),
            Err(DesignError::Infeasible(_))
        ),
        "the needed rate {rate_hz} Hz is not a lower bound"
    );
    assert!(
        scara_at(1.03 * rate_hz, 2.0).is_ok(),
        "3 % above the needed rate {rate_hz} Hz there is still no L"
    );
    assert!(
        why.velocity_scale > 0.0 && why.velocity_scale < 1.0,
        "{why}"
    );
    assert!(
        scara_at(10.0, 0.99 * 2.0 * why.velocity_scale).is_ok(),
        "at the velocity scale {} there is still no L",
        why.velocity_scale
    );
}

/// The weighted synthesis of the xArm7 (its own URDF) with every joint at `qd_max` rad/s, at
/// 1 kHz.
fn xarm7_at(qd_max: f64) -> Result<(Gains, WeightedInfo), WeightedError> {
    real_weighted("xarm7", qd_max).2
}

/// The xArm7 at 1.9 rad/s: the observer programme has gains under the cap at its samples,
/// but with every cut taken and the cap at its ceiling, the sampling of R still finds a
/// state where they fail. The synthesis says so instead of returning gains that no
/// certificate can prove, and the velocity scale that state needs, a little lower, gives
/// gains whose sampled margin is positive.
#[test]
fn gains_that_a_sampled_state_refutes_are_not_returned() {
    let Err(WeightedError::Infeasible(why)) = xarm7_at(1.9) else {
        panic!("the xArm7 at 1.9 rad/s has gains that hold at every sampled state");
    };
    let InfeasibleBy::SampledState { margin } = why.shown_by else {
        panic!("the observer programme of the xArm7 at 1.9 rad/s has gains: {why}");
    };
    assert!(margin <= 0.0, "{why}");
    assert!(
        why.velocity_scale > 0.0 && why.velocity_scale < 1.0,
        "{why}"
    );
    let GainNeed::AtLeast { gain, rate_hz } = why.gain else {
        panic!("a larger gain helps at the state: {why}");
    };
    assert!(gain > why.allowed && rate_hz > 1000.0, "{why}");
    let slower = 0.95 * 1.9 * why.velocity_scale;
    match xarm7_at(slower) {
        Ok((_, info)) => assert!(
            info.sampled_margin > 0.0,
            "at {slower} rad/s the gains' sampled margin is {}",
            info.sampled_margin
        ),
        Err(e) => panic!("at {slower} rad/s: {e}"),
    }
}

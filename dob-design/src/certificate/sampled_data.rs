//! The sampled-data conditions of controller.md §7 at sampled states of R: the gain–period
//! products and the stability of the discretised loop of [`crate::sampled_data`], as
//! conditions of the certificate. Estimates, which can refute a certificate but never prove
//! one ([`Evidence::Sampled`]).

use crate::bounds::sampled::sample_extremum;
use crate::condition::{Condition, ConditionName, Evidence, Relation};
use crate::controller::Gains;
use crate::region::Region;
use crate::robot::Robot;
use crate::sampled_data::{
    fastest_mode, fastest_search, largest_radius, GainPeriod, SampledState, GAIN_PERIOD_LIMIT,
    SAMPLE_SEED,
};

/// The two conditions for period `h` (the two-stage observer) over `states` and the two
/// corners of the position of `region` where [`GainPeriod`] finds the fastest mode; also how
/// many states that is. The momentum structure's modes do not depend on the state and its
/// one-step maps are decided exactly (`momentum`), so for it only the spectral radius of the
/// coupled map is sampled, at `states`.
pub fn sampled_data_conditions(
    robot: &Robot,
    region: &Region,
    gains: &Gains,
    h: f64,
    states: &[SampledState],
) -> (Vec<Condition>, usize) {
    if let Gains::Momentum(_) = gains {
        let radius = largest_radius(gains, h, states);
        let condition = Condition::new(
            ConditionName::SampledDataStability,
            radius,
            Relation::Below,
            1.0,
            Evidence::Sampled,
        );
        return (vec![condition], states.len());
    }
    let fastest = sample_extremum(
        region,
        &GainPeriod { robot, gains, h },
        &fastest_search(SAMPLE_SEED),
    );
    let extra = SampledState::corners(robot, region, fastest.q);
    let all = || states.iter().chain(&extra);
    let products = all()
        .map(|s| h * fastest_mode(gains, &s.mass))
        .fold(fastest.value, f64::max);
    let radius = largest_radius(gains, h, all());
    let conditions = vec![
        Condition::new(
            ConditionName::GainPeriod,
            products,
            Relation::Below,
            GAIN_PERIOD_LIMIT,
            Evidence::Sampled,
        ),
        Condition::new(
            ConditionName::SampledDataStability,
            radius,
            Relation::Below,
            1.0,
            Evidence::Sampled,
        ),
    ];
    (conditions, states.len() + extra.len())
}

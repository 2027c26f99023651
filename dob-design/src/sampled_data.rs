//! The sampled-data analysis of controller.md §7 at sampled states of R, from the numeric
//! reference dynamics: the gain–period products and the spectral radius of the linearised
//! one-step map. Estimates, which can refute a certificate but never prove one. Both the gain
//! synthesis ([`crate::gains`], which shrinks the gains until they pass) and the certificate
//! ([`crate::certificate`], which reports them as conditions) sit on it.
//!
//! * **Gain–period products.** Every continuous-time mode of the loop must be slow against the
//!   period: h·max(λmax(Λ), λmax(M⁻¹K1), λmax(M⁻¹αL), √λmax(M⁻¹K2)) ≤ ½ at each state (the
//!   generalised eigenvalues of the gains against the inertia M(q) are the mode rates). They
//!   depend on q only, so besides the fixed states R is searched for the fastest position
//!   ([`GainPeriod`]), whose velocity corners the spectral radius below sees too.
//! * **Stability of the discretised loop.** The spectral radius of the linearised one-step map
//!   of the reference controller's discretisation ([`crate::controller::one_step_map`]) must be
//!   below 1. The map freezes M and C for one period; a frozen model keeps M constant, so it
//!   must drop the symmetric part ½Ṁ of C, which the variation of M compensates in the real
//!   loop (the skew property of §1, xᵀ(½Ṁ − C)x = 0); the skew part ½(C − Cᵀ), which exchanges
//!   energy between joints, is kept.

use crate::bounds::sampled::{Objective, SamplingSettings, Sense, VelocityShape};
use crate::controller::{one_step_map, spectral_radius, Gains, Observer};
use crate::rbd;
use crate::region::Region;
use crate::robot::Robot;
use nalgebra::DMatrix;
use rayon::prelude::*;
use std::num::NonZeroUsize;

/// One sampled state with its frozen dynamics.
#[derive(Clone, Debug)]
pub struct SampledState {
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    /// M(q).
    pub mass: DMatrix<f64>,
    /// C(q, q̇).
    pub coriolis: DMatrix<f64>,
}

impl SampledState {
    /// The state (q, q̇) with M and C from the numeric reference (independent of the closed
    /// forms).
    pub fn at(robot: &Robot, q: Vec<f64>, qd: Vec<f64>) -> SampledState {
        SampledState {
            mass: rbd::mass_matrix(robot, &q),
            coriolis: rbd::coriolis_matrix(robot, &q, &qd),
            q,
            qd,
        }
    }

    /// `count` sampled positions of `region`, each at its two [`SampledState::corners`]: the
    /// states of the §7 checks.
    pub fn sample(robot: &Robot, region: &Region, count: usize) -> Vec<SampledState> {
        region
            .sample_positions(count, SAMPLE_SEED)
            .into_iter()
            .flat_map(|q| SampledState::corners(robot, region, q))
            .collect()
    }

    /// The position `q` at two corners of the velocity box of `region`: all speeds at their
    /// limit, with equal and with alternating signs.
    pub fn corners(robot: &Robot, region: &Region, q: Vec<f64>) -> [SampledState; 2] {
        let v: Vec<f64> = region.joints().iter().map(|j| j.qd_max()).collect();
        let alternating: Vec<f64> = v
            .iter()
            .enumerate()
            .map(|(i, x)| if i % 2 == 0 { *x } else { -x })
            .collect();
        [
            SampledState::at(robot, q.clone(), v),
            SampledState::at(robot, q, alternating),
        ]
    }
}

/// h·(fastest mode) of the loop with `gains` at M(q) ([`fastest_mode`]), the gain–period
/// product, from the numeric reference: maximised over R by sampling with local refinement,
/// since the fastest position of a heavy-and-light arm is a narrow one that a fixed set of
/// states misses.
pub struct GainPeriod<'a> {
    pub robot: &'a Robot,
    pub gains: &'a Gains,
    /// The sample period, s.
    pub h: f64,
}

impl Objective for GainPeriod<'_> {
    fn sense(&self) -> Sense {
        Sense::Max
    }

    fn velocity_shape(&self) -> VelocityShape {
        VelocityShape::Independent
    }

    fn at(&self, q: &[f64]) -> impl Fn(&[f64]) -> f64 {
        let product = self.h * fastest_mode(self.gains, &rbd::mass_matrix(self.robot, q));
        move |_: &[f64]| product
    }
}

/// The search of R for the largest gain–period product: quasi-random positions from `seed`,
/// each of the best refined four times.
pub fn fastest_search(seed: u64) -> SamplingSettings {
    SamplingSettings {
        samples: FASTEST_SAMPLES,
        refinements: 4,
        seed,
        ..SamplingSettings::default()
    }
}

/// Quasi-random positions of each search for the fastest mode.
const FASTEST_SAMPLES: NonZeroUsize = match NonZeroUsize::new(4096) {
    Some(n) => n,
    None => unreachable!(),
};

/// The seed of the sampled states (fixed: certificates are deterministic).
pub(crate) const SAMPLE_SEED: u64 = 0x5d0b;

/// The largest generalised eigenvalue of (K, M): λmax(M⁻¹K) for symmetric K, M ≻ 0; infinite
/// (so the gain–period condition fails) where M has no Cholesky factor with an inverse or
/// L⁻¹KL⁻ᵀ is not finite: nalgebra's symmetric eigen-solver is never given a non-finite matrix,
/// on which it need not terminate.
fn generalised_max(k: &DMatrix<f64>, m: &DMatrix<f64>) -> f64 {
    let Some(l_inv) = m.clone().cholesky().and_then(|c| c.l().try_inverse()) else {
        return f64::INFINITY;
    };
    let s = &l_inv * k * l_inv.transpose();
    let s = (&s + s.transpose()) * 0.5;
    if s.iter().all(|x| x.is_finite()) {
        s.symmetric_eigenvalues().max()
    } else {
        f64::INFINITY
    }
}

/// The limit of the gain–period products, h·ω ≤ ½ (module documentation).
pub const GAIN_PERIOD_LIMIT: f64 = 0.5;

/// The fastest mode of the loop with `gains` at the inertia `m`, s⁻¹ (times h: the gain–period
/// product).
pub fn fastest_mode(gains: &Gains, m: &DMatrix<f64>) -> f64 {
    let rates = match gains {
        Gains::Observer(g) => [
            g.lambda().symmetric_eigenvalues().max(),
            generalised_max(g.k1(), m),
            generalised_max(&(g.l() * g.alpha()), m),
            generalised_max(g.k2(), m).max(0.0).sqrt(),
        ],
        // M⁻¹K1 = k1 I, M⁻¹(A M) ~ A and M⁻¹(B M) ~ B (§6c): the rates do not depend on M.
        Gains::Momentum(g) => [
            g.lambda().diagonal().max(),
            g.k1(),
            g.rates().max(),
            g.stage_two_rates().max().sqrt(),
        ],
    };
    rates.into_iter().fold(0.0, f64::max)
}

/// The largest spectral radius of the one-step map of the loop with `gains` at period `h`
/// (the two-stage observer) over `states`, each frozen as the module documentation says;
/// infinite where the map or its radius cannot be formed.
pub fn largest_radius<'a>(
    gains: &Gains,
    h: f64,
    states: impl IntoIterator<Item = &'a SampledState>,
) -> f64 {
    // The states are independent, and a largest radius is the same in any order: in parallel.
    let states: Vec<&SampledState> = states.into_iter().collect();
    states
        .par_iter()
        .map(|s| {
            let skew = (&s.coriolis - s.coriolis.transpose()) * 0.5;
            one_step_map(&s.mass, &skew, gains, Observer::TwoStage, h)
                .and_then(|map| spectral_radius(&map))
                .unwrap_or(f64::INFINITY)
        })
        .reduce(|| 0.0, f64::max)
}

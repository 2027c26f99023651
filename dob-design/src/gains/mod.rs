//! The gain synthesis (controller.md §5, §6, §6b): gains Λ, K1, L, K2, γ, α, ε for a robot on
//! a region R at a controller rate, chosen so that the structure's conditions hold with the
//! certified bounds, and then checked by the independent [`crate::certificate`].
//!
//! * [`form`]: how a gain matrix is parametrised by an SDP's variables;
//! * [`crate::sdp`] (below this module, shared with [`crate::bounds`]): the semidefinite
//!   programs on Clarabel's PSD cones;
//! * [`pencil`]: the program of the weighted gains (rates against the inertia);
//! * [`momentum`], [`weighted`] and [`paper`]: the three structures' syntheses;
//! * [`requirements`]: what each structure needs on a robot, for the report.
//!
//! # Objective
//! Only ratios of ε, γ, α matter (V can be scaled), so α = 1: the controller then uses L, K2
//! and γ directly, and ε is analysis only. Every loop is made as fast as the sample rate
//! allows, which maximises the guaranteed decay rate of V₀ ([`crate::certificate`]) for gains
//! bounded by the rate: the velocity loop's and the observer's rates against the inertia
//! (the generalised eigenvalues of K1 and αL against M(q)) are at most ω = `speed`/h, the
//! position loop's λmin(Λ) = `position_speed`/h. The weighted SDPs maximise the smallest of
//! those rates over the sampled states; γ and ε are then chosen to keep r0 as large as the
//! bounds allow (see each structure).

pub mod form;
pub mod momentum;
pub mod paper;
pub mod pencil;
pub mod requirements;
pub mod weighted;

use crate::condition::ConditionName;
use form::GainForm;

/// What the synthesis is asked for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SynthesisSettings {
    /// Scalar, diagonal or full K1 and L (the weighted structure; the paper's are scalar).
    pub gain_form: GainForm,
    /// The controller rate 1/h, Hz.
    pub rate_hz: f64,
    /// h·ω: the fastest velocity-loop and observer rate per sample period.
    pub speed: f64,
    /// h·λ: the position loop's rate per sample period.
    pub position_speed: f64,
    /// Sampled positions for the LMIs.
    pub samples: usize,
}

impl Default for SynthesisSettings {
    /// Diagonal gains at 1 kHz, h·ω = 0.25, h·λ = 0.02, 48 sampled positions.
    fn default() -> SynthesisSettings {
        SynthesisSettings {
            gain_form: GainForm::Diagonal,
            rate_hz: 1000.0,
            speed: 0.25,
            position_speed: 0.02,
            samples: 48,
        }
    }
}

impl SynthesisSettings {
    /// ω = speed/h, s⁻¹.
    pub fn omega(&self) -> f64 {
        self.speed * self.rate_hz
    }
}

/// Why no gains of a structure can satisfy its conditions on the region at the rate: which
/// condition, and what would make it feasible.
#[derive(Clone, Debug, PartialEq)]
pub struct Infeasible {
    pub condition: ConditionName,
    /// The largest gain the rate allows, in the gain's unit.
    pub allowed: f64,
    /// What a larger gain (a higher rate) would do.
    pub gain: GainNeed,
    /// A factor on every velocity limit that would make it feasible at this rate (< 1).
    pub velocity_scale: f64,
    /// Whether the other structure (the weighted one, for the paper's) is the way out.
    pub try_weighted: bool,
    /// What shows it: the constraints at the cap, or a sampled state where the best gains fail.
    pub shown_by: InfeasibleBy,
}

/// What shows a condition infeasible at the rate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum InfeasibleBy {
    /// No gain under the cap satisfies the condition's constraints: the bounds of §5 (paper
    /// structure), or the observer programme of §6b at its sampled states.
    Constraints,
    /// The programme has gains under the cap, but at the cap every cut taken, the sampling
    /// of R finds a state where they fail, with this margin (≤ 0, in the metric of αL). The
    /// remedies are then what that state needs with those gains: estimates, not bounds.
    SampledState { margin: f64 },
}

/// Whether a larger gain, allowed by a higher rate, would make an infeasible condition hold.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum GainNeed {
    /// The condition needs a gain of at least `gain`, which a rate of about `rate_hz` allows.
    AtLeast { gain: f64, rate_hz: f64 },
    /// The condition's margin does not grow with the gain: no rate makes it hold.
    NoGain,
}

impl std::fmt::Display for Infeasible {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.shown_by {
            InfeasibleBy::Constraints => write!(f, "{} cannot hold: ", self.condition.statement())?,
            InfeasibleBy::SampledState { margin } => write!(
                f,
                "{} fails at a sampled state of R (margin {margin:.3} in the metric of αL) with \
                 the observer programme's gains at the largest rates the rate allows, after \
                 every cut, so no budget proves it; at that state ",
                self.condition.statement()
            )?,
        }
        match self.gain {
            GainNeed::AtLeast { gain, rate_hz } => write!(
                f,
                "it needs a gain of at least {gain:.4} but the rate allows at most {:.4}; it \
                 would hold at a rate of about {rate_hz:.0} Hz (--rate) or",
                self.allowed
            )?,
            GainNeed::NoGain => write!(
                f,
                "it fails at the largest gain the rate allows ({:.4}), and a larger gain (a \
                 higher --rate) would not help; it would hold",
                self.allowed
            )?,
        }
        write!(
            f,
            " with every velocity limit scaled by {:.3} (--qd-max)",
            self.velocity_scale
        )?;
        if self.try_weighted {
            write!(f, ", or with --structure weighted")?;
        }
        Ok(())
    }
}

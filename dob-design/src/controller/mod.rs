//! The reference discrete-time controller: the control law (2) of controller.md §3 with the
//! two-stage disturbance observer (4)/(4w), (5) of §4 and §6b, or the law (2m) with the
//! momentum observer (4m) of §6c, sampled at a fixed period h (§7).
//!
//! This f64 implementation is the semantics the emitted no_std controller is tested against
//! step for step, whose discretisation the certificate's sampled-data check analyses
//! ([`one_step_map`]), and which the simulator runs. It is written for any model behind the
//! [`Dynamics`] trait; [`NumericDynamics`] is the numeric reference over [`crate::rbd`].
//!
//! # The discretisation (the contract)
//!
//! Step k runs at t_k with the sampled measurement (q, q̇), the reference (q_d, q̇_d, q̈_d) at
//! t_k and the observer state (ζ, χ) left by step k − 1 (or by the start):
//!
//! 1. errors and reference signals (§2): z1 = q − q_d, z2 = (q̇ − q̇_d) + Λ z1,
//!    q̇r = q̇_d − Λ z1, q̈r = q̈_d − Λ (q̇ − q̇_d);
//! 2. estimates at the observed signal y (q̇ for (4)/(4w), p = M(q) q̇ for (4m)):
//!    τ̂d = ζ − G1 y and η̂ = χ − G2 y with (G1, G2) = (αL, K2) or (A, B) (stage 1: η̂ = 0, no χ);
//! 3. the control law: (2) τ = (M q̈r + C(q, q̇) q̇r + G − K1 z2) + τ̂d, or (2m)
//!    τ = (M (q̈r − k1 z2) + C(q, q̇) q̇r + G) + τ̂d (one Slotine–Li torque at the acceleration
//!    q̈r − k1 z2), and the applied torque τ_a = τ clamped per joint to ±effort (joints without
//!    a limit are not clamped);
//! 4. the rate of y that the model predicts for the torque actually applied: the acceleration
//!    (3) â = M⁻¹ (τ_a − C(q, q̇) q̇ − G − τ̂d), or the momentum rate (7)
//!    r = τ_a + Cᵀ(q, q̇) q̇ − G − τ̂d (no M⁻¹: the momentum step factorises nothing);
//! 5. one forward-Euler period for the observer, every term taken at t_k:
//!    ζ ← ζ + h (d + G1 ẏ̂) and χ ← χ + h G2 ẏ̂ (ẏ̂ = â or r), with the drift d = η̂ − (γ/α) W z2
//!    and W = I for [`Structure::Paper`] (4) and [`Structure::Momentum`] (4m), W = M(q) for
//!    [`Structure::Weighted`] (4w);
//! 6. τ_a is returned; the drive holds it over [t_k, t_k + h) (zero-order hold).
//!
//! [`Structure::Paper`]: crate::controller::Structure::Paper
//! [`Structure::Weighted`]: crate::controller::Structure::Weighted
//! [`Structure::Momentum`]: crate::controller::Structure::Momentum
//!
//! αL is the matrix α·L formed once; every other product is a matrix–vector product in the
//! order written. ε is not used (it is the analysis-only weight of V, §5).
//!
//! # Start (§4, §6c)
//!
//! [`Controller::reset`] with the measurement (q0, q̇0) sets ζ = G1 y0 and χ = G2 y0, so
//! τ̂d = η̂ = 0 there, and the first step after it returns the law's torque without τ̂d
//! (saturated). A controller that was never started starts itself on its first step, from that
//! step's measurement: the step then runs exactly as after a reset with it.
//!
//! # The torque actually applied (§4)
//!
//! â must use the torque the motors really produced, or the observer winds up: its estimate
//! absorbs the torque the drive failed to deliver. Saturation by the effort limits is handled
//! inside the step. If the drive applied τ_real instead of the returned τ_a (its own limits,
//! slew limits, a measured current), [`Controller::applied_torque`] redoes step 5 from the
//! state (ζ, χ) the step started from, with ẏ̂ of step 4 evaluated at τ_real (â and r are affine
//! in τ: this replaces τ_a by τ_real exactly). Calling it again replaces the previous report; calling
//! it with no update to correct (before any step, after a start or a fault) is an error value.
//!
//! # Faults
//!
//! A step whose inputs (q, q̇ or the reference) contain a NaN or an infinity, or whose torque
//! before saturation, ẏ̂ or updated (ζ, χ) is not finite, is a fault: it returns the last torque
//! this controller returned (zero before any step), leaves (ζ, χ) untouched (a controller that
//! was never started stays unstarted) and records the fault ([`Controller::last_fault`],
//! [`Controller::fault_count`]); its update cannot be corrected, and
//! [`Controller::disturbance_estimate`] is `None` until the next normal step. Holding the last
//! torque continues the zero-order hold the drive is already doing, which for one missed
//! sample is the smallest change to the loop; zero torque instead would drop the arm under
//! gravity. A supervisor that sees repeated faults should stop the robot; the controller
//! counts them and cannot know what is safe. The next finite step runs as if the faulted one
//! had not happened.
//!
//! # Linearisation (§7)
//!
//! [`one_step_map`] is the linear map of one period of this loop with frozen M and C, for the
//! certificate's sampled-data check; [`spectral_radius`] its stability measure.

mod dynamics;
mod effort;
mod gains;
mod linearised;
mod observer;
mod step;
mod structure;

pub use dynamics::{Dynamics, NumericDynamics};
pub use effort::{EffortError, EffortLimits};
pub use gains::{
    Frozen, GainMatrix, GainScalar, GainValues, Gains, GainsError, MomentumGains, MomentumValues,
    ObserverGains, SYMMETRY_TOLERANCE,
};
pub use linearised::{one_step_map, spectral_radius, Coefficient, LinearisedError};
pub use observer::{Observer, ObserverState};
pub use step::{Controller, ControllerError, Fault, Reference, SetupError, Signal};
pub use structure::{Coupling, GainsShape, Structure};

//! The controller: one sampling step of the law (2) with the observer (4)/(4w), (5), or of the
//! law (2m) with the momentum observer (4m), and what surrounds it (start, the torque actually
//! applied, faults). The discretisation it implements is the contract written in the
//! documentation of [`super`] (the `controller` module).

use nalgebra::{DMatrix, DVector};

use super::dynamics::Dynamics;
use super::effort::EffortLimits;
use super::gains::Gains;
use super::observer::{Observer, ObserverLaw, ObserverState};
use super::structure::Coupling;

/// What each structure's step computes differently (the `controller` module's contract): the
/// signal its observer sees, the torque of its law before τ̂d, its coupling input W z2, and the
/// rate of the observed signal that the model predicts for a torque.
#[derive(Clone, Debug)]
enum Law {
    /// (2) with (4)/(4w): y = q̇, τ = M q̈r + C q̇r + G − K1 z2 + τ̂d, ẏ̂ = â (3).
    Observer {
        k1: DMatrix<f64>,
        coupling: Coupling,
    },
    /// (2m) with (4m): y = p = M q̇, τ = M(q̈r − k1 z2) + C q̇r + G + τ̂d, ẏ̂ = r (7), W = I.
    Momentum { k1: f64 },
}

impl Law {
    fn new(gains: &Gains) -> Law {
        match gains {
            Gains::Observer(g) => Law::Observer {
                k1: g.k1().clone(),
                coupling: g.structure().coupling(),
            },
            Gains::Momentum(g) => Law::Momentum { k1: g.k1() },
        }
    }

    /// y: q̇, or p = M(q) q̇.
    fn observed<D: Dynamics>(
        &self,
        dynamics: &D,
        q: &[f64],
        velocity: &DVector<f64>,
    ) -> DVector<f64> {
        match self {
            Law::Observer { .. } => velocity.clone(),
            Law::Momentum { .. } => dynamics.mass(q) * velocity,
        }
    }

    /// The law's torque before τ̂d is added: (2) or (2m).
    fn command<D: Dynamics>(
        &self,
        dynamics: &D,
        q: &[f64],
        qd: &[f64],
        qd_r: &DVector<f64>,
        qdd_r: &DVector<f64>,
        z2: &DVector<f64>,
    ) -> DVector<f64> {
        match self {
            Law::Observer { k1, .. } => {
                dynamics.reference_torque(q, qd, qd_r.as_slice(), qdd_r.as_slice()) - k1 * z2
            }
            Law::Momentum { k1 } => {
                let acceleration = qdd_r - z2 * *k1;
                dynamics.reference_torque(q, qd, qd_r.as_slice(), acceleration.as_slice())
            }
        }
    }

    /// W z2: z2, or M(q) z2 for the weighted observer (4w).
    fn coupling_input<D: Dynamics>(
        &self,
        dynamics: &D,
        q: &[f64],
        z2: DVector<f64>,
    ) -> DVector<f64> {
        match self {
            Law::Observer {
                coupling: Coupling::Mass,
                ..
            } => dynamics.mass(q) * z2,
            Law::Observer {
                coupling: Coupling::Identity,
                ..
            }
            | Law::Momentum { .. } => z2,
        }
    }

    /// ẏ̂ for the applied torque `tau` and the estimate `tau_hat`: â (3), or r (7). Both are
    /// affine in `tau`.
    fn rate<D: Dynamics>(
        &self,
        dynamics: &D,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        tau_hat: &[f64],
    ) -> DVector<f64> {
        match self {
            Law::Observer { .. } => dynamics.acceleration(q, qd, tau, tau_hat),
            Law::Momentum { .. } => {
                dynamics.momentum_bias(q, qd) + DVector::from_column_slice(tau)
                    - DVector::from_column_slice(tau_hat)
            }
        }
    }
}

/// The reference at the sampling instant: q_d, q̇_d, q̈_d (controller.md §2), one entry per joint.
#[derive(Clone, Copy, Debug)]
pub struct Reference<'a> {
    pub q: &'a [f64],
    pub qd: &'a [f64],
    pub qdd: &'a [f64],
}

impl<'a> Reference<'a> {
    /// The measurement (`q`, `qd`) and this reference as the named signals of one step, each
    /// checked to have the `n` entries of the robot's joints.
    pub fn signals(
        &self,
        q: &'a [f64],
        qd: &'a [f64],
        n: usize,
    ) -> Result<[(Signal, &'a [f64]); 5], ControllerError> {
        let signals = [
            (Signal::Position, q),
            (Signal::Velocity, qd),
            (Signal::ReferencePosition, self.q),
            (Signal::ReferenceVelocity, self.qd),
            (Signal::ReferenceAcceleration, self.qdd),
        ];
        for (signal, values) in signals {
            signal.check(n, values.len())?;
        }
        Ok(signals)
    }
}

/// A vector the controller is given, to name it in a [`ControllerError`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Signal {
    Position,
    Velocity,
    ReferencePosition,
    ReferenceVelocity,
    ReferenceAcceleration,
    AppliedTorque,
    Zeta,
    Chi,
}

impl Signal {
    /// Ok when the signal has the `expected` length; otherwise the error naming it.
    pub fn check(self, expected: usize, got: usize) -> Result<(), ControllerError> {
        if got == expected {
            Ok(())
        } else {
            Err(ControllerError::Length {
                signal: self,
                expected,
                got,
            })
        }
    }
}

/// Why a step held its torque instead of running (see "Faults" in [`super`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fault {
    /// An entry of q, q̇ or the reference was NaN or infinite.
    NonFiniteInput,
    /// The inputs were finite but the torque before saturation, â or the updated ζ, χ were not
    /// (e.g. a model evaluated outside its domain, or an overflow).
    NonFiniteResult,
}

/// Why a [`Controller`] cannot be built.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SetupError {
    #[error("the gains are {gains}×{gains}, the model has {dof} coordinates")]
    GainsSize { gains: usize, dof: usize },
    #[error("{limits} effort limits are given, the model has {dof} coordinates")]
    EffortSize { limits: usize, dof: usize },
    #[error("the sampling period is {period} s, it must be finite and positive")]
    Period { period: f64 },
}

/// A call the controller refuses; its state is unchanged.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ControllerError {
    #[error("{signal:?} has {got} entries, the controller has {expected} joints")]
    Length {
        signal: Signal,
        expected: usize,
        got: usize,
    },
    #[error("{signal:?} has a non-finite entry")]
    NonFinite { signal: Signal },
    #[error("no observer update to correct: no step ran since the start, or the last one faulted")]
    NoUpdateToCorrect,
    #[error("the observer state does not fit the {observer:?} observer")]
    ObserverMismatch { observer: Observer },
    #[error("the corrected observer update is not finite")]
    NonFiniteCorrection,
}

/// What the last step computed, kept so that [`Controller::applied_torque`] can redo its
/// observer update with another torque.
#[derive(Clone, Debug)]
struct LastStep {
    q: Vec<f64>,
    qd: Vec<f64>,
    /// (ζ_k, χ_k): the observer state the step started from.
    before: ObserverState,
    /// τ̂d of the step.
    tau_hat: DVector<f64>,
    /// d = η̂ − (γ/α) W z2, the part of ζ̇ that does not depend on the torque.
    drift: DVector<f64>,
    /// ẏ̂ (â (3), or r (7)) for the torque last known to be applied.
    rate: DVector<f64>,
}

/// The reference discrete-time controller of controller.md §2–§4, §6b, §6c at period h.
#[derive(Clone, Debug)]
pub struct Controller<D> {
    dynamics: D,
    gains: Gains,
    law: Law,
    observer_law: ObserverLaw,
    effort: EffortLimits,
    period: f64,
    /// (ζ, χ) for the next step; `None` until the start (§4).
    state: Option<ObserverState>,
    last: Option<LastStep>,
    /// The last torque returned, what a faulted step returns again (zero before any).
    held: DVector<f64>,
    faults: u64,
    last_fault: Option<Fault>,
}

impl<D: Dynamics> Controller<D> {
    /// A controller for `dynamics` with the given gains, observer, effort limits and sampling
    /// period `period` = h in seconds; not started (see [`Controller::reset`]).
    pub fn new(
        dynamics: D,
        gains: Gains,
        observer: Observer,
        effort: EffortLimits,
        period: f64,
    ) -> Result<Controller<D>, SetupError> {
        let dof = dynamics.dof();
        if gains.dof() != dof {
            return Err(SetupError::GainsSize {
                gains: gains.dof(),
                dof,
            });
        }
        if effort.limits().len() != dof {
            return Err(SetupError::EffortSize {
                limits: effort.limits().len(),
                dof,
            });
        }
        if !(period.is_finite() && period > 0.0) {
            return Err(SetupError::Period { period });
        }
        Ok(Controller {
            law: Law::new(&gains),
            observer_law: ObserverLaw::new(&gains, observer),
            dynamics,
            gains,
            effort,
            period,
            state: None,
            last: None,
            held: DVector::zeros(dof),
            faults: 0,
            last_fault: None,
        })
    }

    /// The start of §4 and §6c at the measurement (`q`, `qd`): ζ = G1 y0, χ = G2 y0 with y0 = q̇0
    /// ((4)/(4w), which ignores `q`) or p0 = M(q0) q̇0 ((4m)), so that τ̂d = η̂ = 0 there. Forgets
    /// the last step (there is no update left to correct); keeps the held torque and the fault
    /// count.
    pub fn reset(&mut self, q: &[f64], qd: &[f64]) -> Result<(), ControllerError> {
        self.check_length(Signal::Position, q.len())?;
        self.check_length(Signal::Velocity, qd.len())?;
        check_finite(Signal::Position, q)?;
        check_finite(Signal::Velocity, qd)?;
        self.state = Some(self.start(q, qd));
        self.last = None;
        Ok(())
    }

    /// The observer state of a start at (`q`, `qd`).
    fn start(&self, q: &[f64], qd: &[f64]) -> ObserverState {
        let y = self
            .law
            .observed(&self.dynamics, q, &DVector::from_column_slice(qd));
        self.observer_law.start(&y)
    }

    /// Sets (ζ, χ) as if a step had just left them there (e.g. to resume from a saved state, or
    /// to linearise the loop about any state); forgets the last step as [`reset`](Self::reset)
    /// does. χ must be present exactly for the two-stage observer.
    pub fn restore(&mut self, state: ObserverState) -> Result<(), ControllerError> {
        self.check_length(Signal::Zeta, state.zeta.len())?;
        check_finite(Signal::Zeta, state.zeta.as_slice())?;
        if let Some(chi) = &state.chi {
            self.check_length(Signal::Chi, chi.len())?;
            check_finite(Signal::Chi, chi.as_slice())?;
        }
        if !self.observer_law.fits(&state) {
            return Err(ControllerError::ObserverMismatch {
                observer: self.observer_law.observer(),
            });
        }
        self.state = Some(state);
        self.last = None;
        Ok(())
    }

    /// One sampling step with the measurement (`q`, `qd`) and the reference at that instant:
    /// returns the torque to apply (saturated) and advances the observer by one period. A
    /// controller that was never started starts itself from this step's `qd` first. A
    /// non-finite input or result is a fault: the held torque is returned and nothing else
    /// changes but the fault record. Errors only on wrong lengths (then nothing changes).
    pub fn step(
        &mut self,
        q: &[f64],
        qd: &[f64],
        reference: &Reference,
    ) -> Result<DVector<f64>, ControllerError> {
        let signals = reference.signals(q, qd, self.dynamics.dof())?;
        if signals
            .iter()
            .any(|(_, v)| v.iter().any(|x| !x.is_finite()))
        {
            return Ok(self.fault(Fault::NonFiniteInput));
        }
        let before = match &self.state {
            Some(state) => state.clone(),
            None => self.start(q, qd),
        };
        let (commanded, applied, last, after) = self.compute(q, qd, reference, before);
        let finite = commanded.iter().chain(&last.rate).all(|x| x.is_finite());
        if !(finite && after.is_finite()) {
            return Ok(self.fault(Fault::NonFiniteResult));
        }
        self.state = Some(after);
        self.last = Some(last);
        self.held = applied.clone();
        self.last_fault = None;
        Ok(applied)
    }

    /// Tells the controller that the drive applied `tau` instead of the torque its last step
    /// returned. The last step's observer update is redone from its starting state (ζ_k, χ_k)
    /// with ẏ̂ (â (3) or r (7)) evaluated at `tau`, so the result is exactly that of a step that had applied
    /// `tau` itself. A second call replaces the first (the last report wins). Refused, with the
    /// state unchanged, when there is no update to correct: before the first step, after a
    /// [`reset`](Self::reset) or [`restore`](Self::restore), or after a faulted step.
    pub fn applied_torque(&mut self, tau: &[f64]) -> Result<(), ControllerError> {
        self.check_length(Signal::AppliedTorque, tau.len())?;
        check_finite(Signal::AppliedTorque, tau)?;
        let last = self
            .last
            .as_mut()
            .ok_or(ControllerError::NoUpdateToCorrect)?;
        let rate = self.law.rate(
            &self.dynamics,
            &last.q,
            &last.qd,
            tau,
            last.tau_hat.as_slice(),
        );
        let after = self
            .observer_law
            .advance(&last.before, self.period, &last.drift, &rate);
        if !(rate.iter().all(|x| x.is_finite()) && after.is_finite()) {
            return Err(ControllerError::NonFiniteCorrection);
        }
        last.rate = rate;
        self.state = Some(after);
        Ok(())
    }

    /// τ̂d (4) of the last step: the estimate its torque compensated. `None` when no step ran
    /// since the start or the last step faulted.
    pub fn disturbance_estimate(&self) -> Option<&DVector<f64>> {
        self.last.as_ref().map(|last| &last.tau_hat)
    }

    /// â (3) of the last step, for the torque last known to be applied (`None` as for
    /// [`disturbance_estimate`](Self::disturbance_estimate), and always for the momentum
    /// structure, whose step forms no â).
    pub fn acceleration_estimate(&self) -> Option<&DVector<f64>> {
        match self.law {
            Law::Observer { .. } => self.last.as_ref().map(|last| &last.rate),
            Law::Momentum { .. } => None,
        }
    }

    /// (ζ, χ) for the next step; `None` before the start.
    pub fn observer_state(&self) -> Option<&ObserverState> {
        self.state.as_ref()
    }

    /// Number of faulted steps since construction.
    pub fn fault_count(&self) -> u64 {
        self.faults
    }

    /// The fault of the most recent step, `None` if it ran normally (or no step ran).
    pub fn last_fault(&self) -> Option<Fault> {
        self.last_fault
    }

    pub fn dynamics(&self) -> &D {
        &self.dynamics
    }

    pub fn gains(&self) -> &Gains {
        &self.gains
    }

    pub fn observer(&self) -> Observer {
        self.observer_law.observer()
    }

    /// The sampling period h in seconds.
    pub fn period(&self) -> f64 {
        self.period
    }

    /// Steps 1–5 of the contract from the observer state `before`: the torque before and after
    /// saturation, the record of the step and the observer state after it.
    fn compute(
        &self,
        q: &[f64],
        qd: &[f64],
        reference: &Reference,
        before: ObserverState,
    ) -> (DVector<f64>, DVector<f64>, LastStep, ObserverState) {
        let lambda = self.gains.lambda();
        let velocity = DVector::from_column_slice(qd);
        // 1. Errors and reference signals (§2).
        let z1 = DVector::from_column_slice(q) - DVector::from_column_slice(reference.q);
        let velocity_error = &velocity - DVector::from_column_slice(reference.qd);
        let z2 = &velocity_error + lambda * &z1;
        let qd_r = DVector::from_column_slice(reference.qd) - lambda * &z1;
        let qdd_r = DVector::from_column_slice(reference.qdd) - lambda * &velocity_error;
        // 2. Estimates at the observed signal (q̇, or p).
        let y = self.law.observed(&self.dynamics, q, &velocity);
        let estimates = self.observer_law.estimates(&before, &y);
        // 3. Control law (2) or (2m), and saturation.
        let commanded =
            self.law.command(&self.dynamics, q, qd, &qd_r, &qdd_r, &z2) + &estimates.tau_hat;
        let applied = self.effort.clamp(&commanded);
        // 4. The predicted rate of y (â (3) or r (7)) for the applied torque.
        let rate = self.law.rate(
            &self.dynamics,
            q,
            qd,
            applied.as_slice(),
            estimates.tau_hat.as_slice(),
        );
        // 5. Forward Euler over one period, with the coupling W z2.
        let weighted_z2 = self.law.coupling_input(&self.dynamics, q, z2);
        let drift = self.observer_law.drift(&estimates, &weighted_z2);
        let after = self
            .observer_law
            .advance(&before, self.period, &drift, &rate);
        let last = LastStep {
            q: q.to_vec(),
            qd: qd.to_vec(),
            before,
            tau_hat: estimates.tau_hat,
            drift,
            rate,
        };
        (commanded, applied, last, after)
    }

    /// A faulted step: counted and recorded, the held torque returned, nothing else changed
    /// except that the last step's update can no longer be corrected.
    fn fault(&mut self, fault: Fault) -> DVector<f64> {
        self.faults += 1;
        self.last_fault = Some(fault);
        self.last = None;
        self.held.clone()
    }

    fn check_length(&self, signal: Signal, got: usize) -> Result<(), ControllerError> {
        signal.check(self.dynamics.dof(), got)
    }
}

fn check_finite(signal: Signal, values: &[f64]) -> Result<(), ControllerError> {
    if values.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(ControllerError::NonFinite { signal })
    }
}

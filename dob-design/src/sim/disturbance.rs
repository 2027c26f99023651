//! Additive disturbances τd(t, q̇) on the plant side, with the sign of controller.md (1):
//! M q̈ + C q̇ + G + τd = τ, so a positive τd opposes a positive motor torque.
//!
//! Every profile carries one parameter per joint (a joint a disturbance does not act on has
//! zero amplitude), so evaluation is a loop over joints with no selection logic.

/// Stribeck friction of controller.md §9, per joint:
/// τf = fc sgn(q̇)(1 − e^{−q̇²/vs²}) + fs sgn(q̇) e^{−q̇²/vs²} + fv q̇.
/// With sgn(0) = 0 it is zero at rest (no stiction model: the plant is integrated with a fixed
/// step, which a set-valued friction law would need an event-driven integrator for).
#[derive(Clone, Debug, PartialEq)]
pub struct Stribeck {
    /// Coulomb level (N·m or N).
    pub fc: Vec<f64>,
    /// Static (breakaway) level (N·m or N).
    pub fs: Vec<f64>,
    /// Viscous coefficient (N·m·s/rad or N·s/m).
    pub fv: Vec<f64>,
    /// Stribeck velocity (rad/s or m/s), positive.
    pub vs: Vec<f64>,
}

impl Stribeck {
    fn torque(&self, i: usize, v: f64) -> f64 {
        let sign = if v == 0.0 { 0.0 } else { v.signum() };
        let decay = (-(v / self.vs[i]).powi(2)).exp();
        self.fc[i] * sign * (1.0 - decay) + self.fs[i] * sign * decay + self.fv[i] * v
    }
}

/// One additive disturbance.
#[derive(Clone, Debug, PartialEq)]
pub enum Disturbance {
    /// τd = value.
    Constant { value: Vec<f64> },
    /// τd = value from `time` on (zero before).
    Step { time: f64, value: Vec<f64> },
    /// τd = offset + slope·t: τ̈d = 0, the class the two-stage observer estimates exactly (§4).
    Ramp { slope: Vec<f64>, offset: Vec<f64> },
    /// τd = amplitude sin(ω t + phase).
    Sine {
        amplitude: Vec<f64>,
        omega: Vec<f64>,
        phase: Vec<f64>,
    },
    /// τd = amplitude sin(φ(t)), φ = ω0 t + (ω1 − ω0) t²/(2 T): the frequency sweeps linearly
    /// from ω0 at t = 0 to ω1 at t = T (the scenario's duration).
    Chirp {
        amplitude: Vec<f64>,
        omega_start: Vec<f64>,
        omega_end: Vec<f64>,
        sweep: f64,
    },
    /// Velocity-dependent friction.
    Friction(Stribeck),
}

impl Disturbance {
    /// Adds this disturbance at time `t` and velocity `qd` to `tau_d` (all of one length).
    pub fn add_to(&self, t: f64, qd: &[f64], tau_d: &mut [f64]) {
        for (i, out) in tau_d.iter_mut().enumerate() {
            *out += match self {
                Disturbance::Constant { value } => value[i],
                Disturbance::Step { time, value } => {
                    if t >= *time {
                        value[i]
                    } else {
                        0.0
                    }
                }
                Disturbance::Ramp { slope, offset } => offset[i] + slope[i] * t,
                Disturbance::Sine {
                    amplitude,
                    omega,
                    phase,
                } => amplitude[i] * (omega[i] * t + phase[i]).sin(),
                Disturbance::Chirp {
                    amplitude,
                    omega_start,
                    omega_end,
                    sweep,
                } => {
                    let phase = omega_start[i] * t
                        + (omega_end[i] - omega_start[i]) * t * t / (2.0 * sweep);
                    amplitude[i] * phase.sin()
                }
                Disturbance::Friction(stribeck) => stribeck.torque(i, qd[i]),
            };
        }
    }
}

/// The sum of `disturbances` at (t, q̇), written into `tau_d`.
pub fn total(disturbances: &[Disturbance], t: f64, qd: &[f64], tau_d: &mut [f64]) {
    tau_d.fill(0.0);
    for d in disturbances {
        d.add_to(t, qd, tau_d);
    }
}

//! Sensor imperfections of the measurement the controller samples: seeded Gaussian noise on q
//! and q̇ and encoder quantisation of q.
//!
//! The generator is SplitMix64 (the crate's `sampling` module) with the Box–Muller transform: a
//! fixed algorithm written out here, so a seed gives the same noise on every host and with
//! every version of every dependency (the determinism of architecture.md).

use std::f64::consts::PI;

use crate::sampling::SplitMix64;

/// What the sensors add, one entry per joint.
#[derive(Clone, Debug, PartialEq)]
pub struct NoiseSpec {
    pub seed: u64,
    /// Standard deviation of the noise on q (rad or m), ≥ 0.
    pub q_std: Vec<f64>,
    /// Standard deviation of the noise on q̇ (rad/s or m/s), ≥ 0.
    pub qd_std: Vec<f64>,
    /// Encoder resolution (rad or m): the measured q is rounded to a multiple of it; 0 = none.
    pub q_resolution: Vec<f64>,
}

/// The sensors of one run: the generator and its spec.
pub struct Sensors {
    spec: NoiseSpec,
    rng: SplitMix64,
}

impl Sensors {
    pub fn new(spec: NoiseSpec) -> Sensors {
        Sensors {
            rng: SplitMix64::new(spec.seed),
            spec,
        }
    }

    /// A standard normal deviate (Box–Muller; 1 − u keeps the logarithm's argument in (0, 1]).
    fn normal(&mut self) -> f64 {
        let u = 1.0 - self.rng.unit();
        let v = self.rng.unit();
        (-2.0 * u.ln()).sqrt() * (2.0 * PI * v).cos()
    }

    /// The measurement of the true state (`q`, `qd`), written into `q_out`, `qd_out`: noise on
    /// each joint (q first, then q̇), then q rounded to the encoder resolution.
    pub fn measure(&mut self, q: &[f64], qd: &[f64], q_out: &mut [f64], qd_out: &mut [f64]) {
        for i in 0..q.len() {
            let noisy = q[i] + self.spec.q_std[i] * self.normal();
            let step = self.spec.q_resolution[i];
            q_out[i] = if step > 0.0 {
                (noisy / step).round() * step
            } else {
                noisy
            };
            qd_out[i] = qd[i] + self.spec.qd_std[i] * self.normal();
        }
    }
}

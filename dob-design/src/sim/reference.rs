//! The reference trajectory q_d(t), with q̇_d and q̈_d, that every controller tracks
//! (controller.md §2; the cycloid is the reference of the experiments of §9).

use std::f64::consts::PI;

/// A reference, one entry per joint in every vector (checked by the scenario parser).
#[derive(Clone, Debug, PartialEq)]
pub enum Trajectory {
    /// The cycloid of controller.md §9 from `start` to `target` over `period` T, then a hold:
    /// q_d = start + (target − start)(s − sin(2πs)/(2π)), s = t/T, at rest at both ends
    /// (q̇_d = (target − start)(1 − cos 2πs)/T, q̈_d = (target − start) 2π sin(2πs)/T²).
    Cycloid {
        start: Vec<f64>,
        target: Vec<f64>,
        period: f64,
    },
    /// q_d = offset + amplitude sin(ω t), joint by joint.
    Sine {
        amplitude: Vec<f64>,
        omega: Vec<f64>,
        offset: Vec<f64>,
    },
    /// q_d = target at all times.
    Hold { target: Vec<f64> },
}

/// q_d, q̇_d, q̈_d at one instant.
#[derive(Clone, Debug, PartialEq)]
pub struct Setpoint {
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    pub qdd: Vec<f64>,
}

impl Trajectory {
    /// The reference at time `t` ≥ 0.
    pub fn at(&self, t: f64) -> Setpoint {
        match self {
            Trajectory::Cycloid {
                start,
                target,
                period,
            } => {
                let s = (t / period).min(1.0);
                let w = 2.0 * PI * s;
                let moving = t < *period;
                let per_joint = |f: &dyn Fn(f64) -> f64| -> Vec<f64> {
                    start.iter().zip(target).map(|(a, b)| f(b - a)).collect()
                };
                Setpoint {
                    q: start
                        .iter()
                        .zip(target)
                        .map(|(a, b)| a + (b - a) * (s - w.sin() / (2.0 * PI)))
                        .collect(),
                    qd: per_joint(&|d| {
                        if moving {
                            d * (1.0 - w.cos()) / period
                        } else {
                            0.0
                        }
                    }),
                    qdd: per_joint(&|d| {
                        if moving {
                            d * 2.0 * PI * w.sin() / (period * period)
                        } else {
                            0.0
                        }
                    }),
                }
            }
            Trajectory::Sine {
                amplitude,
                omega,
                offset,
            } => {
                let joints = || amplitude.iter().zip(omega);
                Setpoint {
                    q: joints()
                        .zip(offset)
                        .map(|((a, w), o)| o + a * (w * t).sin())
                        .collect(),
                    qd: joints().map(|(a, w)| a * w * (w * t).cos()).collect(),
                    qdd: joints().map(|(a, w)| -a * w * w * (w * t).sin()).collect(),
                }
            }
            Trajectory::Hold { target } => Setpoint {
                q: target.clone(),
                qd: vec![0.0; target.len()],
                qdd: vec![0.0; target.len()],
            },
        }
    }
}

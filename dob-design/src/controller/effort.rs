//! Per-joint effort limits: the saturation between the control law (2) and the motors, whose
//! output is the torque actually applied that the observer's â (3) must use (controller.md §4).

use nalgebra::DVector;

/// Why a list of limits is not an [`EffortLimits`].
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum EffortError {
    #[error("the effort limit of joint {joint} is {value}, it must be finite and positive")]
    NotPositiveFinite { joint: usize, value: f64 },
}

/// One optional limit per joint: `Some(e)` clamps that joint's torque to [−e, e] (e finite and
/// positive), `None` leaves it unlimited.
#[derive(Clone, Debug, PartialEq)]
pub struct EffortLimits {
    limits: Vec<Option<f64>>,
}

impl EffortLimits {
    /// Validates the limits, one per joint in joint order.
    pub fn new(limits: Vec<Option<f64>>) -> Result<EffortLimits, EffortError> {
        for (joint, limit) in limits.iter().enumerate() {
            if let Some(value) = *limit {
                if !(value.is_finite() && value > 0.0) {
                    return Err(EffortError::NotPositiveFinite { joint, value });
                }
            }
        }
        Ok(EffortLimits { limits })
    }

    /// No limit on any of `dof` joints.
    pub fn unlimited(dof: usize) -> EffortLimits {
        EffortLimits {
            limits: vec![None; dof],
        }
    }

    /// The limit of every joint, in joint order.
    pub fn limits(&self) -> &[Option<f64>] {
        &self.limits
    }

    /// `tau` clamped joint by joint to ±limit. `tau` must have one entry per limit.
    pub fn clamp(&self, tau: &DVector<f64>) -> DVector<f64> {
        DVector::from_iterator(
            tau.len(),
            tau.iter().zip(&self.limits).map(|(&t, limit)| match limit {
                Some(e) => t.clamp(-e, *e),
                None => t,
            }),
        )
    }
}

//! The torque the controller needs for the reference envelope on R, against the URDF's
//! effort limits: a sampled estimate, reported as a warning, beside the certified bound of the
//! momentum certificate (whose condition it is, [`crate::bounds::envelope_torque`]).
//!
//! On the tracking manifold (z1 = z2 = 0, no disturbance) the control law (2) applies
//! τ = M(q)q̈d + C(q, q̇d)q̇d + G(q). At each sampled position the largest |τ_i| over the
//! envelope ‖q̇d‖ ≤ V, ‖q̈d‖ ≤ A is [`needed_at`], from the numeric reference dynamics (an
//! attained value); the maximum over the positions is the estimate.

use super::record::EffortRecord;
use crate::bounds::envelope_torque::needed_at;
use crate::certificate::EffortCheck;
use crate::rbd;
use crate::region::Region;
use crate::robot::Robot;
use nalgebra::Vector3;

/// The seed of the effort estimate's sampled positions (fixed: records are deterministic).
const EFFORT_SEED: u64 = 0xeff;

/// The effort estimate of a design: each joint's largest |τ_i| for the reference envelope
/// over `count` sampled positions of `region` ([`needed_torque`] at a fixed seed).
pub fn effort_estimate(
    robot: &Robot,
    region: &Region,
    gravity: &Vector3<f64>,
    count: usize,
) -> Vec<f64> {
    let positions = region.sample_positions(count, EFFORT_SEED);
    needed_torque(robot, region, gravity, &positions)
}

/// Each joint's estimate `needed` ([`effort_estimate`]) against its URDF effort limit, with
/// the certified bound where the certificate has one.
pub fn effort_records(
    robot: &Robot,
    needed: &[f64],
    certified: Option<&EffortCheck>,
) -> Vec<EffortRecord> {
    robot
        .joints
        .iter()
        .zip(needed)
        .enumerate()
        .map(|(i, (j, &needed))| EffortRecord {
            joint: j.name.clone(),
            needed,
            limit: j.limits.effort,
            exceeds: j.limits.effort.is_some_and(|l| needed > l),
            certified: certified.map(|c| c.torque.certified[i]),
        })
        .collect()
}

/// The estimate of the largest |τ_i| the reference envelope needs, per joint.
pub fn needed_torque(
    robot: &Robot,
    region: &Region,
    gravity: &Vector3<f64>,
    positions: &[Vec<f64>],
) -> Vec<f64> {
    let (v, a) = (region.ref_qd_max(), region.ref_qdd_max());
    let mut worst = vec![0.0f64; robot.dof()];
    for q in positions {
        let m = rbd::mass_matrix(robot, q);
        let dm = rbd::mass_matrix_derivatives(robot, q);
        let g = rbd::gravity_torques(robot, q, gravity);
        for (w, t) in worst.iter_mut().zip(needed_at(&m, &dm, &g, v, a)) {
            *w = w.max(t);
        }
    }
    worst
}

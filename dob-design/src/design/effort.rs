//! The torque the controller needs for the reference envelope on R, against the URDF's
//! effort limits: a sampled estimate, reported as a warning, never part of the certificate.
//!
//! On the tracking manifold (z1 = z2 = 0, no disturbance) the control law (2) applies
//! τ = M(q)q̈d + C(q, q̇d)q̇d + G(q). Per joint i, with ‖q̇d‖ ≤ V and ‖q̈d‖ ≤ A,
//! |τ_i| ≤ ‖M_i,:‖₂·A + V²·ρ(Γ_i) + |G_i|, where (C(q, q̇)q̇)_i = q̇ᵀΓ_iq̇ and
//! Γ_i\[j\]\[k\] = ½(∂M_ij/∂q_k + ∂M_ik/∂q_j − ∂M_jk/∂q_i) is the symmetric Christoffel matrix of
//! joint i (so the quadratic term's extreme over the velocity ball is V² times its spectral
//! radius). The maximum over sampled positions is the estimate.

use super::record::EffortRecord;
use crate::rbd;
use crate::region::Region;
use crate::robot::Robot;
use nalgebra::{DMatrix, Vector3};

/// The seed of the effort estimate's sampled positions (fixed: records are deterministic).
const EFFORT_SEED: u64 = 0xeff;

/// Each joint's estimate against its URDF effort limit, from `count` sampled positions of
/// `region`.
pub fn effort_records(
    robot: &Robot,
    region: &Region,
    gravity: &Vector3<f64>,
    count: usize,
) -> Vec<EffortRecord> {
    let positions = region.sample_positions(count, EFFORT_SEED);
    robot
        .joints
        .iter()
        .zip(needed_torque(robot, region, gravity, &positions))
        .map(|(j, needed)| EffortRecord {
            joint: j.name.clone(),
            needed,
            limit: j.limits.effort,
            exceeds: j.limits.effort.is_some_and(|l| needed > l),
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
    let n = robot.dof();
    let (v, a) = (region.ref_qd_max(), region.ref_qdd_max());
    let mut worst = vec![0.0f64; n];
    for q in positions {
        let m = rbd::mass_matrix(robot, q);
        let dm = rbd::mass_matrix_derivatives(robot, q);
        let g = rbd::gravity_torques(robot, q, gravity);
        for (i, w) in worst.iter_mut().enumerate() {
            let gamma = DMatrix::from_fn(n, n, |j, k| {
                0.5 * (dm[k][(i, j)] + dm[j][(i, k)] - dm[i][(j, k)])
            });
            let gamma = (&gamma + gamma.transpose()) * 0.5;
            let e = gamma.symmetric_eigenvalues();
            let radius = e.max().abs().max(e.min().abs());
            let tau = m.row(i).norm() * a + v * v * radius + g[i].abs();
            *w = w.max(tau);
        }
    }
    worst
}

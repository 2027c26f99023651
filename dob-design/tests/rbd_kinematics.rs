//! The energies against forward kinematics written from the definitions, so the
//! frame conventions (body frame = origin ∘ motion(axis, x), URDF rpy origins, mimic maps) are
//! checked independently of the spatial algebra. With the identities of `rbd_identities.rs`
//! (q̇ᵀMq̇ = 2T, G = ∂V/∂q, C from ∂M, RNEA = Mq̈ + Cq̇ + G, ABA inverts RNEA) this pins every
//! algorithm to the robot as the model describes it.

mod common;

use common::{proptest_config, robot_and_state, Robot};
use dob_design::rbd;
use dob_design::robot::{Coord, JointKind};
use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;

/// Rodrigues' formula R = 1 + sin θ [k]× + (1 − cos θ) [k]×² for a unit axis k.
fn rodrigues(k: &Vector3<f64>, angle: f64) -> Matrix3<f64> {
    let kx = Matrix3::new(0.0, -k.z, k.y, k.z, 0.0, -k.x, -k.y, k.x, 0.0);
    Matrix3::identity() + kx * angle.sin() + kx * kx * (1.0 - angle.cos())
}

/// World rotation and centre of mass of every body, chaining parent ∘ origin ∘ joint motion.
fn centres_and_rotations(robot: &Robot, q: &[f64]) -> Vec<(Vector3<f64>, Matrix3<f64>)> {
    let mut world: Vec<(Matrix3<f64>, Vector3<f64>)> = Vec::new();
    for body in &robot.bodies {
        let x = match body.coord {
            Coord::Independent(i) => q[i],
            Coord::Mimic {
                master,
                multiplier,
                offset,
            } => multiplier * q[master] + offset,
        };
        let (rj, pj) = match body.kind {
            JointKind::Revolute { .. } => (rodrigues(&body.axis, x), Vector3::zeros()),
            JointKind::Prismatic => (Matrix3::identity(), body.axis * x),
        };
        let (ro, po) = (body.origin.rotation, body.origin.translation);
        let (r_local, p_local) = (ro * rj, ro * pj + po);
        world.push(match body.parent {
            Some(p) => (world[p].0 * r_local, world[p].0 * p_local + world[p].1),
            None => (r_local, p_local),
        });
    }
    world
        .iter()
        .zip(&robot.bodies)
        .map(|((r, p), b)| (r * b.inertia.com + p, *r))
        .collect()
}

proptest! {
    #![proptest_config(proptest_config(256))]

    /// V = −Σ m_i gᵀ c_i with the centres of mass from the chained poses.
    #[test]
    fn potential_energy_matches_forward_kinematics((robot, s) in robot_and_state(10, 3)) {
        let g = Vector3::new(0.5, 1.3, -9.81);
        let expected: f64 = centres_and_rotations(&robot, &s.q)
            .iter()
            .zip(&robot.bodies)
            .map(|((c, _), b)| -b.inertia.mass * g.dot(c))
            .sum();
        let got = rbd::potential_energy(&robot, &s.q, &g);
        let scale = robot.moving_mass() * g.norm();
        prop_assert!((got - expected).abs() <= 1e-12 * scale, "V {got} vs {expected}");
    }

    /// T = Σ ½ m_i |ċ_i|² + ½ ω_iᵀ R_i I_i R_iᵀ ω_i, with ċ_i and [ω_i]× = Ṙ_i R_iᵀ by central
    /// differences of the poses along q̇ (step 1e-5: error ≈ 1e-10 of the velocities squared).
    #[test]
    fn kinetic_energy_matches_forward_kinematics((robot, s) in robot_and_state(10, 3)) {
        let h = 1e-5;
        let at = |sign: f64| {
            let q: Vec<f64> = s.q.iter().zip(&s.qd).map(|(q, v)| q + sign * h * v).collect();
            centres_and_rotations(&robot, &q)
        };
        let (plus, minus, now) = (at(1.0), at(-1.0), centres_and_rotations(&robot, &s.q));
        let mut expected = 0.0;
        for (i, b) in robot.bodies.iter().enumerate() {
            let cdot = (plus[i].0 - minus[i].0) / (2.0 * h);
            let w = (plus[i].1 - minus[i].1) / (2.0 * h) * now[i].1.transpose();
            let omega = Vector3::new(w[(2, 1)], w[(0, 2)], w[(1, 0)]);
            let inertia = now[i].1 * b.inertia.inertia_com * now[i].1.transpose();
            expected += 0.5 * b.inertia.mass * cdot.norm_squared() + 0.5 * omega.dot(&(inertia * omega));
        }
        let got = rbd::kinetic_energy(&robot, &s.q, &s.qd);
        prop_assert!((got - expected).abs() <= 1e-8 * expected.abs().max(1e-3), "T {got} vs {expected}");
    }
}

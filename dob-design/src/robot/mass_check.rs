//! Does every coordinate move some mass? (Otherwise M is singular.)
//!
//! The kinetic energy of unit motion of coordinate i at q = 0 is the diagonal entry M_ii / 2.
//! It is computed here directly from the joint axes in 3D, independently of the dynamics
//! modules, and compared with the robot's scale.

use nalgebra::{Matrix3, Vector3};

use super::inertia::joint_motion;
use super::model::{Coord, Pose, Robot};

/// M_ii below this fraction of the robot's scale counts as zero (roughly 10⁴ rounding errors).
const RELATIVE_THRESHOLD: f64 = 1e-12;

/// The first coordinate (index into `robot.joints`) that moves no mass, if any.
pub(super) fn first_massless_coordinate(robot: &Robot) -> Option<usize> {
    let positions = robot.body_positions(&vec![0.0; robot.dof()]);
    let mut world: Vec<Pose> = Vec::with_capacity(robot.bodies.len());
    for (body, &x) in robot.bodies.iter().zip(&positions) {
        let parent = body
            .parent
            .map_or_else(Pose::identity, |p| world[p].clone());
        world.push(
            parent
                .compose(&body.origin)
                .compose(&joint_motion(body.kind, &body.axis, x)),
        );
    }
    // Centres of mass and rotational inertias in the base frame.
    let coms: Vec<Vector3<f64>> = world
        .iter()
        .zip(&robot.bodies)
        .map(|(w, b)| w.rotation * b.inertia.com + w.translation)
        .collect();
    let inertias: Vec<Matrix3<f64>> = world
        .iter()
        .zip(&robot.bodies)
        .map(|(w, b)| w.rotation * b.inertia.inertia_com * w.rotation.transpose())
        .collect();
    // Scales of M_ii: Σ m L² + tr I for rotations, Σ m for translations, with L the reach.
    let reach = world
        .iter()
        .map(|w| w.translation.norm())
        .chain(coms.iter().map(|c| c.norm()))
        .fold(0.0_f64, f64::max);
    let mass = robot.moving_mass();
    let rotation_scale = mass * reach * reach + inertias.iter().map(|i| i.trace()).sum::<f64>();

    (0..robot.dof()).find(|&i| {
        // Rate of each body joint per unit rate of coordinate i (the column S e_i).
        let rates: Vec<f64> = robot
            .bodies
            .iter()
            .map(|b| match b.coord {
                Coord::Independent(c) if c == i => 1.0,
                Coord::Mimic {
                    master, multiplier, ..
                } if master == i => multiplier,
                _ => 0.0,
            })
            .collect();
        let mut twice_energy = 0.0;
        for k in 0..robot.bodies.len() {
            let (mut omega, mut velocity) = (Vector3::zeros(), Vector3::zeros());
            let mut a = Some(k);
            while let Some(j) = a {
                let body = &robot.bodies[j];
                let axis = world[j].rotation * body.axis * rates[j];
                if body.kind.is_revolute() {
                    omega += axis;
                    velocity += axis.cross(&(coms[k] - world[j].translation));
                } else {
                    velocity += axis;
                }
                a = body.parent;
            }
            twice_energy += robot.bodies[k].inertia.mass * velocity.norm_squared()
                + omega.dot(&(inertias[k] * omega));
        }
        let scale = if robot.joints[i].kind.is_revolute() {
            rotation_scale
        } else {
            mass
        };
        twice_energy <= RELATIVE_THRESHOLD * scale
    })
}

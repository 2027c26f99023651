//! Kinetic and potential energy (the conserved total of an unactuated robot).

use nalgebra::Vector3;

use super::check_lengths;
use super::kinematics::Tree;
use crate::robot::Robot;

/// T = ½ Σ_i v_iᵀ I_i v_i = ½ q̇ᵀ M q̇. Slices of length `robot.dof()`.
pub fn kinetic_energy(robot: &Robot, q: &[f64], qd: &[f64]) -> f64 {
    check_lengths(robot, &[("q", q.len()), ("qd", qd.len())]);
    let tree = Tree::new(robot, &robot.body_positions(q));
    let v = tree.velocities(&robot.body_velocities(qd));
    tree.inertia
        .iter()
        .zip(&v)
        .map(|(inertia, vi)| inertia.kinetic_energy(vi))
        .sum()
}

/// V = −Σ_i m_i gᵀ c_i (c_i the centre of mass of body i in the base frame), zero at the base
/// origin; G = ∂V/∂q. `q` of length `robot.dof()`.
pub fn potential_energy(robot: &Robot, q: &[f64], gravity: &Vector3<f64>) -> f64 {
    check_lengths(robot, &[("q", q.len())]);
    let tree = Tree::new(robot, &robot.body_positions(q));
    tree.world_poses()
        .iter()
        .zip(&tree.inertia)
        .map(|(w, inertia)| -gravity.dot(&w.act_inertia(inertia).first_moment))
        .sum()
}

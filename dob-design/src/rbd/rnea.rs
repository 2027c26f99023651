//! Recursive Newton–Euler algorithm: inverse dynamics τ = M q̈ + C q̇ + G (Featherstone §5.3).

use nalgebra::{DVector, Vector3};

use super::check_lengths;
use super::kinematics::Tree;
use crate::robot::Robot;
use crate::spatial::{Force, Motion};

/// The joint forces τ = M(q) q̈ + C(q, q̇) q̇ + G(q) that produce accelerations `qdd` at state
/// (`q`, `qd`) under `gravity`. Slices of length `robot.dof()`.
pub fn inverse_dynamics(
    robot: &Robot,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    gravity: &Vector3<f64>,
) -> DVector<f64> {
    check_lengths(
        robot,
        &[("q", q.len()), ("qd", qd.len()), ("qdd", qdd.len())],
    );
    let tree = Tree::new(robot, &robot.body_positions(q));
    let tau = rnea(
        &tree,
        &robot.body_velocities(qd),
        &robot.body_velocities(qdd),
        gravity,
    );
    DVector::from_vec(robot.reduce_forces(&tau))
}

/// The gravity torques G(q) (RNEA at rest). `q` of length `robot.dof()`.
pub fn gravity_torques(robot: &Robot, q: &[f64], gravity: &Vector3<f64>) -> DVector<f64> {
    check_lengths(robot, &[("q", q.len())]);
    let tree = Tree::new(robot, &robot.body_positions(q));
    let rest = vec![0.0; tree.len()];
    DVector::from_vec(robot.reduce_forces(&rnea(&tree, &rest, &rest, gravity)))
}

/// RNEA in body coordinates. Gravity enters as a base acceleration a_0 = (0; −g), which makes
/// every body feel it without a separate gravity term.
pub(crate) fn rnea(tree: &Tree, xd: &[f64], xdd: &[f64], gravity: &Vector3<f64>) -> Vec<f64> {
    let n = tree.len();
    let base_acceleration = Motion::new(Vector3::zeros(), -gravity);
    let v = tree.velocities(xd);
    let mut a: Vec<Motion> = Vec::with_capacity(n);
    let mut f: Vec<Force> = Vec::with_capacity(n);
    for i in 0..n {
        let from_parent = tree.to_parent[i].inv_act_motion(match tree.parent[i] {
            Some(p) => &a[p],
            None => &base_acceleration,
        });
        let s = tree.subspace[i];
        let ai = from_parent + s * xdd[i] + v[i].cross(&(s * xd[i]));
        let inertia = &tree.inertia[i];
        f.push(inertia.momentum(&ai) + v[i].cross_force(&inertia.momentum(&v[i])));
        a.push(ai);
    }
    let mut tau = vec![0.0; n];
    for i in (0..n).rev() {
        tau[i] = tree.subspace[i].dot(&f[i]);
        if let Some(p) = tree.parent[i] {
            let fp = tree.to_parent[i].act_force(&f[i]);
            f[p] += fp;
        }
    }
    tau
}

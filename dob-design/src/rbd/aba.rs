//! Articulated-body algorithm: forward dynamics q̈ = M⁻¹ (τ − C q̇ − G) (Featherstone §7.3).

use nalgebra::{DVector, Matrix6, Vector3, Vector6};

use super::kinematics::Tree;
use super::rnea::rnea;
use super::{check_lengths, crba::crba, has_mimic, reduce_matrix, selection_matrix};
use crate::robot::Robot;
use crate::spatial::{Force, Motion};

/// The accelerations q̈ produced by joint forces `tau` at state (`q`, `qd`) under `gravity`.
/// Slices of length `robot.dof()`.
///
/// Without mimic bodies this is a true articulated-body pass, O(n). ABA cannot express the
/// mimic constraint, so for robots with mimic bodies it solves M q̈ = τ − (C q̇ + G) instead,
/// with M from CRBA and C q̇ + G from RNEA, by Cholesky factorisation. A numerically singular
/// M (excluded by the [`Robot`] invariants) gives non-finite entries, never a panic.
pub fn forward_dynamics(
    robot: &Robot,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    gravity: &Vector3<f64>,
) -> DVector<f64> {
    check_lengths(
        robot,
        &[("q", q.len()), ("qd", qd.len()), ("tau", tau.len())],
    );
    let tree = Tree::new(robot, &robot.body_positions(q));
    let xd = robot.body_velocities(qd);
    if has_mimic(robot) {
        let s = selection_matrix(robot);
        let m = reduce_matrix(&s, &crba(&tree));
        let bias = robot.reduce_forces(&rnea(&tree, &xd, &vec![0.0; tree.len()], gravity));
        let rhs = DVector::from_iterator(robot.dof(), tau.iter().zip(&bias).map(|(t, b)| t - b));
        match m.cholesky() {
            Some(chol) => chol.solve(&rhs),
            None => DVector::from_element(robot.dof(), f64::NAN),
        }
    } else {
        // Without mimic bodies S is a permutation, so S⁻¹ = Sᵀ: τ_body = S τ, q̈ = Sᵀ ẍ.
        let xdd = aba(&tree, &xd, &robot.body_velocities(tau), gravity);
        DVector::from_vec(robot.reduce_forces(&xdd))
    }
}

/// ABA in body coordinates, gravity as the base acceleration (0; −g).
fn aba(tree: &Tree, xd: &[f64], tau: &[f64], gravity: &Vector3<f64>) -> Vec<f64> {
    let n = tree.len();
    let v = tree.velocities(xd);
    let s: Vec<Vector6<f64>> = tree.subspace.iter().map(|s| s.to_vector()).collect();
    // Velocity-product accelerations c_i, articulated inertias I^A_i and bias forces p^A_i.
    let c: Vec<Motion> = (0..n)
        .map(|i| v[i].cross(&(tree.subspace[i] * xd[i])))
        .collect();
    let mut ia: Vec<Matrix6<f64>> = tree.inertia.iter().map(|i| i.to_matrix()).collect();
    let mut pa: Vec<Force> = (0..n)
        .map(|i| v[i].cross_force(&tree.inertia[i].momentum(&v[i])))
        .collect();
    let mut u_vec = vec![Vector6::zeros(); n];
    let mut d = vec![0.0; n];
    let mut u = vec![0.0; n];
    for i in (0..n).rev() {
        u_vec[i] = ia[i] * s[i];
        d[i] = s[i].dot(&u_vec[i]);
        u[i] = tau[i] - s[i].dot(&pa[i].to_vector());
        if let Some(p) = tree.parent[i] {
            let ia_joint = ia[i] - u_vec[i] * u_vec[i].transpose() / d[i];
            let pa_joint =
                pa[i].to_vector() + ia_joint * c[i].to_vector() + u_vec[i] * (u[i] / d[i]);
            ia[p] += tree.to_parent[i].act_inertia_matrix(&ia_joint);
            let to_parent = tree.to_parent[i].act_force(&Force::from_vector(&pa_joint));
            pa[p] += to_parent;
        }
    }
    let base_acceleration = Motion::new(Vector3::zeros(), -gravity);
    let mut a: Vec<Motion> = Vec::with_capacity(n);
    let mut xdd = vec![0.0; n];
    for i in 0..n {
        let ai = tree.to_parent[i].inv_act_motion(match tree.parent[i] {
            Some(p) => &a[p],
            None => &base_acceleration,
        }) + c[i];
        xdd[i] = (u[i] - u_vec[i].dot(&ai.to_vector())) / d[i];
        a.push(ai + tree.subspace[i] * xdd[i]);
    }
    xdd
}

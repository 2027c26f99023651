//! Composite-rigid-body algorithm: the joint-space inertia matrix M(q) (Featherstone §6.2).

use nalgebra::DMatrix;

use super::kinematics::Tree;
use super::{check_lengths, reduce_matrix, selection_matrix};
use crate::robot::Robot;
use crate::spatial::SpatialInertia;

/// The mass matrix M(q), symmetric positive definite. `q` of length `robot.dof()`.
pub fn mass_matrix(robot: &Robot, q: &[f64]) -> DMatrix<f64> {
    check_lengths(robot, &[("q", q.len())]);
    let tree = Tree::new(robot, &robot.body_positions(q));
    reduce_matrix(&selection_matrix(robot), &crba(&tree))
}

/// CRBA in body coordinates: M_ij = s_iᵀ ᶦX*_j I^C_j s_j for i an ancestor-or-self of j,
/// I^C_j the composite inertia of the subtree rooted at j; zero for unrelated bodies.
pub(crate) fn crba(tree: &Tree) -> DMatrix<f64> {
    let n = tree.len();
    let mut composite: Vec<SpatialInertia> = tree.inertia.clone();
    for i in (0..n).rev() {
        if let Some(p) = tree.parent[i] {
            let in_parent = tree.to_parent[i].act_inertia(&composite[i]);
            composite[p] += in_parent;
        }
    }
    let mut m = DMatrix::zeros(n, n);
    for j in 0..n {
        let mut f = composite[j].momentum(&tree.subspace[j]);
        m[(j, j)] = tree.subspace[j].dot(&f);
        let mut i = j;
        while let Some(p) = tree.parent[i] {
            f = tree.to_parent[i].act_force(&f);
            i = p;
            m[(i, j)] = tree.subspace[i].dot(&f);
            m[(j, i)] = m[(i, j)];
        }
    }
    m
}

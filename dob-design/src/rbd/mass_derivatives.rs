//! The exact partial derivatives ∂M/∂q_k, by differentiating CRBA analytically in the base frame.
//!
//! In the base frame, with S_i the motion subspace of joint i and I^C_j the composite inertia of
//! the subtree of j, CRBA reads M_ij = S_iᵀ I^C_i S_j for j ⪯ i (j an ancestor-or-self of i).
//! Moving joint k moves every body of its subtree with the twist S_k, hence
//! * ∂S_i/∂q_k = S_k × S_i for k ⪯ i, else 0;
//! * ∂I_l/∂q_k = S_k ×* I_l − I_l S_k× for k ⪯ l, else 0; summed over the subtree of j this is
//!   S_k ×* I^C_j − I^C_j S_k× for k ⪯ j and B_k = S_k ×* I^C_k − I^C_k S_k× for j ≺ k.
//!
//! With (S_k×)ᵀ = −S_k×*, the product rule gives, for j ⪯ i:
//! * k ⪯ j: ∂M_ij/∂q_k = 0 (the whole pair moves rigidly);
//! * j ≺ k ⪯ i: ∂M_ij/∂q_k = −S_iᵀ I^C_i (S_k × S_j);
//! * i ≺ k: ∂M_ij/∂q_k = S_iᵀ B_k S_j;
//! * otherwise 0.

use nalgebra::{DMatrix, Matrix6, Vector6};

use super::kinematics::Tree;
use super::{check_lengths, reduce_matrix, selection_matrix};
use crate::robot::Robot;
use crate::spatial::SpatialInertia;

/// Ṁ(q, q̇) = Σ_k ∂M/∂q_k q̇_k from [`mass_matrix_derivatives`]; `q`, `qd` of length
/// `robot.dof()`.
pub fn mass_matrix_rate(robot: &Robot, q: &[f64], qd: &[f64]) -> DMatrix<f64> {
    check_lengths(robot, &[("qd", qd.len())]);
    let n = robot.dof();
    mass_matrix_derivatives(robot, q)
        .iter()
        .zip(qd)
        .fold(DMatrix::zeros(n, n), |acc, (d, v)| acc + d * *v)
}

/// The exact ∂M/∂q_k for k = 0..n (element k is the n×n matrix ∂M/∂q_k), analytic to rounding.
/// `q` of length `robot.dof()`.
pub fn mass_matrix_derivatives(robot: &Robot, q: &[f64]) -> Vec<DMatrix<f64>> {
    check_lengths(robot, &[("q", q.len())]);
    let tree = Tree::new(robot, &robot.body_positions(q));
    let body = body_mass_derivatives(&tree);
    let s = selection_matrix(robot);
    (0..robot.dof())
        .map(|k| {
            let mut d = DMatrix::zeros(robot.dof(), robot.dof());
            for (b, db) in body.iter().enumerate() {
                if s[(b, k)] != 0.0 {
                    d += reduce_matrix(&s, db) * s[(b, k)];
                }
            }
            d
        })
        .collect()
}

/// ∂M_body/∂x_k in body coordinates, by the case analysis of the module documentation.
fn body_mass_derivatives(tree: &Tree) -> Vec<DMatrix<f64>> {
    let n = tree.len();
    let world = tree.world_poses();
    let axes: Vec<_> = (0..n)
        .map(|i| world[i].act_motion(&tree.subspace[i]))
        .collect();
    let mut composite: Vec<SpatialInertia> = (0..n)
        .map(|i| world[i].act_inertia(&tree.inertia[i]))
        .collect();
    for i in (0..n).rev() {
        if let Some(p) = tree.parent[i] {
            let child = composite[i];
            composite[p] += child;
        }
    }
    let composite: Vec<Matrix6<f64>> = composite.iter().map(|c| c.to_matrix()).collect();
    let sv: Vec<Vector6<f64>> = axes.iter().map(|s| s.to_vector()).collect();
    let b: Vec<Matrix6<f64>> = (0..n)
        .map(|k| {
            axes[k].cross_force_matrix() * composite[k] - composite[k] * axes[k].cross_matrix()
        })
        .collect();
    let anc = tree.ancestor_or_self();
    let mut d = vec![DMatrix::zeros(n, n); n];
    for i in 0..n {
        for j in (0..=i).filter(|&j| anc[j][i]) {
            for k in 0..n {
                let value = if anc[k][i] && !anc[k][j] {
                    // j ≺ k ⪯ i
                    -sv[i].dot(&(composite[i] * axes[k].cross(&axes[j]).to_vector()))
                } else if anc[i][k] && k != i {
                    // i ≺ k
                    sv[i].dot(&(b[k] * sv[j]))
                } else {
                    // k ⪯ j (the pair moves rigidly) or k off the path of i: zero
                    continue;
                };
                d[k][(i, j)] = value;
                d[k][(j, i)] = value;
            }
        }
    }
    d
}

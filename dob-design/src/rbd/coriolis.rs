//! The Coriolis/centrifugal matrix C(q, q̇) from Christoffel symbols of the exact ∂M/∂q.

use nalgebra::DMatrix;

use super::check_lengths;
use super::mass_derivatives::mass_matrix_derivatives;
use crate::robot::Robot;

/// The Christoffel Coriolis matrix of controller.md eq. (1),
/// C_kj = Σ_i ½ (∂M_kj/∂q_i + ∂M_ki/∂q_j − ∂M_ij/∂q_k) q̇_i, so that Ṁ − 2C is skew-symmetric.
/// Built from the analytic [`mass_matrix_derivatives`] in the independent coordinates; for
/// mimic robots this equals Sᵀ C_body S because S is constant. Slices of length `robot.dof()`.
pub fn coriolis_matrix(robot: &Robot, q: &[f64], qd: &[f64]) -> DMatrix<f64> {
    check_lengths(robot, &[("q", q.len()), ("qd", qd.len())]);
    christoffel(&mass_matrix_derivatives(robot, q), qd)
}

/// The Christoffel symbol of the first kind Γ_kij = ½ (∂M_kj/∂q_i + ∂M_ki/∂q_j − ∂M_ij/∂q_k)
/// from the partial derivatives `dm[i]` = ∂M/∂q_i: C_kj = Σ_i Γ_kij q̇_i, and Γ_k is the
/// quadratic form of the velocity products in coordinate k, (C q̇)_k = q̇ᵀ Γ_k q̇. The one copy
/// of this contraction, used by C here, the sampled estimate of CM and the envelope torque.
pub fn christoffel_symbol(dm: &[DMatrix<f64>], k: usize, i: usize, j: usize) -> f64 {
    0.5 * (dm[i][(k, j)] + dm[j][(k, i)] - dm[k][(i, j)])
}

/// C from the partial derivatives `dm[i]` = ∂M/∂q_i and the velocity `qd`.
fn christoffel(dm: &[DMatrix<f64>], qd: &[f64]) -> DMatrix<f64> {
    let n = qd.len();
    DMatrix::from_fn(n, n, |k, j| {
        (0..n)
            .map(|i| christoffel_symbol(dm, k, i, j) * qd[i])
            .sum()
    })
}

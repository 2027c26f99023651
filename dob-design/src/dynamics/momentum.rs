//! The generalised momentum p = M(q) q̇ and Cᵀ(q, q̇) q̇ = ∂T/∂q of the momentum structure
//! (controller.md §6c, eq. (7)), each in two ways: from the closed-form M ([`by_mass`]), or
//! by one velocity pass and one momentum pass over the tree ([`by_pass`]).
//!
//! From M: p = M q̇ row by row, and T = Σ_i q̇_i (½ M_ii q̇_i + Σ_{j<i} M_ij q̇_j) over the lower
//! triangle (each distinct entry once), differentiated symbolically by each q_k (forward
//! mode: the partials of M's shared subexpressions are shared by all k).
//!
//! By the passes: with v_b the spatial velocity of body b and h_b = I_b v_b its spatial
//! momentum, T = ½ Σ_b v_bᵀ h_b and p = ∂T/∂q̇. Since ∂v_b/∂q̇_i = S_i for every
//! ancestor-or-self i of b, p_i = S_iᵀ H_i with H_i = Σ_{b ⪰ i} h_b the momentum of the
//! subtree of i. For ∂T/∂q, in the base frame: moving joint i moves its subtree with the
//! twist S_i, so for b ⪰ i (λ(i) the parent of i)
//!
//! ```text
//! ∂v_b/∂q_i = Σ_{i ⪯ j ⪯ b} (S_i × S_j) q̇_j = S_i × (v_b − v_λ(i)),
//! ∂I_b/∂q_i = S_i ×* I_b − I_b S_i×,
//! ```
//!
//! and, with (S_i×)ᵀ = −S_i×*, ∂(½ v_bᵀ I_b v_b)/∂q_i = h_bᵀ (S_i × (v_b − v_λ(i)))
//! − h_bᵀ (S_i × v_b) = −h_bᵀ (S_i × v_λ(i)). Summed over the subtree, with S_i × S_i = 0,
//!
//! ```text
//! (Cᵀ q̇)_i = ∂T/∂q_i = −H_iᵀ (S_i × v_i) = H_iᵀ (v_i × S_i),
//! ```
//!
//! a dot product in any frame; in body i's own frame S_i is the constant joint axis, so
//! v_i × S_i costs no multiplication for a coordinate axis. The passes are the velocity half
//! of the Newton–Euler pass of module `rnea` with momenta in place of forces: no
//! accelerations, no products of velocities. Mimic bodies need only the final projection Sᵀ,
//! because the body coordinates are q_body = S q + c with a constant S (so
//! ∂T/∂q = Sᵀ ∂T/∂q_body and p = Sᵀ p_body).

use super::algebra::{Force, Motion};
use super::kinematics::TreeModel;
use super::symbols::Q;
use crate::expr::{Graph, Id};

/// p and Cᵀ q̇ by one method, per independent coordinate, for the velocities `qd`.
pub struct Momenta {
    pub momentum: Vec<Id>,
    pub coriolis_transpose: Vec<Id>,
}

/// p = M q̇ and Cᵀ q̇ = ∂(½ q̇ᵀ M q̇)/∂q from the closed-form `mass` (both triangles).
pub fn by_mass(g: &mut Graph, mass: &[Vec<Id>], qd: &[Id]) -> Momenta {
    let n = qd.len();
    g.push_section("p = M q̇");
    let momentum = (0..n).map(|i| g.dot(&mass[i], qd)).collect();
    g.pop_section();
    g.push_section("T = ½ q̇ᵀ M q̇ and Cᵀq̇ = ∂T/∂q");
    let half = g.constant(0.5);
    let rows: Vec<Id> = (0..n)
        .map(|i| {
            let diagonal = g.mul(half, mass[i][i]);
            let diagonal = g.mul(diagonal, qd[i]);
            let below = g.dot(&mass[i][..i], &qd[..i]);
            let row = g.add(diagonal, below);
            g.mul(qd[i], row)
        })
        .collect();
    let energy = g.sum(&rows);
    let coriolis_transpose = (0..n).map(|k| g.derivative(energy, Q.at(k))).collect();
    g.pop_section();
    Momenta {
        momentum,
        coriolis_transpose,
    }
}

/// p = M q̇ and Cᵀ q̇ = ∂T/∂q by the passes of the module documentation.
pub fn by_pass(g: &mut Graph, tree: &TreeModel, qd: &[Id]) -> Momenta {
    let rates = tree.body_rates(g, &|k| qd[k]);
    let n = tree.bodies.len();
    let mut v: Vec<Motion> = Vec::with_capacity(n);
    let mut h: Vec<Force> = Vec::with_capacity(n);
    for (i, body) in tree.bodies.iter().enumerate() {
        g.push_section(format!(
            "velocity pass, link `{}`: v and h = I v",
            body.link
        ));
        let s = tree.subspace(g, i);
        let joint = s.scale(g, rates[i]);
        let vi = match body.parent {
            Some(p) => body.transform.apply_motion(g, &v[p]).add(g, &joint),
            None => joint,
        };
        h.push(body.inertia.apply(g, &vi));
        v.push(vi);
        g.pop_section();
    }
    let mut momentum = vec![g.zero(); n];
    let mut coriolis_transpose = vec![g.zero(); n];
    for i in (0..n).rev() {
        g.push_section(format!(
            "momentum pass, joint `{}`: p_i, (Cᵀq̇)_i and the subtree's momentum",
            tree.bodies[i].joint
        ));
        let s = tree.subspace(g, i);
        momentum[i] = s.dot_force(g, &h[i]);
        let v_cross_s = v[i].cross_motion(g, &s);
        coriolis_transpose[i] = v_cross_s.dot_force(g, &h[i]);
        if let Some(p) = tree.bodies[i].parent {
            let back = tree.bodies[i].transform.apply_force_back(g, &h[i]);
            h[p] = h[p].add(g, &back);
        }
        g.pop_section();
    }
    Momenta {
        momentum: tree.reduce(g, &momentum),
        coriolis_transpose: tree.reduce(g, &coriolis_transpose),
    }
}

//! The model acceleration â of controller.md eq. (3) by the articulated-body algorithm traced
//! through the graph (Featherstone RBDA §7.3), the alternative to the LᵀDL solve of
//! [`super::accel`]:
//!
//! 1. from the root: v_i = X_i v_λ + S_i q̇_i, c_i = v_i × S_i q̇_i, p^A_i = v_i ×* I_i v_i;
//! 2. from the leaves: U = I^A S, D = Sᵀ U (one division 1/D per joint), u = τ_i − Sᵀ p^A,
//!    I^a = I^A − U D⁻¹ Uᵀ and p^a = p^A + I^a c + U D⁻¹ u, added to the parent through
//!    the transform;
//! 3. from the root with a_0 = (0, −g): a' = X a_λ + c, q̈ = D⁻¹ u − (U D⁻¹)ᵀ a', a = a' + S q̈.
//!
//! Articulated inertias are general symmetric 6×6 ([`ArticulatedInertia`]). Two exact identities
//! the graph cannot see are imposed where a joint's subspace S is a coordinate direction
//! (snapped URDF axes usually are): I^a S = 0 (a zero row and column of I^a) and
//! Sᵀ p^a = τ_i. ABA cannot express the mimic constraint, so for robots with mimic bodies
//! there is no articulated-body form.

use super::algebra::{ArticulatedInertia, Force, Motion, Vec3};
use super::kinematics::TreeModel;
use crate::expr::{Graph, Id};
use crate::robot::Coord;

/// q̈ per independent coordinate for joint velocities `qd` and applied joint forces `applied`
/// (both per independent coordinate) under `gravity` (base frame); `None` when the tree has
/// mimic bodies.
pub fn accelerations(
    g: &mut Graph,
    tree: &TreeModel,
    qd: &[Id],
    applied: &[Id],
    gravity: &Vec3,
) -> Option<Vec<Id>> {
    let coords: Vec<usize> = tree
        .bodies
        .iter()
        .map(|b| match b.coord {
            Coord::Independent(k) => Some(k),
            Coord::Mimic { .. } => None,
        })
        .collect::<Option<_>>()?;
    let n = coords.len();
    let base_v = Motion::zero(g);
    let mut v: Vec<Motion> = Vec::with_capacity(n);
    let mut c: Vec<Motion> = Vec::with_capacity(n);
    let mut inertia: Vec<ArticulatedInertia> = Vec::with_capacity(n);
    let mut bias: Vec<Force> = Vec::with_capacity(n);
    for (i, body) in tree.bodies.iter().enumerate() {
        g.push_section(format!("pass 1, link `{}`: v, c and p^A", body.link));
        let parent_v = body.parent.map_or(base_v, |p| v[p]);
        let s_qd = tree.subspace(g, i).scale(g, qd[coords[i]]);
        let vi = body.transform.apply_motion(g, &parent_v).add(g, &s_qd);
        c.push(vi.cross_motion(g, &s_qd));
        let momentum = body.inertia.apply(g, &vi);
        bias.push(vi.cross_force(g, &momentum));
        inertia.push(ArticulatedInertia::from_rigid(g, &body.inertia));
        v.push(vi);
        g.pop_section();
    }
    // Per body: U D⁻¹ and D⁻¹ u, all that pass 3 needs.
    let zero = g.zero();
    let mut w = vec![Force::zero(g); n];
    let mut u_d = vec![zero; n];
    for i in (0..n).rev() {
        g.push_section(format!(
            "pass 2, joint `{}`: U, D⁻¹, u, and I^a, p^a on its parent",
            tree.bodies[i].joint
        ));
        let s = tree.subspace(g, i);
        let big_u = inertia[i].apply(g, &s);
        let d = s.dot_force(g, &big_u);
        let one = g.one();
        let inv_d = g.div(one, d);
        let s_bias = s.dot_force(g, &bias[i]);
        let u = g.sub(applied[coords[i]], s_bias);
        w[i] = big_u.scale(g, inv_d);
        u_d[i] = g.mul(inv_d, u);
        if let Some(p) = tree.bodies[i].parent {
            let x = &tree.bodies[i].transform;
            let mut joint_inertia = inertia[i].sub_outer(g, &w[i], &big_u);
            let axis = coordinate_axis(g, &s);
            if let Some((k, _)) = axis {
                joint_inertia = joint_inertia.without_coordinate(g, k);
            }
            let ic = joint_inertia.apply(g, &c[i]);
            let uu = big_u.scale(g, u_d[i]);
            let mut joint_bias = bias[i].add(g, &ic).add(g, &uu);
            // Sᵀ p^a = Sᵀ p^A + Sᵀ I^a c + u = τ_i exactly.
            if let Some((k, sign)) = axis {
                let tau = g.mul(sign, applied[coords[i]]);
                if k < 3 {
                    joint_bias.ang[k] = tau;
                } else {
                    joint_bias.lin[k - 3] = tau;
                }
            }
            let moved = x.articulated_back(g, &joint_inertia);
            inertia[p] = inertia[p].add(g, &moved);
            let moved = x.apply_force_back(g, &joint_bias);
            bias[p] = bias[p].add(g, &moved);
        }
        g.pop_section();
    }
    let base_a = Motion {
        ang: base_v.ang,
        lin: gravity.map(|x| g.neg(x)),
    };
    let mut a: Vec<Motion> = Vec::with_capacity(n);
    let mut qdd = vec![zero; n];
    for (i, body) in tree.bodies.iter().enumerate() {
        g.push_section(format!("pass 3, joint `{}`: q̈ and a", body.joint));
        let parent_a = body.parent.map_or(base_a, |p| a[p]);
        let a_prime = body.transform.apply_motion(g, &parent_a).add(g, &c[i]);
        let wa = a_prime.dot_force(g, &w[i]);
        qdd[coords[i]] = g.sub(u_d[i], wa);
        let s_qdd = tree.subspace(g, i).scale(g, qdd[coords[i]]);
        a.push(a_prime.add(g, &s_qdd));
        g.pop_section();
    }
    Some(qdd)
}

/// `Some((k, s_k))` when the motion subspace `s` has the single non-zero component k
/// (0–2 angular, 3–5 linear), necessarily ±1 for a unit axis.
fn coordinate_axis(g: &Graph, s: &Motion) -> Option<(usize, Id)> {
    let mut nonzero = s
        .ang
        .iter()
        .chain(&s.lin)
        .enumerate()
        .filter(|(_, &x)| !g.is_zero(x));
    match (nonzero.next(), nonzero.next()) {
        (Some((k, &x)), None) => Some((k, x)),
        _ => None,
    }
}

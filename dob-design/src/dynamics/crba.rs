//! The joint-space inertia matrix M(q) by the composite-rigid-body algorithm traced through
//! the graph: composite inertias accumulate from the leaves, then each column is
//! the composite inertia's force for unit joint speed, carried up the path to the base.
//! Only one triangle is built; the other is the same nodes.

use super::kinematics::TreeModel;
use crate::expr::{Graph, Id};

/// M in the independent coordinates, as a full symmetric matrix of node ids.
pub fn mass_matrix(g: &mut Graph, tree: &TreeModel) -> Vec<Vec<Id>> {
    let n = tree.bodies.len();
    let mut composite: Vec<_> = tree.bodies.iter().map(|b| b.inertia).collect();
    for i in (0..n).rev() {
        if let Some(p) = tree.bodies[i].parent {
            g.push_section(format!(
                "the composite inertia of link `{}` in its parent's frame",
                tree.bodies[i].link
            ));
            let moved = tree.bodies[i].transform.inertia_back(g, &composite[i]);
            composite[p] = composite[p].add(g, &moved);
            g.pop_section();
        }
    }
    // Body-coordinate M: entries only between a body and its ancestors.
    let mut body_m = vec![vec![g.zero(); n]; n];
    for i in 0..n {
        g.push_section(format!("the column of joint `{}`", tree.bodies[i].joint));
        let s = tree.subspace(g, i);
        let mut force = composite[i].apply(g, &s);
        body_m[i][i] = s.dot_force(g, &force);
        let mut j = i;
        while let Some(p) = tree.bodies[j].parent {
            force = tree.bodies[j].transform.apply_force_back(g, &force);
            j = p;
            let sj = tree.subspace(g, j);
            body_m[i][j] = sj.dot_force(g, &force);
            body_m[j][i] = body_m[i][j];
        }
        g.pop_section();
    }
    reduce_matrix(g, tree, &body_m)
}

/// `Sᵀ A S` for the constant mimic map S (the identity when the robot has no mimic joints).
fn reduce_matrix(g: &mut Graph, tree: &TreeModel, body_m: &[Vec<Id>]) -> Vec<Vec<Id>> {
    let dof = tree.dof;
    let mut lower: Vec<Vec<Id>> = Vec::with_capacity(dof);
    for a in 0..dof {
        let row = (0..=a)
            .map(|b| {
                let mut terms = Vec::new();
                for (i, body_row) in body_m.iter().enumerate() {
                    let sa = tree.coupling(i, a);
                    if sa == 0.0 {
                        continue;
                    }
                    for (j, &entry) in body_row.iter().enumerate() {
                        let sb = tree.coupling(j, b);
                        if sb != 0.0 {
                            let k = g.constant(sa * sb);
                            terms.push(g.mul(k, entry));
                        }
                    }
                }
                g.sum(&terms)
            })
            .collect();
        lower.push(row);
    }
    (0..dof)
        .map(|a| (0..dof).map(|b| lower[a.max(b)][a.min(b)]).collect())
        .collect()
}

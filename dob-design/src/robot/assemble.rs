//! From the checked URDF tree and the joint roles to the bodies of a [`Robot`](super::Robot):
//! one body per moving joint in depth-first order; every link reached through
//! held joints (fixed, locked, off the chain) is lumped into the body it hangs from, with the
//! composed origin, the rotation of its inertia and the parallel-axis theorem.

use nalgebra::Vector3;

use super::inertia::{combined, joint_motion, transformed};
use super::model::{Body, Coord, Inertia, JointKind, Pose};
use super::selection::Role;
use super::tree::Tree;

/// A joint's geometry: `kind` is `None` for fixed joints; `axis` is a unit vector.
pub(super) struct JointGeometry<'a> {
    pub name: &'a str,
    pub kind: Option<JointKind>,
    pub origin: Pose,
    pub axis: Vector3<f64>,
}

/// The bodies, and the joint index of each independent coordinate `q[i]`.
pub(super) fn assemble(
    tree: &Tree,
    base: usize,
    roles: &[Role],
    joints: &[JointGeometry],
    link_inertias: &[Inertia],
) -> (Vec<Body>, Vec<usize>) {
    let links = tree.subtree(base);
    // The subtree starts with the base, whose own parent joint (if any) is not kept.
    let order: Vec<usize> = links[1..]
        .iter()
        .filter_map(|&l| tree.parent_joint[l])
        .collect();
    let independent: Vec<usize> = order
        .iter()
        .copied()
        .filter(|&j| roles[j] == Role::Independent)
        .collect();
    let mut coordinate_of = vec![None; joints.len()];
    for (i, &j) in independent.iter().enumerate() {
        coordinate_of[j] = Some(i);
    }

    // Where each link's frame sits: in which body (None: the fixed base), at which pose.
    let mut placement = vec![(None, Pose::identity()); tree.parent_joint.len()];
    let mut bodies: Vec<Body> = Vec::new();
    for &j in &order {
        let (body, pose) = placement[tree.parent[j]].clone();
        let joint = &joints[j];
        let origin = pose.compose(&joint.origin);
        let coord = match roles[j] {
            Role::Independent => coordinate_of[j].map(Coord::Independent),
            Role::Mimic(d) => coordinate_of[d.master].map(|master| Coord::Mimic {
                master,
                multiplier: d.multiplier,
                offset: d.offset,
            }),
            Role::Held(_) => None,
        };
        placement[tree.child[j]] = match (joint.kind, coord) {
            (None, _) => (body, origin),
            (Some(kind), Some(coord)) => {
                bodies.push(Body {
                    link: tree.link_names[tree.child[j]].clone(),
                    joint: joint.name.to_owned(),
                    parent: body,
                    origin,
                    kind,
                    axis: joint.axis,
                    coord,
                    inertia: Inertia::zero(),
                });
                (Some(bodies.len() - 1), Pose::identity())
            }
            (Some(kind), None) => {
                let value = match roles[j] {
                    Role::Held(value) => value,
                    _ => 0.0,
                };
                (
                    body,
                    origin.compose(&joint_motion(kind, &joint.axis, value)),
                )
            }
        };
    }
    for &l in &links {
        if let (Some(b), pose) = &placement[l] {
            let part = transformed(&link_inertias[l], pose);
            bodies[*b].inertia = combined(&bodies[*b].inertia, &part);
        }
    }
    (bodies, independent)
}

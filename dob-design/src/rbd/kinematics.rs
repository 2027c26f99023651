//! The body tree at one configuration, in body coordinates (one coordinate per body, mimic
//! bodies included): joint transforms, joint motion subspaces and body inertias.

use nalgebra::Unit;

use crate::robot::{Body, JointKind, Pose, Robot};
use crate::spatial::{Motion, SpatialInertia, Transform};

/// Everything the algorithms need about the tree at body positions x, in body frames.
pub(crate) struct Tree {
    /// Parent body of each body (`None`: the fixed base); parents precede children.
    pub parent: Vec<Option<usize>>,
    /// Pose of body i in its parent frame: `origin ∘ motion(axis, x_i)`.
    pub to_parent: Vec<Transform>,
    /// Joint motion subspace s_i in body frame i: (axis; 0) revolute, (0; axis) prismatic.
    pub subspace: Vec<Motion>,
    /// Spatial inertia of body i in its own frame.
    pub inertia: Vec<SpatialInertia>,
}

impl Tree {
    /// The tree of `robot` at body joint positions `x` (`x.len()` = number of bodies).
    pub fn new(robot: &Robot, x: &[f64]) -> Tree {
        let bodies = &robot.bodies;
        Tree {
            parent: bodies.iter().map(|b| b.parent).collect(),
            to_parent: bodies
                .iter()
                .zip(x)
                .map(|(b, &xi)| pose(&b.origin).compose(&joint_motion(b, xi)))
                .collect(),
            subspace: bodies.iter().map(subspace).collect(),
            inertia: bodies
                .iter()
                .map(|b| {
                    let i = &b.inertia;
                    SpatialInertia::from_com(i.mass, &i.com, &i.inertia_com)
                })
                .collect(),
        }
    }

    pub fn len(&self) -> usize {
        self.parent.len()
    }

    /// Body velocities v_i = X_{i←λ} v_λ + s_i ẋ_i in body frames, for body velocities `xd`.
    pub fn velocities(&self, xd: &[f64]) -> Vec<Motion> {
        let mut v: Vec<Motion> = Vec::with_capacity(self.len());
        for (i, &rate) in xd.iter().enumerate() {
            let from_parent = match self.parent[i] {
                Some(p) => self.to_parent[i].inv_act_motion(&v[p]),
                None => Motion::zero(),
            };
            v.push(from_parent + self.subspace[i] * rate);
        }
        v
    }

    /// Pose of every body frame in the base frame.
    pub fn world_poses(&self) -> Vec<Transform> {
        let mut w: Vec<Transform> = Vec::with_capacity(self.len());
        for i in 0..self.len() {
            let pose = match self.parent[i] {
                Some(p) => w[p].compose(&self.to_parent[i]),
                None => self.to_parent[i],
            };
            w.push(pose);
        }
        w
    }

    /// `a[k][i]` is true when body k is body i or one of its ancestors (k ⪯ i).
    pub fn ancestor_or_self(&self) -> Vec<Vec<bool>> {
        let n = self.len();
        let mut a = vec![vec![false; n]; n];
        for i in 0..n {
            if let Some(p) = self.parent[i] {
                for row in a.iter_mut() {
                    row[i] = row[p];
                }
            }
            a[i][i] = true;
        }
        a
    }
}

fn pose(p: &Pose) -> Transform {
    Transform::new(p.rotation, p.translation)
}

/// The joint's own motion at position x: a rotation about, or a translation along, the axis.
fn joint_motion(body: &Body, x: f64) -> Transform {
    let axis = Unit::new_normalize(body.axis);
    match body.kind {
        JointKind::Revolute { .. } => Transform::rotation_about(&axis, x),
        JointKind::Prismatic => Transform::translation(axis.into_inner() * x),
    }
}

/// The joint axis is invariant under the joint's own motion, so it has the same coordinates in
/// the joint frame and in the moved body frame, and s_i is constant in body coordinates.
pub(crate) fn subspace(body: &Body) -> Motion {
    let axis = Unit::new_normalize(body.axis).into_inner();
    match body.kind {
        JointKind::Revolute { .. } => Motion::new(axis, nalgebra::Vector3::zeros()),
        JointKind::Prismatic => Motion::new(nalgebra::Vector3::zeros(), axis),
    }
}

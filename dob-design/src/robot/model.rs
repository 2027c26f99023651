//! The kinematic-tree model every later step consumes: a fixed base and one rigid body per
//! movable joint, after fixed joints are merged, the selection (`--base/--tip/--lock`) is
//! applied and mimic joints are reduced.

use nalgebra::{Matrix3, Vector3};

/// A rigid transform: `x_parent = rotation · x_child + translation`.
#[derive(Clone, Debug, PartialEq)]
pub struct Pose {
    pub rotation: Matrix3<f64>,
    pub translation: Vector3<f64>,
}

impl Pose {
    pub fn identity() -> Self {
        Pose {
            rotation: Matrix3::identity(),
            translation: Vector3::zeros(),
        }
    }

    /// `self ∘ other`: first `other`, then `self` (frames chain left to right).
    pub fn compose(&self, other: &Pose) -> Pose {
        Pose {
            rotation: self.rotation * other.rotation,
            translation: self.rotation * other.translation + self.translation,
        }
    }
}

/// Mass properties of one body, in the body's own frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Inertia {
    /// Mass in kg (zero for a massless body).
    pub mass: f64,
    /// Centre of mass, in the body frame.
    pub com: Vector3<f64>,
    /// Rotational inertia about the centre of mass, axes parallel to the body frame.
    pub inertia_com: Matrix3<f64>,
}

impl Inertia {
    pub fn zero() -> Self {
        Inertia {
            mass: 0.0,
            com: Vector3::zeros(),
            inertia_com: Matrix3::zeros(),
        }
    }
}

/// How a body moves relative to its parent.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the axis; `continuous` joints have no position limits.
    Revolute { continuous: bool },
    /// Translation along the axis.
    Prismatic,
}

impl JointKind {
    pub fn is_revolute(self) -> bool {
        matches!(self, JointKind::Revolute { .. })
    }
}

/// Which generalised coordinate drives a body's joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Coord {
    /// The joint is the independent coordinate `q[index]`.
    Independent(usize),
    /// A `<mimic>` joint: `q_body = multiplier · q[master] + offset`, `master` independent.
    Mimic {
        master: usize,
        multiplier: f64,
        offset: f64,
    },
}

/// One rigid body of the tree with the joint that connects it to its parent.
///
/// The body frame at joint position `x` is `origin ∘ motion(axis, x)`, relative to the parent
/// body frame (or the base frame): URDF's convention, the child frame is the joint frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    /// Name of the URDF link this body starts from (links merged into it are lumped in).
    pub link: String,
    /// Name of the URDF joint that moves this body.
    pub joint: String,
    /// Index of the parent body; `None` for a body attached to the fixed base.
    pub parent: Option<usize>,
    /// Parent body frame → joint frame, constant (fixed joints merged in).
    pub origin: Pose,
    pub kind: JointKind,
    /// Unit joint axis in the joint frame.
    pub axis: Vector3<f64>,
    pub coord: Coord,
    /// Mass properties of the body and everything rigidly attached to it, in the body frame.
    pub inertia: Inertia,
}

/// Limits of one independent coordinate, as the URDF states them.
#[derive(Clone, Debug, PartialEq)]
pub struct Limits {
    /// Position range `(lower, upper)`; `None` for continuous joints or when not stated.
    pub position: Option<(f64, f64)>,
    /// Maximum speed (rad/s or m/s), when stated and positive.
    pub velocity: Option<f64>,
    /// Maximum effort (N·m or N), when stated and positive.
    pub effort: Option<f64>,
}

/// One independent generalised coordinate `q[i]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    pub name: String,
    pub kind: JointKind,
    /// The body this coordinate drives directly.
    pub body: usize,
    pub limits: Limits,
}

/// A fixed-base kinematic tree.
///
/// Invariants (established by the loader): `bodies` is in depth-first order from the root
/// link, children in URDF document order, so every parent precedes its children; `joints` lists
/// the independent coordinates in the same order; every `Coord` refers to a valid joint; every
/// independent coordinate moves some mass (M is non-singular).
#[derive(Clone, Debug, PartialEq)]
pub struct Robot {
    pub name: String,
    /// The URDF link that is the fixed base.
    pub base: String,
    pub bodies: Vec<Body>,
    pub joints: Vec<Joint>,
    /// Non-fatal findings of the loader (e.g. inertias breaking the triangle inequality).
    pub warnings: Vec<String>,
}

impl Robot {
    /// Number of independent coordinates n.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// Total mass of all moving bodies, in kg.
    pub fn moving_mass(&self) -> f64 {
        self.bodies.iter().map(|b| b.inertia.mass).sum()
    }

    /// The joint position of every body for independent coordinates `q` (the map q_body = S q + c).
    pub fn body_positions(&self, q: &[f64]) -> Vec<f64> {
        self.bodies
            .iter()
            .map(|b| match b.coord {
                Coord::Independent(i) => q[i],
                Coord::Mimic {
                    master,
                    multiplier,
                    offset,
                } => multiplier * q[master] + offset,
            })
            .collect()
    }

    /// The joint velocity of every body for independent velocities `qd` (the map S qd).
    pub fn body_velocities(&self, qd: &[f64]) -> Vec<f64> {
        self.bodies
            .iter()
            .map(|b| match b.coord {
                Coord::Independent(i) => qd[i],
                Coord::Mimic {
                    master, multiplier, ..
                } => multiplier * qd[master],
            })
            .collect()
    }

    /// Projects body-joint forces onto the independent coordinates (the map Sᵀ τ).
    pub fn reduce_forces(&self, tau_bodies: &[f64]) -> Vec<f64> {
        let mut tau = vec![0.0; self.dof()];
        for (b, t) in self.bodies.iter().zip(tau_bodies) {
            match b.coord {
                Coord::Independent(i) => tau[i] += t,
                Coord::Mimic {
                    master, multiplier, ..
                } => tau[master] += multiplier * t,
            }
        }
        tau
    }
}

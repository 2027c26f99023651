//! Frames and mass properties: URDF origins as [`Pose`]s, inertias moved between frames and
//! lumped together (fixed-joint merging), and the physical-validity checks.

use nalgebra::{Matrix3, Rotation3, SymmetricEigen, Unit, Vector3};

use super::model::{Inertia, JointKind, Pose};

/// URDF fixed-axis roll-pitch-yaw: `R = Rz(yaw) · Ry(pitch) · Rx(roll)`.
pub(super) fn rpy_rotation(rpy: [f64; 3]) -> Matrix3<f64> {
    let [r, p, y] = rpy;
    (Rotation3::from_axis_angle(&Vector3::z_axis(), y)
        * Rotation3::from_axis_angle(&Vector3::y_axis(), p)
        * Rotation3::from_axis_angle(&Vector3::x_axis(), r))
    .into_inner()
}

/// A URDF `<origin xyz rpy>`.
pub(super) fn origin_pose(xyz: [f64; 3], rpy: [f64; 3]) -> Pose {
    Pose {
        rotation: rpy_rotation(rpy),
        translation: Vector3::from(xyz),
    }
}

/// The joint motion at position `x`: rotation about or translation along the unit `axis`.
pub(super) fn joint_motion(kind: JointKind, axis: &Vector3<f64>, x: f64) -> Pose {
    match kind {
        JointKind::Revolute { .. } => Pose {
            rotation: Rotation3::from_axis_angle(&Unit::new_unchecked(*axis), x).into_inner(),
            translation: Vector3::zeros(),
        },
        JointKind::Prismatic => Pose {
            rotation: Matrix3::identity(),
            translation: axis * x,
        },
    }
}

/// The inertia of a URDF `<inertial>` in its link frame: the tensor is given about the centre of
/// mass in the frame `origin`, so `I_link = R I Rᵀ` and `com = origin.xyz`.
pub(super) fn link_inertia(mass: f64, tensor: &Matrix3<f64>, origin: &Pose) -> Inertia {
    Inertia {
        mass,
        com: origin.translation,
        inertia_com: origin.rotation * tensor * origin.rotation.transpose(),
    }
}

/// The symmetric tensor `[[ixx ixy ixz] [ixy iyy iyz] [ixz iyz izz]]`.
pub(super) fn tensor(ixx: f64, ixy: f64, ixz: f64, iyy: f64, iyz: f64, izz: f64) -> Matrix3<f64> {
    Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz)
}

/// `inertia` (given in frame B) expressed in frame A, for `pose` = A ← B.
pub(super) fn transformed(inertia: &Inertia, pose: &Pose) -> Inertia {
    Inertia {
        mass: inertia.mass,
        com: pose.rotation * inertia.com + pose.translation,
        inertia_com: pose.rotation * inertia.inertia_com * pose.rotation.transpose(),
    }
}

/// Two bodies rigidly joined, both in the same frame: the combined centre of mass and, by the
/// parallel-axis theorem, `I = Σ I_k + m_k (|d_k|² 1 − d_k d_kᵀ)` with `d_k = c_k − c`.
pub(super) fn combined(a: &Inertia, b: &Inertia) -> Inertia {
    let mass = a.mass + b.mass;
    if mass == 0.0 {
        return Inertia {
            mass: 0.0,
            com: Vector3::zeros(),
            inertia_com: a.inertia_com + b.inertia_com,
        };
    }
    let com = (a.com * a.mass + b.com * b.mass) / mass;
    let shifted = |part: &Inertia| {
        let d = part.com - com;
        part.inertia_com + (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * part.mass
    };
    Inertia {
        mass,
        com,
        inertia_com: shifted(a) + shifted(b),
    }
}

/// Principal moments, ascending.
pub(super) fn principal_moments(tensor: &Matrix3<f64>) -> [f64; 3] {
    let mut m: [f64; 3] = SymmetricEigen::new(*tensor).eigenvalues.into();
    m.sort_by(f64::total_cmp);
    m
}

/// Relative tolerance of the validity checks: URDF files print inertias with six or more
/// significant digits, so a tensor may miss a bound by rounding at that level.
pub(super) const RELATIVE_TOLERANCE: f64 = 1e-6;

/// The most negative principal moment, if it is negative beyond rounding relative to `scale`,
/// the largest principal moment of any link of the robot (so a link whose tensor is rounding
/// noise, e.g. all zero but `ixz = 2e-35`, is not rejected for it).
pub(super) fn negative_moment(moments: &[f64; 3], scale: f64) -> Option<f64> {
    (moments[0] < -RELATIVE_TOLERANCE * scale).then_some(moments[0])
}

/// Whether the principal moments break the triangle inequality `I₁ + I₂ ≥ I₃` that every real
/// mass distribution satisfies, beyond rounding relative to `scale` (as for [`negative_moment`]).
pub(super) fn breaks_triangle(moments: &[f64; 3], scale: f64) -> bool {
    moments[0] + moments[1] < moments[2] - RELATIVE_TOLERANCE * scale
}

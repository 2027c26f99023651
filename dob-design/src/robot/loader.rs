//! `load_file` / `load_str`: URDF text → checked [`Robot`].
//!
//! Steps: the XML pre-pass ([`xml_check`]), urdf-rs on the reduced text, the tree checks
//! ([`tree`]), the per-link and per-joint value checks (here), mimic resolution ([`mimic`]), the
//! selection ([`selection`]), body assembly ([`super::assemble`]) and the mass check
//! ([`super::mass_check`]).

use std::path::Path;

use nalgebra::{Matrix3, Vector3};
use urdf_rs::JointType;

use super::assemble::{assemble, JointGeometry};
use super::error::{LoadError, LoadErrorKind, Num};
use super::inertia::{
    breaks_triangle, link_inertia, negative_moment, origin_pose, principal_moments, tensor,
};
use super::mass_check::first_massless_coordinate;
use super::mimic::{self, MimicJoint, MimicSpec};
use super::model::{Coord, Inertia, Joint, JointKind, Limits, Robot};
use super::selection::{self, SelectableJoint, Selection};
use super::tree::{self, Edge};
use super::xml_check;

/// Loads a URDF file; error messages carry the path as given.
pub fn load_file(path: &Path, selection: &Selection) -> Result<Robot, LoadError> {
    let label = path.display().to_string();
    let bytes = std::fs::read(path)
        .map_err(|e| LoadErrorKind::Unreadable(e.to_string()).in_file(&label))?;
    let text = String::from_utf8(bytes)
        .map_err(|e| LoadErrorKind::NotUtf8(e.utf8_error().valid_up_to()).in_file(&label))?;
    load_str(&text, &label, selection)
}

/// Loads URDF text; `file_label` names it in messages.
pub fn load_str(text: &str, file_label: &str, selection: &Selection) -> Result<Robot, LoadError> {
    load(text, file_label, selection).map_err(|kind| kind.in_file(file_label))
}

fn load(text: &str, file_label: &str, selection: &Selection) -> Result<Robot, LoadErrorKind> {
    let checked = xml_check::check(text)?;
    let urdf = urdf_rs::read_from_string(&checked.reduced)
        .map_err(|e| LoadErrorKind::Urdf(e.to_string()))?;

    let link_names: Vec<&str> = urdf.links.iter().map(|l| l.name.as_str()).collect();
    let edges: Vec<Edge> = urdf
        .joints
        .iter()
        .map(|j| Edge {
            name: &j.name,
            parent: &j.parent.link,
            child: &j.child.link,
        })
        .collect();
    let tree = tree::build(&link_names, &edges)?;

    let (link_inertias, warnings) = link_inertias(&urdf.links, file_label)?;

    let mut kinds = Vec::with_capacity(urdf.joints.len());
    let mut geometry = Vec::with_capacity(urdf.joints.len());
    let mut limits = Vec::with_capacity(urdf.joints.len());
    for (j, joint) in urdf.joints.iter().enumerate() {
        let kind = joint_kind(joint)?;
        let states_position = checked.states_position.get(j).copied().unwrap_or(false);
        limits.push(self::limits(joint, kind, states_position));
        geometry.push(JointGeometry {
            name: &joint.name,
            kind,
            origin: origin_pose(*joint.origin.xyz, *joint.origin.rpy),
            axis: unit_axis(joint),
        });
        kinds.push(kind);
    }

    let mimic_joints: Vec<MimicJoint> = urdf
        .joints
        .iter()
        .zip(&kinds)
        .map(|(joint, kind)| MimicJoint {
            name: &joint.name,
            fixed: kind.is_none(),
            mimic: joint.mimic.as_ref().map(|m| MimicSpec {
                master: &m.joint,
                multiplier: m.multiplier.unwrap_or(1.0),
                offset: m.offset.unwrap_or(0.0),
            }),
        })
        .collect();
    let dependences = mimic::resolve(&mimic_joints)?;

    let selectable: Vec<SelectableJoint> = urdf
        .joints
        .iter()
        .zip(&kinds)
        .zip(&limits)
        .map(|((joint, kind), limits)| SelectableJoint {
            name: &joint.name,
            fixed: kind.is_none(),
            position_limits: limits.position,
        })
        .collect();
    let (base, roles) = selection::resolve(selection, &tree, &selectable, &dependences)?;

    let (bodies, independent) = assemble(&tree, base, &roles, &geometry, &link_inertias);
    let mut joints = Vec::with_capacity(independent.len());
    for (body, b) in bodies.iter().enumerate() {
        if let Coord::Independent(i) = b.coord {
            let j = independent[i];
            joints.push(Joint {
                name: urdf.joints[j].name.clone(),
                kind: b.kind,
                body,
                limits: limits[j].clone(),
            });
        }
    }
    if joints.is_empty() {
        return Err(LoadErrorKind::NoMovableJoint);
    }
    let robot = Robot {
        name: urdf.name.clone(),
        base: tree.link_names[base].clone(),
        bodies,
        joints,
        warnings,
    };
    match first_massless_coordinate(&robot) {
        Some(i) => Err(LoadErrorKind::MovesNoMass(robot.joints[i].name.clone())),
        None => Ok(robot),
    }
}

/// `None` for fixed joints.
fn joint_kind(joint: &urdf_rs::Joint) -> Result<Option<JointKind>, LoadErrorKind> {
    Ok(match joint.joint_type {
        JointType::Revolute => Some(JointKind::Revolute { continuous: false }),
        JointType::Continuous => Some(JointKind::Revolute { continuous: true }),
        JointType::Prismatic => Some(JointKind::Prismatic),
        JointType::Fixed => None,
        JointType::Floating | JointType::Planar | JointType::Spherical => {
            return Err(LoadErrorKind::UnsupportedJointType {
                joint: joint.name.clone(),
                kind: format!("{:?}", joint.joint_type).to_lowercase(),
            })
        }
    })
}

/// The unit axis (the pre-pass rejects a zero axis on a movable joint; a fixed joint's axis is
/// never used).
fn unit_axis(joint: &urdf_rs::Joint) -> Vector3<f64> {
    let axis = Vector3::from(*joint.axis.xyz);
    let norm = axis.norm();
    if norm > 0.0 {
        axis / norm
    } else {
        Vector3::x()
    }
}

/// Position limits when stated (never for continuous joints), speed and effort when positive
/// (the pre-pass has checked signs and order).
fn limits(joint: &urdf_rs::Joint, kind: Option<JointKind>, states_position: bool) -> Limits {
    let limit = &joint.limit;
    let position = match kind {
        Some(JointKind::Revolute { continuous: true }) | None => None,
        Some(_) => states_position.then_some((limit.lower, limit.upper)),
    };
    let positive = |v: f64| (v > 0.0).then_some(v);
    Limits {
        position,
        velocity: positive(limit.velocity),
        effort: positive(limit.effort),
    }
}

/// Every link's checked mass properties in its own frame, and the triangle-inequality warnings.
/// Both checks allow rounding relative to the robot's largest principal moment.
fn link_inertias(
    links: &[urdf_rs::Link],
    file_label: &str,
) -> Result<(Vec<Inertia>, Vec<String>), LoadErrorKind> {
    let tensors: Vec<Matrix3<f64>> = links.iter().map(link_tensor).collect();
    let moments: Vec<[f64; 3]> = tensors.iter().map(principal_moments).collect();
    let scale = moments
        .iter()
        .map(|m| m[2].abs().max(m[0].abs()))
        .fold(0.0, f64::max);
    let mut warnings = Vec::new();
    let mut inertias = Vec::with_capacity(links.len());
    for ((link, tensor), moments) in links.iter().zip(&tensors).zip(&moments) {
        inertias.push(checked_inertia(link, tensor, moments, scale)?);
        if breaks_triangle(moments, scale) {
            warnings.push(format!(
                "{file_label}: link '{}': principal moments of inertia {}, {}, {} break the \
                 triangle inequality, which every rigid body satisfies",
                link.name,
                Num(moments[0]),
                Num(moments[1]),
                Num(moments[2])
            ));
        }
    }
    Ok((inertias, warnings))
}

/// The `<inertia>` tensor as written (zero without `<inertial>`).
fn link_tensor(link: &urdf_rs::Link) -> Matrix3<f64> {
    let i = &link.inertial.inertia;
    tensor(i.ixx, i.ixy, i.ixz, i.iyy, i.iyz, i.izz)
}

/// The link's mass properties in its own frame (massless without `<inertial>`), checked;
/// `scale` is the largest principal moment of the robot.
fn checked_inertia(
    link: &urdf_rs::Link,
    tensor: &Matrix3<f64>,
    moments: &[f64; 3],
    scale: f64,
) -> Result<Inertia, LoadErrorKind> {
    let inertial = &link.inertial;
    if let Some(eigenvalue) = negative_moment(moments, scale) {
        return Err(LoadErrorKind::NotPositiveSemidefinite {
            link: link.name.clone(),
            eigenvalue,
        });
    }
    let origin = origin_pose(*inertial.origin.xyz, *inertial.origin.rpy);
    Ok(link_inertia(inertial.mass.value, tensor, &origin))
}

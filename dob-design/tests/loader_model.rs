//! The loader's positive cases: fixed-joint merging against a hand computation of
//! the parallel-axis theorem, rotated inertial frames, massless links, depth-first order on a
//! tree, limits and axes, and the elements that must be ignored.

use std::f64::consts::FRAC_PI_2;

use dob_design::robot::{load_str, Coord, JointKind, Robot, Selection};
use nalgebra::{Matrix3, Vector3};

fn load(text: &str) -> Robot {
    load_str(text, "test.urdf", &Selection::default()).unwrap_or_else(|e| panic!("{e}"))
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * (1.0 + a.abs().max(b.abs()))
}

fn assert_vec(actual: &Vector3<f64>, expected: [f64; 3]) {
    for k in 0..3 {
        assert!(close(actual[k], expected[k]), "{actual:?} != {expected:?}");
    }
}

fn assert_mat(actual: &Matrix3<f64>, expected: [[f64; 3]; 3]) {
    for r in 0..3 {
        for c in 0..3 {
            assert!(
                close(actual[(r, c)], expected[r][c]),
                "({r},{c}): {actual} != {expected:?}"
            );
        }
    }
}

/// A `<link>` with mass `m`, centre of mass `com`, inertial `rpy` and principal moments `d`.
fn link(name: &str, m: f64, com: [f64; 3], rpy: [f64; 3], d: [f64; 3]) -> String {
    format!(
        r#"<link name="{name}"><inertial><origin xyz="{} {} {}" rpy="{} {} {}"/><mass value="{m}"/>
        <inertia ixx="{}" ixy="0" ixz="0" iyy="{}" iyz="0" izz="{}"/></inertial></link>"#,
        com[0], com[1], com[2], rpy[0], rpy[1], rpy[2], d[0], d[1], d[2]
    )
}

fn joint(
    name: &str,
    kind: &str,
    parent: &str,
    child: &str,
    xyz: &str,
    rpy: &str,
    axis: &str,
) -> String {
    format!(
        r#"<joint name="{name}" type="{kind}"><origin xyz="{xyz}" rpy="{rpy}"/>
        <parent link="{parent}"/><child link="{child}"/><axis xyz="{axis}"/>
        <limit lower="-3" upper="3" effort="10" velocity="1"/></joint>"#
    )
}

/// base —j1 (revolute z)→ A —f1 (fixed, xyz 0.5 0 0, yaw 90°)→ B —f2 (fixed, z 0.3)→ C
/// —j2 (revolute)→ D. B's tensor is given in an inertial frame rolled by 90°.
fn merge_robot() -> String {
    format!(
        r#"<robot name="merge"><link name="base"/>{}{}{}{}{}{}{}{}</robot>"#,
        link("A", 2.0, [0.1, 0.0, 0.0], [0.0; 3], [0.01, 0.02, 0.03]),
        link(
            "B",
            1.0,
            [0.0, 0.2, 0.0],
            [FRAC_PI_2, 0.0, 0.0],
            [0.001, 0.002, 0.003]
        ),
        link("C", 3.0, [0.0; 3], [0.0; 3], [0.1, 0.1, 0.1]),
        link("D", 1.0, [0.0, 0.0, 0.2], [0.0; 3], [0.01, 0.01, 0.001]),
        joint("j1", "revolute", "base", "A", "0 0 0", "0 0 0", "0 0 1"),
        joint(
            "f1",
            "fixed",
            "A",
            "B",
            "0.5 0 0",
            &format!("0 0 {FRAC_PI_2}"),
            "1 0 0"
        ),
        joint("f2", "fixed", "B", "C", "0 0 0.3", "0 0 0", "1 0 0"),
        joint("j2", "revolute", "C", "D", "0 0 0.1", "0 0 0", "0 1 0"),
    )
}

#[test]
fn fixed_joints_merge_by_the_parallel_axis_theorem() {
    let robot = load(&merge_robot());
    assert_eq!(robot.dof(), 2);
    assert_eq!(robot.bodies.len(), 2);
    let a = &robot.bodies[0];
    assert_eq!((a.link.as_str(), a.joint.as_str()), ("A", "j1"));

    // By hand, in A's frame: yaw 90° maps (x, y, z) to (−y, x, z) and roll 90° maps it to
    // (x, −z, y). B: com (0, 0.2, 0) → (−0.2, 0, 0) + (0.5, 0, 0); its tensor, rolled then
    // yawed, has principal moments (0.001, 0.003, 0.002) → (0.003, 0.001, 0.002).
    // C: at (0.5, 0, 0.3), isotropic.
    let parts = [
        (2.0, [0.1, 0.0, 0.0], [0.01, 0.02, 0.03]),
        (1.0, [0.3, 0.0, 0.0], [0.003, 0.001, 0.002]),
        (3.0, [0.5, 0.0, 0.3], [0.1, 0.1, 0.1]),
    ];
    let mass: f64 = parts.iter().map(|p| p.0).sum();
    let com: Vec<f64> = (0..3)
        .map(|k| parts.iter().map(|p| p.0 * p.1[k]).sum::<f64>() / mass)
        .collect();
    // Parallel-axis theorem, component by component, d = c_k − c.
    let (mut ixx, mut iyy, mut izz, mut ixy, mut ixz, mut iyz) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    for (m, c, i) in parts {
        let (dx, dy, dz) = (c[0] - com[0], c[1] - com[1], c[2] - com[2]);
        ixx += i[0] + m * (dy * dy + dz * dz);
        iyy += i[1] + m * (dx * dx + dz * dz);
        izz += i[2] + m * (dx * dx + dy * dy);
        ixy -= m * dx * dy;
        ixz -= m * dx * dz;
        iyz -= m * dy * dz;
    }
    assert!(close(a.inertia.mass, mass));
    assert_vec(&a.inertia.com, [com[0], com[1], com[2]]);
    assert_mat(
        &a.inertia.inertia_com,
        [[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]],
    );

    // The moving body below the fixed chain keeps the composed origin: C sits at
    // (0.5, 0, 0.3) yawed by 90° in A, and j2 adds 0.1 along C's z.
    let d = &robot.bodies[1];
    assert_eq!((d.link.as_str(), d.parent), ("D", Some(0)));
    assert_vec(&d.origin.translation, [0.5, 0.0, 0.4]);
    assert_mat(
        &d.origin.rotation,
        [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]],
    );
    assert_vec(&d.axis, [0.0, 1.0, 0.0]);
    assert!(close(d.inertia.mass, 1.0));
    assert_vec(&d.inertia.com, [0.0, 0.0, 0.2]);
}

#[test]
fn an_inertial_rpy_rotates_the_tensor() {
    let (r, p, y) = (0.3, -0.4, 1.1);
    let text = format!(
        r#"<robot name="r"><link name="base"/>{}{}</robot>"#,
        link("A", 1.5, [0.1, 0.2, 0.3], [r, p, y], [0.01, 0.02, 0.04]),
        joint("j", "revolute", "base", "A", "0 0 0", "0 0 0", "0 0 1"),
    );
    let robot = load(&text);
    // R = Rz(y) Ry(p) Rx(r), written out.
    let rz = Matrix3::new(y.cos(), -y.sin(), 0.0, y.sin(), y.cos(), 0.0, 0.0, 0.0, 1.0);
    let ry = Matrix3::new(p.cos(), 0.0, p.sin(), 0.0, 1.0, 0.0, -p.sin(), 0.0, p.cos());
    let rx = Matrix3::new(1.0, 0.0, 0.0, 0.0, r.cos(), -r.sin(), 0.0, r.sin(), r.cos());
    let rot = rz * ry * rx;
    let inertia = &robot.bodies[0].inertia;
    assert_vec(&inertia.com, [0.1, 0.2, 0.3]);
    // The k-th column of R is the principal axis with moment d_k.
    for (k, d) in [0.01, 0.02, 0.04].into_iter().enumerate() {
        let axis = rot.column(k).into_owned();
        let image = inertia.inertia_com * axis;
        assert!(
            (image - axis * d).norm() < 1e-14,
            "axis {k}: {image} vs {}",
            axis * d
        );
    }
}

#[test]
fn a_link_without_inertial_is_massless() {
    let text = format!(
        r#"<robot name="m"><link name="base"/><link name="A"/>{}{}{}</robot>"#,
        link("B", 1.0, [0.2, 0.0, 0.0], [0.0; 3], [0.01, 0.01, 0.01]),
        joint("j1", "revolute", "base", "A", "0 0 0", "0 0 0", "0 0 1"),
        joint("j2", "revolute", "A", "B", "0.3 0 0", "0 0 0", "0 1 0"),
    );
    let robot = load(&text);
    assert_eq!(robot.bodies[0].inertia.mass, 0.0);
    assert_eq!(robot.bodies[0].inertia.inertia_com, Matrix3::zeros());
    assert!(close(robot.moving_mass(), 1.0));
}

#[test]
fn bodies_are_in_depth_first_order_with_children_in_document_order() {
    // Links listed in an unrelated order; joints: root→b, root→a, b→d, a→c, b→e.
    let mut text = String::from(r#"<robot name="tree">"#);
    for name in ["e", "d", "c", "root", "b", "a"] {
        text += &link(name, 1.0, [0.1, 0.1, 0.1], [0.0; 3], [0.01, 0.01, 0.01]);
    }
    for (j, parent, child) in [
        ("rb", "root", "b"),
        ("ra", "root", "a"),
        ("bd", "b", "d"),
        ("ac", "a", "c"),
        ("be", "b", "e"),
    ] {
        text += &joint(j, "revolute", parent, child, "0 0 0.2", "0 0 0", "1 0 0");
    }
    text += "</robot>";
    let robot = load(&text);
    let order: Vec<&str> = robot.bodies.iter().map(|b| b.joint.as_str()).collect();
    assert_eq!(order, ["rb", "bd", "be", "ra", "ac"]);
    let parents: Vec<Option<usize>> = robot.bodies.iter().map(|b| b.parent).collect();
    assert_eq!(parents, [None, Some(0), Some(0), None, Some(3)]);
    let names: Vec<&str> = robot.joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(names, order);
    for (i, b) in robot.bodies.iter().enumerate() {
        assert_eq!(b.coord, Coord::Independent(i));
        assert_eq!(robot.joints[i].body, i);
    }
    assert_eq!(robot.base, "root");
}

#[test]
fn joint_types_limits_and_axes_are_kept() {
    let text = format!(
        r#"<robot name="k"><link name="base"/>{}{}{}{}
        <joint name="rev" type="revolute"><parent link="base"/><child link="A"/>
          <limit lower="-1.5" upper="2" effort="0" velocity="3"/></joint>
        <joint name="cont" type="continuous"><parent link="A"/><child link="B"/><axis xyz="0 0 2"/>
          <limit effort="4" velocity="5"/></joint>
        <joint name="pris" type="prismatic"><parent link="B"/><child link="C"/><axis xyz="0 3 4"/>
          <limit lower="0" upper="0.4" effort="100" velocity="0.5"/></joint>
        <joint name="free" type="revolute"><parent link="C"/><child link="D"/><axis xyz="0 1 0"/></joint>
        </robot>"#,
        link("A", 1.0, [0.0, 0.1, 0.0], [0.0; 3], [0.01, 0.01, 0.01]),
        link("B", 1.0, [0.1, 0.0, 0.0], [0.0; 3], [0.01, 0.01, 0.01]),
        link("C", 1.0, [0.1, 0.0, 0.0], [0.0; 3], [0.01, 0.01, 0.01]),
        link("D", 1.0, [0.1, 0.0, 0.0], [0.0; 3], [0.01, 0.01, 0.01]),
    );
    let robot = load(&text);
    let kinds: Vec<JointKind> = robot.joints.iter().map(|j| j.kind).collect();
    assert_eq!(
        kinds,
        [
            JointKind::Revolute { continuous: false },
            JointKind::Revolute { continuous: true },
            JointKind::Prismatic,
            JointKind::Revolute { continuous: false },
        ]
    );
    let limits: Vec<_> = robot.joints.iter().map(|j| j.limits.clone()).collect();
    assert_eq!(limits[0].position, Some((-1.5, 2.0)));
    assert_eq!((limits[0].velocity, limits[0].effort), (Some(3.0), None));
    assert_eq!(limits[1].position, None);
    assert_eq!(
        (limits[1].velocity, limits[1].effort),
        (Some(5.0), Some(4.0))
    );
    assert_eq!(limits[2].position, Some((0.0, 0.4)));
    assert_eq!(
        (limits[2].velocity, limits[2].effort),
        (Some(0.5), Some(100.0))
    );
    assert_eq!(
        (limits[3].position, limits[3].velocity, limits[3].effort),
        (None, None, None)
    );
    // URDF's default axis is x; axes are normalised.
    assert_vec(&robot.bodies[0].axis, [1.0, 0.0, 0.0]);
    assert_vec(&robot.bodies[1].axis, [0.0, 0.0, 1.0]);
    assert_vec(&robot.bodies[2].axis, [0.0, 0.6, 0.8]);
}

/// A two-joint arm, bare.
const BARE: &str = r#"<robot name="arm">
  <link name="base"/>
  <link name="upper"><inertial><origin xyz="0 0 0.5"/><mass value="2"/>
    <inertia ixx="0.2" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.01"/></inertial></link>
  <link name="fore"><inertial><origin xyz="0 0 0.4"/><mass value="1"/>
    <inertia ixx="0.05" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.005"/></inertial></link>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="10" velocity="2"/></joint>
  <joint name="elbow" type="revolute"><origin xyz="0 0 1"/><parent link="upper"/><child link="fore"/>
    <axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="5" velocity="3"/></joint>
</robot>"#;

/// The same arm as a ROS description ships it: meshes behind `package://` URIs, materials,
/// transmissions and `<ros2_control>` with `<joint>` elements of their own (one naming no real
/// joint), `<gazebo>`, xacro leftovers, and joint `<dynamics>`, `<safety_controller>`,
/// `<calibration>` (with values dob would reject if it read them).
const DRESSED: &str = r#"<?xml version="1.0"?>
<!-- generated by xacro -->
<robot name="arm" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>
  <xacro:property name="upper_mass" value="2"/>
  <xacro:macro name="finger"><joint name="ghost_finger" type="floating"/></xacro:macro>
  <link name="base">
    <visual><geometry><mesh filename="package://arm_description/meshes/base.dae"/></geometry>
      <material name="grey"/></visual>
    <collision><geometry><mesh filename="package://arm_description/meshes/base.stl" scale="1 1 1"/></geometry></collision>
  </link>
  <gazebo reference="base"><material>Gazebo/Grey</material><joint name="gz_fake"/></gazebo>
  <link name="upper">
    <visual><origin xyz="0 0 0.5" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="1"/></geometry></visual>
    <inertial><origin xyz="0 0 0.5"/><mass value="2"/>
      <inertia ixx="0.2" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.01"/></inertial>
    <collision><geometry><capsule radius="0.05" length="1"/></geometry></collision>
  </link>
  <link name="fore"><inertial><origin xyz="0 0 0.4"/><mass value="1"/>
    <inertia ixx="0.05" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.005"/></inertial>
    <visual><geometry><mesh filename="package://arm_description/meshes/fore.dae"/></geometry></visual></link>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="10" velocity="2"/>
    <dynamics damping="0.7" friction="n/a"/>
    <safety_controller soft_lower_limit="-0.9" soft_upper_limit="0.9" k_position="100"/>
    <calibration rising="0.0"/></joint>
  <joint name="elbow" type="revolute"><origin xyz="0 0 1"/><parent link="upper"/><child link="fore"/>
    <axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="5" velocity="3"/></joint>
  <transmission name="shoulder_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="shoulder"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="shoulder_motor"><mechanicalReduction>50</mechanicalReduction></actuator>
  </transmission>
  <ros2_control name="arm_system" type="system">
    <hardware><plugin>mock_components/GenericSystem</plugin></hardware>
    <joint name="shoulder"><command_interface name="effort"/><state_interface name="position"/></joint>
    <joint name="ghost" type="floating"><state_interface name="position"/></joint>
  </ros2_control>
  <gazebo><plugin name="ros2_control" filename="libgazebo_ros2_control.so"/></gazebo>
</robot>"#;

#[test]
fn non_kinematic_elements_are_ignored() {
    assert_eq!(load(DRESSED), load(BARE));
}

#[test]
fn impossible_principal_moments_give_a_warning_not_an_error() {
    // 0.01 + 0.01 < 0.05 breaks the triangle inequality; 0.5 + 0.5 vs 1 + 1e-9 is rounding.
    let text = format!(
        r#"<robot name="w"><link name="base"/>{}{}{}{}</robot>"#,
        link("A", 1.0, [0.0, 0.0, 0.1], [0.0; 3], [0.01, 0.01, 0.05]),
        link("B", 1.0, [0.0, 0.0, 0.1], [0.0; 3], [0.5, 0.5, 1.0 + 1e-9]),
        joint("j1", "revolute", "base", "A", "0 0 0", "0 0 0", "0 0 1"),
        joint("j2", "revolute", "A", "B", "0 0 0.2", "0 0 0", "0 1 0"),
    );
    let robot = load(&text);
    assert_eq!(
        robot.warnings,
        ["test.urdf: link 'A': principal moments of inertia 0.01, 0.01, 0.05 break the triangle \
          inequality, which every rigid body satisfies"]
    );
}

#[test]
fn a_tensor_of_rounding_noise_is_accepted() {
    // Exactly zero but for ixz = 1e-20 (eigenvalues ±1e-20), next to a link of moment 0.1.
    let text = format!(
        r#"<robot name="n"><link name="base"/>{}
        <link name="B"><inertial><origin xyz="0.1 0 0"/><mass value="1"/>
          <inertia ixx="0" ixy="0" ixz="1e-20" iyy="0" iyz="0" izz="0"/></inertial></link>{}{}</robot>"#,
        link("A", 1.0, [0.1, 0.0, 0.0], [0.0; 3], [0.1, 0.1, 0.1]),
        joint("j1", "revolute", "base", "A", "0 0 0", "0 0 0", "0 0 1"),
        joint("j2", "revolute", "A", "B", "0.3 0 0", "0 0 0", "0 0 1"),
    );
    assert_eq!(load(&text).dof(), 2);
}

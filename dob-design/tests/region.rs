//! The region R of controller.md §5 built from URDF limits: boxes, the full-turn rule checked
//! against the periodicity of the numeric dynamics, the reference defaults, and one test per
//! error with its exact sentence.

mod common;

use std::f64::consts::{PI, TAU};

use common::examples::example;
use common::max_diff;
use dob_design::expr::Interval;
use dob_design::rbd;
use dob_design::region::{JointRange, Region, RegionSettings, SpeedLimits};
use dob_design::robot::{load_str, Robot, Selection};

/// A chain base → link1 → link2 → …, joint i moving link i (1 kg, 0.1 kg·m² moments, centre of
/// mass 0.2 m off the axis, so every joint moves mass), axis (0, 1, 1) unless a joint's extra
/// elements name one; `joints` are (type, extra elements).
fn chain(joints: &[(&str, &str)]) -> Robot {
    let mut text = String::from(r#"<robot name="chain"><link name="base"/>"#);
    for (i, (kind, extra)) in joints.iter().enumerate() {
        let axis = if extra.contains("<axis") {
            ""
        } else {
            r#"<axis xyz="0 1 1"/>"#
        };
        let (parent, child) = (i, i + 1);
        let parent = if parent == 0 {
            "base".to_owned()
        } else {
            format!("link{parent}")
        };
        text += &format!(
            r#"<link name="link{child}"><inertial><origin xyz="0.2 0 0"/><mass value="1"/>
            <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
            <joint name="j{child}" type="{kind}"><parent link="{parent}"/><child link="link{child}"/>
            <origin xyz="0.3 0 0"/>{axis}{extra}</joint>"#
        );
    }
    text += "</robot>";
    load_str(&text, "chain.urdf", &Selection::default()).unwrap_or_else(|e| panic!("{e}"))
}

fn region(robot: &Robot, settings: &RegionSettings) -> Region {
    Region::new(robot, settings).unwrap_or_else(|e| panic!("{e}"))
}

fn error(robot: &Robot, settings: &RegionSettings) -> String {
    Region::new(robot, settings)
        .expect_err("the region must be refused")
        .to_string()
}

fn with_speeds(qd_max: SpeedLimits) -> RegionSettings {
    RegionSettings {
        qd_max,
        ..RegionSettings::default()
    }
}

const LIMITED: &str = r#"<limit lower="-1" upper="2" velocity="3" effort="1"/>"#;

/// M(q) and M(q + 2π eᵢ) agree to rounding: 1e-12 of the largest entry (the body transforms
/// differ by the rounding of sin and cos at angles ~2π larger).
fn periodic_in(robot: &Robot, i: usize) -> bool {
    let q: Vec<f64> = (0..robot.dof()).map(|k| 0.3 + 0.4 * k as f64).collect();
    let mut shifted = q.clone();
    shifted[i] += TAU;
    let (a, b) = (
        rbd::mass_matrix(robot, &q),
        rbd::mass_matrix(robot, &shifted),
    );
    max_diff(a.as_slice(), b.as_slice()) <= 1e-12 * a.amax()
}

#[test]
fn the_scara_boxes_are_its_urdf_limits() {
    // examples/urdf/scara.urdf: ±2.6, ±2.5 rad, 0…0.2 m, ±π; 3, 3 rad/s, 0.5 m/s, 5 rad/s.
    let r = region(&example("scara"), &RegionSettings::default());
    assert_eq!(r.dof(), 4);
    assert_eq!(
        r.names().collect::<Vec<_>>(),
        ["joint1", "joint2", "joint3", "joint4"]
    );
    let expected = [
        (-2.6, 2.6, 3.0),
        (-2.5, 2.5, 3.0),
        (0.0, 0.2, 0.5),
        (-PI, PI, 5.0),
    ];
    for (j, &(lo, hi, v)) in r.joints().iter().zip(&expected) {
        assert_eq!(
            j.range(),
            JointRange::Limited {
                lower: lo,
                upper: hi
            }
        );
        assert_eq!(j.q_interval(), Interval::new(lo, hi));
        assert_eq!(j.qd_max(), v);
    }
    assert_eq!(r.qd_box()[2], Interval::new(-0.5, 0.5));
    // v̄ is the quill's 0.5 m/s; defaults sup‖q̇d‖ = ½ v̄ and sup‖q̈d‖ = 2 s⁻¹ · sup‖q̇d‖.
    assert_eq!(r.velocity_ball_radius(), 0.5);
    assert_eq!(r.ref_qd_max(), 0.25);
    assert_eq!(r.ref_qdd_max(), 0.5);
    // 10 % of the quill's 0.2 m range.
    assert!((r.position_margin(2).unwrap() - 0.02).abs() < 1e-15);
}

#[test]
fn overrides_replace_the_urdf_speeds() {
    let robot = example("scara");
    let all = region(&robot, &with_speeds(SpeedLimits::All(2.0)));
    assert!(all.joints().iter().all(|j| j.qd_max() == 2.0));
    let each = region(
        &robot,
        &with_speeds(SpeedLimits::PerJoint(vec![1.0, 2.0, 0.25, 4.0])),
    );
    let speeds: Vec<f64> = each.joints().iter().map(|j| j.qd_max()).collect();
    assert_eq!(speeds, [1.0, 2.0, 0.25, 4.0]);
    assert_eq!(each.velocity_ball_radius(), 0.25);
    let given = RegionSettings {
        ref_qd_max: Some(0.2),
        ref_qdd_max: Some(7.0),
        position_margin: 0.0,
        ..with_speeds(SpeedLimits::All(1.0))
    };
    let r = region(&robot, &given);
    assert_eq!((r.ref_qd_max(), r.ref_qdd_max()), (0.2, 7.0));
    assert_eq!(r.position_margin(0), Some(0.0));
}

#[test]
fn contains_checks_both_boxes() {
    let r = region(&example("planar_2link"), &RegionSettings::default());
    assert!(r.contains(&[PI, -PI], &[3.0, -3.0]));
    assert!(!r.contains(&[0.0, 0.0], &[3.0, 3.000001]));
    assert!(!r.contains(&[3.2, 0.0], &[0.0, 0.0]));
    assert!(!r.contains(&[0.0], &[0.0]));
}

#[test]
fn a_continuous_joint_ranges_over_one_whole_period() {
    let robot = chain(&[
        ("continuous", r#"<limit velocity="2" effort="1"/>"#),
        ("revolute", LIMITED),
    ]);
    let r = region(&robot, &RegionSettings::default());
    assert_eq!(r.joints()[0].range(), JointRange::FullTurn);
    let turn = r.joints()[0].q_interval();
    // The box covers the real [−π, π] (f64 π is below π, so the endpoints are one ulp out).
    assert!(turn.lo < -PI && turn.hi > PI && turn.hi - turn.lo >= TAU);
    assert_eq!(r.position_margin(0), None);
    assert!((r.position_margin(1).unwrap() - 0.3).abs() < 1e-15);
    assert!(periodic_in(&robot, 0), "the full turn is not a period");
}

#[test]
fn a_revolute_joint_without_limits_ranges_over_the_full_turn() {
    let robot = chain(&[("revolute", r#"<limit velocity="2" effort="1"/>"#)]);
    let r = region(&robot, &RegionSettings::default());
    assert_eq!(r.joints()[0].range(), JointRange::FullTurn);
}

#[test]
fn an_integer_mimic_keeps_the_full_turn_a_period() {
    let robot = chain(&[
        ("continuous", r#"<limit velocity="2" effort="1"/>"#),
        (
            "revolute",
            r#"<mimic joint="j1" multiplier="-2" offset="0.3"/>"#,
        ),
    ]);
    let r = region(&robot, &RegionSettings::default());
    assert_eq!(r.joints()[0].range(), JointRange::FullTurn);
    assert!(periodic_in(&robot, 0), "the full turn is not a period");
}

// One test per RegionError, each with its exact sentence.

#[test]
fn no_joints() {
    let robot = Robot {
        joints: Vec::new(),
        ..chain(&[("revolute", LIMITED)])
    };
    assert_eq!(
        error(&robot, &RegionSettings::default()),
        "the robot has no movable joint, so the region R has no coordinates"
    );
}

#[test]
fn invalid_position_limits() {
    let mut robot = chain(&[("revolute", LIMITED)]);
    robot.joints[0].limits.position = Some((1.0, f64::INFINITY));
    assert_eq!(
        error(&robot, &RegionSettings::default()),
        "joint 'j1' has position limits [1, inf], which are not a finite range with lower ≤ upper"
    );
}

#[test]
fn unlimited_prismatic() {
    let robot = chain(&[("prismatic", r#"<limit velocity="1" effort="1"/>"#)]);
    assert_eq!(
        error(&robot, &RegionSettings::default()),
        "joint 'j1' is prismatic without position limits, so the region R has no range for it: \
         state <limit lower=\"..\" upper=\"..\"> in the URDF"
    );
}

#[test]
fn full_turn_with_non_integer_mimic() {
    let robot = chain(&[
        ("continuous", r#"<limit velocity="2" effort="1"/>"#),
        ("revolute", r#"<mimic joint="j1" multiplier="0.5"/>"#),
    ]);
    // The refusal is justified: the dynamics are not 2π-periodic in j1.
    assert!(!periodic_in(&robot, 0));
    assert_eq!(
        error(&robot, &RegionSettings::default()),
        "joint 'j1' has no position limits and ranges over the full turn, but mimic joint 'j2' \
         follows it with multiplier 0.5, which is not an integer, so the dynamics are not \
         2π-periodic in 'j1': make 'j1' a revolute joint with position limits"
    );
}

#[test]
fn full_turn_driving_a_prismatic_mimic() {
    let robot = chain(&[
        ("continuous", r#"<limit velocity="2" effort="1"/>"#),
        (
            "prismatic",
            r#"<axis xyz="1 0 0"/><limit lower="0" upper="1" velocity="1" effort="1"/>
               <mimic joint="j1" multiplier="1"/>"#,
        ),
    ]);
    assert!(!periodic_in(&robot, 0));
    assert_eq!(
        error(&robot, &RegionSettings::default()),
        "joint 'j1' has no position limits and ranges over the full turn, but prismatic mimic \
         joint 'j2' follows it with multiplier 1, so the dynamics are not 2π-periodic in 'j1': \
         make 'j1' a revolute joint with position limits"
    );
}

#[test]
fn no_speed_limit() {
    let robot = chain(&[
        ("revolute", LIMITED),
        (
            "revolute",
            r#"<limit lower="0" upper="1" velocity="0" effort="1"/>"#,
        ),
    ]);
    assert_eq!(
        error(&robot, &RegionSettings::default()),
        "joint 'j2' states no usable velocity limit: give one in its <limit velocity=\"..\"> or \
         with --qd-max"
    );
}

#[test]
fn invalid_speed() {
    let robot = chain(&[("revolute", LIMITED)]);
    assert_eq!(
        error(&robot, &with_speeds(SpeedLimits::All(0.0))),
        "--qd-max 0 is not a positive finite speed"
    );
}

#[test]
fn invalid_joint_speed() {
    let robot = chain(&[("revolute", LIMITED), ("revolute", LIMITED)]);
    assert_eq!(
        error(
            &robot,
            &with_speeds(SpeedLimits::PerJoint(vec![1.0, f64::NAN]))
        ),
        "--qd-max gives NaN for joint 'j2', which is not a positive finite speed"
    );
}

#[test]
fn speed_count() {
    let robot = chain(&[("revolute", LIMITED), ("revolute", LIMITED)]);
    assert_eq!(
        error(
            &robot,
            &with_speeds(SpeedLimits::PerJoint(vec![1.0, 2.0, 3.0]))
        ),
        "--qd-max lists 3 speeds but the robot has 2 joints (j1, j2)"
    );
}

#[test]
fn invalid_ref_speed() {
    let settings = RegionSettings {
        ref_qd_max: Some(-0.5),
        ..RegionSettings::default()
    };
    assert_eq!(
        error(&chain(&[("revolute", LIMITED)]), &settings),
        "--ref-qd-max -0.5 is not a non-negative finite speed"
    );
}

#[test]
fn ref_speed_not_below_the_ball() {
    let robot = chain(&[
        ("revolute", LIMITED),
        (
            "revolute",
            r#"<limit lower="0" upper="1" velocity="1.5" effort="1"/>"#,
        ),
    ]);
    let settings = RegionSettings {
        ref_qd_max: Some(1.5),
        ..RegionSettings::default()
    };
    assert_eq!(
        error(&robot, &settings),
        "--ref-qd-max 1.5 is not below the velocity-ball radius 1.5 (the speed limit of joint \
         'j2', the smallest), so r0 ≤ 0 and no start is certified"
    );
}

#[test]
fn invalid_ref_acceleration() {
    let settings = RegionSettings {
        ref_qdd_max: Some(f64::INFINITY),
        ..RegionSettings::default()
    };
    assert_eq!(
        error(&chain(&[("revolute", LIMITED)]), &settings),
        "--ref-qdd-max inf is not a non-negative finite acceleration"
    );
}

#[test]
fn invalid_position_margin() {
    let settings = RegionSettings {
        position_margin: 0.5,
        ..RegionSettings::default()
    };
    assert_eq!(
        error(&chain(&[("revolute", LIMITED)]), &settings),
        "--ref-q-margin 0.5 is not a fraction of each joint's range in [0, 0.5)"
    );
}

/// The box the bounds search cuts a side wider than a turn to one turn where M is 2π-periodic
/// in the coordinate (checked on the numeric M), and keeps every other side: a narrow
/// revolute joint, a wide prismatic one and a wide master of a non-integer mimic, in which M
/// is not periodic.
#[test]
fn the_bound_box_cuts_sides_wider_than_a_turn_where_the_dynamics_are_periodic() {
    let wide = r#"<limit lower="-6.5" upper="6.3" velocity="3" effort="1"/>"#;
    let robot = chain(&[
        ("revolute", wide),
        ("revolute", LIMITED),
        (
            "prismatic",
            r#"<limit lower="-8" upper="8" velocity="1" effort="1"/>"#,
        ),
        ("revolute", wide),
        ("revolute", r#"<mimic joint="j4" multiplier="0.5"/>"#),
    ]);
    let r = region(&robot, &RegionSettings::default());
    let (full, cut) = (r.q_box(), r.bound_box());
    assert_eq!(cut.len(), 4);
    assert!(periodic_in(&robot, 0) && !periodic_in(&robot, 3));
    // One turn about the midpoint −0.1 of [−6.5, 6.3].
    assert!(
        cut[0].lo <= -0.1 - PI && cut[0].hi >= -0.1 + PI,
        "{:?}",
        cut[0]
    );
    assert!(cut[0].hi - cut[0].lo <= TAU + 1e-14, "{:?}", cut[0]);
    for k in 1..4 {
        assert_eq!(cut[k], full[k], "side {k}");
    }
}

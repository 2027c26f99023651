//! Chain selection, locks and mimic reduction, against hand-computed lumped
//! masses, centres of mass and origins, and the selection errors (§3).

use dob_design::robot::{load_str, Coord, LoadError, Robot, Selection};
use nalgebra::Vector3;

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * (1.0 + a.abs().max(b.abs()))
}

fn assert_vec(actual: &Vector3<f64>, expected: [f64; 3]) {
    for k in 0..3 {
        assert!(close(actual[k], expected[k]), "{actual:?} != {expected:?}");
    }
}

fn link(name: &str, m: f64, com: [f64; 3]) -> String {
    format!(
        r#"<link name="{name}"><inertial><origin xyz="{} {} {}"/><mass value="{m}"/>
        <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>"#,
        com[0], com[1], com[2]
    )
}

fn joint(
    name: &str,
    kind: &str,
    parent: &str,
    child: &str,
    xyz: &str,
    axis: &str,
    extra: &str,
) -> String {
    format!(
        r#"<joint name="{name}" type="{kind}"><origin xyz="{xyz}"/><parent link="{parent}"/>
        <child link="{child}"/><axis xyz="{axis}"/>{extra}
        <limit lower="-3" upper="3" effort="10" velocity="1"/></joint>"#
    )
}

/// base —j1(z)→ L1 —s1(x)→ S (side branch); L1 —j2(y)→ L2 —j3(y)→ L3 —j4(prismatic z)→ L4
/// —tcp(fixed)→ tool.
fn tree() -> String {
    [
        r#"<robot name="sel"><link name="base"/><link name="tool"/>"#.to_owned(),
        link("L1", 1.0, [0.0, 0.0, 0.1]),
        link("S", 0.5, [0.0, 0.2, 0.0]),
        link("L2", 2.0, [0.0, 0.0, 0.15]),
        link("L3", 1.5, [0.1, 0.0, 0.0]),
        link("L4", 0.5, [0.0, 0.0, 0.05]),
        joint("j1", "revolute", "base", "L1", "0 0 0", "0 0 1", ""),
        joint("s1", "revolute", "L1", "S", "0.1 0 0.2", "1 0 0", ""),
        joint("j2", "revolute", "L1", "L2", "0 0 0.3", "0 1 0", ""),
        joint("j3", "revolute", "L2", "L3", "0 0 0.3", "0 1 0", ""),
        joint("j4", "prismatic", "L3", "L4", "0 0 0.1", "0 0 1", ""),
        joint("tcp", "fixed", "L4", "tool", "0 0 0.1", "1 0 0", ""),
        "</robot>".to_owned(),
    ]
    .concat()
}

fn select(base: Option<&str>, tip: Option<&str>, locks: &[(&str, f64)]) -> Selection {
    Selection {
        base: base.map(str::to_owned),
        tip: tip.map(str::to_owned),
        locks: locks.iter().map(|(j, v)| ((*j).to_owned(), *v)).collect(),
    }
}

fn load(text: &str, selection: &Selection) -> Result<Robot, LoadError> {
    load_str(text, "test.urdf", selection)
}

fn names(robot: &Robot) -> Vec<&str> {
    robot.joints.iter().map(|j| j.name.as_str()).collect()
}

/// Mass-weighted mean of `(mass, com)` parts.
fn lumped(parts: &[(f64, [f64; 3])]) -> (f64, [f64; 3]) {
    let m: f64 = parts.iter().map(|p| p.0).sum();
    let c = [0, 1, 2].map(|k| parts.iter().map(|p| p.0 * p.1[k]).sum::<f64>() / m);
    (m, c)
}

#[test]
fn without_selection_every_joint_moves() {
    let robot = load(&tree(), &Selection::default()).unwrap();
    assert_eq!(names(&robot), ["j1", "s1", "j2", "j3", "j4"]);
    assert_eq!(robot.base, "base");
}

#[test]
fn a_tip_lumps_side_branches_and_what_lies_beyond() {
    let robot = load(&tree(), &select(None, Some("L2"), &[])).unwrap();
    assert_eq!(names(&robot), ["j1", "j2"]);
    // L1 carries S at s1 = 0; L2 carries L3 and L4 at j3 = j4 = 0.
    let (m, c) = lumped(&[(1.0, [0.0, 0.0, 0.1]), (0.5, [0.1, 0.2, 0.2])]);
    assert!(close(robot.bodies[0].inertia.mass, m));
    assert_vec(&robot.bodies[0].inertia.com, c);
    let (m, c) = lumped(&[
        (2.0, [0.0, 0.0, 0.15]),
        (1.5, [0.1, 0.0, 0.3]),
        (0.5, [0.0, 0.0, 0.45]),
    ]);
    assert!(close(robot.bodies[1].inertia.mass, m));
    assert_vec(&robot.bodies[1].inertia.com, c);
}

#[test]
fn locks_fold_the_joint_transform_into_the_lumped_body() {
    let (a, b, d) = (0.5_f64, 0.4_f64, 0.05);
    let robot = load(
        &tree(),
        &select(None, Some("L2"), &[("s1", a), ("j3", b), ("j4", d)]),
    )
    .unwrap();
    assert_eq!(names(&robot), ["j1", "j2"]);
    // s1 turns S about x by a; j3 turns L3 (and L4) about y by b; j4 slides L4 by d along z.
    let s = [0.1, 0.2 * a.cos(), 0.2 + 0.2 * a.sin()];
    assert_vec(
        &robot.bodies[0].inertia.com,
        lumped(&[(1.0, [0.0, 0.0, 0.1]), (0.5, s)]).1,
    );
    let l3 = [0.1 * b.cos(), 0.0, 0.3 - 0.1 * b.sin()];
    let z4 = 0.1 + d + 0.05; // L4's centre of mass along L3's z
    let l4 = [z4 * b.sin(), 0.0, 0.3 + z4 * b.cos()];
    let (_, c) = lumped(&[(2.0, [0.0, 0.0, 0.15]), (1.5, l3), (0.5, l4)]);
    assert_vec(&robot.bodies[1].inertia.com, c);
}

#[test]
fn a_base_makes_the_chain_start_there() {
    let robot = load(&tree(), &select(Some("L1"), Some("L3"), &[])).unwrap();
    assert_eq!(names(&robot), ["j2", "j3"]);
    assert_eq!(robot.base, "L1");
    assert_eq!(robot.bodies[0].parent, None);
    assert_vec(&robot.bodies[0].origin.translation, [0.0, 0.0, 0.3]);
    let (m, c) = lumped(&[(1.5, [0.1, 0.0, 0.0]), (0.5, [0.0, 0.0, 0.15])]);
    assert!(close(robot.bodies[1].inertia.mass, m));
    assert_vec(&robot.bodies[1].inertia.com, c);

    let robot = load(&tree(), &select(Some("L1"), None, &[])).unwrap();
    assert_eq!(names(&robot), ["s1", "j2", "j3", "j4"]);
}

#[test]
fn a_locked_first_joint_turns_the_origins_below_it() {
    let t = 0.3_f64;
    let robot = load(&tree(), &select(None, None, &[("j1", t)])).unwrap();
    assert_eq!(names(&robot), ["s1", "j2", "j3", "j4"]);
    assert_eq!(robot.bodies[0].parent, None);
    assert_vec(
        &robot.bodies[0].origin.translation,
        [0.1 * t.cos(), 0.1 * t.sin(), 0.2],
    );
}

#[test]
fn selection_errors_name_the_option_and_value() {
    let cases: [(Selection, &str); 8] = [
        (
            select(Some("L2"), Some("S"), &[]),
            "--tip S is not below --base L2: the tip must be a descendant of the base link",
        ),
        (
            select(Some("nowhere"), None, &[]),
            "--base nowhere: no link is named 'nowhere'",
        ),
        (
            select(None, Some("L9"), &[]),
            "--tip L9: no link is named 'L9'",
        ),
        (
            select(None, None, &[("j9", 0.0)]),
            "--lock j9=0.0: no joint is named 'j9'",
        ),
        (
            select(None, None, &[("tcp", 0.0)]),
            "--lock tcp=0.0: joint 'tcp' is fixed already",
        ),
        (
            select(None, None, &[("j2", 4.0)]),
            "--lock j2=4.0: the value is outside the joint's limits [-3.0, 3.0]",
        ),
        (
            select(None, None, &[("j2", 0.0), ("j2", 1.0)]),
            "--lock j2: the joint is locked twice",
        ),
        (
            select(None, None, &[("j2", f64::NAN)]),
            "--lock j2=NaN: the value is not finite",
        ),
    ];
    for (selection, expected) in cases {
        let e = load(&tree(), &selection).unwrap_err();
        assert_eq!(e.to_string(), format!("test.urdf: {expected}"));
    }
    let all: Vec<(&str, f64)> = ["j1", "s1", "j2", "j3", "j4"].map(|j| (j, 0.1)).to_vec();
    let e = load(&tree(), &select(None, None, &all)).unwrap_err();
    assert_eq!(
        e.to_string(),
        "test.urdf: no movable joint is left: dob needs at least one revolute, continuous or prismatic joint"
    );
}

/// base —arm(z)→ hand; hand —f2 (mimics f1: −1, 0.01), f1 (prismatic y), f3 (revolute x, mimics
/// f2: 2, 0.5), f4 (prismatic y, mimics f1 with the defaults); f2 comes before its master.
fn gripper() -> String {
    [
        r#"<robot name="grip"><link name="base"/>"#.to_owned(),
        link("hand", 1.0, [0.0, 0.0, 0.1]),
        link("finger1", 0.1, [0.0, 0.01, 0.02]),
        link("finger2", 0.1, [0.0, -0.01, 0.02]),
        link("knuckle", 0.05, [0.0, 0.0, 0.01]),
        link("pad", 0.05, [0.0, 0.0, 0.0]),
        joint("arm", "revolute", "base", "hand", "0 0 0", "0 0 1", ""),
        joint(
            "f2",
            "prismatic",
            "hand",
            "finger2",
            "0 0 0.1",
            "0 1 0",
            r#"<mimic joint="f1" multiplier="-1" offset="0.01"/>"#,
        ),
        joint("f1", "prismatic", "hand", "finger1", "0 0 0.1", "0 1 0", ""),
        joint(
            "f3",
            "revolute",
            "hand",
            "knuckle",
            "0 0 0.15",
            "1 0 0",
            r#"<mimic joint="f2" multiplier="2" offset="0.5"/>"#,
        ),
        joint(
            "f4",
            "prismatic",
            "hand",
            "pad",
            "0 0 0.05",
            "0 1 0",
            r#"<mimic joint="f1"/>"#,
        ),
        "</robot>".to_owned(),
    ]
    .concat()
}

#[test]
fn mimic_joints_become_dependent_coordinates() {
    let robot = load(&gripper(), &Selection::default()).unwrap();
    assert_eq!(names(&robot), ["arm", "f1"]);
    let coords: Vec<Coord> = robot.bodies.iter().map(|b| b.coord).collect();
    assert_eq!(coords[0], Coord::Independent(0));
    assert_eq!(coords[2], Coord::Independent(1));
    let mimic = |c: Coord| match c {
        Coord::Mimic {
            master,
            multiplier,
            offset,
        } => (master, multiplier, offset),
        other => panic!("{other:?} is not a mimic"),
    };
    assert_eq!(mimic(coords[1]), (1, -1.0, 0.01));
    // q3 = 2 (−q1 + 0.01) + 0.5.
    let (master, multiplier, offset) = mimic(coords[3]);
    assert_eq!((master, multiplier), (1, -2.0));
    assert!(close(offset, 0.52));
    assert_eq!(mimic(coords[4]), (1, 1.0, 0.0));
    let q = robot.body_positions(&[0.3, 0.02]);
    let expected = [0.3, -0.01, 0.02, 0.48, 0.02];
    assert!(q.iter().zip(expected).all(|(a, b)| close(*a, b)), "{q:?}");
}

#[test]
fn locking_a_master_locks_its_dependents() {
    let robot = load(&gripper(), &select(None, None, &[("f1", 0.02)])).unwrap();
    assert_eq!(names(&robot), ["arm"]);
    assert_eq!(robot.bodies.len(), 1);
    // f2 = −0.02 + 0.01, f3 = −2 · 0.02 + 0.52 (about x), f4 = 0.02.
    let t = 0.48_f64;
    let (m, c) = lumped(&[
        (1.0, [0.0, 0.0, 0.1]),
        (0.1, [0.0, 0.03, 0.12]),
        (0.1, [0.0, -0.02, 0.12]),
        (0.05, [0.0, -0.01 * t.sin(), 0.15 + 0.01 * t.cos()]),
        (0.05, [0.0, 0.02, 0.05]),
    ]);
    assert!(close(robot.bodies[0].inertia.mass, m));
    assert_vec(&robot.bodies[0].inertia.com, c);
}

#[test]
fn a_dependent_joint_cannot_be_locked() {
    for dependent in ["f2", "f3"] {
        let e = load(&gripper(), &select(None, None, &[(dependent, 0.0)])).unwrap_err();
        assert_eq!(
            e.to_string(),
            format!("test.urdf: --lock {dependent}=0.0: joint '{dependent}' mimics joint 'f1', lock 'f1' instead")
        );
    }
}

#[test]
fn dependents_off_the_chain_are_held_by_their_relation() {
    let robot = load(&gripper(), &select(None, Some("finger1"), &[])).unwrap();
    assert_eq!(names(&robot), ["arm", "f1"]);
    assert_eq!(robot.bodies.len(), 2);
    // finger2 held at f2 = 0.01 on the hand, pad at 0, knuckle at 0.52.
    let t = 0.52_f64;
    let (m, c) = lumped(&[
        (1.0, [0.0, 0.0, 0.1]),
        (0.1, [0.0, 0.0, 0.12]),
        (0.05, [0.0, -0.01 * t.sin(), 0.15 + 0.01 * t.cos()]),
        (0.05, [0.0, 0.0, 0.05]),
    ]);
    assert!(close(robot.bodies[0].inertia.mass, m));
    assert_vec(&robot.bodies[0].inertia.com, c);
}

#[test]
fn a_light_joint_is_not_taken_for_a_massless_one() {
    // 0.1 g with tiny inertia, 10 cm off the axis, on a 4.5 kg arm.
    let text = tree().replace(
        "</robot>",
        &format!(
            "{}{}</robot>",
            r#"<link name="light"><inertial><origin xyz="0 0.1 0"/><mass value="0.0001"/>
               <inertia ixx="1e-10" ixy="0" ixz="0" iyy="1e-10" iyz="0" izz="1e-10"/></inertial></link>"#,
            joint("fine", "revolute", "tool", "light", "0 0 0", "1 0 0", "")
        ),
    );
    let robot = load(&text, &Selection::default()).unwrap();
    assert_eq!(robot.dof(), 6);
}

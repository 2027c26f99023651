//! Property test: mutated URDF text never makes the loader panic; it returns either
//! a robot satisfying the model's invariants or a one-line error naming the file.
//! 300 cases by default; `PROPTEST_CASES` overrides.

mod common;

use dob_design::robot::{load_str, Coord, Robot, Selection};
use proptest::prelude::*;

const ARM: &str = r#"<?xml version="1.0"?>
<robot name="arm">
  <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>
  <link name="base"><visual><geometry><mesh filename="package://arm/meshes/base.dae"/></geometry></visual></link>
  <link name="upper">
    <inertial><origin xyz="0 0 0.5" rpy="0.1 0 0"/><mass value="2"/>
      <inertia ixx="0.2" ixy="0.01" ixz="0" iyy="0.2" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="fore">
    <inertial><origin xyz="0 0 0.4"/><mass value="1"/>
      <inertia ixx="0.05" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.005"/></inertial>
  </link>
  <link name="tool"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="upper"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="2"/>
    <dynamics damping="0.1"/>
  </joint>
  <joint name="elbow" type="continuous">
    <origin xyz="0 0 1" rpy="0 0 0"/><parent link="upper"/><child link="fore"/><axis xyz="0 1 0"/>
    <limit effort="5" velocity="3"/>
  </joint>
  <joint name="flange" type="fixed">
    <origin xyz="0 0 0.8" rpy="0 1.57 0"/><parent link="fore"/><child link="tool"/>
  </joint>
  <transmission name="t"><joint name="shoulder"/><actuator name="m"/></transmission>
</robot>
"#;

const GRIPPER: &str = r#"<robot name="grip">
  <link name="base"/>
  <link name="hand"><inertial><origin xyz="0 0 0.1"/><mass value="1"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="left"><inertial><origin xyz="0 0.01 0.02"/><mass value="0.1"/>
    <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
  <link name="right"><inertial><origin xyz="0 -0.01 0.02"/><mass value="0.1"/>
    <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
  <joint name="arm" type="revolute"><parent link="base"/><child link="hand"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="finger_left" type="prismatic"><origin xyz="0 0 0.1"/><parent link="hand"/>
    <child link="left"/><axis xyz="0 1 0"/><limit lower="0" upper="0.04" effort="1" velocity="1"/></joint>
  <joint name="finger_right" type="prismatic"><origin xyz="0 0 0.1"/><parent link="hand"/>
    <child link="right"/><axis xyz="0 -1 0"/><limit lower="0" upper="0.04" effort="1" velocity="1"/>
    <mimic joint="finger_left" multiplier="1" offset="0"/></joint>
  <ros2_control name="s" type="system"><joint name="arm"><command_interface name="effort"/></joint></ros2_control>
</robot>
"#;

const SEEDS: [&str; 2] = [ARM, GRIPPER];

/// Replacements for a number or a joint type.
const NUMBERS: [&str; 12] = [
    "nan", "inf", "-inf", "1e400", "-1", "0", "-0", "1e-300", "abc", "", "1 2", "1e308",
];
const TYPES: [&str; 9] = [
    "revolute",
    "continuous",
    "prismatic",
    "fixed",
    "floating",
    "planar",
    "spherical",
    "hinge",
    "",
];
const CHARS: [char; 12] = [
    '<', '>', '"', '/', '=', ' ', '\n', 'x', '0', '-', 'é', '\u{0}',
];

/// One mutation: `(what, where, how long, which replacement)`.
type Mutation = (u8, usize, usize, usize);

fn mutate(seed: &str, mutations: &[Mutation]) -> String {
    let mut text = seed.to_owned();
    for &(what, at, len, pick) in mutations {
        let chars: Vec<char> = text.chars().collect();
        let lines: Vec<&str> = text.lines().collect();
        let a = at % (chars.len() + 1);
        let b = (a + len).min(chars.len());
        let line = at % lines.len().max(1);
        text = match what % 8 {
            // Delete, duplicate or replace characters.
            0 => chars[..a].iter().chain(&chars[b..]).collect(),
            1 => chars[..b].iter().chain(&chars[a..]).collect(),
            2 => {
                let mut c = chars.clone();
                if a < c.len() {
                    c[a] = CHARS[pick % CHARS.len()];
                }
                c.into_iter().collect()
            }
            // Delete or duplicate a line.
            3 | 4 => {
                let mut l: Vec<&str> = lines.clone();
                if line < l.len() {
                    if what % 8 == 3 {
                        l.remove(line);
                    } else {
                        l.insert(line, lines[line]);
                    }
                }
                l.join("\n")
            }
            // Replace the n-th number-like quoted value, or the n-th joint type.
            5 => replace_nth_value(&text, pick, NUMBERS[at % NUMBERS.len()], |v| {
                v.chars()
                    .next()
                    .is_some_and(|c| c.is_ascii_digit() || c == '-')
            }),
            6 => replace_nth_type(&text, pick, TYPES[at % TYPES.len()]),
            // Negate a mass.
            _ => text.replacen("<mass value=\"", "<mass value=\"-", 1 + pick % 3),
        };
    }
    text
}

/// Replaces the `n`-th (cyclically) attribute value accepted by `accept` with `new`.
fn replace_nth_value(text: &str, n: usize, new: &str, accept: impl Fn(&str) -> bool) -> String {
    let parts: Vec<&str> = text.split('"').collect();
    let candidates: Vec<usize> = (1..parts.len())
        .step_by(2)
        .filter(|&i| accept(parts[i]))
        .collect();
    if candidates.is_empty() {
        return text.to_owned();
    }
    let target = candidates[n % candidates.len()];
    parts
        .iter()
        .enumerate()
        .map(|(i, p)| if i == target { new } else { p })
        .collect::<Vec<_>>()
        .join("\"")
}

fn replace_nth_type(text: &str, n: usize, new: &str) -> String {
    let parts: Vec<&str> = text.split(" type=\"").collect();
    if parts.len() < 2 {
        return text.to_owned();
    }
    let k = 1 + n % (parts.len() - 1);
    let mut out = parts[0].to_owned();
    for (i, part) in parts.iter().enumerate().skip(1) {
        out.push_str(" type=\"");
        if i == k {
            let end = part.find('"').unwrap_or(0);
            out.push_str(new);
            out.push_str(&part[end..]);
        } else {
            out.push_str(part);
        }
    }
    out
}

/// The model invariants the loader promises (`Robot` doc).
fn check_invariants(robot: &Robot) {
    assert!(robot.dof() > 0);
    for (i, body) in robot.bodies.iter().enumerate() {
        assert!(body.parent.map_or(true, |p| p < i), "parent after child");
        assert!((body.axis.norm() - 1.0).abs() < 1e-12);
        assert!(body.inertia.mass >= 0.0 && body.inertia.mass.is_finite());
        match body.coord {
            Coord::Independent(j) => assert_eq!(robot.joints[j].body, i),
            Coord::Mimic { master, .. } => assert!(master < robot.dof()),
        }
    }
    for (j, joint) in robot.joints.iter().enumerate() {
        assert_eq!(robot.bodies[joint.body].coord, Coord::Independent(j));
    }
}

proptest! {
    #![proptest_config(common::proptest_config(common::fuzz_cases()))]

    #[test]
    fn mutated_urdf_never_panics(
        seed in 0..SEEDS.len(),
        mutations in proptest::collection::vec((any::<u8>(), any::<usize>(), 0usize..40, any::<usize>()), 1..5),
        select in 0u8..3,
    ) {
        let text = mutate(SEEDS[seed], &mutations);
        let selection = match select {
            0 => Selection::default(),
            1 => Selection { tip: Some("fore".into()), locks: vec![("shoulder".into(), 0.5)], ..Selection::default() },
            _ => Selection { base: Some("hand".into()), locks: vec![("finger_left".into(), 0.01)], ..Selection::default() },
        };
        match load_str(&text, "fuzz.urdf", &selection) {
            Ok(robot) => check_invariants(&robot),
            Err(e) => {
                let message = e.to_string();
                prop_assert!(message.starts_with("fuzz.urdf: "), "{}", message);
                prop_assert!(!message.contains('\n'), "{}", message);
            }
        }
    }
}

#[test]
fn the_seeds_load() {
    for seed in SEEDS {
        check_invariants(&load_str(seed, "seed.urdf", &Selection::default()).unwrap());
    }
}

//! The pre-validation pass over the XML, run before urdf-rs sees the text.
//!
//! urdf-rs reads numbers leniently (a vector `1 x 2 3` becomes `[1, 2, 3]`, `nan` is a number),
//! fails with messages that name no element, and parses parts dob ignores (visuals, materials,
//! `<dynamics>`, …) strictly enough to reject files over them. This pass checks every element and
//! number dob uses, with a message naming the element, and blanks out everything else, so that
//! urdf-rs only reads the kinematic and inertial elements. Nothing a URDF references (meshes,
//! `package://` URIs) is opened.

use roxmltree::{Document, Node, ParsingOptions};

use super::error::LoadErrorKind;

/// The checked text and what urdf-rs does not tell.
pub(super) struct Checked {
    /// The input with every ignored element replaced by spaces (line breaks kept).
    pub reduced: String,
    /// Per top-level `<joint>`, in document order: does its `<limit>` state `lower` or `upper`?
    pub states_position: Vec<bool>,
}

/// The joint types of the URDF specification; dob supports the first four.
const SUPPORTED_TYPES: [&str; 4] = ["revolute", "continuous", "prismatic", "fixed"];
const UNSUPPORTED_TYPES: [&str; 3] = ["floating", "planar", "spherical"];

/// Children of `<joint>` that dob reads; all others (`<dynamics>`, `<calibration>`,
/// `<safety_controller>`, …) are blanked out.
const JOINT_CHILDREN: [&str; 6] = ["origin", "parent", "child", "axis", "limit", "mimic"];

pub(super) fn check(text: &str) -> Result<Checked, LoadErrorKind> {
    let options = ParsingOptions {
        allow_dtd: true,
        ..ParsingOptions::default()
    };
    let doc = Document::parse_with_options(text, options)
        .map_err(|e| LoadErrorKind::MalformedXml(e.to_string()))?;
    let robot = doc.root_element();
    if robot.tag_name().name() != "robot" {
        return Err(LoadErrorKind::NotRobot(robot.tag_name().name().to_owned()));
    }
    let mut blank = Vec::new();
    let mut states_position = Vec::new();
    for node in robot.children().filter(Node::is_element) {
        match urdf_name(node) {
            Some("link") => check_link(node, &mut blank)?,
            Some("joint") => states_position.push(check_joint(node, &mut blank)?),
            _ => blank.push(node.range()),
        }
    }
    let mut bytes = text.as_bytes().to_vec();
    for range in blank {
        for b in &mut bytes[range] {
            if *b != b'\n' {
                *b = b' ';
            }
        }
    }
    // Every blanked byte became ASCII, so the text is still UTF-8; the fallback is never taken.
    let reduced = String::from_utf8(bytes).unwrap_or_else(|_| text.to_owned());
    Ok(Checked {
        reduced,
        states_position,
    })
}

/// `<link name="..">`: only `<inertial>` is kept.
fn check_link(link: Node, blank: &mut Vec<std::ops::Range<usize>>) -> Result<(), LoadErrorKind> {
    let owner = format!("link '{}'", name_of(link)?);
    let mut inertial_seen = false;
    for child in link.children().filter(Node::is_element) {
        if urdf_name(child) != Some("inertial") {
            blank.push(child.range());
            continue;
        }
        if inertial_seen {
            return Err(repeated(&owner, "inertial"));
        }
        inertial_seen = true;
        let owner = format!("{owner} <inertial>");
        if let Some(origin) = single(child, "origin", &owner)? {
            check_origin(origin, &owner)?;
        }
        let mass = required(child, "mass", &owner)?;
        if require_numbers(mass, &owner, "value", 1)?[0] < 0.0 {
            return Err(LoadErrorKind::NegativeMass {
                element: described(mass, &owner, &["value"]),
            });
        }
        let inertia = required(child, "inertia", &owner)?;
        for attribute in ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"] {
            require_numbers(inertia, &owner, attribute, 1)?;
        }
        for other in child.children().filter(Node::is_element) {
            if !matches!(urdf_name(other), Some("origin" | "mass" | "inertia")) {
                blank.push(other.range());
            }
        }
    }
    Ok(())
}

/// `<joint name=".." type="..">`; returns whether its `<limit>` states a position range.
fn check_joint(
    joint: Node,
    blank: &mut Vec<std::ops::Range<usize>>,
) -> Result<bool, LoadErrorKind> {
    let name = name_of(joint)?;
    let owner = format!("joint '{name}'");
    let kind = joint
        .attribute("type")
        .ok_or_else(|| missing_attribute(&owner, "type"))?;
    if UNSUPPORTED_TYPES.contains(&kind) {
        return Err(LoadErrorKind::UnsupportedJointType {
            joint: name.to_owned(),
            kind: kind.to_owned(),
        });
    }
    if !SUPPORTED_TYPES.contains(&kind) {
        return Err(LoadErrorKind::UnknownJointType {
            joint: name.to_owned(),
            kind: kind.to_owned(),
        });
    }
    for child in joint.children().filter(Node::is_element) {
        if !urdf_name(child).is_some_and(|n| JOINT_CHILDREN.contains(&n)) {
            blank.push(child.range());
        }
    }
    if let Some(origin) = single(joint, "origin", &owner)? {
        check_origin(origin, &owner)?;
    }
    for role in ["parent", "child"] {
        let link = required(joint, role, &owner)?;
        if link.attribute("link").is_none() {
            return Err(missing_attribute(&described(link, &owner, &[]), "link"));
        }
    }
    if let Some(axis) = single(joint, "axis", &owner)? {
        let xyz = require_numbers(axis, &owner, "xyz", 3)?;
        if kind != "fixed" && xyz.iter().all(|&x| x == 0.0) {
            return Err(LoadErrorKind::ZeroAxis {
                element: described(axis, &owner, &["xyz"]),
            });
        }
    }
    let mut states_position = false;
    if let Some(limit) = single(joint, "limit", &owner)? {
        for attribute in ["effort", "velocity"] {
            if require_numbers(limit, &owner, attribute, 1)?[0] < 0.0 {
                return Err(LoadErrorKind::NegativeLimit {
                    element: described(limit, &owner, &[attribute]),
                });
            }
        }
        // URDF: an unstated bound is 0.
        let lower = numbers(limit, &owner, "lower", 1)?;
        let upper = numbers(limit, &owner, "upper", 1)?;
        states_position = lower.is_some() || upper.is_some();
        let bound = |b: Option<Vec<f64>>| b.map_or(0.0, |b| b[0]);
        if kind != "continuous" && bound(lower) > bound(upper) {
            return Err(LoadErrorKind::LowerAboveUpper {
                element: described(limit, &owner, &["lower", "upper"]),
            });
        }
    }
    if let Some(mimic) = single(joint, "mimic", &owner)? {
        if mimic.attribute("joint").is_none() {
            return Err(missing_attribute(&described(mimic, &owner, &[]), "joint"));
        }
        numbers(mimic, &owner, "multiplier", 1)?;
        numbers(mimic, &owner, "offset", 1)?;
    }
    Ok(states_position)
}

/// The name of a URDF element: the local name of an element in the namespace of `<robot>`
/// (none for e.g. `<xacro:macro>`, which is ignored like any unknown element).
fn urdf_name<'a>(node: Node<'a, '_>) -> Option<&'a str> {
    let robot = node.document().root_element();
    (node.tag_name().namespace() == robot.tag_name().namespace()).then(|| node.tag_name().name())
}

/// `<origin xyz rpy [quat_xyzw]>`, each optional.
fn check_origin(origin: Node, owner: &str) -> Result<(), LoadErrorKind> {
    numbers(origin, owner, "xyz", 3)?;
    numbers(origin, owner, "rpy", 3)?;
    numbers(origin, owner, "quat_xyzw", 4)?;
    Ok(())
}

/// The `name` attribute of a `<link>` or `<joint>`, or an error naming its line.
fn name_of<'a>(node: Node<'a, '_>) -> Result<&'a str, LoadErrorKind> {
    match node.attribute("name") {
        Some(name) if !name.is_empty() => Ok(name),
        _ => {
            let line = node.document().text_pos_at(node.range().start).row;
            Err(missing_attribute(
                &format!("the <{}> at line {line}", node.tag_name().name()),
                "name",
            ))
        }
    }
}

/// Like [`numbers`], and the attribute must be present.
fn require_numbers(
    node: Node,
    owner: &str,
    attribute: &str,
    count: usize,
) -> Result<Vec<f64>, LoadErrorKind> {
    numbers(node, owner, attribute, count)?
        .ok_or_else(|| missing_attribute(&described(node, owner, &[]), attribute))
}

/// The `count` finite numbers of attribute `attribute` of `node`, if present.
fn numbers(
    node: Node,
    owner: &str,
    attribute: &str,
    count: usize,
) -> Result<Option<Vec<f64>>, LoadErrorKind> {
    let Some(value) = node.attribute(attribute) else {
        return Ok(None);
    };
    let element = || described(node, owner, &[attribute]);
    let tokens: Vec<&str> = value.split_whitespace().collect();
    let mut values = Vec::with_capacity(tokens.len());
    for token in &tokens {
        match token.parse::<f64>() {
            Err(_) => {
                return Err(LoadErrorKind::NotANumber {
                    element: element(),
                    token: (*token).to_owned(),
                })
            }
            Ok(x) if !x.is_finite() => {
                return Err(LoadErrorKind::NotFinite {
                    element: element(),
                    token: (*token).to_owned(),
                })
            }
            Ok(x) => values.push(x),
        }
    }
    if tokens.len() != count {
        return Err(LoadErrorKind::WrongCount {
            element: element(),
            expected: count,
            found: tokens.len(),
        });
    }
    Ok(Some(values))
}

/// The element as written, with those of `attributes` it has: `joint 'elbow' <limit lower="1">`.
fn described(node: Node, owner: &str, attributes: &[&str]) -> String {
    let mut tag = format!("<{}", node.tag_name().name());
    for attribute in attributes {
        if let Some(value) = node.attribute(*attribute) {
            tag.push_str(&format!(" {attribute}=\"{value}\""));
        }
    }
    tag.push('>');
    within(owner, &tag)
}

/// An element named inside its owner: `joint 'elbow' <axis>`, `link 'arm' <inertial><mass>`
/// (no space after an owner that is itself an element).
fn within(owner: &str, element: &str) -> String {
    if owner.ends_with('>') {
        format!("{owner}{element}")
    } else {
        format!("{owner} {element}")
    }
}

/// The only child element named `tag`, if any.
fn single<'a, 'i>(
    node: Node<'a, 'i>,
    tag: &str,
    owner: &str,
) -> Result<Option<Node<'a, 'i>>, LoadErrorKind> {
    let mut found = node
        .children()
        .filter(|c| c.is_element() && urdf_name(*c) == Some(tag));
    let first = found.next();
    if found.next().is_some() {
        return Err(repeated(owner, tag));
    }
    Ok(first)
}

fn required<'a, 'i>(
    node: Node<'a, 'i>,
    tag: &str,
    owner: &str,
) -> Result<Node<'a, 'i>, LoadErrorKind> {
    single(node, tag, owner)?.ok_or_else(|| LoadErrorKind::MissingElement {
        owner: owner.to_owned(),
        child: tag.to_owned(),
    })
}

fn repeated(owner: &str, child: &str) -> LoadErrorKind {
    LoadErrorKind::RepeatedElement {
        owner: owner.to_owned(),
        child: child.to_owned(),
    }
}

fn missing_attribute(element: &str, attribute: &str) -> LoadErrorKind {
    LoadErrorKind::MissingAttribute {
        element: element.to_owned(),
        attribute: attribute.to_owned(),
    }
}

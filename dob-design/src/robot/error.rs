//! Why a URDF file cannot become a [`Robot`](super::Robot): one sentence naming the file, the
//! element and the value at fault.

use std::fmt;

/// A URDF file that cannot be loaded. `Display` is one sentence on one line, `FILE: what is
/// wrong`, e.g.
/// `robot.urdf: link 'forearm': inertia matrix is not positive semidefinite (eigenvalue -0.2)`
/// (control characters quoted from the file are escaped).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{}: {}", one_line(.file), one_line(&.kind.to_string()))]
pub struct LoadError {
    /// The file label given to the loader (the path as given for [`load_file`](super::load_file)).
    pub file: String,
    pub kind: LoadErrorKind,
}

/// What is wrong; `element` strings name the element as it appears in the file, e.g.
/// `link 'forearm' <inertial><mass value="nan">`.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum LoadErrorKind {
    #[error("cannot read the file ({0})")]
    Unreadable(String),
    #[error("the file is not UTF-8 text (invalid byte at offset {0})")]
    NotUtf8(usize),
    #[error("malformed XML: {0}")]
    MalformedXml(String),
    #[error("the root element is <{0}>, expected <robot>")]
    NotRobot(String),
    #[error("{element}: missing attribute '{attribute}'")]
    MissingAttribute { element: String, attribute: String },
    #[error("{owner} has no <{child}> element")]
    MissingElement { owner: String, child: String },
    #[error("{owner} has more than one <{child}> element")]
    RepeatedElement { owner: String, child: String },
    #[error("{element}: '{token}' is not a number")]
    NotANumber { element: String, token: String },
    #[error("{element}: expected {expected} numbers, found {found}")]
    WrongCount {
        element: String,
        expected: usize,
        found: usize,
    },
    #[error("{element}: '{token}' is not a finite number")]
    NotFinite { element: String, token: String },
    #[error(
        "joint '{joint}' has unknown type \"{kind}\" (URDF joint types are revolute, continuous, \
         prismatic, fixed, floating and planar)"
    )]
    UnknownJointType { joint: String, kind: String },
    #[error(
        "joint '{joint}' has type \"{kind}\", which dob does not support: dob handles fixed-base \
         manipulators only, with revolute, continuous, prismatic and fixed joints"
    )]
    UnsupportedJointType { joint: String, kind: String },
    #[error("urdf-rs cannot read the robot ({0})")]
    Urdf(String),
    #[error("the robot has no <link> element")]
    NoLinks,
    #[error("link '{0}' is defined more than once")]
    DuplicateLink(String),
    #[error("joint '{0}' is defined more than once")]
    DuplicateJoint(String),
    #[error("joint '{joint}' <{role} link=\"{link}\">: no link is named '{link}'")]
    MissingLink {
        joint: String,
        role: &'static str,
        link: String,
    },
    #[error("link '{link}' has two parents, through joints '{first}' and '{second}'")]
    TwoParents {
        link: String,
        first: String,
        second: String,
    },
    #[error("joints {} form a cycle", quoted(.0))]
    Cycle(Vec<String>),
    #[error("joint '{joint}' has link '{link}' as both parent and child")]
    SelfLoop { joint: String, link: String },
    #[error(
        "several root links ({}): a fixed-base robot has exactly one link that is no joint's child",
        quoted(.0)
    )]
    SeveralRoots(Vec<String>),
    #[error("{element}: the axis is the zero vector")]
    ZeroAxis { element: String },
    #[error("{element}: the mass is negative")]
    NegativeMass { element: String },
    #[error(
        "link '{link}': inertia matrix is not positive semidefinite (eigenvalue {})",
        Num(*.eigenvalue)
    )]
    NotPositiveSemidefinite { link: String, eigenvalue: f64 },
    #[error("{element}: the lower limit is above the upper limit")]
    LowerAboveUpper { element: String },
    #[error("{element}: the limit is negative")]
    NegativeLimit { element: String },
    #[error(
        "joint '{0}' moves no mass, so the mass matrix would be singular: freeze it with \
         --lock {0}=VALUE"
    )]
    MovesNoMass(String),
    #[error("joint '{joint}' <mimic joint=\"{master}\">: no joint is named '{master}'")]
    MimicMissing { joint: String, master: String },
    #[error(
        "joint '{joint}' <mimic joint=\"{master}\">: joint '{master}' is fixed, so there is no \
         motion to mimic"
    )]
    MimicFixed { joint: String, master: String },
    #[error("mimic joints {} form a cycle", quoted(.0))]
    MimicCycle(Vec<String>),
    #[error(
        "no movable joint is left: dob needs at least one revolute, continuous or prismatic joint"
    )]
    NoMovableJoint,
    #[error("{option} {link}: no link is named '{link}'")]
    UnknownLink { option: &'static str, link: String },
    #[error(
        "--tip {tip} is not below --base {base}: the tip must be a descendant of the base link"
    )]
    TipNotBelowBase { tip: String, base: String },
    #[error("--lock {joint}={}: no joint is named '{joint}'", Num(*.value))]
    LockUnknown { joint: String, value: f64 },
    #[error("--lock {joint}={}: joint '{joint}' is fixed already", Num(*.value))]
    LockFixed { joint: String, value: f64 },
    #[error(
        "--lock {joint}={}: joint '{joint}' mimics joint '{master}', lock '{master}' instead",
        Num(*.value)
    )]
    LockMimic {
        joint: String,
        value: f64,
        master: String,
    },
    #[error(
        "--lock {joint}={}: the value is outside the joint's limits [{}, {}]",
        Num(*.value), Num(*.lower), Num(*.upper)
    )]
    LockOutOfLimits {
        joint: String,
        value: f64,
        lower: f64,
        upper: f64,
    },
    #[error("--lock {joint}={}: the value is not finite", Num(*.value))]
    LockNotFinite { joint: String, value: f64 },
    #[error("--lock {0}: the joint is locked twice")]
    LockTwice(String),
}

impl LoadErrorKind {
    /// Whether the fault is in the selection (`--base`, `--tip`, `--lock`) rather than in the
    /// file: a caller whose selection came from elsewhere (a design record) names that source.
    pub fn is_selection(&self) -> bool {
        matches!(
            self,
            LoadErrorKind::UnknownLink { .. }
                | LoadErrorKind::TipNotBelowBase { .. }
                | LoadErrorKind::LockUnknown { .. }
                | LoadErrorKind::LockFixed { .. }
                | LoadErrorKind::LockMimic { .. }
                | LoadErrorKind::LockOutOfLimits { .. }
                | LoadErrorKind::LockNotFinite { .. }
                | LoadErrorKind::LockTwice(_)
        )
    }

    /// Attaches the file label.
    pub fn in_file(self, file: &str) -> LoadError {
        LoadError {
            file: file.to_owned(),
            kind: self,
        }
    }
}

/// A number shown to four significant digits, in the shortest form (`-0.2`, `1.5e-7`).
pub(super) struct Num(pub f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let rounded: f64 = format!("{:.3e}", self.0).parse().unwrap_or(self.0);
        write!(f, "{rounded:?}")
    }
}

/// `text` with control characters (line breaks, NUL, …) escaped.
fn one_line(text: &str) -> String {
    text.chars()
        .map(|c| {
            if c.is_control() {
                c.escape_default().to_string()
            } else {
                c.to_string()
            }
        })
        .collect()
}

/// `'a', 'b', 'c'`.
fn quoted(names: &[String]) -> String {
    names
        .iter()
        .map(|n| format!("'{n}'"))
        .collect::<Vec<_>>()
        .join(", ")
}

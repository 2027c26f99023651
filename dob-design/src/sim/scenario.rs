//! The scenario file of `dob simulate` (a contract: the README documents every key) and its
//! checks. Every error is one sentence naming the key and its line.
//!
//! A number given for "every joint" may be one number (the same for all joints) or a list
//! with one entry per joint in dob's joint order. A disturbance with `joint = j` (1-based)
//! acts on that joint alone, and its numbers are single numbers.

use std::ops::Range;
use std::path::PathBuf;

use nalgebra::Vector3;
use serde::Deserialize;
use toml::Spanned;

use super::controllers::ControllerKind;
use super::disturbance::{Disturbance, Stribeck};
use super::noise::NoiseSpec;
use super::plant::{scaled, with_payload, Payload, PayloadChange, PlantError, State};
use super::reference::Trajectory;
use crate::robot::Robot;

/// Default RK4 steps per controller period.
pub const DEFAULT_SUBSTEPS: usize = 4;

/// Default settling time as a fraction of the duration.
pub const DEFAULT_SETTLE_FRACTION: f64 = 0.2;

/// How the plant differs from the controllers' model (`[plant]`).
#[derive(Clone, Debug, PartialEq)]
pub struct Mismatch {
    /// Every mass and inertia multiplied by this (1: none).
    pub mass_scale: f64,
    /// A payload carried from the start.
    pub payload: Option<Payload>,
    /// Another URDF for the plant.
    pub urdf: Option<PlantUrdf>,
}

/// `[plant] urdf`: the caller loads it (the simulator does no file input).
#[derive(Clone, Debug, PartialEq)]
pub struct PlantUrdf {
    /// As written in the scenario, relative to the scenario file.
    pub path: PathBuf,
    /// The line of the key, for the errors the caller finds when loading the file.
    pub line: usize,
}

impl Mismatch {
    /// The plant's robot: `robot` (the model's, or the one loaded from [`Mismatch::urdf`]) with
    /// the mass scale, then the payload, applied.
    pub fn apply(&self, robot: &Robot) -> Result<Robot, PlantError> {
        let scaled = scaled(robot, self.mass_scale);
        match &self.payload {
            Some(p) => with_payload(&scaled, p),
            None => Ok(scaled),
        }
    }
}

/// A checked scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    /// s, positive.
    pub duration: f64,
    /// Metrics count from this time on, in [0, duration).
    pub settle: f64,
    /// Distinct, at least one, in the file's order.
    pub controllers: Vec<ControllerKind>,
    /// RK4 steps per controller period, at least 1.
    pub substeps: usize,
    pub reference: Trajectory,
    /// The plant's state at t = 0; `None`: on the reference.
    pub initial_q: Option<Vec<f64>>,
    pub initial_qd: Option<Vec<f64>>,
    pub disturbances: Vec<Disturbance>,
    pub payload_changes: Vec<PayloadChange>,
    pub plant: Mismatch,
    pub noise: Option<NoiseSpec>,
    /// The frequency the exosystem DOB is told (rad/s).
    pub exosystem_omega: f64,
}

impl Scenario {
    /// The plant's state at t = 0 (q_d(0), q̇_d(0) where the file gives none).
    pub fn initial_state(&self) -> State {
        let start = self.reference.at(0.0);
        State {
            q: self.initial_q.clone().unwrap_or(start.q),
            qd: self.initial_qd.clone().unwrap_or(start.qd),
        }
    }

    /// The number of controller periods of `period` seconds in the duration.
    pub fn steps(&self, period: f64) -> usize {
        (self.duration / period).round() as usize
    }
}

/// A scenario error: the key, its line (1-based) and what is wrong.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("line {line}, key `{key}`: {message}")]
pub struct ScenarioError {
    pub line: usize,
    pub key: String,
    pub message: String,
}

/// One number or one per joint.
#[derive(Clone, Debug, Deserialize)]
#[serde(untagged)]
enum Values {
    One(f64),
    Many(Vec<f64>),
}

type Field<T> = Option<Spanned<T>>;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScenario {
    duration: Spanned<f64>,
    settle: Field<f64>,
    controllers: Field<Vec<Spanned<ControllerKind>>>,
    substeps: Field<i64>,
    reference: Spanned<RawReference>,
    initial: Option<RawInitial>,
    disturbance: Option<Vec<Spanned<RawDisturbance>>>,
    plant: Option<RawPlant>,
    noise: Option<RawNoise>,
    exosystem: Option<RawExosystem>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawReference {
    kind: Spanned<String>,
    target: Field<Values>,
    start: Field<Values>,
    period: Field<f64>,
    amplitude: Field<Values>,
    omega: Field<Values>,
    offset: Field<Values>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawInitial {
    q: Field<Values>,
    qd: Field<Values>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawDisturbance {
    kind: Spanned<String>,
    joint: Field<i64>,
    value: Field<Values>,
    time: Field<f64>,
    slope: Field<Values>,
    offset: Field<Values>,
    amplitude: Field<Values>,
    omega: Field<Values>,
    phase: Field<Values>,
    omega_start: Field<Values>,
    omega_end: Field<Values>,
    fc: Field<Values>,
    fs: Field<Values>,
    fv: Field<Values>,
    vs: Field<Values>,
    link: Field<String>,
    mass: Field<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPlant {
    mass_scale: Field<f64>,
    urdf: Field<String>,
    payload: Option<Spanned<RawPayload>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPayload {
    link: Spanned<String>,
    mass: Spanned<f64>,
    offset: Field<[f64; 3]>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawExosystem {
    omega: Spanned<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawNoise {
    seed: Spanned<i64>,
    q_std: Field<Values>,
    qd_std: Field<Values>,
    q_resolution: Field<Values>,
}

/// The file's text with what the checks need to name lines and joints.
struct Context<'a> {
    text: &'a str,
    robot: &'a Robot,
}

impl Context<'_> {
    fn line(&self, span: &Range<usize>) -> usize {
        line_of(self.text, span.start)
    }

    fn error(&self, span: &Range<usize>, key: &str, message: impl Into<String>) -> ScenarioError {
        ScenarioError {
            line: self.line(span),
            key: key.to_string(),
            message: message.into(),
        }
    }

    fn dof(&self) -> usize {
        self.robot.dof()
    }

    /// A number that must be finite and satisfy `ok` (described by `what`).
    fn number(
        &self,
        value: &Spanned<f64>,
        key: &str,
        what: &str,
        ok: impl Fn(f64) -> bool,
    ) -> Result<f64, ScenarioError> {
        let v = *value.get_ref();
        if v.is_finite() && ok(v) {
            Ok(v)
        } else {
            Err(self.error(&value.span(), key, format!("must be {what}, got {v}")))
        }
    }

    /// One value per joint: a single number for every joint (or for `joint` alone, the others
    /// 0), or a list with one entry per joint; every entry finite and satisfying `ok`.
    fn per_joint(
        &self,
        values: &Spanned<Values>,
        key: &str,
        joint: Option<usize>,
        what: &str,
        ok: impl Fn(f64) -> bool,
    ) -> Result<Vec<f64>, ScenarioError> {
        let n = self.dof();
        let span = values.span();
        let given: &[f64] = match values.get_ref() {
            Values::One(v) => std::slice::from_ref(v),
            Values::Many(list) => list,
        };
        if let Some(bad) = given.iter().find(|v| !(v.is_finite() && ok(**v))) {
            return Err(self.error(&span, key, format!("must be {what}, got {bad}")));
        }
        match (values.get_ref(), joint) {
            (Values::One(v), None) => Ok(vec![*v; n]),
            (Values::One(v), Some(j)) => {
                let mut out = vec![0.0; n];
                out[j] = *v;
                Ok(out)
            }
            (Values::Many(list), None) if list.len() == n => Ok(list.clone()),
            (Values::Many(list), None) => Err(self.error(
                &span,
                key,
                format!(
                    "has {} entries, but the robot has {n} joints ({})",
                    list.len(),
                    self.robot
                        .joints
                        .iter()
                        .map(|j| j.name.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            )),
            (Values::Many(_), Some(_)) => Err(self.error(
                &span,
                key,
                "must be a single number, since the disturbance acts on one `joint`",
            )),
        }
    }

    fn required<'f, T>(
        &self,
        field: &'f Field<T>,
        owner: &Range<usize>,
        key: &str,
        kind: &str,
    ) -> Result<&'f Spanned<T>, ScenarioError> {
        field
            .as_ref()
            .ok_or_else(|| self.error(owner, key, format!("is missing, and a {kind} needs it")))
    }
}

/// Where an optional key's value is, if it is given.
fn span_of<T>(field: &Field<T>) -> Option<Range<usize>> {
    field.as_ref().map(Spanned::span)
}

fn finite(_: f64) -> bool {
    true
}

fn positive(v: f64) -> bool {
    v > 0.0
}

fn non_negative(v: f64) -> bool {
    v >= 0.0
}

/// The text before byte `offset`, cut at the last character boundary at or before it (spans
/// from the parser, and offsets computed from them, may fall anywhere).
fn before(text: &str, offset: usize) -> &str {
    let mut end = offset.min(text.len());
    while !text.is_char_boundary(end) {
        end -= 1;
    }
    &text[..end]
}

/// The 1-based line of byte `offset`.
fn line_of(text: &str, offset: usize) -> usize {
    before(text, offset).matches('\n').count() + 1
}

/// The table a byte offset of `text` is in: "" at the top level, `reference`, `plant.payload`,
/// or `disturbance[k]` for the k-th `[[disturbance]]` (1-based).
fn table_at(text: &str, offset: usize) -> String {
    let mut table = String::new();
    let mut arrays: Vec<(String, usize)> = Vec::new();
    for line in before(text, offset).lines() {
        let line = line.trim();
        if let Some(name) = line.strip_prefix("[[").and_then(|l| l.split("]]").next()) {
            let name = name.trim().to_string();
            let count = match arrays.iter_mut().find(|(n, _)| *n == name) {
                Some((_, c)) => {
                    *c += 1;
                    *c
                }
                None => {
                    arrays.push((name.clone(), 1));
                    1
                }
            };
            table = format!("{name}[{count}]");
        } else if let Some(name) = line.strip_prefix('[').and_then(|l| l.split(']').next()) {
            table = name.trim().to_string();
        }
    }
    table
}

/// A TOML or serde error as a [`ScenarioError`]: the key is the one the message names
/// (a missing or unknown field) or the one on the line the error points at, within its table.
fn syntax_error(text: &str, error: &toml::de::Error) -> ScenarioError {
    let span = error.span().unwrap_or(0..0);
    let start = before(text, span.start).len();
    let line_start = text[..start].rfind('\n').map_or(0, |i| i + 1);
    let line_end = text[start..].find('\n').map_or(text.len(), |i| start + i);
    let line_text = text[line_start..line_end].trim();
    let raw = error.message().trim().replace('\n', " ");
    let named = |prefix: &str| {
        raw.strip_prefix(prefix)
            .and_then(|rest| rest.split('`').next())
            .map(str::to_string)
    };
    let (name, message, table_offset) = if let Some(field) = named("missing field `") {
        (field, "is missing".to_string(), start + 1)
    } else if line_text.starts_with('[') {
        let name = line_text
            .trim_matches(|c| c == '[' || c == ']')
            .trim()
            .to_string();
        (name, raw.clone(), line_start)
    } else {
        let name = line_text
            .split_once('=')
            .map_or(line_text, |(key, _)| key)
            .trim()
            .to_string();
        (name, raw.clone(), line_start)
    };
    let message = if message.contains("untagged enum Values") {
        "must be a number or a list with one number per joint".to_string()
    } else {
        message
    };
    let table = if line_text.starts_with('[') && !raw.starts_with("missing field") {
        String::new()
    } else {
        table_at(text, table_offset)
    };
    ScenarioError {
        line: line_of(text, start),
        key: if table.is_empty() {
            name
        } else {
            format!("{table}.{name}")
        },
        message,
    }
}

/// Parses and checks the scenario `text` for the controllers' model `robot`.
pub fn parse(text: &str, robot: &Robot) -> Result<Scenario, ScenarioError> {
    let raw: RawScenario = toml::from_str(text).map_err(|e| syntax_error(text, &e))?;
    let cx = Context { text, robot };
    let duration = cx.number(&raw.duration, "duration", "positive", positive)?;
    let settle = match &raw.settle {
        Some(s) => cx.number(s, "settle", "in [0, duration)", |v| {
            (0.0..duration).contains(&v)
        })?,
        None => DEFAULT_SETTLE_FRACTION * duration,
    };
    let controllers = match &raw.controllers {
        None => ControllerKind::ALL.to_vec(),
        Some(list) => {
            let mut out: Vec<ControllerKind> = Vec::new();
            for kind in list.get_ref() {
                if out.contains(kind.get_ref()) {
                    return Err(cx.error(
                        &kind.span(),
                        "controllers",
                        format!("lists `{}` twice", kind.get_ref().name()),
                    ));
                }
                out.push(*kind.get_ref());
            }
            if out.is_empty() {
                return Err(cx.error(&list.span(), "controllers", "is empty"));
            }
            out
        }
    };
    let substeps = match &raw.substeps {
        None => DEFAULT_SUBSTEPS,
        Some(s) if *s.get_ref() >= 1 && *s.get_ref() <= 1_000 => *s.get_ref() as usize,
        Some(s) => {
            return Err(cx.error(
                &s.span(),
                "substeps",
                format!("must be an integer from 1 to 1000, got {}", s.get_ref()),
            ))
        }
    };
    let reference = reference(&cx, &raw.reference)?;
    let (initial_q, initial_qd) = match &raw.initial {
        None => (None, None),
        Some(i) => (
            i.q.as_ref()
                .map(|v| cx.per_joint(v, "initial.q", None, "finite", finite))
                .transpose()?,
            i.qd.as_ref()
                .map(|v| cx.per_joint(v, "initial.qd", None, "finite", finite))
                .transpose()?,
        ),
    };
    let mut disturbances = Vec::new();
    let mut payload_changes = Vec::new();
    // Every (ω, where, disturbance number) of a sine acting on some joint.
    let mut sines: Vec<(f64, Range<usize>, usize)> = Vec::new();
    for (index, d) in raw.disturbance.iter().flatten().enumerate() {
        match disturbance(&cx, d, index + 1, duration)? {
            Parsed::Additive(additive) => {
                if let (
                    Disturbance::Sine {
                        omega, amplitude, ..
                    },
                    Some(spanned),
                ) = (&additive, &d.get_ref().omega)
                {
                    for (w, _) in omega.iter().zip(amplitude).filter(|(_, a)| **a != 0.0) {
                        sines.push((w.abs(), spanned.span(), index + 1));
                    }
                }
                disturbances.push(additive);
            }
            Parsed::Payload(change) => payload_changes.push(change),
        }
    }
    let exosystem_omega = match &raw.exosystem {
        Some(e) => cx.number(&e.omega, "exosystem.omega", "non-negative", non_negative)?,
        None => {
            let first = sines.first().map_or(0.0, |s| s.0);
            let other = sines.iter().find(|s| s.0 != first);
            match other {
                Some((w, span, number)) if controllers.contains(&ControllerKind::Exosystem) => {
                    return Err(cx.error(
                        span,
                        &format!("disturbance[{number}].omega"),
                        format!(
                            "is {w} rad/s, another sine has {first} rad/s: give the frequency \
                             the exosystem DOB is told in [exosystem] omega"
                        ),
                    ))
                }
                _ => first,
            }
        }
    };
    let plant = match &raw.plant {
        None => Mismatch {
            mass_scale: 1.0,
            payload: None,
            urdf: None,
        },
        Some(p) => mismatch(&cx, p)?,
    };
    let noise = raw.noise.as_ref().map(|n| noise(&cx, n)).transpose()?;
    Ok(Scenario {
        duration,
        settle,
        controllers,
        substeps,
        reference,
        initial_q,
        initial_qd,
        disturbances,
        payload_changes,
        plant,
        noise,
        exosystem_omega,
    })
}

fn reference(cx: &Context, raw: &Spanned<RawReference>) -> Result<Trajectory, ScenarioError> {
    let r = raw.get_ref();
    let kind = r.kind.get_ref().as_str();
    let owner = r.kind.span();
    let present = [
        ("target", span_of(&r.target)),
        ("start", span_of(&r.start)),
        ("period", span_of(&r.period)),
        ("amplitude", span_of(&r.amplitude)),
        ("omega", span_of(&r.omega)),
        ("offset", span_of(&r.offset)),
    ];
    let allowed: &[&str] = match kind {
        "cycloid" => &["target", "start", "period"],
        "sine" => &["amplitude", "omega", "offset"],
        "hold" => &["target"],
        other => {
            return Err(cx.error(
                &owner,
                "reference.kind",
                format!("is \"{other}\", expected \"cycloid\", \"sine\" or \"hold\""),
            ))
        }
    };
    if let Some((key, Some(span))) = present
        .iter()
        .find(|(key, given)| given.is_some() && !allowed.contains(key))
    {
        return Err(cx.error(
            span,
            &format!("reference.{key}"),
            format!(
                "does not apply to a {kind} reference (its keys: {})",
                allowed.join(", ")
            ),
        ));
    }
    let need = |field: &Field<Values>, key: &str| {
        let key = format!("reference.{key}");
        cx.required(field, &owner, &key, &format!("{kind} reference"))
            .and_then(|v| cx.per_joint(v, &key, None, "finite", finite))
    };
    let zeros = vec![0.0; cx.dof()];
    Ok(match kind {
        "cycloid" => Trajectory::Cycloid {
            target: need(&r.target, "target")?,
            start: match &r.start {
                Some(_) => need(&r.start, "start")?,
                None => zeros,
            },
            period: cx.number(
                cx.required(&r.period, &owner, "reference.period", "cycloid reference")?,
                "reference.period",
                "positive",
                positive,
            )?,
        },
        "sine" => Trajectory::Sine {
            amplitude: need(&r.amplitude, "amplitude")?,
            omega: need(&r.omega, "omega")?,
            offset: match &r.offset {
                Some(_) => need(&r.offset, "offset")?,
                None => zeros,
            },
        },
        _ => Trajectory::Hold {
            target: need(&r.target, "target")?,
        },
    })
}

enum Parsed {
    Additive(Disturbance),
    Payload(PayloadChange),
}

fn disturbance(
    cx: &Context,
    raw: &Spanned<RawDisturbance>,
    number: usize,
    duration: f64,
) -> Result<Parsed, ScenarioError> {
    let d = raw.get_ref();
    let kind = d.kind.get_ref().as_str();
    let owner = d.kind.span();
    let key = |name: &str| format!("disturbance[{number}].{name}");
    let present = [
        ("joint", span_of(&d.joint)),
        ("value", span_of(&d.value)),
        ("time", span_of(&d.time)),
        ("slope", span_of(&d.slope)),
        ("offset", span_of(&d.offset)),
        ("amplitude", span_of(&d.amplitude)),
        ("omega", span_of(&d.omega)),
        ("phase", span_of(&d.phase)),
        ("omega_start", span_of(&d.omega_start)),
        ("omega_end", span_of(&d.omega_end)),
        ("fc", span_of(&d.fc)),
        ("fs", span_of(&d.fs)),
        ("fv", span_of(&d.fv)),
        ("vs", span_of(&d.vs)),
        ("link", span_of(&d.link)),
        ("mass", span_of(&d.mass)),
    ];
    let allowed: &[&str] = match kind {
        "constant" => &["joint", "value"],
        "step" => &["joint", "time", "value"],
        "ramp" => &["joint", "slope", "offset"],
        "sine" => &["joint", "amplitude", "omega", "phase"],
        "chirp" => &["joint", "amplitude", "omega_start", "omega_end"],
        "friction" => &["joint", "fc", "fs", "fv", "vs"],
        "payload" => &["link", "mass", "time"],
        other => {
            return Err(cx.error(
                &owner,
                &key("kind"),
                format!(
                    "is \"{other}\", expected \"constant\", \"step\", \"ramp\", \"sine\", \
                     \"chirp\", \"friction\" or \"payload\""
                ),
            ))
        }
    };
    if let Some((name, Some(span))) = present
        .iter()
        .find(|(name, given)| given.is_some() && !allowed.contains(name))
    {
        return Err(cx.error(
            span,
            &key(name),
            format!(
                "does not apply to a {kind} disturbance (its keys: {})",
                allowed.join(", ")
            ),
        ));
    }
    let what = format!("{kind} disturbance");
    let joint = match &d.joint {
        None => None,
        Some(j) => {
            let n = cx.dof() as i64;
            let v = *j.get_ref();
            if !(1..=n).contains(&v) {
                return Err(cx.error(
                    &j.span(),
                    &key("joint"),
                    format!("must be a joint number from 1 to {n}, got {v}"),
                ));
            }
            Some(v as usize - 1)
        }
    };
    let values = |field: &Field<Values>, name: &str, check: &dyn Fn(f64) -> bool, how: &str| {
        cx.required(field, &owner, &key(name), &what)
            .and_then(|v| cx.per_joint(v, &key(name), joint, how, check))
    };
    let optional = |field: &Field<Values>, name: &str| match field {
        Some(_) => values(field, name, &finite, "finite"),
        None => Ok(vec![0.0; cx.dof()]),
    };
    let time = |field: &Field<f64>| {
        cx.required(field, &owner, &key("time"), &what)
            .and_then(|t| cx.number(t, &key("time"), "non-negative", non_negative))
    };
    Ok(Parsed::Additive(match kind {
        "constant" => Disturbance::Constant {
            value: values(&d.value, "value", &finite, "finite")?,
        },
        "step" => Disturbance::Step {
            time: time(&d.time)?,
            value: values(&d.value, "value", &finite, "finite")?,
        },
        "ramp" => Disturbance::Ramp {
            slope: values(&d.slope, "slope", &finite, "finite")?,
            offset: optional(&d.offset, "offset")?,
        },
        "sine" => Disturbance::Sine {
            amplitude: values(&d.amplitude, "amplitude", &finite, "finite")?,
            omega: values(&d.omega, "omega", &finite, "finite")?,
            phase: optional(&d.phase, "phase")?,
        },
        "chirp" => Disturbance::Chirp {
            amplitude: values(&d.amplitude, "amplitude", &finite, "finite")?,
            omega_start: values(&d.omega_start, "omega_start", &finite, "finite")?,
            omega_end: values(&d.omega_end, "omega_end", &finite, "finite")?,
            sweep: duration,
        },
        "friction" => {
            // A joint that a single-joint friction does not act on has zero levels and vs = 0;
            // any positive vs keeps its (zero) torque finite.
            let vs = values(&d.vs, "vs", &positive, "positive")?
                .into_iter()
                .map(|v| if v > 0.0 { v } else { 1.0 })
                .collect();
            Disturbance::Friction(Stribeck {
                fc: values(&d.fc, "fc", &non_negative, "non-negative")?,
                fs: values(&d.fs, "fs", &non_negative, "non-negative")?,
                fv: values(&d.fv, "fv", &non_negative, "non-negative")?,
                vs,
            })
        }
        _ => {
            let link = cx.required(&d.link, &owner, &key("link"), &what)?;
            let mass = cx.required(&d.mass, &owner, &key("mass"), &what)?;
            return Ok(Parsed::Payload(PayloadChange {
                time: time(&d.time)?,
                payload: payload(cx, link, mass, None, &key("link"), &key("mass"))?,
            }));
        }
    }))
}

/// A payload's link (a body of the model) and mass.
fn payload(
    cx: &Context,
    link: &Spanned<String>,
    mass: &Spanned<f64>,
    offset: Option<&Spanned<[f64; 3]>>,
    link_key: &str,
    mass_key: &str,
) -> Result<Payload, ScenarioError> {
    let name = link.get_ref();
    if !cx.robot.bodies.iter().any(|b| &b.link == name) {
        let bodies: Vec<&str> = cx.robot.bodies.iter().map(|b| b.link.as_str()).collect();
        return Err(cx.error(
            &link.span(),
            link_key,
            format!(
                "'{name}' is not a link that starts a body of robot '{}' (those are: {})",
                cx.robot.name,
                bodies.join(", ")
            ),
        ));
    }
    let offset = match offset {
        None => Vector3::zeros(),
        Some(o) if o.get_ref().iter().all(|v| v.is_finite()) => Vector3::from(*o.get_ref()),
        Some(o) => {
            return Err(cx.error(
                &o.span(),
                "plant.payload.offset",
                "must be three finite numbers",
            ))
        }
    };
    Ok(Payload {
        link: name.clone(),
        mass: cx.number(mass, mass_key, "non-negative", non_negative)?,
        offset,
    })
}

fn mismatch(cx: &Context, raw: &RawPlant) -> Result<Mismatch, ScenarioError> {
    Ok(Mismatch {
        mass_scale: match &raw.mass_scale {
            Some(s) => cx.number(s, "plant.mass_scale", "positive", positive)?,
            None => 1.0,
        },
        payload: raw
            .payload
            .as_ref()
            .map(|p| {
                let p = p.get_ref();
                payload(
                    cx,
                    &p.link,
                    &p.mass,
                    p.offset.as_ref(),
                    "plant.payload.link",
                    "plant.payload.mass",
                )
            })
            .transpose()?,
        urdf: raw.urdf.as_ref().map(|u| PlantUrdf {
            path: PathBuf::from(u.get_ref()),
            line: cx.line(&u.span()),
        }),
    })
}

fn noise(cx: &Context, raw: &RawNoise) -> Result<NoiseSpec, ScenarioError> {
    let seed = *raw.seed.get_ref();
    if seed < 0 {
        return Err(cx.error(
            &raw.seed.span(),
            "noise.seed",
            format!("must be a non-negative integer, got {seed}"),
        ));
    }
    let values = |field: &Field<Values>, key: &str| match field {
        Some(v) => cx.per_joint(v, key, None, "non-negative", non_negative),
        None => Ok(vec![0.0; cx.dof()]),
    };
    Ok(NoiseSpec {
        seed: seed as u64,
        q_std: values(&raw.q_std, "noise.q_std")?,
        qd_std: values(&raw.qd_std, "noise.qd_std")?,
        q_resolution: values(&raw.q_resolution, "noise.q_resolution")?,
    })
}

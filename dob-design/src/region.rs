//! The operating region R of controller.md §5: the states (q, q̇) on which the bounds Mm, MM,
//! CM, δ and sup‖Ṁ‖ must hold, and the reference envelope that r0 is computed from.
//!
//! * Position box. A joint with position limits ranges over them. A revolute joint without
//!   limits (`continuous`, or `revolute` with no `lower`/`upper` stated) ranges over the full
//!   turn: the dynamics depend on a revolute body coordinate x only through sin x and cos x, so
//!   the box [−π, π] (one period) covers every angle. That holds for the joint's coordinate q
//!   only if every body it drives is 2π-periodic in q: a `<mimic>` body x = m·q + o is when it is
//!   revolute and m is an integer (or m = 0); a non-integer multiplier or a prismatic follower
//!   is an error. A prismatic joint without limits is an error: its range is unbounded and no
//!   period covers it.
//! * The box the bounds search ([`Region::bound_box`]): the position box, except that a side
//!   wider than a turn, of a coordinate the dynamics are 2π-periodic in (by the rule above), is
//!   cut to one turn about its midpoint. Every angle of the range has an equal there, so the
//!   bounds of M, C, Ṁ and d/dt M⁻¹ (functions of q times q̇) over the cut box hold over R: a
//!   UR5's ±2π joints make four sides of half the width.
//! * Velocity box |q̇ᵢ| ≤ vᵢ, from the URDF's `<limit velocity>` or the `--qd-max` override.
//!   §5 states R with the velocity ball ‖q̇‖₂ ≤ v̄; the ball of radius v̄ = minᵢ vᵢ lies inside
//!   the box, so bounds over the box hold on the ball.
//! * Reference envelope: sup‖q̇d‖₂ and sup‖q̈d‖₂, and a position margin by which the reference
//!   stays inside the limits of each limited joint (the position argument for r0 in §5).
//!   r0 ∝ v̄ − sup‖q̇d‖ must be positive, so sup‖q̇d‖ < v̄ is required.

use std::f64::consts::PI;

use serde::Serialize;

use crate::expr::Interval;
use crate::robot::{Coord, JointKind, Robot};

/// Default reference speed as a fraction of v̄ (`ref_qd_max = ½ v̄`): it leaves half of the
/// velocity ball to the tracking and disturbance errors E of §5.
pub const DEFAULT_REF_QD_FRACTION: f64 = 0.5;

/// Default bandwidth of the reference, in s⁻¹ (`ref_qdd_max = 2 s⁻¹ · ref_qd_max`): the
/// reference reaches its top speed in about half a second.
pub const DEFAULT_REF_BANDWIDTH: f64 = 2.0;

/// Default position margin, as a fraction of each limited joint's range.
pub const DEFAULT_POSITION_MARGIN: f64 = 0.1;

/// The speed limits of R's velocity box.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum SpeedLimits {
    /// Each joint's URDF `<limit velocity>`.
    #[default]
    Urdf,
    /// One speed for every joint (`--qd-max V`), replacing the URDF limits.
    All(f64),
    /// One speed per joint in dob's joint order (`--qd-max V1,V2,…`), replacing the URDF limits.
    PerJoint(Vec<f64>),
}

/// What the caller states about R; everything else comes from the robot's limits.
#[derive(Clone, Debug, PartialEq)]
pub struct RegionSettings {
    pub qd_max: SpeedLimits,
    /// sup‖q̇d‖₂ (`--ref-qd-max`); `None` for [`DEFAULT_REF_QD_FRACTION`] · v̄.
    pub ref_qd_max: Option<f64>,
    /// sup‖q̈d‖₂ (`--ref-qdd-max`); `None` for [`DEFAULT_REF_BANDWIDTH`] · sup‖q̇d‖₂.
    pub ref_qdd_max: Option<f64>,
    /// The reference stays this fraction of each limited joint's range inside its limits;
    /// in [0, ½).
    pub position_margin: f64,
}

impl Default for RegionSettings {
    fn default() -> Self {
        RegionSettings {
            qd_max: SpeedLimits::Urdf,
            ref_qd_max: None,
            ref_qdd_max: None,
            position_margin: DEFAULT_POSITION_MARGIN,
        }
    }
}

/// How far one coordinate ranges.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub enum JointRange {
    /// The URDF position limits, `lower ≤ upper`, both finite.
    Limited { lower: f64, upper: f64 },
    /// A revolute coordinate on which the dynamics are 2π-periodic: one period [−π, π] covers
    /// every angle.
    FullTurn,
}

impl JointRange {
    /// The position box of this coordinate. [`JointRange::FullTurn`] gives [−π, π] rounded
    /// outward (f64 π is below the real π), so the box is a whole period.
    pub fn interval(self) -> Interval {
        match self {
            JointRange::Limited { lower, upper } => Interval::new(lower, upper),
            JointRange::FullTurn => {
                let pi_up = f64::from_bits(PI.to_bits() + 1);
                Interval::new(-pi_up, pi_up)
            }
        }
    }
}

/// One independent coordinate's part of R.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct JointRegion {
    name: String,
    range: JointRange,
    qd_max: f64,
    /// Whether the dynamics are 2π-periodic in this coordinate (module documentation).
    #[serde(skip)]
    periodic: bool,
}

impl JointRegion {
    /// The joint's URDF name.
    pub fn name(&self) -> &str {
        &self.name
    }

    pub fn range(&self) -> JointRange {
        self.range
    }

    /// The interval [lo, hi] of q.
    pub fn q_interval(&self) -> Interval {
        self.range.interval()
    }

    /// vᵢ: |q̇ᵢ| ≤ vᵢ on R, positive and finite.
    pub fn qd_max(&self) -> f64 {
        self.qd_max
    }

    /// The side of [`Region::bound_box`]: [lo, hi], or one turn [c − π, c + π] about its
    /// midpoint c (rounded outward), as the full turn is [−π, π], when the dynamics are
    /// 2π-periodic in q and hi − lo is wider.
    pub fn bound_interval(&self) -> Interval {
        let q = self.q_interval();
        let pi_up = Interval::point(f64::from_bits(PI.to_bits() + 1));
        let c = Interval::point(q.lo + (q.hi - q.lo) / 2.0);
        let turn = Interval::new((c - pi_up).lo, (c + pi_up).hi);
        if self.periodic && turn.width() < q.hi - q.lo {
            turn
        } else {
            q
        }
    }
}

/// The region R: a position box, a velocity box and the reference envelope, checked against
/// each other (see the module documentation). Built only by [`Region::new`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Region {
    joints: Vec<JointRegion>,
    ref_qd_max: f64,
    ref_qdd_max: f64,
    position_margin: f64,
}

/// The vertices of the box |xₖ| ≤ `half_widths[k]`, all 2ᵐ of them in binary order: bit k of
/// a vertex's index gives −`half_widths[k]`, so the first vertex is all positive. The one
/// enumeration of the velocity box's vertices (controller.md §6: for a quantity linear or
/// convex in q̇ they suffice) behind the sampled and certified bounds, the observer LMI and
/// the weighted synthesis; each caller decides which coordinates are free and caps the count
/// its own way.
pub(crate) fn box_vertices(half_widths: &[f64]) -> impl Iterator<Item = Vec<f64>> + '_ {
    let m = half_widths.len();
    (0..1usize << m).map(move |bits| {
        half_widths
            .iter()
            .enumerate()
            .map(|(k, &v)| if (bits >> k) & 1 == 1 { -v } else { v })
            .collect()
    })
}

impl Region {
    /// R for `robot` from its limits and the caller's settings.
    pub fn new(robot: &Robot, settings: &RegionSettings) -> Result<Region, RegionError> {
        if robot.joints.is_empty() {
            return Err(RegionError::NoJoints);
        }
        let margin = settings.position_margin;
        if !(0.0..0.5).contains(&margin) {
            return Err(RegionError::InvalidPositionMargin { value: margin });
        }
        let speeds = speeds(robot, &settings.qd_max)?;
        let mut joints = Vec::with_capacity(robot.dof());
        for (i, (joint, qd_max)) in robot.joints.iter().zip(speeds).enumerate() {
            joints.push(JointRegion {
                name: joint.name.clone(),
                range: range(robot, i)?,
                qd_max,
                periodic: matches!(joint.kind, JointKind::Revolute { .. })
                    && aperiodic_follower(robot, i).is_none(),
            });
        }
        let (slowest, v_bar) = joints
            .iter()
            .map(|j| (j.name.as_str(), j.qd_max))
            .fold(("", f64::INFINITY), |a, b| if b.1 < a.1 { b } else { a });
        let ref_qd_max = match settings.ref_qd_max {
            None => DEFAULT_REF_QD_FRACTION * v_bar,
            Some(v) if !(v.is_finite() && v >= 0.0) => {
                return Err(RegionError::InvalidRefSpeed { value: v })
            }
            Some(v) if v >= v_bar => {
                return Err(RegionError::RefSpeedNotBelowBall {
                    value: v,
                    v_bar,
                    joint: slowest.to_owned(),
                })
            }
            Some(v) => v,
        };
        let ref_qdd_max = match settings.ref_qdd_max {
            None => DEFAULT_REF_BANDWIDTH * ref_qd_max,
            Some(a) if !(a.is_finite() && a >= 0.0) => {
                return Err(RegionError::InvalidRefAcceleration { value: a })
            }
            Some(a) => a,
        };
        Ok(Region {
            joints,
            ref_qd_max,
            ref_qdd_max,
            position_margin: margin,
        })
    }

    /// The part of R on the coordinates `coordinates` (indices of this region's, e.g. those of
    /// one [`crate::robot::Subtree`]), in their order, with the same reference envelope: the
    /// region of that part alone, whose position and velocity boxes are the sides of these.
    ///
    /// # Panics
    /// If a coordinate is out of range.
    pub fn restrict(&self, coordinates: &[usize]) -> Region {
        Region {
            joints: coordinates
                .iter()
                .map(|&i| self.joints[i].clone())
                .collect(),
            ref_qd_max: self.ref_qd_max,
            ref_qdd_max: self.ref_qdd_max,
            position_margin: self.position_margin,
        }
    }

    /// Number of independent coordinates n.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// Per coordinate, in dob's joint order.
    pub fn joints(&self) -> &[JointRegion] {
        &self.joints
    }

    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.joints.iter().map(JointRegion::name)
    }

    /// The position box, one interval per coordinate.
    pub fn q_box(&self) -> Vec<Interval> {
        self.joints.iter().map(JointRegion::q_interval).collect()
    }

    /// The position box with each side wider than a turn cut to one turn where the dynamics
    /// are 2π-periodic in the coordinate (module documentation): the box the certified bounds
    /// search.
    pub fn bound_box(&self) -> Vec<Interval> {
        self.joints
            .iter()
            .map(JointRegion::bound_interval)
            .collect()
    }

    /// The velocity box [−vᵢ, vᵢ], one interval per coordinate.
    pub fn qd_box(&self) -> Vec<Interval> {
        self.joints
            .iter()
            .map(|j| Interval::new(-j.qd_max, j.qd_max))
            .collect()
    }

    /// v̄ = minᵢ vᵢ, the radius of the velocity ball of §5 (inside the velocity box).
    pub fn velocity_ball_radius(&self) -> f64 {
        self.joints
            .iter()
            .map(JointRegion::qd_max)
            .fold(f64::INFINITY, f64::min)
    }

    /// sup‖q̇d‖₂, below [`Region::velocity_ball_radius`].
    pub fn ref_qd_max(&self) -> f64 {
        self.ref_qd_max
    }

    /// sup‖q̈d‖₂.
    pub fn ref_qdd_max(&self) -> f64 {
        self.ref_qdd_max
    }

    /// How far the reference stays inside joint i's limits (the margin fraction times the
    /// range); `None` for a full-turn joint, whose reference may be anywhere.
    pub fn position_margin(&self, i: usize) -> Option<f64> {
        match self.joints[i].range {
            JointRange::Limited { lower, upper } => Some(self.position_margin * (upper - lower)),
            JointRange::FullTurn => None,
        }
    }

    /// `count` deterministic, evenly spread positions of the position box (a shifted Halton
    /// sequence), for the sampled constraints of the synthesis and the sampled checks of §7.
    pub fn sample_positions(&self, count: usize, seed: u64) -> Vec<Vec<f64>> {
        let sides = self.q_box();
        let halton = crate::sampling::Halton::new(self.dof(), seed);
        (0..count as u64)
            .map(|k| {
                halton
                    .point(k)
                    .iter()
                    .zip(&sides)
                    .map(|(u, side)| (side.lo + u * (side.hi - side.lo)).clamp(side.lo, side.hi))
                    .collect()
            })
            .collect()
    }

    /// Whether (q, q̇) lies in the position and velocity boxes (slices of length n).
    pub fn contains(&self, q: &[f64], qd: &[f64]) -> bool {
        q.len() == self.dof()
            && qd.len() == self.dof()
            && self
                .joints
                .iter()
                .zip(q.iter().zip(qd))
                .all(|(j, (&q, &qd))| j.q_interval().contains(q) && qd.abs() <= j.qd_max)
    }
}

/// vᵢ for every joint, from the override or the URDF.
fn speeds(robot: &Robot, limits: &SpeedLimits) -> Result<Vec<f64>, RegionError> {
    let usable = |v: f64| v.is_finite() && v > 0.0;
    match limits {
        SpeedLimits::Urdf => robot
            .joints
            .iter()
            .map(|j| {
                j.limits
                    .velocity
                    .filter(|&v| usable(v))
                    .ok_or_else(|| RegionError::NoSpeedLimit {
                        joint: j.name.clone(),
                    })
            })
            .collect(),
        &SpeedLimits::All(v) if usable(v) => Ok(vec![v; robot.dof()]),
        &SpeedLimits::All(v) => Err(RegionError::InvalidSpeed { value: v }),
        SpeedLimits::PerJoint(values) if values.len() != robot.dof() => {
            Err(RegionError::SpeedCount {
                given: values.len(),
                joints: robot.joints.iter().map(|j| j.name.clone()).collect(),
            })
        }
        SpeedLimits::PerJoint(values) => robot
            .joints
            .iter()
            .zip(values)
            .map(|(j, &v)| {
                usable(v)
                    .then_some(v)
                    .ok_or_else(|| RegionError::InvalidJointSpeed {
                        joint: j.name.clone(),
                        value: v,
                    })
            })
            .collect(),
    }
}

/// Coordinate i's range, checking that a full turn is a period of every body it drives.
fn range(robot: &Robot, i: usize) -> Result<JointRange, RegionError> {
    let joint = &robot.joints[i];
    match (joint.limits.position, joint.kind) {
        (Some((lower, upper)), _) if lower.is_finite() && upper.is_finite() && lower <= upper => {
            Ok(JointRange::Limited { lower, upper })
        }
        (Some((lower, upper)), _) => Err(RegionError::InvalidPositionLimits {
            joint: joint.name.clone(),
            lower,
            upper,
        }),
        (None, JointKind::Prismatic) => Err(RegionError::UnlimitedPrismatic {
            joint: joint.name.clone(),
        }),
        (None, JointKind::Revolute { .. }) => match aperiodic_follower(robot, i) {
            Some(error) => Err(error),
            None => Ok(JointRange::FullTurn),
        },
    }
}

/// The first `<mimic>` follower of coordinate `i` that is not 2π-periodic in it (module
/// documentation), as the error a full turn of `i` gives; `None` when every follower is.
fn aperiodic_follower(robot: &Robot, i: usize) -> Option<RegionError> {
    let joint = &robot.joints[i];
    robot.bodies.iter().find_map(|body| {
        let Coord::Mimic {
            master, multiplier, ..
        } = body.coord
        else {
            return None;
        };
        if master != i || multiplier == 0.0 {
            return None;
        }
        match body.kind {
            JointKind::Prismatic => Some(RegionError::FullTurnDrivesPrismatic {
                joint: joint.name.clone(),
                follower: body.joint.clone(),
                multiplier,
            }),
            JointKind::Revolute { .. } if multiplier.fract() != 0.0 => {
                Some(RegionError::FullTurnNonIntegerMimic {
                    joint: joint.name.clone(),
                    follower: body.joint.clone(),
                    multiplier,
                })
            }
            JointKind::Revolute { .. } => None,
        }
    })
}

/// Why R cannot be built: one sentence naming the joint, the value and the setting at fault.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum RegionError {
    #[error("the robot has no movable joint, so the region R has no coordinates")]
    NoJoints,
    #[error(
        "joint '{joint}' has position limits [{lower}, {upper}], which are not a finite range \
         with lower ≤ upper"
    )]
    InvalidPositionLimits {
        joint: String,
        lower: f64,
        upper: f64,
    },
    #[error(
        "joint '{joint}' is prismatic without position limits, so the region R has no range for \
         it: state <limit lower=\"..\" upper=\"..\"> in the URDF"
    )]
    UnlimitedPrismatic { joint: String },
    #[error(
        "joint '{joint}' has no position limits and ranges over the full turn, but mimic joint \
         '{follower}' follows it with multiplier {multiplier}, which is not an integer, so the \
         dynamics are not 2π-periodic in '{joint}': make '{joint}' a revolute joint with \
         position limits"
    )]
    FullTurnNonIntegerMimic {
        joint: String,
        follower: String,
        multiplier: f64,
    },
    #[error(
        "joint '{joint}' has no position limits and ranges over the full turn, but prismatic \
         mimic joint '{follower}' follows it with multiplier {multiplier}, so the dynamics are \
         not 2π-periodic in '{joint}': make '{joint}' a revolute joint with position limits"
    )]
    FullTurnDrivesPrismatic {
        joint: String,
        follower: String,
        multiplier: f64,
    },
    #[error(
        "joint '{joint}' states no usable velocity limit: give one in its <limit velocity=\"..\"> \
         or with --qd-max"
    )]
    NoSpeedLimit { joint: String },
    #[error("--qd-max {value} is not a positive finite speed")]
    InvalidSpeed { value: f64 },
    #[error("--qd-max gives {value} for joint '{joint}', which is not a positive finite speed")]
    InvalidJointSpeed { joint: String, value: f64 },
    #[error(
        "--qd-max lists {given} speeds but the robot has {} joints ({})",
        .joints.len(),
        .joints.join(", ")
    )]
    SpeedCount { given: usize, joints: Vec<String> },
    #[error("--ref-qd-max {value} is not a non-negative finite speed")]
    InvalidRefSpeed { value: f64 },
    #[error(
        "--ref-qd-max {value} is not below the velocity-ball radius {v_bar} (the speed limit of \
         joint '{joint}', the smallest), so r0 ≤ 0 and no start is certified"
    )]
    RefSpeedNotBelowBall {
        value: f64,
        v_bar: f64,
        joint: String,
    },
    #[error("--ref-qdd-max {value} is not a non-negative finite acceleration")]
    InvalidRefAcceleration { value: f64 },
    #[error("--ref-q-margin {value} is not a fraction of each joint's range in [0, 0.5)")]
    InvalidPositionMargin { value: f64 },
}

#[cfg(test)]
mod tests {
    use super::box_vertices;

    /// Binary order, bit k giving −wₖ: the order the bounds' and the synthesis's ties rely on.
    #[test]
    fn box_vertices_are_in_binary_order() {
        let v: Vec<Vec<f64>> = box_vertices(&[1.0, 2.0]).collect();
        assert_eq!(
            v,
            [[1.0, 2.0], [-1.0, 2.0], [1.0, -2.0], [-1.0, -2.0]].map(|x| x.to_vec())
        );
        assert_eq!(box_vertices(&[]).collect::<Vec<_>>(), [Vec::<f64>::new()]);
    }
}

//! The bounds of a tree from its independent subtrees ([`crate::robot::independent_subtrees`]).
//!
//! With the coordinates grouped by subtree, M(q) is block diagonal, each block the mass matrix
//! of its subtree alone and a function of its coordinates only; so are C(q, q̇), Ṁ and
//! d/dt M⁻¹ = −M⁻¹ṀM⁻¹. R is a box, the product of its parts on the subtrees' coordinates. So
//! over R
//!
//! ```text
//! min λmin(M) = min_b min λmin(M_b),   max λmax(M) = max_b max λmax(M_b),
//! max ‖A‖₂ = max_b max ‖A_b‖₂   for A = C, Ṁ, d/dt M⁻¹
//! ```
//!
//! (the eigenvalues of a block-diagonal matrix are its blocks', its spectral norm the largest of
//! theirs, and the extremum of each block is taken over its own part of R independently of the
//! others'). Each block is a robot of a few joints: its closed forms, its sampled estimates, the
//! floor and ceiling of [`super::inertia::energy_ratio`] and its searches cost a fraction of the
//! whole's, whose boxes would span every joint at once (a hand of four three-joint fingers: boxes
//! of twelve dimensions, against four blocks of three). [`super::certified::certified_bounds`]
//! takes the blocks; this module forms them ([`SubtreeBlocks`], once for subtrees that are copies
//! of each other) and joins their sampled estimates. The whole robot's forms ([`WholeForms`])
//! are derived only where a block cannot stand for its members.

use std::sync::OnceLock;

use nalgebra::Vector3;
use rayon::prelude::*;

use super::enclosure::forms::BoundForms;
use super::rates::time_derivatives::RateForms;
use super::sampled::{Estimate, SampledBounds, Sense, VelocityCoverage};
use crate::dynamics::ClosedForm;
use crate::region::Region;
use crate::robot::{independent_subtrees, Body, Robot, Subtree};

/// The whole robot's closed forms of the bounds and of the rates ([`RateForms`]), each
/// derived on first use in a graph of its own. A robot of one part needs the forms of the
/// bounds in every search. A tree of independent subtrees is bounded block by block and needs
/// the whole's only where a block cannot stand for its members (the weighted certificate, or
/// members mounted at another tilt to gravity); the whole's second derivatives of M, over
/// every coordinate at once, would otherwise cost more than all the blocks' together.
pub struct WholeForms {
    robot: Robot,
    gravity: Vector3<f64>,
    forms: OnceLock<BoundForms>,
    rates: OnceLock<RateForms>,
}

impl WholeForms {
    /// The forms of `robot` under `gravity`, not yet derived.
    pub fn new(robot: &Robot, gravity: &Vector3<f64>) -> WholeForms {
        WholeForms {
            robot: robot.clone(),
            gravity: *gravity,
            forms: OnceLock::new(),
            rates: OnceLock::new(),
        }
    }

    /// The closed forms of the bounds ([`BoundForms`]).
    pub fn forms(&self) -> &BoundForms {
        self.forms
            .get_or_init(|| BoundForms::new(&mut ClosedForm::derive(&self.robot, &self.gravity)))
    }

    /// The closed forms of the rates ([`RateForms`]).
    pub fn rates(&self) -> &RateForms {
        self.rates.get_or_init(|| {
            RateForms::new(
                &mut ClosedForm::derive(&self.robot, &self.gravity),
                &self.gravity,
            )
        })
    }
}

/// One independent subtree with its part of R, the closed forms of its block of M and those of
/// its rates ([`RateForms`], for the momentum certificate's effort check and remainders).
pub struct SubtreeForms {
    pub subtree: Subtree,
    pub region: Region,
    pub forms: BoundForms,
    pub rates: RateForms,
}

/// The diagonal blocks of M of a robot of several independent subtrees.
///
/// Subtrees that differ only in where their roots are mounted on the base (the two arms of a
/// dual-arm robot) have the same block: the kinetic energy of a subtree is the same in any fixed
/// frame, so its block of M does not depend on the poses of its root joints, and two subtrees whose
/// bodies, joints and parts of R are otherwise equal (to the bit) have the same M(q) over the same
/// box. Every bound and estimate of the block then holds for both, so each class of equal subtrees
/// is bounded once.
pub struct SubtreeBlocks {
    /// The first subtree of each class, with its closed forms.
    pub distinct: Vec<SubtreeForms>,
    /// Every subtree in order: its coordinates among the whole's, and its class in `distinct`.
    pub members: Vec<(Vec<usize>, usize)>,
    /// Whether every member of each class also sees gravity as its class's first does (the
    /// same Rᵀg in each root body's frame), so that G, unlike M, is shared by the class too: a
    /// subtree mounted at another tilt has the same block of M but another G.
    pub gravity_alike: bool,
}

impl SubtreeBlocks {
    /// The blocks of `robot` on `region`, with the closed forms of each class (`gravity` is the
    /// closed forms'; the bounds of M do not depend on it, the rates' G does); `None` when the
    /// robot is one part, whose closed forms are the whole's.
    pub fn new(robot: &Robot, region: &Region, gravity: &Vector3<f64>) -> Option<SubtreeBlocks> {
        let subtrees = independent_subtrees(robot);
        if subtrees.len() < 2 {
            return None;
        }
        let mut classes: Vec<(Subtree, Region)> = Vec::new();
        let mut members = Vec::with_capacity(subtrees.len());
        let mut gravity_alike = true;
        for subtree in subtrees {
            let part = region.restrict(&subtree.coordinates);
            let class = classes
                .iter()
                .position(|(s, r)| same_block(s, r, &subtree, &part))
                .unwrap_or_else(|| {
                    classes.push((subtree.clone(), part));
                    classes.len() - 1
                });
            gravity_alike &=
                root_gravity(&classes[class].0, gravity) == root_gravity(&subtree, gravity);
            members.push((subtree.coordinates, class));
        }
        // Each class is derived in a graph of its own: in parallel, in the classes' order.
        let distinct = classes
            .into_par_iter()
            .map(|(subtree, region)| {
                let mut closed = ClosedForm::derive(&subtree.robot, gravity);
                SubtreeForms {
                    forms: BoundForms::new(&mut closed),
                    rates: RateForms::new(&mut closed, gravity),
                    subtree,
                    region,
                }
            })
            .collect();
        Some(SubtreeBlocks {
            distinct,
            members,
            gravity_alike,
        })
    }

    /// A per-coordinate quantity of the whole robot of `dof` coordinates from that of each
    /// class, `per_class[c]` on class c's coordinates in its own order: a quantity of one
    /// joint that depends on its own subtree alone (the torque of a joint, whose row of M and
    /// entry of G involve its subtree only), scattered to every member of the class.
    pub fn scattered(&self, dof: usize, per_class: &[Vec<f64>]) -> Vec<f64> {
        let mut whole = vec![0.0; dof];
        for (coordinates, class) in &self.members {
            for (&c, &x) in coordinates.iter().zip(&per_class[*class]) {
                whole[c] = x;
            }
        }
        whole
    }

    /// The sampled estimates of the whole robot of `dof` coordinates from those of the classes,
    /// `estimates[c]` for class c: each the best of the subtrees' (module documentation),
    /// attained at the state made of every subtree's own state for that estimate (its class's,
    /// on its coordinates), where the whole's value is that best one.
    pub fn joined_estimates(&self, dof: usize, estimates: &[SampledBounds]) -> SampledBounds {
        let join = |pick: fn(&SampledBounds) -> &Estimate| -> Estimate {
            let parts: Vec<(&[usize], &Estimate)> = self
                .members
                .iter()
                .map(|(coordinates, class)| (coordinates.as_slice(), pick(&estimates[*class])))
                .collect();
            joined(dof, &parts)
        };
        SampledBounds {
            m_eig_min: join(|s| &s.m_eig_min),
            m_eig_max: join(|s| &s.m_eig_max),
            c_norm_max: join(|s| &s.c_norm_max),
            mdot_norm_max: join(|s| &s.mdot_norm_max),
            minv_dot_norm_max: join(|s| &s.minv_dot_norm_max),
        }
    }
}

/// Gravity in the frame of each root body of `subtree` (whose pose is its origin on the fixed
/// base), in the order of its bodies.
fn root_gravity(subtree: &Subtree, gravity: &Vector3<f64>) -> Vec<Vector3<f64>> {
    subtree
        .robot
        .bodies
        .iter()
        .filter(|b| b.parent.is_none())
        .map(|b| b.origin.rotation.transpose() * gravity)
        .collect()
}

/// Whether subtrees `a` on `ra` and `b` on `rb` have the same block of M over the same box
/// (see [`SubtreeBlocks`]): equal bodies but for the names and the root bodies' origins, equal
/// joints but for the names and limits, and equal parts of R.
fn same_block(a: &Subtree, ra: &Region, b: &Subtree, rb: &Region) -> bool {
    let body = |x: &Body, y: &Body| {
        x.parent == y.parent
            && (x.parent.is_none() || x.origin == y.origin)
            && x.kind == y.kind
            && x.axis == y.axis
            && x.coord == y.coord
            && x.inertia == y.inertia
    };
    let (x, y) = (&a.robot, &b.robot);
    x.bodies.len() == y.bodies.len()
        && x.joints.len() == y.joints.len()
        && x.bodies.iter().zip(&y.bodies).all(|(p, q)| body(p, q))
        && x.joints
            .iter()
            .zip(&y.joints)
            .all(|(p, q)| p.kind == q.kind && p.body == q.body)
        && ra.joints().iter().zip(rb.joints()).all(|(p, q)| {
            p.range() == q.range()
                && p.qd_max() == q.qd_max()
                && p.bound_interval() == q.bound_interval()
        })
}

/// One estimate of the whole from the subtrees' (see [`joined_estimates`]).
///
/// # Panics
/// If `parts` is empty or its senses differ.
fn joined(dof: usize, parts: &[(&[usize], &Estimate)]) -> Estimate {
    let sense = parts[0].1.sense;
    assert!(parts.iter().all(|(_, e)| e.sense == sense), "one quantity");
    let value = parts
        .iter()
        .map(|(_, e)| e.value)
        .reduce(|a, b| match sense {
            Sense::Min => a.min(b),
            Sense::Max => a.max(b),
        })
        .expect("a robot has a subtree");
    let mut q = vec![0.0; dof];
    let mut qd = vec![0.0; dof];
    for (coordinates, e) in parts {
        for (k, &i) in coordinates.iter().enumerate() {
            q[i] = e.q[k];
            qd[i] = e.qd[k];
        }
    }
    Estimate {
        sense,
        value,
        q,
        qd,
        velocities: joined_coverage(parts.iter().map(|(_, e)| e.velocities)),
    }
}

/// The velocities the joined estimate was searched over. One quantity has one velocity shape,
/// so every subtree's coverage is of the same kind; at each position each subtree's extremum is
/// over its own velocities, which for a block-diagonal matrix is the extremum over the product
/// of their sets: every vertex of the whole box when each subtree tried all of its own. The
/// count is the vertices evaluated, summed over the subtrees.
fn joined_coverage(parts: impl Iterator<Item = VelocityCoverage>) -> VelocityCoverage {
    use VelocityCoverage::{AllVertices, SomeVertices};
    parts
        .reduce(|a, b| match (a, b) {
            (AllVertices { count: x }, AllVertices { count: y }) => AllVertices { count: x + y },
            (
                AllVertices { count: x } | SomeVertices { count: x },
                AllVertices { count: y } | SomeVertices { count: y },
            ) => SomeVertices { count: x + y },
            (a, _) => a,
        })
        .expect("a robot has a subtree")
}

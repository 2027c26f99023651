//! A lower bound of λmin(M(q)) that holds at every configuration, from the URDF's constants
//! alone: the floor under the certified Mm of controller.md §5.
//!
//! The kinetic energy is a sum over bodies, q̇ᵀM q̇ = Σ_b v_bᵀ 𝓘_b v_b, with v_b the spatial
//! velocity of body b in its own frame and 𝓘_b its constant 6×6 spatial inertia, so
//! q̇ᵀM q̇ ≥ Σ_b μ_b ‖v_b‖² with μ_b = λmin(𝓘_b). Velocities propagate as
//! v_b = X_b v_p + S_b ẋ_b (p the parent body, X_b the motion transform from the parent frame,
//! S_b the unit joint axis), so |ẋ_b| = |S_bᵀ(v_b − X_b v_p)| ≤ ‖v_b‖ + k_b ‖v_p‖ with
//! k_b ≥ ‖X_b‖₂. A Plücker transform with rotation E and translation r has
//! ‖X‖₂ = ‖[[1, 0], [−r×, 1]]‖₂ = (|r| + √(|r|² + 4))/2, which depends on the length |r| of
//! the joint's origin offset only (plus the stroke, for a prismatic joint), not on q. With
//! (a + kb)² ≤ (1 + k²)(a² + b²),
//!
//! ```text
//! Σ_b ẋ_b² ≤ Σ_c w_c ‖v_c‖²,   w_c = (1 + k_c²)·[c has a parent] + [c is a root]
//!                                     + Σ_{d child of c} (1 + k_d²),
//! ```
//!
//! so Σ_b ẋ_b² ≤ max_c (w_c / μ_c) · q̇ᵀM q̇. Every independent coordinate is the joint
//! coordinate of its own body, so ‖q̇‖² ≤ Σ_b ẋ_b², and λmin(M(q)) ≥ min_c μ_c / w_c.
//!
//! μ_c only has to bound v_cᵀ𝓘_c v_c / ‖v_c‖² over the velocities body c can have. A body on
//! the fixed base moves along its own axis only, v_c = S_c ẋ_c with ‖v_c‖ = |ẋ_c|, so its μ_c
//! is S_cᵀ𝓘_c S_c, the inertia about (or the mass along) its axis, ≥ λmin(𝓘_c). That is
//! what a first link modelled as a pure rotor needs (the PUMA 560's link 1: no mass, an
//! inertia about the axis), and it makes the bound exact for one body on the base.
//!
//! The bound is loose (it ignores how the transforms align), but it needs no search, holds on
//! the whole configuration space and is positive whenever every body has a positive definite
//! spatial inertia (on the base: a positive inertia along its axis). Any other body without
//! mass (an intermediate frame) makes it zero: the branch and bound must then prove
//! positivity on its own.

use super::interval_matrix::{lambda_min_lower, SymmetricIntervalMatrix};
use crate::expr::Interval;
use crate::rbd::subspace;
use crate::robot::{JointKind, Robot};
use crate::spatial::SpatialInertia;
use nalgebra::Vector6;

/// The configuration-independent lower bound of λmin(M(q)) of the module documentation; the
/// longest stroke of each prismatic joint is taken from `prismatic_reach` (body index →
/// max |x| over its range). Rounded down; zero when some body has no positive definite
/// spatial inertia.
pub fn inertia_floor(robot: &Robot, prismatic_reach: &dyn Fn(usize) -> f64) -> f64 {
    let n = robot.bodies.len();
    let mut k_squared = vec![Interval::point(0.0); n];
    for (b, body) in robot.bodies.iter().enumerate() {
        let offset = Interval::point(body.origin.translation.norm());
        let reach = match body.kind {
            JointKind::Prismatic => offset + Interval::point(prismatic_reach(b)),
            JointKind::Revolute { .. } => offset,
        };
        let four = Interval::point(4.0);
        let k = (reach + (reach * reach + four).sqrt()) * Interval::point(0.5);
        k_squared[b] = k * k;
    }
    let one = Interval::point(1.0);
    let mut weight: Vec<Interval> = robot
        .bodies
        .iter()
        .enumerate()
        .map(|(b, body)| match body.parent {
            Some(_) => one + k_squared[b],
            None => one,
        })
        .collect();
    for (d, body) in robot.bodies.iter().enumerate() {
        if let Some(p) = body.parent {
            weight[p] = weight[p] + one + k_squared[d];
        }
    }
    robot
        .bodies
        .iter()
        .zip(&weight)
        .map(|(body, w)| {
            let i = &body.inertia;
            let spatial = SpatialInertia::from_com(i.mass, &i.com, &i.inertia_com).to_matrix();
            // The hull of the two rounded triangles encloses the exact symmetric matrix.
            let m = SymmetricIntervalMatrix::from_lower_fn(6, |r, c| {
                let (a, b) = (spatial[(r, c)], spatial[(c, r)]);
                Interval::new(a.min(b), a.max(b))
            });
            let mu = match body.parent {
                Some(_) => lambda_min_lower(&m),
                None => along_axis(&m, &subspace(body).to_vector()),
            };
            if mu > 0.0 {
                (Interval::point(mu) / *w).lo
            } else {
                0.0
            }
        })
        .fold(f64::INFINITY, f64::min)
        .max(0.0)
}

/// A lower bound of Sᵀ𝓘S / ‖S‖² for the enclosed spatial inertia `m` (outward rounded).
fn along_axis(m: &SymmetricIntervalMatrix, s: &Vector6<f64>) -> f64 {
    let point = |x: f64| Interval::point(x);
    let mut energy = point(0.0);
    let mut norm = point(0.0);
    for (r, &sr) in s.iter().enumerate() {
        norm = norm + point(sr) * point(sr);
        for (c, &sc) in s.iter().enumerate() {
            energy = energy + point(sr) * point(sc) * m.get(r, c);
        }
    }
    (energy / norm).lo
}

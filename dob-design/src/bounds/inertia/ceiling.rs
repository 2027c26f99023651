//! An upper bound of λmax(M(q)) that holds at every configuration of R, from the URDF's
//! constants and the prismatic strokes: a ceiling over the certified MM of controller.md §5
//! beside [`super::energy_ratio`]'s, which is far tighter; this one needs no solver, and is
//! the ceiling when the other's programme finds none.
//!
//! λmax(M) is the largest q̇ᵀM q̇ = 2T over unit ‖q̇‖, and the kinetic energy is a sum over
//! bodies of ½ m_b ‖v_b‖² + ½ ω_bᵀ I_b ω_b, with v_b the velocity of the centre of mass and I_b
//! the inertia about it (no cross term about the centre of mass). Each joint j on the path from
//! body b to the base moves b: a revolute joint adds ẋ_j s_j to ω_b and ẋ_j s_j × (c_b − o_j) to
//! v_b (s_j its unit axis through o_j, c_b the centre of mass), a prismatic one ẋ_j s_j to v_b.
//! With ẋ_j = m_j q̇_k (k the coordinate of j, m_j its mimic multiplier, 1 for an independent
//! joint),
//!
//! ```text
//! ‖ω_b‖ ≤ Σ_k a_bk |q̇_k|,  a_bk = Σ_{revolute j ∋ b, coordinate k} |m_j|,
//! ‖v_b‖ ≤ Σ_k d_bk |q̇_k|,  d_bk = Σ_{j ∋ b, coordinate k} |m_j| ρ_bj,
//! ```
//!
//! with ρ_bj ≥ |c_b − o_j| for a revolute j (the centre of mass's offset plus the origin
//! offsets, and strokes of prismatic joints, on the path between them) and ρ_bj = 1 for a
//! prismatic j. By Cauchy–Schwarz (Σ_k a_k |q̇_k|)² ≤ ‖a‖²‖q̇‖², so
//!
//! ```text
//! λmax(M(q)) ≤ Σ_b m_b ‖d_b‖² + λmax(I_b) ‖a_b‖².
//! ```
//!
//! It ignores how the axes align (every joint's contribution adds at full length): on the
//! 7-DOF example arm it is 14.3 against a sampled MM of 4.6.

use crate::bounds::enclosure::interval_matrix::{lambda_max_upper, SymmetricIntervalMatrix};
use crate::expr::Interval;
use crate::robot::{Coord, JointKind, Robot};

/// The configuration-independent upper bound of λmax(M(q)) of the module documentation, for
/// the strokes `prismatic_reach` (body index → max |x| over its range). Rounded up.
pub fn inertia_ceiling(robot: &Robot, prismatic_reach: &dyn Fn(usize) -> f64) -> f64 {
    let p = Interval::point;
    let n = robot.dof();
    let mut total = p(0.0);
    for (b, body) in robot.bodies.iter().enumerate() {
        let i = &body.inertia;
        let mut angular = vec![p(0.0); n];
        let mut linear = vec![p(0.0); n];
        // ρ: the distance from the current joint's origin to b's centre of mass, bounded.
        let mut reach = p(i.com.norm());
        let mut j = Some(b);
        while let Some(k) = j {
            let joint = &robot.bodies[k];
            let (coordinate, multiplier) = match joint.coord {
                Coord::Independent(c) => (c, 1.0),
                Coord::Mimic {
                    master, multiplier, ..
                } => (master, multiplier.abs()),
            };
            let m = p(multiplier);
            match joint.kind {
                JointKind::Revolute { .. } => {
                    angular[coordinate] = angular[coordinate] + m;
                    linear[coordinate] = linear[coordinate] + m * reach;
                }
                JointKind::Prismatic => {
                    linear[coordinate] = linear[coordinate] + m;
                    reach = reach + p(prismatic_reach(k));
                }
            }
            reach = reach + p(joint.origin.translation.norm());
            j = joint.parent;
        }
        let squared = |v: &[Interval]| v.iter().fold(p(0.0), |acc, &x| acc + x * x);
        let rotational = SymmetricIntervalMatrix::from_lower_fn(3, |r, c| {
            let (x, y) = (i.inertia_com[(r, c)], i.inertia_com[(c, r)]);
            Interval::new(x.min(y), x.max(y))
        });
        let spin = p(lambda_max_upper(&rotational).max(0.0));
        total = total + p(i.mass) * squared(&linear) + spin * squared(&angular);
    }
    total.hi
}

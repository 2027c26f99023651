//! A lower bound of λmin(M(q)) that holds at every configuration, from the URDF's constants
//! alone: the floor under the certified Mm of controller.md §5.
//!
//! The kinetic energy is a sum over bodies, q̇ᵀM q̇ = Σ_b v_bᵀ 𝓘_b v_b, with v_b the spatial
//! velocity of body b in its own frame and 𝓘_b its constant 6×6 spatial inertia. Velocities
//! propagate as v_b = X_J(x_b) X_b v_p + S_b ẋ_b: p the parent body, X_b the constant motion
//! transform of the joint's origin, X_J the joint's own motion and S_b its axis. A joint's own
//! motion (a rotation about its axis or a translation along it) leaves the axis in place,
//! X_J(x)ᵀ S_b = S_b, so every joint rate is a linear function of the body velocities with
//! constant coefficients:
//!
//! ```text
//! ẋ_b = (S_bᵀ v_b − (X_bᵀ S_b)ᵀ v_p) / ‖S_b‖²        (v_p = 0 for a body on the base).
//! ```
//!
//! Stack the body velocities in one vector v: a body on the base by its rate ẋ_b alone (it
//! moves along its axis only, v_b = S_b ẋ_b), every other body by its six components. Then
//! q̇ᵀM q̇ = vᵀ𝓘v with 𝓘 block diagonal, and, since every independent coordinate is the
//! joint coordinate of its own body, ‖q̇‖² = Σ_b ẋ_b² over those bodies = vᵀQv with
//! Q = Σ_b a_b a_bᵀ (a_b the coefficients above). Both are constant, and the velocities the
//! robot can have are some of all v, so
//!
//! ```text
//! 𝓘 − cQ ⪰ 0   ⟹   q̇ᵀM(q) q̇ ≥ c‖q̇‖² at every q,   i.e. λmin(M(q)) ≥ c.
//! ```
//!
//! The largest such c, 1/λmax(L⁻¹QL⁻ᵀ) with 𝓘 = LLᵀ, is estimated in floating point and
//! proven by the interval Cholesky test of 𝓘 − cQ, with 𝓘 and Q enclosed from the URDF's
//! numbers in interval arithmetic; the estimate is lowered in steps until the test passes.
//!
//! The relaxation ignores which velocities the chain can produce (a body away from the base
//! is given six independent ones), so the bound is below the true minimum: on the 7-DOF
//! example arm 1.31e-3 against a sampled 4.40e-3, on the UR5 6.66e-3 against 1.58e-2. It
//! needs no search, holds on the whole configuration space and is exact for one body on the
//! base. It is zero when 𝓘 is singular, e.g. for a body without mass away from the base or a
//! point mass, which turns about its centre of mass for free: the branch and bound must then
//! prove positivity on its own.

use super::interval_matrix::{is_positive_definite, SymmetricIntervalMatrix};
use crate::expr::Interval;
use crate::robot::{Body, Coord, JointKind, Robot};

/// The configuration-independent lower bound of λmin(M(q)) of the module documentation,
/// proven in interval arithmetic; zero when none is found.
pub fn inertia_floor(robot: &Robot) -> f64 {
    let layout = Layout::new(robot);
    let inertia = layout.inertia(robot);
    let rates = layout.rates(robot);
    let dim = layout.dim;
    let quadratic = |i: usize, j: usize| {
        rates
            .iter()
            .fold(Interval::point(0.0), |acc, a| acc + a[i] * a[j])
    };
    let q = SymmetricIntervalMatrix::from_lower_fn(dim, quadratic);
    let Some(estimate) = estimate(&inertia, &q) else {
        return 0.0;
    };
    BACK_OFF
        .iter()
        .map(|&k| estimate * (1.0 - 0.5_f64.powi(k)))
        .find(|&c| {
            let shifted = SymmetricIntervalMatrix::from_lower_fn(dim, |i, j| {
                inertia.get(i, j) - Interval::point(c) * q.get(i, j)
            });
            is_positive_definite(&shifted)
        })
        .unwrap_or(0.0)
}

/// The relative steps 2^-k by which the floating-point estimate is lowered until it is proven.
const BACK_OFF: [i32; 19] = [
    52, 50, 48, 46, 44, 40, 36, 32, 28, 24, 20, 16, 12, 8, 6, 4, 3, 2, 1,
];

/// Where each body's velocity sits in the stacked v: one coordinate for a body on the base,
/// six for the others.
struct Layout {
    offset: Vec<usize>,
    dim: usize,
}

impl Layout {
    fn new(robot: &Robot) -> Layout {
        let mut offset = Vec::with_capacity(robot.bodies.len());
        let mut dim = 0;
        for body in &robot.bodies {
            offset.push(dim);
            dim += if body.parent.is_none() { 1 } else { 6 };
        }
        Layout { offset, dim }
    }

    /// 𝓘: each body's spatial inertia [[Ī, h×], [−h×, m·1]] (about its frame's origin, from
    /// the parallel-axis theorem), reduced to Sᵀ𝓘S for a body on the base.
    fn inertia(&self, robot: &Robot) -> SymmetricIntervalMatrix {
        let blocks: Vec<[[Interval; 6]; 6]> = robot.bodies.iter().map(spatial_inertia).collect();
        let mut entries = vec![Interval::point(0.0); self.dim * self.dim];
        for (b, body) in robot.bodies.iter().enumerate() {
            let o = self.offset[b];
            let block = &blocks[b];
            if body.parent.is_none() {
                // Over the axis's nonzero components only: each interval sum widens by an ulp.
                let s = axis_vector(body);
                let along: Vec<usize> = (0..6).filter(|&k| s[k] != Interval::point(0.0)).collect();
                let energy = along.iter().fold(Interval::point(0.0), |acc, &r| {
                    along
                        .iter()
                        .fold(acc, |acc, &c| acc + s[r] * block[r][c] * s[c])
                });
                entries[o * self.dim + o] = energy;
            } else {
                for r in 0..6 {
                    for c in 0..6 {
                        entries[(o + r) * self.dim + o + c] = block[r][c];
                    }
                }
            }
        }
        SymmetricIntervalMatrix::from_lower_fn(self.dim, |i, j| entries[i * self.dim + j])
    }

    /// The coefficients a_b of each independent coordinate's rate in the stacked v.
    fn rates(&self, robot: &Robot) -> Vec<Vec<Interval>> {
        robot
            .bodies
            .iter()
            .enumerate()
            .filter(|(_, body)| matches!(body.coord, Coord::Independent(_)))
            .map(|(b, body)| {
                let mut a = vec![Interval::point(0.0); self.dim];
                let s = axis_vector(body);
                let norm = s.iter().fold(Interval::point(0.0), |acc, &x| acc + x * x);
                let o = self.offset[b];
                match body.parent {
                    None => a[o] = Interval::point(1.0),
                    Some(p) => {
                        for (k, &x) in s.iter().enumerate() {
                            a[o + k] = x / norm;
                        }
                        let moved = transposed_origin_times(body, &s);
                        let op = self.offset[p];
                        if robot.bodies[p].parent.is_none() {
                            let sp = axis_vector(&robot.bodies[p]);
                            let along =
                                (0..6).fold(Interval::point(0.0), |acc, k| acc + moved[k] * sp[k]);
                            a[op] = -(along / norm);
                        } else {
                            for (k, &x) in moved.iter().enumerate() {
                                a[op + k] = -(x / norm);
                            }
                        }
                    }
                }
                a
            })
            .collect()
    }
}

/// The joint axis as a spatial motion vector (angular; linear), exact from the model's axis.
fn axis_vector(body: &Body) -> [Interval; 6] {
    let zero = Interval::point(0.0);
    let a = body.axis.map(Interval::point);
    match body.kind {
        JointKind::Revolute { .. } => [a[0], a[1], a[2], zero, zero, zero],
        JointKind::Prismatic => [zero, zero, zero, a[0], a[1], a[2]],
    }
}

/// X_bᵀ s for the motion transform X_b = [[Rᵀ, 0], [−Rᵀ[p]×, Rᵀ]] from the parent's frame to
/// the joint's (R, p the origin's rotation and translation): Xᵀ = [[R, [p]×R], [0, R]].
fn transposed_origin_times(body: &Body, s: &[Interval; 6]) -> [Interval; 6] {
    let rotation = body.origin.rotation.map(Interval::point);
    let p = body.origin.translation.map(Interval::point);
    let rotate = |v: [Interval; 3]| -> [Interval; 3] {
        std::array::from_fn(|i| {
            (0..3).fold(Interval::point(0.0), |acc, k| acc + rotation[(i, k)] * v[k])
        })
    };
    let angular = rotate([s[0], s[1], s[2]]);
    let linear = rotate([s[3], s[4], s[5]]);
    let moment = [
        p[1] * linear[2] - p[2] * linear[1],
        p[2] * linear[0] - p[0] * linear[2],
        p[0] * linear[1] - p[1] * linear[0],
    ];
    [
        angular[0] + moment[0],
        angular[1] + moment[1],
        angular[2] + moment[2],
        linear[0],
        linear[1],
        linear[2],
    ]
}

/// The body's 6×6 spatial inertia about its frame's origin, [[I_c − m[c]×², m[c]×],
/// [−m[c]×, m·1]], enclosed in interval arithmetic.
fn spatial_inertia(body: &Body) -> [[Interval; 6]; 6] {
    let i = &body.inertia;
    let m = Interval::point(i.mass);
    let c = i.com.map(Interval::point);
    let zero = Interval::point(0.0);
    let cross = [
        [zero, -c[2], c[1]],
        [c[2], zero, -c[0]],
        [-c[1], c[0], zero],
    ];
    let mut x = [[zero; 6]; 6];
    for r in 0..3 {
        for k in 0..3 {
            let square = (0..3).fold(zero, |acc, l| acc + cross[r][l] * cross[l][k]);
            x[r][k] = Interval::point(i.inertia_com[(r, k)]) - m * square;
            x[r][3 + k] = m * cross[r][k];
            x[3 + r][k] = -(m * cross[r][k]);
        }
        x[3 + r][3 + r] = m;
    }
    x
}

/// 1/λmax(L⁻¹QL⁻ᵀ) for the midpoints, 𝓘 = LLᵀ: the largest c with 𝓘 − cQ ⪰ 0, in floating
/// point; `None` when 𝓘 is not numerically positive definite or Q vanishes.
fn estimate(inertia: &SymmetricIntervalMatrix, q: &SymmetricIntervalMatrix) -> Option<f64> {
    let l = inertia.midpoint().cholesky()?.l();
    let l_inv = l.try_inverse()?;
    let w = &l_inv * q.midpoint() * l_inv.transpose();
    let w = (&w + w.transpose()) * 0.5;
    let top = w.symmetric_eigenvalues().max();
    (top > 0.0 && top.is_finite()).then(|| 1.0 / top)
}

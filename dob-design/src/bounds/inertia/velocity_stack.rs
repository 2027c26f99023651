//! The robot's body velocities stacked in one vector v, and the constant quadratic forms on
//! it that the configuration-independent bounds of λmin(M) and λmax(M) of controller.md §5
//! are made of ([`super::energy_ratio`]).
//!
//! The kinetic energy is a sum over bodies, q̇ᵀM q̇ = Σ_b v_bᵀ 𝓘_b v_b, with v_b the spatial
//! velocity of body b in its own frame and 𝓘_b its constant 6×6 spatial inertia. Velocities
//! propagate as
//!
//! ```text
//! v_b = X_J(x_b) u_b + S_b ẋ_b,    u_b = X_b v_p,
//! ```
//!
//! p the parent body, X_b the constant motion transform of the joint's origin, X_J the joint's
//! own motion and S_b its axis. In v a body on the base is its rate ẋ_b alone (it moves along
//! its axis only, v_b = S_b ẋ_b), every other body its six components. X_J leaves the axis in
//! place, X_J(x)ᵀ S_b = S_b, so every joint rate is a linear function of v with constant
//! coefficients, ẋ_b = S_bᵀ(v_b − u_b)/‖S_b‖², and three forms are constant:
//!
//! * the energy 𝓘: q̇ᵀM q̇ = vᵀ𝓘v, block diagonal;
//! * the rates Q: ‖q̇‖² = vᵀQv = Σ_b ẋ_b² over the bodies of independent coordinates (each is
//!   the joint coordinate of its own body);
//! * the invariants G: forms with vᵀGv = 0 (or ≥ 0) at every velocity the robot can have
//!   in R. With a_b = v_b − S_b ẋ_b = X_J(x_b) u_b, they say that X_J is the
//!   motion it is:
//!   - a revolute joint rotates both halves of u_b about the axis s: |a_ω|² = |u_ω|²,
//!     |a_v|² = |u_v|², a_ω·a_v = u_ω·u_v, s·(a_ω × a_v) = s·(u_ω × u_v), and s·a_v = s·u_v (a
//!     linear invariant ℓ, entered as the form ℓℓᵀ);
//!   - a prismatic joint at x along s shifts the linear half by x u_ω × s: a_ω = u_ω (three
//!     linear invariants) and (a_v − u_v)·u_ω = 0; and, with w = a_v − u_v = x r for
//!     r = u_ω × s, the stroke x ∈ [lo, hi] of R makes −(w − lo r)·(w − hi r) ≥ 0, a form
//!     that is nonnegative rather than zero;
//!   - a mimic joint's rate is m times its master's: ẋ_b²/m² − ẋ_k² = 0 (the squares, rather
//!     than ẋ_b − m ẋ_k, keep each form on one joint, a body and its parent).
//!
//!   These are all the quadratic invariants of one joint's motion (for a rotation: of a pair
//!   of vectors under rotations about s), so v ranges over the velocities the robot can have
//!   in R exactly when every joint's invariants hold, up to the revolute joints' limits (not
//!   used: the angles are free) and the sign of each mimic rate (which the squares leave
//!   free).
//!
//! Every form is enclosed in interval arithmetic from the URDF's numbers.

use crate::bounds::enclosure::interval_matrix::SymmetricIntervalMatrix;
use crate::expr::Interval;
use crate::robot::{Body, Coord, JointKind, Robot};

/// A linear form on the stacked v: its coefficients.
type Linear = Vec<Interval>;

/// A constant quadratic form G on v that the robot's velocities constrain.
pub struct Invariant {
    pub form: SymmetricIntervalMatrix,
    pub kind: InvariantKind,
}

/// What vᵀGv is at every velocity of the robot.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InvariantKind {
    /// vᵀGv = 0.
    Vanishing,
    /// vᵀGv ≥ 0.
    Nonnegative,
}

impl Invariant {
    fn vanishing(form: SymmetricIntervalMatrix) -> Invariant {
        Invariant {
            form,
            kind: InvariantKind::Vanishing,
        }
    }
}

/// The stacked body velocities of a robot and the forms on them (module documentation).
pub struct VelocityStack {
    /// Where each body's velocity starts in v.
    pub offset: Vec<usize>,
    /// How many coordinates each body has in v: 1 on the base, 6 elsewhere.
    pub size: Vec<usize>,
    /// Each body's parent body.
    pub parent: Vec<Option<usize>>,
    /// The length of v.
    pub dim: usize,
    /// 𝓘, with q̇ᵀM q̇ = vᵀ𝓘v.
    pub energy: SymmetricIntervalMatrix,
    /// Q, with ‖q̇‖² = vᵀQv.
    pub rates: SymmetricIntervalMatrix,
    /// The invariants G.
    pub invariants: Vec<Invariant>,
}

impl VelocityStack {
    /// The stack of `robot`, with `stroke(b)` the range over R of the coordinate of each
    /// prismatic body b.
    pub fn new(robot: &Robot, stroke: &dyn Fn(usize) -> Interval) -> VelocityStack {
        let layout = Layout::new(robot);
        let dim = layout.dim;
        let mut energy = Quadratic::zero(dim);
        let mut rates = Quadratic::zero(dim);
        let mut invariants = Vec::new();
        let mut joint_rates: Vec<Linear> = Vec::with_capacity(robot.bodies.len());
        let one = Interval::point(1.0);
        for (b, body) in robot.bodies.iter().enumerate() {
            let inertia = spatial_inertia(body);
            let velocity = layout.velocity(robot, b);
            for r in 0..6 {
                for c in 0..6 {
                    if inertia[r][c] != Interval::point(0.0) {
                        energy.add_outer(inertia[r][c], &velocity[r], &velocity[c]);
                    }
                }
            }
            let independent = matches!(body.coord, Coord::Independent(_));
            let Some(p) = body.parent else {
                let mut rate = layout.zero();
                rate[layout.offset[b]] = one;
                if independent {
                    rates.add_outer(one, &rate, &rate);
                }
                joint_rates.push(rate);
                continue;
            };
            let parent = layout.velocity(robot, p);
            let transform = origin_transform(body);
            let u: [Linear; 6] = std::array::from_fn(|r| {
                transform[r]
                    .iter()
                    .zip(&parent)
                    .fold(layout.zero(), |acc, (&x, f)| add(&acc, &scale(x, f)))
            });
            let s = axis_vector(body);
            let norm = s.iter().fold(Interval::point(0.0), |acc, &x| acc + x * x);
            let d: [Linear; 6] = std::array::from_fn(|r| sub(&velocity[r], &u[r]));
            let rate = (0..6).fold(layout.zero(), |acc, k| {
                add(&acc, &scale(s[k] / norm, &d[k]))
            });
            if independent {
                rates.add_outer(one, &rate, &rate);
            }
            joint_rates.push(rate.clone());
            let a: [Linear; 6] = std::array::from_fn(|r| sub(&velocity[r], &scale(s[r], &rate)));
            invariants.extend(match body.kind {
                JointKind::Revolute { .. } => revolute_invariants(&a, &u, &d, &body.axis),
                JointKind::Prismatic => prismatic_invariants(&a, &u, &d, &body.axis, stroke(b)),
            });
        }
        invariants.extend(mimic_invariants(robot, &joint_rates, dim));
        VelocityStack {
            offset: layout.offset,
            size: layout.size,
            parent: layout.parent,
            dim,
            energy: energy.into_matrix(),
            rates: rates.into_matrix(),
            invariants,
        }
    }
}

/// Where each body's velocity sits in v.
struct Layout {
    offset: Vec<usize>,
    size: Vec<usize>,
    parent: Vec<Option<usize>>,
    dim: usize,
}

impl Layout {
    fn new(robot: &Robot) -> Layout {
        let mut offset = Vec::with_capacity(robot.bodies.len());
        let mut size = Vec::with_capacity(robot.bodies.len());
        let mut dim = 0;
        for body in &robot.bodies {
            offset.push(dim);
            let s = if body.parent.is_none() { 1 } else { 6 };
            size.push(s);
            dim += s;
        }
        Layout {
            offset,
            size,
            parent: robot.bodies.iter().map(|b| b.parent).collect(),
            dim,
        }
    }

    /// The zero linear form.
    fn zero(&self) -> Linear {
        vec![Interval::point(0.0); self.dim]
    }

    /// Body b's six velocity components as linear forms on v.
    fn velocity(&self, robot: &Robot, b: usize) -> [Linear; 6] {
        let o = self.offset[b];
        let s = axis_vector(&robot.bodies[b]);
        let on_base = self.parent[b].is_none();
        std::array::from_fn(|r| {
            let mut f = self.zero();
            if on_base {
                f[o] = s[r];
            } else {
                f[o + r] = Interval::point(1.0);
            }
            f
        })
    }
}

/// The mimic relations ẋ_b = m q̇_k, as ẋ_b²/m² − ẋ_k² = 0 with ẋ_k the rate of the body of
/// coordinate k: each square is a form on one joint (a body and its parent).
fn mimic_invariants(robot: &Robot, joint_rates: &[Linear], dim: usize) -> Vec<Invariant> {
    let one = Interval::point(1.0);
    robot
        .bodies
        .iter()
        .enumerate()
        .filter_map(|(b, body)| {
            let Coord::Mimic {
                master, multiplier, ..
            } = body.coord
            else {
                return None;
            };
            let k = robot
                .bodies
                .iter()
                .position(|x| x.coord == Coord::Independent(master))?;
            (multiplier != 0.0).then(|| {
                let m = Interval::point(multiplier);
                let mut g = Quadratic::zero(dim);
                g.add_outer(one / (m * m), &joint_rates[b], &joint_rates[b]);
                g.add_outer(-one, &joint_rates[k], &joint_rates[k]);
                Invariant::vanishing(g.into_matrix())
            })
        })
        .collect()
}

/// The invariants of a revolute joint about s (module documentation).
fn revolute_invariants(
    a: &[Linear; 6],
    u: &[Linear; 6],
    d: &[Linear; 6],
    axis: &nalgebra::Vector3<f64>,
) -> Vec<Invariant> {
    let dim = a[0].len();
    let s = axis.map(Interval::point);
    let one = Interval::point(1.0);
    // Σ_k w_k (x_{i_k} y_{j_k}ᵀ − u_{i_k} u_{j_k}ᵀ), for x = y = a.
    let pairs = |terms: &[(Interval, usize, usize)]| {
        let mut g = Quadratic::zero(dim);
        for &(w, i, j) in terms {
            g.add_outer(w, &a[i], &a[j]);
            g.add_outer(-w, &u[i], &u[j]);
        }
        g.into_matrix()
    };
    let along = (0..3).fold(vec![Interval::point(0.0); dim], |acc, k| {
        add(&acc, &scale(s[k], &d[3 + k]))
    });
    vec![
        pairs(&[(one, 0, 0), (one, 1, 1), (one, 2, 2)]),
        pairs(&[(one, 3, 3), (one, 4, 4), (one, 5, 5)]),
        pairs(&[(one, 0, 3), (one, 1, 4), (one, 2, 5)]),
        pairs(&[
            (s[0], 1, 5),
            (-s[0], 2, 4),
            (s[1], 2, 3),
            (-s[1], 0, 5),
            (s[2], 0, 4),
            (-s[2], 1, 3),
        ]),
        square(&along),
    ]
    .into_iter()
    .map(Invariant::vanishing)
    .collect()
}

/// The invariants of a prismatic joint along s with its coordinate in `stroke` (module
/// documentation).
fn prismatic_invariants(
    a: &[Linear; 6],
    u: &[Linear; 6],
    d: &[Linear; 6],
    axis: &nalgebra::Vector3<f64>,
    stroke: Interval,
) -> Vec<Invariant> {
    let dim = a[0].len();
    let one = Interval::point(1.0);
    let mut invariants: Vec<Invariant> = d[..3]
        .iter()
        .map(|l| Invariant::vanishing(square(l)))
        .collect();
    let w: [Linear; 3] = std::array::from_fn(|k| sub(&a[3 + k], &u[3 + k]));
    let mut shift = Quadratic::zero(dim);
    for k in 0..3 {
        shift.add_outer(one, &w[k], &u[k]);
    }
    invariants.push(Invariant::vanishing(shift.into_matrix()));
    if stroke.lo.is_finite() && stroke.hi.is_finite() {
        let s = axis.map(Interval::point);
        let r: [Linear; 3] = std::array::from_fn(|k| {
            let (i, j) = ((k + 1) % 3, (k + 2) % 3);
            sub(&scale(s[j], &u[i]), &scale(s[i], &u[j]))
        });
        let (lo, hi) = (Interval::point(stroke.lo), Interval::point(stroke.hi));
        let mut inside = Quadratic::zero(dim);
        for k in 0..3 {
            inside.add_outer(-one, &w[k], &w[k]);
            inside.add_outer(lo + hi, &w[k], &r[k]);
            inside.add_outer(-(lo * hi), &r[k], &r[k]);
        }
        invariants.push(Invariant {
            form: inside.into_matrix(),
            kind: InvariantKind::Nonnegative,
        });
    }
    invariants
}

/// The form ℓℓᵀ of a linear invariant ℓ = 0.
fn square(l: &Linear) -> SymmetricIntervalMatrix {
    let mut g = Quadratic::zero(l.len());
    g.add_outer(Interval::point(1.0), l, l);
    g.into_matrix()
}

/// A quadratic form being summed: the lower triangle of sym(Σ w x yᵀ).
struct Quadratic {
    dim: usize,
    lower: Vec<Interval>,
}

impl Quadratic {
    fn zero(dim: usize) -> Quadratic {
        Quadratic {
            dim,
            lower: vec![Interval::point(0.0); dim * dim],
        }
    }

    /// Adds w·sym(x yᵀ) = w (x yᵀ + y xᵀ)/2, over the nonzero coefficients only (each
    /// interval sum widens by an ulp).
    fn add_outer(&mut self, w: Interval, x: &Linear, y: &Linear) {
        let zero = Interval::point(0.0);
        let half = Interval::point(0.5);
        let nonzero =
            |f: &Linear| -> Vec<usize> { (0..f.len()).filter(|&i| f[i] != zero).collect() };
        let (xs, ys) = (nonzero(x), nonzero(y));
        for &i in &xs {
            for &j in &ys {
                let term = half * w * x[i] * y[j];
                let (r, c) = if i >= j { (i, j) } else { (j, i) };
                self.lower[r * self.dim + c] = self.lower[r * self.dim + c] + term;
                if i == j {
                    self.lower[r * self.dim + c] = self.lower[r * self.dim + c] + term;
                }
            }
        }
    }

    fn into_matrix(self) -> SymmetricIntervalMatrix {
        SymmetricIntervalMatrix::from_lower_fn(self.dim, |i, j| self.lower[i * self.dim + j])
    }
}

fn add(x: &Linear, y: &Linear) -> Linear {
    x.iter()
        .zip(y)
        .map(
            |(&a, &b)| match (a == Interval::point(0.0), b == Interval::point(0.0)) {
                (true, _) => b,
                (_, true) => a,
                _ => a + b,
            },
        )
        .collect()
}

fn sub(x: &Linear, y: &Linear) -> Linear {
    add(x, &y.iter().map(|&b| -b).collect())
}

fn scale(w: Interval, x: &Linear) -> Linear {
    x.iter()
        .map(|&a| if a == Interval::point(0.0) { a } else { w * a })
        .collect()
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

/// The motion transform X_b = [[Rᵀ, 0], [−Rᵀ[p]×, Rᵀ]] from the parent's frame to the joint's
/// (R, p the origin's rotation and translation), enclosed.
fn origin_transform(body: &Body) -> [[Interval; 6]; 6] {
    let e = body.origin.rotation.transpose().map(Interval::point);
    let p = body.origin.translation.map(Interval::point);
    let zero = Interval::point(0.0);
    let cross = [
        [zero, -p[2], p[1]],
        [p[2], zero, -p[0]],
        [-p[1], p[0], zero],
    ];
    let mut x = [[zero; 6]; 6];
    for r in 0..3 {
        for c in 0..3 {
            x[r][c] = e[(r, c)];
            x[3 + r][3 + c] = e[(r, c)];
            x[3 + r][c] = -(0..3).fold(zero, |acc, k| acc + e[(r, k)] * cross[k][c]);
        }
    }
    x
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

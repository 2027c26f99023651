//! The torque the reference envelope needs, per joint, certified over the position box of R.
//!
//! On the tracking manifold (z1 = z2 = 0, no disturbance) the control law (2) applies
//! τ = M(q) q̈d + C(q, q̇d) q̇d + G(q). Per joint i, (C(q, q̇)q̇)_i = q̇ᵀΓ_i q̇ with the
//! symmetric Christoffel matrix Γ_i\[j\]\[k\] = ½(∂M_ij/∂q_k + ∂M_ik/∂q_j − ∂M_jk/∂q_i) (§1). Over
//! the envelope ‖q̇d‖ ≤ V, ‖q̈d‖ ≤ A, at one q, the extremes are
//!
//! ```text
//! max τ_i =  A‖M_i,:‖ + V² max(λmax(Γ_i), 0) + G_i
//! min τ_i = −A‖M_i,:‖ + V² min(λmin(Γ_i), 0) + G_i
//! ```
//!
//! (q̈d along the row M_i,:, q̇d along the extreme eigenvector), so max |τ_i| is the larger of
//! max τ_i and −min τ_i, attained ([`needed_at`]). Over a box of positions the same expression
//! with enclosures bounds it: the centred enclosures of M and ∂M/∂q_k
//! ([`BoundForms`], the entries of Γ_i combined in that domain) give ‖M_i,:‖ from above and
//! λmax(Γ_i), λmin(Γ_i) of the interval matrix ([`lambda_max_upper`], [`lambda_min_lower`]),
//! and the centred enclosure of the closed-form G_i its range. Branch and bound over the
//! joints M or G depend on bounds each joint in turn, and stops as soon as the bound is below
//! the joint's effort limit (the question the certificate asks).
//!
//! Over the wide boxes of a 6- or 7-joint arm those enclosures are loose (the traced
//! Newton–Euler G loses the cancellations between its terms). Beside them, always, a bound
//! that needs no box ([`lever_arm_torque`]), from the Newton–Euler equations themselves:
//! the torque at joint j is s_j·Σ_b ((c_b − o_j) × m_b a_b + I_b α_b + ω_b × I_b ω_b) − the
//! same with a_b = g over the bodies b it carries (c_b a centre of mass, I_b the inertia about
//! it, o_j a point of the axis). With the bounds of [`super::inertia::ceiling`],
//! ‖ω_b‖ ≤ Σ_k a_bk|ẋ_k| and ‖v_b‖ ≤ Σ_k d_bk|ẋ_k| (and n_bk: one per joint on the path, so
//! ‖ẋ‖ restricted to it), ρ_jb ≥ |c_b − o_j| and Cauchy–Schwarz against ‖q̇d‖ ≤ V, ‖q̈d‖ ≤ A:
//!
//! ```text
//! |τ_j| ≤ A Σ_b (m_b ρ_jb ‖d_b‖ + λ_b ‖a_b‖) + V² Σ_b (3 m_b ρ_jb ‖n_b‖‖d_b‖ + 2 λ_b ‖a_b‖²)
//!        + g⊥ Σ_b m_b ρ_jb
//! ```
//!
//! (λ_b = λmax(I_b); the velocity-product acceleration of c_b is at most Ω_b D_b + 2 D_b N_b
//! with Ω, D, N the three sums, the angular one Ω_b², the gyroscopic torque λ_b Ω_b²; a
//! prismatic joint takes the force along its axis, ρ = 1 and no angular terms; g⊥ = |g × s_j|
//! for a joint on the fixed base, whose axis does not move, |g| otherwise). A coordinate is
//! the sum over the joints it drives, |m_j| times each. On every box, each of the three parts
//! is the smaller of its enclosure and its lever-arm bound.

use super::certified::prismatic_stroke;
use super::enclosure::centred::{Centred, Offsets};
use super::enclosure::forms::{BoundForms, Form, QBox};
use super::enclosure::interval_matrix::{
    lambda_max_upper, lambda_min_lower, SymmetricIntervalMatrix,
};
use super::enclosure::objectives::{affordable_boxes, lower, symmetric, with_lanes};
use super::enclosure::search::{search, BoxBound, BoxObjective, SearchSettings, Sense};
use super::rates::time_derivatives::RateForms;
use crate::dynamics::symbols::Q;
use crate::expr::{Interval, Ir};
use crate::rbd;
use crate::region::Region;
use crate::robot::{Coord, JointKind, Robot};
use crate::sampling::Halton;
use nalgebra::{DMatrix, DVector, Vector3};

/// The largest |τ_i| over the envelope at one position, every joint (module documentation):
/// `m` = M(q), `dm[k]` = ∂M/∂q_k for every joint k, `g` = G(q), `v` = sup‖q̇d‖,
/// `a` = sup‖q̈d‖.
pub fn needed_at(
    m: &DMatrix<f64>,
    dm: &[DMatrix<f64>],
    g: &DVector<f64>,
    v: f64,
    a: f64,
) -> Vec<f64> {
    let n = m.nrows();
    (0..n)
        .map(|i| {
            let gamma = DMatrix::from_fn(n, n, |j, k| rbd::christoffel_symbol(dm, i, j, k));
            let gamma = (&gamma + gamma.transpose()) * 0.5;
            let e = gamma.symmetric_eigenvalues();
            let row = m.row(i).norm() * a;
            let top = row + v * v * e.max().max(0.0) + g[i];
            let bottom = -row + v * v * e.min().min(0.0) + g[i];
            top.max(-bottom)
        })
        .collect()
}

/// The three parts of the configuration-independent bound of one coordinate: the torque of the
/// reference acceleration (A), of the velocity products (V²) and of gravity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LeverArm {
    pub acceleration: f64,
    pub velocity: f64,
    pub gravity: f64,
}

impl LeverArm {
    /// The whole bound, rounded up.
    pub fn total(&self) -> f64 {
        let p = Interval::point;
        (p(self.acceleration) + p(self.velocity) + p(self.gravity)).hi
    }
}

/// The configuration-independent bound of the module documentation, per coordinate, rounded
/// up, for the envelope of `region` under `gravity`.
pub fn lever_arm_torque(robot: &Robot, region: &Region, gravity: &Vector3<f64>) -> Vec<LeverArm> {
    let p = Interval::point;
    let stroke = prismatic_stroke(robot, region);
    let reach_of = |k: usize| {
        let s = stroke(k);
        p(s.lo.abs().max(s.hi.abs()))
    };
    let coordinate = |k: usize| match robot.bodies[k].coord {
        Coord::Independent(c) => (c, 1.0),
        Coord::Mimic {
            master, multiplier, ..
        } => (master, multiplier.abs()),
    };
    let n = robot.dof();
    let norm = |v: &[Interval]| v.iter().fold(p(0.0), |acc, &x| acc + x * x).sqrt();
    // Per body: λ_b, ‖a_b‖, ‖d_b‖, ‖n_b‖ and ρ from its centre of mass to each ancestor joint.
    struct Carried {
        spin: Interval,
        angular: Interval,
        linear: Interval,
        joints: Interval,
        reach: Vec<(usize, Interval)>,
    }
    let carried: Vec<Carried> = (0..robot.bodies.len())
        .map(|b| {
            let i = &robot.bodies[b].inertia;
            let (mut angular, mut linear, mut joints) =
                (vec![p(0.0); n], vec![p(0.0); n], vec![p(0.0); n]);
            let mut reach = p(i.com.norm());
            let mut path = Vec::new();
            let mut j = Some(b);
            while let Some(k) = j {
                let body = &robot.bodies[k];
                let (c, m) = coordinate(k);
                let m = p(m);
                path.push((k, reach));
                joints[c] = joints[c] + m;
                match body.kind {
                    JointKind::Revolute { .. } => {
                        angular[c] = angular[c] + m;
                        linear[c] = linear[c] + m * reach;
                    }
                    JointKind::Prismatic => {
                        linear[c] = linear[c] + m;
                        reach = reach + reach_of(k);
                    }
                }
                reach = reach + p(body.origin.translation.norm());
                j = body.parent;
            }
            let rotational = SymmetricIntervalMatrix::from_lower_fn(3, |r, c| {
                let (x, y) = (i.inertia_com[(r, c)], i.inertia_com[(c, r)]);
                Interval::new(x.min(y), x.max(y))
            });
            Carried {
                spin: p(lambda_max_upper(&rotational).max(0.0)),
                angular: norm(&angular),
                linear: norm(&linear),
                joints: norm(&joints),
                reach: path,
            }
        })
        .collect();
    let (v2, a) = (
        p(region.ref_qd_max()) * p(region.ref_qd_max()),
        p(region.ref_qdd_max()),
    );
    let g = p(gravity.norm());
    let mut out = vec![[p(0.0); 3]; n];
    for (k, body) in robot.bodies.iter().enumerate() {
        let (c, m) = coordinate(k);
        let revolute = matches!(body.kind, JointKind::Revolute { .. });
        let g_perp = match body.parent {
            None if revolute => p((gravity.cross(&(body.origin.rotation * body.axis))).norm()),
            None => p((gravity.dot(&(body.origin.rotation * body.axis))).abs()),
            Some(_) => g,
        };
        let mut total = [p(0.0); 3];
        for (b, x) in carried.iter().enumerate() {
            let Some(&(_, rho)) = x.reach.iter().find(|(j, _)| *j == k) else {
                continue;
            };
            let mass = p(robot.bodies[b].inertia.mass);
            let lever = if revolute { rho } else { p(1.0) };
            let spin = if revolute { x.spin } else { p(0.0) };
            total[0] = total[0] + a * (mass * lever * x.linear + spin * x.angular);
            total[1] = total[1]
                + v2 * (p(3.0) * mass * lever * x.joints * x.linear
                    + p(2.0) * spin * x.angular * x.angular);
            total[2] = total[2] + g_perp * mass * lever;
        }
        for (o, t) in out[c].iter_mut().zip(total) {
            *o = *o + p(m) * t;
        }
    }
    out.iter()
        .map(|[a, v, g]| LeverArm {
            acceleration: a.hi,
            velocity: v.hi,
            gravity: g.hi,
        })
        .collect()
}

/// Certified per-joint bounds of the torque the envelope needs over R.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct EnvelopeTorque {
    /// |τ_i| ≤ certified\[i\] at every q of R and every reference of the envelope.
    pub certified: Vec<f64>,
    /// Attained at sampled positions (the closed forms): estimates from inside.
    pub sampled: Vec<f64>,
}

/// The relative gap at which a search stops.
const TOLERANCE: f64 = 0.01;

/// Quasi-random positions sampled before the searches.
const SCALE_SAMPLES: u64 = 256;

/// The seed of those positions (fixed: certificates are deterministic).
const SCALE_SEED: u64 = 0xe4f;

/// Bounds the envelope's torque over `region` with at most `budget` reference boxes in all
/// ([`affordable_boxes`]), one search per joint, each stopping once its bound is below the
/// joint's effort limit (module documentation).
pub fn envelope_torque(
    robot: &Robot,
    forms: &BoundForms,
    rates: &RateForms,
    region: &Region,
    budget: usize,
) -> EnvelopeTorque {
    let gravity = rates.gravity();
    let mut dims: Vec<usize> = forms
        .joints()
        .iter()
        .copied()
        .chain(gravity.inputs().iter().filter_map(|v| v.of(Q)))
        .collect();
    dims.sort_unstable();
    dims.dedup();
    let sides = region.bound_box();
    let root = QBox::new(
        dims.iter().map(|&j| sides[j].lo).collect(),
        dims.iter().map(|&j| sides[j].hi).collect(),
    );
    let n = forms.dof();
    let mut objective = Objective {
        forms,
        gravity,
        mass_dims: forms
            .joints()
            .iter()
            .map(|j| {
                dims.iter()
                    .position(|d| d == j)
                    .expect("a joint of M is a dimension")
            })
            .collect(),
        dims,
        speed: region.ref_qd_max(),
        acceleration: region.ref_qdd_max(),
        lever: lever_arm_torque(robot, region, rates.gravity_vector()),
        joint: 0,
    };
    let halton = Halton::new(root.dims().max(1), SCALE_SEED);
    let mut sampled = objective.attained(&root.centre());
    for k in 0..SCALE_SAMPLES {
        let u = halton.point(k);
        let x: Vec<f64> = (0..root.dims())
            .map(|d| (root.lo[d] + u[d] * (root.hi[d] - root.lo[d])).clamp(root.lo[d], root.hi[d]))
            .collect();
        for (s, a) in sampled.iter_mut().zip(objective.attained(&x)) {
            *s = s.max(a);
        }
    }
    let mut certified = Vec::with_capacity(n);
    for (i, seed) in sampled.iter_mut().enumerate() {
        objective.joint = i;
        let result = search(
            &objective,
            root.clone(),
            Sense::Max,
            &SearchSettings {
                tolerance: TOLERANCE,
                absolute: 0.0,
                max_boxes: affordable_boxes(forms, budget / n),
                seed: Some(*seed),
                decide: robot.joints[i].limits.effort,
            },
            &|_| {},
        );
        *seed = seed.max(objective.attained(&result.at)[i]);
        certified.push(result.certified.min(objective.lever[i].total()));
    }
    EnvelopeTorque { certified, sampled }
}

/// |τ_i| of one joint over boxes of the joints M or G depend on.
struct Objective<'a> {
    forms: &'a BoundForms,
    gravity: &'a Ir,
    /// The joints of the box, increasing.
    dims: Vec<usize>,
    /// The dimension of each joint of [`BoundForms::joints`].
    mass_dims: Vec<usize>,
    speed: f64,
    acceleration: f64,
    /// Each part of the torque is at most the smaller of its box bound and its lever-arm bound.
    lever: Vec<LeverArm>,
    /// The joint bounded.
    joint: usize,
}

impl Objective<'_> {
    /// The box over the joints of M alone.
    fn mass_box(&self, b: &QBox) -> QBox {
        QBox::new(
            self.mass_dims.iter().map(|&d| b.lo[d]).collect(),
            self.mass_dims.iter().map(|&d| b.hi[d]).collect(),
        )
    }

    /// The dimension of the joint `j` of the box.
    fn dim(&self, j: usize) -> usize {
        self.dims
            .iter()
            .position(|&d| d == j)
            .expect("G depends only on the joints of the box")
    }

    /// The largest |τ_i| over the envelope at the position `c` of the box's joints.
    fn attained(&self, c: &[f64]) -> Vec<f64> {
        let n = self.forms.dof();
        let mass_centre: Vec<f64> = self.mass_dims.iter().map(|&d| c[d]).collect();
        let m = symmetric(n, &self.forms.at(Form::Mass, &mass_centre)[0]);
        let slopes = self.forms.at(Form::MassSlopes, &mass_centre);
        let dm: Vec<DMatrix<f64>> = (0..n)
            .map(|k| match self.forms.joints().iter().position(|&j| j == k) {
                Some(p) => symmetric(n, &slopes[p]),
                None => DMatrix::zeros(n, n),
            })
            .collect();
        let g = DVector::from_vec(
            self.gravity
                .eval_with(|v| c[self.dim(v.of(Q).expect("G takes q only"))]),
        );
        needed_at(&m, &dm, &g, self.speed, self.acceleration)
    }
}

fn bound<const D: usize>(o: &Objective, b: &QBox) -> BoxBound {
    let n = o.forms.dof();
    let i = o.joint;
    let p = Interval::point;
    let mass_box = o.mass_box(b);
    let mass_offsets: Offsets<D> = o.forms.offsets(&mass_box);
    let m = &o.forms.eval::<D>(Form::Mass, &mass_box, &mass_offsets)[0];
    let slopes = o
        .forms
        .eval::<D>(Form::MassSlopes, &mass_box, &mass_offsets);
    let zero = Centred::constant(p(0.0));
    let slope = |k: usize, i: usize, j: usize| match o.forms.joints().iter().position(|&l| l == k) {
        Some(l) => slopes[l][lower(i, j)],
        None => zero,
    };
    let c = b.centre();
    let offsets: Offsets<D> = std::array::from_fn(|l| {
        if l < b.dims() {
            b.side(l) - p(c[l])
        } else {
            p(0.0)
        }
    });
    let inputs = o.gravity.bind(|v| {
        let d = o.dim(v.of(Q).expect("G takes q only"));
        if d < D {
            Centred::lane(d, b.side(d), c[d], &offsets)
        } else {
            Centred::constant(b.side(d))
        }
    });
    let mut g = vec![zero; o.gravity.results().len()];
    o.gravity.eval(&inputs, &mut Vec::new(), &mut g);
    let (v2, a) = (p(o.speed) * p(o.speed), p(o.acceleration));
    let lever = o.lever[i];
    let row = (0..n)
        .map(|j| {
            let e = m[lower(i, j)].range;
            let mag = p(e.lo.abs().max(e.hi.abs()));
            mag * mag
        })
        .fold(p(0.0), |s, x| s + x)
        .sqrt()
        * a;
    let row = p(row.hi.min(lever.acceleration));
    let gamma = SymmetricIntervalMatrix::from_lower_fn(n, |j, k| {
        ((slope(k, i, j) + slope(j, i, k) - slope(i, j, k)).scaled(0.5)).range
    });
    let top = p((v2 * p(lambda_max_upper(&gamma).max(0.0)))
        .hi
        .min(lever.velocity));
    let bottom = p((v2 * p((-lambda_min_lower(&gamma)).max(0.0)))
        .hi
        .min(lever.velocity));
    let gi = g[i].range;
    let up = row + top + p(gi.hi.min(lever.gravity));
    let down = row + bottom + p((-gi.lo).min(lever.gravity));
    BoxBound {
        certified: up.hi.max(down.hi),
        sampled: o.attained(&c)[i],
        split: None,
    }
}

impl BoxObjective for Objective<'_> {
    fn bound(&self, b: &QBox) -> BoxBound {
        with_lanes!(b.dims(), bound(self, b))
    }
}

//! The robot as the derivation sees it: per body, its joint transform as a function of the
//! joint's coordinate, its motion subspace and its inertia, all as graph nodes.

use super::algebra::{mat_mul, transpose, Mat3, Motion, RigidInertia, Sym3, Transform, Vec3};
use super::constants;
use super::symbols::Q;
use crate::expr::{Graph, Id, Symbol};
use crate::robot::{Coord, JointKind, Robot};
use nalgebra::{Matrix3, Vector3};

/// One body of the tree in graph form.
pub struct BodyModel {
    /// The URDF link and the joint that moves it (the names of the derivation's sections).
    pub link: String,
    pub joint: String,
    pub parent: Option<usize>,
    pub kind: JointKind,
    pub coord: Coord,
    /// Unit joint axis (snapped), in the body frame.
    pub axis: Vector3<f64>,
    /// Parent frame → body frame at the body's symbolic joint position.
    pub transform: Transform,
    /// Mass, first moment and rotational inertia about the body-frame origin.
    pub inertia: RigidInertia,
}

/// The whole tree, with one sin/cos pair per revolute body shared by every expression.
pub struct TreeModel {
    pub bodies: Vec<BodyModel>,
    pub dof: usize,
}

impl TreeModel {
    pub fn new(g: &mut Graph, robot: &Robot, unit_snap: f64) -> TreeModel {
        let bodies = robot
            .bodies
            .iter()
            .map(|body| {
                g.push_section(format!(
                    "joint `{}`: the transform from link `{}`'s parent",
                    body.joint, body.link
                ));
                let axis = constants::axis(&body.axis, unit_snap);
                let q = body_coordinate(g, body.coord, Q);
                let transform = joint_transform(
                    g,
                    &constants::rotation(&body.origin.rotation, unit_snap),
                    &constants::position(&body.origin.translation, unit_snap),
                    body,
                    &axis,
                    q,
                    unit_snap,
                );
                g.pop_section();
                BodyModel {
                    link: body.link.clone(),
                    joint: body.joint.clone(),
                    parent: body.parent,
                    kind: body.kind,
                    coord: body.coord,
                    axis,
                    transform,
                    inertia: rigid_inertia(g, &body.inertia, unit_snap, &body.link),
                }
            })
            .collect();
        TreeModel {
            bodies,
            dof: robot.dof(),
        }
    }

    /// The motion subspace of body `i` (unit speed of its own joint), in its frame.
    pub fn subspace(&self, g: &mut Graph, i: usize) -> Motion {
        let body = &self.bodies[i];
        let axis = constant_vec(g, &body.axis);
        let zero = [g.zero(); 3];
        match body.kind {
            JointKind::Revolute { .. } => Motion {
                ang: axis,
                lin: zero,
            },
            JointKind::Prismatic => Motion {
                ang: zero,
                lin: axis,
            },
        }
    }

    /// ∂q_body/∂q_k: the column of the constant map S for body `i` and coordinate `k`.
    pub fn coupling(&self, i: usize, k: usize) -> f64 {
        match self.bodies[i].coord {
            Coord::Independent(j) if j == k => 1.0,
            Coord::Mimic {
                master, multiplier, ..
            } if master == k => multiplier,
            _ => 0.0,
        }
    }

    /// Every body's joint rate for independent rates `rate(k)` (the map S).
    pub fn body_rates(&self, g: &mut Graph, rate: &dyn Fn(usize) -> Id) -> Vec<Id> {
        self.bodies
            .iter()
            .map(|b| match b.coord {
                Coord::Independent(k) => rate(k),
                Coord::Mimic {
                    master, multiplier, ..
                } => {
                    let m = g.constant(multiplier);
                    g.mul(m, rate(master))
                }
            })
            .collect()
    }

    /// Projects body-joint forces onto the independent coordinates (the map Sᵀ).
    pub fn reduce(&self, g: &mut Graph, body_forces: &[Id]) -> Vec<Id> {
        g.push_section("the forces of the independent coordinates (mimic bodies summed in)");
        let mut terms: Vec<Vec<Id>> = vec![Vec::new(); self.dof];
        for (i, (body, &f)) in self.bodies.iter().zip(body_forces).enumerate() {
            let k = match body.coord {
                Coord::Independent(k) => k,
                Coord::Mimic { master, .. } => master,
            };
            let s = g.constant(self.coupling(i, k));
            terms[k].push(g.mul(s, f));
        }
        let forces = terms.iter().map(|t| g.sum(t)).collect();
        g.pop_section();
        forces
    }
}

/// The body's joint position (or rate) expression: `x_k` or `multiplier·x_k + offset` for the
/// members `x_k` of `symbol`.
fn body_coordinate(g: &mut Graph, coord: Coord, symbol: Symbol) -> Id {
    match coord {
        Coord::Independent(k) => g.var(symbol.at(k)),
        Coord::Mimic {
            master,
            multiplier,
            offset,
        } => {
            let m = g.constant(multiplier);
            let x = g.var(symbol.at(master));
            let mx = g.mul(m, x);
            let o = g.constant(offset);
            g.add(mx, o)
        }
    }
}

/// The names of the coordinate axes, by index.
const AXES: [&str; 3] = ["x", "y", "z"];

pub fn constant_vec(g: &mut Graph, v: &Vector3<f64>) -> Vec3 {
    [g.constant(v.x), g.constant(v.y), g.constant(v.z)]
}

fn constant_mat(g: &mut Graph, m: &Matrix3<f64>) -> Mat3 {
    let mut out = [[g.zero(); 3]; 3];
    for (i, row) in out.iter_mut().enumerate() {
        for (j, entry) in row.iter_mut().enumerate() {
            *entry = g.constant(m[(i, j)]);
        }
    }
    out
}

/// Body frame = origin ∘ motion(axis, q): for a revolute joint R = R₀·Rot(a, q), r = p₀; for a
/// prismatic joint R = R₀, r = p₀ + R₀ a q. Returned as E = Rᵀ and r (see [`Transform`]).
fn joint_transform(
    g: &mut Graph,
    r0: &Matrix3<f64>,
    p0: &Vector3<f64>,
    body: &crate::robot::Body,
    axis: &Vector3<f64>,
    q: Id,
    unit_snap: f64,
) -> Transform {
    let joint = &body.joint;
    let r0t = constant_mat(g, &r0.transpose());
    // The origin's offset, as the URDF gives it (fixed joints above merged in).
    let offset = |g: &mut Graph, i: usize| {
        let origin = format!("the {} offset of joint `{joint}`'s origin", AXES[i]);
        g.named_constant(p0[i], origin)
    };
    match body.kind {
        JointKind::Revolute { .. } => {
            let rot = axis_rotation(g, axis, q);
            Transform {
                e: mat_mul(g, &transpose(&rot), &r0t),
                r: std::array::from_fn(|i| offset(g, i)),
            }
        }
        JointKind::Prismatic => {
            let dir = constants::axis(&(r0 * axis), unit_snap);
            let r = std::array::from_fn(|i| {
                let d = g.constant(dir[i]);
                let dq = g.mul(d, q);
                let p = offset(g, i);
                g.add(p, dq)
            });
            Transform { e: r0t, r }
        }
    }
}

/// Rodrigues' rotation by angle q about the unit axis a, entry by entry so that coordinate
/// axes give the sparse textbook matrices: R_jj = a_j² + (1 − a_j²) c,
/// R_jk = a_j a_k (1 − c) − ε_jkl a_l s.
fn axis_rotation(g: &mut Graph, a: &Vector3<f64>, q: Id) -> Mat3 {
    let c = g.cos(q);
    let s = g.sin(q);
    let mut out = [[g.zero(); 3]; 3];
    for (j, row) in out.iter_mut().enumerate() {
        for (k, entry) in row.iter_mut().enumerate() {
            *entry = if j == k {
                let fixed = g.constant(a[j] * a[j]);
                let kc = g.constant(1.0 - a[j] * a[j]);
                let kc = g.mul(kc, c);
                g.add(fixed, kc)
            } else {
                let l = 3 - j - k;
                let sign = if (k + 3 - j) % 3 == 1 { 1.0 } else { -1.0 };
                let ajak = a[j] * a[k];
                let fixed = g.constant(ajak);
                let kc = g.constant(-ajak);
                let kc = g.mul(kc, c);
                let ks = g.constant(-sign * a[l]);
                let ks = g.mul(ks, s);
                let sum = g.add(fixed, kc);
                g.add(sum, ks)
            };
        }
    }
    out
}

/// The body's inertia about its frame origin: Ī = Ī_c + m(\[c\]ᵀ\[c\]) = Ī_c + m(|c|² 1 − c cᵀ).
fn rigid_inertia(
    g: &mut Graph,
    inertia: &crate::robot::Inertia,
    tol: f64,
    link: &str,
) -> RigidInertia {
    let com = constants::position(&inertia.com, tol);
    let m = inertia.mass;
    let about_origin = inertia.inertia_com
        + (Matrix3::identity() * com.norm_squared() - com * com.transpose()) * m;
    let about_origin = constants::inertia(&about_origin, tol);
    let full: Mat3 = std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            let origin = format!(
                "the rotational inertia of link `{link}` about its frame's origin, i{}{}",
                AXES[i.min(j)],
                AXES[i.max(j)]
            );
            g.named_constant(about_origin[(i, j)], origin)
        })
    });
    let moment = com * m;
    RigidInertia {
        mass: g.named_constant(m, format!("the mass of link `{link}`")),
        moment: std::array::from_fn(|i| {
            let origin = format!(
                "the mass of link `{link}` times its centre of mass's {} offset",
                AXES[i]
            );
            g.named_constant(moment[i], origin)
        }),
        rot: Sym3::from_full(&full),
    }
}

//! The Slotine–Li reference torque by a Newton–Euler pass that carries both q̇ and q̇r
//! (controller.md §3): τ_ref = M(q) q̈r + C(q, q̇) q̇r + G(q), with C the Christoffel-consistent
//! Coriolis matrix of §1.
//!
//! Per body, with v = J q̇, vr = J q̇r and ar = J q̈r + J̇ q̇r (gravity entering as a base
//! acceleration −g), the body force is f = I ar + B(v) vr with the Christoffel-consistent
//! B(v) vr = ½[v ×* I vr + vr ×* I v − I (v × vr)] (Echeandia & Wensing 2021). In the body
//! frame, with ω, u the angular and linear velocity, m, h, Ī the mass, first moment and
//! rotational inertia about the origin and w = ω × ωr, the Jacobi identity and the identity
//! (Pa) × b + a × (Pb) = (tr P − P)(a × b) for symmetric P reduce f to
//!
//! ```text
//! f_ang = Ī (ar_ang − w) + ½ tr(Ī) w + ωr × (Ī ω) + h × (ar_lin + ωr × u)
//! f_lin = m ar_lin − h × ar_ang + ωr × (m u − h × ω)
//! ```
//!
//! which is what [`body_force`] evaluates: one product with Ī fewer than the textbook form
//! and no factor ½ on vectors.
//!
//! The same pass gives every other quantity by choosing its inputs: G with q̇ = q̇r = q̈r = 0;
//! column j of C with q̇r = e_j, q̈r = 0 and no gravity; C q̇ + G with q̇r = q̇, q̈r = 0.

use super::algebra::{add3, cross, scale3, sub3, Force, Motion, RigidInertia, Vec3};
use super::kinematics::TreeModel;
use crate::expr::{Graph, Id};

/// The inputs of one pass, per independent coordinate (and the gravity vector in the base).
pub struct PassInputs<'a> {
    pub qd: &'a [Id],
    pub qdr: &'a [Id],
    pub qddr: &'a [Id],
    pub gravity: Vec3,
}

/// τ = M q̈r + C(q, q̇) q̇r + G for the given inputs, per independent coordinate.
pub fn reference_torques(g: &mut Graph, tree: &TreeModel, inputs: &PassInputs) -> Vec<Id> {
    let qd = tree.body_rates(g, &|k| inputs.qd[k]);
    let qdr = tree.body_rates(g, &|k| inputs.qdr[k]);
    let qddr = tree.body_rates(g, &|k| inputs.qddr[k]);
    let n = tree.bodies.len();
    let base_v = Motion::zero(g);
    let minus_gravity = [
        g.neg(inputs.gravity[0]),
        g.neg(inputs.gravity[1]),
        g.neg(inputs.gravity[2]),
    ];
    let base_a = Motion {
        ang: [g.zero(); 3],
        lin: minus_gravity,
    };
    let mut v: Vec<Motion> = Vec::with_capacity(n);
    let mut vr: Vec<Motion> = Vec::with_capacity(n);
    let mut ar: Vec<Motion> = Vec::with_capacity(n);
    let mut f: Vec<Force> = Vec::with_capacity(n);
    for (i, body) in tree.bodies.iter().enumerate() {
        g.push_section(format!(
            "Newton–Euler forward pass (controller.md §3), link `{}`: v, vr, ar and the body force",
            body.link
        ));
        let (pv, pvr, par) = match body.parent {
            Some(p) => (v[p], vr[p], ar[p]),
            None => (base_v, base_v, base_a),
        };
        let s = tree.subspace(g, i);
        let x = &body.transform;
        let s_qd = s.scale(g, qd[i]);
        let s_qdr = s.scale(g, qdr[i]);
        let s_qddr = s.scale(g, qddr[i]);
        let vi = x.apply_motion(g, &pv).add(g, &s_qd);
        let vri = x.apply_motion(g, &pvr).add(g, &s_qdr);
        let coriolis_acc = vi.cross_motion(g, &s_qdr);
        let ari = x
            .apply_motion(g, &par)
            .add(g, &s_qddr)
            .add(g, &coriolis_acc);
        f.push(body_force(g, &body.inertia, &vi, &vri, &ari));
        v.push(vi);
        vr.push(vri);
        ar.push(ari);
        g.pop_section();
    }
    let mut tau_bodies = vec![g.zero(); n];
    for i in (0..n).rev() {
        g.push_section(format!(
            "Newton–Euler backward pass, joint `{}`: its torque and the force on its parent",
            tree.bodies[i].joint
        ));
        let s = tree.subspace(g, i);
        tau_bodies[i] = s.dot_force(g, &f[i]);
        if let Some(p) = tree.bodies[i].parent {
            let back = tree.bodies[i].transform.apply_force_back(g, &f[i]);
            f[p] = f[p].add(g, &back);
        }
        g.pop_section();
    }
    tree.reduce(g, &tau_bodies)
}

/// The body force I ar + B(v) vr in the reduced form of the module documentation.
fn body_force(
    g: &mut Graph,
    inertia: &RigidInertia,
    v: &Motion,
    vr: &Motion,
    ar: &Motion,
) -> Force {
    let w = cross(g, &v.ang, &vr.ang);
    let corrected = sub3(g, &ar.ang, &w);
    let i_corrected = inertia.rot.mul_vec(g, &corrected);
    let trace = inertia.rot.half_trace(g);
    let trace_w = scale3(g, trace, &w);
    let i_w = inertia.rot.mul_vec(g, &v.ang);
    let gyroscopic = cross(g, &vr.ang, &i_w);
    let wr_u = cross(g, &vr.ang, &v.lin);
    let lin_acc = add3(g, &ar.lin, &wr_u);
    let h_acc = cross(g, &inertia.moment, &lin_acc);
    let ang = [
        g.sum(&[i_corrected[0], trace_w[0], gyroscopic[0], h_acc[0]]),
        g.sum(&[i_corrected[1], trace_w[1], gyroscopic[1], h_acc[1]]),
        g.sum(&[i_corrected[2], trace_w[2], gyroscopic[2], h_acc[2]]),
    ];
    let m_acc = scale3(g, inertia.mass, &ar.lin);
    let h_ang = cross(g, &inertia.moment, &ar.ang);
    let mu = scale3(g, inertia.mass, &v.lin);
    let hw = cross(g, &inertia.moment, &v.ang);
    let momentum = sub3(g, &mu, &hw);
    let transport = cross(g, &vr.ang, &momentum);
    let lin = [
        sum_diff(g, m_acc[0], transport[0], h_ang[0]),
        sum_diff(g, m_acc[1], transport[1], h_ang[1]),
        sum_diff(g, m_acc[2], transport[2], h_ang[2]),
    ];
    Force { ang, lin }
}

/// `a + b − c`.
fn sum_diff(g: &mut Graph, a: Id, b: Id, c: Id) -> Id {
    let ab = g.add(a, b);
    g.sub(ab, c)
}

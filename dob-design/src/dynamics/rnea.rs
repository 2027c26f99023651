//! The Slotine–Li reference torque by a Newton–Euler pass that carries both q̇ and q̇r
//! (controller.md §3): τ_ref = M(q) q̈r + C(q, q̇) q̇r + G(q), with C the Christoffel-consistent
//! Coriolis matrix of §1.
//!
//! Per body, with v = J q̇, vr = J q̇r and ar = J q̈r + J̇ q̇r (gravity entering as a base
//! acceleration −g), the body force is f = I ar + B(v) vr with the Christoffel-consistent
//! B(v) vr = ½[v ×* I vr + vr ×* I v − I (v × vr)] (Echeandia & Wensing 2021), symmetric in
//! v and vr. In the body frame with ω, u the angular and linear velocity, m, h, Ī the mass,
//! first moment and rotational inertia about the origin, this reduces to
//! B(v) vr = (½[ω × Ī ωr + ωr × Ī ω − Ī (ω × ωr)] + h × (ωr × u), ωr × (m u − h × ω))
//! after the Jacobi identity collects the first-moment terms.
//!
//! The same pass gives every other quantity by choosing its inputs: G with q̇ = q̇r = q̈r = 0;
//! column j of C with q̇r = e_j, q̈r = 0 and no gravity; C q̇ + G with q̇r = q̇, q̈r = 0.

use super::algebra::{add3, cross, scale3, sub3, Force, Motion, Vec3};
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
        let inertial = body.inertia.apply(g, &ari);
        let velocity_product = christoffel_product(g, tree, i, &vi, &vri);
        f.push(inertial.add(g, &velocity_product));
        v.push(vi);
        vr.push(vri);
        ar.push(ari);
    }
    let mut tau_bodies = vec![g.zero(); n];
    for i in (0..n).rev() {
        let s = tree.subspace(g, i);
        tau_bodies[i] = s.dot_force(g, &f[i]);
        if let Some(p) = tree.bodies[i].parent {
            let back = tree.bodies[i].transform.apply_force_back(g, &f[i]);
            f[p] = f[p].add(g, &back);
        }
    }
    tree.reduce(g, &tau_bodies)
}

/// B(v) vr of the Christoffel-consistent factorisation, in the reduced form of the module doc.
fn christoffel_product(g: &mut Graph, tree: &TreeModel, i: usize, v: &Motion, vr: &Motion) -> Force {
    let inertia = &tree.bodies[i].inertia;
    let i_wr = inertia.rot.mul_vec(g, &vr.ang);
    let i_w = inertia.rot.mul_vec(g, &v.ang);
    let w_wr = cross(g, &v.ang, &vr.ang);
    let i_w_wr = inertia.rot.mul_vec(g, &w_wr);
    let a = cross(g, &v.ang, &i_wr);
    let b = cross(g, &vr.ang, &i_w);
    let sum = add3(g, &a, &b);
    let diff = sub3(g, &sum, &i_w_wr);
    let half = g.constant(0.5);
    let rotational = scale3(g, half, &diff);
    let wr_u = cross(g, &vr.ang, &v.lin);
    let h_wr_u = cross(g, &inertia.moment, &wr_u);
    let ang = add3(g, &rotational, &h_wr_u);
    let mu = scale3(g, inertia.mass, &v.lin);
    let hw = cross(g, &inertia.moment, &v.ang);
    let momentum = sub3(g, &mu, &hw);
    Force {
        ang,
        lin: cross(g, &vr.ang, &momentum),
    }
}

//! Identities between the numeric reference algorithms on random robots: random
//! trees and chains of revolute, continuous and prismatic joints, some with mimic bodies.

mod common;

use common::{
    max_abs, max_diff, proptest_config, random_robot, robot_and_state, Robot, RobotOptions,
};
use dob_design::rbd;
use dob_design::robot::{Coord, JointKind};
use nalgebra::{DMatrix, DVector, Vector3};
use proptest::prelude::*;

/// A tilted gravity vector, so every base-frame component is exercised.
fn gravity() -> Vector3<f64> {
    Vector3::new(1.2, -0.7, -9.81)
}

fn vector(v: &[f64]) -> DVector<f64> {
    DVector::from_column_slice(v)
}

/// M at q + h·dir, for finite differences.
fn mass_matrix_at(robot: &Robot, q: &[f64], dir: &[f64], h: f64) -> DMatrix<f64> {
    let shifted: Vec<f64> = q.iter().zip(dir).map(|(qi, di)| qi + h * di).collect();
    rbd::mass_matrix(robot, &shifted)
}

/// Central difference of M along `dir`: (M(q + h·dir) − M(q − h·dir)) / 2h.
fn mass_matrix_rate(robot: &Robot, q: &[f64], dir: &[f64], h: f64) -> DMatrix<f64> {
    (mass_matrix_at(robot, q, dir, h) - mass_matrix_at(robot, q, dir, -h)) / (2.0 * h)
}

/// Step of the central differences: truncation h²/6·|M'''| ≈ 2e-11·|M| for |M'''| of the order
/// of |M| (angles in rad, lengths below 1 m), rounding ε·|M|/h ≈ 2e-11·|M| per evaluation,
/// amplified by the recursions (5e-10·|M| is the worst seen over 2000 random robots).
/// [`FD_TOL`]·|M| leaves a factor of 20 and still catches any O(|M|) error.
const FD_STEP: f64 = 1e-5;
const FD_TOL: f64 = 1e-8;

proptest! {
    #![proptest_config(proptest_config(512))]

    /// RNEA = M q̈ + C q̇ + G, to 1e-10 relative to the largest of the three terms.
    #[test]
    fn rnea_is_m_qdd_plus_c_qd_plus_g((robot, s) in robot_and_state(10, 3)) {
        let g = gravity();
        let tau = rbd::inverse_dynamics(&robot, &s.q, &s.qd, &s.qdd, &g);
        let m_qdd = rbd::mass_matrix(&robot, &s.q) * vector(&s.qdd);
        let c_qd = rbd::coriolis_matrix(&robot, &s.q, &s.qd) * vector(&s.qd);
        let g_q = rbd::gravity_torques(&robot, &s.q, &g);
        let scale = max_abs(m_qdd.as_slice()).max(max_abs(c_qd.as_slice())).max(max_abs(g_q.as_slice()));
        let sum = m_qdd + c_qd + g_q;
        prop_assert!(max_diff(tau.as_slice(), sum.as_slice()) <= 1e-10 * scale,
            "tau {tau} vs M qdd + C qd + G {sum}");
    }

    /// C q̇ = RNEA(q, q̇, 0) − G: the Christoffel C reproduces RNEA's velocity terms.
    #[test]
    fn c_qd_is_rnea_at_zero_acceleration_minus_g((robot, s) in robot_and_state(10, 3)) {
        let g = gravity();
        let zero = vec![0.0; robot.dof()];
        let bias = rbd::inverse_dynamics(&robot, &s.q, &s.qd, &zero, &g);
        let g_q = rbd::gravity_torques(&robot, &s.q, &g);
        let c_qd = rbd::coriolis_matrix(&robot, &s.q, &s.qd) * vector(&s.qd);
        let scale = max_abs(bias.as_slice()).max(max_abs(g_q.as_slice()));
        let expected = bias - g_q;
        prop_assert!(max_diff(c_qd.as_slice(), expected.as_slice()) <= 1e-10 * scale,
            "C qd {c_qd} vs RNEA(q, qd, 0) - G {expected}");
    }

    /// ABA (and the Cholesky path for mimic robots) inverts RNEA. Rounding-sized torque errors
    /// ε·(|τ| + λ_max(M)·|q̈|) move q̈ by up to that over λ_min(M); the bound is 1e-12 of this
    /// (≈ 4500 ε, room for the roundings accumulated along the recursions). The torque
    /// residual must vanish to 1e-10 of max|τ|.
    #[test]
    fn forward_dynamics_inverts_rnea((robot, s) in robot_and_state(10, 3)) {
        let g = gravity();
        let tau = rbd::inverse_dynamics(&robot, &s.q, &s.qd, &s.qdd, &g);
        let qdd = rbd::forward_dynamics(&robot, &s.q, &s.qd, tau.as_slice(), &g);
        let eig = rbd::mass_matrix(&robot, &s.q).symmetric_eigenvalues();
        let scale = (max_abs(tau.as_slice()) + eig.max() * max_abs(&s.qdd)) / eig.min();
        prop_assert!(max_diff(qdd.as_slice(), &s.qdd) <= 1e-12 * scale,
            "ABA {qdd} vs qdd {:?} (scale {scale:.1e})", s.qdd);
        let residual = rbd::inverse_dynamics(&robot, &s.q, &s.qd, qdd.as_slice(), &g);
        prop_assert!(max_diff(residual.as_slice(), tau.as_slice()) <= 1e-10 * max_abs(tau.as_slice()));
    }

    /// The analytic ∂M/∂q_k against central finite differences of CRBA.
    #[test]
    fn mass_derivatives_match_finite_differences((robot, s) in robot_and_state(10, 3)) {
        let dm = rbd::mass_matrix_derivatives(&robot, &s.q);
        let scale = max_abs(rbd::mass_matrix(&robot, &s.q).as_slice());
        prop_assert_eq!(dm.len(), robot.dof());
        for (k, dmk) in dm.iter().enumerate() {
            let mut e = vec![0.0; robot.dof()];
            e[k] = 1.0;
            let fd = mass_matrix_rate(&robot, &s.q, &e, FD_STEP);
            prop_assert!(max_diff(dmk.as_slice(), fd.as_slice()) <= FD_TOL * scale,
                "dM/dq{k} {dmk} vs finite differences {fd}");
        }
    }

    /// Ṁ − 2C is skew-symmetric, with Ṁ = Σ_k ∂M/∂q_k q̇_k exactly (to rounding) and, as a
    /// cross-check of Ṁ itself, by central differences along q̇.
    #[test]
    fn mdot_minus_two_c_is_skew((robot, s) in robot_and_state(10, 3)) {
        let dm = rbd::mass_matrix_derivatives(&robot, &s.q);
        let mdot = dm.iter().zip(&s.qd).fold(DMatrix::zeros(robot.dof(), robot.dof()), |acc, (d, v)| acc + d * *v);
        let c = rbd::coriolis_matrix(&robot, &s.q, &s.qd);
        let n = &mdot - &c * 2.0;
        let scale = max_abs(mdot.as_slice()).max(max_abs(c.as_slice()));
        prop_assert!(max_abs((&n + n.transpose()).as_slice()) <= 1e-12 * scale, "Mdot - 2C = {n}");

        let mdot_fd = mass_matrix_rate(&robot, &s.q, &s.qd, FD_STEP);
        let m_scale = max_abs(rbd::mass_matrix(&robot, &s.q).as_slice()) * max_abs(&s.qd);
        prop_assert!(max_diff(mdot_fd.as_slice(), mdot.as_slice()) <= FD_TOL * m_scale);
        let n_fd = &mdot_fd - &c * 2.0;
        prop_assert!(max_abs((&n_fd + n_fd.transpose()).as_slice()) <= 2.0 * FD_TOL * m_scale);
    }

    /// M is symmetric positive definite and q̇ᵀ M q̇ = 2T, T summed over the body velocities.
    #[test]
    fn mass_matrix_is_spd_and_gives_kinetic_energy((robot, s) in robot_and_state(10, 3)) {
        let m = rbd::mass_matrix(&robot, &s.q);
        let scale = max_abs(m.as_slice());
        prop_assert!(max_diff(m.as_slice(), m.transpose().as_slice()) <= 1e-14 * scale);
        prop_assert!(m.clone().cholesky().is_some(), "M not positive definite: {m}");
        prop_assert!(m.symmetric_eigenvalues().min() > 0.0);
        let qd = vector(&s.qd);
        let twice_t = 2.0 * rbd::kinetic_energy(&robot, &s.q, &s.qd);
        let quad = (qd.transpose() * &m * &qd)[(0, 0)];
        prop_assert!((quad - twice_t).abs() <= 1e-12 * quad.abs().max(scale), "{quad} vs {twice_t}");
    }

    /// G = ∂V/∂q: gravity torques against central differences of the potential energy.
    /// Truncation and rounding (h = 1e-5) stay below 1e-9·m·|g|·(1 m); bound 1e-7·m·|g|.
    #[test]
    fn gravity_torques_are_the_potential_gradient((robot, s) in robot_and_state(10, 3)) {
        let g = gravity();
        let g_q = rbd::gravity_torques(&robot, &s.q, &g);
        for k in 0..robot.dof() {
            let at = |h: f64| {
                let mut q = s.q.clone();
                q[k] += h;
                rbd::potential_energy(&robot, &q, &g)
            };
            let fd = (at(FD_STEP) - at(-FD_STEP)) / (2.0 * FD_STEP);
            prop_assert!((g_q[k] - fd).abs() <= 1e-7 * robot.moving_mass() * g.norm(),
                "G[{k}] = {} vs dV/dq = {fd}", g_q[k]);
        }
    }
}

/// The generator itself: valid `Robot`s (depth-first body order, unit axes, positive-definite
/// inertias within the triangle inequality, valid coordinates) and varied ones across seeds.
#[test]
fn random_robots_are_valid_and_varied() {
    let (mut branching, mut mimic, mut kinds) = (0, 0, [0; 3]);
    for seed in 0..200 {
        let mut rng = common::Rng::new(seed);
        let options = RobotOptions {
            bodies: 6,
            mimic: (seed % 3) as usize,
            tree: seed % 2 == 0,
        };
        let robot = random_robot(&mut rng, &options);
        let n = robot.bodies.len();
        for (i, b) in robot.bodies.iter().enumerate() {
            // Depth-first order: the parent precedes the body, and the bodies between them are
            // all in the parent's subtree.
            if let Some(p) = b.parent {
                assert!(p < i);
                let mut j = i - 1;
                while j != p {
                    let mut a = robot.bodies[j].parent;
                    while a.is_some_and(|a| a > p) {
                        a = robot.bodies[a.unwrap()].parent;
                    }
                    assert_eq!(a, Some(p), "seed {seed}: body {j} breaks depth-first order");
                    j -= 1;
                }
                if robot.bodies[..i]
                    .iter()
                    .filter(|c| c.parent == Some(p))
                    .count()
                    > 0
                {
                    branching += 1;
                }
            }
            assert!((b.axis.norm() - 1.0).abs() < 1e-12);
            let eig = b.inertia.inertia_com.symmetric_eigenvalues();
            assert!(eig.min() > 0.0);
            assert!(
                eig.iter().all(|&e| e <= eig.sum() - e),
                "triangle inequality"
            );
            kinds[match b.kind {
                JointKind::Revolute { continuous: false } => 0,
                JointKind::Revolute { continuous: true } => 1,
                JointKind::Prismatic => 2,
            }] += 1;
            match b.coord {
                Coord::Independent(k) => assert_eq!(robot.joints[k].body, i),
                Coord::Mimic { master, .. } => {
                    assert!(master < robot.dof());
                    mimic += 1;
                }
            }
        }
        assert_eq!(robot.dof() + options.mimic, n);
    }
    assert!(
        branching > 100 && mimic > 150 && kinds.iter().all(|&k| k > 300),
        "{branching} {mimic} {kinds:?}"
    );
}

//! Mimic reduction against an explicit projection of the full model: the robot
//! with every mimic body made an independent coordinate gives M, C, G, τ and ∂M/∂x in body
//! coordinates x = S q + c; projected with an explicit S they must equal the reduced results.

mod common;

use common::{
    explicit_selection, max_abs, max_diff, random_robot, random_state, robot_from_bodies, Rng,
    Robot, RobotOptions,
};
use dob_design::rbd;
use dob_design::robot::{Body, Coord};
use nalgebra::{DMatrix, DVector, Vector3};

/// The robot with every body driven by its own coordinate (coordinate b = body b).
fn unmimicked(robot: &Robot) -> Robot {
    let bodies = robot
        .bodies
        .iter()
        .enumerate()
        .map(|(b, body)| Body {
            coord: Coord::Independent(b),
            ..body.clone()
        })
        .collect();
    robot_from_bodies("unmimicked", bodies)
}

/// The constant offsets c of x = S q + c.
fn offsets(robot: &Robot) -> DVector<f64> {
    DVector::from_iterator(
        robot.bodies.len(),
        robot.bodies.iter().map(|b| match b.coord {
            Coord::Independent(_) => 0.0,
            Coord::Mimic { offset, .. } => offset,
        }),
    )
}

/// Projections are rounding-exact: 1e-11 of the largest entry compared.
fn assert_close(what: &str, got: &[f64], expected: &[f64]) {
    let tol = 1e-11 * max_abs(expected).max(max_abs(got));
    let err = max_diff(got, expected);
    assert!(
        err <= tol,
        "{what}: error {err:.3e} > {tol:.3e}\n got {got:?}\n expected {expected:?}"
    );
}

#[test]
fn mimic_robots_equal_the_projected_full_robot() {
    let gravity = Vector3::new(0.4, 0.9, -9.81);
    for seed in 0..64 {
        let mut rng = Rng::new(1000 + seed);
        let bodies = 2 + rng.index(7);
        let options = RobotOptions {
            bodies,
            mimic: 1 + rng.index(3.min(bodies - 1)),
            tree: seed % 4 != 0,
        };
        let robot = random_robot(&mut rng, &options);
        let st = random_state(&mut rng, &robot);
        let full = unmimicked(&robot);
        let s = explicit_selection(&robot);
        let s_t = s.transpose();
        let (q, qd, qdd) = (
            DVector::from_vec(st.q.clone()),
            DVector::from_vec(st.qd.clone()),
            DVector::from_vec(st.qdd.clone()),
        );
        let x = &s * &q + offsets(&robot);
        let (xd, xdd) = (&s * &qd, &s * &qdd);
        let (x, xd, xdd) = (x.as_slice(), xd.as_slice(), xdd.as_slice());

        let m_full = rbd::mass_matrix(&full, x);
        let m = rbd::mass_matrix(&robot, &st.q);
        assert_close("M", m.as_slice(), (&s_t * &m_full * &s).as_slice());
        let c_full = rbd::coriolis_matrix(&full, x, xd);
        let c = rbd::coriolis_matrix(&robot, &st.q, &st.qd);
        assert_close("C", c.as_slice(), (&s_t * &c_full * &s).as_slice());
        let g_full = rbd::gravity_torques(&full, x, &gravity);
        let g = rbd::gravity_torques(&robot, &st.q, &gravity);
        assert_close("G", g.as_slice(), (&s_t * &g_full).as_slice());
        let tau_full = rbd::inverse_dynamics(&full, x, xd, xdd, &gravity);
        let tau = rbd::inverse_dynamics(&robot, &st.q, &st.qd, &st.qdd, &gravity);
        assert_close("tau", tau.as_slice(), (&s_t * &tau_full).as_slice());

        let dm_full = rbd::mass_matrix_derivatives(&full, x);
        for (k, dm) in rbd::mass_matrix_derivatives(&robot, &st.q)
            .iter()
            .enumerate()
        {
            let projected = dm_full
                .iter()
                .enumerate()
                .fold(DMatrix::zeros(robot.dof(), robot.dof()), |acc, (b, d)| {
                    acc + &s_t * d * &s * s[(b, k)]
                });
            assert_close(&format!("dM/dq{k}"), dm.as_slice(), projected.as_slice());
        }

        assert_close(
            "T",
            &[rbd::kinetic_energy(&robot, &st.q, &st.qd)],
            &[rbd::kinetic_energy(&full, x, xd)],
        );
        assert_close(
            "V",
            &[rbd::potential_energy(&robot, &st.q, &gravity)],
            &[rbd::potential_energy(&full, x, &gravity)],
        );

        // Forward dynamics of the mimic robot solves the projected full equations.
        let qdd_fd = rbd::forward_dynamics(&robot, &st.q, &st.qd, tau.as_slice(), &gravity);
        let bias = &s_t * (&c_full * DVector::from_column_slice(xd) + &g_full);
        let m_proj = &s_t * &m_full * &s;
        let expected = m_proj
            .clone()
            .lu()
            .solve(&(&tau - bias))
            .expect("projected M is regular");
        // Rounding-sized torque errors over λ_min, as in `rbd_identities.rs`.
        let eig = m_proj.symmetric_eigenvalues();
        let tol = 1e-12 * (max_abs(tau.as_slice()) + eig.max() * max_abs(expected.as_slice()))
            / eig.min();
        assert!(
            max_diff(qdd_fd.as_slice(), expected.as_slice()) <= tol,
            "seed {seed}: {qdd_fd} vs {expected}"
        );
    }
}

//! The numeric reference dynamics against published closed forms: Spong's planar
//! two-link arm and the SCARA of controller.md §9.

mod common;

use common::textbook::{Scara, TwoLink};
use common::{max_abs, max_diff, Rng, Robot};
use dob_design::rbd;
use nalgebra::{DMatrix, DVector, Vector3};

const G: f64 = 9.81;

/// Closed forms are exact: agreement to 1e-12 of the largest entry compared.
fn assert_close(what: &str, got: &[f64], expected: &[f64]) {
    let tol = 1e-12 * max_abs(expected).max(max_abs(got));
    let err = max_diff(got, expected);
    assert!(
        err <= tol,
        "{what}: error {err:.3e} > {tol:.3e}\n got {got:?}\n expected {expected:?}"
    );
}

/// The closed forms at one state.
struct Expected<'a> {
    m: &'a DMatrix<f64>,
    c: &'a DMatrix<f64>,
    g: &'a DVector<f64>,
}

struct State<'a> {
    q: &'a [f64],
    qd: &'a [f64],
    qdd: &'a [f64],
}

/// Checks M, C, G and RNEA's τ against the closed forms; returns the closed-form τ.
fn assert_dynamics(robot: &Robot, s: &State, gravity: &Vector3<f64>, e: &Expected) -> DVector<f64> {
    assert_close("M", rbd::mass_matrix(robot, s.q).as_slice(), e.m.as_slice());
    assert_close(
        "C",
        rbd::coriolis_matrix(robot, s.q, s.qd).as_slice(),
        e.c.as_slice(),
    );
    assert_close(
        "G",
        rbd::gravity_torques(robot, s.q, gravity).as_slice(),
        e.g.as_slice(),
    );
    let tau =
        e.m * DVector::from_column_slice(s.qdd) + e.c * DVector::from_column_slice(s.qd) + e.g;
    let got = rbd::inverse_dynamics(robot, s.q, s.qd, s.qdd, gravity);
    assert_close("tau", got.as_slice(), tau.as_slice());
    tau
}

/// The Christoffel C of an M whose only configuration dependence is
/// M11 = a + 2h̄(q2), M12 = b + h̄(q2) with ∂h̄/∂q2 = h (Spong eq. 7.87): C11 = h q̇2,
/// C12 = h (q̇1 + q̇2), C21 = −h q̇1, all other entries zero.
fn planar_coriolis(n: usize, h: f64, qd: &[f64]) -> DMatrix<f64> {
    let mut c = DMatrix::zeros(n, n);
    c[(0, 0)] = h * qd[1];
    c[(0, 1)] = h * (qd[0] + qd[1]);
    c[(1, 0)] = -h * qd[0];
    c
}

#[test]
fn two_link_arm_matches_spong() {
    let p = TwoLink {
        m1: 1.3,
        m2: 0.9,
        l1: 0.7,
        lc1: 0.35,
        lc2: 0.28,
        i1: 0.06,
        i2: 0.035,
    };
    let robot = p.robot();
    let gravity = Vector3::new(0.0, -G, 0.0);
    let mut rng = Rng::new(7);
    for _ in 0..20 {
        let (q, qd, qdd) = (rng.values(2, 3.2), rng.values(2, 2.5), rng.values(2, 4.0));
        let (c1, c2, s1, s2) = (q[0].cos(), q[1].cos(), q[0].sin(), q[1].sin());
        let (c12, s12) = ((q[0] + q[1]).cos(), (q[0] + q[1]).sin());
        let d11 = p.m1 * p.lc1.powi(2)
            + p.m2 * (p.l1.powi(2) + p.lc2.powi(2) + 2.0 * p.l1 * p.lc2 * c2)
            + p.i1
            + p.i2;
        let d12 = p.m2 * (p.lc2.powi(2) + p.l1 * p.lc2 * c2) + p.i2;
        let d22 = p.m2 * p.lc2.powi(2) + p.i2;
        let m = DMatrix::from_row_slice(2, 2, &[d11, d12, d12, d22]);
        let c = planar_coriolis(2, -p.m2 * p.l1 * p.lc2 * s2, &qd);
        let g = DVector::from_vec(vec![
            (p.m1 * p.lc1 + p.m2 * p.l1) * G * c1 + p.m2 * p.lc2 * G * c12,
            p.m2 * p.lc2 * G * c12,
        ]);
        let v = (p.m1 * p.lc1 + p.m2 * p.l1) * G * s1 + p.m2 * p.lc2 * G * s12;

        let expected = Expected {
            m: &m,
            c: &c,
            g: &g,
        };
        assert_dynamics(
            &robot,
            &State {
                q: &q,
                qd: &qd,
                qdd: &qdd,
            },
            &gravity,
            &expected,
        );
        assert_close("V", &[rbd::potential_energy(&robot, &q, &gravity)], &[v]);
        let t = 0.5
            * (DVector::from_vec(qd.clone()).transpose() * &m * DVector::from_vec(qd.clone()))
                [(0, 0)];
        assert_close("T", &[rbd::kinetic_energy(&robot, &q, &qd)], &[t]);
    }
}

#[test]
fn scara_matches_the_grouped_parameter_model() {
    let p = Scara::paper();
    let robot = p.robot();
    let [_, p2, _, p4, _] = p.grouped();
    let gravity = Vector3::new(0.0, 0.0, -G);
    let mut rng = Rng::new(11);
    for _ in 0..20 {
        let mut q = rng.values(4, 3.0);
        q[2] = rng.uniform(-0.2, 0.2);
        let (qd, qdd) = (rng.values(4, 2.0), rng.values(4, 4.0));
        let s2 = q[1].sin();
        let m = p.mass(q[1]);
        let c = planar_coriolis(4, -0.5 * p2 * s2, &qd);
        let g = DVector::from_vec(vec![0.0, 0.0, p4 * G, 0.0]);

        let expected = Expected {
            m: &m,
            c: &c,
            g: &g,
        };
        let tau = assert_dynamics(
            &robot,
            &State {
                q: &q,
                qd: &qd,
                qdd: &qdd,
            },
            &gravity,
            &expected,
        );
        let qdd_aba = rbd::forward_dynamics(&robot, &q, &qd, tau.as_slice(), &gravity);
        let solved = m
            .clone()
            .cholesky()
            .expect("M is SPD")
            .solve(&(tau - &c * DVector::from_vec(qd.clone()) - &g));
        assert!(
            max_diff(qdd_aba.as_slice(), solved.as_slice()) <= 1e-10 * max_abs(solved.as_slice())
        );
    }
}

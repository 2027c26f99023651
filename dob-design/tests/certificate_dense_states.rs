//! With designed gains, the inequalities the certificate proves hold at dense random states of
//! R, evaluated with the numeric reference dynamics (`rbd`), not the closed forms the bounds
//! come from (controller.md §5, §6, §6b).

mod common;

use common::examples::example;
use common::Rng;
use dob_design::controller::Gains;
use dob_design::controller::Structure;
use dob_design::design::{design, DesignSettings};
use dob_design::gains::SynthesisSettings;
use dob_design::rbd;
use dob_design::region::{Region, RegionSettings, SpeedLimits};
use dob_design::robot::Robot;
use nalgebra::DMatrix;

fn lambda_min(a: &DMatrix<f64>) -> f64 {
    ((a + a.transpose()) * 0.5).symmetric_eigenvalues().min()
}

/// `count` random positions of R, each with a random corner of the velocity box (where the
/// state-dependent terms, linear in q̇, are extreme) and a random interior velocity.
fn states(region: &Region, count: usize, seed: u64) -> Vec<(Vec<f64>, Vec<f64>)> {
    let mut rng = Rng::new(seed);
    let mut out = Vec::with_capacity(2 * count);
    for _ in 0..count {
        let q: Vec<f64> = region
            .q_box()
            .iter()
            .map(|i| rng.uniform(i.lo, i.hi))
            .collect();
        let v: Vec<f64> = region.joints().iter().map(|j| j.qd_max()).collect();
        let corner = v
            .iter()
            .map(|&x| if rng.chance(0.5) { x } else { -x })
            .collect();
        let inside = v.iter().map(|&x| rng.uniform(-x, x)).collect();
        out.push((q.clone(), corner));
        out.push((q, inside));
    }
    out
}

fn designed(robot: &Robot, structure: Structure, speed: f64, rate_hz: f64) -> (Gains, Region) {
    let settings = DesignSettings {
        structure,
        synthesis: SynthesisSettings {
            rate_hz,
            ..SynthesisSettings::default()
        },
        region: RegionSettings {
            qd_max: SpeedLimits::All(speed),
            ..RegionSettings::default()
        },
        ..DesignSettings::default()
    };
    let d = design(robot, &settings, &|_| {}).expect("a design");
    assert!(d.certificate.holds, "the design is certified");
    (d.gains, d.analysis.region)
}

/// (6w): the tracking block is positive definite, and αL + ½Ṁ(q, q̇) ≻ 0 at every state.
#[test]
fn weighted_scara_gains_satisfy_6w_at_dense_states() {
    let robot = example("scara");
    let (g, region) = designed(&robot, Structure::Weighted, 2.0, 1000.0);
    let n = robot.dof();
    let block = DMatrix::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => g.epsilon() * g.lambda()[(i, j)],
        (false, false) => g.gamma() * g.observer().expect("observer gains").k1()[(i - n, j - n)],
        _ if i.abs_diff(j) == n => -0.5 * g.epsilon(),
        _ => 0.0,
    });
    assert!(lambda_min(&block) > 0.0);
    let al = g.observer().expect("observer gains").l() * g.alpha();
    for (q, qd) in states(&region, 3000, 11) {
        assert!(region.contains(&q, &qd));
        let m = &al + rbd::mass_matrix_rate(&robot, &q, &qd) * 0.5;
        let low = lambda_min(&m);
        assert!(low > 0.0, "λmin(αL + ½Ṁ) = {low} at q = {q:?}, q̇ = {qd:?}");
    }
}

/// (27a–c) imply §6's exact requirement, that the quadratic form of (6) be negative definite:
/// [[εΛ, −ε/2·I], [−ε/2·I, γ·sym(M⁻¹(C + K1))]] ≻ 0 and α²M⁻¹LM⁻¹ − ½α d/dt(M⁻¹) ≻ 0 at every
/// state of R. Checked on the 2-link arm's paper design.
#[test]
fn paper_two_link_gains_make_the_form_of_6_negative_at_dense_states() {
    let robot = example("planar_2link");
    let (g, region) = designed(&robot, Structure::Paper, 0.5, 5000.0);
    let n = robot.dof();
    let (eps, gamma, alpha) = (g.epsilon(), g.gamma(), g.alpha());
    for (q, qd) in states(&region, 3000, 12) {
        let m = rbd::mass_matrix(&robot, &q);
        let m_inv = m.clone().try_inverse().expect("M is invertible");
        let c = rbd::coriolis_matrix(&robot, &q, &qd);
        let velocity = &m_inv * (c + g.observer().expect("observer gains").k1());
        let velocity = (&velocity + velocity.transpose()) * 0.5;
        let first = DMatrix::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
            (true, true) => eps * g.lambda()[(i, j)],
            (false, false) => gamma * velocity[(i - n, j - n)],
            _ if i.abs_diff(j) == n => -0.5 * eps,
            _ => 0.0,
        });
        let inverse_rate = -(&m_inv * rbd::mass_matrix_rate(&robot, &q, &qd) * &m_inv);
        let second = &m_inv * g.observer().expect("observer gains").l() * &m_inv * (alpha * alpha)
            - inverse_rate * (0.5 * alpha);
        let state = format!("q = {q:?}, q̇ = {qd:?}");
        assert!(lambda_min(&first) > 0.0, "tracking part at {state}");
        assert!(lambda_min(&second) > 0.0, "observer part at {state}");
    }
}

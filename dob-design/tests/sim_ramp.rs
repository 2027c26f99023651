//! A ramp disturbance τd = a + b t (τ̈d = 0) on the 2-link arm and on the SCARA, the arm holding
//! a pose: the two-stage observer estimates a ramp exactly (controller.md §4), stage 1 leaves a
//! steady error, whose closed form this test checks too.

mod sim_support;

use dob_design::controller::{Gains, Structure};
use dob_design::rbd;
use dob_design::sim::ControllerKind;
use nalgebra::{DMatrix, DVector};
use sim_support::{comparison, example, outcomes, summary};

/// The steady state of the stage-1 observer under τ̇d = b with the arm held at `q` (q̇ = 0,
/// C = 0), from controller.md §3–§4: the plant at rest needs K1 z2 = −τ̃, and ζ steady needs
/// b = αL M⁻¹ τ̃ + (γ/α) W K1⁻¹ τ̃ (W = I or M), so τ̃ = (αL M⁻¹ + (γ/α) W K1⁻¹)⁻¹ b and
/// z1 = Λ⁻¹ z2 = −Λ⁻¹ K1⁻¹ τ̃.
fn stage_one_steady_z1(m: &DMatrix<f64>, gains: &Gains, b: &DVector<f64>) -> DVector<f64> {
    let m_inv = m.clone().try_inverse().expect("M invertible");
    let k1_inv = gains
        .observer()
        .expect("observer gains")
        .k1()
        .clone()
        .try_inverse()
        .expect("K1 invertible");
    let w = match gains.structure() {
        Structure::Weighted => m.clone(),
        Structure::Paper | Structure::Momentum => DMatrix::identity(m.nrows(), m.nrows()),
    };
    let rate = gains.observer().expect("observer gains").l() * gains.alpha() * m_inv
        + w * &k1_inv * (gains.gamma() / gains.alpha());
    let tau_tilde = rate.try_inverse().expect("invertible") * b;
    -(gains.lambda().clone().try_inverse().expect("Λ invertible") * k1_inv * tau_tilde)
}

/// * Two-stage: final ‖z1‖ ≤ 1e-6 rad. The estimate is exact for a ramp up to sampling: within
///   each period the held torque is first above, then below the ramp, which the loop counters
///   with z1 of order M⁻¹ b h²/(12 Λ) ≈ 1e-9 (b ≤ 1, M ≥ 0.06, h = 1 ms, Λ = 20), three
///   decades below the bound; the start-up transient, at the slowest closed-loop rate of the
///   designs (about 15 s⁻¹), has decayed by e^{−150} at 10 s.
/// * Stage 1: final z1 within 2 % of [`stage_one_steady_z1`]. Sampling does not change it: the
///   held torque meets the ramp's mean over each period, which shifts τ̂d by b h/2 and leaves
///   the same equations for τ̃ measured from τd(t + h/2). What the closed form neglects is M's
///   change over the offset z1 itself, |∂M/∂q|·|z1| ≲ 1e-3 of M, and the transient, decayed by
///   e^{−150}. So stage 1 is ≥ 100× the two-stage's.
fn check(robot_name: &str, qd_max: Option<f64>, target: &str, slope: &str, offset: &str) {
    let robot = example(robot_name);
    let c = comparison(&robot, qd_max);
    let text = format!(
        "duration = 10.0\ncontrollers = [\"dob\", \"dob-stage1\"]\n\
         [reference]\nkind = \"hold\"\ntarget = {target}\n\
         [[disturbance]]\nkind = \"ramp\"\nslope = {slope}\noffset = {offset}\n"
    );
    let runs = outcomes(&c, &text);
    let two_stage = summary(&runs, ControllerKind::Dob);
    let stage_one = summary(&runs, ControllerKind::DobStage1);
    assert!(
        two_stage.final_error <= 1e-6,
        "{robot_name}: two-stage final error {:e}",
        two_stage.final_error
    );
    let stage_one_run = &runs
        .iter()
        .find(|o| o.kind == ControllerKind::DobStage1)
        .expect("ran")
        .run;
    let last = stage_one_run.samples.last().expect("samples");
    let z1 = DVector::from_fn(robot.dof(), |i, _| last.q[i] - last.q_ref[i]);
    let m = rbd::mass_matrix(&robot, &last.q_ref);
    let slope: Vec<f64> = serde_json::from_str(slope).expect("slope list");
    let predicted = stage_one_steady_z1(&m, &c.gains, &DVector::from_vec(slope));
    let mismatch = (&z1 - &predicted).norm() / predicted.norm();
    assert!(
        mismatch <= 0.02,
        "{robot_name}: stage-1 z1 {z1} vs closed form {predicted} (relative {mismatch:e})"
    );
    assert!(
        stage_one.final_error >= 100.0 * two_stage.final_error,
        "{robot_name}: stage 1 {:e} is not 100× two-stage {:e}",
        stage_one.final_error,
        two_stage.final_error
    );
}

#[test]
fn two_link_ramp() {
    check(
        "planar_2link",
        None,
        "[0.3, 0.5]",
        "[1.0, 0.5]",
        "[2.0, -1.0]",
    );
}

#[test]
fn scara_ramp() {
    check(
        "scara",
        Some(2.0),
        "[0.3, 0.5, 0.1, 0.2]",
        "[1.0, 0.5, 1.0, 0.1]",
        "[2.0, -1.0, 1.0, 0.1]",
    );
}

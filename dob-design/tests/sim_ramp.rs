//! A ramp disturbance τd = a + b t (τ̈d = 0) on the 2-link arm and on the SCARA, the arm holding
//! a pose, for the momentum design (controller.md §6c) and the weighted one (§6b): the two-stage
//! observer estimates a ramp exactly (§4) up to sampling, whose residual this test predicts;
//! stage 1 leaves a steady error, whose closed form this test checks too.

mod sim_support;

use dob_design::controller::Gains;
use dob_design::controller::Structure;
use dob_design::rbd;
use dob_design::sim::ControllerKind;
use nalgebra::{DMatrix, DVector};
use sim_support::{comparison, example, outcomes, summary};

/// The steady state of the stage-1 observer under τ̇d = b with the arm held at `q` (q̇ = 0,
/// C = 0), from controller.md §3–§4 with the gains frozen at M ([`Gains::frozen`]: K1 = k1 M,
/// αL = A M, W = I for the momentum structure): the plant at rest needs K1 z2 = −τ̃, and ζ
/// steady needs b = αL M⁻¹ τ̃ + (γ/α) W K1⁻¹ τ̃ (W = I or M), so
/// τ̃ = (αL M⁻¹ + (γ/α) W K1⁻¹)⁻¹ b and z1 = Λ⁻¹ z2 = −Λ⁻¹ K1⁻¹ τ̃.
fn stage_one_steady_z1(m: &DMatrix<f64>, gains: &Gains, b: &DVector<f64>) -> DVector<f64> {
    let m_inv = m.clone().try_inverse().expect("M invertible");
    let frozen = gains.frozen(m);
    let k1_inv = frozen.k1.try_inverse().expect("K1 invertible");
    let rate = frozen.alpha_l * m_inv + frozen.weight * &k1_inv * (gains.gamma() / gains.alpha());
    let tau_tilde = rate.try_inverse().expect("invertible") * b;
    -(gains.lambda().clone().try_inverse().expect("Λ invertible") * k1_inv * tau_tilde)
}

/// The two-stage's steady z1 under τ̇d = b with the arm held (controller.md §7, the torque held
/// over each period h). Its estimate meets the ramp's mean over the period, τ̂d(t_k) =
/// τd(t_k + h/2), so the held torque leaves M q̈ = M a_k − b (s − h/2) on s ∈ [0, h), a_k the
/// commanded acceleration q̈r − M⁻¹K1 z2. Over a period that adds nothing to q̇ and
/// M⁻¹ b h³/12 to q. In the steady state q̇(t_k) = v and q(t_k) stay constant, so a_k = 0 and
/// h v + M⁻¹ b h³/12 = 0: the sampled velocity is v = −M⁻¹ b h²/12, and a_k = −Λ v − K̄(v + Λ z1)
/// = 0 with K̄ = M⁻¹ K1 gives z1 = (K̄ Λ)⁻¹ (Λ + K̄) M⁻¹ b h²/12.
fn two_stage_steady_z1(m: &DMatrix<f64>, gains: &Gains, b: &DVector<f64>, h: f64) -> DVector<f64> {
    let m_inv = m.clone().try_inverse().expect("M invertible");
    let k_bar = &m_inv * gains.frozen(m).k1;
    let lambda = gains.lambda();
    (&k_bar * lambda).try_inverse().expect("invertible")
        * (lambda + &k_bar)
        * m_inv
        * b
        * (h * h / 12.0)
}

/// * Two-stage: final z1 within 1 % of [`two_stage_steady_z1`]. What that neglects: C(q, q̇) q̇
///   and the change of G over the motion within a period (q̇ ≈ 1e-7 rad/s), and M's change over
///   the offset z1 (≈ 1e-8 rad), each well below 1e-4 of the terms kept; and the start-up
///   transient, at the slowest closed-loop rate of the designs (about 15 s⁻¹ for the weighted,
///   Λ = 20 s⁻¹ for the momentum structure), decayed by e^{−150} at 10 s. The RK4 plant
///   integrates the period's linear-in-time forcing exactly.
/// * Stage 1: final z1 within 2 % of [`stage_one_steady_z1`]. Sampling does not change it: the
///   held torque meets the ramp's mean over each period, which shifts τ̂d by b h/2 and leaves
///   the same equations for τ̃ measured from τd(t + h/2). What the closed form neglects is M's
///   change over the offset z1 itself, |∂M/∂q|·|z1| ≲ 1e-3 of M, the sampled velocity
///   (O(h) of z1's terms) and the transient, decayed by e^{−150}. So stage 1 is ≥ 100× the
///   two-stage's.
fn check(
    structure: Structure,
    robot_name: &str,
    qd_max: Option<f64>,
    target: &str,
    slope: &str,
    offset: &str,
) {
    let robot = example(robot_name);
    let c = comparison(&robot, structure, qd_max);
    let text = format!(
        "duration = 10.0\ncontrollers = [\"dob\", \"dob-stage1\"]\n\
         [reference]\nkind = \"hold\"\ntarget = {target}\n\
         [[disturbance]]\nkind = \"ramp\"\nslope = {slope}\noffset = {offset}\n"
    );
    let runs = outcomes(&c, &text);
    let two_stage = summary(&runs, ControllerKind::Dob);
    let stage_one = summary(&runs, ControllerKind::DobStage1);
    let slope: Vec<f64> = serde_json::from_str(slope).expect("slope list");
    let b = DVector::from_vec(slope);
    let final_z1 = |kind: ControllerKind| {
        let run = &runs.iter().find(|o| o.kind == kind).expect("ran").run;
        let last = run.samples.last().expect("samples");
        let z1 = DVector::from_fn(robot.dof(), |i, _| last.q[i] - last.q_ref[i]);
        (z1, rbd::mass_matrix(&robot, &last.q_ref))
    };
    for (kind, tolerance) in [
        (ControllerKind::Dob, 0.01),
        (ControllerKind::DobStage1, 0.02),
    ] {
        let (z1, m) = final_z1(kind);
        let predicted = match kind {
            ControllerKind::Dob => two_stage_steady_z1(&m, &c.gains, &b, c.period()),
            _ => stage_one_steady_z1(&m, &c.gains, &b),
        };
        let mismatch = (&z1 - &predicted).norm() / predicted.norm();
        assert!(
            mismatch <= tolerance,
            "{robot_name}, {structure}, {kind:?}: z1 {z1} vs closed form {predicted} (relative \
             {mismatch:e})"
        );
    }
    assert!(
        stage_one.final_error >= 100.0 * two_stage.final_error,
        "{robot_name}, {structure}: stage 1 {:e} is not 100× two-stage {:e}",
        stage_one.final_error,
        two_stage.final_error
    );
}

#[test]
fn two_link_ramp_momentum() {
    check(
        Structure::Momentum,
        "planar_2link",
        None,
        "[0.3, 0.5]",
        "[1.0, 0.5]",
        "[2.0, -1.0]",
    );
}

#[test]
fn scara_ramp_momentum() {
    check(
        Structure::Momentum,
        "scara",
        Some(2.0),
        "[0.3, 0.5, 0.1, 0.2]",
        "[1.0, 0.5, 1.0, 0.1]",
        "[2.0, -1.0, 1.0, 0.1]",
    );
}

#[test]
fn two_link_ramp_weighted() {
    check(
        Structure::Weighted,
        "planar_2link",
        None,
        "[0.3, 0.5]",
        "[1.0, 0.5]",
        "[2.0, -1.0]",
    );
}

#[test]
fn scara_ramp_weighted() {
    check(
        Structure::Weighted,
        "scara",
        Some(2.0),
        "[0.3, 0.5, 0.1, 0.2]",
        "[1.0, 0.5, 1.0, 0.1]",
        "[2.0, -1.0, 1.0, 0.1]",
    );
}

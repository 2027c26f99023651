//! The 2-link experiment of controller.md §9: d(t) = 0.5 sin(2t + 1) N·m on joint 2, the
//! two-stage observer (which does not know the form of d) against the exosystem DOB (told
//! ω = 2 rad/s) and computed torque, the scenario of `examples/scenarios/two_link_sine.toml`.
//!
//! The two-stage observer's error has a closed form here. Its estimation error obeys
//! η̃̇ = τ̈d − K2 M⁻¹ τ̃ (§4); the observer's poles (about s² + 29 s + 210 per joint for the
//! design) are far above ω = 2, so quasi-statically τ̃ = M K2⁻¹ τ̈d, with τ̈d = −ω² d. The
//! velocity loop (K1/M ≈ 29 s⁻¹) and Λ = 20 s⁻¹ are also far above ω, so M ż2 = −(C + K1) z2 − τ̃
//! and ż1 = z2 − Λ z1 give z1 = −Λ⁻¹ K1⁻¹ τ̃. The neglected dynamics change magnitudes by
//! factors like |b/(b − ω² + i a ω)| = 0.98 (a = 29, b = 210) and the half-period lag of the
//! held torque by ω h/2 = 1e-3; M varies along the reference, which the prediction follows
//! sample by sample. Both predictions are asserted to 25 %.

mod sim_support;

use std::fs;
use std::path::PathBuf;

use dob_design::rbd;
use dob_design::sim::{parse, ControllerKind};
use nalgebra::DVector;
use sim_support::{comparison, example, outcomes, summary};

fn scenario() -> String {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../examples/scenarios/two_link_sine.toml");
    fs::read_to_string(path).expect("the example scenario exists")
}

fn rms(values: &[f64]) -> f64 {
    (values.iter().map(|v| v * v).sum::<f64>() / values.len() as f64).sqrt()
}

#[test]
fn two_stage_tracks_the_sinusoid_as_its_closed_form_predicts() {
    let robot = example("planar_2link");
    let c = comparison(&robot, None);
    let text = scenario();
    let settle = parse(&text, &robot).expect("parses").settle;
    let runs = outcomes(&c, &text);
    let dob = summary(&runs, ControllerKind::Dob);
    let ctc = summary(&runs, ControllerKind::Ctc);
    let exosystem = summary(&runs, ControllerKind::Exosystem);
    assert!(
        dob.rms_error <= ctc.rms_error / 10.0,
        "two-stage RMS {:e} is not ≤ 1/10 of CTC's {:e}",
        dob.rms_error,
        ctc.rms_error
    );
    // The exosystem DOB knows ω and has the same observer gains: its internal model removes
    // the forcing τ̈d + ω²τd, so it is the better of the two (by how much is in
    // docs/experiments.md).
    assert!(
        exosystem.rms_error <= dob.rms_error,
        "the exosystem DOB {:e} is worse than the two-stage {:e}",
        exosystem.rms_error,
        dob.rms_error
    );

    let run = &runs
        .iter()
        .find(|o| o.kind == ControllerKind::Dob)
        .expect("ran")
        .run;
    let k1_inv = c
        .gains
        .observer()
        .expect("observer gains")
        .k1()
        .clone()
        .try_inverse()
        .expect("K1 invertible");
    let k2_inv = c
        .gains
        .observer()
        .expect("observer gains")
        .k2()
        .clone()
        .try_inverse()
        .expect("K2 invertible");
    let lambda_inv = c
        .gains
        .lambda()
        .clone()
        .try_inverse()
        .expect("Λ invertible");
    let (mut predicted_estimate, mut predicted_error) = (Vec::new(), Vec::new());
    let (mut estimate, mut error) = (Vec::new(), Vec::new());
    for s in run.samples.iter().filter(|s| s.t >= settle) {
        let tau_dd = DVector::from_vec(vec![0.0, -4.0 * 0.5 * (2.0 * s.t + 1.0).sin()]);
        let tau_tilde = rbd::mass_matrix(&robot, &s.q) * &k2_inv * tau_dd;
        predicted_error.push((&lambda_inv * &k1_inv * &tau_tilde).norm());
        predicted_estimate.push(tau_tilde.norm());
        let hat = s.tau_d_hat.as_ref().expect("estimates");
        estimate.push(
            s.tau_d
                .iter()
                .zip(hat)
                .map(|(a, b)| (a - b).powi(2))
                .sum::<f64>()
                .sqrt(),
        );
        error.push(
            s.q.iter()
                .zip(&s.q_ref)
                .map(|(a, b)| (a - b).powi(2))
                .sum::<f64>()
                .sqrt(),
        );
    }
    for (what, measured, predicted) in [
        ("estimation error", rms(&estimate), rms(&predicted_estimate)),
        ("tracking error", rms(&error), rms(&predicted_error)),
    ] {
        let ratio = measured / predicted;
        assert!(
            (0.8..=1.25).contains(&ratio),
            "two-stage RMS {what} {measured:e} vs closed form {predicted:e} (ratio {ratio})"
        );
    }
}

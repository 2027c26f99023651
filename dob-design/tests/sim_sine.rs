//! The 2-link experiment of controller.md §9: d(t) = 0.5 sin(2t + 1) N·m on joint 2, the
//! two-stage observer (which does not know the form of d) against the exosystem DOB (told
//! ω = 2 rad/s), the NDO, stage 1 and computed torque, the scenario of
//! `examples/scenarios/two_link_sine.toml`, for the momentum design (controller.md §6c, the one
//! docs/experiments.md reports) and the weighted one (§6b).
//!
//! The two-stage observer's error has a closed form here. Its estimation error obeys
//! η̃̇ = τ̈d − K2 M⁻¹ τ̃ (§4; for the momentum structure K2 = B M(q), so η̃̇ = τ̈d − B τ̃ exactly,
//! §6c); its poles are far above ω = 2, so quasi-statically τ̃ = M K2⁻¹ τ̈d, with τ̈d = −ω² d. The
//! velocity loop and Λ = 20 s⁻¹ are also far above ω, so M ż2 = −(C + K1) z2 − τ̃ and
//! ż1 = z2 − Λ z1 give z1 = −Λ⁻¹ K1⁻¹ τ̃ (K1 = k1 M(q) for the momentum structure). M varies
//! along the reference, which the prediction follows sample by sample, with K1 and K2 frozen at
//! each sample's M ([`Gains::frozen`]).

mod sim_support;

use std::fs;
use std::path::PathBuf;

use dob_design::controller::Gains;
use dob_design::controller::Structure;
use dob_design::rbd;
use dob_design::robot::Robot;
use dob_design::sim::{parse, ControllerKind, Run, Sample};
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

/// The scenario without its disturbance, the design's controller alone.
fn undisturbed(text: &str) -> String {
    let before = text.split("[[disturbance]]").next().expect("text");
    before
        .lines()
        .map(|l| {
            if l.starts_with("controllers") {
                "controllers = [\"dob\"]"
            } else {
                l
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// ‖q − q_d‖ of a sample.
fn tracking_error(s: &Sample) -> f64 {
    s.q.iter()
        .zip(&s.q_ref)
        .map(|(a, b)| (a - b).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// The run of `kind` among `runs`.
fn run_of(runs: &[dob_design::sim::Outcome], kind: ControllerKind) -> &Run {
    &runs.iter().find(|o| o.kind == kind).expect("ran").run
}

/// RMS ‖q − q_d‖ over the samples with t ≥ `from`.
fn rms_from(run: &Run, from: f64) -> f64 {
    let errors: Vec<f64> = run
        .samples
        .iter()
        .filter(|s| s.t >= from)
        .map(tracking_error)
        .collect();
    rms(&errors)
}

/// The closed form of the module documentation at the sample `s`: z1 = −Λ⁻¹ K1⁻¹ M K2⁻¹ τ̈d,
/// with K1 and K2 frozen at M(q) (and τ̃ = M K2⁻¹ τ̈d, returned second).
fn quasi_static(robot: &Robot, gains: &Gains, s: &Sample) -> (DVector<f64>, DVector<f64>) {
    let m = rbd::mass_matrix(robot, &s.q);
    let frozen = gains.frozen(&m);
    let tau_dd = DVector::from_vec(vec![0.0, -4.0 * 0.5 * (2.0 * s.t + 1.0).sin()]);
    let tau_tilde = &m * frozen.k2.try_inverse().expect("K2 invertible") * tau_dd;
    let z1 = -(gains.lambda().clone().try_inverse().expect("Λ invertible")
        * frozen.k1.try_inverse().expect("K1 invertible")
        * &tau_tilde);
    (z1, tau_tilde)
}

/// The momentum design (the default). On RMS error after settle (2 s) the doc's claims: the
/// two-stage ahead of CTC by more than 10×, ahead of stage 1 and the NDO, and within 3× of the
/// exosystem DOB; and the account of the residual:
///
/// * The disturbance's part of the two-stage's error, the difference between this run and the
///   same run without the disturbance (the loop is linear at these errors, so the parts add),
///   is the closed form within 10 %. What it neglects at ω = 2: the observer's
///   |b/(b − ω² + i a ω)| = 0.9995 (a = 250, b = 15625 s⁻²), the velocity loop's
///   |k1/(k1 + i ω)| = 0.99997 and the position loop's |Λ/(Λ + i ω)| = 0.995; the coupling
///   (γ/α) z2 in the observer, by design 1 % of the product of the rates (README, the momentum
///   structure); and C z2 beside k1 M z2, ‖C‖/(k1 λmin(M)) ≤ 1.2/(250 · 0.066) ≈ 7 % at this
///   reference's speeds (‖q̇‖ ≤ 0.8 rad/s, ‖C‖ ≤ 4.5 · 0.8/3). 10 % covers their sum.
/// * The rest is sampling (the undisturbed run's error), which every controller has.
/// * After t = 5 s the exosystem DOB, whose internal model removes the sine, is ahead: its
///   constant gains are the design's A M0, B M0 scaled by Mm/λmax(M0) = 0.023
///   (`sim::matching`), rates of about 6 s⁻¹ at M0 where the design's are 250 s⁻¹, so over the
///   first seconds it is far behind (its transient is gone by 4 s in the tracking-error figure
///   of docs/experiments.md); from then on the two-stage keeps its quasi-static error, which
///   the exosystem DOB does not have.
#[test]
fn momentum_two_stage_against_the_baselines_and_its_closed_form() {
    let robot = example("planar_2link");
    let c = comparison(&robot, Structure::Momentum, None);
    let text = scenario();
    let settle = parse(&text, &robot).expect("parses").settle;
    let runs = outcomes(&c, &text);
    let clean = outcomes(&c, &undisturbed(&text));
    let dob = summary(&runs, ControllerKind::Dob);
    for kind in [ControllerKind::DobStage1, ControllerKind::Ndo] {
        let other = summary(&runs, kind);
        assert!(
            dob.rms_error < other.rms_error,
            "two-stage RMS {:e} is not below {kind:?}'s {:e}",
            dob.rms_error,
            other.rms_error
        );
    }
    let ctc = summary(&runs, ControllerKind::Ctc);
    assert!(
        dob.rms_error <= ctc.rms_error / 10.0,
        "two-stage RMS {:e} is not ≤ 1/10 of CTC's {:e}",
        dob.rms_error,
        ctc.rms_error
    );
    let exosystem = summary(&runs, ControllerKind::Exosystem);
    assert!(
        dob.rms_error <= 3.0 * exosystem.rms_error,
        "two-stage RMS {:e} is not within 3× of the exosystem DOB's {:e}",
        dob.rms_error,
        exosystem.rms_error
    );
    let (dob_run, exo_run) = (
        run_of(&runs, ControllerKind::Dob),
        run_of(&runs, ControllerKind::Exosystem),
    );
    assert!(
        rms_from(exo_run, 5.0) < rms_from(dob_run, 5.0),
        "after 5 s the exosystem DOB {:e} is not ahead of the two-stage {:e}",
        rms_from(exo_run, 5.0),
        rms_from(dob_run, 5.0)
    );

    let clean_run = run_of(&clean, ControllerKind::Dob);
    let (mut measured, mut predicted) = (Vec::new(), Vec::new());
    for (s, u) in dob_run.samples.iter().zip(&clean_run.samples) {
        assert_eq!(s.t, u.t, "the runs sample the same instants");
        if s.t < settle {
            continue;
        }
        let part: f64 = (0..2).map(|i| (s.q[i] - u.q[i]).powi(2)).sum::<f64>();
        measured.push(part.sqrt());
        predicted.push(quasi_static(&robot, &c.gains, s).0.norm());
    }
    let ratio = rms(&measured) / rms(&predicted);
    assert!(
        (0.9..=1.1).contains(&ratio),
        "the disturbance's part of the two-stage's RMS error {:e} vs closed form {:e} (ratio \
         {ratio})",
        rms(&measured),
        rms(&predicted)
    );
}

/// The weighted design: its stage 2 is slow enough (about s² + 29 s + 210 per joint) that the
/// disturbance's part dominates, so the closed form predicts the total error. The neglected
/// dynamics change magnitudes by factors like |b/(b − ω² + i a ω)| = 0.98 (a = 29, b = 210) and
/// the half-period lag of the held torque by ω h/2 = 1e-3. Both predictions are asserted to
/// 25 %.
#[test]
fn weighted_two_stage_tracks_the_sinusoid_as_its_closed_form_predicts() {
    let robot = example("planar_2link");
    let c = comparison(&robot, Structure::Weighted, None);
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

    let run = run_of(&runs, ControllerKind::Dob);
    let (mut predicted_estimate, mut predicted_error) = (Vec::new(), Vec::new());
    let (mut estimate, mut error) = (Vec::new(), Vec::new());
    for s in run.samples.iter().filter(|s| s.t >= settle) {
        let (z1, tau_tilde) = quasi_static(&robot, &c.gains, s);
        predicted_error.push(z1.norm());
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
        error.push(tracking_error(s));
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

//! The SCARA experiment of controller.md §9: Stribeck friction with the section's coefficients,
//! cycloidal references over 10 s (`examples/scenarios/scara_friction.toml`), the SCARA
//! designed at ‖q̇‖ ≤ 2 rad/s.
//!
//! What the paper claims (the two-stage beats the NDO and stage 1) does not hold with these
//! gains, and docs/experiments.md says why; this test pins that account. The wrist (joint 4,
//! M44 = p5 = 0.06 kg·m²) has a Stribeck velocity vs = 0.03 rad/s and a level drop
//! fs − fc = 0.6 N·m, so below about vs the friction's slope is negative, up to
//! −2 (fs − fc)/(vs √(2e)) ≈ −17 N·m·s/rad at q̇ = vs/√2: a negative damping of about
//! 280 s⁻¹ on the wrist, against the design's velocity loop K1/M ≈ 55 s⁻¹ and observer
//! αL/M ≈ 55 s⁻¹ there. Where the reference is slow (its start and end), the wrist then sticks
//! and slips, and that is the two-stage's error. The NDO's scalar gain y, set by Mohammadi's
//! formula for the heavy joints and capped at Mm/h, makes its observer deadbeat on the wrist
//! (y/M44 ≈ 1/h), which cancels the friction within a period.

mod sim_support;

use std::fs;
use std::path::PathBuf;

use dob_design::sim::ControllerKind;
use sim_support::{comparison, example, outcomes, summary};

#[test]
fn scara_friction_the_wrist_carries_the_two_stage_error() {
    let robot = example("scara");
    let c = comparison(&robot, Some(2.0));
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../examples/scenarios/scara_friction.toml");
    let text = fs::read_to_string(path).expect("the example scenario exists");
    let runs = outcomes(&c, &text);
    let dob = summary(&runs, ControllerKind::Dob);
    let ndo = summary(&runs, ControllerKind::Ndo);
    let ctc = summary(&runs, ControllerKind::Ctc);
    // Compensation works: the uncompensated friction (up to fs = 3.5 N·m) costs CTC more.
    assert!(
        dob.rms_error < ctc.rms_error,
        "two-stage {dob:?} vs CTC {ctc:?}"
    );
    // The account above: the NDO is ahead, and ≥ 90 % of the two-stage's squared error after
    // settling is the wrist's.
    assert!(
        ndo.rms_error < dob.rms_error,
        "NDO {ndo:?} vs two-stage {dob:?}"
    );
    let run = &runs
        .iter()
        .find(|o| o.kind == ControllerKind::Dob)
        .expect("ran")
        .run;
    let (mut wrist, mut all) = (0.0, 0.0);
    for s in run.samples.iter().filter(|s| s.t >= 2.0) {
        let e: Vec<f64> = s.q.iter().zip(&s.q_ref).map(|(a, b)| a - b).collect();
        wrist += e[3] * e[3];
        all += e.iter().map(|x| x * x).sum::<f64>();
    }
    assert!(
        wrist >= 0.9 * all,
        "the wrist carries only {:.1} % of the two-stage's squared error",
        100.0 * wrist / all
    );
    let matched = c
        .matched(&dob_design::sim::parse(&text, &robot).expect("parses"))
        .expect("matched");
    assert!(matched.ndo.capped, "the NDO's gain is capped at Mm/h");
}

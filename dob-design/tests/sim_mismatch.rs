//! Model mismatch (controller.md §1: τd lumps unmodelled dynamics), for the weighted design of
//! controller.md §6b (whose closed forms the bounds below use): the plant's masses and
//! inertias are 20 % above the model's, on the 2-link sinusoid scenario without the external
//! disturbance. The plant is then (1.2 M) q̈ + 1.2 C q̇ + 1.2 G = τ, i.e. the model's (1) with
//! τd = 0.2 (M q̈ + C q̇ + G): about 0.2·|G| ≈ 3 N·m on the shoulder, varying with the motion.
//!
//! Bounded: τd is smooth, so the observer's error stays of the order of its quasi-static value
//! M K2⁻¹ τ̈d (§4, input-to-state stability). With |τ̈d| ≲ 0.2·|G|·ω² ≈ 3·(1.5)² ≈ 7 N·m/s² at
//! the reference's ω ≤ 1.5 rad/s and M/K2 ≤ 3/560 s², |τ̃| ≲ 0.04 N·m, and
//! |z1| ≈ |Λ⁻¹ K1⁻¹ τ̃| ≲ 0.04/(20·9.7) ≈ 2e-4 rad. The test allows 50× that (1e-2 rad), and
//! asks the estimate to be within 10 % RMS of the lumped τd it estimates.

mod sim_support;

use dob_design::sim::ControllerKind;
use dob_design::structure::Structure;
use sim_support::{comparison, example, outcomes, summary};

#[test]
fn twenty_percent_heavier_plant_stays_bounded_and_in_the_region() {
    let robot = example("planar_2link");
    let c = comparison(&robot, Structure::Weighted, None);
    let text = "duration = 10.0\nsettle = 2.0\ncontrollers = [\"dob\", \"dob-stage1\"]\n\
                [reference]\nkind = \"sine\"\namplitude = [0.5, 0.4]\nomega = [1.0, 1.5]\n\
                offset = [0.2, 0.3]\n[plant]\nmass_scale = 1.2\n";
    let runs = outcomes(&c, text);
    for kind in [ControllerKind::Dob, ControllerKind::DobStage1] {
        let s = summary(&runs, kind);
        assert!(!s.left_region, "{kind:?} left R: {s:?}");
        assert!(s.diverged_at.is_none(), "{kind:?} diverged: {s:?}");
        assert!(s.max_error <= 1e-2, "{kind:?}: max error {:e}", s.max_error);
    }
    let run = &runs
        .iter()
        .find(|o| o.kind == ControllerKind::Dob)
        .expect("ran")
        .run;
    let settled: Vec<_> = run.samples.iter().filter(|s| s.t >= 2.0).collect();
    let mean_square = |f: &dyn Fn(&dob_design::sim::Sample) -> f64| {
        settled.iter().map(|s| f(s)).sum::<f64>() / settled.len() as f64
    };
    let disturbance = mean_square(&|s| s.tau_d.iter().map(|x| x * x).sum());
    let miss = mean_square(&|s| {
        let hat = s.tau_d_hat.as_ref().expect("estimates");
        s.tau_d.iter().zip(hat).map(|(a, b)| (a - b).powi(2)).sum()
    });
    assert!(
        disturbance.sqrt() > 1.0,
        "the mismatch is felt as a disturbance: RMS τd {}",
        disturbance.sqrt()
    );
    assert!(
        miss.sqrt() <= 0.1 * disturbance.sqrt(),
        "RMS ‖τd − τ̂d‖ {} vs RMS ‖τd‖ {}",
        miss.sqrt(),
        disturbance.sqrt()
    );
}

//! The certificate in closed loop (controller.md §5, §6b): every start with
//! ‖E(0)‖ = ‖[z1; z2; τd(0); τ̇d(0)]‖ ≤ r0 under a disturbance with τ̈d = 0, tracking a
//! reference inside the envelope the design states, keeps the state in R, with ‖E(t)‖ at most
//! the certificate's growth factor times ‖E(0)‖. The 2-link design (the weighted structure,
//! whose E and growth factor these are) certifies.
//!
//! The start: the arm on the reference but for z1 = (r0/(2√(1 + λ²)), 0), so z2 = Λ z1 and
//! ‖(z1, z2)‖ = r0/2; the ramp τd = s·t with τd(0) = 0 and τ̇d(0) = s = r0/2 on joint 2; so
//! ‖E(0)‖ = r0/√2 < r0. The reference, q_d = (0.2, 0.3) + (0.5 sin t, 0.4 sin 1.5t), has
//! ‖q̇d‖ ≤ 0.78 ≤ 1.5 and ‖q̈d‖ ≤ 1.0 ≤ 3.0 (the design's sup‖q̇d‖, sup‖q̈d‖), and stays 2 rad
//! inside the limits ±π (the design keeps 10 % of the range, 0.63 rad). Of E(t) the samples
//! give z1, z2 and τ̃d, a part of E, whose norm is at most ‖E(t)‖.

mod sim_support;

use dob_design::design::{design, DesignSettings};
use dob_design::sim::{parse, Comparison, ControllerKind};
use dob_design::structure::Structure;
use sim_support::example;

#[test]
fn a_start_inside_r0_stays_in_the_region_and_within_the_growth_bound() {
    let robot = example("planar_2link");
    let settings = DesignSettings {
        structure: Structure::Weighted,
        ..DesignSettings::default()
    };
    let designed = design(&robot, &settings, &|_| {}).expect("the design runs");
    let certificate = &designed.certificate;
    assert!(certificate.holds, "the 2-link design certifies");
    let comparison = Comparison::from_design(&robot, &designed, &settings).expect("comparison");
    let r0 = certificate.r0;
    let lambda = comparison.gains.lambda()[(0, 0)];
    let z1 = r0 / (2.0 * (1.0 + lambda * lambda).sqrt());
    let s = r0 / 2.0;
    let text = format!(
        "duration = 10.0\ncontrollers = [\"dob\"]\n\
         [reference]\nkind = \"sine\"\namplitude = [0.5, 0.4]\nomega = [1.0, 1.5]\n\
         offset = [0.2, 0.3]\n\
         [initial]\nq = [{q1}, 0.3]\nqd = [0.5, 0.6]\n\
         [[disturbance]]\nkind = \"ramp\"\njoint = 2\nslope = {s}\n",
        q1 = 0.2 + z1
    );
    let scenario = parse(&text, &robot).expect("parses");
    let runs = comparison.run(&scenario, &robot, &|_| {}).expect("runs");
    let dob = runs
        .iter()
        .find(|o| o.kind == ControllerKind::Dob)
        .expect("ran");
    assert!(!dob.summary.left_region, "left R: {:?}", dob.summary);
    let e0 = (2.0 * (r0 / 2.0).powi(2)).sqrt();
    let bound = certificate.attraction.growth * e0;
    for sample in &dob.run.samples {
        let reference = scenario.reference.at(sample.t);
        let z1: Vec<f64> = sample
            .q
            .iter()
            .zip(&reference.q)
            .map(|(a, b)| a - b)
            .collect();
        let hat = sample.tau_d_hat.as_ref().expect("estimates");
        let part: f64 = (0..2)
            .map(|i| {
                let z2 = sample.qd[i] - reference.qd[i] + lambda * z1[i];
                let tilde = sample.tau_d[i] - hat[i];
                z1[i] * z1[i] + z2 * z2 + tilde * tilde
            })
            .sum();
        assert!(
            part.sqrt() <= bound,
            "t = {}: ‖(z1, z2, τ̃d)‖ = {:e} above growth·‖E(0)‖ = {bound:e}",
            sample.t,
            part.sqrt()
        );
    }
}

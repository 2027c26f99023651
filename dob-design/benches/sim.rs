//! Closed-loop simulation speed: the paper's comparison (five controllers, 10 s at 1 kHz, RK4
//! with 4 substeps) on the 7-DOF example and on the SCARA, from a design made once before
//! timing. See `benches/README.md` for how to run and the numbers.

use std::path::PathBuf;
use std::time::Duration;

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use dob_design::design::{design, DesignSettings};
use dob_design::region::SpeedLimits;
use dob_design::sim::{parse, Comparison};

#[path = "../tests/common/examples.rs"]
#[allow(dead_code)]
mod examples;

use examples::example;

fn scenario_text(name: &str) -> String {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join(format!("../examples/scenarios/{name}.toml"));
    std::fs::read_to_string(path).expect("the example scenario exists")
}

/// The comparison of `scenario` on `robot`, designed with `settings`, timed whole.
fn bench_comparison(c: &mut Criterion, robot: &str, settings: DesignSettings, scenario: &str) {
    let model = example(robot);
    let designed = design(&model, &settings, &|_| {}).expect("the design runs");
    let comparison = Comparison::from_design(&model, &designed, &settings).expect("comparison");
    let scenario = parse(&scenario_text(scenario), &model).expect("the scenario parses");
    assert_eq!(
        scenario.controllers.len(),
        5,
        "the bench times five controllers"
    );
    let mut group = c.benchmark_group("sim");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(30));
    group.bench_function(format!("{robot}/five_controllers_10s_1kHz"), |b| {
        b.iter(|| black_box(comparison.run(&scenario, &model, &|_| {}).expect("runs")))
    });
    group.finish();
}

fn sim(c: &mut Criterion) {
    // The 7-DOF design at its URDF limits does not certify; its gains are simulated all the same
    // (as `dob simulate` does). 10 s of certified-bound search is plenty for the gains.
    let arm = DesignSettings {
        budget: 50_000,
        ..DesignSettings::default()
    };
    bench_comparison(c, "panda_arm", arm, "panda_arm_payload");
    let mut scara = DesignSettings::default();
    scara.region.qd_max = SpeedLimits::All(2.0);
    bench_comparison(c, "scara", scara, "scara_friction");
}

criterion_group!(benches, sim);
criterion_main!(benches);

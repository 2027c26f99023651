//! The whole certified design (`design::design`: closed forms, sampled and certified bounds,
//! the synthesis and the certificate) of the 2-link arm and of the SCARA at ‖q̇ᵢ‖ ≤ 2 rad/s,
//! and the certified bounds alone beside it (the share of the design they take); and the
//! weighted synthesis of the 7-DOF arm at ‖q̇ᵢ‖ ≤ 0.3 rad/s, the part of its design that solves
//! semidefinite programmes, so that the pure-Rust LAPACK and the `openblas` feature can be
//! compared where they differ. See `benches/README.md` for how to run and the numbers.

use std::time::Duration;

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use dob_design::design::{design, Analysis, DesignSettings, Sampled};
use dob_design::gains::weighted;
use dob_design::region::{Region, SpeedLimits};

#[path = "../tests/common/examples.rs"]
#[allow(dead_code)]
mod examples;

use examples::example;

fn bench_robot(c: &mut Criterion, robot: &str, settings: DesignSettings) {
    let model = example(robot);
    let designed = design(&model, &settings, &|_| {}).expect("the design runs");
    assert!(
        designed.certificate.holds,
        "{robot}: the bench times a design whose certificate holds"
    );
    let mut group = c.benchmark_group("design");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(10));
    group.bench_function(format!("{robot}/full"), |b| {
        b.iter(|| black_box(design(&model, &settings, &|_| {}).expect("the design runs")))
    });
    group.bench_function(format!("{robot}/analysis"), |b| {
        b.iter(|| {
            let region = Region::new(&model, &settings.region).expect("a region");
            black_box(Analysis::new(
                &model,
                region,
                &settings.gravity,
                settings.structure,
                settings.budget,
                settings.check_samples,
                &|_| {},
            ))
        })
    });
    group.finish();
}

fn bench_synthesis(c: &mut Criterion, robot: &str, settings: DesignSettings) {
    let model = example(robot);
    let region = Region::new(&model, &settings.region).expect("a region");
    let sampled = Sampled::new(
        &model,
        region,
        &settings.gravity,
        settings.structure,
        settings.check_samples,
        &|_| {},
    );
    let mut group = c.benchmark_group("design");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(30));
    group.bench_function(format!("{robot}/synthesis"), |b| {
        b.iter(|| {
            black_box(
                weighted::synthesize(
                    &model,
                    &sampled.region,
                    &sampled.estimates,
                    &settings.synthesis,
                )
                .expect("gains"),
            )
        })
    });
    group.finish();
}

fn designs(c: &mut Criterion) {
    bench_robot(c, "planar_2link", DesignSettings::default());
    let mut scara = DesignSettings::default();
    scara.region.qd_max = SpeedLimits::All(2.0);
    bench_robot(c, "scara", scara);
    let mut arm = DesignSettings::default();
    arm.region.qd_max = SpeedLimits::All(0.3);
    bench_synthesis(c, "panda_arm", arm);
}

criterion_group!(benches, designs);
criterion_main!(benches);

//! The step and the dynamics functions, f64 and f32 (criterion).
use criterion::{criterion_group, criterion_main};
#[rustfmt::skip]
mod step {
    use criterion::{black_box, Criterion};
    use dob_panda_arm::*;
    pub fn bench(c: &mut Criterion) {
        let q: [f64; DOF] = [0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 0.3];
        let qd = [0.2; DOF];
        let reference = Reference {
            q: [0.25; DOF],
            qd: [0.1; DOF],
            qdd: [0.05; DOF],
        };
        let mut group = c.benchmark_group("step");
        let mut controller = Controller::new(GAINS, 1.0 / 1000.0);
        group
            .bench_function(
                "f64",
                |b| {
                    b
                        .iter(|| {
                            controller
                                .step(black_box(&q), black_box(&qd), black_box(&reference))
                        })
                },
            );
        let gains32 = GAINS.cast::<f32>();
        let period: f64 = 1.0 / 1000.0;
        let mut controller32 = Controller::new(gains32, period as f32);
        let (q32, qd32) = (q.map(|x| x as f32), qd.map(|x| x as f32));
        let reference32 = Reference {
            q: reference.q.map(|x| x as f32),
            qd: reference.qd.map(|x| x as f32),
            qdd: reference.qdd.map(|x| x as f32),
        };
        group
            .bench_function(
                "f32",
                |b| {
                    b
                        .iter(|| {
                            controller32
                                .step(
                                    black_box(&q32),
                                    black_box(&qd32),
                                    black_box(&reference32),
                                )
                        })
                },
            );
        group.finish();
        let mut group = c.benchmark_group("functions_f64");
        group.bench_function("mass_matrix", |b| b.iter(|| mass_matrix(black_box(&q))));
        group
            .bench_function(
                "coriolis_matrix",
                |b| b.iter(|| coriolis_matrix(black_box(&q), black_box(&qd))),
            );
        group.bench_function("gravity", |b| b.iter(|| gravity(black_box(&q))));
        group
            .bench_function(
                "reference_torque",
                |b| {
                    b
                        .iter(|| reference_torque(
                            black_box(&q),
                            black_box(&qd),
                            black_box(&qd),
                            black_box(&qd),
                        ))
                },
            );
        group
            .bench_function(
                "forward_dynamics",
                |b| {
                    b
                        .iter(|| forward_dynamics(
                            black_box(&q),
                            black_box(&qd),
                            black_box(&qd),
                        ))
                },
            );
        group
            .bench_function(
                "momentum",
                |b| b.iter(|| momentum(black_box(&q), black_box(&qd))),
            );
        group
            .bench_function(
                "coriolis_transpose",
                |b| b.iter(|| coriolis_transpose(black_box(&q), black_box(&qd))),
            );
        group.finish();
        let mut group = c.benchmark_group("functions_f32");
        group.bench_function("mass_matrix", |b| b.iter(|| mass_matrix(black_box(&q32))));
        group
            .bench_function(
                "coriolis_matrix",
                |b| b.iter(|| coriolis_matrix(black_box(&q32), black_box(&qd32))),
            );
        group.bench_function("gravity", |b| b.iter(|| gravity(black_box(&q32))));
        group
            .bench_function(
                "reference_torque",
                |b| {
                    b
                        .iter(|| reference_torque(
                            black_box(&q32),
                            black_box(&qd32),
                            black_box(&qd32),
                            black_box(&qd32),
                        ))
                },
            );
        group
            .bench_function(
                "forward_dynamics",
                |b| {
                    b
                        .iter(|| forward_dynamics(
                            black_box(&q32),
                            black_box(&qd32),
                            black_box(&qd32),
                        ))
                },
            );
        group
            .bench_function(
                "momentum",
                |b| b.iter(|| momentum(black_box(&q32), black_box(&qd32))),
            );
        group
            .bench_function(
                "coriolis_transpose",
                |b| b.iter(|| coriolis_transpose(black_box(&q32), black_box(&qd32))),
            );
        group.finish();
    }
}
criterion_group!(benches, step::bench);
criterion_main!(benches);

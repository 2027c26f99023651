//! The emitted crate's own tests and benchmark.
//!
//! The tests compare the crate's functions with values baked in at generation from
//! dob-design's numeric reference dynamics (`rbd`: CRBA, the Christoffel C from ∂M/∂q, RNEA
//! for G, ABA), which is independent of the closed forms the crate is made of:
//! * f64 to 1e-10 relative to each quantity's largest entry;
//! * f32 to 1e-4 relative for M, C, G and the reference torque (a few hundred roundings of
//!   2⁻²⁴ each through sums of like-signed terms) and 1e-4·κ for the forward dynamics, κ the
//!   condition number of M at the state (the solve amplifies relative errors by κ);
//! * the first step after a reset returns M q̈r + C q̇r + G − K1 z2 (law (2)), or
//!   M(q̈r − k1 z2) + C q̇r + G (law (2m) of the momentum structure, whose crate also checks
//!   p = M q̇ and Cᵀq̇ against M q̇ and Cᵀ q̇ of the numeric M and C);
//! * a closed-loop run on its own model (RK4 plant, a constant disturbance) for five time
//!   constants of the slowest mode of the design's discretised loop (the record's spectral
//!   radius r at period h gives the rate −ln(r)/h), at most 60 s: the tracking error and the
//!   estimation error must have fallen by 10× (the slowest mode alone would give e⁵ ≈ 150×).

use super::{float, matrix_literal, vector_literal};
use crate::spec::CrateSpec;
use dob_design::rbd;
use dob_design::structure::Structure;
use nalgebra::{DMatrix, DVector};
use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::quote;

/// Reference states per quantity.
const STATES: usize = 8;

/// SplitMix64, so that the baked states are the same on every generation.
struct Rng(u64);

impl Rng {
    fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }

    fn within(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
}

fn rows(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    m.row_iter().map(|r| r.iter().copied().collect()).collect()
}

/// `tests/reference.rs` of the crate.
pub fn test_file(spec: &CrateSpec, structure: Structure) -> Result<String, syn::Error> {
    let momentum = structure == Structure::Momentum;
    let robot = &spec.robot;
    let n = robot.dof();
    let region = &spec.record.region;
    let mut rng = Rng(0x00d0_b0c0_de00_0001);
    let mut q = Vec::new();
    let mut qd = Vec::new();
    let mut qd_r = Vec::new();
    let mut qdd_r = Vec::new();
    let mut tau = Vec::new();
    let (mut m, mut c, mut g, mut tr, mut acc) = (vec![], vec![], vec![], vec![], vec![]);
    let (mut p, mut ct) = (vec![], vec![]);
    let mut kappa = Vec::new();
    for _ in 0..STATES {
        let qs: Vec<f64> = (0..n)
            .map(|i| {
                let lo = region.q_min[i].unwrap_or(-std::f64::consts::PI);
                let hi = region.q_max[i].unwrap_or(std::f64::consts::PI);
                rng.within(lo, hi)
            })
            .collect();
        let draw = |rng: &mut Rng, s: f64| -> Vec<f64> {
            (0..n)
                .map(|i| rng.within(-1.0, 1.0) * s * region.qd_max[i])
                .collect()
        };
        let qds = draw(&mut rng, 1.0);
        let qdrs = draw(&mut rng, 1.0);
        let qddrs = draw(&mut rng, 2.0);
        let taus: Vec<f64> = (0..n).map(|_| rng.within(-5.0, 5.0)).collect();
        let mm = rbd::mass_matrix(robot, &qs);
        let cc = rbd::coriolis_matrix(robot, &qs, &qds);
        let gg = rbd::gravity_torques(robot, &qs, &spec.gravity);
        let t = &mm * DVector::from_column_slice(&qddrs)
            + &cc * DVector::from_column_slice(&qdrs)
            + &gg;
        let a = rbd::forward_dynamics(robot, &qs, &qds, &taus, &spec.gravity);
        let velocity = DVector::from_column_slice(&qds);
        p.push(vector_literal((&mm * &velocity).as_slice()));
        ct.push(vector_literal((cc.transpose() * &velocity).as_slice()));
        let e = mm.symmetric_eigenvalues();
        kappa.push(float(e.max() / e.min()));
        m.push(matrix_literal(&rows(&mm)));
        c.push(matrix_literal(&rows(&cc)));
        g.push(vector_literal(gg.as_slice()));
        tr.push(vector_literal(t.as_slice()));
        acc.push(vector_literal(a.as_slice()));
        q.push(vector_literal(&qs));
        qd.push(vector_literal(&qds));
        qd_r.push(vector_literal(&qdrs));
        qdd_r.push(vector_literal(&qddrs));
        tau.push(vector_literal(&taus));
    }
    let k = Literal::usize_unsuffixed(STATES);
    let lib = Ident::new(&spec.lib_name(), Span::call_site());
    let rate = float(spec.record.rate_hz);
    let radius = spec
        .record
        .certificate
        .conditions
        .iter()
        .find(|c| c.name == "sampled_data_stability")
        .map_or(0.99, |c| c.value);
    let slowest = -radius.ln() * spec.record.rate_hz;
    let duration = float(if slowest > 0.0 {
        (5.0 / slowest).min(60.0)
    } else {
        60.0
    });
    let (momentum_consts, momentum_f64, momentum_f32) = if momentum {
        (
            quote! {
                /// p = M(q) q̇ and Cᵀ(q, q̇) q̇ (controller.md §6c, eq. (7)).
                const MOMENTUM: [[f64; DOF]; K] = [#(#p),*];
                const CORIOLIS_TRANSPOSE: [[f64; DOF]; K] = [#(#ct),*];
            },
            quote! {
                ("p", momentum(&Q[k], &QD[k]).to_vec(), MOMENTUM[k].to_vec()),
                ("CTqd", coriolis_transpose(&Q[k], &QD[k]).to_vec(), CORIOLIS_TRANSPOSE[k].to_vec()),
            },
            quote! {
                ("p", widen(&momentum(&q, &qd)).to_vec(), MOMENTUM[k].to_vec(), 1e-4),
                ("CTqd", widen(&coriolis_transpose(&q, &qd)).to_vec(), CORIOLIS_TRANSPOSE[k].to_vec(), 1e-4),
            },
        )
    } else {
        (TokenStream::new(), TokenStream::new(), TokenStream::new())
    };
    // The law's torque at the first step: M q̈r + C q̇r + G − K1 z2 (2), or
    // M(q̈r − k1 z2) + C q̇r + G (2m); Λ v, with the momentum structure's Λ as its diagonal.
    let (law_torque, lambda) = if momentum {
        (
            quote! {
                let t: f64 = (0..DOF).map(|j| m[i][j] * (qdd_r[j] - gains.k1 * z2[j]) + c[i][j] * qd_r[j]).sum::<f64>() + GRAVITY[0][i];
            },
            quote! {
                let lambda = |v: &[f64], i: usize| gains.lambda[i] * v[i];
            },
        )
    } else {
        (
            quote! {
                let t: f64 = (0..DOF).map(|j| m[i][j] * qdd_r[j] + c[i][j] * qd_r[j] - gains.k1[i][j] * z2[j]).sum::<f64>() + GRAVITY[0][i];
            },
            quote! {
                let lambda = |v: &[f64], i: usize| (0..DOF).map(|j| gains.lambda[i][j] * v[j]).sum::<f64>();
            },
        )
    };
    let body = quote! {
        use #lib::*;

        const K: usize = #k;
        const Q: [[f64; DOF]; K] = [#(#q),*];
        const QD: [[f64; DOF]; K] = [#(#qd),*];
        const QD_R: [[f64; DOF]; K] = [#(#qd_r),*];
        const QDD_R: [[f64; DOF]; K] = [#(#qdd_r),*];
        const TAU: [[f64; DOF]; K] = [#(#tau),*];
        const MASS: [[[f64; DOF]; DOF]; K] = [#(#m),*];
        const CORIOLIS: [[[f64; DOF]; DOF]; K] = [#(#c),*];
        const GRAVITY: [[f64; DOF]; K] = [#(#g),*];
        const REFERENCE_TORQUE: [[f64; DOF]; K] = [#(#tr),*];
        const ACCELERATION: [[f64; DOF]; K] = [#(#acc),*];
        /// κ(M) at each state, the amplification of relative errors by the solve of the
        /// forward dynamics.
        const CONDITION: [f64; K] = [#(#kappa),*];
        #momentum_consts

        /// The largest |entry| of `want` (at least 1e-12), and the largest |got − want|.
        fn deviation(got: &[f64], want: &[f64]) -> (f64, f64) {
            let scale = want.iter().fold(1e-12_f64, |m, x| m.max(x.abs()));
            let worst = got.iter().zip(want).fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
            (scale, worst)
        }

        fn flat<const R: usize, const C: usize>(m: &[[f64; C]; R]) -> Vec<f64> {
            m.iter().flatten().copied().collect()
        }

        fn to32(x: &[f64; DOF]) -> [f32; DOF] {
            x.map(|v| v as f32)
        }

        fn widen<const R: usize>(x: &[f32; R]) -> [f64; R] {
            x.map(f64::from)
        }

        #[test]
        fn f64_matches_the_numeric_reference() {
            for k in 0..K {
                let checks = [
                    ("M", flat(&mass_matrix(&Q[k])), flat(&MASS[k])),
                    ("C", flat(&coriolis_matrix(&Q[k], &QD[k])), flat(&CORIOLIS[k])),
                    ("G", gravity(&Q[k]).to_vec(), GRAVITY[k].to_vec()),
                    ("tau_ref", reference_torque(&Q[k], &QD[k], &QD_R[k], &QDD_R[k]).to_vec(), REFERENCE_TORQUE[k].to_vec()),
                    ("accel", forward_dynamics(&Q[k], &QD[k], &TAU[k]).to_vec(), ACCELERATION[k].to_vec()),
                    #momentum_f64
                ];
                for (name, got, want) in checks {
                    let (scale, worst) = deviation(&got, &want);
                    assert!(worst <= 1e-10 * scale, "{name} at state {k}: {worst:e} of {scale:e}");
                }
            }
        }

        #[test]
        fn f32_stays_within_its_bound() {
            for k in 0..K {
                let (q, qd) = (to32(&Q[k]), to32(&QD[k]));
                let m32 = mass_matrix(&q).map(|r| widen(&r));
                let c32 = coriolis_matrix(&q, &qd).map(|r| widen(&r));
                let checks = [
                    ("M", flat(&m32), flat(&MASS[k]), 1e-4),
                    ("C", flat(&c32), flat(&CORIOLIS[k]), 1e-4),
                    ("G", widen(&gravity(&q)).to_vec(), GRAVITY[k].to_vec(), 1e-4),
                    ("tau_ref", widen(&reference_torque(&q, &qd, &to32(&QD_R[k]), &to32(&QDD_R[k]))).to_vec(), REFERENCE_TORQUE[k].to_vec(), 1e-4),
                    ("accel", widen(&forward_dynamics(&q, &qd, &to32(&TAU[k]))).to_vec(), ACCELERATION[k].to_vec(), 1e-4 * CONDITION[k]),
                    #momentum_f32
                ];
                for (name, got, want, bound) in checks {
                    let (scale, worst) = deviation(&got, &want);
                    assert!(worst <= bound * scale, "{name} at state {k}: {worst:e} of {scale:e} (bound {bound:e})");
                }
            }
        }

        #[test]
        fn the_first_step_after_a_reset_has_no_estimate() {
            let gains = GAINS;
            let mut controller = Controller::new(gains, 1.0 / #rate);
            let (q, qd) = (Q[0], QD[0]);
            let reference = Reference { q: Q[1], qd: QD[1], qdd: QDD_R[1] };
            controller.reset(&q, &qd);
            let tau = controller.step(&q, &qd, &reference);
            let z1: Vec<f64> = (0..DOF).map(|i| q[i] - reference.q[i]).collect();
            #lambda
            let ed: Vec<f64> = (0..DOF).map(|i| qd[i] - reference.qd[i]).collect();
            let z2: Vec<f64> = (0..DOF).map(|i| ed[i] + lambda(&z1, i)).collect();
            let qd_r: [f64; DOF] = core::array::from_fn(|i| reference.qd[i] - lambda(&z1, i));
            let qdd_r: [f64; DOF] = core::array::from_fn(|i| reference.qdd[i] - lambda(&ed, i));
            let m = MASS[0];
            let c = CORIOLIS[0];
            let want: Vec<f64> = (0..DOF)
                .map(|i| {
                    #law_torque
                    t.clamp(-gains.effort[i], gains.effort[i])
                })
                .collect();
            let (scale, worst) = deviation(&tau, &want);
            assert!(worst <= 1e-9 * scale, "{worst:e} of {scale:e}");
            assert_eq!(controller.disturbance_estimate(), [0.0; DOF]);
        }

        #[test]
        fn it_tracks_and_estimates_a_constant_disturbance_on_its_own_model() {
            let h = 1.0 / #rate;
            let gains = GAINS;
            let mut controller = Controller::new(gains, h);
            let hold = Q[0];
            let disturbance: [f64; DOF] = core::array::from_fn(|i| 0.01 * gains.effort[i].min(10.0) * if i % 2 == 0 { 1.0 } else { -1.0 });
            let mut q: [f64; DOF] = core::array::from_fn(|i| hold[i] + 0.01);
            let mut qd = [0.0; DOF];
            let reference = Reference { q: hold, qd: [0.0; DOF], qdd: [0.0; DOF] };
            let plant = |q: &[f64; DOF], qd: &[f64; DOF], tau: &[f64; DOF]| {
                let net: [f64; DOF] = core::array::from_fn(|i| tau[i] - disturbance[i]);
                forward_dynamics(q, qd, &net)
            };
            let error = |q: &[f64; DOF]| (0..DOF).map(|i| (q[i] - hold[i]).powi(2)).sum::<f64>().sqrt();
            let start = error(&q);
            let steps = (#duration / h) as usize;
            for _ in 0..steps {
                let tau = controller.step(&q, &qd, &reference);
                let sub = 4;
                let dt = h / sub as f64;
                for _ in 0..sub {
                    let add = |a: &[f64; DOF], b: &[f64; DOF], s: f64| -> [f64; DOF] { core::array::from_fn(|i| a[i] + s * b[i]) };
                    let k1q = qd;
                    let k1v = plant(&q, &qd, &tau);
                    let k2q = add(&qd, &k1v, dt / 2.0);
                    let k2v = plant(&add(&q, &k1q, dt / 2.0), &k2q, &tau);
                    let k3q = add(&qd, &k2v, dt / 2.0);
                    let k3v = plant(&add(&q, &k2q, dt / 2.0), &k3q, &tau);
                    let k4q = add(&qd, &k3v, dt);
                    let k4v = plant(&add(&q, &k3q, dt), &k4q, &tau);
                    q = core::array::from_fn(|i| q[i] + dt / 6.0 * (k1q[i] + 2.0 * k2q[i] + 2.0 * k3q[i] + k4q[i]));
                    qd = core::array::from_fn(|i| qd[i] + dt / 6.0 * (k1v[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i]));
                }
            }
            let estimate = controller.disturbance_estimate();
            let miss = (0..DOF).map(|i| (estimate[i] - disturbance[i]).powi(2)).sum::<f64>().sqrt();
            let size = disturbance.iter().map(|d| d * d).sum::<f64>().sqrt();
            assert!(error(&q) <= start / 10.0, "tracking error {:e} from {start:e}", error(&q));
            assert!(miss <= size / 10.0, "estimate off by {miss:e} of {size:e}");
            assert_eq!(controller.fault_count(), 0);
        }
    };
    super::format(quote! {
        #![doc = " Generated with the crate: its functions against dob's numeric reference dynamics"]
        #![doc = " (values baked in at generation), its controller's start, and a short closed loop."]

        #[rustfmt::skip]
        mod reference {
            #body
        }
    })
}

/// `benches/step.rs` of the crate: criterion benchmarks of the step (f64 and f32) and of every
/// dynamics function, at one state of the baked reference set.
pub fn bench_file(spec: &CrateSpec, structure: Structure) -> Result<String, syn::Error> {
    let (momentum64, momentum32) = if structure == Structure::Momentum {
        (
            quote! {
                group.bench_function("momentum", |b| b.iter(|| momentum(black_box(&q), black_box(&qd))));
                group.bench_function("coriolis_transpose", |b| b.iter(|| coriolis_transpose(black_box(&q), black_box(&qd))));
            },
            quote! {
                group.bench_function("momentum", |b| b.iter(|| momentum(black_box(&q32), black_box(&qd32))));
                group.bench_function("coriolis_transpose", |b| b.iter(|| coriolis_transpose(black_box(&q32), black_box(&qd32))));
            },
        )
    } else {
        (TokenStream::new(), TokenStream::new())
    };
    let lib = Ident::new(&spec.lib_name(), Span::call_site());
    let rate = float(spec.record.rate_hz);
    let n = spec.robot.dof();
    let q = vector_literal(&vec![0.3; n]);
    let body = quote! {
        use criterion::{black_box, Criterion};
        use #lib::*;

        pub fn bench(c: &mut Criterion) {
            let q: [f64; DOF] = #q;
            let qd = [0.2; DOF];
            let reference = Reference { q: [0.25; DOF], qd: [0.1; DOF], qdd: [0.05; DOF] };
            let mut group = c.benchmark_group("step");
            let mut controller = Controller::new(GAINS, 1.0 / #rate);
            group.bench_function("f64", |b| b.iter(|| controller.step(black_box(&q), black_box(&qd), black_box(&reference))));
            let gains32 = GAINS.cast::<f32>();
            let period: f64 = 1.0 / #rate;
            let mut controller32 = Controller::new(gains32, period as f32);
            let (q32, qd32) = (q.map(|x| x as f32), qd.map(|x| x as f32));
            let reference32 = Reference { q: reference.q.map(|x| x as f32), qd: reference.qd.map(|x| x as f32), qdd: reference.qdd.map(|x| x as f32) };
            group.bench_function("f32", |b| b.iter(|| controller32.step(black_box(&q32), black_box(&qd32), black_box(&reference32))));
            group.finish();
            let mut group = c.benchmark_group("functions_f64");
            group.bench_function("mass_matrix", |b| b.iter(|| mass_matrix(black_box(&q))));
            group.bench_function("coriolis_matrix", |b| b.iter(|| coriolis_matrix(black_box(&q), black_box(&qd))));
            group.bench_function("gravity", |b| b.iter(|| gravity(black_box(&q))));
            group.bench_function("reference_torque", |b| b.iter(|| reference_torque(black_box(&q), black_box(&qd), black_box(&qd), black_box(&qd))));
            group.bench_function("forward_dynamics", |b| b.iter(|| forward_dynamics(black_box(&q), black_box(&qd), black_box(&qd))));
            #momentum64
            group.finish();
            let mut group = c.benchmark_group("functions_f32");
            group.bench_function("mass_matrix", |b| b.iter(|| mass_matrix(black_box(&q32))));
            group.bench_function("coriolis_matrix", |b| b.iter(|| coriolis_matrix(black_box(&q32), black_box(&qd32))));
            group.bench_function("gravity", |b| b.iter(|| gravity(black_box(&q32))));
            group.bench_function("reference_torque", |b| b.iter(|| reference_torque(black_box(&q32), black_box(&qd32), black_box(&qd32), black_box(&qd32))));
            group.bench_function("forward_dynamics", |b| b.iter(|| forward_dynamics(black_box(&q32), black_box(&qd32), black_box(&qd32))));
            #momentum32
            group.finish();
        }
    };
    super::format(quote! {
        #![doc = " The step and the dynamics functions, f64 and f32 (criterion)."]

        use criterion::{criterion_group, criterion_main};

        #[rustfmt::skip]
        mod step {
            #body
        }

        criterion_group!(benches, step::bench);
        criterion_main!(benches);
    })
}

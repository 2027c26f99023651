//! The simulator's parts against independent computations: the polarised reference torque
//! against the Christoffel form, the payload against the parallel-axis theorem, the mass scale,
//! the plant's RK4 against energy conservation, Stribeck friction's limits, the CTC gains'
//! poles against the design's, and the NDO's estimate against its first-order error dynamics.

mod sim_support;

use std::f64::consts::PI;

use dob_design::controller::Structure;
use dob_design::controller::{Dynamics, EffortLimits, NumericDynamics, Reference};
use dob_design::rbd;
use dob_design::sim::baselines::{ComputedTorque, Ndo};
use dob_design::sim::disturbance::{Disturbance, Stribeck};
use dob_design::sim::matching::{InertiaBounds, Matched};
use dob_design::sim::model::PolarisedDynamics;
use dob_design::sim::plant::{scaled, with_payload, Payload, Plant, State};
use dob_design::sim::SampledController;
use nalgebra::{DMatrix, DVector, Vector3};
use sim_support::{comparison, example};

fn gravity() -> Vector3<f64> {
    Vector3::new(0.0, 0.0, -9.81)
}

/// A deterministic state in [−1, 1]ⁿ (a fixed sine sequence).
fn state(n: usize, phase: f64) -> Vec<f64> {
    (0..n).map(|i| (1.7 * i as f64 + phase).sin()).collect()
}

/// M q̈r + C(q, q̇) q̇r + G by polarisation equals the Christoffel form to 1e-10 relative, on the
/// arms, the SCARA and the mimic gripper (round-off of a few RNEA passes, ~1e-15 each, against
/// torques of order 1–100).
#[test]
fn polarised_reference_torque_matches_the_christoffel_form() {
    for name in ["planar_2link", "scara", "panda_arm", "gripper_mimic"] {
        let robot = example(name);
        let n = robot.dof();
        let polarised = PolarisedDynamics {
            robot: robot.clone(),
            gravity: gravity(),
        };
        let christoffel = NumericDynamics {
            robot,
            gravity: gravity(),
        };
        for k in 0..5 {
            let [q, qd, qdr, qddr] = [0.1, 0.7, 1.3, 2.9].map(|p| state(n, p + k as f64));
            let a = polarised.reference_torque(&q, &qd, &qdr, &qddr);
            let b = christoffel.reference_torque(&q, &qd, &qdr, &qddr);
            let scale = b.amax().max(1.0);
            assert!(
                (&a - &b).amax() <= 1e-10 * scale,
                "{name}: polarised {a} vs Christoffel {b}"
            );
        }
    }
}

/// A point mass m at the tip of the 2-link arm (1 m along link 2's x axis): by the textbook
/// point-mass terms, M22 grows by m l2², M11 by m (l1² + l2² + 2 l1 l2 cos q2), M12 by
/// m (l2² + l1 l2 cos q2), and G1 by m g (l1 cos q1 + l2 cos(q1 + q2)) (the arm lifts with
/// positive q, examples/urdf/README.md).
#[test]
fn payload_adds_a_point_mass_at_its_offset() {
    let robot = example("planar_2link");
    let m = 0.7;
    let heavy = with_payload(
        &robot,
        &Payload {
            link: "link2".into(),
            mass: m,
            offset: Vector3::new(1.0, 0.0, 0.0),
        },
    )
    .expect("link2 is a body");
    let q = [0.4, -0.9];
    let dm = rbd::mass_matrix(&heavy, &q) - rbd::mass_matrix(&robot, &q);
    let c2 = q[1].cos();
    let expected = DMatrix::from_row_slice(
        2,
        2,
        &[m * (2.0 + 2.0 * c2), m * (1.0 + c2), m * (1.0 + c2), m],
    );
    assert!((&dm - &expected).amax() <= 1e-12, "ΔM {dm} vs {expected}");
    let dg =
        rbd::gravity_torques(&heavy, &q, &gravity()) - rbd::gravity_torques(&robot, &q, &gravity());
    let g = 9.81;
    let g1 = m * g * (q[0].cos() + (q[0] + q[1]).cos());
    let g2 = m * g * (q[0] + q[1]).cos();
    assert!(
        (dg[0] - g1).abs() <= 1e-12 && (dg[1] - g2).abs() <= 1e-12,
        "ΔG {dg}"
    );
    assert!(with_payload(
        &robot,
        &Payload {
            link: "nowhere".into(),
            mass: 1.0,
            offset: Vector3::zeros()
        }
    )
    .is_err());
}

/// Every mass and inertia times k: M, C q̇ and G all scale by k (they are linear in the
/// inertial parameters).
#[test]
fn mass_scale_scales_the_dynamics() {
    let robot = example("panda_arm");
    let heavy = scaled(&robot, 1.2);
    let (q, qd, qdd) = (state(7, 0.3), state(7, 1.1), state(7, 2.2));
    let a = rbd::inverse_dynamics(&heavy, &q, &qd, &qdd, &gravity());
    let b = rbd::inverse_dynamics(&robot, &q, &qd, &qdd, &gravity()) * 1.2;
    assert!((&a - &b).amax() <= 1e-12 * b.amax(), "{a} vs {b}");
}

/// The unforced, undisturbed plant conserves energy. RK4's local error per step is of order
/// (ω dt)⁵ with ω ≈ √(g/l) ≈ 4 s⁻¹ and dt = 0.25 ms, ≈ 1e-15 of the energy per step, so 4000
/// steps (one second of swinging from 1 rad) drift by well under 1e-9 of the energy scale.
#[test]
fn the_unforced_plant_conserves_energy() {
    let robot = example("planar_2link");
    let mut plant = Plant::new(robot.clone(), gravity(), &[], 4).expect("plant");
    let mut s = State {
        q: vec![1.0, -0.5],
        qd: vec![0.0, 0.0],
    };
    let energy = |s: &State| {
        rbd::kinetic_energy(&robot, &s.q, &s.qd) + rbd::potential_energy(&robot, &s.q, &gravity())
    };
    let e0 = energy(&s);
    let scale = rbd::potential_energy(&robot, &[PI / 2.0, 0.0], &gravity()).abs();
    for k in 0..1000 {
        plant.advance(k as f64 * 1e-3, 1e-3, &[0.0, 0.0], &[], &mut s);
    }
    assert!(s.qd.iter().any(|v| v.abs() > 0.1), "the arm swings");
    assert!(
        (energy(&s) - e0).abs() <= 1e-9 * scale,
        "energy {} → {}",
        e0,
        energy(&s)
    );
}

/// Stribeck friction: zero at rest (sgn 0 = 0), the static level fs just off rest, the Coulomb
/// plus viscous line fc + fv v far above the Stribeck velocity, odd in v.
#[test]
fn stribeck_friction_has_its_limits() {
    let friction = Disturbance::Friction(Stribeck {
        fc: vec![0.49],
        fs: vec![3.5],
        fv: vec![0.15],
        vs: vec![0.19],
    });
    let at = |v: f64| {
        let mut out = [0.0];
        friction.add_to(0.0, &[v], &mut out);
        out[0]
    };
    assert_eq!(at(0.0), 0.0);
    assert!((at(1e-9) - 3.5).abs() <= 1e-8);
    assert!((at(10.0) - (0.49 + 0.15 * 10.0)).abs() <= 1e-12);
    assert_eq!(at(-0.3), -at(0.3));
}

/// Frozen at M0 and at rest, CTC's error dynamics ë + Kd ė + Kp e = 0 have the design's
/// tracking poles −λ(Λ) and −λ(M0⁻¹K1) (matching, module documentation): A + pI is singular
/// for each of them, A = [[0, I], [−Kp, −Kd]] (smallest singular value ≤ 1e-9 of ‖A‖, round-off
/// of an 8×8 SVD being ~1e-15 of it; multiplicities are not checked).
#[test]
fn ctc_gains_have_the_design_poles() {
    let robot = example("scara");
    let c = comparison(&robot, Structure::Weighted, Some(2.0));
    let q0 = [0.3, -0.4, 0.05, 0.2];
    let m0 = rbd::mass_matrix(&robot, &q0);
    let bounds = InertiaBounds {
        m_eig_min: 0.05,
        m_eig_max: 16.0,
        mdot_norm_max: 12.0,
    };
    let matched = Matched::new(&c.gains, &m0, &bounds, 1e-3, 0.0).expect("matched");
    let n = 4;
    let mut a = DMatrix::zeros(2 * n, 2 * n);
    a.view_mut((0, n), (n, n))
        .copy_from(&DMatrix::identity(n, n));
    a.view_mut((n, 0), (n, n)).copy_from(&(-&matched.ctc.kp));
    a.view_mut((n, n), (n, n)).copy_from(&(-&matched.ctc.kd));
    // λ(M0⁻¹K1) = λ(R⁻¹ K1 R⁻ᵀ) for M0 = R Rᵀ, a symmetric eigenproblem.
    let r_inv = m0
        .clone()
        .cholesky()
        .expect("M0 SPD")
        .l()
        .try_inverse()
        .expect("R");
    // K1 frozen at M0: the design's own for the weighted structure, k1·M0 for the momentum one.
    let similar = &r_inv * c.gains.frozen(&m0).k1 * r_inv.transpose();
    let mut poles: Vec<f64> = (&similar + similar.transpose())
        .scale(0.5)
        .symmetric_eigenvalues()
        .iter()
        .copied()
        .collect();
    poles.extend(c.gains.lambda().symmetric_eigenvalues().iter());
    let norm = a.norm();
    for p in poles {
        let shifted = &a + DMatrix::identity(2 * n, 2 * n) * p;
        let smallest = shifted.singular_values().min();
        assert!(
            smallest <= 1e-9 * norm,
            "−{p} is not a pole: σmin = {smallest:e}"
        );
    }
}

/// The NDO under a constant disturbance, the arm holding a pose: its estimation error obeys
/// τ̃̇ = −y M⁻¹ τ̃ (their observer in our sign convention) whatever the motion, so ½|τ̃|² decays
/// and |τ̃| shrinks at least as e^{−y t/Λ} with Λ the largest λmax(M) met. Forward Euler
/// multiplies τ̃ per step by I − h y M⁻¹, whose eigenvalues 1 − h y/λ lie in
/// [0, 1 − h y/Λ] ⊂ [0, e^{−h y/Λ}] here (h y/λmin(M) ≈ 0.3 < 1).
#[test]
fn ndo_estimate_decays_at_its_rate() {
    let robot = example("planar_2link");
    let dynamics = NumericDynamics {
        robot: robot.clone(),
        gravity: gravity(),
    };
    let q = [0.3, 0.5];
    let mut lambda_max: f64 = 0.0;
    let ctc = ComputedTorque::new(
        dynamics,
        dob_design::sim::matching::CtcGains {
            kp: DMatrix::identity(2, 2) * 100.0,
            kd: DMatrix::identity(2, 2) * 20.0,
        },
        EffortLimits::unlimited(2),
    );
    let y = 20.0;
    let h = 1e-3;
    let mut ndo = Ndo::new(ctc, y, h);
    let tau_d = DVector::from_vec(vec![1.5, -0.8]);
    let zero = [0.0, 0.0];
    let mut plant = Plant::new(robot.clone(), gravity(), &[], 4).expect("plant");
    let disturbance = [Disturbance::Constant {
        value: tau_d.as_slice().to_vec(),
    }];
    let mut s = State {
        q: q.to_vec(),
        qd: zero.to_vec(),
    };
    let steps = 500;
    for k in 0..steps {
        lambda_max = lambda_max.max(rbd::mass_matrix(&robot, &s.q).symmetric_eigenvalues().max());
        let tau = ndo
            .step(
                &s.q,
                &s.qd,
                &Reference {
                    q: &q,
                    qd: &zero,
                    qdd: &zero,
                },
            )
            .expect("lengths");
        plant.advance(k as f64 * h, h, tau.as_slice(), &disturbance, &mut s);
    }
    let estimate = ndo.disturbance_estimate().expect("estimate");
    let bound = (-y * (steps - 1) as f64 * h / lambda_max).exp() * tau_d.norm();
    let miss = (estimate - &tau_d).norm();
    assert!(miss <= bound, "|τ̃| = {miss:e} above {bound:e}");
}

/// Sensor noise: the measurement's error has the stated standard deviation (10⁴ draws: the
/// sample deviation's relative standard error is 1/√(2N) ≈ 0.7 %, so 5 % is seven of them),
/// quantised positions are multiples of the resolution within half a step of the truth plus
/// noise, and a seed gives the same sequence again.
#[test]
fn sensor_noise_has_its_deviation_quantisation_and_seed() {
    use dob_design::sim::noise::{NoiseSpec, Sensors};
    let spec = NoiseSpec {
        seed: 7,
        q_std: vec![1e-3, 0.0],
        qd_std: vec![2e-2, 5e-3],
        q_resolution: vec![0.0, 1e-3],
    };
    let mut sensors = Sensors::new(spec.clone());
    let mut again = Sensors::new(spec);
    let (q, qd) = ([0.3, 0.123456], [0.0, 1.0]);
    let n = 10_000;
    let mut sums = [0.0; 3];
    for _ in 0..n {
        let (mut mq, mut mqd) = ([0.0; 2], [0.0; 2]);
        sensors.measure(&q, &qd, &mut mq, &mut mqd);
        let (mut aq, mut aqd) = ([0.0; 2], [0.0; 2]);
        again.measure(&q, &qd, &mut aq, &mut aqd);
        assert_eq!((mq, mqd), (aq, aqd), "same seed, same noise");
        sums[0] += (mq[0] - q[0]).powi(2);
        sums[1] += (mqd[0] - qd[0]).powi(2);
        sums[2] += (mqd[1] - qd[1]).powi(2);
        let steps = mq[1] / 1e-3;
        assert!(
            (steps - steps.round()).abs() < 1e-9,
            "{} is not on the grid",
            mq[1]
        );
        assert!((mq[1] - q[1]).abs() <= 0.5e-3 + 1e-12);
    }
    for (sum, std) in sums.iter().zip([1e-3, 2e-2, 5e-3]) {
        let measured = (sum / n as f64).sqrt();
        assert!(
            (measured / std - 1.0).abs() <= 0.05,
            "deviation {measured:e} vs {std:e}"
        );
    }
}

/// A 0.7 kg payload attached to link 2's frame (the elbow, l1 = 1 m from the shoulder) of the
/// 2-link arm at t = 1 s while it holds a pose: before, the plant is the model (τd = 0); once
/// the arm has settled, the recorded τd is the payload's gravity torque (m g l1 cos q1, 0) (the
/// arm at rest: q̇, q̈ → 0, and the inertial terms with them), and the two-stage estimate agrees
/// with it.
/// Settled means 4 s after the change at the design's slowest rate (≈ 15 s⁻¹): e^{−60}.
#[test]
fn a_payload_change_is_felt_from_its_time_on() {
    let robot = example("planar_2link");
    let c = comparison(&robot, Structure::Weighted, None);
    let text = "duration = 5.0\ncontrollers = [\"dob\"]\n[reference]\nkind = \"hold\"\n\
                target = [0.4, -0.9]\n[[disturbance]]\nkind = \"payload\"\nlink = \"link2\"\n\
                mass = 0.7\ntime = 1.0\n";
    let runs = sim_support::outcomes(&c, text);
    let samples = &runs[0].run.samples;
    let before = samples.iter().filter(|s| s.t < 1.0);
    assert!(
        before.flat_map(|s| &s.tau_d).all(|x| x.abs() <= 1e-9),
        "no payload before 1 s"
    );
    let last = samples.last().expect("samples");
    let q1 = last.q[0];
    let m = 0.7 * 9.81;
    let expected = [m * q1.cos(), 0.0];
    let hat = last.tau_d_hat.as_ref().expect("estimate");
    for i in 0..2 {
        assert!(
            (last.tau_d[i] - expected[i]).abs() <= 1e-6,
            "τd {:?} vs {expected:?}",
            last.tau_d
        );
        assert!(
            (hat[i] - expected[i]).abs() <= 1e-6,
            "τ̂d {hat:?} vs {expected:?}"
        );
    }
}

/// The same comparison twice, its controllers in parallel, gives bit-identical samples.
#[test]
fn comparisons_are_deterministic() {
    let robot = example("planar_2link");
    let c = comparison(&robot, Structure::Momentum, None);
    let text = "duration = 1.0\n[reference]\nkind = \"sine\"\namplitude = 0.3\nomega = 1.0\n\
                [[disturbance]]\nkind = \"chirp\"\namplitude = 0.5\nomega_start = 1.0\n\
                omega_end = 5.0\n[noise]\nseed = 3\nq_std = 1e-4\nqd_std = 1e-3\n";
    let a = sim_support::outcomes(&c, text);
    let b = sim_support::outcomes(&c, text);
    for (x, y) in a.iter().zip(&b) {
        assert_eq!(x.kind, y.kind);
        assert_eq!(x.run, y.run, "{:?} differs between runs", x.kind);
    }
}

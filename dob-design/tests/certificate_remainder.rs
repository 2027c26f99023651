//! The sampling remainders of controller.md §7 for the momentum structure against independent
//! facts: the gains of the observer's constant map against its powers summed in f64, the
//! certified bound of d/dt(Cᵀq̇ − G) against the numeric reference's at many states of the set
//! it is over (containment, and tightness within a stated factor), the certified effort bound
//! against the numeric torque, and the ultimate estimation error against a simulation under a
//! smooth disturbance.

mod common;

use common::examples::example;
use common::Rng;
use dob_design::bounds::rates::time_derivatives::{rate_magnitudes, Rate, StateSet};
use dob_design::certificate::{
    response, sampling_remainder, CertificateSettings, DisturbanceBounds, Inputs,
};
use dob_design::condition::Evidence;
use dob_design::controller::{Gains, Structure};
use dob_design::design::{design, Design, DesignSettings};
use dob_design::rbd;
use dob_design::robot::Robot;
use dob_design::sim::{parse, Comparison, ControllerKind};
use nalgebra::{DMatrix, DVector, Vector3};

fn gravity() -> Vector3<f64> {
    Vector3::new(0.0, 0.0, -9.81)
}

fn momentum(robot: &Robot) -> Design {
    let settings = DesignSettings {
        structure: Structure::Momentum,
        ..DesignSettings::default()
    };
    design(robot, &settings, &|_| {}).expect("a design")
}

/// The gains against Σ_k |[1 0]Φ^k d| and max_k |Φ^k_1l| summed directly in f64 far into the
/// tail: never below them, and within a part in 10⁴ of them, for critically damped, complex
/// and real pairs; and DC gain 1/h of the remainder's direction (a constant Δ leaves e = Δ/h).
#[test]
fn the_observer_gains_are_the_sums_of_the_powers_of_its_map() {
    let h = 1e-3;
    for (ha, ratio) in [
        (0.25, 0.25),
        (0.25, 1.0),
        (0.25, 0.05),
        (1.0, 0.25),
        (0.02, 0.25),
    ] {
        let a = ha / h;
        let b = ratio * a * a;
        let r = response(h, a, b);
        let (mut sums, mut peaks) = ([0.0f64; 3], [0.0f64; 2]);
        let mut power = DMatrix::<f64>::identity(2, 2);
        let phi = DMatrix::from_row_slice(2, 2, &[1.0 - h * a, h, -h * b, 1.0]);
        for _ in 0..2_000_000 {
            for (s, d) in sums.iter_mut().zip([[a, b], [1.0, 0.0], [0.0, 1.0]]) {
                *s += (power[(0, 0)] * d[0] + power[(0, 1)] * d[1]).abs();
            }
            peaks[0] = peaks[0].max(power[(0, 0)].abs());
            peaks[1] = peaks[1].max(power[(0, 1)].abs());
            power = &power * &phi;
        }
        for (got, want) in [
            (r.remainder, sums[0]),
            (r.first, sums[1]),
            (r.second, sums[2]),
            (r.peak_disturbance, peaks[0]),
            (r.peak_rate, peaks[1]),
        ] {
            assert!(
                got >= want * (1.0 - 1e-12) && got <= want * (1.0 + 1e-4) + 1e-12,
                "h a = {ha}, b/a² = {ratio}: {got} against the sum {want}"
            );
        }
        assert!(
            r.remainder >= 1.0 / h * (1.0 - 1e-12),
            "{ha}: below the DC gain"
        );
    }
    assert!(response(h, 4.0 / h, 4.0 / h * 4.0 / h / 4.0)
        .remainder
        .is_infinite());
}

/// w = Cᵀ(q, q̇)q̇ − G(q) by the numeric reference.
fn w(robot: &Robot, q: &[f64], qd: &[f64]) -> DVector<f64> {
    let c = rbd::coriolis_matrix(robot, q, qd);
    c.transpose() * DVector::from_column_slice(qd) - rbd::gravity_torques(robot, q, &gravity())
}

/// d/dt w along q(t) = q + t q̇ + t²q̈/2, q̇(t) = q̇ + t q̈, by central differences.
fn w_rate(robot: &Robot, q: &[f64], qd: &[f64], qdd: &[f64]) -> DVector<f64> {
    let e = 1e-5;
    let at = |t: f64| {
        let qt: Vec<f64> = (0..q.len())
            .map(|i| q[i] + t * qd[i] + 0.5 * t * t * qdd[i])
            .collect();
        let qdt: Vec<f64> = (0..q.len()).map(|i| qd[i] + t * qdd[i]).collect();
        w(robot, &qt, &qdt)
    };
    (at(e) - at(-e)) / (2.0 * e)
}

/// The largest |ẇ_i| over ‖q̈‖ ≤ `acceleration` at (q, q̇): ẇ is affine in q̈, so it is
/// |ẇ_i(q̈ = 0)| + acceleration · ‖∂ẇ_i/∂q̈‖, the coefficients by differences of the affine map.
fn w_rate_over_ball(robot: &Robot, q: &[f64], qd: &[f64], acceleration: f64) -> Vec<f64> {
    let n = q.len();
    let base = w_rate(robot, q, qd, &vec![0.0; n]);
    let columns: Vec<DVector<f64>> = (0..n)
        .map(|j| {
            let mut unit = vec![0.0; n];
            unit[j] = 1.0;
            w_rate(robot, q, qd, &unit) - &base
        })
        .collect();
    (0..n)
        .map(|i| {
            let row: f64 = columns.iter().map(|c| c[i] * c[i]).sum::<f64>().sqrt();
            base[i].abs() + acceleration * row
        })
        .collect()
}

/// A state of the set: q uniform in R's bound box, q̇ uniform in direction, on the sphere of
/// radius `speed` half the time (where the largest values are) and inside it otherwise.
fn state(rng: &mut Rng, sides: &[dob_design::expr::Interval], speed: f64) -> (Vec<f64>, Vec<f64>) {
    let q = sides.iter().map(|s| rng.uniform(s.lo, s.hi)).collect();
    let mut qd: Vec<f64> = sides.iter().map(|_| rng.uniform(-1.0, 1.0)).collect();
    let norm = qd.iter().map(|x| x * x).sum::<f64>().sqrt().max(1e-12);
    let radius = if rng.chance(0.5) {
        speed
    } else {
        rng.uniform(0.0, speed)
    };
    qd.iter_mut().for_each(|x| *x *= radius / norm);
    (q, qd)
}

/// Containment and tightness of the certified sup|ẇ_i| of the rate forms over a set of R
/// (‖q̇‖ ≤ the reference's speed plus a tenth of the room, ‖q̈‖ ≤ the reference's acceleration
/// plus 20 rad/s²), against the numeric reference at many states of it: never below any, and
/// within a factor of the largest met: each joint's within 3× of its own on the 2-link arm;
/// on the PUMA 560, within 25× of the largest over the joints (its base joint's rate is zero,
/// which the enclosure of the traced closed form does not see). With 4000 boxes the 7-DOF arm's
/// enclosures are some 350× its sampled values; they are not pinned.
#[test]
fn the_momentum_rate_bound_contains_the_numeric_rate_and_is_within_a_factor() {
    for (name, factor, against_largest) in [("planar_2link", 3.0, false), ("puma560", 25.0, true)] {
        let robot = example(name);
        let d = momentum(&robot);
        let region = &d.analysis.region;
        let room = region.velocity_ball_radius() - region.ref_qd_max();
        let set = StateSet {
            positions: region.bound_box(),
            speed: region.ref_qd_max() + 0.1 * room,
            reference_velocity: 0.0,
            reference_acceleration: 0.0,
            acceleration: region.ref_qdd_max() + 20.0,
            reference_jerk: 0.0,
        };
        let m = rate_magnitudes(d.analysis.whole.rates(), Rate::Momentum, &set, 4000);
        let mut rng = Rng::new(17);
        let mut largest = vec![0.0f64; robot.dof()];
        for _ in 0..3000 {
            let (q, qd) = state(&mut rng, &set.positions, set.speed);
            for (i, v) in w_rate_over_ball(&robot, &q, &qd, set.acceleration)
                .into_iter()
                .enumerate()
            {
                assert!(
                    v <= m.certified[i] * (1.0 + 1e-6),
                    "{name}, joint {i}: numeric {v} above the certified {}",
                    m.certified[i]
                );
                largest[i] = largest[i].max(v);
            }
        }
        let top = largest.iter().copied().fold(0.0, f64::max);
        for (i, (c, s)) in m.certified.iter().zip(&largest).enumerate() {
            let against = if against_largest { top } else { *s };
            assert!(
                *c <= factor * against,
                "{name}, joint {i}: certified {c} beyond {factor} × the sampled {against}"
            );
        }
    }
}

/// The certified torque of the reference envelope against the numeric inverse dynamics of the
/// whole robot at random states of the envelope: never below, on the 2-link arm, the SCARA, the
/// Panda, the whole Baxter (bounded subtree by subtree, its arms mounted alike, the blocks'
/// bounds scattered to the whole's joints) and the four-fingered Allegro hand (whose equal
/// fingers are tilted against each other, so it is bounded whole).
#[test]
fn the_effort_bound_contains_the_torque_of_the_envelope() {
    let mut rng = Rng::new(23);
    let robots = ["planar_2link", "scara", "panda_arm"]
        .map(|name| (name, example(name)))
        .into_iter()
        .chain(["baxter", "allegro_left_hand"].map(|name| (name, common::real(name))));
    for (name, robot) in robots {
        let d = momentum(&robot);
        let region = &d.analysis.region;
        let effort = d
            .certificate
            .effort
            .as_ref()
            .expect("the momentum certificate checks it");
        let sides = region.q_box();
        let n = robot.dof();
        for _ in 0..2000 {
            let (q, qd) = state(&mut rng, &sides, region.ref_qd_max());
            let (_, mut qdd) = state(&mut rng, &sides, region.ref_qdd_max());
            if rng.chance(0.5) {
                // Along the row of M that the extreme of the inertial term follows.
                let m = rbd::mass_matrix(&robot, &q);
                let i = rng.index(n);
                let row = m.row(i).transpose();
                qdd = (row.clone() * (region.ref_qdd_max() / row.norm()))
                    .as_slice()
                    .to_vec();
            }
            let tau = rbd::inverse_dynamics(&robot, &q, &qd, &qdd, &gravity());
            for i in 0..n {
                assert!(
                    tau[i].abs() <= effort.torque.certified[i] * (1.0 + 1e-9),
                    "{name}, joint {i}: |τ| = {} above the certified {}",
                    tau[i].abs(),
                    effort.torque.certified[i]
                );
            }
        }
    }
}

/// The 2-link arm's default design: its remainders are certified and its ultimate bounds
/// proven (the record's section); under the sinusoid of controller.md §9 (0.5 sin(2t + 1) N·m
/// on joint 2, |τ̇d| ≤ 1, |τ̈d| ≤ 2) the bounds for that disturbance hold the measured estimation
/// error of a simulation after its transient, joint by joint.
#[test]
fn the_ultimate_estimation_error_bounds_a_simulation_under_a_smooth_disturbance() {
    let robot = example("planar_2link");
    let d = momentum(&robot);
    let r = d.certificate.remainder.as_ref().expect("the section");
    assert!(r.proven, "{:?}", r.limitations);
    assert_eq!(r.evidence, Evidence::Certified);
    let Gains::Momentum(g) = &d.gains else {
        panic!("momentum gains")
    };
    let settings = CertificateSettings::default();
    let a = &d.analysis;
    let inputs = Inputs {
        robot: &robot,
        gains: g,
        bounds: &a.bounds,
        whole: &a.whole,
        blocks: a.blocks.as_ref(),
        region: &a.region,
        settings: &settings,
    };
    let h = 1e-3;
    let sine = DisturbanceBounds {
        rate: vec![0.0, 1.0],
        acceleration: vec![0.0, 2.0],
    };
    let bound = sampling_remainder(&inputs, h, &a.states, &sine, 4000);
    assert!(
        bound.estimation_error.iter().all(|e| e.is_finite()),
        "{bound:?}"
    );
    let settings = DesignSettings {
        structure: Structure::Momentum,
        ..DesignSettings::default()
    };
    let comparison = Comparison::from_design(&robot, &d, &settings).expect("comparison");
    let text = "duration = 6.0\nsettle = 2.0\ncontrollers = [\"dob\"]\n\
                [reference]\nkind = \"sine\"\namplitude = [0.5, 0.4]\nomega = [1.0, 1.5]\n\
                offset = [0.2, 0.3]\n\
                [[disturbance]]\nkind = \"sine\"\njoint = 2\namplitude = 0.5\nomega = 2.0\n\
                phase = 1.0\n";
    let scenario = parse(text, &comparison.model).expect("scenario parses");
    let runs = comparison
        .run(&scenario, &comparison.model, &|_| {})
        .expect("the run finishes");
    let run = &runs
        .iter()
        .find(|o| o.kind == ControllerKind::Dob)
        .expect("ran")
        .run;
    let mut measured = [0.0f64; 2];
    for s in run.samples.iter().filter(|s| s.t >= 2.0) {
        let estimate = s.tau_d_hat.as_ref().expect("an observer");
        for (m, (t, e)) in measured.iter_mut().zip(s.tau_d.iter().zip(estimate)) {
            *m = m.max((t - e).abs());
        }
    }
    for (i, (m, b)) in measured.iter().zip(&bound.estimation_error).enumerate() {
        assert!(
            m <= b,
            "joint {i}: measured {m} above the ultimate bound {b}"
        );
    }
}
